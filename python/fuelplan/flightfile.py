"""Flight files: TOML, one file a flight, mirroring the Apple II inputs (E.1.2).

A file with an unknown key, a missing key, or a value of the wrong type or outside its
physical bounds is refused with a :class:`~fuelplan.FlightInputError` naming the key's full
path and its line (the rules: :data:`fuelplan.validation.FLIGHT_FILE`).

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
from .validation import (FLIGHT_FILE, Locator, Table, context, decode, read_text,
                         shorten, toml_error, validate)

__all__ = ["FlightFile", "load_flight", "load_flight_file", "parse_flight", "parse_flight_file"]


# ---- the older per-key checker, kept for route.py (issue 17, merged as this layer landed) until
# its schema moves onto fuelplan.validation's rules as flight files' has (docs/errors.md).

_NUM = (int, float)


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

    def plan(self, *, memory_limit: float | None = None) -> Plan:
        """Plan the flight with the file's updates and departure weight."""
        return plan(self.flight, updates=self.updates, departure_weight=self.departure_weight,
                    memory_limit=memory_limit)


def _loads(text: str, source: str) -> dict:
    """TOML text as a document; every way it can fail is one FlightInputError."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise toml_error(source, exc) from None
    except RecursionError:
        raise FlightInputError(f"{source}: not valid TOML: brackets nested too deeply") from None


def parse_flight_file(text: str, source: str = "<flight>", base: Path | None = None) -> FlightFile:
    """A :class:`FlightFile` from the text of a flight file (str, or UTF-8 bytes); ``base`` is
    the directory an aircraft file named in it is looked up in.

    The file is checked against :data:`fuelplan.validation.FLIGHT_FILE`: every key's type
    and its physical bounds, the aircraft's (OEW, MTOW, VS, VNE) among them."""
    if isinstance(text, (bytes, bytearray)):
        text = decode(bytes(text), source)
    if not isinstance(text, str):
        raise FlightInputError(f"flight: {shorten(text)} should be the text of a flight file")
    if text.startswith("\ufeff"):
        text = text[1:]
    lines = Locator(text, source)
    doc = _loads(text, source)
    if not isinstance(doc.get("aircraft"), str):
        validate(doc, Table({"aircraft": FLIGHT_FILE.fields["aircraft"]}, extra=True), (), {}, lines)
    name = doc["aircraft"]
    aircraft = name
    if base is not None and name.strip() and (base / name).suffix == ".toml":
        try:
            if (base / name).is_file():
                aircraft = base / name
        except (OSError, ValueError):  # a name too long, or with a NUL: load_aircraft says so
            pass
    try:
        aircraft = load_aircraft(aircraft)
    except FlightInputError as exc:
        raise FlightInputError(f"{exc} ({lines.where(('aircraft',))})") from None
    ctx = context(aircraft)
    # The ceiling first: it bounds the altitudes. The distance-node count P is not put in the
    # context here: the waypoints and update nodes it bounds are checked against the P the
    # flight is planned with (Flight, plan), which a batch sweep may change after loading.
    ceiling = doc.get("service_ceiling")
    if isinstance(ceiling, (int, float)) and not isinstance(ceiling, bool):
        ctx["ceiling"] = validate(ceiling, FLIGHT_FILE.fields["service_ceiling"], ("service_ceiling",),
                                  ctx, lines)
    if doc.get("mode") == "physical":  # FIDELITY F-102
        raise FlightInputError("mode: \"physical\" is the mode of route files ([[route]]); a flight file in the "
                               f"report's waypoint form is planned in 1982 or report mode ({lines.where(('mode',))})")
    clean = validate(doc, FLIGHT_FILE, (), ctx, lines)
    waypoints = tuple(
        Waypoint(wp["distance"], wp["heading"], wp["variation"], tuple(Weather(**wx) for wx in wp["weather"]))
        for wp in clean["waypoints"])
    updates = tuple(Update(**up) for up in clean.get("updates", []))
    extra = {k: clean[k] for k in ("climb_gradient", "two_percent", "cost_index", "arrival_time") if k in clean}
    nodes = clean["nodes"]
    flight = Flight(
        title=clean["title"], aircraft=aircraft, mode=clean.get("mode", "report"),
        service_ceiling=clean["service_ceiling"],
        departure_altitude=clean["departure"]["altitude"],
        departure_velocity=clean["departure"]["velocity"],
        arrival_altitude=clean["arrival"]["altitude"],
        arrival_velocity=clean["arrival"]["velocity"],
        landing_weight=clean["landing_weight"],
        altitude_nodes=nodes["altitude"], velocity_nodes=nodes["velocity"],
        distance_nodes=nodes["distance"], waypoints=waypoints, **extra)
    # FIDELITY F-52: a file that names no mode is planned in report mode (the report's text),
    # never the 1982 defect; the command line says so with the units it assumed.
    return FlightFile(flight, updates, clean.get("departure_weight"), source, mode_assumed="mode" not in doc)


def parse_flight(text: str, source: str = "<flight>", base: Path | None = None) -> Flight:
    """The :class:`Flight` of a flight file's text (its updates: :func:`parse_flight_file`)."""
    return parse_flight_file(text, source, base).flight


def load_flight_file(path: str | Path) -> FlightFile:
    """A flight file: its flight, ``[[updates]]`` and ``departure_weight``."""
    text, path = read_text(path, "flight")
    return parse_flight_file(text, str(path), base=path.parent)


def load_flight(path: str | Path) -> Flight:
    """The :class:`Flight` of a flight file. The file's ``[[updates]]`` and
    ``departure_weight`` are not part of a flight: :func:`load_flight_file` returns them."""
    return load_flight_file(path).flight
