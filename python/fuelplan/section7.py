"""Section 7 of NASA CR-3533: the restricted-move technique for the programmable calculator.

The report's second planner (Section 7.2-7.3, Figure 7-2, Appendix E.2-E.3), which it says
was never programmed: altitude and velocity are tied to distance by "ridge" functions of a
potential-energy index I_p and a kinetic-energy index I_k, the plane (I_k, I_p) is 10 x 10
with the distance index I_d = I_k + I_p - 1 on its anti-diagonals, and each node is reached
by one of two moves only: 180 fuel-burn calculations instead of Section 4's 160,200.

Everything is computed in the Fortran core (fortran/ridge.f90, route_weather.f90,
restricted_move.f90): the constant fit of E.3.2 (:func:`fit_ridge`), the nodes, the dynamic
program and the path's burns (:func:`plan_restricted_move`). This module prepares the inputs,
checks their shape and presents the results; :func:`compare_methods` sets the two planners
side by side. The readings of the report it rests on are in docs/section7.md (S7-nn).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np

from . import _wrapped
from ._data import data_path
from .aircraft import Aircraft
from .errors import AircraftError, FlightInputError, InfeasibleFlightError, check_status
from .flight import Flight, Plan, Update, _options, plan

__all__ = ["RIDGE_NAMES", "HANDBOOK_TABLE", "RidgeFit", "RestrictedPlan", "Comparison",
           "read_handbook", "fit_ridge", "ridge_array", "plan_restricted_move", "fly_profile",
           "compare_methods", "format_restricted", "format_comparison", "plot_profiles",
           "ridge_toml", "move_count"]

_api = _wrapped.Fuelplan_Api

#: The names of the core's ridge-constant array RC (fortran/ridge.f90): C1..C16 at their
#: report numbers (C8, C9 unused, as in the report), the base speed VB, the reference trip
#: distance (nmi) and the reference plane size.
RIDGE_NAMES = tuple(f"C{i}" for i in range(1, 17)) + ("VB", "TRIP_DISTANCE", "PLANE")
_UNUSED = ("C8", "C9")

#: E.3.1, the King Air 200 handbook table of a 300 nmi trip.
HANDBOOK_TABLE = data_path("handbook", "king_air_200_300nmi.csv")


def move_count(nk: int, np_: int) -> int:
    """The moves of an nk x np restricted-move plane: nk (np - 1) + np (nk - 1), 2 n (n - 1)
    for a square plane (180 for 10 x 10). The core counts them too (RestrictedPlan.moves)."""
    return nk * (np_ - 1) + np_ * (nk - 1)


# ----------------------------------------------------------------------------- the fit (E.3.2)

def read_handbook(path: str | Path = HANDBOOK_TABLE) -> dict[str, np.ndarray]:
    """The columns of a handbook table CSV (distance_nmi, altitude_ft, velocity_kt[, i_d]),
    comment lines starting with '#'."""
    path = Path(path)
    try:
        lines = [ln for ln in path.read_text().splitlines() if ln.strip() and not ln.startswith("#")]
    except FileNotFoundError:
        raise FlightInputError(f"handbook table: no file {path}") from None
    header = [h.strip() for h in lines[0].split(",")]
    for key in ("distance_nmi", "altitude_ft", "velocity_kt"):
        if key not in header:
            raise FlightInputError(f"handbook table: {path} has no column {key!r}")
    try:
        rows = [[float(x) for x in ln.split(",")] for ln in lines[1:]]
    except ValueError as exc:
        raise FlightInputError(f"handbook table: {path}: {exc}") from None
    cols = {name: np.array([r[i] for r in rows], dtype=np.float64) for i, name in enumerate(header)}
    return cols


@dataclass(frozen=True)
class RidgeFit:
    """The constants of E.3.2 fitted to a handbook table, and how well they fit it."""

    constants: dict[str, float]   #: under RIDGE_NAMES (C8, C9 left out)
    distance: np.ndarray          #: the table's distances, nmi
    i_d: np.ndarray               #: I_d = K_t d_g of each row, K_t = points / trip
    altitude: np.ndarray          #: the table's altitudes, ft
    velocity: np.ndarray          #: the table's velocities, kt
    altitude_fit: np.ndarray      #: the fitted ridge at each row (I_p = C3), ft
    velocity_fit: np.ndarray      #: the fitted ridge at each row (I_k = C12), kt
    altitude_rms: float
    velocity_rms: float

    @property
    def altitude_residual(self) -> np.ndarray:
        """fit - table, ft."""
        return self.altitude_fit - self.altitude

    @property
    def velocity_residual(self) -> np.ndarray:
        """fit - table, kt."""
        return self.velocity_fit - self.velocity

    def format(self) -> str:
        c = self.constants
        lines = ["Ridge constants (NASA CR-3533 Section 7.2, Appendix E.3.2), fitted by least squares",
                 f"  h = {c['C1']:.6g} exp(-{c['C2']:.6g} (I_p - {c['C3']:.6g})^2) "
                 f"[1 - exp(-{c['C5']:.6g} I_d) - exp(-{c['C6']:.6g} |I_d - {c['C4']:.6g}|^{c['C7']:.6g})]",
                 f"  V = {c['VB']:.6g} + ({c['C10']:.6g} - {c['VB']:.6g}) exp(-{c['C11']:.6g} (I_k - {c['C12']:.6g})^2) "
                 f"[1 - exp(-{c['C14']:.6g} I_d) - exp(-{c['C15']:.6g} |I_d - {c['C13']:.6g}|^{c['C16']:.6g})]",
                 f"  I_d = K_t d_g, K_t = {c['C4'] / c['TRIP_DISTANCE']:.6g} /nmi (trip {c['TRIP_DISTANCE']:g} nmi, "
                 f"{c['C4']:g} points, plane {c['PLANE']:g} x {c['PLANE']:g})",
                 "",
                 "   d(nmi)     I_d   h table     h fit   resid.   V table   V fit  resid."]
        for k in range(len(self.distance)):
            lines.append(f"  {self.distance[k]:7.2f} {self.i_d[k]:7.3f} {self.altitude[k]:9.0f} "
                         f"{self.altitude_fit[k]:9.0f} {self.altitude_residual[k]:8.0f} "
                         f"{self.velocity[k]:9.1f} {self.velocity_fit[k]:7.1f} {self.velocity_residual[k]:7.1f}")
        lines += ["", f"  rms residual: altitude {self.altitude_rms:.1f} ft, velocity {self.velocity_rms:.2f} kt; "
                  f"largest: {np.max(np.abs(self.altitude_residual)):.1f} ft, "
                  f"{np.max(np.abs(self.velocity_residual)):.2f} kt"]
        return "\n".join(lines) + "\n"


def fit_ridge(table: str | Path = HANDBOOK_TABLE, trip_distance: float | None = None,
              points: int = 19, plane: int = 10) -> RidgeFit:
    """E.3.2: fit the ridge constants to a handbook climb/cruise/descent table (the core does
    the fit). ``trip_distance`` defaults to the table's last distance; ``points`` is the number
    of I_d points (19), ``plane`` the size of the (I_k, I_p) plane (10)."""
    cols = read_handbook(table)
    dist, alt, vel = cols["distance_nmi"], cols["altitude_ft"], cols["velocity_kt"]
    trip = float(dist[-1]) if trip_distance is None else float(trip_distance)
    n = len(dist)
    rc = np.zeros(len(RIDGE_NAMES))
    i_d, h_fit, v_fit = np.zeros(n), np.zeros(n), np.zeros(n)
    h_rms, v_rms, status, message = _api.ridge_constants_fit(trip, int(points), int(plane), dist, alt, vel,
                                                            rc, i_d, h_fit, v_fit)
    check_status(status, message)
    constants = {name: float(x) for name, x in zip(RIDGE_NAMES, rc) if name not in _UNUSED}
    return RidgeFit(constants, dist, i_d, alt, vel, h_fit, v_fit, float(h_rms), float(v_rms))


def ridge_toml(fit: RidgeFit, source: str = "") -> str:
    """The ``[ridge]`` table of an aircraft file for a fit."""
    lines = ["[ridge]"]
    if source:
        lines.append(f'source = "{source}"')
    for name, value in fit.constants.items():
        lines.append(f"{name} = {value:.8g}")
    return "\n".join(lines) + "\n"


def ridge_array(aircraft: Aircraft) -> np.ndarray:
    """The aircraft's ``[ridge]`` constants as the core's array."""
    ridge = aircraft.ridge
    if not ridge:
        raise AircraftError(f"ridge: {aircraft.name} has no [ridge] constants (fit them with "
                            "`fuelplan fit-ridge TABLE.csv` and add the table to the aircraft file)")
    rc = np.zeros(len(RIDGE_NAMES))
    for idx, name in enumerate(RIDGE_NAMES):
        if name in _UNUSED:
            continue
        value = ridge.get(name)
        if value is None:
            raise AircraftError(f"ridge.{name}: missing ridge constant for {aircraft.name}")
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise AircraftError(f"ridge.{name}: {value!r} is not a number")
        rc[idx] = float(value)
    unknown = sorted(set(ridge) - set(RIDGE_NAMES) - {"source"})
    if unknown:
        raise AircraftError(f"ridge.{unknown[0]}: unknown ridge constant")
    return rc


# ------------------------------------------------------------------- the planner (Section 7.3)

@dataclass(frozen=True)
class RestrictedPlan:
    """The result of :func:`plan_restricted_move`; indices are numbered from 1 as the report's
    I_k, I_p, I_d are. Arrays over the plane are indexed [I_k - 1, I_p - 1]."""

    flight: Flight
    constrained: bool
    node_altitude: np.ndarray    #: h(I_k, I_p), density altitude ft
    node_velocity: np.ndarray    #: V(I_k, I_p), TAS kt
    distance_nodes: np.ndarray   #: distance of each diagonal I_d = 1..q, nmi
    W: np.ndarray                #: weight needed at each node, lb; above 90,000 where unreachable
    MOVE: np.ndarray             #: 1 the I_k move, 2 the I_p move, 0 none
    k_index: np.ndarray          #: I_k along the optimum path
    p_index: np.ndarray          #: I_p along the optimum path
    density_altitude: np.ndarray
    pressure_altitude: np.ndarray
    tas: np.ndarray
    segment_burn: np.ndarray     #: forward from W(1,1) (E.1.3 item 11)
    segment_time: np.ndarray     #: s
    weight: np.ndarray           #: forward weight at each diagonal
    ridge: dict                  #: the constants used, scaled to the trip and the plane
    moves: int                   #: the plane's moves, nk (np - 1) + np (nk - 1)
    burn_evaluations: int        #: fuel-burn calculations made
    mtow_exceeded: bool

    method = "restricted-move"

    @property
    def departure_weight(self) -> float:
        return float(self.W[0, 0])

    @property
    def arrival_weight(self) -> float:
        return float(self.W[-1, -1])

    @property
    def fuel(self) -> float:
        """W(1,1) less the landing weight: the dynamic program's fuel, lb."""
        return self.departure_weight - self.arrival_weight

    @property
    def time(self) -> float:
        return float(np.sum(self.segment_time))


