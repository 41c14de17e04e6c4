# Work-precision plot of the CSV written by work_precision (see docs/benchmarks.md).
# Usage: gnuplot -e "csv='work_precision.csv'; png='work_precision.png'; lsoda='lsoda.csv'" work_precision.gp
# Columns: case,impl,method,jacobian,rtol,atol,error,ms,steps,rhs,jac. `lsoda` (optional): the
# same columns from benchmarks/python/bench_lsoda.py --csv (scipy LSODA on the library's RHS).
if (!exists("csv")) csv = 'work_precision.csv'
if (!exists("png")) png = 'work_precision.png'
if (!exists("lsoda") || lsoda eq '') lsoda = csv  # no LSODA rows: its curve stays empty
set terminal pngcairo size 1500,1100 font "sans,11"
set output png
set datafile separator ','
set logscale xy
set format x "10^{%T}"
set format y "10^{%T}"
set grid
sel(c, i, m, j) = (strcol(1) eq c && strcol(2) eq i && strcol(3) eq m && strcol(4) eq j) ? 1 : 0
set multiplot layout 2,2 title "slosh work-precision: rtol 1e-4 .. 1e-10, atol = 1e-2 rtol; error at t = 660 s against an rtol 1e-12 reference; wall time = best of the repeats (LSODA: median)"

set title "two-mass Lyapunov burn, ideal mode (stiff): error vs time (LSODA: rtol 1e-4 .. 1e-10 in 10^{1/4} steps)"
set xlabel "normwise relative error of the state at t = 660 s"
set ylabel "wall time per 660 s burn [ms]"
set key bottom left font ",9"
plot csv skip 1 using (sel("two_mass","library","bdf","ad") ? $7 : NaN):8 with linespoints lw 3 pt 7 lc 1 title "library defaults (BDF, AD Jacobian)", \
     csv skip 1 using (sel("two_mass","baseline","bdf","dq") ? $7 : NaN):8 with linespoints lw 3 pt 4 lc 3 dt 2 title "plain SUNDIALS (BDF, DQ Jacobian)", \
     lsoda skip 1 using (sel("two_mass","lsoda","lsoda","ad") && $5 > 0.99e-10 ? $7 : NaN):8 with linespoints lw 2 pt 3 lc rgb "black" title "scipy LSODA on the library's RHS and AD Jacobian", \
     csv skip 1 using (sel("two_mass","library_slosh_atol","bdf","ad") ? $7 : NaN):8 with linespoints lw 1 pt 13 lc rgb "#7570b3" title "library, slosh atol = rtol", \
     csv skip 1 using (sel("two_mass","library_slosh_atol_stald","bdf","ad") ? $7 : NaN):8 with linespoints lw 1 pt 12 lc rgb "#d95f02" title "library, slosh atol = rtol, stability-limit detection"

set title "two-mass burn: cost at equal tolerances"
set xlabel "rtol"
set ylabel "wall time per 660 s burn [ms]"
set key top right font ",9"
plot csv skip 1 using (sel("two_mass","library","bdf","ad") ? $5 : NaN):8 with linespoints lw 2 pt 7 lc 1 title "library BDF, AD", \
     csv skip 1 using (sel("two_mass","library","bdf","dq") ? $5 : NaN):8 with linespoints lw 2 pt 5 lc 2 title "library BDF, DQ", \
     csv skip 1 using (sel("two_mass","baseline","bdf","dq") ? $5 : NaN):8 with linespoints lw 2 pt 4 lc 3 dt 2 title "plain SUNDIALS BDF, DQ", \
     csv skip 1 using (sel("two_mass","library","adams","ad") ? $5 : NaN):8 with linespoints lw 2 pt 9 lc 4 title "library Adams, AD", \
     csv skip 1 using (sel("two_mass","library","adams","dq") ? $5 : NaN):8 with linespoints lw 2 pt 11 lc 6 title "library Adams, DQ", \
     csv skip 1 using (sel("two_mass","baseline","adams","dq") ? $5 : NaN):8 with linespoints lw 2 pt 10 lc 7 dt 2 title "plain SUNDIALS Adams, DQ"

set title "pendulum LQR burn, physical plant (section 4.2.1): error vs time"
set xlabel "normwise relative error of the state at t = 660 s"
set ylabel "wall time per 660 s burn [ms]"
set key top right font ",9"
plot csv skip 1 using (sel("pendulum_lqr","library","bdf","ad") ? $7 : NaN):8 with linespoints lw 3 pt 7 lc 1 title "library defaults (BDF, AD)", \
     csv skip 1 using (sel("pendulum_lqr","library_slosh_atol","bdf","ad") ? $7 : NaN):8 with linespoints lw 1 pt 13 lc rgb "#7570b3" title "library, slosh atol = rtol", \
     csv skip 1 using (sel("pendulum_lqr","library_slosh_atol_stald","bdf","ad") ? $7 : NaN):8 with linespoints lw 1 pt 12 lc rgb "#d95f02" title "library, slosh atol = rtol + stability-limit detection", \
     csv skip 1 using (sel("pendulum_lqr","library","bdf","dq") ? $7 : NaN):8 with linespoints lw 2 pt 5 lc 2 title "library BDF, DQ", \
     csv skip 1 using (sel("pendulum_lqr","library","adams","ad") ? $7 : NaN):8 with linespoints lw 2 pt 9 lc 4 title "library Adams, AD", \
     csv skip 1 using (sel("pendulum_lqr","library","adams","dq") ? $7 : NaN):8 with linespoints lw 2 pt 11 lc 6 title "library Adams, DQ"

set title "error reached vs rtol requested"
set xlabel "rtol"
set ylabel "normwise relative error at t = 660 s"
set key top left font ",9"
plot csv skip 1 using (sel("two_mass","library","bdf","ad") ? $5 : NaN):7 with linespoints lw 2 pt 7 lc 1 title "two-mass library BDF, AD", \
     csv skip 1 using (sel("two_mass","baseline","bdf","dq") ? $5 : NaN):7 with linespoints lw 2 pt 4 lc 3 dt 2 title "two-mass plain SUNDIALS BDF, DQ", \
     csv skip 1 using (sel("pendulum_lqr","library","bdf","ad") ? $5 : NaN):7 with linespoints lw 2 pt 6 lc 8 title "pendulum library BDF, AD", \
     csv skip 1 using (sel("pendulum_lqr","library","adams","ad") ? $5 : NaN):7 with linespoints lw 2 pt 8 lc 4 title "pendulum library Adams, AD", \
     x with lines lc rgb "gray" dt 3 title "error = rtol"
unset multiplot
