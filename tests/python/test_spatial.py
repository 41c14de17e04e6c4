# SPDX-License-Identifier: MIT
"""slosh.spatial, the 3-D vehicle from Python (issue #29), against independent references: the
planar model as its special case, the conservation laws, central differences of the equations
of motion, a margin derived by hand, the mass balance of a draining tank, and the bit-for-bit
equality of the C++ and the Python-callable paths (one compiled stepper runs both)."""

import math

import numpy as np
import pytest

import slosh

sp = slosh.spatial
DEG = math.pi / 180.0


def symmetric_vehicle(F=20000.0, damping=True):
    """A vehicle with both element kinds on its axis: a pendulum tank aft of the mass centre and
    a spring-mass tank forward of it (roll decouples from pitch and yaw at rest)."""
    body = sp.RigidBody(m=1000.0, inertia=np.diag([400.0, 3000.0, 3000.0]),
                        centre=np.array([0.2, 0.0, 0.0]), F=F, engine=np.array([-2.0, 0.0, 0.0]))
    pend = sp.SphericalPendulumParameters(m=60.0, a=0.4, I=0.5, epsilon=3.0 if damping else 0.0,
                                          hinge=np.array([0.1, 0.0, 0.0]))
    spring = sp.SpringMass2DParameters(m=40.0, k_z=800.0, k_y=800.0,
                                       c_z=20.0 if damping else 0.0,
                                       c_y=20.0 if damping else 0.0, I=0.2,
                                       rest=np.array([0.0, 0.0, 0.0]))
    fuel = sp.Tank("fuel", np.array([-0.6, 0.0, 0.0]), sp.FixedMass(200.0),
                   [sp.Element.make_pendulum(pend)])
    ox = sp.Tank("ox", np.array([0.9, 0.0, 0.0]), sp.FixedMass(150.0),
                 [sp.Element.make_spring_mass(spring)])
    return sp.Vehicle(body, [fuel, ox])


def disturbed_state(v):
    x = v.rest_state(sp.quaternion_from_euler(0.02, 0.05, -0.03))
    x[0:3] = [100.0, 2.0, -1.0]
    x[3:6] = [0.05, -0.02, 0.03]
    x[10] = 0.1  # psi_1
    x[11] = -0.05  # phi_1
    x[12] = 0.02  # s_z_2
    x[15] = 0.03  # phi_1_dot
    return x


def test_the_planar_model_is_the_special_case():
    # Provenance: docs/theory-spatial.md, the planar vehicle is the spatial one in the pitch
    # plane (C++ test SpatialPlanar.ClosedLoopBurnsEqualThePlanarOnes). The two runs use
    # different Jacobians (the planar one automatic, the spatial one difference quotients), so
    # they agree to the integration tolerance, not bit for bit.
    preset = slosh.presets.avum_two_mass()
    planar = slosh.make_vehicle(preset.parameters)
    x0 = np.array(preset.x0)
    pd = slosh.PdAttitude.tuned(planar, x0, 0.3, 0.7)
    tol = dict(rtol=1e-11, atol=1e-12, count=60)
    tp = slosh.simulate(planar, pd, x0, 60.0, **tol)
    vs = sp.from_planar(preset.parameters, 150.0)
    run = sp.simulate(vs, sp.PitchPlanePolicy(pd), sp.spatial_state(x0), 60.0, **tol)
    xs = np.array([sp.planar_state(x) for x in run.trajectory.x])
    assert xs.shape == tp.x.shape
    scale = np.maximum(np.max(np.abs(tp.x), axis=0), 1e-3)
    assert np.max(np.abs(xs - tp.x) / scale) < 1e-6
    # nothing leaves the pitch plane
    assert np.max(np.abs(run.trajectory.column("v_y"))) < 1e-9
    assert np.max(np.abs(run.trajectory.column("delta_y"))) < 1e-12


