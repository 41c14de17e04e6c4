# SPDX-License-Identifier: MIT
"""Loop analysis, state-space models and their export, the trajectory CSV writer, from Python
(issue #29): against closed forms and numpy computed here, and against the C++ structures."""

import importlib.util
import json
import math

import numpy as np
import pytest

import slosh
from conftest import pendulum_lqr_design


def third_order_loop(k):
    """L(s) = k / (s + 1)^3 as a StateSpace (a chain of three first-order lags)."""
    A = [[-1.0, 0.0, 0.0], [1.0, -1.0, 0.0], [0.0, 1.0, -1.0]]
    return slosh.StateSpace(A, [[k], [0.0], [0.0]], [[0.0, 0.0, 1.0]], [[0.0]])


def test_margins_of_k_over_s_plus_1_cubed_equal_the_closed_forms():
    # Independent derivation: arg L = -3 atan(w) = -180 deg at w = sqrt(3), where |L| = k / 8,
    # so GM = 8 / k; |L| = 1 at 1 + w^2 = k^(2/3), PM = 180 - 3 atan(w), delay margin PM / w.
    k = 2.0
    m = slosh.loop_margins(third_order_loop(k))
    assert m.closed_loop_stable and m.classical_defined and m.undefined_reason == ""
    assert m.gain_margin == pytest.approx(8.0 / k, rel=1e-9)
    assert m.gain_margin_db == pytest.approx(20 * math.log10(8.0 / k), rel=1e-9)
    assert m.gain_margin_omega == pytest.approx(math.sqrt(3.0), rel=1e-9)
    wc = math.sqrt(k ** (2.0 / 3.0) - 1.0)
    pm = 180.0 - 3.0 * math.degrees(math.atan(wc))
    assert m.phase_margin_omega == pytest.approx(wc, rel=1e-9)
    assert m.phase_margin_deg == pytest.approx(pm, rel=1e-9)
    assert m.delay_margin == pytest.approx(math.radians(pm) / wc, rel=1e-9)
    assert [c.omega for c in m.phase_crossovers] == pytest.approx([math.sqrt(3.0)], rel=1e-9)
    # the disk margin against numpy on the same grid: alpha = 2 / max |(1 - L) / (1 + L)|
    w = slosh.log_frequency_grid(1e-3, 1e3, 1201)
    L = k / (1j * w + 1.0) ** 3
    assert m.disk_alpha == pytest.approx(2.0 / np.max(np.abs((1 - L) / (1 + L))), rel=1e-3)
    # unstable closed loop: k beyond the gain margin, the margins undefined (NaN), and said why
    u = slosh.loop_margins(third_order_loop(9.0))
    assert not u.closed_loop_stable and not u.classical_defined
    assert math.isnan(u.gain_margin) and "unstable" in u.undefined_reason


def test_frequency_response_equals_the_direct_evaluation():
    v = slosh.make_vehicle(slosh.presets.pendulum_table_4_1().parameters)
    x = np.zeros(6)
    x[0] = 10000.0
    ss = slosh.open_loop_state_space(v, x, slosh.Inputs())
    w = np.array([0.0, 0.05, 0.3, 2.0])
    A, B, C, D = ss.A, ss.B, ss.C, ss.D
    G = slosh.frequency_response(ss, w[1:])
    assert G.shape == (3, C.shape[0], B.shape[1]) and G.dtype == np.complex128
    for k, wk in enumerate(w[1:]):
        direct = C @ np.linalg.solve(1j * wk * np.eye(A.shape[0]) - A, B) + D
        np.testing.assert_allclose(G[k], direct, rtol=1e-9, atol=1e-12)
    with pytest.raises(slosh.ValidationError):
        slosh.frequency_response(ss, [1.0, 0.5])  # not increasing
    g = slosh.log_frequency_grid(0.01, 100.0, 5)
    np.testing.assert_allclose(g, [0.01, 0.1, 1.0, 10.0, 100.0], rtol=1e-12)


