# SPDX-License-Identifier: MIT
"""The planar plants around a vehicle from Python: the rate-limited gimbal servo, the Pade
delay, the PID and its integral state, actuator errors and the depleting tank (plants.cpp).
Each reference says where it comes from: a closed form of the plant's own equations (its
header's comment), the tuning rule, or a balance the physics must satisfy."""
import math

import numpy as np
import pytest

import slosh

TWO = slosh.presets.avum_two_mass()


@pytest.fixture(scope="module")
def vehicle():
    return slosh.make_vehicle(TWO.parameters)


@pytest.fixture(scope="module")
def x0():
    return np.array(TWO.x0)


@pytest.fixture(scope="module")
def trim(vehicle, x0):
    t = np.zeros(vehicle.state_size)
    t[0] = x0[0]
    return t


# --- RateLimitedGimbal -----------------------------------------------------------------------


def test_gimbal_derivative_is_the_vehicles_under_the_servo_angle_then_the_clamped_rate(vehicle, x0):
    # Provenance: rate_limited_gimbal.hpp, delta_g_dot = clamp((delta_cmd - delta_g)/tau, +-r).
    g = slosh.RateLimitedGimbal(vehicle, rate_max=0.2, tau=0.05)
    assert g.state_names == vehicle.state_names + ["gimbal_angle"]
    assert g.state_size == vehicle.state_size + 1 and g.rate_max == 0.2 and g.vehicle is vehicle
    x = np.append(x0, 0.003)
    for cmd, rate in [(0.005, (0.005 - 0.003) / 0.05), (0.1, 0.2), (-0.1, -0.2)]:
        xd = g.derivative(x, slosh.Inputs(cmd, 7.0))
        assert xd[-1] == pytest.approx(rate, rel=1e-15)
        np.testing.assert_array_equal(xd[:-1], vehicle.derivative(x0, slosh.Inputs(0.003, 7.0)))
        u = g.actual_inputs(x, slosh.Inputs(cmd, 7.0))
        assert (u.delta, u.M) == (0.003, 7.0)
    assert g.energy(x) == vehicle.energy(x0)
    with pytest.raises(slosh.ValidationError, match="rate_max"):
        slosh.RateLimitedGimbal(vehicle, rate_max=0.0)
    with pytest.raises(slosh.ValidationError, match="gimbal"):
        g.check_state(np.append(x0, 2.0))


def test_gimbal_ramps_at_its_rate_limit_in_flight(vehicle, x0):
    # Provenance: with delta_cmd = 0.1 rad and delta_g(0) = 0 the servo rate
    # (0.1 - delta_g)/0.05 exceeds 0.2 rad/s while delta_g < 0.09, so delta_g(t) = 0.2 t there.
    g = slosh.RateLimitedGimbal(vehicle, rate_max=0.2)
    tr = slosh.simulate(g, slosh.FixedInputs(0.1, 0.0), np.append(x0, 0.0), 0.4, dt=0.05)
    np.testing.assert_allclose(tr.column("gimbal_angle"), 0.2 * tr.t, rtol=0, atol=1e-9)
    np.testing.assert_allclose(tr.actual[:, 0], tr.column("gimbal_angle"), rtol=0, atol=0)
    # A Python callable flies the same plant (the whole plant state, gimbal angle last)
    seen = []

    def policy(t, x):
        seen.append(x.size)
        return (0.1, 0.0)

    tc = slosh.simulate(g, policy, np.append(x0, 0.0), 0.4, dt=0.05)
    assert set(seen) == {g.state_size}
    np.testing.assert_allclose(tc.x, tr.x, rtol=1e-5, atol=1e-7)
    # the deprecated C++ alias GimbalServo
    with pytest.warns(DeprecationWarning, match="RateLimitedGimbal"):
        assert slosh.GimbalServo is slosh.RateLimitedGimbal


# --- PadeDelay -------------------------------------------------------------------------------