def _flight_arrays(flight: Flight):
    f64 = np.float64
    wps = flight.waypoints
    wx = [w for wp in wps for w in wp.weather]
    return (np.array([w.distance for w in wps], dtype=f64), np.array([w.heading for w in wps], dtype=f64),
            np.array([w.variation for w in wps], dtype=f64),
            np.array([len(w.weather) for w in wps], dtype=np.int32),
            np.array([x.altitude for x in wx], dtype=f64), np.array([x.wind_direction for x in wx], dtype=f64),
            np.array([x.wind_speed for x in wx], dtype=f64), np.array([x.temperature for x in wx], dtype=f64))


def plan_restricted_move(flight: Flight, plane: tuple[int, int] = (10, 10), constrained: bool = False,
                         ridge: np.ndarray | None = None) -> RestrictedPlan:
    """Plan ``flight`` with the restricted-move technique of Section 7 on an nk x np plane.

    ``constrained`` applies Section 4.3's constraints (maximum fuel flow, smoothness, the
    flight's climb gradient); ``ridge`` overrides the aircraft's ``[ridge]`` constants (the
    core's array, :data:`RIDGE_NAMES` order). The flight's node counts are not used."""
    try:
        nk, np_ = (int(x) for x in plane)
    except (TypeError, ValueError):
        raise FlightInputError(f"plane: {plane!r} is not a pair of node counts") from None
    if nk < 2 or np_ < 2:
        raise FlightInputError(f"plane: {nk} x {np_}; each side needs 2 nodes at least")
    rc = ridge_array(flight.aircraft) if ridge is None else np.asarray(ridge, dtype=np.float64)
    q = nk + np_ - 1
    f64 = np.float64
    node_h = np.zeros((nk, np_), dtype=f64, order="F")
    node_v = np.zeros((nk, np_), dtype=f64, order="F")
    W = np.zeros((nk, np_), dtype=f64, order="F")
    MOVE = np.zeros((nk, np_), dtype=np.int32, order="F")
    dist = np.zeros(q, dtype=f64)
    kpath = np.zeros(q, dtype=np.int32)
    ppath = np.zeros(q, dtype=np.int32)
    path = [np.zeros(q, dtype=f64) for _ in range(4)]  # h, v, hp, weight
    seg = [np.zeros(q - 1, dtype=f64) for _ in range(2)]  # burn, time
    rt = np.zeros(len(RIDGE_NAMES), dtype=f64)
    moves, evals, mtow, status, message = _api.restricted_move_plan(
        flight.aircraft.engine_code, flight.aircraft.ac, rc, _options(flight, constrained=int(bool(constrained))),
        *_flight_arrays(flight), node_h, node_v, dist, W, MOVE, kpath, ppath, path[0], path[1], path[2],
        seg[0], seg[1], path[3], rt)
    check_status(status, message)
    used = {name: float(x) for name, x in zip(RIDGE_NAMES, rt) if name not in _UNUSED}
    return RestrictedPlan(flight, bool(constrained), node_h, node_v, dist, W, MOVE, kpath, ppath,
                          path[0], path[2], path[1], seg[0], seg[1], path[3], used, int(moves),
                          int(evals), bool(mtow))


