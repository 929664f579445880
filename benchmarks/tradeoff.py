"""Issue 10: a 20-point trade-off sweep (fuelplan.costindex.tradeoff) on the Appendix D flight,
target under 50 ms; and the fuel-only plan at CI = 0 beside the same flight at CI > 0.

    python benchmarks/tradeoff.py

Never part of the test suite (nothing timed in tests)."""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

import dataclasses  # noqa: E402

from fuelplan import costindex  # noqa: E402
from fuelplan.flight import plan  # noqa: E402
from fuelplan.flightfile import load_flight  # noqa: E402

TARGET_MS = 50.0


def timed(fn, reps):
    out = []
    for _ in range(reps):
        t0 = time.perf_counter()
        fn()
        out.append((time.perf_counter() - t0) * 1e3)
    return out


def main() -> int:
    flight = load_flight(ROOT / "fixtures" / "flights" / "appendix_d.toml")
    for _ in range(5):
        costindex.tradeoff(flight, 20)
    sweep = timed(lambda: costindex.tradeoff(flight, 20), 30)
    ci300 = dataclasses.replace(flight, cost_index=300.0)
    p0 = timed(lambda: plan(flight), 500)
    p300 = timed(lambda: plan(ci300), 500)
    med = statistics.median(sweep)
    print(f"20-point trade-off sweep, Appendix D: median {med:.2f} ms, min {min(sweep):.2f} ms over 30 "
          f"(target < {TARGET_MS:.0f} ms: {'met' if med < TARGET_MS else 'NOT met'})")
    print(f"one plan at CI = 0: median {statistics.median(p0):.4f} ms; at CI = 300 lb/h: "
          f"median {statistics.median(p300):.4f} ms (500 each)")
    return 0 if med < TARGET_MS else 1


if __name__ == "__main__":
    sys.exit(main())
