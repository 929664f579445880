"""The flight log (issue 13): a SQLite database of aircraft (by tail number), flights and
their actuals, and the CSV format of the actuals.

One file, opened with Python's sqlite3: WAL journal, foreign keys on, a busy timeout, and every
command one ``BEGIN IMMEDIATE`` transaction (retried while another writer holds the lock), so
two processes logging at once both succeed and a process killed mid-write leaves all of its
transaction or none. The schema is numbered by ``PRAGMA user_version`` and brought up to
:data:`SCHEMA_VERSION` by the ordered :data:`MIGRATIONS`, all in one transaction.
docs/logbook.md describes the tables, the migrations and the CSV format of the actuals.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import sqlite3
import time
from dataclasses import asdict, dataclass
from datetime import datetime, timezone
from pathlib import Path
from typing import Callable, Iterable, Sequence

from .aircraft import Aircraft, load_aircraft
from .errors import FlightInputError, LogbookError
from .flight import Flight, Waypoint, Weather
from .validation import ACTUAL_ROW, read_text, validate

__all__ = ["SCHEMA_VERSION", "MIGRATIONS", "LogbookError", "default_path", "connect", "transaction",
           "migrate", "Actual", "parse_actuals", "read_actuals", "add_flight", "add_actuals",
           "list_flights", "get_flight", "get_actuals", "get_aircraft", "flight_from_inputs",
           "flight_inputs", "store_correction", "corrections", "aircraft_file_text", "tail_flights",
           "tail_number", "check_integrity", "ACTUAL_COLUMNS", "OPTIONAL_COLUMNS", "FUEL_ON_BOARD"]

ENV_DB = "FUELPLAN_DB"
BUSY_TIMEOUT_S = 30.0  #: how long sqlite waits for another writer's lock, each try
RETRIES = 20           #: further tries of a statement refused for a lock (see _retried)


def default_path() -> Path:
    """``FUELPLAN_DB`` when set, else ``logbook.sqlite`` in the user's data directory."""
    env = os.environ.get(ENV_DB)
    if env:
        return Path(env)
    import platformdirs

    return Path(platformdirs.user_data_dir("fuelplan", appauthor=False)) / "logbook.sqlite"


# ---- schema ---------------------------------------------------------------------------------

_V1 = """
CREATE TABLE aircraft (
  tail        TEXT PRIMARY KEY,
  type_name   TEXT NOT NULL,
  type_toml   TEXT,
  created_utc TEXT NOT NULL
);
CREATE TABLE flights (
  id           INTEGER PRIMARY KEY,
  tail         TEXT NOT NULL REFERENCES aircraft(tail),
  created_utc  TEXT NOT NULL,
  source       TEXT,
  flight_toml  TEXT NOT NULL,
  code_version TEXT NOT NULL,
  inputs_json  TEXT NOT NULL,
  plan_json    TEXT NOT NULL
);
CREATE TABLE actuals (
  flight_id    INTEGER NOT NULL REFERENCES flights(id) ON DELETE CASCADE,
  seq          INTEGER NOT NULL,
  distance_nmi REAL NOT NULL,
  time_min     REAL NOT NULL,
  fuel_used_lb REAL NOT NULL,
  altitude_ft  REAL,
  PRIMARY KEY (flight_id, seq)
);
"""

_V2 = """
ALTER TABLE aircraft ADD COLUMN type_json TEXT;
ALTER TABLE flights ADD COLUMN fuel_factor REAL NOT NULL DEFAULT 1.0;
ALTER TABLE flights ADD COLUMN planned_fuel_lb REAL;
ALTER TABLE flights ADD COLUMN planned_time_min REAL;
ALTER TABLE actuals ADD COLUMN temperature_c REAL;
ALTER TABLE actuals ADD COLUMN wind_direction_deg REAL;
ALTER TABLE actuals ADD COLUMN wind_speed_kt REAL;
CREATE TABLE imports (
  id           INTEGER PRIMARY KEY,
  flight_id    INTEGER NOT NULL REFERENCES flights(id) ON DELETE CASCADE,
  created_utc  TEXT NOT NULL,
  source       TEXT,
  rows         INTEGER NOT NULL
);
CREATE TABLE corrections (
  id           INTEGER PRIMARY KEY,
  tail         TEXT NOT NULL REFERENCES aircraft(tail) ON DELETE CASCADE,
  created_utc  TEXT NOT NULL,
  kind         TEXT NOT NULL DEFAULT 'fuel_factor',
  fuel_factor  REAL NOT NULL,
  std_error    REAL,
  n_legs       INTEGER NOT NULL,
  flights      TEXT NOT NULL,
  code_version TEXT NOT NULL
);
CREATE INDEX flights_tail ON flights(tail);
CREATE INDEX corrections_tail ON corrections(tail, id);
"""