def test_loop_of_the_pendulum_lqr_and_its_labelled_poles(pendulum):
    v, _ = pendulum
    x = np.zeros(6)
    x[0] = 10000.0
    lqr = slosh.LqrPolicy(pendulum_lqr_design(v))
    brk = slosh.loop_at_actuator_state_space(v, lqr, x)
    L = slosh.loop_transfer(brk, slosh.InputChannel.DELTA)
    assert (L.state_count(), L.input_count(), L.output_count()) == (6, 1, 1)
    m = slosh.loop_margins(L, slosh.MarginOptions(time_scale=660.0))
    assert m.closed_loop_stable and m.disk_defined and 0.0 < m.disk_alpha < 2.0
    # an LQR loop has at least 60 deg of phase margin at its crossovers (return difference >= 1)
    assert all(abs(c.margin) >= 60.0 - 1e-6 for c in m.gain_crossovers)
    cl = slosh.closed_loop_state_space(v, lqr, x)
    poles = slosh.label_poles(cl, L)
    got = np.sort_complex(np.array([p.value for p in poles]))
    np.testing.assert_allclose(got, np.sort_complex(np.linalg.eigvals(cl.A)), rtol=1e-9,
                               atol=1e-12)
    assert [p.frequency for p in poles] == sorted(p.frequency for p in poles)
    modes = {p.mode for p in poles}
    assert "slosh 1" in modes and "rigid" in modes
    for p in poles:
        expected = -p.value.real / abs(p.value) if p.value != 0 else 0.0  # 0 for lambda = 0
        assert p.damping == pytest.approx(expected, rel=1e-12)
        assert math.isnan(p.loop_gain) == (not p.mode.startswith("slosh"))


def test_state_space_from_matrices_names_units_and_errors():
    ss = slosh.StateSpace([[0, 1], [-4, -0.4]], [[0], [1]], states=["theta", "theta_dot"],
                          inputs=[("tau", "N m")], kind="oscillator")
    assert ss.state_units == ["rad", "rad/s"] and ss.input_units == ["N m"]
    assert ss.output_names == ss.state_names and np.array_equal(ss.C, np.eye(2))
    assert ss.D.shape == (2, 1) and not ss.D.any() and ss.kind == "oscillator"
    with pytest.raises(slosh.ValidationError, match=r"StateSpace\.B is 2 x 1, must be 2 x 2"):
        slosh.StateSpace(np.eye(2), [[0], [1]], inputs=["a", "b"])
    with pytest.raises(slosh.ValidationError, match=r"StateSpace\.A\(0, 1\)"):
        slosh.StateSpace([[0, math.nan], [0, 0]], [[0], [1]])
    with pytest.raises(slosh.ValidationError, match="^A = "):
        slosh.StateSpace([[0, 1j], [0, 0]], [[0], [1]])


