"""The dynamic program of Section 4.3 against an independent brute force, and the matrix of
Section 4.2 against the report's own rules."""

import dataclasses
import itertools
import math

import numpy as np
import pytest

import fuelplan
from fuelplan.flight import Flight, Waypoint, Weather, plan

FT_PER_NMI = 6076.1155
KT = FT_PER_NMI / 3600


def _flight(**over):
    weather = (Weather(5000.0, 0.0, 0.0, 41.0), Weather(25000.0, 0.0, 0.0, -30.0))
    args = dict(title="BRUTE FORCE", aircraft="king_air_200", service_ceiling=25000.0,
                departure_altitude=5000.0, departure_velocity=150.0, arrival_altitude=5000.0,
                arrival_velocity=150.0, landing_weight=11000.0,
                altitude_nodes=[5000.0, 15000.0, 25000.0], velocity_nodes=[150.0, 190.0, 230.0],
                distance_nodes=5, waypoints=(Waypoint(0.0, 90.0, 0.0, weather),
                                             Waypoint(240.0, 90.0, 0.0, weather)),
                two_percent=0.0)
    args.update(over)
    return Flight(**args)


def _node(h, temp_line):
    a, b = temp_line
    temp = a + b * h
    hp = (temp - 59.0) / -0.003566
    return fuelplan.density_from_temperature(temp, hp)


def _brute_force(flight):
    """The best path over every sequence of nodes, burning each segment at its end weight
    backward from the landing weight; only the non-smoothness constraints of 2a apply."""
    ac = flight.aircraft
    hs, vs = flight.altitude_nodes, flight.velocity_nodes
    d = [0.0, 60.0, 120.0, 180.0, 240.0]
    temp_line = (41.0 - (-71.0 / 20000.0) * 5000.0, -71.0 / 20000.0)
    inner = list(itertools.product(range(len(hs)), range(len(vs))))
    best = (math.inf, None)
    for middle in itertools.product(inner, repeat=len(d) - 2):
        states = [(flight.departure_altitude, flight.departure_velocity)]
        states += [(hs[i], vs[j]) for i, j in middle]
        states += [(flight.arrival_altitude, flight.arrival_velocity)]
        w = flight.landing_weight
        ok = True
        for k in range(len(d) - 1, 0, -1):
            (h1, v1), (h2, v2) = states[k - 1], states[k]
            dist = (d[k] - d[k - 1]) * FT_PER_NMI
            if (h2 - h1) / dist > flight.climb_gradient:
                ok = False
                break
            t = math.hypot(dist, h2 - h1) / ((v1 + v2) / 2 * KT)
            rho = (_node(h1, temp_line) + _node(h2, temp_line)) / 2
            # 1982 mode: the kinetic-energy term with the 1982 program's constants (F-28).
            b = max(fuelplan.segment_burn(ac, h1, h2, v1, v2, t, w, rho, ke_fps_per_kt=1.68, ke_g=32.17),
                    ac["WFIDLE"] * t)
            phase = "climb" if h2 > h1 else "cruise"
            if b / t > fuelplan.max_fuel_flow(ac, (h1 + h2) / 2, phase):
                ok = False
                break
            w += b
        if ok and w < best[0]:
            best = (w, middle)
    return best


def _unimodal(seq):
    """No decrease followed (after level steps) by an increase."""
    fell = False
    for a, b in zip(seq, seq[1:]):
        if b < a:
            fell = True
        elif b > a and fell:
            return False
    return True


def test_dynamic_program_finds_the_brute_force_optimum():
    flight = _flight()
    w_best, middle = _brute_force(flight)
    hs = [flight.departure_altitude] + [flight.altitude_nodes[i] for i, _ in middle] + [5000.0]
    vs = [flight.departure_velocity] + [flight.velocity_nodes[j] for _, j in middle] + [150.0]
    # The optimum over all paths climbs, cruises and descends, so the smoothness rules of
    # 2a(2, 3) do not exclude it and the dynamic program must find it.
    assert _unimodal(hs) and _unimodal(vs)
    result = plan(flight)
    assert result.distance_nodes.tolist() == [0.0, 60.0, 120.0, 180.0, 240.0]
    assert result.departure_weight == pytest.approx(w_best, rel=1e-12)
    got = [(int(i) - 1, int(j) - 1) for i, j in zip(result.altitude_index[1:-1], result.velocity_index[1:-1])]
    assert got == list(middle)


