"""Issue 11: the B767-300ER model of Franco et al. (polar jet), the performance table, and the
report's turbojet form fitted to the B767. Reference numbers are worked by hand from the
paper's eq. (11)-(16) (the arithmetic is written out), Table B-2's printed column, or an
independent numpy recomputation."""

import csv
import json
import math
import subprocess
import sys

import numpy as np
import pytest

from conftest import FIXTURES, read_toml

import fuelplan
from fuelplan.performance import performance, tas_for_mach, thrust_ceiling

KT = 1852.0 / 3600.0          # m/s per kt (exact)
LBF = 0.45359237 * 9.80665    # N per lbf (exact)
FT = 0.3048                   # m per ft (exact)


@pytest.fixture(scope="module")
def b767():
    return fuelplan.load_aircraft("b767_300er")


@pytest.fixture(scope="module")
def b767_mitre():
    return fuelplan.load_aircraft("b767_300er_mitre")


def test_b767_fuel_flow_by_hand_at_10000_m_mach_080(b767):
    # The paper's cruise altitude h = 10,000 m (line 129), M = 0.80, W = 1,650 kN (line 129).
    # ISA: Theta = 288.15 - 0.0065 x 10000 = 223.15 K, theta = 223.15/288.15 = 0.774423
    #   p = 101325 x 0.774423^5.25588 = 26436.2 Pa, delta = 0.260905
    #   rho = 26436.2 / (287.05287 x 223.15) = 0.412706 kg/m^3
    #   a = sqrt(1.4 x 287.05287 x 223.15) = 299.463 m/s, V = 0.8 a = 239.571 m/s (465.688 kt)
    # (12) K = (0.8 - 0.4)^2 / sqrt(1 - 0.64) = 0.16 / 0.6 = 0.266667
    # (11) with Table 1:
    #   C_D0 = 0.01322 + 0.0067 K - 0.1861 K^2 + 2.2420 K^3 - 6.4350 K^4 + 6.3428 K^5 = 0.0203005
    #   C_D1 = -0.00610 + 0.0962 K - 0.7602 K^2 - 1.2870 K^3 + 3.7925 K^4 - 2.7672 K^5 = -0.0434643
    #   C_D2 = 0.06000 - 0.1317 K + 1.3427 K^2 - 1.2839 K^3 + 5.0164 K^4 = 0.121381
    #   q S = 0.5 x 0.412706 x 239.571^2 x 283.3 = 3.355246e6 N
    #   C_L = 1.65e6 / 3.355246e6 = 0.491767
    #   C_D = 0.0203005 - 0.0434643 x 0.491767 + 0.121381 x 0.491767^2 = 0.0282804
    #   D = 3.355246e6 x 0.0282804 = 94,888 N  (L/D = 17.39)
    # (13)-(14) T_M = 5e5 x 0.260905 x 1.128^3.5 x (1 - 0.49 sqrt 0.8) / 0.774423 = 144,240 N
    # (15)-(16) c = 9e-6 x sqrt(0.774423) x (1 + 0.96) = 1.55234e-5 kg/(s N)
    # fuel flow = c D = 1.47298 kg/s = 1.47298 / 0.45359237 x 3600 = 11,690.6 lb/h
    h_ft = 10000.0 / FT
    v_kt = 0.8 * 299.463165 / KT
    w_lb = 1.65e6 / LBF
    (row,) = performance(b767, [h_ft], [v_kt], w_lb)
    assert row.mach == pytest.approx(0.8, rel=1e-6)
    assert row.cl == pytest.approx(0.491767, rel=2e-6)
    assert row.drag_lbf * LBF == pytest.approx(94888.0, rel=1e-5)
    assert row.max_thrust_lbf * LBF == pytest.approx(144240.0, rel=1e-5)
    assert row.fuel_flow_lb_h == pytest.approx(11690.6, rel=1e-5)
    assert w_lb / row.drag_lbf == pytest.approx(17.39, abs=0.005)
    assert row.specific_range_nmi_per_lb == pytest.approx(465.688 / 11690.6, rel=1e-5)


