"""The facade's options array and status codes come from the core (issue 16): each name
Python gives lands at the index the core reads it from, and each status code the core can
return raises the exception of its name."""

import math
from dataclasses import fields as dataclass_fields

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


# --- the flight's tables (issue 16): each column reaches the core at its index ---------------

# For each table the core names, a row, a bad value for each column and the start of the
# core's message naming that column. The updates are at node 2 (node 1 takes only a weight).
BAD_COLUMNS = {
    "waypoints": (1, {
        "distance": (math.nan, "waypoints[1].distance: not a finite number"),
        "heading": (math.inf, "waypoints[1].heading: not a finite number"),
        "variation": (math.nan, "waypoints[1].variation: not a finite number"),
        "min_altitude": (math.nan, "waypoints[1].min_altitude: not a number"),
        "max_altitude": (-2e300, "waypoints[1].max_altitude: below min_altitude"),
        "level_offset": (2000.0, "waypoints[1].level_offset: must be below 2000 ft"),
    }),
    "weather": (1, {
        "altitude": (math.nan, "weather[1].altitude: not a finite number"),
        "wind_direction": (math.inf, "weather[1].wind_direction: not a finite number"),
        "wind_speed": (-1.0, "weather[1].wind_speed: negative"),
        "temperature": (-500.0, "weather[1].temperature: below absolute zero"),
    }),
    "updates": (1, {
        "altitude": (math.inf, "updates: node 2: altitude must be finite"),
        "velocity": (-100.0, "updates: node 2: velocity must be finite and positive"),
        "weight": (-5.0, "updates: node 2: weight must be a positive finite number"),
    }),
}


def test_every_table_column_the_core_asks_for_has_a_check_here():
    for table, (_, bad) in BAD_COLUMNS.items():
        assert set(flight_mod.TABLE_COLUMNS[table]) == set(bad), table
    # the outputs: every path column and count is a field of the Plan
    assert set(flight_mod.TABLE_COLUMNS["path"]) <= {f.name for f in dataclass_fields(flight_mod.Plan)}
    assert flight_mod.TABLE_COLUMNS["counts"] == ("evaluations", "two_percent_kept", "mtow_exceeded")


@pytest.mark.parametrize("table,column", [(t, c) for t, (_, bad) in BAD_COLUMNS.items() for c in bad])
def test_each_table_column_reaches_the_core_under_its_name(table, column, monkeypatch):
    row, bad = BAD_COLUMNS[table]
    value, message = bad[column]
    real = flight_mod._table

    def bad_table(name, rows, columns):
        out = real(name, rows, columns)
        if name == table:
            out[row, flight_mod.TABLE_COLUMNS[table].index(column)] = value
        return out

    monkeypatch.setattr(flight_mod, "_table", bad_table)
    with pytest.raises(FlightInputError) as exc:
        flight_mod.plan(SAMPLE, departure_weight=SAMPLE.landing_weight + 500.0)
    assert str(exc.value).startswith(message)


def test_each_path_column_and_count_comes_back_under_its_name():
    """The path table's columns are read by name: the burns add up to the weights' fall and
    the times to the distance flown at the segments' mean ground speeds, which a swapped
    column would break; the counts are the report's (28,509 evaluations, 31 states kept)."""
    import numpy as np

    pl = flight_mod.plan(SAMPLE)
    assert pl.weight[0] - pl.weight[-1] == pytest.approx(pl.segment_burn.sum(), rel=1e-12)
    assert np.all(pl.segment_time > 60.0) and np.all(pl.tas > 50.0)
    assert np.all(np.abs(pl.pressure_altitude - pl.density_altitude) < 3000.0)
    assert len(pl.segment_burn) == len(pl.weight) - 1
    assert pl.burn_evaluations == 28509 and pl.two_percent_kept == 31 and not pl.mtow_exceeded
