# SPDX-License-Identifier: MIT
"""slosh: dynamics and control of space vehicles with liquid fuel slosh, from Python.

The C++ library (header-only, C++20, SUNDIALS CVODES) bound with pybind11; see docs/python.md.
SI units throughout: m, kg, s, N, rad (angles in radians; ``slosh.DEG`` is one degree).

Typical use::

    import slosh
    p = slosh.presets.pendulum_table_4_1()
    vehicle = slosh.make_vehicle(p.parameters)
    policy = slosh.PdAttitude.tuned(vehicle, p.x0, omega=0.5, zeta=0.7)
    tr = slosh.simulate(vehicle, policy, p.x0, 60.0, dt=0.1)
    tr.column("theta")          # numpy array, rad

A policy is a slosh policy object (FixedInputs, PdAttitude, LqrPolicy, Limited, ExactInversion), run in
C++ with the GIL released, or any Python callable ``policy(t, x) -> (delta, M)``.
"""



def _check_can_load():
    """Names what is missing when the compiled module cannot load in this interpreter: numpy,
    or a module built for another Python (both otherwise surface as pybind11's bare
    "initialization failed" or "No module named 'slosh._slosh'")."""
    import glob
    import importlib.machinery
    import os
    import sys

    where = f"this interpreter ({sys.executable}, Python {sys.version.split()[0]})"
    try:
        import numpy  # noqa: F401  (every array in and out of the module is numpy's)
    except ImportError as e:
        raise ImportError(
            f"slosh needs numpy, which {where} cannot import ({e}). Install it for this "
            "interpreter (Debian: apt-get install python3-numpy; pip: pip install numpy), or "
            "run the Python slosh was built for."
        ) from e
    here = os.path.dirname(os.path.abspath(__file__))
    built = [os.path.basename(f) for f in glob.glob(os.path.join(here, "_slosh.*"))
             if not f.endswith((".py", ".pyc", ".pyi"))]
    suffixes = importlib.machinery.EXTENSION_SUFFIXES
    loadable = any(os.path.exists(os.path.join(here, "_slosh" + sfx)) for sfx in suffixes)
    if built and not loadable:
        raise ImportError(
            f"slosh's compiled module ({', '.join(built)}, in {here}) was built for another "
            f"Python: {where} loads extension modules named _slosh{suffixes[0]}. Rebuild slosh "
            "with this interpreter (cmake -DPython3_EXECUTABLE=" + sys.executable + "), or run "
            "the Python it was built for."
        )


_check_can_load()
from . import _slosh  # noqa: E402
from ._slosh import *  # noqa: F401,F403,E402  (the bound classes and functions)
from ._slosh import (  # noqa: F401,E402  (names used below, and the private reference helpers)
    CvodeIteration,
    CvodeJacobian,
    CvodeLinearSolver,
    CvodeMethod,
    CvodeOptions,
    OutputEveryStep,
    OutputGrid,
    OutputTimes,
    SimulationOptions,
    Trajectory,
    ValidationError,
    excitation,
    presets,
    spatial,
    tanks,
)

__version__ = _slosh.__version__


def _register_submodules():
    """`import slosh.tanks` (and presets, campaign) as for any package: the submodules live in
    the compiled module, so they are entered in sys.modules under their package names."""
    import sys

    for name in ("presets", "tanks", "excitation", "spatial", "campaign"):
        sub = getattr(_slosh, name, None)
        if sub is not None:
            sys.modules.setdefault(f"{__name__}.{name}", sub)


_register_submodules()

#: Columns of Trajectory.table(), after the state columns: the command (after limits), the request
#: and the per-sample flags (the CSV layout of the C++ CsvWriter).
INPUT_COLUMNS = ("delta", "M", "delta_cmd", "M_cmd", "saturated", "infeasible")

