"""Section 7 of NASA CR-3533: the restricted-move technique for the programmable calculator.

The report's second planner (Section 7.2-7.3, Figure 7-2, Appendix E.2-E.3), which it says
was never programmed: altitude and velocity are tied to distance by "ridge" functions of a
potential-energy index I_p and a kinetic-energy index I_k, the plane (I_k, I_p) is 10 x 10
with the distance index I_d = I_k + I_p - 1 on its anti-diagonals, and each node is reached
by one of two moves only: 180 fuel-burn calculations instead of Section 4's 160,200.

Everything is computed in the Fortran core (fortran/ridge.f90, route_weather.f90,
restricted_move.f90): the constant fit of E.3.2 (:func:`fit_ridge`), the nodes, the dynamic
program and the path's burns (:func:`plan_restricted_move`). This module prepares the inputs,
checks their shape and packs the results; :func:`compare_methods` sets the two planners
side by side. Their text is in report.py, JSON/CSV/TOML in export.py, pictures in plots.py,
the commands in cli.py. The readings of the report it rests on are in docs/section7.md (S7-nn).
"""

from __future__ import annotations

import dataclasses
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np

from . import _wrapped
from ._data import data_path
from .aircraft import Aircraft
from .errors import AircraftError, FlightInputError, InfeasibleFlightError, check_status
from .flight import (Flight, Plan, Update, _meaningful, _options, counts_of, counts_table, flight_tables, freeze_arrays,
                     path_columns, path_tables, plan, unreachable_as_nan)
from .validation import DISTANCE_MAX, HANDBOOK_ROW, Integer, Number, read_text, shorten, validate

__all__ = ["RIDGE_NAMES", "HANDBOOK_TABLE", "PLANE", "POINTS", "RidgeFit", "RestrictedPlan", "MethodComparison",
           "ComparisonRow", "read_handbook", "fit_ridge", "ridge_array", "ridge_missing", "plan_restricted_move",
           "fly_profile", "compare_methods", "move_count"]

_api = _wrapped.Fuelplan_Api

#: The names of the core's ridge-constant array RC (fortran/ridge.f90): C1..C16 at their
#: report numbers (C8, C9 unused, as in the report), the base speed VB, the reference trip
#: distance (nmi) and the reference plane size.
RIDGE_NAMES = tuple(f"C{i}" for i in range(1, 17)) + ("VB", "TRIP_DISTANCE", "PLANE")
_UNUSED = ("C8", "C9")

#: E.3.1, the King Air 200 handbook table of a 300 nmi trip.
HANDBOOK_TABLE = data_path("handbook", "king_air_200_300nmi.csv")


#: Section 7.2's plane, I_k and I_p = 1..10, and E.3.2's 19 points of I_d: the defaults of
#: every planner, fit and command.
PLANE = (10, 10)
POINTS = 19


def move_count(nk: int, np_: int) -> int:
    """The moves of an nk x np restricted-move plane: nk (np - 1) + np (nk - 1), 2 n (n - 1)
    for a square plane (180 for 10 x 10). The core counts them too (RestrictedPlan.moves)."""
    return nk * (np_ - 1) + np_ * (nk - 1)


# ----------------------------------------------------------------------------- the fit (E.3.2)