def test_energy_and_momenta_are_conserved_without_thrust_and_damping():
    # Provenance: no external force or moment and no dissipation: E, the inertial linear
    # momentum and the inertial angular momentum about the mass centre are constants.
    v = symmetric_vehicle(F=0.0, damping=False)
    x0 = disturbed_state(v)
    run = sp.simulate(v, sp.Inputs(), x0, 20.0, rtol=1e-11, atol=1e-12, count=40)
    X = run.trajectory.x
    E = np.array([v.energy(x) for x in X])
    P = np.array([v.momentum(x).inertial for x in X])
    H = np.array([v.momentum(x).angular_inertial for x in X])
    assert np.ptp(E) < 1e-8 * abs(E[0])
    assert np.max(np.abs(P - P[0])) < 1e-8 * np.linalg.norm(P[0])
    assert np.max(np.abs(H - H[0])) < 1e-7 * np.linalg.norm(H[0])
    assert run.max_quaternion_norm_error < 1e-9


def test_damping_only_removes_energy():
    # Provenance: dE/dt = -dissipation <= 0 without thrust and moment (Vehicle.power).
    v = symmetric_vehicle(F=0.0, damping=True)
    x0 = disturbed_state(v)
    run = sp.simulate(v, sp.Inputs(), x0, 20.0, rtol=1e-11, atol=1e-12, count=200)
    E = np.array([v.energy(x) for x in run.trajectory.x])
    assert np.all(np.diff(E) <= 1e-9 * E[0])
    assert E[-1] < E[0] - 1e-3
    assert all(v.dissipation(x) >= 0.0 for x in run.trajectory.x)


def test_mass_matrix_is_symmetric_positive_definite():
    v = symmetric_vehicle()
    M = v.mass_matrix(disturbed_state(v))
    assert M.shape == (6 + v.coordinate_count, 6 + v.coordinate_count)  # [v, w, eta_dot]
    assert np.allclose(M, M.T, rtol=0, atol=1e-12 * np.max(np.abs(M)))
    assert np.min(np.linalg.eigvalsh(M)) > 0.0


def test_automatic_open_loop_equals_central_differences():
    # Provenance: the Vehicle's open loop is differentiated automatically (slosh::compiled); here
    # central differences of Vehicle.derivative in the attitude-error coordinates z (rows of v, w
    # and the slosh states; theta's rows are kinematic).
    v = symmetric_vehicle()
    x0 = disturbed_state(v)
    u0 = sp.Inputs(0.01, -0.02, np.array([5.0, 0.0, 0.0]))
    ss = sp.open_loop_state_space(v, x0, u0)
    A, B = np.asarray(ss.A), np.asarray(ss.B)
    z0 = sp.attitude_error_of_state(x0)
    nz = z0.size
    rows = [r for r in range(nz) if not 6 <= r < 9]
    xrow = [r if r < 6 else r + 1 for r in rows]

    def f(z, u):
        return v.derivative(sp.state_of_attitude_error(x0, z), u)[xrow]

    for j in range(nz):
        h = 1e-6 * max(1.0, abs(z0[j]))
        zp, zm = z0.copy(), z0.copy()
        zp[j] += h
        zm[j] -= h
        col = (f(zp, u0) - f(zm, u0)) / (2 * h)
        assert np.allclose(A[rows, j], col, rtol=1e-5, atol=1e-6), j
    uv = sp.input_vector(u0)
    for c in range(5):
        h = 1e-6 * max(1.0, abs(uv[c]))
        up, um = uv.copy(), uv.copy()
        up[c] += h
        um[c] -= h
        mk = lambda w: sp.Inputs(w[0], w[1], w[2:5])  # noqa: E731
        col = (f(z0, mk(up)) - f(z0, mk(um))) / (2 * h)
        assert np.allclose(B[rows, c], col, rtol=1e-5, atol=1e-8), c


def test_roll_rate_damping_has_the_margins_of_an_integrator():
    # Provenance (derived by hand): with the tanks on the axis the roll axis decouples at rest,
    # and PdAttitude's roll-rate damping M_x = -kd w_x, kd = 1 / (b_roll T), closes the loop
    # L(s) = 1 / (T s): crossover 1/T, phase margin 90 deg, delay margin (pi/2) T, and disk
    # margin 2 (S - 1/2 = (s - k) / (2 (s + k)) has magnitude 1/2 at every frequency).
    v = symmetric_vehicle()
    x0 = v.rest_state()
    x0[0] = 100.0
    T = 8.0
    pd = sp.PdAttitude.tuned(v, x0, sp.PdAttitude.Tuning(roll_time=T))
    loop = sp.loop_at_actuator_state_space(v, pd, x0)
    roll = [c for c in sp.channel_margins(loop) if c.channel == sp.Channel.ROLL_MOMENT][0].margins
    assert roll.phase_margin_deg == pytest.approx(90.0, abs=1e-4)
    assert roll.delay_margin == pytest.approx(0.5 * math.pi * T, rel=1e-5)
    assert roll.disk_alpha == pytest.approx(2.0, rel=1e-5)
    poles = sp.label_poles(sp.closed_loop_state_space(loop))
    roll_poles = [p for p in poles if p.mode == "rigid roll" and abs(p.value) > 1e-9]
    assert roll_poles and roll_poles[0].value.real == pytest.approx(-1.0 / T, rel=1e-6)


