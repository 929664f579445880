"""Adaptive aircraft constants (issue 13, CR-3533 Section 6): the fuel-flow factor scales the
core's burn exactly, and a least-squares fit over logged legs recovers a known bias."""

import dataclasses
import json
import math

import numpy as np
import pytest

import fuelplan
from fuelplan import Update, logbook
from fuelplan.adapt import MIN_LEGS, corrected_aircraft, fit_fuel_factor, scaled_constants
from fuelplan.cli import main
from fuelplan.flightfile import load_flight

from conftest import FIXTURES

FLIGHTS = [FIXTURES / "flights" / f"{n}.toml" for n in ("appendix_d", "handbook_300nmi", "appendix_d_as_printed")]


def _turbojet():
    """A made-up turbojet (no turbojet is in the report's tables): King Air 200 airframe
    constants with K7..K14 of plausible size, only to exercise the turbojet form."""
    base = fuelplan.load_aircraft("king_air_200")
    c = {k: v for k, v in base.constants.items() if k not in ("K15", "K16", "K17")}
    c.update(K7=500.0, K8=1.0e-4, K9=0.02, K10=2.0e4, K11=-1.0e-3, K12=1.0e-6, K13=-0.05, K14=1.0e3)
    return fuelplan.Aircraft(name="test turbojet", engine="turbojet", constants=c)


def _inputs(seed, n=400):
    rng = np.random.default_rng(seed)
    h1 = rng.uniform(0, 30000, n)
    h2 = np.clip(h1 + rng.uniform(-8000, 8000, n), 0, 33000)
    v1 = rng.uniform(120, 280, n)
    v2 = np.clip(v1 + rng.uniform(-30, 30, n), 100, 289)
    t = rng.uniform(60, 1200, n)
    w = rng.uniform(8000, 12500, n)
    rho = fuelplan.isa_density(0.5 * (h1 + h2))
    return h1, h2, v1, v2, t, w, rho


@pytest.mark.parametrize("factor", [1.04, 0.93])
@pytest.mark.parametrize("aircraft", ["king_air_200", "cessna_421c", "turbojet"])
def test_scaled_constants_scale_the_core_burn_by_exactly_the_factor(aircraft, factor):
    """FIDELITY F-64: B is linear in K15, K16 (turboprop), K16..K20 (piston), K8, K9 and 1/A
    (turbojet), so the core's burn at any input, climbs and descents and speed changes
    included, is exactly f times the uncorrected one (to rounding)."""
    ac = _turbojet() if aircraft == "turbojet" else fuelplan.load_aircraft(aircraft)
    fixed = corrected_aircraft(ac, factor)
    args = _inputs(7)
    base = fuelplan.segment_burn(ac, *args)
    assert np.all(np.isfinite(base)) and np.ptp(base) > 0
    np.testing.assert_allclose(fuelplan.segment_burn(fixed, *args), factor * base, rtol=1e-12, atol=0)
    # and both limits of Table 2-1, so that every move stays allowed or forbidden as before
    h = np.linspace(0, 35000, 8)
    for phase in ("takeoff", "climb", "cruise"):
        np.testing.assert_allclose(fuelplan.max_fuel_flow(fixed, h, phase),
                                   factor * fuelplan.max_fuel_flow(ac, h, phase), rtol=1e-14)
    assert fuelplan.idle_fuel_flow(fixed) == pytest.approx(factor * fuelplan.idle_fuel_flow(ac), rel=1e-15)


def test_the_turboprop_scales_k15_and_k16_only_among_its_k_constants():
    ac = fuelplan.load_aircraft("king_air_200")
    c = scaled_constants(ac, 1.04)
    changed = sorted(k for k in c if c[k] != ac.constants[k])
    assert changed == sorted(["K15", "K16", "WFIDLE", "A3_TAKEOFF", "A4_TAKEOFF", "A5_TAKEOFF"]
                             + [k for k in ac.constants if k[0] == "A" and k[1].isdigit()
                                and not k.endswith("TAKEOFF") and ac.constants[k] != 0.0])
    assert c["K15"] == 1.04 * 0.0000002692 and c["K16"] == 1.04 * 0.080443  # Table B-1's values
    assert c["K17"] == ac.constants["K17"] and c["K1"] == ac.constants["K1"]


