"""Route files: a flight given as points by latitude and longitude (or FB station id), planned
with real winds aloft in the physical mode (issue 17).

A route file is TOML; every key is listed in :data:`ROUTE_KEYS` and in the README. A file with
an unknown key, a missing key, or a value of the wrong type or sign is refused with a
:class:`~fuelplan.FlightInputError` naming the key and its line, as flight files are.

Geodesy and magnetism come from the libraries that define them: distances and true courses
from Karney's WGS-84 geodesics (geographiclib), the magnetic variation from the World Magnetic
Model (pygeomag) unless a point gives its own ``variation``.

Units: altitudes are pressure altitudes (ft) or flight levels (hundreds of ft); speeds true
airspeeds (kt); courses true (deg), magnetic = true + variation, variation west-positive
(the report's convention, Section 3.3: Wind (Magnetic) = Wind (True) + Magnetic Variation);
temperatures deg C; weights and fuel lb; times UTC.
"""

from __future__ import annotations

import datetime as _dt
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

from .aircraft import Aircraft, load_aircraft, tomllib
from ._extras import require
from .errors import FlightInputError
from .flightfile import _check, _Lines, _NUM

__all__ = ["RoutePoint", "Leg", "Route", "parse_route", "load_route", "is_route_file",
           "hemispheric_ok", "level_offset", "wmm_model", "magnetic_variation", "NMI_M"]

#: One international nautical mile, m.
NMI_M = 1852.0

# key: (required, types, sign), as flightfile's schema.
_TOP = {
    "title": (True, (str,), None),
    "aircraft": (True, (str,), None),
    "mode": (False, (str,), None),
    "weather": (True, (str,), None),
    "departure_time": (False, (str, _dt.datetime), None),
    "service_ceiling": (False, _NUM, "positive"),
    "hemispheric": (False, (str,), None),
    "landing_weight": (False, _NUM, "positive"),
    "fuel_on_board": (False, _NUM, "positive"),
    "ramp_weight": (False, _NUM, "positive"),
    "zero_fuel_weight": (False, _NUM, "positive"),
    "taxi_fuel": (False, _NUM, "nonnegative"),
    "reserve": (False, (dict,), None),
    "alternate": (False, (dict,), None),
    "climb_gradient": (False, _NUM, "positive"),
    "two_percent": (False, _NUM, "nonnegative"),
    "max_station_distance": (False, _NUM, "positive"),
    "nodes": (True, (dict,), None),
    "route": (True, (list,), None),
}
_NODES = {
    "flight_levels": (False, (list,), None),
    "altitude": (False, (int, list), None),
    "floor": (False, _NUM, "nonnegative"),
    "ceiling": (False, _NUM, "positive"),
    "velocity": (True, (int, list), None),
    "distance": (True, (int,), "positive"),
}
_POINT = {
    "name": (False, (str,), None),
    "id": (False, (str,), None),
    "lat": (False, _NUM, None),
    "lon": (False, _NUM, None),
    "altitude": (False, _NUM, None),
    "velocity": (False, _NUM, "positive"),
    "variation": (False, _NUM, None),
    "min_altitude": (False, _NUM, None),
    "max_altitude": (False, _NUM, None),
    "altimeter": (False, _NUM, "positive"),
}
_RESERVE = {
    "minutes": (False, _NUM, "nonnegative"),
    "fuel": (False, _NUM, "nonnegative"),
    "altitude": (False, _NUM, None),
    "velocity": (False, _NUM, "positive"),
}
_ALTERNATE = {
    "name": (False, (str,), None),
    "id": (False, (str,), None),
    "lat": (False, _NUM, None),
    "lon": (False, _NUM, None),
    "altitude": (False, _NUM, None),
    "velocity": (False, _NUM, "positive"),
}

#: Every key of a route file, by table.
ROUTE_KEYS = {"": _TOP, "nodes": _NODES, "route": _POINT, "reserve": _RESERVE, "alternate": _ALTERNATE}