def test_a_python_callable_flies_the_same_run_as_the_builtin_policy():
    # One compiled stepper (spatial::Policy is type-erased): the same inputs at every
    # evaluation give the same run, bit for bit.
    case = sp.avum_case()
    v = case.vehicle
    x0 = sp.avum_initial_state(v)
    pd = sp.PdAttitude.tuned(v, x0)
    a = sp.simulate(v, pd, x0, 30.0)
    b = sp.simulate(v, lambda t, x: pd(t, x), x0, 30.0)
    c = sp.simulate(v, lambda t, x: tuple(sp.input_vector(pd(t, x))), x0, 30.0)
    assert np.array_equal(a.trajectory.x, b.trajectory.x)
    assert np.array_equal(a.trajectory.x, c.trajectory.x)
    assert a.trajectory._released_interval[0] > 0.0  # the built-in run held no GIL
    assert a.trajectory.output_names == ["delta_p", "delta_y", "M_x", "M_y", "M_z"]
    assert a.trajectory.table().shape == (len(a.trajectory), 1 + v.state_size + 5)


def test_lyapunov_law_through_the_exact_inversion_decreases_v():
    # Provenance: SpatialLyapunov guarantees V_dot = -p1 M1 |v_perp|^2 - M2 |w|^2 wherever the
    # inversion is feasible and no limit acts (docs/theory.md section 13).
    v = symmetric_vehicle()
    x0 = disturbed_state(v)
    law = sp.SpatialLyapunov()
    act = sp.Actuated(v, law)
    run = sp.simulate(v, act, x0, 10.0, count=50)
    checked = 0
    for t, x in zip(run.trajectory.t, run.trajectory.x):
        a = act.actuation(t, x)
        if a.limited() or not a.exact.feasible:
            continue
        xdot = v.derivative(x, a.inputs)
        assert law.V_dot(x, xdot) == pytest.approx(law.V_dot_guaranteed(x), rel=1e-6, abs=1e-9)
        checked += 1
    assert checked > 40  # no limit acts here: (nearly) every sample is checked


def test_pid_plant_integrates_the_pointing_error():
    # Provenance: WithAttitudeIntegral's z_y' = e_y (no anti-windup): its state equals the
    # trapezoid integral of attitude_error()'s e_y over the samples.
    v = symmetric_vehicle()
    x0 = disturbed_state(v)
    pid = sp.PidAttitude.tuned(v, x0)
    plant = pid.plant(v)
    assert plant.state_names[-2:] == ["z_y", "z_z"]
    run = sp.simulate(plant, pid, plant.initial_state(x0), 20.0, count=4000, rtol=1e-10)
    tr = run.trajectory
    q = tr.x[:, 6:10]
    e = np.array([sp.attitude_error(qq) for qq in q])
    z = np.concatenate([[0.0], np.cumsum(0.5 * (e[1:, 1] + e[:-1, 1]) * np.diff(tr.t))])
    assert np.max(np.abs(tr.column("z_y") - z)) < 1e-5 * max(1e-3, np.max(np.abs(z)))
    with pytest.raises(slosh.ValidationError, match="x.size"):
        pid(0.0, x0)  # the law's state includes the integrals


