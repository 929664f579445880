"""The dynamic program's optimised inner loop against the one move model (issue 16).

Section 4's step 2 evaluates the move model of fortran/problem.f90 (move_burn: ground speed,
slant time, Figure 2-1/A-3/A-6 burn, idle floor) in a form built for speed: per-pair and
per-speed quantities hoisted, the turboprop's Figure 2-1 multiplied out. The facade's
move_model_check runs the dynamic program of a flight, then for every move of every stage
(at the weights W of the solution) compares that loop's burn, time and ground-speed verdict
with move_burn's, computed independently, node by node.

Both are the same algebra, evaluated in a different order: the time is bit for bit the same
and the burn agrees to rounding (a few units in the last place). Bitwise-equal burns would
need the loop to use the unfactored form, which would move W(1,1,1) in its last bits.
"""

import dataclasses
import sys
from pathlib import Path

import numpy as np
import pytest

from fuelplan import _wrapped
from fuelplan.aircraft import load_aircraft
from fuelplan.flight import _options, flight_tables
from fuelplan.flightfile import load_flight

from conftest import FIXTURES

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
import flights  # noqa: E402  (benchmarks/flights.py)

#: The burn's largest relative difference allowed: 64 units of double rounding (2^-52 each).
BURN_REL = 64 * np.finfo(np.float64).eps


def move_model_check(f):
    api = _wrapped.Fuelplan_Api
    m, n, p = f.m, f.n, int(f.distance_nodes)
    alt_given = not isinstance(f.altitude_nodes, int)
    vel_given = not isinstance(f.velocity_nodes, int)
    alt = np.array(f.altitude_nodes if alt_given else np.zeros(m), dtype=np.float64)
    vel = np.array(f.velocity_nodes if vel_given else np.zeros(n), dtype=np.float64)
    out = api.move_model_check(
        f.aircraft.engine_code, f.aircraft.ac,
        _options(f, altitude_given=int(alt_given), velocity_given=int(vel_given)), alt, vel,
        *flight_tables(f), np.zeros(p))
    compared, mismatched, burn_abs, burn_rel, time_abs, status, message = out
    assert status == 0, message
    return int(compared), int(mismatched), burn_rel, time_abs, (m, n, p)


def _moves(m, n, p):
    """Every move of stages 2..P-1 <- 1..P-2: (1,1,1) to each of M N nodes, then (M N)^2 a stage."""
    return m * n + (m * n) ** 2 * (p - 3)


SAMPLE = load_flight(FIXTURES / "flights" / "appendix_d.toml")
CASES = {
    "sample 1982": SAMPLE,
    "sample report": dataclasses.replace(SAMPLE, mode="report"),
    "dense 20x12x30 report": flights.synthetic(20, 12, 30, seed=0, mode="report", title="DENSE"),
    "dense 20x12x30 1982": flights.synthetic(20, 12, 30, seed=0, mode="1982", title="DENSE"),
    "jet stream (moves without ground speed)": flights.jet_stream(),
    "piston 16x10x20": dataclasses.replace(
        flights.synthetic(16, 10, 20, seed=1, mode="report", title="PISTON"),
        aircraft=load_aircraft("cessna_421c"), service_ceiling=25000.0, landing_weight=6000.0,
        departure_velocity=150.0, arrival_velocity=150.0),
    # issue 11: the polar jet (its drag, thrust limit and envelope) and the fitted turbojet
    "b767 polar jet 1000 nmi": load_flight(FIXTURES / "flights" / "b767_1000nmi.toml"),
    "b767 fitted turbojet 1000 nmi": dataclasses.replace(
        load_flight(FIXTURES / "flights" / "b767_1000nmi.toml"), aircraft=load_aircraft("b767_300er_mitre")),
}


@pytest.mark.parametrize("name", list(CASES))
def test_inner_loop_gives_the_move_models_burn_on_every_move(name):
    compared, mismatched, burn_rel, time_abs, (m, n, p) = move_model_check(CASES[name])
    assert mismatched == 0            # the same moves have a ground speed
    assert time_abs == 0.0            # the same time, bit for bit
    # The fitted turbojet has no idle floor (WFIDLE = 0, F-78): in a descent its F_n is the
    # small difference of the drag and the potential-energy term, whose rounding (a few units of
    # 2^-52 of the terms) is then a larger fraction of the burn (measured 3.3e-12).
    assert burn_rel <= (1e-10 if "fitted turbojet" in name else BURN_REL)   # the same burn, to rounding
    if name.startswith("jet"):
        assert 0 < compared < _moves(m, n, p)   # some moves have no ground speed, all others compared
    else:
        assert compared == _moves(m, n, p)      # every move compared
