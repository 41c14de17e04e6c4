# SPDX-License-Identifier: MIT
"""slosh.excitation: the chapter-2 tanks under prescribed motion (docs/excitation.md) from Python,
checked against numbers that do not come from the code under test: the natural frequencies of
the parameters, the thesis's undamped closed forms (and one typed in here), the steady state of
the nonlinear time-domain run, a static tilt's equilibrium; and the small tank leftovers of
slosh.tanks (constants, Bessel roots, wall pieces, mesh size)."""

import math
import os
import signal

import numpy as np
import pytest

import slosh
from slosh import excitation as ex
from slosh import tanks

LAT, PITCH = ex.Axis.LATERAL, ex.Axis.PITCH


def options(stop_time, dt, rtol=1e-10, atol=1e-14):
    o = slosh.CvodeOptions()
    o.stop_time, o.rtol, o.atol = stop_time, rtol, atol
    o.output = slosh.OutputGrid(dt=dt)
    return o


def with_disc(damping_scale=1.0):
    """AVUM mass-spring tank plus a damped disc I_d = 5 kg m^2, c_d = 20 N m s/rad (the C++
    tests' samples::mass_spring_tank_with_disc)."""
    p = ex.avum_mass_spring_tank(damping_scale)
    p.disc = ex.DampedDisc(5.0, 20.0 * damping_scale)
    return p


def test_natural_frequencies_are_those_of_the_parameters():
    # Reference: omega_n = sqrt(k_n / m_n) (mass-spring) and sqrt(g / a_n) (pendulum), the
    # definitions of docs/excitation.md and frequency_response.hpp, from the parameters alone;
    # AVUM Table 3.1: k_1 / m_1 = 1174 / 195 -> 2.4537 rad/s (examples/excitation_sweep.cpp).
    p = ex.avum_mass_spring_tank()
    expect = sorted(math.sqrt(m.k / m.m) for m in p.modes)
    assert expect[0] == pytest.approx(2.4537, abs=1e-4)
    w = ex.natural_frequencies(ex.linear_model(ex.MassSpringTank(p)))
    assert isinstance(w, np.ndarray) and w.dtype == np.float64 and w.shape == (2,)
    np.testing.assert_allclose(w, expect, rtol=1e-12)
    # the free disc angle (K = 0 for gamma) is left out
    wd = ex.natural_frequencies(ex.linear_model(ex.MassSpringTank(with_disc())))
    np.testing.assert_allclose(wd, expect, rtol=1e-12)

    pp = ex.PendulumTankParameters(m0=60.0, I0=8.0, L0=0.25, h=1.2, pendulums=[
        ex.PendulumTankMode(80.0, 0.9, -0.3, 6.0), ex.PendulumTankMode(20.0, 0.35, 0.05, 0.4),
        ex.PendulumTankMode(6.0, 0.15, 0.2, 0.03)])  # samples::three_pendulum_tank()
    wp = ex.natural_frequencies(ex.linear_model(ex.PendulumTank(pp)))
    np.testing.assert_allclose(wp, sorted(math.sqrt(pp.g / q.a) for q in pp.pendulums),
                               rtol=1e-12)
    # the equivalent pendulum tank: a_n = m_n g / k_n, so g / a_n = k_n / m_n again
    eq = ex.equivalent_pendulum_tank(p, 0.8)
    assert [q.a for q in eq.pendulums] == pytest.approx([m.m * p.g / m.k for m in p.modes])
    np.testing.assert_allclose(ex.natural_frequencies(ex.linear_model(ex.PendulumTank(eq))),
                               expect, rtol=1e-12)


