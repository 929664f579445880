"""The command line: ``fuelplan replay`` (the default), ``apple2``, ``plan``, ``tables``,
``compare-methods``, ``fit-ridge``, ``winds``, ``log``, ``review``, ``adapt``, ``energy-state``,
``tradeoff``, ``batch``.

Every command is a ``_cmd_*`` function here and a parser in :func:`build_parser`; it calls the
model (flight.py, section7.py, ...), then prints through report.py (text) or export.py
(JSON/CSV/TOML), and draws through plots.py last, after the report has been printed.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from pathlib import Path

from .errors import FuelplanError
from .section7 import PLANE, POINTS


def _cmd_tables(args) -> int:
    from . import tables

    result = tables.reproduce_all()
    if args.json:
        print(json.dumps(tables.rows_json(result), indent=1))
    else:
        print(tables.format_report(result))
    return 0


def _cmd_replay(args) -> int:
    from .export import plan_json
    from .replay import replay

    result, printout, comparison = replay(args.answers, mode=args.mode)
    if args.json:
        print(json.dumps(plan_json(result), indent=1))
        return 0
    print(printout, end="")
    print()
    print(comparison.format())
    print("  core values of the segment burns (lb): "
          + " ".join(f"{b:.4f}" for b in result.segment_burn))
    print(f"  W(1,1,1) = {result.departure_weight:.4f} lb; fuel-burn evaluations: "
          f"{result.burn_evaluations}; 2% rule kept the constant move in {result.two_percent_kept} states")
    if args.answers == "as-run":
        print("  (answers as run: waypoint 2 at 25000 ft -22.0 F and waypoint 4 at 35000 ft -62.0 F,"
              " where Table D-1 echoes -22.50 and -62.90; see docs/fidelity.md F-20)")  # FIDELITY F-20
    return 0


def _cmd_apple2(args) -> int:
    from .apple2 import EndOfInput, run_session

    try:
        run_session(sys.stdin, sys.stdout, sys.stderr, aircraft=args.aircraft, mode=args.mode,
                    progress=_progress)
    except EndOfInput as exc:
        print(f"fuelplan apple2: {exc}", file=sys.stderr)
        return 1
    return 0


def _progress(p) -> None:
    """A long solve's progress on standard error (issue 15): one line a second, rewritten in
    place on a terminal."""
    if p.done and p.stopped:
        text = f"fuelplan: stopped in stage {min(p.stage + 1, p.stages)} of {p.stages} after {p.elapsed:.0f} s"
    elif p.done:
        text = f"fuelplan: planned {p.stages} stages in {p.elapsed:.0f} s"
    else:
        share = f", {100.0 * p.state / p.states:.0f}% of its {p.states} states" if p.states else ""
        text = (f"fuelplan: planning, stage {min(p.stage + 1, p.stages)} of {p.stages}{share}, "
                f"{p.elapsed:.0f} s (Ctrl-C stops)")
    if sys.stderr.isatty():
        print(f"\r{text}\033[K", end="\n" if p.done else "", file=sys.stderr, flush=True)
    else:
        print(text, file=sys.stderr, flush=True)


def _plot_file(args) -> Path | None:
    """The --plot file, its suffix and directory checked before any work is done."""
    if not getattr(args, "plot", None):
        return None
    from .validation import check_plot_path

    return check_plot_path(args.plot)


def add_memory_limit(parser) -> None:
    """--memory-limit SIZE on a command that plans (docs/errors.md, "Sizes")."""
    from .validation import parse_size

    def size(text):
        try:
            return parse_size(text)
        except FuelplanError as exc:
            raise argparse.ArgumentTypeError(str(exc).split(": ", 1)[-1]) from None

    parser.add_argument("--memory-limit", type=size, default=None, metavar="SIZE",
                        help="the most memory the node grid may take, e.g. 4G or 512M "
                        "(default 1G; the plan is refused before anything is allocated)")


def _cmd_plan(args) -> int:
    from . import export, report
    from .flight import plan
    from .flightfile import load_flight_file

    from .route import is_route_file

    if args.plane is not None and args.method != "restricted-move":
        raise FuelplanError("--plane: the restricted-move plane needs --method restricted-move")
    from .validation import read_text

    text, _ = read_text(args.flight, "flight")  # every way a path or its bytes can fail: one line
    if is_route_file(text):
        return _plan_route(args)
    if args.mode == "physical":
        raise FuelplanError("--mode: physical is the mode of route files ([[route]]); a flight file in the "
                            "report's waypoint form is planned in 1982 or report mode")
    plot = _plot_file(args)
    file = load_flight_file(args.flight)
    flight = file.flight
    if args.mode:
        flight = dataclasses.replace(flight, mode=args.mode)
    flight, tail = _tail_flight(args, flight)  # issue 13: the tail's fuel-flow correction
    missing = None
    if args.method == "restricted-move":  # Section 7 (python/fuelplan/section7.py)
        from .section7 import ridge_missing

        missing = ridge_missing(flight.aircraft)
    if args.method == "restricted-move" and not missing:
        status = _plan_restricted_move(args, file, flight, plot)
        if tail:
            print(f"fuelplan: {tail.note}", file=sys.stderr)
        return status
    if args.sigma is not None:  # eq. (4)'s sigma as a cost index (F-80); sigma = 0: minimum time
        from .costindex import CI_MINIMUM_TIME
        from .energy_state import sigma_to_cost_index

        flight = dataclasses.replace(flight, cost_index=min(sigma_to_cost_index(args.sigma), CI_MINIMUM_TIME))
    elif args.cost_index is not None:
        flight = dataclasses.replace(flight, cost_index=args.cost_index)
    arrival_time = args.arrival_time if args.arrival_time is not None else flight.arrival_time
    arrival = None
    if arrival_time is not None:  # issue 10: the least fuel arriving in time, by the cost index
        from .costindex import plan_arrival_time

        arrival = plan_arrival_time(flight, arrival_time, file.updates, file.departure_weight)
        result = arrival.plan
    else:
        result = plan(flight, updates=file.updates, departure_weight=file.departure_weight,
                      memory_limit=args.memory_limit, progress=_progress)
    if args.json:
        doc = export.plan_json(result)
        if missing:
            doc["section7_missing"] = missing
        if result.cost_index > 0 or arrival is not None:  # (the CI = 0 schema is replay --json's)
            doc.update(fuel_lb=result.fuel, time_min=result.time_min, cost_index=result.cost_index)
        if arrival is not None:
            doc.update(arrival_time_asked_min=arrival.asked_min, arrival_time_achieved_min=arrival.achieved_min)
        if tail:
            doc["tail_correction"] = tail.as_json()
        if flight.aircraft.engine == "polar_jet" or flight.aircraft["MMO"] > 0 or flight.aircraft["VMO"] > 0:
            # a jet's plan adds each node's Mach and CAS (kt); the report's aircraft keep the
            # schema of replay --json
            from .compare_aircraft import path_speeds

            mach, cas = path_speeds(result.pressure_altitude, result.tas)
            for k, node in enumerate(doc["path"]):
                node["mach"] = round(float(mach[k]), 5)
                node["cas_kt"] = round(float(cas[k]), 4)
        print(json.dumps(doc, indent=1))
    elif args.csv:
        print(export.plan_csv(result), end="")
    else:
        if file.mode_assumed and not args.mode:
            print(report.assumed_mode_note(args.flight))
        print(report.full_report(result), end="")
        if missing:
            print(f"Section 7 (--method restricted-move) not run: {missing}")
        if arrival is not None:
            print(report.arrival_line(arrival))
    if tail and not args.json:
        print(f"fuelplan: {tail.note}", file=sys.stderr if args.csv else sys.stdout)
    if plot:
        from .plots import plot_plan

        sys.stdout.flush()
        plot_plan(result, plot)
    if missing:  # the Section 4 plan is printed; Section 7 could not run (README: exit status 2)
        if args.json or args.csv:
            print(f"fuelplan: error: {missing}", file=sys.stderr)
        return 2
    return 0


def _plan_route(args) -> int:
    """`fuelplan plan ROUTE.toml`: a route file in the physical mode, as a navigation log."""
    from . import export, report
    from .routeplan import plan_route_file

    for flag in ("plot", "tail"):
        if getattr(args, flag, None):
            raise FuelplanError(f"--{flag}: not available for route files")
    if args.mode not in (None, "physical"):
        raise FuelplanError(f"--mode: {args.mode}: a route file is planned in the physical mode only")
    if args.method != "section4":
        raise FuelplanError(f"--method: {args.method}: route files use the Section 4 dynamic program only")
    result = plan_route_file(args.flight)
    if args.json:
        print(json.dumps(export.navlog_json(result), indent=1))
    elif args.csv:
        print(export.navlog_csv(result), end="")
    else:
        print(report.navlog_report(result), end="")
    return 0


def _plan_restricted_move(args, file, flight, plot: Path | None) -> int:
    """`fuelplan plan FLIGHT --method restricted-move`, with a warning on stderr for what of
    the file the planner does not use (FIDELITY F-69)."""
    import numpy as np

    from . import export, report
    from .section7 import ComparisonRow, MethodComparison, plan_restricted_move, restricted_move_ignored

    plane = args.plane or PLANE
    for what in restricted_move_ignored(file, plane):
        print(f"fuelplan: warning: --method restricted-move ignores {what}", file=sys.stderr)
    result = plan_restricted_move(flight, plane)
    if args.json:
        print(json.dumps(export.restricted_json(result), indent=1))
    elif args.csv:
        print(export.restricted_csv(result), end="")
    else:
        print(report.restricted_report(result), end="")
    if plot:
        from .plots import plot_profiles

        row = ComparisonRow("restricted move", result.fuel, float(np.sum(result.segment_burn)),
                            result.time, result.burn_evaluations, "", result.distance_nodes,
                            result.density_altitude, result.tas)
        sys.stdout.flush()
        plot_profiles(MethodComparison(flight, [row]), plot)
    return 0


def _cmd_compare(args) -> int:
    from . import export, report
    from .flightfile import load_flight
    from .section7 import compare_methods

    plot = _plot_file(args)
    flight = load_flight(args.flight)
    cmp = compare_methods(flight, args.plane, profile=args.profile, memory_limit=args.memory_limit,
                          progress=_progress)
    if args.json:
        print(json.dumps(export.method_comparison_json(cmp), indent=1))
    else:
        print(report.method_comparison_report(cmp), end="")
    if plot:
        from .plots import plot_profiles

        sys.stdout.flush()
        plot_profiles(cmp, plot, profile=args.profile)
    if cmp.missing:  # Section 4 is printed; Section 7 could not run (README: exit status 2)
        if args.json:
            print(f"fuelplan: error: {cmp.missing}", file=sys.stderr)
        return 2
    return 0


def _cmd_fit(args) -> int:
    from . import export, report
    from .section7 import fit_ridge

    nk, np_ = args.plane
    if nk != np_:
        raise FuelplanError(f"--plane: {nk}x{np_}: the ridge fit needs a square plane (NxN)")
    fit = fit_ridge(args.table, trip_distance=args.trip, points=args.points, plane=nk)
    if args.toml:
        print(export.ridge_toml(fit, source=f"fitted by `fuelplan fit-ridge` to {Path(args.table).name}"), end="")
    else:
        print(report.ridge_fit_report(fit), end="")
    return 0


def _cmd_winds(args) -> int:
    from datetime import date

    from .errors import FlightInputError
    from .report import winds_report
    from .winds import load_fb

    ref = None
    if args.reference:
        try:
            ref = date.fromisoformat(args.reference)
        except ValueError:
            raise FlightInputError(f"--reference: {args.reference!r} is not a date YYYY-MM-DD") from None
    b = load_fb(args.bulletin, reference=ref)
    if args.json:
        print(json.dumps(b.rows(args.station), indent=1))
    else:
        print(winds_report(b, args.station), end="")
    return 0

# ---- issue 13: the flight log, the post-flight review (Table C-4), adaptive constants ----------

def _tail_flight(args, flight):
    """With ``--tail``: the flight with the tail's correction, and what was applied."""
    if not getattr(args, "tail", None):
        return flight, None
    from .adapt import tail_correction
    from .logbook import connect

    conn = connect(args.db)
    try:
        return tail_correction(conn, args.tail, flight)
    finally:
        conn.close()


