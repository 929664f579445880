"""A flight (everything the Apple II program asks for, E.1.2) and its plan (E.1.3).

:func:`plan` hands the flight to the Fortran core, which builds the matrix (Section 4.2),
runs the dynamic program (4.3), and burns the optimum path forward (E.1.3 item 11) and,
when updates are given, the updated path (Section 5, item 12). Python only prepares,
validates the shape of the inputs and presents the results.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Sequence, Union

import numpy as np

from . import _wrapped
from .aircraft import Aircraft, load_aircraft
from .errors import FlightInputError, check_status

__all__ = ["Weather", "Waypoint", "Flight", "Update", "Plan", "UpdatedPath", "plan", "MODES",
           "W_UNREACHABLE"]

_api = _wrapped.Fuelplan_Api

#: The modes and the core's codes (docs/fidelity.md): what the 1982 program did, what the report
#: says, and the physical mode of route files (issue 17, fortran/problem.f90 MODE_PHYSICAL).
MODES = {"1982": 1, "report": 2, "physical": 3}

#: The modes a Flight in the report's waypoint form is planned in (F-102): the physical mode
#: takes pressure altitudes and temperatures in C from a route file (``fuelplan.plan_route``).
REPORT_FORM_MODES = ("1982", "report")

#: Section 4.3 step 2a(5): a node weight W above this (lb) marks a node that cannot be
#: reached. The core's W_UNREACHABLE (fortran/kinds.f90); the one Python copy, used by
#: every user-facing view that shows such a node as NaN.
W_UNREACHABLE = 90000.0


def readonly(array) -> np.ndarray:
    """``array`` as a numpy array that cannot be written (results are read-only)."""
    array = np.asarray(array)
    array.flags.writeable = False
    return array


def freeze_arrays(obj) -> None:
    """Make every numpy array field of the dataclass ``obj`` read-only."""
    for f in fields(obj):
        value = getattr(obj, f.name)
        if isinstance(value, np.ndarray):
            object.__setattr__(obj, f.name, readonly(value))


def unreachable_as_nan(W: np.ndarray, threshold: float = W_UNREACHABLE) -> np.ndarray:
    """A read-only copy of a node-weight array with every unreachable node (W above
    :data:`W_UNREACHABLE`, the core's sentinel, or the aircraft's threshold, F-76) as NaN."""
    return readonly(np.where(W > threshold, np.nan, W))


def _option_layout() -> tuple[str, ...]:
    """The names of the core's flight options array, in its order, asked of the core
    (fortran/flight.f90's OPT_*), as aircraft._layout() asks for the aircraft constants."""
    names = []
    for idx in range(1, int(_api.flight_option_count()) + 1):
        name = _api.flight_option_name(idx)
        if isinstance(name, bytes):
            name = name.decode()
        names.append(name.strip())
    return tuple(names)


#: Name of each element of the options array the core takes for a flight's scalars.
OPTION_NAMES: tuple[str, ...] = _option_layout()


def _options(flight: "Flight", **extra) -> np.ndarray:
    """The flight's scalars as the core's options array; ``extra`` sets the others by name
    (``diagnose``, ``constrained``, ``altitude_given``, ``velocity_given``). A name the core
    asks for and nobody gives is a KeyError: a new core input must be given here."""
    values = {
        "mode": MODES[flight.mode], "service_ceiling": flight.service_ceiling,
        "departure.altitude": flight.departure_altitude, "departure.velocity": flight.departure_velocity,
        "arrival.altitude": flight.arrival_altitude, "arrival.velocity": flight.arrival_velocity,
        "landing_weight": flight.landing_weight, "climb_gradient": flight.climb_gradient,
        "two_percent": flight.two_percent, "altitude_given": 0, "velocity_given": 0,
        "diagnose": 1, "constrained": 0, "cost_index": flight.cost_index,
    }
    values.update(extra)
    return np.array([float(values[name]) for name in OPTION_NAMES], dtype=np.float64)


def _number(field_name: str, value, *, positive: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise FlightInputError(f"{field_name}: {value!r} is not a number")
    value = float(value)
    if not math.isfinite(value):
        raise FlightInputError(f"{field_name}: {value!r} is not a finite number")
    if positive and value <= 0.0:
        raise FlightInputError(f"{field_name}: {value!r} must be positive")
    return value


@dataclass(frozen=True)
class Weather:
    """Weather at one density altitude of a waypoint (Section 3.2)."""

    altitude: float        #: density altitude, ft
    wind_direction: float  #: true direction the wind blows from, degrees
    wind_speed: float      #: knots
    temperature: float     #: degrees Fahrenheit

    def __post_init__(self):
        for name in ("altitude", "wind_direction", "wind_speed", "temperature"):
            object.__setattr__(self, name, _number(name, getattr(self, name)))
        if self.wind_speed < 0:
            raise FlightInputError(f"wind_speed: {self.wind_speed!r} must not be negative")


@dataclass(frozen=True)
class Waypoint:
    """A waypoint of the route (Section 3.2): distance from departure, course, variation.

    FIDELITY F-21: ``distance`` is from the departure point, as Table D-1 echoes it (E.1.2
    item 14 prompts "Distance to Next Waypoint"); the first waypoint is the departure, at 0."""

    distance: float   #: nmi from the departure point
    heading: float    #: course heading, degrees
    variation: float  #: magnetic variation, degrees
    weather: tuple[Weather, ...] = ()

    def __post_init__(self):
        for name in ("distance", "heading", "variation"):
            object.__setattr__(self, name, _number(name, getattr(self, name)))
        if self.distance < 0:
            raise FlightInputError(f"distance: {self.distance!r} nmi must not be negative")
        weather = tuple(w if isinstance(w, Weather) else Weather(**w) for w in self.weather)
        if not weather:
            raise FlightInputError("weather: a waypoint needs weather at one altitude at least")
        object.__setattr__(self, "weather", weather)


NodeSpec = Union[int, Sequence[float]]


@dataclass(frozen=True)
class Flight:
    """Everything the Apple II program asks for (E.1.2), plus the mode.

    ``altitude_nodes`` and ``velocity_nodes`` are a count (nodes spread by Section 4.2) or a
    strictly increasing list; ``distance_nodes`` is the count P. Altitudes are density
    altitudes (ft), velocities true airspeeds (kt), weights pounds. FIDELITY F-22: node
    (1,1,1) has the departure altitude and velocity, (1,1,P) the arrival's (the core).
    """

    title: str
    aircraft: Aircraft
    service_ceiling: float
    departure_altitude: float
    departure_velocity: float
    arrival_altitude: float
    arrival_velocity: float
    landing_weight: float
    altitude_nodes: NodeSpec
    velocity_nodes: NodeSpec
    distance_nodes: int
    waypoints: tuple[Waypoint, ...]
    mode: str = "1982"
    climb_gradient: float = 0.10  #: step 2a(4), rise over run
    two_percent: float = 0.02     #: step 2d
    #: issue 10: the cost of time, lb of fuel per hour (0: minimum fuel, the report's objective)
    cost_index: float = 0.0
    #: issue 10: a fixed arrival time, minutes after departure (None: none); plan_arrival_time
    arrival_time: float | None = None

    def __post_init__(self):
        if isinstance(self.aircraft, str):
            object.__setattr__(self, "aircraft", load_aircraft(self.aircraft))
        if not isinstance(self.aircraft, Aircraft):
            raise FlightInputError(f"aircraft: {self.aircraft!r} is not an aircraft")
        if self.mode not in MODES:
            raise FlightInputError(f"mode: {self.mode!r} is not one of {sorted(MODES)}")
        if len(self.title) > 25:
            raise FlightInputError("title: 25 characters or less (E.1.2 item 1)")
        for name in ("service_ceiling", "departure_altitude", "departure_velocity",
                     "arrival_altitude", "arrival_velocity", "landing_weight",
                     "climb_gradient", "two_percent", "cost_index"):
            object.__setattr__(self, name, _number(name, getattr(self, name)))
        if self.cost_index < 0.0:
            raise FlightInputError(f"cost_index: {self.cost_index!r} lb/h must not be negative")
        if self.arrival_time is not None:
            object.__setattr__(self, "arrival_time", _number("arrival_time", self.arrival_time, positive=True))
        for name in ("altitude_nodes", "velocity_nodes"):
            spec = getattr(self, name)
            if isinstance(spec, (int, np.integer)) and not isinstance(spec, bool):
                object.__setattr__(self, name, int(spec))
            else:
                try:
                    values = tuple(_number(f"{name}[{i}]", x) for i, x in enumerate(spec))
                except TypeError:
                    raise FlightInputError(f"{name}: {spec!r} is neither a count nor a list") from None
                object.__setattr__(self, name, values)
        if isinstance(self.distance_nodes, bool) or not isinstance(self.distance_nodes, (int, np.integer)):
            raise FlightInputError(f"distance_nodes: {self.distance_nodes!r} is not a count")
        waypoints = tuple(w if isinstance(w, Waypoint) else Waypoint(**w) for w in self.waypoints)
        object.__setattr__(self, "waypoints", waypoints)

    @property
    def m(self) -> int:
        s = self.altitude_nodes
        return s if isinstance(s, int) else len(s)

    @property
    def n(self) -> int:
        s = self.velocity_nodes
        return s if isinstance(s, int) else len(s)


@dataclass(frozen=True)
class Update:
    """A Section 5 update at distance node ``node`` (numbered from 1 as the report does):
    a new weight (lb), density altitude (ft) and/or velocity (kt); None leaves it as planned."""

    node: int
    weight: float | None = None
    altitude: float | None = None
    velocity: float | None = None


@dataclass(frozen=True)
class UpdatedPath:
    """E.1.3 item 12: the fuel burn along the updated path."""

    updates: tuple[Update, ...]
    departure_weight: float
    density_altitude: np.ndarray
    pressure_altitude: np.ndarray
    tas: np.ndarray
    segment_burn: np.ndarray
    segment_time: np.ndarray
    weight: np.ndarray

    def __post_init__(self):
        freeze_arrays(self)

    @property
    def arrival_weight(self) -> float:
        return float(self.weight[-1])


@dataclass(frozen=True)
class Plan:
    """The result of :func:`plan`. Node indices are numbered from 1, as the report does.

    Every array is read-only. ``W``, ``IOP`` and ``IFLAG`` are the core's arrays as the
    report defines them, sentinels included (W above 90,000 lb where a node cannot be
    reached), for fidelity work; :attr:`node_weight` and :attr:`fuel_to_destination` are the
    user-facing views, NaN where a node cannot be reached."""

    flight: Flight
    altitude_nodes: np.ndarray   #: H_i, density altitude ft
    velocity_nodes: np.ndarray   #: V_j, kt
    distance_nodes: np.ndarray   #: D_k, nmi
    W: np.ndarray                #: W(i,j,k), lb; above 90,000 (the aircraft's WUNREACH) where unreachable
    IOP: np.ndarray              #: OH*100 + OV
    IFLAG: np.ndarray            #: ALT*10 + VEL
    altitude_index: np.ndarray   #: OH along the optimum path, from 1
    velocity_index: np.ndarray   #: OV along the optimum path, from 1
    density_altitude: np.ndarray
    pressure_altitude: np.ndarray
    tas: np.ndarray
    segment_burn: np.ndarray     #: E.1.3 item 11, forward from W(1,1,1)
    segment_time: np.ndarray     #: s
    weight: np.ndarray           #: forward weight at each node
    burn_evaluations: int
    two_percent_kept: int        #: states where the 2% rule kept the constant move
    mtow_exceeded: bool          #: E.1.3 item 9
    updated: UpdatedPath | None = None

    def __post_init__(self):
        freeze_arrays(self)

    @property
    def node_weight(self) -> np.ndarray:
        """W(i,j,k) (lb), NaN where the node cannot be reached (the core's sentinel: 90,000 lb,
        or the aircraft's WUNREACH, F-76)."""
        return unreachable_as_nan(self.W, self.flight.aircraft.w_unreachable)

    @property
    def departure_weight(self) -> float:
        """W(1,1,1), lb."""
        return float(self.W[0, 0, 0])

    @property
    def fuel(self) -> float:
        """The plan's fuel, W(1,1,1) - W(1,1,P), lb."""
        return float(self.W[0, 0, 0] - self.W[0, 0, -1])

    @property
    def time_min(self) -> float:
        """Time en route, the sum of the segment times, minutes."""
        return float(np.sum(self.segment_time)) / 60.0

    @property
    def cost_index(self) -> float:
        """The cost index the plan minimised fuel + CI x time with, lb/h (issue 10)."""
        return self.flight.cost_index

    @property
    def arrival_weight(self) -> float:
        """W(1,1,P), the landing gross weight, lb."""
        return float(self.W[0, 0, -1])

    @property
    def iop_path(self) -> np.ndarray:
        """IOP along the optimum path, nodes 1..P-1. FIDELITY F-19: the path is IOP = OH*100 +
        OV read node by node (step 4b's "V[OV(OH(1,1,1), OH(1,1,1), 2)]" read as a slip)."""
        k = np.arange(len(self.distance_nodes) - 1)
        return self.IOP[self.altitude_index[:-1] - 1, self.velocity_index[:-1] - 1, k]

    @property
    def iflag_path(self) -> np.ndarray:
        k = np.arange(len(self.distance_nodes) - 1)
        return self.IFLAG[self.altitude_index[:-1] - 1, self.velocity_index[:-1] - 1, k]

    @property
    def fuel_to_destination(self) -> np.ndarray:
        """W(i,j,k) less the landing weight (lb); NaN where the node cannot be reached."""
        return readonly(self.node_weight - self.arrival_weight)

    def update(self, updates: Sequence[Update] = (), departure_weight: float | None = None) -> UpdatedPath:
        """Section 5: recompute the burn along the path with the given updates."""
        return plan(self.flight, updates=updates, departure_weight=departure_weight).updated

    def to_dataframe(self):
        """The path as a pandas DataFrame (the optional extra ``fuelplan[dataframe]``)."""
        from ._extras import require

        pd = require("pandas", "dataframe", "Plan.to_dataframe()")

        return pd.DataFrame({
            "distance": self.distance_nodes, "altitude_node": self.altitude_index,
            "velocity_node": self.velocity_index, "density_altitude": self.density_altitude,
            "pressure_altitude": self.pressure_altitude, "tas": self.tas,
            "weight": self.weight,
            "burn_to_next": np.append(self.segment_burn, np.nan),
        })


def _update_arrays(p: int, updates: Sequence[Update], departure_weight: float | None):
    h = np.full(p, np.nan)
    v = np.full(p, np.nan)
    w = np.full(p, np.nan)
    if departure_weight is not None:
        w[0] = _number("departure_weight", departure_weight, positive=True)
    last = 0
    for u in updates:
        if not isinstance(u, Update):
            u = Update(**u)
        if isinstance(u.node, bool) or not isinstance(u.node, (int, np.integer)) or not 1 <= u.node <= p:
            raise FlightInputError(f"updates.node: {u.node!r} is not a distance node 1..{p}")
        if u.node <= last:
            raise FlightInputError(
                f"updates.node: {u.node} must be greater than the previous node updated ({last}) (E.1.2)")
        last = u.node
        if u.weight is not None:
            w[u.node - 1] = _number("updates.weight", u.weight, positive=True)
        if u.altitude is not None:
            h[u.node - 1] = _number("updates.altitude", u.altitude)
        if u.velocity is not None:
            v[u.node - 1] = _number("updates.velocity", u.velocity, positive=True)
    return h, v, w


def _report_form(flight: Flight) -> None:
    """A Flight's waypoints are the report's form: 1982 or report mode only. FIDELITY F-102."""
    if flight.mode not in REPORT_FORM_MODES:
        raise FlightInputError(f"mode: {flight.mode!r}: a Flight in the report's waypoint form is planned in "
                               f"{' or '.join(REPORT_FORM_MODES)} mode; the physical mode plans route files "
                               "(fuelplan.plan_route)")


def plan(flight: Flight, updates: Sequence[Update] = (), departure_weight: float | None = None) -> Plan:
    """Plan ``flight``: the optimum path of Section 4 and, with updates, Section 5's path."""
    _report_form(flight)
    m, n, p = flight.m, flight.n, int(flight.distance_nodes)
    if m < 2 or n < 2 or p < 2:
        raise FlightInputError(f"nodes: counts must be at least 2 (got {m}, {n}, {p})")
    f64 = np.float64
    alt_given = not isinstance(flight.altitude_nodes, int)
    vel_given = not isinstance(flight.velocity_nodes, int)
    alt = np.array(flight.altitude_nodes if alt_given else np.zeros(m), dtype=f64)
    vel = np.array(flight.velocity_nodes if vel_given else np.zeros(n), dtype=f64)
    wps = flight.waypoints
    wx = [w for wp in wps for w in wp.weather]
    dist = np.zeros(p, dtype=f64)
    W = np.zeros((m, n, p), dtype=f64, order="F")
    IOP = np.zeros((m, n, p), dtype=np.int32, order="F")
    IFLAG = np.zeros((m, n, p), dtype=np.int32, order="F")
    ipath = np.zeros(p, dtype=np.int32)
    jpath = np.zeros(p, dtype=np.int32)
    path = [np.zeros(p, dtype=f64) for _ in range(4)]  # h, v, hp, weight
    seg = [np.zeros(p - 1, dtype=f64) for _ in range(2)]  # burn, time
    upd = [np.zeros(p, dtype=f64) for _ in range(4)]
    upd_seg = [np.zeros(p - 1, dtype=f64) for _ in range(2)]
    uh, uv, uw = _update_arrays(p, updates, departure_weight)
    evals, n2pct, mtow, status, message = _api.plan(
        flight.aircraft.engine_code, flight.aircraft.ac,
        _options(flight, altitude_given=int(alt_given), velocity_given=int(vel_given)), alt, vel,
        np.array([w.distance for w in wps], dtype=f64), np.array([w.heading for w in wps], dtype=f64),
        np.array([w.variation for w in wps], dtype=f64),
        np.array([len(w.weather) for w in wps], dtype=np.int32),
        np.array([x.altitude for x in wx], dtype=f64), np.array([x.wind_direction for x in wx], dtype=f64),
        np.array([x.wind_speed for x in wx], dtype=f64), np.array([x.temperature for x in wx], dtype=f64),
        uh, uv, uw,
        dist, W, IOP, IFLAG, ipath, jpath, path[0], path[1], path[2], seg[0], seg[1], path[3],
        upd[0], upd[1], upd[2], upd_seg[0], upd_seg[1], upd[3])
    check_status(status, message)
    updated = None
    if updates or departure_weight is not None:
        updated = UpdatedPath(
            updates=tuple(u if isinstance(u, Update) else Update(**u) for u in updates),
            departure_weight=float(upd[3][0]), density_altitude=upd[0], pressure_altitude=upd[2],
            tas=upd[1], segment_burn=upd_seg[0], segment_time=upd_seg[1], weight=upd[3])
    return Plan(
        flight=flight, altitude_nodes=alt, velocity_nodes=vel, distance_nodes=dist,
        W=W, IOP=IOP, IFLAG=IFLAG, altitude_index=ipath, velocity_index=jpath,
        density_altitude=path[0], pressure_altitude=path[2], tas=path[1],
        segment_burn=seg[0], segment_time=seg[1], weight=path[3],
        burn_evaluations=int(evals), two_percent_kept=int(n2pct), mtow_exceeded=bool(mtow),
        updated=updated)
