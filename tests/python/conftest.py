# SPDX-License-Identifier: MIT
"""Shared fixtures of the slosh Python tests (run by ctest as python.pytest, PYTHONPATH = the
build tree's python/ directory; or by hand: PYTHONPATH=build/release/python pytest tests/python)."""

import os
import pathlib

import numpy as np
import pytest

import slosh

REPO = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture
def pendulum():
    """The Table 4.1 vehicle (one pendulum, dynamic N) and its section 4.2 initial state."""
    p = slosh.presets.pendulum_table_4_1()
    return slosh.make_vehicle(p.parameters), np.array(p.x0)


@pytest.fixture
def two_mass():
    """The Table 3.1 vehicle (two mass-spring modes) and its section 3.2 initial state."""
    p = slosh.presets.avum_two_mass()
    return slosh.make_vehicle(p.parameters), np.array(p.x0)


def pendulum_lqr_design(vehicle):
    """The section 4.2.1 design from Python: states [theta, theta_dot, psi, psi_dot], inputs
    [delta, M], Q = I, R = diag(10, 0.01), at rest with v_x = 10000 m/s."""
    x_ref = np.zeros(6)
    x_ref[0] = 10000.0
    return slosh.design_lqr(
        vehicle,
        x_ref,
        slosh.Inputs(),
        [2, 3, 4, 5],
        [slosh.InputChannel.DELTA, slosh.InputChannel.MOMENT],
        np.eye(4),
        np.diag([10.0, 0.01]),
    )


def pytest_configure(config):
    os.environ.setdefault("MPLBACKEND", "Agg")
