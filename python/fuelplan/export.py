"""Files a plan is written to: JSON and CSV of a Section 4 plan (one row per distance node,
with the segment that leaves it), JSON and CSV of a Section 7 restricted-move plan, the JSON of
a comparison of the planners, and the ``[ridge]`` TOML table of a ridge fit."""

from __future__ import annotations

import csv
import io

from .flight import Plan
from .review import Review, nmi_per_lb
from .section7 import MethodComparison, RestrictedPlan, RidgeFit

__all__ = ["plan_json", "plan_csv", "restricted_json", "restricted_csv", "method_comparison_json",
           "ridge_toml", "review_json", "procedures_json"]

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
                     for r in cmp.rows]}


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

# ---- issue 12: the standard procedures (procedures.py) -----------------------------------------

def procedures_json(kind: str, cases: list) -> list[dict]:
    """`fuelplan procedures KIND --json`: one object per case, SI units and kg as the keys say."""
    out = []
    for c in cases:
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