def test_b767_fl350_readings(b767):
    # The readings of the issue (F-71..F-73) at FL350, M 0.80, by hand:
    # FL350 = 10,668 m: Theta = 218.808 K, theta = 0.759355, delta = 0.235305 (ISA tables: 0.2353)
    # T_M = 5e5 x 0.235305 x 1.52434 x (1 - 0.49 x 0.894427) / 0.759355 = 132,670 N: the total of
    #   both engines (per engine it would be 265 kN against about 91 kN of drag at 350,000 lb).
    # c = 9e-6 x sqrt(0.759355) x 1.96 = 1.53716e-5 kg/(s N) x 9.80665 x 3600 = 0.54268 lb/(lbf h)
    (row,) = performance(b767, [35000.0], tas_for_mach([35000.0], [0.8]), 350000.0)
    assert row.max_thrust_lbf * LBF == pytest.approx(132670.0, rel=2e-5)
    assert row.fuel_flow_lb_h / row.drag_lbf == pytest.approx(0.54268, rel=2e-5)
    assert 16.0 <= 350000.0 / row.drag_lbf <= 17.5
    assert 2 * row.max_thrust_lbf > 2.5 * row.drag_lbf      # the per-engine reading: absurd margin
    assert row.max_thrust_lbf > row.drag_lbf                 # the total: a cruise margin of ~45%


def test_b767_cas_and_envelope(b767):
    # CAS of M 0.80 at FL350 (ISA): q_c = p [(1 + 0.2 M^2)^3.5 - 1] = 23842.3 x 0.52434 = 12501.5 Pa
    #   CAS = 661.479 kt sqrt(5 [(12501.5/101325 + 1)^(2/7) - 1]) = 271.93 kt
    (row,) = performance(b767, [35000.0], tas_for_mach([35000.0], [0.8]), 350000.0)
    assert row.cas_kt == pytest.approx(271.93, abs=0.01)
    over = performance(b767, [35000.0, 20000.0], tas_for_mach([35000.0, 20000.0], [0.87, 0.80]), 300000.0)
    assert [r.limit for r in over] == ["envelope", "envelope"]   # MMO 0.86; 20,000 ft M 0.80 is 391 kt CAS > VMO
    # VNE derived: MMO at the VMO/MMO crossover. 360 kt CAS = M 0.86 near 26,000 ft, a = 600 kt there
    assert 510.0 < b767["VNE"] < 520.0


def test_b767_thrust_ceiling(b767):
    # At 300,000 lb the ceiling with zero residual climb is above the one at 300 ft/min, both
    # below the 20 km top; at 412,000 lb (MTOW) lower.
    c0 = thrust_ceiling(b767, 300000.0, 0.0)
    c300 = thrust_ceiling(b767, 300000.0, 300.0)
    cmax = thrust_ceiling(b767, 412000.0, 300.0)
    assert 35000.0 < cmax < c300 < c0 < 65616.0
    # at the ceiling the best excess thrust is nil: just above, no Mach of the envelope holds level
    h = c0 + 50.0
    machs = np.linspace(0.3, 0.86, 300)
    rows = performance(b767, np.full(machs.size, h), tas_for_mach(np.full(machs.size, h), machs), 300000.0)
    assert all(r.drag_lbf > r.max_thrust_lbf or r.limit == "envelope" for r in rows)


def test_king_air_performance_agrees_with_table_b2():
    # Table B-2's FB_CAL column (fixtures/tables/table_b2.csv), computed at 11,000 lb, ISA,
    # with a 6080 ft nautical mile (F-01): 50 of 54 rows equal after rounding, all within 0.53 lb.
    with open(FIXTURES / "tables" / "table_b2.csv") as fh:
        rows = list(csv.DictReader(line for line in fh if not line.startswith("#")))
    h = np.array([float(r["h"]) for r in rows])
    v = np.array([float(r["v"]) for r in rows])
    printed = np.array([float(r["fb_cal"]) for r in rows])
    ka = fuelplan.load_aircraft("king_air_200")
    got = np.array([r.fuel_flow_lb_h for r in performance(ka, h, v, 11000.0, fps_per_kt=6080.0 / 3600.0)])
    assert np.sum(np.round(got) == printed) >= 50
    assert np.max(np.abs(got - printed)) <= 0.53
    # With the planner's international knot every row is at most 0.25% low (F-01: about 1 lb).
    got_i = np.array([r.fuel_flow_lb_h for r in performance(ka, h, v, 11000.0)])
    assert np.all(np.abs(got_i - printed) / printed <= 0.0025)


