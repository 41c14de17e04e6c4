# SPDX-License-Identifier: MIT
"""The GIL is released while a built-in policy is integrated (two Python threads simulate at
the same time) and re-acquired for each call into Python (a Python policy or event).

Measured with timestamps, never with speed-ups (the CI machine's two cores are shared). The
timestamps are taken in C++ at the start and the end of the part of each run that holds no GIL
(Trajectory._released_interval, on the clock of time.perf_counter): timestamps taken in Python
around the call could not tell, since a thread that holds the GIL delays the other thread's
Python code too. Runs that call back into Python cannot tell either way (the interpreter hands
the GIL over at its switch interval inside any Python code): for those the test checks that
two threads run side by side, correctly."""

import threading
import time

import numpy as np
import pytest

import slosh


def overlap_fraction(spans):
    """Time during which both spans ran, as a fraction of the shorter one."""
    (a0, a1), (b0, b1) = spans
    both = min(a1, b1) - max(a0, b0)
    return max(both, 0.0) / min(a1 - a0, b1 - b0)


def in_two_threads(work):
    """Runs work(i) in two threads released together; returns their results."""
    barrier = threading.Barrier(2)
    results = [None, None]
    errors = []

    def body(i):
        try:
            barrier.wait()
            results[i] = work(i)
        except BaseException as e:  # re-raised by the main thread
            errors.append(e)

    threads = [threading.Thread(target=body, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    if errors:
        raise errors[0]
    return results


@pytest.fixture
def long_run(pendulum):
    """0.1-0.5 s of integration in one C++ call: the 4.2.1 LQR with steps of at most 2 ms over
    120 s (60 000 steps)."""
    v, x0 = pendulum
    x_ref = np.zeros(6)
    x_ref[0] = 1e4
    d = slosh.design_lqr(v, x_ref, slosh.Inputs(), [2, 3, 4, 5],
                         [slosh.InputChannel.DELTA, slosh.InputChannel.MOMENT],
                         np.eye(4), np.diag([10.0, 0.01]))
    options = slosh.simulation_options(120.0, max_step=2e-3, count=10, max_steps=10**6)
    return v, slosh.LqrPolicy(d), x0, options


def test_two_threads_simulate_at_once(long_run):
    """slosh.simulate with a built-in policy in two threads: the runs overlap in time."""
    v, policy, x0, options = long_run
    results = in_two_threads(lambda i: slosh.simulate(v, policy, x0, options=options))
    spans = [r._released_interval for r in results]
    assert overlap_fraction(spans) > 0.5, spans
    np.testing.assert_array_equal(results[0].x, results[1].x)  # and both are right
    assert results[0].stats.steps >= 60_000
    start = time.perf_counter()
    alone = slosh.simulate(v, policy, x0, options=options)
    begin, end = alone._released_interval
    assert start <= begin <= end <= time.perf_counter()


def test_the_measure_tells_a_held_gil(long_run):
    """The control: the same C++ run (the instantiation slosh.simulate uses) with the GIL held
    cannot overlap, released it does: the measure above does tell the difference."""
    v, policy, x0, options = long_run

    def run(release):
        return lambda i: slosh._slosh._time_cpp_run(v, policy, x0, options, 1, release)[0]

    assert overlap_fraction(in_two_threads(run(False))) < 0.05
    assert overlap_fraction(in_two_threads(run(True))) > 0.5


def test_python_callbacks_in_two_threads(pendulum, long_run):
    """Python policies, and a built-in policy with a Python event, in two threads at once: each
    call into Python takes the GIL, the two runs proceed side by side and give their results."""
    v, x0 = pendulum
    stamps = [[], []]

    def work(i):
        def pd(t, x):
            stamps[i].append(time.perf_counter())
            return (-(0.33 * x[2] + 0.92 * x[3]), 0.0)

        options = slosh.simulation_options(60.0, max_step=4e-3, count=10, max_steps=10**6)
        return slosh.simulate(v, pd, x0, options=options)

    results = in_two_threads(work)
    assert overlap_fraction([(s[0], s[-1]) for s in stamps]) > 0.5
    np.testing.assert_array_equal(results[0].x, results[1].x)

    v, policy, x0, options = long_run
    calls = [0, 0]

    def probe(i):
        def g(t, x):
            calls[i] += 1
            return 1.0  # never fires

        return g

    results = in_two_threads(
        lambda i: slosh.simulate(v, policy, x0, options=options, events=[probe(i)])
    )
    assert min(calls) > 60_000 and overlap_fraction([r._released_interval for r in results]) > 0.5
    np.testing.assert_array_equal(results[0].x, slosh.simulate(v, policy, x0, options=options).x)
