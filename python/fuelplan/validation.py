"""One validation layer for every input fuelplan reads: files, API calls and prompts.

Every format is a *schema*: a table of :class:`Rule` objects, one a key, nested as the data
is (a table of rules for a TOML table, one rule for every item of a list). :func:`validate`
walks a document against its schema and returns the cleaned values (numbers as floats,
counts as ints) or raises :class:`~fuelplan.FlightInputError` whose message starts with the
full path of the offending key (``waypoints[2].weather[1].temperature``), shows the value
shortened to :data:`MAX_SHOWN` characters, says what is wrong, and ends with the file's
line when the document came from a file (:class:`Locator`). The same rules check the
dataclasses of the API (:func:`check_fields`) and the answers of the Apple II session.

Physical bounds that depend on the aircraft or on the flight (``OEW``, ``MTOW``, ``VS``,
``VNE``, the service ceiling, the number of distance nodes) are named in a rule as strings
and looked up in a context dictionary when the document is checked (:func:`context`); a
bound whose context is not known yet is skipped, and checked again where it is.

A table-driven validator of our own rather than pydantic: the rules need bounds taken from
another document (the aircraft), messages in one fixed form with the file's line, integers
beyond float range and values shortened, and nothing at run time beyond the standard
library; each of those would be a custom validator in pydantic. How to add a format:
docs/errors.md, "Adding a format".
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from numbers import Integral, Real
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from .errors import FlightInputError

__all__ = [
    "Rule", "Number", "Integer", "Text", "Table", "Array", "Boolean", "CountOrList",
    "validate", "check_fields", "check_value", "context", "shorten", "format_path",
    "Locator", "read_text", "MAX_SHOWN",
    "ALTITUDE_MIN", "ALTITUDE_MAX", "WIND_SPEED_MAX", "TEMPERATURE_BAND", "TEMPERATURE_MIN",
    "TEMPERATURE_MAX", "DISTANCE_MAX", "LEG_MIN", "isa_temperature",
    "FLIGHT_FILE", "AIRCRAFT_FILE", "UPDATE", "UPDATES", "WEATHER", "WAYPOINT", "FLIGHT_API",
    "HANDBOOK_ROW", "ACTUAL_ROW", "PATH_NAME_MAX", "DEFAULT_MEMORY_LIMIT", "grid_memory", "check_memory",
    "parse_size", "decode",
]

#: The longest value a message shows (longer ones are cut, with their length).
MAX_SHOWN = 40
#: The longest file name accepted (most file systems allow 255 bytes a component).
PATH_NAME_MAX = 4096
#: The largest input file read (bytes): far above any flight, aircraft or table file.
MAX_FILE_BYTES = 16 << 20

# ---------------------------------------------------------------- physical bounds
# FIDELITY F-65: the report states none of these bands; they are the atmosphere its
# equations model (A-14, A-15, step 5) and the weather that exists, chosen so that every
# printed case (Appendix D, Tables B-2/B-4, E.3.1) lies well inside.
#: Altitudes (density or pressure, ft): from below the lowest airfield (-1,266 ft) to the
#: top of the isothermal layer that A-15 models (20 km = 65,617 ft, rounded down).
ALTITUDE_MIN = -2000.0
ALTITUDE_MAX = 65000.0
#: Wind speed (kt): above the strongest jet streams measured (about 250 kt).
WIND_SPEED_MAX = 300.0
#: Temperature (deg F): within TEMPERATURE_BAND of the standard atmosphere at the weather's
#: altitude (59 F - 0.003566 F/ft h up to 36,089 ft, -69.7 F above; Section 4.3 step 5),
#: and within TEMPERATURE_MIN..TEMPERATURE_MAX whatever the altitude.
TEMPERATURE_BAND = 100.0
TEMPERATURE_MIN = -150.0
TEMPERATURE_MAX = 150.0
#: Waypoint distance (nmi): half the Earth's circumference, the longest great-circle route.
DISTANCE_MAX = 10800.0
#: Shortest leg between two waypoints (nmi): shorter legs make zero-length segments.
LEG_MIN = 0.1
#: Density (slug/ft^3) a fuel-model call accepts: above 0, below the coldest sea-level air.
DENSITY_MAX = 0.004
#: Fastest speed any aircraft constant or segment may have (kt).
SPEED_MAX = 1000.0
#: Heaviest aircraft (lb).
WEIGHT_MAX = 1.0e6


def isa_temperature(h):
    """Standard-atmosphere temperature (deg F) at altitude h (ft): Section 4.3 step 5's lapse
    0.003566 F/ft from 59 F, constant -69.7 F above the tropopause at 36,089 ft."""
    return np.maximum(59.0 - 0.003566 * np.asarray(h, dtype=np.float64), 59.0 - 0.003566 * 36089.0)


# ---------------------------------------------------------------------- messages

def shorten(value: Any) -> str:
    """``repr(value)``, cut to :data:`MAX_SHOWN` characters with the full length said."""
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 128:
        digits = len(str(abs(value)))
        return f"{str(value)[:12]}... ({digits} digits)"
    try:
        text = repr(value)
    except Exception:  # pragma: no cover - a repr that fails
        text = f"<{type(value).__name__}>"
    if len(text) > MAX_SHOWN:
        return f"{text[:MAX_SHOWN - 10]}... ({len(text)} characters)"
    return text


def format_path(path: Sequence) -> str:
    """('waypoints', 2, 'weather', 1, 'temperature') -> 'waypoints[2].weather[1].temperature'."""
    out = ""
    for part in path:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out


def toml_error(source: str, exc: Exception) -> FlightInputError:
    """tomllib's message (it names the line and column), on one line and bounded."""
    text = " ".join(str(exc).split())
    return FlightInputError(f"{source}: not valid TOML: {text[:200]}")


