"""The numpy baseline (benchmarks/numpy_dp.py) against the core: the same optimum path, the same
W(1,1,1) to 1e-6 relative and the same fuel-burn evaluation count, on the Appendix D flight in
both modes and on random and dense synthetic flights. Not part of the test suite (it is slow
and belongs to the benchmarks); run it with

    python benchmarks/check_baseline.py [--quick]

benchmarks/run.py runs the same check (``check``) before it measures anything.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import flights  # noqa: E402
import numpy_dp  # noqa: E402
from fuelplan.flight import plan  # noqa: E402

RTOL = 1e-6


def compare(flight, *, pruned=None, core=None, baseline=None) -> dict:
    """Plan ``flight`` with the core and the baseline; assert the path, W(1,1,1) and the
    evaluation count agree, and return what else was compared (for the report)."""
    core = core if core is not None else plan(flight)
    base = baseline if baseline is not None else numpy_dp.solve(flight, pruned=pruned)
    where = f"{flight.title} ({flight.mode}, {flight.m}x{flight.n}x{flight.distance_nodes})"
    assert np.array_equal(base.distance_nodes, core.distance_nodes), f"{where}: distance nodes"
    assert np.array_equal(base.altitude_nodes, core.altitude_nodes), f"{where}: altitude nodes"
    assert np.array_equal(base.velocity_nodes, core.velocity_nodes), f"{where}: velocity nodes"
    assert np.array_equal(base.altitude_index, core.altitude_index), \
        f"{where}: altitude path {base.altitude_index} vs the core's {core.altitude_index}"
    assert np.array_equal(base.velocity_index, core.velocity_index), \
        f"{where}: velocity path {base.velocity_index} vs the core's {core.velocity_index}"
    rel = abs(base.departure_weight - core.departure_weight) / abs(core.departure_weight)
    assert rel <= RTOL, f"{where}: W(1,1,1) {base.departure_weight!r} vs {core.departure_weight!r}"
    assert base.burn_evaluations == core.burn_evaluations, \
        f"{where}: {base.burn_evaluations} evaluations vs the core's {core.burn_evaluations}"
    reach = core.W < numpy_dp.W_UNREACHABLE
    return {
        "flight": where,
        "w111_rel": rel,
        "w_max_rel": float(np.max(np.abs(base.W - core.W) / np.abs(core.W))),
        "w_bits_differ": int(np.count_nonzero(base.W != core.W)),
        "reachable": int(np.count_nonzero(reach)),
        "iop_differ": int(np.count_nonzero(base.IOP != core.IOP)),
        "iflag_differ": int(np.count_nonzero(base.IFLAG != core.IFLAG)),
        "two_percent_equal": base.two_percent_kept == core.two_percent_kept,
        "evaluations": core.burn_evaluations,
    }


def cases(quick: bool = False):
    """The flights compared: Appendix D in both modes, variants of it, and synthetic flights
    (random routes, winds and temperatures; strong winds that cut moves by ground speed; the
    smallest P; given altitude nodes; other climb gradients and 2% thresholds)."""
    for mode in ("1982", "report"):
        yield flights.appendix_d(mode)
    d = flights.appendix_d("report")
    for p in (2, 3):
        yield dataclasses.replace(d, title=f"APPX D P={p}", distance_nodes=p,
                                  waypoints=(d.waypoints[0], d.waypoints[-1]))
    yield dataclasses.replace(d, title="APPX D P=5", distance_nodes=5)
    yield dataclasses.replace(d, title="APPX D 5% GRAD 5%", climb_gradient=0.05, two_percent=0.05)
    yield dataclasses.replace(flights.appendix_d("1982"), title="APPX D NO 2%", two_percent=0.0)
    yield dataclasses.replace(d, title="APPX D GIVEN ALT",
                              altitude_nodes=(5000.0, 9000.0, 14000.0, 20000.0, 26000.0, 31000.0))
    sizes = [(6, 5, 12), (10, 8, 20), (12, 10, 30), (8, 12, 25)]
    for s, (m, n, p) in enumerate(sizes):
        for mode in ("1982", "report"):
            yield flights.synthetic(m, n, p, seed=100 + s, mode=mode, title=f"RANDOM {s}",
                                    distance=float(200 + 150 * s), waypoints=3 + s)
    # the headwind reaches the true airspeed aloft: moves cut by ground speed
    for mode in ("1982", "report"):
        yield flights.jet_stream(mode)
    # a high arrival and a 3% climb limit: nodes from which the arrival cannot be reached
    yield dataclasses.replace(d, title="APPX D HIGH ARRIVAL", arrival_altitude=25000.0,
                              climb_gradient=0.03)
    if not quick:
        yield flights.synthetic(30, 20, 60, seed=11, mode="report", title="DENSE 30x20x60")
        yield flights.synthetic(50, 30, 200, seed=0, mode="report", title="DENSE 50x30x200")


def check(quick: bool = False, verbose: bool = True) -> list[dict]:
    rows = []
    for flight in cases(quick):
        t0 = time.perf_counter()
        core = plan(flight)
        small = flight.m * flight.n <= 300
        # On the small flights both forms of the baseline (pruned and dense) are compared.
        for pruned in ((True, False) if small else (None,)):
            row = compare(flight, pruned=pruned, core=core)
            row["form"] = {True: "pruned", False: "dense", None: "auto"}[pruned]
            rows.append(row)
            if verbose:
                print(f"ok  {row['flight']:<44} {row['form']:<6} evals {row['evaluations']:>10}"
                      f"  W111 rel {row['w111_rel']:.1e}  W max rel {row['w_max_rel']:.1e}"
                      f"  W bits differ {row['w_bits_differ']}/{row['reachable']} reachable"
                      f"  IOP/IFLAG differ {row['iop_differ']}/{row['iflag_differ']}"
                      f"  2% count {'=' if row['two_percent_equal'] else '!='}"
                      f"  ({time.perf_counter() - t0:.1f} s)", flush=True)
    return rows


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="skip the two dense flights")
    args = ap.parse_args(argv)
    rows = check(args.quick)
    print(f"all {len(rows)} comparisons agree (path, W(1,1,1) to {RTOL:g} relative, evaluations)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
