"""Issue 12: the standard procedures of Franco, Valenzuela and Rivas against the optimum.

The integrations of the core (fortran/procedures.f90) are checked against scipy's solve_ivp on
eqs. (1) with the speed laws (5)-(6), and the energy-state optima against scipy's bounded
minimization, both over a B767 model written here again from the paper's Appendix; the paper's
stated bounds (Section 5) are checked with the measured numbers in the messages.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import minimize_scalar

from fuelplan import FlightInputError, procedures
from fuelplan.cli import main as cli_main

KT, FT = 1852.0 / 3600.0, 0.3048

# ---- the paper's model, written independently (Appendix, eqs. (11)-(16); ISA troposphere) ----
G, R, KAPPA, T0, P0, LAPSE = 9.80665, 287.05287, 1.4, 288.15, 101325.0, 0.0065
S, TSL, CSL = 283.3, 5.0e5, 9.0e-6
CDI = (0.01322, -0.00610, 0.06000)
KIJ = ((0.0067, -0.1861, 2.2420, -6.4350, 6.3428), (0.0962, -0.7602, -1.2870, 3.7925, -2.7672),
       (-0.1317, 1.3427, -1.2839, 5.0164, 0.0))


def atm(h):
    t = T0 - LAPSE * h
    p = P0 * (t / T0) ** (G / (R * LAPSE))
    return t, p, p / (R * t)


def sound(h):
    return np.sqrt(KAPPA * R * atm(h)[0])


def drag(h, v, m):
    t, p, rho = atm(h)
    mach = v / np.sqrt(KAPPA * R * t)
    if mach >= 0.98:                    # the polar's K(M) is singular at M = 1
        return np.inf
    k = (mach - 0.4) ** 2 / np.sqrt(1 - mach * mach)
    c = [CDI[i] + sum(KIJ[i][j] * k ** (j + 1) for j in range(5)) for i in range(3)]
    q = 0.5 * rho * v * v * S
    cl = m * G / q
    return q * (c[0] + c[1] * cl + c[2] * cl * cl)


def tmax(h, v):
    t, p, _ = atm(h)
    mach = v / np.sqrt(KAPPA * R * t)
    return TSL * (p / P0) * (1 + 0.2 * mach * mach) ** 3.5 * (1 - 0.49 * np.sqrt(mach)) / (t / T0)


def sfc(h, v):
    t = atm(h)[0]
    return CSL * np.sqrt(t / T0) * (1 + 1.2 * v / np.sqrt(KAPPA * R * t))


def v_cas(cas, h):
    """Eq. (5) as printed (k = (kappa - 1)/kappa, rho_SL/p_SL)."""
    t, p, _ = atm(h)
    k = (KAPPA - 1) / KAPPA
    rho0 = P0 / (R * T0)
    return np.sqrt(2 / k * R * t * ((1 + P0 / p * ((1 + k / 2 * rho0 / P0 * cas ** 2) ** (1 / k) - 1)) ** k - 1))


def v_mach(mach, h):
    return mach * sound(h)


def level(y, h, pi, v_a, v_b):
    """Eqs. (1) with gamma = 0, in V."""
    def f(v, y):
        D, T = drag(h, v, y[1]), pi * tmax(h, v)
        dt = y[1] / (T - D)
        return [dt, -sfc(h, v) * T * dt, v * dt]
    return solve_ivp(f, [v_a, v_b], y, rtol=1e-11, atol=1e-9).y[:, -1]


def along(y, law, pi, h_a, h_b):
    """Eqs. (1) on a speed law V(h), in h: the -g gamma term through dV/dt = V'(h) V gamma."""
    def f(h, y):
        v = law(h)
        vp = (law(h + 0.01) - law(h - 0.01)) / 0.02
        D, T = drag(h, v, y[1]), pi * tmax(h, v)
        gamma = (T - D) / (y[1] * (G + v * vp))
        dt = 1.0 / (v * gamma)
        return [dt, -sfc(h, v) * T * dt, v * dt]
    return solve_ivp(f, [h_a, h_b], y, rtol=1e-11, atol=1e-9).y[:, -1]


# ---- the integrations against solve_ivp ------------------------------------------------------

#: Tolerance of the core's fixed-step RK4 against solve_ivp at rtol 1e-11: 1e-6 relative
#: (5 g of 5 t of fuel, 0.1 m of 100 km), far below the differences the paper's claims are about.
RTOL = 1e-6


