"""Section 5, the in-flight update: a hand calculation of one updated segment."""

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from fuelplan.flight import Update

from conftest import FIXTURES, read_toml

KT = 6076.1155 / 3600


def _fit(weather, variation):
    """Section 3.3 by hand: least-squares lines of WN, WE, Temp in density altitude."""
    h = np.array([w["altitude"] for w in weather])
    d = np.radians([w["wind_direction"] + variation for w in weather])
    v = np.array([w["wind_speed"] for w in weather])
    t = np.array([w["temperature"] for w in weather])
    lines = [np.polyfit(h, y, 1) for y in (v * np.cos(d), v * np.sin(d), t)]
    return [(b, a) for a, b in lines]  # (intercept, slope) of WN, WE, Temp


def _node(fit, h):
    (wn0, wn1), _, (t0, t1) = fit
    temp = t0 + t1 * h
    hp = (temp - 59.0) / -0.003566
    rho = 1.233 / (459.67 + temp) * (1 - 0.00000687 * hp) ** 5.2563
    return rho, wn0 + wn1 * h  # 1982 mode: the north component is the headwind (F-11)


def test_updated_weight_at_node_5_by_hand(sample_plan, king_air):
    flight_doc = read_toml(FIXTURES / "flights" / "appendix_d.toml")
    wp3, wp4 = flight_doc["waypoints"][2], flight_doc["waypoints"][3]
    f3 = _fit(wp3["weather"], wp3["variation"])
    f4 = _fit(wp4["weather"], wp4["variation"])
    frac = (151.0 - 113.0) / (265.0 - 113.0)
    f6 = [tuple(a + frac * (b - a) for a, b in zip(p, q)) for p, q in zip(f3, f4)]

    upd = sample_plan.update([Update(node=5, weight=11500.0)])
    # Before node 5 nothing changes; at node 5 the weight is the user's.
    np.testing.assert_array_equal(upd.segment_burn[:4], sample_plan.segment_burn[:4])
    assert upd.weight[4] == 11500.0

    h1, h2 = sample_plan.density_altitude[4], sample_plan.density_altitude[5]
    v1, v2 = sample_plan.tas[4], sample_plan.tas[5]
    rho1, hw1 = _node(f3, h1)
    rho2, hw2 = _node(f6, h2)
    gs = (v1 + v2) / 2 - (hw1 + hw2) / 2
    t = math.hypot(38.0 * 6076.1155, h2 - h1) / (gs * KT)
    c = king_air.constants
    rho, vt, w = (rho1 + rho2) / 2, (v1 + v2) / 2 * KT, 11500.0
    fn = (c["K1"] * rho * c["SW"] * vt**2 / 2 + 2 * c["K2"] * w**2 / (rho * c["SW"] * vt**2)
          + w / (32.174 * t) * (v2 - v1) * KT + w / (t * vt) * (h2 - h1))
    b = c["K15"] * t * vt * fn + c["K16"] * t * math.exp(c["K17"] * (h1 + h2) / 2)
    b = max(b, c["WFIDLE"] * t)
    assert upd.segment_burn[4] == pytest.approx(b, rel=1e-10)
    assert upd.weight[5] == pytest.approx(11500.0 - b, rel=1e-12)
    # Section 5 step 6: the weight is decremented by each later burn down to the arrival.
    assert upd.arrival_weight == pytest.approx(11500.0 - upd.segment_burn[4:].sum(), rel=1e-12)
    # Lighter than planned at node 5 (the plan had 11,509.6 lb there), so it burns less.
    assert sample_plan.weight[4] > 11500.0
    assert upd.segment_burn[4] < sample_plan.segment_burn[4]


def test_new_departure_weight_shifts_every_burn(sample_plan):
    upd = sample_plan.update(departure_weight=sample_plan.departure_weight + 300.0)
    assert upd.departure_weight == pytest.approx(sample_plan.departure_weight + 300.0)
    assert np.all(upd.segment_burn[:-1] > sample_plan.segment_burn[:-1])  # heavier, more drag
    assert upd.arrival_weight > sample_plan.weight[-1]


def test_altitude_and_velocity_update(sample_plan):
    upd = sample_plan.update([Update(node=5, altitude=29000.0, velocity=210.0)])
    assert upd.density_altitude[4] == 29000.0 and upd.tas[4] == 210.0
    np.testing.assert_array_equal(upd.segment_burn[:3], sample_plan.segment_burn[:3])
    assert upd.segment_burn[3] != sample_plan.segment_burn[3]
    assert upd.pressure_altitude[4] != sample_plan.pressure_altitude[4]


def test_updates_must_increase():
    from fuelplan import FlightInputError
    from fuelplan.flight import plan
    from fuelplan.flightfile import load_flight

    flight = load_flight(FIXTURES / "flights" / "appendix_d.toml")
    with pytest.raises(FlightInputError, match="greater than the previous"):
        plan(flight, updates=[Update(6, weight=11400.0), Update(4, weight=11500.0)])
    with pytest.raises(FlightInputError, match="only the weight"):
        plan(flight, updates=[Update(1, altitude=6000.0)])


def test_flight_file_updates_reach_the_json(tmp_path):
    text = (FIXTURES / "flights" / "appendix_d.toml").read_text()
    path = tmp_path / "upd.toml"
    path.write_text(text + "\n[[updates]]\nnode = 5\nweight = 11500.0\n")
    run = subprocess.run([sys.executable, "-m", "fuelplan", "plan", str(path), "--json"],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    doc = json.loads(run.stdout)
    assert doc["updated"]["updates"] == [{"node": 5, "weight": 11500.0, "altitude": None, "velocity": None}]
    assert doc["updated"]["segments"][3]["weight_end"] == 11500.0


def test_plan_outputs_csv_and_plot(tmp_path):
    out = tmp_path / "plan.png"
    run = subprocess.run([sys.executable, "-m", "fuelplan", "plan",
                          str(FIXTURES / "flights" / "appendix_d.toml"), "--csv", "--plot", str(out)],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    lines = run.stdout.splitlines()
    assert lines[0].startswith("node,distance_nmi") and len(lines) == 11
    assert out.stat().st_size > 10_000
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_apple2_update_session():
    answers = (FIXTURES / "appendix_d" / "answers_as_run.txt").read_text().rstrip("\n")
    assert answers.endswith("N")
    # update: no new departure weight; at node 5 a weight of 11500 lb, altitude and speed kept.
    answers = answers[:-1] + "Y\nN\n5\nY\n11500.\n33000.\n200.\n0\n"
    run = subprocess.run([sys.executable, "-m", "fuelplan", "apple2"], input=answers,
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
    assert "UPDATED PATH FUEL BURN" in run.stdout
    assert "UPDATED ARRIVAL WEIGHT=" in run.stdout


def test_to_dataframe(sample_plan):
    df = sample_plan.to_dataframe()
    assert list(df["distance"]) == list(sample_plan.distance_nodes)
    assert df["burn_to_next"].iloc[:-1].tolist() == sample_plan.segment_burn.tolist()


def test_readme_python_examples_run():
    # README's examples, run as written (from the repository root, where they are meant).
    import os
    import re

    from conftest import FIXTURES

    root = FIXTURES.parent
    text = (root / "README.md").read_text()
    here = os.getcwd()
    try:
        os.chdir(root)
        namespace = {}  # the blocks read as one session
        for block in re.findall(r"```python\n(.*?)```", text, re.S):
            exec(compile(block, "README.md", "exec"), namespace)
        assert namespace["result"].departure_weight > 11250.0
    finally:
        os.chdir(here)
