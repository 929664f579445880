"""Section 7, the restricted-move technique: the plane's structure, the ridge fit of E.3.2,
the dynamic program against a brute force over every lattice path, and the path's fuel
recomputed segment by segment with the fuel model. Expected numbers come from the report,
from the issue's independent implementation, or from independent computation here."""

import dataclasses
import itertools
import json
import math
import subprocess
import sys

import numpy as np
import pytest

import fuelplan
from fuelplan.errors import AircraftError, FlightInputError, InfeasibleFlightError
from fuelplan.flight import plan
from fuelplan.flightfile import load_flight
from fuelplan.section7 import (ridge_missing, compare_methods, fit_ridge, move_count, plan_restricted_move,
                               read_handbook, ridge_array, RIDGE_NAMES)

from conftest import FIXTURES

FT_PER_NMI = 6076.1155
KT = FT_PER_NMI / 3600
HANDBOOK_FLIGHT = FIXTURES / "flights" / "handbook_300nmi.toml"
APPENDIX_D = FIXTURES / "flights" / "appendix_d.toml"
TABLE = FIXTURES / "handbook" / "king_air_200_300nmi.csv"


@pytest.fixture(scope="module")
def handbook_flight():
    return load_flight(HANDBOOK_FLIGHT)


@pytest.fixture(scope="module")
def appendix_d():
    return load_flight(APPENDIX_D)


# --------------------------------------------------------------------- the plane (Section 7.2)

def _lattice_moves(nk, np_):
    """Moves counted by walking the plane: from each node, +1 in I_k or in I_p."""
    return sum((a < nk) + (b < np_) for a in range(1, nk + 1) for b in range(1, np_ + 1))


def test_the_10x10_plane_has_the_reports_180_moves(handbook_flight):
    assert move_count(10, 10) == 180 == _lattice_moves(10, 10)
    result = plan_restricted_move(handbook_flight)
    assert result.moves == 180
    # Calm air and no constraints: every move is a fuel-burn calculation (Section 7.3: "a
    # maximum of 180 fuel burn calculations").
    assert result.burn_evaluations == 180
    assert result.W.shape == (10, 10) and len(result.distance_nodes) == 19


def test_node_counts_on_the_diagonals_as_the_report_gives_them(handbook_flight):
    # Section 7.2: I_p runs from max(1, I_d - 9) to min(10, I_d); 6 nodes at I_d = 6; Section
    # 7.3: three points at I_d = 17, two at I_d = 18, one arrival at I_d = 19. The core gives
    # every node but the arrival one of the two moves towards the arrival (MOVE: 1 the I_k
    # move, 2 the I_p move), and never a move out of the plane: no I_k move from I_k = 10, no
    # I_p move from I_p = 10.
    result = plan_restricted_move(handbook_flight)
    k, p = np.meshgrid(np.arange(1, 11), np.arange(1, 11), indexing="ij")
    planned = (result.MOVE > 0) | ((k == 10) & (p == 10))
    assert result.MOVE[9, 9] == 0
    counts = [int(np.sum(planned & (k + p - 1 == i_d))) for i_d in range(1, 20)]
    assert counts[6 - 1] == 6 and counts[17 - 1] == 3 and counts[18 - 1] == 2 and counts[19 - 1] == 1
    assert sum(counts) == 100
    assert np.all(result.MOVE[9, :9] == 2) and np.all(result.MOVE[:9, 9] == 1)
    assert np.all(np.isfinite(result.node_weight))


@pytest.mark.parametrize("plane", [(2, 2), (3, 3), (4, 4), (6, 6), (13, 13), (3, 5), (7, 2)])
def test_move_count_general_formula(handbook_flight, plane):
    nk, np_ = plane
    expected = _lattice_moves(nk, np_)
    if nk == np_:
        assert expected == 2 * nk * (nk - 1)
    assert move_count(nk, np_) == expected
    result = plan_restricted_move(handbook_flight, plane)
    assert result.moves == expected
    assert result.burn_evaluations == expected
    assert len(result.distance_nodes) == nk + np_ - 1


