"""The fuel-burn model of Appendix A against Tables B-2 and B-4 and hand calculations of the
printed equations (Figures 2-1, 2-2, A-1..A-7, A-14)."""

import math

import numpy as np
import pytest

import fuelplan
from fuelplan import tables
from fuelplan.aircraft import Aircraft

from conftest import FIXTURES, read_toml

G = 32.174
KT = 6076.1155 / 3600


# ---- Table B-2 (King Air 200) -------------------------------------------------------------

@pytest.fixture(scope="module")
def b2():
    return tables.reproduce("B-2")


@pytest.fixture(scope="module")
def b4():
    return tables.reproduce("B-4")


def test_b2_has_all_54_rows(b2):
    assert len(b2.fb_cal) == 54


def test_b2_at_least_50_rows_equal_after_rounding(b2):
    equal = np.round(b2.fb_cal) == b2.rows["fb_cal"]
    assert equal.sum() >= 50


def test_b2_every_row_within_0_6_lb(b2):
    assert np.max(np.abs(b2.difference)) < 0.6


def test_b2_rows_off_are_the_four_documented_on_the_rounding_boundary(b2):
    # docs/fidelity.md F-05: each misses by about half a pound, i.e. sits on the .5 boundary.
    off = np.round(b2.fb_cal) != b2.rows["fb_cal"]
    named = {(r, h) for r, h in zip(b2.rows["rpm"][off], b2.rows["h"][off])}
    assert named == {(1900, 10000), (1900, 26000), (1900, 28000), (1900, 29000)}
    assert np.all(np.abs(np.abs(b2.difference[off]) - 0.5) < 0.04)


def test_b2_summary_statistics_of_the_printed_percent_column(b2):
    printed = read_toml(FIXTURES / "tables" / "table_b2_summary.toml")
    got = tables.summary(b2.rows["pct"])
    assert round(got["mean"], 2) == printed["mean_pct"]
    assert round(got["sd"], 2) == printed["sd_pct"]
    assert round(got["variance"], 2) == printed["variance_pct"]


# ---- Table B-4 (Cessna 421C) --------------------------------------------------------------

def test_b4_has_all_59_rows(b4):
    assert len(b4.fb_cal) == 59


def test_b4_at_least_54_rows_within_0_1_lb(b4):
    assert (np.abs(b4.difference) <= 0.1 + 1e-9).sum() >= 54


def test_b4_only_the_misprinted_row_is_off(b4):
    off = np.abs(b4.difference) > 0.1 + 1e-9
    rows = [(b4.rows[k][off][0]) for k in ("rpm", "mp", "h", "v")]
    assert off.sum() == 1
    assert rows == [1700, 25.0, 20000, 177]


def test_b4_misprinted_row_reproduces_at_175_kt(cessna):
    # docs/fidelity.md F-06: printed 166.7 at "177" kt is the burn at 175 kt.
    rho = fuelplan.isa_density(20000.0, fuelplan.fuel.RHO0_B4)
    fb = fuelplan.segment_burn(cessna, 20000, 20000, 175, 175, 3600, 7450, rho)
    assert abs(fb - 166.7) <= 0.1


def test_b4_summary_statistics_of_the_printed_percent_column(b4):
    printed = read_toml(FIXTURES / "tables" / "table_b4_summary.toml")
    got = tables.summary(b4.rows["pct"])
    # The printed "Mean = 0.16" drops the sign (F-07): the column's mean is negative.
    assert got["mean"] < 0
    assert round(abs(got["mean"]), 2) == printed["mean_pct"]
    assert round(got["variance"], 2) == printed["variance_pct"]
    assert abs(got["sd"] - printed["sd_pct"]) < 0.006


@pytest.mark.xfail(strict=True, reason="F-07: population SD of the printed % column is 0.6349, "
                   "0.0051 under the printed 0.64 (the sample SD 0.640 matches, but then the "
                   "sample variance 0.410 misses the printed 0.40)")
