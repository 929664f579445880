"""Batch planning on Dask (issue 14): a SPEC is checked whole before anything starts; every
row equals the plan of its case made alone with fuelplan.plan; a killed worker is survived."""

import dataclasses
import itertools
import os
import signal
import threading
import time

import distributed
import numpy as np
import pandas as pd
import pytest

import fuelplan
from fuelplan import FlightInputError, FuelplanError
from fuelplan import batch, cli
from fuelplan.flightfile import load_flight, load_flight_file

from conftest import FIXTURES

FLIGHTS = FIXTURES / "flights"
SAMPLE = (FLIGHTS / "appendix_d.toml").read_text()


def _write_flights(tmp_path):
    """Two good flight files, one that cannot be loaded, one that is infeasible."""
    (tmp_path / "flights").mkdir()
    good = [FLIGHTS / "appendix_d.toml", FLIGHTS / "handbook_300nmi.toml"]
    bad = tmp_path / "flights" / "bad.toml"
    bad.write_text(SAMPLE.replace("landing_weight = 11250.0", "landing_weight = -1.0"))
    steep = tmp_path / "flights" / "steep.toml"
    steep.write_text(SAMPLE.replace('mode = "1982"', 'mode = "1982"\nclimb_gradient = 0.001')
                     .replace("arrival = { altitude = 5000.0", "arrival = { altitude = 30000.0"))
    assert "climb_gradient" in steep.read_text() and "30000.0, velocity" in steep.read_text()
    # a Section 5 update at node 12: refused with 10 distance nodes, planned with 13
    upd = tmp_path / "flights" / "upd.toml"
    upd.write_text("departure_weight = 11800.0\n" + SAMPLE + "\n[[updates]]\nnode = 12\nweight = 11300.0\n")
    return good, bad, steep


SWEEP = {"landing_weight": [10800.0, 11250.0, 5000.0], "distance_nodes": [10, 13]}


def _spec(tmp_path):
    good, _, _ = _write_flights(tmp_path)
    spec = tmp_path / "spec.toml"
    spec.write_text(
        f'flights = ["{good[0].as_posix()}", "flights/*.toml", "{good[1].as_posix()}"]\n'
        "[sweep]\nlanding_weight = [10800.0, 11250.0, 5000.0]\ndistance_nodes = [10, 13]\n")
    # SPEC order: the files as listed, a glob's sorted by name; the last key fastest
    files = [good[0]] + [tmp_path / "flights" / f"{n}.toml" for n in ("bad", "steep", "upd")] + [good[1]]
    return spec, files


def _alone(path, landing_weight, distance_nodes):
    """The independent path: the case planned by itself with fuelplan.plan."""
    try:
        file = load_flight_file(path)
        flight = dataclasses.replace(file.flight, landing_weight=landing_weight, distance_nodes=distance_nodes)
        p = fuelplan.plan(flight, updates=file.updates, departure_weight=file.departure_weight)
    except FuelplanError as exc:
        return {"status": "error", "error": str(exc)}
    return {"status": "ok", "error": "", "fuel_lb": p.departure_weight - p.arrival_weight,
            "time_min": p.segment_time.sum() / 60.0, "departure_weight": p.departure_weight,
            "iop": " ".join(str(x) for x in p.iop_path), "iflag": " ".join(str(x) for x in p.iflag_path),
            "burn_evaluations": p.burn_evaluations}


def _check_rows(frame, files):
    expected = [(f, lw, dn) for f in files
                for lw, dn in itertools.product(SWEEP["landing_weight"], SWEEP["distance_nodes"])]
    assert len(frame) == len(expected) == 30
    assert list(frame["case"]) == list(range(30))
    for row, (path, lw, dn) in zip(frame.itertuples(index=False), expected):
        assert _name(row.flight) == path.name
        assert (row.landing_weight, row.distance_nodes) == (lw, dn)
        want = _alone(path, lw, dn)
        assert row.status == want["status"], (row, want)
        assert row.error == want["error"]
        if want["status"] == "ok":
            for key in ("fuel_lb", "time_min", "departure_weight", "iop", "iflag", "burn_evaluations"):
                assert getattr(row, key) == want[key], key
        else:
            assert np.isnan(row.fuel_lb) and row.iop == ""
    status = dict(zip(frame["case"], frame["status"]))
    # the bad file (6 cases), the steep flight (6), landing weight 5,000 lb below OEW (3 x 2
    # more), the update at node 12 of 10 (2 more)
    assert sum(s == "error" for s in status.values()) == 6 + 6 + 6 + 2
    upd = frame[frame["flight"].str.endswith("upd.toml")]
    assert list(upd["status"]) == ["error", "ok"] * 2 + ["error", "error"]
    assert upd["error"].iloc[0].startswith("updates[0].node: 12")  # the full path (issue 15)
    assert frame.loc[frame["flight"].str.endswith("bad.toml"), "error"].str.startswith("landing_weight").all()
    steep = frame["flight"].str.endswith("steep.toml") & (frame["landing_weight"] != 5000.0)
    assert frame.loc[steep, "error"].str.contains("climb gradient").all() and steep.sum() == 4


