"""Files a plan is written to: JSON and CSV of a Section 4 plan (one row per distance node,
with the segment that leaves it), JSON and CSV of a Section 7 restricted-move plan, the JSON of
a comparison of the planners, and the ``[ridge]`` TOML table of a ridge fit."""

from __future__ import annotations

import csv
import io
import math

from .compare_aircraft import path_speeds
from .energy_state import EnergyState
from .flight import Plan
from .navlog import LEG_KEYS
from .review import Review, nmi_per_lb
from .routeplan import RoutePlan
from .section7 import MethodComparison, RestrictedPlan, RidgeFit
from .turbojet_fit import accuracy_pct as _pct, summary as _summary

__all__ = ["plan_json", "plan_csv", "restricted_json", "restricted_csv", "method_comparison_json",
           "ridge_toml", "review_json", "performance_json", "turbojet_toml", "aircraft_comparison_json",
           "procedures_json", "navlog_json", "navlog_csv",
           "batch_csv", "write_batch_rows", "BATCH_SUFFIXES"]

COLUMNS = ["node", "distance_nmi", "altitude_node", "velocity_node", "density_altitude_ft",
           "pressure_altitude_ft", "tas_kt", "weight_lb", "iop", "iflag", "segment_burn_lb",
           "segment_time_s", "updated_pressure_altitude_ft", "updated_tas_kt",
           "updated_weight_lb", "updated_segment_burn_lb"]


