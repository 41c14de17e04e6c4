# SPDX-License-Identifier: MIT
# Propellant depletion over the burn (issue #14, examples/depletion.cpp): each case's runs with the
# thesis's constant-mass assumption and with the propellant draining, on the same axes. There is
# no figure in the thesis for any of them (the thesis keeps the mass constant).
# Usage: gnuplot -e "dir='results'" examples/plots/depletion.gp   (after depletion --out results)
#   runs: space-separated run names (CSV stems in dir), grouped by their stem
#         depletion_<case>_<controller>: <stem>_constant, <stem>_depleting and, when listed,
#         <stem>_scheduled (default: the program's default runs);
#   list_headings: print every PNG's name and heading and plot nothing (ctest
#         example.plot_headings.depletion).
# Writes, for each stem, dir/<stem>_frequency.png (omega_n), <stem>_slosh_mass.png (m_n),
# <stem>_mass.png (liquid mass, axial acceleration, pitch inertia, mass centre) and
# <stem>_response.png (attitude, gimbal angle, first slosh coordinate).
if (!exists("dir")) dir = "results"
if (!exists("runs")) runs = "depletion_two_mass_lyapunov_constant depletion_two_mass_lyapunov_depleting " . \
                            "depletion_two_mass_lyapunov_scheduled depletion_pendulum_lqr_constant " . \
                            "depletion_pendulum_lqr_depleting"
if (!exists("gimbal")) gimbal = 5

set datafile separator ","
set datafile columnheaders
set grid
key_on = "set key below horizontal font ',8' samplen 3 spacing 0.9 noopaque"
key_in(pos) = sprintf("set key inside %s vertical font ',8' samplen 3 spacing 0.9 opaque", pos)
eval key_on
set format y "%g"
set lmargin 11
set offsets 0, 0, graph 0.05, graph 0.05

listed(r) = strstrt(" " . runs . " ", " " . r . " ") > 0
csv(r) = sprintf("%s/%s.csv", dir, r)
case_of(stem) = strstrt(stem, "two_mass") ? \
                  (strstrt(stem, "_none") ? "two inner masses (Table 3.1), open loop" : \
                   "two inner masses (Table 3.1), limited Lyapunov law") : \
                (strstrt(stem, "_none") ? "pendulum (Table 4.1), open loop" : \
                 "pendulum (Table 4.1), section 4.2.1 LQR")
heading(what, stem) = sprintf("%s, %s (no figure in the thesis)", what, case_of(stem))
# On a single narrow panel the heading takes two lines.
heading2(what, stem, one) = one ? sprintf("%s,\n%s (no figure in the thesis)", what, case_of(stem)) : heading(what, stem)
# The runs of a stem: constant (grey dashed), depleting (blue), scheduled (orange).
run_name(stem, k) = stem . (k == 1 ? "_constant" : k == 2 ? "_depleting" : "_scheduled")
run_title(k) = k == 1 ? "constant mass (thesis assumption)" : \
               k == 2 ? "depleting (q = F/(I_{sp} g_0)), same controller" : "depleting, input map follows the mass"
run_color(k) = k == 1 ? "#555555" : k == 2 ? "#1f4e9a" : "#f0a050"
run_width(k) = k == 1 ? 1.5 : k == 2 ? 1.5 : 4
run_dash(k) = k == 1 ? 2 : 1
K(j) = int(word(order, j))
is_slosh_mode(stem) = strstrt(stem, "pendulum") ? "psi_1" : "s_1"

