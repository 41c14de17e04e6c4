# SPDX-License-Identifier: MIT
# Swirl (examples/swirl, beyond the thesis): the bob's amplitude in and out of the excitation's
# plane and the swirl index against the excitation frequency, swept up and down, with the
# small-amplitude (linear) response of the excitation room's planar pendulum tank.
# Usage: gnuplot -e "dir='results/swirl'" examples/plots/swirl.gp (after swirl --out results/swirl)
# Variables (gnuplot -e): dir; X_mm (the excitation amplitude, for the titles).
# Writes dir/swirl_amplitude.png and dir/swirl_index.png.
if (!exists("dir")) dir = "results/swirl"
if (!exists("X_mm")) X_mm = 2
set datafile separator ","
set datafile columnheaders
set terminal pngcairo size 900,520 font 'sans,10' enhanced
set grid
set key top left font ",9" opaque
f = sprintf("%s/swirl_sweep.csv", dir)
up(s) = (strcol("sweep") eq "up") ? s : NaN
down(s) = (strcol("sweep") eq "down") ? s : NaN
set xlabel "Ω / ω_1"

set output sprintf("%s/swirl_amplitude.png", dir)
set title sprintf("spherical pendulum tank, y = X sin Ωt, X = %g mm: the bob's largest lateral excursion", X_mm)
set ylabel "amplitude [mm]"
plot f using "omega_ratio":(up(column("amp_y_m") * 1e3)) with linespoints pt 7 ps 0.5 lw 1.5 title "in plane (y), sweep up", \
     f using "omega_ratio":(down(column("amp_y_m") * 1e3)) with linespoints pt 6 ps 0.6 lw 1.2 dt 2 title "in plane (y), sweep down", \
     f using "omega_ratio":(up(column("amp_z_m") * 1e3)) with linespoints pt 5 ps 0.5 lw 1.5 title "out of plane (z), sweep up", \
     f using "omega_ratio":(down(column("amp_z_m") * 1e3)) with linespoints pt 4 ps 0.6 lw 1.2 dt 2 title "out of plane (z), sweep down", \
     f using "omega_ratio":(up(column("linear_amp_y_m") * 1e3)) with lines lw 1 lc rgb "black" title "linear (planar pendulum tank)"

set output sprintf("%s/swirl_index.png", dir)
set title "swirl index: the bob's mean azimuthal rate / Ω (0: planar, ±1: circling the axis)"
set ylabel "swirl index"
set yrange [-1.1:1.1]
plot f using "omega_ratio":(up(column("swirl_index"))) with linespoints pt 7 ps 0.5 lw 1.5 title "sweep up", \
     f using "omega_ratio":(down(column("swirl_index"))) with linespoints pt 6 ps 0.6 lw 1.2 dt 2 title "sweep down"