def test_state_space_export_round_trips(tmp_path):
    ss = slosh.StateSpace([[0, 1], [-4, -0.4]], [[0], [1]], [[1, 0]], [[0.5]],
                          states=["theta", "theta_dot"], inputs=["delta"], outputs=["theta"])
    j = json.loads(slosh.to_json(ss))
    np.testing.assert_array_equal(np.array(j["A"]), ss.A)
    assert "theta_dot" in json.dumps(j)
    assert slosh.to_csv(ss, "A").splitlines()[0].count(",") == 2
    with pytest.raises(slosh.ValidationError, match="which = 'E'"):
        slosh.to_csv(ss, "E")
    assert "A = [" in slosh.to_matlab(ss)
    slosh.write_state_space(ss, tmp_path / "osc")
    spec = importlib.util.spec_from_file_location("osc", tmp_path / "osc.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    for name in "ABCD":
        np.testing.assert_array_equal(np.asarray(getattr(mod, name), dtype=float),
                                      getattr(ss, name))
        assert (tmp_path / f"osc_{name}.csv").exists()
    assert (tmp_path / "osc.m").exists() and (tmp_path / "osc.json").exists()
    with pytest.raises(slosh.ValidationError, match="must be a MATLAB/Octave and Python name"):
        slosh.write_state_space(ss, tmp_path / "osc.v2")


def test_write_csv_writes_the_table_and_its_metadata(tmp_path, pendulum):
    v, x0 = pendulum
    lim = slosh.Limited(slosh.LqrPolicy(pendulum_lqr_design(v)), slosh.ActuatorLimits(1e-3, 10.0))
    tr = slosh.simulate(v, lim, x0, 20.0, dt=0.5, rtol=1e-9)
    path = tmp_path / "run.csv"
    slosh.write_csv(str(path), tr, slosh.CsvMetadata(model="Table 4.1", rtol=1e-9))
    header = path.read_text().splitlines()[0].split(",")
    assert header == tr.columns
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    np.testing.assert_array_equal(data, tr.table())  # 17 significant digits: lossless
    meta = json.loads((tmp_path / "run.csv.meta.json").read_text())
    assert meta["library"] == "slosh " + slosh.__version__
    assert meta["model"] == "Table 4.1" and meta["samples"] == len(tr) and meta["rtol"] == 1e-9
    assert meta["steps"] == tr.stats.steps and meta["columns"] == tr.columns
    assert meta["atol"] is None  # NaN: not given
    with pytest.raises(RuntimeError, match="no_such_dir"):
        slosh.write_csv(str(tmp_path / "no_such_dir" / "x.csv"), tr)


def test_limited_takes_a_python_callable(pendulum):
    # The same law built in and as a Python callable, behind the same limits: the same flight
    # (difference-quotient Jacobian against AD: to the integrator's tolerance), the same
    # saturated samples, and the clamp reported.
    v, x0 = pendulum
    lqr = slosh.LqrPolicy(pendulum_lqr_design(v))
    limits = slosh.ActuatorLimits(0.2 * slosh.DEG, 50.0)
    law = lambda t, x: tuple(lqr(t, x))  # noqa: E731
    py = slosh.Limited(law, limits)
    assert py.policy is law and py.limits.delta_max == limits.delta_max
    built_in = slosh.simulate(v, slosh.Limited(lqr, limits), x0, 60.0, dt=0.5, rtol=1e-10)
    from_py = slosh.simulate(v, py, x0, 60.0, dt=0.5, rtol=1e-10)
    assert from_py.limits_reported and built_in.limits_reported
    assert from_py.stats.jacobian != built_in.stats.jacobian
    assert from_py.saturated.any()
    np.testing.assert_array_equal(from_py.saturated, built_in.saturated)
    np.testing.assert_allclose(from_py.x, built_in.x, rtol=0, atol=1e-6 * np.abs(x0).max())
    assert np.abs(from_py.inputs[:, 0]).max() <= limits.delta_max
    assert np.abs(from_py.inputs[:, 1]).max() <= limits.moment_max
    # the limits are the Limited's own: a copy handed out cannot change them behind its back
    py.limits.delta_max = 1.0
    assert py.limits.delta_max == limits.delta_max
    s = py.report(0.0, x0)
    assert s.saturated == (abs(s.requested.delta) > limits.delta_max)
    assert py(0.0, x0).delta == pytest.approx(max(-limits.delta_max,
                                                  min(limits.delta_max, s.requested.delta)))
    # a bare callable's own clamping is not seen: its limits are "not reported"
    assert not slosh.simulate(v, law, x0, 1.0, dt=0.5).limits_reported
    # the state-space models take it too (central differences of the clamped law)
    x = np.zeros(6)
    x[0] = 10000.0
    wide = slosh.Limited(law, slosh.ActuatorLimits(10 * slosh.DEG, 1e4))
    np.testing.assert_allclose(slosh.closed_loop_state_space(v, wide, x).A,
                               slosh.closed_loop_state_space(v, lqr, x).A, rtol=1e-6, atol=1e-9)
    with pytest.raises(TypeError, match="already limited"):
        slosh.Limited(py, limits)
    with pytest.raises(TypeError, match="Python callable"):
        slosh.Limited(42, limits)


def test_trajectory_plots_itself_and_converts_to_a_dataframe(pendulum, tmp_path):
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    v, x0 = pendulum
    tr = slosh.simulate(v, slosh.PdAttitude.tuned(v, x0, omega=0.5, zeta=0.7), x0, 10.0, dt=0.5)
    ax = tr.plot("theta", "psi_1", degrees=True)
    lines = ax.get_lines()
    assert [ln.get_label() for ln in lines] == ["theta [deg]", "psi_1 [deg]"]
    np.testing.assert_allclose(lines[0].get_ydata(), np.degrees(tr.column("theta")))
    np.testing.assert_array_equal(lines[1].get_xdata(), tr.t)
    assert ax.get_xlabel() == "t [s]" and ax.get_ylabel() == "deg"
    ax.figure.savefig(tmp_path / "theta.png")
    assert (tmp_path / "theta.png").stat().st_size > 1000
    with pytest.raises(slosh.ValidationError, match="column = 'nope'"):
        tr.plot("nope")
    try:
        import pandas  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError, match="needs pandas"):
            tr.to_dataframe()
    else:
        df = tr.to_dataframe()
        assert list(df.columns) == tr.columns and len(df) == len(tr)
        np.testing.assert_array_equal(df["theta"].to_numpy(), tr.column("theta"))