def fly_profile(flight: Flight, distance: Sequence[float], altitude: Sequence[float],
                velocity: Sequence[float], section4: Plan | None = None) -> Plan:
    """A given profile (e.g. a handbook table) flown through the same fuel model and weather:
    the profile, linear in distance between its points, is taken at the Section 4 distance
    nodes and flown as a Section 5 update of every node after the departure, forward from the
    Section 4 plan's W(1,1,1). Returns the plan; its ``updated`` holds the profile's burns."""
    section4 = plan(flight) if section4 is None else section4
    d = np.asarray(distance, dtype=np.float64)
    h = np.interp(section4.distance_nodes, d, np.asarray(altitude, dtype=np.float64))
    v = np.interp(section4.distance_nodes, d, np.asarray(velocity, dtype=np.float64))
    updates = [Update(node=k + 1, altitude=float(h[k]), velocity=float(v[k]))
               for k in range(1, len(section4.distance_nodes))]
    return plan(flight, updates=updates)


# ----------------------------------------------------------------------------- presentation

def format_restricted(result: RestrictedPlan) -> str:
    """The restricted-move plan in the manner of E.1.3 items 8 to 11."""
    f = result.flight
    nk, np_ = result.W.shape
    lines = [f"FLIGHT TITLE {f.title}",
             f"RESTRICTED-MOVE PLAN (NASA CR-3533 SECTION 7), PLANE {nk} X {np_}, "
             + ("WITH" if result.constrained else "WITHOUT") + " THE CONSTRAINTS OF SECTION 4.3",
             f"MODE {f.mode}  AIRCRAFT {f.aircraft.name}",
             "", f"ARRIVAL WEIGHT={result.arrival_weight:12.4f}",
             f"DEPARTURE WEIGHT={result.departure_weight:12.4f}"]
    if result.mtow_exceeded:
        lines.append(f"WARNING: DEPARTURE WEIGHT EXCEEDS MAXIMUM TAKEOFF WEIGHT ({f.aircraft['MTOW']:.0f})")
    lines += ["", "OPTIMUM PATH PROFILE", "", " I_D  I_K  I_P     DIS.       ALT.  V(KTAS)"]
    for k in range(len(result.distance_nodes)):
        lines.append(f"{k + 1:4d} {result.k_index[k]:4d} {result.p_index[k]:4d} {result.distance_nodes[k]:8.2f} "
                     f"{result.pressure_altitude[k]:10.2f} {result.tas[k]:8.2f}")
    lines += ["", "OPTIMUM PATH FUEL BURN", "", "    D1      D2      V1      V2        H1        H2        B"]
    d, v, hp, b = result.distance_nodes, result.tas, result.pressure_altitude, result.segment_burn
    for k in range(len(b)):
        lines.append(f"{d[k]:7.2f} {d[k + 1]:7.2f} {v[k]:7.2f} {v[k + 1]:7.2f} {hp[k]:9.2f} {hp[k + 1]:9.2f} {b[k]:8.2f}")
    lines += ["", f"FUEL {result.fuel:.2f} LB  TIME {result.time / 60.0:.1f} MIN",
              f"MOVES IN THE PLANE {result.moves}  FUEL-BURN EVALUATIONS {result.burn_evaluations}"]
    return "\n".join(lines) + "\n"


