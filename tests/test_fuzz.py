"""A bounded fuzz sample for CI (issue 15): hypothesis mutates the text of the sample flight
and aircraft files and the arguments of the API with hostile values. Every outcome must be a
plan whose weights, burns and times are finite and positive, or a FuelplanError; never any
other exception. Derandomized, so CI runs the same cases; tools/fuzz.py is the long run."""

import dataclasses
import re

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import fuelplan
from fuelplan import FuelplanError
from fuelplan.flight import Update, Waypoint, Weather, plan
from fuelplan.flightfile import load_flight, parse_flight, parse_flight_file

from conftest import FIXTURES

SETTINGS = dict(max_examples=250, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
SAMPLE = (FIXTURES / "flights" / "appendix_d.toml").read_text()
AIRCRAFT = (FIXTURES / "aircraft" / "king_air_200.toml").read_text()
#: Grids above this many nodes are refused by a small memory limit, so no sample runs long.
LIMIT = 2 << 20

HOSTILE = ["nan", "inf", "-inf", "0", "-0.0", "1", "-1", "2", "1e-300", "1e300", "-1e300", "1e30",
           "99", "100", "999", "1000", "9999", "10000", "360", "400", "-50000.0", "100000.0",
           "9223372036854775807", "1" + "0" * 400, '"x"', '""', "[]", "[1, 2]", "{}", "true",
           '"' + "A" * 1000 + '"', "[" * 50 + "]" * 50, "-459.67", "200.0", "1e-5", "0.5"]
NUMBER = re.compile(r"(?<![\w.])-?\d+(\.\d*)?(e-?\d+)?(?![\w.])")


@st.composite
def mutated(draw, text):
    """The text with a few of its values, lines or bytes replaced."""
    lines = text.splitlines()
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from(["value", "value", "value", "drop", "dup", "bytes", "key"]))
        k = draw(st.integers(0, len(lines) - 1))
        if kind == "value":
            spans = [m.span() for m in NUMBER.finditer(lines[k])]
            if spans:
                a, b = draw(st.sampled_from(spans))
                lines[k] = lines[k][:a] + draw(st.sampled_from(HOSTILE)) + lines[k][b:]
        elif kind == "drop":
            del lines[k]
        elif kind == "dup":
            lines.insert(k, lines[k])
        elif kind == "key":
            lines[k] = re.sub(r"^(\s*)\w+", r"\1" + draw(st.sampled_from(["zzz", "node", "weight", "heading"])),
                              lines[k])
        else:
            lines[k] = lines[k][:5] + draw(st.text(max_size=5)) + lines[k][5:]
        if not lines:
            lines = [""]
    return "\n".join(lines) + "\n"


def _meaningful(result):
    for values in (result.segment_burn, result.segment_time, result.weight, result.W[:1, 0, 0]):
        assert np.all(np.isfinite(values) & (values > 0)), values
    if result.updated is not None:
        for values in (result.updated.segment_burn, result.updated.segment_time, result.updated.weight):
            assert np.all(np.isfinite(values) & (values > 0)), values


@settings(**SETTINGS)
@given(mutated(SAMPLE))
def test_mutated_flight_files(text):
    try:
        result = parse_flight_file(text, "fuzz.toml").plan(memory_limit=LIMIT)
    except FuelplanError as exc:
        assert "\n" not in str(exc) and len(str(exc)) < 1000
        return
    _meaningful(result)


@settings(**dict(SETTINGS, max_examples=100))
@given(mutated(AIRCRAFT))
def test_mutated_aircraft_files(tmp_path_factory, text):
    path = tmp_path_factory.mktemp("ac") / "ac.toml"
    path.write_text(text)
    try:
        flight = parse_flight(SAMPLE.replace('"king_air_200"', f'"{path}"'), "fuzz.toml")
        result = plan(flight, memory_limit=LIMIT)
    except FuelplanError as exc:
        assert "\n" not in str(exc)
        return
    _meaningful(result)


ANY = st.one_of(st.none(), st.booleans(), st.integers(-10**400, 10**400),
                st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=20),
                st.lists(st.floats(-1e6, 1e6), max_size=4), st.sampled_from([[], (), {}, b"x", object()]))
FIELDS = ["title", "service_ceiling", "departure_altitude", "departure_velocity", "arrival_altitude",
          "arrival_velocity", "landing_weight", "altitude_nodes", "velocity_nodes", "distance_nodes",
          "waypoints", "mode", "climb_gradient", "two_percent", "aircraft"]
SAMPLE_FLIGHT = load_flight(FIXTURES / "flights" / "appendix_d.toml")


@settings(**SETTINGS)
@given(st.sampled_from(FIELDS), ANY)
def test_api_flight_fields(name, value):
    try:
        flight = dataclasses.replace(SAMPLE_FLIGHT, **{name: value})
        result = plan(flight, memory_limit=LIMIT)
    except FuelplanError:
        return
    _meaningful(result)


@settings(**SETTINGS)
@given(st.lists(st.tuples(ANY, ANY, ANY, ANY), max_size=3), ANY)
def test_api_updates(rows, departure_weight):
    try:
        updates = [Update(*row) for row in rows]
        result = plan(SAMPLE_FLIGHT, updates=updates, departure_weight=departure_weight)
    except FuelplanError:
        return
    _meaningful(result)


@settings(**SETTINGS)
@given(st.tuples(ANY, ANY, ANY, ANY), st.tuples(ANY, ANY, ANY))
def test_api_weather_and_waypoints(wx, wp):
    try:
        Waypoint(*wp, (Weather(*wx),))
    except FuelplanError:
        return


@settings(**SETTINGS)
@given(st.sampled_from(["segment_burn", "max_fuel_flow", "isa_density", "pressure_altitude",
                        "density_from_temperature"]), st.lists(ANY, min_size=1, max_size=7))
def test_api_fuel_model(name, args):
    ac = SAMPLE_FLIGHT.aircraft
    fn = getattr(fuelplan, name)
    try:
        if name in ("segment_burn", "max_fuel_flow"):
            out = fn(ac, *args)
        else:
            out = fn(*args)
    except FuelplanError:
        return
    except TypeError as exc:  # the wrong number of arguments is Python's own error
        assert "argument" in str(exc)
        return
    assert np.all(np.isfinite(out))
    if name == "segment_burn":
        assert np.all(np.asarray(out) >= 0)
