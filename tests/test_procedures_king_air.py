"""Issue 12 for the King Air 200: the report's turboprop form read as an engine (FIDELITY F-105,
F-106), its book profile (F-107) against the optimum, the singular arc refused (F-108), the
other report forms refused (F-109).

The model is written here again from the fixture's constants (Table B-1) and the report's
equations (Figure 2-1/A-5, Table 2-1): drag K1 rho S V^2/2 + 2 K2 W^2/(rho S V^2) (lbf, slug/ft^3,
ft/s), fuel flow K15 V F_n + K16 exp(K17 h) floored at WFIDLE (lb/s), maximum thrust
(WF_max(h) - K16 exp(K17 h))/(K15 V) with WF_max the climb row A3 h^2 + A4 h + A5.
"""

from __future__ import annotations

import json
import math
import tomllib
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from fuelplan import FlightInputError, procedures
from fuelplan.cli import main as cli_main

ROOT = Path(__file__).resolve().parents[1]
TOML = tomllib.loads((ROOT / "fixtures" / "aircraft" / "king_air_200.toml").read_text())
K = TOML["constants"]
CLIMB_ROW = TOML["max_fuel_flow"]["climb"]

G, R, KAPPA, T0, P0, LAPSE = 9.80665, 287.05287, 1.4, 288.15, 101325.0, 0.0065
FT, KT = 0.3048, 1852.0 / 3600.0
LB = 0.45359237                 # kg
LBF = LB * G                    # N
SLUG_FT3 = LB * G / FT / FT**3  # kg/m^3
FPS_PER_KT = 6076.1155 / 3600.0   # the report's knot (fortran/kinds.f90)


def atm(h):
    t = T0 - LAPSE * h
    p = P0 * (t / T0) ** (G / (R * LAPSE))
    return t, p, p / (R * t)


def wf_max(h_ft):
    row = CLIMB_ROW
    return (((row["A1"] * h_ft + row["A2"]) * h_ft + row["A3"]) * h_ft + row["A4"]) * h_ft + row["A5"]


def tmax_lbf(h_ft, v_fps):
    return (wf_max(h_ft) - K["K16"] * math.exp(K["K17"] * h_ft)) / (K["K15"] * v_fps)


def flow_lb_s(h_ft, v_fps, fn_lbf):
    return max(K["K15"] * v_fps * fn_lbf + K["K16"] * math.exp(K["K17"] * h_ft), K["WFIDLE"])


def drag_lbf(h_m, v_fps, w_lb):
    rho = atm(h_m)[2] / SLUG_FT3
    q = rho * K["SW"] * v_fps**2
    return K["K1"] * q / 2 + 2 * K["K2"] * w_lb**2 / q


def si(h, v, m, pi):
    """Drag, thrust (N) and fuel flow (kg/s) in SI at altitude h (m), TAS v (m/s), mass m (kg)."""
    h_ft, v_fps = h / FT, v / FT
    d = drag_lbf(h, v_fps, m / LB) * LBF
    t = pi * tmax_lbf(h_ft, v_fps) * LBF
    return d, t, flow_lb_s(h_ft, v_fps, t / LBF) * LB


def v_cas(cas, h):
    """Eq. (5) of Franco et al.: the TAS of a CAS at altitude h (as tests/test_procedures.py)."""
    t, p, _ = atm(h)
    k = (KAPPA - 1) / KAPPA
    rho0 = P0 / (R * T0)
    return np.sqrt(2 / k * R * t * ((1 + P0 / p * ((1 + k / 2 * rho0 / P0 * cas ** 2) ** (1 / k) - 1)) ** k - 1))


def level(y, h, pi, v_a, v_b):
    def f(v, y):
        d, t, fl = si(h, v, y[1], pi)
        dt = y[1] / (t - d)
        return [dt, -fl * dt, v * dt]
    return solve_ivp(f, [v_a, v_b], y, rtol=1e-11, atol=1e-9).y[:, -1]