def test_b4_standard_deviation_to_printed_digits(b4):
    printed = read_toml(FIXTURES / "tables" / "table_b4_summary.toml")
    assert round(tables.summary(b4.rows["pct"])["sd"], 2) == printed["sd_pct"]


# ---- hand calculations of the printed equations -------------------------------------------

def _fn(k1, k2, sw, r1, r2, h1, h2, v1, v2, t, w, rho):
    """F_n of Figure 2-1, written out independently (V in ft/s)."""
    vt = (v1 + v2) / 2 * KT
    return (r1 * k1 * rho * sw * vt**2 / 2 + 2 * r2 * k2 * w**2 / (rho * sw * vt**2)
            + w / (G * t) * (v2 - v1) * KT + w / (t * vt) * (h2 - h1))


def test_turboprop_segment_with_climb_and_acceleration(king_air):
    c = king_air.constants
    h1, h2, v1, v2, t, w, rho = 10000.0, 14000.0, 160.0, 190.0, 420.0, 11500.0, 0.0016
    fn = _fn(c["K1"], c["K2"], c["SW"], 1, 1, h1, h2, v1, v2, t, w, rho)
    vt = (v1 + v2) / 2 * KT
    expected = c["K15"] * t * vt * fn + c["K16"] * t * math.exp(c["K17"] * (h1 + h2) / 2)
    got = fuelplan.segment_burn(king_air, h1, h2, v1, v2, t, w, rho)
    assert got == pytest.approx(expected, rel=1e-13)


def test_drag_multipliers_figure_2_2(king_air):
    c = king_air.constants
    h, v, t, w, rho = 3000.0, 140.0, 300.0, 11000.0, 0.0022
    flap = 20.0
    r1_down = c["GD1"] * flap**3 + c["GD2"] * flap**2 + c["GD3"] * flap + c["GD4"]
    r1_up = c["GU1"] * flap**3 + c["GU2"] * flap**2 + c["GU3"] * flap + 1
    r2 = c["FDM1"] * flap**3 + c["FDM2"] * flap**2 + c["FDM3"] * flap + 1
    assert r2 == pytest.approx(1 - 0.0057 * 20)
    vt = v * KT
    for gear_down, r1 in ((True, r1_down), (False, r1_up)):
        fn = _fn(c["K1"], c["K2"], c["SW"], r1, r2, h, h, v, v, t, w, rho)
        expected = c["K15"] * t * vt * fn + c["K16"] * t * math.exp(c["K17"] * h)
        got = fuelplan.segment_burn(king_air, h, h, v, v, t, w, rho, flap=flap, gear_down=gear_down)
        assert got == pytest.approx(expected, rel=1e-13)


@pytest.mark.parametrize("h2", [8000.0, 9000.0, 7000.0])  # level, climb, descent
def test_piston_lean_rich_blend_figure_a7(cessna, h2):
    c = cessna.constants
    h1, v1, v2, t, w, rho = 8000.0, 170.0, 175.0, 400.0, 7000.0, 0.0019
    fn = _fn(c["K1"], c["K2"], c["SW"], 1, 1, h1, h2, v1, v2, t, w, rho)
    vt = (v1 + v2) / 2 * KT
    delta = math.exp(c["K15"] * (1 / t) * (abs(h2 - h1) + (h2 - h1)))
    expected = (delta * t * (c["K16"] * vt * fn + c["K17"])
                + t * (1 - delta) * (c["K18"] * vt**2 * fn**2 + c["K19"] * vt * fn + c["K20"]))
    got = fuelplan.segment_burn(cessna, h1, h2, v1, v2, t, w, rho)
    assert got == pytest.approx(expected, rel=1e-13)
    if h2 <= h1:
        assert delta == 1.0  # lean unless climbing