def test_diagonals_are_evenly_spaced_from_departure_to_arrival(handbook_flight):
    result = plan_restricted_move(handbook_flight)
    np.testing.assert_allclose(result.distance_nodes, np.arange(19) * 300.0 / 18, rtol=0, atol=1e-12)
    # Every path goes from the departure corner to the arrival corner one index at a time.
    assert (result.k_index[0], result.p_index[0]) == (1, 1)
    assert (result.k_index[-1], result.p_index[-1]) == (10, 10)
    steps = np.diff(result.k_index) + np.diff(result.p_index)
    assert np.all(steps == 1) and np.all(np.diff(result.k_index) >= 0) and np.all(np.diff(result.p_index) >= 0)


# ------------------------------------------------------------------------ the fit (E.3.2)

def _ridge(x, a, b, c, xe):
    return 1.0 - np.exp(-a * x) - np.exp(-b * np.abs(x - xe) ** c)


def test_fitted_ridge_follows_the_climb_and_the_descent():
    # S7-03: the printed C5 = 0.6975 gives E.3.1's 22,000 ft at I_d = 1.42, the printed C6, C7
    # miss the descent (1,675 ft where E.3.1 has 10,000 ft at I_d = 17.49). The core's fit
    # of the table keeps the climb's C5 and follows both points within the largest residual
    # docs/section7.md reports (2,458.8 ft), the descent well inside it.
    fit = fit_ridge(TABLE)
    climb = int(np.argmin(np.abs(fit.i_d - 1.42)))
    descent = int(np.argmin(np.abs(fit.i_d - 17.49)))
    assert fit.altitude[climb] == 22000 and fit.altitude[descent] == 10000
    assert fit.constants["C5"] == pytest.approx(0.6975, abs=0.001)
    assert abs(fit.altitude_fit[climb] - 22000) < 2458.8
    assert abs(fit.altitude_fit[descent] - 10000) < 2458.8
    assert abs(fit.altitude_fit[descent] - 10000) < abs(1675 - 10000) / 4


def test_cross_section_constant_puts_the_edges_at_1000_ft():
    fit = fit_ridge(TABLE)
    # ln(35000/1000)/4.5^2 = 0.17557; E.3.2 prints 0.1755.
    assert fit.constants["C2"] == pytest.approx(math.log(35.0) / 4.5 ** 2, rel=1e-12)
    assert fit.constants["C2"] == pytest.approx(0.1755, abs=1e-4)
    assert fit.constants["C3"] == 5.5 and fit.constants["C4"] == 19.0


def test_i_d_is_kt_times_distance_as_printed():
    fit = fit_ridge(TABLE)
    printed = read_handbook(TABLE)["i_d"]
    # K_t = 19/300 = 0.0633...; the printed column is 0.0633 d_g (19.00 for 18.99 at 300 nmi).
    np.testing.assert_allclose(fit.i_d, printed, atol=0.011)


def test_fit_agrees_with_the_independent_implementation():
    # The issue: "a least-squares fit of C5, C6, C7 to the E.3.1 table gives about 0.697,
    # 0.168, 1.24 (rms about 1,650 ft)".
    fit = fit_ridge(TABLE)
    assert fit.constants["C5"] == pytest.approx(0.697, abs=0.001)
    assert fit.constants["C6"] == pytest.approx(0.168, abs=0.001)
    assert fit.constants["C7"] == pytest.approx(1.24, abs=0.01)
    assert fit.altitude_rms == pytest.approx(1650, abs=10)


def test_fit_is_the_least_squares_minimum():
    optimize = pytest.importorskip("scipy.optimize")
    cols = read_handbook(TABLE)
    x = 19.0 / 300.0 * cols["distance_nmi"]
    h, v = cols["altitude_ft"], cols["velocity_kt"]
    fit = fit_ridge(TABLE)
    best_h = best_v = math.inf
    for p0 in itertools.product([0.2, 0.7, 2.0], [0.005, 0.05, 0.5], [0.7, 1.5, 3.0]):
        r = optimize.least_squares(lambda p: 35000 * _ridge(x, *p, 19) - h, p0,
                                   bounds=([1e-6] * 3, [50, 50, 10]), xtol=1e-14, ftol=1e-14)
        best_h = min(best_h, 2 * r.cost)
        r = optimize.least_squares(lambda p: p[3] + (230 - p[3]) * _ridge(x, *p[:3], 19) - v, [*p0, 110],
                                   bounds=([1e-6] * 3 + [0], [50, 50, 10, 229]), xtol=1e-14, ftol=1e-14)
        best_v = min(best_v, 2 * r.cost)
    assert np.sum(fit.altitude_residual ** 2) <= best_h * (1 + 1e-9)
    assert np.sum(fit.velocity_residual ** 2) <= best_v * (1 + 1e-9)


