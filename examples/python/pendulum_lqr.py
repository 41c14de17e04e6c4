#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Section 4.2.1 of the thesis from Python: the pendulum (Table 4.1) LQR, designed and flown.

The design linearizes the vehicle at rest (v_x = 10000 m/s) by automatic differentiation over
[theta, theta_dot, psi, psi_dot], inputs [delta, M], and solves the LQR with the printed Q = I,
R = diag(10, 0.01); A, B, K and the closed-loop poles are printed next to the thesis's. The gain
is flown on the nonlinear pendulum plant from the section 4.2 initial state with the gimbal and
moment limits of the C++ example (5 deg, 300 N m), on the output schedule of the C++ example,
and theta, v_x, v_z, psi_1, delta and M are plotted against a logarithmic time axis (the
transients last about 30 s of the 660 s burn), one PNG each, as examples/pendulum_lqr.cpp's plots.

    PYTHONPATH=build/release/python python3 examples/python/pendulum_lqr.py --out results/python

--t-end shortens the run; --check exits with status 1 unless the design matches the printed
one to its rounding and theta, psi settle (docs/reproduction.md, section 4.2.1).

--cpp PATH runs examples/pendulum_lqr.cpp (PATH: its executable) with the same options into
<out>/cpp and exits with status 1 unless pendulum_lqr_thesis_design.csv (A, B, K, the poles, the
CARE residual, the K of the printed rounded matrices, written here too) equals the C++ one to
1e-12 relative (bit-identical: the same linearization and CARE code), and its summary row
(summary_pendulum_lqr.csv) and the settling times equal the C++ ones to the integrator's
accuracy: the module flies a dynamic-N vehicle whose AD Jacobian differs from the C++ fixed-N
one in its last bits, so the step sequences differ (reproduction_common.py, "INTEGRATION").
--no-plots skips the PNGs (and matplotlib).
"""

import argparse
import math
import os
import pathlib
import sys

import numpy as np

import slosh

DEG = slosh.DEG

# Section 4.2.1 as printed (4 decimals; A(2,4) with the sign misprint of errata E5).
PRINTED_A = np.array(
    [[0, 1, 0, 0], [0, 0, -0.0050, -0.00025], [0, 0, 0, 1], [0, 0, -0.6987, -0.0023]]
)
PRINTED_B = np.array([[0, 0], [0.7629, 0.0014], [0, 0], [-1.4243, -0.0013]])
PRINTED_K = np.array([[0.3153, 1.2211, -0.3495, -0.2697], [0.7801, 2.8642, -0.6581, 0.0878]])
PRINTED_POLES = np.array(
    [-0.3312 + 0.8233j, -0.3312 - 0.8233j, -0.3298 + 0.3295j, -0.3298 - 0.3295j]
)


def output_times(t_end, dt=0.5):
    """The C++ examples' schedule (examples/common.hpp): ten per decade from 1e-7 s to 1 s, every
    min(dt, 0.05) s up to 60 s, then every dt."""
    ts = []
    for k in range(71):
        t = 1e-7 * 10 ** (k / 10)
        if t >= min(1.0, t_end):
            break
        ts.append(t)
    fine, fine_end = min(dt, 0.05), min(60.0, t_end)
    k = 1
    while k * fine < fine_end * (1 - 1e-12):
        if not ts or k * fine > ts[-1]:
            ts.append(k * fine)
        k += 1
    k = 1
    while k * dt < t_end * (1 - 1e-12):
        if not ts or k * dt > ts[-1] * (1 + 1e-12):
            ts.append(k * dt)
        k += 1
    return ts


def settling_time(t, y, level):
    """Last time |y| exceeds level (0 if never after t = 0)."""
    above = np.nonzero(np.abs(y) > level)[0]
    return float(t[above[-1]]) if above.size else 0.0


def show(name, m):
    print(name)
    for row in np.atleast_2d(m):
        print("   " + "  ".join(f"{v: .6g}" for v in row))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=os.environ.get("SLOSH_RESULTS_DIR", "results") + "/python",
                    help="output directory of the PNGs and the CSV (created)")
    ap.add_argument("--t-end", type=float, default=660.0, help="final time [s] (burn: 660)")
    ap.add_argument("--rtol", type=float, default=1e-8)
    ap.add_argument("--atol", type=float, default=1e-10)
    ap.add_argument("--gimbal-limit", type=float, default=5.0, help="|delta| bound [deg]")
    ap.add_argument("--moment-limit", type=float, default=300.0, help="|M| bound [N m]")
    ap.add_argument("--slosh-bound", type=float, default=30.0,
                    help="model-validity bound on the pendulum angle [deg] (flags the samples)")
    ap.add_argument("--check", action="store_true",
                    help="exit 1 unless the design and the flight agree with section 4.2.1")
    ap.add_argument("--cpp", help="the pendulum_lqr executable: run it with the same options into "
                                  "<out>/cpp and compare its design and summary files with ours")
    ap.add_argument("--no-plots", action="store_true", help="write no PNG (no matplotlib)")
    args = ap.parse_args(argv)
    if not args.t_end > 0:
        ap.error("--t-end must be > 0")
    if not args.slosh_bound > 0:
        ap.error("--slosh-bound must be > 0")

    if not args.no_plots:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

    preset = slosh.presets.pendulum_table_4_1()
    vehicle = slosh.make_vehicle(preset.parameters)
    x_ref = np.zeros(6)
    x_ref[0] = preset.x0[0]  # at rest with the section 4.2 v_x; v_x does not enter the design
    design = slosh.design_lqr(vehicle, x_ref, slosh.Inputs(), [2, 3, 4, 5],
                              [slosh.InputChannel.DELTA, slosh.InputChannel.MOMENT],
                              np.eye(4), np.diag([10.0, 0.01]))
    A, B, K = design.model.A, design.model.B, design.lqr.K
    poles = design.lqr.closed_loop_poles
    print("=== Section 4.2.1: pendulum (Table 4.1), state [theta, theta_dot, psi, psi_dot], inputs "
          "[delta, M], Q = I, R = diag(10, 0.01) ===")
    show("A (ours, automatic differentiation):", A)
    show("A (printed):", PRINTED_A)
    print(f"  A(2,4): ours {A[1, 3]:.6g}, printed -0.00025: sign misprint (errata E5)")
    show("B (ours):", B)
    show("B (printed):", PRINTED_B)
    show("K (ours):", K)
    show("K (printed):", PRINTED_K)
    pole_diff = max(min(abs(p - q) for p in poles) for q in PRINTED_POLES)
    print("closed-loop poles (ours):", "  ".join(f"{p.real:.5f}{p.imag:+.5f}i" for p in poles))
    print(f"  largest difference to the printed poles {pole_diff:.2g} (printed to 4 decimals)")
    k_delta = np.abs(K[0] - PRINTED_K[0]).max()
    print(f"  K, delta row: max |ours - printed| {k_delta:.2g}; the M row differs by 2-13 % "
          "(the thesis used B rounded to 4 decimals: errata C5)")

    limits = slosh.ActuatorLimits(args.gimbal_limit * DEG, args.moment_limit)
    policy = slosh.Limited(slosh.LqrPolicy(design), limits)
    sim = dict(rtol=args.rtol, atol=args.atol, output_times=output_times(args.t_end),
               max_steps=500000, slosh_bound=args.slosh_bound * DEG)
    tr = slosh.simulate(vehicle, policy, preset.x0, args.t_end, **sim)
    x0 = preset.x0
    th = settling_time(tr.t, tr.column("theta"), 1e-3 * abs(x0[2]))
    ps = settling_time(tr.t, tr.column("psi_1"), 1e-3 * abs(x0[4]))
    s = tr.stats
    print(f"flown {tr.t[-1]:g} s: v_x {tr.x[-1, 0]:.6g} m/s, v_z {tr.x[-1, 1]:.4g} m/s, "
          f"theta {tr.x[-1, 2] / DEG:.4g} deg; "
          f"max |delta| {np.abs(tr.column('delta')).max() / DEG:.3g} "
          f"deg, max |M| {np.abs(tr.column('M')).max():.3g} N m; {s.steps} steps, "
          f"{s.total_rhs_evals} RHS calls, {s.wall_time_seconds * 1e3:.2f} ms; energy residual "
          f"{tr.energy_balance.max_relative_residual:.2g}")
    print(f"settling (|.| below 1e-3 of its initial value for good): theta after {th:.3g} s, psi "
          f"after {ps:.3g} s")

    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    np.savetxt(out / "pendulum_lqr_thesis.csv", tr.table(), delimiter=",",
               header=",".join(tr.columns), comments="", fmt="%.17g")
    labels = {
        "theta": ("attitude θ [deg]", 1 / DEG),
        "v_x": ("axial velocity v_x [m/s]", 1.0),
        "v_z": ("transverse velocity v_z [m/s]", 1.0),
        "psi_1": ("pendulum angle ψ_1 [deg]", 1 / DEG),
        "delta": ("gimbal angle δ [deg]", 1 / DEG),
        "M": ("pitching moment M [N m]", 1.0),
    }
    figure = {"v_x": "Thesis figure 4.2 (controller not stated): "}
    written = []
    for q, (label, scale) in ({} if args.no_plots else labels).items():
        fig, ax = plt.subplots(figsize=(6.4, 4.3), dpi=100)
        t, y = tr.t, tr.column(q) * scale
        pos = t > 0
        ax.semilogx(t[pos], y[pos], lw=1.2, label="thesis LQR (Q = I, R = diag(10, 0.01))")
        xmin = 1e-2  # a logarithmic axis cannot show t = 0: its value is the marker at the edge
        ax.plot([xmin], [y[0]], "o", ms=4, color="C0", clip_on=False, label="value at t = 0")
        if q == "delta":
            for sign in (1, -1):
                ax.axhline(sign * args.gimbal_limit, ls="--", lw=0.8, color="k")
        ax.set_xlim(xmin, max(t[-1], 1.1 * xmin))
        ax.set_xlabel("time t [s] (log scale)")
        ax.set_ylabel(label)
        ax.set_title(figure.get(q, "") + f"{label}, pendulum (Table 4.1), LQR of section 4.2.1",
                     fontsize=9)
        ax.grid(True, which="both", lw=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        path = out / f"pendulum_lqr_{q}.png"
        fig.savefig(path)
        plt.close(fig)
        written.append(path)
    print("wrote", ", ".join(str(p) for p in [out / "pendulum_lqr_thesis.csv"] + written))

    status = 0
    if args.cpp:
        status = compare_with_cpp(args, out, vehicle, preset, design, policy, sim, tr, th, ps)
    if args.check:
        problems = []
        if pole_diff > 1e-4:
            problems.append(f"poles differ from the printed ones by {pole_diff:.2g}")
        if k_delta > 4e-4:
            problems.append(f"K (delta row) differs from the printed one by {k_delta:.2g}")
        if not A[1, 3] > 0:
            problems.append("A(2,4) should be +0.00025 (errata E5)")
        if args.t_end >= 60.0 and not (th < 30.0 and ps < 30.0):
            problems.append(f"theta and psi should settle within 30 s (got {th:.3g} s, {ps:.3g} s)")
        if tr.energy_balance.max_relative_residual > 1e-7:
            problems.append("energy residual above 1e-7")
        if any(not p.is_file() or p.stat().st_size == 0 for p in written):
            problems.append("a PNG is missing")
        for p in problems:
            print("CHECK FAILED:", p, file=sys.stderr)
        return 1 if problems else status
    return status


def design_key_values(design, poles):
    """pendulum_lqr.cpp's design keys, in its order (pendulum_lqr_thesis_design.csv)."""
    A, B, K = design.model.A, design.model.B, design.lqr.K
    worst = max(min(abs(p - q) for p in poles) for q in PRINTED_POLES)
    kv = []
    for i, p in enumerate(poles):
        kv += [(f"pole_{i + 1}_re", p.real), (f"pole_{i + 1}_im", p.imag)]
    kv.append(("pole_max_diff_to_printed", worst))
    for r in range(2):
        for c in range(4):
            kv += [(f"K_{r + 1}_{c + 1}", K[r, c]), (f"K_printed_{r + 1}_{c + 1}", PRINTED_K[r, c])]
    kv += [(f"A_{r + 1}_{c + 1}", A[r, c]) for r in range(4) for c in range(4)]
    kv += [(f"B_{r + 1}_{c + 1}", B[r, c]) for r in range(4) for c in range(2)]
    kv.append(("care_relative_residual", design.lqr.relative_residual))
    # the thesis's own numbers: the LQR of the printed (rounded) A, B with A(2,4) = +0.00025
    A_fixed = PRINTED_A.astype(float).copy()
    A_fixed[1, 3] = +0.00025
    rounded = slosh.lqr(A_fixed, PRINTED_B, np.eye(4), np.diag([10.0, 0.01]))
    kv += [(f"K_rounded_{r + 1}_{c + 1}", rounded.K[r, c]) for r in range(2) for c in range(4)]
    kv.append(("K_rounded_max_diff_to_printed", float(np.abs(rounded.K - PRINTED_K).max())))
    return kv


