# SPDX-License-Identifier: MIT
# Two inner masses (thesis Table 3.1), Lyapunov control: theta, v_x, v_z, s_1, s_2, delta, M (figures 3.3-3.9) and V (cf. figure 3.2).
# Usage: gnuplot -e "dir='results'" examples/plots/two_mass.gp   (after two_mass_lyapunov --out results)
# Writes dir/two_mass_lyapunov_<quantity>.png, thesis gains (ideal plant) and limited run side by side.
if (!exists("runs")) runs = "two_mass_lyapunov_thesis two_mass_lyapunov_limited"
case = "two inner masses (Table 3.1), Lyapunov control"
figure(q) = q eq "theta" ? "3.3" : q eq "v_x" ? "3.4" : q eq "v_z" ? "3.5" : q eq "s_1" ? "3.6" : \
            q eq "s_2" ? "3.7" : q eq "delta" ? "3.8" : q eq "M" ? "3.9" : q eq "V" ? "3.2 (generic)" : ""
prefix = "two_mass_lyapunov"
quantities = "theta v_x v_z s_1 s_2 delta M V"
title(r) = strstrt(r, "_thesis") ? "thesis gains, ideal transformed-input plant (not flyable)" : \
           strstrt(r, "_limited") ? sprintf("limited tuning, physical plant, |δ| <= %g deg", gimbal) : \
           strstrt(r, "_none") ? "open loop (δ = 0, M = 0)" : r
logx(r) = strstrt(r, "_thesis") > 0
limited(r) = strstrt(r, "_limited") > 0
here = ARG0[1:strlen(ARG0) - strlen("two_mass.gp")]
load here."common.gp"
