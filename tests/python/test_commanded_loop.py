# SPDX-License-Identifier: MIT
"""slosh._slosh._CommandedTwoMassLoop (private, for benchmarks/python/bench_lsoda.py): the
closed loop of simulate_commanded_acceleration() for the two-mass case as rhs(t, x) and an AD
jacobian(t, x), and _time_cpp_commanded_acceleration, the same burn timed in C++."""

import numpy as np
import pytest

import slosh


def burn_states(vehicle, law, x0, feasible):
    """Samples of the library's burn (1 s apart) where a real gimbal angle realizes the law's
    command (feasible) or none does."""
    tr = slosh.simulate_commanded_acceleration(vehicle, law, x0, 660.0, count=660)
    keep = ~np.asarray(tr.infeasible) if feasible else np.asarray(tr.infeasible)
    return np.asarray(tr.x)[keep]


@pytest.fixture
def loop(two_mass):
    vehicle, x0 = two_mass
    law = slosh.MassSpringLyapunov()
    return slosh._slosh._CommandedTwoMassLoop(vehicle, law), vehicle, law, x0


def test_rhs_is_the_physical_plant_under_the_exact_inversion_where_feasible(loop):
    """Where a real gimbal angle exists, the commanded plant is the vehicle under the inputs of
    the exact inversion (ExactInversion without binding limits) to rounding."""
    cl, vehicle, law, x0 = loop
    inversion = slosh.ExactInversion(vehicle, law, slosh.ActuatorLimits(np.pi / 2, 1e15))
    states = burn_states(vehicle, law, x0, feasible=True)
    assert len(states) > 600
    for x in states[::50]:
        assert not inversion.report(0.0, x).infeasible
        expected = vehicle.derivative(x, inversion(0.0, x))
        xdot = cl.rhs(0.0, x)
        np.testing.assert_allclose(xdot, expected, rtol=0, atol=1e-12 * np.abs(expected).max())


def test_rhs_follows_the_law_and_the_thesis_axial_acceleration_where_infeasible(loop):
    """Where no gimbal angle realizes the command (the thesis initial state, the burn's first
    samples): v_x_dot is the thesis's F/(m + m_f) - theta_dot v_z, v_z_dot = u1 + theta_dot v_x,
    theta_ddot = u2."""
    cl, vehicle, law, x0 = loop
    inversion = slosh.ExactInversion(vehicle, law)
    states = burn_states(vehicle, law, x0, feasible=False)
    assert len(states) > 5
    for x in states:
        assert inversion.report(0.0, x).infeasible
        u = law(0.0, x)
        xdot = cl.rhs(0.0, x)
        assert xdot[0] == pytest.approx(vehicle.nominal_axial_acceleration - x[3] * x[1],
                                        rel=1e-14)
        assert xdot[1] == pytest.approx(u.u1 + x[3] * x[0], rel=1e-14)
        assert xdot[2] == x[3]
        assert xdot[3] == pytest.approx(u.u2, rel=1e-14, abs=1e-300)


def test_jacobian_matches_central_differences(loop):
    """Away from the feasibility boundary (the first samples of the burn cross it, where the
    difference quotients lose their accuracy, not the AD Jacobian)."""
    cl, vehicle, law, x0 = loop
    for x in [x0, *burn_states(vehicle, law, x0, feasible=True)[60::150]]:
        J = cl.jacobian(0.0, x)
        assert J.shape == (8, 8)
        Jd = np.empty((8, 8))
        for c in range(8):
            h = 1e-6 * max(1.0, abs(x[c]))
            xp, xm = x.copy(), x.copy()
            xp[c] += h
            xm[c] -= h
            Jd[:, c] = (cl.rhs(0.0, xp) - cl.rhs(0.0, xm)) / (2 * h)
        np.testing.assert_allclose(J, Jd, rtol=0, atol=1e-6 * np.abs(J).max())


def test_arguments_are_checked(loop, pendulum):
    cl, _, law, x0 = loop
    np.testing.assert_array_equal(cl.rhs(0.0, list(x0)), cl.rhs(0.0, x0))
    with pytest.raises(slosh.ValidationError, match="x.size"):
        cl.rhs(0.0, x0[:3])
    with pytest.raises(slosh.ValidationError, match="x = "):
        cl.jacobian(0.0, ["a"] * 8)
    four = slosh.make_vehicle(slosh.presets.avum_four_mass().parameters)
    with pytest.raises(slosh.ValidationError, match="mode_count = 4"):
        slosh._slosh._CommandedTwoMassLoop(four, law)


def test_cpp_timing_runs_the_burn(loop):
    _, vehicle, law, x0 = loop
    opt = slosh.simulation_options(20.0, count=2)
    times = slosh._slosh._time_cpp_commanded_acceleration(vehicle, law, x0, opt, 2)
    assert len(times) == 2 and all(e > s for s, e in times)
