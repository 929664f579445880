"""The compiled core is there, and numbers cross the seam as float64 unharmed."""

import importlib.machinery
import math

import numpy as np
import pytest

import fuelplan
from fuelplan import _core


def test_core_is_a_compiled_extension():
    # No pure-Python fallback: the core must be the compiled module.
    assert any(_core.__file__.endswith(s) for s in importlib.machinery.EXTENSION_SUFFIXES)


def test_float64_arrays_round_trip_exactly():
    # A float32 view of float64 memory (a kind-map slip) would give garbage or rounding here.
    rng = np.random.default_rng(1982)
    temps = rng.uniform(-80.0, 100.0, 1000)
    hp = fuelplan.pressure_altitude(temps)
    assert hp.dtype == np.float64
    expected = (temps - 59.0) / (-0.003566)
    np.testing.assert_array_equal(hp, expected)
    h = rng.uniform(0.0, 36000.0, 1000)
    rho = fuelplan.isa_density(h)
    np.testing.assert_allclose(rho, 0.0023769 * (1 - 6.87559e-6 * h) ** 4.25588, rtol=1e-14)


def test_plan_arrays_are_float64_and_keep_the_landing_weight(sample_plan):
    assert sample_plan.W.dtype == np.float64
    # W(1,1,P) is the landing gross weight to the last bit.
    assert sample_plan.W[0, 0, -1] == 11250.0
    assert sample_plan.IOP.dtype == np.int32
    assert isinstance(sample_plan.burn_evaluations, int)


def test_scalar_and_array_calls_agree(king_air):
    args = (5000.0, 6000.0, 150.0, 160.0, 600.0, 11000.0, 0.002)
    scalar = fuelplan.segment_burn(king_air, *args)
    assert isinstance(scalar, float)
    arr = fuelplan.segment_burn(king_air, *[np.full(3, a) for a in args])
    assert arr.shape == (3,)
    assert np.all(arr == scalar)
    assert math.isfinite(scalar)


def test_core_error_is_an_exception_not_an_exit(king_air):
    with pytest.raises(fuelplan.FlightInputError, match="time"):
        fuelplan.segment_burn(king_air, 0, 0, 200, 200, -1.0, 11000, 0.002)
