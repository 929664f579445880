"""Issue 15: every malformed input the fuzzing campaign found is refused with exit status 2
and one line naming the key (the command line), or a FlightInputError naming it (the API).
The cases are the issue's list, one parametrized case each; they run in-process."""

import math
import re
from pathlib import Path

import numpy as np
import pytest

import fuelplan
from fuelplan import FlightInputError
from fuelplan.cli import main
from fuelplan.flight import Update, Waypoint, plan
from fuelplan.flightfile import load_flight, parse_flight

from conftest import FIXTURES

SAMPLE = (FIXTURES / "flights" / "appendix_d.toml").read_text()
HANDBOOK = (FIXTURES / "flights" / "handbook_300nmi.toml").read_text()
AIRCRAFT = (FIXTURES / "aircraft" / "king_air_200.toml").read_text()
BIG = "1" + "0" * 399  # a 400-digit integer


def _sub(text, old, new, count=1):
    assert old in text, old
    return text.replace(old, new, count)


def _nth(text, old, new, n):
    """Replace the n-th (from 0) occurrence of ``old``."""
    parts = text.split(old)
    assert len(parts) > n + 1, old
    return old.join(parts[:n + 1]) + new + old.join(parts[n + 1:])


def _aircraft(tmp_path, old, new, text=AIRCRAFT):
    path = tmp_path / "ac.toml"
    path.write_text(_sub(text, old, new))
    return _sub(SAMPLE, 'aircraft = "king_air_200"', f'aircraft = "{path}"')


def _constants_as(value):
    """The aircraft file with ``constants = value`` in place of its [constants] table."""
    head, tail = AIRCRAFT.split("[constants]")
    tail = tail[tail.index("[max_fuel_flow.takeoff]"):]
    return head + f"constants = {value}\n" + tail


def _max_fuel_flow_as(value):
    head = AIRCRAFT[:AIRCRAFT.index("# Maximum fuel flow A1")]
    return _sub(head, "[constants]", f"max_fuel_flow = {value}\n\n[constants]")