def _cmd_log(args) -> int:
    from . import export, logbook
    from .flight import plan
    from .flightfile import load_flight_file

    conn = logbook.connect(args.db)
    try:
        if args.log_command == "add":
            from .aircraft import tomllib

            file = load_flight_file(args.flight)
            planned, tail = _tail_flight(args, file.flight)
            result = plan(planned, updates=file.updates, departure_weight=file.departure_weight)
            text = Path(args.flight).read_text()
            key = str(tomllib.loads(text).get("aircraft", ""))
            fid = logbook.add_flight(
                conn, args.tail, planned, export.plan_json(result), flight_toml=text, source=str(args.flight),
                base_aircraft=file.flight.aircraft, fuel_factor=tail.fuel_factor_applied,
                type_toml=logbook.aircraft_file_text(Path(args.flight), key), type_name=key)
            out = {"flight_id": fid, "tail": tail.tail, "planned_fuel_lb": float(result.segment_burn.sum()),
                   "planned_time_min": float(result.segment_time.sum()) / 60.0,
                   "fuel_factor": tail.fuel_factor_applied, "note": tail.note}
            if args.json:
                print(json.dumps(out, indent=1))
            else:
                print(f"flight {fid} logged for tail {out['tail']}: planned fuel {out['planned_fuel_lb']:.1f} lb, "
                      f"time {out['planned_time_min']:.1f} min\n  {tail.note}")
        elif args.log_command == "actual":
            route = logbook.get_flight(conn, args.flight_id)["inputs"]["waypoints"][-1]["distance"]
            actuals = logbook.read_actuals(args.csv, route_nmi=route)
            n = logbook.add_actuals(conn, args.flight_id, actuals, source=str(args.csv))
            print(f"flight {args.flight_id}: {n} actual points stored")
        else:
            rows = logbook.list_flights(conn)
            if args.json:
                print(json.dumps(rows, indent=1))
            else:
                print(" id  tail      title                      plan lb  plan min  points  factor  logged (UTC)")
                for r in rows:
                    print(f"{r['flight_id']:3d}  {r['tail']:8s}  {r['title'][:25]:25s}  {r['planned_fuel_lb']:7.1f}  "
                          f"{r['planned_time_min']:8.1f}  {r['actual_points']:6d}  {r['fuel_factor']:6.4f}  "
                          f"{r['created_utc']}")
    finally:
        conn.close()
    return 0


