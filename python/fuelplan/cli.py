"""The command line: ``fuelplan tables`` for now."""

from __future__ import annotations

import argparse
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


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="fuelplan",
        description="Fuel-efficient flight planning after NASA CR-3533 (1982).")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    p = sub.add_parser("tables", help="reproduce the fuel-model accuracy checks, Tables B-2 and B-4",
                       description="Recompute the FB_CAL column of Tables B-2 (King Air 200) and "
                       "B-4 (Cessna 421C) through the core, beside the printed values.")
    p.add_argument("--json", action="store_true",
                   help="print a JSON list of rows (table, rpm, mp, h, v, fb_ref, fb_cal_printed, fb_cal)")
    p.set_defaults(func=_cmd_tables)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return args.func(args)
    except FuelplanError as exc:
        print(f"fuelplan: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # pragma: no cover
        return 0
