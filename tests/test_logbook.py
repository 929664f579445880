"""The flight log (issue 13): schema and migrations, the CSV of actuals, one transaction per
command, two writers at once, and a writer killed mid-import."""

import json
import os
import shutil
import signal
import sqlite3
import subprocess
import sys
from pathlib import Path

import pytest

import fuelplan
from fuelplan import logbook
from fuelplan.cli import main

from conftest import FIXTURES

DATA = Path(__file__).resolve().parent / "data"
SAMPLE = FIXTURES / "flights" / "appendix_d.toml"


def _add(db, flight=SAMPLE, tail="N200KA", capsys=None):
    assert main(["log", "--db", str(db), "add", str(flight), "--tail", tail, "--json"]) == 0
    return json.loads(capsys.readouterr().out)["flight_id"]


def _csv(tmp_path, text, name="actuals.csv"):
    path = tmp_path / name
    path.write_text(text)
    return path


GOOD = "distance_nmi,time_min,fuel_used_lb\n0,0,0\n27,8.7,115\n54,15.9,190\n315,82.5,560\n"


# ---- the database file -------------------------------------------------------------------------

def test_new_database_is_wal_with_foreign_keys_at_the_current_version(tmp_path):
    conn = logbook.connect(tmp_path / "log.sqlite")
    assert conn.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
    assert conn.execute("PRAGMA foreign_keys").fetchone()[0] == 1
    assert conn.execute("PRAGMA user_version").fetchone()[0] == logbook.SCHEMA_VERSION == 2
    with pytest.raises(sqlite3.IntegrityError):  # foreign keys enforced: no such flight
        conn.execute("INSERT INTO actuals (flight_id, seq, distance_nmi, time_min, fuel_used_lb) "
                     "VALUES (99, 1, 0, 0, 0)")


def test_default_path_from_env_then_platformdirs(monkeypatch, tmp_path):
    import platformdirs

    monkeypatch.setenv("FUELPLAN_DB", str(tmp_path / "env.sqlite"))
    assert logbook.default_path() == tmp_path / "env.sqlite"
    monkeypatch.delenv("FUELPLAN_DB")
    assert logbook.default_path() == Path(platformdirs.user_data_dir("fuelplan", appauthor=False)) / "logbook.sqlite"


