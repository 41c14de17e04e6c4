# SPDX-License-Identifier: MIT
"""Ctrl-C (SIGINT) interrupts a run within a second, with a built-in policy (C++, no GIL) and
with a Python one, leaving the partial trajectory in the KeyboardInterrupt (issue #29). Each case
runs in a child interpreter that sends itself SIGINT, so that pytest never sees the signal."""

import json
import os
import subprocess
import sys
import textwrap

import pytest

CHILD = textwrap.dedent(
    """
    import json, os, signal, sys, threading, time
    import slosh

    p = slosh.presets.pendulum_table_4_1()
    v = slosh.make_vehicle(p.parameters)
    pd = slosh.PdAttitude.tuned(v, p.x0, omega=0.3, zeta=0.7)
    policies = {
        "builtin": pd,
        "limited": slosh.Limited(pd, slosh.ActuatorLimits(5 * slosh.DEG, 300.0)),
        "callable": lambda t, x: pd(t, x),
        "limited_callable": slosh.Limited(lambda t, x: pd(t, x), slosh.ActuatorLimits()),
    }
    two = slosh.presets.avum_two_mass()
    two_mass = slosh.make_vehicle(two.parameters)
    kind, custom = sys.argv[1], sys.argv[2] == "custom"
    seen = []
    if custom:  # a program's own handler is kept: the run is not interrupted
        signal.signal(signal.SIGINT, lambda s, f: seen.append(s))
    def fire():
        time.sleep(0.4)
        fired.append(time.monotonic())
        os.kill(os.getpid(), signal.SIGINT)
    fired = []
    threading.Thread(target=fire, daemon=True).start()
    # a 1e6 s flight at 1 ms steps (minutes of work) with one output interval: only the
    # interrupt can end it early; with the custom handler a 2000 s flight (about a second) that
    # the signal arrives during, and that completes.
    t_final = 2000.0 if custom else 1e6
    out = {"kind": kind}
    try:
        start = time.monotonic()
        if kind.startswith("spatial"):  # the 3-D vehicle: PdAttitude in C++, or a callable
            sp = slosh.spatial
            case = sp.avum_case()
            x3 = sp.avum_initial_state(case.vehicle)
            pd3 = sp.PdAttitude.tuned(case.vehicle, x3)
            pol = pd3 if kind == "spatial" else (lambda t, x: pd3(t, x))
            tr = sp.simulate(case.vehicle, pol, x3, t_final, count=1, max_step=1e-3,
                             max_steps=10**9).trajectory
        elif kind == "commanded":  # the thesis's ideal plant (the C++ programs' closed loop)
            tr = slosh.simulate_commanded_acceleration(
                two_mass, slosh.MassSpringLyapunov(), two.x0, t_final, count=1, max_step=1e-3,
                max_steps=10**9)
        else:
            tr = slosh.simulate(v, policies[kind], p.x0, t_final, count=1, max_step=1e-3,
                                max_steps=10**9)
        end = time.monotonic()
        out.update(completed=True, samples=len(tr),
                   signal_during_run=bool(fired) and start < fired[0] < end)
    except KeyboardInterrupt as e:
        partial = e.partial
        out.update(completed=False, latency=time.monotonic() - fired[0],
                   samples=len(partial), t_end=float(partial.t[-1]),
                   failure=type(e.slosh_failure).__name__, message=str(e))
    time.sleep(0.5 if custom else 0.0)
    out["handler_restored"] = (signal.getsignal(signal.SIGINT) is signal.default_int_handler)
    out["custom_seen"] = len(seen)
    print(json.dumps(out))
    """
)


def run_child(kind, mode="default"):
    env = dict(os.environ)
    r = subprocess.run([sys.executable, "-c", CHILD, kind, mode], capture_output=True, text=True,
                       env=env, timeout=120)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize("kind",
                         ["builtin", "limited", "callable", "limited_callable", "commanded",
                          "spatial", "spatial_callable"])
def test_ctrl_c_interrupts_a_run_within_a_second(kind):
    out = run_child(kind)
    assert not out["completed"], out
    assert out["latency"] < 1.0, out
    # the partial trajectory: the initial sample and the state where the run stopped
    assert out["samples"] == 2 and 0.0 < out["t_end"] < 1e6, out
    assert out["failure"] == "IntegrationFailure", out
    assert out["handler_restored"], out
    if kind in ("builtin", "limited", "commanded", "spatial"):
        assert "interrupted by Ctrl-C" in out["message"], out


def test_a_programs_own_sigint_handler_is_kept():
    out = run_child("builtin", "custom")
    assert out["completed"] and out["signal_during_run"] and out["custom_seen"] == 1, out
    assert not out["handler_restored"], out  # still the program's own


CAMPAIGN_CHILD = textwrap.dedent(
    """
    import json, os, signal, threading, time
    import slosh
    sc = slosh.campaign
    scenario = sc.scenario("two_mass_lyapunov", sc.ScenarioOptions(check_verdicts=False))
    spec = sc.DispersionSpec().add("body.F", sc.Distribution.normal(scenario.parameters[
        scenario.find("body.F")].nominal, 100.0))
    fired = []
    def fire():
        time.sleep(0.5)
        fired.append(time.monotonic())
        os.kill(os.getpid(), signal.SIGINT)
    threading.Thread(target=fire, daemon=True).start()
    try:
        sc.run_campaign(scenario, spec, runs=100000, threads=2)
        out = {"completed": True}
    except KeyboardInterrupt as e:
        r = e.partial
        out = {"completed": False, "latency": time.monotonic() - fired[0], "partial": r.partial,
               "finished": len(r.records), "requested": r.requested,
               "indices_ok": all(rec.status == sc.RunStatus.OK for rec in r.records)}
    print(json.dumps(out))
    """
)


def test_ctrl_c_stops_a_campaign_with_its_finished_runs():
    r = subprocess.run([sys.executable, "-c", CAMPAIGN_CHILD], capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout.strip().splitlines()[-1])
    assert not out["completed"] and out["partial"], out
    assert 0 < out["finished"] < out["requested"] == 100000 and out["indices_ok"], out
    assert out["latency"] < 1.0, out  # the runs in progress finish (milliseconds each)