def compare_with_cpp(args, out, vehicle, preset, design, policy, sim, tr, th, ps):
    """Writes summary_pendulum_lqr.csv and pendulum_lqr_thesis_design.csv as the C++ program
    does, runs it into <out>/cpp with the same options and compares; returns the exit status."""
    import reproduction_common as rc

    x0 = preset.x0
    check = slosh.simulate(vehicle, policy, x0, args.t_end, **rc.tighter(sim))
    th_c = settling_time(check.t, check.column("theta"), 1e-3 * abs(x0[2]))
    ps_c = settling_time(check.t, check.column("psi_1"), 1e-3 * abs(x0[4]))
    z0 = -math.sin(x0[2]) * x0[0] + math.cos(x0[2]) * x0[1]  # libm, as C++ (not numpy's sin)
    kv = design_key_values(design, design.lqr.closed_loop_poles)
    flown = [("settling_theta_s", th, th_c), ("settling_psi_s", ps, ps_c)]
    kv += [(k, v) for k, v, _ in flown] + [("inertial_Z0", float(z0))]
    rc.write_key_values(out / "pendulum_lqr_thesis_design.csv", kv)
    run = rc.Run("pendulum_lqr_thesis", "physical",
                 f"thesis LQR (Q = I, R = diag(10, 0.01)), physical plant, |delta| <= "
                 f"{args.gimbal_limit:.4g} deg, |M| <= {args.moment_limit:.4g} N m", tr,
                 "integration", "Limited", check)
    row = rc.summary_row(run, vehicle.mode_count, 1.0 / DEG, args.slosh_bound, "deg")
    rc.write_summary(out, "pendulum_lqr", [row])

    cmp = rc.Comparison()
    cpp_out = out / "cpp"
    cpp_args = ["--t-end", repr(args.t_end), "--rtol", repr(args.rtol), "--atol", repr(args.atol),
                "--controller", "lqr", "--gimbal-limit", repr(args.gimbal_limit),
                "--moment-limit", repr(args.moment_limit), "--slosh-bound",
                repr(args.slosh_bound)]
    problem = rc.run_cpp(args.cpp, cpp_args, cpp_out)
    if problem:
        cmp.fail(problem)
        return cmp.report("pendulum_lqr")
    design_csv = "pendulum_lqr_thesis_design.csv"
    theirs = {r["key"]: float(r["value"]) for r in rc.read_csv_rows(cpp_out / design_csv)}
    exact = [(k, v) for k, v in kv if k not in {f[0] for f in flown}]
    cmp.key_values(design_csv, exact, cpp_out / design_csv, skipped=[f[0] for f in flown])
    for k, v, v_check in flown:  # sample times of the flown run: the integration tier
        cmp.integration_value(f"{design_csv}: {k}", run, k, v, theirs[k], args, 1.0, v_check)
    cmp.summary_rows([run], [row], rc.read_csv_rows(cpp_out / "summary_pendulum_lqr.csv"), args,
                     skipped=(), slosh_scale=1.0 / DEG)
    return cmp.report(f"{design_csv} and summary_pendulum_lqr.csv")


if __name__ == "__main__":
    sys.exit(main())
