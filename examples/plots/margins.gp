# SPDX-License-Identifier: MIT
# Bode and Nichols plots of the loop transfers written by examples/tvc_margins.cpp.
#
# Usage: gnuplot -e "datadir='DIR'; outdir='OUT'; runs='case1 case2'" examples/plots/margins.gp
#   datadir  directory holding bode_<case>.csv (columns: 1 omega [rad/s], 2 Re L, 3 Im L,
#            4 |L| [dB], 5 unwrapped arg L [deg])
#   outdir   where bode_<case>.png and nichols_<case>.png are written (default datadir)
#   runs     the cases, space separated

if (!exists("datadir")) datadir = "."
if (!exists("outdir")) outdir = datadir
set datafile separator ","
set terminal pngcairo size 900,900 font ",10" noenhanced
set grid

do for [r in runs] {
  f = datadir."/bode_".r.".csv"
  set output outdir."/bode_".r.".png"
  set multiplot layout 2,1 title "Loop transfer L at the gimbal command: ".r." (no figure in the thesis)"
  set logscale x
  set format x "%g"
  set ylabel "|L| [dB]"
  unset xlabel
  set arrow 1 from graph 0, first 0 to graph 1, first 0 nohead dt 2 lc rgb "gray40"
  plot f using 1:4 skip 1 with lines lw 2 lc rgb "#1f77b4" title "|L|"
  unset arrow 1
  set ylabel "arg L [deg]"
  set xlabel "omega [rad/s]"
  set arrow 2 from graph 0, first -180 to graph 1, first -180 nohead dt 2 lc rgb "gray40"
  plot f using 1:5 skip 1 with lines lw 2 lc rgb "#d62728" title "arg L"
  unset arrow 2
  unset multiplot
  unset logscale x

  set output outdir."/nichols_".r.".png"
  set title "Nichols chart of L: ".r." (critical point: -180 deg, 0 dB; no figure in the thesis)"
  set xlabel "arg L [deg]"
  set ylabel "|L| [dB]"
  set object 1 circle at -180,0 size 4 fc rgb "black" fs solid
  plot f using 5:4 skip 1 with lines lw 2 lc rgb "#1f77b4" title "L(j omega)"
  unset object 1
  unset title
}
