"""Text reports: the printer output of the Apple II program (E.1.3) in the layout of
Table D-1, the Section 7 reports (restricted-move plan, comparison of the planners, ridge
fit) in the same manner, the table of a decoded winds-aloft bulletin, and the navigation log
of a route plan (issue 17).

Numbers are written with the printed field widths of Table D-1 (the Apple II's FORTRAN
formats as the sample shows them), so a replay can be compared with the printed table
token by token.
"""

from __future__ import annotations

import math

import numpy as np

from .compare_aircraft import path_speeds
from .energy_state import EnergyState
from .flight import Flight, Plan, UpdatedPath
from .review import Review, nmi_per_lb
from .routeplan import RoutePlan
from .section7 import MethodComparison, RestrictedPlan, RidgeFit
from .turbojet_fit import summary as _fit_summary
from .winds import Bulletin

__all__ = ["waypoint_echo", "node_lists", "results", "path_fuel_burn", "updated_path", "full_report",
           "restricted_report", "method_comparison_report", "ridge_fit_report", "winds_report",
           "review_report", "performance_report", "turbojet_fit_report", "speeds_section",
           "aircraft_comparison_report", "procedures_report", "navlog_report", "assumed_mode_note"]


def waypoint_echo(flight: Flight) -> list[str]:
    """E.1.3 item 7: each waypoint with its weather."""
    lines = []
    for number, wp in enumerate(flight.waypoints, start=1):
        lines += ["", f"WAYPOINT NUMBER {number}", f"DISTANCE={wp.distance:10.6f}",
                  f"HEADING={wp.heading:9.4f}", f"VARIATION={wp.variation:7.4f}"]
        for wx in wp.weather:
            lines.append(f"ALT={wx.altitude:7.1f} WD={wx.wind_direction:5.1f} "
                         f"WV={wx.wind_speed:6.3f} TEMP={wx.temperature:7.2f}")
    return lines


def node_lists(plan: Plan) -> list[str]:
    """The altitude, velocity and distance nodes (Section 4.2)."""
    lines = [""]
    for i, h in enumerate(plan.altitude_nodes, start=1):
        lines.append(f"ALTITUDE NODE{i:4d}={h:12.4f}")
    lines.append("")
    for j, v in enumerate(plan.velocity_nodes, start=1):
        lines.append(f"VELOCITY NODE{j:4d}={v:12.4f}")
    lines.append("")
    for k, d in enumerate(plan.distance_nodes, start=1):
        lines.append(f"DISTANCE NODE{k:4d}={d:12.4f}")
    return lines


def _segments(distance, tas, hp, burn) -> list[str]:
    lines = ["", "    D1      D2      V1      V2        H1        H2        B"]
    for k in range(len(burn)):
        lines.append(f"{distance[k]:7.2f} {distance[k + 1]:7.2f} {tas[k]:7.2f} {tas[k + 1]:7.2f} "
                     f"{hp[k]:9.2f} {hp[k + 1]:9.2f} {burn[k]:8.2f}")
    return lines


def results(plan: Plan) -> list[str]:
    """E.1.3 items 8 to 10: the weights, the MTOW warning, the optimum path profile."""
    lines = ["", f"ARRIVAL WEIGHT={plan.arrival_weight:12.4f}",
             f"DEPARTURE WEIGHT={plan.departure_weight:12.4f}"]
    if plan.mtow_exceeded:
        lines.append(f"WARNING: DEPARTURE WEIGHT EXCEEDS MAXIMUM TAKEOFF WEIGHT "
                     f"({plan.flight.aircraft['MTOW']:.0f})")
    lines += ["", "OPTIMUM PATH PROFILE", "", "NODE     DIS.       ALT.  V(KTAS)"]
    for k in range(len(plan.distance_nodes)):
        lines.append(f"{k + 1:4d} {plan.distance_nodes[k]:8.2f} {plan.pressure_altitude[k]:10.2f} "
                     f"{plan.tas[k]:8.2f}")
    return lines


def path_fuel_burn(plan: Plan) -> list[str]:
    """E.1.3 item 11: the optimum path's burns, forward from W(1,1,1)."""
    return ["", "OPTIMUM PATH FUEL BURN"] + _segments(plan.distance_nodes, plan.tas,
                                                      plan.pressure_altitude, plan.segment_burn)


def updated_path(plan: Plan, upd: UpdatedPath) -> list[str]:
    """E.1.3 item 12: the updated path's burns, the departure and updated arrival weight."""
    return (["", "UPDATED PATH FUEL BURN"]
            + _segments(plan.distance_nodes, upd.tas, upd.pressure_altitude, upd.segment_burn)
            + ["", f"DEPARTURE WEIGHT={upd.departure_weight:12.4f}",
               f"UPDATED ARRIVAL WEIGHT={upd.arrival_weight:12.4f}"])


