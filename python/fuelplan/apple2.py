"""The interactive session of the Apple II program (Appendix E.1.2, E.1.3, Table D-1).

The Apple II had a screen and a printer; Table D-1 is the printer's copy. The session writes
the printer's lines (prompts of Table D-1, the echoed answers after "? ", the waypoint echo
and the results) to ``printer`` and the prompts Table D-1 does not show (the waypoint
questions, the update questions) to ``screen``. Answers are read one line at a time from
``keyboard``, FORTRAN list-directed style: values separated by commas or blanks, a list may
run over several lines. Lines starting with ``#`` are comments (the answer fixtures use them).
The program re-prompts where the original did (E.1.2 items 7, 10, 11).
"""

from __future__ import annotations

import re
import sys
from typing import TextIO

from . import report
from .aircraft import Aircraft, load_aircraft
from .errors import FlightInputError
from .flight import Flight, Update, Waypoint, Weather, plan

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

    def numbers(self, prompt: str, count: int, *, printed: bool = True) -> list[float]:
        """``count`` numbers, over as many lines as it takes; re-asks on a bad number."""
        (self.print if printed else self.say)(prompt)
        values: list[float] = []
        while len(values) < count:
            line = self._line()
            if printed:
                self.print(f"? {line}")
            try:
                values += [float(tok) for tok in re.split(r"[,\s]+", line.strip()) if tok]
            except ValueError:
                self.say(f"NOT A NUMBER: {line.strip()!r}; ENTER AGAIN")
                values = []
        return values[:count]

    def yes(self, prompt: str, *, printed: bool = True) -> bool:
        answer = self.text(prompt) if printed else self._screen_text(prompt)
        return answer[:1].upper() == "Y"

    def _screen_text(self, prompt: str) -> str:
        self.say(prompt)
        return self._line().strip()


def _increasing(values: list[float]) -> bool:
    return all(b > a for a, b in zip(values, values[1:]))


def _read_nodes(term: _Terminal, what: str, count: int):
    if not term.yes(f"INPUT {what} NODES(Y/N)"):
        return count
    while True:
        values = term.numbers(f"INPUT {what} NODES", count)
        if _increasing(values):
            return values
        term.say(f"{what} NODES MUST BE STRICTLY INCREASING; ENTER AGAIN")


def _read_update(term: _Terminal, p: int):
    """E.1.2's update questions: departure weight, then nodes in increasing order."""
    departure_weight = None
    if term.yes("UPDATE DEPARTURE WEIGHT(Y/N)", printed=False):
        departure_weight = term.numbers("DEPARTURE WEIGHT", 1, printed=False)[0]
    updates = []
    last = 1
    while last < p:
        node = int(term.numbers(f"NODE POINT FOR UPDATE (2-{p}; NOT ABOVE {last} ENDS)", 1,
                                printed=False)[0])
        if node <= last or node > p:
            break
        weight = None
        if term.yes("UPDATE WEIGHT(Y/N)", printed=False):
            weight = term.numbers("WEIGHT", 1, printed=False)[0]
        altitude = term.numbers("DENSITY ALTITUDE", 1, printed=False)[0]
        velocity = term.numbers("VELOCITY", 1, printed=False)[0]
        updates.append(Update(node, weight=weight, altitude=altitude, velocity=velocity))
        last = node
    return updates, departure_weight


def run_session(keyboard: TextIO = sys.stdin, printer: TextIO = sys.stdout,
                screen: TextIO = sys.stderr, *, aircraft: Aircraft | str = "king_air_200",
                mode: str = "1982"):
    """Run the Apple II session; returns the :class:`~fuelplan.flight.Plan`."""
    term = _Terminal(keyboard, printer, screen)
    if isinstance(aircraft, str):
        aircraft = load_aircraft(aircraft)
    title = term.text("FLIGHT TITLE")[:25]
    ceiling, dep_alt, dep_vel, arr_alt, arr_vel = term.numbers(
        "INPUT SER.CEILING,DEP.ALT.,DEP.VEL,ARR.ALT,ARR.VEL", 5)
    while True:
        m, n, p, nwp = (int(x) for x in term.numbers("NO. OF ALT.NODES,VEL.NODES,DIST.NODES,WAYPOINTS?", 4))
        if nwp <= p and min(m, n, p) >= 2 and nwp >= 2:
            break
        term.say("WAYPOINTS MUST BE 2 TO NO. OF DIST.NODES, NODE COUNTS AT LEAST 2; ENTER AGAIN")
    altitude_nodes = _read_nodes(term, "ALTITUDE", m)
    velocity_nodes = _read_nodes(term, "VELOCITY", n)
    while True:
        landing_weight = term.numbers("LANDING GROSS WEIGHT", 1)[0]
        if landing_weight > aircraft["OEW"]:
            break
        term.say(f"LANDING GROSS WEIGHT MUST EXCEED OPERATING EMPTY WEIGHT {aircraft['OEW']:.0f}")
    waypoints = []
    for number in range(1, nwp + 1):
        term.say(f"WAYPOINT NUMBER {number}")
        # FIDELITY F-21: the distance from departure, as Table D-1 echoes it.
        heading, variation, distance = term.numbers("HEADING,VARIATION,DISTANCE FROM DEPARTURE", 3,
                                                    printed=False)
        count = int(term.numbers("NO. OF ALTITUDES WITH WEATHER", 1, printed=False)[0])
        weather = tuple(Weather(*term.numbers(f"ALT,WD,WV,TEMP ({i + 1} OF {count})", 4, printed=False))
                        for i in range(count))
        waypoints.append(Waypoint(distance, heading, variation, weather))
    flight = Flight(title=title, aircraft=aircraft, service_ceiling=ceiling,
                    departure_altitude=dep_alt, departure_velocity=dep_vel,
                    arrival_altitude=arr_alt, arrival_velocity=arr_vel,
                    landing_weight=landing_weight, altitude_nodes=altitude_nodes,
                    velocity_nodes=velocity_nodes, distance_nodes=p, waypoints=tuple(waypoints),
                    mode=mode)
    for line in report.waypoint_echo(flight):
        term.print(line)
    result = plan(flight)
    for line in report.node_lists(result) + report.results(result) + report.path_fuel_burn(result):
        term.print(line)
    try:
        wants_update = term.yes("UPDATE(Y/N)", printed=False)
    except EndOfInput:
        return result
    if wants_update:
        updates, departure_weight = _read_update(term, p)
        try:
            updated = result.update(updates, departure_weight)
        except FlightInputError as exc:
            term.say(f"UPDATE REFUSED: {exc}")
        else:
            for line in report.updated_path(result, updated):
                term.print(line)
            object.__setattr__(result, "updated", updated)
    return result