def _migrate_1_to_2(conn: sqlite3.Connection) -> None:
    """v2: weather columns on the actuals, the corrections and imports tables, and the planned
    totals of each flight copied out of its plan (so that lists need not parse the JSON)."""
    for stmt in _statements(_V2):
        conn.execute(stmt)
    for fid, plan_json in conn.execute("SELECT id, plan_json FROM flights").fetchall():
        segs = json.loads(plan_json)["segments"]
        conn.execute("UPDATE flights SET planned_fuel_lb = ?, planned_time_min = ? WHERE id = ?",
                     (sum(s["burn"] for s in segs), sum(s["time"] for s in segs) / 60.0, fid))
    for tail, name in conn.execute("SELECT tail, type_name FROM aircraft").fetchall():
        try:
            ac = load_aircraft(name)
        except FlightInputError:
            continue
        conn.execute("UPDATE aircraft SET type_json = ? WHERE tail = ?", (_aircraft_json(ac), tail))


def _statements(script: str) -> list[str]:
    return [s.strip() for s in script.split(";") if s.strip()]


def _create_v1(conn: sqlite3.Connection) -> None:
    for stmt in _statements(_V1):
        conn.execute(stmt)


#: MIGRATIONS[n] takes a database of version n to n + 1 (version 0: empty).
MIGRATIONS: tuple[Callable[[sqlite3.Connection], None], ...] = (_create_v1, _migrate_1_to_2)
SCHEMA_VERSION = len(MIGRATIONS)


def _now() -> str:
    return datetime.now(timezone.utc).isoformat(timespec="seconds")


def _retried(conn: sqlite3.Connection, sql: str):
    """``conn.execute(sql)``, retried while another connection holds a lock. The busy timeout
    covers most waits; SQLite returns SQLITE_BUSY at once, without the busy handler, in a few
    (a second connection switching a new file to WAL, or recovering its index), hence the loop."""
    for attempt in range(RETRIES + 1):
        try:
            return conn.execute(sql)
        except sqlite3.OperationalError as exc:
            if "locked" not in str(exc) and "busy" not in str(exc) or attempt == RETRIES:
                raise LogbookError(f"db: {exc}") from None
            time.sleep(0.05 * (attempt + 1))


def _begin(conn: sqlite3.Connection) -> None:
    """BEGIN IMMEDIATE, waiting for another writer (busy timeout) and retrying after a timeout."""
    _retried(conn, "BEGIN IMMEDIATE")


class transaction:
    """``with transaction(conn):`` one BEGIN IMMEDIATE ... COMMIT, rolled back on any error."""

    def __init__(self, conn: sqlite3.Connection):
        self.conn = conn

    def __enter__(self):
        _begin(self.conn)
        return self.conn

    def __exit__(self, kind, value, tb):
        if kind is None:
            try:
                self.conn.execute("COMMIT")
                return False
            except sqlite3.Error as exc:
                kind, value = type(exc), exc
        if self.conn.in_transaction:
            self.conn.execute("ROLLBACK")
        if issubclass(kind, sqlite3.Error):  # the database's own refusals, named as the log's
            raise LogbookError(f"db: {value}") from value
        return False


def migrate(conn: sqlite3.Connection, target: int = SCHEMA_VERSION) -> int:
    """Bring the schema to ``target`` in one transaction; returns the version found."""
    if _retried(conn, "PRAGMA user_version").fetchone()[0] == target:
        return target
    with transaction(conn):  # read again under the write lock: another process may have migrated
        found = conn.execute("PRAGMA user_version").fetchone()[0]
        if found > SCHEMA_VERSION:
            raise LogbookError(f"db: schema version {found} is newer than this fuelplan's "
                               f"{SCHEMA_VERSION}; upgrade fuelplan")
        for version in range(found, target):
            MIGRATIONS[version](conn)
        if target > found:
            conn.execute(f"PRAGMA user_version = {int(target)}")
    return found


