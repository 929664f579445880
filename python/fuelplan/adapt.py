"""Adaptive aircraft constants (CR-3533 Section 6): one factor on fuel flow, fitted by least
squares over a tail's logged legs, and applied to the constants handed to the core.

The correction is a factor ``f`` on the fuel flow of the Appendix A forms. It is applied to the
aircraft's constants, never to the core (FIDELITY F-63, F-64): the constants are scaled so that
the core's segment burn at any input is exactly ``f`` times the uncorrected burn.

- turboprop (Figure 2-1/A-4/A-5, B = K15 T V_T F_n + K16 T exp(K17 h)): K15, K16 times f;
- piston (Figure A-6/A-7, B = delta T (K16 V_T F_n + K17) + T (1 - delta)(K18 V_T^2 F_n^2 +
  K19 V_T F_n + K20)): K16..K20 times f; K15 (in delta's exponent) unchanged;
- turbojet (Figure A-1/A-3, B = T F_n / A + T LAM1): K10..K14 (the terms of A) divided by f,
  K8, K9 (LAM1) times f; K7 (LAM1's threshold on F_n) unchanged;
- every form: the idle flow WFIDLE and the maximum-fuel-flow rows A1..A5 (Table 2-1's two
  limits) times f, so that every move the plan allowed before is allowed after: the same
  engine that burns f times the fuel for a thrust also burns f times the fuel at its limits.

Below :data:`MIN_LEGS` logged legs a correction is not applied.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from .aircraft import Aircraft
from .errors import FlightInputError, LogbookError
from .flight import Flight
from .logbook import corrections, get_actuals, get_aircraft, store_correction, tail_flights, tail_number
from .review import review

__all__ = ["MIN_LEGS", "Correction", "TailCorrection", "scaled_constants", "corrected_aircraft",
           "fit_fuel_factor", "latest_correction", "tail_legs", "adapt_tail", "tail_correction"]

#: Fewest logged legs behind a correction that a plan applies (docs/logbook.md).
MIN_LEGS = 10

_SCALE = {  # constant: exponent of f
    "turboprop": {"K15": 1, "K16": 1},
    "piston": {"K16": 1, "K17": 1, "K18": 1, "K19": 1, "K20": 1},
    "turbojet": {"K8": 1, "K9": 1, "K10": -1, "K11": 0, "K12": -1, "K13": -1, "K14": -1},
}
_LIMITS = ["WFIDLE"] + [f"A{i}_{phase}" for phase in ("TAKEOFF", "CLIMB", "CRUISE") for i in range(1, 6)]


@dataclass(frozen=True)
class Correction:
    """A fitted fuel-flow factor (dimensionless) with its standard error and the legs behind it."""

    fuel_factor: float
    std_error: float
    n_legs: int

    @property
    def applicable(self) -> bool:
        """True when enough legs stand behind the factor for a plan to use it."""
        return self.n_legs >= MIN_LEGS and math.isfinite(self.fuel_factor)


def scaled_constants(aircraft: Aircraft, factor: float) -> dict[str, float]:
    """The aircraft's constants with the fuel flow scaled by ``factor`` (see the module)."""
    # FIDELITY F-64: which constants carry the fuel flow in each form of Appendix A.
    if isinstance(factor, bool) or not isinstance(factor, (int, float)) or not math.isfinite(factor) \
            or factor <= 0.0:
        raise FlightInputError(f"fuel_factor: {factor!r} must be a positive number")
    constants = dict(aircraft.constants)
    for name, power in _SCALE[aircraft.engine].items():
        if name in constants:
            constants[name] = float(constants[name]) * factor ** power
    for name in _LIMITS:
        if name in constants:
            constants[name] = float(constants[name]) * factor
    return constants


def corrected_aircraft(aircraft: Aircraft, factor: float) -> Aircraft:
    """A copy of ``aircraft`` whose core burn is ``factor`` times the original's."""
    if factor == 1.0:
        return aircraft
    return Aircraft(name=aircraft.name, engine=aircraft.engine,
                    constants=scaled_constants(aircraft, factor),
                    source=f"{aircraft.source}; fuel flow x {factor:.6f} (fuelplan adapt)",
                    ridge=dict(aircraft.ridge))