def _fail(path, value, problem: str, locator: "Locator | None", *, show: bool = True) -> None:
    where = f" ({locator.where(path)})" if locator is not None else ""
    name = format_path(path) or "input"
    shown = f"{shorten(value)} " if show else ""
    raise FlightInputError(f"{name}: {shown}{problem}{where}")


# ---------------------------------------------------------------------- rules

@dataclass(frozen=True)
class Rule:
    """How one key is checked.

    kind: "number", "integer", "text", "boolean", "table", "array", "count_or_list".
    lo, hi: bounds, a number, the name of a context value ("OEW", "ceiling", ...) or a
    function of the context; lo_open / hi_open make them strict. unit: said in messages.
    fields: for a table, its keys' rules (unknown keys are refused unless ``extra``).
    item: for an array, the rule of every item; min_items, max_items (numbers or context
    names). choices: the allowed texts. max_len: for texts. check: a function
    (value, document, context) -> problem text or None, for rules across keys.
    why: where the bound comes from, said in the message.
    """

    kind: str
    required: bool = True
    lo: Any = None
    hi: Any = None
    lo_open: bool = False
    hi_open: bool = False
    unit: str = ""
    fields: Mapping[str, "Rule"] | None = None
    item: "Rule | None" = None
    min_items: Any = None
    max_items: Any = None
    choices: tuple | None = None
    max_len: int | None = None
    check: Callable | None = None
    extra: "bool | Rule" = False
    why: str = ""
    doc: str = ""
    count: "Rule | None" = None   # count_or_list: the rule of the count


def Number(lo=None, hi=None, unit="", **kw) -> Rule:
    return Rule("number", lo=lo, hi=hi, unit=unit, **kw)


def Integer(lo=None, hi=None, **kw) -> Rule:
    return Rule("integer", lo=lo, hi=hi, **kw)


def Text(**kw) -> Rule:
    return Rule("text", **kw)


def Boolean(**kw) -> Rule:
    return Rule("boolean", **kw)


def Table(fields: Mapping[str, Rule], **kw) -> Rule:
    return Rule("table", fields=fields, **kw)


def Array(item: Rule, min_items=None, max_items=None, **kw) -> Rule:
    return Rule("array", item=item, min_items=min_items, max_items=max_items, **kw)


def CountOrList(count: Rule, item: Rule, **kw) -> Rule:
    return Rule("count_or_list", count=count, item=item, **kw)


def _bound(spec, ctx: Mapping):
    if spec is None:
        return None
    if callable(spec):
        return spec(ctx)
    if isinstance(spec, str):
        return ctx.get(spec)
    return spec


_BOUND_NAMES = {"OEW": "the operating empty weight OEW", "MTOW": "the maximum takeoff weight MTOW",
                "VS": "the stall speed VS", "VNE": "the never-exceed speed VNE", "P": "the distance nodes P"}


def _bound_text(spec, value, unit: str) -> str:
    u = f" {unit}" if unit else ""
    if isinstance(spec, str):
        return f"{_BOUND_NAMES.get(spec, spec)} = {value:g}{u}"
    if callable(spec) and getattr(spec, "__name__", "") == "_ceiling_or_max":
        return f"the service ceiling {value:g}{u}"
    return f"{value:g}{u}"


_NUMBER_TYPES = (Real, np.floating, np.integer)


def _as_number(value, path, rule: Rule, locator) -> float:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, _NUMBER_TYPES):
        _fail(path, value, "should be a number" + (f" ({rule.unit})" if rule.unit else ""), locator)
    try:
        x = float(value)
    except (OverflowError, ValueError, TypeError):
        _fail(path, value, "is beyond the range of a floating-point number", locator)
    if not math.isfinite(x):
        _fail(path, value, "is not a finite number", locator)
    return x


def _as_integer(value, path, rule: Rule, locator) -> int:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (Integral, np.integer)):
        _fail(path, value, "should be an integer", locator)
    return int(value)