def test_undamped_responses_equal_the_closed_forms():
    # Reference: the corrected thesis closed forms (2.10)-(2.38) (C++ closed_form::) are the real
    # transfer functions of the AD-linearized model at zero damping (frequency_response.hpp);
    # and F_x of (2.12), typed in here from the parameters:
    #   F_x = Omega^2 [m_f + sum m_n Omega^2 / (omega_n^2 - Omega^2)].
    cases = [ex.avum_mass_spring_tank(0.0), with_disc(0.0), ex.avum_pendulum_tank(0.0),
             ex.equivalent_pendulum_tank(ex.avum_mass_spring_tank(0.0), 0.8)]
    for p in cases:
        tank = ex.MassSpringTank(p) if isinstance(p, ex.MassSpringTankParameters) else \
            ex.PendulumTank(p)
        lm = ex.linear_model(tank)
        wn = ex.natural_frequencies(lm)
        for omega in (0.5 * wn[0], 0.5 * (wn[0] + wn[1]), 1.5 * wn[-1]):
            for axis in (LAT, PITCH):
                fr = ex.frequency_response(lm, axis, omega)
                cf = ex.undamped(p, axis, omega)
                assert fr.omega == omega and fr.axis == axis
                assert fr.q.dtype == np.complex128 and fr.q.shape == (tank.coordinates,)
                np.testing.assert_allclose(fr.q.real, cf.q, rtol=1e-9, atol=1e-12)
                np.testing.assert_allclose(fr.q.imag, 0.0, atol=1e-12)
                np.testing.assert_allclose(fr.q_dot, 1j * omega * fr.q, rtol=1e-14)
                assert fr.F_x.real == pytest.approx(cf.F_x, rel=1e-9)
                assert fr.M_y.real == pytest.approx(cf.M_y, rel=1e-9)
                assert abs(fr.F_x.imag) < 1e-9 * abs(cf.F_x)
        # the per-kind functions are what undamped() dispatches to
        w = 0.5 * wn[0]
        if isinstance(p, ex.MassSpringTankParameters):
            assert ex.mass_spring_lateral(p, w).F_x == cf_fx(p, w)
            assert ex.mass_spring_pitch(p, w).M_y == \
                ex.undamped(p, PITCH, w).M_y
        else:
            assert ex.pendulum_lateral(p, w).F_x == \
                ex.undamped(p, LAT, w).F_x
            assert ex.pendulum_pitch(p, w).M_y == \
                ex.undamped(p, PITCH, w).M_y
    p = ex.avum_mass_spring_tank(0.0)
    W = 1.1
    mf = p.m0 + sum(m.m for m in p.modes)
    fx = W**2 * (mf + sum(m.m * W**2 / (m.k / m.m - W**2) for m in p.modes))
    lm = ex.linear_model(ex.MassSpringTank(p))
    assert ex.frequency_response(lm, LAT, W).F_x.real == pytest.approx(fx, rel=1e-12)
    # an undamped disc keeps its inertial attitude under pitch: gamma = -1 (closed_form docs)
    q = ex.frequency_response(ex.linear_model(ex.MassSpringTank(with_disc(0.0))), PITCH, W).q
    assert q[-1].real == pytest.approx(-1.0, rel=1e-12)
    # a damped tank: vanishing damping tends to the closed form
    small = ex.linear_model(ex.MassSpringTank(ex.avum_mass_spring_tank(1e-7)))
    assert ex.frequency_response(small, LAT, W).F_x == pytest.approx(fx, rel=1e-6)


def cf_fx(p, w):
    return ex.undamped(p, LAT, w).F_x