def connect(path: str | Path | None = None, *, migrate_to: int | None = SCHEMA_VERSION) -> sqlite3.Connection:
    """Open (creating when missing) the log at ``path`` (default :func:`default_path`), in WAL
    mode with foreign keys on, and migrate it to the current schema."""
    path = Path(path) if path is not None else default_path()
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        conn = sqlite3.connect(str(path), timeout=BUSY_TIMEOUT_S, isolation_level=None)
    except (OSError, sqlite3.Error) as exc:
        raise LogbookError(f"db: cannot open {path}: {exc}") from None
    try:
        conn.execute("PRAGMA foreign_keys = ON")
        _retried(conn, "PRAGMA journal_mode = WAL")
        if migrate_to is not None:
            migrate(conn, migrate_to)
    except sqlite3.DatabaseError as exc:
        conn.close()
        raise LogbookError(f"db: {path}: {exc}") from None
    except Exception:
        conn.close()
        raise
    return conn


# ---- flights as stored ------------------------------------------------------------------------

def _aircraft_json(ac: Aircraft) -> str:
    return json.dumps({"name": ac.name, "engine": ac.engine, "source": ac.source,
                       "constants": {k: float(v) for k, v in ac.constants.items()},
                       "ridge": ac.ridge})


def _aircraft_from_json(text: str) -> Aircraft:
    d = json.loads(text)
    return Aircraft(name=d["name"], engine=d["engine"], constants=d["constants"],
                    source=d.get("source", ""), ridge=d.get("ridge", {}))


def flight_inputs(flight: Flight) -> dict:
    """Everything :func:`fuelplan.plan` used, as JSON-able data (the aircraft's constants too)."""
    return {
        "title": flight.title, "mode": flight.mode,
        "aircraft": json.loads(_aircraft_json(flight.aircraft)),
        "service_ceiling": flight.service_ceiling,
        "departure_altitude": flight.departure_altitude, "departure_velocity": flight.departure_velocity,
        "arrival_altitude": flight.arrival_altitude, "arrival_velocity": flight.arrival_velocity,
        "landing_weight": flight.landing_weight,
        "altitude_nodes": flight.altitude_nodes if isinstance(flight.altitude_nodes, int) else list(flight.altitude_nodes),
        "velocity_nodes": flight.velocity_nodes if isinstance(flight.velocity_nodes, int) else list(flight.velocity_nodes),
        "distance_nodes": int(flight.distance_nodes),
        "climb_gradient": flight.climb_gradient, "two_percent": flight.two_percent,
        "waypoints": [{"distance": w.distance, "heading": w.heading, "variation": w.variation,
                       "weather": [asdict(x) for x in w.weather]} for w in flight.waypoints],
    }


def flight_from_inputs(inputs: dict) -> Flight:
    """The :class:`Flight` of :func:`flight_inputs`' data."""
    d = dict(inputs)
    ac = d.pop("aircraft")
    ac = Aircraft(name=ac["name"], engine=ac["engine"], constants=ac["constants"],
                  source=ac.get("source", ""), ridge=ac.get("ridge", {}))
    wps = tuple(Waypoint(w["distance"], w["heading"], w["variation"],
                         tuple(Weather(**x) for x in w["weather"])) for w in d.pop("waypoints"))
    return Flight(aircraft=ac, waypoints=wps, **d)


def aircraft_file_text(flight_toml_path: Path | None, name: str) -> str | None:
    """The text of the aircraft file a flight file names (beside it, as a path, or shipped),
    or None when there is no such file."""
    from ._data import data_path

    candidates = []
    if flight_toml_path is not None:
        candidates.append(flight_toml_path.parent / name)
    candidates += [Path(name), data_path("aircraft", f"{name}.toml")]
    for c in candidates:
        if c.suffix == ".toml" and c.is_file():
            return c.read_text()
    return None


def get_aircraft(conn: sqlite3.Connection, tail: str) -> Aircraft | None:
    """The registered type of ``tail`` (its constants as first logged), or None."""
    row = conn.execute("SELECT type_name, type_json FROM aircraft WHERE tail = ?", (tail,)).fetchone()
    if row is None:
        return None
    return _aircraft_from_json(row[1]) if row[1] else load_aircraft(row[0])


