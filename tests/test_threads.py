"""No shared mutable state in the core: plans in several threads, which overlap in the core
since it releases the GIL (f2py `threadsafe`, docs/architecture.md), equal plans run one by one,
array by array."""

import dataclasses
import threading

import numpy as np

from fuelplan.flight import plan
from fuelplan.flightfile import load_flight

from conftest import FIXTURES

THREADS = 4
PLANS = 30


def _flights():
    a = load_flight(FIXTURES / "flights" / "appendix_d.toml")
    b = dataclasses.replace(load_flight(FIXTURES / "flights" / "appendix_d_as_printed.toml"),
                            mode="report", landing_weight=11600.0)
    c = dataclasses.replace(a, altitude_nodes=14, velocity_nodes=9, distance_nodes=25)
    d = dataclasses.replace(b, altitude_nodes=7, velocity_nodes=12, distance_nodes=16)
    return a, b, c, d


def _key(p):
    return (p.W.copy(), p.IOP.copy(), p.IFLAG.copy(), p.segment_burn.copy(), p.weight.copy(),
            p.burn_evaluations, p.two_percent_kept)


def test_overlapping_threads_give_the_sequential_results():
    flights = _flights()
    expected = [_key(plan(f)) for f in flights]
    # the four flights differ, so a result written into another thread's arrays would show
    for i in range(1, len(flights)):
        assert expected[i][0].shape != expected[0][0].shape or not np.array_equal(expected[i][0], expected[0][0])
    results = {i: [] for i in range(THREADS)}
    errors = []
    start = threading.Barrier(THREADS)

    def work(i):
        try:
            start.wait()
            for r in range(PLANS):
                f = (i + r) % len(flights)   # each thread cycles through every flight
                results[i].append((f, _key(plan(flights[f]))))
        except Exception as exc:  # pragma: no cover
            errors.append(exc)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(THREADS)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    for i in range(THREADS):
        assert len(results[i]) == PLANS
        for f, got in results[i]:
            for a, b in zip(got[:5], expected[f][:5]):
                np.testing.assert_array_equal(a, b)
            assert got[5:] == expected[f][5:]
