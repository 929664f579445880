"""The interactive session of the Apple II program (Appendix E.1.2, E.1.3, Table D-1).

The Apple II had a screen and a printer; Table D-1 is the printer's copy. The session writes
the printer's lines (prompts of Table D-1, the echoed answers after "? ", the waypoint echo
and the results) to ``printer`` and the prompts Table D-1 does not show (the waypoint
questions, the update questions) to ``screen``. Answers are read one line at a time from
``keyboard``, FORTRAN list-directed style: values separated by commas or blanks, a list may
run over several lines. Lines starting with ``#`` are comments (the answer fixtures use them).
The program re-prompts where the original did (E.1.2 items 7, 10, 11), and on every answer the
rules of a flight file refuse (fuelplan.validation), saying why: it never ends on a bad answer.
"""

from __future__ import annotations

import math
import re
import sys
from typing import Sequence, TextIO

from . import report
from .aircraft import Aircraft, load_aircraft
from .errors import FlightInputError
from .flight import Flight, Update, Waypoint, Weather, plan
from .validation import (ALTITUDE, FLIGHT_API, LEG_MIN, UPDATE, WAYPOINT_FIELDS, WEATHER_FIELDS, Integer, Rule,
                         check_memory, context, shorten, validate)

__all__ = ["run_session", "EndOfInput"]


class EndOfInput(Exception):
    """The keyboard ran out before the session was complete."""


class _Terminal:
    def __init__(self, keyboard: TextIO, printer: TextIO, screen: TextIO):
        self.keyboard, self.printer, self.screen = keyboard, printer, screen

    def _line(self) -> str:
        while True:
            line = self.keyboard.readline()
            if not line:
                raise EndOfInput("end of input before the session was complete")
            line = line.rstrip("\r\n")
            if not line.lstrip().startswith("#"):
                return line

    def print(self, text: str = "") -> None:
        print(text, file=self.printer)

    def say(self, text: str) -> None:
        print(text, file=self.screen)

    def text(self, prompt: str) -> str:
        self.print(prompt)
        line = self._line()
        self.print(f"? {line}")
        return line.strip()

    def numbers(self, prompt: str, count: int, *, printed: bool = True,
                rules: Sequence[tuple[str, Rule]] = (), ctx: dict | None = None) -> list:
        """``count`` numbers, over as many lines as it takes; re-asks on a bad number, and on
        a value its rule (fuelplan.validation: name, Rule) refuses, saying why."""
        (self.print if printed else self.say)(prompt)
        while True:
            values: list = []
            while len(values) < count:
                line = self._line()
                if printed:
                    self.print(f"? {line}")
                try:
                    values += [_number(tok) for tok in re.split(r"[,\s]+", line.strip()) if tok]
                except ValueError:
                    self.say(f"NOT A NUMBER: {shorten(line.strip())}; ENTER AGAIN")
                    values = []
            values = values[:count]
            try:
                return [validate(v, rule, (name,), ctx) if rule is not None else v
                        for v, (name, rule) in zip(values, list(rules) + [("", None)] * (count - len(rules)))]
            except FlightInputError as exc:
                self.say(f"{str(exc).upper()}; ENTER AGAIN")

    def yes(self, prompt: str, *, printed: bool = True) -> bool:
        answer = self.text(prompt) if printed else self._screen_text(prompt)
        return answer[:1].upper() == "Y"

    def _screen_text(self, prompt: str) -> str:
        self.say(prompt)
        return self._line().strip()


def _number(token: str):
    """A typed number: an integer when written as one, else a float; never NaN or infinite
    (1e400 reads as infinite), never longer than 100 characters."""
    if len(token) > 100:
        raise ValueError(token)
    if re.fullmatch(r"[+-]?\d+", token):
        return int(token)
    x = float(token)
    if not math.isfinite(x):
        raise ValueError(token)
    return x


