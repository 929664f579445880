"""Flight files: TOML, one file a flight, mirroring the Apple II inputs (E.1.2).

A file with an unknown key, a missing key, or a value of the wrong type or sign is refused
with a :class:`~fuelplan.FlightInputError` naming the key and its line.

A file holds a flight and, optionally, Section 5 updates and a new departure weight:
:func:`load_flight_file` returns all three as a :class:`FlightFile`; :func:`load_flight`
returns the :class:`~fuelplan.Flight` alone (and drops nothing the flight itself holds).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from .aircraft import load_aircraft, tomllib
from .errors import FlightInputError
from .flight import Flight, Plan, Update, Waypoint, Weather, plan

__all__ = ["FlightFile", "load_flight", "load_flight_file", "parse_flight", "parse_flight_file"]

_NUM = (int, float)
# key: (required, types, sign) where sign is None, "positive" or "nonnegative"
_TOP = {
    "title": (True, (str,), None),
    "aircraft": (True, (str,), None),
    "mode": (False, (str,), None),
    "service_ceiling": (True, _NUM, "positive"),
    "landing_weight": (True, _NUM, "positive"),
    "departure": (True, (dict,), None),
    "arrival": (True, (dict,), None),
    "nodes": (True, (dict,), None),
    "waypoints": (True, (list,), None),
    "updates": (False, (list,), None),
    "departure_weight": (False, _NUM, "positive"),
    "climb_gradient": (False, _NUM, "positive"),
    "two_percent": (False, _NUM, "nonnegative"),
    "cost_index": (False, _NUM, "nonnegative"),     # issue 10: lb of fuel per hour
    "arrival_time": (False, _NUM, "positive"),      # issue 10: minutes after departure
}
_POINT = {"altitude": (True, _NUM, None), "velocity": (True, _NUM, "positive")}
_NODES = {"altitude": (True, (int, list), None), "velocity": (True, (int, list), None),
          "distance": (True, (int,), "positive")}
_WAYPOINT = {"distance": (True, _NUM, "nonnegative"), "heading": (True, _NUM, None),
             "variation": (True, _NUM, None), "weather": (True, (list,), None)}
_WEATHER = {"altitude": (True, _NUM, None), "wind_direction": (True, _NUM, None),
            "wind_speed": (True, _NUM, "nonnegative"), "temperature": (True, _NUM, None)}
_UPDATE = {"node": (True, (int,), "positive"), "weight": (False, _NUM, "positive"),
           "altitude": (False, _NUM, None), "velocity": (False, _NUM, "positive")}


class _Lines:
    """Finds the line of a key in the file's text, for messages (tomllib keeps none)."""

    def __init__(self, text: str, source: str):
        self.lines = text.splitlines()
        self.source = source

    def of(self, key: str, nth: int = 0) -> str:
        pattern = re.compile(rf"(^|[\s{{,\[]){re.escape(key)}\s*=")
        seen = 0
        for number, line in enumerate(self.lines, start=1):
            code = line.split("#", 1)[0]
            if pattern.search(code):
                if seen == nth:
                    return f"{self.source}, line {number}"
                seen += 1
        return self.source


def _check(table: dict, spec: dict, where: str, lines: _Lines, nth: int = 0) -> None:
    for key in table:
        if key not in spec:
            raise FlightInputError(f"{where}{key}: unknown key ({lines.of(key)})")
    for key, (required, types, sign) in spec.items():
        if key not in table:
            if required:
                raise FlightInputError(f"{where}{key}: missing key ({lines.source})")
            continue
        value = table[key]
        if isinstance(value, bool) or not isinstance(value, types):
            names = " or ".join(dict.fromkeys("number" if t in _NUM else t.__name__ for t in types))
            raise FlightInputError(
                f"{where}{key}: {value!r} should be a {names} ({lines.of(key.split('.')[-1], nth)})")
        if sign == "positive" and isinstance(value, _NUM) and value <= 0:
            raise FlightInputError(f"{where}{key}: {value!r} must be positive ({lines.of(key, nth)})")
        if sign == "nonnegative" and isinstance(value, _NUM) and value < 0:
            raise FlightInputError(f"{where}{key}: {value!r} must not be negative ({lines.of(key, nth)})")


def _nodes(value, key: str, lines: _Lines):
    if isinstance(value, list):
        for x in value:
            if isinstance(x, bool) or not isinstance(x, _NUM):
                raise FlightInputError(f"nodes.{key}: {x!r} is not a number ({lines.of(key)})")
        return [float(x) for x in value]
    return value