def plan_csv(plan: Plan) -> str:
    """The path and its segments as CSV text (the last node has no segment)."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    upd = plan.updated
    cols = COLUMNS if upd is not None else COLUMNS[:12]
    writer.writerow(cols)
    p = len(plan.distance_nodes)
    iop, iflag = plan.iop_path, plan.iflag_path
    for k in range(p):
        last = k == p - 1
        row = [k + 1, f"{plan.distance_nodes[k]:.4f}", int(plan.altitude_index[k]),
               int(plan.velocity_index[k]), f"{plan.density_altitude[k]:.4f}",
               f"{plan.pressure_altitude[k]:.4f}", f"{plan.tas[k]:.4f}", f"{plan.weight[k]:.4f}",
               "" if last else int(iop[k]), "" if last else int(iflag[k]),
               "" if last else f"{plan.segment_burn[k]:.4f}",
               "" if last else f"{plan.segment_time[k]:.3f}"]
        if upd is not None:
            row += [f"{upd.pressure_altitude[k]:.4f}", f"{upd.tas[k]:.4f}", f"{upd.weight[k]:.4f}",
                    "" if last else f"{upd.segment_burn[k]:.4f}"]
        writer.writerow(row)
    return out.getvalue()


def plan_json(plan: Plan) -> dict:
    """The JSON of ``fuelplan replay --json`` and ``fuelplan plan --json``."""
    p = len(plan.distance_nodes)
    out = {
        "title": plan.flight.title,
        "mode": plan.flight.mode,
        "path": [{"distance": float(plan.distance_nodes[k]),
                  "altitude_node": int(plan.altitude_index[k]),
                  "velocity_node": int(plan.velocity_index[k]),
                  "density_altitude": float(plan.density_altitude[k]),
                  "pressure_altitude": float(plan.pressure_altitude[k]),
                  "tas": float(plan.tas[k])} for k in range(p)],
        "segments": [{"d1": float(plan.distance_nodes[k]), "d2": float(plan.distance_nodes[k + 1]),
                      "v1": float(plan.tas[k]), "v2": float(plan.tas[k + 1]),
                      "h1": float(plan.pressure_altitude[k]), "h2": float(plan.pressure_altitude[k + 1]),
                      "burn": float(plan.segment_burn[k]), "time": float(plan.segment_time[k])}
                     for k in range(p - 1)],
        "arrival_weight": plan.arrival_weight,
        "departure_weight": plan.departure_weight,
        "mtow_exceeded": plan.mtow_exceeded,
        "burn_evaluations": plan.burn_evaluations,
        "iop": [int(x) for x in plan.iop_path],
        "iflag": [int(x) for x in plan.iflag_path],
    }
    if plan.updated is not None:
        u = plan.updated
        out["updated"] = {
            "departure_weight": u.departure_weight,
            "arrival_weight": u.arrival_weight,
            "updates": [{"node": x.node, "weight": x.weight, "altitude": x.altitude,
                         "velocity": x.velocity} for x in u.updates],
            "segments": [{"d1": float(plan.distance_nodes[k]), "d2": float(plan.distance_nodes[k + 1]),
                          "v1": float(u.tas[k]), "v2": float(u.tas[k + 1]),
                          "h1": float(u.pressure_altitude[k]), "h2": float(u.pressure_altitude[k + 1]),
                          "burn": float(u.segment_burn[k]), "weight_end": float(u.weight[k + 1])}
                         for k in range(p - 1)],
        }
    return out


def restricted_json(result: RestrictedPlan) -> dict:
    """The JSON of ``fuelplan plan --method restricted-move --json``."""
    return {"method": "restricted-move", "constrained": result.constrained,
            "plane": list(result.W.shape), "departure_weight": result.departure_weight,
            "arrival_weight": result.arrival_weight, "fuel": result.fuel, "time": result.time,
            "moves": result.moves, "burn_evaluations": result.burn_evaluations,
            "mtow_exceeded": result.mtow_exceeded, "ridge": result.ridge,
            "path": [{"i_d": k + 1, "i_k": int(result.k_index[k]), "i_p": int(result.p_index[k]),
                      "distance": float(result.distance_nodes[k]),
                      "density_altitude": float(result.density_altitude[k]),
                      "pressure_altitude": float(result.pressure_altitude[k]),
                      "tas": float(result.tas[k]), "weight": float(result.weight[k])}
                     for k in range(len(result.distance_nodes))],
            "segment_burn": result.segment_burn.tolist(), "segment_time": result.segment_time.tolist()}


def restricted_csv(result: RestrictedPlan) -> str:
    """The restricted-move path as CSV, one row per diagonal I_d."""
    rows = ["i_d,i_k,i_p,distance_nmi,density_altitude_ft,pressure_altitude_ft,tas_kt,weight_lb,burn_to_next_lb"]
    for k in range(len(result.distance_nodes)):
        burn = f"{result.segment_burn[k]:.6f}" if k < len(result.segment_burn) else ""
        rows.append(f"{k + 1},{result.k_index[k]},{result.p_index[k]},{result.distance_nodes[k]:.6f},"
                    f"{result.density_altitude[k]:.4f},{result.pressure_altitude[k]:.4f},{result.tas[k]:.4f},"
                    f"{result.weight[k]:.6f},{burn}")
    return "\n".join(rows) + "\n"


def method_comparison_json(cmp: MethodComparison) -> dict:
    """The JSON of ``fuelplan compare-methods --json``."""
    def arr(x):
        return None if x is None else [float(v) for v in x]
    return {"flight": cmp.flight.title,
            "rows": [{"name": r.name, "fuel": r.fuel, "forward_fuel": r.forward, "time": r.time,
                      "burn_evaluations": r.evaluations, "structure": r.structure, "note": r.note,
                      "distance": arr(r.distance), "density_altitude": arr(r.altitude), "tas": arr(r.tas)}
                     for r in cmp.rows],
            # what Section 7 lacks when its rows could not be computed (null when they were)
            "section7_missing": cmp.missing or None}


def ridge_toml(fit: RidgeFit, source: str = "") -> str:
    """The ``[ridge]`` table of an aircraft file for a fit."""
    lines = ["[ridge]"]
    if source:
        lines.append(f'source = "{source}"')
    for name, value in fit.constants.items():
        lines.append(f"{name} = {value:.8g}")
    return "\n".join(lines) + "\n"


def review_json(r: Review) -> dict:
    """The JSON of ``fuelplan review --json`` (docs/logbook.md): fuel lb, time min, nmi/lb."""
    def leg(x):
        d = x.d2 - x.d1
        return {"d1_nmi": x.d1, "d2_nmi": x.d2, "planned_fuel_lb": x.planned_fuel_lb,
                "actual_fuel_lb": x.actual_fuel_lb, "replanned_fuel_lb": x.replanned_fuel_lb,
                "planned_time_min": x.planned_time_min, "actual_time_min": x.actual_time_min,
                "planned_nmi_per_lb": nmi_per_lb(d, x.planned_fuel_lb),
                "actual_nmi_per_lb": nmi_per_lb(d, x.actual_fuel_lb)}

    return {
        "flight_id": r.flight_id, "tail": r.tail, "title": r.title, "distance_nmi": r.distance_nmi,
        "planned_fuel_lb": r.planned_fuel_lb, "actual_fuel_lb": r.actual_fuel_lb,
        "replanned_fuel_lb": r.replanned_fuel_lb,
        "planned_time_min": r.planned_time_min, "actual_time_min": r.actual_time_min,
        "planned_nmi_per_lb": nmi_per_lb(r.distance_nmi, r.planned_fuel_lb),
        "actual_nmi_per_lb": nmi_per_lb(r.distance_nmi, r.actual_fuel_lb),
        "replanned_nmi_per_lb": nmi_per_lb(r.distance_nmi, r.replanned_fuel_lb),
        "conditions_fuel_lb": r.conditions_fuel_lb, "flying_fuel_lb": r.flying_fuel_lb,
        "observations": r.observations, "replan_error": r.replan_error, "fuel_factor": r.fuel_factor,
        "legs": [leg(x) for x in r.legs],
    }
# ---- issue 11: the jet ------------------------------------------------------------------------

def performance_json(rows) -> list[dict]:
    out = []
    for r in rows:
        out.append({"altitude_ft": r.altitude_ft, "tas_kt": round(r.tas_kt, 4), "mach": round(r.mach, 5),
                    "cas_kt": round(r.cas_kt, 4), "weight_lb": r.weight_lb,
                    "fuel_flow_lb_h": round(r.fuel_flow_lb_h, 4), "drag_lbf": round(r.drag_lbf, 4),
                    "max_thrust_lbf": round(r.max_thrust_lbf, 4),
                    "max_fuel_flow_lb_h": round(r.max_fuel_flow_lb_h, 4), "cl": round(r.cl, 5),
                    "specific_range_nmi_per_lb": round(r.specific_range_nmi_per_lb, 6),
                    "limit": r.limit or None})
    return out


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


def turbojet_toml(result) -> str:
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
        f" fuel flow % SD {_summary(_pct(result))['sd']:.2f}; the F_n/W_f form alone {result.a_sd_pct:.3f}%.",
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



def aircraft_comparison_json(c) -> dict:
    def path(p):
        mach, cas = path_speeds(p.pressure_altitude, p.tas)
        return [{"distance_nmi": float(p.distance_nodes[k]), "pressure_altitude_ft": float(p.pressure_altitude[k]),
                 "tas_kt": float(p.tas[k]), "mach": float(mach[k]), "cas_kt": float(cas[k])}
                for k in range(len(p.distance_nodes))]
    return {"flight": c.flight.title,
            "a": {"aircraft": c.first.flight.aircraft.name, "fuel_lb": c.fuel(c.first), "path": path(c.first),
                  "b_fuel_along_lb": c.fuel(c.second_on_first)},
            "b": {"aircraft": c.second.flight.aircraft.name, "fuel_lb": c.fuel(c.second), "path": path(c.second),
                  "a_fuel_along_lb": c.fuel(c.first_on_second)}}


# ---- issue 12: the standard procedures (procedures.py) -----------------------------------------

_KG_PER_LB = 0.45359237
_N_PER_LBF = _KG_PER_LB * 9.80665


def procedures_json(kind: str, cases: list) -> list[dict]:
    """`fuelplan procedures KIND --json`: one object per case, SI units and kg as the keys say.
    The turboprop's cases (the King Air) keep those keys in the units they name and add
    ``aircraft`` and the lb, nmi and ft forms of the same numbers (F-107)."""
    out = []
    for c in cases:
        if getattr(c, "turboprop", False):
            out.append(_turboprop_json(kind, c))
            continue
        if kind == "climb":
            out.append({"weight_kn": c.weight_kn, "cas_kt": round(c.cas_kt, 3), "mach": round(c.mach, 5),
                        "fuel_kg": round(c.fuel_kg, 3), "time_s": round(c.time_s, 3), "range_m": round(c.range_m, 1),
                        "optimal_fuel_kg": round(c.optimal_fuel_kg, 3), "optimal_time_s": round(c.optimal_time_s, 3),
                        "optimal_range_m": round(c.optimal_range_m, 1), "rating": c.rating})
        elif kind == "cruise":
            row = {"weight_kn": c.weight_kn, "arrival_time_h": c.arrival_time_h, "mach": round(c.mach, 5),
                   "fuel_kg": round(c.fuel_kg, 3), "optimal_fuel_kg": round(c.optimal_fuel_kg, 3)}
            if c.dp_fuel_kg is not None:
                row.update(dp_fuel_kg=round(c.dp_fuel_kg, 3), dp_cost_index_kg_s=round(c.dp_cost_index_kg_s, 5))
            out.append(row)
        else:
            out.append({"weight_kn": c.weight_kn, "cas_kt": round(c.cas_kt, 3), "range_m": round(c.range_m, 1),
                        "time_s": round(c.time_s, 3), "optimal_range_m": round(c.optimal_range_m, 1),
                        "optimal_time_s": round(c.optimal_time_s, 3)})
    return out


def energy_state_json(result: EnergyState, *, winds_ignored: bool = False) -> dict:
    """The JSON of ``fuelplan energy-state --json``."""
    out = {"fuel_lb": result.fuel_lb, "time_min": result.time_min, "e_max_ft": result.e_max_ft,
           "cruise_altitude_ft": result.cruise_altitude_ft, "cruise_tas_kt": result.cruise_tas_kt,
           "climb_nmi": result.climb_nmi, "cruise_nmi": result.cruise_nmi, "descent_nmi": result.descent_nmi,
           "cost_index_lb_per_h": None if math.isinf(result.cost_index) else result.cost_index,
           "sigma": result.sigma, "weight_lb": list(result.weight_lb), "winds_ignored": winds_ignored,
           "summary": result.summary}
    for seg in ("climb", "descent"):
        out[seg] = {k: [float(x) for x in a] for k, a in getattr(result, seg).items()}
    return out


def _turboprop_json(kind: str, c) -> dict:
    """One King Air case: the issue's keys (kN, kg, kt, m, s as named) and their lb, nmi forms."""
    row = {"aircraft": c.aircraft, "weight_kn": round(c.weight_kn, 6),
           "weight_lb": round(c.weight_kn * 1000.0 / _N_PER_LBF, 3)}
    if kind == "climb":
        row.update(cas_kt=c.cas_kt, mach=c.mach, fuel_kg=round(c.fuel_kg, 3), time_s=round(c.time_s, 3),
                   range_m=round(c.range_m, 1), optimal_fuel_kg=round(c.optimal_fuel_kg, 3),
                   optimal_time_s=round(c.optimal_time_s, 3), optimal_range_m=round(c.optimal_range_m, 1),
                   rating=c.rating, fuel_lb=round(c.fuel_kg / _KG_PER_LB, 3),
                   optimal_fuel_lb=round(c.optimal_fuel_kg / _KG_PER_LB, 3),
                   range_nmi=round(c.range_m / 1852.0, 3), optimal_range_nmi=round(c.optimal_range_m / 1852.0, 3))
    elif kind == "cruise":
        row.update(arrival_time_h=c.arrival_time_h, mach=round(c.mach, 5),
                   cruise_speed_kt=round(c.cruise_speed_mps * 3600.0 / 1852.0, 3), fuel_kg=round(c.fuel_kg, 3),
                   optimal_fuel_kg=round(c.optimal_fuel_kg, 3), optimal="dynamic program (F-108)",
                   dp_cost_index_kg_s=round(c.dp_cost_index_kg_s, 6), fuel_lb=round(c.fuel_kg / _KG_PER_LB, 3),
                   optimal_fuel_lb=round(c.optimal_fuel_kg / _KG_PER_LB, 3))
    else:
        row.update(cas_kt=round(c.cas_kt, 3), range_m=round(c.range_m, 1), time_s=round(c.time_s, 3),
                   optimal_range_m=round(c.optimal_range_m, 1), optimal_time_s=round(c.optimal_time_s, 3),
                   range_nmi=round(c.range_m / 1852.0, 3), optimal_range_nmi=round(c.optimal_range_m / 1852.0, 3),
                   fuel_lb=round(c.fuel_kg / _KG_PER_LB, 3), optimal_fuel_lb=round(c.optimal_fuel_kg / _KG_PER_LB, 3))
    return row