def fit_fuel_factor(planned: Sequence[float], actual: Sequence[float]) -> Correction:
    """FIDELITY F-63: least squares of actual = f planned over legs (a line through the origin).

    f = sum(p a) / sum(p^2); its standard error s / sqrt(sum(p^2)) with
    s^2 = sum((a - f p)^2) / (n - 1). Legs of zero planned fuel carry no information and are
    left out. Fewer than two legs: the factor is NaN.
    """
    p = np.asarray(planned, dtype=np.float64)
    a = np.asarray(actual, dtype=np.float64)
    keep = p > 0.0
    p, a = p[keep], a[keep]
    n = int(p.size)
    if n < 2:
        return Correction(math.nan, math.nan, n)
    spp = float(p @ p)
    f = float(p @ a) / spp
    s2 = float(((a - f * p) ** 2).sum()) / (n - 1)
    return Correction(f, math.sqrt(s2 / spp), n)



def latest_correction(conn, tail: str) -> Correction | None:
    """The tail's newest fitted correction in the log, or None."""
    hist = corrections(conn, tail)
    if not hist:
        return None
    c = hist[-1]
    return Correction(c["fuel_factor"], math.nan if c["std_error"] is None else c["std_error"], c["n_legs"])


def tail_legs(conn, tail: str) -> tuple[np.ndarray, np.ndarray, list[int]]:
    """Every logged leg of ``tail`` with actuals: (planned fuel under the uncorrected constants,
    actual fuel, the flights used). A flight planned with a factor f has its planned legs divided
    by f (exact for the burn, FIDELITY F-64; the weights along the path are f's)."""
    planned, actual, used = [], [], []
    for fid in tail_flights(conn, tail):
        if not get_actuals(conn, fid):
            continue
        r = review(conn, fid, replan=False)
        for leg in r.legs:
            planned.append(leg.planned_fuel_lb / r.fuel_factor)
            actual.append(leg.actual_fuel_lb)
        used.append(fid)
    return np.array(planned), np.array(actual), used


def adapt_tail(conn, tail: str, *, store: bool = True) -> tuple[Correction, list[int]]:
    """Fit the tail's fuel-flow factor over its logged legs and (``store``) add it to the
    tail's correction history."""
    tail = tail_number(tail)
    if get_aircraft(conn, tail) is None:
        raise LogbookError(f"tail: {tail} is not in the log")
    planned, actual, used = tail_legs(conn, tail)
    corr = fit_fuel_factor(planned, actual)
    if store and math.isfinite(corr.fuel_factor):
        store_correction(conn, tail, corr.fuel_factor, corr.std_error, corr.n_legs, used)
    return corr, used


@dataclass(frozen=True)
class TailCorrection:
    """What a plan for a tail applies: the factor (1 when none), the correction it comes from
    (None before any fit) and the sentence the printout shows."""

    tail: str
    fuel_factor_applied: float
    correction: Correction | None
    note: str

    def as_json(self) -> dict:
        c = self.correction
        return {"tail": self.tail, "fuel_factor_applied": self.fuel_factor_applied,
                "fitted_fuel_factor": None if c is None else c.fuel_factor,
                "std_error": None if c is None or not math.isfinite(c.std_error) else c.std_error,
                "n_legs": 0 if c is None else c.n_legs, "note": self.note}


def tail_correction(conn, tail: str, flight: Flight) -> tuple[Flight, TailCorrection]:
    """The flight with the tail's newest correction applied when it stands on at least
    :data:`MIN_LEGS` legs, and what was applied."""
    tail = tail_number(tail)
    registered = get_aircraft(conn, tail)
    if registered is not None and registered.name != flight.aircraft.name:
        raise LogbookError(f"tail: {tail} is logged as a {registered.name}; the flight's aircraft is "
                           f"{flight.aircraft.name}")
    corr = latest_correction(conn, tail)
    if corr is None:
        return flight, TailCorrection(tail, 1.0, None, f"tail {tail}: no fuel-flow correction fitted yet "
                                                       "(fuelplan adapt); none applied")
    if not corr.applicable:
        return flight, TailCorrection(tail, 1.0, corr, (
            f"tail {tail}: fuel-flow factor {corr.fuel_factor:.4f} from {corr.n_legs} legs "
            f"not applied (fewer than {MIN_LEGS} legs)"))
    fixed = dataclasses.replace(flight, aircraft=corrected_aircraft(flight.aircraft, corr.fuel_factor))
    return fixed, TailCorrection(tail, corr.fuel_factor, corr, (
        f"tail {tail}: fuel-flow factor {corr.fuel_factor:.4f} +/- {corr.std_error:.4f} (standard error, "
        f"{corr.n_legs} legs) applied to the {flight.aircraft.engine}'s constants (docs/logbook.md)"))
