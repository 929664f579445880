"""fuelplan's benchmarks (issue 6), in one run on this machine:

  0. the numpy baseline checked against the core (benchmarks/check_baseline.py);
  1. the Appendix D solve through fuelplan.flight.plan, in-process: median and spread;
  2. fuel-burn evaluations per second on a dense grid (50 x 30 x 200 nodes, 1,600 nmi,
     8 waypoints with winds and temperatures aloft), the core's own count over the solve
     time, per wall second and per CPU second, with OMP_NUM_THREADS = 1 and 2 (subprocesses);
  3. the numpy baseline on the same flights, asserting the same path, W(1,1,1) to 1e-6
     relative and the same evaluation count, and the speed ratio;
  4. a scaling table over M, N and P with the fitted growth exponents;
  5. a memory check: resident memory before and after 10,000 plans of the sample;
  6. two threads planning two dense flights at once against one (benchmarks/threads.py).

    python benchmarks/run.py            # everything; writes docs/performance.md
    python benchmarks/run.py --quick    # fewer repetitions, smaller grids; writes nothing
                                        # unless --output is given

Never part of the test suite. Ratios are taken within one run.
"""

from __future__ import annotations

import argparse
import gc
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import check_baseline  # noqa: E402
import flights  # noqa: E402
import numpy_dp  # noqa: E402
import threads as threads_bench  # noqa: E402
import fuelplan  # noqa: E402
from fuelplan.flight import plan  # noqa: E402

ROOT = HERE.parent
DENSE = (50, 30, 200)
MEDIUM = (30, 20, 60)

TARGETS = {
    "appendix_d_ms": 0.5,           # median, ms
    "evals_per_core_s": 1e8,        # on the dense grid
    "numpy_ratio": 20.0,            # numpy time / core time on the dense grid
    "p_exponent": (0.85, 1.15),     # linear in P
    "mn_exponent": (1.7, 2.3),      # quadratic in M and in N, i.e. in M*N
}


# ----------------------------------------------------------------------------- helpers

def log(*args):
    print(*args, flush=True)


def rss_kib() -> int:
    """VmRSS of this process, KiB (/proc/self/status)."""
    with open("/proc/self/status") as fh:
        for line in fh:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    raise RuntimeError("no VmRSS in /proc/self/status")


def timed(fn, reps: int):
    """Wall times (s) of ``reps`` calls, and the CPU time (s) of all of them."""
    wall = np.empty(reps)
    c0 = time.process_time()
    for r in range(reps):
        t0 = time.perf_counter()
        fn()
        wall[r] = time.perf_counter() - t0
    return wall, time.process_time() - c0


def cpu_jiffies() -> tuple[int, int]:
    """Busy and steal jiffies of the whole machine so far (/proc/stat)."""
    with open("/proc/stat") as fh:
        f = [int(x) for x in fh.readline().split()[1:]]
    user, nice, system, idle, iowait, irq, softirq, steal = (f + [0] * 8)[:8]
    return user + nice + system + irq + softirq, steal


def fit_exponent(x, t) -> float:
    """Least-squares slope of log t against log x."""
    return float(np.polyfit(np.log(np.asarray(x, float)), np.log(np.asarray(t, float)), 1)[0])