def _read_nodes(term: _Terminal, what: str, count: int, rule: Rule, ctx: dict):
    if not term.yes(f"INPUT {what} NODES(Y/N)"):
        return count
    while True:
        values = term.numbers(f"INPUT {what} NODES", count, rules=[(f"{what} NODE", rule.item)] * count, ctx=ctx)
        try:
            return validate(values, rule, (f"{what} NODES",), ctx)
        except FlightInputError as exc:
            if "strictly increasing" in str(exc):
                term.say(f"{what} NODES MUST BE STRICTLY INCREASING ({str(exc).upper()}); ENTER AGAIN")
            else:
                term.say(f"{str(exc).upper()}; ENTER AGAIN")


def _read_update(term: _Terminal, p: int, ctx: dict):
    """E.1.2's update questions: departure weight, then nodes in increasing order. Every
    answer is checked by the rules of a flight file's [[updates]] (validation.UPDATE)."""
    rules = UPDATE.fields
    departure_weight = None
    if term.yes("UPDATE DEPARTURE WEIGHT(Y/N)", printed=False):
        departure_weight = term.numbers("DEPARTURE WEIGHT", 1, printed=False,
                                        rules=[("DEPARTURE WEIGHT", rules["weight"])], ctx=ctx)[0]
    updates = []
    last = 1
    while last < p:
        node = term.numbers(f"NODE POINT FOR UPDATE (2-{p}; NOT ABOVE {last} ENDS)", 1, printed=False,
                            rules=[("NODE POINT", Integer())], ctx=ctx)[0]
        if node <= last or node > p:
            break
        weight = None
        if term.yes("UPDATE WEIGHT(Y/N)", printed=False):
            weight = term.numbers("WEIGHT", 1, printed=False, rules=[("WEIGHT", rules["weight"])], ctx=ctx)[0]
        altitude = term.numbers("DENSITY ALTITUDE", 1, printed=False,
                                rules=[("DENSITY ALTITUDE", rules["altitude"])], ctx=ctx)[0]
        velocity = term.numbers("VELOCITY", 1, printed=False, rules=[("VELOCITY", rules["velocity"])], ctx=ctx)[0]
        updates.append(Update(node, weight=weight, altitude=altitude, velocity=velocity))
        last = node
    return updates, departure_weight