def test_stored_ridge_constants_are_the_fit(king_air):
    fit = fit_ridge(TABLE)
    for name, value in fit.constants.items():
        # stored to 8 digits; the fit itself converges to about 1e-7 relative (the minimum is flat)
        assert king_air.ridge[name] == pytest.approx(value, rel=1e-6, abs=1e-12), name


def test_stored_ridge_reproduces_e31_within_the_reported_residuals(king_air):
    # docs/section7.md and the aircraft file report: altitude rms 1652.6 ft, largest 2458.8 ft;
    # velocity rms 5.96 kt, largest 11.93 kt. The ridge is evaluated here from its formula.
    c = king_air.ridge
    cols = read_handbook(TABLE)
    x = c["C4"] / c["TRIP_DISTANCE"] * cols["distance_nmi"]
    h = c["C1"] * np.exp(-c["C2"] * (c["C3"] - c["C3"]) ** 2) * _ridge(x, c["C5"], c["C6"], c["C7"], c["C4"])
    v = c["VB"] + (c["C10"] - c["VB"]) * _ridge(x, c["C14"], c["C15"], c["C16"], c["C13"])
    dh, dv = h - cols["altitude_ft"], v - cols["velocity_kt"]
    assert math.sqrt(np.mean(dh ** 2)) <= 1652.7 and np.max(np.abs(dh)) <= 2458.9
    assert math.sqrt(np.mean(dv ** 2)) <= 5.97 and np.max(np.abs(dv)) <= 11.94


# ---------------------------------------------------- brute force and segment-by-segment fuel

def _isa_density(h):
    temp = 59.0 - 0.003566 * h
    hp = (temp - 59.0) / -0.003566
    return fuelplan.density_from_temperature(temp, hp)


def _burn(ac, h1, v1, h2, v2, dist_nmi, w, rho1, rho2, hw1=0.0, hw2=0.0, mode="report"):
    dist = dist_nmi * FT_PER_NMI
    gs = (v1 + v2) / 2 - (hw1 + hw2) / 2
    t = math.hypot(dist, h2 - h1) / (gs * KT)
    # 1982 mode: the kinetic-energy term with the 1982 program's constants (fidelity F-28).
    ke = dict(ke_fps_per_kt=1.68, ke_g=32.17) if mode == "1982" else {}
    b = fuelplan.segment_burn(ac, h1, h2, v1, v2, t, w, (rho1 + rho2) / 2, **ke)
    return max(b, ac["WFIDLE"] * t), t


def _lattice_paths(nk, np_):
    """Every monotone path from (1,1) to (nk,np), as the list of its nodes."""
    for ups in itertools.combinations(range(nk + np_ - 2), np_ - 1):
        a, b, nodes = 1, 1, [(1, 1)]
        for s in range(nk + np_ - 2):
            if s in ups:
                b += 1
            else:
                a += 1
            nodes.append((a, b))
        yield nodes


@pytest.mark.parametrize("plane", [(4, 4), (3, 5), (5, 5)])
def test_dynamic_program_finds_the_brute_force_optimum(handbook_flight, plane):
    nk, np_ = plane
    paths = list(_lattice_paths(nk, np_))
    assert len(paths) == math.comb(nk + np_ - 2, nk - 1)  # C(6,3) = 20 for 4 x 4
    result = plan_restricted_move(handbook_flight, plane)
    H, V, d = result.node_altitude, result.node_velocity, result.distance_nodes
    ac = handbook_flight.aircraft
    weights = {}
    for nodes in paths:
        w = handbook_flight.landing_weight
        for k in range(len(nodes) - 1, 0, -1):  # backward, each segment at its end weight
            (a1, b1), (a2, b2) = nodes[k - 1], nodes[k]
            h1, v1, h2, v2 = H[a1 - 1, b1 - 1], V[a1 - 1, b1 - 1], H[a2 - 1, b2 - 1], V[a2 - 1, b2 - 1]
            b, _ = _burn(ac, h1, v1, h2, v2, d[k] - d[k - 1], w, _isa_density(h1), _isa_density(h2))
            w += b
        weights[tuple(nodes)] = w
    best = min(weights.values())
    assert result.departure_weight == pytest.approx(best, rel=1e-12)
    # The DP's path is an optimal one. Ties are exact: with C3 = C12 in the middle of the
    # plane, (a, b) and (b, a) on the middle diagonal have the same altitude and speed.
    got = tuple(zip(result.k_index.tolist(), result.p_index.tolist()))
    assert weights[got] == pytest.approx(best, rel=1e-12)


