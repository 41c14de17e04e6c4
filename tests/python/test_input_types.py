# SPDX-License-Identifier: MIT
"""Every array argument goes through one checked conversion (issue #26): a complex x0 used to be
accepted with its imaginary part dropped, numeric strings were read as numbers, and a shape or
type error came back as pybind11's TypeError quoting the private signature. Now each is a
slosh.ValidationError "<argument> = <what was given>: <rule>" naming the argument; plausibility
bounds on thrust and gimbal angles reach Python as the library's errors."""

import math

import numpy as np
import pytest

import slosh


def refused(fn, argument, *rule):
    with pytest.raises(slosh.ValidationError) as e:
        fn()
    message = str(e.value)
    assert message.startswith(argument + " = "), message
    assert e.value.field == argument
    for part in rule:
        assert part in message, message
    assert "_simulate" not in message and "(self" not in message  # no private signature
    return message


def test_a_complex_x0_is_refused_not_truncated(pendulum):
    v, x0 = pendulum
    message = refused(
        lambda: slosh.simulate(v, slosh.FixedInputs(), x0 + 1j, 1.0),
        "x0",
        "complex128",
        "complex values are refused",
    )
    assert "imaginary part" in message
    refused(lambda: slosh.simulate(v, slosh.FixedInputs(), list(x0 + 0j), 1.0), "x0", "complex")


def test_numeric_strings_are_refused(pendulum):
    v, x0 = pendulum
    as_text = [repr(float(a)) for a in x0]
    refused(lambda: slosh.simulate(v, slosh.FixedInputs(), as_text, 1.0), "x0", "strings")
    refused(lambda: v.energy(as_text), "x", "strings")
    refused(lambda: slosh.simulate(v, slosh.FixedInputs(), x0, "1.0"), "t_final", "real number")
    refused(
        lambda: slosh.simulate(v, slosh.FixedInputs(), x0, 1.0, output_times=["0.5", "1.0"]),
        "output_times",
        "strings",
    )


def test_objects_booleans_and_scalars_are_refused(pendulum):
    v, x0 = pendulum
    refused(lambda: slosh.simulate(v, slosh.FixedInputs(), {"a": 1}, 1.0), "x0", "dict")
    refused(lambda: slosh.simulate(v, slosh.FixedInputs(), [None] * 6, 1.0), "x0", "not numbers")
    refused(lambda: slosh.simulate(v, slosh.FixedInputs(), [True] * 6, 1.0), "x0", "booleans")
    refused(lambda: slosh.simulate(v, slosh.FixedInputs(), 3.0, 1.0), "x0", "0 dimension(s)")
    refused(lambda: slosh.simulate(v, slosh.FixedInputs(), [[1, 2], [3]], 1.0), "x0", "NumPy")


def test_wrong_dimensions_name_the_argument(pendulum):
    v, x0 = pendulum
    refused(lambda: slosh.simulate(v, slosh.FixedInputs(), x0.reshape(2, 3), 1.0), "x0",
            "1-D array", "2 dimension(s)")
    refused(lambda: v.derivative(x0.reshape(6, 1)), "x", "1-D")
    refused(lambda: slosh.lqr(np.eye(2).ravel(), np.ones((2, 1)), np.eye(2), np.eye(1)), "A",
            "2-D array")
    refused(lambda: slosh.lqr(np.eye(2), np.ones((2, 1)), np.eye(2) * 1j, np.eye(1)), "Q",
            "complex")
    refused(lambda: slosh.linearize(v, x0 * 1j), "x0", "complex")
    refused(lambda: slosh.PdAttitude.tuned(v, [str(a) for a in x0], 0.5, 0.7), "x", "strings")
    refused(lambda: slosh.simulate(v, slosh.FixedInputs(), x0, 1.0, atol_vector=x0 * 1j),
            "atol_vector", "complex")
    # The sizes are the library's own check, naming the argument too.
    with pytest.raises(slosh.ValidationError, match=r"^x0\.size\(\) = 3"):
        slosh.simulate(v, slosh.FixedInputs(), x0[:3], 1.0)


def test_good_input_of_every_real_kind_still_flies(pendulum):
    v, x0 = pendulum
    reference = slosh.simulate(v, slosh.FixedInputs(), x0, 1.0, count=2)
    for same in (list(x0), tuple(x0), np.repeat(x0, 2)[::2], x0[::-1][::-1]):  # views too
        tr = slosh.simulate(v, slosh.FixedInputs(), same, 1.0, count=2)
        np.testing.assert_array_equal(tr.x, reference.x)
    integers = np.array([100, 0, 0, 0, 0, 0])
    assert v.energy(integers) == v.energy(integers.astype(float))
    tr = slosh.simulate(v, slosh.FixedInputs(), x0, 1.0, output_times=np.array([0.5, 1.0]))
    assert list(tr.t) == [0.0, 0.5, 1.0]
    p = slosh.presets.pendulum_table_4_1()
    p.x0 = list(x0)
    np.testing.assert_array_equal(p.x0, x0)
    with pytest.raises(slosh.ValidationError, match=r"^x0 = .*complex"):
        p.x0 = x0 * 1j


def test_a_non_finite_x0_is_the_library_error_naming_the_entry(pendulum):
    v, x0 = pendulum
    bad = list(x0)
    bad[2] = math.inf
    with pytest.raises(slosh.ValidationError, match=r"^x0\[2\] = inf: must be finite"):
        slosh.simulate(v, slosh.FixedInputs(), bad, 1.0)


def test_absurd_thrust_and_gimbal_angles_are_refused(pendulum):
    v, x0 = pendulum
    p = slosh.presets.pendulum_table_4_1().parameters
    p.body.F = 1e12
    with pytest.raises(slosh.ValidationError, match=r"^RigidBody\.F = 1e\+12: is implausible"):
        slosh.make_vehicle(p)
    with pytest.raises(slosh.ValidationError, match=r"^FixedInputs\.delta = 1e\+300: must satisfy"):
        slosh.FixedInputs(1e300)
    # A policy returning such an angle fails the run at that time, naming it.
    with pytest.raises(slosh.IntegrationFailure, match=r"delta = 1e\+300 rad at t = 0 s"):
        slosh.simulate(v, lambda t, x: (1e300, 0.0), x0, 1.0)