def full_report(plan: Plan) -> str:
    """The printout of a plan without the input prompts: title, inputs, nodes, results."""
    f = plan.flight
    lines = [f"FLIGHT TITLE {f.title}",
             f"SER.CEILING={f.service_ceiling:.1f} DEP.ALT.={f.departure_altitude:.1f} "
             f"DEP.VEL={f.departure_velocity:.1f} ARR.ALT={f.arrival_altitude:.1f} "
             f"ARR.VEL={f.arrival_velocity:.1f}",
             f"MODE {f.mode}  AIRCRAFT {f.aircraft.name}",
             f"LANDING GROSS WEIGHT={f.landing_weight:.1f}"]
    lines += waypoint_echo(f) + node_lists(plan) + results(plan) + path_fuel_burn(plan)
    lines += speeds_section(plan)
    if plan.updated is not None:
        lines += updated_path(plan, plan.updated)
    lines += ["", f"FUEL-BURN EVALUATIONS {plan.burn_evaluations}",
              f"FUEL {plan.fuel:.1f} LB  TIME EN ROUTE {plan.time_min:.2f} MIN  COST INDEX {plan.cost_index:.1f} LB/H"]
    return "\n".join(lines) + "\n"


# ----------------------------------------------------------------------------- issue 10

def arrival_line(a) -> str:
    """The arrival time asked beside the one achieved (an ArrivalPlan of costindex.py)."""
    line = (f"ARRIVAL TIME ASKED {a.asked_min:.2f} MIN, ACHIEVED {a.achieved_min:.2f} MIN "
            f"(COST INDEX {a.cost_index:.2f} LB/H; REACHABLE {a.fastest_min:.2f} TO {a.least_fuel_min:.2f} MIN)")
    return line + (f"\nNOTE: {a.note}" if a.note else "")


def tradeoff_report(t) -> str:
    """``fuelplan tradeoff``: each plan's cost index, fuel and time, and the marginal price of a
    minute saved between consecutive distinct plans (a Tradeoff of costindex.py)."""
    lines = ["TIME AGAINST FUEL (cost index CI: the plan minimises fuel + CI x time)",
             "  CI (lb/h)     fuel (lb)   time (min)   price of a minute saved (lb/min)"]
    distinct = t.distinct
    prices = dict(zip((id(p) for p in distinct[1:]), t.marginal_price()))
    for p in t.points:
        price = prices.get(id(p))
        text = "" if price is None else f"{price:10.2f}"
        same = "" if any(p is d for d in distinct) else "   (same plan as above)"
        lines.append(f"  {p.cost_index:10.1f} {p.fuel_lb:12.2f} {p.time_min:12.2f}   {text}{same}")
    d0, d1 = distinct[0], distinct[-1]
    if len(distinct) > 1:
        lines.append(f"  minimum fuel to minimum time: +{d1.fuel_lb - d0.fuel_lb:.2f} lb for "
                     f"{d0.time_min - d1.time_min:.2f} min saved")
    return "\n".join(lines) + "\n"


# ----------------------------------------------------------------------------- Section 7

def restricted_report(result: RestrictedPlan) -> str:
    """The restricted-move plan in the manner of E.1.3 items 8 to 11."""
    f = result.flight
    nk, np_ = result.W.shape
    lines = [f"FLIGHT TITLE {f.title}",
             f"RESTRICTED-MOVE PLAN (NASA CR-3533 SECTION 7), PLANE {nk} X {np_}, "
             + ("WITH" if result.constrained else "WITHOUT") + " THE CONSTRAINTS OF SECTION 4.3",
             f"MODE {f.mode}  AIRCRAFT {f.aircraft.name}",
             "", f"ARRIVAL WEIGHT={result.arrival_weight:12.4f}",
             f"DEPARTURE WEIGHT={result.departure_weight:12.4f}"]
    if result.mtow_exceeded:
        lines.append(f"WARNING: DEPARTURE WEIGHT EXCEEDS MAXIMUM TAKEOFF WEIGHT ({f.aircraft['MTOW']:.0f})")
    lines += ["", "OPTIMUM PATH PROFILE", "", " I_D  I_K  I_P     DIS.       ALT.  V(KTAS)"]
    for k in range(len(result.distance_nodes)):
        lines.append(f"{k + 1:4d} {result.k_index[k]:4d} {result.p_index[k]:4d} {result.distance_nodes[k]:8.2f} "
                     f"{result.pressure_altitude[k]:10.2f} {result.tas[k]:8.2f}")
    lines += ["", "OPTIMUM PATH FUEL BURN", "", "    D1      D2      V1      V2        H1        H2        B"]
    d, v, hp, b = result.distance_nodes, result.tas, result.pressure_altitude, result.segment_burn
    for k in range(len(b)):
        lines.append(f"{d[k]:7.2f} {d[k + 1]:7.2f} {v[k]:7.2f} {v[k + 1]:7.2f} {hp[k]:9.2f} {hp[k + 1]:9.2f} {b[k]:8.2f}")
    lines += ["", f"FUEL {result.fuel:.2f} LB  TIME {result.time / 60.0:.1f} MIN",
              f"MOVES IN THE PLANE {result.moves}  FUEL-BURN EVALUATIONS {result.burn_evaluations}"]
    return "\n".join(lines) + "\n"


