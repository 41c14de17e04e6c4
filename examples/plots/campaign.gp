# SPDX-License-Identifier: MIT
# Monte Carlo dispersion campaign (slosh_campaign, include/slosh/campaign/output.hpp): histograms
# of the run metrics, percentile envelopes over time and the metrics against the most influential
# dispersed parameter. There is no figure in the thesis for any of them.
# Usage: gnuplot -e "dir='results/campaign_two_mass'; campaign='two_mass_lyapunov'; slosh_unit='m'" examples/plots/campaign.gp
#   (after slosh_campaign --out results/campaign_two_mass)
#   dir: the campaign's output directory, holding runs.csv, envelopes.csv, sensitivity.csv
#        (default "results");
#   campaign: the campaign's name, the PNG name prefix and, with the number of runs, the heading
#        (default: "scenario" of dir/summary.json, else "campaign");
#   slosh_unit: "m" (mass-spring modes) or "rad" (pendulums, plotted in deg); default "rad" when
#        the campaign's name contains "pendulum", else "m";
#   slosh_metric: "peak_slosh_ratio" or "peak_slosh" (default: the ratio when the runs had a
#        model-validity bound, i.e. a nonzero ratio, else the peak itself);
#   bound: slosh model-validity bound, m or deg (default: derived from runs.csv, peak_slosh /
#        peak_slosh_ratio); gimbal: gimbal limit [deg] (default 5), drawn when near the data;
#   bins: histogram bins over the data's range (default 20); xmin_log: left end of the
#        logarithmic time axis of the envelopes [s] (default 0.1, the first output time after 0);
#   list_headings: print every PNG's name and heading and plot nothing.
# Writes dir/<campaign>_hist_<metric>.png (peak_delta_deg, saturated_s, <slosh_metric>,
# theta_end_deg, v_z_end_mps, settle_theta_s), <campaign>_envelope_{theta,delta,slosh}.png and
# <campaign>_scatter_<metric>.png (<slosh_metric>, peak_delta_deg, theta_end_deg). A PNG whose
# data is missing (no such file, no run with a value, no dispersed parameter) is skipped with a
# note on stderr; a missing runs.csv is an error (exit status 1).
if (!exists("dir")) dir = "results"
if (!exists("gimbal")) gimbal = 5
if (!exists("bins")) bins = 20
if (!exists("xmin_log")) xmin_log = 0.1

runs_f = dir . "/runs.csv"
env_f = dir . "/envelopes.csv"
sens_f = dir . "/sensitivity.csv"
readable(f) = system(sprintf("test -r '%s' && echo 1 || echo 0", f)) eq "1"
have_runs = readable(runs_f)
if (!exists("campaign")) {
  campaign = readable(dir . "/summary.json") ? \
    system(sprintf("awk -F'\"' '$2 == \"scenario\" {print $4; exit}' '%s'", dir . "/summary.json")) : ""
  if (campaign eq "") { campaign = "campaign" }
}
if (!exists("slosh_unit")) slosh_unit = strstrt(campaign, "pendulum") ? "rad" : "m"
slosh_deg = slosh_unit eq "rad"
note(s) = sprintf("campaign.gp: %s", s)
# stats honours the axis ranges of the previous plot: clear them first.
free_ranges = "set xrange [*:*]; set yrange [*:*]; unset logscale x"

set datafile separator ","
set datafile columnheaders
# colidx(f, name): the (1-based) column of the CSV file f whose header is name, 0 if none.
colidx(f, name) = int(system(sprintf("awk -F, 'NR == 1 {for (i = 1; i <= NF; i++) if ($i == \"%s\") {print i; exit}; print 0; exit}' '%s'", name, f)))
count_status(s) = int(system(sprintf("awk -F, -v s=%s 'NR > 1 && $2 == s {n++} END {print n + 0}' '%s'", s, runs_f)))

