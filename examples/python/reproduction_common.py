# SPDX-License-Identifier: MIT
"""What the Python forms of the reproduction programs share (examples/common.hpp and
examples/summary.hpp in C++): the common options, the output schedule, the summary rows and
their files, and the comparison with the C++ program's own files (--cpp).

Imported by mass_spring_lyapunov.py, mass_spring_lqr.py, pendulum_lyapunov.py and
pendulum_lqr.py (this directory is on sys.path when one of them runs); not an example itself.

The comparison has two tiers, because the module runs two kinds of closed loop:

* EXACT: runs on the ideal transformed-input plant (slosh.simulate_commanded_acceleration): the
  module flies the precompiled fixed-N closed loops of the C++ programs, so every number must
  equal the C++ one to 1e-12 relative (they are bit-identical): every column of the summary row
  (wall_s aside) at its 10 printed digits, and every value of every sample of the run's CSV
  (17 digits). So must every design value (the key,value CSVs, 17 digits: linearize(),
  design_lqr(), controllability() and lqr() run the same code).
* INTEGRATION: runs on the physical plant (slosh.simulate): the module's vehicles have a dynamic
  number of modes, whose Newton Jacobian is Eigen::AutoDiffScalar<VectorXd> where the C++
  programs' fixed-N vehicles use slosh::Dual<n>. The two Jacobians differ in their last bits,
  CVODE takes another step sequence (e.g. 6551 steps against 6408 for the open-loop two-mass
  burn), and the two runs agree to the integrator's accuracy only. Their summary numbers must
  agree to within max(100 (rtol |value| + atol), 10 e), atol in the column's unit and e the
  run's integration error, estimated as the difference between the Python run and the same run
  at 10x tighter tolerances (the check run behind every verdict of the C++ programs): the open
  loops tumble for 660 s and their global error exceeds 100 rtol. steps, rhs_calls, wall_s and
  energy_residual_rel (measures of the integration itself) are not compared. The same holds for
  the design values read off a flown run (settling times, peak attitude).
"""

import csv
import math
import pathlib
import subprocess
import sys

import numpy as np

import slosh

try:
    from slosh import campaign as _campaign  # compute_metrics: the C++ programs' summary metrics
except ImportError:  # the module was built without nlohmann-json
    _campaign = None

DEG = slosh.DEG

SUMMARY_COLUMNS = ["run", "plant", "t_reached_s", "v_x_mps", "v_z_mps", "theta_deg", "slosh_end",
                   "slosh_max", "slosh_bound", "slosh_unit", "out_of_bounds_s",
                   "first_out_of_bounds_s", "peak_delta_deg", "peak_M_Nm", "saturated_s",
                   "infeasible_s", "steps", "rhs_calls", "wall_s", "energy_residual_rel"]
TEXT_COLUMNS = ("run", "plant", "slosh_unit")
INTEGRATION_MEASURES = ("steps", "rhs_calls", "wall_s", "energy_residual_rel")
RTOL = 1e-12  # "equal": relative
TOLERANCE_FACTOR = 100.0  # the integration tier: 100 (rtol |value| + atol), at least
ERROR_FACTOR = 10.0  # ... or 10 times the run's integration error estimate


def require_campaign():
    if _campaign is None:
        raise SystemExit("error: this slosh module has no slosh.campaign (built without "
                         "nlohmann-json): its compute_metrics() makes the summary rows")


# --- options -------------------------------------------------------------------------------------


