"""Every docs/fidelity.md entry (and every F-nn entry of the pages it points to, such as
docs/weather.md) carries a ``FIDELITY F-nn`` marker where the code (or the
fixture) applies it, so that a reading of the report can be found from both sides."""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
ENTRIES = sorted({entry for page in (ROOT / "docs").glob("*.md")
                  for entry in re.findall(r"^\*\*(F-\d\d\d?) ", page.read_text(), re.M)})

# Entries whose marker is not in the code yet (each a strict xfail, to be removed when added).
_PENDING_IN_FORTRAN: dict[str, str] = {}


def _marked() -> set[str]:
    found = set()
    for folder, pattern in (("fortran", "*.f90"), ("python", "*.py"), ("fixtures", "*.toml")):
        for path in (ROOT / folder).rglob(pattern):
            found.update(re.findall(r"FIDELITY (F-\d\d\d?)\b", path.read_text()))
    return found


MARKED = _marked()


def test_entries_were_found():
    # F-01 to F-28; F-24 was never assigned.
    assert len(ENTRIES) >= 27 and "F-01" in ENTRIES and "F-28" in ENTRIES


@pytest.mark.parametrize("entry", ENTRIES)
def test_entry_has_a_marker_in_the_code(entry, request):
    if entry in _PENDING_IN_FORTRAN:
        request.applymarker(pytest.mark.xfail(strict=True, reason=f"marker missing in {_PENDING_IN_FORTRAN[entry]}"))
    assert entry in MARKED


def test_every_marker_names_an_entry():
    assert MARKED <= set(ENTRIES), sorted(MARKED - set(ENTRIES))
