"""The standard procedures of Franco, Valenzuela and Rivas against the optimum (issue 12).

"Optimality of standard flight procedures of commercial aircraft" (the B767-300ER model of its
Appendix, fortran/jet_model.f90): the optimized CAS/Mach climb, the constant-Mach cruise with a
fixed arrival time and the optimized constant-CAS descent of its Section 4, each beside the
optimum fuelplan computes for the same ends:

- climb: the energy-state minimum-fuel climb (h*(E) minimizing c T m g / ((T - D) V));
- cruise: the bang-singular-bang minimum-fuel cruise at constant altitude and fixed time (the
  singular arc of eqs. (1) with gamma = 0, pi the control);
- descent: the energy-state maximum-range unpowered descent (h*(E) of greatest W/D).

Every number is the core's (fortran/procedures.f90); this module converts units (kN, kt, ft,
h) to the core's SI and back and returns read-only results. docs/fidelity.md, "Standard
procedures (Franco et al.)", gives the readings (FIDELITY F-90 .. F-95).

The report's turboprop (the King Air 200, engine = "turboprop") flies them too, on the maximum
thrust the report's fuel form and maximum fuel flow give (FIDELITY F-105, F-106), with its own
book profile, an assumption (FIDELITY F-107): a constant-IAS climb at the maximum climb flow, a
constant-TAS cruise with the fixed arrival time (against the dynamic program over speed: the
singular arc needs a flow c T, F-108) and a constant-IAS descent at zero thrust and the idle
flow. The other report forms (turbojet, piston) are refused (F-109).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _wrapped
from .aircraft import Aircraft, load_aircraft
from .errors import FlightInputError, check_status
from .flight import freeze_arrays

__all__ = ["KT", "FT", "N_PER_LBF", "KG_PER_LB", "KING_AIR_CLIMB_CASE", "KING_AIR_CRUISE_CASE",
           "KING_AIR_DESCENT_CASE", "KING_AIR_WEIGHTS_LB", "KING_AIR_CRUISE_TIMES_H", "book_weights_kn", "CLIMB_CASE", "CRUISE_CASE", "DESCENT_CASE", "CLIMB_WEIGHTS_KN", "CRUISE_WEIGHTS_KN",
           "CRUISE_TIMES_H", "DESCENT_WEIGHTS_KN", "Profile", "ClimbCase", "CruiseCase", "DescentCase",
           "climb", "cruise", "descent", "speeds"]

_api = _wrapped.Fuelplan_Api
_NCOL = int(_api.procedure_columns())
_NRES = int(_api.procedure_results())
_ROWS = 3000

#: 1 kt in m/s and 1 ft in m (exact).
KT = 1852.0 / 3600.0
FT = 0.3048

#: 1 lbf in N and 1 lb in kg (exact).
N_PER_LBF = 0.45359237 * 9.80665
KG_PER_LB = 0.45359237

#: The paper's cases (Section 5, lines 127-131 of the text).
CLIMB_CASE = {"h_i_ft": 10000.0, "cas_i_kt": 250.0, "h_f_ft": 33000.0, "mach_f": 0.80}
CRUISE_CASE = {"h_m": 10000.0, "v_i_mps": 240.0, "v_f_mps": 180.0, "x_f_km": 8000.0}
DESCENT_CASE = {"h_i_ft": 33000.0, "mach_i": 0.80, "h_f_ft": 9000.0, "cas_f_kt": 210.0}
CLIMB_WEIGHTS_KN = (1650.0, 1675.0, 1700.0, 1725.0, 1750.0)
#: FIDELITY F-95: the cruise weights of Figures 5 and 7 (the text's 1650-1750 kN is the climb's).
CRUISE_WEIGHTS_KN = (1500.0, 1550.0, 1600.0, 1650.0, 1700.0)
CRUISE_TIMES_H = (9.17, 9.33, 9.5, 9.67, 9.83, 10.0)
DESCENT_WEIGHTS_KN = (1100.0, 1150.0, 1200.0, 1250.0, 1300.0)
#: FIDELITY F-90: the climb's rating pi and the upper bound of CAS_c, not in the paper.
CLIMB_RATING = 1.0
CLIMB_CAS_MAX_KT = 400.0
#: FIDELITY F-91: the cruise's speed changes at pi_max = 1 (maximum cruise) and pi_min = 0 (idle).
CRUISE_PI_MAX = 1.0
CRUISE_PI_MIN = 0.0

#: FIDELITY F-107: the King Air 200's book profile, an ASSUMPTION (no King Air manual is among
#: the sources): a climb at constant IAS 140 kt from 5,000 ft to 25,000 ft (no Mach segment,
#: the maximum climb flow, rating 1); a constant-TAS cruise at 25,000 ft (7,620 m), 110 m/s to
#: 100 m/s over 1,000 km with the fixed arrival time; an idle descent from 160 kt IAS at 25,000
#: ft to 130 kt IAS at 5,000 ft at the constant IAS of greatest range in [130, 160] kt.
KING_AIR_CLIMB_CASE = {"h_i_ft": 5000.0, "cas_i_kt": 140.0, "h_f_ft": 25000.0, "cas_f_kt": 140.0}
KING_AIR_CRUISE_CASE = {"h_m": 7620.0, "v_i_mps": 110.0, "v_f_mps": 100.0, "x_f_km": 1000.0}
KING_AIR_DESCENT_CASE = {"h_i_ft": 25000.0, "cas_i_kt": 160.0, "h_f_ft": 5000.0, "cas_f_kt": 130.0}
KING_AIR_WEIGHTS_LB = (10000.0, 11000.0, 12000.0, 12500.0)
KING_AIR_CRUISE_TIMES_H = (2.35, 2.45, 2.55)
#: The King Air cruise's dynamic program: stages and the speed grid (m/s) about the case's ends.
KING_AIR_DP_STAGES = 50
KING_AIR_DP_STEP_MPS = 0.5

_COLUMNS = ("t", "x", "h", "v", "m", "gamma", "rating", "mach", "cas")


@dataclass(frozen=True)
class Profile:
    """A flown profile, SI: time t (s), distance x (m), altitude h (m), TAS v (m/s), mass m (kg),
    flight-path angle gamma (rad), rating pi = T/T_M, Mach, CAS (m/s)."""

    t: np.ndarray
    x: np.ndarray
    h: np.ndarray
    v: np.ndarray
    m: np.ndarray
    gamma: np.ndarray
    rating: np.ndarray
    mach: np.ndarray
    cas: np.ndarray

    def __post_init__(self):
        freeze_arrays(self)


def _profile(prof: np.ndarray, n: int) -> Profile:
    return Profile(**{name: prof[:n, j].copy() for j, name in enumerate(_COLUMNS)})


def _arrays():
    return np.zeros((_ROWS, _NCOL), order="F"), np.zeros(_NRES)


def _polar_jet(aircraft: Aircraft | str | None) -> Aircraft:
    """The aircraft, a polar jet or a report turboprop (FIDELITY F-109)."""
    ac = load_aircraft("b767_300er") if aircraft is None else (
        load_aircraft(aircraft) if isinstance(aircraft, str) else aircraft)
    if ac.engine not in ("polar_jet", "turboprop"):
        raise FlightInputError(f"aircraft: {ac.name}: the procedures need a maximum-thrust law T_M(V, h): the "
                               "polar jet's, or the report turboprop's (F-105); none is derived for the "
                               f"{ac.engine} form")
    return ac


def _turboprop(ac: Aircraft) -> bool:
    return ac.engine == "turboprop"


def book_weights_kn(kind: str, aircraft=None) -> tuple[float, ...]:
    """The default weights (kN) of a kind of case: the paper's for the polar jet, the King Air
    book's (KING_AIR_WEIGHTS_LB) for a turboprop."""
    if _turboprop(_polar_jet(aircraft)):
        return tuple(w * N_PER_LBF / 1000.0 for w in KING_AIR_WEIGHTS_LB)
    return {"climb": CLIMB_WEIGHTS_KN, "cruise": CRUISE_WEIGHTS_KN, "descent": DESCENT_WEIGHTS_KN}[kind]