@dataclass(frozen=True)
class RoutePoint:
    """A point of the route: the first is the departure, the last the arrival.

    ``min_altitude`` / ``max_altitude`` (pressure altitude, ft) bound the leg that leaves the
    point; ``variation`` (deg, west-positive) overrides the World Magnetic Model.
    """

    name: str
    lat: float
    lon: float
    altitude: float | None = None
    velocity: float | None = None
    variation: float | None = None
    min_altitude: float | None = None
    max_altitude: float | None = None
    station: str | None = None  #: the FB station id it was given by, if any
    #: inHg: ``altitude`` is then the field elevation (ft MSL), converted to pressure altitude
    altimeter: float | None = None

    @property
    def pressure_altitude(self) -> float | None:
        """The point's pressure altitude (ft): ``altitude`` as given, or converted from the
        field elevation with the altimeter setting by the core (FIDELITY F-53)."""
        if self.altitude is None or self.altimeter is None:
            return self.altitude
        import numpy as np

        from . import _wrapped
        from .errors import check_status

        hp = np.zeros(1)
        status, message = _wrapped.Fuelplan_Api.field_pressure_altitude(
            np.array([self.altitude]), np.array([self.altimeter]), hp)
        check_status(status, message)
        return float(hp[0])


@dataclass(frozen=True)
class Leg:
    """The geodesic from one point to the next."""

    start: RoutePoint
    end: RoutePoint
    distance_nmi: float
    true_course: float      #: initial WGS-84 azimuth at the start, deg true
    variation: float        #: at the start, deg, west-positive
    magnetic_course: float  #: true course + variation, deg

    @property
    def level_offset(self) -> float:
        return level_offset(self.magnetic_course)


@dataclass(frozen=True)
class Route:
    """A route file, parsed and checked (see the module's docstring for the units)."""

    title: str
    aircraft: Aircraft
    aircraft_name: str
    weather: Path
    points: tuple[RoutePoint, ...]
    altitude_nodes: tuple[float, ...]  #: pressure altitudes, ft
    velocity_nodes: int | tuple[float, ...]
    distance_nodes: int
    mode: str = "physical"
    departure_time: _dt.datetime | None = None
    service_ceiling: float | None = None
    hemispheric: str | None = None  #: "IFR", "VFR" or None
    landing_weight: float | None = None
    fuel_on_board: float | None = None
    ramp_weight: float | None = None
    zero_fuel_weight: float | None = None
    taxi_fuel: float = 0.0
    reserve: dict = field(default_factory=lambda: {"minutes": 45.0})
    alternate: RoutePoint | None = None
    alternate_altitude: float | None = None
    alternate_velocity: float | None = None
    climb_gradient: float = 0.10
    two_percent: float = 0.02
    max_station_distance: float = 150.0  #: nmi, the radius of FB stations used for a point
    source: str = "<route>"

    @property
    def departure(self) -> RoutePoint:
        return self.points[0]

    @property
    def arrival(self) -> RoutePoint:
        return self.points[-1]

    def legs(self) -> tuple[Leg, ...]:
        """Each leg's geodesic distance (nmi), initial true course and magnetic course."""
        Geodesic = _geodesic()
        out = []
        for a, b in zip(self.points[:-1], self.points[1:]):
            g = Geodesic.WGS84.Inverse(a.lat, a.lon, b.lat, b.lon)
            tc = g["azi1"] % 360.0
            var = a.variation if a.variation is not None else magnetic_variation(
                a.lat, a.lon, self.departure_time)
            out.append(Leg(a, b, g["s12"] / NMI_M, tc, var, (tc + var) % 360.0))
        return tuple(out)


def _geodesic():
    return require("geographiclib.geodesic", "route", "a route file's geodesics").Geodesic


def magnetic_variation(lat: float, lon: float, when: _dt.datetime | None = None,
                       altitude_ft: float = 0.0) -> float:
    """Magnetic variation (deg, west-positive) at a point from the World Magnetic Model
    (pygeomag, :func:`wmm_model`); ``when`` defaults to the model's epoch if not given."""
    if when is None:
        year = float(_geomag().life_span[0])
    else:
        start = _dt.datetime(when.year, 1, 1, tzinfo=when.tzinfo)
        end = _dt.datetime(when.year + 1, 1, 1, tzinfo=when.tzinfo)
        year = when.year + (when - start) / (end - start)
    try:
        result = _geomag().calculate(glat=lat, glon=lon, alt=altitude_ft * 0.3048 / 1000.0, time=year)
    except Exception as exc:  # pygeomag raises for a date outside the model's life span
        raise FlightInputError(f"departure_time: {wmm_model()} cannot give the variation for {year:.2f}: {exc}") from None
    return -float(result.d)  # WMM's declination is east-positive


