#!/usr/bin/env python3
"""The long fuzz run of issue 15 (docs/errors.md records its result).

Runs N mutated flight and aircraft files through ``fuelplan plan --json`` (a sample also
through ``--method restricted-move``, ``compare-methods``, ``--csv``), and M mutated
``fuelplan apple2`` sessions, in-process in worker processes, and counts:

- tracebacks: any exception other than fuelplan's own errors escaping the command;
- hangs: a run that neither ends nor stops when cancelled within --timeout seconds (the
  worker is killed and replaced);
- bad numbers: NaN, infinite or non-positive weight, burn or time in a successful plan;
- messages over one line on a refusal (status 2).

    python tools/fuzz.py --files 10000 --sessions 2000 --jobs 2 --seed 1

Every case is reproducible from its seed: ``--replay SEED`` (flight files) or
``--replay-session SEED`` prints the mutated input and the outcome.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import math
import multiprocessing as mp
import os
import random
import re
import sys
import tempfile
import time
import traceback
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FIXTURES = ROOT / "fixtures"
SAMPLE = (FIXTURES / "flights" / "appendix_d.toml").read_text()
HANDBOOK = (FIXTURES / "flights" / "handbook_300nmi.toml").read_text()
AIRCRAFT = {name: (FIXTURES / "aircraft" / f"{name}.toml").read_text() for name in ("king_air_200", "cessna_421c")}
ANSWERS = (FIXTURES / "appendix_d" / "answers_as_run.txt").read_text()

HOSTILE = ["nan", "inf", "-inf", "0", "-0.0", "1", "-1", "2", "3", "1e-300", "1e300", "-1e300", "1e30",
           "99", "100", "999", "1000", "9999", "10000", "360", "359.99", "400", "-50000.0", "100000.0",
           "65000", "-2000", "300", "301", "12500", "7755", "7754.9", "75", "289", "289.1",
           "9223372036854775807", "1" + "0" * 400, '"x"', '""', "[]", "[1, 2]", "{}", "true",
           '"' + "A" * 1000 + '"', "[" * 60 + "]" * 60, "-459.67", "200.0", "150", "-150", "1e-5", "0.5",
           "0.1", "0.09", "-0.0001", "1e-12"]
ANSWER_HOSTILE = ["nan", "inf", "1e400", "-1", "0", "1", "2", "1000000000", "999", "99", "9999", "abc", "",
                  "Y", "N", "y", "1,2", "1e-300", "-459", "400", "360", "10.5", "1" + "0" * 400, "x" * 200]
NUMBER = re.compile(r"(?<![\w.])-?\d+(\.\d*)?(e-?\d+)?(?![\w.])")
WEIGHT_KEYS = ("burn", "time", "weight", "departure_weight", "arrival_weight", "weight_end", "fuel")


def mutate_text(rng: random.Random, text: str, hostile=HOSTILE, max_mutations=4) -> str:
    lines = text.splitlines()
    for _ in range(rng.randint(1, max_mutations)):
        if not lines:
            lines = [""]
        k = rng.randrange(len(lines))
        kind = rng.choices(["value", "drop", "dup", "chars", "key", "swap", "rhs", "header"],
                           [10, 2, 2, 1, 1, 1, 3, 1])[0]
        if kind == "value":
            spans = [m.span() for m in NUMBER.finditer(lines[k])]
            if spans:
                a, b = rng.choice(spans)
                lines[k] = lines[k][:a] + rng.choice(hostile) + lines[k][b:]
        elif kind == "drop":
            del lines[k]
        elif kind == "dup":
            lines.insert(k, lines[k])
        elif kind == "chars":
            pos = rng.randint(0, len(lines[k]))
            junk = "".join(rng.choice("[]{}=,\"'#.\\ \t0123456789abcxyz\u00e9\u2028") for _ in range(rng.randint(1, 4)))
            lines[k] = lines[k][:pos] + junk + lines[k][pos:]
        elif kind == "key":
            lines[k] = re.sub(r"^(\s*)\w+", r"\1" + rng.choice(["zzz", "node", "weight", "heading", "altitude"]),
                              lines[k])
        elif kind == "rhs":
            if "=" in lines[k]:
                lines[k] = lines[k].split("=", 1)[0] + "= " + rng.choice(hostile + ['"king_air_200"', '"report"'])
        elif kind == "header":
            if lines[k].startswith("[["):
                lines[k] = lines[k][1:-1]
            elif lines[k].startswith("["):
                lines[k] = "[" + lines[k] + "]"
        else:
            j = rng.randrange(len(lines))
            lines[k], lines[j] = lines[j], lines[k]
    return "\n".join(lines) + "\n"


def bad_then_good(rng: random.Random, text: str, hostile=ANSWER_HOSTILE) -> str:
    """An answer replaced by a bad one followed by the right one: a session that must
    re-prompt and then go on (E.1.2)."""
    lines = text.splitlines()
    answers = [k for k, ln in enumerate(lines) if not ln.startswith("#")]
    for _ in range(rng.randint(1, 3)):
        k = rng.choice(answers[1:])
        bad = lines[k]
        spans = [m.span() for m in NUMBER.finditer(bad)]
        if spans and rng.random() < 0.7:
            a, b = rng.choice(spans)
            bad = bad[:a] + rng.choice(hostile) + bad[b:]
        else:
            bad = rng.choice(hostile)
        lines.insert(k, bad)
        answers = [j if j < k else j + 1 for j in answers]
    return "\n".join(lines) + "\n"


def make_flight_case(seed: int, workdir: Path):
    """The files and command line of case ``seed``."""
    rng = random.Random(seed)
    flight = SAMPLE if rng.random() < 0.8 else HANDBOOK
    aircraft_name = "king_air_200"
    if rng.random() < 0.3:
        aircraft_name = rng.choice(list(AIRCRAFT))
        ac_text = mutate_text(rng, AIRCRAFT[aircraft_name]) if rng.random() < 0.8 else AIRCRAFT[aircraft_name]
        ac_path = workdir / f"ac{seed}.toml"
        ac_path.write_text(ac_text)
        flight = flight.replace('aircraft = "king_air_200"', f'aircraft = "{ac_path}"')
        if aircraft_name == "cessna_421c":  # a flight the Cessna can fly, before mutation
            flight = (flight.replace("velocity = [135.0, 155.0, 175.0, 190.0, 200.0, 210.0, 220.0, 230.0, 250.0, 270.0]",
                                     "velocity = 10").replace("11250.0", "6500.0").replace("33000.0", "30000.0"))
    if rng.random() < 0.25:
        flight += "\n[[updates]]\nnode = 3\nweight = 11000.0\naltitude = 20000.0\nvelocity = 200.0\n"
    if rng.random() < 0.9:
        flight = mutate_text(rng, flight)
    data = flight.encode("utf-8")
    r = rng.random()
    if r < 0.02:
        data = b"\xef\xbb\xbf" + data
    elif r < 0.03:
        data = flight.encode("utf-16")
    elif r < 0.05:
        pos = rng.randrange(len(data))
        data = data[:pos] + bytes([rng.choice([0x80, 0xc3, 0xff, 0xfe, 0x00])]) + data[pos + 1:]
    path = workdir / f"f{seed}.toml"
    path.write_bytes(data)
    r = rng.random()
    argv = ["plan", str(path), "--json"]
    if r < 0.05:
        argv = ["plan", str(path), "--method", "restricted-move", "--json"]
    elif r < 0.08:
        argv = ["compare-methods", str(path), "--json"]
    elif r < 0.11:
        argv = ["plan", str(path), "--csv"]
    return argv, path


def _bad_numbers(obj, key=None) -> list:
    bad = []
    if isinstance(obj, dict):
        for k, v in obj.items():
            bad += _bad_numbers(v, k)
    elif isinstance(obj, list):
        for v in obj:
            bad += _bad_numbers(v, key)
    elif isinstance(obj, float):
        if not math.isfinite(obj):
            bad.append(f"{key}={obj}")
        elif key in WEIGHT_KEYS and obj <= 0:
            bad.append(f"{key}={obj}")
    return bad


def run_flight_case(seed: int, workdir: Path) -> dict:
    from fuelplan.cli import main

    argv, path = make_flight_case(seed, workdir)
    out, err = io.StringIO(), io.StringIO()
    result = {"seed": seed, "kind": "file", "argv": argv[0] + " " + " ".join(argv[2:])}
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            rc = main(argv)
    except SystemExit as exc:
        rc = exc.code
    except BaseException:
        result.update(outcome="traceback", error=traceback.format_exc(limit=-3))
        return result
    finally:
        for p in workdir.glob(f"*{seed}.toml"):
            p.unlink()
    result["rc"] = rc
    message = err.getvalue()
    if rc == 0:
        result["outcome"] = "planned"
        if "--json" in argv:
            bad = _bad_numbers(json.loads(out.getvalue(), parse_constant=lambda c: float(c)))
            if bad:
                result.update(outcome="bad numbers", error=", ".join(bad[:5]))
        elif "nan" in out.getvalue().lower() or "inf" in out.getvalue().lower():
            result.update(outcome="bad numbers", error="nan/inf in the CSV")
    elif rc == 2:
        # warnings and a long solve's progress lines are not the refusal's message
        lines = [ln for ln in message.replace("\r", "\n").splitlines()
                 if ln and not ln.startswith(("fuelplan: warning", "fuelplan: planning", "fuelplan: planned",
                                              "fuelplan: stopped"))]
        result["outcome"] = "refused" if len(lines) == 1 else "long message"
        result["error"] = lines[-1][:300] if lines else ""
    else:
        result.update(outcome=f"status {rc}", error=message[-300:])
    return result


def make_session(seed: int) -> str:
    rng = random.Random(seed)
    answers = ANSWERS
    if rng.random() < 0.3:  # an update at the end (E.1.2)
        answers = answers.rstrip("\n").rsplit("\n", 1)[0] + "\nY\nY\n11700\n5\nY\n11000\n20000\n200\n1\n"
    if rng.random() < 0.5:
        return bad_then_good(rng, answers)
    return mutate_text(rng, answers, ANSWER_HOSTILE, max_mutations=3)


def run_session_case(seed: int) -> dict:
    from fuelplan import FuelplanError
    from fuelplan.apple2 import EndOfInput, run_session

    answers = make_session(seed)
    result = {"seed": seed, "kind": "session"}
    printer, screen = io.StringIO(), io.StringIO()
    try:
        plan = run_session(io.StringIO(answers), printer, screen)
    except EndOfInput:
        result["outcome"] = "end of input"
        return result
    except FuelplanError as exc:
        result.update(outcome="refused", error=str(exc)[:300])
        return result
    except BaseException:
        result.update(outcome="traceback", error=traceback.format_exc(limit=-3))
        return result
    result["outcome"] = "planned"
    import numpy as np

    arrays = [plan.segment_burn, plan.segment_time, plan.weight]
    if plan.updated is not None:
        arrays += [plan.updated.segment_burn, plan.updated.segment_time, plan.updated.weight]
    if not all(np.all(np.isfinite(a) & (a > 0)) for a in arrays):
        result.update(outcome="bad numbers", error="a weight, burn or time not positive and finite")
    return result


def _worker(conn, workdir: str):
    wd = Path(workdir)
    while True:
        task = conn.recv()
        if task is None:
            return
        kind, seed = task
        conn.send(run_flight_case(seed, wd) if kind == "file" else run_session_case(seed))


class Pool:
    """Worker processes fed one task at a time; a task past the timeout is a hang: its
    worker is killed and replaced."""

    def __init__(self, jobs: int, timeout: float, workdir: str):
        self.timeout, self.workdir = timeout, workdir
        self.ctx = mp.get_context("fork")
        self.slots = [self._spawn() for _ in range(jobs)]

    def _spawn(self):
        parent, child = self.ctx.Pipe()
        proc = self.ctx.Process(target=_worker, args=(child, self.workdir), daemon=True)
        proc.start()
        return {"proc": proc, "conn": parent, "task": None, "start": 0.0}

    def run(self, tasks, report):
        tasks = list(tasks)
        while tasks or any(s["task"] for s in self.slots):
            for i, s in enumerate(self.slots):
                if s["task"] is None and tasks:
                    s["task"], s["start"] = tasks.pop(0), time.monotonic()
                    s["conn"].send(s["task"])
                elif s["task"] is not None:
                    if s["conn"].poll(0.01):
                        try:
                            report(s["conn"].recv())
                        except EOFError:  # the worker died (a crash, not a Python error)
                            report({"seed": s["task"][1], "kind": s["task"][0], "outcome": "crash"})
                            self.slots[i] = self._spawn()
                            continue
                        s["task"] = None
                    elif time.monotonic() - s["start"] > self.timeout:
                        kind, seed = s["task"]
                        s["proc"].kill()
                        s["proc"].join()
                        report({"seed": seed, "kind": kind, "outcome": "hang"})
                        self.slots[i] = self._spawn()
                    elif not s["proc"].is_alive():
                        report({"seed": s["task"][1], "kind": s["task"][0], "outcome": "crash"})
                        self.slots[i] = self._spawn()
        for s in self.slots:
            s["conn"].send(None)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--files", type=int, default=1000, help="mutated flight/aircraft files (default 1000)")
    ap.add_argument("--sessions", type=int, default=200, help="mutated apple2 sessions (default 200)")
    ap.add_argument("--seed", type=int, default=1, help="first seed (default 1)")
    ap.add_argument("--jobs", type=int, default=max(1, (os.cpu_count() or 2) - 1))
    ap.add_argument("--timeout", type=float, default=60.0, help="seconds before a run is a hang (default 60)")
    ap.add_argument("--out", help="write every outcome as JSON lines to this file")
    ap.add_argument("--replay", type=int, help="print flight case SEED and its outcome")
    ap.add_argument("--replay-session", type=int, help="print apple2 case SEED and its outcome")
    args = ap.parse_args(argv)

    if args.replay is not None or args.replay_session is not None:
        with tempfile.TemporaryDirectory() as tmp:
            if args.replay is not None:
                argv_, path = make_flight_case(args.replay, Path(tmp))
                print(path.read_bytes().decode("utf-8", "replace"))
                print("argv:", argv_)
                print(json.dumps(run_flight_case(args.replay, Path(tmp)), indent=1))
            else:
                print(make_session(args.replay_session))
                print(json.dumps(run_session_case(args.replay_session), indent=1))
        return 0

    counts: dict = {}
    bad: list = []
    out = open(args.out, "w") if args.out else None
    t0 = time.monotonic()
    done = [0]
    total = args.files + args.sessions

    def report(r):
        key = (r["kind"], r["outcome"])
        counts[key] = counts.get(key, 0) + 1
        if r["outcome"] in ("traceback", "hang", "bad numbers", "crash", "long message") or \
                r["outcome"].startswith("status"):
            bad.append(r)
        if out:
            out.write(json.dumps(r) + "\n")
        done[0] += 1
        if done[0] % 500 == 0:
            print(f"  {done[0]}/{total} in {time.monotonic() - t0:.0f} s", file=sys.stderr)

    tasks = [("file", args.seed + i) for i in range(args.files)]
    tasks += [("session", args.seed + i) for i in range(args.sessions)]
    with tempfile.TemporaryDirectory() as tmp:
        Pool(args.jobs, args.timeout, tmp).run(tasks, report)
    if out:
        out.close()
    elapsed = time.monotonic() - t0
    print(f"fuzz: {args.files} files and {args.sessions} apple2 sessions, seeds from {args.seed}, "
          f"{elapsed:.0f} s with {args.jobs} workers, timeout {args.timeout:g} s")
    for (kind, outcome), n in sorted(counts.items()):
        print(f"  {kind:8s} {outcome:14s} {n}")
    problems = sum(1 for r in bad)
    print(f"  problems (tracebacks, hangs, crashes, bad numbers, long messages): {problems}")
    for r in bad[:20]:
        print(f"    {r['kind']} seed {r['seed']}: {r['outcome']}: {r.get('error', '')[-400:]}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