def restricted_json(result: RestrictedPlan) -> dict:
    return {"method": "restricted-move", "constrained": result.constrained,
            "plane": list(result.W.shape), "departure_weight": result.departure_weight,
            "arrival_weight": result.arrival_weight, "fuel": result.fuel, "time": result.time,
            "moves": result.moves, "burn_evaluations": result.burn_evaluations,
            "mtow_exceeded": result.mtow_exceeded, "ridge": result.ridge,
            "path": [{"i_d": k + 1, "i_k": int(result.k_index[k]), "i_p": int(result.p_index[k]),
                      "distance": float(result.distance_nodes[k]),
                      "density_altitude": float(result.density_altitude[k]),
                      "pressure_altitude": float(result.pressure_altitude[k]),
                      "tas": float(result.tas[k]), "weight": float(result.weight[k])}
                     for k in range(len(result.distance_nodes))],
            "segment_burn": result.segment_burn.tolist(), "segment_time": result.segment_time.tolist()}


def restricted_csv(result: RestrictedPlan) -> str:
    rows = ["i_d,i_k,i_p,distance_nmi,density_altitude_ft,pressure_altitude_ft,tas_kt,weight_lb,burn_to_next_lb"]
    for k in range(len(result.distance_nodes)):
        burn = f"{result.segment_burn[k]:.6f}" if k < len(result.segment_burn) else ""
        rows.append(f"{k + 1},{result.k_index[k]},{result.p_index[k]},{result.distance_nodes[k]:.6f},"
                    f"{result.density_altitude[k]:.4f},{result.pressure_altitude[k]:.4f},{result.tas[k]:.4f},"
                    f"{result.weight[k]:.6f},{burn}")
    return "\n".join(rows) + "\n"