@lru_cache(maxsize=1)
def _geomag():
    return require("pygeomag", "route", "a route file's magnetic variation").GeoMag()


def wmm_model() -> str:
    """The World Magnetic Model in use and its epoch, as pygeomag names them, e.g.
    ``"WMM-2025 (epoch 2025.0, valid to 2030.0)"``."""
    g = _geomag()
    return f"{g.model} (epoch {g.life_span[0]:.1f}, valid to {g.life_span[1]:.1f})"


def level_offset(magnetic_course: float, rule: str = "IFR") -> float:
    """The hemispheric (semicircular) rule, 14 CFR 91.179 (IFR) and 91.159 (VFR): cruising
    altitudes are odd thousands for magnetic courses 0-179 deg and even thousands for
    180-359 deg; VFR adds 500 ft. Returns the altitude's remainder modulo 2,000 ft."""
    east = (magnetic_course % 360.0) < 180.0
    offset = 1000.0 if east else 0.0
    if rule == "VFR":
        offset += 500.0
    return offset


def hemispheric_ok(altitude_ft: float, magnetic_course: float, rule: str = "IFR") -> bool:
    """True when a level cruise at ``altitude_ft`` (pressure altitude) on ``magnetic_course``
    keeps the hemispheric rule (:func:`level_offset`)."""
    r = (altitude_ft - level_offset(magnetic_course, rule)) % 2000.0
    return min(r, 2000.0 - r) <= 1e-6


def is_route_file(text: str) -> bool:
    """Whether a TOML text is a route file (it has ``[[route]]``) rather than the report's form."""
    try:
        return "route" in tomllib.loads(text)
    except (tomllib.TOMLDecodeError, RecursionError):  # the flight file's reader says why
        return False


def _when(value, lines: _Lines) -> _dt.datetime:
    if isinstance(value, _dt.datetime):
        when = value
    else:
        try:
            when = _dt.datetime.fromisoformat(value.replace("Z", "+00:00"))
        except ValueError:
            raise FlightInputError(
                f"departure_time: {value!r} is not a date and time such as 2026-04-15T15:00:00Z "
                f"({lines.of('departure_time')})") from None
    if when.tzinfo is None:
        raise FlightInputError(
            f"departure_time: {value!s} gives no time zone; write it in UTC with a Z "
            f"({lines.of('departure_time')})")
    return when.astimezone(_dt.timezone.utc)


def _point(doc: dict, where: str, lines: _Lines, nth: int, spec: dict):
    _check(doc, spec, where, lines, nth=nth)
    name = doc.get("name") or doc.get("id")
    if name is None:
        raise FlightInputError(f"{where}name: a point needs a name or an FB station id ({lines.source})")
    if "lat" in doc or "lon" in doc:
        for key in ("lat", "lon"):
            if key not in doc:
                raise FlightInputError(f"{where}{key}: missing key (a point by coordinates needs lat and lon) "
                                       f"({lines.of('lat' if key == 'lon' else 'lon', nth)})")
        lat, lon = float(doc["lat"]), float(doc["lon"])
        if not -90.0 <= lat <= 90.0:
            raise FlightInputError(f"{where}lat: {lat!r} is not a latitude -90..90 deg ({lines.of('lat', nth)})")
        if not -180.0 <= lon <= 360.0:
            raise FlightInputError(f"{where}lon: {lon!r} is not a longitude -180..180 deg ({lines.of('lon', nth)})")
        station = doc.get("id")
    elif "id" in doc:
        from .winds import stations

        table = stations()
        sid = str(doc["id"]).upper()
        if sid not in table:
            raise FlightInputError(f"{where}id: {doc['id']!r} is not an FB station of fb_stations.csv "
                                   f"({lines.of('id', nth)})")
        lat, lon, station = table[sid].lat, table[sid].lon, sid
    else:
        raise FlightInputError(f"{where}lat: a point needs lat and lon or an FB station id ({lines.source})")
    return dict(name=str(name), lat=lat, lon=lon, station=station)


