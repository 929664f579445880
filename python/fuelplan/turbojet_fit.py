"""The report's turbojet form (Appendix A.1) fitted to the B767-300ER model (``fuelplan fit-turbojet``).

The core determines the constants (fortran/turbojet_fit.f90; the method in docs/fidelity.md
F-77): K1, K2 from the drag, K10..K14 from F_n/W_f (K11 by a search), LAM1's K7..K9, the
A1..A5 maximum-flow rows and WFIDLE. This module states the envelope, writes the aircraft
file, and prints the accuracy table in the layout of Table B-2 (FB_REF the B767 model's fuel
flow, FB_CAL the fitted form's, Delta = FB_REF - FB_CAL, % = Delta / FB_REF x 100), both
columns recomputed through the core's performance routine from the written file.
"""

from __future__ import annotations

import statistics
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import _wrapped
from .aircraft import CONSTANT_NAMES, Aircraft, load_aircraft
from .errors import check_status
from .performance import performance

__all__ = ["Envelope", "FitResult", "fit_turbojet", "aircraft_toml", "accuracy_rows", "summary",
           "format_report"]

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


@dataclass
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


_TURBOJET_KEYS = ["SW", "K1", "K2", "K7", "K8", "K9", "K10", "K11", "K12", "K13", "K14",
                  "GU1", "GU2", "GU3", "GD1", "GD2", "GD3", "GD4", "FDM1", "FDM2", "FDM3", "WFIDLE",
                  "L1", "L2", "L3", "L4", "VNE", "VS", "MTOW", "OEW", "VMO", "MMO", "HMAX", "WUNREACH"]

_NOTES = {
    "SW": "ft^2, S_REF 283.3 m^2 / 0.3048^2",
    "K1": "C_D = K1 + K2 C_L^2, least squares of the relative drag error",
    "K7": "LAM1 threshold, lbf" , "K8": "LAM1 slope", "K9": "LAM1 intercept, lb/s",
    "K10": "A = K10 e^(K11 V_T) + K12 h^2 + K13 h + K14, lbf s/lb", "K11": "s/ft (V_T in ft/s)",
    "K12": "1/ft^2", "K13": "1/ft", "GD4": "R1 = R2 = 1: the B767 model has no flap or gear drag",
    "WFIDLE": "lb/s, the B767 file's (F-78)", "VNE": "kt TAS, highest of VMO/MMO (this MMO) below HMAX",
    "VS": "kt TAS, the B767 file's", "MTOW": "lb", "OEW": "lb", "VMO": "kt CAS",
    "MMO": "the fit's highest Mach: the form has no drag rise (F-79)", "HMAX": "ft", "WUNREACH": "lb (F-76)",
}


def aircraft_toml(result: FitResult) -> str:
    """The fitted aircraft as an aircraft file (the layout of fixtures/aircraft/*.toml)."""
    c = result.constants
    env = result.envelope
    lines = [
        "# The report's turbojet form (NASA CR-3533 Appendix A.1, Figures A-1/A-3) fitted to the",
        "#   Boeing 767-300ER model of Franco, Valenzuela and Rivas (fixtures/aircraft/b767_300er.toml)",
        "#   by `fuelplan fit-turbojet` (fortran/turbojet_fit.f90; the method: docs/fidelity.md F-77).",
        "#   GENERATED: do not edit by hand; run the command again.",
        f"# Envelope of the fit: {env.describe()}.",
        f"# Maximum-flow rows: c T_M along takeoff M {env.schedule[0]:g}; climb {env.schedule[1]:g} kt CAS"
        f" / M {env.schedule[2]:g}; cruise {env.schedule[3]:g} kt CAS / M {env.schedule[4]:g}; 0 ft to HMAX.",
        f"# Accuracy over the fit's {int(result.used.sum())} points (fuelplan fit-turbojet prints the table):"
        f" fuel flow % SD {summary(accuracy_pct(result))['sd']:.2f}; the F_n/W_f form alone {result.a_sd_pct:.3f}%.",
        'name = "Boeing 767-300ER, the report\'s turbojet form fitted to the Franco et al. model"',
        'engine = "turbojet"',
        'source = "fuelplan fit-turbojet (CR-3533 Appendix A.1 form, B767-300ER model of Franco et al.)"',
        "",
        "[constants]",
    ]
    for key in _TURBOJET_KEYS:
        note = _NOTES.get(key)
        lines.append(f"{key} = {c[key]!r}" + (f"    # {note}" if note else ""))
    for phase in ("takeoff", "climb", "cruise"):
        lines += ["", f"[max_fuel_flow.{phase}]    # lb/s, h in ft"]
        for i in range(1, 6):
            lines.append(f"A{i} = {c[f'A{i}_{phase.upper()}']!r}")
    return "\n".join(lines) + "\n"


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


