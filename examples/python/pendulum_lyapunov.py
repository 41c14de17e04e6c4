#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The pendulum Lyapunov case from Python (section 4.2.2, Tables 4.1 and 4.2), the core of
examples/pendulum_lyapunov.cpp: the thesis gains with V corrected by theta_dot^2/2 (errata C2),
on the ideal and on the physical plant.

    PYTHONPATH=build/release/python python3 examples/python/pendulum_lyapunov.py \\
        --controller all --out results/python_pendulum_lyapunov

Runs, as the C++ program's:
  pendulum_lyapunov_thesis_ideal    the ideal transformed-input plant
                                    (slosh.simulate_commanded_acceleration);
  pendulum_lyapunov_thesis_limited  the same law through ExactInversion with the gimbal and
                                    moment limits (saturate), physical plant;
  pendulum_none                     open loop (--controller none or all).
Prints the coefficients of the printed numeric law, writes summary_pendulum_lyapunov.csv (the
C++ columns and number format; slosh in degrees) and each run's CSV.

--cpp PATH runs pendulum_lyapunov (PATH: its executable) with the same options into <out>/cpp and
exits with status 1 unless every summary row equals the C++ row: the ideal-plant run to 1e-12
relative, every column and every sample of its CSV (the same precompiled fixed-N closed loop:
bit-identical); the physical-plant runs to 100 (rtol |value| + atol), because the module's
vehicles have a dynamic number of modes and another AD Jacobian (reproduction_common.py says
why). Nothing is skipped.
"""

import argparse
import sys

import slosh

import reproduction_common as rc

DEG = slosh.DEG
PLANTS = ("ideal", "limited")


def runs(a):
    preset = slosh.presets.pendulum_table_4_1()
    vehicle = slosh.make_vehicle(preset.parameters)
    g = slosh.thesis_pendulum_gains()
    law = slosh.PendulumLyapunov(vehicle, g)
    kw = rc.simulation_kwargs(a, DEG)
    print(f"=== Section 4.2.2: pendulum Lyapunov law, Table 4.2 gains q1 = {g.q1:g}, "
          f"q2 = {g.q2:g}, q3 = {g.q3:g}, T1 = {g.T1:g}, T2 = {g.T2:g} ===\n"
          f"  u1: T1 q3 m_f a/(I_f + m_f a^2) = {g.T1 * g.q3 * law.k:.5g}   printed 2.128\n"
          f"  u2: q3 m_f a a_x/(I_f + m_f a^2) = {g.q3 * law.k_ax:.5g}   printed 6.991e-3\n"
          f"  u2: q3 eps/(I_f + m_f a^2)       = {g.q3 * law.eps_over_J:.5g}   printed 2.0213e-5")
    wants = set(a.plant) if "all" not in a.plant else set(PLANTS)
    lyap = a.controller in ("lyapunov", "all")

    def check(fly):  # the physical-plant runs' check run (--cpp): 10x tighter tolerances
        return fly(rc.tighter(kw)) if a.cpp else None

    out = []
    if a.controller in ("none", "all"):
        def fly(k):
            return slosh.simulate(vehicle, slosh.FixedInputs(), preset.x0, a.t_end, **k)
        out.append(rc.Run("pendulum_none", "physical", "open loop, delta = 0, M = 0", fly(kw),
                          "integration", "FixedInputs", check(fly)))
    if lyap and "ideal" in wants:
        tr = slosh.simulate_commanded_acceleration(vehicle, law, preset.x0, a.t_end, **kw)
        out.append(rc.Run("pendulum_lyapunov_thesis_ideal", "ideal",
                          "thesis gains, corrected V, ideal transformed-input plant (delta, M "
                          "computed, not limited)", tr, "exact"))
    if lyap and "limited" in wants:
        act = slosh.ExactInversion(vehicle, law, rc.limits_of(a), slosh.OnLimit.SATURATE)
        def fly(k):
            return slosh.simulate(vehicle, act, preset.x0, a.t_end, **k)
        out.append(rc.Run("pendulum_lyapunov_thesis_limited", "physical",
                          f"thesis gains, corrected V, physical plant, |delta| <= "
                          f"{a.gimbal_limit:.4g} deg, |M| <= {a.moment_limit:.4g} N m (saturate)",
                          fly(kw), "integration", "ExactInversion", check(fly)))
    return vehicle, out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    rc.add_common_options(ap, ["none", "lyapunov", "all"], "lyapunov", 30.0, "deg",
                          "pendulum_lyapunov", "results/python_pendulum_lyapunov")
    ap.add_argument("--plant", type=lambda s: s.split(","), default=list(PLANTS),
                    help="Lyapunov runs: ideal, limited (comma separated) or all")
    a = ap.parse_args()
    rc.check_common(ap, a)
    if any(p not in PLANTS + ("all",) for p in a.plant):
        ap.error(f"--plant {','.join(a.plant)}: each must be ideal, limited or all")
    program = "pendulum_lyapunov"
    a.out.mkdir(parents=True, exist_ok=True)
    vehicle, done = runs(a)
    rows = [rc.summary_row(r, vehicle.mode_count, 1.0 / DEG, a.slosh_bound, "deg") for r in done]
    for r in done:
        rc.write_run_csv(a.out, r, a)
    rc.write_summary(a.out, program, rows)
    rc.print_summary(program, rows)
    print(f"wrote {a.out / f'summary_{program}.csv'} and {len(done)} run CSVs")
    if not a.cpp:
        return 0
    args = rc.common_cpp_args(a) + ["--plant", ",".join(a.plant)]
    return rc.Comparison().program(a.cpp, args, a.out / "cpp", program, done, rows, a, 1.0 / DEG)


if __name__ == "__main__":
    sys.exit(main())
