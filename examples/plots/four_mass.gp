# SPDX-License-Identifier: MIT
# Four inner masses (thesis Table 3.2), Lyapunov control: theta, v_x, v_z, s_1..s_4, delta, M (figures 3.10-3.18).
# Usage: gnuplot -e "dir='results'" examples/plots/four_mass.gp   (after four_mass_lyapunov --out results)
# Writes dir/four_mass_lyapunov_<quantity>.png, thesis gains (ideal plant) and limited run side by side.
if (!exists("runs")) runs = "four_mass_lyapunov_thesis four_mass_lyapunov_limited"
case = "four inner masses (Table 3.2), Lyapunov control"
figure(q) = q eq "theta" ? "3.10" : q eq "v_x" ? "3.11" : q eq "v_z" ? "3.12" : q eq "s_1" ? "3.13" : \
            q eq "s_2" ? "3.14" : q eq "s_3" ? "3.15" : q eq "s_4" ? "3.16" : q eq "delta" ? "3.17" : \
            q eq "M" ? "3.18" : ""
prefix = "four_mass_lyapunov"
quantities = "theta v_x v_z s_1 s_2 s_3 s_4 delta M"
title(r) = strstrt(r, "_thesis") ? "thesis gains, ideal transformed-input plant (not flyable)" : \
           strstrt(r, "_limited") ? sprintf("limited tuning, physical plant, |δ| <= %g deg", gimbal) : \
           strstrt(r, "_none") ? "open loop (δ = 0, M = 0)" : r
logx(r) = strstrt(r, "_thesis") > 0
limited(r) = strstrt(r, "_limited") > 0
here = ARG0[1:strlen(ARG0) - strlen("four_mass.gp")]
load here."common.gp"
