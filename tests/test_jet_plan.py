"""Issue 11, the jet in the planner: the B767-300ER's plans keep every move within its thrust,
speed and weight limits, each burn is c F_n T recomputed independently in numpy from the
paper's eq. (11)-(16), the fitted turbojet's burns along the same path are Figure A-1's, and
the step 2a(5) threshold is the aircraft's. The King Air and 421C replays are unchanged
(tests/test_replay.py; the thresholds stay 90,000 and 99,999 lb for them)."""

import dataclasses
import json
import math
import subprocess
import sys

import numpy as np
import pytest

from conftest import FIXTURES, read_toml

import fuelplan
from fuelplan.compare_aircraft import compare_aircraft, path_speeds
from fuelplan.errors import FuelplanError
from fuelplan.flight import plan
from fuelplan.flightfile import load_flight

FLIGHT = FIXTURES / "flights" / "b767_1000nmi.toml"
FPS = 6076.1155 / 3600.0          # ft/s per kt, the planner's (F-01); report mode's KE knot too
G = 32.174                         # ft/s^2, report mode's g (F-28)
LBF = 0.45359237 * 9.80665         # N
SLUG_SI = 0.45359237 * 9.80665 / 0.3048 / 0.3048 ** 3   # kg/m^3 per slug/ft^3


def _air(h):
    """The flight's air at density altitude h (ft), independently of the core: Section 3.3's
    line through its two weather points (59 F at 0 ft, -69.7 F at 36,089 ft), step 5's
    pressure altitude and A-14's density (slug/ft^3), A-15 above 36,089 ft as F-03 reads it."""
    temp_f = 59.0 + (-69.7 - 59.0) / 36089.0 * np.asarray(h)
    hp = (temp_f - 59.0) / -0.003566
    rho = np.where(hp <= 36089.0, 1.233 / (459.67 + temp_f) * np.abs(1 - 0.00000687 * hp) ** 5.2563,
                   0.27544 / (459.67 + temp_f) * np.exp((36089.0 - hp) / (53.35 * 389.97)))
    return temp_f, hp, rho


def _b767(c, v_kt, rho_slug, temp_f, w_lb):
    """Eq. (11)-(16) at a mean condition: drag (lbf), maximum thrust (lbf), c (lb/(lbf s)),
    Mach. The pressure is rho R Theta (the ideal gas A-14 is built on)."""
    temp = (temp_f + 459.67) / 1.8
    rho = rho_slug * SLUG_SI
    v = v_kt * 1852.0 / 3600.0
    mach = v / np.sqrt(1.4 * 287.05287 * temp)
    k = (mach - 0.4) ** 2 / np.sqrt(1 - mach ** 2)
    cd = [c[f"CD{i}_I"] + sum(c[f"K{i}_{j}"] * k ** j for j in range(1, 6)) for i in range(3)]
    qs = 0.5 * rho * v ** 2 * c["S_REF"]
    cl = w_lb * LBF / qs
    drag = qs * (cd[0] + cd[1] * cl + cd[2] * cl ** 2) / LBF
    delta = rho * 287.05287 * temp / 101325.0
    theta = temp / 288.15
    tmax = c["T_SL"] * delta * (1 + 0.2 * mach ** 2) ** 3.5 * (1 - 0.49 * np.sqrt(mach)) / theta / LBF
    sfc = c["C_SL"] * np.sqrt(theta) * (1 + 1.2 * mach) * 9.80665
    return drag, tmax, sfc, mach


def _segments(p):
    """Per segment of a plan's path: mean TAS (kt), mean density and temperature, time (s),
    the energy terms per pound and the start weight."""
    d = p.distance_nodes * 6076.1155
    h, v = p.density_altitude, p.tas
    temp_f, hp, rho = _air(h)
    vbar = 0.5 * (v[:-1] + v[1:])
    t = np.sqrt(np.diff(d) ** 2 + np.diff(h) ** 2) / (vbar * FPS)        # calm air: GS = TAS
    vt = vbar * FPS
    energy = ((v[1:] * FPS) ** 2 - (v[:-1] * FPS) ** 2) / (2 * G) / (t * vt) + np.diff(h) / (t * vt)
    return vbar, 0.5 * (rho[:-1] + rho[1:]), 0.5 * (temp_f[:-1] + temp_f[1:]), t, energy, p.weight[:-1], hp


