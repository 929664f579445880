"""Aircraft constants of Appendix B, read from a TOML file (fixtures/aircraft/*.toml).

A file names every constant under its printed name (Tables B-1, B-3): ``SW``, ``K1`` ...,
``GU1``..``GU3``, ``GD1``..``GD4``, ``FDM1``..``FDM3``, ``WFIDLE``, ``L1``..``L4``, ``VNE``,
``VS``, ``MTOW``, ``OEW`` under ``[constants]``, and the maximum fuel flow polynomial
``A1``..``A5`` under ``[max_fuel_flow.takeoff]``, ``.climb`` and ``.cruise``. The core decides
which constants an engine form needs; this module only reads and names them.
"""

from __future__ import annotations

import sys
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import _wrapped
from ._data import data_path
from .errors import AircraftError, FlightInputError, check_status

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

__all__ = ["Aircraft", "load_aircraft", "ENGINES", "CONSTANT_NAMES", "available_aircraft"]

_api = _wrapped.Fuelplan_Api

#: Engine forms of Appendix A and the core's codes for them (fortran/aircraft.f90).
ENGINES = {"turbojet": 1, "turboprop": 2, "piston": 3, "polar_jet": 4}
_PHASES = ("TAKEOFF", "CLIMB", "CRUISE")


def _layout() -> tuple[str, ...]:
    """The names of the core's constants array, in its order, asked of the core."""
    size = int(_api.aircraft_size())
    names = []
    for idx in range(1, size + 1):
        name = _api.aircraft_constant_name(idx)
        if isinstance(name, bytes):
            name = name.decode()
        names.append(name.strip())
    return tuple(names)


#: Name of each element of :attr:`Aircraft.ac`, as the core lays it out.
CONSTANT_NAMES: tuple[str, ...] = _layout()