def add_common_options(ap, controllers, default_controller, default_slosh_bound, slosh_unit,
                       program, out="results/python"):
    """examples/common.hpp's add_common_options(), same names and defaults, plus --cpp."""
    ap.add_argument("--out", type=pathlib.Path, default=pathlib.Path(out),
                    help="output directory (created)")
    ap.add_argument("--t-end", type=float, default=660.0, help="final time [s] (burn: 660)")
    ap.add_argument("--rtol", type=float, default=1e-8, help="CVODE relative tolerance")
    ap.add_argument("--atol", type=float, default=1e-10, help="CVODE absolute tolerance")
    ap.add_argument("--dt", type=float, default=0.5, help="output spacing after t = 60 s [s]")
    ap.add_argument("--controller", choices=controllers, default=default_controller)
    ap.add_argument("--gimbal-limit", type=float, default=5.0, help="|delta| bound [deg]")
    ap.add_argument("--moment-limit", type=float, default=300.0, help="|M| bound [N m]")
    ap.add_argument("--slosh-bound", type=float, default=default_slosh_bound,
                    help=f"model-validity bound on every slosh coordinate [{slosh_unit}]")
    ap.add_argument("--cpp", help=f"the {program} executable: run it with the same options into "
                                  "<out>/cpp and compare its files with these")


def check_common(ap, a):
    for name in ("t_end", "rtol", "atol", "gimbal_limit", "moment_limit", "slosh_bound"):
        if not getattr(a, name) > 0:
            ap.error(f"--{name.replace('_', '-')} must be > 0")
    if a.dt > a.t_end:
        ap.error(f"--dt {a.dt:g} must not exceed --t-end {a.t_end:g}")


def common_cpp_args(a):
    """The common options as the C++ program takes them (the same values)."""
    return ["--t-end", repr(a.t_end), "--rtol", repr(a.rtol), "--atol", repr(a.atol),
            "--dt", repr(a.dt), "--controller", a.controller,
            "--gimbal-limit", repr(a.gimbal_limit), "--moment-limit", repr(a.moment_limit),
            "--slosh-bound", repr(a.slosh_bound)]


def limits_of(a):
    return slosh.ActuatorLimits(a.gimbal_limit * DEG, a.moment_limit)


def output_times(t_end, dt):
    """examples/common.hpp's schedule: ten per decade from 1e-7 s to 1 s, every min(dt, 0.05) s
    up to 60 s, then every dt (the same arithmetic, so the same doubles)."""
    ts = []
    early_end = min(1.0, t_end)
    for k in range(71):
        t = 1e-7 * 10.0 ** (k / 10.0)
        if t >= early_end:
            break
        ts.append(t)
    fine, fine_end = min(dt, 0.05), min(60.0, t_end)
    k = 1
    while True:
        t = float(k) * fine
        if t >= fine_end * (1.0 - 1e-12):
            break
        if not ts or t > ts[-1]:
            ts.append(t)
        k += 1
    k = 1
    while True:
        t = float(k) * dt
        if t >= t_end * (1.0 - 1e-12):
            break
        if not ts or t > ts[-1] * (1.0 + 1e-12):
            ts.append(t)
        k += 1
    return ts


def simulation_kwargs(a, slosh_scale):
    """examples/common.hpp's simulation_options() as simulate() keywords."""
    return dict(rtol=a.rtol, atol=a.atol, output_times=output_times(a.t_end, a.dt),
                max_steps=500000, slosh_bound=a.slosh_bound * slosh_scale)


# --- runs, summary rows, files -------------------------------------------------------------------


def tighter(kw, factor=10.0):
    """simulate() keywords with rtol and atol divided by factor (slosh.tighter_tolerances(), the
    check run behind every verdict of the C++ programs)."""
    return dict(kw, rtol=kw["rtol"] / factor, atol=kw["atol"] / factor)


class Run:
    """A finished run: its file stem, plant, description, trajectory and comparison tier
    ("exact" or "integration"); an integration-tier run also has `check`, the same run flown
    at 10x tighter tolerances (its difference to `traj` estimates the integration error)."""

    def __init__(self, name, plant, description, traj, tier, policy_kind="", check=None):
        self.name, self.plant, self.description = name, plant, description
        self.traj, self.tier, self.policy_kind, self.check = traj, tier, policy_kind, check
        self.check_row = None


