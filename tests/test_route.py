"""Route files, the physical mode and the navigation log (issue 17).

The route of our own is fixtures/routes/little_rock_atlanta.toml: KLIT - MEM - BHM - KATL in
the King Air 200 with the real FD1US1 bulletin of 15 April 2026 (fbus31_2026-04-15.txt).
"""

from __future__ import annotations

import dataclasses
import json
import math
import re

import numpy as np
import pytest

import fuelplan
from fuelplan import FlightInputError
from fuelplan._data import data_path
from fuelplan import export, report
from fuelplan.cli import main
from fuelplan.route import hemispheric_ok, load_route, parse_route
from fuelplan.routeplan import plan_route

ROUTE = data_path("routes", "little_rock_atlanta.toml")
API = fuelplan._wrapped.Fuelplan_Api


@pytest.fixture(scope="module")
def route():
    return load_route(ROUTE)


@pytest.fixture(scope="module")
def planned(route):
    return plan_route(route)


# --- the air ------------------------------------------------------------------------------

def _isa_density_independent(h_ft):
    """ISA density (slug/ft^3) by the density-ratio law of ICAO Doc 7488 (not the core's P/RT):
    rho = rho0 (T/T0)^(g0/(R L) - 1) below 11 km, rho11 exp(-g0 (z - 11 km)/(R T11)) above."""
    g0, R, L, T0, P0 = 9.80665, 287.05287, 0.0065, 288.15, 101325.0
    rho0 = P0 / (R * T0)
    z = h_ft * 0.3048
    n = g0 / (R * L) - 1.0
    if z <= 11000.0:
        rho = rho0 * ((T0 - L * z) / T0) ** n
    else:
        t11 = T0 - L * 11000.0
        rho = rho0 * (t11 / T0) ** n * math.exp(-g0 * (z - 11000.0) / (R * t11))
    return rho * 0.3048 ** 3 / 14.59390294


@pytest.mark.parametrize("hp", [0.0, 5000.0, 18000.0, 27000.0, 36089.0, 39000.0, 45000.0])
def test_isa_day_density_equals_isa_density(hp):
    temp = 15.0 - 0.0065 * min(hp * 0.3048, 11000.0)
    rho, hd = np.zeros(1), np.zeros(1)
    status, _ = API.physical_air(np.array([hp]), np.array([temp]), rho, hd)
    assert status == 0
    assert rho[0] == pytest.approx(_isa_density_independent(hp), rel=1e-9)
    # and the density altitude of ISA air is the pressure altitude
    assert hd[0] == pytest.approx(hp, abs=1e-6)


def test_warm_day_raises_density_altitude():
    # ISA + 15 C at 10,000 ft: density altitude by the rule of thumb ~120 ft per C = ~11,800 ft;
    # exactly: rho = P(10000)/(R (268.338+15)) -> the ISA altitude of that density.
    rho, hd = np.zeros(1), np.zeros(1)
    API.physical_air(np.array([10000.0]), np.array([-4.812 + 15.0]), rho, hd)
    assert 11700.0 < hd[0] < 12000.0


def test_mach_and_cas_by_hand():
    # FL270, -30 C, 220 kt TAS: a = sqrt(1.4 * 287.05287 * 243.15) = 312.60 m/s; M = 220 * 0.514444 / a.
    cas, mach = np.zeros(1), np.zeros(1)
    API.airspeeds(np.array([27000.0]), np.array([-30.0]), np.array([220.0]), cas, mach)
    a = math.sqrt(1.4 * 287.05287 * 243.15)
    assert mach[0] == pytest.approx(220.0 * 1852.0 / 3600.0 / a, rel=1e-12)
    # CAS: qc = P ((1 + 0.2 M^2)^3.5 - 1), CAS = a0 sqrt(5 ((qc/P0 + 1)^(2/7) - 1)); P(FL270) = 34,345 Pa
    p = 101325.0 * (1 - 0.0065 * 27000 * 0.3048 / 288.15) ** 5.25588
    qc = p * ((1 + 0.2 * mach[0] ** 2) ** 3.5 - 1)
    a0 = math.sqrt(1.4 * 287.05287 * 288.15)
    assert cas[0] == pytest.approx(a0 * math.sqrt(5 * ((qc / 101325.0 + 1) ** (2 / 7) - 1)) * 3600 / 1852, rel=1e-5)
    assert 135.0 < cas[0] < 150.0  # the E6B's ~141 kt


# --- the route file ---------------------------------------------------------------------------

def test_route_legs_geodesic_against_the_sphere(route):
    # An independent method: the haversine on a sphere of the mean radius 3440.07 nmi differs
    # from the WGS-84 geodesic by under 0.5% and its initial course by under 0.3 deg here.
    for leg in route.legs():
        a, b = leg.start, leg.end
        p1, p2, dl = math.radians(a.lat), math.radians(b.lat), math.radians(b.lon - a.lon)
        h = math.sin((p2 - p1) / 2) ** 2 + math.cos(p1) * math.cos(p2) * math.sin(dl / 2) ** 2
        d = 2 * 3440.07 * math.asin(math.sqrt(h))
        tc = math.degrees(math.atan2(math.sin(dl) * math.cos(p2),
                                     math.cos(p1) * math.sin(p2) - math.sin(p1) * math.cos(p2) * math.cos(dl))) % 360
        assert leg.distance_nmi == pytest.approx(d, rel=5e-3)
        assert abs(leg.true_course - tc) < 0.3
        assert leg.magnetic_course == pytest.approx((leg.true_course + leg.variation) % 360.0)


def test_variation_west_positive_from_the_wmm(route):
    # Atlanta's declination is about 5 deg west (NOAA's charts for 2025): variation +4..+6.
    legs = route.legs()
    assert 3.5 < legs[-1].variation < 6.5
    given = dataclasses.replace(route, points=tuple(dataclasses.replace(p, variation=-2.5) for p in route.points))
    assert all(leg.variation == -2.5 for leg in given.legs())