def test_performance_json_keys():
    out = subprocess.run([sys.executable, "-m", "fuelplan", "performance", "king_air_200", "--weight", "11000",
                          "--altitude", "0", "20000", "--tas", "240", "--json"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    rows = json.loads(out.stdout)
    assert len(rows) == 2
    for key in ("altitude_ft", "tas_kt", "mach", "cas_kt", "weight_lb", "fuel_flow_lb_h",
                "specific_range_nmi_per_lb"):
        assert key in rows[0]
    # F-01's check: 0 ft, 240 kt with the international knot 917.53 lb/h
    assert rows[0]["fuel_flow_lb_h"] == pytest.approx(917.53, abs=0.01)


def test_performance_bad_mach_exits_2():
    out = subprocess.run([sys.executable, "-m", "fuelplan", "performance", "b767_300er", "--mach", "1.2"],
                         capture_output=True, text=True)
    assert out.returncode == 2
    assert "mach" in out.stderr and len(out.stderr.strip().splitlines()) == 1


# --- the fit --------------------------------------------------------------------------------

def _b767_numpy(c, h_ft, v_kt, w_lb):
    """Eq. (11)-(16) with the ISA in numpy, independently of the core: fuel flow lb/h."""
    h = np.asarray(h_ft) * FT
    temp = np.where(h <= 11000.0, 288.15 - 0.0065 * h, 216.65)
    p11 = 101325.0 * (216.65 / 288.15) ** (9.80665 / (287.05287 * 0.0065))
    p = np.where(h <= 11000.0, 101325.0 * (temp / 288.15) ** (9.80665 / (287.05287 * 0.0065)),
                 p11 * np.exp(-9.80665 * (h - 11000.0) / (287.05287 * 216.65)))
    rho = p / (287.05287 * temp)
    v = np.asarray(v_kt) * KT
    mach = v / np.sqrt(1.4 * 287.05287 * temp)
    k = (mach - 0.4) ** 2 / np.sqrt(1 - mach ** 2)
    cd = [c[f"CD{i}_I"] + sum(c[f"K{i}_{j}"] * k ** j for j in range(1, 6)) for i in range(3)]
    qs = 0.5 * rho * v ** 2 * c["S_REF"]
    cl = np.asarray(w_lb) * LBF / qs
    drag = qs * (cd[0] + cd[1] * cl + cd[2] * cl ** 2)
    sfc = c["C_SL"] * np.sqrt(temp / 288.15) * (1 + 1.2 * mach)
    return sfc * drag / 0.45359237 * 3600.0, rho, cl


def _mitre_numpy(c, h_ft, v_kt, w_lb, rho_si):
    """Figure A-1 in level flight (F_n = drag, h1 = h2) in numpy: fuel flow lb/h."""
    rho = rho_si * FT ** 3 / (0.45359237 * 9.80665 / FT)        # slug/ft^3
    vt = np.asarray(v_kt) * 6076.1155 / 3600.0
    fn = c["K1"] * rho * c["SW"] * vt ** 2 / 2 + 2 * c["K2"] * np.asarray(w_lb) ** 2 / (rho * c["SW"] * vt ** 2)
    h = np.asarray(h_ft)
    a = c["K10"] * np.exp(c["K11"] * vt) + c["K12"] * h ** 2 + c["K13"] * h + c["K14"]
    lam = np.where(fn >= c["K7"], c["K8"] * fn + c["K9"], 0.0)
    return 3600.0 * (fn / a + lam)


@pytest.fixture(scope="module")
def fit():
    from fuelplan.turbojet_fit import Envelope, accuracy_rows, fit_turbojet

    b767 = fuelplan.load_aircraft("b767_300er")
    result = fit_turbojet(b767, Envelope())
    return b767, result, accuracy_rows(b767, fuelplan.load_aircraft("b767_300er_mitre"), result)


def test_fit_accuracy_table_recomputed_in_numpy(fit):
    from fuelplan.turbojet_fit import summary

    b767, result, rows = fit
    c767 = read_toml(FIXTURES / "aircraft" / "b767_300er.toml")["constants"]
    cm = read_toml(FIXTURES / "aircraft" / "b767_300er_mitre.toml")["constants"]
    h = np.array([r.altitude_ft for r in rows])
    v = np.array([r.tas_kt for r in rows])
    w = np.array([r.weight_lb for r in rows])
    ref, rho, cl = _b767_numpy(c767, h, v, w)
    cal = _mitre_numpy(cm, h, v, w, rho)
    np.testing.assert_allclose([r.fb_ref for r in rows], ref, rtol=1e-10)
    np.testing.assert_allclose([r.fb_cal for r in rows], cal, rtol=1e-10)
    pct = 100 * (ref - cal) / ref
    s = summary([r.pct for r in rows])
    assert s["mean"] == pytest.approx(pct.mean(), abs=1e-9)
    assert s["sd"] == pytest.approx(pct.std(), abs=1e-9)
    assert s["variance"] == pytest.approx(pct.var(), abs=1e-9)
    # every kept point obeys the stated envelope
    assert np.all(cl <= 0.6 + 1e-12) and np.all(np.array([r.mach for r in rows]) <= 0.80 + 1e-12)


def test_fit_constants_are_the_least_squares_optimum(fit):
    # Independently of the core: numpy's lstsq on the same points gives K1, K2 and, at the
    # core's K11, K10, K12..K14; and K11 is a minimum of the relative error of A.
    b767, result, rows = fit
    c767 = read_toml(FIXTURES / "aircraft" / "b767_300er.toml")["constants"]
    u = result.used
    h, v, w, m = result.altitude_ft[u], result.tas_kt[u], result.weight_lb[u], result.mach[u]
    ref, rho, cl = _b767_numpy(c767, h, v, w)
    qs = 0.5 * rho * (v * KT) ** 2 * c767["S_REF"]
    k = (m - 0.4) ** 2 / np.sqrt(1 - m ** 2)
    cds = [c767[f"CD{i}_I"] + sum(c767[f"K{i}_{j}"] * k ** j for j in range(1, 6)) for i in range(3)]
    cd = cds[0] + cds[1] * cl + cds[2] * cl ** 2
    sol = np.linalg.lstsq(np.c_[np.ones_like(cl), cl ** 2] / cd[:, None], np.ones_like(cd), rcond=None)[0]
    np.testing.assert_allclose(sol, [result.constants["K1"], result.constants["K2"]], rtol=1e-8)
    temp = np.where(h * FT <= 11000.0, 288.15 - 0.0065 * h * FT, 216.65)
    aref = 1.0 / (9.80665 * c767["C_SL"] * np.sqrt(temp / 288.15) * (1 + 1.2 * m))
    vt = v * KT / FT

    def cost(k11):
        basis = np.c_[np.exp(k11 * vt), h ** 2, h, np.ones_like(h)] / aref[:, None]
        coef = np.linalg.lstsq(basis, np.ones_like(h), rcond=None)[0]
        return np.sum((basis @ coef - 1.0) ** 2), coef

    k11 = result.constants["K11"]
    c0, coef = cost(k11)
    np.testing.assert_allclose(coef, [result.constants[x] for x in ("K10", "K12", "K13", "K14")], rtol=1e-6)
    assert c0 <= cost(k11 * 1.01)[0] and c0 <= cost(k11 * 0.99)[0]
    assert 100 * math.sqrt(c0 / h.size) == pytest.approx(result.a_sd_pct, rel=1e-6)


def test_shipped_mitre_file_is_what_the_fit_writes(fit):
    from fuelplan.export import turbojet_toml

    _, result, _ = fit
    assert turbojet_toml(result) == (FIXTURES / "aircraft" / "b767_300er_mitre.toml").read_text()
