# SPDX-License-Identifier: MIT
# Shared part of the reproduction plots: style, axis labels and units per CSV column, one PNG per quantity.
#
# Loaded by the case scripts (two_mass.gp, four_mass.gp, mass_spring_lqr.gp, pendulum_lqr.gp,
# pendulum_lyapunov.gp), which set before loading it:
#   runs        space-separated run names (the CSV stems in dir), one panel each, side by side
#   prefix      PNG name prefix: dir/<prefix>_<quantity>.png
#   quantities  space-separated CSV columns to plot against t (V, the Lyapunov function, on a log axis)
#   title(r)    panel title of run r;  logx(r) 1 for a logarithmic time axis;  limited(r) 1 when
#               the run has actuator limits (drawn as dashed lines on delta and M)
#   case        the case, for the PNG's heading (e.g. "two inner masses (Table 3.1), Lyapunov")
#   figure(q)   the thesis figure the PNG of quantity q reproduces, e.g. "3.3" ("" when the thesis
#               has none); the heading names it: "Thesis figure 3.3: attitude θ [deg], <case>"
# and may receive from the command line (gnuplot -e "..."):
#   dir (default "results"), gimbal [deg] (default 5), moment [N m] (default 300),
#   bound: slosh model-validity bound, m or deg (default 0.5), drawn on the slosh panels;
#   list_headings: when defined, print every PNG's name and heading and plot nothing (the test
#   example.plot_headings checks that each names its thesis figure);
#   xmin_log: left end of a logarithmic time axis [s] (default 1e-7, the first output time;
#   the value at t = 0, which a logarithmic axis cannot show, is the marker at its left edge).
# Columns are SI (angles in rad); angles are plotted in degrees.

if (!exists("dir")) dir = "results"
if (!exists("gimbal")) gimbal = 5
if (!exists("moment")) moment = 300
if (!exists("bound")) bound = 0.5
if (!exists("xmin_log")) xmin_log = 1e-7

set datafile separator ","
set datafile columnheaders
n_runs = words(runs)
eval sprintf("set terminal pngcairo size %d,%d font 'sans,10' enhanced", 60 + 520 * n_runs, n_runs == 1 ? 430 : 410)
set grid
set key top right font ",8" samplen 2 spacing 0.9 opaque
set format y "%g"
set lmargin 11
set offsets 0, 0, graph 0.05, graph 0.05

is_angle(q) = (q eq "theta" || q eq "theta_dot" || q eq "delta" || q eq "delta_cmd" || q[1:3] eq "psi")
scale(q) = is_angle(q) ? 180.0 / pi : 1.0
is_slosh(q) = (q[1:2] eq "s_" && strstrt(q, "dot") == 0) || (q[1:4] eq "psi_" && strstrt(q, "dot") == 0)
label(q) = q eq "theta" ? "attitude θ [deg]" : \
           q eq "theta_dot" ? "pitch rate dθ/dt [deg/s]" : \
           q eq "v_x" ? "axial velocity v_x [m/s]" : \
           q eq "v_z" ? "transverse velocity v_z [m/s]" : \
           q eq "delta" ? "gimbal angle δ [deg]" : \
           q eq "M" ? "pitching moment M [N m]" : \
           q eq "V" ? "Lyapunov function V (log scale)" : \
           q[1:4] eq "psi_" ? sprintf("pendulum angle ψ_%s [deg]", q[5:5]) : \
           q[1:2] eq "s_" ? sprintf("slosh displacement s_%s [m]", q[3:3]) : q

# has_column(f, q): does the CSV header of file f name column q?
has_column(f, q) = strstrt(",".system(sprintf("head -n 1 '%s'", f)).",", ",".q.",") > 0

# The PNG's heading: the thesis figure it reproduces (figure(q) of the case script), the quantity
# and the case; sep joins the quantity and the case (a line break over a single narrow panel).
heading(q, fig, sep) = (fig eq "") ? sprintf("%s%s%s (no figure in the thesis)", label(q), sep, case) : \
                       sprintf("Thesis figure %s: %s%s%s", fig, label(q), sep, case)

do for [qi = 1:words(quantities)] {
  q = word(quantities, qi)
  fig = figure(q)
  if (exists("list_headings")) { print sprintf("%s_%s.png: %s", prefix, q, heading(q, fig, ", ")); continue }
  heading = heading(q, fig, n_runs == 1 ? "\n" : ", ")  # a single panel is too narrow for one line
  set output sprintf("%s/%s_%s.png", dir, prefix, q)
  set multiplot layout 1, n_runs title heading noenhanced font ",11"
  do for [i = 1:n_runs] {
    r = word(runs, i)
    f = sprintf("%s/%s.csv", dir, r)
    set title title(r) noenhanced
    if (logx(r)) {
      set logscale x
      set xrange [xmin_log:*]
      set format x "10^{%T}"
      set xlabel "time t [s] (logarithmic)"
    } else {
      unset logscale x
      set xrange [0:*]
      set format x "%g"
      set xlabel "time t [s]"
    }
    set ylabel label(q)
    if (!has_column(f, q)) {
      # e.g. V of an open-loop run: an empty panel that says so
      set label 10 sprintf("no column %s in this run", q) at graph 0.5, graph 0.5 center noenhanced
      set yrange [0:1]
      unset logscale y
      set format y "%g"
      plot 2 notitle
      unset label 10
      continue
    }
    if (q eq "V") { set logscale y; set format y "10^{%T}"; set yrange [1e-12:*] } else { unset logscale y; set format y "%g"; set yrange [*:*] }
    # Limits (red dashed: actuator limit of a limited run; grey dotted: slosh model-validity bound),
    # drawn when they are within a factor 3 of the data so that they never squash the curve.
    stats f using (column(q) * scale(q)) nooutput
    amax = (abs(STATS_min) > abs(STATS_max)) ? abs(STATS_min) : abs(STATS_max)
    if (amax == 0 && q ne "V") { set yrange [-1:1] }  # a quantity that stays zero (open-loop delta, M)
    lim = (limited(r) && q eq "delta") ? gimbal : \
          (limited(r) && q eq "M" && moment <= 3 * amax) ? moment : NaN
    blim = (is_slosh(q) && bound <= 3 * amax) ? bound : NaN
    # Legend: the limit and bound lines only when drawn (a NaN differs from itself).
    plot f using "t":(column(q) * scale(q)) with lines lw 1.5 lc rgb "#1f4e9a" notitle, \
         f every ::0::0 using (logx(r) ? xmin_log : 0):(column(q) * scale(q)) \
           with points pt 7 ps 0.8 lc rgb "#1f4e9a" title (logx(r) ? "value at t = 0" : ""), \
         lim with lines dt 2 lc rgb "red" title (lim == lim ? "actuator limit" : ""), \
         -lim with lines dt 2 lc rgb "red" notitle, \
         blim with lines dt 3 lc rgb "gray30" title (blim == blim ? "slosh model-validity bound" : ""), \
         -blim with lines dt 3 lc rgb "gray30" notitle
  }
  unset multiplot
}