def _route_text(**changes):
    text = ROUTE.read_text()
    for old, new in changes.items():
        assert old in text
        text = text.replace(old, new)
    return text


def _parse(text):
    return parse_route(text, "r.toml", base=ROUTE.parent)


@pytest.mark.parametrize("old, new, message", [
    ('hemispheric = "IFR"', 'hemispheric = "IFR"\nspeed = 3', r"^speed: unknown key \(r.toml, line 12\)"),
    ('altitude = 266.0', 'altitud = 266.0', r"^route\[0\]\.altitud: unknown key \(r.toml, line \d+\)"),
    ('id = "MEM"', 'id = "XYZ"', r"^route\[1\]\.id: 'XYZ' is not an FB station .*line \d+"),
    ('lat = 34.7294', 'lat = 134.7294', r"^route\[0\]\.lat: 134.7294 is not a latitude"),
    ('min_altitude = 16000.0', 'min_altitude = 16000.0\nmax_altitude = 15000.0',
     r"^route\[2\]\.max_altitude: 15000.0 ft is not above min_altitude"),
    ('departure_time = 2026-04-15T16:00:00Z', 'departure_time = "noon"', r"^departure_time: 'noon' is not a date"),
    ('fuel_on_board = 2200.0', 'fuel_on_board = "lots"', r"^fuel_on_board: 'lots' should be a number \(r.toml, line \d+\)"),
    ('zero_fuel_weight = 10200.0', 'landing_weight = 11000.0', r"^fuel_on_board: give landing_weight, or"),
    ('hemispheric = "IFR"', 'hemispheric = "odd"', r'^hemispheric: \'odd\' is not "IFR" or "VFR"'),
    ('ceiling = 27000.0', 'ceiling = 6000.0', r"^nodes.ceiling: 6000.0 ft must be above the floor"),
])
def test_route_file_errors_name_the_key_and_line(old, new, message):
    with pytest.raises(FlightInputError, match=message):
        _parse(_route_text(**{old: new}))


def test_departure_needs_altitude_and_velocity():
    text = _route_text(**{"altitude = 266.0                       # ft (pressure altitude)\n": ""})
    with pytest.raises(FlightInputError, match=r"^route\[0\]\.altitude: missing key"):
        _parse(text)


# --- the plan: acceptance ---------------------------------------------------------------------

def test_route_is_planned_in_physical_mode_over_fb_stations(route, planned):
    assert route.mode == "physical"
    assert [p.station for p in route.points[1:3]] == ["MEM", "BHM"]
    assert len(route.points) == 4
    log = export.navlog_json(planned)
    assert log["mode"] == "physical"
    assert set(log["legs"][0]) >= {"distance_nmi", "true_course", "pressure_altitude_ft", "tas_kt", "cas_kt",
                                   "mach", "ground_speed_kt", "headwind_kt", "crosswind_kt", "temperature_c",
                                   "fuel_flow_lb_h", "time_min", "fuel_lb", "fuel_remaining_lb"}


def _haversine_nmi(lat1, lon1, lat2, lon2):
    """Great-circle distance on the sphere of F-44 (radius 6371.0088 km = 3440.07 nmi)."""
    p1, p2 = math.radians(lat1), math.radians(lat2)
    h = (math.sin((p2 - p1) / 2) ** 2
         + math.cos(p1) * math.cos(p2) * math.sin(math.radians(lon2 - lon1) / 2) ** 2)
    return 2 * 6371.0088 / 1.852 * math.asin(math.sqrt(h))


def _idw_by_hand(lat, lon, groups):
    """F-44 by hand at one level: the from-direction vectors (E = s sin dir, N = s cos dir)
    weighted 1/d^2, the direction rounded to 0.1 deg as the profile rounds it; and the weighted
    temperature. groups: {(lat, lon): (dir deg, speed kt, temp C)}."""
    w = {k: 1.0 / _haversine_nmi(lat, lon, *k) ** 2 for k in groups}
    ws = sum(w.values())
    e = sum(w[k] * s * math.sin(math.radians(d)) for k, (d, s, t) in groups.items()) / ws
    n = sum(w[k] * s * math.cos(math.radians(d)) for k, (d, s, t) in groups.items()) / ws
    t = sum(w[k] * t for k, (d, s, t) in groups.items()) / ws
    return round(math.degrees(math.atan2(e, n)) % 360.0, 1), math.hypot(e, n), t