def _cmd_review(args) -> int:
    from . import export, report
    from .logbook import connect
    from .review import review

    plot = _plot_file(args)
    conn = connect(args.db)
    try:
        r = review(conn, args.flight_id)
    finally:
        conn.close()
    if args.json:
        print(json.dumps(export.review_json(r), indent=1))
    else:
        print(report.review_report(r), end="")
    if plot:
        from .plots import plot_review

        sys.stdout.flush()
        plot_review(r, plot)
    return 0


def _cmd_adapt(args) -> int:
    import math

    from .adapt import MIN_LEGS, adapt_tail
    from .logbook import connect, corrections

    conn = connect(args.db)
    try:
        corr, used = adapt_tail(conn, args.tail)
        history = corrections(conn, args.tail)
    finally:
        conn.close()
    fit = math.isfinite(corr.fuel_factor)
    out = {"tail": args.tail.strip().upper(), "fuel_factor": corr.fuel_factor if fit else None,
           "std_error": corr.std_error if fit else None, "n_legs": corr.n_legs, "flights": used,
           "min_legs": MIN_LEGS, "applied_to_plans": corr.applicable, "history": history}
    if args.json:
        print(json.dumps(out, indent=1))
    elif not fit:
        print(f"tail {out['tail']}: {corr.n_legs} legs logged with actuals; a fit needs 2 at least")
    else:
        print(f"tail {out['tail']}: fuel-flow factor {corr.fuel_factor:.4f} +/- {corr.std_error:.4f} "
              f"(standard error) from {corr.n_legs} legs of {len(used)} flights; "
              + ("plans with --tail apply it" if corr.applicable else
                 f"not applied to plans below {MIN_LEGS} legs"))
    return 0


_DB_HELP = "the flight log, a SQLite file (default: $FUELPLAN_DB, else the user data directory)"


