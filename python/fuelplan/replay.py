"""Replay the Appendix D sample flight and compare the printout with Table D-1.

The session is driven from the answer fixture (fixtures/appendix_d/answers_as_run.txt by
default), and its printer output is compared line by line with the transcribed Table D-1
(fixtures/appendix_d/table_d1.txt): text must be equal, numbers equal to their printed
digits; every number that differs is listed with the size of the difference.
"""

from __future__ import annotations

import io
import re
from dataclasses import dataclass, field
from pathlib import Path

from ._data import data_path
from .apple2 import run_session
from .export import plan_json  # noqa: F401  (the JSON of replay --json, kept importable here)

__all__ = ["ANSWERS", "TABLE_D1", "replay", "compare", "Comparison", "LineDiff"]

#: The two answer files: as Table D-1 echoes them, and with the two temperatures the run used
#: (FIDELITY F-20: -22.0 and -62.0 F where Table D-1 echoes -22.50 and -62.90; as-run is the default).
ANSWERS = {"as-run": "answers_as_run.txt", "as-printed": "answers_as_printed.txt"}
TABLE_D1 = "table_d1.txt"

_NUMBER = re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)$")


def _lines(text: str) -> list[str]:
    return [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]


def _tokens(line: str) -> list[str]:
    return line.replace("=", "= ").split()


def _decimals(token: str) -> int:
    return len(token.split(".")[1]) if "." in token else 0


@dataclass(frozen=True)
class LineDiff:
    number: int             #: line number in Table D-1 (non-blank lines, from 1)
    printed: str
    replayed: str
    numbers: tuple = ()     #: (printed token, replayed token, replayed - printed)
    text_differs: bool = False


@dataclass
class Comparison:
    lines: int = 0
    identical_lines: int = 0
    numbers: int = 0
    numbers_matching: int = 0
    diffs: list[LineDiff] = field(default_factory=list)

    def format(self) -> str:
        out = [f"COMPARISON WITH TABLE D-1 (fixtures/appendix_d/{TABLE_D1})",
               f"  lines: {self.identical_lines} of {self.lines} identical to the printed digits",
               f"  numbers: {self.numbers_matching} of {self.numbers} equal to their printed digits"]
        for d in self.diffs:
            if d.text_differs:
                out.append(f"  line {d.number}: text differs")
                out.append(f"    printed:  {d.printed}")
                out.append(f"    replayed: {d.replayed}")
            for printed, replayed, delta in d.numbers:
                out.append(f"  line {d.number}: {d.printed.strip()[:40]:40s}  printed {printed:>11s}"
                           f"  replayed {replayed:>11s}  difference {delta:+.4f}")
        return "\n".join(out)


def compare(replayed: str, printed: str) -> Comparison:
    """Line-by-line comparison of a replayed printout with the printed one."""
    a, b = _lines(printed), _lines(replayed)
    cmp = Comparison(lines=len(a))
    for number, (pl, rl) in enumerate(zip(a, b + [""] * (len(a) - len(b))), start=1):
        pt, rt = _tokens(pl), _tokens(rl)
        nums = []
        text_differs = len(pt) != len(rt)
        for p, r in zip(pt, rt):
            if _NUMBER.match(p) and _NUMBER.match(r):
                cmp.numbers += 1
                rounded = f"{float(r):.{_decimals(p)}f}"
                if rounded == f"{float(p):.{_decimals(p)}f}":
                    cmp.numbers_matching += 1
                else:
                    nums.append((p, r, float(r) - float(p)))
            elif p != r:
                text_differs = True
        if nums or text_differs:
            cmp.diffs.append(LineDiff(number, pl, rl, tuple(nums), text_differs))
        else:
            cmp.identical_lines += 1
    if len(b) > len(a):
        cmp.diffs.append(LineDiff(len(a) + 1, "", "\n".join(b[len(a):]), (), True))
    return cmp


def replay(answers: str = "as-run", mode: str = "1982", answers_path: str | Path | None = None):
    """Run the sample session; returns (plan, printout, comparison with Table D-1)."""
    path = Path(answers_path) if answers_path else data_path("appendix_d", ANSWERS[answers])
    printer, screen = io.StringIO(), io.StringIO()
    with path.open() as keyboard:
        result = run_session(keyboard, printer, screen, mode=mode)
    printout = printer.getvalue()
    printed = data_path("appendix_d", TABLE_D1).read_text()
    return result, printout, compare(printout, printed)