def test_pade_coefficients_and_the_approximants_frequency_response(vehicle, x0):
    # Provenance: c_k = (2n - k)! n! / ((2n)! k! (n - k)!) (pade_delay.hpp); n = 2: 1, 1/2, 1/12.
    np.testing.assert_allclose(slosh.pade_coefficients(2), [1.0, 0.5, 1.0 / 12.0], rtol=1e-15)
    tau, n = 0.2, 4
    d = slosh.PadeDelay(vehicle, tau, n)
    assert d.delay == tau and d.order == n
    assert d.state_names[-n:] == [f"delay_{k}" for k in range(1, n + 1)]
    # The approximant's (A, B, C, D) from its own equations, which are linear in (z, delta_cmd):
    # z_dot = A z + B delta_cmd, the vehicle's angle C z + D delta_cmd.
    nv = vehicle.state_size
    base = np.append(x0, np.zeros(n))

    def zdot(z, u):
        x = base.copy()
        x[nv:] = z
        return d.derivative(x, slosh.Inputs(u, 0.0))[nv:], d.actual_inputs(x, slosh.Inputs(u, 0.0)).delta

    A = np.column_stack([zdot(np.eye(n)[k], 0.0)[0] for k in range(n)])
    B = zdot(np.zeros(n), 1.0)[0]
    C = np.array([zdot(np.eye(n)[k], 0.0)[1] for k in range(n)])
    D = zdot(np.zeros(n), 1.0)[1]
    # The header's claim: error below 2e-6 for omega tau <= 1.5 at order 4.
    for w in np.linspace(0.1, 1.5 / tau, 15):
        s = 1j * w
        H = C @ np.linalg.solve(s * np.eye(n) - A, B) + D
        assert abs(H - np.exp(-s * tau)) < 2e-6
    with pytest.raises(slosh.ValidationError, match="order"):
        slosh.PadeDelay(vehicle, tau, 9)


def test_delay_costs_the_phase_omega_c_tau_at_the_crossover(vehicle, trim):
    # Provenance: a delay tau multiplies L(j omega) by exp(-j omega tau): the gain crossover
    # stays and the phase margin drops by omega_c tau (rad); the Pade approximant of order 4 is
    # within 2e-6 of exp(-j omega tau) there (test above).
    pd = slosh.PdAttitude.tuned(vehicle, trim, 0.5, 0.7)
    tau = 0.3
    d = slosh.PadeDelay(vehicle, tau)
    ch = slosh.InputChannel.DELTA
    m0 = slosh.loop_margins(slosh.loop_transfer(slosh.loop_at_actuator_state_space(vehicle, pd, trim), ch))
    xd = np.append(trim, np.zeros(d.order))
    md = slosh.loop_margins(slosh.loop_transfer(slosh.loop_at_actuator_state_space(d, pd, xd), ch))
    assert md.phase_margin_omega == pytest.approx(m0.phase_margin_omega, rel=1e-6)
    drop = math.degrees(m0.phase_margin_omega * tau)
    assert md.phase_margin_deg == pytest.approx(m0.phase_margin_deg - drop, abs=1e-3)
    cl = slosh.closed_loop_state_space(d, pd, xd)
    assert cl.A.shape == (d.state_size, d.state_size)
    ol = slosh.open_loop_state_space(d, xd)
    assert ol.A.shape == (d.state_size, d.state_size)
    tr = slosh.simulate(d, pd, xd, 1.0, dt=0.5)
    assert tr.x.shape[1] == d.state_size
    with pytest.raises(TypeError, match="built-in policy"):
        slosh.closed_loop_state_space(d, lambda t, x: (0.0, 0.0), xd)


# --- PID -------------------------------------------------------------------------------------


def test_tuned_pid_gains_follow_the_tuning_rule(vehicle, trim):
    # Provenance: pid_attitude.hpp, kd = (2 zeta + r) omega / b, kp = (1 + 2 zeta r) omega^2 / b,
    # ki = r omega^3 / b; PdAttitude.tuned's kp = omega^2 / b gives b by the same difference.
    w, z, r = 0.5, 0.7, 0.3
    b = w * w / slosh.PdAttitude.tuned(vehicle, trim, w, z).kp
    pid = slosh.tuned_pid_attitude(vehicle, trim, w, z, r)
    g = pid.gains
    assert g.kd == pytest.approx((2 * z + r) * w / b, rel=1e-12)
    assert g.kp == pytest.approx((1 + 2 * z * r) * w * w / b, rel=1e-12)
    assert g.ki == pytest.approx(r * w**3 / b, rel=1e-12)
    # default anti-windup T_t = sqrt(T_i T_d), T_i = kp/ki, T_d = kd/kp
    assert pid.tracking_time == pytest.approx(math.sqrt(g.kp / g.ki * g.kd / g.kp), rel=1e-15)
    same = slosh.PidAttitude.tuned(vehicle, trim, w, z, r)
    assert (same.gains.kp, same.gains.ki, same.gains.kd) == (g.kp, g.ki, g.kd)


