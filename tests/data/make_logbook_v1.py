"""Make tests/data/logbook_v1.sqlite: a flight log of schema version 1, as fuelplan's first
logbook wrote it (the v1 tables of fuelplan.logbook.MIGRATIONS[0]), with two tails, three
flights and their actuals. Run once; the file is kept so that upgrading it is tested.

    python tests/data/make_logbook_v1.py
"""

import json
import sqlite3
from pathlib import Path

import fuelplan
from fuelplan.logbook import MIGRATIONS, flight_inputs
from fuelplan.export import plan_json

HERE = Path(__file__).resolve().parent
FLIGHTS = HERE.parents[1] / "fixtures" / "flights"


def main() -> None:
    out = HERE / "logbook_v1.sqlite"
    out.unlink(missing_ok=True)
    conn = sqlite3.connect(out, isolation_level=None)
    conn.execute("PRAGMA journal_mode = DELETE")
    conn.execute("BEGIN")
    MIGRATIONS[0](conn)
    conn.execute("PRAGMA user_version = 1")
    conn.execute("INSERT INTO aircraft VALUES ('N200KA', 'king_air_200', NULL, '2026-12-01T10:00:00+00:00')")
    conn.execute("INSERT INTO aircraft VALUES ('N421CE', 'cessna_421c', NULL, '2026-12-01T10:00:00+00:00')")
    for fid, name in enumerate(["appendix_d", "handbook_300nmi", "appendix_d_as_printed"], start=1):
        path = FLIGHTS / f"{name}.toml"
        flight = fuelplan.load_flight(path)
        plan = fuelplan.plan(flight)
        conn.execute("INSERT INTO flights VALUES (?, 'N200KA', ?, ?, ?, '0.1.0', ?, ?)",
                     (fid, f"2026-12-0{fid}T12:00:00+00:00", str(path.name), path.read_text(),
                      json.dumps(flight_inputs(flight)), json.dumps(plan_json(plan))))
        fuel = 0.0
        t = 0.0
        d = plan.distance_nodes
        for k in range(len(d)):
            if k:
                fuel += 1.03 * plan.segment_burn[k - 1]
                t += plan.segment_time[k - 1] / 60.0
            conn.execute("INSERT INTO actuals VALUES (?, ?, ?, ?, ?, ?)",
                         (fid, k + 1, float(d[k]), round(t, 3), round(fuel, 2),
                          round(float(plan.pressure_altitude[k]), 0)))
    conn.execute("COMMIT")
    conn.close()


if __name__ == "__main__":
    main()