def _add_logbook_parsers(sub) -> None:
    p = sub.add_parser("log", help="the flight log: add a planned flight, its actuals, list the flights",
                       description="Keep flights, their plans and their actuals in a SQLite flight log "
                       "(docs/logbook.md).")
    p.add_argument("--db", metavar="PATH", help=_DB_HELP)
    logsub = p.add_subparsers(dest="log_command", metavar="LOG_COMMAND", required=True)
    q = logsub.add_parser("add", help="plan a flight file and log it for a tail number; prints its id")
    q.add_argument("flight", help="the flight file (TOML)")
    q.add_argument("--tail", required=True, help="the aircraft's tail number (registration)")
    q.add_argument("--json", action="store_true", help='print {"flight_id": N, ...}')
    q = logsub.add_parser("actual", help="store the actuals of a logged flight from a CSV file",
                          description="CSV columns: distance_nmi (from departure), time_min (elapsed), "
                          "fuel_used_lb (since departure) or fuel_on_board_lb (from a first row at 0 nmi); "
                          "optional altitude_ft (pressure altitude), temperature_c (deg C), "
                          "wind_direction_deg (true, from), wind_speed_kt.")
    q.add_argument("flight_id", type=int, help="the flight's id (fuelplan log list)")
    q.add_argument("csv", help="the actuals, one row a point from the departure on")
    q = logsub.add_parser("list", help="list the logged flights")
    q.add_argument("--json", action="store_true", help="print a JSON list")
    p.set_defaults(func=_cmd_log)

    p = sub.add_parser("review", help="the post-flight review (Table C-4): plan against actuals, and the re-plan",
                       description="Planned against actual fuel (lb), time (min) and fuel efficiency (nmi/lb), "
                       "leg by leg and in total, and the fuel of a re-plan with the observed winds and "
                       "temperatures (docs/logbook.md).")
    p.add_argument("--db", metavar="PATH", help=_DB_HELP)
    p.add_argument("flight_id", type=int, help="the flight's id")
    p.add_argument("--json", action="store_true", help="print the review as JSON")
    p.add_argument("--plot", metavar="FILE",
                   help="also draw cumulative fuel and each leg's difference to FILE (.png or .svg; needs fuelplan[plot])")
    p.set_defaults(func=_cmd_review)

    p = sub.add_parser("adapt", help="fit a tail's fuel-flow factor over its logged legs (Section 6)",
                       description="Least squares of actual = f x planned fuel over the tail's logged legs; "
                       "the factor, its standard error and the number of legs are stored in the tail's "
                       "correction history and applied by plans with --tail (docs/logbook.md).")
    p.add_argument("--db", metavar="PATH", help=_DB_HELP)
    p.add_argument("--tail", required=True, help="the tail number")
    p.add_argument("--json", action="store_true",
                   help="print the fit as JSON (fuel_factor, std_error, n_legs, history)")
    p.set_defaults(func=_cmd_adapt)


def _cmd_batch(args) -> int:
    from . import batch, export, report
    from .errors import FlightInputError

    if args.out is not None and Path(args.out).suffix not in export.BATCH_SUFFIXES:
        raise FlightInputError(f"--out: {args.out!r} should end in "
                               + " or ".join(export.BATCH_SUFFIXES))
    spec = batch.load_spec(args.spec)  # checked whole before anything starts
    run = batch.run_spec(spec, workers=args.workers, scheduler=args.scheduler)
    if args.out is None:
        print(export.batch_csv(run.rows), end="")
    else:
        export.write_batch_rows(run.rows, args.out)
    print(report.batch_summary(run) + (f"; rows in {args.out}" if args.out else ""), file=sys.stderr)
    return 0


def _plane(text: str) -> tuple[int, int]:
    """--plane NKxNP (or N for N x N): the restricted-move plane of Section 7, in nodes,
    each side 2 to 99 (the core's limit)."""
    from .section7 import MAX_PLANE
    from .validation import shorten

    try:
        parts = [int(x) for x in text.lower().split("x")] if len(text) < 40 else []
    except ValueError:
        parts = []
    if len(parts) == 1:
        parts *= 2
    if len(parts) != 2 or min(parts) < 2 or max(parts) > MAX_PLANE:
        raise argparse.ArgumentTypeError(f"{shorten(text)}: a plane of NKxNP nodes, each 2 to {MAX_PLANE}, "
                                         "e.g. 10x10")
    return parts[0], parts[1]


#: --plane has one meaning in every command: the restricted-move plane (I_k x I_p nodes).
_PLANE_HELP = (f"the restricted-move plane of Section 7, NKxNP nodes or N for NxN "
               f"(default {PLANE[0]}x{PLANE[1]})")


def _cmd_performance(args) -> int:
    from . import export, report
    from .aircraft import load_aircraft
    from .fuel import FPS_PER_KT
    from .performance import grid_rows

    aircraft = load_aircraft(args.aircraft)
    fps = FPS_PER_KT if args.nmi_ft is None else args.nmi_ft / 3600.0
    rows = grid_rows(aircraft, args.weight, args.altitude, args.mach, args.tas, fps_per_kt=fps)
    if args.json:
        print(json.dumps(export.performance_json(rows), indent=1))
    else:
        print(report.performance_report(aircraft, rows), end="")
    return 0


def _cmd_compare_aircraft(args) -> int:
    from . import export, report
    from .aircraft import load_aircraft
    from .compare_aircraft import compare_aircraft
    from .flightfile import load_flight

    flight = load_flight(args.flight)
    result = compare_aircraft(flight, load_aircraft(args.aircraft))
    if args.json:
        print(json.dumps(export.aircraft_comparison_json(result), indent=1))
    else:
        print(report.aircraft_comparison_report(result), end="")
    return 0