@dataclass
class _Row:
    name: str
    fuel: float | None = None           #: the DP's fuel, departure weight - landing weight
    forward: float | None = None        #: sum of the forward burns (E.1.3 item 11)
    time: float | None = None
    evaluations: int | None = None
    structure: str = ""
    distance: np.ndarray | None = None
    altitude: np.ndarray | None = None  #: density altitude
    tas: np.ndarray | None = None
    note: str = ""


@dataclass
class Comparison:
    """Both planners (and, optionally, a given profile) on one flight."""

    flight: Flight
    rows: list = dataclasses.field(default_factory=list)

    def row(self, name: str) -> _Row:
        return next(r for r in self.rows if r.name == name)

    def format(self) -> str:
        f = self.flight
        base = next((r for r in self.rows if r.fuel is not None), None)
        lines = [f"COMPARISON OF THE PLANNERS: {f.title} ({f.waypoints[-1].distance:g} nmi, "
                 f"{f.aircraft.name}, landing weight {f.landing_weight:g} lb, mode {f.mode})", "",
                 f"{'planner':<44} {'fuel lb':>9} {'fwd lb':>9} {'vs S4':>7} {'time min':>9} {'burns':>8}  plane/matrix"]
        for r in self.rows:
            if r.fuel is None and r.forward is None:
                lines.append(f"{r.name:<44} {'-':>9} {'-':>9} {'-':>7} {'-':>9} "
                             f"{(r.evaluations if r.evaluations is not None else '-'):>8}  {r.structure}")
                continue
            # like with like: the DP's fuel against the first row's, a flown profile's forward
            # burns against the first row's forward burns
            ratio = r.fuel / base.fuel if r.fuel is not None else r.forward / base.forward
            rel = f"{100.0 * (ratio - 1.0):+6.1f}%" if base is not None else ""
            fuel = f"{r.fuel:9.2f}" if r.fuel is not None else f"{'-':>9}"
            lines.append(f"{r.name:<44} {fuel} {r.forward:9.2f} {rel:>7} {r.time / 60.0:9.1f} "
                         f"{(r.evaluations if r.evaluations is not None else '-'):>8}  {r.structure}")
        notes = [f"  {r.name}: {r.note}" for r in self.rows if r.note]
        lines += ["", "fuel: the dynamic program's, departure weight less landing weight; fwd: the sum of the",
                  "path's burns flown forward from that departure weight (E.1.3 item 11); vs S4: against",
                  "the first row (fuel against fuel, or fwd against fwd); burns: fuel-burn calculations made."]
        if notes:
            lines += [""] + notes
        for r in self.rows:
            if r.distance is None:
                continue
            lines += ["", f"{r.name}: distance nmi / density altitude ft / TAS kt"]
            lines.append("  " + " ".join(f"{x:7.1f}" for x in r.distance))
            lines.append("  " + " ".join(f"{x:7.0f}" for x in r.altitude))
            lines.append("  " + " ".join(f"{x:7.1f}" for x in r.tas))
        return "\n".join(lines) + "\n"

    def to_json(self) -> dict:
        def arr(x):
            return None if x is None else [float(v) for v in x]
        return {"flight": self.flight.title,
                "rows": [{"name": r.name, "fuel": r.fuel, "forward_fuel": r.forward, "time": r.time,
                          "burn_evaluations": r.evaluations, "structure": r.structure, "note": r.note,
                          "distance": arr(r.distance), "density_altitude": arr(r.altitude), "tas": arr(r.tas)}
                         for r in self.rows]}


