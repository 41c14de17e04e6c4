# SPDX-License-Identifier: MIT
"""Every C++ exception of the library reaches Python as the slosh exception of matching name,
with the library's message; a Python exception raised inside a policy or an event stops the
integration and is re-raised as itself with its traceback; nothing crashes."""

import math
import traceback

import numpy as np
import pytest

import slosh


def test_exception_hierarchy():
    assert issubclass(slosh.ValidationError, slosh.Error)
    assert issubclass(slosh.ValidationError, ValueError)
    assert issubclass(slosh.NumericalError, ArithmeticError)
    assert issubclass(slosh.IntegrationFailure, slosh.IntegrationError)
    assert issubclass(slosh.IntegrationError, RuntimeError)
    assert issubclass(slosh.ActuatorLimitError, slosh.Error)
    assert slosh.ValidationError.__module__ == "slosh"


def test_bad_parameter_is_a_validation_error_naming_the_field():
    p = slosh.presets.avum_two_mass().parameters
    p.modes[1].c = -0.1
    with pytest.raises(slosh.ValidationError) as e:
        slosh.make_vehicle(p)
    assert str(e.value) == "modes[1].c = -0.1: must be >= 0"  # the C++ message, verbatim
    assert e.value.field == "modes[1].c"

    q = slosh.presets.pendulum_table_4_1().parameters
    q.body.h1 = 1500.0  # mm for m
    with pytest.raises(slosh.ValidationError, match=r"^RigidBody\.h1 = 1500: is implausible") as e:
        slosh.PendulumVehicle(q)
    assert e.value.field == "RigidBody.h1"


def test_bad_state_and_options(pendulum):
    v, x0 = pendulum
    with pytest.raises(slosh.ValidationError, match=r"x0\.size\(\) = 3") as e:
        slosh.simulate(v, slosh.FixedInputs(), x0[:3], 1.0)
    assert e.value.field == "x0.size()"
    bad = x0.copy()
    bad[3] = math.nan
    with pytest.raises(slosh.ValidationError, match=r"^x0\[3\] = nan: must be finite"):
        slosh.simulate(v, slosh.FixedInputs(), bad, 1.0)
    with pytest.raises(slosh.ValidationError, match="stop_time"):
        slosh.simulate(v, slosh.FixedInputs(), x0)  # no final time
    with pytest.raises(slosh.ValidationError, match=r"^rtol = -1"):
        slosh.simulate(v, slosh.FixedInputs(), x0, 1.0, rtol=-1.0)
    with pytest.raises(slosh.ValidationError, match="at most one of dt, count"):
        slosh.simulate(v, slosh.FixedInputs(), x0, 1.0, dt=0.1, count=4)
    with pytest.raises(slosh.ValidationError, match="method"):
        slosh.simulate(v, slosh.FixedInputs(), x0, 1.0, method="rk4")
    with pytest.raises(slosh.ValidationError, match=r"PdAttitude\.delta_max"):
        slosh.PdAttitude(1.0, 1.0, delta_max=2.0)
    with pytest.raises(slosh.ValidationError, match=r"ActuatorLimits\.moment_max"):
        slosh.Limited(slosh.FixedInputs(), slosh.ActuatorLimits(0.1, -1.0))
    with pytest.raises(TypeError):
        slosh.simulate(v, 42, x0, 1.0)  # neither a slosh policy nor callable
    with pytest.raises(TypeError):
        slosh.Limited("pd", slosh.ActuatorLimits())  # neither a slosh policy nor callable


def test_non_finite_derivative_is_a_numerical_error(pendulum):
    v, x0 = pendulum
    with pytest.raises(slosh.NumericalError, match="non-finite state derivative"):
        v.derivative(x0, (math.inf, 0.0))


def test_integration_failure_carries_the_partial_trajectory(pendulum):
    v, x0 = pendulum
    with pytest.raises(slosh.IntegrationFailure) as e:
        slosh.simulate(v, slosh.FixedInputs(), x0, 660.0, max_steps=20, count=2)
    err = e.value
    assert err.flag_name == "CV_TOO_MUCH_WORK" and err.flag == -1
    assert str(err).startswith("CVODE failed with CV_TOO_MUCH_WORK (-1) at t = ")
    assert err.steps == 20 and 0.0 < err.time < 330.0
    tr = err.partial
    assert isinstance(tr, slosh.Trajectory)
    assert len(tr) >= 2 and tr.t[0] == 0.0 and tr.t[-1] == pytest.approx(err.time)
    np.testing.assert_array_equal(tr.x[0], x0)
    assert tr.names == v.state_names
    assert isinstance(err, slosh.IntegrationError)  # catchable by the base class


def test_actuator_limit_error_is_the_cause_of_the_failure(two_mass):
    v, x0 = two_mass
    law = slosh.MassSpringLyapunov()
    act = slosh.ExactInversion(v, law, slosh.ActuatorLimits(1.0 * slosh.DEG, 10.0), slosh.OnLimit.THROW)
    with pytest.raises(slosh.IntegrationFailure) as e:
        slosh.simulate(v, act, x0, 10.0)
    assert isinstance(e.value.__cause__, slosh.ActuatorLimitError)
    assert "actuator limit at t = " in str(e.value.__cause__)
    assert "actuator limit" in str(e.value)


class PolicyBroke(Exception):
    pass


def test_exception_in_a_python_policy_is_re_raised_with_its_traceback(pendulum):
    v, x0 = pendulum

    def failing_policy(t, x):
        if t > 2.0:
            raise PolicyBroke(f"no command at t = {t:.3f}")
        return (-0.5 * x[2], 0.0)

    with pytest.raises(PolicyBroke, match="no command at t = ") as e:
        slosh.simulate(v, failing_policy, x0, 10.0)
    frames = [f.name for f in traceback.extract_tb(e.value.__traceback__)]
    assert "failing_policy" in frames  # the policy's own frame is in the traceback
    failure = e.value.slosh_failure
    assert isinstance(failure, slosh.IntegrationFailure)
    assert failure.partial.t[-1] <= 2.1 and len(failure.partial) > 1
    assert any("integration" in n for n in getattr(e.value, "__notes__", ["integration"]))


def test_exception_in_an_event_and_bad_return_values(pendulum):
    v, x0 = pendulum

    def event(t, x):
        if t > 1.0:
            raise KeyError("event")
        return 1.0

    with pytest.raises(KeyError):
        slosh.simulate(v, slosh.FixedInputs(), x0, 5.0, events=[event])

    with pytest.raises(TypeError, match=r"must return \(delta \[rad\], M \[N m\]\)"):
        slosh.simulate(v, lambda t, x: "up", x0, 1.0)
    with pytest.raises(TypeError, match="numbers"):
        slosh.simulate(v, lambda t, x: ("a", 0.0), x0, 1.0)
    # a non-finite command ends the run as a failure, not a crash
    with pytest.raises(slosh.IntegrationFailure, match="non-finite"):
        slosh.simulate(v, lambda t, x: (math.nan, 0.0), x0, 1.0)
    # the process survives all of it
    assert len(slosh.simulate(v, lambda t, x: slosh.Inputs(0.0, 0.0), x0, 1.0, count=4)) == 5