def test_rigid_pid_loop_has_the_tuning_poles(vehicle, trim):
    # Provenance: the frozen-fuel pitch loop is theta_ddot = b delta, and the law was tuned to
    # give it (s + r omega)(s^2 + 2 zeta omega s + omega^2).
    w, z, r = 0.5, 0.7, 0.3
    rigid = slosh.FrozenFuel(vehicle)
    pid = slosh.tuned_pid_attitude(rigid, trim[:4], w, z, r)
    plant = pid.plant()
    assert plant.state_names == rigid.state_names + ["theta_integral"] and plant.inner is rigid
    cl = slosh.closed_loop_state_space(plant, pid, pid.initial_state(trim[:4]))
    poles = np.linalg.eigvals(cl.A)
    want = [-r * w, complex(-z * w, w * math.sqrt(1 - z * z)), complex(-z * w, -w * math.sqrt(1 - z * z))]
    for p in want:
        assert np.min(np.abs(poles - p)) < 1e-6 * w
    L = slosh.loop_transfer(slosh.loop_at_actuator_state_space(plant, pid, pid.initial_state(trim[:4])),
                            slosh.InputChannel.DELTA)
    assert slosh.loop_margins(L).closed_loop_stable
    ol = slosh.open_loop_state_space(plant, pid.initial_state(trim[:4]))
    assert ol.A.shape == (5, 5)


def test_pid_integral_state_integrates_the_attitude_error_in_flight(vehicle, x0):
    # Provenance: z_dot = theta - theta_ref while the gimbal is inside its limit (PidLaw), so
    # z(t) is the integral of the sampled theta (Simpson's rule on a fine output grid, error
    # O(dt^4)).
    pid = slosh.tuned_pid_attitude(vehicle, x0, 0.5, 0.7, 0.3, theta_ref=0.01)
    plant = pid.plant()
    tr = slosh.simulate(plant, pid, pid.initial_state(x0), 20.0, dt=0.01)
    assert not tr.saturated.any()
    e = tr.column("theta") - 0.01
    z = tr.column("theta_integral")
    h = 0.01
    simpson = np.concatenate([[0.0], np.cumsum(h / 3 * (e[0:-2:2] + 4 * e[1:-1:2] + e[2::2]))])
    np.testing.assert_allclose(z[::2], simpson, rtol=0, atol=1e-8 * np.max(np.abs(z)))
    # the law's pieces
    law = pid.law
    assert law.integral_rate(0.02, 0.0, 0.0) == pytest.approx(0.01, rel=1e-15)
    assert law.clamp(10.0) == law.delta_max
    th, thd, zz = 0.012, -0.001, 0.3
    u = pid(0.0, np.append(x0[:2].tolist() + [th, thd] + list(x0[4:]), zz))
    assert u.delta == pytest.approx(law.clamp(law.command(th, thd, zz)), rel=1e-15) and u.M == 0.0