def _section4_row(name: str, p: Plan) -> _Row:
    m, n, k = p.W.shape
    return _Row(name, p.departure_weight - p.arrival_weight, float(np.sum(p.segment_burn)),
                float(np.sum(p.segment_time)), p.burn_evaluations, f"{m} x {n} x {k}",
                p.distance_nodes, p.density_altitude, p.tas)


def compare_methods(flight: Flight, plane: tuple[int, int] = (10, 10),
                    profile: str | Path | None = None) -> Comparison:
    """Section 4 (as the flight gives it, and with as many distance nodes as the plane has
    diagonals when that differs) against the restricted-move planner without and with
    Section 4.3's constraints; with ``profile`` (a handbook table CSV) that profile flown
    through the same fuel model from the Section 4 departure weight (:func:`fly_profile`)."""
    cmp = Comparison(flight)
    s4 = plan(flight)
    cmp.rows.append(_section4_row("Section 4", s4))
    q = plane[0] + plane[1] - 1
    s4q = None
    if flight.distance_nodes != q:
        s4q = plan(dataclasses.replace(flight, distance_nodes=q))
        cmp.rows.append(_section4_row(f"Section 4, P = {q}", s4q))
    for constrained in (False, True):
        name = "restricted move, " + ("Section 4.3 constraints" if constrained else "no constraints")
        try:
            rm = plan_restricted_move(flight, plane, constrained=constrained)
        except InfeasibleFlightError as exc:
            cmp.rows.append(_Row(name, structure=f"{plane[0]} x {plane[1]}", note=f"infeasible: {exc}"))
            continue
        cmp.rows.append(_Row(name, rm.fuel, float(np.sum(rm.segment_burn)), rm.time, rm.burn_evaluations,
                             f"{plane[0]} x {plane[1]} ({rm.moves} moves)", rm.distance_nodes,
                             rm.density_altitude, rm.tas))
    if profile is not None:
        cols = read_handbook(profile)
        d = np.concatenate([[0.0], cols["distance_nmi"]])
        h = np.concatenate([[flight.departure_altitude], cols["altitude_ft"]])
        v = np.concatenate([[flight.departure_velocity], cols["velocity_kt"]])
        for base, label in ((s4, ""), (s4q, f", P = {q}")):
            if base is None:
                continue
            flown = fly_profile(flight, d, h, v, section4=base)
            up = flown.updated
            cmp.rows.append(_Row(f"handbook profile{label}", None, float(np.sum(up.segment_burn)),
                                 float(np.sum(up.segment_time)), None, "given",
                                 flown.distance_nodes, up.density_altitude, up.tas,
                                 note=f"{Path(profile).name} at the Section 4{label} distance nodes, "
                                 "linear between rows, flown forward from that plan's departure weight"))
    return cmp


