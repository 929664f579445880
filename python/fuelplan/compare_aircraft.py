"""One flight planned with two aircraft files (``fuelplan compare-aircraft``), and the path
speeds (Mach, CAS) of a plan.

Both aircraft plan the flight (each its own optimum path, Section 4); then each flies the
other's path (Section 5's update of every node's altitude and speed, from the other plan's
departure weight, E.1.3 item 12), so that the two fuel models are compared along the same
path. Made for the B767-300ER model of Franco et al. and the report's turbojet form fitted to
it (docs/fidelity.md F-79), but any two aircraft that can fly the flight's nodes will do.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from . import _wrapped
from .aircraft import Aircraft
from .errors import check_status
from .flight import Flight, Plan, Update, UpdatedPath, plan

__all__ = ["path_speeds", "Comparison", "compare_aircraft", "format_comparison", "speeds_section"]

_api = _wrapped.Fuelplan_Api


def path_speeds(pressure_altitude, tas) -> tuple[np.ndarray, np.ndarray]:
    """Mach number and CAS (kt) at path nodes of pressure altitude (ft, step 5) and TAS (kt)."""
    hp = np.ascontiguousarray(pressure_altitude, dtype=np.float64)
    v = np.ascontiguousarray(tas, dtype=np.float64)
    mach = np.zeros(hp.size)
    cas = np.zeros(hp.size)
    check_status(*_api.path_speeds(hp, v, mach, cas))
    return mach, cas


def speeds_section(p: Plan) -> list[str]:
    """The optimum path's speeds: TAS, Mach and CAS at each node (``fuelplan plan``)."""
    mach, cas = path_speeds(p.pressure_altitude, p.tas)
    lines = ["", "OPTIMUM PATH SPEEDS", "", "NODE     DIS.       ALT.  V(KTAS)   MACH  V(KCAS)"]
    for k in range(len(p.distance_nodes)):
        lines.append(f"{k + 1:4d} {p.distance_nodes[k]:8.2f} {p.pressure_altitude[k]:10.2f} {p.tas[k]:8.2f}"
                     f" {mach[k]:6.3f} {cas[k]:8.2f}")
    return lines


def _flown_along(flight: Flight, path: Plan, departure_weight: float) -> UpdatedPath:
    """``flight``'s aircraft along ``path`` (every node's density altitude and TAS from node 2)."""
    ups = [Update(node=k + 1, altitude=float(path.density_altitude[k]), velocity=float(path.tas[k]))
           for k in range(1, len(path.distance_nodes))]
    return plan(flight, updates=ups, departure_weight=departure_weight).updated


@dataclass(frozen=True)
class Comparison:
    flight: Flight
    first: Plan            #: the flight's aircraft, its optimum
    second: Plan           #: the other aircraft, its optimum
    second_on_first: UpdatedPath   #: the other aircraft along the first's path
    first_on_second: UpdatedPath   #: the flight's aircraft along the second's path

    @staticmethod
    def fuel(x) -> float:
        return float(x.departure_weight - x.arrival_weight)


def compare_aircraft(flight: Flight, other: Aircraft) -> Comparison:
    """Plan ``flight`` with its aircraft and with ``other``, and fly each along the other's path."""
    first = plan(flight)
    flight2 = dataclasses.replace(flight, aircraft=other)
    second = plan(flight2)
    return Comparison(flight, first, second,
                      _flown_along(flight2, first, first.departure_weight),
                      _flown_along(flight, second, second.departure_weight))


def _profile(title: str, d, hp, tas, burn) -> list[str]:
    mach, cas = path_speeds(hp, tas)
    lines = [title, "  NODE     DIS.       ALT.  V(KTAS)   MACH  V(KCAS)   BURN TO NEXT (lb)"]
    for k in range(len(d)):
        b = f"{burn[k]:10.2f}" if k < len(burn) else ""
        lines.append(f"  {k + 1:4d} {d[k]:8.2f} {hp[k]:10.2f} {tas[k]:8.2f} {mach[k]:6.3f} {cas[k]:8.2f}   {b}")
    return lines


def format_comparison(c: Comparison) -> str:
    a, b = c.first.flight.aircraft, c.second.flight.aircraft
    d = c.first.distance_nodes
    f1, f2 = c.fuel(c.first), c.fuel(c.second)
    f21, f12 = c.fuel(c.second_on_first), c.fuel(c.first_on_second)
    lines = [f"FLIGHT {c.flight.title}: {d[-1]:.0f} nmi, landing weight {c.flight.landing_weight:,.0f} lb",
             f"  A: {a.name}", f"  B: {b.name}", ""]
    lines += _profile("A's optimum path (A's burns)", d, c.first.pressure_altitude, c.first.tas, c.first.segment_burn)
    lines += [""]
    lines += _profile("B's optimum path (B's burns)", d, c.second.pressure_altitude, c.second.tas,
                      c.second.segment_burn)
    lines += ["", "FUEL (lb)                      A model      B model     B - A      %",
              f"  along A's optimum path    {f1:11.1f}  {f21:11.1f}  {f21 - f1:+8.1f}  {100 * (f21 - f1) / f1:+6.2f}",
              f"  along B's optimum path    {f12:11.1f}  {f2:11.1f}  {f2 - f12:+8.1f}  {100 * (f2 - f12) / f12:+6.2f}",
              f"  each its own optimum      {f1:11.1f}  {f2:11.1f}  {f2 - f1:+8.1f}  {100 * (f2 - f1) / f1:+6.2f}",
              "  (along a path: Section 5's update of every node, from that plan's departure weight; "
              "time (h): "
              f"A's path {c.first.segment_time.sum() / 3600:.3f}, B's path {c.second.segment_time.sum() / 3600:.3f})"]
    return "\n".join(lines) + "\n"


def comparison_json(c: Comparison) -> dict:
    def path(p):
        mach, cas = path_speeds(p.pressure_altitude, p.tas)
        return [{"distance_nmi": float(p.distance_nodes[k]), "pressure_altitude_ft": float(p.pressure_altitude[k]),
                 "tas_kt": float(p.tas[k]), "mach": float(mach[k]), "cas_kt": float(cas[k])}
                for k in range(len(p.distance_nodes))]
    return {"flight": c.flight.title,
            "a": {"aircraft": c.first.flight.aircraft.name, "fuel_lb": c.fuel(c.first), "path": path(c.first),
                  "b_fuel_along_lb": c.fuel(c.second_on_first)},
            "b": {"aircraft": c.second.flight.aircraft.name, "fuel_lb": c.fuel(c.second), "path": path(c.second),
                  "a_fuel_along_lb": c.fuel(c.first_on_second)}}