def _cmd_fit_turbojet(args) -> int:
    from pathlib import Path

    from . import export, report
    from .aircraft import Aircraft, load_aircraft
    from .turbojet_fit import Envelope, accuracy_rows, fit_turbojet, fitted_aircraft, mach_grid

    b767 = load_aircraft(args.aircraft)
    env = Envelope()
    kw = {}
    if args.mach_max is not None:
        kw["machs"] = tuple(mach_grid(args.mach_max))
    if args.cl_max is not None:
        kw["cl_max"] = args.cl_max
    if args.alt_max is not None:
        kw["altitudes_ft"] = tuple(h for h in env.altitudes_ft if h <= args.alt_max)
    env = dataclasses.replace(env, **kw)
    result = fit_turbojet(b767, env)
    text = export.turbojet_toml(result)
    if args.toml:
        Path(args.toml).write_text(text)
        fitted = Aircraft.from_toml(args.toml)
    else:
        fitted = fitted_aircraft(text)
    print(report.turbojet_fit_report(result, accuracy_rows(b767, fitted, result)), end="")
    if args.toml:
        print(f"  wrote {args.toml}")
    return 0


def _cmd_procedures(args) -> int:
    """`fuelplan procedures climb|cruise|descent`: Franco et al.'s procedures against the optimum."""
    from . import export, procedures, report
    from .errors import FlightInputError

    plot = _plot_file(args)
    kind = args.kind
    if args.weight_kn and args.weight_lb:
        raise FlightInputError("weight_lb: give --weight-kn or --weight-lb, not both")
    weights = args.weight_kn or (tuple(w * procedures.N_PER_LBF / 1000.0 for w in args.weight_lb)
                                 if args.weight_lb else procedures.book_weights_kn(kind, args.aircraft))
    turboprop = procedures.load_aircraft(args.aircraft).engine == "turboprop"
    if kind == "climb":
        cases = [procedures.climb(w, aircraft=args.aircraft, rating=args.rating, cas_max_kt=args.cas_max_kt)
                 for w in weights]
    elif kind == "cruise":
        times = args.arrival_time_h or (procedures.KING_AIR_CRUISE_TIMES_H if turboprop
                                        else procedures.CRUISE_TIMES_H)
        cases = [procedures.cruise(w, t, aircraft=args.aircraft, dp_stages=args.dynamic_program)
                 for w in weights for t in times]
    else:
        cases = [procedures.descent(w, aircraft=args.aircraft) for w in weights]
    if args.json:
        print(json.dumps(export.procedures_json(kind, cases), indent=1))
    else:
        print(report.procedures_report(kind, cases), end="")
    if plot:
        from .plots import plot_procedures

        sys.stdout.flush()
        plot_procedures(kind, cases, plot)
    return 0


def _cmd_energy_state(args) -> int:
    from . import export, report
    from .energy_state import flight_has_wind, sigma_to_cost_index, solve_flight
    from .flightfile import load_flight_file

    plot = _plot_file(args)
    flight = load_flight_file(args.flight).flight
    ci = sigma_to_cost_index(args.sigma) if args.sigma is not None else args.cost_index
    result = solve_flight(flight, cost_index=ci, weight=args.weight, gradient_cap=args.climb_energy_gradient)
    windy = flight_has_wind(flight)
    if args.json:
        print(json.dumps(export.energy_state_json(result, winds_ignored=windy), indent=1))
    else:
        print(report.energy_state_report(result, title=flight.title, winds_ignored=windy), end="")
    if plot:
        from .plots import plot_energy_state

        sys.stdout.flush()
        plot_energy_state(result, plot)
    return 0


def _cmd_tradeoff(args) -> int:
    from . import export, report
    from .costindex import tradeoff
    from .flightfile import load_flight_file

    plot = _plot_file(args)
    file = load_flight_file(args.flight)
    result = tradeoff(file.flight, args.points, file.updates, file.departure_weight)
    if args.json:
        print(json.dumps(export.tradeoff_json(result), indent=1))
    else:
        print(report.tradeoff_report(result), end="")
    if plot:
        from .plots import plot_tradeoff

        sys.stdout.flush()
        plot_tradeoff(result, plot)
    return 0


def _positive(text: str) -> float:
    value = _nonnegative(text)
    if value == 0.0:
        raise argparse.ArgumentTypeError(f"{text!r} must be positive")
    return value