def test_to_dataframe_hands_pandas_every_column(pendulum, monkeypatch):
    # pandas is not a dependency: a stand-in module records what to_dataframe() gives it (the
    # real pandas runs in the test above where it is installed).
    import sys
    import types

    v, x0 = pendulum
    tr = slosh.simulate(v, slosh.FixedInputs(), x0, 1.0, dt=0.5)
    fake = types.ModuleType("pandas")
    fake.DataFrame = lambda data, columns: ("frame", data, columns)
    monkeypatch.setitem(sys.modules, "pandas", fake)
    tag, data, columns = tr.to_dataframe()
    assert tag == "frame" and columns == tr.columns and list(data) == tr.columns
    for name in tr.columns:
        np.testing.assert_array_equal(data[name], tr.column(name))


def test_a_transformed_law_is_refused_as_a_policy_and_submodules_import(pendulum):
    v, x0 = pendulum
    with pytest.raises(TypeError, match="ExactInversion"):
        slosh.simulate(v, slosh.PendulumLyapunov(v, slosh.thesis_pendulum_gains()), x0, 1.0)
    import importlib

    assert importlib.import_module("slosh.tanks") is slosh.tanks
    assert importlib.import_module("slosh.presets") is slosh.presets
    if hasattr(slosh, "campaign"):
        from slosh.campaign import run_campaign  # noqa: F401


def test_frozen_fuel_flies_the_rigid_vehicle_and_gives_its_loops(two_mass):
    v, x0 = two_mass
    rigid = slosh.FrozenFuel(v)
    assert rigid.state_names == ["v_x", "v_z", "theta", "theta_dot"] and rigid.vehicle is v
    # its linearization (automatic differentiation) against central differences of its own
    # derivative, computed here
    x = np.array(x0[:4], dtype=float)
    x[2] = 0.02
    ol = slosh.open_loop_state_space(rigid, x)
    f0 = rigid.derivative(x)
    for j in range(4):
        h = 1e-6 * max(1.0, abs(x[j]))
        e = np.zeros(4)
        e[j] = h
        col = (rigid.derivative(x + e) - rigid.derivative(x - e)) / (2 * h)
        np.testing.assert_allclose(ol.A[:, j], col, rtol=1e-6, atol=1e-9)
    assert f0.shape == (4,)
    # physics: thrust along the axis with the gimbal centred and no rotation accelerates every
    # mass alike, v_x(t) = v_x(0) + F t / m_total, and nothing else moves
    p = slosh.presets.avum_two_mass().parameters
    m_total = p.body.m + p.fixed.m0 + sum(mode.m for mode in p.modes)
    rest = np.array([x0[0], 0.0, 0.0, 0.0])
    tr = slosh.simulate(rigid, slosh.FixedInputs(), rest, 100.0, dt=10.0, rtol=1e-10)
    np.testing.assert_allclose(tr.column("v_x"), x0[0] + p.body.F * tr.t / m_total, rtol=1e-9)
    np.testing.assert_allclose(tr.x[:, 1:], 0.0, atol=1e-9)
    # a vehicle policy flies the rigid vehicle through OnFrozenFuel (and bare, the same way)
    pd = slosh.PdAttitude.tuned(v, x0, omega=0.5, zeta=0.7)
    on = slosh.OnFrozenFuel(rigid, pd)
    a = slosh.simulate(rigid, on, x, 60.0, dt=1.0)
    b = slosh.simulate(rigid, pd, x, 60.0, dt=1.0)
    np.testing.assert_array_equal(a.x, b.x)
    assert abs(a.column("theta")[-1]) < 1e-3 * abs(x[2])  # the PD settles the rigid vehicle
    cl = slosh.closed_loop_state_space(rigid, on, x)
    assert np.all(np.linalg.eigvals(cl.A).real <= 1e-12)
    L = slosh.loop_transfer(slosh.loop_at_actuator_state_space(rigid, on, x),
                            slosh.InputChannel.DELTA)
    assert slosh.loop_margins(L).closed_loop_stable
    with pytest.raises(TypeError):
        slosh.FrozenFuel(42)
    with pytest.raises(TypeError, match="built-in policy"):  # a slosh object, no policy
        slosh.simulate(rigid, slosh.FrozenFuel(v), x, 1.0)
    with pytest.raises(slosh.ValidationError, match="another FrozenFuel"):
        slosh.simulate(slosh.FrozenFuel(v), on, x, 1.0)
    with pytest.raises(slosh.ValidationError, match="size"):
        slosh.simulate(rigid, pd, x0, 1.0)  # the vehicle's state, not the rigid one
