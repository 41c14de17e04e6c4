#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The Vega AVUM mass-spring Lyapunov cases from Python (sections 3.2.2-3.2.3), the core of
examples/two_mass_lyapunov.cpp (--case two_mass, Table 3.1) and examples/four_mass_lyapunov.cpp
(--case four_mass, Table 3.2): one script for both, as the two C++ programs are one
(examples/mass_spring_lyapunov.hpp) with another preset.

    PYTHONPATH=build/release/python python3 examples/python/mass_spring_lyapunov.py \\
        --case two_mass --controller all --out results/python_two_mass

Runs, as the C++ program's (file stem <case>_...):
  <case>_lyapunov_thesis   thesis gains (Table 3.3), corrected law, the ideal transformed-input
                           plant (slosh.simulate_commanded_acceleration);
  <case>_lyapunov_limited  our limited tuning (p1..M2 = 8e-7, 50, 500, 1.5e-3, 300) through
                           ExactInversion with the gimbal and moment limits (saturate), physical
                           plant;
  <case>_lyapunov_printed  the printed law (MassSpringLaw.PRINTED), ideal plant, stopped when
                           |theta| reaches 90 deg;
  <case>_none              open loop (--controller none or all).
Writes summary_<case>_lyapunov.csv (the C++ columns and number format) and each run's CSV.