def _in_bounds(x, path, rule: Rule, ctx, locator, raw) -> None:
    lo, hi = _bound(rule.lo, ctx), _bound(rule.hi, ctx)
    why = f" ({rule.why})" if rule.why else ""
    if lo is not None and (x < lo or (rule.lo_open and x == lo)):
        if lo == 0 and not isinstance(rule.lo, str):
            _fail(path, raw, ("must be positive" if rule.lo_open else "must not be negative") + why, locator)
        rel = "above" if rule.lo_open else "at least"
        _fail(path, raw, f"must be {rel} {_bound_text(rule.lo, lo, rule.unit)}{why}", locator)
    if hi is not None and (x > hi or (rule.hi_open and x == hi)):
        rel = "below" if rule.hi_open else "at most"
        _fail(path, raw, f"must be {rel} {_bound_text(rule.hi, hi, rule.unit)}{why}", locator)


def validate(value, rule: Rule, path: tuple = (), ctx: Mapping | None = None,
             locator: "Locator | None" = None, doc: Any = None):
    """Check ``value`` against ``rule``; return it cleaned, or raise FlightInputError."""
    ctx = {} if ctx is None else ctx
    kind = rule.kind
    if kind == "number":
        out = _as_number(value, path, rule, locator)
        _in_bounds(out, path, rule, ctx, locator, value)
    elif kind == "integer":
        out = _as_integer(value, path, rule, locator)
        _in_bounds(out, path, rule, ctx, locator, value)
    elif kind == "boolean":
        if not isinstance(value, (bool, np.bool_)):
            _fail(path, value, "should be true or false", locator)
        out = bool(value)
    elif kind == "text":
        if not isinstance(value, str):
            _fail(path, value, "should be a text", locator)
        if rule.max_len is not None and len(value) > rule.max_len:
            _fail(path, value, f"is {len(value)} characters; at most {rule.max_len}"
                  + (f" ({rule.why})" if rule.why else ""), locator)
        if rule.choices is not None and value not in rule.choices:
            _fail(path, value, f"is not one of {', '.join(map(repr, rule.choices))}", locator)
        out = value
    elif kind == "table":
        if not isinstance(value, Mapping):
            _fail(path, value, "should be a table", locator)
        out = {}
        fields = rule.fields or {}
        for key in value:
            if not isinstance(key, str):
                _fail(path, key, "a key should be a text", locator)
            if key not in fields and not rule.extra:
                _fail(path + (key,), None, "unknown key"
                      + (f" (expected one of {', '.join(fields)})" if len(fields) <= 12 else ""),
                      locator, show=False)
        for key, sub in fields.items():
            if key not in value:
                if sub.required:
                    _fail(path + (key,), None, "missing key", locator, show=False)
                continue
            out[key] = validate(value[key], sub, path + (key,), ctx, locator, value)
        if rule.extra:
            for key in value:
                if key not in fields:
                    out[key] = (validate(value[key], rule.extra, path + (key,), ctx, locator, value)
                                if isinstance(rule.extra, Rule) else value[key])
    elif kind == "array":
        if isinstance(value, (str, bytes, Mapping)) or not isinstance(value, (list, tuple)):
            _fail(path, value, "should be a list", locator)
        lo, hi = _bound(rule.min_items, ctx), _bound(rule.max_items, ctx)
        if lo is not None and len(value) < lo:
            _fail(path, value, f"{len(value)} items; at least {lo}"
                  + (f" ({rule.why})" if rule.why else ""), locator, show=False)
        if hi is not None and len(value) > hi:
            _fail(path, value, f"{len(value)} items; at most {_bound_text(rule.max_items, hi, '')}"
                  + (f" ({rule.why})" if rule.why else ""), locator, show=False)
        out = [validate(x, rule.item, path + (i,), ctx, locator, value) for i, x in enumerate(value)]
    elif kind == "count_or_list":
        if isinstance(value, (Integral, np.integer)) and not isinstance(value, (bool, np.bool_)):
            out = validate(value, rule.count, path, ctx, locator, doc)
        elif isinstance(value, (list, tuple)):
            lo, hi = _bound(rule.count.lo, ctx), _bound(rule.count.hi, ctx)
            if lo is not None and len(value) < lo:
                _fail(path, value, f"{len(value)} nodes; at least {lo}", locator, show=False)
            if hi is not None and len(value) > hi:
                _fail(path, value, f"{len(value)} nodes; at most {hi}"
                      + (f" ({rule.count.why})" if rule.count.why else ""), locator, show=False)
            out = [validate(x, rule.item, path + (i,), ctx, locator, value) for i, x in enumerate(value)]
        else:
            _fail(path, value, "should be a count or a list of nodes", locator)
    elif kind == "any_object":
        out = value
    else:  # pragma: no cover
        raise ValueError(f"unknown rule kind {kind}")
    if rule.check is not None:
        problem = rule.check(out, doc, ctx)
        if problem:
            sub, problem = problem if isinstance(problem, tuple) else ((), problem)
            _fail(path + tuple(sub), None, problem, locator, show=False)
    return out


def check_value(name: str, value, rule: Rule, ctx: Mapping | None = None):
    """One API argument checked by its rule; the message names ``name``."""
    return validate(value, rule, tuple(name.split(".")) if name else (), ctx)