def test_climb_integration_matches_solve_ivp():
    from fuelplan import _wrapped, load_aircraft
    api = _wrapped.Fuelplan_Api
    ac = load_aircraft("b767_300er")
    w, pi, cas_c, mach_c = 1700e3, 1.0, 330.0 * KT, 0.78
    h_i, h_f = 10000 * FT, 33000 * FT
    prof, res = np.zeros((3000, api.procedure_columns()), order="F"), np.zeros(api.procedure_results())
    n, st, msg = api.procedure_climb(ac.engine_code, ac.ac, w, h_i, 250 * KT, h_f, 0.80, pi, cas_c, mach_c, prof, res)
    assert st == 0, msg
    y = [0.0, w / G, 0.0]
    y = level(y, h_i, pi, v_cas(250 * KT, h_i), v_cas(cas_c, h_i))
    h2 = res[3]
    assert v_cas(cas_c, h2) == pytest.approx(v_mach(mach_c, h2), rel=1e-9)
    y = along(y, lambda h: v_cas(cas_c, h), pi, h_i, h2)
    y = along(y, lambda h: v_mach(mach_c, h), pi, h2, h_f)
    y = level(y, h_f, pi, v_mach(mach_c, h_f), v_mach(0.80, h_f))
    fuel = w / G - y[1]
    assert res[0] == pytest.approx(fuel, rel=RTOL), f"fuel {res[0]:.4f} kg, solve_ivp {fuel:.4f} kg"
    assert res[1] == pytest.approx(y[0], rel=RTOL), f"time {res[1]:.4f} s, solve_ivp {y[0]:.4f} s"
    assert res[2] == pytest.approx(y[2], rel=RTOL), f"range {res[2]:.3f} m, solve_ivp {y[2]:.3f} m"


def test_descent_integration_matches_solve_ivp():
    from fuelplan import _wrapped, load_aircraft
    api = _wrapped.Fuelplan_Api
    ac = load_aircraft("b767_300er")
    w, cas_d = 1200e3, 240.0 * KT
    h_i, h_f = 33000 * FT, 9000 * FT
    prof, res = np.zeros((3000, api.procedure_columns()), order="F"), np.zeros(api.procedure_results())
    n, st, msg = api.procedure_descent(ac.engine_code, ac.ac, w, h_i, 0.80, h_f, 210 * KT, cas_d, prof, res)
    assert st == 0, msg
    y = [0.0, w / G, 0.0]
    y = level(y, h_i, 0.0, v_mach(0.80, h_i), v_cas(cas_d, h_i))
    y = along(y, lambda h: v_cas(cas_d, h), 0.0, h_i, h_f)
    y = level(y, h_f, 0.0, v_cas(cas_d, h_f), v_cas(210 * KT, h_f))
    assert res[0] == pytest.approx(y[2], rel=RTOL), f"range {res[0]:.3f} m, solve_ivp {y[2]:.3f} m"
    assert res[1] == pytest.approx(y[0], rel=RTOL), f"time {res[1]:.4f} s, solve_ivp {y[0]:.4f} s"


