"""Batch planning on Dask (issue 14), in one run on this machine: plans per second for

  - 2,000 Appendix D cases (the sample swept over 2,000 landing weights, 10,800..11,700 lb), and
  - 20 dense cases (benchmarks/run.py's 50 x 30 x 200 flight over 20 landing weights),

each planned by a plain loop in one process (``fuelplan.plan`` per case), by
``fuelplan.plan_many`` in this process (no cluster), and by ``plan_many`` on a LocalCluster
of 1 and of 2 worker processes (started before the clock, warmed with a first batch); the
repetitions are interleaved (loop, in-process, 1 worker, 2 workers, loop, ...) so that a
change of the machine's load falls on all of them; the best wall time of each is kept (the
repetition least disturbed by other work on the shared machine), the median shown beside.
Also ``fuelplan batch`` end to end (a subprocess: imports, SPEC, cluster or not, Parquet).

    python benchmarks/batch.py            # writes its section of docs/performance.md
    python benchmarks/batch.py --quick    # fewer repetitions, 500 + 6 cases; writes nothing

Never part of the test suite. The section goes between the markers below in
docs/performance.md, which benchmarks/run.py keeps when it regenerates the file.
"""

from __future__ import annotations

import argparse
import dataclasses
import logging
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import flights  # noqa: E402
from run import DENSE, cpu_jiffies, dense_flight  # noqa: E402

import fuelplan  # noqa: E402

ROOT = HERE.parent
BEGIN = "<!-- benchmarks/batch.py: begin -->"
END = "<!-- benchmarks/batch.py: end -->"
TARGETS = {"two_over_one": 1.7, "batch_over_loop": 0.8}


def log(*args):
    print(*args, flush=True, file=sys.stderr)


def load() -> str:
    return " ".join(f"{x:.2f}" for x in os.getloadavg())


def plain_loop(flight, weights):
    for w in weights:
        fuelplan.plan(dataclasses.replace(flight, landing_weight=float(w)))


def batch(flight, weights, client, stats=None):
    frame = fuelplan.plan_many([flight], client, sweep={"landing_weight": [float(w) for w in weights]},
                               progress=False, min_cluster_seconds=0.0, stats=stats)
    assert (frame["status"] == "ok").all(), frame.loc[frame["status"] != "ok", "error"].iloc[0]
    return frame


def cluster(workers: int):
    from distributed import Client, LocalCluster

    c = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                     dashboard_address="127.0.0.1:0", silence_logs=logging.ERROR)
    client = Client(c)
    client.run(lambda: __import__("fuelplan").__version__)
    return c, client


def measure(name, flight, weights, clients, reps):
    """Median wall (s) of each way, interleaved; and the check that every way agrees."""
    ways = {"loop": lambda: plain_loop(flight, weights), "in-process": lambda: batch(flight, weights, None)}
    for k, client in clients.items():
        ways[f"{k} worker" + ("s" if k > 1 else "")] = (lambda c=client: batch(flight, weights, c))
    reference = batch(flight, weights, None)
    tasks = {}
    for k, client in clients.items():  # warm-up, and every row identical to the in-process one
        stats = {}
        assert batch(flight, weights, client, stats).equals(reference), f"{name}: {k} workers differ"
        tasks[k] = stats["tasks"]
    times = {w: [] for w in ways}
    busy0, _ = cpu_jiffies()
    own0 = os.times()
    t0 = time.perf_counter()
    loads = []
    for r in range(reps):
        loads.append(os.getloadavg()[0])
        for way, fn in ways.items():
            t = time.perf_counter()
            fn()
            times[way].append(time.perf_counter() - t)
        log(f"  {name} rep {r + 1}: " + ", ".join(f"{w} {times[w][-1]:.3f} s" for w in ways))
    elapsed = time.perf_counter() - t0
    busy1, _ = cpu_jiffies()
    own1 = os.times()
    hz = os.sysconf("SC_CLK_TCK")
    # CPU time of everything on the machine during the run, less this process's own and its
    # clusters' (their workers are children of the LocalCluster's nannies, not of us: count
    # the machine's total instead and say so)
    machine_cpu = (busy1 - busy0) / hz
    n = len(weights)
    out = {"name": name, "cases": n, "reps": reps, "elapsed_s": elapsed, "tasks": tasks,
           "machine_cpu_s": machine_cpu, "own_cpu_s": sum(own1[:4]) - sum(own0[:4]),
           "best_s": {w: float(np.min(t)) for w, t in times.items()},
           "median_s": {w: float(np.median(t)) for w, t in times.items()},
           "all_s": times, "loads": loads}
    # the best of the repetitions: the one least disturbed by the other engineers' work
    out["plans_per_s"] = {w: n / s for w, s in out["best_s"].items()}
    out["median_plans_per_s"] = {w: n / s for w, s in out["median_s"].items()}
    from fuelplan.batch import estimate_seconds

    out["estimated_s"] = n * estimate_seconds(flight.m, flight.n, int(flight.distance_nodes))
    return out