def test_a_bad_factor_is_refused():
    with pytest.raises(fuelplan.FlightInputError, match="fuel_factor"):
        corrected_aircraft(fuelplan.load_aircraft("king_air_200"), -1.0)


def test_least_squares_through_the_origin_by_hand():
    # p = (1, 2), a = (1, 3): f = (1 + 6)/(1 + 4) = 1.4; residuals -0.4, 0.2;
    # s^2 = 0.2/1; se = sqrt(0.2/5) = 0.2
    c = fit_fuel_factor([1.0, 2.0, 0.0], [1.0, 3.0, 9.0])
    assert (c.fuel_factor, c.n_legs) == (pytest.approx(1.4), 2)
    assert c.std_error == pytest.approx(0.2)
    assert math.isnan(fit_fuel_factor([5.0], [5.0]).fuel_factor)


def _fly_biased(flight, plan, bias):
    """The legs as flown by an aircraft burning ``bias`` times the fuel: the plan's path from
    its departure weight, through the core with the biased constants (Section 5 updates fix
    each node's altitude and speed; the weights are the biased aircraft's own)."""
    biased = dataclasses.replace(flight, aircraft=corrected_aircraft(flight.aircraft, bias))
    ups = [Update(node=k + 1, altitude=float(plan.density_altitude[k]), velocity=float(plan.tas[k]))
           for k in range(1, len(plan.tas))]
    flown = fuelplan.plan(biased, updates=ups, departure_weight=plan.departure_weight).updated
    np.testing.assert_array_equal(flown.density_altitude, plan.density_altitude)
    return flown.segment_burn, plan.segment_time


def _log_synthetic(db, tail, bias, noise, seed, capsys, flights=FLIGHTS):
    rng = np.random.default_rng(seed)
    expected_se_terms = []
    for path in flights:
        assert main(["log", "--db", str(db), "add", str(path), "--tail", tail, "--json"]) == 0
        fid = json.loads(capsys.readouterr().out)["flight_id"]
        flight = load_flight(path)
        plan = fuelplan.plan(flight)
        burn, time = _fly_biased(flight, plan, bias)
        burn = burn * (1.0 + noise * rng.standard_normal(burn.size))
        expected_se_terms.append(plan.segment_burn)
        rows = ["distance_nmi,time_min,fuel_used_lb"]
        fuel = np.concatenate([[0.0], np.cumsum(burn)])
        minutes = np.concatenate([[0.0], np.cumsum(time)]) / 60.0
        rows += [f"{float(d)!r},{float(t)!r},{float(f)!r}" for d, t, f in zip(plan.distance_nodes, minutes, fuel)]
        csv = db.parent / f"{fid}.csv"
        csv.write_text("\n".join(rows) + "\n")
        assert main(["log", "--db", str(db), "actual", str(fid), str(csv)]) == 0
        capsys.readouterr()
    return np.concatenate(expected_se_terms)


def test_adapt_recovers_a_four_percent_bias_within_its_standard_error(tmp_path, capsys):
    db = tmp_path / "log.sqlite"
    p = _log_synthetic(db, "N200KA", bias=1.04, noise=0.02, seed=13, capsys=capsys)
    assert main(["adapt", "--db", str(db), "--tail", "n200ka", "--json"]) == 0
    fit = json.loads(capsys.readouterr().out)
    assert fit["n_legs"] == 9 + 18 + 9  # the three plans' segments
    assert abs(fit["fuel_factor"] - 1.04) < 2.0 * fit["std_error"]
    # the standard error is what 2% multiplicative noise gives a line through the origin,
    # 0.02 f sqrt(sum p^4) / sum p^2, within the scatter of its own estimate (chi, 36 legs)
    expected = 0.02 * 1.04 * math.sqrt(np.sum(p ** 4)) / np.sum(p ** 2)
    assert 0.7 * expected < fit["std_error"] < 1.3 * expected
    hist = logbook.corrections(logbook.connect(db), "N200KA")
    assert [(h["fuel_factor"], h["n_legs"], h["flights"]) for h in hist] == [(fit["fuel_factor"], 36, [1, 2, 3])]
    # a second fit adds to the history; the same legs give the same factor
    assert main(["adapt", "--db", str(db), "--tail", "N200KA", "--json"]) == 0
    again = json.loads(capsys.readouterr().out)
    assert [h["fuel_factor"] for h in again["history"]] == [fit["fuel_factor"]] * 2