# --- the runs: their number, statuses, the slosh bound ------------------------------------------
n_runs = -1  # unknown (list_headings without data)
completed_statuses = "ok infeasible_command model_validity_exceeded burn_out"
present = ""  # the completed statuses that occur, in that order
n_completed = 0
slosh_bound = NaN
if (have_runs) {
  n_runs = int(system(sprintf("awk 'END {print NR - 1}' '%s'", runs_f)))
  do for [s in completed_statuses] {
    c = count_status(s)
    eval sprintf("n_status_%s = %d", s, c)
    if (c > 0) { present = present . (present eq "" ? "" : " ") . s; n_completed = n_completed + c }
  }
  c_ps = colidx(runs_f, "peak_slosh")
  c_pr = colidx(runs_f, "peak_slosh_ratio")
  if (n_completed > 0 && c_ps > 0 && c_pr > 0) {
    eval free_ranges
    stats runs_f using ((valid(c_ps) && valid(c_pr) && column(c_pr) > 0) ? column(c_ps) / column(c_pr) : NaN) nooutput
    if (exists("STATS_records")) { if (STATS_records > 0) { slosh_bound = STATS_mean * (slosh_deg ? 180.0 / pi : 1.0) } }
  }
} else {
  if (!exists("list_headings")) { print note(sprintf("no %s (run slosh_campaign --out %s first)", runs_f, dir)); exit status 1 }
}
if (exists("bound")) slosh_bound = bound
n_failed = n_runs - n_completed
if (!exists("slosh_metric")) slosh_metric = (slosh_bound == slosh_bound || !have_runs) ? "peak_slosh_ratio" : "peak_slosh"

desc = campaign . (n_runs >= 0 ? sprintf(", %d runs", n_runs) : "")
heading(what) = sprintf("%s, %s (no figure in the thesis)", what, desc)
heading2(what) = sprintf("%s,\n%s (no figure in the thesis)", what, desc)
# The heading on one line when it fits a PNG w pixels wide, else on two.
heading_fit(what, w) = strlen(heading(what)) * 8 > w ? heading2(what) : heading(what)
png(kind, m) = sprintf("%s_%s_%s.png", campaign, kind, m)

# --- labels and scales per metric -----------------------------------------------------------------
sl_sym = slosh_deg ? "ψ_n" : "η_n"
sl_unit = slosh_deg ? "deg" : "m"
what(m) = m eq "peak_delta_deg" ? "peak gimbal angle" : \
          m eq "saturated_s" ? "time with the command limited" : \
          m eq "peak_slosh_ratio" ? "peak slosh over its model-validity bound" : \
          m eq "peak_slosh" ? "peak slosh amplitude" : \
          m eq "theta_end_deg" ? "final attitude" : \
          m eq "v_z_end_mps" ? "final transverse velocity" : \
          m eq "settle_theta_s" ? "attitude settling time" : m
label(m) = m eq "peak_delta_deg" ? "peak gimbal angle max |δ| [deg]" : \
           m eq "saturated_s" ? "time with the command changed by a limit [s]" : \
           m eq "peak_slosh_ratio" ? sprintf("peak slosh / bound: max_n |%s| / bound [-]", sl_sym) : \
           m eq "peak_slosh" ? sprintf("peak slosh max_n |%s| [%s]", sl_sym, sl_unit) : \
           m eq "theta_end_deg" ? "final attitude θ(t_{end}) [deg]" : \
           m eq "v_z_end_mps" ? "final transverse velocity v_z(t_{end}) [m/s]" : \
           m eq "settle_theta_s" ? "settling time of θ [s]" : m
scale(m) = (m eq "peak_slosh" && slosh_deg) ? 180.0 / pi : 1.0
# The limit drawn on a metric's axis (NaN: none).
limit(m) = m eq "peak_delta_deg" ? gimbal : m eq "peak_slosh_ratio" ? 1.0 : m eq "peak_slosh" ? slosh_bound : NaN
limit_title(m) = m eq "peak_delta_deg" ? "gimbal limit" : "slosh model-validity bound"
status_color(s) = s eq "ok" ? "#1f4e9a" : s eq "model_validity_exceeded" ? "#f0a050" : \
                  s eq "infeasible_command" ? "#c03030" : s eq "burn_out" ? "#40a040" : "#555555"
status_title(s) = s eq "ok" ? "ok" : s eq "model_validity_exceeded" ? "model validity exceeded" : \
                  s eq "infeasible_command" ? "infeasible command" : s eq "burn_out" ? "burn-out" : s
# Position of a status in the list of present statuses (0: not completed); increasing with the order.
rank(s) = strstrt(" " . present . " ", " " . s . " ")