def method_comparison_report(cmp: MethodComparison) -> str:
    """Both planners side by side: fuel, forward burns, time, fuel-burn calculations, paths."""
    f = cmp.flight
    base = next((r for r in cmp.rows if r.fuel is not None), None)
    lines = [f"COMPARISON OF THE PLANNERS: {f.title} ({f.waypoints[-1].distance:g} nmi, "
             f"{f.aircraft.name}, landing weight {f.landing_weight:g} lb, mode {f.mode})", "",
             f"{'planner':<44} {'fuel lb':>9} {'fwd lb':>9} {'vs S4':>7} {'time min':>9} {'burns':>8}  plane/matrix"]
    for r in cmp.rows:
        if r.fuel is None and r.forward is None:
            lines.append(f"{r.name:<44} {'-':>9} {'-':>9} {'-':>7} {'-':>9} "
                         f"{(r.evaluations if r.evaluations is not None else '-'):>8}  {r.structure}")
            continue
        # like with like: the DP's fuel against the first row's, a flown profile's forward
        # burns against the first row's forward burns
        ratio = r.fuel / base.fuel if r.fuel is not None else r.forward / base.forward
        rel = f"{100.0 * (ratio - 1.0):+6.1f}%" if base is not None else ""
        fuel = f"{r.fuel:9.2f}" if r.fuel is not None else f"{'-':>9}"
        lines.append(f"{r.name:<44} {fuel} {r.forward:9.2f} {rel:>7} {r.time / 60.0:9.1f} "
                     f"{(r.evaluations if r.evaluations is not None else '-'):>8}  {r.structure}")
    if cmp.missing:
        lines.append(f"{'Section 7, restricted move':<44} not run: {cmp.missing}")
    notes = [f"  {r.name}: {r.note}" for r in cmp.rows if r.note]
    lines += ["", "fuel: the dynamic program's, departure weight less landing weight; fwd: the sum of the",
              "path's burns flown forward from that departure weight (E.1.3 item 11); vs S4: against",
              "the first row (fuel against fuel, or fwd against fwd); burns: fuel-burn calculations made."]
    if notes:
        lines += [""] + notes
    for r in cmp.rows:
        if r.distance is None:
            continue
        lines += ["", f"{r.name}: distance nmi / density altitude ft / TAS kt"]
        lines.append("  " + " ".join(f"{x:7.1f}" for x in r.distance))
        lines.append("  " + " ".join(f"{x:7.0f}" for x in r.altitude))
        lines.append("  " + " ".join(f"{x:7.1f}" for x in r.tas))
    return "\n".join(lines) + "\n"


def ridge_fit_report(fit: RidgeFit) -> str:
    """The fitted ridge constants of E.3.2 and their residuals against the table."""
    c = fit.constants
    lines = ["Ridge constants (NASA CR-3533 Section 7.2, Appendix E.3.2), fitted by least squares",
             f"  h = {c['C1']:.6g} exp(-{c['C2']:.6g} (I_p - {c['C3']:.6g})^2) "
             f"[1 - exp(-{c['C5']:.6g} I_d) - exp(-{c['C6']:.6g} |I_d - {c['C4']:.6g}|^{c['C7']:.6g})]",
             f"  V = {c['VB']:.6g} + ({c['C10']:.6g} - {c['VB']:.6g}) exp(-{c['C11']:.6g} (I_k - {c['C12']:.6g})^2) "
             f"[1 - exp(-{c['C14']:.6g} I_d) - exp(-{c['C15']:.6g} |I_d - {c['C13']:.6g}|^{c['C16']:.6g})]",
             f"  I_d = K_t d_g, K_t = {c['C4'] / c['TRIP_DISTANCE']:.6g} /nmi (trip {c['TRIP_DISTANCE']:g} nmi, "
             f"{c['C4']:g} points, plane {c['PLANE']:g} x {c['PLANE']:g})",
             "",
             "   d(nmi)     I_d   h table     h fit   resid.   V table   V fit  resid."]
    for k in range(len(fit.distance)):
        lines.append(f"  {fit.distance[k]:7.2f} {fit.i_d[k]:7.3f} {fit.altitude[k]:9.0f} "
                     f"{fit.altitude_fit[k]:9.0f} {fit.altitude_residual[k]:8.0f} "
                     f"{fit.velocity[k]:9.1f} {fit.velocity_fit[k]:7.1f} {fit.velocity_residual[k]:7.1f}")
    lines += ["", f"  rms residual: altitude {fit.altitude_rms:.1f} ft, velocity {fit.velocity_rms:.2f} kt; "
              f"largest: {np.max(np.abs(fit.altitude_residual)):.1f} ft, "
              f"{np.max(np.abs(fit.velocity_residual)):.2f} kt"]
    return "\n".join(lines) + "\n"


# ----------------------------------------------------------------------------- winds aloft