def along(y, cas, pi, h_a, h_b):
    def f(h, y):
        v = v_cas(cas, h)
        vp = (v_cas(cas, h + 0.01) - v_cas(cas, h - 0.01)) / 0.02
        d, t, fl = si(h, v, y[1], pi)
        gamma = (t - d) / (y[1] * (G + v * vp))
        dt = 1.0 / (v * gamma)
        return [dt, -fl * dt, v * dt]
    return solve_ivp(f, [h_a, h_b], y, rtol=1e-11, atol=1e-9).y[:, -1]


def _api():
    from fuelplan import _wrapped
    return _wrapped.Fuelplan_Api


def _king_air():
    from fuelplan import load_aircraft
    return load_aircraft("king_air_200")


# ---- F-105: the thrust law and the fuel flow at a point, by hand --------------------------------

def test_maximum_thrust_and_fuel_flow_by_hand():
    """At 15,000 ft, 200 kt TAS, 11,000 lb: by hand from Table B-1, WF_max = -.44E-10 h^2
    - .39419E-05 h + .29681 = 0.2277815 lb/s, K16 e^(K17 h) = 0.080443 e^-0.51 = 0.0483057 lb/s,
    V = 337.562 ft/s, so T_M = 0.1794758 / (.0000002692 x 337.562) = 1975.047 lbf; at 1,000 lbf the
    flow is .0000002692 x 337.562 x 1000 + 0.0483057 = 0.1391773 lb/s."""
    ac = _king_air()
    h, v, w = np.array([15000 * FT]), np.array([200 * KT]), 11000 * LBF
    thrust, drag, flow, tm, flow_at = (np.zeros(1) for _ in range(5))
    st, msg = _api().procedure_point(ac.engine_code, ac.ac, w, h, v, 1.0, np.array([1000 * LBF]),
                                     thrust, drag, flow, tm, flow_at)
    assert st == 0, msg
    assert tm[0] / LBF == pytest.approx(1975.047, abs=0.001), f"T_M {tm[0] / LBF:.4f} lbf, by hand 1975.047 lbf"
    assert thrust[0] == tm[0]
    assert flow_at[0] / LB == pytest.approx(0.1391773, abs=1e-7), f"flow {flow_at[0] / LB:.7f} lb/s at 1000 lbf"
    # at the maximum thrust the flow is the maximum fuel flow, the climb row (Table 2-1)
    assert flow[0] / LB == pytest.approx(0.2277815, abs=1e-6), f"flow at T_M {flow[0] / LB:.7f} lb/s"
    # the drag of Figure 2-1's F_n at constant h and V, by the test's own model
    assert drag[0] / LBF == pytest.approx(drag_lbf(15000 * FT, 200 * KT / FT, 11000), rel=1e-9)
    assert 0.0 < drag[0] < tm[0]


def test_idle_flow_floor_and_zero_thrust():
    """F-105/F-107: at zero thrust the flow is K16 e^(K17 h) floored at WFIDLE .067 lb/s: at
    sea level 0.080443 lb/s (above the floor), at 25,000 ft 0.080443 e^-0.85 = 0.034383 -> .067."""
    ac = _king_air()
    h, v = np.array([0.0, 25000 * FT]), np.array([150 * KT, 150 * KT])
    thrust, drag, flow, tm, flow_at = (np.zeros(2) for _ in range(5))
    st, msg = _api().procedure_point(ac.engine_code, ac.ac, 11000 * LBF, h, v, 0.0, np.zeros(2),
                                     thrust, drag, flow, tm, flow_at)
    assert st == 0, msg
    assert np.all(thrust == 0.0)
    assert flow / LB == pytest.approx([0.080443, 0.067], abs=1e-9), f"idle flows {flow / LB} lb/s"


# ---- the King Air climb integration against solve_ivp -------------------------------------------