hist_metrics = sprintf("peak_delta_deg saturated_s %s theta_end_deg v_z_end_mps settle_theta_s", slosh_metric)
scatter_metrics = sprintf("%s peak_delta_deg theta_end_deg", slosh_metric)
envelopes = "theta delta slosh"
env_what(q) = q eq "theta" ? "attitude θ" : q eq "delta" ? "gimbal angle δ" : \
              slosh_deg ? "pendulum angle amplitude (largest mode)" : "slosh amplitude (largest mode)"
env_label(q) = q eq "theta" ? "attitude θ [deg]" : q eq "delta" ? "gimbal angle δ [deg]" : \
               sprintf("max_n |%s| [%s]", sl_sym, sl_unit)
env_col(q) = q eq "slosh" ? "slosh" : q . "_deg"
env_scale(q) = (q eq "slosh" && slosh_deg) ? 180.0 / pi : 1.0

if (exists("list_headings")) {
  do for [m in hist_metrics] { print sprintf("%s: %s", png("hist", m), heading("histogram of the " . what(m))) }
  do for [q in envelopes] { print sprintf("%s: %s", png("envelope", q), heading("percentiles over the runs of the " . env_what(q))) }
  do for [m in scatter_metrics] { print sprintf("%s: %s", png("scatter", m), heading(what(m) . " against the most influential parameter")) }
  exit
}

set terminal pngcairo size 720, 460 font "sans,10" enhanced
set grid
set key top right font ",8" samplen 2 spacing 0.9 opaque
set format y "%g"
set format x "%g"
set lmargin 11

# --- histograms -----------------------------------------------------------------------------------
do for [m in hist_metrics] {
  ci = colidx(runs_f, m)
  if (ci == 0) { print note(sprintf("%s: no column %s, no %s", runs_f, m, png("hist", m))); continue }
  sc = scale(m)
  n_val = 0
  if (n_completed > 0) {
    eval free_ranges
    stats runs_f using (valid(ci) ? column(ci) * sc : NaN) nooutput
    if (exists("STATS_records")) { n_val = STATS_records; lo = STATS_min; hi = STATS_max }
  }
  if (n_val == 0) { print note(sprintf("no run with a value of %s, no %s", m, png("hist", m))); continue }
  w = (hi - lo) / bins
  one = ""
  if (w <= 0) { one = sprintf(", all %g", lo); w = (abs(lo) > 0 ? 0.02 * abs(lo) : 1e-3); lo = lo - 0.5 * w }  # a single value
  bin(x) = lo + w * ((floor((x - lo) / w) < bins - 1 ? floor((x - lo) / w) : bins - 1) + 0.5)
  lim = limit(m)
  amax = abs(lo) > abs(hi) ? abs(lo) : abs(hi)
  lim = (lim == lim && lim <= 3 * amax) ? lim : NaN
  xlo = lo - w
  xhi = (lim == lim && lim > hi) ? lim + w : hi + w
  set output sprintf("%s/%s", dir, png("hist", m))
  set multiplot layout 1, 1 title heading_fit("histogram of the " . what(m), 720) noenhanced font ",11"
  n_nan = n_completed - n_val
  set title sprintf("%d of %d completed runs with a value%s%s; %d runs failed (no metrics)", \
                    n_val, n_completed, one, \
                    n_nan > 0 ? sprintf(" (%d nan%s)", n_nan, m[1:6] eq "settle" ? ": not settled at the end" : "") : "", \
                    n_failed) noenhanced font ",9"
  set xlabel label(m)
  set ylabel "runs per bin"
  set xrange [xlo:xhi]
  set yrange [0:*]
  # The legend in headroom above the bars.
  set offsets 0, 0, graph 0.3, 0
  set key inside top right vertical invert font ",8" samplen 2 spacing 0.9 opaque
  set boxwidth 0.9 * w absolute
  set style fill solid 0.85 border lc rgb "gray30"
  if (lim == lim) {
    set arrow 1 from lim, graph 0 to lim, graph 1 nohead dt 2 lw 1.5 lc rgb "red" front
  }
  # Stacked by status: layer k counts the runs of the first k present statuses, drawn from the
  # top layer down, so that each colour shows the runs of one status.
  n_st = words(present)
  plot for [k = n_st:1:-1] runs_f \
         using (valid(ci) ? bin(column(ci) * sc) : bin(lo)):((valid(ci) && rank(strcol(2)) > 0 && rank(strcol(2)) <= rank(word(present, k))) ? 1 : 0) \
         smooth frequency with boxes lc rgb status_color(word(present, k)) \
         title sprintf("%s (%d)", status_title(word(present, k)), value(sprintf("n_status_%s", word(present, k)))), \
       NaN with lines dt 2 lw 1.5 lc rgb "red" title (lim == lim ? limit_title(m) : "")
  unset multiplot
  unset arrow 1
  set offsets 0, 0, 0, 0
}