def check_fields(obj, rules: Mapping[str, Rule], ctx: Mapping | None = None, prefix: tuple = ()) -> dict:
    """The attributes of a dataclass checked by their rules; returns the cleaned values."""
    out = {}
    for name, rule in rules.items():
        out[name] = validate(getattr(obj, name), rule, prefix + (name,), ctx, None, obj)
    return out


def context(aircraft=None, **values) -> dict:
    """The bounds a document is checked against: the aircraft's OEW, MTOW, VS, VNE and any
    flight values given (``ceiling``, ``P``)."""
    ctx: dict = {}
    if aircraft is not None:
        # only the limits the aircraft file gives (a polar jet has VMO/MMO, not VNE: the core
        # checks its speeds)
        for name in ("OEW", "MTOW", "VS", "VNE"):
            value = aircraft.constants.get(name)
            if value is not None and float(value) > 0:
                ctx[name] = float(value)
    ctx.update({k: v for k, v in values.items() if v is not None})
    return ctx


# ---------------------------------------------------------------------- sizes
# FIDELITY F-68: E.1.1 sizes the Apple II's arrays; the memory budget is fuelplan's.

#: The memory a plan may take unless told otherwise (bytes): 1 GiB.
DEFAULT_MEMORY_LIMIT = 1 << 30


def grid_memory(m: int, n: int, p: int) -> int:
    """Bytes a Section 4 plan of m x n x p nodes takes at its peak, counted from the code:
    Python's W (8 bytes a node), IOP and IFLAG (4 each) and the path arrays; the core's
    problem (fortran/flight.f90, problem.f90: the envelope flag of every node, 4 bytes; h, v,
    rho, temperature, two complex winds, the weather coefficients and courses of a stage), the
    diagnosis counts, and the largest work arrays of one stage of step_2_stage
    (dynamic_program.f90: twelve m x m reals, the m x n flags, successor lists and candidates).
    Measured: 900 x 2 x 10 nodes peaked 76 MB above the interpreter's own, this gives 78 MB."""
    m, n, p = int(m), int(n), int(p)
    matrix = 20 * m * n * p
    per_stage = 8 * m + 8 * n + 8 * m + 8 * m + 32 * m + 6 * 8 + 3 * 8 + 8 + 24   # h, v, rho, temp, hw, ...
    paths = 25 * 8 * p
    stage_work = 96 * m * m + 80 * m * n + 32 * m + 8 * n
    return matrix + per_stage * p + paths + stage_work


def _size_text(nbytes: float) -> str:
    for unit, size in (("GiB", 1 << 30), ("MiB", 1 << 20), ("kiB", 1 << 10)):
        if nbytes >= size:
            return f"{nbytes / size:.1f} {unit}"
    return f"{nbytes:.0f} bytes"


def parse_size(text: str) -> int:
    """'4G', '512M', '2GiB', '1e9' -> bytes (for --memory-limit)."""
    t = str(text).strip().upper().replace("IB", "").replace("B", "")
    scale = 1
    if t[-1:] in "KMGT" and t[-1:]:
        scale = 1 << (10 * ("KMGT".index(t[-1]) + 1))
        t = t[:-1]
    try:
        value = float(t) * scale
    except ValueError:
        raise FlightInputError(f"memory_limit: {shorten(text)} is not a size (e.g. 4G, 512M)") from None
    if not (math.isfinite(value) and value > 0):
        raise FlightInputError(f"memory_limit: {shorten(text)} must be a positive size")
    return int(value)


def check_memory(m: int, n: int, p: int, limit: float | None = None, what: str = "nodes") -> int:
    """Refuse a grid whose memory (:func:`grid_memory`) exceeds ``limit`` bytes (default
    :data:`DEFAULT_MEMORY_LIMIT`), before anything is allocated; returns the bytes needed."""
    if limit is None:
        limit = DEFAULT_MEMORY_LIMIT
    limit = validate(limit, Number(0.0, lo_open=True), ("memory_limit",))
    need = grid_memory(m, n, p)
    if need > limit:
        raise FlightInputError(
            f"{what}: a grid of {m} x {n} x {p} nodes needs {_size_text(need)} of memory, more than the "
            f"limit of {_size_text(limit)} (raise it with --memory-limit or memory_limit=, "
            "or use fewer nodes)")
    return need


# ---------------------------------------------------------------------- reading files