# (id, how to make the flight file text or bytes, the key the message must name)
FILE_CASES = [
    # 1. bytes that are not UTF-8; a BOM is accepted (below)
    ("latin1-byte", lambda t: _sub(SAMPLE, "SAMPLE FLIGHT", "SAMPLE FL\xc9GHT").encode("latin-1"), "flight"),
    ("utf16", lambda t: SAMPLE.encode("utf-16"), "flight"),
    ("flipped-byte", lambda t: SAMPLE.encode()[:900] + b"\xff" + SAMPLE.encode()[901:], "flight"),
    ("aircraft-binary", lambda t: _sub(SAMPLE, 'aircraft = "king_air_200"', f'aircraft = "{t / "ac.toml"}"'),
     "aircraft"),
    # 2. paths
    ("aircraft-directory", lambda t: _sub(SAMPLE, 'aircraft = "king_air_200"', f'aircraft = "{t}"'), "aircraft"),
    ("aircraft-empty", lambda t: _sub(SAMPLE, 'aircraft = "king_air_200"', 'aircraft = ""'), "aircraft"),
    ("aircraft-dot", lambda t: _sub(SAMPLE, 'aircraft = "king_air_200"', 'aircraft = "."'), "aircraft"),
    ("aircraft-long-name", lambda t: _sub(SAMPLE, 'aircraft = "king_air_200"', f'aircraft = "{"a" * 5000}"'),
     "aircraft"),
    ("aircraft-long-component", lambda t: _sub(SAMPLE, 'aircraft = "king_air_200"', f'aircraft = "{"A" * 1000}"'),
     "aircraft"),  # fuzz seed 5819: a name over 255 characters made Path.exists() raise
    ("aircraft-long-toml", lambda t: _sub(SAMPLE, 'aircraft = "king_air_200"', f'aircraft = "{"A" * 1000}.toml"'),
     "aircraft"),
    # 3. sizes allocated before the core checked them
    ("altitude-nodes-1e9", lambda t: _sub(SAMPLE, "altitude = 10\n", "altitude = 1000000000\n"), "nodes.altitude"),
    ("altitude-nodes-1e30", lambda t: _sub(SAMPLE, "altitude = 10\n", f"altitude = {10**30}\n"), "nodes.altitude"),
    ("altitude-nodes-2**63-1", lambda t: _sub(SAMPLE, "altitude = 10\n", f"altitude = {2**63 - 1}\n"),
     "nodes.altitude"),
    ("grid-memory", lambda t: _sub(_sub(_sub(SAMPLE, "altitude = 10\n", "altitude = 999\n"),
                                        "velocity = [135.0", "velocity = 99\nxvelocity = [135.0"),
                                   "distance = 10\n", "distance = 9999\n").replace("xvelocity", "#"), "nodes"),
    # 4. integers beyond float range
    ("ceiling-400-digits", lambda t: _sub(SAMPLE, "service_ceiling = 33000.0", f"service_ceiling = {BIG}"),
     "service_ceiling"),
    ("temperature-400-digits", lambda t: _sub(SAMPLE, "temperature = 5.5", f"temperature = {BIG}"),
     "waypoints[0].weather[0].temperature"),
    ("weight-400-digits", lambda t: _sub(SAMPLE, "landing_weight = 11250.0", f"landing_weight = {BIG}"),
     "landing_weight"),
    ("node-400-digits", lambda t: SAMPLE + f"\n[[updates]]\nnode = {BIG}\nweight = 11000.0\n", "updates[0].node"),
    # 5. wrong types
    ("updates-number", lambda t: _sub(SAMPLE, "[nodes]", "updates = [5]\n\n[nodes]"), "updates[0]"),
    ("updates-list", lambda t: _sub(SAMPLE, "[nodes]", "updates = [[5, 1.0]]\n\n[nodes]"), "updates[0]"),
    ("constants-string", lambda t: _aircraft(t, "", "", _constants_as('"x"')), "constants: 'x' should be a table"),
    ("constants-list", lambda t: _aircraft(t, "", "", _constants_as("[1, 2]")), "constants: [1, 2] should be a table"),
    ("constants-number", lambda t: _aircraft(t, "", "", _constants_as("5")), "constants: 5 should be a table"),
    ("max-fuel-flow-string", lambda t: _aircraft(t, "", "", _max_fuel_flow_as('"x"')),
     "max_fuel_flow: 'x' should be a table"),
    ("max-fuel-flow-phase-number", lambda t: _aircraft(t, "", "", _max_fuel_flow_as("{ climb = 5 }")),
     "max_fuel_flow.climb: 5 should be a table"),
    # 6. nesting
    ("nested-brackets", lambda t: SAMPLE + "\nx = " + "[" * 5000 + "]" * 5000 + "\n", "flight"),
    # NaN or negative numbers in a successful plan
    ("waypoint-1e-300", lambda t: _sub(SAMPLE, "distance = 54.0", "distance = 1e-300"), "waypoints[1].distance"),
    ("vne-1e308", lambda t: _aircraft(t, "VNE = 289.0", "VNE = 1e308"), "constants.VNE"),
    ("departure-weight-100", lambda t: SAMPLE.replace("[nodes]", "departure_weight = 100\n\n[nodes]", 1),
     "departure_weight"),
    ("update-weight-1", lambda t: SAMPLE + "\n[[updates]]\nnode = 3\nweight = 1.0\n", "updates[0].weight"),
    ("update-weight-1e308", lambda t: SAMPLE + "\n[[updates]]\nnode = 3\nweight = 1e308\n", "updates[0].weight"),
    ("update-weight-below-oew", lambda t: SAMPLE + "\n[[updates]]\nnode = 3\nweight = 7000.0\n", "updates[0].weight"),
    ("update-velocity-1e6", lambda t: SAMPLE + "\n[[updates]]\nnode = 3\nvelocity = 1e6\n", "updates[0].velocity"),
    ("update-velocity-30", lambda t: SAMPLE + "\n[[updates]]\nnode = 3\nvelocity = 30.0\n", "updates[0].velocity"),
    ("update-velocity-400", lambda t: SAMPLE + "\n[[updates]]\nnode = 3\nvelocity = 400.0\n", "updates[0].velocity"),
    ("update-altitude-minus-50000", lambda t: SAMPLE + "\n[[updates]]\nnode = 3\naltitude = -50000.0\n",
     "updates[0].altitude"),
    ("update-altitude-100000", lambda t: SAMPLE + "\n[[updates]]\nnode = 3\naltitude = 100000.0\n",
     "updates[0].altitude"),
    # meaningless input
    ("wind-1000", lambda t: _sub(SAMPLE, "wind_speed = 30.0", "wind_speed = 1000.0"), "waypoints[0].weather[0].wind_speed"),
    ("wind-1e200", lambda t: _sub(SAMPLE, "wind_speed = 30.0", "wind_speed = 1e200"), "waypoints[0].weather[0].wind_speed"),
    ("temperature-minus-459", lambda t: re.sub(r"temperature = -?[\d.]+", "temperature = -459.0", SAMPLE),
     "waypoints[0].weather[0].temperature"),
    ("temperature-200", lambda t: re.sub(r"temperature = -?[\d.]+", "temperature = 200.0", SAMPLE),
     "waypoints[0].weather[0].temperature"),
    ("weather-altitude-1e30", lambda t: _sub(SAMPLE, "altitude = 35000.0", "altitude = 1e30"),
     "waypoints[0].weather[2].altitude"),
    ("departure-minus-50000", lambda t: _sub(SAMPLE, "departure = { altitude = 5000.0",
                                             "departure = { altitude = -50000.0"), "departure.altitude"),
    ("heading-400", lambda t: _sub(SAMPLE, "heading = 120.0", "heading = 400.0"), "waypoints[1].heading"),
    ("landing-above-mtow", lambda t: _sub(SAMPLE, "landing_weight = 11250.0", "landing_weight = 20000.0"),
     "landing_weight"),
    ("k1-negative", lambda t: _aircraft(t, "K1 = 0.0256014", "K1 = -12345.0"), "constants.K1"),
    ("k1-zero", lambda t: _aircraft(t, "K1 = 0.0256014", "K1 = 0.0"), "constants.K1"),
    ("k2-zero", lambda t: _aircraft(t, "K2 = 0.04241259", "K2 = 0.0"), "constants.K2"),
    ("k15-negative", lambda t: _aircraft(t, "K15 = 0.0000002692", "K15 = -0.0000002692"), "constants.K15"),
    ("k16-zero", lambda t: _aircraft(t, "K16 = 0.080443", "K16 = 0.0"), "constants.K16"),
    # messages that lost the field
    ("temperature-inf", lambda t: _nth(SAMPLE, "temperature = -25.0", "temperature = inf", 0),
     "waypoints[2].weather[1].temperature"),
    ("departure-altitude-nan", lambda t: _sub(SAMPLE, "departure = { altitude = 5000.0",
                                              "departure = { altitude = nan"), "departure.altitude"),
    ("velocity-node-nan", lambda t: _sub(SAMPLE, "175.0, 190.0", "175.0, nan"), "nodes.velocity[3]"),
    ("mode-100k", lambda t: _sub(SAMPLE, 'mode = "1982"', f'mode = "{"A" * 100000}"'), "mode"),
]


