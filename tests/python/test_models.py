# SPDX-License-Identifier: MIT
"""Parameters, presets and the equations of motion from Python, against C++ and against
formulas written here from docs/theory.md (not from the library's code)."""

import math

import numpy as np
import pytest

import slosh

PRESETS = ("avum_two_mass", "avum_four_mass", "pendulum_table_4_1")


def states(preset, rng, count, speed=(1000.0, 12000.0)):
    """The preset's x0 and random states of its size (v_x in `speed`, slosh amplitudes 0.1 m or
    rad)."""
    x0 = np.array(getattr(slosh.presets, preset)().x0)
    n = (x0.size - 4) // 2
    out = [x0]
    for _ in range(count):
        x = np.empty_like(x0)
        x[0] = rng.uniform(*speed)
        x[1] = rng.uniform(-0.1, 0.1) * speed[1]
        x[2] = rng.uniform(-0.5, 0.5)
        x[3] = rng.uniform(-0.3, 0.3)
        x[4 : 4 + n] = rng.uniform(-0.1, 0.1, n)
        x[4 + n :] = rng.uniform(-0.2, 0.2, n)
        out.append(x)
    return out


@pytest.mark.parametrize("preset", PRESETS)
def test_derivative_and_energy_equal_the_cpp_fixed_n_vehicle(preset):
    """The Python vehicle (dynamic N, parameters through the Python objects) gives the numbers of
    the C++ vehicle built with fixed N straight from the preset, to 1e-12."""
    vehicle = slosh.make_vehicle(getattr(slosh.presets, preset)().parameters)
    rng = np.random.default_rng(7)
    for x in states(preset, rng, 5):
        for u in ((0.0, 0.0), (0.03, 150.0), (-0.08, -40.0)):
            xdot_ref, E_ref, T_ref, U_ref, P_ref = slosh._slosh._reference_eom(preset, x, u)
            xdot = vehicle.derivative(x, u)
            atol = 1e-12 * np.abs(xdot_ref).max()
            np.testing.assert_allclose(xdot, xdot_ref, rtol=1e-12, atol=atol)
            assert vehicle.energy(x) == pytest.approx(E_ref, rel=1e-12)
            assert vehicle.kinetic_energy(x) == pytest.approx(T_ref, rel=1e-12)
            assert vehicle.potential_energy(x) == pytest.approx(U_ref, rel=1e-12, abs=1e-9)
            assert vehicle.power(x, slosh.Inputs(*u)) == pytest.approx(P_ref, rel=1e-12)


def energies_from_theory(params, x, kind):
    """T, U and the dissipation from the point velocities of docs/theory.md: body at x = -h1,
    fixed mass at L0, a mass-spring mode at (L, s) turning with the vehicle, a pendulum bob at
    (b - a cos psi, a sin psi) turning with theta + psi; velocity of a point r in body axes
    v + omega x r = (v_x + w z, v_z - w x) plus its own motion."""
    vx, vz, _, w = x[:4]
    b = params.body
    T = 0.5 * b.m * (vx**2 + (vz + w * b.h1) ** 2) + 0.5 * b.I * w**2
    f = params.fixed
    T += 0.5 * f.m0 * (vx**2 + (vz - w * f.L0) ** 2) + 0.5 * f.I0 * w**2
    U = D = 0.0
    modes = params.modes if kind == "mass_spring" else params.pendulums
    n = len(modes)
    for i, m in enumerate(modes):
        eta, eta_dot = x[4 + i], x[4 + n + i]
        if kind == "mass_spring":
            px, pz = m.L, eta
            vpx, vpz = vx + w * pz, vz - w * px + eta_dot
            T += 0.5 * m.m * (vpx**2 + vpz**2) + 0.5 * m.I * w**2
            U += 0.5 * m.k * eta**2
            D += m.c * eta_dot**2
        else:
            px, pz = m.b - m.a * math.cos(eta), m.a * math.sin(eta)
            vpx = vx + w * pz + m.a * math.sin(eta) * eta_dot
            vpz = vz - w * px + m.a * math.cos(eta) * eta_dot
            T += 0.5 * m.m * (vpx**2 + vpz**2) + 0.5 * m.I * (w + eta_dot) ** 2
            D += m.epsilon * eta_dot**2
    return T, U, D