def _nonnegative(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not value >= 0.0:
        raise argparse.ArgumentTypeError(f"{text!r} must be a number >= 0")
    return value


def _add_energy_state_parser(sub) -> None:
    p = sub.add_parser("energy-state", help="the energy-state optimum of AIAA 75-1124 (calm air, standard day)",
                       description="Erzberger, Barman and McLean's energy-state optimum for the flight's end "
                       "points, range, ceiling and aircraft: a climb, a cruise at E_max and a descent, in "
                       "calm air and the standard atmosphere (the flight's winds are ignored).")
    p.add_argument("flight", help="the flight file")
    ci = p.add_mutually_exclusive_group()
    ci.add_argument("--cost-index", type=_nonnegative, default=0.0, metavar="CI",
                    help="cost of time in lb of fuel per hour (default 0: minimum fuel)")
    ci.add_argument("--sigma", type=float, metavar="S",
                    help="eq. (4)'s sigma, 1 minimum fuel to 0 minimum time (CI = 2204.6 lb/h x (1 - S)/S)")
    p.add_argument("--weight", type=_nonnegative, metavar="LB",
                   help="one fixed weight, lb (default: each segment at its mean weight)")
    p.add_argument("--climb-energy-gradient", type=_nonnegative, default=0.0, metavar="G",
                   help="largest climb energy gradient dE/dx, ft/ft (default 0: none)")
    p.add_argument("--json", action="store_true", help="print the result as JSON (lb, min, ft, kt, nmi)")
    p.add_argument("--plot", metavar="FILE",
                   help="draw V(E), h(E) and the power to FILE (.png or .svg; needs fuelplan[plot])")
    p.set_defaults(func=_cmd_energy_state)


class _Parser(argparse.ArgumentParser):
    """argparse with its errors on one line (status 2), as every other error."""

    def error(self, message):
        from .validation import shorten

        if len(message) > 300:
            message = shorten(message)
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="fuelplan",
        description="Fuel-efficient flight planning after NASA CR-3533 (1982).")
    from . import __version__

    parser.add_argument("--version", action="version", version=f"fuelplan {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    p = sub.add_parser("replay", help="replay the Appendix D sample flight and compare it with Table D-1 (default)",
                       description="Run the Apple II session of Appendix D from its answers, print the "
                       "printout, then compare it line by line with the printed Table D-1.")
    p.add_argument("--answers", choices=["as-run", "as-printed"], default="as-run",
                   help="the sample's answers with the two temperatures the 1982 run used (as-run, "
                   "default) or as Table D-1 echoes them (as-printed)")
    p.add_argument("--mode", choices=["1982", "report"], default="1982",
                   help="what the 1982 program did (default) or what the report's text says")
    p.add_argument("--json", action="store_true", help="print the plan as JSON")
    p.set_defaults(func=_cmd_replay)

    p = sub.add_parser("apple2", help="the interactive session of the Apple II program (E.1.2)",
                       description="Answer the prompts of Table D-1 from the keyboard or standard input; "
                       "the printer's lines go to standard output, other prompts to standard error.")
    p.add_argument("--aircraft", default="king_air_200",
                   help="a shipped aircraft (king_air_200, cessna_421c) or an aircraft .toml file")
    p.add_argument("--mode", choices=["1982", "report"], default="1982", help="planning mode")
    p.set_defaults(func=_cmd_apple2)

    p = sub.add_parser("plan", help="plan the flight of a flight file or a route file (TOML)",
                       description="Plan a flight from a flight file in the report's waypoint form and print "
                       "the Table D-1-style report (density altitudes ft, temperatures F, headings magnetic "
                       "courses, variation west-positive: magnetic = true + variation; a file naming no mode "
                       "is planned in report mode), or plan a route file ([[route]] points by lat/lon or FB "
                       "station id, an FB bulletin) in the physical mode and print its navigation log "
                       "(pressure altitudes ft, temperatures C, courses and winds true, nmi, kt, lb, lb/h, min).")
    p.add_argument("flight", help="the flight or route file, e.g. fixtures/flights/appendix_d.toml or "
                   "fixtures/routes/little_rock_atlanta.toml")
    p.add_argument("--mode", choices=["1982", "report", "physical"],
                   help="override the file's mode (physical: route files only, their default)")
    p.add_argument("--method", choices=["section4", "restricted-move"], default="section4",
                   help="the Section 4 dynamic program (default) or Section 7's restricted-move technique")
    p.add_argument("--plane", type=_plane, default=None, metavar="NKxNP",
                   help=_PLANE_HELP + "; with --method restricted-move only")
    out = p.add_mutually_exclusive_group()
    out.add_argument("--json", action="store_true", help="print the plan as JSON (the schema of replay --json)")
    out.add_argument("--csv", action="store_true", help="print the path and segments as CSV")
    p.add_argument("--plot", metavar="FILE",
                   help="also draw the profile, speed and fuel map to FILE (.png or .svg; needs fuelplan[plot])")
    p.add_argument("--tail", help="plan with this tail's fuel-flow correction from the flight log (fuelplan adapt)")
    ci = p.add_mutually_exclusive_group()
    ci.add_argument("--cost-index", type=_nonnegative, metavar="CI",
                    help="minimise fuel + CI x time, CI in lb of fuel per hour (default: the file's cost_index, else 0)")
    ci.add_argument("--sigma", type=float, metavar="S",
                    help="AIAA 75-1124 eq. (4)'s sigma instead, 1 minimum fuel to 0 minimum time "
                    "(CI = 2204.6 lb/h x (1 - S)/S, docs/fidelity.md F-80)")
    p.add_argument("--arrival-time", type=_positive, metavar="MINUTES",
                   help="the least-fuel plan arriving no later than MINUTES after departure (a search on the "
                   "cost index; default: the file's arrival_time)")
    p.add_argument("--db", metavar="PATH", help=_DB_HELP)
    add_memory_limit(p)
    p.set_defaults(func=_cmd_plan)

    p = sub.add_parser("tables", help="reproduce the fuel-model accuracy checks, Tables B-2 and B-4",
                       description="Recompute the FB_CAL column of Tables B-2 (King Air 200) and "
                       "B-4 (Cessna 421C) through the core, beside the printed values.")
    p.add_argument("--json", action="store_true",
                   help="print a JSON list of rows (table, rpm, mp, h, v, fb_ref, fb_cal_printed, fb_cal)")
    p.set_defaults(func=_cmd_tables)

    p = sub.add_parser("compare-methods", help="Section 4 against Section 7's restricted-move planner",
                       description="Plan a flight file with the Section 4 dynamic program and with the "
                       "restricted-move technique of Section 7 (without and with Section 4.3's "
                       "constraints) and compare fuel (lb), time (min), path and fuel-burn calculations.")
    p.add_argument("flight", help="the flight file, e.g. fixtures/flights/handbook_300nmi.toml")
    p.add_argument("--plane", type=_plane, default=PLANE, metavar="NKxNP", help=_PLANE_HELP)
    p.add_argument("--profile", metavar="CSV",
                   help="also fly this handbook table's profile through the fuel model")
    p.add_argument("--plot", metavar="FILE",
                   help="draw both profiles on one picture (.png or .svg; needs fuelplan[plot])")
    p.add_argument("--json", action="store_true", help="print the comparison as JSON")
    add_memory_limit(p)
    p.set_defaults(func=_cmd_compare)

    p = sub.add_parser("performance", help="level-flight performance table of an aircraft (ISA)",
                       description="Level, unaccelerated flight at ISA: fuel flow (lb/h), drag (lbf), maximum "
                       "thrust (lbf) and fuel flow (lb/h), TAS, CAS (kt), Mach, C_L and specific range (nmi/lb), "
                       "at every altitude with every Mach number (or TAS).")
    p.add_argument("aircraft", help="a shipped aircraft (king_air_200, cessna_421c, b767_300er, "
                   "b767_300er_mitre) or an aircraft .toml file")
    p.add_argument("--weight", type=float, metavar="LB", help="aircraft weight, lb (default: MTOW)")
    p.add_argument("--altitude", type=float, nargs="+", metavar="FT", help="ISA altitudes, ft")
    speed = p.add_mutually_exclusive_group()
    speed.add_argument("--mach", type=float, nargs="+", metavar="M", help="Mach numbers")
    speed.add_argument("--tas", type=float, nargs="+", metavar="KT", help="true airspeeds, kt")
    p.add_argument("--nmi-ft", type=float, metavar="FT", help="the nautical mile (ft) the report's forms take "
                   "for the knot: 6076.1155 (default, the planner's) or 6080 (Table B-2's, fidelity F-01)")
    p.add_argument("--json", action="store_true", help="print a JSON list of rows (altitude_ft, tas_kt, mach, "
                   "cas_kt, weight_lb, fuel_flow_lb_h, specific_range_nmi_per_lb, ...)")
    p.set_defaults(func=_cmd_performance)

    p = sub.add_parser("compare-aircraft", help="one flight planned with two aircraft files, each along both paths",
                       description="Plan the flight with its aircraft (A) and with another (B), then fly each "
                       "along the other's optimum path (Section 5's update of every node): the profiles with "
                       "Mach and CAS, and the fuel (lb) of both models along the same path.")
    p.add_argument("flight", help="the flight file, e.g. fixtures/flights/b767_1000nmi.toml")
    p.add_argument("aircraft", help="the other aircraft (shipped name or .toml), e.g. b767_300er_mitre")
    p.add_argument("--json", action="store_true", help="print both paths and fuels as JSON")
    p.set_defaults(func=_cmd_compare_aircraft)

    p = sub.add_parser("fit-turbojet", help="fit the report's turbojet form to the B767-300ER model",
                       description="Determine the turbojet constants of CR-3533 Appendix A.1 (K1, K2, K7..K14, "
                       "A1..A5, WFIDLE) from the Franco et al. B767-300ER model by least squares over a stated "
                       "envelope, and print the accuracy table in the layout of Table B-2 (lb/h).")
    p.add_argument("--aircraft", default="b767_300er", help="the polar-jet aircraft (default b767_300er)")
    p.add_argument("--toml", metavar="FILE", help="write the fitted aircraft file, e.g. "
                   "fixtures/aircraft/b767_300er_mitre.toml")
    p.add_argument("--mach-max", type=float, metavar="M", help="highest Mach of the grid (default 0.80; grid "
                   "from 0.50 in steps of 0.02)")
    p.add_argument("--cl-max", type=float, metavar="CL", help="highest lift coefficient kept (default 0.6)")
    p.add_argument("--alt-max", type=float, metavar="FT", help="highest altitude of the grid, ft (default 40000; "
                   "grid from 10000 in steps of 2000)")
    p.set_defaults(func=_cmd_fit_turbojet)

    p = sub.add_parser("procedures", help="standard climb, cruise and descent procedures against the optimum "
                       "(Franco et al.)",
                       description="The optimized CAS/Mach climb, the constant-Mach cruise with a fixed arrival "
                       "time and the optimized constant-CAS descent of Franco, Valenzuela and Rivas (Section 4), "
                       "each beside the optimum for the same ends (energy-state climb and descent, the cruise's "
                       "singular arc), for the B767-300ER model; the paper's cases by default. Fuel kg, time s, "
                       "range m, CAS kt. With --aircraft king_air_200 the report's turboprop flies its book profile "
                       "(docs/fidelity.md F-105..F-109), printed in lb, kt, ft, nmi, s; its JSON keeps the keys "
                       "above in the units they name (kN, kg, m, s, kt) and adds weight_lb, fuel_lb, "
                       "optimal_fuel_lb, range_nmi, optimal_range_nmi.")
    p.add_argument("kind", choices=["climb", "cruise", "descent"])
    p.add_argument("--weight-kn", type=float, nargs="+", metavar="W", help="initial weights, kN (default: the "
                   "paper's, climb 1650-1750, cruise 1500-1700, descent 1100-1300)")
    p.add_argument("--arrival-time-h", type=float, nargs="+", metavar="T", help="cruise arrival times, h "
                   "(default 9.17 9.33 9.5 9.67 9.83 10; the King Air 2.35 2.45 2.55)")
    p.add_argument("--rating", type=float, default=1.0, metavar="PI", help="climb thrust rating pi = T/T_M "
                   "(default 1.0; not in the paper, docs/fidelity.md F-90)")
    p.add_argument("--cas-max-kt", type=float, default=400.0, metavar="KT", help="upper bound of the climb CAS "
                   "CAS_c, kt (default 400; the paper's box (8) is the descent's, F-90; the polar jet only: the King "
                   "Air's book climb is at one IAS, F-107)")
    p.add_argument("--dynamic-program", type=int, metavar="STAGES", help="cruise: also the dynamic program over "
                   "speed (STAGES equal stages, 0.25 m/s speed grid) with the cost index searched for t_f; for the King Air "
                   "the dynamic program is the optimum (default 50 stages, 0.5 m/s grid)")
    p.add_argument("--weight-lb", type=float, nargs="+", metavar="W", help="initial weights, lb, instead of "
                   "--weight-kn (the King Air's default 10000 11000 12000 12500)")
    p.add_argument("--aircraft", default="b767_300er", help="a polar-jet aircraft (default b767_300er) or the "
                   "report's turboprop king_air_200 (its book profile, F-107: constant-IAS climb, constant-TAS "
                   "cruise against the dynamic program, idle constant-IAS descent; printed in lb, kt, ft, nmi)")
    p.add_argument("--json", action="store_true", help="print a JSON list, one object per case")
    p.add_argument("--plot", metavar="FILE", help="draw the analogues of the paper's figures (.png or .svg; "
                   "needs fuelplan[plot])")
    p.set_defaults(func=_cmd_procedures)


    from .section7 import HANDBOOK_TABLE

    p = sub.add_parser("fit-ridge", help="fit the ridge constants of Appendix E.3.2 to a handbook table",
                       description="Least-squares fit of the Section 7 altitude and velocity ridge "
                       "constants to a pilot's handbook climb/cruise/descent table (E.3.1), with residuals.")
    p.add_argument("table", nargs="?", default=str(HANDBOOK_TABLE),
                   help="a CSV with distance_nmi, altitude_ft, velocity_kt (default: the E.3.1 table)")
    p.add_argument("--trip", type=float, default=None, help="trip distance, nmi (default: the last row)")
    p.add_argument("--points", type=int, default=POINTS, help=f"number of I_d points (default {POINTS})")
    p.add_argument("--plane", type=_plane, default=PLANE, metavar="N",
                   help="the restricted-move plane the constants are scaled to, N for NxN nodes "
                   f"(square; default {PLANE[0]})")
    p.add_argument("--toml", action="store_true", help="print the [ridge] table of an aircraft file")
    p.set_defaults(func=_cmd_fit)

    p = sub.add_parser("winds", help="decode an NWS FB winds and temperatures aloft bulletin",
                       description="Decode an FB bulletin (FBUS31/33/35 and the like) and print "
                       "each station's levels: altitude ft, true direction deg (from), speed kt, "
                       "temperature C.")
    p.add_argument("bulletin", help="the bulletin text file, e.g. fixtures/weather/fbus31_2026-04-15.txt")
    p.add_argument("--station", metavar="ID", help="only this station, e.g. MEM")
    p.add_argument("--reference", metavar="YYYY-MM-DD",
                   help="the UTC date the header's day of month belongs near (default: a "
                   "YYYY-MM-DD in the file name, else today)")
    p.add_argument("--json", action="store_true",
                   help="print a JSON list of {station, altitude_ft, direction_deg (true), "
                   "speed_kt, temperature_c (C, null where none)}")
    p.set_defaults(func=_cmd_winds)
    _add_logbook_parsers(sub)
    _add_energy_state_parser(sub)  # issue 10
    p = sub.add_parser("tradeoff", help="fuel against time from minimum fuel to minimum time (cost index)",
                       description="Plan the flight at cost indices from 0 (minimum fuel) to minimum time and "
                       "print fuel (lb), time en route (min) and the marginal price of a minute saved (lb/min).")
    p.add_argument("flight", help="the flight file")
    p.add_argument("--points", type=int, default=20, help="number of plans (default 20)")
    p.add_argument("--json", action="store_true",
                   help="print a JSON list of {cost_index (lb/h), fuel_lb, time_min}")
    p.add_argument("--plot", metavar="FILE",
                   help="draw fuel against time to FILE (.png or .svg; needs fuelplan[plot]), cf. AIAA 75-1124 Fig. 9")
    p.set_defaults(func=_cmd_tradeoff)

    p = sub.add_parser(
        "batch", help="plan the cases of a SPEC file on Dask: many flights, sweeps (issue 14)",
        description="Plan every case of a SPEC (TOML: flights = [paths, globs or directories], an "
        "optional [sweep] of lists of landing_weight (lb), cost_index (lb/h), service_ceiling (ft), mode, "
        "altitude_nodes, velocity_nodes, distance_nodes, planned as a product) on a Dask cluster. "
        "One row a case, in SPEC order: case, flight, the swept keys, fuel_lb (lb), time_min "
        "(min), departure_weight (lb), iop, iflag, burn_evaluations, mtow_exceeded, status, "
        "error. A summary (cases, failures, wall time in s, plans per second) goes to standard "
        "error. Needs fuelplan[batch].")
    p.add_argument("spec", help="the SPEC file (TOML)")
    p.add_argument("--workers", type=int, default=None, metavar="N",
                   help="worker processes of the LocalCluster (default: one per core; ignored "
                   "with --scheduler)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="use the running cluster at ADDRESS (e.g. tcp://HOST:8786), left as it "
                   "is, instead of starting one")
    p.add_argument("--out", metavar="FILE",
                   help="write the rows to FILE.parquet or FILE.csv (default: CSV on standard output)")
    p.set_defaults(func=_cmd_batch)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(["replay"] if argv == [] or (argv is None and len(sys.argv) == 1) else argv)
    try:
        return args.func(args)
    except FuelplanError as exc:
        print(f"fuelplan: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:  # Ctrl-C: a long solve was stopped cleanly (flight.plan)
        print("fuelplan: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # pragma: no cover
        return 0