def read_handbook(path: str | Path = HANDBOOK_TABLE) -> dict[str, np.ndarray]:
    """The columns of a handbook table CSV (distance_nmi, altitude_ft, velocity_kt[, i_d]),
    comment lines starting with '#'. Every row is checked against
    :data:`fuelplan.validation.HANDBOOK_ROW` (numbers, the atmosphere's band, speeds
    positive, distances increasing); an empty, ragged or non-numeric table is refused with
    the row's line."""
    text, path = read_text(path, "handbook table")
    name = f"handbook table {shorten(str(path))}"
    rows = [(number, ln) for number, ln in enumerate(text.splitlines(), start=1)
            if ln.strip() and not ln.lstrip().startswith("#")]
    if not rows:
        raise FlightInputError(f"{name}: empty (a header distance_nmi, altitude_ft, velocity_kt and rows)")
    header = [h.strip() for h in rows[0][1].split(",")]
    for key in ("distance_nmi", "altitude_ft", "velocity_kt"):
        if key not in header:
            raise FlightInputError(f"{name}: has no column {key!r} (line {rows[0][0]})")
    if len(set(header)) != len(header):
        raise FlightInputError(f"{name}: a column appears twice (line {rows[0][0]})")
    unknown = [h for h in header if h not in HANDBOOK_ROW.fields]
    if unknown:
        raise FlightInputError(f"{name}: unknown column {shorten(unknown[0])} (line {rows[0][0]})")
    if len(rows) < 3:
        raise FlightInputError(f"{name}: {len(rows) - 1} rows; at least 2")
    if len(rows) > 100_000:
        raise FlightInputError(f"{name}: {len(rows) - 1} rows; at most 100000")
    table = []
    for number, ln in rows[1:]:
        cells = [c.strip() for c in ln.split(",")]
        if len(cells) != len(header):
            raise FlightInputError(f"{name}: line {number} has {len(cells)} columns, the header {len(header)}")
        row = {}
        for key, cell in zip(header, cells):
            try:
                row[key] = float(cell)
            except ValueError:
                raise FlightInputError(f"{key}: {shorten(cell)} is not a number ({name}, line {number})") from None
        try:
            table.append(validate(row, HANDBOOK_ROW, (), {}))
        except FlightInputError as exc:
            raise FlightInputError(f"{exc} ({name}, line {number})") from None
    dist = [r["distance_nmi"] for r in table]
    for k in range(1, len(dist)):
        if not dist[k] > dist[k - 1]:
            raise FlightInputError(f"distance_nmi: {dist[k]:g} is not above the row before it ({dist[k - 1]:g}) "
                                   f"({name}, line {rows[k + 1][0]})")
    return {key: np.array([r[key] for r in table], dtype=np.float64) for key in header}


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

    def __post_init__(self):
        freeze_arrays(self)

    @property
    def altitude_residual(self) -> np.ndarray:
        """fit - table, ft."""
        return self.altitude_fit - self.altitude

    @property
    def velocity_residual(self) -> np.ndarray:
        """fit - table, kt."""
        return self.velocity_fit - self.velocity



def fit_ridge(table: str | Path = HANDBOOK_TABLE, trip_distance: float | None = None,
              points: int = POINTS, plane: int = PLANE[0]) -> RidgeFit:
    """E.3.2: fit the ridge constants to a handbook climb/cruise/descent table (the core does
    the fit). ``trip_distance`` defaults to the table's last distance; ``points`` is the number
    of I_d points (19), ``plane`` the size of the (I_k, I_p) plane (10)."""
    points = validate(points, Integer(2, MAX_FIT_POINTS, why="the diagonals of the largest plane, 99 x 99"),
                      ("points",))
    plane = validate(plane, Integer(2, MAX_PLANE, why="the core's plane limit"), ("plane",))
    cols = read_handbook(table)
    dist, alt, vel = cols["distance_nmi"], cols["altitude_ft"], cols["velocity_kt"]
    trip = float(dist[-1]) if trip_distance is None else validate(
        trip_distance, Number(0.0, DISTANCE_MAX, "nmi", lo_open=True), ("trip_distance",))

    n = len(dist)
    rc = np.zeros(len(RIDGE_NAMES))
    i_d, h_fit, v_fit = np.zeros(n), np.zeros(n), np.zeros(n)
    h_rms, v_rms, status, message = _api.ridge_constants_fit(trip, int(points), int(plane), dist, alt, vel,
                                                            rc, i_d, h_fit, v_fit)
    check_status(status, message)
    constants = {name: float(x) for name, x in zip(RIDGE_NAMES, rc) if name not in _UNUSED}
    return RidgeFit(constants=constants, distance=dist, i_d=i_d, altitude=alt, velocity=vel,
                    altitude_fit=h_fit, velocity_fit=v_fit, altitude_rms=float(h_rms),
                    velocity_rms=float(v_rms))