@dataclass(frozen=True)
class Aircraft:
    """An aircraft of Appendix B: its engine form and constants.

    Attributes
    ----------
    name : str
        The aircraft's name, as its file gives it.
    engine : str
        ``"turboprop"``, ``"piston"`` (turbocharged piston), ``"turbojet"`` (Appendix A.1), or
        ``"polar_jet"``: the B767-300ER model of Franco et al. (compressible drag polar, thrust
        and SFC laws, in SI; fortran/jet_model.f90).
    constants : dict
        Every constant under its printed name; the polynomial rows as ``A1_TAKEOFF`` ...
    source : str
        Where the constants come from (the report's table).
    ridge : dict
        The ridge constants of Section 7 / E.3.2 (``C1`` ... ``C16``, ``VB``,
        ``TRIP_DISTANCE``, ``PLANE``), from the file's ``[ridge]`` table; empty when it has none.
    ac : numpy.ndarray
        The constants as the core's float64 array, in :data:`CONSTANT_NAMES` order.
    """

    name: str
    engine: str
    constants: dict[str, float]
    source: str = ""
    ridge: dict = field(default_factory=dict, repr=False, compare=False)
    ac: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        from .validation import Number, aircraft_constants_problem, shorten, validate

        if not isinstance(self.name, str):
            raise AircraftError(f"name: {shorten(self.name)} should be a text")
        if not isinstance(self.engine, str) or self.engine not in ENGINES:
            raise AircraftError(
                f"engine: unknown engine form {shorten(self.engine)} (expected one of {sorted(ENGINES)})")
        if not isinstance(self.constants, Mapping):
            raise AircraftError(f"constants: {shorten(self.constants)} should be a table of constants")
        if not isinstance(self.ridge, Mapping):
            raise AircraftError(f"ridge: {shorten(self.ridge)} should be a table")
        try:
            for key, value in self.constants.items():
                validate(value, Number(), ("constants", str(key)))
        except FlightInputError as exc:
            raise AircraftError(str(exc)) from None
        problem = aircraft_constants_problem(self.engine, self.constants)
        if problem:
            raise AircraftError(f"constants.{problem[0][0]}: {problem[1]}")
        code = ENGINES[self.engine]
        known = set(CONSTANT_NAMES)
        unknown = sorted(set(self.constants) - known)
        if unknown:
            raise AircraftError(f"{unknown[0]}: unknown aircraft constant")
        ac = np.zeros(len(CONSTANT_NAMES), dtype=np.float64)
        for idx, name in enumerate(CONSTANT_NAMES, start=1):
            if name in self.constants:
                ac[idx - 1] = float(self.constants[name])
            elif _api.aircraft_constant_required(code, idx):
                raise AircraftError(f"{name}: missing aircraft constant for a {self.engine} aircraft")
        check_status(*_api.aircraft_derive(code, ac))
        status, message = _api.check_aircraft(code, ac)
        check_status(status, message)
        ac.setflags(write=False)
        object.__setattr__(self, "ac", ac)

    @property
    def engine_code(self) -> int:
        return ENGINES[self.engine]

    @property
    def w_unreachable(self) -> float:
        """Step 2a(5)'s threshold (lb): the file's WUNREACH, else the report's 90,000 (F-76)."""
        w = float(self.ac[CONSTANT_NAMES.index("WUNREACH")])
        return w if w > 0.0 else 90000.0

    def __getitem__(self, name: str) -> float:
        return float(self.ac[CONSTANT_NAMES.index(name)])

    @classmethod
    def from_toml(cls, path: str | Path) -> "Aircraft":
        """Read an aircraft file, checked against :data:`fuelplan.validation.AIRCRAFT_FILE`
        (types, Appendix A's signs); a missing or unknown constant is an :class:`AircraftError`."""
        from .validation import AIRCRAFT_FILE, Locator, Table, Text, read_text, toml_error, validate

        try:
            text, path = read_text(path, "aircraft")
            source = str(path)
            try:
                doc = tomllib.loads(text)
            except tomllib.TOMLDecodeError as exc:
                raise AircraftError(str(toml_error(f"aircraft: {source}", exc))) from None
            except RecursionError:
                raise AircraftError(f"aircraft: {source}: not valid TOML: brackets nested too deeply") from None
            schema = Table({**AIRCRAFT_FILE.fields, "engine": Text(choices=tuple(ENGINES))})
            clean = validate(doc, schema, (), {}, Locator(text, source))
        except AircraftError:
            raise
        except FlightInputError as exc:
            raise AircraftError(str(exc)) from None
        constants = dict(clean["constants"])
        for phase, row in clean.get("max_fuel_flow", {}).items():
            for key, value in row.items():
                constants[f"{key}_{phase.upper()}"] = value
        return cls(name=clean["name"], engine=clean["engine"], constants=constants,
                   source=clean.get("source", source), ridge=dict(clean.get("ridge", {})))


def available_aircraft() -> list[str]:
    """The aircraft shipped with fuelplan (fixtures/aircraft)."""
    return sorted(p.stem for p in data_path("aircraft").glob("*.toml"))


def load_aircraft(name_or_path: str | Path) -> Aircraft:
    """An aircraft by shipped name (``"king_air_200"``, ``"cessna_421c"``) or file path."""
    from .validation import PATH_NAME_MAX, shorten

    if isinstance(name_or_path, Aircraft):
        return name_or_path
    if not isinstance(name_or_path, (str, Path)):
        raise AircraftError(f"aircraft: {shorten(name_or_path)} should be a shipped aircraft's name or a path")
    text = str(name_or_path)
    path = Path(name_or_path)
    if (not text.strip() or len(text) > PATH_NAME_MAX or "\x00" in text
            or any(len(part) > 255 for part in path.parts)):
        raise AircraftError(f"aircraft: {shorten(text)} is not an aircraft name or file")
    try:
        exists = path.exists()
    except OSError:
        exists = False
    if path.suffix == ".toml" or exists:
        return Aircraft.from_toml(path)
    if not text.replace("_", "").replace("-", "").isalnum():
        raise AircraftError(f"aircraft: unknown aircraft {shorten(text)} (shipped: "
                            f"{', '.join(available_aircraft())}; or give a path to a .toml file)")
    shipped = data_path("aircraft", f"{name_or_path}.toml")
    if not shipped.exists():
        raise AircraftError(
            f"aircraft: unknown aircraft {shorten(text)} "
            f"(shipped: {', '.join(available_aircraft())}; or give a path to a .toml file)")
    return Aircraft.from_toml(shipped)