_ENUMS = {
    "method": (CvodeMethod, {"bdf": CvodeMethod.BDF, "adams": CvodeMethod.ADAMS}),
    "iteration": (
        CvodeIteration,
        {"newton": CvodeIteration.NEWTON, "fixed_point": CvodeIteration.FIXED_POINT},
    ),
    "jacobian": (
        CvodeJacobian,
        {
            "auto": CvodeJacobian.AUTO,
            "analytic": CvodeJacobian.ANALYTIC,
            "difference_quotient": CvodeJacobian.DIFFERENCE_QUOTIENT,
        },
    ),
    "linear_solver": (
        CvodeLinearSolver,
        {
            "eigen_lu": CvodeLinearSolver.EIGEN_LU,
            "sundials_dense": CvodeLinearSolver.SUNDIALS_DENSE,
        },
    ),
}

_CVODE_FIELDS = (
    "rtol",
    "atol",
    "max_steps",
    "max_order",
    "stability_limit_detection",
    "initial_step",
    "max_step",
    "stop_at_root",
    "max_nonlinear_iterations",
    "max_error_test_failures",
    "max_convergence_failures",
)


def _real(name, value):
    """A real number (int or float, NumPy's included), or ValidationError naming the argument:
    float() would take "660" and refuse 1j with a bare TypeError (issue #26)."""
    import numbers

    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        error = ValidationError(
            f"{name} = {value!r}: must be a real number (int or float; got {type(value).__name__})"
        )
        error.field = name
        raise error
    return float(value)


def _enum(name, value):
    cls, by_name = _ENUMS[name]
    if isinstance(value, cls):
        return value
    if isinstance(value, str) and value.lower() in by_name:
        return by_name[value.lower()]
    raise ValidationError(
        f"{name} = {value!r}: must be one of {sorted(by_name)} or a {cls.__name__}"
    )


def simulation_options(
    t_final=None,
    *,
    options=None,
    dt=None,
    count=None,
    output_times=None,
    every_step=False,
    atol_vector=None,
    slosh_bound=None,
    energy_balance=None,
    method=None,
    iteration=None,
    jacobian=None,
    linear_solver=None,
    **cvode,
):
    """The SimulationOptions of simulate()'s keyword arguments (see simulate())."""
    if (
        isinstance(options, SimulationOptions)
        and t_final is None
        and not cvode
        and all(
            v is None
            for v in (dt, count, output_times, atol_vector, slosh_bound, energy_balance, method,
                      iteration, jacobian, linear_solver)
        )
        and not every_step
    ):
        return options  # as given (simulate() does not modify it)
    opt = SimulationOptions()
    if options is not None:
        if isinstance(options, CvodeOptions):
            opt.cvode = options
        elif isinstance(options, SimulationOptions):
            opt.cvode = options.cvode
            opt.slosh_bound = options.slosh_bound
            opt.energy_balance = options.energy_balance
        else:
            raise TypeError("options must be a SimulationOptions or a CvodeOptions")
    c = opt.cvode
    for key, value in cvode.items():
        if key not in _CVODE_FIELDS:
            raise TypeError(f"simulate() got an unexpected keyword argument {key!r}")
        if value is not None:
            setattr(c, key, value)
    for key, value in (
        ("method", method),
        ("iteration", iteration),
        ("jacobian", jacobian),
        ("linear_solver", linear_solver),
    ):
        if value is not None:
            setattr(c, key, _enum(key, value))
    if atol_vector is not None:
        c.atol_vector = _slosh._real_array("atol_vector", atol_vector, 1)
    if t_final is not None:
        c.stop_time = _real("t_final", t_final)
    chosen = [
        name
        for name, value in (
            ("dt", dt),
            ("count", count),
            ("output_times", output_times),
            ("every_step", every_step or None),
        )
        if value is not None
    ]
    if len(chosen) > 1:
        raise ValidationError(
            "output: give at most one of dt, count, output_times, every_step (got "
            f"{', '.join(chosen)})"
        )
    if dt is not None:
        c.output = OutputGrid(dt=_real("dt", dt))
    elif count is not None:
        c.output = OutputGrid(count=int(count))
    elif output_times is not None:
        c.output = OutputTimes(_slosh._real_array("output_times", output_times, 1))
    elif every_step:
        c.output = OutputEveryStep()
    opt.cvode = c
    if slosh_bound is not None:
        opt.slosh_bound = _real("slosh_bound", slosh_bound)
    if energy_balance is not None:
        opt.energy_balance = bool(energy_balance)
    return opt