def _turbojet(k7):
    """A made-up turbojet: the report gives no turbojet constants (A.1)."""
    constants = {"K1": 0.018, "K2": 0.05, "K7": k7, "K8": 0.0004, "K9": 0.5, "K10": 1.2,
                 "K11": -0.0009, "K12": 1.0e-10, "K13": 2.0e-6, "K14": 0.9, "SW": 500.0,
                 "GU1": 0.0, "GU2": 0.0, "GU3": 0.0, "GD1": 0.0, "GD2": 0.0, "GD3": 0.0, "GD4": 2.0,
                 "FDM1": 0.0, "FDM2": 0.0, "FDM3": 0.0, "WFIDLE": 0.1, "L1": 0.0, "L2": 0.0,
                 "L3": 0.0, "L4": 0.0, "VNE": 350.0, "VS": 110.0, "MTOW": 30000.0, "OEW": 18000.0}
    for phase in ("TAKEOFF", "CLIMB", "CRUISE"):
        constants.update({f"A{i}_{phase}": 0.0 for i in range(1, 5)}, **{f"A5_{phase}": 1.5})
    return Aircraft("test jet", "turbojet", constants)


@pytest.mark.parametrize("k7", [1.0e9, 0.0])  # LAM1 off (F_n < K7) and on
def test_turbojet_figure_a1_with_low_altitude_term(k7):
    jet = _turbojet(k7)
    c = jet.constants
    h1, h2, v1, v2, t, w, rho = 2000.0, 5000.0, 200.0, 230.0, 240.0, 25000.0, 0.0021
    fn = _fn(c["K1"], c["K2"], c["SW"], 1, 1, h1, h2, v1, v2, t, w, rho)
    vt = (v1 + v2) / 2 * KT
    a = (c["K10"] * math.exp(c["K11"] * vt) + c["K12"] * (h1**2 + h1 * h2 + h2**2) / 3
         + c["K13"] * (h1 + h2) / 2 + c["K14"])
    lam1 = 0.0 if fn < c["K7"] else c["K8"] * fn + c["K9"]
    expected = t * vt * fn / (vt * a) + t * lam1
    got = fuelplan.segment_burn(jet, h1, h2, v1, v2, t, w, rho)
    assert got == pytest.approx(expected, rel=1e-13)
    assert (lam1 > 0) == (k7 == 0.0)


def test_max_fuel_flow_polynomial_table_b1(king_air):
    h = np.array([0.0, 10000.0, 20000.0, 30000.0])
    for phase, row in (("takeoff", (1.0e-10, -0.42238e-5, 0.28228)),
                       ("climb", (-0.44e-10, -0.39419e-5, 0.29681))):
        a3, a4, a5 = row
        np.testing.assert_allclose(fuelplan.max_fuel_flow(king_air, h, phase),
                                   a3 * h**2 + a4 * h + a5, rtol=1e-14)
    assert fuelplan.idle_fuel_flow(king_air) == 0.067


def test_density_a14_by_hand():
    t, hp = -20.0, 24000.0
    expected = 1.233 / (459.67 + t) * (1 - 0.00000687 * hp) ** 5.2563
    assert fuelplan.density_from_temperature(t, hp) == pytest.approx(expected, rel=1e-14)


def test_density_a15_meets_a14_at_the_tropopause():
    # F-03: A-15 read as the isothermal layer; it must continue A-14 at 36,089 ft.
    below = fuelplan.density_from_temperature(-69.7, 36089.0)
    above = fuelplan.density_from_temperature(-69.7, 36089.001)
    assert above == pytest.approx(below, rel=2e-3)
    # and fall by e over one scale height R*T/g = 53.35 * 389.97 ft
    assert fuelplan.density_from_temperature(-69.7, 36089.0 + 53.35 * 389.97) == pytest.approx(
        above / math.e, rel=1e-6)


def test_pressure_altitude_step5_by_hand():
    assert fuelplan.pressure_altitude(41.1333) == pytest.approx((41.1333 - 59) / -0.003566)