def run_session(keyboard: TextIO = sys.stdin, printer: TextIO = sys.stdout,
                screen: TextIO = sys.stderr, *, aircraft: Aircraft | str = "king_air_200",
                mode: str = "1982", memory_limit: float | None = None, progress=None):
    """Run the Apple II session; returns the :class:`~fuelplan.flight.Plan`."""
    term = _Terminal(keyboard, printer, screen)
    if isinstance(aircraft, str):
        aircraft = load_aircraft(aircraft)
    title = term.text("FLIGHT TITLE")[:25]
    ctx = context(aircraft)
    api = FLIGHT_API
    while True:
        ceiling, dep_alt, dep_vel, arr_alt, arr_vel = term.numbers(
            "INPUT SER.CEILING,DEP.ALT.,DEP.VEL,ARR.ALT,ARR.VEL", 5,
            rules=[("SER.CEILING", api["service_ceiling"]), ("DEP.ALT.", ALTITUDE), ("DEP.VEL", api["departure_velocity"]),
                   ("ARR.ALT", ALTITUDE), ("ARR.VEL", api["arrival_velocity"])], ctx=ctx)
        ctx["ceiling"] = ceiling
        try:
            for name, value in (("DEP.ALT.", dep_alt), ("ARR.ALT", arr_alt)):
                validate(value, api["departure_altitude"], (name,), ctx)
            break
        except FlightInputError as exc:
            term.say(f"{str(exc).upper()}; ENTER AGAIN")
    while True:
        m, n, p, nwp = term.numbers(
            "NO. OF ALT.NODES,VEL.NODES,DIST.NODES,WAYPOINTS?", 4,
            rules=[("ALT.NODES", api["altitude_nodes"].count), ("VEL.NODES", api["velocity_nodes"].count),
                   ("DIST.NODES", api["distance_nodes"]), ("WAYPOINTS", Integer(2))], ctx=ctx)
        try:
            if nwp > p:
                raise FlightInputError("WAYPOINTS MUST BE 2 TO NO. OF DIST.NODES, NODE COUNTS AT LEAST 2")
            check_memory(m, n, p, memory_limit, what="NO. OF NODES")
            break
        except FlightInputError as exc:
            term.say(f"{str(exc).upper()}; ENTER AGAIN")
    ctx["P"] = p
    altitude_nodes = _read_nodes(term, "ALTITUDE", m, api["altitude_nodes"], ctx)
    velocity_nodes = _read_nodes(term, "VELOCITY", n, api["velocity_nodes"], ctx)
    landing_weight = term.numbers("LANDING GROSS WEIGHT", 1, rules=[("LANDING GROSS WEIGHT", api["landing_weight"])],
                                  ctx=ctx)[0]
    waypoints = []
    last_distance = None
    for number in range(1, nwp + 1):
        term.say(f"WAYPOINT NUMBER {number}")
        # FIDELITY F-21: the distance from departure, as Table D-1 echoes it.
        while True:
            heading, variation, distance = term.numbers(
                "HEADING,VARIATION,DISTANCE FROM DEPARTURE", 3, printed=False,
                rules=[("HEADING", WAYPOINT_FIELDS["heading"]), ("VARIATION", WAYPOINT_FIELDS["variation"]),
                       ("DISTANCE", WAYPOINT_FIELDS["distance"])], ctx=ctx)
            if last_distance is None and distance != 0:
                term.say("DISTANCE: THE FIRST WAYPOINT IS THE DEPARTURE, AT 0; ENTER AGAIN")
            elif last_distance is not None and not distance >= last_distance + LEG_MIN:
                term.say(f"DISTANCE: MUST BE AT LEAST {LEG_MIN:g} NMI BEYOND {last_distance:g}; ENTER AGAIN")
            else:
                break
        last_distance = distance
        count = term.numbers("NO. OF ALTITUDES WITH WEATHER", 1, printed=False,
                             rules=[("NO. OF ALTITUDES", Integer(1, WAYPOINT_FIELDS["weather"].max_items))])[0]
        weather = []
        for i in range(count):
            while True:
                values = term.numbers(f"ALT,WD,WV,TEMP ({i + 1} OF {count})", 4, printed=False,
                                      rules=[(k.upper(), r) for k, r in WEATHER_FIELDS.items()], ctx=ctx)
                try:
                    weather.append(Weather(*values))
                    break
                except FlightInputError as exc:
                    term.say(f"{str(exc).upper()}; ENTER AGAIN")
        waypoints.append(Waypoint(distance, heading, variation, tuple(weather)))
    flight = Flight(title=title, aircraft=aircraft, service_ceiling=ceiling,
                    departure_altitude=dep_alt, departure_velocity=dep_vel,
                    arrival_altitude=arr_alt, arrival_velocity=arr_vel,
                    landing_weight=landing_weight, altitude_nodes=altitude_nodes,
                    velocity_nodes=velocity_nodes, distance_nodes=p, waypoints=tuple(waypoints),
                    mode=mode)
    for line in report.waypoint_echo(flight):
        term.print(line)
    result = plan(flight, memory_limit=memory_limit, progress=progress)
    for line in report.node_lists(result) + report.results(result) + report.path_fuel_burn(result):
        term.print(line)
    try:
        wants_update = term.yes("UPDATE(Y/N)", printed=False)
    except EndOfInput:
        return result
    if wants_update:
        updates, departure_weight = _read_update(term, p, ctx)
        if not updates and departure_weight is None:
            term.say("NO UPDATE GIVEN")
            return result
        try:
            updated = result.update(updates, departure_weight)
        except FlightInputError as exc:
            term.say(f"UPDATE REFUSED: {exc}")
        else:
            for line in report.updated_path(result, updated):
                term.print(line)
            object.__setattr__(result, "updated", updated)
    return result