def test_cruise_integration_matches_solve_ivp():
    c = procedures.cruise(1600.0, 9.5)
    h, m0 = 10000.0, 1600e3 / G
    vcr = c.cruise_speed_mps
    y = level([0.0, m0, 0.0], h, 0.0, 240.0, vcr)          # decelerate at idle (pi_min = 0, F-91)

    def const(x, y):
        return [1 / vcr, -sfc(h, vcr) * drag(h, vcr, y[1]) / vcr, 1.0]
    x3 = level([0.0, m0, 0.0], h, 0.0, vcr, 180.0)[2]
    for _ in range(3):                                     # x_2 so that the distance is 8,000 km
        x2 = 8.0e6 - y[2] - x3
        y2 = solve_ivp(const, [0, x2], y, rtol=1e-11, atol=1e-9).y[:, -1]
        y3 = level(y2, h, 0.0, vcr, 180.0)
        x3 = y3[2] - y2[2]
    assert y3[2] == pytest.approx(8.0e6, abs=1.0)
    assert y3[0] == pytest.approx(9.5 * 3600, rel=RTOL), f"time {y3[0]:.3f} s at the core's V_cr {vcr:.6f} m/s"
    assert c.fuel_kg == pytest.approx(m0 - y3[1], rel=RTOL), f"fuel {c.fuel_kg:.3f} kg, solve_ivp {m0 - y3[1]:.3f}"


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_descent_energy_state_matches_scipy():
    """x = integral of (W/D*) dE over E, D* the least drag over h at each E (bounded Brent)."""
    c = procedures.descent(1200.0)
    m = 1200e3 / G
    h_i, h_f = 33000 * FT, 9000 * FT
    e_i = h_i + v_mach(0.80, h_i) ** 2 / (2 * G)
    e_f = h_f + v_cas(210 * KT, h_f) ** 2 / (2 * G)
    es = np.linspace(e_f, e_i, 801)

    def best(e):
        top = min(h_i, e - 40.0 ** 2 / (2 * G))
        r = minimize_scalar(lambda h: drag(h, np.sqrt(2 * G * (e - h)), m), bounds=(h_f, top), method="bounded",
                            options={"xatol": 1e-3})
        hs = min([h_f, r.x, top], key=lambda h: drag(h, np.sqrt(2 * G * (e - h)), m))
        return hs, drag(hs, np.sqrt(2 * G * (e - hs)), m)
    pts = [best(e) for e in es]
    hs = np.array([p[0] for p in pts])
    f = m * G / np.array([p[1] for p in pts])
    x = float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(es)))      # the trapezoidal rule
    assert c.optimal_range_m == pytest.approx(x, abs=2.0), f"core {c.optimal_range_m:.1f} m, scipy {x:.1f} m"
    assert np.all(np.diff(hs) >= -1.0) and c.optimal_monotone, "h*(E) must rise with E"


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_climb_energy_state_matches_scipy():
    """dm/dE = -c T m g / ((T - D) V) at the h* of least such cost in [h_i, h_f] (bounded Brent),
    integrated in E by solve_ivp; the core's fuel, time and range to 0.05 kg, 0.05 s, 5 m."""
    c = procedures.climb(1700.0)
    h_i, h_f = 10000 * FT, 33000 * FT
    e_i = h_i + v_cas(250 * KT, h_i) ** 2 / (2 * G)
    e_f = h_f + v_mach(0.80, h_f) ** 2 / (2 * G)

    def cost(h, e, m):
        v = np.sqrt(max(2 * G * (e - h), 1.0))
        T, D = tmax(h, v), drag(h, v, m)
        return np.inf if not T > D else sfc(h, v) * T * m * G / ((T - D) * v)

    def rhs(e, y):
        m = y[1]
        top = min(h_f, e - 40.0 ** 2 / (2 * G))
        r = minimize_scalar(cost, bounds=(h_i, top), args=(e, m), method="bounded", options={"xatol": 1e-3})
        h = min([h_i, r.x, top], key=lambda hh: cost(hh, e, m))
        v = np.sqrt(2 * G * (e - h))
        T, D = tmax(h, v), drag(h, v, m)
        dt = m * G / ((T - D) * v)
        return [dt, -sfc(h, v) * T * dt, v * dt]
    y = solve_ivp(rhs, [e_i, e_f], [0.0, 1700e3 / G, 0.0], method="RK45", rtol=1e-8, atol=1e-6,
                  max_step=50.0).y[:, -1]
    fuel = 1700e3 / G - y[1]
    assert c.optimal_fuel_kg == pytest.approx(fuel, abs=0.05), f"core {c.optimal_fuel_kg:.4f} kg, scipy {fuel:.3f} kg"
    assert c.optimal_time_s == pytest.approx(y[0], abs=0.05), f"core {c.optimal_time_s:.3f} s, scipy {y[0]:.3f} s"
    assert c.optimal_range_m == pytest.approx(y[2], abs=5.0), f"core {c.optimal_range_m:.1f} m, scipy {y[2]:.1f} m"


# ---- the paper's claims (Section 5) -----------------------------------------------------------

@pytest.fixture(scope="module")
def climbs():
    return [procedures.climb(w) for w in (1650.0, 1750.0)]


def test_climb_within_the_papers_bounds(climbs):
    """'less than 3.4 kg in minimum fuel consumption, less than 3.3 s in flight time and less than
    188 m in range' (F-90: CAS_c up to 400 kt, pi = 1)."""
    for c in climbs:
        df, dt, dx = c.fuel_kg - c.optimal_fuel_kg, c.time_s - c.optimal_time_s, c.range_m - c.optimal_range_m
        assert 0.0 <= df < 3.4, f"W {c.weight_kn} kN: fuel {df:.2f} kg above the optimum"
        assert abs(dt) < 3.3, f"W {c.weight_kn} kN: time differs by {dt:.2f} s"
        assert abs(dx) < 188.0, f"W {c.weight_kn} kN: range differs by {dx:.1f} m"
        assert c.optimal_monotone