def _name(label):
    return label.rsplit("/", 1)[-1]


@pytest.fixture(scope="module")
def threads_client():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  dashboard_address="127.0.0.1:0") as cluster, distributed.Client(cluster) as client:
        yield client


def test_batch_on_two_workers_equals_plans_one_by_one(tmp_path, threads_client):
    spec, files = _spec(tmp_path)
    stats = {}
    frame = batch.plan_cases(batch.spec_cases(batch.load_spec(spec)), threads_client,
                             min_cluster_seconds=0.0, stats=stats)
    assert stats["cluster"] and stats["workers"] == 2 and stats["tasks"] >= 2
    _check_rows(frame, files)
    assert list(frame.columns[:4]) == ["case", "flight", "landing_weight", "distance_nodes"]
    assert frame["flight"][0] == files[0].as_posix()       # absolute as the SPEC wrote it
    assert frame["flight"][6] == "flights/bad.toml"         # relative to the SPEC


def test_command_line_parquet_csv_and_an_existing_scheduler(tmp_path, threads_client, capsys):
    spec, files = _spec(tmp_path)
    out_parquet, out_csv = tmp_path / "rows.parquet", tmp_path / "rows.csv"
    assert cli.main(["batch", str(spec), "--out", str(out_parquet)]) == 0
    summary = capsys.readouterr().err.strip().splitlines()[-1]
    assert summary.startswith("fuelplan batch: 30 cases, 20 failed, ") and "plans/s" in summary
    _check_rows(pd.read_parquet(out_parquet), files)
    address = threads_client.scheduler.address
    assert cli.main(["batch", str(spec), "--scheduler", address, "--out", str(out_csv)]) == 0
    assert f"scheduler {address}" in capsys.readouterr().err
    numbers = {key: [""] for key in ("fuel_lb", "time_min", "departure_weight")}
    _check_rows(pd.read_csv(out_csv, keep_default_na=False, na_values=numbers), files)
    assert len(threads_client.nthreads()) == 2             # the cluster is left as it was
    assert threads_client.submit(lambda: 41 + 1).result() == 42


def test_plan_many_takes_flights_and_paths():
    flights = [load_flight(FLIGHTS / "appendix_d.toml"), str(FLIGHTS / "handbook_300nmi.toml"),
               str(FLIGHTS / "missing.toml")]
    frame = fuelplan.plan_many(flights, sweep={"landing_weight": [11250.0, 11700.0]})
    assert list(frame["flight"][:2]) == ["SAMPLE FLIGHT", "SAMPLE FLIGHT"]
    assert list(frame["status"]) == ["ok"] * 4 + ["error"] * 2
    assert frame["error"][4].startswith("flight: no file")
    for row in frame.iloc[:4].itertuples():
        path = FLIGHTS / ("appendix_d.toml" if row.Index < 2 else "handbook_300nmi.toml")
        want = _alone(path, row.landing_weight, load_flight(path).distance_nodes)
        assert (row.fuel_lb, row.iop, row.burn_evaluations) == (want["fuel_lb"], want["iop"],
                                                                 want["burn_evaluations"])
    # Table D-1's W(1,1,1): 11784.3645 lb printed, less the 11,250 lb landing weight
    assert frame["fuel_lb"][0] == pytest.approx(11784.3645 - 11250.0, abs=1e-3)


