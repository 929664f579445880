"""CSV of a plan: one row per distance node, with the segment that leaves it."""

from __future__ import annotations

import csv
import io

from .flight import Plan

__all__ = ["plan_csv"]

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
