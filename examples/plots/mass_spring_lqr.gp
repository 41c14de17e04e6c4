# SPDX-License-Identifier: MIT
# Two inner masses (Table 3.1), our LQR design: theta, v_x, v_z, s_1, s_2, delta, M (the thesis has no LQR figures).
# Usage: gnuplot -e "dir='results'" examples/plots/mass_spring_lqr.gp   (after mass_spring_lqr --out results)
# Writes dir/two_mass_lqr_ours_<quantity>.png; with the limited Lyapunov run beside it when given in runs.
if (!exists("runs")) runs = "two_mass_lqr_ours"
case = "two inner masses (Table 3.1), our LQR design"
figure(q) = ""  # the thesis has no LQR figures for the mass-spring model
prefix = "two_mass_lqr_ours"
quantities = "theta v_x v_z s_1 s_2 delta M"
title(r) = strstrt(r, "_lqr_ours") ? sprintf("our LQR, physical plant, |δ| <= %g deg", gimbal) : \
           strstrt(r, "_lyapunov_limited") ? sprintf("limited Lyapunov tuning, |δ| <= %g deg", gimbal) : \
           strstrt(r, "_none") ? "open loop (δ = 0, M = 0)" : r
logx(r) = 0
limited(r) = strstrt(r, "_none") == 0
here = ARG0[1:strlen(ARG0) - strlen("mass_spring_lqr.gp")]
load here."common.gp"
