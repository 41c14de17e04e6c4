# SPDX-License-Identifier: MIT
"""slosh.campaign (issue #29): built-in scenarios and a Python one, against runs flown one at a
time and against statistics computed here; thread-count invariance; specification errors; the
result files."""

import json
import math

import numpy as np
import pytest

import slosh

sc = getattr(slosh, "campaign", None)
pytestmark = pytest.mark.skipif(sc is None, reason="module built without nlohmann-json")

SHORT = dict(t_end=60.0, check_verdicts=False)


def same_metrics(a, b):
    """Equal metrics, NaN (a settling time never reached) equal to NaN."""
    assert list(a.as_dict()) == list(b.as_dict())
    np.testing.assert_equal(list(a.as_dict().values()), list(b.as_dict().values()))


def two_mass_spec(scenario):
    text = json.dumps({
        "scenario": "two_mass_lyapunov",
        "dispersions": {
            "body.F": {"normal": {"sd_rel": 0.02}},
            "modes[0].omega": {"uniform": {"plus_minus_rel": 0.1}},
            "x0.theta": {"uniform": {"plus_minus": 0.0175}},
        },
    })
    return sc.make_spec(sc.parse_campaign_json(text, "test.json"), scenario)


def test_builtin_campaign_equals_its_runs_one_at_a_time_on_any_thread_count():
    scenario = sc.scenario("two_mass_lyapunov", sc.ScenarioOptions(**SHORT))
    assert scenario.find("body.F") >= 0 and scenario.modes == 2 and scenario.slosh_unit == "m"
    spec = two_mass_spec(scenario)
    assert spec.parameters == ["body.F", "modes[0].omega", "x0.theta"] and len(spec) == 3
    one = sc.run_campaign(scenario, spec, runs=6, seed=7, threads=1)
    two = sc.run_campaign(scenario, spec, runs=6, seed=7, threads=2)
    assert [r.index for r in one.records] == list(range(6)) and not one.partial
    for a, b in zip(one.records, two.records):
        assert a.drawn == b.drawn
        same_metrics(a.metrics, b.metrics)
    for rec in one.records:
        alone, tr = sc.run_one(scenario, spec, 7, rec.index)
        same_metrics(alone.metrics, rec.metrics)
        assert rec.status == sc.RunStatus.OK and rec.completed()
        # the metric read off the run's own trajectory (theta at the end, in degrees)
        assert rec.metrics.theta_end_deg == pytest.approx(math.degrees(tr.column("theta")[-1]),
                                                          rel=1e-12, abs=1e-15)
        assert rec.envelope.shape == (3, len(one.envelope_times))
        # the metrics of the run's trajectory measured from Python: the same
        same_metrics(sc.compute_metrics(tr, 2, sc.MetricOptions(slosh_bound=0.5)),
                     rec.metrics)
    # the draws: run k's value depends on (seed, k, name) only
    np.testing.assert_array_equal(one.records[3].drawn, spec.draw_all(7, 3))


def test_summary_statistics_equal_numpy_over_the_records(tmp_path):
    scenario = sc.scenario("two_mass_lyapunov", sc.ScenarioOptions(**SHORT))
    spec = two_mass_spec(scenario)
    result = sc.run_campaign(scenario, spec, runs=10, seed=3)
    s = sc.summarize(result)
    assert s.requested == 10 and s.finished == 10 and s.status_counts["ok"] == s.completed
    names = sc.metric_names()
    by_name = {m.name: m for m in s.metrics}
    assert list(by_name) == names
    values = np.array([r.metrics.as_dict()["peak_slosh"] for r in result.records])
    st = by_name["peak_slosh"].stats
    assert st.mean == pytest.approx(values.mean(), rel=1e-12)
    assert st.sd == pytest.approx(values.std(ddof=1), rel=1e-10)
    assert st.percentiles[50.0] == pytest.approx(np.percentile(values, 50), rel=1e-12)
    assert s.sensitivity.shape == (3, len(names))
    sc.write_results(tmp_path, result, s, scenario.description)
    rows = (tmp_path / "runs.csv").read_text().splitlines()
    assert len(rows) == 11
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["runs_finished"] == 10 and summary["scenario"] == "two_mass_lyapunov"


