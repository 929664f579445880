"""One flight planned with two aircraft files (``fuelplan compare-aircraft``), and the path
speeds (Mach, CAS) of a plan.

Both aircraft plan the flight (each its own optimum path, Section 4); then each flies the
other's path (Section 5's update of every node's altitude and speed, from the other plan's
departure weight, E.1.3 item 12), so that the two fuel models are compared along the same
path. Made for the B767-300ER model of Franco et al. and the report's turbojet form fitted to
it (docs/fidelity.md F-79), but any two aircraft that can fly the flight's nodes will do.
Its text is report.aircraft_comparison_report, its JSON export.aircraft_comparison_json.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from . import _wrapped
from .aircraft import Aircraft
from .errors import check_status
from .flight import Flight, Plan, Update, UpdatedPath, plan

__all__ = ["path_speeds", "Comparison", "compare_aircraft"]

_api = _wrapped.Fuelplan_Api


def path_speeds(pressure_altitude, tas) -> tuple[np.ndarray, np.ndarray]:
    """Mach number and CAS (kt) at path nodes of pressure altitude (ft, step 5) and TAS (kt)."""
    hp = np.ascontiguousarray(pressure_altitude, dtype=np.float64)
    v = np.ascontiguousarray(tas, dtype=np.float64)
    mach = np.zeros(hp.size)
    cas = np.zeros(hp.size)
    check_status(*_api.path_speeds(hp, v, mach, cas))
    return mach, cas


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


