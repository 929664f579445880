"""The energy-state optimum of Erzberger, Barman and McLean (AIAA Paper 75-1124, 1975):
an independent check on the dynamic program (issue 10).

The core (fortran/energy_state.f90) solves eqs. (9)-(24) for the aircraft model of CR-3533:
calm air, the standard atmosphere, at most a climb, a cruise at E_max and a descent, the
controls chosen pointwise in the energy E = h + V^2/2g. This module turns a flight into its
inputs (the end points, the range to the last waypoint, the landing weight, the ceiling) and
presents the result. The weight is held fixed in each segment, as the method's mass is; by
default the climb, cruise and descent each fly at the weight half-way through them (the landing
weight plus the fuel still to burn, FIDELITY F-87).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import _wrapped
from .aircraft import Aircraft
from .errors import FlightInputError, check_status

__all__ = ["EnergyState", "solve", "solve_flight", "sigma_to_cost_index", "cost_index_to_sigma",
           "SIGMA_FUEL_UNIT_LB_PER_H", "replay_fuel", "flight_has_wind", "path_points"]

_api = _wrapped.Fuelplan_Api

#: The unit of W_F in eq. (4), J = integral [sigma W_F + (1 - sigma)] dt: one tonne an hour,
#: the paper's Symbols list, in lb/h (FIDELITY F-80). CI (lb/h) = U (1 - sigma)/sigma.
SIGMA_FUEL_UNIT_LB_PER_H = 1000.0 / 0.45359237


def _text(x) -> str:
    return (x.decode("ascii", "replace") if isinstance(x, bytes) else str(x)).strip()


def _names(kind: int) -> tuple[str, ...]:
    return tuple(_text(_api.energy_state_name(kind, i)) for i in range(1, _api.energy_state_size(kind) + 1))


SUMMARY_NAMES = _names(1)
COLUMN_NAMES = _names(2)
INPUT_NAMES = _names(3)


def sigma_to_cost_index(sigma: float) -> float:
    """Eq. (4)'s sigma as a cost index in lb of fuel per hour: U (1 - sigma)/sigma; sigma = 0
    (minimum time) is an infinite cost index."""
    if not (isinstance(sigma, (int, float)) and 0.0 <= sigma <= 1.0):
        raise FlightInputError(f"sigma: {sigma!r} must be a number from 0 to 1")
    return math.inf if sigma == 0.0 else SIGMA_FUEL_UNIT_LB_PER_H * (1.0 - sigma) / sigma


def cost_index_to_sigma(cost_index: float) -> float:
    """The inverse of :func:`sigma_to_cost_index`."""
    return 0.0 if math.isinf(cost_index) else SIGMA_FUEL_UNIT_LB_PER_H / (SIGMA_FUEL_UNIT_LB_PER_H + cost_index)


def _weights(cost_index: float) -> tuple[float, float]:
    """(c_fuel, c_time) of P = c_fuel W_F + c_time, lb/s: (1, CI/3600), or (0, 1) for CI = inf."""
    if math.isinf(cost_index):
        return 0.0, 1.0
    return 1.0, cost_index / 3600.0


@dataclass(frozen=True)
class EnergyState:
    """An energy-state optimum. Units: lb, minutes, ft, kt, nmi; schedules by column name."""

    fuel_lb: float
    time_min: float
    e_max_ft: float
    cruise_altitude_ft: float
    cruise_tas_kt: float
    climb_nmi: float
    cruise_nmi: float
    descent_nmi: float
    cost_index: float           #: lb/h (inf: minimum time)
    weight_lb: tuple            #: the fixed weights of the climb, cruise and descent
    summary: dict = field(repr=False)
    climb: dict = field(repr=False)    #: column name -> array, in flight order
    descent: dict = field(repr=False)  #: column name -> array, from E_max down

    @property
    def sigma(self) -> float:
        return cost_index_to_sigma(self.cost_index)


def solve(aircraft: Aircraft, *, departure_altitude: float, departure_velocity: float,
          arrival_altitude: float, arrival_velocity: float, range_nmi: float, weight,
          ceiling: float, lowest_altitude: float | None = None, cost_index: float = 0.0,
          gradient_cap: float = 0.0, nodes: int = 201) -> EnergyState:
    """The energy-state optimum at a fixed weight (lb; one number, or the climb's, the
    cruise's and the descent's). cost_index in lb/h (math.inf for
    minimum time); gradient_cap the largest climb energy gradient dE/dx (0: none);
    lowest_altitude defaults to the lower end altitude (the dynamic program's lowest node)."""
    if not (cost_index >= 0.0):
        raise FlightInputError(f"cost_index: {cost_index!r} lb/h must not be negative")
    if nodes < 3:
        raise FlightInputError("nodes: at least 3 energies a segment")
    low = min(departure_altitude, arrival_altitude) if lowest_altitude is None else lowest_altitude
    c_fuel, c_time = _weights(cost_index)
    weights = np.array([weight] * 3 if np.ndim(weight) == 0 else weight, dtype=np.float64)
    if weights.shape != (3,):
        raise FlightInputError("weight: one weight, or three (climb, cruise, descent), lb")
    inputs = {"weight_climb": weights[0], "weight_cruise": weights[1], "weight_descent": weights[2],
              "lowest_altitude": low, "service_ceiling": ceiling, "departure.altitude": departure_altitude,
              "departure.velocity": departure_velocity, "arrival.altitude": arrival_altitude,
              "arrival.velocity": arrival_velocity, "range": range_nmi, "fuel_weight": c_fuel,
              "time_weight": c_time, "climb_energy_gradient": gradient_cap}
    opt = np.array([float(inputs[name]) for name in INPUT_NAMES], dtype=np.float64)
    s = np.zeros(len(SUMMARY_NAMES))
    up = np.zeros((len(COLUMN_NAMES), nodes), order="F")
    dn = np.zeros((len(COLUMN_NAMES), nodes), order="F")
    status, message = _api.energy_state(aircraft.engine_code, aircraft.ac, opt, s, up, dn)
    check_status(status, message)
    summary = dict(zip(SUMMARY_NAMES, (float(x) for x in s)))

    def cols(a):
        out = {}
        for i, name in enumerate(COLUMN_NAMES):
            col = np.array(a[i])
            col.setflags(write=False)
            out[name] = col
        return out

    return EnergyState(fuel_lb=summary["fuel_lb"], time_min=summary["time_s"] / 60.0,
                       e_max_ft=summary["e_max_ft"], cruise_altitude_ft=summary["cruise_alt_ft"],
                       cruise_tas_kt=summary["cruise_tas_kt"], climb_nmi=summary["climb_nmi"],
                       cruise_nmi=summary["cruise_nmi"], descent_nmi=summary["descent_nmi"],
                       cost_index=float(cost_index), weight_lb=tuple(float(x) for x in weights), summary=summary,
                       climb=cols(up), descent=cols(dn))


def flight_has_wind(flight) -> bool:
    """True when any waypoint's weather has a wind (the energy state ignores it)."""
    return any(w.wind_speed != 0.0 for wp in flight.waypoints for w in wp.weather)


def solve_flight(flight, *, cost_index: float = 0.0, weight: float | None = None,
                 gradient_cap: float = 0.0, nodes: int = 201) -> EnergyState:
    """The energy-state optimum of a flight's end points, range (the last waypoint's
    distance), ceiling and aircraft, in calm air and the standard atmosphere (its winds and
    temperatures are not used). weight None: each segment at its mean weight, the landing
    weight plus the descent's fuel (and the cruise's) plus half its own, by fixed-point
    iteration (FIDELITY F-87)."""
    kw = dict(departure_altitude=flight.departure_altitude, departure_velocity=flight.departure_velocity,
              arrival_altitude=flight.arrival_altitude, arrival_velocity=flight.arrival_velocity,
              range_nmi=flight.waypoints[-1].distance, ceiling=flight.service_ceiling,
              cost_index=cost_index, gradient_cap=gradient_cap, nodes=nodes)
    if weight is not None:
        return solve(flight.aircraft, weight=weight, **kw)
    land = flight.landing_weight
    w = (land, land, land)
    result = solve(flight.aircraft, weight=w, **kw)
    for _ in range(4):
        s = result.summary
        dn, cr, up = s["descent_fuel_lb"], s["cruise_fuel_lb"], s["climb_fuel_lb"]
        w_next = (land + dn + cr + 0.5 * up, land + dn + 0.5 * cr, land + 0.5 * dn)
        if max(abs(a - b) for a, b in zip(w, w_next)) < 0.5:
            break
        w = w_next
        result = solve(flight.aircraft, weight=w, **kw)
    return result


def path_points(result: EnergyState, departure: tuple[float, float], arrival: tuple[float, float]):
    """The optimum as a path of (distance nmi, altitude ft, TAS kt): the departure point, the
    climb schedule, the cruise, the descent schedule, the arrival point (the changes of speed
    at constant energy at the ends and at E_max take no distance)."""
    x = [0.0]
    h = [departure[0]]
    v = [departure[1]]
    c = result.climb
    x += list(c["distance_nmi"])
    h += list(c["altitude_ft"])
    v += list(c["tas_kt"])
    x0 = result.climb_nmi + result.cruise_nmi
    d = result.descent
    if result.cruise_nmi > 0:
        # the cruise at E_max (the controls may jump there at constant energy, eq. (24)'s case (2))
        # in pieces of 2 nmi at most, so that the replay's end weights follow the burn
        pieces = max(1, int(math.ceil(result.cruise_nmi / 2.0)))
        x += list(np.linspace(result.climb_nmi, x0, pieces + 1))
        h += [result.cruise_altitude_ft] * (pieces + 1)
        v += [result.cruise_tas_kt] * (pieces + 1)
    x += list(x0 + d["distance_nmi"])
    h += list(d["altitude_ft"])
    v += list(d["tas_kt"])
    x.append(x[-1])
    h.append(arrival[0])
    v.append(arrival[1])
    return np.array(x), np.array(h), np.array(v)


def replay_fuel(result: EnergyState, flight, *, landing_weight: float | None = None) -> float:
    """The optimum's path burned through the core's own segment burn (Figure 2-1/A-5 by the
    engine form, fuel.segment_burn), calm air, the standard day's density (A-14 at the step-5
    lapse temperature), each segment at the weight at its end (the landing weight plus the
    fuel of the continuation, F-18), no less than idle flow (F-14). Fuel in lb."""
    from .fuel import FPS_PER_KT, density_from_temperature, idle_fuel_flow, segment_burn

    x, h, v = path_points(result, (flight.departure_altitude, flight.departure_velocity),
                          (flight.arrival_altitude, flight.arrival_velocity))
    ft_per_nmi = 6076.1155
    keep = np.ones(len(x), bool)
    keep[1:] = (np.diff(x) > 0) | (np.abs(np.diff(h)) > 1e-6) | (np.abs(np.diff(v)) > 1e-6)
    x, h, v = x[keep], h[keep], v[keep]
    temp = 59.0 - 0.003566 * np.minimum(h, 36089.0)
    rho = np.asarray(density_from_temperature(temp, h))
    rho_bar = 0.5 * (rho[:-1] + rho[1:])
    dist = np.diff(x) * ft_per_nmi
    slant = np.hypot(dist, np.diff(h))
    t = slant / (0.5 * (v[:-1] + v[1:]) * FPS_PER_KT)
    idle = idle_fuel_flow(flight.aircraft)
    w = flight.landing_weight if landing_weight is None else landing_weight
    total = 0.0
    for k in range(len(t) - 1, -1, -1):   # backwards from the arrival: W at the segment's end
        b = float(segment_burn(flight.aircraft, h[k], h[k + 1], v[k], v[k + 1], t[k], w + total, rho_bar[k]))
        total += max(b, idle * t[k])
    return total
