"""The energy-state optimum (AIAA 75-1124, fortran/energy_state.f90) and the independent check
on the dynamic program (issue 10, docs/fidelity.md F-80..F-88)."""

import dataclasses
import json
import math

import numpy as np
import pytest

import fuelplan
from fuelplan import energy_state as es
from fuelplan.aircraft import Aircraft
from fuelplan.cli import main
from fuelplan.flightfile import load_flight

from conftest import FIXTURES

CALM = FIXTURES / "flights" / "appendix_d_calm.toml"


@pytest.fixture(scope="module")
def calm():
    return load_flight(CALM)


@pytest.fixture(scope="module")
def optimum(calm):
    return es.solve_flight(calm)


@pytest.fixture(scope="module")
def optimum_capped(calm):
    return es.solve_flight(calm, gradient_cap=0.10)


def _calm_flight(aircraft, altitude, velocity, range_nmi, landing_weight, ceiling):
    wx = [dict(altitude=a, wind_direction=0.0, wind_speed=0.0, temperature=59.0 - 0.003566 * a)
          for a in (5000.0, 15000.0, 25000.0)]
    return fuelplan.Flight(title="CALM", aircraft=aircraft, service_ceiling=ceiling,
                           departure_altitude=altitude, departure_velocity=velocity,
                           arrival_altitude=altitude, arrival_velocity=velocity,
                           landing_weight=landing_weight, altitude_nodes=10, velocity_nodes=10,
                           distance_nodes=10, mode="report",
                           waypoints=(fuelplan.Waypoint(0.0, 90.0, 0.0, wx), fuelplan.Waypoint(range_nmi, 90.0, 0.0, wx)))


def _test_jet(king_air):
    """A turbojet of made-up but plausible constants (no turbojet is printed in CR-3533):
    A-10's A = K13 h + K14 (about 1/TSFC, s), LAM1 never (K7 huge)."""
    c = {k: v for k, v in king_air.constants.items() if k not in ("K15", "K16", "K17")}
    c.update(K7=1e9, K8=0.0, K9=0.0, K10=0.0, K11=0.0, K12=0.0, K13=0.05, K14=4500.0,
             A3_CLIMB=0.0, A4_CLIMB=-1.2e-5, A5_CLIMB=0.6, A3_CRUISE=0.0, A4_CRUISE=-1.0e-5,
             A5_CRUISE=0.5, WFIDLE=0.05, VNE=330.0, VS=100.0)
    return Aircraft(name="test turbojet", engine="turbojet", constants=c)


# --- the reconstruction quoted in issue 10 (King Air, 5,000 ft / 135 kt, 315 nmi, 11,250 lb) ---

def test_reconstruction_fuel_590_lb(optimum):
    # 590.0 lb, cruise on the 33,000 ft ceiling near 225 KTAS, E_max about 35,250 ft
    assert optimum.fuel_lb == pytest.approx(590.0, rel=0.005)
    assert optimum.cruise_altitude_ft == pytest.approx(33000.0, abs=1.0)
    assert optimum.cruise_tas_kt == pytest.approx(225.0, abs=3.0)
    assert optimum.e_max_ft == pytest.approx(35250.0, abs=60.0)
    assert optimum.cruise_nmi > 0.0
    assert optimum.climb_nmi + optimum.cruise_nmi + optimum.descent_nmi == pytest.approx(315.0, abs=1e-6)


def test_reconstruction_fuel_596_8_lb_with_the_10_percent_energy_gradient(optimum_capped):
    assert optimum_capped.fuel_lb == pytest.approx(596.8, rel=0.005)


def test_the_cruise_sits_on_the_ceiling_and_the_flow_row_binds_above_it(optimum, king_air):
    # On the 33,000 ft ceiling the cruise flow is below Table 2-1's cruise row; with the ceiling
    # lifted the optimum climbs to where the row binds (W_F = the maximum cruise flow).
    def limit(h):
        return float(fuelplan.max_fuel_flow(king_air, h, "cruise")) * 3600.0

    assert optimum.summary["cruise_wf_lbh"] < 0.95 * limit(33000.0)
    high = es.solve(king_air, departure_altitude=5000.0, departure_velocity=135.0, arrival_altitude=5000.0,
                    arrival_velocity=135.0, range_nmi=315.0, weight=optimum.weight_lb[1], ceiling=45000.0,
                    nodes=101)
    assert 33000.0 < high.cruise_altitude_ft < 45000.0
    assert high.summary["cruise_wf_lbh"] == pytest.approx(limit(high.cruise_altitude_ft), rel=1e-3)
    assert high.fuel_lb < optimum.fuel_lb


# --- the energy state replayed through the core's own segment burn ---

@pytest.mark.parametrize("cap", [0.0, 0.10])
def test_replay_through_the_segment_burn_agrees_to_half_a_percent(calm, optimum, optimum_capped, cap):
    result = optimum_capped if cap else optimum
    assert es.replay_fuel(result, calm) == pytest.approx(result.fuel_lb, rel=0.005)