def winds_report(bulletin: Bulletin, station: str | None = None) -> str:
    """The text table of ``fuelplan winds``: one line per station and level with data."""
    b = bulletin
    head = [f"{b.heading} {b.product}".strip() + f"  ({b.source})",
            f"issued {b.issued:%Y-%m-%d %H:%MZ}"
            + (f", data based on {b.data_time:%Y-%m-%d %H:%MZ}" if b.data_time else ""),
            f"valid {b.valid:%Y-%m-%d %H:%MZ}, for use {b.use_from:%Y-%m-%d %H:%MZ} "
            f"to {b.use_to:%Y-%m-%d %H:%MZ}",
            "altitudes: ft MSL below 18,000 ft, pressure altitude (flight level) from 18,000 ft; "
            "direction: true, from; L&V = light and variable (under 5 kt)",
            f"{'station':<8}{'altitude ft':>12}{'direction deg':>15}{'speed kt':>10}"
            f"{'temperature C':>15}"]
    b.rows(station)  # checks the station
    for sid in ([station.upper()] if station else list(b.stations)):
        for lv in b.stations[sid].levels:
            if lv.light_and_variable:
                d, s = "L&V", "<5"
            else:
                d = f"{lv.direction_deg:.0f}"
                s = f"{lv.speed_kt:.0f}" + ("+" if lv.speed_at_least else "")
            t = "" if lv.temperature_c is None else f"{lv.temperature_c:+.0f}"
            head.append(f"{sid:<8}{lv.altitude_ft:>12.0f}{d:>15}{s:>10}{t:>15}")
    if any(lv.speed_at_least for st in b.stations.values() for lv in st.levels):
        head.append("199+ = 199 kt or more (the bulletin's 7799-style group)")
    return "\n".join(head) + "\n"


def review_report(r: Review) -> str:
    """The post-flight review (Table C-4, docs/logbook.md): each leg's planned and actual fuel
    (lb) and time (min), the totals, fuel efficiency (nmi/lb) and the re-plan."""
    def cell(x, width):
        return " " * (width - 1) + "-" if x is None else f"{x:{width}.1f}"

    def eff(fuel):
        x = nmi_per_lb(r.distance_nmi, fuel)
        return "-" if x is None else f"{x:.4f}"

    out = [f"POST-FLIGHT REVIEW (CR-3533 Table C-4): flight {r.flight_id}, {r.title}, tail {r.tail}"]
    if r.fuel_factor != 1.0:
        out.append(f"  planned with the tail's fuel-flow factor {r.fuel_factor:.4f}")
    out.append("  leg  from nmi    to nmi  plan lb  actual lb  replan lb  plan min  actual min")
    for i, leg in enumerate(r.legs, start=1):
        out.append(f"  {i:3d} {leg.d1:9.1f} {leg.d2:9.1f} {leg.planned_fuel_lb:8.1f} {leg.actual_fuel_lb:10.1f} "
                   f"{cell(leg.replanned_fuel_lb, 10)} {leg.planned_time_min:9.1f} {leg.actual_time_min:11.1f}")
    out.append(f"  total {r.distance_nmi:.1f} nmi: fuel planned {r.planned_fuel_lb:.1f} lb, actual "
               f"{r.actual_fuel_lb:.1f} lb ({r.actual_fuel_lb - r.planned_fuel_lb:+.1f} lb); time planned "
               f"{r.planned_time_min:.1f} min, actual {r.actual_time_min:.1f} min")
    out.append(f"  fuel efficiency: planned {eff(r.planned_fuel_lb)} nmi/lb, actual {eff(r.actual_fuel_lb)} nmi/lb")
    if r.replan_error is not None:
        out.append(f"  re-plan for the conditions met ({r.observations} observed points): none, {r.replan_error}")
    elif r.replanned_fuel_lb is None:
        out.append("  re-plan for the conditions met: none (no actual point carries altitude, "
                   "temperature and wind)")
    else:
        out.append(f"  re-planned for the conditions met ({r.observations} observed points): "
                   f"{r.replanned_fuel_lb:.1f} lb, {eff(r.replanned_fuel_lb)} nmi/lb;")
        out.append(f"    of the {r.actual_fuel_lb - r.planned_fuel_lb:+.1f} lb over the plan, the conditions met "
                   f"(re-plan - plan) {r.conditions_fuel_lb:+.1f} lb, the flying (actual - re-plan) "
                   f"{r.flying_fuel_lb:+.1f} lb")
    return "\n".join(out) + "\n"
# ---- issue 11: the jet (performance table, turbojet fit, two aircraft on one flight) --------

def performance_report(aircraft, rows) -> str:
    lines = [f"LEVEL-FLIGHT PERFORMANCE  {aircraft.name}  (ISA, thrust = drag)",
             f"  weight {rows[0].weight_lb:,.0f} lb" if rows else "",
             "   ALT ft  TAS kt  CAS kt   MACH   C_L  FUEL lb/h  DRAG lbf  MAX THRUST lbf  MAX FLOW lb/h"
             "  SR nmi/lb  LIMIT"]
    for r in rows:
        lines.append(f"  {r.altitude_ft:7.0f} {r.tas_kt:7.1f} {r.cas_kt:7.1f} {r.mach:6.3f} {r.cl:5.3f}"
                     f" {r.fuel_flow_lb_h:10.1f} {r.drag_lbf:9.1f} {r.max_thrust_lbf:15.1f}"
                     f" {r.max_fuel_flow_lb_h:14.1f} {r.specific_range_nmi_per_lb:10.5f}  {r.limit}")
    lines.append("  LIMIT: thrust = drag above the maximum thrust (the maximum fuel flow row for the"
                 " report's forms); envelope = beyond VMO, MMO or HMAX.")
    return "\n".join(lines) + "\n"