@pytest.fixture(scope="module")
def comparison():
    return compare_aircraft(load_flight(FLIGHT), fuelplan.load_aircraft("b767_300er_mitre"))


def test_b767_plan_is_within_thrust_speed_and_weight_limits(comparison):
    p = comparison.first
    c = read_toml(FIXTURES / "aircraft" / "b767_300er.toml")["constants"]
    vbar, rho, temp, t, energy, w, hp = _segments(p)
    drag, tmax, sfc, _ = _b767(c, vbar, rho, temp, w)
    fn = drag + w * energy
    np.testing.assert_allclose(p.segment_time, t, rtol=1e-12)
    # each burn is c max(F_n, 0) T (F-78: no thrust below idle 0), in numpy
    np.testing.assert_allclose(p.segment_burn, sfc * np.maximum(fn, 0.0) * t, rtol=1e-9)
    assert np.all(fn <= tmax)                                   # 2a(1): within the maximum thrust
    mach, cas = path_speeds(p.pressure_altitude, p.tas)
    temp_f, hp_node, _ = _air(p.density_altitude)
    np.testing.assert_allclose(mach, p.tas * 1852 / 3600 / np.sqrt(1.4 * 287.05287 * (temp_f + 459.67) / 1.8),
                               rtol=1e-9)
    assert np.all(mach <= 0.86 + 1e-12) and np.all(cas <= 360.0 + 1e-9)   # MMO, VMO
    assert np.all(hp_node <= 43100.0)                                      # HMAX
    assert p.departure_weight <= 412000.0 and not p.mtow_exceeded          # MTOW
    assert np.all(np.diff(p.weight) <= 0) and p.weight[-1] > 198440.0                 # above OEW
    # E.1.3 item 11 burns forward from W(1,1,1) at each segment's start weight, the dynamic
    # program backward at its end weight: the forward arrival lands within 1% of the fuel
    assert abs(p.weight[-1] - 300000.0) < 0.01 * (p.departure_weight - 300000.0)
    # a sane profile: climb to a cruise at FL330-FL370 near M 0.76-0.80, then descend
    cruise = p.pressure_altitude[3:17]
    assert np.all((cruise > 32000) & (cruise < 38000)) and 0.74 < np.median(mach) < 0.81


def test_fitted_turbojet_plan_stays_in_its_envelope(comparison):
    mach, cas = path_speeds(comparison.second.pressure_altitude, comparison.second.tas)
    assert np.all(mach <= 0.80 + 1e-12) and np.all(cas <= 360.0 + 1e-9)   # the fitted file's MMO 0.80


def test_fitted_turbojet_along_the_b767_path_is_figure_a1(comparison):
    # B's model along A's path, recomputed in numpy with Figure A-1 (F_n / A + LAM1, the K1/K2
    # polar, A-14's density) from the fitted file's constants.
    c = read_toml(FIXTURES / "aircraft" / "b767_300er_mitre.toml")["constants"]
    a, u = comparison.first, comparison.second_on_first
    assert u.departure_weight == pytest.approx(a.departure_weight)
    vbar, rho, temp, t, energy, _, _ = _segments(a)
    w = u.weight[:-1]
    vt = vbar * FPS
    fn = c["K1"] * rho * c["SW"] * vt ** 2 / 2 + 2 * c["K2"] * w ** 2 / (rho * c["SW"] * vt ** 2) + w * energy
    h1, h2 = a.density_altitude[:-1], a.density_altitude[1:]
    aa = (c["K10"] * np.exp(c["K11"] * vt) + c["K12"] * (h1 ** 2 + h1 * h2 + h2 ** 2) / 3
          + c["K13"] * (h1 + h2) / 2 + c["K14"])
    lam = np.where(fn >= c["K7"], c["K8"] * fn + c["K9"], 0.0)
    burn = np.maximum(t * fn / aa + t * lam, c["WFIDLE"] * t)
    np.testing.assert_allclose(u.segment_burn, burn, rtol=1e-9)
    # and the B767 along its own path is its plan (Section 5 with every node given)
    np.testing.assert_allclose(comparison.fuel(a), a.departure_weight - 300000.0)