def _positive(name: str, value: float) -> float:
    value = float(value)
    if not (np.isfinite(value) and value > 0.0):
        raise FlightInputError(f"{name}: {value!r} must be a positive number")
    return value


def speeds(law: str, value: float, altitude_m) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """TAS (m/s), CAS (m/s) and Mach at ISA altitudes (m) of a constant-CAS law (``"cas"``,
    value in m/s) or a constant-Mach law (``"mach"``), eqs. (5)-(6)."""
    h = np.ascontiguousarray(np.atleast_1d(np.asarray(altitude_m, dtype=np.float64)))
    tas, cas, mach = np.zeros(h.size), np.zeros(h.size), np.zeros(h.size)
    check_status(*_api.procedure_speeds({"cas": 1, "mach": 2}[law], float(value), h, tas, cas, mach))
    return tas, cas, mach


@dataclass(frozen=True)
class ClimbCase:
    """The optimized CAS/Mach climb (Section 4.1) and the energy-state minimum-fuel climb."""

    weight_kn: float
    rating: float
    cas_kt: float               #: CAS_c*, kt (the turboprop: its book IAS)
    mach: float | None          #: M_c* (None for the turboprop: no Mach segment)
    fuel_kg: float
    time_s: float
    range_m: float
    transition_altitude_m: float
    optimal_fuel_kg: float
    optimal_time_s: float
    optimal_range_m: float
    optimal_monotone: bool      #: h*(E) never steps down
    procedure: Profile
    optimum: Profile
    aircraft: str = "Boeing 767-300ER"
    turboprop: bool = False