def turbojet_fit_report(result, rows) -> str:
    lines = ["B767-300ER TURBOJET FORM ACCURACY CHECK (the layout of NASA CR-3533 Table B-2)",
             f"  envelope: {result.envelope.describe()}",
             "  FB_REF: the B767 model's fuel flow c D (Franco et al. eq. (11)-(16)), lb/h;",
             "  FB_CAL: the fitted turbojet form's (Figure A-1), lb/h; Delta = FB_REF - FB_CAL;"
             " % = Delta / FB_REF x 100",
             "       H      V    MACH        W    C_L    FB_REF    FB_CAL    Delta      %"]
    for r in rows:
        lines.append(f"  {r.altitude_ft:6.0f} {r.tas_kt:6.1f} {r.mach:7.3f} {r.weight_lb:8.0f} {r.cl:6.3f}"
                     f" {r.fb_ref:9.1f} {r.fb_cal:9.1f} {r.delta:8.1f} {r.pct:6.2f}")
    s = _fit_summary([r.pct for r in rows])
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



def speeds_section(p) -> list[str]:
    """The optimum path's speeds: TAS, Mach and CAS at each node (``fuelplan plan``)."""
    mach, cas = path_speeds(p.pressure_altitude, p.tas)
    lines = ["", "OPTIMUM PATH SPEEDS", "", "NODE     DIS.       ALT.  V(KTAS)   MACH  V(KCAS)"]
    for k in range(len(p.distance_nodes)):
        lines.append(f"{k + 1:4d} {p.distance_nodes[k]:8.2f} {p.pressure_altitude[k]:10.2f} {p.tas[k]:8.2f}"
                     f" {mach[k]:6.3f} {cas[k]:8.2f}")
    return lines



def _profile(title: str, d, hp, tas, burn) -> list[str]:
    mach, cas = path_speeds(hp, tas)
    lines = [title, "  NODE     DIS.       ALT.  V(KTAS)   MACH  V(KCAS)   BURN TO NEXT (lb)"]
    for k in range(len(d)):
        b = f"{burn[k]:10.2f}" if k < len(burn) else ""
        lines.append(f"  {k + 1:4d} {d[k]:8.2f} {hp[k]:10.2f} {tas[k]:8.2f} {mach[k]:6.3f} {cas[k]:8.2f}   {b}")
    return lines


def aircraft_comparison_report(c) -> str:
    a, b = c.first.flight.aircraft, c.second.flight.aircraft
    d = c.first.distance_nodes
    f1, f2 = c.fuel(c.first), c.fuel(c.second)
    f21, f12 = c.fuel(c.second_on_first), c.fuel(c.first_on_second)
    lines = [f"FLIGHT {c.flight.title}: {d[-1]:.0f} nmi, landing weight {c.flight.landing_weight:,.0f} lb",
             f"  A: {a.name}", f"  B: {b.name}", ""]
    lines += _profile("A's optimum path (A's burns)", d, c.first.pressure_altitude, c.first.tas, c.first.segment_burn)
    lines += [""]
    lines += _profile("B's optimum path (B's burns)", d, c.second.pressure_altitude, c.second.tas,
                      c.second.segment_burn)
    lines += ["", "FUEL (lb)                      A model      B model     B - A      %",
              f"  along A's optimum path    {f1:11.1f}  {f21:11.1f}  {f21 - f1:+8.1f}  {100 * (f21 - f1) / f1:+6.2f}",
              f"  along B's optimum path    {f12:11.1f}  {f2:11.1f}  {f2 - f12:+8.1f}  {100 * (f2 - f12) / f12:+6.2f}",
              f"  each its own optimum      {f1:11.1f}  {f2:11.1f}  {f2 - f1:+8.1f}  {100 * (f2 - f1) / f1:+6.2f}",
              "  (along a path: Section 5's update of every node, from that plan's departure weight; "
              "time (h): "
              f"A's path {c.first.segment_time.sum() / 3600:.3f}, B's path {c.second.segment_time.sum() / 3600:.3f})"]
    return "\n".join(lines) + "\n"


# ---- issue 12: the standard procedures (procedures.py) -----------------------------------------

