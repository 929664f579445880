"""Property tests: random valid flights give plans whose invariants hold, random invalid
flights raise the named error; no crash in 2,000 generated cases (derandomized, so CI runs
the same cases every time)."""

import dataclasses
import math

import numpy as np
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

import fuelplan
from fuelplan import FlightInputError, InfeasibleFlightError
from fuelplan.flight import Flight, Waypoint, Weather, plan

KING_AIR = fuelplan.load_aircraft("king_air_200")
CESSNA = fuelplan.load_aircraft("cessna_421c")
FT_PER_NMI = 6076.1155
SETTINGS = dict(max_examples=1000, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.too_slow])


@st.composite
def weather(draw):
    h = draw(st.floats(0.0, 40000.0))
    return Weather(h, draw(st.floats(0.0, 360.0)), draw(st.floats(0.0, 60.0)),
                   59.0 - 0.003566 * h + draw(st.floats(-30.0, 30.0)))


@st.composite
def flights(draw):
    aircraft = draw(st.sampled_from([KING_AIR, CESSNA]))
    p = draw(st.integers(2, 8))
    nwp = draw(st.integers(2, min(p, 4)))
    legs = draw(st.lists(st.floats(10.0, 150.0), min_size=nwp - 1, max_size=nwp - 1))
    dist = np.concatenate([[0.0], np.cumsum(legs)])
    wps = tuple(Waypoint(float(d), draw(st.floats(0.0, 360.0, exclude_max=True)), draw(st.floats(-20.0, 20.0)),
                         tuple(draw(st.lists(weather(), min_size=1, max_size=3)))) for d in dist)
    ceiling = draw(st.floats(12000.0, 30000.0))
    vs = aircraft["VS"]
    return Flight(
        title="PROPERTY", aircraft=aircraft, service_ceiling=ceiling,
        departure_altitude=draw(st.floats(0.0, 8000.0)), departure_velocity=draw(st.floats(vs + 20, vs + 90)),
        arrival_altitude=draw(st.floats(0.0, 8000.0)), arrival_velocity=draw(st.floats(vs + 20, vs + 90)),
        landing_weight=draw(st.floats(aircraft["OEW"] + 300.0, aircraft["MTOW"] - 800.0)),
        altitude_nodes=draw(st.integers(2, 6)), velocity_nodes=draw(st.integers(2, 6)),
        distance_nodes=p, waypoints=wps, mode=draw(st.sampled_from(["1982", "report"])))


def _unimodal(seq):
    fell = False
    for a, b in zip(seq, seq[1:]):
        if b < a - 1e-9:
            fell = True
        elif b > a + 1e-9 and fell:
            return False
    return True


@settings(**SETTINGS)
@given(flights())
def test_valid_flights_give_consistent_plans(flight):
    try:
        result = plan(flight)
    except InfeasibleFlightError as exc:
        event("infeasible")
        assert "no path" in str(exc)
        return
    except FlightInputError as exc:
        # Random weather can fit a temperature line that extrapolates to no air at a node.
        event("no air")
        assert str(exc).startswith("weather: the fitted temperature")
        return
    event("planned")
    ac = flight.aircraft
    m, n, p = flight.m, flight.n, flight.distance_nodes
    assert result.departure_weight > flight.landing_weight
    assert result.arrival_weight == flight.landing_weight
    assert np.all(result.segment_burn > 0)
    assert np.all(result.segment_time > 0)
    assert np.all(result.segment_burn >= ac["WFIDLE"] * result.segment_time * (1 - 1e-12))
    assert np.all((1 <= result.altitude_index) & (result.altitude_index <= m))
    assert np.all((1 <= result.velocity_index) & (result.velocity_index <= n))
    assert result.density_altitude[0] == flight.departure_altitude
    assert result.density_altitude[-1] == flight.arrival_altitude
    assert np.all(result.tas <= ac["VNE"] + 1e-9)
    np.testing.assert_allclose(result.weight[:-1] - result.weight[1:], result.segment_burn, atol=1e-8)
    climb = np.diff(result.density_altitude) / (np.diff(result.distance_nodes) * FT_PER_NMI)
    assert np.all(climb <= flight.climb_gradient + 1e-12)
    # Smoothness (2a(2,3)) up to node P-1; step 1c flags every P-1 node "descending and
    # decelerating", so the last move may climb or speed up into the arrival (F-27).
    assert _unimodal(result.density_altitude[:-1].tolist()) and _unimodal(result.tas[:-1].tolist())
    most = 1 if p == 2 else m * n + (p - 3) * (m * n) ** 2 + m * n
    assert 0 < result.burn_evaluations <= most


_CORRUPTIONS = {
    "landing_weight": lambda f, ac: dict(landing_weight=ac["OEW"] - 1.0),
    "departure_velocity": lambda f, ac: dict(departure_velocity=ac["VNE"] + 5.0),
    "arrival_velocity": lambda f, ac: dict(arrival_velocity=ac["VS"] - 5.0),
    "departure_altitude": lambda f, ac: dict(departure_altitude=f.service_ceiling + 100.0),
    "landing_weight ": lambda f, ac: dict(landing_weight=math.nan),
    "landing_weight  ": lambda f, ac: dict(landing_weight=ac["MTOW"] + 1.0),
    "velocity_nodes[1]": lambda f, ac: dict(velocity_nodes=[ac["VS"] + 40, ac["VS"] + 20]),
    "altitude_nodes[1]": lambda f, ac: dict(altitude_nodes=[1000.0, 1000.0]),
    "waypoints|distance_nodes": lambda f, ac: dict(distance_nodes=len(f.waypoints) - 1),
}


@settings(**SETTINGS)
@given(flights(), st.sampled_from(sorted(_CORRUPTIONS)))
def test_invalid_flights_raise_the_named_error(flight, field):
    change = _CORRUPTIONS[field](flight, flight.aircraft)
    try:
        bad = dataclasses.replace(flight, **change)
        plan(bad)
    except FlightInputError as exc:
        assert any(name in str(exc) for name in field.strip().split("|"))
    else:
        raise AssertionError(f"{field}: no error for {change}")
