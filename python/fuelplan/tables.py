"""The fuel-model accuracy checks of Appendix B: Table B-2 (King Air 200) and Table B-4
(Cessna 421C), recomputed through the core beside the printed FB_CAL column.

The conditions each table was computed with are not all printed; the ones that reproduce
it are documented in docs/fidelity.md:

* Table B-2: T = 3600 s, W = 11,000 lb (printed), ISA density at H (FIDELITY F-02),
  1 kt = 6080/3600 ft/s (FIDELITY F-01); four rows stay half a pound off (FIDELITY F-05).
* Table B-4: T = 3600 s, W = 7,450 lb (MTOW; no weight is printed), rho0 = 0.002377
  (FIDELITY F-02), 1 kt = 6076.1155/3600 ft/s (FIDELITY F-01); one row is read as a misprint
  of the speed (FIDELITY F-06).
* The difference reported is core FB_CAL - printed FB_CAL, the printed % column used as
  printed (FIDELITY F-08); the summary statistics are the population ones (FIDELITY F-07).
"""

from __future__ import annotations

import csv
import statistics
from dataclasses import dataclass

import numpy as np

from ._data import data_path
from .aircraft import load_aircraft
from .fuel import FPS_PER_KT, FPS_PER_KT_6080, RHO0_B4, RHO0_ISA, isa_density, segment_burn

__all__ = ["TableCheck", "CONDITIONS", "reproduce", "reproduce_all", "read_table", "summary",
           "rows_json", "format_report"]


@dataclass(frozen=True)
class Conditions:
    aircraft: str
    file: str
    time: float  # s
    weight: float  # lb
    rho0: float  # slug/ft^3, sea-level density of the ISA law
    fps_per_kt: float


CONDITIONS = {
    "B-2": Conditions("king_air_200", "table_b2.csv", 3600.0, 11000.0, RHO0_ISA, FPS_PER_KT_6080),
    "B-4": Conditions("cessna_421c", "table_b4.csv", 3600.0, 7450.0, RHO0_B4, FPS_PER_KT),
}


@dataclass(frozen=True)
class TableCheck:
    """One table as printed (``rows``, a dict of columns) and the core's FB_CAL."""

    table: str
    rows: dict[str, np.ndarray]
    fb_cal: np.ndarray

    @property
    def difference(self) -> np.ndarray:
        """Core FB_CAL minus printed FB_CAL, lb (FIDELITY F-08: not B.2's FB_REF - FB_CAL)."""
        return self.fb_cal - self.rows["fb_cal"]


def read_table(name: str) -> dict[str, np.ndarray]:
    """The printed table as columns (rpm, [mp,] h, v, fb_ref, fb_cal, delta, pct)."""
    path = data_path("tables", CONDITIONS[name].file)
    with path.open() as fh:
        lines = [line for line in fh if line.strip() and not line.lstrip().startswith("#")]
    reader = csv.DictReader(lines)
    records = list(reader)
    return {key: np.array([float(r[key]) for r in records]) for key in reader.fieldnames}


def reproduce(name: str) -> TableCheck:
    """Recompute FB_CAL of table ``name`` ("B-2" or "B-4") through the core."""
    cond = CONDITIONS[name]
    rows = read_table(name)
    aircraft = load_aircraft(cond.aircraft)
    h, v = rows["h"], rows["v"]
    fb = segment_burn(aircraft, h, h, v, v, cond.time, cond.weight, isa_density(h, cond.rho0),
                      fps_per_kt=cond.fps_per_kt)
    return TableCheck(name, rows, np.asarray(fb))


def reproduce_all() -> list[TableCheck]:
    return [reproduce("B-2"), reproduce("B-4")]


def summary(pct) -> dict[str, float]:
    """Mean, standard deviation and variance (population) of a % column (FIDELITY F-07:
    Table B-4's printed SD is the sample one, a strict xfail)."""
    pct = [float(p) for p in pct]
    return {"mean": statistics.fmean(pct), "sd": statistics.pstdev(pct),
            "variance": statistics.pvariance(pct)}


def rows_json(checks: list[TableCheck]) -> list[dict]:
    out = []
    for check in checks:
        r = check.rows
        for i in range(len(check.fb_cal)):
            row = {"table": check.table, "rpm": r["rpm"][i]}
            if "mp" in r:
                row["mp"] = r["mp"][i]
            row.update(h=r["h"][i], v=r["v"][i], fb_ref=r["fb_ref"][i],
                       fb_cal_printed=r["fb_cal"][i], fb_cal=round(float(check.fb_cal[i]), 4))
            out.append({k: (float(x) if not isinstance(x, str) else x) for k, x in row.items()})
    return out


def _decimals(name: str) -> int:
    return 0 if name == "B-2" else 1


def format_report(checks: list[TableCheck]) -> str:
    """Each table as reproduced, row beside printed row, then the summary statistics."""
    from .aircraft import tomllib

    lines = []
    for check in checks:
        r = check.rows
        nd = _decimals(check.table)
        tol = 0.5 if check.table == "B-2" else 0.1
        cond = CONDITIONS[check.table]
        lines.append(f"TABLE {check.table}  {cond.aircraft}  T={cond.time:g} s  W={cond.weight:g} lb")
        mp = "  MP  " if "mp" in r else ""
        lines.append(f"  RPM {mp}     H     V  FB_REF  FB_CAL(printed)  FB_CAL(core)    diff  match")
        n_ok = 0
        for i in range(len(check.fb_cal)):
            ok = round(float(check.fb_cal[i]), nd) == r["fb_cal"][i] if nd == 0 else \
                abs(check.difference[i]) <= tol + 1e-9
            n_ok += ok
            mps = f"{r['mp'][i]:5.1f} " if "mp" in r else ""
            lines.append(f" {r['rpm'][i]:4.0f} {mps}{r['h'][i]:6.0f} {r['v'][i]:5.0f} {r['fb_ref'][i]:7.0f}"
                         f" {r['fb_cal'][i]:16.{nd}f} {check.fb_cal[i]:13.2f} {check.difference[i]:+7.2f}"
                         f"  {'yes' if ok else 'NO'}")
        rule = "equal after rounding" if nd == 0 else f"within {tol} lb"
        lines.append(f"  {n_ok} of {len(check.fb_cal)} rows {rule}; largest |diff| "
                     f"{np.max(np.abs(check.difference)):.2f} lb")
        with data_path("tables", cond.file.replace(".csv", "_summary.toml")).open("rb") as fh:
            printed = tomllib.load(fh)
        got = summary(r["pct"])
        lines.append("  % column (printed values, population statistics):")
        for key in ("mean", "sd", "variance"):
            lines.append(f"    {key:8s} recomputed {got[key]:+.3f}   printed {printed[key + '_pct']:+.2f}")
        lines.append("")
    return "\n".join(lines)