def test_king_air_climb_integration_matches_solve_ivp():
    """A constant-IAS climb with both level accelerations: 140 kt IAS at 5,000 ft, level to
    150 kt, 150 kt IAS to 25,000 ft, level to 160 kt IAS; eqs. (1) on the test's own model."""
    ac = _king_air()
    api = _api()
    w, pi = 11000 * LBF, 1.0
    h_i, h_f, cas_i, cas_c, cas_f = 5000 * FT, 25000 * FT, 140 * KT, 150 * KT, 160 * KT
    _, _, mach_f = procedures.speeds("cas", cas_f, [h_f])
    prof, res = np.zeros((3000, api.procedure_columns()), order="F"), np.zeros(api.procedure_results())
    n, st, msg = api.procedure_climb(ac.engine_code, ac.ac, w, h_i, cas_i, h_f, float(mach_f[0]), pi, cas_c, 0.95,
                                     prof, res)
    assert st == 0, msg
    assert res[3] == pytest.approx(h_f), "no Mach segment: the transition altitude is h_f"
    y = [0.0, w / G, 0.0]
    y = level(y, h_i, pi, v_cas(cas_i, h_i), v_cas(cas_c, h_i))
    y = along(y, cas_c, pi, h_i, h_f)
    y = level(y, h_f, pi, v_cas(cas_c, h_f), v_cas(cas_f, h_f))
    fuel = w / G - y[1]
    rtol = 1e-6
    assert res[0] == pytest.approx(fuel, rel=rtol), f"fuel {res[0]:.5f} kg, solve_ivp {fuel:.5f} kg"
    assert res[1] == pytest.approx(y[0], rel=rtol), f"time {res[1]:.4f} s, solve_ivp {y[0]:.4f} s"
    assert res[2] == pytest.approx(y[2], rel=rtol), f"range {res[2]:.3f} m, solve_ivp {y[2]:.3f} m"


def test_king_air_idle_descent_integration_matches_solve_ivp():
    """Zero thrust at constant IAS 140 kt from 25,000 to 5,000 ft, the mass falling at the idle
    flow (F-107)."""
    ac = _king_air()
    api = _api()
    w, cas_d = 11000 * LBF, 140 * KT
    h_i, h_f = 25000 * FT, 5000 * FT
    _, _, mach_i = procedures.speeds("cas", cas_d, [h_i])
    prof, res = np.zeros((3000, api.procedure_columns()), order="F"), np.zeros(api.procedure_results())
    n, st, msg = api.procedure_descent(ac.engine_code, ac.ac, w, h_i, float(mach_i[0]), h_f, cas_d, cas_d, prof, res)
    assert st == 0, msg
    y = along([0.0, w / G, 0.0], cas_d, 0.0, h_i, h_f)
    assert res[0] == pytest.approx(y[2], rel=1e-6), f"range {res[0]:.3f} m, solve_ivp {y[2]:.3f} m"
    assert res[1] == pytest.approx(y[0], rel=1e-6), f"time {res[1]:.4f} s, solve_ivp {y[0]:.4f} s"
    assert res[2] == pytest.approx(w / G - y[1], rel=1e-6), f"idle fuel {res[2]:.4f} kg"


# ---- the optimum never worse than the book procedure --------------------------------------------

WEIGHTS_KN = tuple(w * LBF / 1000 for w in procedures.KING_AIR_WEIGHTS_LB)


def test_king_air_climb_optimum_never_worse():
    for w in WEIGHTS_KN:
        c = procedures.climb(w, aircraft="king_air_200")
        assert c.optimal_fuel_kg <= c.fuel_kg, (f"W {w * 1000 / LBF:.0f} lb: optimum {c.optimal_fuel_kg / LB:.2f} lb, "
                                                f"book {c.fuel_kg / LB:.2f} lb")
        assert c.optimal_monotone
        assert c.mach is None and c.cas_kt == 140.0


