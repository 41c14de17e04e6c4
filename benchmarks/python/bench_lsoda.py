#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""scipy's LSODA against the library on the two-mass 660 s burn, at the same error
(docs/benchmarks.md, section 0.6; issue #25).

The case is bench_burn's burn/two_mass/library: the Vega AVUM two-mass mass-spring vehicle
(Table 3.1) under the corrected Lyapunov law with the thesis gains, on the commanded-acceleration
("ideal") plant, from the thesis initial state, 660 s. The error is the library's measure
(benchmarks/support/accuracy.hpp): ||x(660) - ref||_inf / ||ref||_inf, ref the library's run
at rtol 1e-12, atol 1e-14 (BDF, AD Jacobian, 10 output intervals).

LSODA's right-hand side is the library's compiled closed loop called from Python
(slosh._slosh._CommandedTwoMassLoop.rhs: the ClosedLoop that CVODE integrates in
simulate_commanded_acceleration(), fixed N = 2, compiled at -O3), and LSODA is given the
library's automatic-differentiation Jacobian (.jacobian) unless --no-jacobian. LSODA runs
through scipy.integrate.ode("lsoda") (one call to 660 s) and, for comparison at a few
tolerances, scipy.integrate.solve_ivp(method="LSODA") (a Python loop over the steps).
The library's burn is timed in C++ (slosh._slosh._time_cpp_commanded_acceleration: the
precompiled simulate_commanded_acceleration() instantiation that bench_burn times), with the
library's default options (energy balance on) and without the energy balance; LSODA's and the
library's runs are interleaved, medians over the repeats. With --bench-burn (default: the
bench_burn next to this build, if it exists) bench_burn's burn/two_mass/library is run once per
repeat as well, as a cross-check of the in-process C++ timing.