do for [ri = 1:words(runs)] {
  r0 = word(runs, ri)
  n0 = strlen(r0)
  if (n0 <= 9 || r0[n0 - 8:n0] ne "_constant") { continue }
  stem = r0[1:n0 - 9]
  pendulum = strstrt(stem, "pendulum") > 0
  # Drawing order: the scheduled run (wide, light) under the depleting one.
  order = listed(stem . "_scheduled") ? "1 3 2" : "1 2"
  if (exists("list_headings")) {
    print sprintf("%s_frequency.png: %s", stem, heading("slosh frequencies ω_n against time", stem))
    print sprintf("%s_slosh_mass.png: %s", stem, heading("slosh masses m_n against time", stem))
    print sprintf("%s_mass.png: %s", stem, heading("liquid mass, axial acceleration, pitch inertia, mass centre", stem))
    print sprintf("%s_response.png: %s", stem, heading("attitude, gimbal angle and slosh with and without depletion", stem))
    continue
  }
  # Burn-out (or the end) of the depleting run: a dotted vertical line on every panel.
  stats csv(run_name(stem, 2)) using "t" nooutput
  t_dep = STATS_max
  modes = 1
  if (strstrt(system(sprintf("head -n 1 '%s'", csv(r0))), ",omega_2,") > 0) { modes = 2 }
  set xrange [0:*]
  set xlabel "time t [s]"
  set arrow 1 from t_dep, graph 0 to t_dep, graph 1 nohead dt 3 lc rgb "#1f4e9a"
  set label 1 sprintf("end of the depleting run, %.1f s", t_dep) at t_dep, graph 0.04 right offset -0.5, 0 font ",8" textcolor rgb "#1f4e9a"

  # --- slosh frequencies and masses: one panel per mode --------------------------------------
  do for [qi = 1:2] {
    q = qi == 1 ? "omega" : "m"
    set terminal pngcairo size (modes == 1 ? 720 : 60 + 520 * modes), 460 font "sans,10" enhanced
    set output sprintf("%s/%s_%s.png", dir, stem, qi == 1 ? "frequency" : "slosh_mass")
    set multiplot layout 1, modes title heading2(qi == 1 ? "slosh frequencies ω_n against time" : "slosh masses m_n against time", stem, modes == 1) noenhanced font ",11"
    do for [n = 1:modes] {
      c = sprintf("%s_%d", q, n)
      eval key_on
      set title sprintf(qi == 1 ? "mode %d: ω_%d = (a_x λ_%d)^{1/2}" : "mode %d: slosh mass m_%d", n, n, n)
      set ylabel qi == 1 ? sprintf("ω_%d [rad/s]", n) : sprintf("m_%d [kg]", n)
      plot for [j = 1:words(order)] csv(run_name(stem, K(j))) using "t":c with lines lw run_width(K(j)) dt run_dash(K(j)) lc rgb run_color(K(j)) title run_title(K(j))
    }
    unset multiplot
  }

  # --- mass properties: 2 x 2 panels ---------------------------------------------------------
  set terminal pngcairo size 1100, 800 font "sans,10" enhanced
  set output sprintf("%s/%s_mass.png", dir, stem)
  set multiplot layout 2, 2 title heading("liquid mass, axial acceleration, pitch inertia, mass centre", stem) noenhanced font ",11"
  do for [pi_ = 1:4] {
    c = pi_ == 1 ? "propellant_mass" : pi_ == 2 ? "a_x" : pi_ == 3 ? "pitch_inertia" : "mass_centre"
    # The first panel carries the legend, in headroom above the curves.
    if (pi_ == 1) { eval key_in("top right"); set offsets 0, 0, graph 0.35, graph 0.05 } else { unset key; set offsets 0, 0, graph 0.05, graph 0.05 }
    set title (pi_ == 1 ? "liquid mass m_F" : pi_ == 2 ? "axial acceleration a_x = F/(m + m_F)" : \
               pi_ == 3 ? "pitch inertia about the mass centre (slosh at rest)" : "mass centre (body x)")
    set ylabel (pi_ == 1 ? "m_F [kg]" : pi_ == 2 ? "a_x [m/s^2]" : pi_ == 3 ? "I [kg m^2]" : "x_{cm} [m]")
    plot for [j = 1:words(order)] csv(run_name(stem, K(j))) using "t":c with lines lw run_width(K(j)) dt run_dash(K(j)) lc rgb run_color(K(j)) title run_title(K(j))
  }
  unset multiplot

  # --- response: attitude, gimbal angle, first slosh coordinate ------------------------------
  set terminal pngcairo size 1100, 960 font "sans,10" enhanced
  set output sprintf("%s/%s_response.png", dir, stem)
  set multiplot layout 3, 1 title heading("attitude, gimbal angle and slosh with and without depletion", stem) noenhanced font ",11"
  s1 = is_slosh_mode(stem)
  if (pendulum) {
    # The LQR transients last about 30 s: logarithmic time (from 0.01 s) shows them and the burn.
    set logscale x
    set xrange [1e-2:*]
    set format x "10^{%T}"
    set xlabel "time t [s] (logarithmic)"
  }
  do for [pi_ = 1:3] {
    c = pi_ == 1 ? "theta" : pi_ == 2 ? "delta" : s1
    if (pi_ == 1) { eval key_in("top right"); set offsets 0, 0, graph 0.35, graph 0.05 } else { unset key; set offsets 0, 0, graph 0.05, graph 0.05 }
    sc = (pi_ == 3 && !pendulum) ? 1.0 : 180.0 / pi
    set title (pi_ == 1 ? "attitude θ" : pi_ == 2 ? sprintf("gimbal angle δ (limit ±%g deg)", gimbal) : \
               pendulum ? "pendulum angle ψ_1" : "slosh displacement s_1")
    set ylabel (pi_ == 1 ? "θ [deg]" : pi_ == 2 ? "δ [deg]" : pendulum ? "ψ_1 [deg]" : "s_1 [m]")
    plot for [j = 1:words(order)] csv(run_name(stem, K(j))) using "t":(column(c) * sc) with lines lw (K(j) == 3 ? 3 : 1.2) dt run_dash(K(j)) lc rgb run_color(K(j)) title run_title(K(j))
  }
  unset multiplot
  set offsets 0, 0, graph 0.05, graph 0.05
  unset arrow 1
  unset label 1
  unset logscale x
  set format x "%g"
}
