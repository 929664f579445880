"""The cost index in the dynamic program, a fixed arrival time and the trade-off (issue 10,
docs/fidelity.md F-89)."""

import dataclasses
import json
import subprocess
import sys

import numpy as np
import pytest

import fuelplan
from fuelplan import costindex
from fuelplan.cli import main
from fuelplan.flightfile import load_flight, parse_flight

from conftest import FIXTURES

SAMPLE_FILE = FIXTURES / "flights" / "appendix_d.toml"
SAMPLE = load_flight(SAMPLE_FILE)


@pytest.fixture(scope="module")
def sweep():
    return costindex.tradeoff(SAMPLE, 20)


def _j(plan, ci):
    """J = fuel + CI x time (lb), by hand from the plan's fuel and segment times."""
    return plan.fuel + ci * float(np.sum(plan.segment_time)) / 3600.0


@pytest.mark.parametrize("mode", ["1982", "report"])
def test_cost_index_0_is_the_report_exactly(sample_plan, mode):
    base = fuelplan.plan(dataclasses.replace(SAMPLE, mode=mode))
    zero = fuelplan.plan(dataclasses.replace(SAMPLE, mode=mode, cost_index=0.0))
    for name in ("W", "IOP", "IFLAG", "segment_burn", "segment_time", "weight"):
        assert np.array_equal(getattr(base, name), getattr(zero, name)), name
    assert (zero.burn_evaluations, zero.two_percent_kept) == (base.burn_evaluations, base.two_percent_kept)
    if mode == "1982":
        assert (zero.burn_evaluations, zero.two_percent_kept) == (28509, 31)
        assert zero.departure_weight == pytest.approx(11784.3644, abs=1e-4)


def test_the_2_percent_rule_is_continuous_at_cost_index_0(sample_plan):
    # F-89: the rule compares burns, so the smallest cost index keeps the report's plan.
    tiny = fuelplan.plan(dataclasses.replace(SAMPLE, cost_index=1e-9))
    assert np.array_equal(tiny.IOP[..., :-1][tiny.W[..., :-1] < 90000],
                          sample_plan.IOP[..., :-1][sample_plan.W[..., :-1] < 90000])
    assert tiny.departure_weight == pytest.approx(sample_plan.departure_weight, abs=1e-9)
    assert tiny.two_percent_kept == sample_plan.two_percent_kept


@pytest.mark.parametrize("ci", [100.0, 500.0, 2000.0])
def test_a_plan_at_a_cost_index_beats_the_extremes_in_its_own_objective(sweep, ci):
    # The plan at CI has the least fuel + CI x time of the three (checked by hand from each
    # plan's fuel and times, not from the core's cost array).
    p = costindex.plan_cost_index(SAMPLE, ci)
    least_fuel, fastest = sweep.points[0].plan, sweep.points[-1].plan
    assert _j(p, ci) <= _j(least_fuel, ci) + 1e-9
    assert _j(p, ci) <= _j(fastest, ci) + 1e-9
    # the weights are still from the burns, not the cost: W(1,1,1) - W(1,1,P) is within 0.5%
    # of the burns flown forward from W(1,1,1) (E.1.3 item 11; 0.35% at CI = 0), where the
    # cost to go would be larger by CI x time (over 1,000 lb at CI = 1,000 lb/h)
    assert p.fuel == pytest.approx(float(np.sum(p.segment_burn)), rel=0.005)
    assert p.arrival_weight == SAMPLE.landing_weight


def test_no_plan_of_the_sweep_is_dominated(sweep):
    pts = sweep.points
    for a in pts:
        for b in pts:
            worse = a.fuel_lb >= b.fuel_lb and a.time_min >= b.time_min
            strictly = a.fuel_lb > b.fuel_lb or a.time_min > b.time_min
            assert not (worse and strictly), (a, b)


def test_time_does_not_increase_and_fuel_does_not_fall_with_the_cost_index(sweep):
    ci = [p.cost_index for p in sweep.points]
    assert ci == sorted(ci) and ci[0] == 0.0 and ci[-1] == costindex.CI_MINIMUM_TIME
    assert all(a.time_min >= b.time_min for a, b in zip(sweep.points, sweep.points[1:]))
    assert all(a.fuel_lb <= b.fuel_lb for a, b in zip(sweep.points, sweep.points[1:]))


def test_sigma_1_is_the_most_economical_and_sigma_0_the_fastest(sweep):
    # CI = 0 is sigma = 1, the report's minimum fuel; CI_MINIMUM_TIME stands for sigma = 0.
    fuel = [p.fuel_lb for p in sweep.points]
    time = [p.time_min for p in sweep.points]
    assert fuel[0] == min(fuel) and time[-1] == min(time)
    assert sweep.points[0].fuel_lb == pytest.approx(11784.3644 - 11250.0, abs=1e-4)
    assert len(sweep.distinct) >= 5                       # the plans do change along the sweep
    assert all(p > 0 for p in sweep.marginal_price())     # a minute saved costs fuel


