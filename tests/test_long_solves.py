"""Issue 15: a long solve shows its progress and stops cleanly, through the core's control
array (fortran/dynamic_program.f90 CTL_*): the caller sets the cancel flag, the core stops at
its next state. Nothing here is timed; the interrupted solve would take tens of seconds."""

import _thread
import dataclasses
import threading

import pytest

import fuelplan
from fuelplan import PlanCancelledError, flight as flight_module
from fuelplan.flight import Progress, evaluation_bound, plan

from conftest import FIXTURES

SAMPLE = fuelplan.load_flight(FIXTURES / "flights" / "appendix_d.toml")
#: 600 x 60 x 8 nodes: about 30 s of solving on the 2-core machine, 36,000 states a stage.
LONG = dataclasses.replace(SAMPLE, altitude_nodes=600, velocity_nodes=60, distance_nodes=8)


def test_the_core_has_a_control_array():
    assert flight_module.CONTROL_SIZE == 5
    assert evaluation_bound(600, 60, 8) > flight_module.LONG_SOLVE > evaluation_bound(10, 10, 10)


def test_a_cancel_event_set_before_stops_the_core_at_its_first_state():
    stop = threading.Event()
    stop.set()
    with pytest.raises(PlanCancelledError, match=r"stopped in stage 2 of 7 \(Section 4.3 step 3\)"):
        plan(LONG, cancel=stop)


def test_progress_reports_every_stage_and_the_plan_is_unchanged(monkeypatch):
    monkeypatch.setattr(flight_module, "PROGRESS_AFTER", 0.0)
    seen = []
    result = plan(SAMPLE, progress=seen.append)
    # the final report: all P - 1 = 9 stages of the sample done, not stopped; the last stage
    # solved, stage 2, has the departure's one state (Section 4.3 step 3)
    assert seen and seen[-1] == Progress(9, 9, 1, 1, seen[-1].elapsed, True, False)
    assert result.departure_weight == pytest.approx(11784.3645, abs=2e-4)  # Table D-1


def test_ctrl_c_stops_a_long_solve():
    timer = threading.Timer(0.5, _thread.interrupt_main)
    seen = []
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            plan(LONG, progress=seen.append)
    finally:
        timer.cancel()
    assert not seen or (seen[-1].done and seen[-1].stopped and seen[-1].stage < seen[-1].stages)


def test_cli_ctrl_c_exits_130_with_one_line(tmp_path, capsys):
    from fuelplan.cli import main

    text = (FIXTURES / "flights" / "appendix_d.toml").read_text()
    text = text.replace("altitude = 10\n", "altitude = 600\n", 1).replace("distance = 10\n", "distance = 8\n", 1)
    text = text.replace("velocity = [135.0, 155.0, 175.0, 190.0, 200.0, 210.0, 220.0, 230.0, 250.0, 270.0]",
                        "velocity = 60")
    path = tmp_path / "long.toml"
    path.write_text(text)
    timer = threading.Timer(0.5, _thread.interrupt_main)
    timer.start()
    try:
        assert main(["plan", str(path), "--json"]) == 130
    finally:
        timer.cancel()
    out, err = capsys.readouterr()
    assert out == "" and err.splitlines()[-1] == "fuelplan: interrupted"