def test_ridge_nodes_follow_the_formula(handbook_flight, king_air):
    # The node altitudes and velocities, from the stored constants scaled to the trip (300 nmi,
    # the reference: no scaling) on the 10 x 10 plane, evaluated here from the formula.
    result = plan_restricted_move(handbook_flight)
    c = king_air.ridge
    for a in range(1, 11):
        for b in range(1, 11):
            if (a, b) in ((1, 1), (10, 10)):
                continue
            x = 19.0 / 300.0 * result.distance_nodes[a + b - 2]
            h = 35000.0 * math.exp(-c["C2"] * (b - 5.5) ** 2) * _ridge(x, c["C5"], c["C6"], c["C7"], 19.0)
            v = c["VB"] + (230.0 - c["VB"]) * math.exp(-c["C11"] * (a - 5.5) ** 2) * _ridge(
                x, c["C14"], c["C15"], c["C16"], 19.0)
            assert result.node_altitude[a - 1, b - 1] == pytest.approx(h, rel=1e-12, abs=1e-9)
            assert result.node_velocity[a - 1, b - 1] == pytest.approx(v, rel=1e-12)
    # The corners are the flight's departure and arrival.
    assert (result.node_altitude[0, 0], result.node_velocity[0, 0]) == (1000.0, 125.0)
    assert (result.node_altitude[-1, -1], result.node_velocity[-1, -1]) == (1000.0, 119.0)


def test_path_fuel_recomputed_segment_by_segment_calm(handbook_flight):
    result = plan_restricted_move(handbook_flight)
    h, v, d = result.density_altitude, result.tas, result.distance_nodes
    ac = handbook_flight.aircraft
    w = handbook_flight.landing_weight
    for k in range(len(d) - 1, 0, -1):
        b, _ = _burn(ac, h[k - 1], v[k - 1], h[k], v[k], d[k] - d[k - 1], w, _isa_density(h[k - 1]), _isa_density(h[k]))
        w += b
    assert w - handbook_flight.landing_weight == pytest.approx(result.fuel, rel=1e-12)
    # Forward from W(1,1), each segment at its start weight (E.1.3 item 11).
    w, time = result.departure_weight, 0.0
    for k in range(1, len(d)):
        b, t = _burn(ac, h[k - 1], v[k - 1], h[k], v[k], d[k] - d[k - 1], w, _isa_density(h[k - 1]), _isa_density(h[k]))
        assert result.segment_burn[k - 1] == pytest.approx(b, rel=1e-12)
        w -= b
        time += t
    assert result.time == pytest.approx(time, rel=1e-12)


def _waypoint_lines(wp):
    """Section 3.3 in Python: least-squares lines in density altitude of the north and east
    wind components (wind direction made magnetic by adding the variation) and temperature."""
    alt = np.array([x.altitude for x in wp.weather])
    dirm = np.radians(np.array([x.wind_direction for x in wp.weather]) + wp.variation)
    speed = np.array([x.wind_speed for x in wp.weather])
    temp = np.array([x.temperature for x in wp.weather])
    out = []
    for y in (speed * np.cos(dirm), speed * np.sin(dirm), temp):
        b, a = np.polyfit(alt, y, 1)
        out += [a, b]
    return np.array(out)


