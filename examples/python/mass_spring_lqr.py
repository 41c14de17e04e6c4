#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The mass-spring LQR of section 3.2.1 from Python, the core of examples/mass_spring_lqr.cpp:
the thesis's state (3.33) is uncontrollable, the proper linearization has a weak mode, and our
design (the inertial transverse velocity Z as a state, Bryson weights) flown on the two-mass
plant (Table 3.1) with the gimbal and moment limits.

    PYTHONPATH=build/release/python python3 examples/python/mass_spring_lqr.py \\
        --controller all --out results/python_mass_spring_lqr

1. Thesis: A, B as printed (v_x = 3000 m/s), Q = I, R = diag(10, 0.1): Kalman rank 1, and
   slosh.lqr() refuses the pair (ValidationError), as the thesis's LQR failed.
2. The proper linearization (slosh.design_lqr over [v_z, theta, theta_dot, s_n, s_n_dot]), one
   inner mass and two: the weak mode near lambda = 0 and the slow pole LQR leaves there.
3. Ours: the linearization in [Z, theta, theta_dot, s1, s2, s1_dot, s2_dot], Z = v_z - V theta,
   plus the -a_x theta term of Z_dot, designed at 3000 .. 4500 m/s (the same gain at every
   speed); flown as u = -K xi(x) with the exact Z = -sin(theta) v_x + cos(theta) v_z.
Writes two_mass_lqr_ours_design.csv and summary_mass_spring_lqr.csv (the C++ files) and the
runs' CSVs.

--cpp PATH runs mass_spring_lqr (PATH: its executable) with the same options into <out>/cpp and
exits with status 1 unless every design value (sections 1-3) equals the C++ one to 1e-12
relative (bit-identical: the same linearization, controllability and CARE code), and the flown
runs' summary rows and ours_peak_theta_deg equal the C++ ones to the integrator's accuracy
(reproduction_common.py, "INTEGRATION"). The flown policy, the C++ example's own SteeringLqr,
is not bound: here it is a Python callable inside slosh.Limited, integrated with CVODE's
difference-quotient Jacobian (the C++ run: automatic differentiation of SteeringLqr), another
reason for the step sequences to differ. Nothing is skipped.
"""

import argparse
import math
import sys

import numpy as np

import slosh

import reproduction_common as rc

DEG = slosh.DEG
INPUTS = [slosh.InputChannel.DELTA, slosh.InputChannel.MOMENT]
SPEEDS = [3000.0, 3500.0, 4000.0, 4500.0]  # design speeds [m/s]
WEIGHTS = dict(Z=15.0, theta=0.1, theta_dot=0.05, s=0.1, s_dot=0.3, moment=50.0)  # Bryson sizes


def printed_A(v_x=3000.0):
    """samples::printed_mass_spring_lqr_A(): state (3.33) [v_z, v_z_dot, theta, theta_dot, s1,
    s1_dot]."""
    return np.array([[0, 1, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0], [0, 0, 0, 1, 0, 0],
                     [0, 0.8704, 0, -0.8704 * v_x, -0.3826, 0], [0, 0, 0, 0, 0, 1],
                     [0, -4.4731, 0, 4.4731 * v_x, -0.2296, 0]], dtype=float)


PRINTED_B = np.array([[0, 0], [0, 0], [0, 0], [-3.6527, -0.0011], [0, 0], [-7.1777, 0.0032]])
R_THESIS = np.diag([10.0, 0.1])


def slowest(poles):
    return max(p.real for p in poles)


def our_design(vehicle, V, wt, delta_size):
    """mass_spring_lqr.cpp's our_design(): (A, B, controllability, lqr) in xi coordinates."""
    x = np.zeros(8)
    x[0] = V
    model = slosh.linearize(vehicle, x, slosh.Inputs(), [1, 2, 3, 4, 5, 6, 7], INPUTS)
    T = np.eye(7)
    T[0, 1] = -V  # Z = v_z - V theta
    A = T @ model.A @ np.linalg.inv(T)
    B = T @ model.B
    A[0, 1] -= vehicle.nominal_axial_acceleration  # Z_dot = ... - a_x theta
    scale = np.array([wt["Z"], wt["theta"], wt["theta_dot"], wt["s"], wt["s"], wt["s_dot"],
                      wt["s_dot"]])
    inv = 1.0 / scale
    Q = np.diag(inv * inv)
    input_scale = np.array([delta_size, wt["moment"]])
    inv_u = 1.0 / input_scale
    R = np.diag(inv_u * inv_u)
    rep = slosh.controllability(A, B, scale, input_scale)
    return A, B, rep, slosh.lqr(A, B, Q, R)


