# SPDX-License-Identifier: MIT
# Pendulum (Table 4.1), Lyapunov control of section 4.2.2: theta, v_x, v_z, psi_1, delta, M and V.
# Usage: gnuplot -e "dir='results'; bound=30" examples/plots/pendulum_lyapunov.gp   (after pendulum_lyapunov --out results)
# Writes dir/pendulum_lyapunov_<quantity>.png, ideal and limited (physical) runs side by side.
if (!exists("runs")) runs = "pendulum_lyapunov_thesis_ideal pendulum_lyapunov_thesis_limited"
if (!exists("bound")) bound = 30
case = "pendulum (Table 4.1), Lyapunov control of section 4.2.2"
# Figure 4.2 (v_x) follows both pendulum controllers; the thesis does not say which one it shows.
figure(q) = q eq "v_x" ? "4.2 (controller not stated)" : ""
prefix = "pendulum_lyapunov"
quantities = "theta v_x v_z psi_1 delta M V"
title(r) = strstrt(r, "_ideal") ? "thesis gains, ideal transformed-input plant" : \
           strstrt(r, "_limited") ? sprintf("thesis gains, physical plant, |δ| <= %g deg", gimbal) : \
           strstrt(r, "_none") ? "open loop (δ = 0, M = 0)" : r
logx(r) = 1  # the transients last about 30 s of the 660 s burn
xmin_log = 1e-2
limited(r) = strstrt(r, "_limited") > 0
here = ARG0[1:strlen(ARG0) - strlen("pendulum_lyapunov.gp")]
load here."common.gp"
