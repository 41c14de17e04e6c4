#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Propellant depletion over the burn from Python, the core of examples/depletion.cpp
(docs/reproduction.md, "Propellant depletion"): the Vega AVUM two-mass case (Table 3.1) and the
pendulum case (Table 4.1), each with an upright flat-bottomed cylindrical tank whose first mode
matches the table at t = 0, flown with the thesis's constant-mass assumption (the same tank, no
flow) and with the propellant draining at q = F / (I_sp g0) until burn-out.

    PYTHONPATH=build/release/python python3 examples/python/depletion.py --out results/python_depletion

The tanks are derived as the C++ program derives them (its header comment): two-mass, h/R from
the slosh-mass fraction, R from omega_1 at a = F/(m + m_F), rho from the load, mode 1 placed at
L_1; pendulum, l_1 = 1/lambda_1 and m_1 matched at h/R = 1, the tank's fixed part carved out of
the table's rigid body. Both: length 2 |x_bottom|, damping ratios from the table at t = 0,
I_sp 315 s, residual 2 % of the load, jet damping on. The plants are
slosh.tanks.DepletingVehicle (every mode of the table: 2 springs, 1 pendulum), the policies
flown through slosh.tanks.OnDepletingVehicle:
  depletion_two_mass_lyapunov_{constant,depleting}  the limited corrected Lyapunov law through
      ExactInversion on the tank's vehicle at t = 0 (5 deg, 300 N m, saturate);
  depletion_pendulum_lqr_{constant,depleting}  the section 4.2.1 LQR designed on the Table 4.1
      vehicle, behind the same limits.
Every run stops when |theta| reaches 90 deg; the depleting runs end at burn-out. Writes
summary_depletion.csv (the C++ columns) and depletion_results.csv (the tank and burn keys).

The C++ program's third two-mass run (_scheduled: the input map on the vehicle at the current
liquid mass) is a policy class of that program (ScheduledActuated); in Python it would be a
callable, `lambda t, x: ExactInversion(plant.vehicle_at(x[-1]), law, limits)(t, x[:-1])`, at
the cost of a Python call per evaluation; it is not flown here (--no-scheduled for the C++ run).

--cpp PATH runs the C++ program (PATH: its executable) with the same options into <out>/cpp and
exits with status 1 unless every tank and budget key equals the C++ one to 1e-12 relative and
every summary row agrees to the integrator's accuracy (the module's vehicles have a dynamic
number of modes and another AD Jacobian: reproduction_common.py says why).
"""

import argparse
import math
import sys

import numpy as np

import slosh

import reproduction_common as rc

tanks = slosh.tanks
LIMITED_GAINS = (8e-7, 50.0, 500.0, 1.5e-3, 300.0)  # examples/mass_spring_lyapunov.hpp
TABLE_SAMPLES = 257  # depletion.cpp's kTableSamples


def bisect(f, lo, hi):
    """depletion.cpp's bisect(): the root of a monotonic f on [lo, hi] (the same steps)."""
    flo = f(lo)
    if not flo * f(hi) < 0.0:
        raise RuntimeError("bisect: no sign change")
    for _ in range(200):
        if not hi - lo > 4e-16 * abs(hi):
            break
        mid = 0.5 * (lo + hi)
        if (f(mid) < 0.0) == (flo < 0.0):
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


XI = float(tanks.bessel_j1_prime_zeros(1)[0])


def z1_of(R, h):
    """Height of the first slosh mass above the bottom of a cylinder R filled to h."""
    return h - 2.0 * R / XI * math.tanh(0.5 * XI * h / R)


def budget(F, isp, m_F0, residual):
    q = F / (isp * tanks.STANDARD_GRAVITY)
    return q, (m_F0 - residual) / q