def steering_lqr(K):
    """SteeringLqr: u = -K xi(x) with the exact Z = -sin(theta) v_x + cos(theta) v_z."""
    K = [[float(v) for v in row] for row in K]

    def policy(t, x):
        Z = -math.sin(x[2]) * x[0] + math.cos(x[2]) * x[1]
        u = []
        for r in range(2):
            acc = K[r][0] * Z
            for c in range(1, 7):
                acc += K[r][c] * x[c + 1]
            u.append(-acc)
        return u[0], u[1]

    return policy


def design(a, vehicle, preset, limits):
    """Sections 1-3: the key,value list of two_mass_lqr_ours_design.csv and our gain."""
    kv = []
    vx = 3000.0
    At, Bt = printed_A(vx), PRINTED_B
    rep = slosh.controllability(At, Bt)
    try:
        slosh.lqr(At, Bt, np.eye(6), R_THESIS)
        failed = False
        print("1. thesis: LQR (Q = I, R = diag(10, 0.1)): unexpectedly solved")
    except slosh.ValidationError as e:
        failed = True
        print(f"1. thesis, state (3.33): Kalman rank {rep.kalman_rank} of 6; LQR fails, as in "
              f"the thesis: {e}")
    kv += [("thesis_kalman_rank", float(rep.kalman_rank)),
           ("thesis_uncontrollable", 1.0 if rep.any_uncontrollable else 0.0),
           ("thesis_lqr_failed", 1.0 if failed else 0.0)]

    p1 = preset.parameters
    p1.modes = p1.modes[:1]
    v1 = slosh.make_vehicle(p1)
    x = np.zeros(6)
    x[0] = vx
    d = slosh.design_lqr(v1, x, slosh.Inputs(), [1, 2, 3, 4, 5], INPUTS, np.eye(5), R_THESIS)
    s = slowest(d.lqr.closed_loop_poles)
    print(f"2. proper linearization, one inner mass: weakest scaled PBH value "
          f"{d.controllability.weakest_normalized_sigma_min:.3g}, slowest pole {s:.6g} 1/s "
          f"(time constant {-1.0 / s:.3g} s)")
    kv += [("proper1_weak", 1.0 if d.controllability.any_weak else 0.0),
           ("proper1_weakest_sigma", d.controllability.weakest_normalized_sigma_min),
           ("proper1_slowest_time_constant_s", -1.0 / s)]
    x = np.zeros(8)
    x[0] = vx
    d = slosh.design_lqr(vehicle, x, slosh.Inputs(), [1, 2, 3, 4, 5, 6, 7], INPUTS, np.eye(7),
                         R_THESIS)
    s = slowest(d.lqr.closed_loop_poles)
    print(f"   two inner masses: weakest scaled PBH value "
          f"{d.controllability.weakest_normalized_sigma_min:.3g}, slowest pole {s:.6g} 1/s")
    kv += [("proper2_weakest_sigma", d.controllability.weakest_normalized_sigma_min),
           ("proper2_slowest_time_constant_s", -1.0 / s)]

    wt = dict(WEIGHTS, Z=a.z_size, theta=a.theta_size)
    designs = []
    for i, V in enumerate(SPEEDS):
        A, B, rep, res = our_design(vehicle, V, wt, limits.delta_max)
        designs.append(res)
        s = slowest(res.closed_loop_poles)
        print(f"3. ours at v_x = {V:g} m/s: slowest pole {s:.4g} 1/s (time constant "
              f"{-1.0 / s:.3g} s), weakest scaled PBH value "
              f"{rep.weakest_normalized_sigma_min:.3g}" + (" (weak)" if rep.any_weak else ""))
        kv += [(f"ours_speed_{i}", V), (f"ours_slowest_pole_{i}", s),
               (f"ours_weakest_sigma_{i}", rep.weakest_normalized_sigma_min)]
    K0, K3 = designs[0].K, designs[-1].K
    spread = float(np.linalg.norm(K3 - K0) / np.linalg.norm(K0))
    print(f"   relative change of K from 3000 to 4500 m/s: {spread:.2g}")
    kv.append(("ours_K_relative_spread", spread))
    kv += [(f"ours_K_{r + 1}_{c + 1}", K0[r, c]) for r in range(2) for c in range(7)]
    return kv, K0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    rc.add_common_options(ap, ["none", "lqr", "all"], "lqr", 0.5, "m", "mass_spring_lqr",
                          "results/python_mass_spring_lqr")
    ap.add_argument("--z-size", type=float, default=WEIGHTS["Z"],
                    help="our design: size of Z in Q [m/s]")
    ap.add_argument("--theta-size", type=float, default=WEIGHTS["theta"],
                    help="our design: size of theta in Q [rad]")
    a = ap.parse_args()
    rc.check_common(ap, a)
    if not (a.z_size > 0 and a.theta_size > 0):
        ap.error("--z-size and --theta-size must be > 0")
    program = "mass_spring_lqr"
    a.out.mkdir(parents=True, exist_ok=True)
    preset = slosh.presets.avum_two_mass()
    vehicle = slosh.make_vehicle(preset.parameters)
    limits = rc.limits_of(a)
    kv, K = design(a, vehicle, preset, limits)
    kw = rc.simulation_kwargs(a, 1.0)

    def check(fly):  # the check run of the comparison (--cpp): 10x tighter tolerances
        return fly(rc.tighter(kw)) if a.cpp else None

    done, flown = [], []
    if a.controller in ("none", "all"):
        def fly_none(k):
            return slosh.simulate(vehicle, slosh.FixedInputs(), preset.x0, a.t_end, **k)
        done.append(rc.Run("two_mass_none", "physical", "open loop, delta = 0, M = 0",
                           fly_none(kw), "integration", "FixedInputs", check(fly_none)))
    if a.controller in ("lqr", "all"):
        policy = slosh.Limited(steering_lqr(K), limits)

        def fly_lqr(k):
            return slosh.simulate(vehicle, policy, preset.x0, a.t_end, **k)
        run = rc.Run("two_mass_lqr_ours", "physical",
                     f"OUR LQR (inertial transverse velocity Z as a state), physical plant, "
                     f"|delta| <= {a.gimbal_limit:.4g} deg, |M| <= {a.moment_limit:.4g} N m",
                     fly_lqr(kw), "integration", "Limited(Python callable)", check(fly_lqr))
        done.append(run)

        def peak_theta(tr):
            return float(np.abs(tr.x[:, 2]).max()) / DEG

        peak = peak_theta(run.traj)
        k = int(np.argmax(np.abs(run.traj.x[:, 2])))
        print(f"The manoeuvre: the vehicle pitches to |theta| = {peak:.3g} deg (t = "
              f"{run.traj.t[k]:.3g} s) so that the thrust turns the velocity vector, then "
              "returns as Z decays with the slow pole.")
        kv.append(("ours_peak_theta_deg", peak))
        flown.append(("ours_peak_theta_deg", run, peak,
                      peak_theta(run.check) if run.check is not None else math.nan))
    rc.write_key_values(a.out / "two_mass_lqr_ours_design.csv", kv)
    rows = [rc.summary_row(r, vehicle.mode_count, 1.0, a.slosh_bound, "m") for r in done]
    for r in done:
        rc.write_run_csv(a.out, r, a)
    rc.write_summary(a.out, program, rows)
    rc.print_summary(program, rows)
    print(f"wrote {a.out / 'two_mass_lqr_ours_design.csv'}, summary_{program}.csv and "
          f"{len(done)} run CSVs")
    if not a.cpp:
        return 0
    cmp = rc.Comparison()
    cpp_out = a.out / "cpp"
    args = rc.common_cpp_args(a) + ["--z-size", repr(a.z_size), "--theta-size",
                                    repr(a.theta_size)]
    problem = rc.run_cpp(a.cpp, args, cpp_out)
    if problem:
        cmp.fail(problem)
        return cmp.report(program)
    design_csv = "two_mass_lqr_ours_design.csv"
    flown_keys = [f[0] for f in flown]
    cmp.key_values(design_csv, [(k, v) for k, v in kv if k not in flown_keys],
                   cpp_out / design_csv, skipped=flown_keys)
    theirs = {r["key"]: float(r["value"]) for r in rc.read_csv_rows(cpp_out / design_csv)}
    for key, run, value, value_check in flown:
        cmp.integration_value(f"{design_csv}: {key}", run, key, value, theirs[key], a, 1.0 / DEG,
                               value_check)
    cmp.summary_rows(done, rows, rc.read_csv_rows(cpp_out / f"summary_{program}.csv"), a,
                     skipped=(), slosh_scale=1.0)
    return cmp.report(f"{design_csv} and summary_{program}.csv")


if __name__ == "__main__":
    sys.exit(main())