def read_text(path, what: str) -> tuple[str, Path]:
    """The text of a file as UTF-8 (a BOM is dropped); every way it can fail is a
    FlightInputError naming ``what``."""
    if isinstance(path, (bytes, bytearray)):
        _fail((what,), path, "should be a path (text), not bytes", None)
    if not isinstance(path, (str, Path)):
        _fail((what,), path, "should be a path", None)
    text_path = str(path)
    if not text_path.strip():
        _fail((what,), path, "is an empty path", None)
    if len(text_path) > PATH_NAME_MAX or any(len(part) > 255 for part in Path(text_path).parts):
        _fail((what,), path, "is too long a file name", None)
    if "\x00" in text_path:
        _fail((what,), path, "contains a NUL character", None)
    p = Path(text_path)
    try:
        with p.open("rb") as fh:
            data = fh.read(MAX_FILE_BYTES + 1)
        if len(data) > MAX_FILE_BYTES:
            _fail((what,), text_path, f"is more than {MAX_FILE_BYTES} bytes, too large for an input file", None)
    except FileNotFoundError:
        raise FlightInputError(f"{what}: no file {shorten(text_path)}") from None
    except IsADirectoryError:
        _fail((what,), text_path, "is a directory, not a file", None)
    except PermissionError:
        _fail((what,), text_path, "cannot be read (permission denied)", None)
    except OSError as exc:
        _fail((what,), text_path, f"cannot be read ({exc.strerror or exc.__class__.__name__})", None)
    return decode(data, f"{what} {shorten(text_path)}"), p


#: The picture formats --plot writes (matplotlib's Agg backend).
PLOT_SUFFIXES = (".png", ".svg")


def check_plot_path(path) -> Path:
    """A file --plot may write: a supported suffix, in a directory that exists."""
    if not isinstance(path, (str, Path)) or not str(path).strip():
        _fail(("plot",), path, "should be a file name", None)
    text = str(path)
    if len(text) > PATH_NAME_MAX or any(len(part) > 255 for part in Path(text).parts) or "\x00" in text:
        _fail(("plot",), text, "is too long a file name", None)
    p = Path(text)
    if p.suffix.lower() not in PLOT_SUFFIXES:
        _fail(("plot",), text, f"has an unsupported suffix; use {', '.join(PLOT_SUFFIXES)}", None)
    parent = p.parent if str(p.parent) else Path(".")
    if not parent.is_dir():
        _fail(("plot",), text, f"cannot be written: no directory {shorten(str(parent))}", None)
    if p.is_dir():
        _fail(("plot",), text, "is a directory", None)
    return p


def decode(data: bytes, what: str) -> str:
    """Bytes as UTF-8 text, a BOM dropped; anything else is a FlightInputError."""
    if data.startswith(b"\xef\xbb\xbf"):
        data = data[3:]
    if data.startswith((b"\xff\xfe", b"\xfe\xff")):
        raise FlightInputError(f"{what}: is UTF-16 text; save it as UTF-8")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data[:exc.start].count(b"\n") + 1
        raise FlightInputError(f"{what}: byte {data[exc.start]:#04x} at line {line} is not UTF-8 "
                               "(save the file as UTF-8)") from None


# ---------------------------------------------------------------------- TOML line locator

class Locator:
    """The line of every key and list item of a TOML text, for messages (tomllib keeps
    none). A structural scan of text tomllib has accepted: table headers, arrays of tables,
    dotted keys, inline tables and arrays; a path it does not know falls back to its
    nearest known parent."""

    def __init__(self, text: str, source: str):
        self.source = source
        self._text = text
        self._lines: dict | None = None

    def line(self, path: Sequence) -> int | None:
        if self._lines is None:
            try:
                self._lines = _scan_toml(self._text)
            except Exception:  # pragma: no cover - the scan is best effort
                self._lines = {}
        p = tuple(path)
        while p:
            if p in self._lines:
                return self._lines[p]
            p = p[:-1]
        return None

    def where(self, path: Sequence) -> str:
        n = self.line(path)
        return f"{self.source}, line {n}" if n is not None else self.source


_BARE = set("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_-")


