"""The report's turbojet form (Appendix A.1) fitted to the B767-300ER model (``fuelplan fit-turbojet``).

The core determines the constants (fortran/turbojet_fit.f90; the method in docs/fidelity.md
F-77): K1, K2 from the drag, K10..K14 from F_n/W_f (K11 by a search), LAM1's K7..K9, the
A1..A5 maximum-flow rows and WFIDLE. This module states the envelope, writes the aircraft
file, and prints the accuracy table in the layout of Table B-2 (FB_REF the B767 model's fuel
flow, FB_CAL the fitted form's, Delta = FB_REF - FB_CAL, % = Delta / FB_REF x 100), both
columns recomputed through the core's performance routine from the written file. The aircraft
file is export.turbojet_toml, the table report.turbojet_fit_report.
"""

from __future__ import annotations

import statistics
from dataclasses import dataclass, field

import numpy as np

from . import _wrapped
from .aircraft import CONSTANT_NAMES, Aircraft, load_aircraft
from .errors import check_status
from .flight import freeze_arrays
from .performance import performance

__all__ = ["Envelope", "FitResult", "fit_turbojet", "accuracy_rows", "accuracy_pct", "summary", "AccuracyRow",
           "mach_grid", "fitted_aircraft"]

_api = _wrapped.Fuelplan_Api


@dataclass(frozen=True)
class Envelope:
    """The grid the constants are fitted over (ISA, level flight).

    Points outside VMO/MMO/HMAX, above the maximum thrust or above ``cl_max`` are left out.
    ``schedule``: the maximum-flow rows' speeds: takeoff Mach; climb CAS (kt), Mach; cruise
    CAS (kt), Mach.
    """

    altitudes_ft: tuple[float, ...] = tuple(float(h) for h in range(10000, 41001, 2000))
    machs: tuple[float, ...] = tuple(round(0.50 + 0.02 * i, 2) for i in range(16))   # 0.50 .. 0.80
    weights_lb: tuple[float, ...] = (250000.0, 300000.0, 350000.0, 400000.0)
    cl_max: float = 0.6
    schedule: tuple[float, ...] = (0.25, 300.0, 0.80, 300.0, 0.80)

    def describe(self) -> str:
        h, m, w = self.altitudes_ft, self.machs, self.weights_lb
        return (f"H {h[0]:.0f}..{h[-1]:.0f} ft ({len(h)}), M {m[0]:.2f}..{m[-1]:.2f} ({len(m)}), "
                f"W {w[0]:.0f}..{w[-1]:.0f} lb ({len(w)}), C_L <= {self.cl_max:g}, within VMO/MMO/HMAX "
                "and the maximum thrust")


@dataclass(frozen=True)
class FitResult:
    constants: dict[str, float]
    envelope: Envelope
    used: np.ndarray
    altitude_ft: np.ndarray
    tas_kt: np.ndarray
    mach: np.ndarray
    weight_lb: np.ndarray
    cl: np.ndarray
    ref_flow: np.ndarray
    fit_flow: np.ndarray
    a_sd_pct: float
    lam_sd_pct: tuple[float, float]
    source: str = field(default="")

    def __post_init__(self) -> None:
        freeze_arrays(self)


def fit_turbojet(aircraft: Aircraft, envelope: Envelope = Envelope()) -> FitResult:
    """The core's fit of the turbojet form to a polar-jet aircraft over ``envelope``."""
    hg = np.asarray(envelope.altitudes_ft, float)
    mg = np.asarray(envelope.machs, float)
    wg = np.asarray(envelope.weights_lb, float)
    n = hg.size * mg.size * wg.size
    acm = np.zeros(len(CONSTANT_NAMES))
    used = np.zeros(n, dtype=np.int32)
    v_kt, cl, ref, fit = (np.zeros(n) for _ in range(4))
    lam = np.zeros(2)
    a_sd, npts, status, message = _api.turbojet_constants_fit(
        aircraft.engine_code, aircraft.ac, hg, mg, wg, float(envelope.cl_max),
        np.asarray(envelope.schedule, float), acm, used, v_kt, cl, ref, fit, lam)
    check_status(status, message)
    # the grid's order: altitude fastest, then Mach, then weight
    ww, mm, hh = np.meshgrid(wg, mg, hg, indexing="ij")
    constants = {name: float(acm[i]) for i, name in enumerate(CONSTANT_NAMES) if name}
    return FitResult(constants, envelope, used.astype(bool), hh.ravel(), v_kt, mm.ravel(), ww.ravel(), cl,
                     ref, fit, float(a_sd), (float(lam[0]), float(lam[1])), aircraft.name)


def accuracy_pct(result: FitResult) -> np.ndarray:
    u = result.used
    return 100.0 * (result.ref_flow[u] - result.fit_flow[u]) / result.ref_flow[u]


def summary(pct) -> dict[str, float]:
    """Mean, SD and variance (population, as Table B-2's) of a % column, and its largest |%|."""
    pct = [float(p) for p in pct]
    return {"mean": statistics.fmean(pct), "sd": statistics.pstdev(pct),
            "variance": statistics.pvariance(pct), "max_abs": max(abs(p) for p in pct), "n": len(pct)}


@dataclass(frozen=True)
class AccuracyRow:
    altitude_ft: float
    tas_kt: float
    mach: float
    weight_lb: float
    cl: float
    fb_ref: float
    fb_cal: float

    @property
    def delta(self) -> float:
        return self.fb_ref - self.fb_cal

    @property
    def pct(self) -> float:
        return 100.0 * self.delta / self.fb_ref


def accuracy_rows(b767: Aircraft, fitted: Aircraft, result: FitResult) -> list[AccuracyRow]:
    """Table B-2's columns at the fit's points, both through the core's performance routine:
    FB_REF from the B767 model, FB_CAL from the fitted aircraft file."""
    u = result.used
    rows = []
    h, v, m, w, cl = (a[u] for a in (result.altitude_ft, result.tas_kt, result.mach, result.weight_lb, result.cl))
    for weight in np.unique(w):
        sel = w == weight
        ref = performance(b767, h[sel], v[sel], float(weight))
        cal = performance(fitted, h[sel], v[sel], float(weight))
        for i, (r, c) in enumerate(zip(ref, cal)):
            rows.append(AccuracyRow(r.altitude_ft, r.tas_kt, float(m[sel][i]), float(weight), float(cl[sel][i]),
                                    r.fuel_flow_lb_h, c.fuel_flow_lb_h))
    return rows


def mach_grid(mach_max: float) -> list[float]:
    out = []
    m = 0.50
    while m <= mach_max + 1e-9:
        out.append(round(m, 2))
        m += 0.02
    return out


def fitted_aircraft(toml_text: str) -> Aircraft:
    """The fitted aircraft read back from its file's text (through a temporary file)."""
    import tempfile
    from pathlib import Path

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "fitted.toml"
        path.write_text(toml_text)
        return Aircraft.from_toml(path)