def ridge_missing(aircraft: Aircraft) -> str | None:
    """What Section 7 lacks for ``aircraft``: a one-line message naming the missing ``[ridge]``
    constants and how to get them, or None when the aircraft file has them."""
    if aircraft.ridge:
        return None
    return (f"ridge: {aircraft.name} has no [ridge] constants, so Section 7's restricted-move planner "
            "cannot run (fit them to a handbook climb/cruise/descent table with `fuelplan fit-ridge "
            "TABLE.csv --toml` and add the [ridge] table it prints to the aircraft file)")


def ridge_array(aircraft: Aircraft) -> np.ndarray:
    """The aircraft's ``[ridge]`` constants as the core's array."""
    ridge = aircraft.ridge
    missing = ridge_missing(aircraft)
    if missing:
        raise AircraftError(missing)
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

    def __post_init__(self):
        freeze_arrays(self)

    @property
    def node_weight(self) -> np.ndarray:
        """W(I_k, I_p) (lb), NaN where the node cannot be reached (the core's sentinel)."""
        return unreachable_as_nan(self.W, self.flight.aircraft.w_unreachable)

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


#: The restricted-move plane's sides, I_k and I_p (fortran/api.f90 restricted_move_plan).
MAX_PLANE = 99
#: The fit's I_d points: at most the diagonals of the largest plane, 2 * 99 - 1.
MAX_FIT_POINTS = 2 * MAX_PLANE - 1


def check_plane(plane) -> tuple[int, int]:
    """A restricted-move plane (nk, np): two integers 2..99 each (the core's limit), checked
    before anything is allocated."""
    if isinstance(plane, (str, bytes)) or not isinstance(plane, (tuple, list)) or len(plane) != 2:
        raise FlightInputError(f"plane: {shorten(plane)} should be a pair of node counts (nk, np)")
    side = Integer(2, MAX_PLANE, why="the restricted-move plane's limit")
    return validate(plane[0], side, ("plane", 0)), validate(plane[1], side, ("plane", 1))


def restricted_move_ignored(file, plane: tuple[int, int] = PLANE) -> list[str]:
    """FIDELITY F-69. What the restricted-move planner does not use of a flight file, for a warning: it has
    no Section 5 update, and the plane places its own nodes (Section 7.3: the ridge
    functions give each (I_k, I_p) its altitude and speed, I_d = I_k + I_p - 1 its distance)."""
    ignored = []
    flight = file.flight
    if file.updates or file.departure_weight is not None:
        ignored.append("[[updates]] and departure_weight (it has no Section 5 update)")
    nk, np_ = plane
    if (flight.altitude_nodes, flight.velocity_nodes, flight.distance_nodes) != (np_, nk, nk + np_ - 1):
        ignored.append(f"[nodes] (its {nk} x {np_} plane places {nk * np_} nodes on {nk + np_ - 1} "
                       "diagonals by the ridge functions)")
    return ignored