def test_one_leg_wind_and_ground_speed_by_hand(route, planned):
    """The segment MEM -> MEM+23 at FL270, recomputed from the bulletin's groups by hand.

    fbus31_2026-04-15.txt (levels 24000 and 30000; station coordinates from fb_stations.csv):
      MEM 35.0500 -89.9667  "2358-22" = 230 deg 58 kt -22 C;  "236738" = 230 deg 67 kt -38 C
      LIT 34.6667 -92.1667  "2265-22" = 220 deg 65 kt -22 C;  "236638" = 230 deg 66 kt -38 C
      HSV 34.5500 -86.7667  "2537-21" = 250 deg 37 kt -21 C;  "244537" = 240 deg 45 kt -37 C
    The weather is sampled at each distance node (F-100): the node MEM is the station (its row
    alone, F-44); MEM+23 lies on the MEM-BHM geodesic, its three nearest stations MEM, LIT,
    HSV (F-44's inverse-distance weights). FL270 is halfway between 24,000 and 30,000 ft
    (F-46: linear in the wind's components). The segment's wind is the mean of its two ends
    (F-46), on the leg's true course.
    """
    from geographiclib.geodesic import Geodesic

    text = (data_path("weather", "fbus31_2026-04-15.txt")).read_text()
    assert "MEM 2018 2124+12 2123+11 2224+03 2339-09 2358-22 236738 247147 259157" in text
    assert "LIT 2018 2225+14 2326+11 2327+04 2347-10 2265-22 236638 227148 750157" in text
    assert "HSV 2013 2116+14 2212+11 2217+04 2424-08 2537-21 244537 255546 255658" in text
    mem, lit, hsv = (35.0500, -89.9667), (34.6667, -92.1667), (34.5500, -86.7667)
    fl240 = {mem: (230, 58, -22), lit: (220, 65, -22), hsv: (250, 37, -21)}
    fl300 = {mem: (230, 67, -38), lit: (230, 66, -38), hsv: (240, 45, -37)}
    legs = planned.navlog.legs
    k = next(i for i, leg in enumerate(legs) if leg["from"] == "MEM")
    leg = legs[k]
    assert leg["to"] == "MEM+23"
    assert leg["pressure_altitude_start_ft"] == leg["pressure_altitude_ft"] == 27000.0
    d = planned.plan.distance_nodes
    d_mem = planned.waypoint_distance[1]
    tc = route.legs()[1].true_course
    end = Geodesic.WGS84.Direct(*mem, tc, (d[k + 1] - d_mem) * 1852.0)
    near = sorted(fuelplan.winds.stations().values(),
                  key=lambda st: _haversine_nmi(end["lat2"], end["lon2"], st.lat, st.lon))
    assert [st.id for st in near[:3]] == ["MEM", "LIT", "HSV"]
    assert _haversine_nmi(end["lat2"], end["lon2"], *hsv) < route.max_station_distance
    tas = 0.5 * (planned.plan.tas[k] + planned.plan.tas[k + 1])
    hw, xw, temp = [], [], []
    for lat, lon in (mem, (end["lat2"], end["lon2"])):
        if (lat, lon) == mem:
            lo, hi = fl240[mem], fl300[mem]
        else:
            lo, hi = _idw_by_hand(lat, lon, fl240), _idw_by_hand(lat, lon, fl300)
        e = 0.5 * (lo[1] * math.sin(math.radians(lo[0])) + hi[1] * math.sin(math.radians(hi[0])))
        n = 0.5 * (lo[1] * math.cos(math.radians(lo[0])) + hi[1] * math.cos(math.radians(hi[0])))
        c = math.radians(tc)
        hw.append(n * math.cos(c) + e * math.sin(c))
        xw.append(e * math.cos(c) - n * math.sin(c))
        temp.append(0.5 * (lo[2] + hi[2]))
    hw, xw, temp = sum(hw) / 2, sum(xw) / 2, sum(temp) / 2
    gs = math.sqrt(tas ** 2 - xw ** 2) - hw      # A-13's wind triangle
    assert leg["headwind_kt"] == pytest.approx(hw, rel=1e-9)
    assert leg["crosswind_kt"] == pytest.approx(xw, rel=1e-9)
    assert leg["temperature_c"] == pytest.approx(temp, rel=1e-9)
    assert leg["ground_speed_kt"] == pytest.approx(gs, rel=1e-9)
    assert hw < -15.0 and gs > tas  # a south-westerly behind a south-easterly course
    # and the leg's time is its distance over that ground speed
    assert leg["time_min"] == pytest.approx(leg["distance_nmi"] / gs * 60.0, rel=1e-9)


def test_departure_and_arrival_at_the_altitudes_given(planned):
    legs = planned.navlog.legs
    assert legs[0]["pressure_altitude_start_ft"] == 266.0
    assert legs[-1]["pressure_altitude_ft"] == 1026.0
    assert planned.plan.tas[0] == 160.0 and planned.plan.tas[-1] == 160.0
    text = report.navlog_report(planned)
    rows = [line for line in text.splitlines() if line.split()[:1] in (["KLIT"], ["BHM+87"]) and "nmi" not in line]
    assert "266>" in rows[0] and ">1026" in rows[-1]


@pytest.mark.parametrize("reverse", [False, True])
def test_hemispheric_rule_on_every_level_leg(route, reverse):
    r = route if not reverse else dataclasses.replace(route, points=tuple(reversed(route.points)))
    rp = plan_route(r)
    hp = rp.plan.pressure_altitude
    levels = 0
    for leg in rp.navlog.legs[1:-1]:  # en route: the departure's and arrival's segments are the given points
        if leg["pressure_altitude_start_ft"] == leg["pressure_altitude_ft"] >= 3000.0:
            levels += 1
            assert hemispheric_ok(leg["pressure_altitude_ft"], leg["magnetic_course"], "IFR"), leg
    assert levels >= 5
    if reverse:
        # westbound, the rule moves the cruise off the odd FL270 the plan takes without it
        free = plan_route(dataclasses.replace(r, hemispheric=None))
        assert 27000.0 in free.plan.pressure_altitude[3:-3]
        assert 27000.0 not in hp[3:-3]


def test_leg_altitude_band_is_respected(route):
    pts = list(route.points)
    pts[1] = dataclasses.replace(pts[1], max_altitude=20000.0)   # the MEM - BHM leg
    rp = plan_route(dataclasses.replace(route, points=tuple(pts)))
    d, hp = rp.plan.distance_nodes, rp.plan.pressure_altitude
    inside = (d >= rp.waypoint_distance[1]) & (d <= rp.waypoint_distance[2])
    assert hp[inside].max() <= 20000.0
    bhm_leg = (d >= rp.waypoint_distance[2]) & (d < rp.waypoint_distance[3])
    assert hp[bhm_leg].min() >= 16000.0  # min_altitude of the leg leaving BHM


