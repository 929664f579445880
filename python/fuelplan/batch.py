"""Batch planning on Dask (issue 14): many flights, or one flight swept over landing weight,
node counts, ..., planned on a ``dask.distributed`` cluster, one result row a case.

A SPEC is a TOML file::

    flights = ["fixtures/flights/*.toml"]    # paths, globs or directories, relative to the SPEC
    [sweep]                                  # optional: every flight at every combination
    landing_weight = [10800.0, 11250.0, 11700.0]
    distance_nodes = [10, 20]

Cases come in SPEC order: the flights in the order listed (a glob's or a directory's files
sorted by name, a file matched twice planned once), and for each flight the product of the
sweep's lists in the order the keys are written, the last key varying fastest. The SPEC is
checked whole before anything starts (:func:`load_spec`); a case that then fails (a flight
file with a bad value, a landing weight below OEW, an infeasible flight) gives a row with
``status = "error"`` and the message, and the batch goes on.

Grouping (:func:`group_cases`). Dask's scheduler costs about a millisecond a task and one
Appendix D plan about 0.3 ms, so cases are grouped into tasks of many plans. A case's cost is
estimated from its node counts, ``t = 50 us + 35 ns * M*N*P*sqrt(M*N)`` (within 1.5x of the
measured solve from 10x10x10 to 50x30x200 nodes, docs/performance.md); with T the batch's
total and W the cluster's worker threads, a task aims at ``tau = T / (4 W)`` clamped to
0.1 s .. 1 s (a few tasks a worker, so that the workers finish together, no task shorter
than the scheduler's overhead makes worthwhile nor longer than a second of progress lost if
its worker dies); the batch is cut into ``k = ceil(T / tau)`` contiguous runs of cases of
nearly equal estimated cost, k rounded up to a multiple of W (and at most one task a case).

A small batch is planned in this process, by the same code, without a cluster: with a
client, when T is below ``min_cluster_seconds`` (0.05 s: a round trip to the scheduler costs
more); on the command line without ``--scheduler``, when starting a LocalCluster (about
2 s on the 2-core machine of docs/performance.md) would cost more than it saves,
``T * (1 - 1/W) < 2 s`` (so ``--workers 1`` always plans in-process).

Results (:data:`COLUMNS`): ``case`` (0-based, SPEC order), ``flight`` (the file as the SPEC
names it: absolute where the SPEC's entry is, else relative to the SPEC; a Flight's title), one column per swept key, ``fuel_lb`` (W(1,1,1) less the
landing weight W(1,1,P), lb), ``time_min`` (the optimum path's flight time, min),
``departure_weight`` (W(1,1,1), lb), ``iop`` and ``iflag`` (IOP and IFLAG along the optimum
path, nodes 1..P-1, as one string of space-separated integers), ``burn_evaluations``,
``mtow_exceeded``, ``status`` (``ok`` or ``error``) and ``error`` (empty when ok). A flight
file's ``[[updates]]`` and ``departure_weight`` are applied as ``fuelplan plan`` applies
them (they do not change these columns, which describe the optimum path).
"""

from __future__ import annotations

import dataclasses
import glob as _glob
import itertools
import math
import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping, Sequence

from ._extras import require
from .aircraft import tomllib
from .errors import FlightInputError, FuelplanError
from .flight import MODES, Flight, Update, plan
from .flightfile import FlightFile, _Lines, load_flight_file

__all__ = ["Case", "Spec", "SweepKey", "SWEEP_KEYS", "COLUMNS", "BatchRun", "load_spec", "parse_spec",
           "spec_cases", "check_sweep", "plan_many", "plan_cases", "plan_chunk", "estimate_seconds",
           "group_cases", "run_spec", "default_workers"]

#: The result columns before and after the swept keys' columns.
COLUMNS_BEFORE = ("case", "flight")
COLUMNS = ("fuel_lb", "time_min", "departure_weight", "iop", "iflag", "burn_evaluations",
           "mtow_exceeded", "status", "error")