def test_climb_cas_rises_with_weight(climbs):
    a, b = climbs
    assert b.cas_kt > a.cas_kt, f"CAS_c* {a.cas_kt:.2f} kt at 1650 kN, {b.cas_kt:.2f} kt at 1750 kN"


def test_climb_optimal_speed_rises_peaks_then_falls(climbs):
    o = climbs[0].optimum
    climbing = (o.h > o.h[0] + 1.0) & (o.h < o.h[-1] - 1.0)
    v = o.v[climbing]
    k = int(np.argmax(v))
    assert 0 < k < v.size - 1, f"the greatest speed on the climb is at index {k} of {v.size}"
    assert v[-1] < v[k] - 2.0, f"speed {v[k]:.1f} m/s at the peak, {v[-1]:.1f} m/s at the top"


def test_climb_bounds_of_box_8_put_the_optimum_at_the_corner():
    """F-90: with CAS_i <= CAS_c <= CAS_f the optimum is the corner CAS_c = CAS_f (a single
    constant-CAS climb) and far from the energy-state optimum, contradicting the paper's text."""
    _, cas_f, _ = procedures.speeds("mach", 0.80, [33000 * FT])
    c = procedures.climb(1650.0, cas_max_kt=float(cas_f[0]) / KT)
    assert c.cas_kt == pytest.approx(cas_f[0] / KT, abs=0.05), f"CAS_c* {c.cas_kt:.2f} kt"
    assert c.fuel_kg - c.optimal_fuel_kg > 50.0, f"fuel {c.fuel_kg - c.optimal_fuel_kg:.1f} kg above the optimum"


@pytest.fixture(scope="module")
def cruises():
    return [procedures.cruise(w, t) for w in (1500.0, 1700.0) for t in (9.17, 10.0)]


def test_cruise_within_62_kg_and_never_better_than_the_optimum(cruises):
    for c in cruises:
        d = c.fuel_kg - c.optimal_fuel_kg
        assert 0.0 <= d < 62.0, f"W {c.weight_kn} kN, t_f {c.arrival_time_h} h: {d:.2f} kg above the optimum"
        lo, hi = c.optimal_rating
        assert 0.0 <= lo <= hi <= 1.0, f"the singular arc's rating {lo:.3f}..{hi:.3f} leaves [pi_min, pi_max]"


def test_cruise_mach_falls_as_the_arrival_time_grows(cruises):
    a, b = cruises[0], cruises[1]
    assert b.mach < a.mach, f"M_cr {a.mach:.4f} at {a.arrival_time_h} h, {b.mach:.4f} at {b.arrival_time_h} h"


def test_cruise_optimal_speed_constant_at_short_times_falling_at_long(cruises):
    """'For small values of t_f the Mach number of the optimal trajectory is roughly constant,
    however for large values of t_f it decreases along the cruise' (Fig. 6)."""
    for c in cruises:
        first, last = c.optimal_arc_speeds
        change = (last - first) / first
        msg = f"{c.weight_kn} kN, {c.arrival_time_h} h: arc speed {first:.2f} to {last:.2f} m/s"
        if c.arrival_time_h < 9.2:
            assert abs(change) < 0.01, msg
        else:
            assert change < -0.03, msg


def test_cruise_control_rises_with_weight_and_falls_along_the_cruise(cruises):
    """'the singular control and the constant-Mach cruise control ... increase as W_i increases,
    and they decrease along the singular arc and the constant-Mach segment' (Fig. 5b)."""
    light, heavy = cruises[0], cruises[2]          # 1500 and 1700 kN at 9.17 h
    assert heavy.optimal_rating[1] > light.optimal_rating[1], \
        f"highest pi {light.optimal_rating[1]:.3f} at 1500 kN, {heavy.optimal_rating[1]:.3f} at 1700 kN"
    for c in cruises:
        p = c.procedure
        cruising = (p.x > 100e3) & (p.x < 7800e3)
        r = p.rating[cruising]
        assert r[0] > r[-1] + 0.05, f"constant-Mach pi {r[0]:.3f} at the start of the cruise, {r[-1]:.3f} at the end"


@pytest.fixture(scope="module")
def descents():
    return [procedures.descent(w) for w in procedures.DESCENT_WEIGHTS_KN]


def test_descent_within_28_m_and_0_32_s(descents):
    for c in descents:
        dx, dt = c.optimal_range_m - c.range_m, c.time_s - c.optimal_time_s
        assert 0.0 <= dx < 28.0, f"W {c.weight_kn} kN: range {dx:.1f} m short of the optimum"
        assert abs(dt) < 0.32, f"W {c.weight_kn} kN: time differs by {dt:.3f} s"
        assert c.optimal_monotone