def format_report(result: FitResult, rows: list[AccuracyRow]) -> str:
    lines = ["B767-300ER TURBOJET FORM ACCURACY CHECK (the layout of NASA CR-3533 Table B-2)",
             f"  envelope: {result.envelope.describe()}",
             "  FB_REF: the B767 model's fuel flow c D (Franco et al. eq. (11)-(16)), lb/h;",
             "  FB_CAL: the fitted turbojet form's (Figure A-1), lb/h; Delta = FB_REF - FB_CAL;"
             " % = Delta / FB_REF x 100",
             "       H      V    MACH        W    C_L    FB_REF    FB_CAL    Delta      %"]
    for r in rows:
        lines.append(f"  {r.altitude_ft:6.0f} {r.tas_kt:6.1f} {r.mach:7.3f} {r.weight_lb:8.0f} {r.cl:6.3f}"
                     f" {r.fb_ref:9.1f} {r.fb_cal:9.1f} {r.delta:8.1f} {r.pct:6.2f}")
    s = summary([r.pct for r in rows])
    lines += [f"  Mean = {s['mean']:.2f}%   Standard Deviation = {s['sd']:.2f}%   Variance = {s['variance']:.2f}%"
              f"   (largest |%| {s['max_abs']:.2f}, {s['n']} points)",
              f"  The F_n/W_f form alone (A against 1/(g0 c)): SD {result.a_sd_pct:.3f}%",
              f"  LAM1: SD {result.lam_sd_pct[0]:.3f}% without, {result.lam_sd_pct[1]:.3f}% with the least-squares "
              f"K8 F_n + K9 ({'kept' if result.constants['K7'] == 0.0 else 'left out: K7 above any thrust'})"]
    c = result.constants
    lines.append("  K1 = %r  K2 = %r  K7 = %r  K8 = %r  K9 = %r" % (c["K1"], c["K2"], c["K7"], c["K8"], c["K9"]))
    lines.append("  K10 = %r  K11 = %r  K12 = %r  K13 = %r  K14 = %r"
                 % (c["K10"], c["K11"], c["K12"], c["K13"], c["K14"]))
    return "\n".join(lines) + "\n"


def cli(args) -> int:
    b767 = load_aircraft(args.aircraft)
    env = Envelope()
    kw = {}
    if args.mach_max is not None:
        kw["machs"] = tuple(m for m in _mach_grid(args.mach_max))
    if args.cl_max is not None:
        kw["cl_max"] = args.cl_max
    if args.alt_max is not None:
        kw["altitudes_ft"] = tuple(h for h in env.altitudes_ft if h <= args.alt_max)
    env = Envelope(**{**env.__dict__, **kw})
    result = fit_turbojet(b767, env)
    text = aircraft_toml(result)
    if args.toml:
        Path(args.toml).write_text(text)
        fitted = Aircraft.from_toml(args.toml)
    else:
        import tempfile

        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "fitted.toml"
            path.write_text(text)
            fitted = Aircraft.from_toml(path)
    print(format_report(result, accuracy_rows(b767, fitted, result)), end="")
    if args.toml:
        print(f"  wrote {args.toml}")
    return 0


def _mach_grid(mach_max: float) -> list[float]:
    out = []
    m = 0.50
    while m <= mach_max + 1e-9:
        out.append(round(m, 2))
        m += 0.02
    return out
