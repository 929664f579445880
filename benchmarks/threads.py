"""Two threads planning two dense flights at once against one thread planning one (issue 16).

The core releases the GIL for the duration of a call (f2py's `threadsafe`, see
docs/architecture.md), so on a machine with two free cores two plans in two threads should
take about the time of one. Target: at most 1.3 times the time of one.

    python benchmarks/threads.py            # the dense 50x30x200 grid, 3 rounds
    python benchmarks/threads.py --quick    # the medium 30x20x60 grid, 3 rounds

Each round times one plan alone, then two plans started together in two threads (the
wall time until both have finished); the ratio is taken per round and the median reported.
The two flights are equal (two Flight objects built from the same seed), so that a ratio of
1.0 means perfect overlap; with different flights the slower one alone would set the floor.
Never part of the test suite; the ratio depends on what else runs on the machine.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import threading
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import flights  # noqa: E402
from fuelplan.flight import plan  # noqa: E402

DENSE = (50, 30, 200)
MEDIUM = (30, 20, 60)
TARGET = 1.3


def two_flights(size):
    m, n, p = size
    return [flights.synthetic(m, n, p, seed=0, mode="report", title=f"THREADS {s}") for s in (1, 2)]


def one_round(fl):
    t0 = time.perf_counter()
    alone = plan(fl[0])
    t_one = time.perf_counter() - t0
    out = [None, None]
    barrier = threading.Barrier(2)

    def work(i):
        barrier.wait()
        out[i] = plan(fl[i])

    threads = [threading.Thread(target=work, args=(i,)) for i in (0, 1)]
    t0 = time.perf_counter()
    c0 = time.process_time()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    t_two = time.perf_counter() - t0
    one_round.parallelism = (time.process_time() - c0) / t_two
    for got in out:
        np.testing.assert_array_equal(got.W, alone.W)
    return t_one, t_two


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="the medium grid instead of the dense one")
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args(argv)
    size = MEDIUM if args.quick else DENSE
    fl = two_flights(size)
    plan(fl[0])  # warm-up
    ratios = []
    for r in range(args.rounds):
        t_one, t_two = one_round(fl)
        ratios.append(t_two / t_one)
        # CPU seconds of the process per wall second while both threads ran: about 2 when they
        # run at once, at most about 1 when the GIL serialises them (less when others load it).
        print(f"  round {r + 1}: one plan {t_one:.3f} s, two plans in two threads {t_two:.3f} s, "
              f"ratio {t_two / t_one:.2f}, CPU s per wall s {one_round.parallelism:.2f}", flush=True)
    ratio = statistics.median(ratios)
    grid = "x".join(map(str, size))
    verdict = "met" if ratio <= TARGET else "not met"
    print(f"threads {grid}: two threads take {ratio:.2f}x the time of one (median of "
          f"{args.rounds}; target <= {TARGET}x: {verdict})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