def test_the_threshold_of_2a5_is_the_aircrafts():
    # With the report's 90,000 lb (WUNREACH 0) a 300,000 lb landing weight is itself
    # "unreachable": no B767 path survives step 2a(5).
    f = load_flight(FLIGHT)
    consts = dict(f.aircraft.constants, WUNREACH=0.0)
    gaish = dataclasses.replace(f.aircraft, constants=consts)
    with pytest.raises(FuelplanError, match="successor unreachable"):
        plan(dataclasses.replace(f, aircraft=gaish))
    # the King Air keeps 90,000 (its file has no WUNREACH)
    assert fuelplan.load_aircraft("king_air_200")["WUNREACH"] == 0.0
    assert fuelplan.load_aircraft("king_air_200").w_unreachable == 90000.0
    # the B767's fuel to destination is a number at the reachable nodes, not NaN everywhere
    p = plan(f)
    assert p.fuel_to_destination[0, 0, 0] == pytest.approx(p.departure_weight - 300000.0)


def test_a_move_above_the_maximum_thrust_is_forbidden():
    # At FL410 and 240-250 kt TAS (M 0.42) a 380,000 lb B767 needs C_L near 2.8: the drag is
    # about three times the maximum thrust, 20,000 lbf. Every move is cut by the thrust limit.
    f = dataclasses.replace(load_flight(FLIGHT), departure_altitude=41000.0, arrival_altitude=41000.0,
                            departure_velocity=240.0, arrival_velocity=240.0, altitude_nodes=(39000.0, 41000.0),
                            velocity_nodes=(240.0, 250.0), distance_nodes=3, landing_weight=380000.0)
    with pytest.raises(FuelplanError, match="maximum thrust"):
        plan(f)


def test_a_node_beyond_vmo_is_forbidden():
    # At 10,000 ft 440-450 kt TAS is about 380-390 kt CAS, above VMO 360 kt.
    f = dataclasses.replace(load_flight(FLIGHT), departure_altitude=10000.0, arrival_altitude=10000.0,
                            departure_velocity=450.0, arrival_velocity=450.0, altitude_nodes=(10000.0, 12000.0),
                            velocity_nodes=(440.0, 450.0), distance_nodes=3)
    with pytest.raises(FuelplanError, match="speed or altitude envelope"):
        plan(f)


def test_compare_aircraft_cli_and_plan_json_add_mach_and_cas():
    run = subprocess.run([sys.executable, "-m", "fuelplan", "compare-aircraft", str(FLIGHT), "b767_300er_mitre",
                          "--json"], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    doc = json.loads(run.stdout)
    assert doc["a"]["fuel_lb"] > 15000 and doc["b"]["a_fuel_along_lb"] > doc["b"]["fuel_lb"]
    run = subprocess.run([sys.executable, "-m", "fuelplan", "plan", str(FLIGHT), "--json"],
                         capture_output=True, text=True)
    path = json.loads(run.stdout)["path"]
    assert {"mach", "cas_kt"} <= set(path[0])
    # node 1: 290 kt TAS at 10,000 ft: M 0.454, 251 kt CAS (the paper's 250 kt CAS start)
    assert path[0]["mach"] == pytest.approx(0.454, abs=0.001) and path[0]["cas_kt"] == pytest.approx(251.2, abs=0.2)
    assert math.isclose(path[0]["tas"], 290.0)