def test_pid_over_the_gimbal_servo_and_its_refusals(vehicle, x0, trim):
    # Provenance: rate_limited_gimbal.hpp, |delta_g_dot| <= rate_max; from x0's attitude error
    # the PID asks for more than 0.05 rad/s, so the servo runs at its limit for a while.
    g = slosh.RateLimitedGimbal(vehicle, 0.05)
    # the servo's plant has no direct pitch authority: tune on the vehicle, pass the gains (C++)
    with pytest.raises(slosh.ValidationError, match="tune on its vehicle"):
        slosh.tuned_pid_attitude(g, np.append(trim, 0.0), 0.5, 0.7, 0.3)
    pid = slosh.PidAttitude(g, slosh.tuned_pid_attitude(vehicle, trim, 0.5, 0.7, 0.3).gains)
    plant = pid.plant()
    assert plant.state_names[-2:] == ["gimbal_angle", "theta_integral"]
    tr = slosh.simulate(plant, pid, pid.initial_state(np.append(x0, 0.0)), 10.0, dt=0.01)
    rates = np.abs(np.diff(tr.column("gimbal_angle")) / 0.01)
    assert np.all(rates <= 0.05 + 1e-9) and rates.max() > 0.05 * (1 - 1e-6)
    with pytest.raises(TypeError, match="RateLimitedGimbal"):
        slosh.closed_loop_state_space(plant, pid, pid.initial_state(np.append(trim, 0.0)))
    with pytest.raises(TypeError, match="PidAttitude"):
        slosh.simulate(plant, slosh.FixedInputs(0.0, 0.0), pid.initial_state(np.append(x0, 0.0)), 1.0)
    other = slosh.tuned_pid_attitude(vehicle, trim, 0.5, 0.7)
    with pytest.raises(slosh.ValidationError, match="another plant"):
        slosh.simulate(plant, other, pid.initial_state(np.append(x0, 0.0)), 1.0)
    law = pid.law
    law.theta_ref = 0.01
    with pytest.raises(slosh.ValidationError, match="law.theta_ref"):
        slosh.simulate(slosh.WithAttitudeIntegral(g, law), pid, pid.initial_state(np.append(x0, 0.0)), 1.0)
    with pytest.raises(TypeError, match="ExactInversion"):
        act = slosh.ExactInversion(vehicle, slosh.MassSpringLyapunov(), slosh.ActuatorLimits())
        slosh.simulate(g, act, np.append(x0, 0.0), 1.0)
    with pytest.raises(TypeError, match="no state space"):
        slosh.loop_at_actuator_state_space(g, slosh.PdAttitude(0.1, 0.1), np.append(trim, 0.0))
    with pytest.raises(TypeError, match="Limited"):
        slosh.Limited(pid, slosh.ActuatorLimits())
    with pytest.raises(TypeError, match="PidAttitude"):  # a PID is not a callable of the vehicle
        slosh.simulate(vehicle, pid, x0, 1.0)
    with pytest.raises(slosh.ValidationError, match="delta_max"):
        slosh.PidAttitude(vehicle, slosh.PidGains(1.0, 0.1, 1.0), delta_max=2.0)
    with pytest.raises(TypeError, match="plant must be"):
        slosh.PidAttitude(object(), slosh.PidGains())


# --- ActuatorErrors --------------------------------------------------------------------------


def test_actuator_errors_apply_scale_and_bias_after_the_policy(vehicle, x0):
    # Provenance: actuator_errors.hpp, the plant receives delta_scale delta + delta_bias and
    # moment_scale M + moment_bias; the report keeps the policy's request.
    pd = slosh.Limited(slosh.PdAttitude.tuned(vehicle, x0, 0.5, 0.7), slosh.ActuatorLimits(0.002))
    err = slosh.ActuatorErrorParameters(delta_bias=0.001, delta_scale=1.1, moment_bias=5.0)
    e = slosh.ActuatorErrors(pd, err)
    tr = slosh.simulate(vehicle, e, x0, 5.0, dt=0.5)
    clamped = np.clip(tr.requested[:, 0], -0.002, 0.002)
    np.testing.assert_array_equal(tr.inputs[:, 0], clamped * 1.1 + 0.001)
    np.testing.assert_array_equal(tr.inputs[:, 1], np.full(len(tr), 5.0))
    assert tr.limits_reported and tr.saturated.any()
    u = e(0.0, x0)
    assert u.delta == pytest.approx(pd(0.0, x0).delta * 1.1 + 0.001, rel=1e-15)
    # the same errors around a Python callable (CVODE's difference-quotient Jacobian instead of
    # the automatic-differentiation one: the same run to the integrator's accuracy)
    raw = slosh.PdAttitude.tuned(vehicle, x0, 0.5, 0.7)
    ec = slosh.ActuatorErrors(slosh.Limited(lambda t, x: raw(t, x), slosh.ActuatorLimits(0.002)), err)
    tc = slosh.simulate(vehicle, ec, x0, 5.0, dt=0.5)
    np.testing.assert_allclose(tc.x, tr.x, rtol=1e-5, atol=1e-7)
    np.testing.assert_array_equal(tc.inputs[:, 0], np.clip(tc.requested[:, 0], -0.002, 0.002) * 1.1 + 0.001)
    bare = slosh.simulate(vehicle, slosh.ActuatorErrors(lambda t, x: (0.001, 0.0), err), x0, 1.0)
    assert not bare.limits_reported  # a bare callable reports no limits, also with errors
    # nested: the inner errors first, then the outer (ActuatorErrors<ActuatorErrors<P>>)
    outer = slosh.ActuatorErrorParameters(delta_bias=-0.0005, delta_scale=0.9)
    nested = slosh.simulate(vehicle, slosh.ActuatorErrors(slosh.ActuatorErrors(lambda t, x: (0.001, 0.0), err), outer),
                            x0, 1.0, dt=0.5)
    np.testing.assert_array_equal(nested.inputs[:, 0], np.full(len(nested), (0.001 * 1.1 + 0.001) * 0.9 - 0.0005))
    built = slosh.simulate(vehicle, slosh.ActuatorErrors(slosh.ActuatorErrors(slosh.FixedInputs(0.001, 0.0), err), outer),
                           x0, 1.0, dt=0.5)
    np.testing.assert_array_equal(built.inputs[:, 0], nested.inputs[:, 0])
    with pytest.raises(slosh.ValidationError, match="delta_scale"):
        slosh.ActuatorErrorParameters(delta_scale=0.0)
    with pytest.raises(TypeError, match="ActuatorErrors"):
        slosh.ActuatorErrors(3.0, err)