def simulate(vehicle, policy, x0, t_final=None, *, events=(), **options):
    """Simulates ``vehicle`` under ``policy`` from ``x0`` (at t = 0) to ``t_final`` [s].

    vehicle:  a MassSpringVehicle or a PendulumVehicle, or a plant around one: FrozenFuel,
              RateLimitedGimbal, PadeDelay, WithAttitudeIntegral (flies its PidAttitude),
              CommandedAccelerationPlant (flies a Lyapunov law: simulate_commanded_acceleration),
              tanks.DepletingVehicle (every run ends at burn-out).
    policy:   a slosh policy (FixedInputs, PdAttitude, LqrPolicy, Limited, ExactInversion,
              ActuatorErrors; on a DepletingVehicle also OnDepletingVehicle), integrated in
              C++ with the GIL released and the automatic-differentiation Jacobian; or a Python
              callable ``policy(t, x) -> (delta [rad], M [N m])`` (x a float64 array, a copy),
              integrated with CVODE's difference-quotient Jacobian, the GIL taken for each call.
    x0:       initial state (layout ``vehicle.state_names``: 4 + 2N values for a vehicle).
    events:   callables ``g(t, x) -> float``; a sign change is an event (recorded, and with
              stop_at_root=True, the default, the run stops there).

    Options (keywords; defaults are the C++ library's): rtol (1e-8), atol (1e-10), atol_vector,
    method ('bdf' | 'adams'), iteration ('newton' | 'fixed_point'), jacobian ('auto' | 'analytic'
    | 'difference_quotient'), linear_solver ('eigen_lu' | 'sundials_dense'), max_steps (100000
    per output interval), max_order, stability_limit_detection (False), initial_step, max_step
    [s], stop_at_root; output: one of
    dt [s], count (intervals; default 1000), output_times [s], every_step=True; slosh_bound (m or
    rad), energy_balance (True); or options= a SimulationOptions / CvodeOptions to start from.

    Returns a Trajectory. Raises ValidationError for bad arguments, IntegrationFailure (with the
    partial trajectory as ``.partial``) when the integrator fails; an exception raised by a
    Python policy or event is re-raised as itself, with its traceback.
    """
    opt = simulation_options(t_final, **options)
    return _slosh._simulate(vehicle, policy, x0, opt, list(events))


def simulate_commanded_acceleration(vehicle, law, x0, t_final=None, *, events=(), **options):
    """The thesis's ideal transformed-input plant flown by a Lyapunov law (MassSpringLyapunov or
    PendulumLyapunov): the plant follows (u1, u2) exactly and the delta, M that would realize
    them are reported (``infeasible`` where no real gimbal angle does). Options as simulate()."""
    opt = simulation_options(t_final, **options)
    return _slosh._simulate_commanded_acceleration(vehicle, law, x0, opt, list(events))