def summary_row(run, modes, slosh_scale, slosh_bound, slosh_unit):
    """examples/common.hpp's summarize(): the library's campaign metrics of the run."""
    require_campaign()
    if run.check is not None:
        run.check_row = summary_row(Run(run.name, run.plant, "", run.check, run.tier), modes,
                                    slosh_scale, slosh_bound, slosh_unit)
    tr = run.traj
    m = _campaign.compute_metrics(tr, modes)
    return {
        "run": run.name, "plant": run.plant, "t_reached_s": m.t_end, "v_x_mps": m.v_x_end,
        "v_z_mps": m.v_z_end, "theta_deg": m.theta_end_deg,
        "slosh_end": m.slosh_end * slosh_scale, "slosh_max": m.peak_slosh * slosh_scale,
        "slosh_bound": slosh_bound, "slosh_unit": slosh_unit, "out_of_bounds_s": m.out_of_bounds_s,
        "first_out_of_bounds_s": tr.first_out_of_bounds_time,
        "peak_delta_deg": m.peak_delta_deg, "peak_M_Nm": m.peak_moment,
        "saturated_s": m.saturated_s, "infeasible_s": m.infeasible_s, "steps": m.steps,
        "rhs_calls": m.rhs_calls, "wall_s": tr.stats.wall_time_seconds,
        "energy_residual_rel": m.energy_residual,
    }


def cxx10(v):
    """A number as std::ostream with precision(10) writes it (%.10g; nan, inf)."""
    if isinstance(v, str):
        return v
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    v = float(v)
    if math.isnan(v):
        return "nan"
    if math.isinf(v):
        return "inf" if v > 0 else "-inf"
    return "%.10g" % v


def write_summary(out, program, rows):
    with open(out / f"summary_{program}.csv", "w", newline="") as f:
        f.write(",".join(SUMMARY_COLUMNS) + "\n")
        for r in rows:
            f.write(",".join(cxx10(r[c]) for c in SUMMARY_COLUMNS) + "\n")


def write_key_values(path, kv):
    """examples/common.hpp's write_key_values(): key,value with 17 significant digits."""
    with open(path, "w", newline="") as f:
        f.write("key,value\n")
        for k, v in kv:
            f.write(f"{k},{'%.17g' % v}\n")


def write_run_csv(out, run, a):
    slosh.write_csv(out / f"{run.name}.csv", run.traj,
                    slosh.CsvMetadata(model=run.description, rtol=a.rtol, atol=a.atol))


def print_summary(program, rows):
    print(f"\nSummary ({program}): values at the end of each run; |eta| = largest slosh coordinate")
    head = ["run", "plant", "t [s]", "v_x [m/s]", "v_z [m/s]", "theta [deg]", "|eta| end",
            "max |eta|", "max|delta| [deg]", "max|M| [N m]", "sat. [s]", "infeas. [s]", "steps"]

    def g(v, d=4):
        return "-" if isinstance(v, float) and math.isnan(v) else f"{v:.{d}g}"

    table = [head] + [[r["run"], r["plant"], g(r["t_reached_s"], 6), g(r["v_x_mps"], 6),
                       g(r["v_z_mps"]), g(r["theta_deg"]),
                       g(r["slosh_end"], 3) + " " + r["slosh_unit"],
                       g(r["slosh_max"], 3) + " " + r["slosh_unit"], g(r["peak_delta_deg"], 3),
                       g(r["peak_M_Nm"], 3), g(r["saturated_s"]), g(r["infeasible_s"], 3),
                       str(r["steps"])] for r in rows]
    w = [max(len(row[i]) for row in table) for i in range(len(head))]
    for k, row in enumerate(table):
        print("  ".join(c.ljust(w[i]) if i == 0 else c.rjust(w[i]) for i, c in enumerate(row)))
        if k == 0:
            print("-" * (sum(w) + 2 * (len(w) - 1)))


# --- the comparison with the C++ program ---------------------------------------------------------


def run_cpp(exe, args, cpp_out):
    """Runs the C++ program into cpp_out; returns None or a failure message."""
    cmd = [exe, *args, "--out", str(cpp_out), "--no-plots"]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        return f"{' '.join(cmd)}: status {r.returncode}\n{r.stdout}{r.stderr}"
    return None


def read_csv_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def _float(s):
    return math.nan if s in ("nan", "-nan", "") else float(s)


