# SPDX-License-Identifier: MIT
# Slosh frequencies and slosh-mass fractions against fill fraction, from the sweeps written by
# examples/tank_modes.cpp (tank_modes --sweep-fill K; docs/tanks.md, "The tank_modes program").
#
# Usage: gnuplot -e "datadir='DIR'; outdir='OUT'; name='cylinder'; modes=3; title='...'" \
#                examples/plots/tank_modes.gp
#   datadir  directory holding tank_<name>.csv (default ".")
#   outdir   where tank_<name>_frequency.png and tank_<name>_mass_fraction.png are written
#            (default datadir)
#   name     the sweep's name (default "cylinder");  modes: modes in the CSV (default 3)
#   title    the tank, for the plot titles (default name)
# CSV columns (by name): fill_fraction, fill_height_m, height_over_radius, free_surface_radius_m,
#   liquid_mass_kg, omega_<n>_rad_s, lambda_<n> (omega_n^2 R / a), mass_fraction_<n> (m_n / m_F),
#   slosh_mass_fraction (sum over the modes), fixed_mass_fraction (m_0 / m_F), low_fill (0/1).

if (!exists("datadir")) datadir = "."
if (!exists("outdir")) outdir = datadir
if (!exists("name")) name = "cylinder"
if (!exists("modes")) modes = 3
if (!exists("title")) title = name

f = datadir."/tank_".name.".csv"
set datafile separator ","
set datafile columnheaders
set terminal pngcairo size 900,900 font ",10" enhanced
set grid
set key top center horizontal reverse Left box opaque samplen 3
set offsets 0, 0, graph 0.15, 0  # head room for the key
set xrange [0:1]
set xtics 0.1
set format y "%g"
colour(n) = word("#1f77b4 #d62728 #2ca02c #9467bd #ff7f0e #8c564b #e377c2 #7f7f7f", (n - 1) % 8 + 1)

# ---- frequencies ------------------------------------------------------------------------------
set output outdir."/tank_".name."_frequency.png"
set multiplot layout 2,1 title "Lateral slosh modes against fill: ".title."\n(no figure in the thesis, which takes its model constants as given)" noenhanced
set ylabel "omega_n [rad/s]"
unset xlabel
plot for [n = 1:modes] f using "fill_fraction":(column(sprintf("omega_%d_rad_s", n))) \
     with linespoints lw 2 pt 7 ps 0.5 lc rgb colour(n) title sprintf("omega_%d", n)
set ylabel "lambda_n = omega_n^2 R / a (dimensionless)"
set xlabel "fill fraction (liquid volume / tank volume)"
plot for [n = 1:modes] f using "fill_fraction":(column(sprintf("lambda_%d", n))) \
     with linespoints lw 2 pt 7 ps 0.5 lc rgb colour(n) title sprintf("lambda_%d", n)
unset multiplot

# ---- slosh-mass fractions ---------------------------------------------------------------------
set output outdir."/tank_".name."_mass_fraction.png"
set multiplot layout 2,1 title "Slosh-mass fractions against fill: ".title."\n(no figure in the thesis, which takes its model constants as given)" noenhanced
set ylabel "mass / liquid mass m_F"
set yrange [0:1.2]  # head room for the key
set ytics 0, 0.2, 1
set offsets 0, 0, 0, 0
unset xlabel
plot f using "fill_fraction":"mass_fraction_1" with linespoints lw 2 pt 7 ps 0.5 lc rgb colour(1) \
       title "m_1 / m_F", \
     f using "fill_fraction":"slosh_mass_fraction" with lines lw 1.5 dt 2 lc rgb "black" \
       title sprintf("sum of the %d modes", modes), \
     f using "fill_fraction":"fixed_mass_fraction" with linespoints lw 2 pt 5 ps 0.5 lc rgb "gray40" \
       title sprintf("fixed m_0 / m_F (%d modes kept)", modes)
set yrange [*:*]
set ytics autofreq
set logscale y
set ylabel "m_n / m_F (logarithmic)"
set xlabel "fill fraction (liquid volume / tank volume)"
set key bottom right horizontal
plot for [n = 1:modes] f using "fill_fraction":(column(sprintf("mass_fraction_%d", n))) \
     with linespoints lw 2 pt 7 ps 0.5 lc rgb colour(n) title sprintf("m_%d / m_F", n)
unset multiplot
unset output
