"""The post-flight review of CR-3533 Table C-4 (issue 13): planned against actual leg by leg
and in total, and the re-plan for the conditions met."""

import json

import numpy as np
import pytest

import fuelplan
from fuelplan import logbook
from fuelplan.cli import main
from fuelplan.review import density_altitude, review

from conftest import FIXTURES, read_toml

SAMPLE = FIXTURES / "flights" / "appendix_d.toml"
HANDBOOK = FIXTURES / "flights" / "handbook_300nmi.toml"
COLUMNS = "distance_nmi,time_min,fuel_used_lb,altitude_ft,temperature_c,wind_direction_deg,wind_speed_kt"


def _logged(tmp_path, capsys, csv_text, flight=SAMPLE):
    db = tmp_path / "log.sqlite"
    assert main(["log", "--db", str(db), "add", str(flight), "--tail", "N200KA", "--json"]) == 0
    fid = json.loads(capsys.readouterr().out)["flight_id"]
    csv = tmp_path / "actuals.csv"
    csv.write_text(csv_text)
    assert main(["log", "--db", str(db), "actual", str(fid), str(csv)]) == 0
    capsys.readouterr()
    return db, fid


def _review_json(db, fid, capsys, *extra):
    assert main(["review", "--db", str(db), str(fid), "--json", *extra]) == 0
    return json.loads(capsys.readouterr().out)


def test_legs_at_the_nodes_are_table_d1_segments(tmp_path, capsys, table_d1):
    """Actual points at the plan's distance nodes: each leg's planned fuel is the segment
    burn that Table D-1 prints (to its 0.01 lb; segment 4 is 0.006 lb off, R-2)."""
    printed = table_d1["segments"]
    d = [0.0] + [s["d2"] for s in printed]
    fuel = np.concatenate([[0.0], np.cumsum([1.05 * s["b"] for s in printed])])
    rows = [f"{x},{2.0 * i},{f:.4f}" for i, (x, f) in enumerate(zip(d, fuel))]
    db, fid = _logged(tmp_path, capsys, "distance_nmi,time_min,fuel_used_lb\n" + "\n".join(rows) + "\n")
    r = _review_json(db, fid, capsys)
    assert len(r["legs"]) == 9
    for leg, seg in zip(r["legs"], printed):
        assert (leg["d1_nmi"], leg["d2_nmi"]) == (seg["d1"], seg["d2"])
        assert leg["planned_fuel_lb"] == pytest.approx(seg["b"], abs=0.0065)
        assert leg["actual_fuel_lb"] == pytest.approx(1.05 * seg["b"], abs=1e-3)
        assert leg["actual_time_min"] == pytest.approx(2.0)
        assert set(leg) >= {"planned_fuel_lb", "actual_fuel_lb", "planned_time_min", "actual_time_min"}
    total = sum(s["b"] for s in printed)  # 536.21 lb printed in the segments
    assert r["planned_fuel_lb"] == pytest.approx(total, abs=0.02)
    assert r["actual_fuel_lb"] == pytest.approx(1.05 * total, abs=1e-3)
    assert r["actual_time_min"] == 18.0
    assert r["planned_nmi_per_lb"] == pytest.approx(315.0 / total, rel=1e-4)
    assert r["actual_nmi_per_lb"] == pytest.approx(315.0 / (1.05 * total), rel=1e-4)
    assert r["replanned_fuel_lb"] is None and r["conditions_fuel_lb"] is None


def test_legs_between_nodes_interpolate_the_plan_in_distance(tmp_path, capsys, table_d1):
    """Points at 40.5 nmi (half of segment 2) and 315 nmi; no row at 0 nmi, so the departure
    (0 nmi, 0 min, 0 lb) starts the first leg."""
    b = [s["b"] for s in table_d1["segments"]]
    db, fid = _logged(tmp_path, capsys, "distance_nmi,time_min,fuel_used_lb\n40.5,12,150\n315,80,560\n")
    r = _review_json(db, fid, capsys)
    first, second = r["legs"]
    assert (first["d1_nmi"], first["d2_nmi"], second["d2_nmi"]) == (0.0, 40.5, 315.0)
    assert first["planned_fuel_lb"] == pytest.approx(b[0] + 0.5 * b[1], abs=0.01)
    assert second["planned_fuel_lb"] == pytest.approx(sum(b) - b[0] - 0.5 * b[1], abs=0.02)
    assert (first["actual_fuel_lb"], second["actual_fuel_lb"]) == (150.0, 410.0)
    assert (first["actual_time_min"], second["actual_time_min"]) == (12.0, 68.0)


def _isa_c(hp):
    return (59.0 - 0.003566 * hp - 32.0) * 5.0 / 9.0


def _observed_csv(plan, wind_dir, wind_kt):
    fuel = np.concatenate([[0.0], np.cumsum(plan.segment_burn)])
    minutes = np.concatenate([[0.0], np.cumsum(plan.segment_time)]) / 60.0
    rows = [f"{float(d)},{float(t)},{float(f)},{float(h)},{_isa_c(float(h))},{wind_dir},{wind_kt}"
            for d, t, f, h in zip(plan.distance_nodes, minutes, fuel, plan.pressure_altitude)]
    return COLUMNS + "\n" + "\n".join(rows) + "\n"