def test_a_failed_task_gives_error_rows_and_the_batch_goes_on(threads_client, monkeypatch):
    flights = [dataclasses.replace(load_flight(FLIGHTS / "appendix_d.toml"), landing_weight=w)
               for w in (10800.0, 11000.0, 11250.0, 11500.0)]
    chunk = batch.plan_chunk

    def dies_on_case_0(cases):
        if cases[0][0] == 0:
            raise RuntimeError("worker lost")
        return chunk(cases)

    monkeypatch.setattr(batch, "plan_chunk", dies_on_case_0)  # the in-process workers see it
    stats = {}
    frame = batch.plan_many(flights, threads_client, min_cluster_seconds=0.0, stats=stats)
    assert stats["tasks"] == 2 and stats["failed_tasks"] == 1
    assert list(frame["status"]) == ["error", "error", "ok", "ok"]
    assert frame["error"][0] == "task failed: RuntimeError: worker lost"
    assert frame["departure_weight"][2] == fuelplan.plan(flights[2]).departure_weight


def test_cost_index_sweep_equals_plans_one_by_one(threads_client):
    flight = load_flight(FLIGHTS / "appendix_d.toml")
    indices = [0.0, 300.0, 1500.0]
    frame = batch.plan_many([flight], threads_client, sweep={"cost_index": indices},
                            min_cluster_seconds=0.0)
    assert list(frame["cost_index"]) == indices and list(frame["status"]) == ["ok"] * 3
    for row, ci in zip(frame.itertuples(), indices):
        p = fuelplan.plan(dataclasses.replace(flight, cost_index=ci))
        assert (row.fuel_lb, row.time_min, row.iop) == (p.fuel, p.time_min, " ".join(map(str, p.iop_path)))
    # minimising fuel + CI x time: a dearer hour never buys a longer flight (AIAA 75-1124 Fig. 9)
    assert frame["time_min"].is_monotonic_decreasing and frame["fuel_lb"].is_monotonic_increasing


def test_small_batch_with_a_client_plans_in_process(threads_client):
    stats = {}
    frame = batch.plan_many([load_flight(FLIGHTS / "appendix_d.toml")], threads_client, stats=stats)
    assert not stats["cluster"] and list(frame["status"]) == ["ok"]


# ---- the SPEC's bad inputs, refused before anything starts ------------------------------------

BAD_SPECS = [
    ('flights = ["F"]\nworkers = 2\n', r"^workers: unknown key"),
    ('[sweep]\nlanding_weight = [11000.0]\n', r"^flights: missing key"),
    ('flights = []\n', r"^flights: an empty list"),
    ('flights = ["nowhere.toml"]\n', r"^flights\[0\]: no file 'nowhere.toml'"),
    ('flights = ["F", "none/*.toml"]\n', r"^flights\[1\]: 'none/\*.toml' matches no file"),
    ('flights = ["F"]\n[sweep]\n', r"^sweep: empty"),
    ('flights = ["F"]\n[sweep]\nlanding_weight = []\n', r"^sweep.landing_weight: an empty list"),
    ('flights = ["F"]\n[sweep]\nwind = [1.0]\n', r"^sweep.wind: unknown key"),
    ('flights = ["F"]\n[sweep]\ncost_index = [0.0, -300.0]\n', r"^sweep.cost_index\[1\]: -300.0 must not be negative"),
    ('flights = ["F"]\n[sweep]\nbulletins = ["fb.txt"]\n', r"^sweep.bulletins: not supported yet"),
    ('flights = ["F"]\n[sweep]\nlanding_weight = [11000.0, "heavy"]\n',
     r"^sweep.landing_weight\[1\]: 'heavy' is not a number"),
    ('flights = ["F"]\n[sweep]\nlanding_weight = 11000.0\n', r"^sweep.landing_weight: 11000.0 should be a list"),
    ('flights = ["F"]\n[sweep]\ndistance_nodes = [10, 1]\n', r"^sweep.distance_nodes\[1\]: 1 nodes; at least 2"),
    ('flights = ["F"]\n[sweep]\nmode = ["1982", "1983"]\n', r"^sweep.mode\[1\]: '1983' is not one of"),
]