--cpp PATH runs the C++ program (PATH: two_mass_lyapunov or four_mass_lyapunov) with the same
options into <out>/cpp and exits with status 1 unless every summary row equals the C++ row: the
ideal-plant runs (thesis, printed) to 1e-12 relative, every column and every sample of their CSV
(the module flies the same precompiled fixed-N closed loops: bit-identical); the physical-plant
runs (limited, none) to 100 (rtol |value| + atol), because the module's vehicles have a dynamic
number of modes and another AD Jacobian (reproduction_common.py says why). Nothing is skipped.
"""

import argparse
import math
import sys

import slosh

import reproduction_common as rc

CASES = {
    "two_mass": (slosh.presets.avum_two_mass, "Table 3.1"),
    "four_mass": (slosh.presets.avum_four_mass, "Table 3.2"),
}
LIMITED_GAINS = (8e-7, 50.0, 500.0, 1.5e-3, 300.0)  # examples/mass_spring_lyapunov.hpp
TUNINGS = ("thesis", "limited", "printed")


def runs(a, case):
    preset = CASES[case][0]()
    vehicle = slosh.make_vehicle(preset.parameters)
    thesis = slosh.thesis_mass_spring_gains()
    lim = slosh.MassSpringLyapunovGains(*(a.limited_gains or LIMITED_GAINS))
    limits = rc.limits_of(a)
    kw = rc.simulation_kwargs(a, 1.0)
    wants = set(a.tuning) if "all" not in a.tuning else set(TUNINGS)
    lyap = a.controller in ("lyapunov", "all")

    def check(fly):  # the physical-plant runs' check run (--cpp): 10x tighter tolerances
        return fly(rc.tighter(kw)) if a.cpp else None

    print(f"Vega AVUM, {vehicle.mode_count} inner masses ({preset.source})\n"
          f"  fuel mass {vehicle.fuel_mass:g} kg, a_x at rest "
          f"{vehicle.nominal_axial_acceleration:g} m/s^2, fuel first moment "
          f"{vehicle.fuel_first_moment_at_rest:g} kg m (errata E1)\n"
          f"  limited tuning: p1..M2 = "
          f"{', '.join(f'{g:g}' for g in (lim.p1, lim.p2, lim.p3, lim.M1, lim.M2))}"
          f"; limits |delta| <= {a.gimbal_limit:g} deg, |M| <= {a.moment_limit:g} N m; "
          f"t_end = {a.t_end:g} s")
    out = []
    if a.controller in ("none", "all"):
        def fly(k):
            return slosh.simulate(vehicle, slosh.FixedInputs(), preset.x0, a.t_end, **k)
        out.append(rc.Run(f"{case}_none", "physical", "open loop, delta = 0, M = 0", fly(kw),
                          "integration", "FixedInputs", check(fly)))
    if lyap and "thesis" in wants:
        law = slosh.MassSpringLyapunov(thesis, slosh.MassSpringLaw.CORRECTED)
        tr = slosh.simulate_commanded_acceleration(vehicle, law, preset.x0, a.t_end, **kw)
        out.append(rc.Run(f"{case}_lyapunov_thesis", "ideal",
                          "thesis gains, corrected law, ideal transformed-input plant (delta, M "
                          "computed, not limited)", tr, "exact"))
    if lyap and "limited" in wants:
        act = slosh.ExactInversion(vehicle,
                                   slosh.MassSpringLyapunov(lim, slosh.MassSpringLaw.CORRECTED),
                                   limits, slosh.OnLimit.SATURATE)
        def fly(k):
            return slosh.simulate(vehicle, act, preset.x0, a.t_end, **k)
        out.append(rc.Run(f"{case}_lyapunov_limited", "physical",
                          f"our tuning, corrected law, physical plant, |delta| <= "
                          f"{a.gimbal_limit:.4g} deg, |M| <= {a.moment_limit:.4g} N m (saturate)",
                          fly(kw), "integration", "ExactInversion", check(fly)))
    if lyap and "printed" in wants:
        law = slosh.MassSpringLyapunov(thesis, slosh.MassSpringLaw.PRINTED)
        tr = slosh.simulate_commanded_acceleration(
            vehicle, law, preset.x0, a.t_end, events=[lambda t, x: math.pi / 2 - abs(x[2])], **kw)
        out.append(rc.Run(f"{case}_lyapunov_printed", "ideal",
                          "thesis gains, law (3.43) as printed (u2 = 5 theta + 20 theta_dot), "
                          "ideal plant, stopped at |theta| = 90 deg", tr, "exact"))
    return vehicle, out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--case", choices=sorted(CASES), required=True)
    rc.add_common_options(ap, ["none", "lyapunov", "all"], "lyapunov", 0.5, "m",
                          "two_mass_lyapunov (four_mass_lyapunov)", "results/python_mass_spring")
    ap.add_argument("--tuning", type=lambda s: s.split(","), default=list(TUNINGS),
                    help="Lyapunov runs: thesis, limited, printed (comma separated) or all")
    ap.add_argument("--limited-gains", type=lambda s: [float(v) for v in s.split(",")],
                    help="p1,p2,p3,M1,M2 of the limited tuning (default: ours)")
    a = ap.parse_args()
    rc.check_common(ap, a)
    if any(t not in TUNINGS + ("all",) for t in a.tuning):
        ap.error(f"--tuning {','.join(a.tuning)}: each must be thesis, limited, printed or all")
    if a.limited_gains is not None and len(a.limited_gains) != 5:
        ap.error("--limited-gains needs 5 values p1,p2,p3,M1,M2")
    program = f"{a.case}_lyapunov"
    a.out.mkdir(parents=True, exist_ok=True)
    vehicle, done = runs(a, a.case)
    rows = [rc.summary_row(r, vehicle.mode_count, 1.0, a.slosh_bound, "m") for r in done]
    for r in done:
        rc.write_run_csv(a.out, r, a)
    rc.write_summary(a.out, program, rows)
    rc.print_summary(program, rows)
    print(f"wrote {a.out / f'summary_{program}.csv'} and {len(done)} run CSVs")
    if not a.cpp:
        return 0
    args = rc.common_cpp_args(a) + ["--tuning", ",".join(a.tuning)]
    if a.limited_gains:
        args += ["--limited-gains", ",".join(repr(g) for g in a.limited_gains)]
    return rc.Comparison().program(a.cpp, args, a.out / "cpp", program, done, rows, a, 1.0)


if __name__ == "__main__":
    sys.exit(main())
