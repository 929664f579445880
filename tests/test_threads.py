"""No shared mutable state in the core: plans in two threads equal plans run one by one."""

import dataclasses
import threading

import numpy as np

from fuelplan.flight import plan
from fuelplan.flightfile import load_flight

from conftest import FIXTURES


def _flights():
    a = load_flight(FIXTURES / "flights" / "appendix_d.toml")
    b = dataclasses.replace(load_flight(FIXTURES / "flights" / "appendix_d_as_printed.toml"),
                            mode="report", landing_weight=11600.0)
    return a, b


def _key(p):
    return (p.W.copy(), p.IOP.copy(), p.IFLAG.copy(), p.segment_burn.copy(), p.burn_evaluations)


def test_two_threads_give_the_sequential_results():
    flights = _flights()
    expected = [_key(plan(f)) for f in flights]
    assert not np.array_equal(expected[0][0], expected[1][0])
    results = {0: [], 1: []}
    errors = []

    def work(i):
        try:
            for _ in range(25):
                results[i].append(_key(plan(flights[i])))
        except Exception as exc:  # pragma: no cover
            errors.append(exc)

    threads = [threading.Thread(target=work, args=(i,)) for i in (0, 1)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    for i in (0, 1):
        assert len(results[i]) == 25
        for got in results[i]:
            for a, b in zip(got[:4], expected[i][:4]):
                np.testing.assert_array_equal(a, b)
            assert got[4] == expected[i][4]