# --- envelopes: percentile bands over time --------------------------------------------------------
set style fill solid 1.0 noborder
tpos(i) = column(i) > 0 ? column(i) : NaN
if (!readable(env_f)) {
  print note(sprintf("no %s (a campaign without envelopes), no envelope plots", env_f))
} else {
  do for [q in envelopes] {
    c = env_col(q)
    sc = env_scale(q)
    ci = colidx(env_f, c . "_p50")
    if (ci == 0) { print note(sprintf("%s: no column %s_p50, no %s", env_f, c, png("envelope", q))); continue }
    n_val = 0
    eval free_ranges
    stats env_f using (valid(ci) ? column(ci) * sc : NaN) nooutput
    if (exists("STATS_records")) { n_val = STATS_records }
    if (n_val == 0) { print note(sprintf("%s: no percentile of %s (no completed run), no %s", env_f, c, png("envelope", q))); continue }
    stats env_f using (column(c . "_p01") * sc):(column(c . "_p99") * sc) nooutput
    amax = abs(STATS_min_x) > abs(STATS_max_y) ? abs(STATS_min_x) : abs(STATS_max_y)  # x: p01, y: p99
    stats env_f using (column(c . "_count")) nooutput
    cmin = STATS_min
    cmax = STATS_max
    stats env_f using 1 nooutput
    t_end = STATS_max
    lim = (q eq "delta" && gimbal <= 3 * amax) ? gimbal : \
          (q eq "slosh" && slosh_bound == slosh_bound && slosh_bound <= 3 * amax) ? slosh_bound : NaN
    set terminal pngcairo size 900, 500 font "sans,10" enhanced
    set output sprintf("%s/%s", dir, png("envelope", q))
    set multiplot layout 1, 1 title heading_fit("percentiles over the runs of the " . env_what(q), 900) noenhanced font ",11"
    set title (cmin == cmax ? sprintf("percentiles over the %d completed runs at every time", cmax) : \
               sprintf("percentiles over the completed runs still running (%d to %d, right axis)", cmin, cmax)) font ",9"
    set logscale x
    set xrange [xmin_log / 1.6:t_end]  # the values at t = 0 a little inside the left edge
    set format x "10^{%T}"
    set xlabel "time t [s] (logarithmic)"
    set ylabel env_label(q)
    set yrange [*:*]
    set offsets 0, 0, graph 0.05, graph 0.05
    if (cmin != cmax) {
      set y2tics
      set y2range [0:cmax * 1.3]  # the count under the legend
      set y2label "runs"
      set ytics nomirror
    } else {
      unset y2tics
      unset y2label
      set y2range [0:1]  # fixed: the (absent) count curve must not autoscale an empty axis
      set ytics mirror
    }
    set key inside top right vertical noinvert font ",8" samplen 2 spacing 0.9 opaque
    # t = 0, which the logarithmic axis cannot show, is left out of the curves (tpos).
    plot env_f using (tpos(1)):(column(c . "_p01") * sc):(column(c . "_p99") * sc) with filledcurves lc rgb "#c6d4ec" title "1st to 99th percentile", \
         '' using (tpos(1)):(column(c . "_p05") * sc):(column(c . "_p95") * sc) with filledcurves lc rgb "#8aa6d6" title "5th to 95th percentile", \
         '' using (tpos(1)):(column(c . "_p50") * sc) with lines lw 1.5 lc rgb "#1f4e9a" title "median", \
         '' every ::0::0 using (xmin_log / 1.3):(column(c . "_p50") * sc):(column(c . "_p01") * sc):(column(c . "_p99") * sc) \
           with yerrorbars pt 7 ps 0.8 lc rgb "#1f4e9a" title "t = 0 (at the left edge): median, 1st to 99th", \
         lim with lines dt 2 lc rgb "red" title (lim == lim ? (q eq "delta" ? "gimbal limit" : "slosh model-validity bound") : ""), \
         (q eq "slosh" ? NaN : -lim) with lines dt 2 lc rgb "red" notitle, \
         '' using (tpos(1)):(cmin != cmax ? column(c . "_count") : NaN) axes x1y2 with steps lw 1 lc rgb "gray50" \
           title (cmin != cmax ? "completed runs still running (right axis)" : "")
    unset multiplot
    unset logscale x
    unset y2tics
    unset y2label
    set ytics mirror
    set format x "%g"
    set offsets 0, 0, 0, 0
  }
}

