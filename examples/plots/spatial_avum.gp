# SPDX-License-Identifier: MIT
# 3-D AVUM-like burn (spatial_avum, beyond the thesis): attitude, gimbal angles, each slosh mass's
# path seen from aft, energy-balance residual; one PNG per quantity, the runs side by side.
# Usage: gnuplot -e "dir='results/spatial_avum'" examples/plots/spatial_avum.gp
#        (after spatial_avum --out results/spatial_avum)
# Variables (gnuplot -e): dir; runs (space-separated CSV stems, default both runs); gimbal [deg];
# kinds (one word per slosh element: pendulum or spring; default the program's four elements).
# Writes dir/spatial_avum_{attitude,gimbal,bobs,energy}.png.
if (!exists("dir")) dir = "results/spatial_avum"
if (!exists("runs")) runs = "spatial_avum_open_loop spatial_avum_closed_loop spatial_avum_lqr"
if (!exists("gimbal")) gimbal = 5
if (!exists("kinds")) kinds = "pendulum pendulum spring spring"

set datafile separator ","
set datafile columnheaders
n_runs = words(runs)
n_el = words(kinds)
eval sprintf("set terminal pngcairo size %d,%d font 'sans,10' enhanced", 60 + 560 * n_runs, 460)
set grid
set key top right font ",8" samplen 2 spacing 0.9 opaque
set format y "%g"
set lmargin 11
deg = 180.0 / pi
title(r) = strstrt(r, "open_loop") ? "open loop (δ_p = δ_y = 0, M = 0)" : \
           strstrt(r, "closed_loop") ? sprintf("per-axis PD, roll-rate damping, |δ| <= %g deg", gimbal) : \
           strstrt(r, "_lqr") ? sprintf("LQR with the slosh states, |δ| <= %g deg", gimbal) : r
file(r) = sprintf("%s/%s.csv", dir, r)
case = "3-D AVUM-like burn (beyond the thesis)"
el_label(k) = sprintf("%d: %s %s", k, k <= 2 ? "fuel" : "oxidizer", \
                      word(kinds, k) eq "pendulum" ? "pendulum bob" : "spring mass")

# --- attitude: pitch and yaw on the left axis, roll on the right ---------------------------------
set output sprintf("%s/spatial_avum_attitude.png", dir)
set multiplot layout 1, n_runs title sprintf("attitude (z-y-x Euler angles), %s", case)
do for [i = 1:n_runs] {
  r = word(runs, i)
  set title title(r)
  set xlabel "t [s]"
  set ylabel "pitch θ, yaw ψ [deg]"
  set y2label "roll φ [deg]"
  set y2tics
  set ytics nomirror
  plot file(r) using "t":(column("pitch") * deg) with lines lw 1.5 title "pitch θ", \
       "" using "t":(column("yaw") * deg) with lines lw 1.5 title "yaw ψ", \
       "" using "t":(column("roll") * deg) axes x1y2 with lines lw 1 dt 2 title "roll φ (right axis)"
}
unset multiplot
unset y2tics
unset y2label
set ytics mirror

# --- gimbal angles -------------------------------------------------------------------------------
set output sprintf("%s/spatial_avum_gimbal.png", dir)
set multiplot layout 1, n_runs title sprintf("gimbal angles (limit %g deg per axis and in the cone), %s", gimbal, case)
do for [i = 1:n_runs] {
  r = word(runs, i)
  set title title(r)
  set xlabel "t [s]"
  set ylabel "gimbal angle [deg]"
  if (strstrt(r, "open_loop")) { set yrange [-1:1] } else { set yrange [*:*] }
  plot file(r) using "t":(column("delta_p") * deg) with lines lw 1.5 title "δ_p (pitch plane)", \
       "" using "t":(column("delta_y") * deg) with lines lw 1.5 title "δ_y (yaw plane)"
}
unset multiplot
set yrange [*:*]

# --- each slosh mass's lateral path over the first t_paths seconds, seen from aft ---------------
# (z up, +y to the left; sampled every 0.05 s there by spatial_avum), equal scales on both axes.
if (!exists("t_paths")) t_paths = 60
set output sprintf("%s/spatial_avum_bobs.png", dir)
set multiplot layout 1, n_runs title sprintf("slosh masses seen from aft, first %g s: bob from its hinge, spring mass from its rest point, %s", t_paths, case)
do for [i = 1:n_runs] {
  r = word(runs, i)
  lim = 0.0
  do for [k = 1:n_el] {
    do for [c in "y z"] {
      stats file(r) using (column("t") <= t_paths ? abs(column(sprintf("lat_%s_%d", c, k))) : NaN) nooutput
      lim = STATS_max > lim ? STATS_max : lim
    }
  }
  lim = lim > 0 ? 1.05e3 * lim : 1.0
  set title title(r)
  set xlabel "y [mm] (seen from aft: +y to the left)"
  set ylabel "z [mm]"
  set xrange [lim:-lim]
  set yrange [-lim:lim]
  set size square
  plot for [k = 1:n_el] file(r) using (column("t") <= t_paths ? column(sprintf("lat_y_%d", k)) * 1e3 : NaN):(column(sprintf("lat_z_%d", k)) * 1e3) \
       with lines lw 1 title el_label(k)
}
unset multiplot
set size nosquare
set xrange [*:*]
set yrange [*:*]

# --- energy balance --------------------------------------------------------------------------------
set output sprintf("%s/spatial_avum_energy.png", dir)
set multiplot layout 1, n_runs title sprintf("energy balance E(t) - E(0) - W(t) (integration error), %s", case)
do for [i = 1:n_runs] {
  r = word(runs, i)
  set title title(r)
  set xlabel "t [s]"
  set ylabel "residual [J]"
  set format y "%.1e"
  plot file(r) using "t":"energy_residual" with lines lw 1.5 notitle
}
unset multiplot
set output