def test_the_linear_model_has_the_documented_shapes_and_decay():
    tank = ex.MassSpringTank(with_disc())
    lm = ex.linear_model(tank)
    nq = tank.coordinates
    assert nq == 3 and lm.coordinates == 3 and tank.state_size == 6 and tank.has_disc
    assert lm.coordinate_names == tank.coordinate_names == ["s_1", "s_2", "gamma"]
    for name, shape in [("M", (nq, nq)), ("C", (nq, nq)), ("K", (nq, nq)), ("F0", (nq, 2)),
                        ("F1", (nq, 2)), ("F2", (nq, 2)), ("Gq", (2, nq)), ("Gv", (2, nq)),
                        ("G0", (2, 2)), ("G1", (2, 2)), ("G2", (2, 2))]:
        a = getattr(lm, name)
        assert isinstance(a, np.ndarray) and a.dtype == np.float64 and a.shape == shape, name
    # M and K from the parameters: diag(m_n, I_d), diag(k_n, 0) (Eqs. (2.6), (2.8))
    p = tank.parameters
    np.testing.assert_allclose(lm.M, np.diag([195.0, 6.5, 5.0]), rtol=1e-14)
    np.testing.assert_allclose(tank.mass_matrix, lm.M, rtol=1e-14)
    np.testing.assert_allclose(lm.K, np.diag([1174.0, 120.0, 0.0]), atol=1e-12)
    assert lm.fuel_mass == tank.fuel_mass == pytest.approx(p.m0 + 195.0 + 6.5)
    ev = ex.eigenvalues(lm)
    assert ev.dtype == np.complex128 and ev.shape == (2 * nq,)
    # mode n decays at c_n / (2 m_n): 48 / 390 = 0.1231 1/s is the slowest
    assert ex.slowest_decay_rate(lm) == pytest.approx(min(48.0 / 390.0, 2.75 / 13.0,
                                                          20.0 / 5.0), rel=1e-9)
    assert ex.slowest_decay_rate(ex.linear_model(ex.MassSpringTank(
        ex.avum_mass_spring_tank(0.0)))) == 0.0
    sweep = ex.frequency_sweep(lm, PITCH, np.array([0.5, 1.0, 5.0]))
    assert [f.omega for f in sweep] == [0.5, 1.0, 5.0]
    assert sweep[1].M_y == ex.frequency_response(lm, PITCH, 1.0).M_y


def steady_state(tank, axis, omega, amp, periods=8):
    """The tank from rest under amp sin(omega t) until the slowest transient decayed by 1e-6,
    the last `periods` periods fitted (tests/excitation/time_domain_test.cpp)."""
    lm = ex.linear_model(tank)
    period = 2 * math.pi / omega
    t_end = math.ceil((math.log(1e6) / ex.slowest_decay_rate(lm) + periods * period) / period) \
        * period
    motion = ex.BaseMotion(**{"lateral" if axis == LAT else "pitch":
                              ex.Excitation.sinusoid(amp, omega)})
    tr = ex.simulate_tank(tank, motion, options(t_end, period / 48, atol=1e-11 * amp))
    tb = t_end - periods * period - 1e-9 * period
    fit = {name: ex.fit_harmonic(tr.t, tr.column(name), omega, tb, t_end) / amp
           for name in tr.names[: tank.coordinates] + ["F_x", "M_y"]}
    return tr, ex.frequency_response(lm, axis, omega), fit


@pytest.mark.parametrize("kind", ["mass_spring_lateral", "pendulum_pitch"])
def test_the_time_domain_steady_state_is_the_frequency_response(kind):
    # Reference: frequency_response() of the linear model; the nonlinear run at small amplitude
    # (1e-3 m, 1e-4 rad) agrees to ~1e-7 here (C++ time_domain_test.cpp allows 1e-3; 1e-5 here).
    if kind == "mass_spring_lateral":
        tank, axis, amp = ex.MassSpringTank(with_disc()), LAT, 1e-3
    else:
        tank, axis, amp = ex.PendulumTank(ex.avum_pendulum_tank()), PITCH, 1e-4
    wn = ex.natural_frequencies(ex.linear_model(tank))
    omega = 0.5 * (wn[0] + wn[1])
    tr, fr, fit = steady_state(tank, axis, omega, amp)
    n = len(tr)
    assert tr.t.shape == (n,) and tr.x.shape == (n, tank.state_size)
    assert tr.outputs.shape == (n, 4) and tr.output_names == ex.tank_output_names()
    assert tr.names[: tank.coordinates] == tank.coordinate_names
    expected = dict(zip(tank.coordinate_names, fr.q))
    expected.update(F_x=fr.F_x, M_y=fr.M_y)
    for name, got in fit.items():
        want = expected[name]
        assert abs(got - want) <= 1e-5 * max(abs(want), 1e-9), (name, got, want)