def machine() -> dict:
    info = {}
    model = "?"
    with open("/proc/cpuinfo") as fh:
        for line in fh:
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    info["cpu"] = model
    info["logical_cpus"] = os.cpu_count()
    try:
        info["usable_cpus"] = len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover
        info["usable_cpus"] = os.cpu_count()
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True, check=True).stdout
        for line in out.splitlines():
            key, _, val = line.partition(":")
            if key.strip() in ("Thread(s) per core", "Core(s) per socket", "Socket(s)",
                               "Hypervisor vendor", "L2 cache", "L3 cache"):
                info[key.strip()] = val.strip()
    except (OSError, subprocess.CalledProcessError):
        pass
    info["load_average_start"] = " ".join(f"{x:.2f}" for x in os.getloadavg())
    info["kernel"] = platform.release()
    info["python"] = platform.python_version()
    info["numpy"] = np.__version__
    try:
        cfg = np.show_config(mode="dicts")
        blas = cfg["Build Dependencies"]["blas"]
        info["numpy_blas"] = f"{blas.get('name')} {blas.get('version')}"
        simd = cfg.get("SIMD Extensions", {})
        info["numpy_simd"] = ", ".join(simd.get("found", []))
    except Exception:  # noqa: BLE001
        pass
    for var in ("OPENBLAS_CORETYPE", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        info[var] = os.environ.get(var, "(not set)")
    info["fuelplan"] = f"{getattr(fuelplan, '__version__', '?')} from {Path(fuelplan.__file__).parent}"
    try:
        rev = subprocess.run(["git", "-C", str(ROOT), "describe", "--always", "--dirty"],
                             capture_output=True, text=True, check=True).stdout.strip()
        branch = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--abbrev-ref", "HEAD"],
                                capture_output=True, text=True, check=True).stdout.strip()
        info["benchmarks_checkout"] = f"{branch} @ {rev}"
    except (OSError, subprocess.CalledProcessError):
        pass
    try:
        info["gfortran"] = subprocess.run(["gfortran", "--version"], capture_output=True, text=True,
                                          check=True).stdout.splitlines()[0]
    except (OSError, subprocess.CalledProcessError, IndexError):
        info["gfortran"] = "(not found)"
    return info


def dense_flight(mode: str = "report"):
    m, n, p = DENSE
    return flights.synthetic(m, n, p, seed=0, mode=mode, title="DENSE 50x30x200")


# ----------------------------------------------------------------------------- 1. Appendix D