def test_printed_totals_equal_the_sums(planned):
    js = export.navlog_json(planned)
    assert js["trip_fuel_lb"] == math.fsum(leg["fuel_lb"] for leg in js["legs"])
    assert js["trip_time_min"] == math.fsum(leg["time_min"] for leg in js["legs"])
    assert js["total_distance_nmi"] == pytest.approx(sum(leg.distance_nmi for leg in planned.legs), rel=1e-12)
    assert js["legs"][-1]["fuel_remaining_lb"] == pytest.approx(
        planned.fuel.fuel_on_board - planned.fuel.taxi - js["trip_fuel_lb"], abs=1e-9)
    # the printed rows and the TOTAL line
    text = report.navlog_report(planned)
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if line.split()[:2] == ["FROM", "TO"])
    end = next(i for i, line in enumerate(lines) if line.strip().startswith("TOTAL"))
    rows = [line.split() for line in lines[start + 1:end]]
    total = lines[end].split()
    dist = sum(float(r[2]) for r in rows)
    fuel = sum(float(r[-3 if r[-1] in ("TOC", "TOD") else -2]) for r in rows)
    time = sum(float(r[-5 if r[-1] in ("TOC", "TOD") else -4]) for r in rows)
    assert float(total[1]) == pytest.approx(dist, abs=1e-9)
    assert float(total[2]) == pytest.approx(time, abs=1e-9)
    assert float(total[3]) == pytest.approx(fuel, abs=1e-9)
    trip = float(re.search(r"trip\s+([\d.]+)", text).group(1))
    assert trip == float(total[3])
    parts = [float(re.search(rf"{k}\s+([\d.]+)", text).group(1)) for k in ("taxi", "trip", "reserve", "alternate")]
    assert float(re.search(r"required\s+([\d.]+)", text).group(1)) == pytest.approx(sum(parts), abs=1e-9)


def test_toc_and_tod_are_marked(planned):
    events = [leg["event"] for leg in planned.navlog.legs]
    assert events.count("TOC") == 1 and events.count("TOD") == 1
    assert events.index("TOC") < events.index("TOD")


def test_eta_from_the_departure_time(planned):
    legs = planned.navlog.legs
    minutes = sum(leg["time_min"] for leg in legs)
    hh, mm = divmod(16 * 60 + minutes, 60)  # departure 1600Z
    assert legs[-1]["eta"] == f"{int(hh):02d}{int(mm):02d}Z"


# --- fuel -------------------------------------------------------------------------------------

def test_fuel_on_board_sets_the_takeoff_weight(planned):
    f = planned.fuel
    assert planned.plan.departure_weight == pytest.approx(10200.0 + 2200.0 - 60.0, abs=1e-4)
    assert f.takeoff_weight == pytest.approx(12340.0)
    assert f.required == pytest.approx(f.taxi + f.trip + f.reserve + f.alternate)
    # the reserve: 45 min at the trip's normal cruise, by the fuel model
    cruise = fuelplan.fuelpolicy.cruise_burn(planned.route.aircraft, 27000.0, 220.0, 45.0, f.landing_weight)
    assert f.reserve == pytest.approx(cruise, rel=1e-9)


def test_too_much_fuel_is_an_error_saying_by_how_much(route):
    over = dataclasses.replace(route, fuel_on_board=4000.0, zero_fuel_weight=8000.0)
    with pytest.raises(FlightInputError, match=r"^fuel_on_board: 4000.0 lb is 379.3 lb more than the tanks hold"):
        plan_route(over)


def test_too_little_fuel_and_mtow_are_warnings_saying_by_how_much(route):
    short = plan_route(dataclasses.replace(route, fuel_on_board=1200.0, zero_fuel_weight=11400.0))
    f = short.fuel
    assert any(w.startswith("FUEL SHORT") and f"{-f.extra:.1f} lb less" in w for w in f.warnings)
    heavy = plan_route(dataclasses.replace(route, fuel_on_board=2000.0, zero_fuel_weight=10700.0))
    assert any("ABOVE MTOW" in w and "140.0 lb above" in w for w in heavy.fuel.warnings)


def test_not_enough_fuel_for_the_trip_is_an_error(route):
    with pytest.raises(FlightInputError, match="short of taxi and trip fuel"):
        plan_route(dataclasses.replace(route, fuel_on_board=500.0))


def test_departure_outside_the_for_use_window(route):
    import datetime as dt

    late = dataclasses.replace(route, departure_time=dt.datetime(2026, 4, 15, 23, 0, tzinfo=dt.timezone.utc))
    with pytest.raises(FlightInputError, match="FOR USE"):
        plan_route(late)


# --- outputs ----------------------------------------------------------------------------------

def test_cli_plan_route_text_json_csv(capsys):
    assert main(["plan", str(ROUTE)]) == 0
    out = capsys.readouterr().out
    assert out.startswith("NAVIGATION LOG  LITTLE ROCK TO ATLANTA")
    assert "WMM-2025" in out and "TOTAL" in out
    assert main(["plan", str(ROUTE), "--json"]) == 0
    js = json.loads(capsys.readouterr().out)
    assert {"legs", "trip_fuel_lb", "trip_time_min"} <= set(js)
    assert main(["plan", str(ROUTE), "--csv"]) == 0
    csv_text = capsys.readouterr().out
    assert csv_text.splitlines()[0].startswith("from,to,phase,event,distance_nmi,true_course")
    assert len(csv_text.splitlines()) == len(js["legs"]) + 1