@pytest.mark.parametrize("text, message", BAD_SPECS)
def test_bad_spec_is_refused_naming_the_key(tmp_path, text, message, monkeypatch, capsys):
    spec = tmp_path / "spec.toml"
    spec.write_text(text.replace('"F"', f'"{(FLIGHTS / "appendix_d.toml").as_posix()}"'))
    with pytest.raises(FlightInputError, match=message):
        batch.load_spec(spec)

    def never(*args, **kwargs):
        raise AssertionError("planning started")

    monkeypatch.setattr(batch, "plan_cases", never)
    monkeypatch.setattr(batch, "spec_cases", never)
    assert cli.main(["batch", str(spec)]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and err.startswith("fuelplan: error: ")
    assert "spec.toml" in err  # the SPEC and, where it has one, the line


def test_bad_out_is_refused(tmp_path, capsys):
    spec = tmp_path / "spec.toml"
    spec.write_text(f'flights = ["{(FLIGHTS / "appendix_d.toml").as_posix()}"]\n')
    assert cli.main(["batch", str(spec), "--out", str(tmp_path / "rows.xlsx")]) == 2
    assert capsys.readouterr().err.startswith("fuelplan: error: --out: ")


# ---- grouping (the rule of fuelplan.batch's docstring, by hand) --------------------------------

def test_grouping_of_equal_dense_cases_balances_two_workers():
    # 20 cases of 0.4 s: T = 8 s, tau = clamp(8 / 8, 0.1, 1) = 1 s, k = 8 -> 8 tasks (multiple of 2)
    runs = batch.group_cases([0.4] * 20, workers=2)
    assert [len(r) for r in runs] == [3, 2, 3, 2, 3, 2, 3, 2]
    # 2,000 cases of 0.4 ms: T = 0.8 s, tau = 0.1 s, k = 8 tasks of 250
    runs = batch.group_cases([0.0004] * 2000, workers=2)
    assert [len(r) for r in runs] == [250] * 8
    # small: T = 10 ms -> one task a worker; a single case -> one task
    assert [len(r) for r in batch.group_cases([0.001] * 10, workers=2)] == [5, 5]
    assert batch.group_cases([5.0], workers=4) == [range(0, 1)]


def test_grouping_keeps_order_and_every_case():
    rng = np.random.default_rng(3)
    costs = list(rng.uniform(0.0, 0.5, 97))
    runs = batch.group_cases(costs, workers=3)
    assert [i for r in runs for i in r] == list(range(97))
    assert len(runs) % 3 == 0


# ---- a worker killed during a batch -------------------------------------------------------------

def test_a_killed_worker_is_survived():
    sample = load_flight(FLIGHTS / "appendix_d.toml")
    # 30 x 20 x 40 nodes, about 25 ms a plan: 40 cases in 8 tasks of about 0.12 s
    flight = dataclasses.replace(sample, altitude_nodes=30, velocity_nodes=20, distance_nodes=40)
    weights = [10800.0 + 25.0 * i for i in range(40)]
    flights = [dataclasses.replace(flight, landing_weight=w) for w in weights]
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address="127.0.0.1:0") as cluster, distributed.Client(cluster) as client:
        pids = client.run(os.getpid)
        killed = {}

        def kill_a_busy_worker():
            deadline = time.monotonic() + 60.0
            while time.monotonic() < deadline and not killed:
                busy = [w for w, tasks in client.processing().items() if tasks]
                if busy:
                    killed["pid"] = pids[busy[0]]
                    killed["tasks"] = len(client.processing()[busy[0]])
                    os.kill(killed["pid"], signal.SIGKILL)
                time.sleep(0.01)

        killer = threading.Thread(target=kill_a_busy_worker)
        killer.start()
        stats = {}
        frame = batch.plan_many(flights, client, min_cluster_seconds=0.0, stats=stats)
        killer.join()
        assert killed and killed["tasks"] >= 1, "no worker was killed while busy"
        assert stats["cluster"] and stats["tasks"] == 8 and stats["failed_tasks"] == 0
        assert killed["pid"] not in client.run(os.getpid).values()
    assert list(frame["status"]) == ["ok"] * 40
    for w, row in zip(weights[::4], frame.iloc[::4].itertuples()):
        p = fuelplan.plan(dataclasses.replace(flight, landing_weight=w))
        assert (row.departure_weight, row.burn_evaluations) == (p.departure_weight, p.burn_evaluations)
        assert row.iop == " ".join(str(x) for x in p.iop_path)
