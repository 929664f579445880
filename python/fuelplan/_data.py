"""Where the fixtures transcribed from the report live: fuelplan/data once installed, or the
repository's fixtures/ folder in an editable install (whose package files stay in python/)."""

from __future__ import annotations

from pathlib import Path

_HERE = Path(__file__).resolve().parent
_INSTALLED = _HERE / "data"
_SOURCE_TREE = _HERE.parent.parent / "fixtures"

#: The folder holding aircraft/, tables/, appendix_d/, flights/, handbook/.
DATA = _INSTALLED if _INSTALLED.is_dir() else _SOURCE_TREE


def data_path(*parts: str) -> Path:
    """A file of the fixtures, e.g. ``data_path("tables", "table_b2.csv")``."""
    return DATA.joinpath(*parts)