def _scan_toml(text: str) -> dict:
    lines: dict = {}
    aot: dict = {}           # array-of-tables name -> current index
    n = len(text)
    i = 0
    line = 1
    table: tuple = ()
    stack: list = []         # frames: ["a", path, index] or ["t", path]
    state = "key"            # key | value | after

    def skip_string(i):
        nonlocal line
        quote = text[i]
        triple = text.startswith(quote * 3, i)
        if triple:
            end = text.find(quote * 3, i + 3)
            end = n if end < 0 else end + 3
            while end < n and text[end] == quote:
                end += 1
        else:
            j = i + 1
            while j < n and text[j] != quote and text[j] != "\n":
                if quote == '"' and text[j] == "\\":
                    j += 1
                j += 1
            end = j + 1
        line += text.count("\n", i, end)
        return end

    def parse_key(i):
        parts = []
        while i < n:
            while i < n and text[i] in " \t":
                i += 1
            if i < n and text[i] in "\"'":
                j = skip_string(i)
                parts.append(text[i + 1:j - 1])
                i = j
            else:
                j = i
                while j < n and text[j] in _BARE:
                    j += 1
                parts.append(text[i:j])
                i = j
            while i < n and text[i] in " \t":
                i += 1
            if i < n and text[i] == ".":
                i += 1
                continue
            return parts, i
        return parts, i

    def resolve(parts):
        out: tuple = ()
        for part in parts:
            out = out + (part,)
            if out in aot:
                out = out + (aot[out],)
        return out

    path: tuple = ()
    while i < n:
        c = text[i]
        if c == "\n":
            line += 1
            i += 1
            if not stack and state == "after":
                state = "key"
            continue
        if c in " \t\r":
            i += 1
            continue
        if c == "#":
            j = text.find("\n", i)
            i = n if j < 0 else j
            continue
        if state == "key":
            if not stack and c == "[":
                is_aot = text.startswith("[[", i)
                parts, j = parse_key(i + (2 if is_aot else 1))
                if is_aot:
                    raw: tuple = ()
                    for part in parts[:-1]:
                        raw = raw + (part,)
                    name = resolve(parts[:-1]) + (parts[-1],)
                    aot[name] = aot.get(name, -1) + 1
                    table = name + (aot[name],)
                    lines.setdefault(name, line)
                else:
                    table = resolve(parts)
                lines.setdefault(table, line)
                i = text.find("\n", j)
                i = n if i < 0 else i
                continue
            if stack and stack[-1][0] == "t" and c == "}":
                stack.pop()
                state = "after"
                i += 1
                continue
            if c == ",":
                i += 1
                continue
            parts, j = parse_key(i)
            base = stack[-1][1] if stack else table
            path = base + tuple(parts)
            lines.setdefault(path, line)
            i = j + 1 if j < n and text[j] == "=" else j + 1
            state = "value"
            continue
        if state == "value":
            if c == "]" and stack and stack[-1][0] == "a":   # after a trailing comma
                stack.pop()
                state = "after"
                i += 1
                continue
            if stack and stack[-1][0] == "a":
                path = stack[-1][1] + (stack[-1][2],)
                lines.setdefault(path, line)
            if c == "[":
                stack.append(["a", path, 0])
                i += 1
                continue
            if c == "{":
                stack.append(["t", path])
                state = "key"
                i += 1
                continue
            if c in "\"'":
                i = skip_string(i)
            else:
                while i < n and text[i] not in ",]}\n#":
                    i += 1
            state = "after"
            continue
        # after a value
        if c == "," and stack:
            if stack[-1][0] == "a":
                stack[-1][2] += 1
                state = "value"
            else:
                state = "key"
            i += 1
            continue
        if c == "]" and stack and stack[-1][0] == "a":
            stack.pop()
            i += 1
            continue
        if c == "}" and stack and stack[-1][0] == "t":
            stack.pop()
            i += 1
            continue
        i += 1
    return lines


# ---------------------------------------------------------------------- the schemas

def _strictly_increasing(what: str):
    def check(values, doc, ctx):
        if not isinstance(values, list):
            return None
        for k in range(1, len(values)):
            if not values[k] > values[k - 1]:
                return ((k,), f"{values[k]:g} is not above the one before it ({values[k - 1]:g}): "
                        f"{what} must be strictly increasing (E.1.2)")
        return None
    return check


def _temperature_check(t, weather, ctx):
    """Within TEMPERATURE_BAND of the standard atmosphere at the weather's altitude."""
    h = weather.get("altitude") if isinstance(weather, Mapping) else getattr(weather, "altitude", None)
    try:
        h = float(h)
    except (TypeError, ValueError, OverflowError):
        return None
    if not math.isfinite(h):
        return None
    isa = float(isa_temperature(h))
    if abs(t - isa) > TEMPERATURE_BAND:
        return (f"{t:g} F is {t - isa:+.0f} F from the standard atmosphere's {isa:.1f} F at "
                f"{h:g} ft; at most {TEMPERATURE_BAND:g} F either side (docs/errors.md)")
    return None


def _waypoints_check(wps, doc, ctx):
    if not wps:
        return None
    first = wps[0]["distance"] if isinstance(wps[0], Mapping) else wps[0].distance
    if first != 0.0:
        return ((0, "distance"), f"{first:g} nmi: the first waypoint is the departure, at 0 nmi (E.1.2 item 14)")
    for k in range(1, len(wps)):
        d0 = wps[k - 1]["distance"] if isinstance(wps[k - 1], Mapping) else wps[k - 1].distance
        d1 = wps[k]["distance"] if isinstance(wps[k], Mapping) else wps[k].distance
        if not d1 >= d0 + LEG_MIN:
            return ((k, "distance"), f"{d1:g} nmi is not at least {LEG_MIN:g} nmi beyond the waypoint "
                    f"before it ({d0:g} nmi): distances must increase")
    return None


def _updates_check(ups, doc, ctx):
    last = 0
    for k, u in enumerate(ups):
        node = u["node"] if isinstance(u, Mapping) else u.node
        if node <= last:
            return ((k, "node"), f"{node} must be greater than the previous node updated ({last}) (E.1.2)")
        if node == 1 and any((u.get(key) if isinstance(u, Mapping) else getattr(u, key)) is not None
                             for key in ("altitude", "velocity")):
            return ((k, "node"), "1: only the weight can be changed at the departure point (Section 5, step 3)")
        last = node
    return None


def _ceiling_or_max(ctx):
    c = ctx.get("ceiling")
    return ALTITUDE_MAX if c is None else c