def procedures_report(kind: str, cases: list) -> str:
    """The table of `fuelplan procedures KIND`: each case's procedure beside the optimum."""
    if cases and getattr(cases[0], "turboprop", False):
        return _turboprop_procedures_report(kind, cases)
    if kind == "climb":
        lines = ["OPTIMIZED CAS/MACH CLIMB AGAINST THE ENERGY-STATE MINIMUM-FUEL CLIMB (Franco et al. 4.1)",
                 "  CAS 250 kt at 10,000 ft to M 0.80 at 33,000 ft, ISA, rating pi "
                 f"{cases[0].rating:g}" if cases else "",
                 "  W_i kN  CAS_c* kt   M_c*  FUEL kg  TIME s  RANGE m | OPT FUEL kg  TIME s  RANGE m |"
                 "  dFUEL kg  dTIME s  dRANGE m"]
        for c in cases:
            lines.append(f"  {c.weight_kn:6.0f} {c.cas_kt:10.2f} {c.mach:6.4f} {c.fuel_kg:8.2f} {c.time_s:7.1f}"
                         f" {c.range_m:8.0f} | {c.optimal_fuel_kg:11.2f} {c.optimal_time_s:7.1f}"
                         f" {c.optimal_range_m:8.0f} | {c.fuel_kg - c.optimal_fuel_kg:9.2f}"
                         f" {c.time_s - c.optimal_time_s:8.2f} {c.range_m - c.optimal_range_m:9.1f}")
    elif kind == "cruise":
        lines = ["CONSTANT-MACH CRUISE AGAINST THE MINIMUM-FUEL CRUISE, FIXED ARRIVAL TIME (Franco et al. 4.2)",
                 "  8,000 km at 10,000 m, 240 m/s to 180 m/s, ISA",
                 "  W_i kN  t_f h    M_cr  V_cr m/s   FUEL kg | OPT FUEL kg  k m/s | dFUEL kg"
                 + ("" if not cases or cases[0].dp_fuel_kg is None else " | DP FUEL kg  CI kg/s")]
        for c in cases:
            line = (f"  {c.weight_kn:6.0f} {c.arrival_time_h:6.2f} {c.mach:7.4f} {c.cruise_speed_mps:9.3f}"
                    f" {c.fuel_kg:9.2f} | {c.optimal_fuel_kg:11.2f} {c.optimal_k_mps:6.1f} |"
                    f" {c.fuel_kg - c.optimal_fuel_kg:8.2f}")
            if c.dp_fuel_kg is not None:
                line += f" | {c.dp_fuel_kg:10.2f} {c.dp_cost_index_kg_s:7.4f}"
            lines.append(line)
    else:
        lines = ["OPTIMIZED CONSTANT-CAS DESCENT AGAINST THE ENERGY-STATE MAXIMUM-RANGE DESCENT (Franco et al. 4.3)",
                 "  M 0.80 at 33,000 ft to 210 kt CAS at 9,000 ft, zero thrust, ISA",
                 "  W kN  CAS_d* kt   RANGE m   TIME s | OPT RANGE m   TIME s | dRANGE m  dTIME s"]
        for c in cases:
            lines.append(f"  {c.weight_kn:4.0f} {c.cas_kt:10.2f} {c.range_m:9.1f} {c.time_s:8.2f} |"
                         f" {c.optimal_range_m:11.1f} {c.optimal_time_s:8.2f} |"
                         f" {c.range_m - c.optimal_range_m:8.1f} {c.time_s - c.optimal_time_s:8.2f}")
    return "\n".join(lines) + "\n"


def energy_state_report(result: EnergyState, *, title: str = "", winds_ignored: bool = False, rows: int = 11) -> str:
    """The text of ``fuelplan energy-state``: the totals, then the schedules V(E), h(E), power."""
    s = result.summary
    ci = "infinite (minimum time)" if math.isinf(result.cost_index) else f"{result.cost_index:.1f} lb/h"
    wu, wc, wd = result.weight_lb
    lines = [f"ENERGY-STATE OPTIMUM (AIAA 75-1124) {title}".rstrip(),
             f"  cost index {ci} (sigma = {result.sigma:.4f}); calm air, standard atmosphere",
             f"  weights held at {wu:.1f} lb (climb), {wc:.1f} lb (cruise), {wd:.1f} lb (descent)"]
    if winds_ignored:
        lines.append("  note: the flight has winds; the energy state ignores them (calm air)")
    lines += [
        f"  fuel {result.fuel_lb:.1f} lb, time {result.time_min:.2f} min",
        f"  E_max {result.e_max_ft:.0f} ft (least-lambda energy E* {s['e_star_ft']:.0f} ft); "
        f"lambda {s['lambda_lb_nmi']:.4f} lb/nmi",
        f"  cruise at {result.cruise_altitude_ft:.0f} ft, {result.cruise_tas_kt:.1f} kt TAS, "
        f"{s['cruise_wf_lbh']:.1f} lb/h, for {result.cruise_nmi:.1f} nmi",
        f"  climb   {result.climb_nmi:7.1f} nmi {s['climb_time_s'] / 60:7.2f} min {s['climb_fuel_lb']:7.1f} lb",
        f"  cruise  {result.cruise_nmi:7.1f} nmi {s['cruise_time_s'] / 60:7.2f} min {s['cruise_fuel_lb']:7.1f} lb",
        f"  descent {result.descent_nmi:7.1f} nmi {s['descent_time_s'] / 60:7.2f} min {s['descent_fuel_lb']:7.1f} lb",
    ]
    for seg in ("climb", "descent"):
        c = getattr(result, seg)
        lines.append(f"  {seg} schedule:")
        lines.append("     E (ft)     h (ft)  V (kt)  thrust (lb)  power (hp)  flow (lb/h)  throttle  x (nmi)")
        n = len(c["energy_ft"])
        for k in np.unique(np.linspace(0, n - 1, rows).round().astype(int)):
            lines.append(f"  {c['energy_ft'][k]:9.0f} {c['altitude_ft'][k]:10.0f} {c['tas_kt'][k]:7.1f} "
                         f"{c['thrust_lb'][k]:12.1f} {c['power_hp'][k]:11.1f} {c['fuel_flow_lbh'][k]:12.1f} "
                         f"{c['throttle'][k]:9.2f} {c['distance_nmi'][k]:8.1f}")
    return "\n".join(lines) + "\n"


_LB = 0.45359237
_LBF = _LB * 9.80665
_NMI = 1852.0


