#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The core of examples/tvc_margins.cpp from Python: the attitude loop broken at the gimbal
command (moment channel closed) for the library's controllers on the thesis vehicles, its gain,
phase, delay and disk margins and its labelled closed-loop poles (docs/control.md, section 8).

    PYTHONPATH=build/release/python python3 examples/python/tvc_margins.py --out results/python_margins

Writes margins.csv (the C++ program's columns, one row per case) and poles_<case>.csv, and
prints the table. The cases are the C++ program's that the module binds: the section 4.2.1 LQR
and the pendulum Lyapunov law (through ExactInversion) on the Table 4.1 vehicle, PdAttitude.tuned
at 0.5 and 2 rad/s, tuned_pid_attitude at 0.5 rad/s (its integral a state of pid.plant()) and
the corrected mass-spring Lyapunov law on the Table 3.1 vehicle, each also with the fuel frozen
(FrozenFuel, OnFrozenFuel, or the PID's gains on the FrozenFuel: the "_rigid" rows).

--cpp PATH runs the C++ program (PATH: its executable) into <out>/cpp and exits with status 1
unless every number of every row here equals the C++ row to 1e-12 relative (the loops are the
same mathematics; the C++ program fixes N at compile time, the module has any N; on 2026-12-25
all values were bit-identical) and every flag, count and reason is the same.
"""

import argparse
import csv
import math
import pathlib
import subprocess
import sys

import numpy as np

import slosh

COLUMNS = ["case", "description", "closed_loop_stable", "open_loop_unstable_poles", "gain_margin",
           "gain_margin_dB", "gain_margin_omega", "phase_margin_deg", "phase_margin_omega",
           "gain_crossovers", "delay_margin_s", "disk_alpha", "disk_gain_low", "disk_gain_high",
           "disk_phase_deg", "undefined_reason", "slow_crossovers", "gain_margin_within_burn",
           "phase_margin_within_burn_deg", "phase_margin_within_burn_omega",
           "delay_margin_within_burn_s"]


def num(v):
    """The C++ program's number format: shortest round-trip decimal, '' for NaN, inf."""
    if math.isnan(v):
        return ""
    if math.isinf(v):
        return "inf" if v > 0 else "-inf"
    return repr(float(v))


def brief(v):
    return "undefined" if math.isnan(v) else f"{v:.6g}"


def cases():
    """(name, description, plant, policy, operating state), each followed by its frozen-fuel
    twin, as tvc_margins.cpp builds them (analyse_both, and its PID block)."""
    pp = slosh.presets.pendulum_table_4_1()
    pendulum = slosh.make_vehicle(pp.parameters)
    ref = np.zeros(6)
    ref[0] = 10000.0  # samples::pendulum_lqr_reference(): at rest, v_x = 10000 m/s
    design = slosh.design_lqr(pendulum, ref, slosh.Inputs(), [2, 3, 4, 5],
                              [slosh.InputChannel.DELTA, slosh.InputChannel.MOMENT], np.eye(4),
                              np.diag([10.0, 0.01]))
    yield from both("pendulum_lqr", "pendulum LQR (4.2.1), Table 4.1, 1 pendulum", pendulum,
                    slosh.LqrPolicy(design), ref)
    law = slosh.PendulumLyapunov(pendulum, slosh.thesis_pendulum_gains())
    yield from both("pendulum_lyapunov",
                    "pendulum Lyapunov law (thesis gains) through Actuated, Table 4.1, 1 pendulum",
                    pendulum, slosh.ExactInversion(pendulum, law), ref)
    preset = slosh.presets.avum_two_mass()
    two = slosh.make_vehicle(preset.parameters)
    trim = np.zeros(two.state_size)
    trim[0] = preset.x0[0]
    for w in (0.5, 2.0):
        yield from both(f"two_mass_pd_w{brief(w).replace('.', 'p')}",
                        f"PdAttitude::tuned(omega = {brief(w)} rad/s, zeta = 0.7), Table 3.1, "
                        "2 masses", two, slosh.PdAttitude.tuned(two, trim, omega=w, zeta=0.7), trim)
    # PID (integral pole at 0.3 omega): its integral is a state of pid.plant(); the frozen-fuel
    # twin flies the same gains on the FrozenFuel's own integral plant.
    pid = slosh.tuned_pid_attitude(two, trim, 0.5, 0.7, 0.3)
    d = "tuned_pid_attitude(omega = 0.5 rad/s, zeta = 0.7, r = 0.3), Table 3.1, 2 masses"
    yield "two_mass_pid_w0p5", d, pid.plant(), pid, pid.initial_state(trim)
    rigid_pid = slosh.PidAttitude(slosh.FrozenFuel(two), pid.gains)
    yield ("two_mass_pid_w0p5_rigid", d + ", fuel frozen (no slosh)", rigid_pid.plant(), rigid_pid,
           rigid_pid.initial_state(trim[:4]))
    yield from both("two_mass_lyapunov",
                    "corrected mass-spring Lyapunov law (thesis gains) through Actuated, Table "
                    "3.1, 2 masses", two,
                    slosh.ExactInversion(two,
                                         slosh.MassSpringLyapunov(slosh.thesis_mass_spring_gains())),
                    trim)


def row(name, description, m):
    classical = (lambda v: num(v)) if m.classical_defined else (lambda v: "undefined")
    disk = (lambda v: num(v)) if m.disk_defined else (lambda v: "undefined")
    slow = [c for c in list(m.gain_crossovers) + list(m.phase_crossovers)
            if c.slower_than_time_scale]
    wb = m.within_time_scale
    return {
        "case": name, "description": description,
        "closed_loop_stable": str(int(m.closed_loop_stable)),
        "open_loop_unstable_poles": str(m.open_loop_unstable_poles),
        "gain_margin": classical(m.gain_margin), "gain_margin_dB": classical(m.gain_margin_db),
        "gain_margin_omega": num(m.gain_margin_omega),
        "phase_margin_deg": classical(m.phase_margin_deg),
        "phase_margin_omega": num(m.phase_margin_omega),
        "gain_crossovers": str(len(m.gain_crossovers)),
        "delay_margin_s": classical(m.delay_margin), "disk_alpha": disk(m.disk_alpha),
        "disk_gain_low": disk(m.disk_gain_low), "disk_gain_high": disk(m.disk_gain_high),
        "disk_phase_deg": disk(m.disk_phase_deg), "undefined_reason": m.undefined_reason,
        "slow_crossovers": str(len(slow)), "gain_margin_within_burn": classical(wb.gain_margin),
        "phase_margin_within_burn_deg": classical(wb.phase_margin_deg),
        "phase_margin_within_burn_omega": num(wb.phase_margin_omega),
        "delay_margin_within_burn_s": classical(wb.delay_margin),
    }


def both(name, description, vehicle, policy, x):
    """The case, then the same loop with the fuel frozen (tvc_margins.cpp's analyse_both)."""
    yield name, description, vehicle, policy, x
    rigid = slosh.FrozenFuel(vehicle)
    yield (name + "_rigid", description + ", fuel frozen (no slosh)", rigid,
           slosh.OnFrozenFuel(rigid, policy), x[:4])


def analyse(out, options):
    rows = []
    for name, description, vehicle, policy, x in cases():
        broken = slosh.loop_at_actuator_state_space(vehicle, policy, x)
        L = slosh.loop_transfer(broken, slosh.InputChannel.DELTA)
        m = slosh.loop_margins(L, options)
        rows.append(row(name, description, m))
        poles = slosh.label_poles(slosh.closed_loop_state_space(vehicle, policy, x), L)
        with open(out / f"poles_{name}.csv", "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["re", "im", "frequency_rad_s", "damping", "mode", "participation",
                        "loop_gain", "stabilized"])
            for p in poles:
                w.writerow([num(p.value.real), num(p.value.imag), num(p.frequency),
                            num(p.damping), p.mode, num(p.participation), num(p.loop_gain),
                            "" if math.isnan(p.loop_gain)
                            else ("gain" if p.gain_stabilized else "phase")])
        print(f"  {description}\n    GM {brief(m.gain_margin)}, PM {brief(m.phase_margin_deg)} deg"
              f" at {brief(m.phase_margin_omega)} rad/s, disk alpha {brief(m.disk_alpha)}"
              + (f"\n    ({m.undefined_reason})" if m.undefined_reason else ""))
    with open(out / "margins.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        w.writerows(rows)
    return rows


def same(a, b, rtol=1e-12):
    if a == b:
        return True
    try:
        x, y = float(a), float(b)
    except ValueError:
        return False
    return math.isclose(x, y, rel_tol=rtol, abs_tol=1e-12)


def check_against_cpp(exe, out, rows):
    cpp_out = out / "cpp"
    r = subprocess.run([exe, "--out", str(cpp_out), "--no-plots"], capture_output=True, text=True)
    if r.returncode != 0:
        print(r.stdout, r.stderr)
        return [f"{exe} failed with status {r.returncode}"]
    with open(cpp_out / "margins.csv", newline="") as f:
        cpp = {r["case"]: r for r in csv.DictReader(f)}
    failures = []
    for mine in rows:
        theirs = cpp.get(mine["case"])
        if theirs is None:
            failures.append(f"{mine['case']}: no such row in the C++ margins.csv")
            continue
        for col in COLUMNS:
            if not same(mine[col], theirs[col]):
                failures.append(f"{mine['case']}.{col}: Python {mine[col]!r}, C++ {theirs[col]!r}")
    missing = set(cpp) - {r["case"] for r in rows}
    if missing:
        failures.append(f"C++ rows not reproduced: {sorted(missing)}")
    return failures


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=pathlib.Path, default=pathlib.Path("results/python_margins"))
    ap.add_argument("--cpp", help="the tvc_margins executable: compare every row with its own")
    a = ap.parse_args()
    a.out.mkdir(parents=True, exist_ok=True)
    # tvc_margins' options: the default grid, the two-mass preset's burn as the time scale
    options = slosh.MarginOptions(time_scale=slosh.presets.avum_two_mass().burn_time)
    print("Loop broken at the gimbal command (moment channel closed), with slosh:")
    rows = analyse(a.out, options)
    print(f"wrote {a.out / 'margins.csv'}, poles_*.csv")
    if a.cpp:
        failures = check_against_cpp(a.cpp, a.out, rows)
        for f in failures:
            print("check failed:", f, file=sys.stderr)
        if failures:
            return 1
        print(f"check: {len(rows)} rows x {len(COLUMNS)} columns equal the C++ program's")
    return 0


if __name__ == "__main__":
    sys.exit(main())
