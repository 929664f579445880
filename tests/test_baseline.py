"""The core's dynamic program against an independent implementation: the vectorised numpy
baseline of benchmarks/numpy_dp.py (written from the Fortran as a specification, with its own
weather, density, wind and burn code). Same optimum path, W(1,1,1) to 1e-9 relative, the same
evaluation count and the same IOP/IFLAG, on the sample in both modes and on small synthetic
flights with winds aloft (the benchmarks run the dense ones)."""

import sys
from pathlib import Path

import numpy as np
import pytest

from fuelplan import plan

BENCH = Path(__file__).resolve().parents[1] / "benchmarks"
sys.path.insert(0, str(BENCH))
import flights  # noqa: E402  (benchmarks/flights.py)
import numpy_dp  # noqa: E402  (benchmarks/numpy_dp.py)

CASES = [
    ("appendix_d 1982", lambda: flights.appendix_d("1982")),
    ("appendix_d report", lambda: flights.appendix_d("report")),
    ("synthetic report", lambda: flights.synthetic(8, 6, 12, seed=3, mode="report")),
    ("synthetic 1982", lambda: flights.synthetic(7, 9, 10, seed=5, mode="1982")),
    ("jet stream", lambda: flights.jet_stream("report")),
]


@pytest.mark.parametrize("name, make", CASES, ids=[c[0] for c in CASES])
@pytest.mark.parametrize("pruned", [True, False], ids=["pruned", "dense"])
def test_core_equals_the_numpy_baseline(name, make, pruned):
    flight = make()
    core = plan(flight)
    base = numpy_dp.solve(flight, pruned=pruned)
    assert base.altitude_index.tolist() == core.altitude_index.tolist()
    assert base.velocity_index.tolist() == core.velocity_index.tolist()
    assert base.departure_weight == pytest.approx(core.departure_weight, rel=1e-9)
    assert base.burn_evaluations == core.burn_evaluations
    assert base.two_percent_kept == core.two_percent_kept
    np.testing.assert_array_equal(base.IOP, core.IOP)
    np.testing.assert_array_equal(base.IFLAG, core.IFLAG)
    np.testing.assert_allclose(base.W, core.W, rtol=1e-12)