def _turboprop_procedures_report(kind: str, cases: list) -> str:
    """The King Air's book profile (F-107) against the optimum, in lb, kt, ft, nmi and s."""
    from .procedures import KING_AIR_CLIMB_CASE as CL, KING_AIR_CRUISE_CASE as CR, KING_AIR_DESCENT_CASE as DE

    name = cases[0].aircraft
    if kind == "climb":
        lines = [f"{name.upper()}: BOOK CONSTANT-IAS CLIMB AGAINST THE ENERGY-STATE MINIMUM-FUEL CLIMB",
                 f"  {CL['cas_i_kt']:g} kt IAS at {CL['h_i_ft']:,.0f} ft to {CL['cas_f_kt']:g} kt IAS at "
                 f"{CL['h_f_ft']:,.0f} ft, ISA, maximum climb fuel flow x rating {cases[0].rating:g} (F-105, F-107)",
                 "  W_i lb  IAS kt  FUEL lb  TIME s  RANGE nmi | OPT FUEL lb  TIME s  RANGE nmi |"
                 "  dFUEL lb  dTIME s  dRANGE nmi"]
        for c in cases:
            lines.append(f"  {c.weight_kn * 1000 / _LBF:6.0f} {c.cas_kt:7.1f} {c.fuel_kg / _LB:8.2f} {c.time_s:7.1f}"
                         f" {c.range_m / _NMI:10.2f} | {c.optimal_fuel_kg / _LB:11.2f} {c.optimal_time_s:7.1f}"
                         f" {c.optimal_range_m / _NMI:10.2f} | {(c.fuel_kg - c.optimal_fuel_kg) / _LB:9.2f}"
                         f" {c.time_s - c.optimal_time_s:8.1f} {(c.range_m - c.optimal_range_m) / _NMI:11.2f}")
    elif kind == "cruise":
        lines = [f"{name.upper()}: CONSTANT-TAS CRUISE AGAINST THE DYNAMIC PROGRAM OVER SPEED, FIXED ARRIVAL TIME",
                 f"  {CR['x_f_km'] / _NMI * 1000:,.1f} nmi at {CR['h_m'] / 0.3048:,.0f} ft, "
                 f"{CR['v_i_mps'] * 3600 / _NMI:.1f} kt to {CR['v_f_mps'] * 3600 / _NMI:.1f} kt TAS, ISA "
                 "(the singular arc needs a flow c T: refused, F-108)",
                 "  W_i lb  t_f h    MACH  TAS kt   FUEL lb | DP FUEL lb  CI lb/s | dFUEL lb"]
        for c in cases:
            lines.append(f"  {c.weight_kn * 1000 / _LBF:6.0f} {c.arrival_time_h:6.2f} {c.mach:6.4f}"
                         f" {c.cruise_speed_mps * 3600 / _NMI:7.2f} {c.fuel_kg / _LB:9.2f} |"
                         f" {c.optimal_fuel_kg / _LB:10.2f} {c.dp_cost_index_kg_s / _LB:8.5f} |"
                         f" {(c.fuel_kg - c.optimal_fuel_kg) / _LB:8.2f}")
    else:
        lines = [f"{name.upper()}: IDLE CONSTANT-IAS DESCENT AGAINST THE ENERGY-STATE MAXIMUM-RANGE DESCENT",
                 f"  {DE['cas_i_kt']:g} kt IAS at {DE['h_i_ft']:,.0f} ft to {DE['cas_f_kt']:g} kt IAS at "
                 f"{DE['h_f_ft']:,.0f} ft, zero thrust, idle fuel flow, ISA (F-107)",
                 "  W lb  IAS_d* kt  RANGE nmi  TIME s  FUEL lb | OPT RANGE nmi  TIME s  FUEL lb |"
                 " dRANGE nmi  dTIME s"]
        for c in cases:
            lines.append(f"  {c.weight_kn * 1000 / _LBF:5.0f} {c.cas_kt:10.2f} {c.range_m / _NMI:10.3f}"
                         f" {c.time_s:7.1f} {c.fuel_kg / _LB:8.2f} | {c.optimal_range_m / _NMI:13.3f}"
                         f" {c.optimal_time_s:7.1f} {c.optimal_fuel_kg / _LB:8.2f} |"
                         f" {(c.range_m - c.optimal_range_m) / _NMI:10.3f} {c.time_s - c.optimal_time_s:8.1f}")
    return "\n".join(lines) + "\n"






