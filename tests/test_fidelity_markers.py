"""Every docs/fidelity.md entry (and every F-nn entry of the pages it points to, such as
docs/weather.md) carries a ``FIDELITY F-nn`` marker where the code (or the
fixture) applies it, so that a reading of the report can be found from both sides."""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
ENTRIES = sorted({entry for page in (ROOT / "docs").glob("*.md")
                  for entry in re.findall(r"^\*\*(F-\d\d) ", page.read_text(), re.M)})

# Entries whose marker belongs in a Fortran file the Fortran-core restructuring (issue 16) is
# rewriting; the lead adds them after that merge, and each xfail must then be removed.
_PENDING_IN_FORTRAN = {
    "F-13": "fortran: the move's time, the slant distance over the ground speed (move model)",
    "F-14": "fortran: the idle floor B = max(B, WFIDLE T) of every move (move model)",
    "F-23": "fortran: step 2a(1), the climb or cruise row of the maximum fuel flow (move model)",
    "F-26": "fortran/fuel_burn.f90: the piston blend delta",
    "F-27": "fortran: step 1c, ALT = VEL = 1 on every move into the arrival",
}


def _marked() -> set[str]:
    found = set()
    for folder, pattern in (("fortran", "*.f90"), ("python", "*.py"), ("fixtures", "*.toml")):
        for path in (ROOT / folder).rglob(pattern):
            found.update(re.findall(r"FIDELITY (F-\d\d)\b", path.read_text()))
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
