# SPDX-License-Identifier: MIT
# Pendulum (Table 4.1), LQR of section 4.2.1: theta, v_x, v_z, psi_1, delta, M (figure 4.2 is v_x).
# Usage: gnuplot -e "dir='results'; bound=30" examples/plots/pendulum_lqr.gp   (after pendulum_lqr --out results)
# Writes dir/pendulum_lqr_<quantity>.png.
if (!exists("runs")) runs = "pendulum_lqr_thesis"
if (!exists("bound")) bound = 30
case = "pendulum (Table 4.1), LQR of section 4.2.1"
# Figure 4.2 (v_x) follows both pendulum controllers; the thesis does not say which one it shows.
figure(q) = q eq "v_x" ? "4.2 (controller not stated)" : ""
prefix = "pendulum_lqr"
quantities = "theta v_x v_z psi_1 delta M"
title(r) = strstrt(r, "_lqr_thesis") ? sprintf("thesis LQR (Q = I, R = diag(10, 0.01)), |δ| <= %g deg", gimbal) : \
           strstrt(r, "_none") ? "open loop (δ = 0, M = 0)" : r
logx(r) = 1  # the transients last about 30 s of the 660 s burn
xmin_log = 1e-2
limited(r) = strstrt(r, "_none") == 0
here = ARG0[1:strlen(ARG0) - strlen("pendulum_lqr.gp")]
load here."common.gp"