Matching in error. Both tolerances are swept over rtol = 10^(-k/4) (atol = 1e-2 rtol, the
library's ratio). The errors of this non-smooth case zig-zag with the tolerance, for both
solvers (docs/benchmarks.md 5.4), so LSODA's time at a library run's error E is given four
ways: 'interp.', LSODA's lower envelope of (error, time) at E, interpolated in log-log; 'bound',
LSODA's cheapest run with error <= E (a measured time); 'nearest', LSODA's run whose error is
nearest E; 'same rtol', LSODA at the library's tolerance. Then both solvers symmetrically: each
one's cheapest run with at most a given error, and power-law fits of time against error.

    PYTHONPATH=build/release/python /usr/bin/python3 benchmarks/python/bench_lsoda.py \
        [--repeats 5] [--json out.json]

--smoke: one loose LSODA run and one library run (ctest python.benchmark.lsoda_smoke; no timing
claims); exits 77 (skipped) when scipy is missing.
"""

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import time

import numpy as np

try:
    import scipy
    from scipy.integrate import ode, solve_ivp
except ImportError:  # pragma: no cover - the ctest hook skips on 77
    print("scipy is not installed for this interpreter: skipped", file=sys.stderr)
    sys.exit(77)

import slosh

REF_RTOL, REF_ATOL = 1e-12, 1e-14
# The tolerance grid: rtol = 10^(-k/4), atol = 1e-2 rtol (the library's default ratio).
LSODA_K = range(16, 49)  # 1e-4 .. 1e-12
LIBRARY_K = range(16, 45)  # 1e-4 .. 1e-11 (1e-12 is the reference itself)
REPORT_K = (24, 28, 32, 36, 40)  # the library's rtol 1e-6 .. 1e-10 (1e-8: its default)
IVP_K = (24, 32, 40)
ERROR_LEVELS = (1e-5, 3e-6, 1e-6, 3e-7, 1e-7, 3e-8)
FIT_RANGE = (1e-8, 1e-4)  # errors well above the reference's own (LSODA at 1e-12: ~1e-9)


def rtol_of(k):
    return 10.0 ** (-k / 4.0)


def relative_error(x, ref):
    """accuracy.hpp's relative_error: ||x - ref||_inf / ||ref||_inf."""
    return float(np.max(np.abs(x - ref)) / np.max(np.abs(ref)))


class Case:
    def __init__(self):
        p = slosh.presets.avum_two_mass()
        self.vehicle = slosh.make_vehicle(p.parameters)
        self.law = slosh.MassSpringLyapunov()  # thesis gains, corrected law
        self.x0 = np.array(p.x0, dtype=float)
        self.t_final = float(p.burn_time)
        self.loop = slosh._slosh._CommandedTwoMassLoop(self.vehicle, self.law)

    def library_options(self, rtol, atol, energy_balance=True, max_steps=None):
        # bench_burn's burn_options(): CvodeOptions defaults (BDF, Newton, AD Jacobian) and an
        # output grid of 10 intervals.
        kw = {} if max_steps is None else {"max_steps": max_steps}
        return slosh.simulation_options(self.t_final, rtol=rtol, atol=atol, count=10,
                                        energy_balance=energy_balance, **kw)

    def library_run(self, opt):
        return slosh.simulate_commanded_acceleration(self.vehicle, self.law, self.x0,
                                                     options=opt)

    def library_cpp_seconds(self, opt):
        (start, end), = slosh._slosh._time_cpp_commanded_acceleration(
            self.vehicle, self.law, self.x0, opt, 1)
        return end - start


def lsoda_ode(case, rtol, atol, use_jac):
    """scipy.integrate.ode('lsoda'), one integrate() call to t_final. Returns (seconds, x,
    steps, rhs calls, jac calls, ok)."""
    loop = case.loop
    r = ode(loop.rhs, loop.jacobian if use_jac else None)
    r.set_integrator("lsoda", rtol=rtol, atol=atol, nsteps=10_000_000)
    r.set_initial_value(case.x0, 0.0)
    start = time.perf_counter()
    x = r.integrate(case.t_final)
    seconds = time.perf_counter() - start
    iw = r._integrator.iwork  # ODEPACK's counters, updated in place: NST, NFE, NJE
    return seconds, np.array(x), int(iw[10]), int(iw[11]), int(iw[12]), r.successful()


def lsoda_ivp(case, rtol, atol, use_jac):
    """scipy.integrate.solve_ivp(method='LSODA')."""
    loop = case.loop
    kw = {"jac": loop.jacobian} if use_jac else {}
    start = time.perf_counter()
    sol = solve_ivp(loop.rhs, (0.0, case.t_final), case.x0, method="LSODA", rtol=rtol,
                    atol=atol, **kw)
    seconds = time.perf_counter() - start
    return seconds, sol.y[:, -1].copy(), len(sol.t) - 1, int(sol.nfev), int(sol.njev), sol.success


def bench_burn_ms(path):
    """bench_burn's burn/two_mass/library (Google Benchmark's default minimum time, manual time
    = wall time per burn): (ms per burn, steps, err)."""
    out = subprocess.run(
        [path, "--benchmark_filter=^burn/two_mass/library/manual_time$", "--benchmark_format=json"],
        check=True, capture_output=True, text=True).stdout
    b = json.loads(out)["benchmarks"][0]
    return b["real_time"], b["steps"], b["err"]


def median(xs):
    return statistics.median(xs)


def check_loop(case):
    """The bound loop against the library's public functions, at the samples of the library's
    burn (1 s apart): (1) where a real gimbal angle realizes the law's command, its rhs against
    vehicle.derivative() under the inputs of the exact inversion (ExactInversion without binding
    limits): max relative difference; (2) its AD Jacobian against central differences of its rhs
    (away from the feasibility boundary, which the first samples cross): max relative
    difference. Returns (rhs_diff, jacobian_diff, feasible samples checked)."""
    tr = slosh.simulate_commanded_acceleration(case.vehicle, case.law, case.x0, case.t_final,
                                               count=660)
    states = np.asarray(tr.x)[~np.asarray(tr.infeasible)]
    inversion = slosh.ExactInversion(case.vehicle, case.law,
                                     slosh.ActuatorLimits(np.pi / 2, 1e15))
    rhs_diff = 0.0
    for x in states:
        expected = case.vehicle.derivative(x, inversion(0.0, x))
        xdot = case.loop.rhs(0.0, x)
        rhs_diff = max(rhs_diff, float(np.max(np.abs(xdot - expected)) / np.max(np.abs(expected))))
    jac_diff = 0.0
    for x in states[60::50]:
        J = case.loop.jacobian(0.0, x)
        Jd = np.empty((8, 8))
        for c in range(8):
            h = 1e-6 * max(1.0, abs(x[c]))
            xp, xm = x.copy(), x.copy()
            xp[c] += h
            xm[c] -= h
            Jd[:, c] = (case.loop.rhs(0.0, xp) - case.loop.rhs(0.0, xm)) / (2 * h)
        jac_diff = max(jac_diff, float(np.max(np.abs(J - Jd)) / np.max(np.abs(J))))
    return rhs_diff, jac_diff, len(states)


def envelope_time(points, err):
    """LSODA's time at error `err` from its (error, ms) points: (interpolated, bound). The lower
    envelope keeps each run that is cheaper than every more accurate one; `bound` is the
    cheapest run with error <= err (a measured time), `interpolated` the envelope between its
    corners in log-log. (None, None) when no run is that accurate."""
    hull = []  # (err, ms), err ascending, ms strictly decreasing
    for e, s in sorted(points):
        if not hull or s < hull[-1][1]:
            hull.append((e, s))
    if not hull or err < hull[0][0]:
        return None, None
    for (e0, s0), (e1, s1) in zip(hull, hull[1:]):
        if e0 <= err <= e1:
            w = (math.log(err) - math.log(e0)) / (math.log(e1) - math.log(e0))
            return math.exp((1 - w) * math.log(s0) + w * math.log(s1)), s0
    return hull[-1][1], hull[-1][1]


def default_bench_burn():
    here = os.path.dirname(os.path.abspath(__file__))
    p = os.path.join(here, "..", "..", "build", "release", "benchmarks", "bench_burn")
    return os.path.normpath(p) if os.access(p, os.X_OK) else None


def loadavg():
    return tuple(round(v, 2) for v in os.getloadavg())


def smoke():
    case = Case()
    ref = case.library_run(case.library_options(1e-10, 1e-12)).x[-1]
    s, x, steps, nfe, nje, ok = lsoda_ode(case, 1e-5, 1e-7, True)
    err = relative_error(x, ref)
    lib = case.library_run(case.library_options(1e-6, 1e-8))
    print(f"smoke: LSODA rtol 1e-5: {1e3 * s:.0f} ms, {steps} steps, {nfe} rhs, {nje} jac, "
          f"err {err:.2e} (ok {ok}); library rtol 1e-6: {lib.stats.steps} steps, "
          f"C++ {1e3 * case.library_cpp_seconds(case.library_options(1e-6, 1e-8)):.1f} ms")
    if not ok or not err < 1e-3:
        print("ERROR: the LSODA run failed or is far from the library's", file=sys.stderr)
        return 1
    return 0


def cheapest(runs, err):
    """The cheapest of runs {k: {err, median_ms}} with error <= err: (k, ms), or (None, None)."""
    ok = [(d["median_ms"], k) for k, d in runs.items() if d.get("ok", True) and d["err"] <= err]
    if not ok:
        return None, None
    ms, k = min(ok)
    return k, ms


def power_fit(runs):
    """Least-squares log(ms) = a + b log(err) over the runs with errors in FIT_RANGE: (a, b)."""
    pts = [(math.log(d["err"]), math.log(d["median_ms"])) for d in runs.values()
           if d.get("ok", True) and FIT_RANGE[0] <= d["err"] <= FIT_RANGE[1]]
    xs, ys = np.array([p[0] for p in pts]), np.array([p[1] for p in pts])
    b, a = np.polyfit(xs, ys, 1)
    return float(a), float(b), len(pts)


def write_csv(path, lib, ls, lsoda_jac):
    """Rows in work_precision's CSV format (benchmarks/work_precision.cpp), median times."""
    rows = ["case,impl,method,jacobian,rtol,atol,error,ms,steps,rhs,jac"]
    for impl, method, jac, runs in (("library_in_python_process", "bdf", "ad", lib),
                                    ("lsoda", "lsoda", lsoda_jac, ls)):
        for d in runs.values():
            if impl == "lsoda" and not d["ok"]:
                continue
            rows.append(f"two_mass,{impl},{method},{jac},{d['rtol']:.6g},{1e-2 * d['rtol']:.6g},"
                        f"{d['err']:.6g},{d['median_ms']:.6g},{d['steps']},{d['rhs']},{d['jac']}")
    with open(path, "w") as f:
        f.write("\n".join(rows) + "\n")
    print(f"wrote {path}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeats", type=int, default=5, help="interleaved repetitions (median)")
    ap.add_argument("--no-jacobian", action="store_true",
                    help="let LSODA difference its Jacobian instead of the library's AD one")
    ap.add_argument("--bench-burn", default=default_bench_burn(),
                    help="bench_burn binary for the cross-check ('' to skip)")
    ap.add_argument("--smoke", action="store_true", help="one quick run each, no timing claims")
    ap.add_argument("--json", help="also write the results to this file")
    ap.add_argument("--csv", help="also write LSODA's and the library's runs as rows of "
                    "work_precision's CSV (case,impl,method,jacobian,rtol,atol,error,ms,steps,"
                    "rhs,jac; impl 'lsoda' and 'library_in_python_process'), for the diagram")
    args = ap.parse_args(argv)
    if args.smoke:
        return smoke()
    use_jac = not args.no_jacobian
    jac_name = "the library's AD Jacobian" if use_jac else "its own difference-quotient Jacobian"
    load_start = loadavg()
    case = Case()
    print(f"scipy {scipy.__version__}, numpy {np.__version__}, slosh {slosh.__version__}; "
          f"load {load_start}")

    # The reference: the library at rtol 1e-12, atol 1e-14 (accuracy.cpp's compute_reference).
    ref_run = case.library_run(case.library_options(REF_RTOL, REF_ATOL, max_steps=10_000_000))
    ref = ref_run.x[-1]
    rhs_check, jac_check, n_checked = check_loop(case)
    # The bound loop integrates the same equations: LSODA at its tightest against the reference.
    _, x_tight, *_ = lsoda_ode(case, 1e-12, 1e-14, use_jac)
    tight_err = relative_error(x_tight, ref)
    print(f"reference: {ref_run.stats.steps} steps, v_x(660) = {ref[0]:.9f} m/s")
    print(f"bound loop: rhs vs vehicle.derivative() under the exact inversion at {n_checked} "
          f"feasible burn samples: max rel. diff {rhs_check:.1e}; AD Jacobian vs central "
          f"differences: {jac_check:.1e}; LSODA rtol 1e-12 vs the reference: {tight_err:.2e}")

    # Counters and errors (deterministic: one run each).
    lib = {}
    for k in LIBRARY_K:
        r = rtol_of(k)
        tr = case.library_run(case.library_options(r, 1e-2 * r))
        s = tr.stats
        lib[k] = {"rtol": r, "err": relative_error(tr.x[-1], ref), "steps": s.steps,
                  "rhs": s.total_rhs_evals, "jac": s.jac_evals, "ms": []}
        if k in REPORT_K:
            tr_no = case.library_run(case.library_options(r, 1e-2 * r, energy_balance=False))
            lib[k].update({"err_no_eb": relative_error(tr_no.x[-1], ref),
                           "steps_no_eb": tr_no.stats.steps, "ms_no_eb": []})
    ls = {}
    for k in LSODA_K:
        r = rtol_of(k)
        _, x, steps, nfe, nje, ok = lsoda_ode(case, r, 1e-2 * r, use_jac)
        ls[k] = {"rtol": r, "err": relative_error(x, ref), "steps": steps, "rhs": nfe,
                 "jac": nje, "ok": bool(ok), "ms": []}
    ivp = {}
    for k in IVP_K:
        r = rtol_of(k)
        _, x, steps, nfe, nje, ok = lsoda_ivp(case, r, 1e-2 * r, use_jac)
        ivp[k] = {"rtol": r, "err": relative_error(x, ref), "steps": steps, "rhs": nfe,
                  "jac": nje, "ok": bool(ok), "ms": []}
    burn = []

    # Timing: interleaved repeats; within a repeat the library's and LSODA's run at each
    # tolerance follow each other.
    for rep in range(args.repeats):
        for k in LSODA_K:
            r = rtol_of(k)
            if k in lib:
                lib[k]["ms"].append(
                    1e3 * case.library_cpp_seconds(case.library_options(r, 1e-2 * r)))
            ls[k]["ms"].append(1e3 * lsoda_ode(case, r, 1e-2 * r, use_jac)[0])
            if k in REPORT_K:
                lib[k]["ms_no_eb"].append(1e3 * case.library_cpp_seconds(
                    case.library_options(r, 1e-2 * r, energy_balance=False)))
            if k in ivp:
                ivp[k]["ms"].append(1e3 * lsoda_ivp(case, r, 1e-2 * r, use_jac)[0])
        if args.bench_burn:
            burn.append(bench_burn_ms(args.bench_burn))
        print(f"  repeat {rep + 1}/{args.repeats} done, load {loadavg()}", flush=True)
    load_end = loadavg()

    for d in (*lib.values(), *ls.values(), *ivp.values()):
        d["median_ms"] = median(d["ms"])
    for k in REPORT_K:
        lib[k]["median_ms_no_eb"] = median(lib[k]["ms_no_eb"])

    print(f"\nlibrary, timed in C++ (BDF, AD Jacobian, atol = 1e-2 rtol, 10 output intervals; "
          f"'no EB': energy_balance = False), median of {args.repeats}:")
    print("   rtol     error      ms   steps    rhs   jac | no EB: ms   error  steps")
    for k, d in lib.items():
        extra = (f" | {d['median_ms_no_eb']:8.2f}  {d['err_no_eb']:.2e}  {d['steps_no_eb']:6d}"
                 if k in REPORT_K else "")
        print(f"  {d['rtol']:7.1e}  {d['err']:.2e}  {d['median_ms']:6.2f}  {d['steps']:6d}  "
              f"{d['rhs']:6d}  {d['jac']:4d}{extra}")
    if burn:
        ms = median([b[0] for b in burn])
        print(f"  bench_burn burn/two_mass/library (cross-check of rtol 1e-8): {ms:.2f} ms "
              f"(median of {len(burn)} runs of bench_burn), {burn[0][1]:.0f} steps, "
              f"err {burn[0][2]:.2e}")
    print(f"\nscipy.integrate.ode('lsoda') with {jac_name}, atol = 1e-2 rtol, median of "
          f"{args.repeats}:")
    print("   rtol     error       ms    steps      rhs    jac  ok")
    for k, d in ls.items():
        print(f"  {d['rtol']:7.1e}  {d['err']:.2e}  {d['median_ms']:7.2f}  {d['steps']:7d}  "
              f"{d['rhs']:7d}  {d['jac']:5d}  {d['ok']}")
    print(f"\nscipy.integrate.solve_ivp(method='LSODA') with {jac_name}, median of "
          f"{args.repeats}:")
    for k, d in ivp.items():
        o = ls[k]
        print(f"  rtol {d['rtol']:7.0e}  err {d['err']:.2e}  {d['median_ms']:7.2f} ms  "
              f"{d['steps']:6d} steps  {d['rhs']:6d} rhs  {d['jac']:5d} jac  "
              f"(ode('lsoda'): {o['median_ms']:.2f} ms: solve_ivp takes "
              f"{d['median_ms'] / o['median_ms']:.2f}x)")

    points = [(d["err"], d["median_ms"]) for d in ls.values() if d["ok"] and d["err"] > 0]
    print("\nLSODA (ode) at the library's error, per library rtol. interp.: LSODA's lower envelope "
          "of (error, time) at that error, log-log interpolated; bound: LSODA's cheapest run with "
          "at most that error (a measured time); nearest: LSODA's run of nearest error; same "
          "rtol: LSODA at the library's rtol. Ratios: LSODA / library (default options; in "
          "parentheses: / the library without the energy balance).")
    print("  lib rtol  lib err  lib ms | interp. ms ratio (no EB) | bound: rtol  ms  ratio | "
          "nearest: rtol   error     ms  steps    rhs  jac  ratio | same rtol: error  ms  ratio")
    matched = {}
    for k in REPORT_K:
        d = lib[k]
        lib_ms, lib_no = d["median_ms"], d["median_ms_no_eb"]
        interp, _ = envelope_time(points, d["err"])
        bk, bms = cheapest(ls, d["err"])
        nk = min((j for j in ls if ls[j]["ok"]),
                 key=lambda j: abs(math.log(ls[j]["err"] / d["err"])))
        n, same = ls[nk], ls[k]
        m = matched[k] = {
            "rtol": d["rtol"], "lib_err": d["err"], "lib_ms": lib_ms, "lib_ms_no_eb": lib_no,
            "interpolated_ms": interp,
            "ratio_interpolated": None if interp is None else interp / lib_ms,
            "ratio_interpolated_no_eb": None if interp is None else interp / lib_no,
            "bound_rtol": None if bk is None else ls[bk]["rtol"], "bound_ms": bms,
            "ratio_bound": None if bms is None else bms / lib_ms,
            "nearest_rtol": n["rtol"], "nearest_err": n["err"], "nearest_ms": n["median_ms"],
            "ratio_nearest": n["median_ms"] / lib_ms,
            "same_rtol_err": same["err"], "same_rtol_ms": same["median_ms"],
            "ratio_same_rtol": same["median_ms"] / lib_ms,
        }
        a = ("     n/a" if interp is None else
             f"{interp:7.2f}  {m['ratio_interpolated']:5.2f} "
             f"({m['ratio_interpolated_no_eb']:5.2f})")
        b = ("  n/a" if bms is None else
             f"{m['bound_rtol']:7.1e} {bms:6.2f} {m['ratio_bound']:5.2f}")
        print(f"  {d['rtol']:7.0e}  {d['err']:.2e}  {lib_ms:6.2f} | {a} | {b} | "
              f"{n['rtol']:7.1e}  {n['err']:.2e}  {n['median_ms']:6.2f}  {n['steps']:5d}  "
              f"{n['rhs']:5d}  {n['jac']:4d}  {m['ratio_nearest']:5.2f} | "
              f"{same['err']:.2e}  {same['median_ms']:6.2f}  {m['ratio_same_rtol']:5.2f}")

    print("\nBoth at the same error, symmetric: each solver's cheapest run (over the whole "
          "tolerance grid) with at most the error:")
    print("   error  | library: rtol       ms | LSODA: rtol       ms | LSODA / library")
    levels = {}
    for e in ERROR_LEVELS:
        lk, lms = cheapest(lib, e)
        sk, sms = cheapest(ls, e)
        levels[e] = {"library_rtol": None if lk is None else lib[lk]["rtol"], "library_ms": lms,
                     "lsoda_rtol": None if sk is None else ls[sk]["rtol"], "lsoda_ms": sms,
                     "ratio": None if lms is None or sms is None else sms / lms}
        v = levels[e]
        lt = "   n/a" if lk is None else f"{v['library_rtol']:8.1e} {lms:7.2f}"
        st = "   n/a" if sk is None else f"{v['lsoda_rtol']:8.1e} {sms:7.2f}"
        rt = "n/a" if v["ratio"] is None else f"{v['ratio']:.2f}"
        print(f"  {e:7.0e} | {lt} | {st} | {rt}")

    la, lb, ln = power_fit(lib)
    sa, sb, sn = power_fit(ls)
    e8 = lib[32]["err"]
    fit_ratio = math.exp((sa - la) + (sb - lb) * math.log(e8))
    print(f"\nPower-law fits ms = c err^b over errors {FIT_RANGE[0]:.0e}..{FIT_RANGE[1]:.0e}: "
          f"library b = {lb:.3f} ({ln} runs), LSODA b = {sb:.3f} ({sn} runs); fitted "
          f"LSODA / library at the library's rtol-1e-8 error {e8:.2e}: {fit_ratio:.2f}")
    print(f"\nload: {load_start} at the start, {load_end} at the end")

    if args.csv:
        write_csv(args.csv, lib, ls, "ad" if use_jac else "dq")
    if args.json:
        def keyed(dd):
            return {f"{k:.3g}" if isinstance(k, float) else str(k): v for k, v in dd.items()}
        with open(args.json, "w") as f:
            json.dump({"load_start": load_start, "load_end": load_end, "jacobian": jac_name,
                       "repeats": args.repeats, "reference_steps": ref_run.stats.steps,
                       "rhs_check": rhs_check, "jacobian_check": jac_check,
                       "lsoda_rtol_1e-12_error": tight_err, "library": keyed(lib),
                       "lsoda_ode": keyed(ls), "lsoda_solve_ivp": keyed(ivp),
                       "matched": keyed(matched), "error_levels": keyed(levels),
                       "fits": {"library": [la, lb, ln], "lsoda": [sa, sb, sn],
                                "ratio_at_library_default_error": fit_ratio},
                       "bench_burn": burn}, f, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