def plan_restricted_move(flight: Flight, plane: tuple[int, int] = PLANE, constrained: bool = False,
                         ridge: np.ndarray | None = None) -> RestrictedPlan:
    """Plan ``flight`` with the restricted-move technique of Section 7 on an nk x np plane.

    ``constrained`` applies Section 4.3's constraints (maximum fuel flow, smoothness, the
    flight's climb gradient); ``ridge`` overrides the aircraft's ``[ridge]`` constants (the
    core's array, :data:`RIDGE_NAMES` order). The flight's node counts and lists are not used,
    nor a flight file's [[updates]]: the command line warns of them
    (:func:`restricted_move_ignored`, docs/errors.md)."""
    if not isinstance(flight, Flight):
        raise FlightInputError(f"flight: {shorten(flight)} is not a Flight")
    from .flight import _report_form

    _report_form(flight)
    nk, np_ = check_plane(plane)
    if ridge is None:
        rc = ridge_array(flight.aircraft)
    else:
        try:
            rc = np.asarray(ridge, dtype=np.float64)
        except (TypeError, ValueError, OverflowError):
            raise FlightInputError(f"ridge: {shorten(ridge)} is not an array of {len(RIDGE_NAMES)} numbers") from None
        if rc.shape != (len(RIDGE_NAMES),):
            raise FlightInputError(f"ridge: shape {rc.shape}; {len(RIDGE_NAMES)} constants (RIDGE_NAMES)")

    q = nk + np_ - 1
    f64 = np.float64
    node_h = np.zeros((nk, np_), dtype=f64, order="F")
    node_v = np.zeros((nk, np_), dtype=f64, order="F")
    W = np.zeros((nk, np_), dtype=f64, order="F")
    MOVE = np.zeros((nk, np_), dtype=np.int32, order="F")
    dist = np.zeros(q, dtype=f64)
    path, nodes = path_tables(q)
    counts = counts_table()
    rt = np.zeros(len(RIDGE_NAMES), dtype=f64)
    moves, status, message = _api.restricted_move_plan(
        flight.aircraft.engine_code, flight.aircraft.ac, rc, _options(flight, constrained=int(bool(constrained))),
        *flight_tables(flight), node_h, node_v, dist, W, MOVE, nodes, path, rt, counts)
    check_status(status, message)
    path, counts = path_columns(path, nodes), counts_of(counts)
    _meaningful({"W(1,1)": W[:1, 0], "segment_burn": path["segment_burn"], "segment_time": path["segment_time"],
                 "weight": path["weight"]})
    used = {name: float(x) for name, x in zip(RIDGE_NAMES, rt) if name not in _UNUSED}
    return RestrictedPlan(
        flight=flight, constrained=bool(constrained), node_altitude=node_h, node_velocity=node_v,
        distance_nodes=dist, W=W, MOVE=MOVE, k_index=path["altitude_index"], p_index=path["velocity_index"],
        density_altitude=path["density_altitude"], pressure_altitude=path["pressure_altitude"], tas=path["tas"],
        segment_burn=path["segment_burn"], segment_time=path["segment_time"], weight=path["weight"],
        ridge=used, moves=int(moves), burn_evaluations=counts["evaluations"],
        mtow_exceeded=bool(counts["mtow_exceeded"]))


def fly_profile(flight: Flight, distance: Sequence[float], altitude: Sequence[float],
                velocity: Sequence[float], section4: Plan | None = None) -> Plan:
    """A given profile (e.g. a handbook table) flown through the same fuel model and weather:
    the profile, linear in distance between its points, is taken at the Section 4 distance
    nodes and flown as a Section 5 update of every node after the departure, forward from the
    Section 4 plan's W(1,1,1). Returns the plan; its ``updated`` holds the profile's burns."""
    cols = []
    for name, values in (("distance", distance), ("altitude", altitude), ("velocity", velocity)):
        try:
            a = np.asarray(values, dtype=np.float64)
        except (TypeError, ValueError, OverflowError):
            raise FlightInputError(f"profile.{name}: {shorten(values)} is not a list of numbers") from None
        if a.ndim != 1 or a.size < 2 or not np.all(np.isfinite(a)):
            raise FlightInputError(f"profile.{name}: {shorten(values)} should be 2 or more finite numbers")
        cols.append(a)
    d, h_given, v_given = cols
    if not (d.size == h_given.size == v_given.size):
        raise FlightInputError(f"profile: distance, altitude, velocity of different lengths "
                               f"({d.size}, {h_given.size}, {v_given.size})")
    if not np.all(np.diff(d) > 0):
        k = int(np.flatnonzero(~(np.diff(d) > 0))[0]) + 1
        raise FlightInputError(f"profile.distance[{k}]: {d[k]:g} nmi is not above the one before it "
                               f"({d[k - 1]:g} nmi)")
    section4 = plan(flight) if section4 is None else section4
    h = np.interp(section4.distance_nodes, d, h_given)
    v = np.interp(section4.distance_nodes, d, v_given)
    updates = [Update(node=k + 1, altitude=float(h[k]), velocity=float(v[k]))
               for k in range(1, len(section4.distance_nodes))]
    try:
        return plan(flight, updates=updates)
    except FlightInputError as exc:
        # name the profile's point, not the updates it became
        def point(m):
            k = int(m.group(1)) + 1
            return f"profile.{m.group(2)} at {section4.distance_nodes[k]:g} nmi (distance node {k + 1})"
        raise type(exc)(re.sub(r"updates\[(\d+)\]\.(\w+)", point, str(exc))) from None