def test_descent_weight_hardly_changes_the_range_and_time_falls(descents):
    r = np.array([c.range_m for c in descents])
    t = np.array([c.time_s for c in descents])
    spread = (r.max() - r.min()) / r.mean()
    assert spread < 0.01, f"range spread {spread * 100:.2f} % over 1100-1300 kN"
    assert np.all(np.diff(t) < 0), f"times {np.round(t, 1)} s must fall as W rises"


# ---- the seam ---------------------------------------------------------------------------------

def test_climb_bound_below_the_initial_cas_refused():
    with pytest.raises(FlightInputError, match="cas_max_kt"):
        procedures.climb(1700.0, cas_max_kt=200.0)


def test_report_form_aircraft_refused():
    # the piston form has no maximum-thrust law (F-109); the King Air: tests/test_procedures_king_air.py
    with pytest.raises(FlightInputError, match="aircraft"):
        procedures.descent(1200.0, aircraft="cessna_421c")


def test_cli_json_keys_and_errors(capsys):
    assert cli_main(["procedures", "descent", "--weight-kn", "1200", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert list(rows[0]) == ["weight_kn", "cas_kt", "range_m", "time_s", "optimal_range_m", "optimal_time_s"]
    assert cli_main(["procedures", "descent", "--weight-kn", "-5"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "weight_kn" in err[0]


def test_cruise_dynamic_program_converges_to_the_singular_arc():
    """F-94: the dynamic program over speed with the cost index searched for t_f lies above the
    singular arc and closes on it as the stages shrink (first order in the stage length)."""
    c200 = procedures.cruise(1500.0, 10.0, dp_stages=200, dp_speed_step_mps=0.5)
    c400 = procedures.cruise(1500.0, 10.0, dp_stages=400, dp_speed_step_mps=0.5)
    d200, d400 = c200.dp_fuel_kg - c200.optimal_fuel_kg, c400.dp_fuel_kg - c400.optimal_fuel_kg
    assert 0.0 < d200 < 30.0, f"200 stages: the DP {d200:.2f} kg above the arc"
    assert 0.0 < d400 < 0.6 * d200, f"400 stages: {d400:.2f} kg above the arc (200 stages: {d200:.2f} kg)"
    assert abs(2 * d400 - d200) < 3.0, f"extrapolated to zero stage length: {2 * d400 - d200:.2f} kg"


def test_procedures_in_two_threads_match_sequential():
    from concurrent.futures import ThreadPoolExecutor

    weights = (1100.0, 1300.0)
    alone = [procedures.descent(w).range_m for w in weights]
    with ThreadPoolExecutor(2) as pool:
        both = list(pool.map(lambda w: procedures.descent(w).range_m, weights))
    assert both == alone


def test_cli_plot(tmp_path, capsys):
    out = tmp_path / "descent.png"
    assert cli_main(["procedures", "descent", "--weight-kn", "1100", "1300", "--plot", str(out)]) == 0
    assert out.stat().st_size > 10000
    assert "CONSTANT-CAS DESCENT" in capsys.readouterr().out


def test_climb_speed_rises_with_weight(climbs):
    """'As W_i increases, the speed along the singular arc and the constant-CAS/Mach segments
    slightly increases' (Fig. 1): at 7,000 m, on the optimum and on the procedure."""
    def speed_at(p, h):
        climbing = p.gamma > 0
        return float(np.interp(h, p.h[climbing], p.v[climbing]))
    a, b = climbs
    for part in ("optimum", "procedure"):
        va, vb = speed_at(getattr(a, part), 7000.0), speed_at(getattr(b, part), 7000.0)
        assert 0.0 < vb - va < 10.0, f"{part}: {va:.2f} m/s at 1650 kN, {vb:.2f} m/s at 1750 kN"


def test_descent_speed_rises_with_weight(descents):
    """'As the aircraft weight increases, the speed during the singular arc and the constant-CAS
    segment increases' (Fig. 8)."""
    cas = [c.cas_kt for c in descents]
    assert np.all(np.diff(cas) > 0), f"CAS_d* {np.round(cas, 2)} kt"
    mid = [float(np.interp(6000.0, c.optimum.h[::-1], c.optimum.v[::-1])) for c in descents]
    assert np.all(np.diff(mid) > 0), f"optimal TAS at 6,000 m {np.round(mid, 2)} m/s"
