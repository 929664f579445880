"""Plan a route file in the physical mode (issue 17): the FB forecast at every route point,
the core's dynamic program on pressure-altitude nodes with the wind triangle on each leg's
true course, the fuel policy, and the navigation log.

The core does every number of the flight (fortran/physical.f90 and the physical branch of
node_conditions); this module gathers the inputs and presents the results.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from . import _wrapped
from .errors import FlightInputError, check_status
from .flight import Plan, readonly
from .fuelpolicy import FuelPlan, cruise_burn, fuel_capacity
from .route import NMI_M, Leg, Route, level_offset, load_route, wmm_model

__all__ = ["RoutePlan", "plan_route", "plan_route_file", "MODE_PHYSICAL"]

_api = _wrapped.Fuelplan_Api

#: The core's code of the physical mode (fortran/dynamic_program.f90 MODE_PHYSICAL).
MODE_PHYSICAL = 3


@dataclass(frozen=True)
class RoutePlan:
    """A planned route: the core's :class:`~fuelplan.Plan` (altitudes are pressure altitudes
    here), the legs, the forecast levels used at each point, the fuel, and notes saying what
    was assumed."""

    route: Route
    legs: tuple[Leg, ...]
    plan: Plan
    weather: tuple[tuple, ...]         #: per point: the WindLevels used (temperatures filled)
    waypoint_distance: np.ndarray      #: nmi from the departure, per point
    fuel: FuelPlan
    bulletin: object
    notes: tuple[str, ...] = ()

    @cached_property
    def navlog(self):
        from .navlog import NavLog

        return NavLog.from_route_plan(self)

    def to_dataframe(self):
        return self.navlog.to_dataframe()


def _weather_rows(route: Route, bulletin, notes: list[str]):
    from .winds import fill_temperatures

    rows = []
    for i, pt in enumerate(route.points):
        try:
            levels = bulletin.profile(pt.lat, pt.lon, max_distance_nmi=route.max_station_distance,
                                      when=route.departure_time)
            levels = fill_temperatures(tuple(levels))
        except FlightInputError as exc:
            raise FlightInputError(f"route[{i}] ({pt.name}): {exc}") from None
        est = [lv.altitude_ft for lv in levels if lv.temperature_estimated]
        if est:
            notes.append(f"{pt.name}: temperature at {', '.join(f'{a:.0f}' for a in est)} ft not forecast; "
                         "estimated from the nearest levels (docs/fidelity.md F-44)")
        rows.append(tuple(levels))
    return tuple(rows)


def _core_inputs(route: Route, wp_dist, headings, weather, landing_weight: float) -> dict:
    """What the core's planners take for a route in the physical mode: the carrier Flight
    (title, aircraft, scalars), the options array (mode 3), the node lists, the waypoints'
    true courses and forecast rows, and the leg limits (bands, hemispheric remainders)."""
    from .flight import Flight, Waypoint, Weather, _options

    f64 = np.float64
    alt = np.array(route.altitude_nodes, dtype=f64)
    vel_given = not isinstance(route.velocity_nodes, int)
    n = len(route.velocity_nodes) if vel_given else int(route.velocity_nodes)
    vel = np.array(route.velocity_nodes if vel_given else np.zeros(n), dtype=f64)
    p = int(route.distance_nodes)
    if p < len(route.points):
        raise FlightInputError(f"nodes.distance: {p} distance nodes, fewer than the {len(route.points)} route points")
    wx = [lv for levels in weather for lv in levels]
    legs_mc = [leg.magnetic_course for leg in route.legs()]
    legs_mc.append(legs_mc[-1])
    ceiling = route.service_ceiling if route.service_ceiling is not None else float(alt[-1])
    dep, arr = route.departure, route.arrival
    # The carrier's mode is "report" (Flight knows no other); the options array says physical.
    shell = Flight(title=route.title[:25], aircraft=route.aircraft, mode="report", service_ceiling=ceiling,
                   departure_altitude=dep.pressure_altitude, departure_velocity=dep.velocity,
                   arrival_altitude=arr.pressure_altitude, arrival_velocity=arr.velocity,
                   landing_weight=landing_weight, altitude_nodes=tuple(alt),
                   velocity_nodes=route.velocity_nodes, distance_nodes=p,
                   climb_gradient=route.climb_gradient, two_percent=route.two_percent,
                   waypoints=tuple(Waypoint(float(d), float(h), 0.0, (Weather(0.0, 0.0, 0.0, 59.0),))
                                   for d, h in zip(wp_dist, headings)))
    return {
        "flight": shell,
        "opt": _options(shell, mode=MODE_PHYSICAL, altitude_given=1, velocity_given=int(vel_given)),
        "alt": alt, "vel": vel, "wp_dist": np.asarray(wp_dist, dtype=f64),
        "wp_heading": np.asarray(headings, dtype=f64), "wp_variation": np.zeros(len(wp_dist)),
        "wx_count": np.array([len(levels) for levels in weather], dtype=np.int32),
        "wx_alt": np.array([lv.altitude_ft for lv in wx], dtype=f64),
        "wx_dir": np.array([lv.direction_deg for lv in wx], dtype=f64),
        "wx_speed": np.array([lv.speed_kt for lv in wx], dtype=f64),
        "wx_temp": np.array([lv.temperature_c for lv in wx], dtype=f64),
        "lo": np.array([pt.min_altitude if pt.min_altitude is not None else -1e300 for pt in route.points], dtype=f64),
        "hi": np.array([pt.max_altitude if pt.max_altitude is not None else 1e300 for pt in route.points], dtype=f64),
        "offset": np.array([level_offset(mc, route.hemispheric) if route.hemispheric else -1.0 for mc in legs_mc],
                           dtype=f64),
    }


def _core_plan(route: Route, wp_dist, headings, weather, landing_weight: float) -> Plan:
    x = _core_inputs(route, wp_dist, headings, weather, landing_weight)
    shell, alt, vel = x["flight"], x["alt"], x["vel"]
    f64 = np.float64
    m, n, p = len(alt), len(vel), int(route.distance_nodes)
    dist = np.zeros(p, dtype=f64)
    W = np.zeros((m, n, p), dtype=f64, order="F")
    IOP = np.zeros((m, n, p), dtype=np.int32, order="F")
    IFLAG = np.zeros((m, n, p), dtype=np.int32, order="F")
    ipath = np.zeros(p, dtype=np.int32)
    jpath = np.zeros(p, dtype=np.int32)
    path = [np.zeros(p, dtype=f64) for _ in range(4)]
    seg = [np.zeros(p - 1, dtype=f64) for _ in range(2)]
    upd = [np.zeros(p, dtype=f64) for _ in range(4)]
    upd_seg = [np.zeros(p - 1, dtype=f64) for _ in range(2)]
    nan = np.full(p, np.nan)
    evals, n2pct, mtow, status, message = _api.plan_physical(
        route.aircraft.engine_code, route.aircraft.ac, x["opt"], alt, vel,
        x["wp_dist"], x["wp_heading"], x["wp_variation"], x["wx_count"],
        x["wx_alt"], x["wx_dir"], x["wx_speed"], x["wx_temp"],
        nan.copy(), nan.copy(), nan.copy(),
        dist, W, IOP, IFLAG, ipath, jpath, path[0], path[1], path[2], seg[0], seg[1], path[3],
        upd[0], upd[1], upd[2], upd_seg[0], upd_seg[1], upd[3], x["lo"], x["hi"], x["offset"])
    check_status(status, message)
    # In the physical mode the core's path altitudes are pressure altitudes (F-51), and it
    # reports the density only through the burn: density_altitude holds the node altitudes.
    return Plan(
        flight=shell, altitude_nodes=alt, velocity_nodes=vel, distance_nodes=dist,
        W=W, IOP=IOP, IFLAG=IFLAG, altitude_index=ipath, velocity_index=jpath,
        density_altitude=path[0], pressure_altitude=path[2], tas=path[1],
        segment_burn=seg[0], segment_time=seg[1], weight=path[3],
        burn_evaluations=int(evals), two_percent_kept=int(n2pct), mtow_exceeded=bool(mtow),
        updated=None)


def _normal_cruise(plan: Plan):
    """The level segment flown longest: (pressure altitude ft, TAS kt), or None."""
    h, v, t = plan.pressure_altitude, plan.tas, plan.segment_time
    best = None
    for k in range(len(t)):
        if h[k] == h[k + 1] and (best is None or t[k] > t[best]):
            best = k
    if best is None:
        return None
    return float(h[best]), 0.5 * float(v[best] + v[best + 1])


def plan_route(route: Route) -> RoutePlan:
    """Plan ``route`` in the physical mode; see the module docstring."""
    from .winds import load_fb

    notes: list[str] = ["mode physical: pressure altitudes (ft), temperatures C, winds and courses true; "
                        "density from the ISA pressure and the forecast temperature"]
    bulletin = load_fb(route.weather)
    if route.departure_time is not None:
        bulletin.check_time(route.departure_time)
    else:
        notes.append(f"no departure_time: the forecast's FOR USE window "
                     f"({bulletin.use_from:%d %H%MZ}-{bulletin.use_to:%H%MZ}) was not checked; no ETAs")
    legs = route.legs()
    if any(pt.variation is None for pt in route.points[:-1]):
        notes.append(f"magnetic variation from the World Magnetic Model {wmm_model()}"
                     + (f" at {route.departure_time:%Y-%m-%d}" if route.departure_time else " at its epoch"))
    wp_dist = np.concatenate([[0.0], np.cumsum([leg.distance_nmi for leg in legs])])
    headings = [leg.true_course for leg in legs] + [legs[-1].true_course]
    weather = _weather_rows(route, bulletin, notes)
    cap = fuel_capacity(route.aircraft_name)
    ac = route.aircraft
    taxi = route.taxi_fuel

    def reserve_and_alternate(plan: Plan, landing_weight: float):
        cruise = _normal_cruise(plan)
        r = route.reserve
        alt = r.get("altitude", cruise[0] if cruise else float(plan.pressure_altitude.max()))
        tas = r.get("velocity", cruise[1] if cruise else float(plan.tas.max()))
        if "fuel" in r:
            reserve, rule = r["fuel"], f"fixed {r['fuel']:.1f} lb"
        else:
            reserve = cruise_burn(ac, alt, tas, r["minutes"], landing_weight)
            rule = f"{r['minutes']:.0f} min level at {alt:,.0f} ft, {tas:.0f} kt TAS, ISA, at the landing weight"
        alternate, arule = 0.0, "none"
        if route.alternate is not None:
            from .route import _geodesic

            Geodesic = _geodesic()
            a = route.alternate
            dist = Geodesic.WGS84.Inverse(route.arrival.lat, route.arrival.lon, a.lat, a.lon)["s12"] / NMI_M
            a_alt = route.alternate_altitude if route.alternate_altitude is not None else alt
            a_tas = route.alternate_velocity if route.alternate_velocity is not None else tas
            minutes = dist / a_tas * 60.0
            alternate = cruise_burn(ac, a_alt, a_tas, minutes, landing_weight)
            arule = (f"{a.name} {dist:.1f} nmi level at {a_alt:,.0f} ft, {a_tas:.0f} kt TAS, still ISA air "
                     f"({minutes:.1f} min)")
        return reserve, rule, alternate, arule

    if route.landing_weight is not None:
        landing = route.landing_weight
        plan = _core_plan(route, wp_dist, headings, weather, landing)
        trip = float(np.sum(plan.segment_burn))
        reserve, rule, alternate, arule = reserve_and_alternate(plan, landing)
        fob = taxi + trip + reserve + alternate
        zfw = landing - reserve - alternate
        given = "landing_weight"
        notes.append("landing_weight given: the landing weight carries the reserve and alternate fuel "
                     "(Section 3.2); fuel on board is what the plan requires")
    else:
        fob = route.fuel_on_board
        zfw = route.zero_fuel_weight if route.zero_fuel_weight is not None else route.ramp_weight - fob
        takeoff = zfw + fob - taxi
        # FIDELITY F-48: the dynamic program runs back from the landing weight: find the landing weight whose
        # optimum departure weight W(1,1,1) is the takeoff weight (the trip fuel depends on the
        # weight only weakly, so a few steps converge).
        landing = takeoff - 0.1 * fob
        for _ in range(20):
            plan = _core_plan(route, wp_dist, headings, weather, landing)
            gap = takeoff - plan.departure_weight
            if abs(gap) < 1e-6:
                break
            landing += gap
            if landing <= ac["OEW"]:
                raise FlightInputError(f"fuel_on_board: {fob:.1f} lb does not carry the trip (the landing weight "
                                       f"would fall to the empty weight {ac['OEW']:.1f} lb)")
        trip = float(np.sum(plan.segment_burn))
        reserve, rule, alternate, arule = reserve_and_alternate(plan, takeoff - trip)
        given = "fuel_on_board"
    ramp = zfw + fob
    fuel = FuelPlan.checked(taxi=taxi, trip=trip, reserve=reserve, reserve_rule=rule, alternate=alternate,
                    alternate_rule=arule, fuel_on_board=fob, capacity=cap.capacity_lb if cap else None,
                    capacity_source=cap.source if cap else "the aircraft file has no [fuel] table",
                    ramp_weight=ramp, takeoff_weight=ramp - taxi,
                    landing_weight=ramp - taxi - trip, zero_fuel_weight=zfw, mtow=ac["MTOW"], given=given)
    if cap is None:
        notes.append("the aircraft file gives no usable fuel capacity: not checked")
    return RoutePlan(route=route, legs=legs, plan=plan, weather=weather, waypoint_distance=readonly(wp_dist),
                     fuel=fuel, bulletin=bulletin, notes=tuple(notes))


def plan_route_file(path) -> RoutePlan:
    """:func:`plan_route` of a route file."""
    return plan_route(load_route(path))