@dataclass(frozen=True)
class ComparisonRow:
    """One planner's line of a :class:`MethodComparison`."""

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
class MethodComparison:
    """Both planners (and, optionally, a given profile) on one flight (the text:
    report.method_comparison_report; the JSON: export.method_comparison_json)."""

    flight: Flight
    rows: list = dataclasses.field(default_factory=list)
    #: what Section 7 lacks (:func:`ridge_missing`), when its planner could not run; else ""
    missing: str = ""

    def row(self, name: str) -> ComparisonRow:
        return next(r for r in self.rows if r.name == name)


def _section4_row(name: str, p: Plan) -> ComparisonRow:
    m, n, k = p.W.shape
    return ComparisonRow(name, p.departure_weight - p.arrival_weight, float(np.sum(p.segment_burn)),
                float(np.sum(p.segment_time)), p.burn_evaluations, f"{m} x {n} x {k}",
                p.distance_nodes, p.density_altitude, p.tas)


def compare_methods(flight: Flight, plane: tuple[int, int] = PLANE,
                    profile: str | Path | None = None, *, memory_limit: float | None = None,
                    progress=None) -> MethodComparison:
    """Section 4 (as the flight gives it, and with as many distance nodes as the plane has
    diagonals when that differs) against the restricted-move planner without and with
    Section 4.3's constraints (for an aircraft without ``[ridge]`` constants only the Section 4
    rows, and ``missing`` says what Section 7 lacks); with ``profile`` (a handbook table CSV) that profile flown
    through the same fuel model from the Section 4 departure weight (:func:`fly_profile`)."""
    if not isinstance(flight, Flight):
        raise FlightInputError(f"flight: {shorten(flight)} is not a Flight")
    plane = check_plane(plane)
    cols = read_handbook(profile) if profile is not None else None  # before any plan
    cmp = MethodComparison(flight)
    s4 = plan(flight, memory_limit=memory_limit, progress=progress)
    cmp.rows.append(_section4_row("Section 4", s4))
    q = plane[0] + plane[1] - 1
    s4q = None
    if flight.distance_nodes != q:
        s4q = plan(dataclasses.replace(flight, distance_nodes=q), memory_limit=memory_limit, progress=progress)
        cmp.rows.append(_section4_row(f"Section 4, P = {q}", s4q))
    cmp.missing = ridge_missing(flight.aircraft) or ""
    for constrained in (() if cmp.missing else (False, True)):
        name = "restricted move, " + ("Section 4.3 constraints" if constrained else "no constraints")
        try:
            rm = plan_restricted_move(flight, plane, constrained=constrained)
        except InfeasibleFlightError as exc:
            cmp.rows.append(ComparisonRow(name, structure=f"{plane[0]} x {plane[1]}", note=f"infeasible: {exc}"))
            continue
        cmp.rows.append(ComparisonRow(name, rm.fuel, float(np.sum(rm.segment_burn)), rm.time, rm.burn_evaluations,
                             f"{plane[0]} x {plane[1]} ({rm.moves} moves)", rm.distance_nodes,
                             rm.density_altitude, rm.tas))
    if cols is not None:
        d = np.concatenate([[0.0], cols["distance_nmi"]])
        h = np.concatenate([[flight.departure_altitude], cols["altitude_ft"]])
        v = np.concatenate([[flight.departure_velocity], cols["velocity_kt"]])
        for base, label in ((s4, ""), (s4q, f", P = {q}")):
            if base is None:
                continue
            flown = fly_profile(flight, d, h, v, section4=base)
            up = flown.updated
            cmp.rows.append(ComparisonRow(f"handbook profile{label}", None, float(np.sum(up.segment_burn)),
                                 float(np.sum(up.segment_time)), None, "given",
                                 flown.distance_nodes, up.density_altitude, up.tas,
                                 note=f"{Path(profile).name} at the Section 4{label} distance nodes, "
                                 "linear between rows, flown forward from that plan's departure weight"))
    return cmp