def test_a_python_callable_motion_gives_the_trajectory_of_the_builtin_one():
    # Reference: the same sinusoid written out in Python, x = A sin(w t + phi) and its two
    # derivatives; the run must not depend on who evaluates it (C++ CustomAndChirpExcitations).
    tank = ex.PendulumTank(ex.avum_pendulum_tank())
    A, w, phi = 1e-3, 2.3, 0.2
    calls = []

    def lateral(t):
        calls.append(t)
        s, c = math.sin(w * t + phi), math.cos(w * t + phi)
        return ex.MotionSample(A * s, A * w * c, -A * w * w * s)

    builtin = ex.BaseMotion(lateral=ex.Excitation.sinusoid(A, w, phi))
    python = ex.BaseMotion(lateral=lateral, pitch=lambda t: (0.0, 0.0, 0.0))
    o = options(20.0, 0.1)
    a, b = ex.simulate_tank(tank, builtin, o), ex.simulate_tank(tank, python, o)
    assert calls, "the Python motion was not called"
    np.testing.assert_array_equal(a.t, b.t)
    np.testing.assert_allclose(b.x, a.x, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(b.outputs, a.outputs, rtol=1e-12, atol=1e-12)
    # the prescribed x in the outputs is the formula at the sample times
    np.testing.assert_allclose(a.column("x"), A * np.sin(w * a.t + phi), rtol=0, atol=1e-15)
    np.testing.assert_array_equal(a.column("psi"), 0.0)
    # Excitation.custom evaluates the callable; TankProblem's right-hand side agrees too
    e = ex.Excitation.custom(lateral, "mine")
    assert tuple(e(0.7)) == tuple(builtin.lateral(0.7))
    x = np.array([0.01, -0.02, 0.003, 0.001])
    np.testing.assert_allclose(ex.TankProblem(tank, python).rhs(0.7, x),
                               ex.TankProblem(tank, builtin).rhs(0.7, x), rtol=1e-14)


def test_a_static_tilt_settles_where_gravity_puts_it():
    # Reference (C++ StaticTiltSettlesWhereGravityPutsIt): a constant tilt psi0 from a Python
    # callable; each mass-spring mode settles at s_n = g psi0 m_n / k_n, and the weight's
    # moment M_y = g psi0 m0 L0 - sum (g psi0 m_n L_n + g m_n s_n), F_x = 0.
    psi0 = 1e-3
    p = ex.avum_mass_spring_tank(2.0)
    motion = ex.BaseMotion(pitch=lambda t: (psi0, 0.0, 0.0))
    o = options(400.0, 40.0)
    tr = ex.simulate_tank(ex.MassSpringTank(p), motion, o)
    s = [p.g * psi0 * m.m / m.k for m in p.modes]
    np.testing.assert_allclose(tr.x[-1, :2], s, rtol=1e-6)
    my = p.g * psi0 * p.m0 * p.L0 - sum(p.g * psi0 * m.m * m.L + p.g * m.m * sn
                                         for m, sn in zip(p.modes, s))
    assert tr.column("M_y")[-1] == pytest.approx(my, rel=1e-5)
    assert abs(tr.column("F_x")[-1]) < 1e-6


def test_fits_recover_a_known_signal():
    # Reference: y = 0.5 + 2 sin(w t) + 3 cos(w t) + 0.1 sin(2 w t), i.e. Y = 2 + 3i in the
    # FrequencyResponse convention y = Im(Y e^{i w t}).
    w = 1.3
    t = np.linspace(0.0, 40.0, 2001)
    y = 0.5 + 2 * np.sin(w * t) + 3 * np.cos(w * t) + 0.1 * np.sin(2 * w * t)
    f = ex.fit_sinusoids(t, y, [w, 2 * w], 0.0, 40.0)
    assert f.amplitudes.dtype == np.complex128 and f.amplitudes.shape == (2,)
    np.testing.assert_allclose(f.amplitudes, [2 + 3j, 0.1], atol=1e-12)
    assert f.offset == pytest.approx(0.5, abs=1e-12) and f.rms_residual < 1e-12
    assert ex.fit_harmonic(t, y, w, 0.0, 40.0) == pytest.approx(2 + 3j, abs=1e-12)
    assert abs(np.imag(ex.fit_harmonic(t, np.sin(w * t + 0.25), w, 0, 40.0))
               - math.sin(0.25)) < 1e-12


def test_mode_lists_are_references_and_tanks_copy_their_parameters():
    p = ex.avum_mass_spring_tank()
    p.modes[0].c = 0.0
    assert p.modes[0].c == 0.0 and len(p.modes) == 2
    tank = ex.MassSpringTank(p)
    p.modes[1].k = 1.0
    assert tank.parameters.modes[1].k == 120.0  # the tank has its own copy
    assert repr(tank) == "MassSpringTank(2 modes)"
    pt = ex.PendulumTankParameters(pendulums=[ex.PendulumTankMode(m=2.0, a=0.5)])
    pt.pendulums[0].epsilon = 0.1
    assert ex.PendulumTank(pt).parameters.pendulums[0].epsilon == 0.1
    # Reference: the Lagrangian of (2.1)-(2.7) at rest (q = q_dot = 0) with x_ddot = 1 m/s^2:
    # the unstretched springs carry nothing, so the modal masses stay put (s_n_ddot = -x_ddot),
    # the tank carries the fixed mass only, F_x = -m0 x_ddot (force of the fuel on the tank),
    # and d/dt dT/dpsi_dot of T = m0 (x_dot - L0 psi_dot)^2 / 2 gives M_y = -m0 L0 x_ddot.
    r = tank.respond(np.zeros(2), np.zeros(2), ex.BaseState(x_ddot=1.0))
    assert isinstance(r.q_ddot, np.ndarray) and r.q_ddot.shape == (2,)
    np.testing.assert_allclose(r.q_ddot, [-1.0, -1.0], rtol=1e-12)
    assert r.F_x == pytest.approx(-p.m0, rel=1e-12)
    assert r.M_y == pytest.approx(-p.m0 * p.L0, rel=1e-12)


def test_bad_input_is_refused_naming_the_field():
    cases = [
        (lambda: ex.Excitation.sinusoid(1e-3, 0.0), r"^sinusoid\.omega = 0: must be > 0"),
        (lambda: ex.Excitation.sum_of_sinusoids([ex.Sinusoid(1, 1), ex.Sinusoid(1, -2)]),
         r"^sum_of_sinusoids\.terms\[1\]\.omega = -2: must be > 0"),
        (lambda: ex.Excitation.sum_of_sinusoids([]), r"^sum_of_sinusoids\.terms\.size\(\) = 0"),
        (lambda: ex.Excitation.chirp(1.0, 1.0, 2.0, 0.0), r"^chirp\.duration = 0: must be > 0"),
        (lambda: ex.MassSpringTank(ex.MassSpringTankParameters(
            m0=1.0, modes=[ex.MassSpringTankMode(1, 1), ex.MassSpringTankMode(1, 0)])),
         r"^MassSpringTank\.modes\[1\]\.k = 0: must be > 0"),
        (lambda: ex.validate(ex.MassSpringTankParameters(
            modes=[ex.MassSpringTankMode(1, 1)], disc=ex.DampedDisc(0.0, 1.0))),
         r"^MassSpringTank\.disc\.c_d = 1: must be 0 when disc\.I_d = 0"),
        (lambda: ex.PendulumTank(ex.PendulumTankParameters(
            pendulums=[ex.PendulumTankMode(1.0, -1.0)])),
         r"^PendulumTank\.pendulums\[0\]\.a = -1: must be > 0"),
        (lambda: ex.avum_mass_spring_tank(-1.0), r"^damping_scale = -1: must be >= 0"),
        (lambda: ex.frequency_response(lm(), LAT, 0.0), r"^Omega = 0: must be > 0"),
        (lambda: ex.frequency_sweep(lm(), PITCH, [1.0, -1.0]), r"^omegas\[1\] = -1"),
        (lambda: ex.mass_spring_lateral(ex.avum_mass_spring_tank(),
                                                    math.sqrt(1174 / 195)),
         r"^Omega = 2\.45.*must differ from the undamped natural frequency omega_1"),
        (lambda: ex.MassSpringTank(ex.avum_mass_spring_tank()).respond(np.zeros(3), np.zeros(2)),
         r"^q\.size\(\) = 3: must be the tank's coordinates nq = 2"),
        (lambda: ex.TankProblem(ex.MassSpringTank(ex.avum_mass_spring_tank()),
                                ex.BaseMotion()).rhs(0.0, np.zeros(3)), r"^x\.size\(\) = 3"),
        (lambda: ex.simulate_tank(ex.MassSpringTank(ex.avum_mass_spring_tank()),
                                  ex.BaseMotion(), slosh.CvodeOptions()),
         r"^stop_time = nan: must be set"),
        (lambda: ex.simulate_tank(ex.MassSpringTank(ex.avum_mass_spring_tank()),
                                  ex.BaseMotion(), options(1.0, 0.1), x0=np.zeros(3)),
         r"^x0\.size\(\) = 3"),
        (lambda: ex.simulate_tank(ex.MassSpringTank(ex.avum_mass_spring_tank()),
                                  ex.BaseMotion(), options(1.0, 0.1), x0=["1", "2", "3", "4"]),
         r"^x0 = list.*strings are refused"),
        (lambda: ex.fit_harmonic(np.arange(5.0), np.arange(4.0), 1.0, 0.0, 5.0),
         r"^y\.size\(\) = 4: must equal t\.size\(\) = 5"),
    ]
    for call, pattern in cases:
        with pytest.raises(slosh.ValidationError, match=pattern) as e:
            call()
        assert isinstance(e.value, ValueError)
        field = pattern[1:].split(" = ")[0].replace("\\", "")
        assert e.value.field == field, (pattern, e.value.field)
    # singular (undamped, at resonance), non-finite samples: NumericalError
    undamped = ex.linear_model(ex.MassSpringTank(ex.avum_mass_spring_tank(0.0)))
    with pytest.raises(slosh.NumericalError, match="singular at Omega"):
        ex.frequency_response(undamped, LAT, math.sqrt(1174 / 195))
    with pytest.raises(slosh.NumericalError, match="^wobble excitation returned a non-finite"):
        ex.Excitation.custom(lambda t: (math.nan, 0.0, 0.0), "wobble")(0.0)
    # what is not a motion: TypeError naming it
    with pytest.raises(TypeError, match=r"^BaseMotion\.pitch: must be an Excitation"):
        ex.BaseMotion(pitch=3)
    with pytest.raises(TypeError, match=r"^wobble must return a MotionSample"):
        ex.Excitation.custom(lambda t: "abc", "wobble")(0.0)
    # a Python motion that raises: its own exception, with the failed run attached
    with pytest.raises(ZeroDivisionError) as e:
        ex.simulate_tank(ex.MassSpringTank(ex.avum_mass_spring_tank()),
                         ex.BaseMotion(lateral=lambda t: 1 / 0), options(1.0, 0.1))
    assert isinstance(e.value.slosh_failure, slosh.IntegrationFailure)


def lm():
    return ex.linear_model(ex.MassSpringTank(ex.avum_mass_spring_tank()))


def test_ctrl_c_ends_a_tank_run_with_the_partial_trajectory():
    # SIGINT sent from inside the run (by the motion, at t > 1 s): the run stops at the next
    # right-hand side and raises KeyboardInterrupt carrying the trajectory up to there.
    if signal.getsignal(signal.SIGINT) is not signal.default_int_handler:
        pytest.skip("SIGINT is not Python's default handler here")
    sent = []

    def pitch(t):
        if t > 1.0 and not sent:
            sent.append(t)
            os.kill(os.getpid(), signal.SIGINT)
        return (0.0, 0.0, 0.0)

    motion = ex.BaseMotion(lateral=ex.Sinusoid(1e-3, 1.5), pitch=pitch)
    with pytest.raises(KeyboardInterrupt) as e:
        ex.simulate_tank(ex.MassSpringTank(ex.avum_mass_spring_tank()), motion,
                         options(100.0, 0.01))
    assert sent and 1.0 < e.value.partial.t[-1] < 2.0
    partial = e.value.partial  # whole: every sample has its outputs
    assert len(partial.outputs) == len(partial) and partial.table().shape[0] == len(partial)


# --- slosh.tanks: the plausibility bounds, the Bessel roots, the wall pieces, the mesh size ----


def test_tank_constants_and_dimension_checks():
    # Reference: the C++ constants (tanks/geometry.hpp, cylinder.hpp, axisymmetric.hpp)
    assert tanks.MIN_TANK_DIMENSION == 1e-6 and tanks.MAX_TANK_DIMENSION == 1000.0
    assert tanks.CYLINDER_SERIES_TERMS == 1000 and tanks.MAX_BESSEL_ZEROS == 100000
    assert tanks.FE_MAX_MEMORY_GIB == 8.0
    tanks.require_tank_dimension("radius", 0.5)
    tanks.require_tank_dimension_or_zero("cylinder_length", 0.0)
    with pytest.raises(slosh.ValidationError, match=r"^radius = 0: must be > 0") as e:
        tanks.require_tank_dimension("radius", 0.0)
    assert e.value.field == "radius"
    with pytest.raises(slosh.ValidationError, match=r"^h = 1e-07: is implausible.*1e-6 m"):
        tanks.require_tank_dimension_or_zero("h", 1e-7)
    with pytest.raises(slosh.ValidationError, match=r"^n = 0: must be >= 1"):
        tanks.bessel_j1_prime_zeros(0)


def test_bessel_roots_and_wall_pieces():
    # Reference: Abramowitz & Stegun Table 9.5, the zeros j'_{1,s} of J1':
    # 1.8411837813, 5.3314427735, 8.5363163663
    z = tanks.bessel_j1_prime_zeros(3)
    assert isinstance(z, np.ndarray) and z.shape == (3,)
    np.testing.assert_allclose(z, [1.8411837813, 5.3314427735, 8.5363163663], atol=2e-10)
    # a sphere of radius R: two quarter arcs, the meridian pi R long, r(z)^2 = z (2R - z)
    R = 0.7
    pieces = tanks.TankShape.sphere(R).pieces
    assert len(pieces) == 2 and all(p.arc for p in pieces)
    assert sum(p.length() for p in pieces) == pytest.approx(math.pi * R, rel=1e-12)
    assert pieces[0].radius_squared(0.3) == pytest.approx(0.3 * (2 * R - 0.3), rel=1e-12)
    assert pieces[0].z_begin() == pytest.approx(0.0, abs=1e-15) and \
        pieces[1].z_end() == pytest.approx(2 * R)
    # a cylinder: a flat bottom and a straight wall; the wall's midpoint at (H/2, R)
    bottom, wall = tanks.TankShape.cylinder(0.5, 2.0).pieces
    assert bottom.flat() and not wall.flat() and wall.length() == pytest.approx(2.0)
    mid = wall.at(0.5)
    assert (mid.z, mid.r) == pytest.approx((1.0, 0.5))
    assert wall.parameter_at_height(1.5) == pytest.approx(0.75)
    line = tanks.WallPiece(z0=0.0, r0=0.0, z1=3.0, r1=4.0)
    assert line.length() == pytest.approx(5.0) and line.length(0.0, 0.5) == pytest.approx(2.5)


def test_mesh_size():
    shape = tanks.TankShape.cylinder(0.5, 2.0)
    opts = tanks.FeOptions(order=4, surface_elements=8)
    m = tanks.mesh_size(shape, 0.8, opts)
    # surface dofs = p * elements across the free surface (MeshSize docs)
    assert m.order == 4 and m.elements_r == 8 and m.surface_dofs == 4 * 8
    assert m.total_dofs > m.surface_dofs and 0 < m.memory_bytes <= 8 * 2**30
    with pytest.raises(slosh.ValidationError, match=r"^FeOptions\.surface_elements = .*GiB"):
        tanks.mesh_size(shape, 0.8, tanks.FeOptions(order=8, surface_elements=100000))
