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
from .flight import CONTROL_SIZE, Plan, _table, counts_of, counts_table, path_columns, path_tables, readonly
from .fuelpolicy import FuelPlan, cruise_burn, fuel_capacity
from .route import NMI_M, Leg, Route, level_offset, load_route, wmm_model

__all__ = ["RoutePlan", "WeatherSamples", "plan_route", "plan_route_file", "weather_samples", "distance_nodes",
           "MODE_PHYSICAL"]

_api = _wrapped.Fuelplan_Api

#: The core's code of the physical mode (fortran/dynamic_program.f90 MODE_PHYSICAL).
MODE_PHYSICAL = 3


@dataclass(frozen=True)
class WeatherSamples:
    """Where the physical mode takes its weather (FIDELITY F-100): one sample at each distance
    node of the plan, on its leg's WGS-84 geodesic, with the FB forecast there
    (``Bulletin.profile``, F-44, temperatures filled). These samples are the waypoints the core
    is given (so it interpolates, linearly in distance, only between neighbouring nodes); the
    course of each is its leg's initial true course, its band and hemispheric remainder those
    of its leg."""

    distance: np.ndarray          #: nmi from the departure, per sample (the distance nodes)
    names: tuple[str, ...]        #: a route point's name, or "POINT+nmi" along the leg from POINT
    lat: np.ndarray               #: deg north
    lon: np.ndarray               #: deg east
    leg: np.ndarray               #: the index of the leg the sample lies on (the last leg for the arrival)
    point: np.ndarray             #: the route point's index where the sample is one, else -1
    heading: np.ndarray           #: the leg's true course, deg
    #: per sample: the WindLevels used, temperatures filled; ``altitude_ft`` is the pressure altitude
    #: the core takes (converted from ft MSL where a setting was given, F-101), while
    #: ``is_pressure_altitude`` still describes the FB level as printed
    levels: tuple[tuple, ...]
    #: inHg used to turn the FB levels through 12,000 ft MSL into pressure altitudes (F-101), per
    #: sample; NaN where none was given (the levels are then taken as pressure altitudes)
    altimeter: np.ndarray


@dataclass(frozen=True)
class RoutePlan:
    """A planned route: the core's :class:`~fuelplan.Plan` (altitudes are pressure altitudes
    here), the legs, the weather samples along them, the fuel, and notes saying what was
    assumed."""

    route: Route
    legs: tuple[Leg, ...]
    plan: Plan
    samples: WeatherSamples            #: the weather at each distance node (F-100)
    waypoint_distance: np.ndarray      #: nmi from the departure, per route point
    fuel: FuelPlan
    bulletin: object
    notes: tuple[str, ...] = ()

    @property
    def weather(self) -> tuple[tuple, ...]:
        """Per weather sample (``samples.distance``): the WindLevels used."""
        return self.samples.levels

    @cached_property
    def navlog(self):
        from .navlog import NavLog

        return NavLog.from_route_plan(self)

    def to_dataframe(self):
        return self.navlog.to_dataframe()


def distance_nodes(wp_dist, count: int) -> np.ndarray:
    """Section 4.2's ``count`` distance nodes (nmi) for waypoints at ``wp_dist`` (nmi), from
    the core (the same placement ``plan`` makes)."""
    wp = np.asarray(wp_dist, dtype=np.float64).copy()
    if count < len(wp):
        raise FlightInputError(f"nodes.distance: {count} distance nodes, fewer than the {len(wp)} route points")
    d = np.zeros(int(count))
    status, message = _api.distance_nodes(wp, d)
    check_status(status, message)
    return d


def _pressure_levels(levels, setting: float):
    """The FB levels through 12,000 ft (ft MSL, F-40) as pressure altitudes for the altimeter
    setting ``setting`` (inHg), by the core's altimeter relation (F-53); FIDELITY F-101."""
    import dataclasses

    msl = [i for i, lv in enumerate(levels) if not lv.is_pressure_altitude]
    if not msl:
        return tuple(levels)
    hp = np.zeros(len(msl))
    status, message = _api.field_pressure_altitude(
        np.array([levels[i].altitude_ft for i in msl], dtype=np.float64), np.full(len(msl), float(setting)), hp)
    check_status(status, message)
    out = list(levels)
    for i, h in zip(msl, hp):
        out[i] = dataclasses.replace(levels[i], altitude_ft=float(h))
    return tuple(out)


def _altimeter_at(route: Route, d: float, total: float) -> float:
    """The altimeter setting (inHg) used at route distance d (nmi): FIDELITY F-101."""
    dep, arr = route.departure.altimeter, route.arrival.altimeter
    if dep is not None and arr is not None:
        f = d / total if total > 0 else 0.0
        return (1.0 - f) * dep + f * arr
    if dep is not None:
        return dep
    if arr is not None:
        return arr
    return float("nan")