@pytest.mark.parametrize("engine", ["piston", "turbojet", "polar_jet"])
@pytest.mark.parametrize("cost_index", [0.0, 300.0])
def test_every_engine_form_replays_to_half_a_percent(king_air, cessna, engine, cost_index):
    if engine == "piston":
        flight = _calm_flight(cessna, 2000.0, 120.0, 250.0, 6500.0, 25000.0)
    elif engine == "turbojet":
        flight = _calm_flight(_test_jet(king_air), 5000.0, 150.0, 400.0, 11250.0, 35000.0)
    else:  # issue 11's B767-300ER (the polar jet of Franco et al.)
        b767 = fuelplan.load_aircraft("b767_300er")
        flight = _calm_flight(b767, 10000.0, 280.0, 800.0, 300000.0, 41000.0)
        cost_index *= 10.0
    result = es.solve_flight(flight, cost_index=cost_index, nodes=51 if engine == "polar_jet" else 101)
    assert es.replay_fuel(result, flight) == pytest.approx(result.fuel_lb, rel=0.005)


# --- the dynamic program against the energy state ---

def test_grid_refinement_converges_towards_the_energy_state(calm, optimum, optimum_capped):
    # Nested grids (every interval halved): the fuel can only fall, and never below the
    # continuous optimum of the same model.
    fuel = []
    for m in (10, 19, 37):
        flight = dataclasses.replace(calm, altitude_nodes=m, velocity_nodes=tuple(np.linspace(135.0, 270.0, m)),
                                     distance_nodes=m)
        fuel.append(fuelplan.plan(flight).departure_weight - calm.landing_weight)
    assert fuel[0] > fuel[1] > fuel[2]
    assert all(f > optimum.fuel_lb for f in fuel)
    gaps = [f - optimum_capped.fuel_lb for f in fuel]
    assert gaps[2] < 0.5 * gaps[0]
    assert 0.0 < gaps[2] < 0.01 * optimum_capped.fuel_lb


# --- cost index and sigma ---

def test_sigma_of_the_papers_example():
    # 13.2 cents/kg and $300/h: CI = C_T/C_F = 300/0.132 kg/h whatever the unit of W_F (F-80);
    # with W_F in tonnes/hr, r = 0.132 * 1000/300 = 0.44 and sigma = 0.44/1.44.
    sigma = 0.44 / 1.44
    assert es.sigma_to_cost_index(sigma) == pytest.approx(300.0 / 0.132 / 0.45359237, rel=1e-12)
    assert es.cost_index_to_sigma(es.sigma_to_cost_index(sigma)) == pytest.approx(sigma, rel=1e-12)
    assert es.sigma_to_cost_index(1.0) == 0.0
    assert math.isinf(es.sigma_to_cost_index(0.0))


def test_sigma_0_is_the_fastest_and_sigma_1_the_most_economical(calm, optimum):
    sweep = {1.0: optimum}
    for sigma in (0.0, 0.8, 0.95):
        sweep[sigma] = es.solve_flight(calm, cost_index=es.sigma_to_cost_index(sigma), nodes=101)
    assert min(sweep.values(), key=lambda r: r.time_min) is sweep[0.0]
    assert min(sweep.values(), key=lambda r: r.fuel_lb) is sweep[1.0]
    # between them, time falls and fuel rises as sigma falls
    order = [sweep[s] for s in (1.0, 0.95, 0.8, 0.0)]
    assert all(a.time_min > b.time_min and a.fuel_lb < b.fuel_lb for a, b in zip(order, order[1:]))


def test_minimum_time_cruises_lower_and_faster(calm, optimum):
    fastest = es.solve_flight(calm, cost_index=math.inf, nodes=101)
    assert fastest.cruise_tas_kt > optimum.cruise_tas_kt
    assert fastest.e_max_ft < optimum.e_max_ft


# --- errors and the command line ---

def test_a_range_too_short_for_the_end_energies_is_an_error(king_air):
    with pytest.raises(fuelplan.InfeasibleFlightError, match="range"):
        es.solve(king_air, departure_altitude=5000.0, departure_velocity=135.0, arrival_altitude=30000.0,
                 arrival_velocity=200.0, range_nmi=5.0, weight=11250.0, ceiling=33000.0, nodes=21)


def test_negative_cost_index_names_the_key(king_air):
    with pytest.raises(fuelplan.FlightInputError, match="cost_index"):
        es.solve(king_air, departure_altitude=5000.0, departure_velocity=135.0, arrival_altitude=5000.0,
                 arrival_velocity=135.0, range_nmi=315.0, weight=11250.0, ceiling=33000.0, cost_index=-1.0)


def test_cli_json_keys_and_the_winds_note(capsys):
    assert main(["energy-state", str(FIXTURES / "flights" / "appendix_d.toml"), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    for key in ("fuel_lb", "time_min", "e_max_ft", "cruise_altitude_ft", "cruise_tas_kt", "climb_nmi",
                "cruise_nmi", "descent_nmi"):
        assert isinstance(out[key], float)
    assert out["winds_ignored"] is True
    assert main(["energy-state", str(FIXTURES / "flights" / "appendix_d.toml")]) == 0
    assert "the flight has winds; the energy state ignores them" in capsys.readouterr().out


def test_cli_bad_sigma_exits_2_naming_it(capsys):
    assert main(["energy-state", str(CALM), "--sigma", "1.5"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "sigma" in err