def test_cli_route_error_exits_2(tmp_path, capsys):
    bad = tmp_path / "r.toml"
    bad.write_text(_route_text(**{'hemispheric = "IFR"': 'hemispheric = "IFR"\nspeed = 3'}).replace(
        'weather = "fbus31_2026-04-15.txt"', f'weather = "{data_path("weather", "fbus31_2026-04-15.txt")}"'))
    assert main(["plan", str(bad)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "speed: unknown key" in err[0]


def test_to_dataframe(planned):
    df = planned.to_dataframe()
    assert list(df.columns)[:5] == ["from", "to", "phase", "event", "distance_nmi"]
    assert df["fuel_lb"].sum() == pytest.approx(planned.navlog.trip_fuel_lb, rel=1e-12)


def test_report_form_without_mode_plans_in_report_mode(tmp_path, capsys):
    src = data_path("flights", "appendix_d.toml").read_text()
    assert 'mode = "1982"' in src
    f = tmp_path / "nomode.toml"
    f.write_text(src.replace('mode = "1982"', "").replace('aircraft = "king_air_200"', 'aircraft = "king_air_200"'))
    flight = fuelplan.load_flight(f)
    assert flight.mode == "report"
    report_w = fuelplan.plan(dataclasses.replace(fuelplan.load_flight(data_path("flights", "appendix_d.toml")),
                                                 mode="report")).departure_weight
    assert fuelplan.plan(flight).departure_weight == report_w
    assert main(["plan", str(f)]) == 0
    out = capsys.readouterr().out
    assert out.startswith("note: ") and "report mode" in out and "temperatures F" in out


def test_421c_rich_climb_flow_exceeds_the_maximum_by_hand():
    """F-49: 300 -> 10,000 ft over 30 nmi at 150 kt and 7,000 lb, Table B-3's constants by hand."""
    ac = fuelplan.load_aircraft("cessna_421c")
    h1, h2, v, w = 300.0, 10000.0, 150.0, 7000.0
    rho = float(fuelplan.isa_density(0.5 * (h1 + h2)))
    vt = v * 6076.1155 / 3600.0
    t = math.hypot(30 * 6076.1155, h2 - h1) / vt
    q = rho * 215.0 * vt ** 2                                    # S_w = 215
    fn = 0.0274935 * q / 2 + 2 * 0.0415015 * w ** 2 / q + w / (t * vt) * (h2 - h1)   # K1, K2
    delta = math.exp(-0.57564 / t * 2 * (h2 - h1))               # K15
    terms = [2.12978e-12 * (vt * fn) ** 2, 5.3845e-07 * vt * fn, 0.0798467]   # K18, K19, K20 (lb/s)
    lean = 2.636e-07 * vt * fn + 0.0057675                       # K16, K17
    flow = delta * lean + (1 - delta) * sum(terms)
    core = float(fuelplan.segment_burn(ac, h1, h2, v, v, t, w, rho)) / t
    assert core == pytest.approx(flow, rel=1e-9)
    limit = float(fuelplan.max_fuel_flow(ac, 0.5 * (h1 + h2), "climb"))
    assert [round(x * 3600) for x in terms] == [401, 443, 287]
    assert round(flow * 3600) == 1131 and round(limit * 3600) == 606
    assert terms[1] + terms[2] > limit      # even without K18 the rich flow is over the limit


def test_plot_title_fuel_is_the_sum_of_the_segment_burns(tmp_path):
    matplotlib = pytest.importorskip("matplotlib")
    from fuelplan.plots import plot_plan

    plan = fuelplan.plan(fuelplan.load_flight(data_path("flights", "handbook_300nmi.toml")))
    total = math.fsum(plan.segment_burn)
    assert abs(total - (plan.departure_weight - plan.arrival_weight)) > 0.05  # the two differ here
    with matplotlib.rc_context({"svg.fonttype": "none"}):
        svg = plot_plan(plan, tmp_path / "p.svg").read_text()
    assert f"burn {total:.1f} lb" in svg


def test_readme_shows_the_route_file_and_its_navigation_log(capsys):
    from conftest import FIXTURES

    text = (FIXTURES.parent / "README.md").read_text()   # the repository's README, as test_update does
    block = re.search(r"prints, leg by leg.*?```text\n(.*?)```", text, re.S).group(1)
    assert main(["plan", str(ROUTE)]) == 0
    out = capsys.readouterr().out.splitlines()
    for line in block.splitlines():
        if line.strip():
            assert line in out, line
    # the route file shown is the shipped one, key for key
    shown = re.search(r"`fixtures/routes/little_rock_atlanta.toml`:\n\n```toml\n(.*?)```", text, re.S).group(1)
    parsed = fuelplan.parse_route(shown, "README", base=ROUTE.parent)
    assert dataclasses.replace(parsed, source=str(ROUTE)) == load_route(ROUTE)


def test_altimeter_setting_converts_the_field_elevation(route):
    # KLIT 266 ft with 30.12 inHg: pressure altitude = 266 + 145,442 (1 - (30.12/29.921)^0.190263)
    # = 266 - 183.3 = 82.7 ft (the rule of thumb, 1,000 ft per inHg, gives 266 - 200 = 66).
    pts = list(route.points)
    pts[0] = dataclasses.replace(pts[0], altimeter=30.12)
    expect = 266.0 + 145442.156 * (1 - (30.12 / 29.9212524) ** 0.190263)
    assert pts[0].pressure_altitude == pytest.approx(expect, abs=0.5)
    assert pts[0].pressure_altitude == pytest.approx(82.7, abs=0.1)
    rp = plan_route(dataclasses.replace(route, points=tuple(pts)))
    assert rp.navlog.legs[0]["pressure_altitude_start_ft"] == pytest.approx(expect, abs=0.5)
    with pytest.raises(FlightInputError, match=r"^route\[1\]\.altimeter: only the departure"):
        _parse(_route_text(**{'id = "MEM"': 'id = "MEM"\naltimeter = 30.0'}))


def test_departure_outside_the_magnetic_model(route):
    import datetime as dt

    with pytest.raises(FlightInputError, match=r"^departure_time: WMM-2025 .* cannot give the variation for 2031"):
        dataclasses.replace(route, departure_time=dt.datetime(2031, 6, 1, tzinfo=dt.timezone.utc)).legs()


def test_ramp_weight_landing_weight_and_alternate_by_station_id():
    ramp = _parse(_route_text(**{"zero_fuel_weight = 10200.0": "ramp_weight = 12400.0",
                                 'name = "KBHM"                          # Birmingham: by coordinates\n'
                                 'lat = 33.5629\nlon = -86.7535': 'id = "BHM"'}))
    assert ramp.alternate.station == "BHM" and ramp.ramp_weight == 12400.0
    rp = plan_route(ramp)
    assert rp.fuel.zero_fuel_weight == pytest.approx(10200.0)
    assert rp.plan.departure_weight == pytest.approx(12340.0, abs=1e-4)
    # the report's input instead: the landing weight carries reserve and alternate fuel
    lw = plan_route(dataclasses.replace(ramp, ramp_weight=None, fuel_on_board=None, landing_weight=11500.0))
    f = lw.fuel
    assert f.given == "landing_weight" and f.landing_weight == pytest.approx(11500.0)
    assert f.fuel_on_board == pytest.approx(f.taxi + f.trip + f.reserve + f.alternate)
    assert f.zero_fuel_weight == pytest.approx(11500.0 - f.reserve - f.alternate)
    assert lw.plan.arrival_weight == 11500.0


def test_a_fixed_reserve(route):
    rp = plan_route(dataclasses.replace(route, reserve={"fuel": 400.0}))
    assert rp.fuel.reserve == 400.0 and rp.fuel.reserve_rule == "fixed 400.0 lb"


def test_physical_mode_is_for_route_files(capsys):
    assert main(["plan", str(data_path("flights", "appendix_d.toml")), "--mode", "physical"]) == 2
    assert capsys.readouterr().err.strip().startswith("fuelplan: error: --mode: physical is the mode of route files")


def test_a_band_no_node_satisfies_is_infeasible(route):
    pts = list(route.points)
    pts[1] = dataclasses.replace(pts[1], min_altitude=28000.0)  # above every altitude node
    with pytest.raises(fuelplan.InfeasibleFlightError, match="maximum fuel flow"):
        plan_route(dataclasses.replace(route, points=tuple(pts)))


def test_inner_loop_gives_the_move_models_burn_in_physical_mode(planned):
    """issue 16's move-model check on the physical node physics (its fast loop against the one
    move model, every move): the same moves flyable, the same times, the same burns."""
    import numpy as np

    from fuelplan.routeplan import _core_inputs

    rp = planned
    x = _core_inputs(rp.route, rp.samples, rp.fuel.landing_weight)
    out = API.move_model_check(
        rp.route.aircraft.engine_code, rp.route.aircraft.ac, x["opt"], x["alt"], x["vel"], x["waypoints"],
        x["wx_count"], x["weather"], np.zeros(int(rp.route.distance_nodes)))
    compared, mismatched, burn_abs, burn_rel, time_abs, status, message = out
    assert status == 0, message
    assert compared > 1000 and mismatched == 0 and time_abs == 0.0
    assert burn_rel <= 64 * np.finfo(np.float64).eps


# --- generated routes: the invariants of a physical plan ---------------------------------------

from hypothesis import HealthCheck, event, given, settings, strategies as st  # noqa: E402

_STATIONS = ["LIT", "MEM", "BHM", "ATL", "JAN", "STL", "BNA", "MSY", "SHV", "TUL", "OKC", "DAL", "IND", "CVG"]


@settings(max_examples=40, deadline=None, derandomize=True, suppress_health_check=list(HealthCheck))
@given(ids=st.lists(st.sampled_from(_STATIONS), min_size=2, max_size=4, unique=True),
       rule=st.sampled_from([None, "IFR"]), band=st.sampled_from([None, 20000.0, 24000.0]),
       fob=st.floats(2500.0, 3600.0))
def test_generated_routes_keep_the_invariants(route, ids, rule, band, fob):
    from fuelplan.route import RoutePoint
    from fuelplan.winds import stations

    table = stations()
    pts = [RoutePoint(name=s, lat=table[s].lat, lon=table[s].lon, station=s) for s in ids]
    pts[0] = dataclasses.replace(pts[0], altitude=1000.0, velocity=160.0)
    pts[-1] = dataclasses.replace(pts[-1], altitude=1000.0, velocity=160.0)
    if band is not None and len(pts) > 2:
        pts[1] = dataclasses.replace(pts[1], max_altitude=band)
    r = dataclasses.replace(route, points=tuple(pts), hemispheric=rule, fuel_on_board=fob, alternate=None,
                            zero_fuel_weight=8800.0, distance_nodes=max(12, len(pts)))
    try:
        rp = plan_route(r)
    except fuelplan.InfeasibleFlightError as exc:
        assert str(exc).startswith("no path satisfies")  # named, never a wrong plan
        event("infeasible")
        return
    except FlightInputError as exc:
        assert "short of taxi and trip fuel" in str(exc)  # a route too long for the fuel, by how much
        event("fuel short")
        return
    event("planned")
    legs, plan = rp.navlog.legs, rp.plan
    assert legs[0]["pressure_altitude_start_ft"] == 1000.0 and legs[-1]["pressure_altitude_ft"] == 1000.0
    assert all(leg["fuel_lb"] > 0 and leg["time_min"] > 0 and leg["ground_speed_kt"] > 0 for leg in legs)
    assert np.all(np.diff(plan.weight) < 0)
    assert math.fsum(leg["fuel_lb"] for leg in legs) == pytest.approx(plan.weight[0] - plan.weight[-1], rel=1e-12)
    assert sum(leg["distance_nmi"] for leg in legs) == pytest.approx(sum(lg.distance_nmi for lg in rp.legs), rel=1e-9)
    for k, leg in enumerate(legs[1:-1], start=1):
        if rule and leg["pressure_altitude_start_ft"] == leg["pressure_altitude_ft"] >= 3000.0:
            assert hemispheric_ok(leg["pressure_altitude_ft"], leg["magnetic_course"])
    if band is not None and len(pts) > 2:
        d, hp = plan.distance_nodes, plan.pressure_altitude
        inside = (d >= rp.waypoint_distance[1]) & (d <= rp.waypoint_distance[2])
        assert hp[inside].max() <= band


# --- the weather between route points: sampled along each leg (F-100) ----------------------------

def _across_mem_route(extra: str = "", dep_extra: str = "", arr_extra: str = "") -> str:
    """A 200-nmi leg whose midpoint is the MEM station: the departure and the arrival are
    100 nmi from MEM on one geodesic through it (azimuths 270 and 90 deg at MEM)."""
    from geographiclib.geodesic import Geodesic

    mem = (35.0500, -89.9667)
    a = Geodesic.WGS84.Direct(*mem, 270.0, 100.0 * 1852.0)
    c = Geodesic.WGS84.Direct(*mem, 90.0, 100.0 * 1852.0)
    return f"""
title = "ACROSS MEM"
aircraft = "king_air_200"
weather = "fbus31_2026-04-15.txt"
departure_time = 2026-04-15T16:00:00Z
landing_weight = 11000.0
{extra}
[nodes]
altitude = [6000.0, 9000.0, 12000.0]
velocity = [160.0, 200.0, 240.0]
distance = 5
[[route]]
name = "WEST"
lat = {a['lat2']!r}
lon = {a['lon2']!r}
altitude = 1000.0
velocity = 160.0
{dep_extra}
[[route]]
name = "EAST"
lat = {c['lat2']!r}
lon = {c['lon2']!r}
altitude = 1000.0
velocity = 160.0
{arr_extra}
"""


def test_weather_is_sampled_along_the_leg_at_each_distance_node():
    """One leg, WEST - EAST, 200 nmi, passing over MEM at its midpoint. Before F-100 the wind
    there was the mean of the two ends' forecasts; now the midpoint is a sample with
    Bulletin.profile at its latitude and longitude, which within 1 nmi of MEM is MEM's row
    alone (F-44): at 24,000 ft "2358-22" = 230 deg 58 kt -22 C."""
    rp = plan_route(parse_route(_across_mem_route(), "across_mem", base=ROUTE.parent))
    s = rp.samples
    # Section 4.2's nodes of one 200-nmi leg with P = 5: 0, 50, 100, 150, 200 nmi
    assert rp.plan.distance_nodes.tolist() == pytest.approx([0.0, 50.0, 100.0, 150.0, 200.0], abs=1e-6)
    assert s.distance.tolist() == rp.plan.distance_nodes.tolist()
    assert s.names == ("WEST", "WEST+50", "WEST+100", "WEST+150", "EAST")
    mid = 2
    assert _haversine_nmi(s.lat[mid], s.lon[mid], 35.0500, -89.9667) < 0.01
    # the sample is Bulletin.profile at that point, temperatures filled (F-44)
    expect = fuelplan.winds.fill_temperatures(rp.bulletin.profile(s.lat[mid], s.lon[mid]))
    assert s.levels[mid] == expect
    lv = next(x for x in s.levels[mid] if x.altitude_ft == 24000.0)
    assert (lv.direction_deg, lv.speed_kt, lv.temperature_c) == (230.0, 58.0, -22.0)
    # the core's weather at the midpoint node, on the leg's course, is MEM's group by hand
    course = rp.legs[0].true_course
    levels = [x for lvs in s.levels for x in lvs]
    out = [np.zeros(3) for _ in range(4)]
    status, message = API.physical_route_weather(
        np.array(s.distance), np.array([len(x) for x in s.levels], dtype=np.int32),
        np.array([x.altitude_ft for x in levels]), np.array([x.direction_deg for x in levels]),
        np.array([x.speed_kt for x in levels]), np.array([x.temperature_c for x in levels]),
        np.array([0.0, 100.0, 200.0]), np.full(3, 24000.0), np.full(3, course), *out)
    assert status == 0, message
    temp, _, head, cross = out
    assert head[1] == pytest.approx(58.0 * math.cos(math.radians(230.0 - course)), rel=1e-12)
    assert cross[1] == pytest.approx(58.0 * math.sin(math.radians(230.0 - course)), rel=1e-12)
    assert temp[1] == pytest.approx(-22.0, rel=1e-12)
    # MEM's wind differs from both ends' and from what the ends alone would interpolate to
    ends = [next(x for x in s.levels[i] if x.altitude_ft == 24000.0) for i in (0, 4)]
    assert all(abs(e.speed_kt - 58.0) > 3.0 for e in ends)
    assert abs(head[1] - 0.5 * (head[0] + head[2])) > 2.0


def test_a_leg_sample_far_from_every_station_names_the_leg():
    # MEM and BHM are stations; with a 20-nmi radius the samples between them have none.
    text = """
title = "MEM BHM"
aircraft = "king_air_200"
weather = "fbus31_2026-04-15.txt"
landing_weight = 11000.0
max_station_distance = 20.0
[nodes]
altitude = [6000.0, 9000.0]
velocity = [160.0, 200.0]
distance = 3
[[route]]
id = "MEM"
altitude = 341.0
velocity = 160.0
[[route]]
id = "BHM"
altitude = 644.0
velocity = 160.0
"""
    with pytest.raises(FlightInputError, match=r"route leg MEM-BHM at [\d.]+ nmi from MEM \(3[34]\.\d+, -8[789]\.\d+\)"):
        plan_route(parse_route(text, "mem_bhm", base=ROUTE.parent))


# --- FB levels through 12,000 ft MSL as pressure altitudes (F-101) --------------------------------

def _pressure_altitude_by_hand(msl_ft, inhg):
    """The altimeter's relation (F-53): hp = h + T0/L (1 - (P/P0)^(R L/g0)), ICAO constants."""
    t0_l_ft = 288.15 / 0.0065 / 0.3048
    n = 287.05287 * 0.0065 / 9.80665
    return msl_ft + t0_l_ft * (1.0 - (inhg * 3386.389 / 101325.0) ** n)


def test_msl_levels_become_pressure_altitudes_with_the_altimeter_setting():
    # one setting (the departure's): every sample; 30.42 inHg is ~0.5 inHg above standard, so
    # a level of 9,000 ft MSL is some 460 ft lower in pressure altitude.
    rp = plan_route(parse_route(_across_mem_route(dep_extra="altimeter = 30.42"), "a", base=ROUTE.parent))
    for levels in rp.samples.levels:
        alts = [lv.altitude_ft for lv in levels]
        assert alts[-5:] == [18000.0, 24000.0, 30000.0, 34000.0, 39000.0]   # pressure altitudes as printed
        assert alts[:-5] == pytest.approx([_pressure_altitude_by_hand(h, 30.42) for h in (3000, 6000, 9000, 12000)],
                                          abs=1e-6)
    assert _pressure_altitude_by_hand(9000.0, 30.42) == pytest.approx(9000.0 - 460.0, abs=10.0)
    assert any("30.42 inHg" in n and "F-101" in n for n in rp.notes)
    # both ends: linear in route distance; at the midpoint (MEM, 100 of 200 nmi) 30.02 inHg
    rp = plan_route(parse_route(_across_mem_route(dep_extra="altimeter = 30.42", arr_extra="altimeter = 29.62"),
                                "b", base=ROUTE.parent))
    mid = rp.samples.levels[2]
    assert rp.samples.altimeter[2] == pytest.approx(30.02, abs=1e-12)
    lv = next(x for x in mid if x.altitude_ft < 9000.0 and x.altitude_ft > 8000.0)
    assert lv.altitude_ft == pytest.approx(_pressure_altitude_by_hand(9000.0, 30.02), abs=1e-6)
    assert (lv.direction_deg, lv.speed_kt, lv.temperature_c) == (210.0, 23.0, 11.0)   # MEM 9000 "2123+11"


def test_without_an_altimeter_setting_the_plan_says_msl_levels_are_taken_as_pressure_altitudes(planned):
    assert any("taken as pressure altitudes" in n and "F-101" in n for n in planned.notes)
    assert [lv.altitude_ft for lv in planned.samples.levels[0]][:4] == [3000.0, 6000.0, 9000.0, 12000.0]
    assert "taken as pressure altitudes" in report.navlog_report(planned)


# --- the mode planned, carried by the plan's Flight (F-102) ---------------------------------------

def test_the_route_plans_flight_carries_the_physical_mode(planned, capsys):
    from fuelplan.flight import MODES, OPTION_NAMES, plan
    from fuelplan.routeplan import MODE_PHYSICAL, _core_inputs

    assert MODES["physical"] == MODE_PHYSICAL == 3   # fortran/problem.f90 MODE_PHYSICAL = 3
    assert planned.plan.flight.mode == "physical"
    x = _core_inputs(planned.route, planned.samples, planned.fuel.landing_weight)
    assert x["opt"][OPTION_NAMES.index("mode")] == 3.0
    assert export.plan_json(planned.plan)["mode"] == "physical"
    assert export.navlog_json(planned)["mode"] == "physical"
    assert report.navlog_report(planned).splitlines()[0].endswith("(mode physical)")
    # the report-form planners refuse it: its waypoints would be read in the report's units
    with pytest.raises(FlightInputError, match="mode: 'physical'"):
        plan(planned.plan.flight)
    with pytest.raises(FlightInputError, match="mode: 'physical'"):
        fuelplan.section7.plan_restricted_move(planned.plan.flight)
    text = data_path("flights", "appendix_d.toml").read_text().replace('mode = "1982"', 'mode = "physical"')
    assert 'mode = "physical"' in text
    with pytest.raises(FlightInputError, match=r"mode: .*route files.*line \d+"):
        fuelplan.flightfile.parse_flight(text, "f.toml")


def test_csv_and_dataframe_are_the_json_legs(capsys):
    """`plan ROUTE --csv` and `RoutePlan.to_dataframe()` hold the same legs as `--json`, key by
    key and value by value (floats are written in full, so they read back exactly)."""
    import csv
    import io

    from fuelplan.navlog import LEG_KEYS

    assert main(["plan", str(ROUTE), "--json"]) == 0
    legs = json.loads(capsys.readouterr().out)["legs"]
    assert main(["plan", str(ROUTE), "--csv"]) == 0
    rows = list(csv.DictReader(io.StringIO(capsys.readouterr().out)))
    assert len(rows) == len(legs) > 0 and list(rows[0]) == list(LEG_KEYS)
    text_keys = {"from", "to", "phase", "event", "eta"}
    for row, leg in zip(rows, legs):
        assert set(leg) == set(LEG_KEYS)
        for key in LEG_KEYS:
            if key in text_keys:
                assert row[key] == ("" if leg[key] is None else leg[key]), key
            else:
                assert float(row[key]) == leg[key], key
    df = plan_route(load_route(ROUTE)).to_dataframe()
    assert list(df.columns) == list(LEG_KEYS) and len(df) == len(legs)
    for rec, leg in zip(df.to_dict("records"), legs):
        for key in LEG_KEYS:
            assert rec[key] == leg[key] or (rec[key] is None and leg[key] is None), key
    # the totals are the sums of the rows in every form
    js_fuel = math.fsum(leg["fuel_lb"] for leg in legs)
    assert math.fsum(float(r["fuel_lb"]) for r in rows) == js_fuel == math.fsum(df["fuel_lb"])