def weather_samples(route: Route, legs, wp_dist, bulletin, notes: list[str]) -> WeatherSamples:
    """The weather at every distance node along the route's geodesics (FIDELITY F-100, F-101)."""
    from .route import _geodesic
    from .winds import fill_temperatures

    Geodesic = _geodesic()
    d = distance_nodes(wp_dist, int(route.distance_nodes))
    lines = [Geodesic.WGS84.InverseLine(a.lat, a.lon, b.lat, b.lon) for a, b in zip(route.points[:-1], route.points[1:])]
    total = float(wp_dist[-1])
    names, lat, lon, leg_of, point_of, heading, rows, alt = [], [], [], [], [], [], [], []
    estimated: dict[tuple, list[str]] = {}
    for x in d:
        hit = np.nonzero(np.isclose(wp_dist, x, rtol=0.0, atol=1e-6))[0]
        i = int(min(np.searchsorted(wp_dist, x, side="right") - 1, len(legs) - 1))
        if hit.size:
            j = int(hit[0])
            pt = route.points[j]
            name, la, lo = pt.name, pt.lat, pt.lon
        else:
            j = -1
            pos = lines[i].Position((x - wp_dist[i]) * NMI_M)
            name, la, lo = f"{route.points[i].name}+{x - wp_dist[i]:.0f}", pos["lat2"], pos["lon2"]
        try:
            levels = bulletin.profile(la, lo, max_distance_nmi=route.max_station_distance, when=route.departure_time)
        except FlightInputError as exc:
            where = f"route[{j}] ({name})" if j >= 0 else (
                f"route leg {route.points[i].name}-{route.points[i + 1].name} at {x - wp_dist[i]:.1f} nmi from "
                f"{route.points[i].name} ({la:.3f}, {lo:.3f})")
            raise FlightInputError(f"{where}: {exc}") from None
        setting = _altimeter_at(route, float(x), total)
        if setting == setting:  # FIDELITY F-101: MSL levels to pressure altitudes
            levels = _pressure_levels(tuple(levels), setting)
        levels = fill_temperatures(tuple(levels))
        est = tuple(lv for lv in levels if lv.temperature_estimated)
        if est:
            key = tuple(f"{lv.altitude_ft:.0f}" for lv in est)
            estimated.setdefault(key, []).append(name)
        names.append(name); lat.append(la); lon.append(lo); leg_of.append(i); point_of.append(j)
        heading.append(legs[i].true_course); rows.append(levels); alt.append(setting)
    dep, arr = route.departure.altimeter, route.arrival.altimeter
    if dep is None and arr is None:
        notes.append("FB levels through 12,000 ft are ft MSL (F-40); no altimeter setting given, so they are "
                     "taken as pressure altitudes (docs/fidelity.md F-101)")
    else:
        rule = (f"{dep:.2f} inHg at the departure to {arr:.2f} inHg at the arrival, linear in distance"
                if dep is not None and arr is not None else
                f"the {'departure' if dep is not None else 'arrival'}'s {dep if dep is not None else arr:.2f} inHg")
        notes.append(f"FB levels through 12,000 ft (ft MSL, F-40) converted to pressure altitudes with the altimeter "
                     f"setting {rule} (docs/fidelity.md F-101)")
    for key, where in estimated.items():
        at = ", ".join(where) if len(where) <= 4 else f"{len(where)} of {len(d)} weather points ({where[0]} .. {where[-1]})"
        notes.append(f"temperature at {', '.join(key)} ft not forecast at {at}; estimated from the nearest levels "
                     "(docs/fidelity.md F-44)")
    f64 = np.float64
    return WeatherSamples(distance=readonly(d), names=tuple(names), lat=readonly(np.array(lat, dtype=f64)),
                          lon=readonly(np.array(lon, dtype=f64)), leg=readonly(np.array(leg_of)),
                          point=readonly(np.array(point_of)), heading=readonly(np.array(heading, dtype=f64)),
                          levels=tuple(rows), altimeter=readonly(np.array(alt, dtype=f64)))


