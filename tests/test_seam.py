"""The facade's options array and status codes come from the core (issue 16): each name
Python gives lands at the index the core reads it from, and each status code the core can
return raises the exception of its name."""

import math

import pytest

import fuelplan.flight as flight_mod
from fuelplan import errors
from fuelplan.errors import AircraftError, FlightInputError, InfeasibleFlightError
from fuelplan.flightfile import load_flight

from conftest import FIXTURES

SAMPLE = load_flight(FIXTURES / "flights" / "appendix_d.toml")

# A bad value for each option, and the start of the core's message naming that option.
BAD = {
    "mode": (4, "mode:"),  # 1982, report, physical (3, issue 17) are the modes
    "service_ceiling": (-1.0, "service_ceiling: must be positive"),
    "departure.altitude": (math.nan, "departure.altitude: not a finite number"),
    "departure.velocity": (math.nan, "departure.velocity: not a finite number"),
    "arrival.altitude": (math.nan, "arrival.altitude: not a finite number"),
    "arrival.velocity": (math.nan, "arrival.velocity: not a finite number"),
    "landing_weight": (math.nan, "landing_weight: not a finite number"),
    "climb_gradient": (math.nan, "climb_gradient: not a finite number"),
    "two_percent": (math.nan, "two_percent: not a finite number"),
    "altitude_given": (2, "altitude_given: must be 0 or 1"),
    "velocity_given": (0.5, "velocity_given: must be 0 or 1"),
    "diagnose": (-1, "diagnose: must be 0 or 1"),
    "constrained": (7, "constrained: must be 0 or 1"),
    "cost_index": (-1.0, "cost_index: -1.0 lb/h must not be negative"),
}


def test_every_option_the_core_asks_for_has_a_check_here():
    assert set(flight_mod.OPTION_NAMES) == set(BAD)


@pytest.mark.parametrize("name", list(BAD))
def test_each_option_reaches_the_core_under_its_name(name, monkeypatch):
    value, message = BAD[name]
    real = flight_mod._options

    def bad_options(flight, **extra):
        extra[name] = value
        return real(flight, **extra)

    monkeypatch.setattr(flight_mod, "_options", bad_options)
    with pytest.raises(FlightInputError) as exc:
        flight_mod.plan(SAMPLE)
    assert str(exc.value).startswith(message)


def test_status_codes_are_the_cores():
    codes = errors.STATUS_CODES
    assert codes["FP_OK"] == 0
    assert sorted(codes.values()) == list(range(len(codes)))   # 0..last, each named once
    assert errors._EXCEPTION[codes["FP_ERR_AIRCRAFT"]] is AircraftError
    assert errors._EXCEPTION[codes["FP_ERR_INFEASIBLE"]] is InfeasibleFlightError


def test_diagnose_is_an_explicit_option(monkeypatch):
    # A flight no path can fly: a 0.1% climb gradient and an arrival at 30,000 ft.
    import dataclasses
    f = dataclasses.replace(SAMPLE, climb_gradient=0.001, arrival_altitude=30000.0)
    with pytest.raises(InfeasibleFlightError) as exc:
        flight_mod.plan(f)
    assert "every move was cut" in str(exc.value)          # diagnose = 1: the cuts by reason
    real = flight_mod._options
    monkeypatch.setattr(flight_mod, "_options", lambda fl, **x: real(fl, **{**x, "diagnose": 0}))
    with pytest.raises(InfeasibleFlightError) as exc:
        flight_mod.plan(f)
    assert "diagnose = 1" in str(exc.value) and "cut" not in str(exc.value).split("(")[0]