# --- the depleting tank ----------------------------------------------------------------------


def depleting(q, element="mass_spring", **options):
    table = slosh.tanks.PropellantTable.cylinder(0.5, 1.5, 1000.0, 2, 50.0, 500.0, samples=33)
    dry = slosh.RigidBody(m=800.0, I=2000.0, F=10000.0, h1=0.5, h2=1.0)
    return slosh.tanks.DepletingVehicle(dry, table, slosh.tanks.PropellantFlow.constant(q), -0.75,
                                        slosh.tanks.DepletionOptions(**options), element=element)


@pytest.mark.parametrize("element", ["mass_spring", "pendulum"])
def test_depleting_vehicle_burns_out_at_the_residual(element):
    # Provenance: m_F' = -q exactly, and the run ends when m_F reaches the residual:
    # t_burnout = (m_F0 - residual) / q.
    q, m0 = 2.0, 400.0
    d = depleting(q, element)
    assert d.element == element and d.state_names[-1] == "propellant_mass"
    assert d.mass_index == d.state_size - 1 == 4 + 2 * d.coordinate_count
    v0 = d.vehicle_at(m0)
    pd = slosh.PdAttitude.tuned(v0, np.zeros(v0.state_size), 0.5, 0.7)
    x0 = d.initial_state(np.zeros(v0.state_size), m0)
    tr = slosh.simulate(d, pd, x0, 1000.0, dt=1.0)
    status = slosh.tanks.depletion_status(d, tr)
    t_out = (m0 - d.residual_mass) / q
    assert status.burned_out and status.burnout_time == pytest.approx(t_out, rel=1e-9)
    assert status.final_mass == pytest.approx(d.residual_mass, abs=1e-6)
    np.testing.assert_allclose(tr.column("propellant_mass"), m0 - q * tr.t, rtol=1e-9)
    # the event given explicitly sits at its index (and is not added a second time)
    te = slosh.simulate(d, pd, x0, 1000.0, dt=10.0, events=[lambda t, x: 1.0, d.burnout_event()])
    assert all(len(e.directions) == 2 for e in te.root_events)
    assert slosh.tanks.depletion_status(d, te, 1).burned_out