def navlog_json(route_plan: RoutePlan) -> dict:
    """The navigation log as JSON: ``legs`` (:data:`~fuelplan.navlog.LEG_KEYS`), the totals
    (each the sum of the legs), the fuel, the route's legs and the notes (FIDELITY F-50)."""
    rp = route_plan
    log = rp.navlog
    return {
        # FIDELITY F-102: the mode the core planned, as the plan's Flight carries it
        "title": log.title, "mode": rp.plan.flight.mode, "aircraft": rp.route.aircraft.name,
        "weather": str(rp.route.weather.name),
        "departure_time": rp.route.departure_time.isoformat() if rp.route.departure_time else None,
        "units": {"distance": "nmi", "course": "deg (true; magnetic = true + variation, variation west-positive)",
                  "altitude": "ft pressure altitude", "speed": "kt", "temperature": "C",
                  "fuel": "lb", "fuel_flow": "lb/h", "time": "min"},
        "legs": list(log.legs),
        "total_distance_nmi": log.total_distance_nmi,
        "trip_fuel_lb": log.trip_fuel_lb, "trip_time_min": log.trip_time_min,
        "fuel": rp.fuel.as_dict(),
        "route": [{"name": leg.start.name, "to": leg.end.name, "distance_nmi": leg.distance_nmi,
                   "true_course": leg.true_course, "variation": leg.variation,
                   "magnetic_course": leg.magnetic_course} for leg in rp.legs],
        # where the weather was taken (F-100: one sample at each distance node) and the altimeter
        # setting that turned its levels through 12,000 ft MSL into pressure altitudes (F-101)
        "weather_samples": [{"name": n, "distance_nmi": float(d), "lat": float(la), "lon": float(lo),
                             "altimeter_inhg": None if a != a else float(a)}
                            for n, d, la, lo, a in zip(rp.samples.names, rp.samples.distance, rp.samples.lat,
                                                       rp.samples.lon, rp.samples.altimeter)],
        "notes": list(rp.notes),
    }