def add_flight(conn: sqlite3.Connection, tail: str, flight: Flight, plan_doc: dict, *, flight_toml: str,
               source: str | None = None, base_aircraft: Aircraft | None = None,
               fuel_factor: float = 1.0, type_toml: str | None = None, type_name: str | None = None) -> int:
    """Store a planned flight for ``tail`` (registering the tail on its first flight, with the
    flight's aircraft type); returns the flight id. ``plan_doc`` is the plan as
    :func:`fuelplan.export.plan_json` writes it; ``fuel_factor`` the tail's correction the plan
    was made with (1: none); ``base_aircraft`` the uncorrected type."""
    from . import __version__

    tail = tail_number(tail)
    base = base_aircraft or flight.aircraft
    segments = plan_doc["segments"]
    with transaction(conn):
        registered = get_aircraft(conn, tail)
        if registered is None:
            conn.execute("INSERT INTO aircraft (tail, type_name, type_toml, created_utc, type_json) "
                         "VALUES (?, ?, ?, ?, ?)",
                         (tail, type_name or base.name, type_toml, _now(), _aircraft_json(base)))
        elif registered.name != base.name:
            raise LogbookError(f"tail: {tail} is logged as a {registered.name}; the flight's aircraft is {base.name}")
        cur = conn.execute(
            "INSERT INTO flights (tail, created_utc, source, flight_toml, code_version, inputs_json, "
            "plan_json, fuel_factor, planned_fuel_lb, planned_time_min) VALUES (?,?,?,?,?,?,?,?,?,?)",
            (tail, _now(), source, flight_toml, __version__, json.dumps(flight_inputs(flight)),
             json.dumps(plan_doc), float(fuel_factor), float(sum(x["burn"] for x in segments)),
             float(sum(x["time"] for x in segments)) / 60.0))
        return int(cur.lastrowid)


def tail_number(tail) -> str:
    """A tail number as the log keeps it: stripped, upper case."""
    if not isinstance(tail, str) or not tail.strip():
        raise LogbookError(f"tail: {tail!r} is not a tail number")
    return tail.strip().upper()


def get_flight(conn: sqlite3.Connection, flight_id: int) -> dict:
    """One flight's row as a dict (inputs and plan decoded); a missing id is a LogbookError."""
    conn.row_factory = sqlite3.Row
    try:
        row = conn.execute("SELECT * FROM flights WHERE id = ?", (int(flight_id),)).fetchone()
    finally:
        conn.row_factory = None
    if row is None:
        raise LogbookError(f"flight_id: no flight {flight_id} in the log")
    d = dict(row)
    d["inputs"] = json.loads(d.pop("inputs_json"))
    d["plan"] = json.loads(d.pop("plan_json"))
    return d


def list_flights(conn: sqlite3.Connection) -> list[dict]:
    rows = conn.execute(
        "SELECT f.id, f.tail, f.created_utc, f.inputs_json, f.fuel_factor, f.planned_fuel_lb, "
        "f.planned_time_min, f.code_version, "
        "(SELECT count(*) FROM actuals a WHERE a.flight_id = f.id) FROM flights f ORDER BY f.id").fetchall()
    keys = ("flight_id", "tail", "created_utc", "title", "fuel_factor", "planned_fuel_lb",
            "planned_time_min", "code_version", "actual_points")
    return [dict(zip(keys, r[:3] + (json.loads(r[3])["title"],) + r[4:])) for r in rows]


# ---- actuals -------------------------------------------------------------------------------------

ACTUAL_COLUMNS = ("distance_nmi", "time_min", "fuel_used_lb")
OPTIONAL_COLUMNS = ("altitude_ft", "temperature_c", "wind_direction_deg", "wind_speed_kt")
FUEL_ON_BOARD = "fuel_on_board_lb"  #: instead of fuel_used_lb


@dataclass(frozen=True)
class Actual:
    """One recorded point: from the departure, distance (nmi), elapsed time (min), fuel used
    (lb); where observed, pressure altitude (ft), temperature (deg C), the true direction the
    wind blows from (deg) and its speed (kt)."""

    distance_nmi: float
    time_min: float
    fuel_used_lb: float
    altitude_ft: float | None = None
    temperature_c: float | None = None
    wind_direction_deg: float | None = None
    wind_speed_kt: float | None = None