def climb(weight_kn: float, *, aircraft=None, rating: float = CLIMB_RATING,
          cas_max_kt: float = CLIMB_CAS_MAX_KT, case: dict | None = None) -> ClimbCase:
    """The paper's climb (CAS_i 250 kt at 10,000 ft to M 0.80 at 33,000 ft) at an initial weight
    (kN) and rating pi: CAS_c in [CAS_i, cas_max_kt], M_c in [M_i, M_f] (FIDELITY F-90)."""
    ac = _polar_jet(aircraft)
    if _turboprop(ac):
        return _turboprop_climb(ac, weight_kn, rating, case)
    c = dict(CLIMB_CASE, **(case or {}))
    w = _positive("weight_kn", weight_kn) * 1000.0
    h_i, h_f = c["h_i_ft"] * FT, c["h_f_ft"] * FT
    cas_i = c["cas_i_kt"] * KT
    _, _, mach_i = speeds("cas", cas_i, [h_i])
    if not _positive("cas_max_kt", cas_max_kt) >= c["cas_i_kt"]:
        raise FlightInputError(f"cas_max_kt: {cas_max_kt!r} kt is below the initial CAS {c['cas_i_kt']:g} kt")
    res = np.zeros(_NRES)
    check_status(*_api.procedure_climb_optimize(ac.engine_code, ac.ac, w, h_i, cas_i, h_f, c["mach_f"],
                                                float(rating), cas_i, cas_max_kt * KT, float(mach_i[0]),
                                                c["mach_f"], res))
    cas_c, mach_c = float(res[1]), float(res[2])
    prof, r = _arrays()
    n, st, msg = _api.procedure_climb(ac.engine_code, ac.ac, w, h_i, cas_i, h_f, c["mach_f"], float(rating),
                                      cas_c, mach_c, prof, r)
    check_status(st, msg)
    oprof, o = _arrays()
    n2, st, msg = _api.procedure_climb_optimum(ac.engine_code, ac.ac, w, h_i, cas_i, h_f, c["mach_f"],
                                               float(rating), oprof, o)
    check_status(st, msg)
    return ClimbCase(float(weight_kn), float(rating), cas_c / KT, mach_c, float(r[0]), float(r[1]), float(r[2]),
                     float(r[3]), float(o[0]), float(o[1]), float(o[2]), bool(o[3] == 1.0),
                     _profile(prof, n), _profile(oprof, n2))