def plants(a, body, element, R, L, h, h_over_r, rho, x_bottom, m_F0, residual, zeta):
    """The tank's table (one mode per element of the case) and its two plants, no flow and the
    engine's flow; the tank's keys."""
    modes = 2 if element == "mass_spring" else 1
    table = tanks.PropellantTable.cylinder(R, L, rho, modes, 0.5 * residual, m_F0, TABLE_SAMPLES)
    options = tanks.DepletionOptions(residual_mass=residual, jet_damping=True, zeta=zeta)
    constant = tanks.DepletingVehicle(body, table, tanks.PropellantFlow.constant(0.0), x_bottom,
                                      options, element=element)
    depleting = tanks.DepletingVehicle(body, table, tanks.PropellantFlow.engine(body.F, a.isp),
                                       x_bottom, options, element=element)
    keys = dict(radius_m=R, length_m=L, fill_height_m=h, h_over_R=h_over_r, density_kg_m3=rho,
                x_bottom_m=x_bottom, m_F0_kg=m_F0, residual_kg=residual)
    return constant, depleting, m_F0, residual, body.F, keys


def two_mass_case(a):
    """The tank of Table 3.1 and the two plants (depletion.cpp's setup_two_mass)."""
    preset = slosh.presets.avum_two_mass()
    P = preset.parameters
    body, t1 = P.body, P.modes[0]
    m_F0 = P.fixed.m0 + P.modes[0].m + P.modes[1].m
    a0 = body.F / (body.m + m_F0)
    fraction = t1.m / m_F0
    h_over_r = bisect(lambda r: 2.0 * math.tanh(XI * r) / (XI * (XI * XI - 1.0) * r) - fraction,
                      1e-3, 50.0)
    lambda1 = t1.k / t1.m / a0
    R = XI * math.tanh(XI * h_over_r) / lambda1
    h = h_over_r * R
    rho = m_F0 / (math.pi * R * R * h)
    x_bottom = t1.L - z1_of(R, h)
    L = -2.0 * x_bottom
    residual = a.residual_fraction * m_F0
    zeta = [md.c / (2.0 * math.sqrt(md.k * md.m)) for md in P.modes]
    return (preset, *plants(a, body, "mass_spring", R, L, h, h_over_r, rho, x_bottom, m_F0,
                            residual, zeta))


def pendulum_case(a):
    """The tank of Table 4.1 at h/R = 1 and the two plants (depletion.cpp's setup_pendulum)."""
    preset = slosh.presets.pendulum_table_4_1()
    P = preset.parameters
    tb, p1 = P.body, P.pendulums[0]
    h_over_r = 1.0
    lambda1 = 1.0 / p1.a
    th = math.tanh(XI * h_over_r)
    R = XI * th / lambda1
    h = h_over_r * R
    rho = p1.m * XI * (XI * XI - 1.0) / (2.0 * math.pi * R**3 * th)
    m_F0 = rho * math.pi * R * R * h
    x_bottom = p1.b - p1.a - z1_of(R, h)
    L = -2.0 * x_bottom
    residual = a.residual_fraction * m_F0
    e0 = tanks.cylinder_model(R, h, 1.0, rho, 1)
    m0, x0f, i0 = e0.fixed.mass, x_bottom + e0.fixed.position, e0.fixed.inertia
    dry_m = tb.m - m0
    xd = (tb.m * (-tb.h1) - m0 * x0f) / dry_m
    dry = slosh.RigidBody(m=dry_m,
                          I=tb.I - i0 - m0 * (x0f + tb.h1) ** 2 - dry_m * (xd + tb.h1) ** 2,
                          F=tb.F, h1=-xd, h2=tb.h1 + tb.h2 + xd)
    omega1 = math.sqrt(tb.F / (tb.m + p1.m) * lambda1)
    zeta = [p1.epsilon / (2.0 * p1.m * omega1 * p1.a * p1.a)]
    return (preset, *plants(a, dry, "pendulum", R, L, h, h_over_r, rho, x_bottom, m_F0, residual,
                            zeta))


