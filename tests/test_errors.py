"""Bad input: every check comes back as an exception naming the field, never a crash."""

import dataclasses
import math
import re

import numpy as np
import pytest

import fuelplan
from fuelplan import FlightInputError, InfeasibleFlightError
from fuelplan.flight import Waypoint, Weather, plan
from fuelplan.flightfile import load_flight

from conftest import FIXTURES


@pytest.fixture(scope="module")
def sample():
    return load_flight(FIXTURES / "flights" / "appendix_d.toml")


def _wp(sample, k, **change):
    wps = list(sample.waypoints)
    wps[k] = dataclasses.replace(wps[k], **change)
    return dataclasses.replace(sample, waypoints=tuple(wps))


@pytest.mark.parametrize("change, field", [
    (dict(landing_weight=7755.0), "landing_weight"),          # not above OEW
    (dict(landing_weight=math.nan), "landing_weight"),
    (dict(service_ceiling=math.inf), "service_ceiling"),
    (dict(departure_altitude=34000.0), "departure_altitude"),  # above the ceiling
    (dict(arrival_altitude=40000.0), "arrival_altitude"),
    (dict(departure_velocity=300.0), "departure_velocity"),    # above VNE 289
    (dict(arrival_velocity=60.0), "arrival_velocity"),         # below VS 75
    (dict(velocity_nodes=[135.0, 155.0, 150.0]), "velocity_nodes[2]"),  # not increasing
    (dict(velocity_nodes=[135.0, 155.0, 300.0]), "velocity_nodes[2]"),  # above VNE
    (dict(altitude_nodes=[5000.0, 5000.0, 9000.0]), "altitude_nodes[1]"),
    (dict(altitude_nodes=[5000.0, 40000.0]), "altitude_nodes[1]"),  # above the ceiling
    (dict(altitude_nodes=1), "nodes"),                          # count below 2
    (dict(velocity_nodes=100), "velocity_nodes"),               # above the core's 99
    (dict(distance_nodes=4), "waypoints"),                      # more waypoints than nodes
    (dict(distance_nodes=1), "nodes"),
    (dict(mode="1983"), "mode"),
    (dict(climb_gradient=0.0), "climb_gradient"),
    (dict(two_percent=-0.01), "two_percent"),
])
def test_flight_errors_name_the_field(sample, change, field):
    with pytest.raises(FlightInputError, match=re.escape(field)):
        plan(dataclasses.replace(sample, **change))


def test_distances_not_increasing(sample):
    with pytest.raises(FlightInputError, match=r"waypoints\[2\]\.distance: 40 nmi is not .* beyond"):
        plan(_wp(sample, 2, distance=40.0))


def test_first_waypoint_is_the_departure(sample):
    with pytest.raises(FlightInputError, match=r"waypoints\[0\]\.distance"):
        plan(_wp(sample, 0, distance=5.0))


def test_negative_distance(sample):
    with pytest.raises(FlightInputError, match="distance"):
        _wp(sample, 1, distance=-3.0)


def test_nan_heading_and_infinite_temperature(sample):
    with pytest.raises(FlightInputError, match="heading"):
        _wp(sample, 1, heading=math.nan)
    with pytest.raises(FlightInputError, match="temperature"):
        Weather(10000.0, 90.0, 10.0, math.inf)


def test_waypoint_without_weather():
    with pytest.raises(FlightInputError, match="weather"):
        Waypoint(0.0, 90.0, 0.0, ())


def test_unknown_aircraft(sample):
    with pytest.raises(fuelplan.AircraftError, match="unknown aircraft"):
        dataclasses.replace(sample, aircraft="learjet")


def test_infeasible_flight_names_the_constraint(sample):
    with pytest.raises(InfeasibleFlightError, match="climb gradient"):
        plan(dataclasses.replace(sample, climb_gradient=0.001, arrival_altitude=30000.0))


def test_headwind_above_airspeed_is_infeasible(sample):
    # 295 kt (below WIND_SPEED_MAX, 300 kt) from the north, faster than the fastest
    # velocity node (270 kt)
    gale = (Weather(0.0, 0.0, 295.0, 40.0), Weather(30000.0, 0.0, 295.0, -40.0))
    wps = tuple(dataclasses.replace(w, weather=gale) for w in sample.waypoints)
    with pytest.raises(InfeasibleFlightError, match="ground speed"):
        plan(dataclasses.replace(sample, waypoints=wps))


def test_infeasible_is_not_an_input_error():
    assert not issubclass(InfeasibleFlightError, ValueError)
    assert issubclass(FlightInputError, ValueError)


# ---- the seam: a wrong-sized array is an error, not an overrun ------------------------------

def test_core_checks_array_sizes(king_air):
    from fuelplan import _wrapped

    api = _wrapped.Fuelplan_Api
    burn = np.zeros(2)
    one = np.ones(3)
    status, message = api.fuel_burn(2, king_air.ac, one, one, one * 200, one * 200, one * 60,
                                    one * 1e4, one * 2e-3, 0.0, 0, 1.7, 1.7, 32.174, burn)
    text = message.decode() if isinstance(message, bytes) else message
    assert status != 0
    assert "sizes" in text
    status, message = api.check_aircraft(2, king_air.ac[:-1])
    assert status != 0
    status, _ = api.density_isa(np.ones(4), 0.0023769, np.zeros(3))
    assert status != 0


def test_plan_checks_matrix_shapes(sample):
    # The Python front allocates correctly; call the core directly with a short W.
    from fuelplan import _wrapped
    from fuelplan.flight import _options

    from fuelplan.flight import _table, core_tables, counts_table, path_tables

    api = _wrapped.Fuelplan_Api
    f64 = np.float64
    m = n = p = 3
    z = lambda *s: np.zeros(s, dtype=f64, order="F")
    zi = lambda *s: np.zeros(s, dtype=np.int32, order="F")
    tables = core_tables({"distance": [0.0, 100.0], "heading": 90.0, "variation": 0.0}, [1, 1],
                         {"altitude": 10000.0, "wind_direction": 0.0, "wind_speed": 0.0, "temperature": 20.0})
    updates = _table("updates", p, {"altitude": np.nan, "velocity": np.nan, "weight": np.nan})
    path, nodes = path_tables(p)
    upd, _ = path_tables(p)
    control = np.zeros(int(api.control_size()), dtype=np.int64)
    out = api.plan(2, sample.aircraft.ac, _options(sample), z(m), z(n), *tables, updates, z(p),
                   z(m, n, p - 1), zi(m, n, p), zi(m, n, p), nodes, path, upd, control, counts_table())
    status, message = out[-2], out[-1]
    assert status != 0
    assert "M x N x P" in (message.decode() if isinstance(message, bytes) else message)
    # a table with a column too few is refused by its name, before anything is read
    short = np.asfortranarray(tables[0][:, :-1])
    status, message = api.plan(2, sample.aircraft.ac, _options(sample), z(m), z(n), short, *tables[1:], updates,
                               z(p), z(m, n, p), zi(m, n, p), zi(m, n, p), nodes, path, upd, control, counts_table())
    assert status != 0
    assert (message.decode() if isinstance(message, bytes) else message).startswith("waypoints:")