@pytest.mark.parametrize("preset", PRESETS)
def test_energies_equal_the_formulas_of_theory_md(preset):
    p = getattr(slosh.presets, preset)().parameters
    kind = "pendulum" if preset.startswith("pendulum") else "mass_spring"
    vehicle = slosh.make_vehicle(p)
    for x in states(preset, np.random.default_rng(3), 4):
        T, U, D = energies_from_theory(p, x, kind)
        assert vehicle.kinetic_energy(x) == pytest.approx(T, rel=1e-12)
        assert vehicle.potential_energy(x) == pytest.approx(U, rel=1e-12, abs=1e-12)
        assert vehicle.dissipation_power(x) == pytest.approx(D, rel=1e-12, abs=1e-12)
        # T = nu^T M nu / 2 with nu = [v_x, v_z, theta_dot, eta_dot]
        n = (x.size - 4) // 2
        nu = np.concatenate([x[[0, 1, 3]], x[4 + n :]])
        assert 0.5 * nu @ vehicle.mass_matrix(x) @ nu == pytest.approx(T, rel=1e-12)


@pytest.mark.parametrize("preset", PRESETS)
def test_energy_rate_along_the_motion_is_the_power(preset):
    """dE/dt = grad E . f(x, u) equals the power of thrust, moment and dampers (an independent
    check of f: grad E by central differences, relative error O(h^2); moderate speeds, so that
    the rounding of E, mostly the axial kinetic energy, stays below that)."""
    vehicle = slosh.make_vehicle(getattr(slosh.presets, preset)().parameters)
    u = slosh.Inputs(0.05, 120.0)
    for x in states(preset, np.random.default_rng(11), 4, speed=(50.0, 300.0))[1:]:
        xdot = vehicle.derivative(x, u)
        grad = np.empty_like(x)
        for i in range(x.size):
            h = 1e-4 * max(1.0, abs(x[i]))
            xp, xm = x.copy(), x.copy()
            xp[i] += h
            xm[i] -= h
            grad[i] = (vehicle.energy(xp) - vehicle.energy(xm)) / (2 * h)
        assert grad @ xdot == pytest.approx(vehicle.power(x, u), rel=1e-8)


def test_parameters_are_readable_and_writable_with_units_in_the_docs():
    p = slosh.presets.avum_two_mass()
    assert p.burn_time == 660.0 and "Table 3.1" in p.source
    assert p.parameters.modes[0].k == 1174.0
    p.parameters.modes[0].k = 2000.0  # a reference into the list, not a copy
    p.parameters.body.F = 3000.0
    assert p.parameters.modes[0].k == 2000.0 and p.parameters.body.F == 3000.0
    v = slosh.make_vehicle(p.parameters)
    assert v.modes[0].k == 2000.0 and v.body.F == 3000.0
    assert "[N/m]" in slosh.MassSpringMode.k.__doc__
    assert "[kg m^2]" in slosh.RigidBody.I.__doc__
    assert "[N m s/rad]" in slosh.PendulumMode.epsilon.__doc__
    assert "[rad]" in slosh.Inputs.delta.__doc__
    # lists convert, vehicles keep their own copy
    one = [slosh.MassSpringMode(1.0, 2.0, 0.0, 0.1, 0.0)]
    q = slosh.MassSpringParameters(p.parameters.body, p.parameters.fixed, one)
    w = slosh.MassSpringVehicle(q)
    q.modes[0].k = 9.0
    assert w.modes[0].k == 2.0
    assert w.parameters.modes[0].m == 1.0


@pytest.mark.parametrize("n", [1, 3, 7, 40])
def test_any_number_of_modes(n):
    base = slosh.presets.avum_four_mass().parameters
    modes = [slosh.MassSpringMode(1.0 + i, 10.0 + i, 0.5, 0.01 * i, 0.0) for i in range(n)]
    v = slosh.make_vehicle(slosh.MassSpringParameters(base.body, base.fixed, modes))
    assert v.mode_count == n and v.state_size == 4 + 2 * n
    assert v.state_names[4] == "s_1" and v.state_names[-1] == f"s_{n}_dot"
    x = v.zero_state()
    x[0] = 100.0
    x[4] = 0.01
    assert v.derivative(x).shape == (4 + 2 * n,)
    pendulums = [slosh.PendulumMode(5.0, 0.0, 0.2, 0.1 * i, 0.1) for i in range(n)]
    pend = slosh.PendulumParameters(base.body, slosh.FixedMass(), pendulums)
    assert slosh.make_vehicle(pend).state_names[4] == "psi_1"


def test_vehicle_helpers(two_mass):
    v, x0 = two_mass
    assert v.fuel_mass == pytest.approx(205.0 + 195.0 + 6.5)
    assert v.total_mass == pytest.approx(975.0 + v.fuel_mass)
    assert v.nominal_axial_acceleration == pytest.approx(2450.0 / v.total_mass)
    mom = v.momentum(x0)
    assert set(mom) == {"body", "inertial", "angular_about_com"}
    S, c = v.reduced_rigid_dynamics(x0)
    assert S.shape == (3, 3) and c.shape == (3,)
    assert np.allclose(S, S.T)
    assert v.fuel_mass_centre(x0).shape == (2,)
