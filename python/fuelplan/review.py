"""The post-flight review of CR-3533 Table C-4: the plan against the actuals, leg by leg and in
total, and the plan the optimizer would have made for the conditions met (FIDELITY F-60:
"best" is the stored plan, "reflects encountered conditions" the re-plan, "trip fuel
efficiency" nmi/lb).

Legs (FIDELITY F-61) run between consecutive actual points, the departure (0 nmi, 0 min, 0 lb)
being the point before the first row unless that row is at 0 nmi. A leg's planned fuel and time
are the plan's cumulative burn and time at its two ends, interpolated linearly in distance
between the plan's distance nodes (exact where the points are the nodes). Totals run from the
first point to the last (the whole route when the actuals reach the arrival).

The re-plan (FIDELITY F-62) keeps the flight as planned (route, waypoints, nodes, aircraft
constants, mode) and replaces each waypoint's forecast by the weather observed: from every
actual point that carries altitude, temperature and wind, a weather line in density altitude
through the observation (the temperature with Section 4.3 step 5's lapse, -0.003566 deg F/ft;
the wind constant), carried to each waypoint's distance by linear interpolation between the
observations (the nearest beyond the first or last). No such point: no re-plan.
"""

from __future__ import annotations

import math
import sqlite3
from dataclasses import dataclass, field, replace

import numpy as np

from .errors import FlightInputError, InfeasibleFlightError
from .flight import Flight, Waypoint, Weather, plan
from .fuel import density_from_temperature, isa_density
from .logbook import Actual, flight_from_inputs, get_actuals, get_flight

__all__ = ["Leg", "Review", "review", "observed_flight", "density_altitude", "nmi_per_lb",
           "LAPSE_F_PER_FT"]

#: Section 4.3 step 5: the temperature lapse behind pressure altitude, deg F per ft.
LAPSE_F_PER_FT = -0.003566


def nmi_per_lb(distance_nmi: float, fuel_lb: float | None) -> float | None:
    """Fuel efficiency, nmi/lb; None where no fuel was burnt (or none is known)."""
    return None if fuel_lb is None or fuel_lb <= 0 else distance_nmi / fuel_lb


@dataclass(frozen=True)
class Leg:
    """One leg of the review, between two actual points (F-61)."""

    d1: float                 #: nmi from departure
    d2: float                 #: nmi from departure
    planned_fuel_lb: float
    actual_fuel_lb: float
    planned_time_min: float
    actual_time_min: float
    replanned_fuel_lb: float | None = None  #: None without a re-plan


@dataclass(frozen=True)
class Review:
    """The post-flight review of one logged flight (Table C-4). Totals run from the first
    point to the last; ``conditions_fuel_lb`` + ``flying_fuel_lb`` = actual - planned."""

    flight_id: int
    tail: str
    title: str
    legs: tuple[Leg, ...]
    planned_fuel_lb: float
    actual_fuel_lb: float
    planned_time_min: float
    actual_time_min: float
    distance_nmi: float
    replanned_fuel_lb: float | None  #: None when nothing was observed (or no path exists)
    observations: int                #: actual points carrying altitude, temperature and wind
    fuel_factor: float               #: the tail's correction the plan was made with (1: none)
    plan_nodes: dict = field(default_factory=dict, repr=False, compare=False)
    replan_nodes: dict | None = field(default=None, repr=False, compare=False)
    replan_error: str | None = None  #: why there is no re-plan although points were observed

    @property
    def conditions_fuel_lb(self) -> float | None:
        """Re-plan less plan: what the conditions met cost against the forecast, lb."""
        return None if self.replanned_fuel_lb is None else self.replanned_fuel_lb - self.planned_fuel_lb

    @property
    def flying_fuel_lb(self) -> float | None:
        """Actual less re-plan: the flying and the aircraft, lb."""
        return None if self.replanned_fuel_lb is None else self.actual_fuel_lb - self.replanned_fuel_lb


def _cumulative(d_nodes, burn_lb, time_s):
    d = np.asarray(d_nodes, dtype=float)
    fuel = np.concatenate([[0.0], np.cumsum(burn_lb)])
    tmin = np.concatenate([[0.0], np.cumsum(time_s) / 60.0])
    return d, fuel, tmin


def _stored(segments: list[dict]):
    """The stored plan's distance nodes, burns and times (plan_json's segments)."""
    return ([segments[0]["d1"]] + [s["d2"] for s in segments], [s["burn"] for s in segments],
            [s["time"] for s in segments], [segments[0]["h1"]] + [s["h2"] for s in segments])


def _points(actuals: list[Actual]) -> list[Actual]:
    if actuals and actuals[0].distance_nmi > 0.0:
        return [Actual(0.0, 0.0, 0.0)] + list(actuals)
    return list(actuals)


def density_altitude(altitude_ft, temperature_f):
    """Density altitude (ft) of a pressure altitude (ft) at a temperature (deg F): the ISA
    altitude of the core's density A-14/A-15 there, by bisection on the core's ISA density."""
    rho = np.atleast_1d(density_from_temperature(temperature_f, altitude_ft))
    lo = np.full(rho.shape, -20000.0)
    hi = np.full(rho.shape, 80000.0)
    for _ in range(60):  # 100,000 ft / 2^60: far below a foot
        mid = 0.5 * (lo + hi)
        above = np.atleast_1d(isa_density(mid)) < rho  # density falls with altitude
        hi = np.where(above, mid, hi)
        lo = np.where(above, lo, mid)
    return 0.5 * (lo + hi)


