#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The core of examples/spatial_avum.cpp from Python: the three-dimensional AVUM-like burn
(slosh.spatial, beyond the thesis) flown open loop, with the per-axis PD gimbal laws plus
roll-rate damping and with the LQR over the slosh states, and the margins of the PD, LQR and PID
loops at the start of the burn (per channel with the others closed, and the multi-loop disk).

    PYTHONPATH=build/release/python python3 examples/python/spatial_avum.py \
        --out results/python_spatial_avum

It builds the C++ program's case (spatial.avum_case with its AvumOptions: Table 3.1 dry body,
roll inertia 150 kg m^2, a 400 kg UDMH sphere on the axis, a 250 kg N2O4 cylinder off it, 2 modes
per tank), its initial state (spatial.avum_initial_state), its laws (PdAttitude.tuned and
PidAttitude.tuned with the same Tuning, LqrPolicy of the same Bryson-weighted design_lqr within
the same gimbal cone), its CVODE options (rtol, atol, max_steps 500000) and its output grid
(every min(dt, 0.05 s) up to 60 s, then every dt: slosh.OutputTimes), and writes what the C++
program writes, with its columns and number formats: spatial_avum_<run>.csv (each run's
samples), summary_spatial_avum.csv and margins_spatial_avum.csv.

--cpp PATH runs the C++ program (PATH: its executable; `--out <out>/cpp --no-plots --quiet` and
the same options) and exits with status 1 unless every number of every summary row, margins row
and run sample here equals the C++ one to 1e-12 relative (each at the C++ program's printed
digits: 10 in the summary and margins, 12 in the run files) and every text cell is the same;
wall_s (a timing) is not compared. Each mismatch is printed (of a run file the first 10, then
how many more). The same compiled steppers and analyses run underneath, so the files are equal
byte for byte (summary_spatial_avum.csv's wall_s aside), CVODE step counts included. Every row
of both C++ tables is reproduced (none needs anything the module lacks). The full burn costs
little (about 0.3 s of the run time): the multi-loop disk margins dominate, in both programs.
"""

import argparse
import csv
import math
import pathlib
import subprocess
import sys
import time

import numpy as np

import slosh
import slosh.spatial as sp

DEG = math.pi / 180.0  # slosh::presets::kDeg

# The case (spatial_avum.cpp's constants)
ROLL_INERTIA = 150.0
FUEL_DENSITY, OX_DENSITY = 790.0, 1440.0
FUEL_MASS, OX_MASS = 400.0, 250.0
FUEL_SPHERE_RADIUS, FUEL_CYLINDER_RADIUS, OX_RADIUS = 0.55, 0.5, 0.3
OX_CENTRE = np.array([0.95, 0.45, 0.0])
MODES = 2

RUNS = ["spatial_avum_open_loop", "spatial_avum_closed_loop", "spatial_avum_lqr"]
NOT_COMPARED = {"wall_s"}  # a timing
# Rows of the C++ summary and margins that need something the module lacks ("run" or
# "law/operating point/loop"): none.
NOT_BOUND = []


def g(x, digits):
    """C++ `os.precision(digits); os << x` (%g): shortest of fixed and scientific."""
    x = float(x)
    if math.isnan(x):
        return "-nan" if math.copysign(1.0, x) < 0 else "nan"
    return "%.*g" % (digits, x)


def num(x):
    return g(x, 10)


def fmt(x, digits=4):
    """examples/summary.hpp's fmt (the printed table)."""
    return "-" if math.isnan(x) else "%.*g" % (digits, x)


def case_options(a):
    o = sp.AvumOptions()
    o.fuel_tank = a.fuel_tank
    o.fuel_mass = FUEL_MASS
    o.ox_mass = OX_MASS
    o.fuel_density = FUEL_DENSITY
    o.ox_density = OX_DENSITY
    o.fuel_sphere_radius = FUEL_SPHERE_RADIUS
    o.fuel_cylinder_radius = FUEL_CYLINDER_RADIUS
    o.ox_radius = OX_RADIUS
    o.ox_centre = OX_CENTRE
    o.roll_inertia = ROLL_INERTIA
    o.slosh_zeta = a.slosh_zeta
    o.modes = MODES
    return o


def output_times(a):
    """Every min(dt, 0.05 s) up to 60 s, then every dt (spatial_avum.cpp, same arithmetic)."""
    ts = []
    fine, fine_end = min(a.dt, 0.05), min(60.0, a.t_end)
    k = 1
    while True:
        t = float(k) * fine
        if t >= fine_end * (1.0 - 1e-12):
            break
        ts.append(t)
        k += 1
    k = 1
    while True:
        t = float(k) * a.dt
        if t >= a.t_end * (1.0 - 1e-12):
            break
        if not ts or t > ts[-1] * (1.0 + 1e-12):
            ts.append(t)
        k += 1
    return np.array(ts)


def is_pendulum(v, k):
    return v.element(k).kind == sp.ElementKind.SPHERICAL_PENDULUM


def lateral(v, x, k):
    """Element k's moving mass, body (y, z), seen from aft (spatial_avum.cpp's lateral())."""
    c0, c1 = x[sp.Spatial.RIGID_STATES + 2 * k], x[sp.Spatial.RIGID_STATES + 2 * k + 1]
    if is_pendulum(v, k):
        p = v.element(k).pendulum.a
        return p * math.sin(c1), p * math.sin(c0) * math.cos(c1)
    return c1, c0


def write_run_csv(path, v, run):
    tr = run.trajectory
    q = sp.Spatial.Q
    head = (["t"] + list(v.state_names) + ["roll", "pitch", "yaw"] + list(tr.output_names)
            + [f"lat_{c}_{k + 1}" for k in range(v.element_count) for c in "yz"]
            + ["energy_residual"])
    lines = [",".join(head)]
    res = tr.energy_residual
    for i, (t, x, u) in enumerate(zip(tr.t, tr.x, tr.outputs)):
        e = sp.euler_angles(x[q:q + 4])
        cells = [t, *x, *e, *u]
        for k in range(v.element_count):
            cells.extend(lateral(v, x, k))
        cells.append(res[i] if i < len(res) else math.nan)
        lines.append(",".join(g(c, 12) for c in cells))
    path.write_text("\n".join(lines) + "\n")


def summarize(name, v, run, wall):
    """The summary row: (column, value) as spatial_avum.cpp's summarize()."""
    tr = run.trajectory
    q, w = sp.Spatial.Q, sp.Spatial.W
    xf = tr.x[-1]
    e = sp.euler_angles(xf[q:q + 4])
    max_defl = max_mx = 0.0
    for u in tr.outputs:
        d = sp.gimbal_deflection(u[0], u[1])
        if max_defl < d:  # std::max(max_defl, d)
            max_defl = d
        if max_mx < abs(u[2]):
            max_mx = abs(u[2])
    R = sp.rotation(xf[q:q + 4])
    axis = math.atan2(float(np.hypot(R[1, 0], R[2, 0])), R[0, 0])  # libm hypot, as std::hypot
    cells = [("t_reached_s", tr.t[-1]), ("final_roll_deg", e[0] / DEG),
             ("final_pitch_abs_deg", abs(e[1]) / DEG), ("final_yaw_abs_deg", abs(e[2]) / DEG),
             ("final_axis_error_deg", axis / DEG), ("final_w_x_abs_rad_s", abs(xf[w])),
             ("max_gimbal_deflection_deg", max_defl / DEG), ("max_M_x_abs_Nm", max_mx)]
    for k, m in enumerate(run.max_excursion):
        if is_pendulum(v, k):
            cells.append((f"max_swing_{k + 1}_deg", m / DEG))
        else:
            cells.append((f"max_displacement_{k + 1}_m", m))
    cells += [("max_quaternion_norm_error", run.max_quaternion_norm_error),
              ("energy_residual_rel", tr.energy_balance.max_relative_residual),
              ("cvode_steps", float(tr.stats.steps)),
              ("rhs_calls", float(tr.stats.total_rhs_evals)), ("wall_s", wall)]
    return {"run": name, **{c: num(x) for c, x in cells}}


def design_lqr(v, gimbal_deg):
    """spatial_avum.cpp's design_lqr: at rest, v_x = 3000 m/s; Bryson weights 2 deg/s of rate,
    1 deg of pitch/yaw error, 5 deg of swing or 0.05 m of displacement, rates unweighted; 1 deg
    of gimbal, 20 N m of roll moment."""
    x = v.rest_state()
    x[sp.Spatial.V] = 3000.0
    nq = v.coordinate_count
    states = [3, 4, 5, 7, 8]
    scale = [2.0 * DEG, 2.0 * DEG, 2.0 * DEG, 1.0 * DEG, 1.0 * DEG]
    for k in range(nq):
        states.append(9 + k)
        scale.append(5.0 * DEG if is_pendulum(v, k // 2) else 0.05)
    for k in range(nq):
        states.append(9 + nq + k)
        scale.append(1e3)
    Q = np.diag([1.0 / (s * s) for s in scale])
    R = np.diag([1.0 / (DEG * DEG), 1.0 / (DEG * DEG), 1.0 / 400.0])
    inputs = [sp.Channel.PITCH_GIMBAL, sp.Channel.YAW_GIMBAL, sp.Channel.ROLL_MOMENT]
    design = sp.design_lqr(v, x, sp.Inputs(), states, inputs, Q, R)
    limits = sp.ActuatorLimits()
    limits.axis_max = limits.cone_max = gimbal_deg * DEG
    return design, sp.LqrPolicy(design, limits)


MARGIN_COLUMNS = ["law", "operating_point", "loop", "gain_margin", "gain_margin_omega_rad_s",
                  "phase_margin_deg", "phase_margin_omega_rad_s", "delay_margin_s", "disk_alpha",
                  "disk_omega_rad_s", "disk_alpha_upper", "slow_crossovers", "note"]


def margins(v, laws, roll_rate):
    """spatial_avum.cpp's write_margins: rows (lists of cells) and the printed lines."""
    mo = slosh.MarginOptions(time_scale=660.0)
    rows, printed = [], []
    for name, loop in laws:
        for p in (0.0, roll_rate):
            x = v.rest_state()
            x[sp.Spatial.V] = 3000.0
            x[sp.Spatial.W] = p
            point = f"w_x = {fmt(p)} rad/s"
            br = loop(x)
            for c in sp.channel_margins(br, mo):
                m = c.margins
                slow = [k for k in list(m.gain_crossovers) + list(m.phase_crossovers)
                        if k.slower_than_time_scale]
                ch = sp.channel_name(c.channel)
                rows.append([name, point, ch, num(m.gain_margin), num(m.gain_margin_omega),
                             num(m.phase_margin_deg), num(m.phase_margin_omega),
                             num(m.delay_margin), num(m.disk_alpha), num(m.disk_omega),
                             num(m.disk_alpha), str(len(slow)),
                             m.undefined_reason.replace(",", ";")])
                gm, pm = ((fmt(m.gain_margin), fmt(m.phase_margin_deg)) if m.classical_defined
                          else ("-", "-"))
                printed.append(f"  {name:4s} {point:16s} {ch:8s} GM {gm:6s} PM {pm:6s} deg, disk "
                               f"alpha {fmt(m.disk_alpha)} at {fmt(m.disk_omega)} rad/s")
            a = sp.disk_margin_mimo(br, [], mo)
            if not a.defined:
                raise RuntimeError("spatial_avum: " + a.undefined_reason)
            rows.append([name, point, "all (multi-loop)", "", "", "", "", "", num(a.alpha_lower),
                         num(a.omega), num(a.alpha_upper), "", ""])
            printed.append(f"  {name:4s} {point:16s} all      multi-loop disk alpha "
                           f"{fmt(a.alpha_lower)} .. {fmt(a.alpha_upper)} at {fmt(a.omega)} rad/s")
    return rows, printed


def run(a):
    c = sp.avum_case(case_options(a))
    v = c.vehicle
    e0 = sp.euler_angles(sp.quaternion_from_euler(0.0, 3.0 * DEG, -2.0 * DEG))
    if np.max(np.abs(e0 - np.array([0.0, 3.0 * DEG, -2.0 * DEG]))) > 1e-12:
        raise RuntimeError("quaternion_from_euler does not invert euler_angles")
    x0 = sp.avum_initial_state(v)
    xr = v.rest_state()

    def tune(t):
        t.omega, t.zeta, t.roll_time = a.omega, a.zeta, a.roll_time
        t.gimbal_max = a.gimbal_deg * DEG
        return t

    pd = sp.PdAttitude.tuned(v, xr, tune(sp.PdAttitude.Tuning()))
    print(f"spatial_avum (Python): 3-D AVUM-like burn, total mass {fmt(v.mass, 6)} kg, "
          f"a = F / m = {fmt(c.accel, 5)} m/s^2, {v.element_count} elements; PD kp = "
          f"{fmt(pd.pitch.kp, 5)}, kd = {fmt(pd.pitch.kd, 5)} s, M_x = -{fmt(pd.roll.kd, 4)} w_x")

    options = dict(rtol=a.rtol, atol=a.atol, max_steps=500000, output_times=output_times(a))
    rows = []

    def fly(name, policy):
        t0 = time.perf_counter()
        r = sp.simulate(v, policy, x0, a.t_end, **options)
        wall = time.perf_counter() - t0
        write_run_csv(a.out / f"{name}.csv", v, r)
        rows.append(summarize(name, v, r, wall))

    fly(RUNS[0], sp.Inputs())  # open loop: no gimbal, no moment
    fly(RUNS[1], pd)
    design, lqr = design_lqr(v, a.gimbal_deg)
    fly(RUNS[2], lqr)
    pid = sp.PidAttitude.tuned(v, xr, tune(sp.PidAttitude.Tuning()))
    pid_plant = pid.plant(v)
    laws = [("pd", lambda x: sp.loop_at_actuator_state_space(v, pd, x)),
            ("lqr", lambda x: sp.loop_at_actuator_state_space(v, lqr, x)),
            ("pid", lambda x: sp.loop_at_actuator_state_space(pid_plant, pid,
                                                              pid_plant.initial_state(x)))]
    mrows, printed = margins(v, laws, x0[sp.Spatial.W])

    columns = list(rows[0])
    with open(a.out / "summary_spatial_avum.csv", "w", newline="") as f:
        f.write(",".join(columns) + "\n")
        for r in rows:
            f.write(",".join(r[k] for k in columns) + "\n")
    with open(a.out / "margins_spatial_avum.csv", "w", newline="") as f:
        f.write(",".join(MARGIN_COLUMNS) + "\n")
        for r in mrows:
            f.write(",".join(r) + "\n")

    print("Summary: final attitude errors, roll rate, largest gimbal deflection and excursions")
    for r in rows:
        f3 = lambda col: fmt(float(r[col]), 3)
        print(f"  {r['run']:25s} t {r['t_reached_s']:>4s} s, axis {f3('final_axis_error_deg')} "
              f"deg, |w_x| {f3('final_w_x_abs_rad_s')} rad/s, max defl. "
              f"{f3('max_gimbal_deflection_deg')} deg, steps {r['cvode_steps']}")
    print("Margins at the start of the burn (v_x = 3000 m/s; at rest and with the roll rate):")
    print("\n".join(printed))
    print(f"wrote {a.out}/summary_spatial_avum.csv, margins_spatial_avum.csv, "
          + ", ".join(f"{n}.csv" for n in RUNS))
    if NOT_BOUND:
        print("  skipped (not bound in Python yet): " + ", ".join(NOT_BOUND))
    return rows, mrows


RTOL = 1e-12
largest = [0.0]  # the largest relative difference of two numbers found equal


def same(a, b):
    """Equal text, or numbers equal to RTOL relative (NaN equals NaN)."""
    if a == b:
        return True
    try:
        x, y = float(a), float(b)
    except ValueError:
        return False
    if math.isnan(x) and math.isnan(y):
        return True
    if not math.isclose(x, y, rel_tol=RTOL, abs_tol=0.0):
        return False
    largest[0] = max(largest[0], abs(x - y) / max(abs(x), abs(y)))
    return True


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.reader(f))


def compare_table(name, mine, theirs, key_columns, failures, skip=()):
    """Cell by cell; rows keyed by key_columns. Returns the number of cells compared."""
    if mine[0] != theirs[0]:
        failures.append(f"{name}: columns differ: Python {mine[0]}, C++ {theirs[0]}")
        return 0
    head = mine[0]
    key = lambda r: tuple(r[i] for i in key_columns)
    cpp = {key(r): r for r in theirs[1:]}
    count = 0
    for r in mine[1:]:
        t = cpp.pop(key(r), None)
        if t is None:
            failures.append(f"{name}: row {key(r)} not in the C++ file")
            continue
        for col, x, y in zip(head, r, t):
            if col in skip:
                continue
            count += 1
            if not same(x, y):
                failures.append(f"{name} {'/'.join(key(r))}.{col}: Python {x!r}, C++ {y!r}")
    for k in cpp:
        if "/".join(k) not in NOT_BOUND:
            failures.append(f"{name}: C++ row {k} neither reproduced nor listed as not bound")
    return count


def compare_samples(name, mine, theirs, failures, shown=10):
    """A run file, sample by sample; at most `shown` mismatches listed."""
    if mine[0] != theirs[0] or len(mine) != len(theirs):
        failures.append(f"{name}: Python {len(mine) - 1} samples of {mine[0]}, C++ "
                        f"{len(theirs) - 1} of {theirs[0]}")
        return 0
    bad = []
    count = 0
    for i, (r, t) in enumerate(zip(mine[1:], theirs[1:])):
        for col, x, y in zip(mine[0], r, t):
            count += 1
            if not same(x, y):
                bad.append(f"{name} sample {i}.{col}: Python {x!r}, C++ {y!r}")
    failures.extend(bad[:shown])
    if len(bad) > shown:
        failures.append(f"{name}: {len(bad) - shown} more values differ")
    return count


def check_against_cpp(a):
    cpp_out = a.out / "cpp"
    cmd = [a.cpp, "--out", str(cpp_out), "--no-plots", "--quiet", "--t-end", repr(a.t_end),
           "--dt", repr(a.dt), "--rtol", repr(a.rtol), "--atol", repr(a.atol), "--omega",
           repr(a.omega), "--zeta", repr(a.zeta), "--roll-time-constant", repr(a.roll_time),
           "--gimbal-limit", repr(a.gimbal_deg), "--slosh-zeta", repr(a.slosh_zeta),
           "--fuel-tank", a.fuel_tank]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        return [f"{' '.join(cmd)}: status {r.returncode}\n{r.stdout}{r.stderr}"], {}
    failures, counts = [], {}
    for file, keys, skip in (("summary_spatial_avum.csv", [0], NOT_COMPARED),
                             ("margins_spatial_avum.csv", [0, 1, 2], ())):
        counts[file] = compare_table(file, read_csv(a.out / file), read_csv(cpp_out / file),
                                     keys, failures, skip)
    for name in RUNS:  # every value of every sample (the same output grid)
        mine, theirs = read_csv(a.out / f"{name}.csv"), read_csv(cpp_out / f"{name}.csv")
        counts[f"{name}.csv"] = compare_samples(f"{name}.csv", mine, theirs, failures)
    return failures, counts


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=pathlib.Path, default=pathlib.Path("results/python_spatial_avum"))
    ap.add_argument("--t-end", type=float, default=660.0, help="final time [s] (the burn: 660 s)")
    ap.add_argument("--dt", type=float, default=0.5,
                    help="output spacing after t = 60 s [s] (before: every min(dt, 0.05 s))")
    ap.add_argument("--rtol", type=float, default=1e-8)
    ap.add_argument("--atol", type=float, default=1e-10)
    ap.add_argument("--omega", type=float, default=0.3, help="PD/PID rigid bandwidth [rad/s]")
    ap.add_argument("--zeta", type=float, default=0.7, help="PD/PID rigid damping ratio")
    ap.add_argument("--roll-time-constant", dest="roll_time", type=float, default=10.0)
    ap.add_argument("--gimbal-limit", dest="gimbal_deg", type=float, default=5.0,
                    help="gimbal limit per axis and cone [deg]")
    ap.add_argument("--slosh-zeta", type=float, default=0.05)
    ap.add_argument("--fuel-tank", choices=["sphere", "cylinder"], default="sphere")
    ap.add_argument("--cpp", help="the spatial_avum executable: compare every number with its own")
    a = ap.parse_args()
    if not 0.0 < a.dt <= a.t_end:
        ap.error("--dt must be positive and not exceed --t-end")
    a.out.mkdir(parents=True, exist_ok=True)
    run(a)
    if a.cpp:
        failures, counts = check_against_cpp(a)
        for f in failures:
            print("check failed:", f, file=sys.stderr)
        if failures:
            return 1
        print(f"check: every number equals the C++ program's to {RTOL:g} relative (largest "
              f"relative difference {largest[0]:g}; " + ", ".join(
                  f"{k} {n} cells" for k, n in counts.items()) + "; wall_s not compared)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