def test_depleting_vehicle_without_flow_is_the_vehicle_at_its_mass():
    # Provenance: depletion.hpp, with q = 0 it is the Vehicle of vehicle_at(m_F) to rounding.
    d = depleting(0.0)
    m = 300.0
    v = d.vehicle_at(m)
    xv = np.zeros(v.state_size)
    xv[2], xv[3], xv[4], xv[6] = 0.01, -0.002, 0.003, 0.001
    x = d.initial_state(xv, m)
    u = slosh.Inputs(0.002, 10.0)
    xd = d.derivative(0.0, x, u)
    np.testing.assert_allclose(xd[:-1], v.derivative(xv, u), rtol=1e-12, atol=1e-15)
    assert xd[-1] == 0.0
    assert d.energy(x) == pytest.approx(v.energy(xv), rel=1e-12)
    np.testing.assert_array_equal(d.vehicle_state(x), xv)
    np.testing.assert_array_equal(d.jet_damping_forces(0.1, 0.0, m), np.zeros(3))


def test_on_depleting_vehicle_gives_the_policy_the_vehicle_state():
    # Provenance: depletion.hpp, OnDepletingVehicle passes every state but the liquid mass; a
    # callable that evaluates the built-in policy on what it sees flies the built-in's run (to
    # the integrator's accuracy: another Jacobian).
    d = depleting(2.0)
    v0 = d.vehicle_at(400.0)
    x0 = d.initial_state(np.zeros(v0.state_size), 400.0)
    seen = []

    def policy(t, x):
        seen.append(x.size)
        return (0.0, 0.0)

    slosh.simulate(d, slosh.tanks.OnDepletingVehicle(d, policy), x0, 2.0)
    assert set(seen) == {v0.state_size}
    seen.clear()
    slosh.simulate(d, policy, x0, 2.0)  # bare: the whole state, the liquid mass last
    assert set(seen) == {d.state_size}
    pd = slosh.PdAttitude.tuned(v0, np.zeros(v0.state_size), 0.5, 0.7)
    x1 = x0.copy()
    x1[2] = 0.02  # an attitude error for the PD to act on
    b = slosh.simulate(d, slosh.tanks.OnDepletingVehicle(d, pd), x1, 20.0)
    c = slosh.simulate(d, slosh.tanks.OnDepletingVehicle(d, lambda t, x: pd(t, x)), x1, 20.0)
    assert np.abs(b.inputs[:, 0]).max() > 5e-4
    np.testing.assert_allclose(c.x, b.x, rtol=1e-5, atol=1e-7)
    # a Python flow schedule is the same flow: the same run, bit for bit
    table = slosh.tanks.PropellantTable.cylinder(0.5, 1.5, 1000.0, 2, 50.0, 500.0, samples=33)
    dry = slosh.RigidBody(m=800.0, I=2000.0, F=10000.0, h1=0.5, h2=1.0)
    ds = slosh.tanks.DepletingVehicle(dry, table, slosh.tanks.PropellantFlow.schedule(lambda t: 2.0),
                                      -0.75)
    e = slosh.simulate(ds, slosh.tanks.OnDepletingVehicle(ds, pd), x1, 20.0)
    np.testing.assert_array_equal(e.x, b.x)
    bad = slosh.tanks.DepletingVehicle(dry, table, slosh.tanks.PropellantFlow.schedule(lambda t: "2"),
                                       -0.75)
    with pytest.raises(TypeError, match="q\\(t\\) must return a number"):
        slosh.simulate(bad, pd, x1, 1.0)
    # the burn-out event's index and the trajectory's size are checked
    with pytest.raises(slosh.ValidationError, match="BurnoutEvent.index"):
        slosh.simulate(v0, pd, np.zeros(v0.state_size), 1.0, events=[d.burnout_event()])
    with pytest.raises(slosh.ValidationError, match="index"):
        slosh.tanks.BurnoutEvent(1.0, -1)
    with pytest.raises(slosh.ValidationError, match="state size"):
        slosh.tanks.depletion_status(d, slosh.simulate(v0, pd, np.zeros(v0.state_size), 1.0))
    with pytest.raises(TypeError, match="no state space"):
        slosh.open_loop_state_space(d, x0)
    with pytest.raises(slosh.ValidationError, match="another DepletingVehicle"):
        slosh.simulate(depleting(2.0), slosh.tanks.OnDepletingVehicle(d, pd), x0, 1.0)
    with pytest.raises(slosh.ValidationError, match="element"):
        depleting(2.0, "sloshing")


# --- CommandedAccelerationPlant --------------------------------------------------------------


