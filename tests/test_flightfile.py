"""Flight files (TOML): the sample, and refusals naming the key and line."""

import json
import subprocess
import sys

import pytest

import fuelplan
from fuelplan.flightfile import load_flight, parse_flight

from conftest import FIXTURES

SAMPLE = FIXTURES / "flights" / "appendix_d.toml"


def _fuelplan(*args, stdin=None):
    return subprocess.run([sys.executable, "-m", "fuelplan", *args], capture_output=True, text=True,
                          stdin=stdin, timeout=120)


def test_sample_file_matches_the_answers(table_d1):
    flight = load_flight(SAMPLE)
    assert flight.title == table_d1["title"]
    assert flight.service_ceiling == table_d1["service_ceiling"]
    assert [w.distance for w in flight.waypoints] == [w["distance"] for w in table_d1["waypoints"]]


def test_plan_json_equals_replay_json():
    a = _fuelplan("plan", str(SAMPLE), "--json")
    b = _fuelplan("replay", "--json")
    assert a.returncode == 0 and b.returncode == 0, a.stderr + b.stderr
    ja, jb = json.loads(a.stdout), json.loads(b.stdout)
    assert ja == jb
    assert {"path", "segments", "arrival_weight", "departure_weight", "burn_evaluations",
            "iop", "iflag"} <= set(ja)
    assert set(ja["path"][0]) == {"distance", "altitude_node", "velocity_node", "density_altitude",
                                  "pressure_altitude", "tas"}
    assert {"d1", "d2", "v1", "v2", "h1", "h2", "burn"} <= set(ja["segments"][0])


def _text(**replace):
    text = SAMPLE.read_text()
    for old, new in replace.items():
        assert old in text
        text = text.replace(old, new, 1)
    return text


def _line_of(text, needle):
    return next(n for n, line in enumerate(text.splitlines(), 1) if needle in line)


def test_unknown_key_names_key_and_line():
    text = _text(**{"landing_weight = 11250.0": "landing_weight = 11250.0\nfuel_price = 5.0"})
    with pytest.raises(fuelplan.FlightInputError, match=rf"fuel_price: unknown key .*line {_line_of(text, 'fuel_price')}"):
        parse_flight(text, "f.toml")


def test_missing_key_is_named():
    text = _text(**{"landing_weight = 11250.0\n": ""})
    with pytest.raises(fuelplan.FlightInputError, match="landing_weight: missing key"):
        parse_flight(text, "f.toml")


def test_wrong_type_names_key_and_line():
    text = _text(**{"service_ceiling = 33000.0": 'service_ceiling = "high"'})
    with pytest.raises(fuelplan.FlightInputError, match=rf"service_ceiling: 'high' should be a number .*line {_line_of(text, 'service_ceiling')}"):
        parse_flight(text, "f.toml")


def test_negative_weight_is_refused():
    text = _text(**{"landing_weight = 11250.0": "landing_weight = -5.0"})
    with pytest.raises(fuelplan.FlightInputError, match=r"landing_weight: -5.0 must be above the operating empty weight OEW = 7755 lb .*\(f.toml, line \d+\)"):
        parse_flight(text, "f.toml")


def test_negative_wind_speed_in_a_waypoint_names_the_waypoint():
    text = _text(**{"wind_speed = 55.0": "wind_speed = -55.0"})
    with pytest.raises(fuelplan.FlightInputError, match=r"waypoints\[1\]\.weather\[0\]\.wind_speed: -55.0 must not be negative"):
        parse_flight(text, "f.toml")


def test_cli_bad_input_exits_2_with_one_line(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(_text(**{"landing_weight = 11250.0": "landing_weight = 7000.0"}))
    run = _fuelplan("plan", str(bad))
    assert run.returncode == 2
    assert run.stderr.count("\n") == 1 and "Traceback" not in run.stderr
    assert "landing_weight" in run.stderr and "OEW" in run.stderr


def test_cli_missing_file_exits_2():
    run = _fuelplan("plan", "no/such/flight.toml")
    assert run.returncode == 2 and "no file" in run.stderr


def test_tables_json_schema():
    run = _fuelplan("tables", "--json")
    assert run.returncode == 0
    rows = json.loads(run.stdout)
    assert len(rows) == 54 + 59
    assert set(rows[0]) == {"table", "rpm", "h", "v", "fb_ref", "fb_cal_printed", "fb_cal"}
    assert set(rows[-1]) == {"table", "rpm", "mp", "h", "v", "fb_ref", "fb_cal_printed", "fb_cal"}
    assert {r["table"] for r in rows} == {"B-2", "B-4"}


def test_help_lists_every_command():
    run = _fuelplan("--help")
    assert run.returncode == 0
    for cmd in ("replay", "apple2", "plan", "tables"):
        assert cmd in run.stdout


def test_apple2_ends_cleanly_on_end_of_input():
    run = subprocess.run([sys.executable, "-m", "fuelplan", "apple2"], input="SAMPLE\n33000.,5000.\n",
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 1
    assert "end of input" in run.stderr and "Traceback" not in run.stderr


def test_apple2_reprompts_for_landing_weight_at_or_below_empty_weight():
    answers = (FIXTURES / "appendix_d" / "answers_as_run.txt").read_text()
    answers = answers.replace("\n11250.\n", "\n7000.\n11250.\n", 1)
    run = subprocess.run([sys.executable, "-m", "fuelplan", "apple2"], input=answers,
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
    assert "OPERATING EMPTY WEIGHT" in run.stderr
    line = next(ln for ln in run.stdout.splitlines() if ln.startswith("DEPARTURE WEIGHT="))
    assert abs(float(line.split("=")[1]) - 11784.3645) < 0.1  # the printed Table D-1 value


def test_apple2_reprompts_for_nodes_not_increasing_and_too_many_waypoints():
    answers = (FIXTURES / "appendix_d" / "answers_as_run.txt").read_text()
    answers = answers.replace("\n10,10,10,5\n", "\n10,10,4,5\n10,10,10,5\n", 1)
    answers = answers.replace("\n135.,155.,175.,190.,200.,210.,220.,230.,250.,270.\n",
                              "\n135.,155.,150.,190.,200.,210.,220.,230.,250.,270.\n"
                              "135.,155.,175.,190.,200.,210.,220.,230.,250.,270.\n", 1)
    run = subprocess.run([sys.executable, "-m", "fuelplan", "apple2"], input=answers,
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
    assert "WAYPOINTS MUST BE 2 TO NO. OF DIST.NODES" in run.stderr
    assert "VELOCITY NODES MUST BE STRICTLY INCREASING" in run.stderr
    assert "OPTIMUM PATH FUEL BURN" in run.stdout