def _altitude_nodes(nodes: dict, lines: _Lines) -> tuple[float, ...]:
    given = [k for k in ("flight_levels", "altitude") if k in nodes]
    if len(given) != 1:
        raise FlightInputError(
            "nodes.altitude: give either flight_levels = [FL, ...] or altitude = [ft, ...] or a count "
            f"with floor and ceiling ({lines.of('altitude') if 'altitude' in nodes else lines.source})")
    key = given[0]
    value = nodes[key]
    if isinstance(value, list):
        for x in ("floor", "ceiling"):
            if x in nodes:
                raise FlightInputError(f"nodes.{x}: only with a count of altitude nodes ({lines.of(x)})")
        out = []
        for i, x in enumerate(value):
            if isinstance(x, bool) or not isinstance(x, _NUM):
                raise FlightInputError(f"nodes.{key}[{i}]: {x!r} is not a number ({lines.of(key)})")
            out.append(float(x) * (100.0 if key == "flight_levels" else 1.0))
        if len(out) < 2:
            raise FlightInputError(f"nodes.{key}: at least two altitudes ({lines.of(key)})")
        for i in range(1, len(out)):
            if not out[i] > out[i - 1]:
                raise FlightInputError(f"nodes.{key}[{i}] = {value[i]!r} is not above the one before it "
                                       f"({value[i - 1]!r}): must be strictly increasing ({lines.of(key)})")
        return tuple(out)
    if key == "flight_levels":
        raise FlightInputError(f"nodes.flight_levels: should be a list ({lines.of(key)})")
    for x in ("floor", "ceiling"):
        if x not in nodes:
            raise FlightInputError(f"nodes.{x}: missing key (a count of altitude nodes needs floor and ceiling) "
                                   f"({lines.of('altitude')})")
    lo, hi = float(nodes["floor"]), float(nodes["ceiling"])
    if value < 2:
        raise FlightInputError(f"nodes.altitude: {value} altitude nodes; at least 2 ({lines.of('altitude')})")
    if not hi > lo:
        raise FlightInputError(f"nodes.ceiling: {hi!r} ft must be above the floor {lo!r} ft ({lines.of('ceiling')})")
    return tuple(lo + (hi - lo) * i / (value - 1) for i in range(value))