ALTITUDE = Number(ALTITUDE_MIN, ALTITUDE_MAX, "ft", why="the atmosphere's band")
FLIGHT_ALTITUDE = Number(ALTITUDE_MIN, _ceiling_or_max, "ft")
SPEED = Number("VS", "VNE", "kt", why="Section 3.1")
WEIGHT = Number("OEW", "MTOW", "lb")
LANDING_WEIGHT = Number("OEW", "MTOW", "lb", lo_open=True, why="E.1.2 item 11")
HEADING = Number(0.0, 360.0, "deg", hi_open=True, why="a course in [0, 360)")
DIRECTION = Number(0.0, 360.0, "deg", why="a direction in [0, 360]")
VARIATION = Number(-180.0, 180.0, "deg")

#: Weather at one altitude of a waypoint (Section 3.2).
WEATHER_FIELDS = {
    "altitude": ALTITUDE,
    "wind_direction": DIRECTION,
    "wind_speed": Number(0.0, WIND_SPEED_MAX, "kt"),
    "temperature": Number(TEMPERATURE_MIN, TEMPERATURE_MAX, "F", check=_temperature_check),
}
WEATHER = Table(WEATHER_FIELDS)

WAYPOINT_FIELDS = {
    "distance": Number(0.0, DISTANCE_MAX, "nmi"),
    "heading": HEADING,
    "variation": VARIATION,
    "weather": Array(WEATHER, min_items=1, max_items=1000, why="a waypoint needs weather at one altitude at least"),
}
WAYPOINT = Table(WAYPOINT_FIELDS)

#: The core's node limits (fortran/flight.f90): IOP = OH*100 + OV holds OV up to 99, so the
#: velocity nodes stop at 99; the altitude and distance counts are E.1.1's array sizes.
MAX_ALTITUDE_NODES = 999
MAX_VELOCITY_NODES = 99
MAX_DISTANCE_NODES = 9999

NODES = Table({
    "altitude": CountOrList(Integer(2, MAX_ALTITUDE_NODES), FLIGHT_ALTITUDE,
                            check=_strictly_increasing("altitude nodes")),
    "velocity": CountOrList(Integer(2, MAX_VELOCITY_NODES, why="IOP = OH*100 + OV holds OV up to 99"),
                            SPEED, check=_strictly_increasing("velocity nodes")),
    "distance": Integer(2, MAX_DISTANCE_NODES),
})

UPDATE_FIELDS = {
    "node": Integer(1, "P"),
    "weight": Number("OEW", "MTOW", "lb", required=False),
    "altitude": Number(ALTITUDE_MIN, _ceiling_or_max, "ft", required=False),
    "velocity": Number("VS", "VNE", "kt", required=False),
}
UPDATE = Table(UPDATE_FIELDS)
UPDATES = Array(UPDATE, max_items="P", check=_updates_check)

#: A flight file (fuelplan.flightfile); the order matters: service_ceiling comes before
#: the keys bounded by it.
FLIGHT_FILE = Table({
    "title": Text(max_len=25, why="E.1.2 item 1"),
    "aircraft": Text(max_len=PATH_NAME_MAX),
    "mode": Text(required=False, choices=("1982", "report")),
    "service_ceiling": Number(0.0, ALTITUDE_MAX, "ft", lo_open=True),
    "landing_weight": LANDING_WEIGHT,
    "departure": Table({"altitude": FLIGHT_ALTITUDE, "velocity": SPEED}),
    "arrival": Table({"altitude": FLIGHT_ALTITUDE, "velocity": SPEED}),
    "nodes": NODES,
    "waypoints": Array(WAYPOINT, min_items=2, max_items="P", check=_waypoints_check,
                       why="the departure and arrival at least, at most one a distance node"),
    "updates": Rule("array", required=False, item=UPDATE, max_items="P", check=_updates_check),
    "departure_weight": Number("OEW", "MTOW", "lb", required=False),
    "climb_gradient": Number(0.0, 1.0, lo_open=True, required=False, why="step 2a(4), rise over run"),
    "two_percent": Number(0.0, 1.0, hi_open=True, required=False, why="step 2d"),
    # issue 10: the cost of time, lb of fuel per hour; a fixed arrival time, min after departure
    "cost_index": Number(0.0, 1.0e6, "lb/h", required=False),
    "arrival_time": Number(0.0, 7 * 24 * 60.0, "min", lo_open=True, required=False),
})

#: The scalar fields of :class:`fuelplan.Flight` (the API names of the same rules).
FLIGHT_API = {
    "title": Text(max_len=25, why="E.1.2 item 1"),
    "mode": Text(max_len=40),  # the core's modes: flight.MODES, checked by Flight
    "service_ceiling": FLIGHT_FILE.fields["service_ceiling"],
    "departure_altitude": FLIGHT_ALTITUDE,
    "departure_velocity": SPEED,
    "arrival_altitude": FLIGHT_ALTITUDE,
    "arrival_velocity": SPEED,
    "landing_weight": LANDING_WEIGHT,
    "climb_gradient": FLIGHT_FILE.fields["climb_gradient"],
    "two_percent": FLIGHT_FILE.fields["two_percent"],
    "cost_index": FLIGHT_FILE.fields["cost_index"],
    "altitude_nodes": NODES.fields["altitude"],
    "velocity_nodes": NODES.fields["velocity"],
    "distance_nodes": NODES.fields["distance"],
}