def _turboprop_climb(ac: Aircraft, weight_kn: float, rating: float, case: dict | None) -> ClimbCase:
    """The King Air book climb (F-107): constant IAS cas_i_kt from h_i to h_f (the Mach cap of
    the CAS/Mach schedule set out of reach), then a level acceleration to cas_f_kt; against
    the energy-state minimum-fuel climb between the same ends."""
    c = dict(KING_AIR_CLIMB_CASE, **(case or {}))
    w = _positive("weight_kn", weight_kn) * 1000.0
    h_i, h_f = c["h_i_ft"] * FT, c["h_f_ft"] * FT
    cas_i = _positive("cas_i_kt", c["cas_i_kt"]) * KT
    _, _, mach_f = speeds("cas", _positive("cas_f_kt", c["cas_f_kt"]) * KT, [h_f])
    prof, r = _arrays()
    n, st, msg = _api.procedure_climb(ac.engine_code, ac.ac, w, h_i, cas_i, h_f, float(mach_f[0]), float(rating),
                                      cas_i, 0.95, prof, r)
    check_status(st, msg)
    oprof, o = _arrays()
    n2, st, msg = _api.procedure_climb_optimum(ac.engine_code, ac.ac, w, h_i, cas_i, h_f, float(mach_f[0]),
                                               float(rating), oprof, o)
    check_status(st, msg)
    return ClimbCase(float(weight_kn), float(rating), c["cas_i_kt"], None, float(r[0]), float(r[1]), float(r[2]),
                     float(r[3]), float(o[0]), float(o[1]), float(o[2]), bool(o[3] == 1.0),
                     _profile(prof, n), _profile(oprof, n2), ac.name, True)


@dataclass(frozen=True)
class CruiseCase:
    """The constant-Mach cruise with a fixed arrival time (Section 4.2) and the minimum-fuel
    bang-singular-bang cruise."""

    weight_kn: float
    arrival_time_h: float
    mach: float                 #: M_cr
    cruise_speed_mps: float     #: V_cr, m/s
    fuel_kg: float
    optimal_fuel_kg: float
    optimal_k_mps: float | None        #: the singular arc's constant k (m/s); None for the turboprop
    optimal_rating: tuple[float, float] | None   #: lowest and highest pi on the singular arc
    optimal_arc_speeds: tuple[float, float] | None   #: the singular arc's first and last TAS, m/s
    procedure: Profile
    optimum: Profile
    #: The dynamic program over speed with the cost index searched for t_f (F-94's check),
    #: when asked for: its fuel (kg) at t_f and cost index (kg/s); None otherwise.
    dp_fuel_kg: float | None = None
    dp_cost_index_kg_s: float | None = None
    aircraft: str = "Boeing 767-300ER"
    #: The turboprop: the optimum is the dynamic program (F-108), optimal_fuel_kg its fuel.
    turboprop: bool = False


def cruise(weight_kn: float, arrival_time_h: float, *, aircraft=None, pi_max: float = CRUISE_PI_MAX,
           pi_min: float = CRUISE_PI_MIN, case: dict | None = None, dp_stages: int | None = None,
           dp_speed_step_mps: float = 0.25) -> CruiseCase:
    """The paper's cruise (8,000 km at 10,000 m, 240 m/s to 180 m/s) at an initial weight (kN)
    arriving after arrival_time_h (h). With dp_stages, also the dynamic program over speed
    (dp_stages equal stages, speeds 175 to 250 m/s in steps of dp_speed_step_mps)."""
    ac = _polar_jet(aircraft)
    c = dict(KING_AIR_CRUISE_CASE if _turboprop(ac) else CRUISE_CASE, **(case or {}))
    w = _positive("weight_kn", weight_kn) * 1000.0
    t_f = _positive("arrival_time_h", arrival_time_h) * 3600.0
    args = (ac.engine_code, ac.ac, w, c["h_m"], c["v_i_mps"], c["v_f_mps"], c["x_f_km"] * 1000.0, t_f,
            float(pi_max), float(pi_min))
    prof, r = _arrays()
    n, st, msg = _api.procedure_cruise(*args, prof, r)
    check_status(st, msg)
    if _turboprop(ac):
        # FIDELITY F-108: the optimum is the dynamic program over speed, the cost index searched for t_f
        stages = KING_AIR_DP_STAGES if dp_stages is None else int(dp_stages)
        if stages < 2:
            raise FlightInputError(f"dp_stages: {dp_stages!r} must be 2 or more")
        step = KING_AIR_DP_STEP_MPS
        lo = min(c["v_i_mps"], c["v_f_mps"]) - 10.0
        hi = max(c["v_i_mps"], c["v_f_mps"]) + 30.0
        oprof, d = _arrays()
        n2, st, msg = _api.procedure_cruise_dp(*args, stages, lo, hi, step, oprof, d)
        check_status(st, msg)
        return CruiseCase(float(weight_kn), float(arrival_time_h), float(r[4]), float(r[3]), float(r[0]), float(d[0]),
                          None, None, None, _profile(prof, n), _profile(oprof, n2), float(d[0]), float(d[1]),
                          ac.name, True)
    oprof, o = _arrays()
    n2, st, msg = _api.procedure_cruise_optimum(*args, oprof, o)
    check_status(st, msg)
    dp_fuel = dp_ci = None
    if dp_stages is not None:
        if int(dp_stages) < 2:
            raise FlightInputError(f"dp_stages: {dp_stages!r} must be 2 or more")
        dprof, d = np.zeros((0, _NCOL), order="F"), np.zeros(_NRES)
        lo = min(175.0, c["v_f_mps"])
        _, st, msg = _api.procedure_cruise_dp(*args, int(dp_stages), lo, max(250.0, c["v_i_mps"]),
                                              float(dp_speed_step_mps), dprof, d)
        check_status(st, msg)
        dp_fuel, dp_ci = float(d[0]), float(d[1])
    return CruiseCase(float(weight_kn), float(arrival_time_h), float(r[4]), float(r[3]), float(r[0]), float(o[0]),
                      float(o[3]), (float(o[8]), float(o[9])), (float(o[4]), float(o[5])), _profile(prof, n), _profile(oprof, n2), dp_fuel, dp_ci)