# --- scatter: a metric against its most influential dispersed parameter --------------------------
set terminal pngcairo size 720, 460 font "sans,10" enhanced
# The parameter with the largest finite |Spearman rho| for metric m in sensitivity.csv and its rho
# ("name rho"; "" when none). A quoted parameter name loses its quotes.
most_influential(m) = system(sprintf("awk -F, 'NR == 1 {for (i = 1; i <= NF; i++) if ($i == \"%s\") c = i; next} " . \
  "c > 0 && $c ~ /^[-+]?[0-9.]+([eE][-+]?[0-9]+)?$/ {a = ($c < 0) ? -$c : $c; if (best == \"\" || a > best) {best = a; p = $1; r = $c}} " . \
  "END {if (best != \"\") {gsub(/^\"|\"$/, \"\", p); print p, r}}' '%s'", m, sens_f))
if (!readable(sens_f)) {
  print note(sprintf("no %s, no scatter plots", sens_f))
} else {
  if (int(system(sprintf("awk 'END {print NR - 1}' '%s'", sens_f))) == 0) {
    print note("no dispersed parameter (sensitivity.csv has no row), no scatter plots")
  } else {
    do for [m in scatter_metrics] {
      ci = colidx(runs_f, m)
      r = most_influential(m)
      if (ci == 0 || r eq "") { print note(sprintf("no finite rank correlation for %s, no %s", m, png("scatter", m))); continue }
      p = word(r, 1)
      rho = real(word(r, 2))
      pi_ = colidx(runs_f, p)
      if (pi_ == 0) { print note(sprintf("%s: no column %s, no %s", runs_f, p, png("scatter", m))); continue }
      sc = scale(m)
      n_val = 0
      eval free_ranges
      stats runs_f using (valid(ci) ? column(ci) * sc : NaN) nooutput
      if (exists("STATS_records")) { n_val = STATS_records; amax = abs(STATS_min) > abs(STATS_max) ? abs(STATS_min) : abs(STATS_max) }
      if (n_val == 0) { print note(sprintf("no run with a value of %s, no %s", m, png("scatter", m))); continue }
      lim = limit(m)
      lim = (lim == lim && lim <= 3 * amax) ? lim : NaN
      set output sprintf("%s/%s", dir, png("scatter", m))
      set multiplot layout 1, 1 title heading_fit(what(m) . " against the most influential parameter", 720) noenhanced font ",11"
      set title sprintf("Spearman rank correlation ρ_s = %.2f (the largest |ρ_s| of the dispersed parameters)", rho) enhanced font ",9"
      set xlabel p noenhanced
      set ylabel label(m)
      set xrange [*:*]
      set yrange [*:*]
      set offsets graph 0.03, graph 0.03, graph 0.3, graph 0.05  # the legend in headroom above the points
      set y2range [0:1]
      unset y2tics
      set key inside top right vertical noinvert font ",8" samplen 2 spacing 0.9 opaque
      plot for [k = 1:words(present)] runs_f using (column(pi_)):((strcol(2) eq word(present, k) && valid(ci)) ? column(ci) * sc : NaN) \
             with points pt 7 ps 0.6 lc rgb status_color(word(present, k)) \
             title sprintf("%s (%d)", status_title(word(present, k)), value(sprintf("n_status_%s", word(present, k)))), \
           runs_f using (column(pi_)):(rank(strcol(2)) == 0 ? 0.02 : NaN) axes x1y2 with points pt 2 ps 0.8 lc rgb "gray40" \
             title (n_failed > 0 ? sprintf("no metrics: failed runs (%d), at the bottom", n_failed) : ""), \
           lim with lines dt 2 lc rgb "red" title (lim == lim ? limit_title(m) : "")
      unset multiplot
      set offsets 0, 0, 0, 0
    }
  }
}