@dataclass(frozen=True)
class FlightFile:
    """What a flight file holds: the flight, its ``[[updates]]`` (Section 5, E.1.2 item 17)
    and its ``departure_weight`` (lb; None when the file gives none)."""

    flight: Flight
    updates: tuple[Update, ...] = ()
    departure_weight: float | None = None
    source: str = ""  #: the file's path, or ``<flight>`` for text
    #: True when the file names no mode, so that ``report`` was assumed (FIDELITY F-52)
    mode_assumed: bool = False

    def plan(self) -> Plan:
        """Plan the flight with the file's updates and departure weight."""
        return plan(self.flight, updates=self.updates, departure_weight=self.departure_weight)


def parse_flight_file(text: str, source: str = "<flight>", base: Path | None = None) -> FlightFile:
    """A :class:`FlightFile` from the text of a flight file; ``base`` is the directory an
    aircraft file named in it is looked up in."""
    lines = _Lines(text, source)
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise FlightInputError(f"{source}: not valid TOML: {exc}") from None
    _check(doc, _TOP, "", lines)
    _check(doc["departure"], _POINT, "departure.", lines)
    _check(doc["arrival"], _POINT, "arrival.", lines)
    _check(doc["nodes"], _NODES, "nodes.", lines)
    waypoints = []
    wx_seen = 0
    for i, wp in enumerate(doc["waypoints"]):
        if not isinstance(wp, dict):
            raise FlightInputError(f"waypoints[{i}]: should be a table ({source})")
        _check(wp, _WAYPOINT, f"waypoints[{i}].", lines, nth=i)
        weather = []
        for j, wx in enumerate(wp["weather"]):
            if not isinstance(wx, dict):
                raise FlightInputError(f"waypoints[{i}].weather[{j}]: should be a table ({source})")
            _check(wx, _WEATHER, f"waypoints[{i}].weather[{j}].", lines, nth=wx_seen)
            wx_seen += 1
            weather.append(Weather(**{k: float(v) for k, v in wx.items()}))
        if not weather:
            raise FlightInputError(f"waypoints[{i}].weather: a waypoint needs weather ({lines.of('weather', i)})")
        waypoints.append(Waypoint(float(wp["distance"]), float(wp["heading"]), float(wp["variation"]),
                                  tuple(weather)))
    updates = []
    for i, up in enumerate(doc.get("updates", [])):
        _check(up, _UPDATE, f"updates[{i}].", lines, nth=i)
        updates.append(Update(**up))
    aircraft = doc["aircraft"]
    if base is not None and (base / aircraft).suffix == ".toml" and (base / aircraft).exists():
        aircraft = base / aircraft
    extra = {k: float(doc[k]) for k in ("climb_gradient", "two_percent", "cost_index", "arrival_time") if k in doc}
    if doc.get("mode") == "physical":  # FIDELITY F-102
        raise FlightInputError("mode: \"physical\" is the mode of route files ([[route]]); a flight file in the "
                               f"report's waypoint form is planned in 1982 or report mode ({lines.of('mode')})")
    flight = Flight(
        title=doc["title"], aircraft=load_aircraft(aircraft), mode=doc.get("mode", "report"),
        service_ceiling=float(doc["service_ceiling"]),
        departure_altitude=float(doc["departure"]["altitude"]),
        departure_velocity=float(doc["departure"]["velocity"]),
        arrival_altitude=float(doc["arrival"]["altitude"]),
        arrival_velocity=float(doc["arrival"]["velocity"]),
        landing_weight=float(doc["landing_weight"]),
        altitude_nodes=_nodes(doc["nodes"]["altitude"], "altitude", lines),
        velocity_nodes=_nodes(doc["nodes"]["velocity"], "velocity", lines),
        distance_nodes=doc["nodes"]["distance"], waypoints=tuple(waypoints), **extra)
    dep = doc.get("departure_weight")
    # FIDELITY F-52: a file that names no mode is planned in report mode (the report's text),
    # never the 1982 defect; the command line says so with the units it assumed.
    return FlightFile(flight, tuple(updates), None if dep is None else float(dep), source,
                      mode_assumed="mode" not in doc)


def parse_flight(text: str, source: str = "<flight>", base: Path | None = None) -> Flight:
    """The :class:`Flight` of a flight file's text (its updates: :func:`parse_flight_file`)."""
    return parse_flight_file(text, source, base).flight


def load_flight_file(path: str | Path) -> FlightFile:
    """A flight file: its flight, ``[[updates]]`` and ``departure_weight``."""
    path = Path(path)
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise FlightInputError(f"flight: no file {path}") from None
    return parse_flight_file(text, str(path), base=path.parent)


def load_flight(path: str | Path) -> Flight:
    """The :class:`Flight` of a flight file. The file's ``[[updates]]`` and
    ``departure_weight`` are not part of a flight: :func:`load_flight_file` returns them."""
    return load_flight_file(path).flight
