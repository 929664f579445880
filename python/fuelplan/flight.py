"""A flight (everything the Apple II program asks for, E.1.2) and its plan (E.1.3).

:func:`plan` hands the flight to the Fortran core, which builds the matrix (Section 4.2),
runs the dynamic program (4.3), and burns the optimum path forward (E.1.3 item 11) and,
when updates are given, the updated path (Section 5, item 12). Python only prepares,
validates the shape of the inputs and presents the results.
"""

from __future__ import annotations

import signal
import threading
import time
from collections.abc import Mapping
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Sequence, Union

import numpy as np

from . import _wrapped
from .aircraft import Aircraft, load_aircraft
from .errors import FlightInputError, check_status
from .validation import (FLIGHT_API, FLIGHT_FILE, MAX_DISTANCE_NODES, UPDATES, WAYPOINT_FIELDS, WEATHER,
                         WEATHER_FIELDS, Integer, Number, Rule, Text, check_fields, check_memory, check_value,
                         context, format_path, shorten, validate)

__all__ = ["Weather", "Waypoint", "Flight", "Update", "Plan", "UpdatedPath", "plan", "MODES", "Progress",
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


def _text(name) -> str:
    return (name.decode() if isinstance(name, bytes) else name).strip()


def _table_layout() -> dict[str, tuple[str, ...]]:
    """The columns of each table the core takes or fills, by table name, asked of the core
    (fortran/flight.f90's WPT_*, WX_*, UPDATE_*, CNT_*, fortran/path.f90's PATH_COL_*)."""
    return {_text(_api.table_name(t)): tuple(_text(_api.table_column_name(t, i))
                                             for i in range(1, int(_api.table_column_count(t)) + 1))
            for t in range(1, int(_api.table_count()) + 1)}


#: The columns of the core's tables: "waypoints", "weather", "updates", "path", "counts".
TABLE_COLUMNS: dict[str, tuple[str, ...]] = _table_layout()

#: A waypoint's leg band and hemispheric remainder when it has none (the core's "no limit").
NO_LIMITS = {"min_altitude": -1e300, "max_altitude": 1e300, "level_offset": -1.0}


def _table(name: str, rows: int, columns: dict) -> np.ndarray:
    """The core's table ``name`` (rows x its columns, Fortran order) from ``columns``, a value
    or a sequence of ``rows`` values by column name. A column the core asks for and nobody
    gives is a KeyError: a new core input must be given here."""
    table = np.empty((rows, len(TABLE_COLUMNS[name])), dtype=np.float64, order="F")
    for k, column in enumerate(TABLE_COLUMNS[name]):
        table[:, k] = columns[column]
    return table


def core_tables(waypoints: dict, wx_count, weather: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The one marshalling of a flight's waypoints and weather for the core: ``waypoints``
    and ``weather`` map each column name (:data:`TABLE_COLUMNS`) to its values, one a waypoint
    or one a weather level (each waypoint's ``wx_count`` levels in order). Returns the
    waypoint table, the counts (int32) and the weather table, as the core's plan,
    restricted_move_plan and move_model_check take them."""
    count = np.asarray(wx_count, dtype=np.int32)
    return (_table("waypoints", len(count), {**NO_LIMITS, **waypoints}), count,
            _table("weather", int(count.sum()), weather))


def flight_tables(flight: "Flight", **columns) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`core_tables` of a Flight's waypoints; ``columns`` replaces waypoint columns."""
    wps = flight.waypoints
    wx = [w for wp in wps for w in wp.weather]
    f64 = np.float64
    return core_tables(
        {"distance": np.array([w.distance for w in wps], dtype=f64),
         "heading": np.array([w.heading for w in wps], dtype=f64),
         "variation": np.array([w.variation for w in wps], dtype=f64), **columns},
        [len(w.weather) for w in wps],
        {"altitude": np.array([x.altitude for x in wx], dtype=f64),
         "wind_direction": np.array([x.wind_direction for x in wx], dtype=f64),
         "wind_speed": np.array([x.wind_speed for x in wx], dtype=f64),
         "temperature": np.array([x.temperature for x in wx], dtype=f64)})


def path_columns(table: np.ndarray, nodes: np.ndarray) -> dict:
    """A path table the core filled, by column name (:data:`TABLE_COLUMNS` "path"), with
    ``altitude_index`` and ``velocity_index`` from its (2, P) node table; the segment
    columns lose the unused last row."""
    out = {name: table[:, k].copy() for k, name in enumerate(TABLE_COLUMNS["path"])}
    for name in ("segment_burn", "segment_time"):
        out[name] = out[name][:-1]
    out["altitude_index"] = nodes[0].copy()
    out["velocity_index"] = nodes[1].copy()
    return out


def path_tables(p: int) -> tuple[np.ndarray, np.ndarray]:
    """An empty path table (p x the path columns) and node table (2 x p) for the core to fill."""
    return (np.zeros((p, len(TABLE_COLUMNS["path"])), dtype=np.float64, order="F"),
            np.zeros((2, p), dtype=np.int32, order="F"))


def counts_table() -> np.ndarray:
    """An empty counts array (int64) for the core to fill."""
    return np.zeros(len(TABLE_COLUMNS["counts"]), dtype=np.int64)


def counts_of(counts: np.ndarray) -> dict:
    """The core's counts by name (:data:`TABLE_COLUMNS` "counts")."""
    return {name: int(counts[k]) for k, name in enumerate(TABLE_COLUMNS["counts"])}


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


def _prefixed(path: tuple, exc: FlightInputError) -> FlightInputError:
    """The same error with the path of the item it came from in front of its key."""
    return type(exc)(f"{format_path(path)}.{exc}" if str(exc)[:1].isalpha() else f"{format_path(path)}{exc}")


def _weather(w, path: tuple) -> "Weather":
    if isinstance(w, Weather):
        return w
    if isinstance(w, Mapping):
        try:
            return Weather(**validate(w, WEATHER, ()))
        except FlightInputError as exc:
            raise _prefixed(path, exc) from None
    raise FlightInputError(f"{format_path(path)}: {shorten(w)} should be a Weather")


def _waypoint(w, path: tuple) -> "Waypoint":
    if isinstance(w, Mapping):
        unknown = sorted(set(w) - set(WAYPOINT_FIELDS), key=str)
        if unknown:
            raise FlightInputError(f"{format_path(path + (str(unknown[0]),))}: unknown key")
        missing = [k for k in ("distance", "heading", "variation", "weather") if k not in w]
        if missing:
            raise FlightInputError(f"{format_path(path + (missing[0],))}: missing key")
        try:
            return Waypoint(**w)
        except FlightInputError as exc:
            raise _prefixed(path, exc) from None
    raise FlightInputError(f"{format_path(path)}: {shorten(w)} should be a Waypoint")


def _check_waypoints(waypoints, ctx) -> None:
    """At least two, at most one a distance node, the first at 0 nmi, increasing by LEG_MIN."""
    rule = FLIGHT_FILE.fields["waypoints"]
    validate(list(waypoints), Rule("array", item=Rule("any_object"), min_items=rule.min_items,
                                   max_items=rule.max_items, check=rule.check, why=rule.why),
             ("waypoints",), ctx)


@dataclass(frozen=True)
class Weather:
    """Weather at one density altitude of a waypoint (Section 3.2)."""

    altitude: float        #: density altitude, ft
    wind_direction: float  #: true direction the wind blows from, degrees
    wind_speed: float      #: knots
    temperature: float     #: degrees Fahrenheit

    def __post_init__(self):
        for name, value in check_fields(self, WEATHER_FIELDS).items():
            object.__setattr__(self, name, value)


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
            object.__setattr__(self, name, validate(getattr(self, name), WAYPOINT_FIELDS[name], (name,)))
        weather = self.weather
        if isinstance(weather, list):
            weather = tuple(weather)
        if not isinstance(weather, tuple):
            raise FlightInputError(f"weather: {shorten(weather)} should be a list of Weather")
        if not weather:
            raise FlightInputError("weather: a waypoint needs weather at one altitude at least")
        object.__setattr__(self, "weather", tuple(_weather(w, ("weather", i)) for i, w in enumerate(weather)))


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
        if isinstance(self.aircraft, (str, Path)):
            object.__setattr__(self, "aircraft", load_aircraft(self.aircraft))
        if not isinstance(self.aircraft, Aircraft):
            raise FlightInputError(f"aircraft: {shorten(self.aircraft)} is not an aircraft")
        ctx = context(self.aircraft)
        ctx["ceiling"] = check_value("service_ceiling", self.service_ceiling, FLIGHT_API["service_ceiling"], ctx)
        if isinstance(self.distance_nodes, (int, np.integer)) and not isinstance(self.distance_nodes, bool) \
                and 2 <= self.distance_nodes <= MAX_DISTANCE_NODES:
            ctx["P"] = int(self.distance_nodes)
        for name, value in check_fields(self, FLIGHT_API, ctx).items():
            object.__setattr__(self, name, tuple(value) if isinstance(value, list) else value)
        validate(self.mode, Text(choices=tuple(MODES)), ("mode",))
        if self.arrival_time is not None:  # issue 10
            object.__setattr__(self, "arrival_time", validate(self.arrival_time, FLIGHT_FILE.fields["arrival_time"],
                                                              ("arrival_time",)))
        waypoints = self.waypoints
        if isinstance(waypoints, list):
            waypoints = tuple(waypoints)
        if not isinstance(waypoints, tuple):
            raise FlightInputError(f"waypoints: {shorten(waypoints)} should be a list of Waypoint")
        waypoints = tuple(w if isinstance(w, Waypoint) else _waypoint(w, ("waypoints", i))
                          for i, w in enumerate(waypoints))
        _check_waypoints(waypoints, ctx)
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

    def __post_init__(self):
        # the types here; the bounds (OEW..MTOW, VS..VNE, the ceiling, 1..P) when planned
        object.__setattr__(self, "node", validate(self.node, Integer(1), ("node",)))
        for name in ("weight", "altitude", "velocity"):
            value = getattr(self, name)
            if value is not None:
                object.__setattr__(self, name, validate(value, Number(), (name,)))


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
        result = plan(self.flight, updates=updates, departure_weight=departure_weight).updated
        if result is None:
            raise FlightInputError("updates: no update and no departure weight given (Section 5)")
        return result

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


def _updates(flight: "Flight", updates, departure_weight) -> tuple:
    """The updates and departure weight checked against the aircraft and the flight
    (:data:`fuelplan.validation.UPDATES`): weights OEW..MTOW, speeds VS..VNE, altitudes up
    to the service ceiling, nodes 1..P increasing."""
    if isinstance(updates, (str, bytes, Mapping)) or not isinstance(updates, (list, tuple)):
        raise FlightInputError(f"updates: {shorten(updates)} should be a list of Update (() for none)")
    ctx = context(flight.aircraft, ceiling=flight.service_ceiling, P=int(flight.distance_nodes))
    if departure_weight is not None:
        departure_weight = validate(departure_weight, FLIGHT_FILE.fields["departure_weight"],
                                    ("departure_weight",), ctx)
    rows = []
    for i, u in enumerate(updates):
        if isinstance(u, Update):
            rows.append({k: getattr(u, k) for k in ("node", "weight", "altitude", "velocity")
                         if getattr(u, k) is not None})
        elif isinstance(u, Mapping):
            rows.append(dict(u))
        else:
            raise FlightInputError(f"updates[{i}]: {shorten(u)} should be an Update")
    clean = validate(rows, UPDATES, ("updates",), ctx)
    return tuple(Update(**row) for row in clean), departure_weight


def _update_table(p: int, updates: Sequence[Update], departure_weight: float | None) -> np.ndarray:
    """The core's updates table (p x its columns): NaN where nothing is given."""
    h = np.full(p, np.nan)
    v = np.full(p, np.nan)
    w = np.full(p, np.nan)
    if departure_weight is not None:
        w[0] = departure_weight
    for u in updates:
        if u.weight is not None:
            w[u.node - 1] = u.weight
        if u.altitude is not None:
            h[u.node - 1] = u.altitude
        if u.velocity is not None:
            v[u.node - 1] = u.velocity
    return _table("updates", p, {"altitude": h, "velocity": v, "weight": w})


# ---- long solves: progress and Ctrl-C (issue 15) -------------------------------------------

#: The length of the core's control array of a plan (fortran/dynamic_program.f90 CTL_*). In Python's 0-based order: cancel (set by the caller), stages done,
#: stages in all (P - 1), states done in the stage being solved, states in it.
CONTROL_SIZE = int(_api.control_size())
_CANCEL, _STAGE, _STAGES, _STATE, _STATES = range(5)
#: A solve whose bound on moves evaluated (:func:`evaluation_bound`) exceeds this runs in a
#: worker thread, so that Ctrl-C stops it and its progress can be shown: about a second at the
#: core's rate on the dense grid (docs/performance.md, 1.5e8 evaluations a second).
LONG_SOLVE = 1.5e8
#: Seconds before a long solve's progress is first shown, then at most once a second.
PROGRESS_AFTER = 2.0
#: The stack of a long solve's worker thread, bytes.
WORKER_STACK = 256 << 20
_WORKER_STACK_LOCK = threading.Lock()


@dataclass(frozen=True)
class Progress:
    """How far a long solve is: the dynamic program's stages (Section 4.3 step 3) done of
    those in all, the states done of the stage being solved, and the seconds elapsed."""

    stage: int
    stages: int
    state: int
    states: int
    elapsed: float
    done: bool = False     #: the solve has ended (finished, or stopped)
    stopped: bool = False  #: it was stopped (Ctrl-C or the cancel event)


def evaluation_bound(m: int, n: int, p: int) -> int:
    """The most moves the dynamic program can evaluate on an m x n x p grid: M N for the
    last segment and the first, (M N)^2 for each of the P - 3 stages between."""
    return 2 * m * n + max(p - 3, 0) * (m * n) ** 2


def _solve(call, control, progress, long: bool, cancel=None):
    """Run ``call`` (a core entry that releases the GIL) in a worker thread when the solve is
    long, or progress or a cancel event is given, so that this thread can show progress and
    turn Ctrl-C or the event into the core's cancel flag (the core stops at its next state);
    else call it directly."""
    if control is None or not (long or progress is not None or cancel is not None):
        return call()
    if cancel is not None and cancel.is_set():
        control[_CANCEL] = 1
    box: dict = {}

    def work():
        # Signals go to the main thread, which turns Ctrl-C into the cancel flag: a handler
        # run on this thread's stack, deep in the core, could overflow it.
        if hasattr(signal, "pthread_sigmask"):
            signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT, signal.SIGTERM})
        try:
            box["result"] = call()
        except BaseException as exc:  # pragma: no cover - handed to the caller's thread
            box["error"] = exc

    def report(done=False):
        progress(Progress(int(control[_STAGE]), int(control[_STAGES]), int(control[_STATE]),
                          int(control[_STATES]), time.monotonic() - start, done,
                          stopped=bool(control[_CANCEL])))

    # The core's locals live on the stack (-frecursive, for threads): a large grid needs more
    # than a thread's default 8 MiB; the stack is reserved, not committed, until used.
    with _WORKER_STACK_LOCK:
        old = threading.stack_size(WORKER_STACK)
        try:
            worker = threading.Thread(target=work, name="fuelplan-plan", daemon=True)
            start = time.monotonic()
            worker.start()
        finally:
            threading.stack_size(old)
    shown = None
    try:
        while worker.is_alive():
            worker.join(0.1)
            if cancel is not None and cancel.is_set():
                control[_CANCEL] = 1
            now = time.monotonic() - start
            if progress is not None and now >= PROGRESS_AFTER and (shown is None or now - shown >= 1.0):
                report()
                shown = now
    except KeyboardInterrupt:
        control[_CANCEL] = 1
        worker.join()
        if progress is not None and shown is not None:
            report(done=True)
        raise
    if progress is not None and (shown is not None or time.monotonic() - start >= PROGRESS_AFTER):
        report(done=True)
    if "error" in box:
        raise box["error"]
    return box["result"]


def _meaningful(arrays: dict) -> None:
    """A successful plan's weights, burns and times are finite and positive; anything else
    means the inputs left the model's domain, and no plan is printed."""
    for name, values in arrays.items():
        bad = np.flatnonzero(~(np.isfinite(values) & (values > 0.0)))
        if bad.size:
            k = int(bad[0])
            raise FlightInputError(f"plan: {name}[{k}] = {values[k]!r} is not a positive finite number: "
                                   "the flight's inputs are outside the fuel model's domain")


def _report_form(flight: Flight) -> None:
    """A Flight's waypoints are the report's form: 1982 or report mode only. FIDELITY F-102."""
    if flight.mode not in REPORT_FORM_MODES:
        raise FlightInputError(f"mode: {flight.mode!r}: a Flight in the report's waypoint form is planned in "
                               f"{' or '.join(REPORT_FORM_MODES)} mode; the physical mode plans route files "
                               "(fuelplan.plan_route)")


def plan(flight: Flight, updates: Sequence[Update] = (), departure_weight: float | None = None, *,
         memory_limit: float | None = None, progress=None, cancel=None) -> Plan:
    """Plan ``flight``: the optimum path of Section 4 and, with updates, Section 5's path.

    ``memory_limit`` (bytes) bounds the memory the grid may take, checked before anything is
    allocated (default :data:`fuelplan.validation.DEFAULT_MEMORY_LIMIT`, 1 GiB). A long solve
    (:data:`LONG_SOLVE`) runs in a worker thread: Ctrl-C (KeyboardInterrupt) stops the core
    at its next state and is raised here; ``progress``, a function of a :class:`Progress`, is
    called about once a second after :data:`PROGRESS_AFTER` seconds; ``cancel``, a
    ``threading.Event``, stops the solve when set (:class:`~fuelplan.PlanCancelledError`)."""
    if not isinstance(flight, Flight):
        raise FlightInputError(f"flight: {shorten(flight)} is not a Flight")
    _report_form(flight)
    m, n, p = flight.m, flight.n, int(flight.distance_nodes)
    if m < 2 or n < 2 or p < 2:
        raise FlightInputError(f"nodes: counts must be at least 2 (got {m}, {n}, {p})")
    check_memory(m, n, p, memory_limit)
    updates, departure_weight = _updates(flight, updates, departure_weight)
    f64 = np.float64
    alt_given = not isinstance(flight.altitude_nodes, int)
    vel_given = not isinstance(flight.velocity_nodes, int)
    alt = np.array(flight.altitude_nodes if alt_given else np.zeros(m), dtype=f64)
    vel = np.array(flight.velocity_nodes if vel_given else np.zeros(n), dtype=f64)
    dist = np.zeros(p, dtype=f64)
    W = np.zeros((m, n, p), dtype=f64, order="F")
    IOP = np.zeros((m, n, p), dtype=np.int32, order="F")
    IFLAG = np.zeros((m, n, p), dtype=np.int32, order="F")
    path, nodes = path_tables(p)
    upd, _ = path_tables(p)
    counts = counts_table()
    control = np.zeros(CONTROL_SIZE, dtype=np.int64)
    status, message = _solve(lambda: _api.plan(
        flight.aircraft.engine_code, flight.aircraft.ac,
        _options(flight, altitude_given=int(alt_given), velocity_given=int(vel_given)), alt, vel,
        *flight_tables(flight), _update_table(p, updates, departure_weight),
        dist, W, IOP, IFLAG, nodes, path, upd, control, counts),
        control, progress, evaluation_bound(m, n, p) > LONG_SOLVE, cancel)
    check_status(status, message)
    path, upd, counts = path_columns(path, nodes), path_columns(upd, nodes), counts_of(counts)
    _meaningful({"W(1,1,1)": W[:1, 0, 0], "segment_burn": path["segment_burn"],
                 "segment_time": path["segment_time"], "weight": path["weight"]})
    updated = None
    if updates or departure_weight is not None:
        _meaningful({"updated segment_burn": upd["segment_burn"], "updated segment_time": upd["segment_time"],
                     "updated weight": upd["weight"]})
        updated = UpdatedPath(
            updates=tuple(updates),
            departure_weight=float(upd["weight"][0]), density_altitude=upd["density_altitude"],
            pressure_altitude=upd["pressure_altitude"], tas=upd["tas"], segment_burn=upd["segment_burn"],
            segment_time=upd["segment_time"], weight=upd["weight"])
    return Plan(
        flight=flight, altitude_nodes=alt, velocity_nodes=vel, distance_nodes=dist,
        W=W, IOP=IOP, IFLAG=IFLAG, altitude_index=path["altitude_index"], velocity_index=path["velocity_index"],
        density_altitude=path["density_altitude"], pressure_altitude=path["pressure_altitude"], tas=path["tas"],
        segment_burn=path["segment_burn"], segment_time=path["segment_time"], weight=path["weight"],
        burn_evaluations=counts["evaluations"], two_percent_kept=counts["two_percent_kept"],
        mtow_exceeded=bool(counts["mtow_exceeded"]), updated=updated)