def test_smoothness_rules_keep_every_plan_unimodal():
    result = plan(_flight(landing_weight=11800.0, two_percent=0.02))
    assert _unimodal(result.density_altitude.tolist())
    assert _unimodal(result.tas.tolist())


def test_two_percent_rule_keeps_constant_moves():
    strict = plan(_flight(two_percent=0.0))
    loose = plan(_flight(two_percent=0.02))
    assert strict.two_percent_kept == 0
    assert loose.two_percent_kept > 0
    # The rule trades optimality for steadiness: it can only cost fuel.
    assert loose.departure_weight >= strict.departure_weight - 1e-9


def test_iop_and_iflag_packing():
    result = plan(_flight())
    # Stages 2..P-1 hold every node; stage 1 only the departure (1,1,1) (step 3).
    oh, ov = np.divmod(result.IOP[..., 1:-1], 100)
    assert oh.min() >= 1 and oh.max() <= 3 and ov.min() >= 1 and ov.max() <= 3
    assert 101 <= result.IOP[0, 0, 0] <= 303
    alt, vel = np.divmod(result.IFLAG[..., 1:-1], 10)
    assert set(np.unique(alt)) <= {0, 1} and set(np.unique(vel)) <= {0, 1}
    # Step 1: every node at P-1 goes to the arrival, flags descending and decelerating.
    assert np.all(result.IOP[..., -2] == 101) and np.all(result.IFLAG[..., -2] == 11)


def test_forward_burn_runs_from_w111_at_start_weights():
    result = plan(_flight())
    w = result.weight
    assert w[0] == result.departure_weight
    np.testing.assert_allclose(w[:-1] - w[1:], result.segment_burn, rtol=0, atol=1e-9)


def test_distance_nodes_inserted_in_the_longest_gap_first():
    # Section 4.2 with the sample's waypoints: 0, 54, 113, 265, 315 and P = 10.
    weather = (Weather(15000.0, 0.0, 0.0, 5.0),)
    wps = tuple(Waypoint(d, 90.0, 0.0, weather) for d in (0.0, 54.0, 113.0, 265.0, 315.0))
    result = plan(_flight(waypoints=wps, distance_nodes=10, altitude_nodes=3, velocity_nodes=3,
                          service_ceiling=25000.0))
    assert result.distance_nodes.tolist() == [0, 27, 54, 83.5, 113, 151, 189, 227, 265, 315]


def test_spread_nodes_formula():
    result = plan(_flight(altitude_nodes=4, velocity_nodes=3))
    np.testing.assert_allclose(result.altitude_nodes, [5000 + i / 3 * 20000 for i in range(4)])
    vne = result.flight.aircraft["VNE"]
    np.testing.assert_allclose(result.velocity_nodes, [150, 150 + (vne - 150) / 2, vne])


def test_mtow_warning():
    result = plan(_flight(landing_weight=12450.0))
    assert result.departure_weight > 12500.0
    assert result.mtow_exceeded


def test_report_mode_ground_speed_is_the_wind_triangle_of_a13():
    # Course 090, a 40 kt wind from the north at every altitude: no headwind at all, and by
    # A-13 the ground speed is sqrt(V^2 - 40^2) (F-12). One segment (P = 2).
    north = (Weather(5000.0, 0.0, 40.0, 41.0), Weather(25000.0, 0.0, 40.0, -30.0))
    wps = (Waypoint(0.0, 90.0, 0.0, north), Waypoint(60.0, 90.0, 0.0, north))
    flight = _flight(waypoints=wps, distance_nodes=2, mode="report",
                     departure_altitude=5000.0, arrival_altitude=5000.0)
    result = plan(flight)
    v = (flight.departure_velocity + flight.arrival_velocity) / 2
    gs = math.sqrt(v**2 - 40.0**2)
    assert result.segment_time[0] == pytest.approx(60.0 * FT_PER_NMI / (gs * KT), rel=1e-12)
    # The 1982 program flew the north component as a headwind here (F-11): 40 kt at node 1,
    # none at the arrival, whose course is the last waypoint's 090.
    old = plan(dataclasses.replace(flight, mode="1982"))
    assert old.segment_time[0] == pytest.approx(60.0 * FT_PER_NMI / ((v - 20.0) * KT), rel=1e-12)