def parse_actuals(text: str, source: str = "<actuals>", route_nmi: float | None = None) -> list[Actual]:
    """Validate the CSV text of a flight's actuals. Row numbers count the file's lines (the
    header is line 1); a bad value is refused naming its line and column."""
    reader = csv.DictReader(io.StringIO(text))
    header = [h.strip() for h in (reader.fieldnames or [])]
    # Fuel as used since the departure, or as on board (Table C-3, line 1489): then fuel used
    # is counted from the first row, which must be the departure.
    on_board = FUEL_ON_BOARD in header
    if on_board and "fuel_used_lb" in header:
        raise FlightInputError(f"{FUEL_ON_BOARD}: give fuel_used_lb or {FUEL_ON_BOARD}, not both "
                               f"({source}, line 1)")
    required = ("distance_nmi", "time_min", FUEL_ON_BOARD if on_board else "fuel_used_lb")
    for col in required:
        if col not in header:
            raise FlightInputError(f"{col}: missing column ({source}, line 1)")
    unknown = [h for h in header if h not in ACTUAL_COLUMNS + OPTIONAL_COLUMNS + (FUEL_ON_BOARD,)]
    if unknown:
        raise FlightInputError(f"{unknown[0]}: unknown column ({source}, line 1; columns: "
                               f"{', '.join(ACTUAL_COLUMNS + OPTIONAL_COLUMNS)} or {FUEL_ON_BOARD})")
    reader.fieldnames = header
    out: list[Actual] = []
    prev = None
    fob0 = None
    fuel_col = required[2]
    for row in reader:
        line = reader.line_num
        if None in row:
            raise FlightInputError(f"row {line}: more values than columns ({source})")
        values = {}
        for col in header:
            raw = row.get(col)
            raw = "" if raw is None else raw.strip()
            where = f"row {line}, column {col} ({source})"
            if raw == "":
                if col in required:
                    raise FlightInputError(f"{col}: missing value at {where}")
                values[col] = None
                continue
            try:
                x = float(raw)
            except ValueError:
                raise FlightInputError(f"{col}: {raw!r} is not a number at {where}") from None
            if not math.isfinite(x):
                raise FlightInputError(f"{col}: {raw!r} is not a finite number at {where}")
            if col in ("distance_nmi", "time_min", "fuel_used_lb", FUEL_ON_BOARD, "wind_speed_kt") and x < 0:
                raise FlightInputError(f"{col}: {raw} must not be negative at {where}")
            if col == "temperature_c" and x <= -273.15:
                raise FlightInputError(f"{col}: {raw} deg C is below absolute zero at {where}")
            try:  # the physical bounds of the column (validation.ACTUAL_ROW, issue 15)
                x = validate(x, ACTUAL_ROW.fields[col], (col,))
            except FlightInputError as exc:
                raise FlightInputError(f"{exc} at {where}") from None
            values[col] = x
        where = lambda col: f"row {line}, column {col} ({source})"  # noqa: E731
        if on_board:
            fob = values.pop(FUEL_ON_BOARD)
            if fob0 is None:
                if values["distance_nmi"] != 0.0:
                    raise FlightInputError(f"{FUEL_ON_BOARD}: the first row must be the departure "
                                           f"(distance_nmi 0) to count the fuel used from it, at {where('distance_nmi')}")
                fob0 = fob
            values["fuel_used_lb"] = fob0 - fob
        a = Actual(**values)
        if (a.wind_direction_deg is None) != (a.wind_speed_kt is None):
            col = "wind_speed_kt" if a.wind_speed_kt is None else "wind_direction_deg"
            raise FlightInputError(f"{col}: missing value at {where(col)}: wind needs direction and speed")
        if route_nmi is not None and a.distance_nmi > route_nmi + 1e-6:
            raise FlightInputError(f"distance_nmi: {a.distance_nmi} nmi is beyond the route's end "
                                   f"({route_nmi} nmi) at {where('distance_nmi')}")
        if prev is not None:
            if a.distance_nmi < prev.distance_nmi:
                raise FlightInputError(f"distance_nmi: {a.distance_nmi} goes back from {prev.distance_nmi} nmi "
                                       f"at {where('distance_nmi')}")
            if a.time_min < prev.time_min:
                raise FlightInputError(f"time_min: {a.time_min} goes back from {prev.time_min} min "
                                       f"at {where('time_min')}")
            if a.fuel_used_lb < prev.fuel_used_lb:
                if on_board:
                    raise FlightInputError(f"{FUEL_ON_BOARD}: {fob0 - a.fuel_used_lb} rises from "
                                           f"{fob0 - prev.fuel_used_lb} lb at {where(fuel_col)}")
                raise FlightInputError(f"fuel_used_lb: {a.fuel_used_lb} decreases from {prev.fuel_used_lb} lb "
                                       f"at {where('fuel_used_lb')}")
        out.append(a)
        prev = a
    if not out:
        raise FlightInputError(f"actuals: no rows in {source}")
    return out