def format_comparison(cmp: Comparison) -> str:
    return cmp.format()


def plot_profiles(cmp: Comparison, path: str | Path, profile: str | Path | None = None) -> None:
    """Altitude and speed against distance for every planner of a comparison, one picture
    (matplotlib, the optional ``plot`` dependency)."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:  # pragma: no cover
        raise FlightInputError("plot: matplotlib is not installed (pip install fuelplan[plot])") from None
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(9, 7.5), sharex=True)
    styles = ["-o", "--s", "-.^", ":v", "-x", "--+"]
    for r, style in zip((r for r in cmp.rows if r.distance is not None), styles):
        ax1.plot(r.distance, r.altitude, style, ms=4, label=r.name)
        ax2.plot(r.distance, r.tas, style, ms=4, label=r.name)
    if profile is not None:
        cols = read_handbook(profile)
        ax1.plot(cols["distance_nmi"], cols["altitude_ft"], "k*", ms=9, label="handbook table (E.3.1)")
        ax2.plot(cols["distance_nmi"], cols["velocity_kt"], "k*", ms=9, label="handbook table (E.3.1)")
    ax1.set_ylabel("density altitude, ft")
    ax2.set_ylabel("true airspeed, kt")
    ax2.set_xlabel("distance from departure, nmi")
    ax1.set_title(f"{cmp.flight.title}: Section 4 and Section 7 (restricted move) profiles")
    for ax in (ax1, ax2):
        ax.grid(True, alpha=0.3)
    ax1.legend(fontsize=8, loc="best")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


# ----------------------------------------------------------------------------- command line

def cli_plan(args, flight: Flight) -> int:
    """`fuelplan plan FLIGHT --method restricted-move`."""
    result = plan_restricted_move(flight)
    if getattr(args, "plot", None):
        cmp = Comparison(flight, [_Row("restricted move", result.fuel, float(np.sum(result.segment_burn)),
                                       result.time, result.burn_evaluations, "", result.distance_nodes,
                                       result.density_altitude, result.tas)])
        plot_profiles(cmp, args.plot)
    if getattr(args, "json", False):
        print(json.dumps(restricted_json(result), indent=1))
    elif getattr(args, "csv", False):
        print(restricted_csv(result), end="")
    else:
        print(format_restricted(result), end="")
    return 0


def _plane(text: str) -> tuple[int, int]:
    try:
        parts = [int(x) for x in text.lower().split("x")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not NKxNP, e.g. 10x10") from None
    if len(parts) == 1:
        parts *= 2
    if len(parts) != 2 or min(parts) < 2:
        raise argparse.ArgumentTypeError(f"{text!r}: a plane of NKxNP nodes, each 2 at least")
    return parts[0], parts[1]


def _cmd_compare(args) -> int:
    from .flightfile import load_flight

    flight = load_flight(args.flight)
    cmp = compare_methods(flight, args.plane, profile=args.profile)
    if args.plot:
        plot_profiles(cmp, args.plot, profile=args.profile)
    if args.json:
        print(json.dumps(cmp.to_json(), indent=1))
    else:
        print(cmp.format(), end="")
    return 0


def _cmd_fit(args) -> int:
    fit = fit_ridge(args.table, trip_distance=args.trip, points=args.points, plane=args.plane)
    if args.toml:
        print(ridge_toml(fit, source=f"fitted by `fuelplan fit-ridge` to {Path(args.table).name}"), end="")
    else:
        print(fit.format(), end="")
    return 0


def add_parsers(sub) -> None:
    """Register `compare-methods` and `fit-ridge` on the command line's subparsers."""
    p = sub.add_parser("compare-methods", help="Section 4 against Section 7's restricted-move planner",
                       description="Plan a flight file with the Section 4 dynamic program and with the "
                       "restricted-move technique of Section 7 (without and with Section 4.3's "
                       "constraints) and compare fuel, time, path and fuel-burn calculations.")
    p.add_argument("flight", help="the flight file, e.g. fixtures/flights/handbook_300nmi.toml")
    p.add_argument("--plane", type=_plane, default=(10, 10), metavar="NKxNP",
                   help="the restricted-move plane (default 10x10)")
    p.add_argument("--profile", metavar="CSV",
                   help="also fly this handbook table's profile through the fuel model")
    p.add_argument("--plot", metavar="FILE", help="draw both profiles on one picture (.png or .svg)")
    p.add_argument("--json", action="store_true", help="print the comparison as JSON")
    p.set_defaults(func=_cmd_compare)

    p = sub.add_parser("fit-ridge", help="fit the ridge constants of Appendix E.3.2 to a handbook table",
                       description="Least-squares fit of the Section 7 altitude and velocity ridge "
                       "constants to a pilot's handbook climb/cruise/descent table (E.3.1), with residuals.")
    p.add_argument("table", nargs="?", default=str(HANDBOOK_TABLE),
                   help="a CSV with distance_nmi, altitude_ft, velocity_kt (default: the E.3.1 table)")
    p.add_argument("--trip", type=float, default=None, help="trip distance, nmi (default: the last row)")
    p.add_argument("--points", type=int, default=19, help="number of I_d points (default 19)")
    p.add_argument("--plane", type=int, default=10, help="plane size I_k, I_p = 1..N (default 10)")
    p.add_argument("--toml", action="store_true", help="print the [ridge] table of an aircraft file")
    p.set_defaults(func=_cmd_fit)