def test_servo_rate_never_exceeds_its_limit():
    v = symmetric_vehicle()
    x0 = disturbed_state(v)
    pd = sp.PdAttitude.tuned(v, x0, sp.PdAttitude.Tuning(omega=1.0))
    g = sp.RateLimitedGimbal(v, rate_max=0.02, tau=0.05)
    run = sp.simulate(g, pd, g.initial_state(x0), 5.0, count=500, rtol=1e-10)
    tr = run.trajectory
    rate = np.diff(tr.column("delta_p_gimbal")) / np.diff(tr.t)
    assert np.max(np.abs(rate)) <= 0.02 * (1 + 1e-6)
    assert np.max(np.abs(rate)) > 0.019  # the limit acted
    assert tr.output_names[-2:] == ["delta_p_cmd", "delta_y_cmd"]
    with pytest.raises(TypeError, match="Vehicle"):
        sp.RateLimitedGimbal(g, 0.1)


def test_a_draining_tank_ends_the_run_at_burn_out():
    # Provenance: m_F' = -q exactly (DepletingVehicle), and the run ends when m_F reaches the
    # tank's residual mass: at t = (m_full - residual) / q.
    table = slosh.tanks.PropellantTable.cylinder(0.5, 1.5, 1000.0, 1, 50.0, 500.0, samples=33)
    q = 2.0
    tank = sp.DepletingTank("fuel", np.array([-1.0, 0.0, 0.0]), table,
                            slosh.tanks.PropellantFlow.constant(q))
    tank.residual_mass = 60.0
    dry = sp.RigidBody(m=800.0, inertia=np.diag([300.0, 2000.0, 2000.0]), F=10000.0,
                       engine=np.array([-2.0, 0.0, 0.0]))
    v = sp.DepletingVehicle(dry, [tank])
    assert v.state_names[-1] == "m_F_fuel"
    x0 = v.initial_state(v.vehicle_at(v.full_masses()).rest_state(), v.full_masses())
    run = sp.simulate(v, sp.Inputs(), x0, 1000.0, dt=1.0)
    tr = run.trajectory
    assert run.burned_out_tank == 0
    assert tr.t[-1] == pytest.approx((500.0 - 60.0) / q, rel=1e-9)
    assert np.allclose(tr.column("m_F_fuel"), 500.0 - q * tr.t, rtol=0, atol=1e-8)
    with pytest.raises(slosh.ValidationError, match="stop_at_root"):
        sp.simulate(v, sp.Inputs(), x0, 10.0, stop_at_root=False)


def test_bad_input_names_the_field():
    p = sp.SphericalPendulumParameters(m=-1.0, a=0.5)
    body = sp.RigidBody(m=100.0, inertia=np.eye(3))
    with pytest.raises(slosh.ValidationError, match=r"tanks\[0\]\.elements\[0\]\.pendulum\.m"):
        sp.Vehicle(body, [sp.Tank("t", elements=[sp.Element.make_pendulum(p)])])
    v = symmetric_vehicle()
    x0 = disturbed_state(v)
    with pytest.raises(slosh.ValidationError, match="x0"):
        sp.simulate(v, sp.Inputs(), x0[:-1], 1.0)
    with pytest.raises(TypeError, match="five numbers"):
        sp.simulate(v, lambda t, x: (0.0, 0.0), x0, 1.0)
    with pytest.raises(TypeError, match="spatial policy"):
        sp.simulate(v, 3.0, x0, 1.0)
    with pytest.raises(TypeError, match="plant"):
        sp.simulate(slosh.make_vehicle(slosh.presets.avum_two_mass().parameters), sp.Inputs(),
                    x0, 1.0)
    with pytest.raises(TypeError, match="slosh_bound"):
        sp.simulate(v, sp.Inputs(), x0, 1.0, slosh_bound=0.1)
    with pytest.raises(ZeroDivisionError):  # a Python policy's own error, itself
        sp.simulate(v, lambda t, x: 1 / 0, x0, 1.0)


def test_lqr_design_and_policy():
    # The LQR closes the loop it was designed on: the linear closed loop's poles equal the
    # design's (the policy's gain read back by central differences).
    v = symmetric_vehicle()
    x0 = v.rest_state()
    x0[0] = 100.0
    states = [3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16]  # w, theta, the slosh states
    inputs = [sp.Channel.PITCH_GIMBAL, sp.Channel.YAW_GIMBAL, sp.Channel.ROLL_MOMENT]
    d = sp.design_lqr(v, x0, sp.Inputs(), states, inputs, np.eye(len(states)),
                      np.diag([10.0, 10.0, 1e-4]))
    pol = sp.LqrPolicy(d)
    cl = sp.closed_loop_state_space(v, pol, x0)
    designed = np.sort_complex(np.asarray(d.lqr.closed_loop_poles))
    A = np.asarray(cl.A)
    keep = [s for s in states]  # z indices: the states the design used
    got = np.sort_complex(np.linalg.eigvals(A[np.ix_(keep, keep)]))
    assert np.allclose(got, designed, rtol=1e-5, atol=1e-7)