def test_density_altitude_of_standard_air_is_the_pressure_altitude():
    # ISA temperature at each pressure altitude: the density altitude is that altitude, to
    # the ~20 ft by which A-14's constants and the ISA density law differ
    hp = np.array([0.0, 10000.0, 20000.0, 30000.0])
    np.testing.assert_allclose(density_altitude(hp, 59.0 - 0.003566 * hp), hp, atol=40.0)
    # 10 deg F warmer than standard at 10,000 ft: about 660 ft higher (the rule of thumb
    # of 120 ft per deg C: 10 F = 5.6 C, 667 ft)
    assert density_altitude(10000.0, 59.0 - 35.66 + 10.0)[0] - 10000.0 == pytest.approx(667, abs=60)


def test_replan_in_the_forecast_conditions_is_the_plan(tmp_path, capsys):
    """The handbook trip is forecast calm with standard temperatures; actuals observing the
    same give a re-plan equal to the plan (up to the ~20 ft of the density conversion)."""
    plan = fuelplan.plan(fuelplan.load_flight(HANDBOOK))
    db, fid = _logged(tmp_path, capsys, _observed_csv(plan, 0.0, 0.0), flight=HANDBOOK)
    r = _review_json(db, fid, capsys)
    assert r["observations"] == 19
    assert r["replanned_fuel_lb"] == pytest.approx(r["planned_fuel_lb"], rel=1e-4)
    assert r["conditions_fuel_lb"] == pytest.approx(0.0, abs=0.3)


def test_replan_with_an_observed_headwind_is_the_plan_of_that_wind(tmp_path, capsys):
    """Observed: a 30 kt wind from the north on the handbook's northbound course, standard
    temperatures. The re-plan equals the plan of the same trip written by hand with that
    wind in its forecast."""
    plan = fuelplan.plan(fuelplan.load_flight(HANDBOOK))
    db, fid = _logged(tmp_path, capsys, _observed_csv(plan, 0.0, 30.0), flight=HANDBOOK)
    windy = tmp_path / "windy.toml"
    windy.write_text(HANDBOOK.read_text().replace("wind_speed = 0.0", "wind_speed = 30.0"))
    assert read_toml(windy)["waypoints"][0]["weather"][0]["wind_speed"] == 30.0
    expected = float(fuelplan.plan(fuelplan.load_flight(windy)).segment_burn.sum())
    r = _review_json(db, fid, capsys)
    assert r["replanned_fuel_lb"] == pytest.approx(expected, rel=1e-4)
    assert r["replanned_fuel_lb"] > r["planned_fuel_lb"] + 20.0  # the headwind costs fuel
    assert r["conditions_fuel_lb"] == pytest.approx(r["replanned_fuel_lb"] - r["planned_fuel_lb"])
    assert r["flying_fuel_lb"] == pytest.approx(r["actual_fuel_lb"] - r["replanned_fuel_lb"])
    assert sum(leg["replanned_fuel_lb"] for leg in r["legs"]) == pytest.approx(r["replanned_fuel_lb"])


def test_a_replan_without_any_path_is_null_and_says_why(tmp_path, capsys):
    """A 300 kt headwind observed, faster than every velocity node (VNE 289 kt): no path, so
    no re-plan; the review itself stands."""
    plan = fuelplan.plan(fuelplan.load_flight(HANDBOOK))
    db, fid = _logged(tmp_path, capsys, _observed_csv(plan, 0.0, 300.0), flight=HANDBOOK)
    r = _review_json(db, fid, capsys)
    assert r["replanned_fuel_lb"] is None and r["observations"] == 19
    assert r["replan_error"].startswith("no path satisfies the constraints of Section 4.3")
    assert r["actual_fuel_lb"] == pytest.approx(float(plan.segment_burn.sum()))


def test_review_text_and_plot(tmp_path, capsys):
    plan = fuelplan.plan(fuelplan.load_flight(HANDBOOK))
    db, fid = _logged(tmp_path, capsys, _observed_csv(plan, 0.0, 30.0), flight=HANDBOOK)
    png = tmp_path / "review.png"
    assert main(["review", "--db", str(db), str(fid), "--plot", str(png)]) == 0
    out = capsys.readouterr().out
    assert "POST-FLIGHT REVIEW (CR-3533 Table C-4)" in out and "nmi/lb" in out and "re-planned" in out
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_review_without_actuals_names_the_flight(tmp_path, capsys):
    db = tmp_path / "log.sqlite"
    assert main(["log", "--db", str(db), "add", str(SAMPLE), "--tail", "N1"]) == 0
    capsys.readouterr()
    assert main(["review", "--db", str(db), "1"]) == 2
    assert "flight_id: flight 1 has no actuals" in capsys.readouterr().err
    assert main(["review", "--db", str(db), "5"]) == 2
    assert "flight_id: no flight 5" in capsys.readouterr().err


def test_review_reads_the_flight_as_logged(tmp_path, capsys):
    """The review needs only the log: the flight file may be gone."""
    flight = tmp_path / "trip.toml"
    flight.write_text(SAMPLE.read_text())
    db, fid = _logged(tmp_path, capsys, "distance_nmi,time_min,fuel_used_lb\n315,80,560\n", flight=flight)
    flight.unlink()
    r = review(logbook.connect(db), fid)
    assert r.actual_fuel_lb == 560.0 and len(r.legs) == 1