@pytest.mark.parametrize("make, key", [c[1:] for c in FILE_CASES], ids=[c[0] for c in FILE_CASES])
def test_plan_refuses_with_status_2_and_one_line(tmp_path, capsys, make, key):
    (tmp_path / "ac.toml").write_bytes(b"\x00\x01\xfe\xff binary")
    content = make(tmp_path)
    path = tmp_path / "flight.toml"
    (path.write_bytes if isinstance(content, bytes) else path.write_text)(content)
    assert main(["plan", str(path), "--json"]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    assert err.count("\n") == 1 and err.startswith("fuelplan: error: "), err
    assert key in err, err
    assert len(err) < 600, err


def test_the_lines_are_the_files(tmp_path, capsys):
    """The message names the line of the key in the file."""
    text = _nth(SAMPLE, "temperature = -25.0", "temperature = inf", 0)
    line = text.splitlines().index(next(ln for ln in text.splitlines() if "temperature = inf" in ln)) + 1
    path = tmp_path / "f.toml"
    path.write_text(text)
    assert main(["plan", str(path)]) == 2
    assert f"f.toml, line {line})" in capsys.readouterr().err


@pytest.mark.parametrize("argv, key", [
    (["plan", "{dir}"], "flight"),
    (["plan", "{long}"], "flight"),
    (["plan", "{sample}", "--plot", "{dir}/missing/x.png"], "plot"),
    (["plan", "{sample}", "--plot", "{dir}/x.xyz"], "plot"),
    (["compare-methods", "{handbook}", "--plot", "{dir}/x.xyz"], "plot"),
    (["compare-methods", "{handbook}", "--plane", "1000000x1000000"], "plane"),
    (["compare-methods", "{handbook}", "--profile", "{dir}/empty.csv"], "handbook table"),
    (["compare-methods", "{handbook}", "--profile", "{dir}/ragged.csv"], "line 3"),
    (["compare-methods", "{handbook}", "--profile", "{dir}/nan.csv"], "altitude_ft"),
    (["fit-ridge", "{dir}/empty.csv"], "handbook table"),
    (["fit-ridge", "{dir}/ragged.csv"], "line 3"),
    (["fit-ridge", "--points", "3000000000"], "points"),
    (["fit-ridge", "--points", "nan"], "points"),
    (["plan", "{sample}", "--memory-limit", "1k"], "nodes"),
    (["plan", "{sample}", "--memory-limit", "x"], "memory-limit"),
])
def test_paths_sizes_and_csvs_refused_with_one_line(tmp_path, capsys, argv, key):
    (tmp_path / "empty.csv").write_text("")
    (tmp_path / "ragged.csv").write_text("distance_nmi,altitude_ft,velocity_kt\n0,1000,120\n10,2000\n")
    (tmp_path / "nan.csv").write_text("distance_nmi,altitude_ft,velocity_kt\n10,1000,120\n20,nan,130\n")
    sub = {"dir": str(tmp_path), "long": "x" * 5000 + ".toml",
           "sample": str(FIXTURES / "flights" / "appendix_d.toml"),
           "handbook": str(FIXTURES / "flights" / "handbook_300nmi.toml")}
    assert _run([a.format(**sub) for a in argv]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    assert key in err, err


def _run(argv):
    """main's status, argparse's refusals (SystemExit) included."""
    try:
        return main(argv)
    except SystemExit as exc:
        return exc.code


def test_huge_and_endless_files_are_refused(tmp_path, capsys):
    big = tmp_path / "big.toml"
    with big.open("wb") as fh:
        fh.truncate(17 << 20)  # sparse: 17 MiB of zero bytes, past the 16 MiB an input may have
    for path in [big] + ([Path("/dev/zero")] if Path("/dev/zero").exists() else []):
        assert main(["plan", str(path)]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "too large" in err


def test_a_bom_is_accepted(tmp_path, capsys):
    path = tmp_path / "bom.toml"
    path.write_bytes(b"\xef\xbb\xbf" + SAMPLE.encode())
    assert main(["plan", str(path), "--json"]) == 0


def test_restricted_move_warns_of_updates_and_nodes(tmp_path, capsys):
    path = tmp_path / "f.toml"
    path.write_text(HANDBOOK + "\n[[updates]]\nnode = 3\nweight = 11500.0\n")
    assert main(["plan", str(path), "--method", "restricted-move", "--json"]) == 0
    err = capsys.readouterr().err
    assert "ignores [[updates]]" in err and "[nodes]" not in err  # 10 x 10 x 19 is the plane's
    path.write_text(SAMPLE)
    assert main(["plan", str(path), "--method", "restricted-move", "--json"]) == 0
    assert "ignores [nodes]" in capsys.readouterr().err


# ---- the Python API ----------------------------------------------------------------------

@pytest.fixture(scope="module")
def sample():
    return load_flight(FIXTURES / "flights" / "appendix_d.toml")


def _replace(f, **kw):
    import dataclasses

    return dataclasses.replace(f, **kw)


API_CASES = [
    ("title-none", lambda f: _replace(f, title=None), "title"),
    ("mode-list", lambda f: _replace(f, mode=["x"]), "mode"),
    ("waypoints-none", lambda f: _replace(f, waypoints=None), "waypoints"),
    ("weather-none", lambda f: Waypoint(0, 0, 0, None), "weather"),
    ("plan-none", lambda f: plan(None), "flight"),
    ("updates-none", lambda f: plan(f, updates=None), "updates"),
    ("updates-list-none", lambda f: plan(f, updates=[None]), "updates[0]"),
    ("updates-ndarray", lambda f: plan(f, updates=np.array([])), "updates"),
    ("load-flight-none", lambda f: load_flight(None), "flight"),
    ("load-aircraft-empty", lambda f: fuelplan.load_aircraft(""), "aircraft"),
    ("parse-flight-bytes", lambda f: parse_flight(b"x"), "flight"),
    ("segment-burn-shapes", lambda f: fuelplan.segment_burn(f.aircraft, [1, 2], [1, 2, 3], 200, 200, 60, 11000,
                                                            0.002), "shapes"),
    ("compare-plane-short", lambda f: __import__("fuelplan.section7").section7.compare_methods(f, plane=(3,)),
     "plane"),
    ("restricted-plane-huge", lambda f: __import__("fuelplan.section7").section7.plan_restricted_move(
        f, (10**6, 10**6)), "plane[0]"),
    ("fit-ridge-nan", lambda f: __import__("fuelplan.section7").section7.fit_ridge(points=math.nan), "points"),
    ("max-fuel-flow-60000", lambda f: fuelplan.max_fuel_flow(f.aircraft, 60000.0), "h"),
    ("isa-density-200000", lambda f: fuelplan.isa_density(200000.0), "h"),
    ("pressure-altitude-minus-1000", lambda f: fuelplan.pressure_altitude(-1000.0), "temperature"),
    ("raw-burn-negative", lambda f: fuelplan.segment_burn(f.aircraft, 30000, 0, 200, 200, 120, 11000, 0.0015,
                                                          idle_floor=False), "burn"),
    ("plan-memory", lambda f: plan(_replace(f, altitude_nodes=999, velocity_nodes=99, distance_nodes=9999)),
     "needs"),
    ("update-above-mtow", lambda f: plan(f, updates=[Update(3, weight=13000.0)]), "updates[0].weight"),
    ("update-node-beyond-p", lambda f: plan(f, updates=[Update(11, weight=11000.0)]), "updates[0].node"),
    ("departure-weight-below-oew", lambda f: plan(f, departure_weight=7000.0), "departure_weight"),
]


@pytest.mark.parametrize("call, key", [c[1:] for c in API_CASES], ids=[c[0] for c in API_CASES])
def test_api_refuses_with_a_flight_input_error(sample, call, key):
    with pytest.raises(FlightInputError) as info:
        call(sample)
    assert key in str(info.value)


def test_segment_burn_of_a_steep_descent_is_the_idle_flow(king_air):
    """Table 2-1: idle flow is the floor of every burn (the planner's F-14): WFIDLE T."""
    b = fuelplan.segment_burn(king_air, 30000, 0, 200, 200, 120.0, 11000, 0.0015)
    assert b == pytest.approx(0.067 * 120.0, rel=1e-15)


# ---- apple2: every bad answer re-prompts ---------------------------------------------------

ANSWERS = (FIXTURES / "appendix_d" / "answers_as_run.txt").read_text()


def _session(answers, monkeypatch, capsys):
    import io

    monkeypatch.setattr("sys.stdin", io.StringIO(answers))
    rc = main(["apple2"])
    out, err = capsys.readouterr()
    assert "Traceback" not in err
    return rc, out, err


@pytest.mark.parametrize("old, new", [
    ("\n10,10,10,5\n", "\n10,nan,10,5\n10,10,10,5\n"),
    ("\n10,10,10,5\n", "\ninf,10,10,5\n10,10,10,5\n"),
    ("\n10,10,10,5\n", "\n10,10,1e400,5\n10,10,10,5\n"),
    ("\n10,10,10,5\n", "\n10,10,1000000000,5\n10,10,10,5\n"),
    ("\n10,10,10,5\n", "\n999,99,9999,5\n10,10,10,5\n"),        # the memory budget
    ("\n10,10,10,5\n", "\n10.5,10,10,5\n10,10,10,5\n"),
    ("\n40.,3.,0.\n3\n", "\n40.,3.,0.\n0\n-5\n3\n"),             # weather counts
    ("\n40.,3.,0.\n", "\n400.,3.,0.\n40.,3.,0.\n"),              # heading
    ("\n11250.\n", "\n20000.\n11250.\n"),                         # above MTOW
    ("\n15000.,90.,30.,5.5\n", "\n15000.,90.,3000.,5.5\n15000.,90.,30.,-459.\n15000.,90.,30.,5.5\n"),
    ("\n33000.,5000.,135.,5000.,135.\n", "\n33000.,50000.,135.,5000.,135.\n33000.,5000.,135.,5000.,135.\n"),
    ("\nSAMPLE FLIGHT\n", "\n" + "X" * 100000 + "\n"),
])
def test_apple2_reprompts_on_every_bad_answer(monkeypatch, capsys, old, new):
    rc, out, err = _session(_sub(ANSWERS, old, new), monkeypatch, capsys)
    assert rc == 0, err
    assert "ENTER AGAIN" in err or "X" * 25 in out
    line = next(ln for ln in out.splitlines() if ln.startswith("DEPARTURE WEIGHT="))
    assert abs(float(line.split("=")[1]) - 11784.3645) < 0.1  # Table D-1's


def test_apple2_update_yes_then_no_update(monkeypatch, capsys):
    answers = ANSWERS.rstrip("\n").rsplit("\n", 1)[0] + "\nY\nN\n1\n"   # UPDATE? Y, no departure weight, end
    rc, out, err = _session(answers, monkeypatch, capsys)
    assert rc == 0 and "NO UPDATE GIVEN" in err


def test_apple2_update_answers_reprompt(monkeypatch, capsys):
    answers = (ANSWERS.rstrip("\n").rsplit("\n", 1)[0]
               + "\nY\nY\n100\n11700\n5\nY\n1e308\n11000\nnan\n20000\n400\n200\n1\n")
    rc, out, err = _session(answers, monkeypatch, capsys)
    assert rc == 0, err
    assert err.count("ENTER AGAIN") == 4 and "UPDATED ARRIVAL WEIGHT" in out


def test_apple2_end_of_input_is_one_line(monkeypatch, capsys):
    rc, out, err = _session("SAMPLE\n33000.\n", monkeypatch, capsys)
    assert rc == 1 and err.strip().splitlines()[-1].startswith("fuelplan apple2: end of input")


# ---- the CSV of actuals (logbook, issue 13) through the same rules --------------------------

@pytest.mark.parametrize("text, key", [
    ("distance_nmi,time_min,fuel_used_lb,wind_direction_deg,wind_speed_kt\n0,0,0,90,1000\n", "wind_speed_kt"),
    ("distance_nmi,time_min,fuel_used_lb,altitude_ft\n0,0,0,1e30\n", "altitude_ft"),
    ("distance_nmi,time_min,fuel_used_lb,wind_direction_deg,wind_speed_kt\n0,0,0,400,10\n", "wind_direction_deg"),
    ("distance_nmi,time_min,fuel_used_lb,temperature_c\n0,0,0,90\n", "temperature_c"),
    ("distance_nmi,time_min,fuel_used_lb\n0,0," + "9" * 400 + "\n", "fuel_used_lb"),
])
def test_actuals_bounds(text, key):
    from fuelplan import logbook

    with pytest.raises(FlightInputError, match=key + r": .* at row 2, column " + key):
        logbook.parse_actuals(text, "a.csv")


def test_actuals_file_not_utf8(tmp_path):
    from fuelplan import logbook

    path = tmp_path / "a.csv"
    path.write_bytes(b"distance_nmi,time_min,fuel_used_lb\n0,0,\xff\n")
    with pytest.raises(FlightInputError, match="actuals .*not UTF-8"):
        logbook.read_actuals(path)
