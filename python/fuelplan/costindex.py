"""Time against fuel in the Section 4 dynamic program (issue 10): a fixed arrival time, found
by searching the cost index, and the trade-off curve from minimum fuel to minimum time.

The cost index CI (lb of fuel per hour) is a flight input (``Flight.cost_index``, the options
array's ``cost_index``): the core minimises fuel + CI x time (fp_problem's move_objective,
docs/fidelity.md F-89). Here the plans of several cost indices are chosen and compared; every
number is the core's.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from .errors import FlightInputError
from .flight import Flight, Plan, Update, plan

__all__ = ["CI_MINIMUM_TIME", "ArrivalPlan", "TradeoffPoint", "Tradeoff", "plan_cost_index",
           "plan_arrival_time", "tradeoff"]

#: A cost index (lb/h) at which time outweighs any fuel difference of a general-aviation
#: flight: the minimum-time plan (1,000 times a King Air's cruise flow of about 400 lb/h).
CI_MINIMUM_TIME = 1.0e6

#: The arrival-time search stops when the bracket of cost indices is this close (relative).
_CI_REL_TOL = 1.0e-6


def plan_cost_index(flight: Flight, cost_index: float, updates: Sequence[Update] = (),
                    departure_weight: float | None = None) -> Plan:
    """The plan of ``flight`` at ``cost_index`` (lb/h)."""
    return plan(dataclasses.replace(flight, cost_index=float(cost_index), arrival_time=None),
                updates=updates, departure_weight=departure_weight)


@dataclass(frozen=True)
class ArrivalPlan:
    """The least-fuel plan arriving no later than ``asked_min`` after departure."""

    plan: Plan
    asked_min: float        #: the arrival time asked for, min after departure
    achieved_min: float     #: the plan's time en route, min
    cost_index: float       #: lb/h, the cost index that gives it
    fastest_min: float      #: the minimum-time plan's time, min (the reachable range's start)
    least_fuel_min: float   #: the minimum-fuel plan's time, min (its end)
    note: str = ""


def plan_arrival_time(flight: Flight, minutes: float, updates: Sequence[Update] = (),
                      departure_weight: float | None = None) -> ArrivalPlan:
    """The plan of least fuel that arrives no later than ``minutes`` after departure: a
    bisection on the cost index (a plan's time does not increase with its cost index) between
    the minimum-fuel plan (CI = 0) and the minimum-time plan (CI_MINIMUM_TIME). The node grid
    makes the reachable times come in steps: the achieved time is reported beside the asked.
    A time earlier than the minimum-time plan's is a FlightInputError naming the reachable
    range; one later than the minimum-fuel plan's gives the minimum-fuel plan, with a note."""
    if isinstance(minutes, bool) or not isinstance(minutes, (int, float)) or not math.isfinite(minutes) \
            or minutes <= 0:
        raise FlightInputError(f"arrival_time: {minutes!r} must be a positive number of minutes")

    def at(ci):
        return plan_cost_index(flight, ci, updates, departure_weight)

    least_fuel = at(0.0)
    fastest = at(CI_MINIMUM_TIME)
    t0, tmin = least_fuel.time_min, fastest.time_min
    reach = f"reachable: {tmin:.2f} (minimum time) to {t0:.2f} min (minimum fuel)"
    if least_fuel.time_min <= minutes:
        note = "" if math.isclose(minutes, t0) else \
            f"the minimum-fuel plan arrives in {t0:.2f} min, before the {minutes:.2f} min asked"
        return ArrivalPlan(least_fuel, float(minutes), t0, 0.0, tmin, t0, note)
    if fastest.time_min > minutes:
        raise FlightInputError(f"arrival_time: {minutes:.2f} min is earlier than the fastest plan; {reach}")
    lo, hi, best = 0.0, CI_MINIMUM_TIME, fastest
    # log-bisection from 1e-3 lb/h: time(lo) > minutes >= time(hi)
    lo_log, hi_log = math.log(1.0e-3), math.log(hi)
    while hi_log - lo_log > _CI_REL_TOL:
        mid = 0.5 * (lo_log + hi_log)
        p = at(math.exp(mid))
        if p.time_min <= minutes:
            hi_log, best = mid, p
        else:
            lo_log = mid
    ci = best.flight.cost_index
    return ArrivalPlan(best, float(minutes), best.time_min, ci, tmin, t0)


@dataclass(frozen=True)
class TradeoffPoint:
    """One plan of the trade-off: its cost index (lb/h), fuel (lb) and time en route (min)."""

    cost_index: float
    fuel_lb: float
    time_min: float
    plan: Plan = field(repr=False, compare=False)


@dataclass(frozen=True)
class Tradeoff:
    """Fuel against time from minimum fuel to minimum time (the analogue of AIAA 75-1124
    Fig. 9 for the dynamic program's plans)."""

    points: tuple[TradeoffPoint, ...]

    @property
    def distinct(self) -> tuple[TradeoffPoint, ...]:
        """The points with distinct (fuel, time), in order of cost index (the first of each)."""
        out: list[TradeoffPoint] = []
        for p in self.points:
            if not out or (p.fuel_lb, p.time_min) != (out[-1].fuel_lb, out[-1].time_min):
                out.append(p)
        return tuple(out)

    def marginal_price(self) -> list[float]:
        """lb of fuel per minute saved between consecutive distinct plans (NaN where no time
        is saved)."""
        d = self.distinct
        out = []
        for a, b in zip(d, d[1:]):
            saved = a.time_min - b.time_min
            out.append((b.fuel_lb - a.fuel_lb) / saved if saved > 0 else math.nan)
        return out


def tradeoff(flight: Flight, points: int = 20, updates: Sequence[Update] = (),
             departure_weight: float | None = None) -> Tradeoff:
    """``points`` plans: CI = 0 (minimum fuel), CI_MINIMUM_TIME (minimum time) and between
    them cost indices spaced evenly in log from 2% to 20 times the minimum-fuel plan's mean
    fuel flow (lb/h), where the plans change."""
    if isinstance(points, bool) or not isinstance(points, int) or points < 2:
        raise FlightInputError(f"points: {points!r}; at least 2 (minimum fuel and minimum time)")
    first = plan_cost_index(flight, 0.0, updates, departure_weight)
    flow = first.fuel / (first.time_min / 60.0)
    middle = list(flow * np.geomspace(0.02, 20.0, points - 2)) if points > 2 else []
    plans = [first] + [plan_cost_index(flight, ci, updates, departure_weight) for ci in middle] \
        + [plan_cost_index(flight, CI_MINIMUM_TIME, updates, departure_weight)]
    return Tradeoff(tuple(TradeoffPoint(p.cost_index, p.fuel, p.time_min, p) for p in plans))