def test_king_air_descent_optimum_never_worse():
    for w in WEIGHTS_KN:
        d = procedures.descent(w, aircraft="king_air_200")
        assert d.optimal_range_m >= d.range_m, (f"W {w * 1000 / LBF:.0f} lb: optimum {d.optimal_range_m:.1f} m, "
                                                f"procedure {d.range_m:.1f} m")
        assert 130.0 - 1e-9 <= d.cas_kt <= 160.0 + 1e-9
        assert d.fuel_kg > 0.0 and d.optimal_fuel_kg > 0.0


def test_king_air_cruise_dynamic_program_never_worse():
    for t in procedures.KING_AIR_CRUISE_TIMES_H:
        c = procedures.cruise(WEIGHTS_KN[1], t, aircraft="king_air_200")
        assert c.optimal_fuel_kg <= c.fuel_kg, (f"t_f {t} h: dynamic program {c.optimal_fuel_kg / LB:.3f} lb, "
                                                f"constant TAS {c.fuel_kg / LB:.3f} lb")
        assert c.optimal_k_mps is None and c.dp_fuel_kg == c.optimal_fuel_kg


# ---- the seam: refusals and the command ---------------------------------------------------------

def test_singular_arc_refused_for_the_turboprop():
    ac = _king_air()
    api = _api()
    prof, res = np.zeros((3000, api.procedure_columns()), order="F"), np.zeros(api.procedure_results())
    c = procedures.KING_AIR_CRUISE_CASE
    n, st, msg = api.procedure_cruise_optimum(ac.engine_code, ac.ac, 11000 * LBF, c["h_m"], c["v_i_mps"], c["v_f_mps"],
                                              c["x_f_km"] * 1000, 2.45 * 3600, 1.0, 0.0, prof, res)
    assert st != 0 and b"singular-arc" in msg


@pytest.mark.parametrize("name, form", [("cessna_421c", "piston"), ("b767_300er_mitre", "turbojet")])
def test_other_report_forms_refused(name, form, capsys):
    with pytest.raises(FlightInputError, match=f"aircraft: .*{form} form"):
        procedures.climb(50.0, aircraft=name)
    assert cli_main(["procedures", "descent", "--aircraft", name]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "aircraft" in err[0]


def test_cli_king_air_json_and_text(capsys):
    assert cli_main(["procedures", "climb", "--aircraft", "king_air_200", "--weight-lb", "12000", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    issue_keys = ["weight_kn", "cas_kt", "mach", "fuel_kg", "time_s", "range_m", "optimal_fuel_kg", "optimal_time_s",
                  "optimal_range_m"]
    assert set(issue_keys) <= set(rows[0])
    assert rows[0]["weight_lb"] == 12000.0
    assert rows[0]["weight_kn"] == pytest.approx(12000 * LBF / 1000, abs=1e-6)
    assert rows[0]["fuel_lb"] == pytest.approx(rows[0]["fuel_kg"] / LB, abs=0.01)
    assert rows[0]["range_nmi"] == pytest.approx(rows[0]["range_m"] / 1852, abs=0.01)
    assert cli_main(["procedures", "descent", "--aircraft", "king_air_200", "--weight-lb", "11000"]) == 0
    out = capsys.readouterr().out
    assert "W lb" in out and "RANGE nmi" in out and "IAS" in out and "ft" in out
    assert cli_main(["procedures", "cruise", "--aircraft", "king_air_200", "--weight-lb", "11000", "--json",
                     "--arrival-time-h", "2.45"]) == 0
    row = json.loads(capsys.readouterr().out)[0]
    assert {"weight_kn", "arrival_time_h", "mach", "fuel_kg", "optimal_fuel_kg"} <= set(row)
    assert cli_main(["procedures", "climb", "--weight-kn", "50", "--weight-lb", "11000",
                     "--aircraft", "king_air_200"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "weight_lb" in err[0]