#: Below this estimated work (s) a batch given a client is planned in this process.
MIN_CLUSTER_SECONDS = 0.05
#: The cost of starting and stopping a LocalCluster (s), for the command line's choice.
LOCAL_CLUSTER_SECONDS = 2.0
TASK_SECONDS = (0.1, 1.0)
TASKS_PER_WORKER = 4


# ----------------------------------------------------------------------------- the sweep

def _number(key: str, value, positive: bool = True) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise FlightInputError(f"{key}: {value!r} is not a number")
    if not math.isfinite(value) or (positive and value <= 0):
        raise FlightInputError(f"{key}: {value!r} must be a positive number")
    return float(value)


def _nonnegative(key: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise FlightInputError(f"{key}: {value!r} is not a finite number")
    if value < 0:
        raise FlightInputError(f"{key}: {value!r} must not be negative")
    return float(value)


def _count(key: str, value) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise FlightInputError(f"{key}: {value!r} is not a count")
    if value < 2:
        raise FlightInputError(f"{key}: {value!r} nodes; at least 2")
    return value


def _mode(key: str, value) -> str:
    if value not in MODES:
        raise FlightInputError(f"{key}: {value!r} is not one of {sorted(MODES)}")
    return value


def _field(name: str) -> Callable[[Flight, Any], Flight]:
    def apply(flight: Flight, value) -> Flight:
        return dataclasses.replace(flight, **{name: value})
    return apply


@dataclass(frozen=True)
class SweepKey:
    """One key a ``[sweep]`` may name: how a value is checked (before anything starts) and
    how it is applied to a :class:`~fuelplan.Flight` (in the worker)."""

    check: Callable[[str, Any], Any]
    apply: Callable[[Flight, Any], Flight]
    unit: str


#: The keys a sweep may name. A new key (a cost index, forecast bulletins) is one entry here.
SWEEP_KEYS: dict[str, SweepKey] = {
    "landing_weight": SweepKey(_number, _field("landing_weight"), "lb"),
    "service_ceiling": SweepKey(_number, _field("service_ceiling"), "ft"),
    "mode": SweepKey(_mode, _field("mode"), ""),
    "cost_index": SweepKey(_nonnegative, _field("cost_index"), "lb/h"),  # issue 10
    "altitude_nodes": SweepKey(_count, _field("altitude_nodes"), "count M"),
    "velocity_nodes": SweepKey(_count, _field("velocity_nodes"), "count N"),
    "distance_nodes": SweepKey(_count, _field("distance_nodes"), "count P"),
}

#: Keys the issue names that fuelplan cannot sweep yet, and why.
NOT_YET = {
    "bulletins": "fuelplan decodes FB bulletins (fuelplan winds) but puts none on a flight's waypoints yet",
}


def check_sweep(sweep: Mapping[str, Any], lines: _Lines | None = None) -> dict[str, list]:
    """The sweep's lists, each value checked; FlightInputError naming ``sweep.KEY``."""
    where = (lambda key: f" ({lines.of(key)})") if lines is not None else (lambda key: "")
    if not isinstance(sweep, Mapping):
        raise FlightInputError(f"sweep: should be a table{where('sweep')}")
    if not sweep:
        raise FlightInputError(f"sweep: empty; name at least one key ({', '.join(SWEEP_KEYS)}) "
                               f"or leave the table out{where('sweep')}")
    out = {}
    for key, values in sweep.items():
        if key in NOT_YET:
            raise FlightInputError(f"sweep.{key}: not supported yet: {NOT_YET[key]}{where(key)}")
        if key not in SWEEP_KEYS:
            raise FlightInputError(f"sweep.{key}: unknown key; one of {', '.join(SWEEP_KEYS)}{where(key)}")
        if isinstance(values, (str, bytes)) or not isinstance(values, Sequence):
            raise FlightInputError(f"sweep.{key}: {values!r} should be a list{where(key)}")
        if not values:
            raise FlightInputError(f"sweep.{key}: an empty list{where(key)}")
        try:
            out[key] = [SWEEP_KEYS[key].check(f"sweep.{key}[{i}]", v) for i, v in enumerate(values)]
        except FlightInputError as exc:
            raise FlightInputError(f"{exc}{where(key)}") from None
    return out


# ----------------------------------------------------------------------------- the SPEC

@dataclass(frozen=True)
class Case:
    """One plan of a batch: a flight (or the error loading it) and the swept values."""

    label: str                       #: the ``flight`` column
    flight: Flight | None            #: None when the flight file could not be loaded
    values: tuple[tuple[str, Any], ...] = ()
    load_error: str = ""
    updates: tuple[Update, ...] = ()
    departure_weight: float | None = None


@dataclass(frozen=True)
class Spec:
    """A checked SPEC: the flight files (in order) and the sweep."""

    source: str
    files: tuple[Path, ...]
    labels: tuple[str, ...]
    sweep: dict[str, list]


_SPEC_KEYS = ("flights", "sweep")
_GLOB = set("*?[")


def parse_spec(text: str, source: str = "<spec>", base: Path | None = None) -> Spec:
    """A :class:`Spec` from a SPEC's text; paths are relative to ``base``. Every check is
    made here: an unknown key, an empty or ill-typed sweep, a file that does not exist, a
    glob or directory that matches no file: FlightInputError naming the key."""
    base = Path(".") if base is None else base
    lines = _Lines(text, source)
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise FlightInputError(f"{source}: not valid TOML: {exc}") from None
    for key in doc:
        if key not in _SPEC_KEYS:
            raise FlightInputError(f"{key}: unknown key; a SPEC has {' and '.join(_SPEC_KEYS)} ({lines.of(key)})")
    if "flights" not in doc:
        raise FlightInputError(f"flights: missing key ({source})")
    entries = doc["flights"]
    if isinstance(entries, str):
        entries = [entries]
    if not isinstance(entries, list):
        raise FlightInputError(f"flights: {entries!r} should be a list of paths ({lines.of('flights')})")
    if not entries:
        raise FlightInputError(f"flights: an empty list ({lines.of('flights')})")
    files: list[Path] = []
    labels: dict[Path, str] = {}
    for i, entry in enumerate(entries):
        key = f"flights[{i}]"
        if not isinstance(entry, str) or not entry:
            raise FlightInputError(f"{key}: {entry!r} should be a path or a glob ({lines.of('flights')})")
        path = base / entry
        if _GLOB & set(entry):
            found = sorted(Path(p) for p in _glob.glob(str(path), recursive=True) if Path(p).is_file())
            if not found:
                raise FlightInputError(f"{key}: {entry!r} matches no file (in {base}) ({lines.of('flights')})")
        elif path.is_dir():
            found = sorted(path.glob("*.toml"))
            if not found:
                raise FlightInputError(f"{key}: the directory {entry!r} holds no .toml file ({lines.of('flights')})")
        elif path.is_file():
            found = [path]
        else:
            raise FlightInputError(f"{key}: no file {entry!r} (in {base}) ({lines.of('flights')})")
        for p in found:  # the label: as the SPEC wrote it, absolute or relative to the SPEC
            resolved = p.resolve()
            if resolved not in labels:
                files.append(resolved)
                labels[resolved] = (resolved.as_posix() if Path(entry).is_absolute()
                                    else Path(os.path.relpath(p, base)).as_posix())
    sweep = check_sweep(doc["sweep"], lines) if "sweep" in doc else {}
    return Spec(source, tuple(files), tuple(labels[p] for p in files), sweep)


def load_spec(path: str | Path) -> Spec:
    """A :class:`Spec` from a SPEC file (see :func:`parse_spec`)."""
    path = Path(path)
    try:
        text = path.read_text()
    except (FileNotFoundError, IsADirectoryError):
        raise FlightInputError(f"spec: no file {path}") from None
    return parse_spec(text, str(path), base=path.parent)


def _case_rows(label: str, file: FlightFile | None, error: str, sweep: dict[str, list]) -> list[Case]:
    flight = file.flight if file is not None else None
    updates = tuple(file.updates) if file is not None else ()
    departure_weight = file.departure_weight if file is not None else None
    keys = list(sweep)
    return [Case(label, flight, tuple(zip(keys, combo)), error, updates, departure_weight)
            for combo in itertools.product(*(sweep[k] for k in keys))]


def _load(path) -> tuple[FlightFile | None, str]:
    try:
        return load_flight_file(path), ""
    except FuelplanError as exc:
        return None, str(exc)


def spec_cases(spec: Spec) -> list[Case]:
    """The cases of a SPEC in SPEC order; each flight file is read once, here. A file that
    cannot be read as a flight gives error cases, not an exception."""
    cases: list[Case] = []
    for path, label in zip(spec.files, spec.labels):
        cases += _case_rows(label, *_load(path), spec.sweep)
    return cases


# ----------------------------------------------------------------------------- planning

def estimate_seconds(m: int, n: int, p: int) -> float:
    """The estimated solve time (s) of a plan of M x N x P nodes (module docstring)."""
    return 50e-6 + 35e-9 * m * n * p * math.sqrt(m * n)


def _case_seconds(case: Case) -> float:
    if case.flight is None:
        return 0.0
    counts = {"altitude_nodes": case.flight.m, "velocity_nodes": case.flight.n,
              "distance_nodes": int(case.flight.distance_nodes)}
    for key, value in case.values:
        if key in counts:
            counts[key] = value
    return estimate_seconds(*counts.values())


def group_cases(costs: Sequence[float], workers: int) -> list[range]:
    """Contiguous runs of case indices, one a task, of nearly equal estimated cost (s).

    ``tau = clamp(T / (4 W), 0.1 s, 1 s)``, ``k = ceil(T / tau)`` rounded up to a multiple of
    W, at most one run a case."""
    n = len(costs)
    if n == 0:
        return []
    workers = max(1, int(workers))
    total = float(sum(costs))
    lo, hi = TASK_SECONDS
    tau = min(hi, max(lo, total / (TASKS_PER_WORKER * workers)))
    k = max(1, math.ceil(total / tau - 1e-9))
    k = min(n, workers * math.ceil(k / workers))
    # cut where the cumulative cost crosses j * T / k
    bounds = [0]
    acc = 0.0
    j = 1
    for i, c in enumerate(costs):
        acc += c
        while j < k and acc >= j * total / k * (1.0 - 1e-9) and i + 1 > bounds[-1]:
            bounds.append(i + 1)
            j += 1
    if bounds[-1] != n:
        bounds.append(n)
    return [range(a, b) for a, b in zip(bounds, bounds[1:]) if b > a]


def _path_string(values) -> str:
    return " ".join(map(str, values.tolist()))


def _plan_case(case: Case) -> dict:
    row: dict[str, Any] = {"flight": case.label}
    row.update(case.values)
    nan = float("nan")
    row.update(fuel_lb=nan, time_min=nan, departure_weight=nan, iop="", iflag="",
               burn_evaluations=0, mtow_exceeded=False, status="error", error=case.load_error)
    if case.flight is None:
        return row
    try:
        flight = case.flight
        for key, value in case.values:
            flight = SWEEP_KEYS[key].apply(flight, value)
        result = plan(flight, updates=case.updates, departure_weight=case.departure_weight)
    except FuelplanError as exc:
        row["error"] = str(exc)
        return row
    except Exception as exc:  # noqa: BLE001  (a case never stops the batch)
        row["error"] = f"{type(exc).__name__}: {exc}"
        return row
    row.update(fuel_lb=result.departure_weight - result.arrival_weight,
               time_min=float(result.segment_time.sum()) / 60.0,
               departure_weight=result.departure_weight,
               iop=_path_string(result.iop_path), iflag=_path_string(result.iflag_path),
               burn_evaluations=result.burn_evaluations, mtow_exceeded=result.mtow_exceeded,
               status="ok", error="")
    return row


def plan_chunk(chunk: Sequence[tuple[int, Case]]) -> list[dict]:
    """One task: plan each ``(index, case)`` of the chunk; never raises for a case."""
    rows = []
    for index, case in chunk:
        row = _plan_case(case)
        row["case"] = index
        rows.append(row)
    return rows


def _error_rows(chunk, message: str) -> list[dict]:
    rows = []
    for index, case in chunk:
        row = _plan_case(dataclasses.replace(case, flight=None, load_error=message))
        row["case"] = index
        rows.append(row)
    return rows


def _fetch(client, futures) -> dict:
    """The results of finished futures by key; an exception in place of one that cannot be
    fetched (tried twice)."""
    if not futures:
        return {}
    try:
        return dict(zip((f.key for f in futures), client.gather(futures)))
    except Exception:  # noqa: BLE001  one by one, once more
        out = {}
        for f in futures:
            try:
                out[f.key] = f.result()
            except Exception as exc:  # noqa: BLE001
                out[f.key] = exc
        return out


def _progress(total: int, enabled: bool):
    if not enabled:
        return None
    tqdm = require("tqdm", "batch", "the batch progress bar").tqdm
    return tqdm(total=total, unit="plan", file=sys.stderr, desc="fuelplan batch", leave=False)


def _frame(rows: list[dict], keys: Sequence[str]):
    pd = require("pandas", "batch", "batch planning")

    rows.sort(key=lambda r: r["case"])
    columns = list(COLUMNS_BEFORE) + list(keys) + list(COLUMNS)
    return pd.DataFrame(rows, columns=columns)


def _workers(client) -> int:
    return max(1, sum(client.nthreads().values()))


def plan_cases(cases: Sequence[Case], client=None, *, progress: bool | None = None,
               min_cluster_seconds: float = MIN_CLUSTER_SECONDS, stats: dict | None = None):
    """Plan ``cases`` and return a DataFrame, one row a case, in the order given.

    With ``client`` (a ``dask.distributed.Client``) the grouped tasks run on its cluster,
    unless the batch's estimated work is below ``min_cluster_seconds``; without, in this
    process. ``progress``: a tqdm bar on standard error (default: when the estimated work
    per worker is above 2 s). ``stats``, if given, receives how the batch was run."""
    keys: list[str] = []
    for case in cases:
        for key, _ in case.values:
            if key not in keys:
                keys.append(key)
    costs = [_case_seconds(c) for c in cases]
    total = sum(costs)
    use_cluster = client is not None and total >= min_cluster_seconds
    nworkers = _workers(client) if use_cluster else 1
    runs = group_cases(costs, nworkers)
    chunks = [[(i, cases[i]) for i in r] for r in runs]
    if progress is None:
        progress = total / nworkers > 2.0
    bar = _progress(len(cases), progress)
    rows: list[dict] = []
    failed_tasks = 0
    if use_cluster:
        as_completed = require("distributed", "batch", "batch planning on Dask").as_completed

        futures = client.map(plan_chunk, chunks, pure=False)
        index = {f.key: c for f, c in zip(futures, chunks)}
        # Results are fetched here, a batch of finished tasks at a time, not by as_completed's
        # own with_results (which fetches each in the client's event loop and, when one fetch
        # fails inside the comm layer, never yields that task: the batch would hang).
        for done in as_completed(futures).batches():
            results = _fetch(client, [f for f in done if f.status == "finished"])
            for future in done:
                chunk = index[future.key]
                if future.status == "finished":
                    result = results.get(future.key)
                elif future.status == "error":
                    result = future.exception()
                else:  # cancelled, or lost with the client's connection
                    result = RuntimeError(f"the task was {future.status}")
                if isinstance(result, BaseException) or result is None:
                    # a task whose worker kept dying (KilledWorker), or whose result was lost
                    failed_tasks += 1
                    rows += _error_rows(chunk, f"task failed: {type(result).__name__}: {result}")
                else:
                    rows += result
                if bar is not None:
                    bar.update(len(chunk))
                future.release()
    else:
        for chunk in chunks:
            rows += plan_chunk(chunk)
            if bar is not None:
                bar.update(len(chunk))
    if bar is not None:
        bar.close()
    if stats is not None:
        stats.update(cluster=use_cluster, workers=nworkers, tasks=len(chunks),
                     estimated_seconds=total, failed_tasks=failed_tasks)
    return _frame(rows, keys)


def plan_many(flights: Iterable[Flight | FlightFile | str | os.PathLike], client=None, *,
              sweep: Mapping[str, Sequence] | None = None, **kwargs):
    """Plan many flights, with Dask when ``client`` is given, and return a pandas DataFrame,
    one row a flight (a flight per combination of ``sweep``), in the order given.

    ``flights``: :class:`~fuelplan.Flight` or :class:`~fuelplan.FlightFile` objects or
    flight-file paths (a file's ``[[updates]]`` and ``departure_weight`` are applied). ``client``: a
    ``dask.distributed.Client``; None plans in this process. ``sweep``: as a SPEC's
    ``[sweep]``, e.g. ``{"landing_weight": [10800.0, 11700.0]}``. A failing flight gives a
    row with ``status = "error"``; see :data:`COLUMNS` and the module docstring for the
    columns. Other keywords go to :func:`plan_cases`."""
    checked = check_sweep(sweep) if sweep is not None else {}
    cases: list[Case] = []
    for item in flights:
        if isinstance(item, Flight):
            cases += _case_rows(item.title, FlightFile(item), "", checked)
        elif isinstance(item, FlightFile):
            cases += _case_rows(item.source or item.flight.title, item, "", checked)
        else:
            cases += _case_rows(str(item), *_load(item), checked)
    return plan_cases(cases, client, **kwargs)


# ----------------------------------------------------------------------------- a SPEC's run

@dataclass(frozen=True)
class BatchRun:
    """A SPEC planned: the rows, and how (for the summary)."""

    rows: Any                 #: pandas.DataFrame, one row a case (COLUMNS)
    wall_s: float             #: s, from the first flight file read to the last row
    how: str                  #: "in-process", "LocalCluster of N worker processes", "scheduler ADDRESS"
    tasks: int

    @property
    def cases(self) -> int:
        return len(self.rows)

    @property
    def failures(self) -> int:
        return int((self.rows["status"] != "ok").sum())


def default_workers() -> int:
    """One worker a core this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover
        return os.cpu_count() or 1


def run_spec(spec: Spec, *, workers: int | None = None, scheduler: str | None = None,
             progress: bool | None = None) -> BatchRun:
    """Plan a checked SPEC: on the cluster at ``scheduler`` (left as it is), else on a
    LocalCluster of ``workers`` processes (default one a core) started and shut down here,
    unless the batch is too small to gain from one (module docstring): then in-process."""
    if workers is not None and (isinstance(workers, bool) or workers < 1):
        raise FlightInputError(f"--workers: {workers} should be at least 1")
    require("pandas", "batch", "batch planning")  # imported before the clock starts
    t0 = time.perf_counter()
    cases = spec_cases(spec)
    nworkers = workers if workers is not None else default_workers()
    total = sum(_case_seconds(c) for c in cases)
    stats: dict = {}
    cluster = client = None
    how = "in-process"
    try:
        if scheduler is not None or total * (1.0 - 1.0 / nworkers) >= LOCAL_CLUSTER_SECONDS:
            distributed = require("distributed", "batch", "batch planning on Dask")
            if scheduler is not None:
                try:
                    client = distributed.Client(scheduler)
                except (OSError, TimeoutError, ValueError) as exc:
                    raise FuelplanError(f"--scheduler: no cluster at {scheduler!r}: {exc}") from None
                how = f"scheduler {scheduler}"
            else:
                import logging

                cluster = distributed.LocalCluster(
                    n_workers=nworkers, threads_per_worker=1, processes=True,
                    dashboard_address="127.0.0.1:0", silence_logs=logging.ERROR)
                client = distributed.Client(cluster)
                how = f"LocalCluster of {nworkers} worker processes"
        rows = plan_cases(cases, client, progress=progress, stats=stats,
                          min_cluster_seconds=0.0 if client is not None else MIN_CLUSTER_SECONDS)
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    return BatchRun(rows, time.perf_counter() - t0, how, stats.get("tasks", 0))