def navlog_report(route_plan: RoutePlan) -> str:
    """The navigation log of a route plan (FIDELITY F-50): the legs, the log's rows, TOC and
    TOD, the fuel and the notes. Each printed total is the sum of the printed rows above it."""
    rp = route_plan
    log = rp.navlog
    r = rp.route
    lines = [f"NAVIGATION LOG  {r.title}  (mode {rp.plan.flight.mode})", f"aircraft {r.aircraft.name}; weather {r.weather.name} "
             f"(valid {rp.bulletin.valid:%d %H%MZ}, for use {rp.bulletin.use_from:%H%M}-{rp.bulletin.use_to:%H%MZ})"
             + (f"; departure {r.departure_time:%Y-%m-%d %H%MZ}" if r.departure_time else ""),
             "units: nmi; deg (TC true, MC magnetic = TC + variation, west-positive); ft pressure altitude; "
             "kt; C; lb; lb/h; min", ""]
    lines.append("route legs (WGS-84 geodesic):")
    for leg in rp.legs:
        lines.append(f"  {leg.start.name:>6} - {leg.end.name:<6} {leg.distance_nmi:7.1f} nmi  TC {leg.true_course:5.1f}"
                     f"  VAR {leg.variation:+5.1f}  MC {leg.magnetic_course:5.1f}")
    lines.append("")
    head = (f"{'FROM':>9} {'TO':>9} {'DIST':>6} {'TC':>5} {'MC':>5} {'ALT':>11} {'TAS':>4} {'CAS':>4} {'MACH':>5} "
            f"{'GS':>4} {'HW':>5} {'XW':>5} {'TEMP':>5} {'ISA':>4} {'FF':>5} {'TIME':>5} {'ETA':>5} {'FUEL':>6} "
            f"{'REM':>7}")
    lines.append(head)
    sums = {"distance_nmi": 0.0, "time_min": 0.0, "fuel_lb": 0.0}
    fmt = {"distance_nmi": 1, "time_min": 1, "fuel_lb": 1}
    for leg in log.legs:
        for key in sums:
            sums[key] += round(leg[key], fmt[key])
        a0, a1 = leg["pressure_altitude_start_ft"], leg["pressure_altitude_ft"]
        alt = _alt(a1) if a0 == a1 else f"{_alt(a0)}>{_alt(a1)}"
        lines.append(
            f"{leg['from']:>9} {leg['to']:>9} {leg['distance_nmi']:6.1f} {leg['true_course']:5.1f} "
            f"{leg['magnetic_course']:5.1f} {alt:>11} {leg['tas_kt']:4.0f} {leg['cas_kt']:4.0f} {leg['mach']:5.3f} "
            f"{leg['ground_speed_kt']:4.0f} {leg['headwind_kt']:+5.0f} {leg['crosswind_kt']:+5.0f} "
            f"{leg['temperature_c']:+5.0f} {leg['isa_deviation_c']:+4.0f} {leg['fuel_flow_lb_h']:5.0f} "
            f"{leg['time_min']:5.1f} {leg['eta'] or '':>5} {leg['fuel_lb']:6.1f} {leg['fuel_remaining_lb']:7.1f}"
            + (f"  {leg['event']}" if leg["event"] else ""))
    lines.append(f"{'TOTAL':>19} {sums['distance_nmi']:6.1f}{'':>65}{sums['time_min']:5.1f} {'':>5} "
                 f"{sums['fuel_lb']:6.1f}")
    lines.append("(totals are the sums of the printed rows; ALT: FLnnn at and above 18,000 ft, else ft; "
                 "HW headwind +, XW from the right +)")
    f = rp.fuel
    required = round(round(f.taxi, 1) + sums["fuel_lb"] + round(f.reserve, 1) + round(f.alternate, 1), 1)
    lines += ["", "FUEL (lb)",
              f"  taxi      {f.taxi:8.1f}",
              f"  trip      {sums['fuel_lb']:8.1f}   (the sum of the legs)",
              f"  reserve   {f.reserve:8.1f}   ({f.reserve_rule})",
              f"  alternate {f.alternate:8.1f}   ({f.alternate_rule})",
              f"  required  {required:8.1f}"
              "   (taxi + trip + reserve + alternate)",
              f"  on board  {f.fuel_on_board:8.1f}" + ("   (as required: the file gives the landing weight)"
                                                     if f.given == "landing_weight" else ""),
              f"  extra     {round(f.fuel_on_board, 1) - required:8.1f}   (on board - required)",
              "  usable capacity " + (f"{f.capacity:.1f} lb ({f.capacity_source})" if f.capacity else "not given"),
              f"WEIGHTS (lb): ramp {f.ramp_weight:.1f}, takeoff {f.takeoff_weight:.1f}, landing {f.landing_weight:.1f}, "
              f"zero fuel {f.zero_fuel_weight:.1f}, MTOW {f.mtow:.1f}"]
    for w in f.warnings:
        lines.append(f"WARNING: {w}")
    lines += [""] + [f"note: {n}" for n in rp.notes]
    return "\n".join(lines) + "\n"


def _alt(h: float) -> str:
    return f"FL{h / 100:03.0f}" if h >= 18000.0 else f"{h:.0f}"


def assumed_mode_note(source) -> str:
    """The first line of a report-form flight file's plan when the file names no mode
    (FIDELITY F-52): the mode and the units assumed."""
    return (f"note: {source} names no mode: planned in report mode (the report's text), in the report's "
            "units: altitudes density altitude ft, temperatures F, headings magnetic courses, variation "
            "west-positive (magnetic = true + variation), speeds TAS kt, weights lb")


def batch_summary(run) -> str:
    """The line ``fuelplan batch`` ends with: cases, failures, wall time (s), plans per second."""
    rate = run.cases / run.wall_s if run.wall_s > 0 else float("inf")
    return (f"fuelplan batch: {run.cases} cases, {run.failures} failed, {run.wall_s:.2f} s wall, "
            f"{rate:.1f} plans/s ({run.how}, {run.tasks} tasks)")