def end_to_end(spec_text: str, cases: int) -> dict:
    """``fuelplan batch SPEC --out x.parquet`` in a subprocess: its wall and its summary."""
    with tempfile.TemporaryDirectory() as tmp:
        spec = Path(tmp) / "spec.toml"
        spec.write_text(spec_text)
        out = Path(tmp) / "rows.parquet"
        exe = Path(sys.executable).parent / "fuelplan"
        t = time.perf_counter()
        proc = subprocess.run([str(exe), "batch", str(spec), "--out", str(out)],
                              capture_output=True, text=True, check=True)
        wall = time.perf_counter() - t
    summary = proc.stderr.strip().splitlines()[-1]
    assert f"{cases} cases, 0 failed" in summary, summary
    return {"wall_s": wall, "summary": summary}


def render(res) -> str:
    L = [BEGIN, "", "## 6. Batch planning on Dask (issue 14)", "",
         f"Generated by `python benchmarks/batch.py`; one run, {res['date']}, {res['elapsed_s']:.0f} s, "
         f"on the machine above ({res['cpus']} usable CPUs). Load average (1, 5, 15 min) at the "
         f"start {res['load_start']}, at the end {res['load_end']}: other engineers share these "
         "two cores, so the ratios below are taken within one run, the ways interleaved.", ""]
    L += ["| target (issue 14) | measured | |", "|---|---|---|"]
    for b in res["batches"]:
        p = b["plans_per_s"]
        r21 = p["2 workers"] / p["1 worker"]
        L.append(f"| {b['label']}: 2 workers at least {TARGETS['two_over_one']}x 1 worker | "
                 f"{r21:.2f}x | **{'met' if r21 >= TARGETS['two_over_one'] else 'not met'}** |")
    for b in res["batches"]:
        p = b["plans_per_s"]
        best = max(p["in-process"], p["2 workers"])
        way = "2 workers" if p["2 workers"] >= p["in-process"] else "in-process"
        r = best / p["loop"]
        L.append(f"| {b['label']}: the batch at least {TARGETS['batch_over_loop']}x the plain loop | "
                 f"{r:.2f}x ({way}; in-process {p['in-process'] / p['loop']:.2f}x, 1 worker "
                 f"{p['1 worker'] / p['loop']:.2f}x, 2 workers {p['2 workers'] / p['loop']:.2f}x) | "
                 f"**{'met' if r >= TARGETS['batch_over_loop'] else 'not met'}** |")
    busy = max(b["machine_cpu_s"] / (b["elapsed_s"] * res["cpus"]) for b in res["batches"])
    if busy > 0.9 and min(min(b["loads"]) for b in res["batches"]) > 1.0:
        L += ["", f"**Measured on a busy machine**: the 1-minute load stayed above 1 and the machine's "
              f"CPU seconds reached {busy:.0%} of the core-seconds available, most of them other "
              "engineers' work; a second worker then finds no free core, so the ratios to 1 worker say "
              "little about scaling. Run `python benchmarks/batch.py` again on a quiet machine."]
    L += ["", "Plans per second, from the best of the repetitions (its wall time, and the median "
          "wall time, in brackets):", "",
          "| batch | cases | plain loop | plan_many in-process | 1 worker | 2 workers | "
          "2 workers / 1 worker | 1-min load at each repetition | CPU s of the machine during the run |",
          "|---|---|---|---|---|---|---|---|---|"]
    for b in res["batches"]:
        p, s, med = b["plans_per_s"], b["best_s"], b["median_s"]
        cell = lambda w: f"{p[w]:,.1f} ({s[w]:.3f} s; {med[w]:.3f} s)"  # noqa: E731
        L.append(f"| {b['label']} | {b['cases']} | {cell('loop')} | {cell('in-process')} | "
                 f"{cell('1 worker')} | {cell('2 workers')} | {p['2 workers'] / p['1 worker']:.2f}x | "
                 + " ".join(f"{x:.2f}" for x in b["loads"]) + " | "
                 f"{b['machine_cpu_s']:.0f} of {b['elapsed_s'] * res['cpus']:.0f} core-s |")
    L += ["", "The grouping's cost estimate against the plain loop's time: "
          + ", ".join(f"{b['label']} {b['estimated_s']:.2f} s estimated, {b['median_s']['loop']:.2f} s "
                      "measured" for b in res["batches"]) + "."]
    L += ["", f"{res['reps']} repetitions of each way, interleaved; the clusters are "
          "`LocalCluster(n_workers=k, threads_per_worker=1, processes=True)`, started "
          f"({res['startup_s']['1']:.2f} s for 1 worker, {res['startup_s']['2']:.2f} s for 2) and "
          "warmed before the clock; every batch's rows were checked equal to the in-process rows "
          "first. The grouping (python/fuelplan/batch.py) made "
          + ", ".join(f"{t['tasks']} tasks of the {t['label']} batch on {t['workers']} "
                      f"worker{'s' if t['workers'] > 1 else ''}" for t in res["tasks"]) + ". "
          "The machine's CPU seconds count every process (ours, the workers, and other "
          "engineers'); a ratio of those to the core-seconds available near 1 means the run "
          "had the two cores to itself only if our own work accounts for them.", ""]
    L += ["`fuelplan batch` end to end (a subprocess: interpreter start, imports, SPEC, cluster "
          "start and shutdown when chosen, Parquet file):", "", "| SPEC | wall, s | summary line |",
          "|---|---|---|"]
    for e in res["end_to_end"]:
        L.append(f"| {e['label']} | {e['wall_s']:.2f} | `{e['summary']}` |")
    L += ["", "Below 2 s of estimated work on W workers' savings (`T (1 - 1/W) < 2 s`) the command "
          "plans in-process rather than start a LocalCluster, whose start and shutdown cost more "
          "than that on this machine.", "", END]
    return "\n".join(L)