def test_path_fuel_recomputed_with_the_weather_of_appendix_d(appendix_d):
    # The windy Appendix D flight in 1982 mode (FIDELITY F-11: the headwind on course 0 at every
    # node but the arrival, which takes the last waypoint's heading), weather carried to the
    # diagonals' distances linearly between waypoints, all computed here.
    result = plan_restricted_move(appendix_d)
    wps = appendix_d.waypoints
    wd = [wp.distance for wp in wps]
    lines = [_waypoint_lines(wp) for wp in wps]
    d, h, v = result.distance_nodes, result.density_altitude, result.tas
    q = len(d)

    def coef(x):
        i = max(j for j in range(len(wd)) if wd[j] <= x + 1e-9)
        if i == len(wd) - 1:
            return lines[i]
        f = (x - wd[i]) / (wd[i + 1] - wd[i])
        return lines[i] + f * (lines[i + 1] - lines[i])

    def node(k):
        c = coef(d[k])
        course = math.radians(wps[-1].heading if k == q - 1 else 0.0)
        temp = c[4] + c[5] * h[k]
        hp = (temp - 59.0) / -0.003566
        hw = (c[0] * math.cos(course) + c[2] * math.sin(course)) + (c[1] * math.cos(course) + c[3] * math.sin(course)) * h[k]
        return fuelplan.density_from_temperature(temp, hp), hw, hp

    ac = appendix_d.aircraft
    w = appendix_d.landing_weight
    for k in range(q - 1, 0, -1):
        (r1, hw1, _), (r2, hw2, _) = node(k - 1), node(k)
        b, _ = _burn(ac, h[k - 1], v[k - 1], h[k], v[k], d[k] - d[k - 1], w, r1, r2, hw1, hw2,
                     mode=appendix_d.mode)
        w += b
    assert w - appendix_d.landing_weight == pytest.approx(result.fuel, rel=1e-11)
    np.testing.assert_allclose(result.pressure_altitude, [node(k)[2] for k in range(q)], rtol=1e-11)
    # Same weather as Section 4: the Section 4 plan's departure burn is not changed by this.
    assert result.burn_evaluations == 180


# ------------------------------------------------------------------- constraints and results

def test_smoothness_makes_the_300nmi_trip_infeasible(handbook_flight):
    # The issue's independent finding: no feasible path once Section 4's rules apply. Here the
    # nodes next to the arrival corner lie below its 1,000 ft, so every path must climb after
    # descending, which 2a(2) forbids.
    result = plan_restricted_move(handbook_flight)
    assert result.node_altitude[-1, -2] < 1000.0 and result.node_altitude[-2, -1] < 1000.0
    with pytest.raises(InfeasibleFlightError, match="restricted-move"):
        plan_restricted_move(handbook_flight, constrained=True)


def test_constraints_hold_on_a_feasible_plane(handbook_flight):
    free = plan_restricted_move(handbook_flight, (4, 4))
    cons = plan_restricted_move(handbook_flight, (4, 4), constrained=True)
    assert cons.fuel >= free.fuel - 1e-9
    assert cons.burn_evaluations <= cons.moves
    h = cons.density_altitude
    fell = False
    for a, b in zip(h, h[1:]):  # unimodal: no climb after a descent
        assert not (b > a and fell)
        fell = fell or b < a
    ac = handbook_flight.aircraft
    for k in range(len(h) - 1):
        phase = "climb" if h[k + 1] > h[k] else "cruise"
        flow = cons.segment_burn[k] / cons.segment_time[k]
        assert flow <= fuelplan.max_fuel_flow(ac, (h[k] + h[k + 1]) / 2, phase) * (1 + 1e-9)


def test_restricted_move_costs_fuel_against_section4(handbook_flight, appendix_d):
    # The independent implementation: 26 to 29% above the Section 4 optimum on both
    # flights; the readings differ (docs/section7.md), so only the band is asserted.
    for flight in (handbook_flight, appendix_d):
        s4 = plan(flight)
        rm = plan_restricted_move(flight)
        loss = rm.fuel / (s4.departure_weight - s4.arrival_weight) - 1.0
        assert 0.15 < loss < 0.40


def test_handbook_profile_within_2_percent_of_section4(handbook_flight):
    # The issue: "the handbook's own profile flown through the fuel model is within 2% of the
    # Section 4 optimum".
    cmp = compare_methods(handbook_flight, profile=TABLE)
    s4 = cmp.row("Section 4")
    hb = cmp.row("handbook profile")
    assert abs(hb.forward / s4.forward - 1.0) < 0.02
    assert cmp.row("restricted move, Section 4.3 constraints").fuel is None
    assert cmp.row("restricted move, no constraints").evaluations == 180


def test_section4_planner_is_unchanged_by_the_new_method(sample_plan, appendix_d):
    # The golden path of Table D-1 is still what plan() returns.
    assert sample_plan.iop_path.tolist() == [604, 904, 1005, 1005, 1005, 1005, 1005, 710, 101]
    assert plan(appendix_d).departure_weight == sample_plan.departure_weight