def _spatial_simulate(plant, policy, x0, t_final=None, *, swing_bound=None,
                      displacement_bound=None, options=None, **keywords):
    """Simulates a spatial ``plant`` under ``policy`` from ``x0`` (at t = 0) to ``t_final`` [s]
    (C++ slosh::spatial::simulate()); returns a slosh.spatial.Run.

    plant:   a slosh.spatial Vehicle, DepletingVehicle (the run ends at the first burn-out),
             RateLimitedGimbal or WithAttitudeIntegral.
    policy:  a slosh.spatial PdAttitude, LqrPolicy, PidAttitude (on its WithAttitudeIntegral),
             Actuated, PitchPlanePolicy or Inputs (constant): run in C++ with the GIL released;
             or a Python callable ``policy(t, x) -> Inputs`` (or five numbers delta_p, delta_y
             [rad], M_x, M_y, M_z [N m]), the GIL taken for each call. Either way CVODE's
             difference-quotient Jacobian (the spatial closed loop is not differentiated).
    x0:      initial state (layout ``plant.state_names``).

    Options: swing_bound [rad] and displacement_bound [m] (validity bounds of the pendulums and
    spring-masses; default none), energy_balance, and the CVODE and output keywords of
    slosh.simulate() (rtol, atol, method, dt, count, output_times, every_step, ...); or
    options= a spatial.SimulationOptions or a CvodeOptions to start from. Raises as
    slosh.simulate() (ValidationError, IntegrationFailure with ``.partial``, KeyboardInterrupt
    on Ctrl-C with ``.partial``)."""
    from . import spatial as _spatial

    if "slosh_bound" in keywords:
        raise TypeError("spatial.simulate(): slosh_bound is planar; use swing_bound [rad] and "
                        "displacement_bound [m]")
    if isinstance(options, SimulationOptions):
        raise TypeError("spatial.simulate(): options is a planar SimulationOptions; pass a "
                        "spatial.SimulationOptions or a CvodeOptions")
    if "events" in keywords:
        raise TypeError("spatial.simulate(): a spatial run takes no events (a DepletingVehicle's "
                        "burn-out ends it by itself)")
    base = None
    if isinstance(options, _spatial.SimulationOptions):
        base = options
        planar = simulation_options(t_final, options=options.cvode, **keywords)
    else:
        planar = simulation_options(t_final, options=options, **keywords)
    opt = _spatial.SimulationOptions(cvode=planar.cvode, energy_balance=planar.energy_balance)
    if base is not None:
        opt.swing_bound = base.swing_bound
        opt.displacement_bound = base.displacement_bound
        if "energy_balance" not in keywords:
            opt.energy_balance = base.energy_balance
    if swing_bound is not None:
        opt.swing_bound = swing_bound
    if displacement_bound is not None:
        opt.displacement_bound = displacement_bound
    return _spatial._simulate(plant, policy, x0, opt)


spatial.simulate = _spatial_simulate  # the compiled submodule takes the pure-Python wrapper
spatial.simulate.__module__ = "slosh.spatial"
spatial.simulate.__name__ = "simulate"
spatial.simulate.__qualname__ = "simulate"


# --- Trajectory helpers (pure Python) ----------------------------------------------------------


def _columns(self):
    """Column names of table(): t, the states, delta, M, delta_cmd, M_cmd, saturated,
    infeasible, then the policy's extra columns; for a run with outputs (a spatial run, a tank
    under prescribed motion): t, the states, then ``output_names``."""
    if self.output_names:
        return ["t", *self.names, *self.output_names]
    return ["t", *self.names, *INPUT_COLUMNS, *self.extra_names]


def _column(self, name):
    """The column called ``name`` (a state name such as 'theta' or 's_1', 't', 'delta', 'M',
    'delta_cmd', 'M_cmd', 'saturated', 'infeasible', or an extra column such as 'V') as a 1-D
    numpy array, SI units. Raises ValidationError naming the column when there is none."""
    if name == "t":
        return self.t
    names = self.names
    if name in names:
        return self.x[:, names.index(name)]
    outputs = self.output_names
    if name in outputs:
        return self.outputs[:, outputs.index(name)]
    if outputs:
        raise ValidationError(
            f"column = '{name}': not a column of this trajectory ({', '.join(self.columns)})"
        )
    if name in INPUT_COLUMNS[:4]:
        block = self.inputs if name in ("delta", "M") else self.requested
        return block[:, 0 if name.startswith("delta") else 1]
    if name == "saturated":
        return self.saturated
    if name == "infeasible":
        return self.infeasible
    extra = self.extra_names
    if name in extra:
        return self.extra[:, extra.index(name)]
    raise ValidationError(
        f"column = '{name}': not a column of this trajectory ({', '.join(self.columns)})"
    )


def _table(self):
    """Every column of ``columns`` as one float64 array, one row per sample (flags as 0/1)."""
    import numpy as np

    n = len(self)
    if self.output_names:
        return np.hstack([self.t.reshape(n, 1), self.x.reshape(n, len(self.names)),
                          self.outputs.reshape(n, len(self.output_names))])
    parts = [
        self.t.reshape(n, 1),
        self.x.reshape(n, len(self.names)),
        self.inputs.reshape(n, 2),
        self.requested.reshape(n, 2),
        self.saturated.astype(float).reshape(n, 1),
        self.infeasible.astype(float).reshape(n, 1),
        self.extra.reshape(n, len(self.extra_names)),
    ]
    return np.hstack(parts)