def write_section(text: str, path: Path) -> None:
    old = path.read_text() if path.exists() else ""
    pattern = re.compile(re.escape(BEGIN) + r".*?" + re.escape(END), re.S)
    new = pattern.sub(lambda _: text, old) if pattern.search(old) else old.rstrip("\n") + "\n\n" + text
    path.write_text(new.rstrip("\n") + "\n")


def main(argv=None) -> int:
    logging.getLogger("distributed").setLevel(logging.WARNING)
    ap = argparse.ArgumentParser(description="fuelplan batch benchmarks (issue 14)")
    ap.add_argument("--quick", action="store_true", help="fewer cases and repetitions; writes nothing")
    ap.add_argument("--reps", type=int, default=None, help="repetitions of each way (default 5, quick 1)")
    ap.add_argument("--output", type=Path, default=None,
                    help="markdown file whose section to write (default docs/performance.md; --quick: none)")
    args = ap.parse_args(argv)
    reps = args.reps or (1 if args.quick else 5)
    n_small, n_dense = (500, 6) if args.quick else (2000, 20)
    res = {"date": time.strftime("%Y-%m-%d %H:%M %Z"), "load_start": load(), "reps": reps,
           "cpus": len(os.sched_getaffinity(0))}
    t0 = time.perf_counter()
    clients, clusters, startup = {}, [], {}
    for k in (1, 2):
        t = time.perf_counter()
        c, client = cluster(k)
        startup[str(k)] = time.perf_counter() - t
        clusters.append(c)
        clients[k] = client
    res["startup_s"] = startup
    m, n, p = DENSE
    plan_sets = [
        (f"{n_small:,} Appendix D", flights.appendix_d(), np.linspace(10800.0, 11700.0, n_small)),
        (f"{n_dense} dense {m}x{n}x{p}", dense_flight(), np.linspace(10500.0, 11500.0, n_dense)),
    ]
    res["batches"], res["tasks"] = [], []
    try:
        for label, flight, weights in plan_sets:
            log(f"{label}: {len(weights)} cases")
            b = measure(label, flight, weights, clients, reps)
            b["label"] = label
            res["batches"].append(b)
            res["tasks"] += [{"label": label, "workers": k, "tasks": t} for k, t in b["tasks"].items()]
    finally:
        for client in clients.values():
            client.close()
        for c in clusters:
            c.close()
    sample = (ROOT / "fixtures" / "flights" / "appendix_d.toml").as_posix()
    weights = ", ".join(f"{w:.4f}" for w in np.linspace(10800.0, 11700.0, n_small))
    res["end_to_end"] = [dict(label=f"the sample over {n_small:,} landing weights", **end_to_end(
        f'flights = ["{sample}"]\n[sweep]\nlanding_weight = [{weights}]\n', n_small))]
    res["elapsed_s"] = time.perf_counter() - t0
    res["load_end"] = load()
    text = render(res)
    out = args.output if args.output is not None else (None if args.quick else ROOT / "docs" / "performance.md")
    if out is not None:
        write_section(text, out)
        log(f"wrote its section of {out}")
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