def bench_appendix_d(reps: int) -> list[dict]:
    rows = []
    for mode in ("1982", "report"):
        f = flights.appendix_d(mode)
        for _ in range(max(50, reps // 20)):
            plan(f)
        wall, cpu = timed(lambda: plan(f), reps)
        ms = wall * 1e3
        p5, p25, p50, p75, p95 = np.percentile(ms, [5, 25, 50, 75, 95])
        rows.append({"mode": mode, "reps": reps, "median_ms": p50, "p25_ms": p25, "p75_ms": p75,
                     "iqr_ms": p75 - p25, "p5_ms": p5, "p95_ms": p95, "min_ms": float(ms.min()),
                     "mean_ms": float(ms.mean()), "evals": plan(f).burn_evaluations,
                     "cpu_per_call_ms": cpu / reps * 1e3})
        log(f"  Appendix D ({mode}): median {p50:.4f} ms, IQR {p25:.4f}..{p75:.4f} ms over {reps}")
    rows[0]["in_core_call_ms"] = _in_core_call_ms(flights.appendix_d("1982"), min(reps, 1000))
    return rows


def _in_core_call_ms(f, reps: int):
    """Median time (ms) inside the wrapped core call of plan (fuelplan.flight._api.plan, the
    f90wrap facade: argument conversion and the Fortran), to tell the Python side's share.
    None when the wrapper is laid out otherwise."""
    import fuelplan.flight as fl
    api = getattr(fl, "_api", None)
    orig = getattr(api, "plan", None)
    if orig is None:
        return None
    acc = []

    def wrapped(*a, **k):
        t0 = time.perf_counter()
        out = orig(*a, **k)
        acc.append(time.perf_counter() - t0)
        return out

    try:
        api.plan = wrapped
        for _ in range(reps):
            plan(f)
    finally:
        api.plan = orig
    return float(np.median(acc) * 1e3)


# ----------------------------------------------------------------------------- 2. dense grid

def bench_dense(reps: int, mode: str = "report") -> dict:
    f = dense_flight(mode)
    first = plan(f)  # warm-up, and the count
    wall, cpu = timed(lambda: plan(f), reps)
    evals = first.burn_evaluations
    med = float(np.median(wall))
    return {"grid": "x".join(map(str, DENSE)), "mode": mode, "reps": reps, "evals": evals,
            "median_s": med, "min_s": float(wall.min()), "max_s": float(wall.max()),
            "cpu_s_per_solve": cpu / reps, "evals_per_s": evals / med,
            "evals_per_cpu_s": evals / (cpu / reps),
            "candidate_moves": int((DENSE[0] * DENSE[1]) ** 2 * (DENSE[2] - 3) + 2 * DENSE[0] * DENSE[1]),
            "omp_num_threads": os.environ.get("OMP_NUM_THREADS", "(not set)")}


def bench_dense_threads(threads: list[int], reps: int) -> list[dict]:
    """The dense measurement in a fresh process per OMP_NUM_THREADS (the core reads it at
    start-up; without OpenMP in the core the setting changes nothing)."""
    rows = []
    for t in threads:
        env = dict(os.environ, OMP_NUM_THREADS=str(t))
        out = subprocess.run([sys.executable, str(Path(__file__)), "--dense-only", "--reps", str(reps)],
                             env=env, capture_output=True, text=True, check=True).stdout
        row = json.loads(out.strip().splitlines()[-1])
        rows.append(row)
        log(f"  dense {row['grid']} OMP_NUM_THREADS={t}: {row['median_s']:.3f} s, "
            f"{row['evals_per_s'] / 1e6:.1f} M evaluations/s wall, "
            f"{row['evals_per_cpu_s'] / 1e6:.1f} M per CPU second")
    return rows


# ----------------------------------------------------------------------------- 3. numpy

def bench_numpy(quick: bool) -> list[dict]:
    cases = [("Appendix D (1982)", flights.appendix_d("1982"), 200 if not quick else 30, 30 if not quick else 10),
             ("Appendix D (report)", flights.appendix_d("report"), 200 if not quick else 30, 30 if not quick else 10),
             ("medium " + "x".join(map(str, MEDIUM)),
              flights.synthetic(*MEDIUM, seed=11, mode="report", title="MEDIUM"), 5, 2)]
    if not quick:
        cases.append(("dense " + "x".join(map(str, DENSE)), dense_flight(), 3, 1))
    rows = []
    for name, f, core_reps, np_reps in cases:
        core = plan(f)
        base = numpy_dp.solve(f)
        check = check_baseline.compare(f, core=core, baseline=base)   # asserts
        # interleaved, so that a disturbance affects both sides alike
        ct, nt = [], []
        for r in range(max(core_reps, np_reps)):
            if r < core_reps:
                t0 = time.perf_counter()
                plan(f)
                ct.append(time.perf_counter() - t0)
            if r < np_reps:
                t0 = time.perf_counter()
                numpy_dp.solve(f)
                nt.append(time.perf_counter() - t0)
        core_t, np_t = np.median(ct), np.median(nt)
        rows.append({"flight": name, "evals": core.burn_evaluations, "core_s": float(core_t),
                     "numpy_s": float(np_t), "ratio": float(np_t / core_t),
                     "core_reps": core_reps, "numpy_reps": np_reps,
                     "w111_rel": check["w111_rel"], "w_max_rel": check["w_max_rel"]})
        log(f"  {name}: core {core_t * 1e3:.3f} ms, numpy {np_t * 1e3:.3f} ms, "
            f"core is {np_t / core_t:.1f}x faster (same path, W(1,1,1) rel {check['w111_rel']:.1e})")
    return rows


# ----------------------------------------------------------------------------- 4. scaling

def scaling(quick: bool) -> dict:
    """Vary one of M, N, P at a time. M and N at a fixed 600 nmi route with P = 60 (the
    altitude spacing shrinks with M, so the climb window in nodes grows with it); P at a fixed
    8 nmi segment length (the route grows with P), so each stage does the same work."""
    base_m, base_n, base_p = 16, 12, 60
    series = {
        "M": [(m, base_n, base_p) for m in ((8, 12, 16, 24, 32) if quick else (10, 14, 20, 28, 40))],
        "N": [(base_m, n, base_p) for n in ((6, 9, 12, 18, 24) if quick else (8, 11, 16, 23, 32))],
        "P": [(base_m, base_n, p) for p in ((25, 50, 100, 200) if quick else (25, 50, 100, 200, 400))],
    }
    out = {}
    budget = 2.0 if quick else 6.0  # seconds per dimension
    for dim, sizes in series.items():
        cases = []
        for m, n, p in sizes:
            dist = 600.0 if dim != "P" else 8.0 * (p - 1)
            f = flights.synthetic(m, n, p, seed=3, mode="report", distance=dist, title="SCALING")
            cases.append((m, n, p, f, plan(f).burn_evaluations))
        # Round robin: one solve of every size a round, so that anything else running on the
        # machine meanwhile slows all sizes alike rather than a few.
        times = [[] for _ in cases]
        start = time.perf_counter()
        rounds = 0
        while rounds < 5 or (time.perf_counter() - start < budget and rounds < 200):
            for c, case in enumerate(cases):
                t0 = time.perf_counter()
                plan(case[3])
                times[c].append(time.perf_counter() - t0)
            rounds += 1
        rows = [{"M": m, "N": n, "P": p, "evals": e, "median_s": float(np.median(t)),
                 "min_s": float(np.min(t)), "reps": len(t)}
                for (m, n, p, _, e), t in zip(cases, times)]
        x = [r[dim] for r in rows]
        # The fastest solve of each size: the least disturbed by anything else on the machine.
        out[dim] = {"rows": rows, "exponent": fit_exponent(x, [r["min_s"] for r in rows]),
                    "median_exponent": fit_exponent(x, [r["median_s"] for r in rows]),
                    "evals_exponent": fit_exponent(x, [r["evals"] for r in rows])}
        log(f"  scaling in {dim}: time exponent {out[dim]['exponent']:.2f} "
            f"(of the medians {out[dim]['median_exponent']:.2f}; evaluations "
            f"{out[dim]['evals_exponent']:.2f}; {rounds} rounds)")
    return out


# ----------------------------------------------------------------------------- 6. threads

def bench_threads(quick: bool) -> dict:
    size = threads_bench.MEDIUM if quick else threads_bench.DENSE
    fl = threads_bench.two_flights(size)
    plan(fl[0])
    rounds = [threads_bench.one_round(fl) for _ in range(3)]
    ratio = float(np.median([two / one for one, two in rounds]))
    grid = "x".join(map(str, size))
    log(f"  threads {grid}: two plans in two threads take {ratio:.2f}x the time of one "
        f"(median of {len(rounds)}; target <= {threads_bench.TARGET}x)")
    return {"grid": grid, "rounds": rounds, "ratio": ratio}


# ----------------------------------------------------------------------------- 5. memory

def memory(plans: int) -> dict:
    f = flights.appendix_d("1982")
    for _ in range(200):
        plan(f)
    gc.collect()
    before = rss_kib()
    t0 = time.perf_counter()
    for _ in range(plans):
        plan(f)
    elapsed = time.perf_counter() - t0
    gc.collect()
    after = rss_kib()
    log(f"  memory: VmRSS {before} KiB before, {after} KiB after {plans} plans")
    return {"plans": plans, "before_kib": before, "after_kib": after, "delta_kib": after - before,
            "per_plan_bytes": (after - before) * 1024 / plans, "elapsed_s": elapsed}


# ----------------------------------------------------------------------------- report

def _met(ok: bool) -> str:
    return "**met**" if ok else "**not met**"


def render(res: dict) -> str:
    L = []
    a = L.append
    mach = res["machine"]
    a("# Performance")
    a("")
    a("Generated by `python benchmarks/run.py` (issue 6); do not edit by hand.")
    a(f"One run on the machine below, {res['date']}, {res['elapsed_s']:.0f} s"
      f"{' (--quick: fewer repetitions, smaller grids)' if res['quick'] else ''}.")
    a("The numpy baseline is `benchmarks/numpy_dp.py`, a vectorised implementation of the same")
    a("dynamic program (turboprop form only), checked against the core before anything is timed.")
    a("")
    a("## Targets")
    a("")
    a("| target (issue 6) | measured | |")
    a("|---|---|---|")
    ad = res["appendix_d"][0]
    a(f"| Appendix D solve under {TARGETS['appendix_d_ms']} ms median | {ad['median_ms']:.4f} ms median "
      f"(1982 mode, {ad['reps']} solves) | {_met(ad['median_ms'] < TARGETS['appendix_d_ms'])} |")
    one = next((r for r in res["dense_threads"] if r["omp_num_threads"] == "1"), res["dense"])
    a(f"| at least 1e8 fuel-burn evaluations/s per core on the dense grid | "
      f"{one['evals_per_cpu_s']:.3g} per CPU second ({one['grid']}, OMP_NUM_THREADS=1) | "
      f"{_met(one['evals_per_cpu_s'] >= TARGETS['evals_per_core_s'])} |")
    ratio_row = res["numpy"][-1]
    a(f"| at least {TARGETS['numpy_ratio']:.0f}x faster than the numpy baseline | {ratio_row['ratio']:.1f}x on "
      f"the {ratio_row['flight']} flight | {_met(ratio_row['ratio'] >= TARGETS['numpy_ratio'])} |")
    sc = res["scaling"]
    lo, hi = TARGETS["p_exponent"]
    a(f"| cost linear in P (fitted exponent in [{lo}, {hi}]) | {sc['P']['exponent']:.2f} | "
      f"{_met(lo <= sc['P']['exponent'] <= hi)} |")
    lo, hi = TARGETS["mn_exponent"]
    ok = all(lo <= sc[d]["exponent"] <= hi for d in ("M", "N"))
    a(f"| cost quadratic in M*N (exponents in M and in N in [{lo}, {hi}]) | M {sc['M']['exponent']:.2f}, "
      f"N {sc['N']['exponent']:.2f} | {_met(ok)} |")
    a("")
    if not ok:
        a("The full method makes (M N)^2 moves a stage; the core evaluates only the moves that the "
          "climb gradient, the smoothness flags and the 90,000 lb sentinel allow, so its time grows "
          "more slowly than quadratically (the exponents of its evaluation count are in the scaling "
          "table below), and part of its time is work linear in M N a stage (the successor lists, "
          "the per-pair quantities). Slower growth than the method implies, not faster.")
        a("")
    a("## Machine")
    a("")
    a("| | |")
    a("|---|---|")
    for k, v in mach.items():
        a(f"| {k} | {v} |")
    a("")
    a("The load averages (1, 5, 15 min) and the CPU time of other processes during the run")
    a("(/proc/stat less this run's own) show whether anything else ran on the machine meanwhile;")
    a("with two vCPUs that may share a physical core, such load slows the core's solves.")
    a("The core is single-threaded unless it was built with OpenMP; the numpy baseline uses")
    a("elementwise ufuncs, gathers and reductions only (no BLAS call), so the BLAS and its threads")
    a("do not enter. numpy's SIMD exp and power differ from glibc's (which the core calls) in the")
    a("last bit for some arguments, so the two agree to about 1e-16 relative, not bit for bit.")
    a("")
    a("## 0. The baseline against the core")
    a("")
    chk = res["check"]
    a(f"{len(chk)} comparisons (benchmarks/check_baseline.py: Appendix D in both modes and variants,")
    a("random routes, a jet stream that cuts moves by ground speed, a high arrival with unreachable")
    a(f"nodes{'' if res['quick'] else ', the two dense flights'}): the same optimum path, W(1,1,1) and")
    a("evaluation count every time. On the small flights both forms of the baseline are compared")
    a("(pruned: burns only for the allowed moves; dense: every move, masked); auto picks per stage.")
    a("")
    a("| flight | form | evaluations | W(1,1,1) rel. diff | max rel. diff of W | IOP / IFLAG entries differing |")
    a("|---|---|---:|---:|---:|---:|")
    for r in chk:
        a(f"| {r['flight']} | {r['form']} | {r['evaluations']} | {r['w111_rel']:.1e} | {r['w_max_rel']:.1e} | "
          f"{r['iop_differ']} / {r['iflag_differ']} |")
    a("")
    a("## 1. The Appendix D solve, in-process")
    a("")
    a("`fuelplan.flight.plan` on fixtures/flights/appendix_d.toml (weather, matrix, dynamic program,")
    a("path, forward burn, and the Python wrapper), after a warm-up; times of single calls.")
    a("")
    a("| mode | solves | median ms | IQR ms (p25..p75) | p5..p95 ms | min ms | mean ms | evaluations |")
    a("|---|---:|---:|---|---|---:|---:|---:|")
    for r in res["appendix_d"]:
        a(f"| {r['mode']} | {r['reps']} | {r['median_ms']:.4f} | {r['iqr_ms']:.4f} ({r['p25_ms']:.4f}..{r['p75_ms']:.4f}) | "
          f"{r['p5_ms']:.4f}..{r['p95_ms']:.4f} | {r['min_ms']:.4f} | {r['mean_ms']:.4f} | {r['evals']} |")
    a("")
    inside = res["appendix_d"][0].get("in_core_call_ms")
    if inside is not None:
        a(f"Of the 1982-mode solve, {inside:.4f} ms (median) is spent inside the wrapped core call")
        a("(`fuelplan.flight._api.plan`: f90wrap's argument handling and the Fortran); the rest is")
        a("the Python side of `plan` (arrays in, the Plan out).")
        a("")
    a("## 2. Fuel-burn evaluations per second on the dense grid")
    a("")
    d = res["dense"]
    a("A synthetic 1,600 nmi route, 8 waypoints with winds and temperatures aloft at 3 to 5")
    a(f"altitudes (benchmarks/flights.py, seed 0, report mode), {d['grid']} nodes (M x N x P):")
    a(f"{d['candidate_moves']:.3g} candidate moves, of which the core evaluates {d['evals']} burns")
    a("(its own count, Plan.burn_evaluations: the burns computed after the sentinel, flag and")
    a("gradient checks with a positive ground speed). Rate = evaluations / median solve time; per")
    a("core = evaluations / CPU time of the process (all threads).")
    a("")
    a("| OMP_NUM_THREADS | solves | median s | min..max s | evaluations/s (wall) | evaluations per CPU second |")
    a("|---|---:|---:|---|---:|---:|")
    for r in res["dense_threads"] or [d]:
        a(f"| {r['omp_num_threads']} | {r['reps']} | {r['median_s']:.3f} | {r['min_s']:.3f}..{r['max_s']:.3f} | "
          f"{r['evals_per_s']:.3g} | {r['evals_per_cpu_s']:.3g} |")
    a("")
    a("## 3. The core against the numpy baseline")
    a("")
    a("Whole solves on both sides (nodes, weather, dynamic program, path); the core through")
    a("`plan`, which also burns the path forward. Each row asserted the same path, W(1,1,1) to 1e-6")
    a("relative and the same evaluation count first.")
    a("")
    a("| flight | evaluations | core s (median) | numpy s (median) | solves core / numpy | core faster by | W(1,1,1) rel. diff |")
    a("|---|---:|---:|---:|---:|---:|---:|")
    for r in res["numpy"]:
        a(f"| {r['flight']} | {r['evals']} | {r['core_s']:.4g} | {r['numpy_s']:.4g} | "
          f"{r['core_reps']} / {r['numpy_reps']} | {r['ratio']:.1f}x | {r['w111_rel']:.1e} |")
    a("")
    a("The baseline prunes the forbidden moves before the burn where that is faster (stages with")
    a(f"fewer than {numpy_dp.PRUNE_BELOW:.0%} of the moves allowed) and otherwise computes every move")
    a("and masks. The target is judged on the last row (the dense grid; with --quick, the medium one).")
    a("")
    a("## 4. Scaling in M, N and P")
    a("")
    a("One dimension at a time (benchmarks/flights.py, seed 3, report mode). M and N on a 600 nmi")
    a("route with P = 60; P with 8 nmi segments (the route grows with P, so each stage is alike).")
    a("Exponent: least-squares slope of log(time) against log(size), time the fastest of the")
    a("solves of each size (the least disturbed; the slope of the medians is given too); the method")
    a("implies about 2")
    a("in M and in N (a stage has (M N)^2 candidate moves) and 1 in P. The exponent of the")
    a("evaluation count is given beside it: the climb-gradient and flag cuts remove a share of the")
    a("moves that shrinks as M grows, so at these sizes the count grows a little slower than M^2.")
    a("")
    for dim in ("M", "N", "P"):
        s = sc[dim]
        a(f"**{dim}**: time exponent **{s['exponent']:.2f}** (of the medians {s['median_exponent']:.2f}), "
          f"evaluation-count exponent {s['evals_exponent']:.2f}")
        a("")
        a("| M | N | P | evaluations | fastest s | median s | solves | evaluations/s (fastest) |")
        a("|---:|---:|---:|---:|---:|---:|---:|---:|")
        for r in s["rows"]:
            a(f"| {r['M']} | {r['N']} | {r['P']} | {r['evals']} | {r['min_s']:.4g} | {r['median_s']:.4g} | "
              f"{r['reps']} | {r['evals'] / r['min_s']:.3g} |")
        a("")
    a("## 5. Memory")
    a("")
    mem = res["memory"]
    a(f"The sample planned {mem['plans']} times in one process after 200 warm-up plans; VmRSS from")
    a("/proc/self/status.")
    a("")
    a("| plans | VmRSS before KiB | VmRSS after KiB | change KiB | per plan bytes |")
    a("|---:|---:|---:|---:|---:|")
    a(f"| {mem['plans']} | {mem['before_kib']} | {mem['after_kib']} | {mem['delta_kib']} | {mem['per_plan_bytes']:.2f} |")
    a("")
    thr = res.get("threads")
    if thr:
        a("## 6. Two threads")
        a("")
        a(f"Two {thr['grid']} flights planned at once in two threads (the core releases the GIL,")
        a("docs/architecture.md) against one planned alone, per round; target at most "
          f"{threads_bench.TARGET}x the time of one.")
        a("")
        a("| round | one plan s | two plans in two threads s | ratio |")
        a("|---:|---:|---:|---:|")
        for i, (one, two) in enumerate(thr["rounds"], 1):
            a(f"| {i} | {one:.3f} | {two:.3f} | {two / one:.2f} |")
        a(f"| median | | | **{thr['ratio']:.2f}** |")
        a("")
    return "\n".join(L)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description="fuelplan benchmarks (issue 6)")
    ap.add_argument("--quick", action="store_true", help="fewer repetitions and smaller grids")
    ap.add_argument("--output", type=Path, default=None,
                    help="markdown file to write (default docs/performance.md; --quick: none)")
    ap.add_argument("--json", type=Path, default=None, help="also write the raw results as JSON")
    ap.add_argument("--threads", default="1,2", help="OMP_NUM_THREADS values for the dense grid")
    ap.add_argument("--dense-only", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--reps", type=int, default=3, help=argparse.SUPPRESS)
    args = ap.parse_args(argv)

    if args.dense_only:
        print(json.dumps(bench_dense(args.reps)))
        return 0

    t0 = time.perf_counter()
    busy0, steal0 = cpu_jiffies()
    own0 = os.times()
    res = {"quick": args.quick, "date": time.strftime("%Y-%m-%d %H:%M %Z"), "machine": machine()}
    log("machine: " + "; ".join(f"{k}={v}" for k, v in res["machine"].items()))
    log("0. the numpy baseline against the core")
    res["check"] = check_baseline.check(quick=args.quick, verbose=False)
    log(f"  {len(res['check'])} comparisons agree")
    log("1. Appendix D solve")
    res["appendix_d"] = bench_appendix_d(500 if args.quick else 3000)
    log("2. dense grid")
    dense_reps = 1 if args.quick else 3
    res["dense"] = bench_dense(dense_reps)
    threads = [int(t) for t in args.threads.split(",") if t.strip()]
    res["dense_threads"] = bench_dense_threads(threads, dense_reps) if threads else []
    log("3. numpy baseline")
    res["numpy"] = bench_numpy(args.quick)
    log("4. scaling")
    res["scaling"] = scaling(args.quick)
    log("5. memory")
    res["memory"] = memory(2000 if args.quick else 10000)
    log("6. two threads")
    res["threads"] = bench_threads(args.quick)
    res["elapsed_s"] = time.perf_counter() - t0
    res["machine"]["load_average_end"] = " ".join(f"{x:.2f}" for x in os.getloadavg())
    busy1, steal1 = cpu_jiffies()
    own1 = os.times()
    hz = os.sysconf("SC_CLK_TCK")
    own = sum(own1[:4]) - sum(own0[:4])
    res["machine"]["cpu_seconds_of_others_during_run"] = (
        f"{max(0.0, (busy1 - busy0) / hz - own):.0f} s of {res['elapsed_s'] * (os.cpu_count() or 1):.0f} "
        f"core-seconds (steal {(steal1 - steal0) / hz:.0f} s)")

    text = render(res)
    out = args.output if args.output is not None else (None if args.quick else ROOT / "docs" / "performance.md")
    if out is not None:
        # keep the section benchmarks/batch.py writes (issue 14) between its markers
        old = out.read_text() if out.exists() else ""
        begin, end = "<!-- benchmarks/batch.py: begin -->", "<!-- benchmarks/batch.py: end -->"
        if begin in old and end in old:
            text += "\n\n" + old[old.index(begin):old.index(end) + len(end)]
        out.write_text(text + "\n")
        log(f"wrote {out}")
    else:
        print()
        print(text)
    if args.json:
        args.json.write_text(json.dumps(res, indent=1, default=float))
    log(f"done in {res['elapsed_s']:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
