# SPDX-License-Identifier: MIT
# Plots of the chapter-2 frequency sweeps written by examples/excitation_sweep.cpp.
#
# Usage: gnuplot -e "datadir='DIR'; outdir='OUT'; ratio2=1.751" examples/plots/excitation.gp
#   datadir  directory holding mass_spring_{lateral,pitch}.csv and pendulum_{lateral,pitch}.csv
#   outdir   where excitation_lateral.png and excitation_pitch.png are written (default datadir)
#   ratio2   omega_2 / omega_1, marked with a dashed line (default: none)
# CSV columns: 1 omega, 2 omega/omega_1, 3 |F_x|, 4 arg F_x [deg], 5 |F_x|/(m_f X0 Omega^2),
#              6 |M_y|, 7 arg M_y [deg], 8 F_x undamped, 9 M_y undamped, 10.. slosh coordinates.
# Column 3 / column 5 = m_f Omega^2, which normalizes the undamped force as well.

if (!exists("datadir")) datadir = "."
if (!exists("outdir")) outdir = datadir
if (!exists("ratio2")) ratio2 = 0

set datafile separator ","
set terminal pngcairo size 900,1100 font ",10" noenhanced
set key top right box opaque
set grid
set logscale x
set xrange [0.02:3]
set format x "%g"
ms_lat = datadir."/mass_spring_lateral.csv"
pd_lat = datadir."/pendulum_lateral.csv"
ms_pit = datadir."/mass_spring_pitch.csv"
pd_pit = datadir."/pendulum_pitch.csv"

set arrow 1 from 1, graph 0 to 1, graph 1 nohead dt 3 lc rgb "gray40"
if (ratio2 > 0) set arrow 2 from ratio2, graph 0 to ratio2, graph 1 nohead dt 3 lc rgb "gray40"

# ---- lateral excitation x = X0 sin(Omega t) ----------------------------------------------------
set output outdir."/excitation_lateral.png"
set multiplot layout 3,1 title "Thesis sections 2.1.1 and 2.2.1 (no figure in the thesis; figures 2.3, 2.4 sketch the models):\ntank under lateral excitation x = X0 sin(Omega t), Table 3.1 (AVUM) modes, g = 9.81 m/s^2"
set logscale y
set ylabel "|F_x| / (m_f X0 Omega^2)"
plot ms_lat every ::1 using 2:5 with lines lw 2 lc rgb "#1f77b4" title "mass-spring (damped)", \
     pd_lat every 6::1 using 2:5 with points pt 6 ps 0.8 lc rgb "#d62728" title "pendulum (damped)", \
     ms_lat every ::1 using 2:(abs($8)/($3/$5)) with lines dt 2 lc rgb "black" title "undamped closed form (2.12)"
set ylabel "|M_y| / X0  [N m/m]"
plot ms_lat every ::1 using 2:6 with lines lw 2 lc rgb "#1f77b4" title "mass-spring (damped)", \
     pd_lat every 6::1 using 2:6 with points pt 6 ps 0.8 lc rgb "#d62728" title "pendulum (damped)", \
     ms_lat every ::1 using 2:(abs($9)) with lines dt 2 lc rgb "black" title "undamped closed form (2.14) corrected"
unset logscale y
set ylabel "phase [deg]"
set xlabel "Omega / omega_1"
set yrange [-180:180]
set ytics 90
plot ms_lat every ::1 using 2:4 with lines lw 2 lc rgb "#1f77b4" title "arg F_x", \
     ms_lat every ::1 using 2:7 with lines lw 2 lc rgb "#2ca02c" title "arg M_y", \
     pd_lat every 6::1 using 2:4 with points pt 6 ps 0.8 lc rgb "#d62728" title "arg F_x (pendulum)", \
     pd_lat every 6::1 using 2:7 with points pt 4 ps 0.8 lc rgb "#9467bd" title "arg M_y (pendulum)"
unset multiplot
unset xlabel
set yrange [*:*]
set ytics autofreq

# ---- pitch excitation psi = psi0 sin(Omega t) -------------------------------------------------
set output outdir."/excitation_pitch.png"
set multiplot layout 3,1 title "Thesis sections 2.1.2 and 2.2.2 (no figure in the thesis; figures 2.3, 2.4 sketch the models):\ntank under pitch excitation psi = psi0 sin(Omega t) about the tank centre"
set logscale y
set ylabel "|F_x| / psi0  [N/rad]"
plot ms_pit every ::1 using 2:3 with lines lw 2 lc rgb "#1f77b4" title "mass-spring (damped)", \
     pd_pit every 6::1 using 2:3 with points pt 6 ps 0.8 lc rgb "#d62728" title "pendulum (damped)", \
     ms_pit every ::1 using 2:(abs($8)) with lines dt 2 lc rgb "black" title "undamped closed form (2.18) corrected"
set ylabel "|M_y| / psi0  [N m/rad]"
plot ms_pit every ::1 using 2:6 with lines lw 2 lc rgb "#1f77b4" title "mass-spring (damped)", \
     pd_pit every 6::1 using 2:6 with points pt 6 ps 0.8 lc rgb "#d62728" title "pendulum (damped)", \
     ms_pit every ::1 using 2:(abs($9)) with lines dt 2 lc rgb "black" title "undamped closed form (2.20) corrected"
unset logscale y
set ylabel "phase [deg]"
set xlabel "Omega / omega_1"
set yrange [-180:180]
set ytics 90
plot ms_pit every ::1 using 2:4 with lines lw 2 lc rgb "#1f77b4" title "arg F_x", \
     ms_pit every ::1 using 2:7 with lines lw 2 lc rgb "#2ca02c" title "arg M_y", \
     pd_pit every 6::1 using 2:4 with points pt 6 ps 0.8 lc rgb "#d62728" title "arg F_x (pendulum)", \
     pd_pit every 6::1 using 2:7 with points pt 4 ps 0.8 lc rgb "#9467bd" title "arg M_y (pendulum)"
unset multiplot
unset output