@dataclass(frozen=True)
class DescentCase:
    """The optimized constant-CAS unpowered descent (Section 4.3) and the energy-state
    maximum-range descent."""

    weight_kn: float
    cas_kt: float               #: CAS_d*, kt
    range_m: float
    time_s: float
    optimal_range_m: float
    optimal_time_s: float
    optimal_monotone: bool
    procedure: Profile
    optimum: Profile
    aircraft: str = "Boeing 767-300ER"
    turboprop: bool = False
    #: The idle fuel (kg) burnt on the way (0 for the polar jet's unpowered descent; the
    #: turboprop burns K16 exp(K17 h) floored at WFIDLE at zero thrust, F-107).
    fuel_kg: float = 0.0
    optimal_fuel_kg: float = 0.0


def descent(weight_kn: float, *, aircraft=None, case: dict | None = None) -> DescentCase:
    """The paper's descent (M 0.80 at 33,000 ft to 210 kt CAS at 9,000 ft) at a weight (kN):
    CAS_d in [CAS_f, CAS_i], eq. (10)."""
    ac = _polar_jet(aircraft)
    c = dict(KING_AIR_DESCENT_CASE if _turboprop(ac) else DESCENT_CASE, **(case or {}))
    w = _positive("weight_kn", weight_kn) * 1000.0
    h_i, h_f = c["h_i_ft"] * FT, c["h_f_ft"] * FT
    cas_f = c["cas_f_kt"] * KT
    if "cas_i_kt" in c:
        _, _, mach_i = speeds("cas", _positive("cas_i_kt", c["cas_i_kt"]) * KT, [h_i])
        c["mach_i"] = float(mach_i[0])
    _, cas_i, _ = speeds("mach", c["mach_i"], [h_i])
    res = np.zeros(_NRES)
    check_status(*_api.procedure_descent_optimize(ac.engine_code, ac.ac, w, h_i, c["mach_i"], h_f, cas_f, cas_f,
                                                  float(cas_i[0]), res))
    cas_d = float(res[1])
    prof, r = _arrays()
    n, st, msg = _api.procedure_descent(ac.engine_code, ac.ac, w, h_i, c["mach_i"], h_f, cas_f, cas_d, prof, r)
    check_status(st, msg)
    oprof, o = _arrays()
    n2, st, msg = _api.procedure_descent_optimum(ac.engine_code, ac.ac, w, h_i, c["mach_i"], h_f, cas_f, oprof, o)
    check_status(st, msg)
    return DescentCase(float(weight_kn), cas_d / KT, float(r[0]), float(r[1]), float(o[2]), float(o[1]),
                       bool(o[3] == 1.0), _profile(prof, n), _profile(oprof, n2), ac.name, _turboprop(ac),
                       float(r[2]), float(o[0]))