def test_fuelplan_db_environment_variable_is_used_without_db(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("FUELPLAN_DB", str(tmp_path / "env.sqlite"))
    assert main(["log", "add", str(SAMPLE), "--tail", "n1", "--json"]) == 0
    capsys.readouterr()
    assert (tmp_path / "env.sqlite").exists()


def test_v1_fixture_is_the_v1_schema():
    """The stored old database was made by the v1 migration as shipped: same tables."""
    old = sqlite3.connect(DATA / "logbook_v1.sqlite")
    new = sqlite3.connect(":memory:")
    logbook.MIGRATIONS[0](new)
    q = "SELECT type, name, sql FROM sqlite_master ORDER BY name"
    assert old.execute(q).fetchall() == new.execute(q).fetchall()
    assert old.execute("PRAGMA user_version").fetchone()[0] == 1


def test_upgrading_a_v1_database_keeps_every_row(tmp_path):
    path = tmp_path / "old.sqlite"
    shutil.copy(DATA / "logbook_v1.sqlite", path)
    before = sqlite3.connect(path)
    rows = {t: before.execute(f"SELECT * FROM {t} ORDER BY 1, 2").fetchall()
            for t in ("aircraft", "flights", "actuals")}
    plans = dict(before.execute("SELECT id, plan_json FROM flights").fetchall())
    before.close()
    assert [len(rows[t]) for t in ("aircraft", "flights", "actuals")] == [2, 3, 39]

    conn = logbook.connect(path)
    assert conn.execute("PRAGMA user_version").fetchone()[0] == 2
    assert conn.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
    for table, old in rows.items():
        width = len(old[0])
        assert [r[:width] for r in conn.execute(f"SELECT * FROM {table} ORDER BY 1, 2")] == old
    # the migration's data step: planned totals out of each plan's JSON, summed here by hand
    for fid, text in plans.items():
        segs = json.loads(text)["segments"]
        fuel, minutes = conn.execute("SELECT planned_fuel_lb, planned_time_min FROM flights WHERE id = ?",
                                     (fid,)).fetchone()
        assert fuel == pytest.approx(sum(s["burn"] for s in segs), rel=1e-12)
        assert minutes == pytest.approx(sum(s["time"] for s in segs) / 60, rel=1e-12)
    assert conn.execute("SELECT count(*) FROM aircraft WHERE type_json IS NOT NULL").fetchone()[0] == 2
    assert conn.execute("SELECT count(*) FROM actuals WHERE temperature_c IS NOT NULL").fetchone()[0] == 0
    # and the old flights can be reviewed (the v1 actuals were 3% over the plan)
    from fuelplan.review import review

    r = review(conn, 1)
    assert r.actual_fuel_lb / r.planned_fuel_lb == pytest.approx(1.03, abs=2e-4)  # rounded to 0.01 lb
    assert r.replanned_fuel_lb is None


def test_a_failing_migration_leaves_the_old_version(tmp_path, monkeypatch):
    path = tmp_path / "old.sqlite"
    shutil.copy(DATA / "logbook_v1.sqlite", path)

    def broken(conn):
        conn.execute("ALTER TABLE actuals ADD COLUMN temperature_c REAL")
        raise sqlite3.OperationalError("simulated failure half-way")

    monkeypatch.setattr(logbook, "MIGRATIONS", (logbook.MIGRATIONS[0], broken))
    with pytest.raises(logbook.LogbookError, match="simulated"):
        logbook.connect(path)
    monkeypatch.undo()
    conn = sqlite3.connect(path)
    assert conn.execute("PRAGMA user_version").fetchone()[0] == 1
    assert "temperature_c" not in [r[1] for r in conn.execute("PRAGMA table_info(actuals)")]


def test_a_newer_database_is_refused(tmp_path):
    path = tmp_path / "new.sqlite"
    c = sqlite3.connect(path)
    c.execute("PRAGMA user_version = 99")
    c.close()
    with pytest.raises(logbook.LogbookError, match="db: schema version 99"):
        logbook.connect(path)


# ---- the CSV of actuals --------------------------------------------------------------------------

@pytest.mark.parametrize("text, message", [
    ("distance_nmi,time_min\n0,0\n", r"fuel_used_lb: missing column \(.*line 1\)"),
    ("distance_nmi,time_min,fuel_used_lb\n0,0,0\n10,x,5\n", r"time_min: 'x' is not a number at row 3, column time_min"),
    ("distance_nmi,time_min,fuel_used_lb\n0,0,0\n10,,5\n", r"time_min: missing value at row 3, column time_min"),
    ("distance_nmi,time_min,fuel_used_lb\n0,0,0\n10,5,5\n20,4,9\n", r"time_min: 4.0 goes back .* row 4, column time_min"),
    ("distance_nmi,time_min,fuel_used_lb\n0,0,0\n10,5,5\n20,6,4\n", r"fuel_used_lb: 4.0 decreases .* row 4, column fuel_used_lb"),
    ("distance_nmi,time_min,fuel_used_lb\n0,0,0\n10,5,5\n9,6,6\n", r"distance_nmi: 9.0 goes back .* row 4"),
    ("distance_nmi,time_min,fuel_used_lb\n0,0,0\n400,5,5\n", r"distance_nmi: 400.0 nmi is beyond the route's end \(315.0 nmi\) at row 3"),
    ("distance_nmi,time_min,fuel_used_lb,wind_speed_kt\n0,0,0,10\n", r"wind_direction_deg: missing value at row 2"),
    ("distance_nmi,time_min,fuel_used_lb,oat\n0,0,0,10\n", r"oat: unknown column"),
    ("distance_nmi,time_min,fuel_used_lb\n0,0,0,7\n", r"row 2: more values than columns"),
    ("distance_nmi,time_min,fuel_used_lb,temperature_c\n0,0,0,-300\n", r"temperature_c: -300 deg C is below absolute zero at row 2"),
    ("distance_nmi,time_min,fuel_used_lb\n0,0,nan\n", r"fuel_used_lb: 'nan' is not a finite number at row 2"),
    ("distance_nmi,time_min,fuel_used_lb\n", r"actuals: no rows"),
    ("distance_nmi,time_min,fuel_on_board_lb\n0,0,1000\n27,9,900\n54,16,905\n",
     r"fuel_on_board_lb: 905.0 rises from 900.0 lb at row 4, column fuel_on_board_lb"),
    ("distance_nmi,time_min,fuel_on_board_lb\n27,9,900\n", r"fuel_on_board_lb: the first row must be the departure"),
    ("distance_nmi,time_min,fuel_used_lb,fuel_on_board_lb\n0,0,0,900\n", r"not both"),
])
def test_bad_actuals_are_refused_naming_row_and_column_and_nothing_is_stored(tmp_path, capsys, text, message):
    db = tmp_path / "log.sqlite"
    fid = _add(db, capsys=capsys)
    assert main(["log", "--db", str(db), "actual", str(fid), str(_csv(tmp_path, GOOD))]) == 0
    capsys.readouterr()
    # a bad file for the same flight: refused with exit status 2, one line naming the column
    assert main(["log", "--db", str(db), "actual", str(fid), str(_csv(tmp_path, text, "bad.csv"))]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert __import__("re").search(message, err), err
    conn = logbook.connect(db)
    # nothing of the bad file: the good file's four rows, one import
    assert conn.execute("SELECT distance_nmi FROM actuals WHERE flight_id = ? ORDER BY seq", (fid,)).fetchall() == \
        [(0.0,), (27.0,), (54.0,), (315.0,)]
    assert conn.execute("SELECT count(*) FROM imports").fetchone()[0] == 1


def test_optional_columns_may_be_blank_and_are_stored(tmp_path, capsys):
    db = tmp_path / "log.sqlite"
    fid = _add(db, capsys=capsys)
    text = ("distance_nmi,time_min,fuel_used_lb,altitude_ft,temperature_c,wind_direction_deg,wind_speed_kt\n"
            "0,0,0,5000,5,,\n150,40,300,30000,-40,270,35\n315,82,540,,,,\n")
    assert main(["log", "--db", str(db), "actual", str(fid), str(_csv(tmp_path, text))]) == 0
    got = logbook.get_actuals(logbook.connect(db), fid)
    assert got[0] == logbook.Actual(0, 0, 0, 5000, 5, None, None)
    assert got[1] == logbook.Actual(150, 40, 300, 30000, -40, 270, 35)
    assert got[2].altitude_ft is None


def test_fuel_on_board_is_counted_from_the_departure(tmp_path, capsys):
    db = tmp_path / "log.sqlite"
    fid = _add(db, capsys=capsys)
    text = "distance_nmi,time_min,fuel_on_board_lb\n0,0,1500\n150,40,1200\n315,82,940.5\n"
    assert main(["log", "--db", str(db), "actual", str(fid), str(_csv(tmp_path, text))]) == 0
    got = logbook.get_actuals(logbook.connect(db), fid)
    assert [a.fuel_used_lb for a in got] == [0.0, 300.0, 559.5]


def test_actuals_for_an_unknown_flight_name_the_id(tmp_path, capsys):
    db = tmp_path / "log.sqlite"
    assert main(["log", "--db", str(db), "actual", "7", str(_csv(tmp_path, GOOD))]) == 2
    assert "flight_id: no flight 7" in capsys.readouterr().err


def test_a_tail_keeps_its_type(tmp_path, capsys):
    db = tmp_path / "log.sqlite"
    _add(db, capsys=capsys)
    other = tmp_path / "cessna.toml"
    # the sample made a flight a Cessna 421C can fly (its MTOW is 7,450 lb, VNE 258 kt)
    other.write_text(SAMPLE.read_text().replace('aircraft = "king_air_200"', 'aircraft = "cessna_421c"')
                     .replace("landing_weight = 11250.0", "landing_weight = 6500.0")
                     .replace("230.0, 250.0, 270.0]", "230.0, 240.0, 250.0]"))
    assert main(["log", "--db", str(db), "add", str(other), "--tail", "n200ka"]) == 2
    assert "tail: N200KA is logged as a Beechcraft Super King Air 200; the flight's aircraft is Cessna" in capsys.readouterr().err


def test_log_keeps_the_flight_file_the_inputs_the_plan_and_the_code_version(tmp_path, capsys):
    db = tmp_path / "log.sqlite"
    fid = _add(db, capsys=capsys)
    rec = logbook.get_flight(logbook.connect(db), fid)
    assert rec["flight_toml"] == SAMPLE.read_text()
    assert rec["code_version"] == fuelplan.__version__
    # the plan as stored: Table D-1's departure weight and path (IOP) of the sample
    assert rec["plan"]["departure_weight"] == pytest.approx(11784.3645, abs=2e-4)
    assert rec["plan"]["iop"] == [604, 904, 1005, 1005, 1005, 1005, 1005, 710, 101]
    assert rec["inputs"]["aircraft"]["constants"]["K15"] == fuelplan.load_aircraft("king_air_200")["K15"]
    aircraft = logbook.connect(db).execute("SELECT type_name, type_toml FROM aircraft").fetchone()
    assert aircraft[0] == "king_air_200" and "[constants]" in aircraft[1]
    assert main(["log", "--db", str(db), "list", "--json"]) == 0
    listed = json.loads(capsys.readouterr().out)
    assert [(r["flight_id"], r["tail"], r["actual_points"]) for r in listed] == [(fid, "N200KA", 0)]


# ---- two writers, and a writer killed ------------------------------------------------------------

_WRITER = r"""
import sys
from fuelplan.cli import main
db, flight, tail, csv, n = sys.argv[1:6]
print("ready", flush=True)
sys.stdin.readline()                      # the parent's go: both start together
for i in range(int(n)):
    assert main(["log", "--db", db, "add", flight, "--tail", tail, "--json"]) == 0
"""


def test_two_processes_logging_at_once_both_succeed_and_every_row_is_there(tmp_path):
    db = tmp_path / "log.sqlite"
    n = 12
    procs = [subprocess.Popen([sys.executable, "-c", _WRITER, str(db), str(SAMPLE), tail, "-", str(n)],
                              stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for tail in ("N1", "N2")]
    for p in procs:
        assert p.stdout.readline().strip() == "ready"
    for p in procs:  # both open the same new file: the schema is created once (BEGIN IMMEDIATE)
        p.stdin.write("go\n")
        p.stdin.flush()
    outs = [p.communicate(timeout=120) for p in procs]
    assert [p.returncode for p in procs] == [0, 0], [o[1] for o in outs]
    conn = logbook.connect(db)
    assert conn.execute("SELECT tail, count(*) FROM flights GROUP BY tail ORDER BY tail").fetchall() == \
        [("N1", n), ("N2", n)]
    ids = []
    for out, _ in outs:  # each process printed its n JSON documents one after another
        decoder, pos = json.JSONDecoder(), 0
        while out[pos:].strip():
            doc, pos = decoder.raw_decode(out, pos + len(out[pos:]) - len(out[pos:].lstrip()))
            ids.append(doc["flight_id"])
    assert sorted(ids) == list(range(1, 2 * n + 1))
    assert conn.execute("PRAGMA integrity_check").fetchone()[0] == "ok"


_KILLED = r"""
import sys
from fuelplan import logbook
db, fid, csv, stop = sys.argv[1], int(sys.argv[2]), sys.argv[3], int(sys.argv[4])
conn = logbook.connect(db)
conn.execute("PRAGMA cache_size = 8")     # small page cache: the import spills to the WAL file
actuals = logbook.read_actuals(csv, route_nmi=315.0)
def progress(i):
    if i >= stop:
        print("writing", i, flush=True)
        sys.stdin.readline()              # wait here, mid-transaction, to be killed
logbook.add_actuals(conn, fid, actuals, source="big.csv", progress=progress)
print("done", flush=True)
"""


@pytest.mark.parametrize("stop", [20000, None], ids=["killed", "completed"])
def test_a_writer_killed_mid_import_leaves_all_or_none(tmp_path, capsys, stop):
    db = tmp_path / "log.sqlite"
    fid = _add(db, capsys=capsys)
    assert main(["log", "--db", str(db), "actual", str(fid), str(_csv(tmp_path, GOOD))]) == 0
    rows = 40000
    big = _csv(tmp_path, "distance_nmi,time_min,fuel_used_lb\n" + "".join(
        f"{i * 300.0 / rows},{i * 80.0 / rows},{i * 500.0 / rows}\n" for i in range(rows)), "big.csv")
    p = subprocess.Popen([sys.executable, "-c", _KILLED, str(db), str(fid), str(big), str(stop or 10 ** 9)],
                         stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    if stop is not None:
        line = p.stdout.readline().split()
        assert line[0] == "writing" and int(line[1]) >= stop
        assert os.path.getsize(str(db) + "-wal") > 100_000  # the import had reached the file
        os.kill(p.pid, signal.SIGKILL)
        p.wait(timeout=30)
        assert p.returncode == -signal.SIGKILL
    else:
        assert p.communicate(timeout=60)[0].strip() == "done"
    conn = logbook.connect(db)
    assert conn.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
    count = conn.execute("SELECT count(*) FROM actuals WHERE flight_id = ?", (fid,)).fetchone()[0]
    imports = conn.execute("SELECT count(*) FROM imports").fetchone()[0]
    if stop is not None:  # none of it: the earlier import stands, and the lock is free again
        assert (count, imports) == (4, 1)
        assert main(["log", "--db", str(db), "actual", str(fid), str(_csv(tmp_path, GOOD))]) == 0
    else:
        assert (count, imports) == (rows, 2)