def test_adapt_without_noise_is_the_bias_up_to_the_lighter_weights(tmp_path, capsys):
    """Noise-free, the fit is 1.04 but for the weights: the biased aircraft burns up to 4% of
    ~620 lb more, so it is at most 25 lb (0.22%) lighter than the plan along the path, and its
    burn, at most quadratic in W (Figure 2-1), at most 0.45% lower: |f - 1.04| < 0.005."""
    db = tmp_path / "log.sqlite"
    _log_synthetic(db, "N1", bias=1.04, noise=0.0, seed=0, capsys=capsys)
    assert main(["adapt", "--db", str(db), "--tail", "N1", "--json"]) == 0
    fit = json.loads(capsys.readouterr().out)
    assert fit["fuel_factor"] == pytest.approx(1.04, abs=0.005)
    assert fit["fuel_factor"] < 1.04  # lighter, never heavier


def test_plans_with_the_tail_apply_the_correction_and_say_so(tmp_path, capsys):
    db = tmp_path / "log.sqlite"
    _log_synthetic(db, "N200KA", bias=1.04, noise=0.02, seed=13, capsys=capsys)
    sample = str(FLIGHTS[0])
    # no adapt run yet: nothing applied
    assert main(["plan", sample, "--tail", "N200KA", "--db", str(db)]) == 0
    assert "no fuel-flow correction fitted yet" in capsys.readouterr().out
    assert main(["adapt", "--db", str(db), "--tail", "N200KA", "--json"]) == 0
    factor = json.loads(capsys.readouterr().out)["fuel_factor"]
    assert main(["plan", sample, "--tail", "N200KA", "--db", str(db)]) == 0
    out = capsys.readouterr().out
    assert f"fuel-flow factor {factor:.4f}" in out and "applied" in out and "36 legs" in out
    assert main(["plan", sample, "--tail", "N200KA", "--db", str(db), "--json"]) == 0
    got = json.loads(capsys.readouterr().out)
    assert got["tail_correction"]["fuel_factor_applied"] == factor
    base = fuelplan.plan(load_flight(sample))
    fixed = fuelplan.plan(dataclasses.replace(load_flight(sample),
                                              aircraft=corrected_aircraft(base.flight.aircraft, factor)))
    assert got["departure_weight"] == fixed.departure_weight != base.departure_weight
    # a flight logged now is planned with it, and the next fit divides it out again
    assert main(["log", "--db", str(db), "add", sample, "--tail", "N200KA", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["fuel_factor"] == factor


def test_below_the_threshold_nothing_is_applied(tmp_path, capsys):
    db = tmp_path / "log.sqlite"
    _log_synthetic(db, "N9", bias=1.04, noise=0.0, seed=1, capsys=capsys, flights=FLIGHTS[:1])
    assert main(["adapt", "--db", str(db), "--tail", "N9", "--json"]) == 0
    fit = json.loads(capsys.readouterr().out)
    assert fit["n_legs"] == 9 < MIN_LEGS and fit["applied_to_plans"] is False
    assert main(["plan", str(FLIGHTS[0]), "--tail", "N9", "--db", str(db), "--json"]) == 0
    got = json.loads(capsys.readouterr().out)
    assert got["tail_correction"]["fuel_factor_applied"] == 1.0
    assert got["departure_weight"] == fuelplan.plan(load_flight(FLIGHTS[0])).departure_weight
    assert f"fewer than {MIN_LEGS} legs" in got["tail_correction"]["note"]


def test_adapt_of_an_unknown_tail_names_it(tmp_path, capsys):
    assert main(["adapt", "--db", str(tmp_path / "x.sqlite"), "--tail", "N0"]) == 2
    assert "tail: N0 is not in the log" in capsys.readouterr().err