def test_a_python_scenario_flies_its_callable_with_the_drawn_values():
    p = slosh.presets.pendulum_table_4_1()
    vehicle = slosh.make_vehicle(p.parameters)
    pd = slosh.PdAttitude.tuned(vehicle, p.x0, omega=0.3, zeta=0.7)
    calls = []

    def run(values):
        x0 = np.array(p.x0)
        x0[2] = values[0]  # x0.theta
        calls.append(float(values[0]))
        return slosh.simulate(vehicle, pd, x0, 30.0, dt=1.0)

    scenario = sc.Scenario("pendulum_pd", [sc.Parameter("x0.theta", p.x0[2], "rad")], run,
                           modes=1, slosh_unit="rad", slosh_bound=0.5,
                           envelope_times=[0.0, 10.0, 30.0])
    spec = sc.DispersionSpec().add("x0.theta", sc.Distribution.uniform(-0.02, 0.02))
    result = sc.run_campaign(scenario, spec, runs=5, seed=11, threads=2)
    assert len(result.records) == 5 and len(calls) == 5
    for rec in result.records:
        theta0 = rec.drawn[0]
        assert -0.02 <= theta0 <= 0.02 and theta0 in calls
        x0 = np.array(p.x0)
        x0[2] = theta0
        tr = slosh.simulate(vehicle, pd, x0, 30.0, dt=1.0)
        assert rec.metrics.theta_end_deg == pytest.approx(math.degrees(tr.column("theta")[-1]))
        assert rec.metrics.t_end == 30.0
    # a run that raises is a failed run with the reason, not a failed campaign
    def broken(values):
        raise RuntimeError("no vehicle today")

    bad = sc.Scenario("broken", [sc.Parameter("x0.theta", 0.0, "rad")], broken, modes=1)
    r = sc.run_campaign(bad, sc.DispersionSpec(), runs=2)
    assert all(rec.status == sc.RunStatus.ERROR and "no vehicle today" in rec.reason
               for rec in r.records)


def test_specification_errors_name_the_field():
    with pytest.raises(slosh.ValidationError, match="unknown"):
        sc.scenario("three_mass")
    scenario = sc.scenario("pendulum_lqr", sc.ScenarioOptions(**SHORT))
    with pytest.raises(slosh.ValidationError, match=r"dispersions\[body\.Q\]: unknown parameter"):
        sc.make_spec(sc.parse_campaign_json(
            '{"scenario": "pendulum_lqr", "dispersions": {"body.Q": {"fixed": 1}}}'), scenario)
    with pytest.raises(slosh.ValidationError, match=r"^x\.json: .*sd"):
        sc.make_spec(sc.parse_campaign_json(
            '{"scenario": "pendulum_lqr", "dispersions": {"body.F": {"normal": {"sd": "a"}}}}',
            "x.json"), scenario)
    with pytest.raises(slosh.ValidationError, match="dispersed twice"):
        sc.DispersionSpec().add("body.F", sc.Distribution.fixed(1.0)).add(
            "body.F", sc.Distribution.fixed(2.0))
    with pytest.raises(slosh.ValidationError, match="ScenarioOptions.t_end"):
        sc.ScenarioOptions(t_end=-1.0)
    choice = sc.Distribution.choice([1.0, 2.0, 4.0])
    assert {choice.sample(u) for u in (0.1, 0.5, 0.9)} == {1.0, 2.0, 4.0}


def test_the_campaign_building_blocks_match_published_values():
    sc = slosh.campaign
    # Random123's known-answer vector of Philox-4x32-10, counter 0 and key 0 (kat_vectors).
    assert sc.philox4x32([0, 0, 0, 0], [0, 0]) == [0x6627E8D5, 0xE169C58D, 0xBC57AC4C,
                                                    0x9B00DBD8]
    # FNV-1a 64-bit of the empty string is its offset basis.
    assert sc.name_hash("") == 0xCBF29CE484222325
    # the standard normal's 97.5 % point (Abramowitz & Stegun Table 26.5)
    assert sc.normal_quantile(0.975) == pytest.approx(1.959963984540054, rel=1e-12)
    assert sc.normal_cdf(sc.normal_quantile(0.3)) == pytest.approx(0.3, rel=1e-12)
    with pytest.raises(slosh.ValidationError, match="must be in"):
        sc.normal_quantile(1.0)
    # Spearman by hand: d = (0, 1, 1, 0), rho = 1 - 6 sum d^2 / (n (n^2 - 1)) = 0.8
    assert sc.rank_correlation([1, 2, 3, 4], [1, 3, 2, 4]) == pytest.approx(0.8)
    assert sc.ranks([3.0, 1.0, 1.0]) == [3.0, 1.5, 1.5]
    s = sc.sample_statistics([1.0, 2.0, 3.0, float("nan")])
    assert (s.count, s.missing, s.mean) == (3, 1, 2.0)
    assert sc.percentile_sorted([0.0, 10.0], 50.0) == 5.0
    u = sc.uniform01(1, 2, sc.name_hash("body.F"))
    assert 0.0 < u < 1.0 and u == sc.uniform01(1, 2, sc.name_hash("body.F"))