def test_commanded_acceleration_plant_follows_the_transformed_inputs(vehicle, x0):
    # Provenance: commanded_acceleration.hpp, v_z_dot = u1 + theta_dot v_x, theta_ddot = u2;
    # simulate() on it is simulate_commanded_acceleration() (the same precompiled loop).
    plant = slosh.CommandedAccelerationPlant(vehicle)
    assert plant.vehicle is vehicle and plant.state_names == vehicle.state_names
    x = x0.copy()
    x[3] = 0.01
    u = slosh.TransformedInputs(0.3, -0.02)
    r = plant.body_accelerations(x, u)
    assert r[1] == pytest.approx(0.3 + 0.01 * x[0], rel=1e-15) and r[2] == -0.02
    xd = plant.derivative(x, u)
    assert xd[2] == x[3] and xd[3] == -0.02 and xd[0] == r[0]
    assert plant.energy(x) == vehicle.energy(x)
    law = slosh.MassSpringLyapunov()
    a = slosh.simulate(plant, law, x0, 50.0)
    b = slosh.simulate_commanded_acceleration(vehicle, law, x0, 50.0)
    np.testing.assert_array_equal(a.x, b.x)
    with pytest.raises(TypeError, match="vehicle must be"):
        slosh.CommandedAccelerationPlant(slosh.FrozenFuel(vehicle))


# --- both vehicle kinds, lifetimes ----------------------------------------------------------


def test_the_plants_fly_a_pendulum_vehicle_and_keep_their_vehicle_alive():
    # Provenance: each plant's closed loop is compiled for both vehicle kinds (core_vehicle.hpp);
    # the C++ plants hold pointers, so the Python objects must keep the vehicle alive.
    import gc
    pp = slosh.presets.pendulum_table_4_1()
    x0 = np.array(pp.x0)
    v = slosh.make_vehicle(pp.parameters)
    pd = slosh.PdAttitude.tuned(v, x0, 0.5, 0.7)
    g = slosh.RateLimitedGimbal(v, 0.1)
    d = slosh.PadeDelay(v, 0.1, 2)
    pid = slosh.tuned_pid_attitude(slosh.FrozenFuel(v), x0[:4], 0.5, 0.7, 0.3)
    plant = pid.plant()
    direct = slosh.PidAttitude(v, pid.gains)
    del v
    gc.collect()
    for p, pol, x in [(g, pd, np.append(x0, 0.0)), (d, pd, np.append(x0, np.zeros(2))),
                      (plant, pid, pid.initial_state(x0[:4])),
                      (direct.plant(), direct, direct.initial_state(x0))]:
        tr = slosh.simulate(p, pol, x, 5.0, dt=1.0)
        assert tr.x.shape == (6, p.state_size) and np.isfinite(tr.x).all()
    cl = slosh.closed_loop_state_space(direct.plant(), direct, direct.initial_state(x0))
    assert cl.A.shape == (7, 7)


def test_a_python_callable_flies_the_frozen_fuel_bare_or_through_on_frozen_fuel(vehicle, x0):
    # Provenance: frozen_fuel.hpp, OnFrozenFuel gives its policy the vehicle's state with every
    # slosh coordinate 0; a callable on the FrozenFuel itself sees its four rigid states. A
    # callable that evaluates the built-in policy flies the built-in's run (to the integrator's
    # accuracy: CVODE's difference-quotient Jacobian instead of the AD one).
    rigid = slosh.FrozenFuel(vehicle)
    pd = slosh.PdAttitude.tuned(vehicle, x0, 0.5, 0.7)
    seen = []

    def on_vehicle_state(t, x):
        seen.append(x.copy())
        return pd(t, x)

    a = slosh.simulate(rigid, slosh.OnFrozenFuel(rigid, pd), x0[:4], 20.0)
    b = slosh.simulate(rigid, slosh.OnFrozenFuel(rigid, on_vehicle_state), x0[:4], 20.0)
    assert {s.size for s in seen} == {vehicle.state_size}
    assert all(not s[4:].any() for s in seen)
    np.testing.assert_allclose(b.x, a.x, rtol=1e-5, atol=1e-5)
    sizes = []
    slosh.simulate(rigid, lambda t, x: (sizes.append(x.size), (0.0, 0.0))[1], x0[:4], 1.0)
    assert set(sizes) == {4}