def _core_inputs(route: Route, samples: WeatherSamples, landing_weight: float) -> dict:
    """What the core's planners take for a route in the physical mode: the carrier Flight
    (title, aircraft, scalars), the options array (mode 3), the node lists, and, as the core's
    waypoints, the weather samples (F-100: one at each distance node, so the core's Section 4.2
    insertion adds none) with their true courses, forecast rows and leg limits (bands,
    hemispheric remainders)."""
    from .flight import NO_LIMITS, Flight, Waypoint, Weather, _options, core_tables

    f64 = np.float64
    alt = np.array(route.altitude_nodes, dtype=f64)
    vel_given = not isinstance(route.velocity_nodes, int)
    n = len(route.velocity_nodes) if vel_given else int(route.velocity_nodes)
    vel = np.array(route.velocity_nodes if vel_given else np.zeros(n), dtype=f64)
    p = int(route.distance_nodes)
    if p < len(route.points):
        raise FlightInputError(f"nodes.distance: {p} distance nodes, fewer than the {len(route.points)} route points")
    weather = samples.levels
    wx = [lv for levels in weather for lv in levels]
    legs = route.legs()
    ceiling = route.service_ceiling if route.service_ceiling is not None else float(alt[-1])
    dep, arr = route.departure, route.arrival
    # FIDELITY F-102: the carrier Flight is in the physical mode, as the options array says.
    shell = Flight(title=route.title[:25], aircraft=route.aircraft, mode="physical", service_ceiling=ceiling,
                   departure_altitude=dep.pressure_altitude, departure_velocity=dep.velocity,
                   arrival_altitude=arr.pressure_altitude, arrival_velocity=arr.velocity,
                   landing_weight=landing_weight, altitude_nodes=tuple(alt),
                   velocity_nodes=route.velocity_nodes, distance_nodes=p,
                   climb_gradient=route.climb_gradient, two_percent=route.two_percent,
                   waypoints=tuple(Waypoint(float(x), float(h), 0.0, (Weather(0.0, 0.0, 0.0, 59.0),))
                                   for x, h in zip(samples.distance, samples.heading)))
    # Each sample's band and hemispheric remainder: its route point's where it is one (the
    # arrival has none), else its leg's (the band of the point the leg leaves).
    owner = [int(j) if j >= 0 else int(i) for i, j in zip(samples.leg, samples.point)]
    mc = [legs[int(i)].magnetic_course for i in samples.leg]
    waypoints, wx_count, weather = core_tables(
        {"distance": np.asarray(samples.distance, dtype=f64), "heading": np.asarray(samples.heading, dtype=f64),
         "variation": 0.0,
         "min_altitude": [route.points[j].min_altitude if route.points[j].min_altitude is not None
                          else NO_LIMITS["min_altitude"] for j in owner],
         "max_altitude": [route.points[j].max_altitude if route.points[j].max_altitude is not None
                          else NO_LIMITS["max_altitude"] for j in owner],
         "level_offset": [level_offset(c, route.hemispheric) if route.hemispheric else NO_LIMITS["level_offset"]
                          for c in mc]},
        [len(levels) for levels in weather],
        {"altitude": [lv.altitude_ft for lv in wx], "wind_direction": [lv.direction_deg for lv in wx],
         "wind_speed": [lv.speed_kt for lv in wx], "temperature": [lv.temperature_c for lv in wx]})
    return {
        "flight": shell,
        "opt": _options(shell, altitude_given=1, velocity_given=int(vel_given)),
        "alt": alt, "vel": vel, "waypoints": waypoints, "wx_count": wx_count, "weather": weather,
    }


def _core_plan(route: Route, samples: WeatherSamples, landing_weight: float) -> Plan:
    x = _core_inputs(route, samples, landing_weight)
    shell, alt, vel = x["flight"], x["alt"], x["vel"]
    f64 = np.float64
    m, n, p = len(alt), len(vel), int(route.distance_nodes)
    dist = np.zeros(p, dtype=f64)
    W = np.zeros((m, n, p), dtype=f64, order="F")
    IOP = np.zeros((m, n, p), dtype=np.int32, order="F")
    IFLAG = np.zeros((m, n, p), dtype=np.int32, order="F")
    path, nodes = path_tables(p)
    upd, _ = path_tables(p)
    counts = counts_table()
    control = np.zeros(CONTROL_SIZE, dtype=np.int64)
    status, message = _api.plan(
        route.aircraft.engine_code, route.aircraft.ac, x["opt"], alt, vel, x["waypoints"], x["wx_count"],
        x["weather"], _table("updates", p, {"altitude": np.nan, "velocity": np.nan, "weight": np.nan}),
        dist, W, IOP, IFLAG, nodes, path, upd, control, counts)
    check_status(status, message)
    path, counts = path_columns(path, nodes), counts_of(counts)
    # In the physical mode the core's path altitudes are pressure altitudes (F-51), and it
    # reports the density only through the burn: density_altitude holds the node altitudes.
    return Plan(
        flight=shell, altitude_nodes=alt, velocity_nodes=vel, distance_nodes=dist,
        W=W, IOP=IOP, IFLAG=IFLAG, altitude_index=path["altitude_index"], velocity_index=path["velocity_index"],
        density_altitude=path["density_altitude"], pressure_altitude=path["pressure_altitude"], tas=path["tas"],
        segment_burn=path["segment_burn"], segment_time=path["segment_time"], weight=path["weight"],
        burn_evaluations=counts["evaluations"], two_percent_kept=counts["two_percent_kept"],
        mtow_exceeded=bool(counts["mtow_exceeded"]), updated=None)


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
    samples = weather_samples(route, legs, wp_dist, bulletin, notes)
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
        plan = _core_plan(route, samples, landing)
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
            plan = _core_plan(route, samples, landing)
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
    return RoutePlan(route=route, legs=legs, plan=plan, samples=samples, waypoint_distance=readonly(wp_dist),
                     fuel=fuel, bulletin=bulletin, notes=tuple(notes))


def plan_route_file(path) -> RoutePlan:
    """:func:`plan_route` of a route file."""
    return plan_route(load_route(path))
