"""The command line: ``fuelplan replay`` (the default), ``apple2``, ``plan``, ``tables``."""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys

from .errors import FuelplanError


def _cmd_tables(args) -> int:
    from . import tables

    result = tables.reproduce_all()
    if args.json:
        print(json.dumps(tables.rows_json(result), indent=1))
    else:
        print(tables.format_report(result))
    return 0


def _cmd_replay(args) -> int:
    from .replay import plan_json, replay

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
              " where Table D-1 echoes -22.50 and -62.90; see docs/fidelity.md F-20)")
    return 0


def _cmd_apple2(args) -> int:
    from .apple2 import EndOfInput, run_session

    try:
        run_session(sys.stdin, sys.stdout, sys.stderr, aircraft=args.aircraft, mode=args.mode)
    except EndOfInput as exc:
        print(f"fuelplan apple2: {exc}", file=sys.stderr)
        return 1
    return 0


def _cmd_plan(args) -> int:
    from . import report
    from .flight import plan
    from .flightfile import flight_updates, load_flight
    from .replay import plan_json

    flight = load_flight(args.flight)
    updates, departure_weight = flight_updates(flight)
    if args.mode:
        flight = dataclasses.replace(flight, mode=args.mode)
    if args.method == "restricted-move":  # Section 7 (python/fuelplan/section7.py)
        from .section7 import cli_plan

        return cli_plan(args, flight)
    result = plan(flight, updates=updates, departure_weight=departure_weight)
    if args.plot:
        from .plots import plot_plan

        plot_plan(result, args.plot)
    if args.json:
        doc = plan_json(result)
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
        from .export import plan_csv

        print(plan_csv(result), end="")
    else:
        print(report.full_report(result), end="")
    return 0


def _cmd_performance(args) -> int:
    from .aircraft import load_aircraft
    from .fuel import FPS_PER_KT
    from .performance import cli_rows, format_table, rows_json

    aircraft = load_aircraft(args.aircraft)
    fps = FPS_PER_KT if args.nmi_ft is None else args.nmi_ft / 3600.0
    rows = cli_rows(aircraft, args.weight, args.altitude, args.mach, args.tas, fps_per_kt=fps)
    if args.json:
        print(json.dumps(rows_json(rows), indent=1))
    else:
        print(format_table(aircraft, rows), end="")
    return 0


def _cmd_compare_aircraft(args) -> int:
    from .aircraft import load_aircraft
    from .compare_aircraft import compare_aircraft, comparison_json, format_comparison
    from .flightfile import load_flight

    flight = load_flight(args.flight)
    result = compare_aircraft(flight, load_aircraft(args.aircraft))
    if args.json:
        print(json.dumps(comparison_json(result), indent=1))
    else:
        print(format_comparison(result), end="")
    return 0


def _cmd_fit_turbojet(args) -> int:
    from .turbojet_fit import cli

    return cli(args)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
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

    p = sub.add_parser("plan", help="plan the flight of a flight file (TOML)",
                       description="Plan a flight from a flight file and print the Table D-1-style report.")
    p.add_argument("flight", help="the flight file, e.g. fixtures/flights/appendix_d.toml")
    p.add_argument("--mode", choices=["1982", "report"], help="override the file's mode")
    p.add_argument("--method", choices=["section4", "restricted-move"], default="section4",
                   help="the Section 4 dynamic program (default) or Section 7's restricted-move technique")
    out = p.add_mutually_exclusive_group()
    out.add_argument("--json", action="store_true", help="print the plan as JSON (the schema of replay --json)")
    out.add_argument("--csv", action="store_true", help="print the path and segments as CSV")
    p.add_argument("--plot", metavar="FILE", help="also draw the profile, speed and fuel map to FILE (.png or .svg)")
    p.set_defaults(func=_cmd_plan)

    p = sub.add_parser("tables", help="reproduce the fuel-model accuracy checks, Tables B-2 and B-4",
                       description="Recompute the FB_CAL column of Tables B-2 (King Air 200) and "
                       "B-4 (Cessna 421C) through the core, beside the printed values.")
    p.add_argument("--json", action="store_true",
                   help="print a JSON list of rows (table, rpm, mp, h, v, fb_ref, fb_cal_printed, fb_cal)")
    p.set_defaults(func=_cmd_tables)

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

    from .section7 import add_parsers  # compare-methods, fit-ridge (Section 7)

    add_parsers(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(["replay"] if argv == [] or (argv is None and len(sys.argv) == 1) else argv)
    try:
        return args.func(args)
    except FuelplanError as exc:
        print(f"fuelplan: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # pragma: no cover
        return 0