# ---- aircraft files (Appendix B; signs from Appendix A: FIDELITY F-67)

def _constants_check(constants, doc, ctx):
    engine = doc.get("engine") if isinstance(doc, Mapping) else None
    return aircraft_constants_problem(engine, constants)


def aircraft_constants_problem(engine, c: Mapping):
    """The first constant whose sign or size Appendix A/B forbids, as (key, problem)."""
    def get(name):
        v = c.get(name)
        return None if v is None else float(v)
    positive = ["SW", "K1", "K2", "VS", "VNE", "OEW", "MTOW"]
    if engine == "turboprop":
        positive += ["K15", "K16"]     # K15 = a/(eta_p 550), K16 = b
    elif engine == "piston":
        positive += ["K16"]            # K16 = a/(eta_p 550)
    for name in positive:
        v = get(name)
        if v is not None and not v > 0:
            return ((name,), f"{v:g} must be positive (Appendix A)")
    if engine == "piston":
        v = get("K15")
        if v is not None and not v < 0:
            return (("K15",), f"{v:g} must be negative: delta = exp(K15 ...) must vanish in a climb (A-23, F-67)")
    w = get("WFIDLE")
    if w is not None and w < 0:
        return (("WFIDLE",), f"{w:g} lb/s: an idle fuel flow cannot be negative")
    vs, vne, oew, mtow = get("VS"), get("VNE"), get("OEW"), get("MTOW")
    if vne is not None and vne > SPEED_MAX:
        return (("VNE",), f"{vne:g} kt: at most {SPEED_MAX:g} kt")
    if vs is not None and vne is not None and not vs < vne:
        return (("VS",), f"{vs:g} kt: the stall speed must be below VNE = {vne:g} kt")
    if mtow is not None and mtow > WEIGHT_MAX:
        return (("MTOW",), f"{mtow:g} lb: at most {WEIGHT_MAX:g} lb")
    if oew is not None and mtow is not None and not mtow > oew:
        return (("MTOW",), f"{mtow:g} lb must be above OEW = {oew:g} lb")
    return None


_ANY_NUMBER = Number()
_POLY = Table({f"A{i}": _ANY_NUMBER for i in range(1, 6)})

AIRCRAFT_FILE = Table({
    "name": Text(max_len=200),
    "engine": Text(max_len=40),  # the forms are the core's: Aircraft checks them (aircraft.ENGINES)
    "source": Text(required=False, max_len=2000),
    "constants": Rule("table", fields={}, extra=_ANY_NUMBER, check=_constants_check),
    "max_fuel_flow": Table({"takeoff": Rule("table", required=False, fields=_POLY.fields),
                            "climb": Rule("table", required=False, fields=_POLY.fields),
                            "cruise": Rule("table", required=False, fields=_POLY.fields)},
                           required=False),
    "ridge": Rule("table", required=False, fields={"source": Text(required=False, max_len=2000)},
                  extra=_ANY_NUMBER),
    # the route planner's fuel checks (issue 17, fuelpolicy.py reads it)
    "fuel": Table({"capacity_us_gal": Number(0.0, 1.0e6, "US gal", lo_open=True),
                   "density_lb_per_us_gal": Number(0.0, 20.0, "lb/US gal", lo_open=True),
                   "source": Text(required=False, max_len=2000)}, required=False),
})

#: One row of a CSV of flight actuals (logbook.parse_actuals, issue 13): the physical bounds
#: of each column; the file's own rules (columns, order across rows) stay in logbook.py.
ACTUAL_ROW = Table({
    "distance_nmi": Number(0.0, DISTANCE_MAX, "nmi"),
    "time_min": Number(0.0, 7 * 24 * 60.0, "min", why="a week at most"),
    "fuel_used_lb": Number(0.0, WEIGHT_MAX, "lb"),
    "fuel_on_board_lb": Number(0.0, WEIGHT_MAX, "lb"),
    "altitude_ft": ALTITUDE,
    "temperature_c": Number(round((TEMPERATURE_MIN - 32.0) / 1.8, 1), round((TEMPERATURE_MAX - 32.0) / 1.8, 1), "C"),
    "wind_direction_deg": DIRECTION,
    "wind_speed_kt": WEATHER_FIELDS["wind_speed"],
})

#: One row of a handbook table CSV (section7.read_handbook; fit-ridge, --profile).
HANDBOOK_ROW = Table({
    "distance_nmi": Number(0.0, DISTANCE_MAX, "nmi"),
    "altitude_ft": ALTITUDE,
    "velocity_kt": Number(0.0, SPEED_MAX, "kt", lo_open=True),
    "i_d": Number(required=False),
})