def parse_route(text: str, source: str = "<route>", base: Path | None = None) -> Route:
    """A :class:`Route` from the text of a route file; ``base`` is the folder that relative
    paths (the weather bulletin, an aircraft file) are taken from."""
    lines = _Lines(text, source)
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise FlightInputError(f"{source}: not valid TOML: {exc}") from None
    _check(doc, _TOP, "", lines)
    mode = doc.get("mode", "physical")
    if mode != "physical":
        raise FlightInputError(f"mode: {mode!r}: a route file is planned in the physical mode only "
                               f"(1982 and report modes take the report's waypoint form) ({lines.of('mode')})")
    nodes = doc["nodes"]
    _check(nodes, _NODES, "nodes.", lines)
    alt_nodes = _altitude_nodes(nodes, lines)
    vel = nodes["velocity"]
    if isinstance(vel, list):
        for i, x in enumerate(vel):
            if isinstance(x, bool) or not isinstance(x, _NUM):
                raise FlightInputError(f"nodes.velocity[{i}]: {x!r} is not a number ({lines.of('velocity')})")
        vel = tuple(float(x) for x in vel)
    if len(doc["route"]) < 2:
        raise FlightInputError(f"route: at least two points, the departure and the arrival ({lines.of('route')})")
    points = []
    for i, pt in enumerate(doc["route"]):
        if not isinstance(pt, dict):
            raise FlightInputError(f"route[{i}]: should be a table ({source})")
        where = f"route[{i}]."
        base_point = _point(pt, where, lines, i, _POINT)
        last = i == len(doc["route"]) - 1
        for key in ("altitude", "velocity"):
            if (i == 0 or last) and key not in pt:
                raise FlightInputError(f"{where}{key}: missing key (the departure and the arrival carry "
                                       f"altitude and velocity) ({lines.source})")
            if 0 < i and not last and key in pt:
                raise FlightInputError(f"{where}{key}: only the departure and the arrival carry {key} "
                                       f"({lines.of(key)})")
        extra = {k: float(pt[k]) for k in ("altitude", "velocity", "variation", "min_altitude", "max_altitude",
                                           "altimeter") if k in pt}
        if "altimeter" in pt and (0 < i < len(doc["route"]) - 1):
            raise FlightInputError(f"{where}altimeter: only the departure and the arrival carry an altimeter "
                                   f"setting ({lines.of('altimeter', i)})")
        if last and ("min_altitude" in pt or "max_altitude" in pt):
            key = "min_altitude" if "min_altitude" in pt else "max_altitude"
            raise FlightInputError(f"{where}{key}: the arrival leaves no leg to bound ({lines.of(key)})")
        if "min_altitude" in extra and "max_altitude" in extra and not extra["max_altitude"] > extra["min_altitude"]:
            raise FlightInputError(f"{where}max_altitude: {extra['max_altitude']!r} ft is not above "
                                   f"min_altitude {extra['min_altitude']!r} ft ({lines.of('max_altitude')})")
        points.append(RoutePoint(**base_point, **extra))
    hemi = doc.get("hemispheric")
    if hemi is not None and hemi.upper() not in ("IFR", "VFR"):
        raise FlightInputError(f"hemispheric: {hemi!r} is not \"IFR\" or \"VFR\" ({lines.of('hemispheric')})")
    # Weights: the report's landing weight, or the fuel on board with the ramp or zero-fuel weight.
    if "landing_weight" in doc:
        for key in ("fuel_on_board", "ramp_weight", "zero_fuel_weight"):
            if key in doc:
                raise FlightInputError(f"{key}: give landing_weight, or fuel_on_board with ramp_weight or "
                                       f"zero_fuel_weight, not both ({lines.of(key)})")
    elif "fuel_on_board" in doc:
        if ("ramp_weight" in doc) == ("zero_fuel_weight" in doc):
            raise FlightInputError("fuel_on_board: give ramp_weight or zero_fuel_weight with it, one of the two "
                                   f"({lines.of('fuel_on_board')})")
    else:
        raise FlightInputError(f"landing_weight: missing key (or give fuel_on_board with ramp_weight or "
                               f"zero_fuel_weight) ({source})")
    reserve = dict(doc.get("reserve", {"minutes": 45.0}))
    _check(reserve, _RESERVE, "reserve.", lines)
    if ("minutes" in reserve) == ("fuel" in reserve):
        raise FlightInputError(f"reserve: give minutes (at normal cruise) or fuel (lb), one of the two "
                               f"({lines.of('reserve') if 'reserve' in doc else source})")
    alternate = alt_alt = alt_vel = None
    if "alternate" in doc:
        a = doc["alternate"]
        alternate = RoutePoint(**_point(a, "alternate.", lines, 0, _ALTERNATE))
        alt_alt = float(a["altitude"]) if "altitude" in a else None
        alt_vel = float(a["velocity"]) if "velocity" in a else None
    aircraft_name = doc["aircraft"]
    aircraft = aircraft_name
    if base is not None and (base / aircraft).suffix == ".toml" and (base / aircraft).exists():
        aircraft = base / aircraft
    weather = Path(doc["weather"])
    if not weather.is_absolute():
        if base is not None and (base / weather).exists():
            weather = base / weather
        else:
            from ._data import data_path

            shipped = data_path("weather", str(weather))
            if shipped.exists():
                weather = shipped
            elif base is not None:
                weather = base / weather
    if not weather.exists():
        raise FlightInputError(f"weather: no bulletin {weather} ({lines.of('weather')})")
    extra = {k: float(doc[k]) for k in ("climb_gradient", "two_percent", "service_ceiling", "landing_weight",
                                        "fuel_on_board", "ramp_weight", "zero_fuel_weight", "taxi_fuel",
                                        "max_station_distance") if k in doc}
    return Route(
        title=doc["title"], aircraft=load_aircraft(aircraft), aircraft_name=str(aircraft), weather=weather,
        points=tuple(points), altitude_nodes=alt_nodes, velocity_nodes=vel, distance_nodes=nodes["distance"],
        mode=mode, departure_time=_when(doc["departure_time"], lines) if "departure_time" in doc else None,
        hemispheric=hemi.upper() if hemi else None, reserve={k: float(v) for k, v in reserve.items()},
        alternate=alternate, alternate_altitude=alt_alt, alternate_velocity=alt_vel, source=source, **extra)


def load_route(path: str | Path) -> Route:
    """A :class:`Route` from a route file."""
    path = Path(path)
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise FlightInputError(f"route: no file {path}") from None
    return parse_route(text, str(path), base=path.parent)