@pytest.mark.skipif(not hasattr(slosh, "campaign"), reason="built without nlohmann-json")
def test_vehicle_json_and_the_avum_scenario():
    # A vehicle file (vehicle_json.hpp's format) and its refusal of a missing field.
    text = """{"body": {"m": 975, "inertia": [150, 400, 400], "centre": [-0.6, 0, 0],
                        "F": 2450, "engine": [-1.8, 0, 0]},
               "tanks": [{"name": "ox", "centre": [0.95, 0.45, 0],
                          "shape": {"type": "cylinder", "radius": 0.25, "fill_height": 0.5,
                                    "x_bottom": -0.25, "density": 1440, "modes": 1,
                                    "element": "spring_mass_2d", "damping_ratio": 0.05}}]}"""
    v = sp.parse_vehicle_json(text)
    assert v.element_count == 1 and v.tanks[0].name == "ox"
    with pytest.raises(slosh.ValidationError, match="body.inertia"):
        sp.parse_vehicle_json('{"body": {"m": 1}}')
    # The built-in scenario's run, measured from Python, is the campaign's record.
    sc = slosh.campaign
    scenario = sp.avum_scenario()
    assert scenario.name == "spatial_avum"
    rec, tr = sc.run_one(scenario, sc.DispersionSpec(), 1, 0)
    m = sp.CampaignMeasures(sp.avum_case().vehicle).metrics(tr)
    assert m.theta_end_deg == rec.metrics.theta_end_deg
    assert m.peak_slosh == rec.metrics.peak_slosh


def test_keywords_copies_and_lifetimes():
    import gc

    p = sp.SphericalPendulumParameters(m=1.0, a=2.0, I=3.0, epsilon=4.0)
    assert (p.m, p.a, p.I, p.epsilon) == (1.0, 2.0, 3.0, 4.0)
    q = sp.SpringMass2DParameters(m=1.0, k_z=2.0, k_y=3.0, c_z=4.0, c_y=5.0, I=6.0)
    assert (q.m, q.k_z, q.k_y, q.c_z, q.c_y, q.I) == (1.0, 2.0, 3.0, 4.0, 5.0, 6.0)
    # an immutable vehicle hands out copies: writing to one changes nothing
    v = symmetric_vehicle()
    b = v.body
    b.m = 1.0
    assert v.body.m == 1000.0
    # the wrapped plants and the policies keep what they were made from alive
    g = sp.RateLimitedGimbal(symmetric_vehicle(), 0.1)
    act = sp.Actuated(symmetric_vehicle(), sp.SpatialLyapunov())
    pid = sp.PidAttitude.tuned(symmetric_vehicle(), symmetric_vehicle().rest_state())
    plant = pid.plant(symmetric_vehicle())
    gc.collect()
    x0 = disturbed_state(g.vehicle)
    assert len(sp.simulate(g, sp.Inputs(), g.initial_state(x0), 1.0).trajectory) > 1
    assert len(sp.simulate(act.plant, act, x0, 1.0).trajectory) > 1
    assert len(sp.simulate(plant, pid, plant.initial_state(x0), 1.0).trajectory) > 1


def test_a_policy_for_another_plant_or_no_spatial_policy_is_refused():
    v = symmetric_vehicle()
    x0 = disturbed_state(v)
    act = sp.Actuated(symmetric_vehicle(), sp.SpatialLyapunov())  # made for another vehicle
    with pytest.raises(slosh.ValidationError, match="another plant"):
        sp.simulate(v, act, x0, 1.0)
    with pytest.raises(TypeError, match="Actuated"):
        sp.simulate(v, sp.SpatialLyapunov(), x0, 1.0)
    with pytest.raises(TypeError, match="PitchPlanePolicy"):
        sp.simulate(v, slosh.FixedInputs(), x0, 1.0)
    with pytest.raises(TypeError, match="planar SimulationOptions"):
        sp.simulate(v, sp.Inputs(), x0, options=slosh.SimulationOptions())
