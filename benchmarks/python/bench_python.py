#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""What the Python layer costs (docs/benchmarks.md, "Python bindings"; docs/python.md).

(a) A Python callable as the policy: its cost per call. The section 4.2.1 LQR burn (660 s,
    Table 4.1, rtol 1e-8) flown by the same law written in Python is compared with the built-in
    LqrPolicy under CVODE's difference-quotient Jacobian, which does exactly the same arithmetic
    (same steps, same right-hand-side calls: checked): the difference divided by the number of
    policy calls is what one call into Python costs, for that law and for an empty one.
(b) A built-in policy run from Python against the same run from C++ in the same process:
    slosh.simulate() timed in Python (the call, its argument conversion, the policy dispatch
    and the Trajectory object; reading the numpy arrays is timed apart) against
    slosh._slosh._time_cpp_run(), the same instantiation of slosh::simulate timed in C++ with no
    Python in between. Interleaved repetitions, medians; the target is a ratio within 1.05.
(c) For reference, the same pendulum run as the C++ example flies it (fixed N = 1, the closed
    loop precompiled for the C++ programs) against the bindings' dynamic-N vehicle.

    PYTHONPATH=build/release/python python3 benchmarks/python/bench_python.py [--repeats 200]

--smoke runs every case a few times (ctest python.benchmark.smoke; no timing claims).
"""

import argparse
import json
import statistics
import sys
import time

import numpy as np

import slosh

DEG = slosh.DEG
FIXED = "C++ example's loop (fixed N = 1)"


def pendulum_case():
    p = slosh.presets.pendulum_table_4_1()
    v = slosh.make_vehicle(p.parameters)
    x_ref = np.zeros(6)
    x_ref[0] = 1e4
    d = slosh.design_lqr(v, x_ref, slosh.Inputs(), [2, 3, 4, 5],
                         [slosh.InputChannel.DELTA, slosh.InputChannel.MOMENT],
                         np.eye(4), np.diag([10.0, 0.01]))
    return v, np.array(p.x0), d


def median_ms(xs):
    return 1e3 * statistics.median(xs)


def interleaved(runs, repeats):
    """runs: {name: f() -> seconds}; each repetition runs every f once, in turn."""
    times = {k: [] for k in runs}
    for _ in range(repeats):
        for k, f in runs.items():
            times[k].append(f())
    return times


def timed(f):
    def g():
        start = time.perf_counter()
        f()
        return time.perf_counter() - start

    return g


def python_policy_cost(repeats):
    v, x0, d = pendulum_case()
    K = np.array(d.lqr.K)
    idx = np.array([2, 3, 4, 5])
    ref = np.array(d.x_ref)[idx]
    K0, K1 = K[0].tolist(), K[1].tolist()

    def lqr_python(t, x):  # the LqrPolicy law, u = -K (x_S - x_ref,S), in plain Python
        e0, e1, e2, e3 = x[2] - ref[0], x[3] - ref[1], x[4] - ref[2], x[5] - ref[3]
        return (-(K0[0] * e0 + K0[1] * e1 + K0[2] * e2 + K0[3] * e3),
                -(K1[0] * e0 + K1[1] * e1 + K1[2] * e2 + K1[3] * e3))

    def empty(t, x):
        return (0.0, 0.0)

    calls = [0]

    def counting(t, x):
        calls[0] += 1
        return lqr_python(t, x)

    opt = slosh.simulation_options(660.0, rtol=1e-8, atol=1e-10)
    dq = slosh.simulation_options(660.0, rtol=1e-8, atol=1e-10, jacobian="difference_quotient")
    built_in = slosh.LqrPolicy(d)
    a = slosh.simulate(v, counting, x0, options=opt)
    b = slosh.simulate(v, built_in, x0, options=dq)
    same = (a.stats.steps == b.stats.steps and a.stats.total_rhs_evals == b.stats.total_rhs_evals
            and np.abs(a.x - b.x).max() < 1e-9 * np.abs(b.x).max())
    n_calls = calls[0]
    e = slosh.simulate(v, empty, x0, options=opt)
    f = slosh.simulate(v, slosh.FixedInputs(), x0, options=dq)
    same_empty = e.stats.total_rhs_evals == f.stats.total_rhs_evals
    calls[0] = 0
    def counting_empty(t, x):
        calls[0] += 1
        return (0.0, 0.0)

    slosh.simulate(v, counting_empty, x0, options=opt)
    n_empty = calls[0]
    times = interleaved({
        "python LQR": timed(lambda: slosh.simulate(v, lqr_python, x0, options=opt)),
        "built-in LQR, DQ Jacobian": timed(lambda: slosh.simulate(v, built_in, x0, options=dq)),
        "built-in LQR, AD Jacobian": timed(lambda: slosh.simulate(v, built_in, x0, options=opt)),
        "python empty": timed(lambda: slosh.simulate(v, empty, x0, options=opt)),
        "FixedInputs, DQ Jacobian": timed(
            lambda: slosh.simulate(v, slosh.FixedInputs(), x0, options=dq)
        ),
    }, repeats)
    m = {k: median_ms(t) for k, t in times.items()}
    per_call = (m["python LQR"] - m["built-in LQR, DQ Jacobian"]) * 1e3 / n_calls
    per_empty = (m["python empty"] - m["FixedInputs, DQ Jacobian"]) * 1e3 / n_empty
    return {
        "case": "pendulum LQR burn 660 s (Table 4.1, section 4.2.1), rtol 1e-8",
        "policy_calls": n_calls,
        "steps_python": a.stats.steps,
        "steps_builtin_ad": slosh.simulate(v, built_in, x0, options=opt).stats.steps,
        "same_arithmetic_as_builtin_dq": bool(same and same_empty),
        "median_ms": m,
        "cost_per_call_us_lqr_law": per_call,
        "cost_per_call_us_empty_law": per_empty,
        "python_vs_builtin_ad": m["python LQR"] / m["built-in LQR, AD Jacobian"],
    }


def python_vs_cpp(repeats):
    out = []
    v, x0, d = pendulum_case()
    lqr = slosh.Limited(slosh.LqrPolicy(d), slosh.ActuatorLimits(5 * DEG, 300.0))
    ms = slosh.presets.avum_two_mass()
    vm = slosh.make_vehicle(ms.parameters)
    act = slosh.Actuated(vm, slosh.MassSpringLyapunov(), slosh.ActuatorLimits(5 * DEG, 300.0))
    cases = [
        ("pendulum LQR (Limited), 660 s, 1001 samples", v, lqr, np.array(x0),
         slosh.simulation_options(660.0)),
        ("two-mass Lyapunov (Actuated, 5 deg / 300 N m), 660 s, 1001 samples", vm, act,
         np.array(ms.x0), slosh.simulation_options(660.0)),
        ("pendulum LQR (Limited), 60 s, 10 samples", v, lqr, np.array(x0),
         slosh.simulation_options(60.0, count=10)),
    ]
    sp = slosh.spatial
    # The planar plants (plants.cpp): the PID on its integral plant, a PD behind the servo.
    two = slosh.make_vehicle(slosh.presets.avum_two_mass().parameters)
    x2 = np.array(slosh.presets.avum_two_mass().x0)
    pid = slosh.tuned_pid_attitude(two, x2, 0.5, 0.7, 0.3)
    cases.append(("two-mass PID (WithAttitudeIntegral), 660 s, 1001 samples", pid.plant(), pid,
                  pid.initial_state(x2), slosh.simulation_options(660.0)))
    servo = slosh.RateLimitedGimbal(two, 0.1)
    cases.append(("two-mass PD behind RateLimitedGimbal, 660 s, 1001 samples", servo,
                  slosh.PdAttitude.tuned(two, x2, 0.5, 0.7), np.append(x2, 0.0),
                  slosh.simulation_options(660.0)))
    case3 = sp.avum_case()
    x3 = sp.avum_initial_state(case3.vehicle)
    pd3 = sp.PdAttitude.tuned(case3.vehicle, x3)
    opt3 = sp.SimulationOptions(cvode=slosh.simulation_options(660.0).cvode)
    cases.append(("3-D AVUM PD (spatial.simulate), 660 s, 1001 samples", case3.vehicle, pd3, x3,
                  opt3))
    for name, vehicle, policy, x, opt in cases:
        spatial = isinstance(opt, sp.SimulationOptions)
        run = sp.simulate if spatial else slosh.simulate
        planar_plant = isinstance(vehicle, (slosh.WithAttitudeIntegral, slosh.RateLimitedGimbal,
                                            slosh.PadeDelay))
        cpp_run = (sp._time_cpp_run if spatial else
                   slosh._slosh._time_cpp_plant_run if planar_plant else slosh._slosh._time_cpp_run)

        def trajectory(r):
            return r.trajectory if spatial else r

        def cpp():
            s, e = cpp_run(vehicle, policy, x, opt, 1)[0]
            return e - s

        def py():
            start = time.perf_counter()
            run(vehicle, policy, x, options=opt)
            return time.perf_counter() - start

        def py_arrays():
            start = time.perf_counter()
            tr = trajectory(run(vehicle, policy, x, options=opt))
            tr.t, tr.x  # first access builds the numpy arrays
            tr.outputs if spatial else tr.inputs
            return time.perf_counter() - start

        times = interleaved({"cpp": cpp, "python": py, "python + arrays": py_arrays}, repeats)
        m = {k: median_ms(t) for k, t in times.items()}
        out.append({
            "case": name,
            "median_ms": m,
            "ratio_python_to_cpp": m["python"] / m["cpp"],
            "ratio_with_arrays": m["python + arrays"] / m["cpp"],
            "steps": trajectory(run(vehicle, policy, x, options=opt)).stats.steps,
        })
    return out


def dynamic_vs_fixed(repeats):
    v, x0, d = pendulum_case()
    lqr = slosh.LqrPolicy(d)
    opt = slosh.simulation_options(660.0)

    def fixed():
        s, e = slosh._slosh._time_cpp_fixed_pendulum_lqr(opt, 1)[0]
        return e - s

    times = interleaved({
        "python (dynamic N)": timed(lambda: slosh.simulate(v, lqr, x0, options=opt)),
        FIXED: fixed,
    }, repeats)
    m = {k: median_ms(t) for k, t in times.items()}
    ref, _, _ = slosh._slosh._reference_pendulum_lqr(opt)  # the fixed-N run's step count
    return {
        "case": "pendulum LQR 660 s, 1001 samples",
        "median_ms": m,
        "steps_dynamic": slosh.simulate(v, lqr, x0, options=opt).stats.steps,
        "steps_fixed": ref.stats.steps,
        "ratio": m["python (dynamic N)"] / m[FIXED],
    }


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeats", type=int, default=200, help="interleaved repetitions per case")
    ap.add_argument("--smoke", action="store_true", help="a few repetitions, no timing claims")
    ap.add_argument("--json", help="also write the results to this file")
    args = ap.parse_args(argv)
    repeats = 3 if args.smoke else args.repeats

    a = python_policy_cost(repeats)
    print(f"(a) Python callable policy, {a['case']}")
    print(f"    {a['policy_calls']} policy calls, {a['steps_python']} steps "
          f"(built-in, AD Jacobian: {a['steps_builtin_ad']}); same arithmetic as the built-in law "
          f"under the difference-quotient Jacobian: {a['same_arithmetic_as_builtin_dq']}")
    for k, t in a["median_ms"].items():
        print(f"    {k:32s} {t:8.3f} ms")
    print(f"    cost per call: {a['cost_per_call_us_lqr_law']:.2f} us (the LQR law in Python), "
          f"{a['cost_per_call_us_empty_law']:.2f} us (an empty policy); the Python-policy burn "
          f"takes {a['python_vs_builtin_ad']:.2f}x the built-in one")
    b = python_vs_cpp(max(repeats, 3) if args.smoke else args.repeats)
    print("(b) built-in policy: slosh.simulate() from Python / the same run in C++ (medians)")
    for r in b:
        m = r["median_ms"]
        print(f"    {r['case']}: C++ {m['cpp']:.3f} ms, Python {m['python']:.3f} ms "
              f"(ratio {r['ratio_python_to_cpp']:.3f}), with t, x, inputs read as numpy "
              f"{m['python + arrays']:.3f} ms (ratio {r['ratio_with_arrays']:.3f}); "
              f"{r['steps']} steps")
    c = dynamic_vs_fixed(repeats)
    m = c["median_ms"]
    print(f"(c) {c['case']}: Python, dynamic N {m['python (dynamic N)']:.3f} ms "
          f"({c['steps_dynamic']} steps); C++ example's fixed-N loop "
          f"{m[FIXED]:.3f} ms ({c['steps_fixed']} steps); "
          f"ratio {c['ratio']:.3f}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"python_policy": a, "python_vs_cpp": b, "dynamic_vs_fixed": c}, f, indent=2)
    if not a["same_arithmetic_as_builtin_dq"]:
        print("ERROR: the Python and built-in difference-quotient runs differ", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