def fly(a, stem, description, constant, depleting, policy, x0, m_F0, slosh_bound, kw):
    """The constant-mass and the depleting run of one case (depletion.cpp's fly())."""
    def attitude(t, x):  # |theta| = 90 deg: attitude lost, the run stops
        return math.pi / 2 - abs(x[2])

    out = []
    for plant, sfx, events, what in ((constant, "_constant", [attitude],
                                      "; constant mass (the tank at t = 0, no flow)"),
                                     (depleting, "_depleting", [depleting.burnout_event(), attitude],
                                      "; depleting, " + depleting.flow.description)):
        on = tanks.OnDepletingVehicle(plant, policy)
        xs = plant.initial_state(x0, m_F0)

        def run(k, plant=plant, on=on, xs=xs, events=events):
            return slosh.simulate(plant, on, xs, a.t_end, events=events,
                                  **dict(k, slosh_bound=slosh_bound))

        tr = run(kw)
        out.append(rc.Run(stem + sfx, "physical", description + what, tr, "integration",
                          type(policy).__name__, run(rc.tighter(kw)) if a.cpp else None))
        if plant is depleting:
            s = tanks.depletion_status(depleting, tr)
            print(f"{stem + sfx}: burn-out " + (f"at t = {s.burnout_time:.10g} s, m_F = "
                                                f"{s.final_mass:.6g} kg" if s.burned_out
                                                else f"not reached (t = {s.final_time:.5g} s)"))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    rc.add_common_options(ap, ["case"], "case", 0.5, "m", "depletion", "results/python_depletion")
    ap.add_argument("--isp", type=float, default=315.0, help="specific impulse I_sp [s]")
    ap.add_argument("--residual-fraction", type=float, default=0.02,
                    help="unusable residual (the burn-out mass) over the initial load")
    ap.add_argument("--pendulum-slosh-bound", type=float, default=30.0,
                    help="model-validity bound on the pendulum angle [deg]")
    a = ap.parse_args()
    rc.check_common(ap, a)
    if not 0.0 < a.isp <= 1e4 or not 1e-3 <= a.residual_fraction <= 0.5:
        ap.error("--isp must be in (0, 1e4] s and --residual-fraction in [1e-3, 0.5]")
    a.out.mkdir(parents=True, exist_ok=True)
    kw = rc.simulation_kwargs(a, 1.0)
    limits = rc.limits_of(a)
    runs, kv, rows = [], [], []

    preset, constant, depleting, m_F0, residual, F, keys = two_mass_case(a)
    v0 = constant.vehicle_at(m_F0)
    law = slosh.MassSpringLyapunov(slosh.MassSpringLyapunovGains(*LIMITED_GAINS),
                                   slosh.MassSpringLaw.CORRECTED)
    act = slosh.ExactInversion(v0, law, limits, slosh.OnLimit.SATURATE)
    print(f"two-mass tank: R = {keys['radius_m']:.7g} m, h = {keys['fill_height_m']:.7g} m, "
          f"rho = {keys['density_kg_m3']:.6g} kg/m^3, m_F0 = {m_F0:.7g} kg, residual "
          f"{residual:.5g} kg; omega_1 at t = 0: {math.sqrt(v0.modes[0].k / v0.modes[0].m):.6g} "
          f"rad/s (Table 3.1: {math.sqrt(preset.parameters.modes[0].k / preset.parameters.modes[0].m):.6g})")
    q, t_out = budget(F, a.isp, m_F0, residual)
    kv += [(f"two_mass_{k}", v) for k, v in keys.items()]
    kv += [("two_mass_q_kg_s", q), ("two_mass_burnout_analytic_s", t_out)]
    law_text = (f"corrected Lyapunov law, our limited tuning (p1 = 8e-7, p2 = 50, p3 = 500, "
                f"M1 = 1.5e-3, M2 = 300), |delta| <= {a.gimbal_limit:g} deg, |M| <= "
                f"{a.moment_limit:g} N m (saturate), input map of the tank's vehicle at t = 0")
    two = fly(a, "depletion_two_mass_lyapunov", law_text, constant, depleting, act,
              np.array(preset.x0), m_F0, a.slosh_bound, kw)
    runs += two
    rows += [rc.summary_row(r, 2, 1.0, a.slosh_bound, "m") for r in two]
    print(f"  analytic burn-out (m_F0 - residual) / q = {t_out:.10g} s")

    preset, constant, depleting, m_F0, residual, F, keys = pendulum_case(a)
    table_vehicle = slosh.make_vehicle(preset.parameters)
    ref = np.zeros(6)
    ref[0] = 10000.0  # samples::pendulum_lqr_reference(): at rest, v_x = 10000 m/s
    design = slosh.design_lqr(table_vehicle, ref, slosh.Inputs(), [2, 3, 4, 5],
                              [slosh.InputChannel.DELTA, slosh.InputChannel.MOMENT], np.eye(4),
                              np.diag([10.0, 0.01]))
    lqr = slosh.Limited(slosh.LqrPolicy(design), limits)
    print(f"pendulum tank: R = {keys['radius_m']:.7g} m, h = {keys['fill_height_m']:.7g} m, "
          f"rho = {keys['density_kg_m3']:.6g} kg/m^3, m_F0 = {m_F0:.7g} kg, residual "
          f"{residual:.5g} kg")
    q, t_out = budget(F, a.isp, m_F0, residual)
    kv += [(f"pendulum_{k}", v) for k, v in keys.items()]
    kv += [("pendulum_q_kg_s", q), ("pendulum_burnout_analytic_s", t_out)]
    kv += [(f"pendulum_K_{r + 1}_{c + 1}", design.lqr.K[r, c]) for r in range(2) for c in range(4)]
    pend = fly(a, "depletion_pendulum_lqr",
               f"section 4.2.1 LQR (Q = I, R = diag(10, 0.01)) designed on the Table 4.1 vehicle, "
               f"|delta| <= {a.gimbal_limit:g} deg, |M| <= {a.moment_limit:g} N m", constant,
               depleting, lqr, np.array(preset.x0), m_F0, a.pendulum_slosh_bound * rc.DEG, kw)
    runs += pend
    rows += [rc.summary_row(r, 1, 1.0 / rc.DEG, a.pendulum_slosh_bound, "deg") for r in pend]
    print(f"  analytic burn-out (m_F0 - residual) / q = {t_out:.10g} s")

    for r in runs:
        rc.write_run_csv(a.out, r, a)
    rc.write_summary(a.out, "depletion", rows)
    rc.write_key_values(a.out / "depletion_results.csv", kv)
    rc.print_summary("depletion", rows)
    print(f"wrote {a.out / 'summary_depletion.csv'}, depletion_results.csv and {len(runs)} run CSVs")
    if not a.cpp:
        return 0
    cmp = rc.Comparison()
    cpp_out = a.out / "cpp"
    args = rc.common_cpp_args(a) + ["--isp", repr(a.isp),
                                    "--residual-fraction", repr(a.residual_fraction),
                                    "--pendulum-slosh-bound", repr(a.pendulum_slosh_bound),
                                    "--no-scheduled"]
    problem = rc.run_cpp(a.cpp, args, cpp_out)
    if problem:
        cmp.fail(problem)
        return cmp.report("depletion")
    theirs = {r["key"]: r["value"] for r in rc.read_csv_rows(cpp_out / "depletion_results.csv")}
    for k, v in kv:  # the tank, the budget and the design: the same arithmetic
        if k not in theirs:
            cmp.fail(f"depletion_results.csv: key {k} not in the C++ file")
        else:
            cmp.exact_value(f"depletion_results.csv: {k}", v, float(theirs[k]),
                            what="tank, budget and design keys of depletion_results.csv")
    cpp_rows = rc.read_csv_rows(cpp_out / "summary_depletion.csv")
    n2 = len(two)
    cmp.summary_rows(runs[:n2], rows[:n2], cpp_rows, a, skipped=[r.name for r in runs[n2:]],
                     slosh_scale=1.0)
    cmp.summary_rows(runs[n2:], rows[n2:], cpp_rows, a, skipped=[r.name for r in runs[:n2]],
                     slosh_scale=1.0 / rc.DEG)
    return cmp.report(f"{len(kv)} keys and {len(rows)} rows of summary_depletion.csv")


if __name__ == "__main__":
    sys.exit(main())