def navlog_csv(route_plan: RoutePlan) -> str:
    """The navigation log's legs as CSV, one row a leg, the columns of ``LEG_KEYS``."""
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(LEG_KEYS), lineterminator="\n")
    writer.writeheader()
    for leg in route_plan.navlog.legs:
        writer.writerow(leg)
    return buf.getvalue()


def tradeoff_json(t) -> list:
    """``fuelplan tradeoff --json``: one object a plan, {cost_index (lb/h), fuel_lb, time_min}."""
    return [{"cost_index": p.cost_index, "fuel_lb": p.fuel_lb, "time_min": p.time_min} for p in t.points]


# ---- batch rows (issue 14) ------------------------------------------------------------------

#: The files ``fuelplan batch --out`` writes.
BATCH_SUFFIXES = (".parquet", ".csv")


def batch_csv(rows) -> str:
    """A batch's rows (a DataFrame, python/fuelplan/batch.py's columns) as CSV text; the
    numbers as Python writes them (repr), so that they read back exactly."""
    return rows.to_csv(index=False, lineterminator="\n")


def write_batch_rows(rows, path) -> None:
    """Write a batch's rows to ``path``: Parquet (pyarrow, the ``batch`` extra) or CSV, by
    its suffix."""
    from pathlib import Path

    from ._extras import require

    path = Path(path)
    if path.suffix == ".parquet":
        require("pyarrow", "batch", "--out FILE.parquet")
        rows.to_parquet(path, index=False)
    else:
        path.write_text(batch_csv(rows))
