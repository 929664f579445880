"""Level-flight performance of any aircraft the core has (``fuelplan performance``).

At ISA, in level unaccelerated flight (thrust = drag): fuel flow (lb/h), drag (lbf), the
maximum thrust (lbf) and fuel flow (lb/h) at that speed, TAS, CAS (kt), Mach, C_L and the
specific range (nmi/lb). The report's forms (King Air, 421C, a fitted turbojet) by Appendix A
with ISA density; the B767-300ER of Franco et al. by its eq. (11)-(16). Everything is computed
by the core (fortran/performance.f90, fortran/jet_model.f90). Its text is report.performance_report,
its JSON export.performance_json.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _wrapped
from .aircraft import Aircraft
from .errors import FlightInputError, check_status
from .fuel import FPS_PER_KT

__all__ = ["PerformanceRow", "performance", "tas_for_mach", "thrust_ceiling", "LIMITS", "default_grid",
           "grid_rows"]

_api = _wrapped.Fuelplan_Api

#: The core's limit codes of a point (fortran/performance.f90).
LIMITS = {0: "", 1: "thrust", 2: "envelope"}


@dataclass(frozen=True)
class PerformanceRow:
    altitude_ft: float
    tas_kt: float
    mach: float
    cas_kt: float
    weight_lb: float
    fuel_flow_lb_h: float
    drag_lbf: float
    max_thrust_lbf: float
    max_fuel_flow_lb_h: float
    cl: float
    limit: str

    @property
    def specific_range_nmi_per_lb(self) -> float:
        return self.tas_kt / self.fuel_flow_lb_h


def tas_for_mach(altitude_ft, mach) -> np.ndarray:
    """True airspeed (kt) of Mach numbers at ISA altitudes (ft), broadcast."""
    h, m = np.broadcast_arrays(np.asarray(altitude_ft, dtype=np.float64), np.asarray(mach, dtype=np.float64))
    h = np.ascontiguousarray(h.ravel())
    m = np.ascontiguousarray(m.ravel())
    v = np.zeros(h.size)
    check_status(*_api.tas_for_mach(h, m, v))
    return v


def performance(aircraft: Aircraft, altitude_ft, tas_kt, weight_lb: float, *,
                fps_per_kt: float = FPS_PER_KT) -> list[PerformanceRow]:
    """Level-flight performance at the points (altitude_ft[i], tas_kt[i]), weight in lb.

    ``fps_per_kt`` is the knot of the report's forms (docs/fidelity.md F-01): the planner's
    international knot by default; Table B-2 was computed with 6080/3600 ft/s.
    """
    h, v = np.broadcast_arrays(np.asarray(altitude_ft, dtype=np.float64), np.asarray(tas_kt, dtype=np.float64))
    h = np.ascontiguousarray(h.ravel())
    v = np.ascontiguousarray(v.ravel())
    n = h.size
    out = [np.zeros(n) for _ in range(7)]
    limit = np.zeros(n, dtype=np.int32)
    check_status(*_api.level_performance(aircraft.engine_code, aircraft.ac, h, v, float(weight_lb),
                                         float(fps_per_kt), *out, limit))
    flow, drag, tmax, fmax, mach, cas, cl = out
    return [PerformanceRow(float(h[i]), float(v[i]), float(mach[i]), float(cas[i]), float(weight_lb),
                           float(flow[i]), float(drag[i]), float(tmax[i]), float(fmax[i]), float(cl[i]),
                           LIMITS[int(limit[i])]) for i in range(n)]


def thrust_ceiling(aircraft: Aircraft, weight_lb: float, rate_of_climb_fpm: float = 0.0) -> float:
    """The polar jet's thrust ceiling (ft, ISA) at a weight (lb) and residual climb (ft/min)."""
    ceiling, status, message = _api.jet_ceiling(aircraft.engine_code, aircraft.ac, float(weight_lb),
                                                float(rate_of_climb_fpm))
    check_status(status, message)
    return float(ceiling)


def default_grid(aircraft: Aircraft) -> tuple[list[float], list[float] | None, list[float] | None]:
    """Altitudes (ft) and Mach numbers or TAS (kt) when none are given."""
    if aircraft.engine in ("polar_jet", "turbojet"):
        return [20000.0, 25000.0, 30000.0, 35000.0, 39000.0], [0.70, 0.74, 0.78, 0.80, 0.82, 0.84], None
    vne = aircraft["VNE"]
    return [0.0, 10000.0, 20000.0, 30000.0], None, [v for v in (150.0, 180.0, 210.0, 240.0, 270.0) if v <= vne]


def grid_rows(aircraft: Aircraft, weight: float | None, altitudes, machs, tas,
             fps_per_kt: float = FPS_PER_KT) -> list[PerformanceRow]:
    """The command's grid: every altitude with every Mach (or TAS), at ``weight`` (lb; MTOW
    when None)."""
    if machs and tas:
        raise FlightInputError("--mach, --tas: give one of them, not both")
    h0, m0, v0 = default_grid(aircraft)
    altitudes = list(altitudes or h0)
    if not machs and not tas:
        machs, tas = m0, v0
    w = aircraft["MTOW"] if weight is None else weight
    hh, ss = np.meshgrid(np.asarray(altitudes, float), np.asarray(machs or tas, float), indexing="ij")
    hh, ss = hh.ravel(), ss.ravel()
    v = tas_for_mach(hh, ss) if machs else ss
    return performance(aircraft, hh, v, w, fps_per_kt=fps_per_kt)
