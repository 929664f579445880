"""The printer output of the Apple II program (E.1.3), in the layout of Table D-1.

Numbers are written with the printed field widths of Table D-1 (the Apple II's FORTRAN
formats as the sample shows them), so a replay can be compared with the printed table
token by token.
"""

from __future__ import annotations

from .flight import Flight, Plan, UpdatedPath

__all__ = ["waypoint_echo", "node_lists", "results", "path_fuel_burn", "updated_path", "full_report"]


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
    from .compare_aircraft import speeds_section

    lines += speeds_section(plan)
    if plan.updated is not None:
        lines += updated_path(plan, plan.updated)
    lines += ["", f"FUEL-BURN EVALUATIONS {plan.burn_evaluations}"]
    return "\n".join(lines) + "\n"