def observed_flight(flight: Flight, actuals: list[Actual]) -> tuple[Flight, int] | tuple[None, int]:
    """FIDELITY F-62: the flight with each waypoint's weather built from the observed points."""
    obs = [a for a in actuals if a.altitude_ft is not None and a.temperature_c is not None
           and a.wind_speed_kt is not None and a.wind_direction_deg is not None]
    if not obs:
        return None, 0
    d = np.array([a.distance_nmi for a in obs])
    t_f = np.array([a.temperature_c * 9.0 / 5.0 + 32.0 for a in obs])
    h_d = density_altitude(np.array([a.altitude_ft for a in obs]), t_f)
    rad = np.radians([a.wind_direction_deg for a in obs])
    speed = np.array([a.wind_speed_kt for a in obs])
    north, east = speed * np.cos(rad), speed * np.sin(rad)
    levels = (0.0, max(flight.service_ceiling, float(h_d.max())))
    order = np.argsort(d, kind="stable")
    d, t_f, h_d, north, east = d[order], t_f[order], h_d[order], north[order], east[order]
    waypoints = []
    for wp in flight.waypoints:
        n_w = float(np.interp(wp.distance, d, north))
        e_w = float(np.interp(wp.distance, d, east))
        spd = math.hypot(n_w, e_w)
        direction = math.degrees(math.atan2(e_w, n_w)) % 360.0 if spd > 0 else 0.0
        weather = tuple(
            Weather(altitude=z, wind_direction=direction, wind_speed=spd,
                    temperature=float(np.interp(wp.distance, d, t_f + LAPSE_F_PER_FT * (z - h_d))))
            for z in levels)
        waypoints.append(Waypoint(wp.distance, wp.heading, wp.variation, weather))
    return replace(flight, waypoints=tuple(waypoints)), len(obs)


def _plan_nodes(d, burn, time_s, hp) -> dict:
    d, fuel, tmin = _cumulative(d, burn, time_s)
    return {"distance_nmi": d.tolist(), "fuel_lb": fuel.tolist(), "time_min": tmin.tolist(),
            "pressure_altitude_ft": [float(x) for x in hp]}


def review(conn: sqlite3.Connection, flight_id: int, *, replan: bool = True) -> Review:
    """The review of a logged flight that has actuals (``replan=False``: without the re-plan)."""
    rec = get_flight(conn, flight_id)
    actuals = get_actuals(conn, flight_id)
    if not actuals:
        raise FlightInputError(f"flight_id: flight {flight_id} has no actuals (fuelplan log actual "
                               f"{flight_id} FILE.csv)")
    stored = _stored(rec["plan"]["segments"])
    pd_, pf, pt = _cumulative(*stored[:3])
    pts = _points(actuals)
    flight = flight_from_inputs(rec["inputs"])
    replanned, n_obs = None, 0
    rd = rf = None
    replan_nodes = None
    obs_flight, n_obs = observed_flight(flight, actuals) if replan else (None, 0)
    replan_error = None
    if obs_flight is not None:
        try:
            rp = plan(obs_flight)
        except InfeasibleFlightError as exc:  # e.g. a headwind observed beyond every airspeed
            replan_error = str(exc)
        else:
            again = (rp.distance_nodes, rp.segment_burn, rp.segment_time, rp.pressure_altitude)
            rd, rf, _ = _cumulative(*again[:3])
            replan_nodes = _plan_nodes(*again)
    legs = []
    for a, b in zip(pts[:-1], pts[1:]):
        rfuel = None
        if rf is not None:
            rfuel = float(np.interp(b.distance_nmi, rd, rf) - np.interp(a.distance_nmi, rd, rf))
        legs.append(Leg(a.distance_nmi, b.distance_nmi,
                        float(np.interp(b.distance_nmi, pd_, pf) - np.interp(a.distance_nmi, pd_, pf)),
                        b.fuel_used_lb - a.fuel_used_lb,
                        float(np.interp(b.distance_nmi, pd_, pt) - np.interp(a.distance_nmi, pd_, pt)),
                        b.time_min - a.time_min, rfuel))
    first, last = pts[0], pts[-1]
    if rf is not None:
        replanned = float(np.interp(last.distance_nmi, rd, rf) - np.interp(first.distance_nmi, rd, rf))
    return Review(
        flight_id=int(flight_id), tail=rec["tail"], title=rec["inputs"]["title"], legs=tuple(legs),
        planned_fuel_lb=float(np.interp(last.distance_nmi, pd_, pf) - np.interp(first.distance_nmi, pd_, pf)),
        actual_fuel_lb=last.fuel_used_lb - first.fuel_used_lb,
        planned_time_min=float(np.interp(last.distance_nmi, pd_, pt) - np.interp(first.distance_nmi, pd_, pt)),
        actual_time_min=last.time_min - first.time_min,
        distance_nmi=last.distance_nmi - first.distance_nmi,
        replanned_fuel_lb=replanned, observations=n_obs, fuel_factor=float(rec["fuel_factor"]),
        plan_nodes=_plan_nodes(*stored), replan_nodes=replan_nodes, replan_error=replan_error)