def read_actuals(path: str | Path, route_nmi: float | None = None) -> list[Actual]:
    text, path = read_text(path, "actuals")
    return parse_actuals(text, str(path), route_nmi)


def add_actuals(conn: sqlite3.Connection, flight_id: int, actuals: Sequence[Actual], *,
                source: str | None = None, progress: Callable[[int], None] | None = None) -> int:
    """Store a flight's actuals in one transaction, replacing any stored before; returns the
    number of rows. ``progress(i)`` is called every 1000 rows (tests use it to kill a writer)."""
    cols = ACTUAL_COLUMNS + OPTIONAL_COLUMNS
    sql = f"INSERT INTO actuals (flight_id, seq, {', '.join(cols)}) VALUES ({', '.join('?' * (len(cols) + 2))})"
    with transaction(conn):
        if conn.execute("SELECT 1 FROM flights WHERE id = ?", (int(flight_id),)).fetchone() is None:
            raise LogbookError(f"flight_id: no flight {flight_id} in the log")
        conn.execute("DELETE FROM actuals WHERE flight_id = ?", (int(flight_id),))
        batch = []
        for i, a in enumerate(actuals, start=1):
            batch.append((int(flight_id), i) + tuple(getattr(a, c) for c in cols))
            if i % 1000 == 0:
                conn.executemany(sql, batch)
                batch = []
                if progress is not None:
                    progress(i)
        conn.executemany(sql, batch)
        conn.execute("INSERT INTO imports (flight_id, created_utc, source, rows) VALUES (?,?,?,?)",
                     (int(flight_id), _now(), source, len(actuals)))
    return len(actuals)


def get_actuals(conn: sqlite3.Connection, flight_id: int) -> list[Actual]:
    cols = ACTUAL_COLUMNS + OPTIONAL_COLUMNS
    rows = conn.execute(f"SELECT {', '.join(cols)} FROM actuals WHERE flight_id = ? ORDER BY seq",
                        (int(flight_id),)).fetchall()
    return [Actual(*r) for r in rows]


def tail_flights(conn: sqlite3.Connection, tail: str) -> list[int]:
    return [r[0] for r in conn.execute("SELECT id FROM flights WHERE tail = ? ORDER BY id", (tail_number(tail),))]


# ---- corrections -----------------------------------------------------------------------------

def store_correction(conn: sqlite3.Connection, tail: str, fuel_factor: float, std_error: float,
                     n_legs: int, flights: Iterable[int]) -> int:
    from . import __version__

    tail = tail_number(tail)
    with transaction(conn):
        if conn.execute("SELECT 1 FROM aircraft WHERE tail = ?", (tail,)).fetchone() is None:
            raise LogbookError(f"tail: {tail} is not in the log")
        cur = conn.execute(
            "INSERT INTO corrections (tail, created_utc, fuel_factor, std_error, n_legs, flights, code_version) "
            "VALUES (?,?,?,?,?,?,?)",
            (tail, _now(), float(fuel_factor), None if not math.isfinite(std_error) else float(std_error),
             int(n_legs), json.dumps(list(flights)), __version__))
        return int(cur.lastrowid)


def corrections(conn: sqlite3.Connection, tail: str) -> list[dict]:
    """The tail's correction history, oldest first."""
    keys = ("id", "created_utc", "kind", "fuel_factor", "std_error", "n_legs", "flights", "code_version")
    rows = conn.execute(f"SELECT {', '.join(keys)} FROM corrections WHERE tail = ? ORDER BY id",
                        (tail_number(tail),)).fetchall()
    return [dict(zip(keys, r), flights=json.loads(r[6])) for r in rows]


def check_integrity(conn: sqlite3.Connection) -> str:
    return conn.execute("PRAGMA integrity_check").fetchone()[0]