def relative_difference(a, b):
    """|a - b| / max(|a|, |b|), 0 when equal (NaN == NaN)."""
    if (math.isnan(a) and math.isnan(b)) or a == b:
        return 0.0
    if math.isnan(a) or math.isnan(b):
        return math.inf
    return abs(a - b) / max(abs(a), abs(b))


class Comparison:
    """Collects the failures, notes and the largest differences of one script's check."""

    def __init__(self):
        self.failures, self.notes = [], []
        self.exact = {}  # what -> [values, largest relative difference]
        # values, largest |diff| / tolerance, largest relative difference, and where they are
        self.integration = [0, 0.0, 0.0, "", ""]

    def fail(self, text):
        self.failures.append(text)

    def _count(self, what, n, worst):
        c = self.exact.setdefault(what, [0, 0.0])
        c[0] += n
        c[1] = max(c[1], worst)

    def exact_value(self, where, mine, theirs, what="summary values", rtol=RTOL):
        """mine (a float) against theirs (a float): equal to rtol relative."""
        d = relative_difference(float(mine), float(theirs))
        self._count(what, 1, d)
        if not d <= rtol:
            self.fail(f"{where}: Python {float(mine)!r}, C++ {float(theirs)!r} "
                      f"(relative difference {d:.3g} > {rtol:g})")

    def summary_rows(self, runs, rows, cpp_rows, a, skipped, slosh_scale):
        """Every row of ours against the C++ summary; C++ rows neither ours nor in `skipped`
        fail. slosh_scale: the slosh columns' unit per state unit (1, or 1/DEG for pendulums)."""
        unit = {"theta_deg": 1.0 / DEG, "peak_delta_deg": 1.0 / DEG, "slosh_end": slosh_scale,
                "slosh_max": slosh_scale}
        theirs = {r["run"]: r for r in cpp_rows}
        for run, mine in zip(runs, rows):
            cpp = theirs.get(run.name)
            if cpp is None:
                self.fail(f"{run.name}: no such row in the C++ summary")
                continue
            for col in SUMMARY_COLUMNS:
                where = f"summary {run.name}.{col}"
                if col in TEXT_COLUMNS:
                    if str(mine[col]) != cpp[col]:
                        self.fail(f"{where}: Python {mine[col]!r}, C++ {cpp[col]!r}")
                    continue
                if col == "wall_s":
                    continue
                if run.tier == "exact":
                    # the C++ file has 10 digits: ours, printed the same way, must read the same
                    self.exact_value(where, _float(cxx10(mine[col])), _float(cpp[col]),
                                     what="summary values (at the 10 digits printed)")
                    continue
                if col in INTEGRATION_MEASURES:
                    continue
                check = run.check_row[col] if run.check_row else math.nan
                self.integration_value(where, run, col, _float(cxx10(mine[col])),
                                        _float(cpp[col]), a, unit.get(col, 1.0),
                                        _float(cxx10(check)))
        missing = set(theirs) - {r.name for r in runs} - set(skipped)
        if missing:
            self.fail(f"C++ summary rows neither reproduced nor listed as skipped: "
                      f"{sorted(missing)}")

    def integration_value(self, where, run, col, mine, cpp, a, unit_scale, check):
        # the run's integration error: its difference to the check run at 10x tighter tolerances
        error = abs(mine - check) if not math.isnan(check) else 0.0
        tol = max(TOLERANCE_FACTOR * (a.rtol * abs(cpp) + a.atol * unit_scale),
                  ERROR_FACTOR * error)
        same_nan = math.isnan(mine) and math.isnan(cpp)
        c = self.integration
        c[0] += 1
        if not same_nan:
            if abs(mine - cpp) / tol > c[1]:
                c[1], c[3] = abs(mine - cpp) / tol, where
            rel = relative_difference(mine, cpp)
            if abs(cpp) > 1e4 * a.atol * unit_scale and rel > c[2]:  # well above the noise
                c[2], c[4] = rel, where
        if not (same_nan or abs(mine - cpp) <= tol):
            self.fail(f"{where}: Python {mine!r}, C++ {cpp!r}: differ by {abs(mine - cpp):.3g} > "
                      f"{tol:.3g} = max({TOLERANCE_FACTOR:g} (rtol |C++| + atol), "
                      f"{ERROR_FACTOR:g} x the run's error estimate {error:.3g}) (integration "
                      "tier)")

    def trajectory(self, run, cpp_csv):
        """An exact-tier run: every value of every sample of the C++ run's CSV (17 digits)."""
        with open(cpp_csv, newline="") as f:
            rows = list(csv.reader(f))
        header, data = rows[0], np.array([[float(x) for x in r] for r in rows[1:]])
        tr = run.traj
        mine = np.column_stack([tr.table(), tr.slosh_out_of_bounds.astype(float)])
        names = list(tr.columns) + ["slosh_out_of_bounds"]
        if header != names:
            self.fail(f"{run.name}.csv: columns {names} here, {header} in C++")
            return
        if mine.shape != data.shape:
            self.fail(f"{run.name}.csv: {mine.shape[0]} samples here, {data.shape[0]} in C++")
            return
        with np.errstate(invalid="ignore", divide="ignore"):
            d = np.abs(mine - data) / np.maximum(np.abs(mine), np.abs(data))
        d[(mine == data) | (np.isnan(mine) & np.isnan(data))] = 0.0
        d[np.isnan(d)] = np.inf
        worst = float(d.max()) if d.size else 0.0
        self._count("values of the runs' CSV samples", d.size, worst)
        if not worst <= RTOL:
            k, c = np.unravel_index(int(np.argmax(d)), d.shape)
            bad = int((d > RTOL).sum())
            self.fail(f"{run.name}.csv: {bad} values differ by more than {RTOL:g} relative; worst "
                      f"{header[c]} at t = {data[k, 0]!r}: Python {mine[k, c]!r}, C++ "
                      f"{data[k, c]!r}")

    def key_values(self, name, kv, cpp_path, skipped=()):
        """Our key,value list against the C++ one (17 digits), exact tier."""
        theirs = {r["key"]: r["value"] for r in read_csv_rows(cpp_path)}
        for k, v in kv:
            if k not in theirs:
                self.fail(f"{name}: key {k} not in the C++ file")
                continue
            self.exact_value(f"{name}: {k}", v, _float(theirs[k]), what=f"values of {name}")
        missing = set(theirs) - {k for k, _ in kv} - set(skipped)
        if missing:
            self.fail(f"{name}: C++ keys neither reproduced nor listed as skipped: "
                      f"{sorted(missing)}")

    def program(self, exe, args, cpp_out, program, runs, rows, a, slosh_scale):
        """Runs the C++ program `exe` with `args` into cpp_out, compares its summary rows with
        `rows` and, for the runs of the exact tier, its run CSVs with `runs`; returns the exit
        status (report())."""
        problem = run_cpp(exe, args, cpp_out)
        if problem:
            self.fail(problem)
        else:
            self.summary_rows(runs, rows, read_csv_rows(cpp_out / f"summary_{program}.csv"), a,
                              skipped=(), slosh_scale=slosh_scale)
            for r in runs:
                if r.tier == "exact":
                    self.trajectory(r, cpp_out / f"{r.name}.csv")
        return self.report(f"{len(rows)} rows of summary_{program}.csv")

    def report(self, what):
        """Prints the result; returns the exit status."""
        for n in self.notes:
            print("note:", n)
        for f in self.failures:
            print("check failed:", f, file=sys.stderr)
        if self.failures:
            return 1
        parts = [f"{n} {w} (largest relative difference {d:.3g}"
                 f"{': bit-identical' if d == 0 else ''})" for w, (n, d) in self.exact.items()]
        print(f"check: {what}: equal to the C++ program's to {RTOL:g} relative: "
              + "; ".join(parts))
        n, ratio, rel, at_ratio, at_rel = self.integration
        if n:
            print(f"check: {n} values of the physical-plant runs within their integration "
                  f"tolerance: largest difference {ratio:.3g} of it ({at_ratio or '-'}); largest "
                  f"relative difference {rel:.3g} ({at_rel or '-'}; values above 1e4 atol)")
        return 0