# ----------------------------------------------------------------------------- errors, CLI

def test_aircraft_without_ridge_constants(appendix_d):
    flight = dataclasses.replace(appendix_d, aircraft=fuelplan.load_aircraft("cessna_421c"),
                                 service_ceiling=30000.0, landing_weight=6500.0, velocity_nodes=10)
    with pytest.raises(AircraftError, match="ridge"):
        plan_restricted_move(flight)


def test_bad_plane_and_bad_ridge(appendix_d, king_air):
    with pytest.raises(FlightInputError):
        plan_restricted_move(appendix_d, (1, 5))
    rc = ridge_array(king_air).copy()
    rc[RIDGE_NAMES.index("C7")] = -1.0
    with pytest.raises(FlightInputError, match="constant 7"):
        plan_restricted_move(appendix_d, ridge=rc)


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "fuelplan", *args], capture_output=True, text=True,
                          check=True).stdout


def test_cli_plan_method_and_compare(handbook_flight):
    out = json.loads(_cli("plan", str(HANDBOOK_FLIGHT), "--method", "restricted-move", "--json"))
    assert out["moves"] == 180 and out["burn_evaluations"] == 180
    assert out["fuel"] == pytest.approx(plan_restricted_move(handbook_flight).fuel, rel=1e-12)
    assert "RESTRICTED" not in _cli("plan", str(HANDBOOK_FLIGHT))  # Section 4 stays the default
    text = _cli("compare-methods", str(APPENDIX_D))
    assert "restricted move, no constraints" in text and "infeasible" in text
    assert "C5 = 0.6976" in _cli("fit-ridge", "--toml")


def test_section7_commands_without_ridge_constants_run_section4_and_name_what_is_missing(tmp_path):
    # Issue 17: "Any Section 7 command on an aircraft without ridge constants still runs what it
    # can and says what it lacks". The Cessna 421C file has no [ridge] table.
    text = HANDBOOK_FLIGHT.read_text().replace('aircraft = "king_air_200"', 'aircraft = "cessna_421c"')
    # a landing weight the Cessna can have (its MTOW is 7,450 lb; issue 15 refuses more)
    text = text.replace("landing_weight = 11250.0", "landing_weight = 6500.0")
    assert 'aircraft = "cessna_421c"' in text and "landing_weight = 6500.0" in text
    path = tmp_path / "c421_300nmi.toml"
    path.write_text(text)
    flight = load_flight(path)
    s4 = plan(flight)
    cmp = compare_methods(flight)
    assert [r.name for r in cmp.rows] == ["Section 4"]  # (P = 19 already is the plane's diagonals)
    assert cmp.rows[0].fuel == s4.departure_weight - s4.arrival_weight
    assert "[ridge]" in cmp.missing and "fuelplan fit-ridge" in cmp.missing
    run = subprocess.run([sys.executable, "-m", "fuelplan", "compare-methods", str(path)],
                         capture_output=True, text=True)
    assert run.returncode == 2  # README: Section 4 printed, Section 7 not run, exit status 2
    lines = run.stdout.splitlines()
    assert any(line.startswith("Section 4 ") and f"{s4.departure_weight - s4.arrival_weight:.2f}" in line
               for line in lines)
    missing = [line for line in lines if "not run" in line]
    assert len(missing) == 1 and "Cessna 421C" in missing[0] and "fit-ridge" in missing[0]
    assert "restricted move," not in run.stdout
    run = subprocess.run([sys.executable, "-m", "fuelplan", "compare-methods", str(path), "--json"],
                         capture_output=True, text=True)
    doc = json.loads(run.stdout)
    assert run.returncode == 2 and [r["name"] for r in doc["rows"]] == ["Section 4"]
    assert "fit-ridge" in doc["section7_missing"] and "[ridge]" in run.stderr
    run = subprocess.run([sys.executable, "-m", "fuelplan", "plan", str(path), "--method", "restricted-move",
                          "--json"], capture_output=True, text=True)
    doc = json.loads(run.stdout)
    assert run.returncode == 2 and "fit-ridge" in doc["section7_missing"]
    assert doc["departure_weight"] == pytest.approx(s4.departure_weight, rel=1e-12)
    # the King Air has its [ridge] table
    assert ridge_missing(fuelplan.load_aircraft("king_air_200")) is None