# --- a fixed arrival time ---

def test_arrival_time_is_the_least_fuel_in_time(sweep):
    asked = 0.5 * (sweep.points[0].time_min + sweep.points[-1].time_min)
    a = costindex.plan_arrival_time(SAMPLE, asked)
    assert a.achieved_min <= asked
    assert a.achieved_min == pytest.approx(a.plan.time_min)
    # a slightly smaller cost index arrives too late: none of less fuel arrives in time
    later = costindex.plan_cost_index(SAMPLE, a.cost_index * (1 - 1e-4))
    assert later.time_min > asked
    assert later.fuel <= a.plan.fuel
    # every plan of the sweep that arrives in time burns at least as much
    assert all(p.fuel_lb >= a.plan.fuel - 1e-9 for p in sweep.points if p.time_min <= asked)


def test_arrival_earlier_than_the_fastest_names_the_reachable_range(sweep):
    tmin, t0 = sweep.points[-1].time_min, sweep.points[0].time_min
    with pytest.raises(fuelplan.FlightInputError) as exc:
        costindex.plan_arrival_time(SAMPLE, tmin - 1.0)
    text = str(exc.value)
    assert text.startswith("arrival_time:") and f"{tmin:.2f}" in text and f"{t0:.2f}" in text


def test_arrival_later_than_the_least_fuel_plan_gives_it_with_a_note(sweep):
    a = costindex.plan_arrival_time(SAMPLE, sweep.points[0].time_min + 10.0)
    assert a.cost_index == 0.0 and a.plan.fuel == pytest.approx(sweep.points[0].fuel_lb)
    assert "before" in a.note


# --- inputs and the command line ---

def test_flight_file_keys():
    text = SAMPLE_FILE.read_text().replace('mode = "1982"', 'mode = "1982"\ncost_index = 250.0\narrival_time = 78.5')
    f = parse_flight(text)
    assert (f.cost_index, f.arrival_time) == (250.0, 78.5)
    bad = SAMPLE_FILE.read_text().replace('mode = "1982"', 'mode = "1982"\ncost_index = -3.0')
    with pytest.raises(fuelplan.FlightInputError, match="cost_index"):
        parse_flight(bad)


def test_restricted_move_refuses_a_cost_index():
    handbook = load_flight(FIXTURES / "flights" / "handbook_300nmi.toml")
    from fuelplan.section7 import plan_restricted_move

    with pytest.raises(fuelplan.FlightInputError, match="cost_index"):
        plan_restricted_move(dataclasses.replace(handbook, cost_index=100.0))


def test_cli_plan_cost_index_and_arrival(capsys):
    assert main(["plan", str(SAMPLE_FILE), "--cost-index", "300", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["cost_index"] == 300.0 and doc["fuel_lb"] > 534.36 and doc["time_min"] < 82.47
    assert main(["plan", str(SAMPLE_FILE), "--arrival-time", "76"]) == 0
    out = capsys.readouterr().out
    assert "ARRIVAL TIME ASKED 76.00 MIN, ACHIEVED" in out and "TIME EN ROUTE" in out


def test_cli_unreachable_arrival_exits_2_with_one_line():
    run = subprocess.run([sys.executable, "-m", "fuelplan", "plan", str(SAMPLE_FILE), "--arrival-time", "30"],
                         capture_output=True, text=True)
    assert run.returncode == 2
    assert len(run.stderr.splitlines()) == 1 and "arrival_time" in run.stderr and "reachable" in run.stderr


def test_cli_tradeoff_json(capsys, tmp_path):
    assert main(["tradeoff", str(SAMPLE_FILE), "--json", "--points", "6"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert len(doc) == 6 and all(set(d) == {"cost_index", "fuel_lb", "time_min"} for d in doc)
    out = tmp_path / "tradeoff.png"
    assert main(["tradeoff", str(SAMPLE_FILE), "--points", "6", "--plot", str(out)]) == 0
    assert out.stat().st_size > 0 and "price of a minute saved" in capsys.readouterr().out


def test_cli_plan_sigma_is_the_documented_cost_index(capsys):
    # F-80: sigma = 0.8 is CI = 2204.62 x 0.2/0.8 = 551.16 lb/h
    assert main(["plan", str(SAMPLE_FILE), "--sigma", "0.8", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["cost_index"] == pytest.approx(1000.0 / 0.45359237 * 0.2 / 0.8, rel=1e-12)
    assert main(["plan", str(SAMPLE_FILE), "--sigma", "0", "--json"]) == 0
    fastest = json.loads(capsys.readouterr().out)
    assert fastest["cost_index"] == costindex.CI_MINIMUM_TIME