def _to_dict(self):
    """{column name: 1-D numpy array} for every column (e.g. ``pandas.DataFrame(tr.to_dict())``)."""
    return {name: self.column(name) for name in self.columns}


def _repr(self):
    s = self.stats
    return (
        f"<slosh.Trajectory: {len(self)} samples, t = {self.t[0] if len(self) else 0:g}.."
        f"{self.t[-1] if len(self) else 0:g} s, {len(self.names)} states, {s.steps} steps>"
    )


def _to_dataframe(self):
    """The trajectory as a pandas DataFrame: one column per name of ``columns`` (SI units; the
    flags as bool), indexed by nothing but the row number (``t`` is a column). Needs pandas
    (``pip install pandas``, Debian: ``apt-get install python3-pandas``); raises ImportError
    saying so otherwise."""
    try:
        import pandas
    except ImportError as e:
        raise ImportError(
            "Trajectory.to_dataframe() needs pandas, which this interpreter cannot import "
            f"({e}): pip install pandas (Debian: apt-get install python3-pandas), or use "
            "tr.to_dict() / tr.table()"
        ) from e
    return pandas.DataFrame(self.to_dict(), columns=self.columns)


#: Units of the trajectory columns for plot labels (state names by their prefix).
_UNITS = {"t": "s", "v_x": "m/s", "v_z": "m/s", "theta": "rad", "theta_dot": "rad/s",
          "delta": "rad", "delta_cmd": "rad", "M": "N m", "M_cmd": "N m", "V": ""}


def _unit(name):
    if name in _UNITS:
        return _UNITS[name]
    rate = name.endswith("_dot")
    base = name[:-4] if rate else name
    if base.startswith("s_"):
        return "m/s" if rate else "m"
    if base.startswith("psi_"):
        return "rad/s" if rate else "rad"
    return ""


def _plot(self, *names, ax=None, degrees=False, **kwargs):
    """Plots the columns ``names`` (default: theta) against t with matplotlib, on ``ax`` (a new
    figure's axes by default); ``degrees=True`` shows angles (rad columns) in degrees. Extra
    keywords go to ``ax.plot``. Returns the axes. Raises ValidationError for a name that is no
    column (``columns`` lists them)."""
    import math

    import matplotlib.pyplot as plt

    names = names or ("theta",)
    if ax is None:
        _, ax = plt.subplots()
    units = set()
    for name in names:
        y = self.column(name)
        unit = _unit(name)
        if degrees and unit.startswith("rad"):
            y = y * (180.0 / math.pi)
            unit = "deg" + unit[3:]
        units.add(unit)
        ax.plot(self.t, y, label=f"{name} [{unit}]" if unit else name, **kwargs)
    ax.set_xlabel("t [s]")
    if len(units) == 1 and next(iter(units)):
        ax.set_ylabel(next(iter(units)))
    ax.grid(True, alpha=0.3)
    ax.legend()
    return ax


Trajectory.columns = property(_columns)
Trajectory.to_dataframe = _to_dataframe
Trajectory.plot = _plot
Trajectory.column = _column
Trajectory.table = _table
Trajectory.to_dict = _to_dict
Trajectory.__repr__ = _repr

# Former names of the output schedules and the integrator counters (before the C++ names
# OutputGrid, OutputTimes, OutputEveryStep and IntegratorStats were taken over, issue #29):
# they still work, with a DeprecationWarning, for one minor version.
_RENAMED = {
    "CvodeGrid": "OutputGrid",
    "CvodeTimes": "OutputTimes",
    "CvodeEveryStep": "OutputEveryStep",
    "CvodeStats": "IntegratorStats",
    "GimbalServo": "RateLimitedGimbal",
}


def __getattr__(name):
    if name in _RENAMED:
        import warnings

        warnings.warn(
            f"slosh.{name} is deprecated: use slosh.{_RENAMED[name]}",
            DeprecationWarning,
            stacklevel=2,
        )
        return getattr(_slosh, _RENAMED[name])
    raise AttributeError(f"module 'slosh' has no attribute '{name}'")
