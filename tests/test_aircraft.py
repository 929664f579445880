"""Aircraft files: every printed constant, and clear errors naming what is wrong."""

import math

import pytest

import fuelplan
from fuelplan.aircraft import CONSTANT_NAMES, Aircraft

from conftest import FIXTURES, read_toml


def test_shipped_aircraft():
    assert set(fuelplan.available_aircraft()) >= {"king_air_200", "cessna_421c"}


def test_king_air_constants_table_b1(king_air):
    assert king_air.engine == "turboprop"
    assert king_air["K15"] == 0.0000002692
    assert king_air["GD4"] == 2.3573
    assert king_air["A5_TAKEOFF"] == 0.28228
    assert king_air["MTOW"] == 12500 and king_air["OEW"] == 7755


def test_layout_names_are_unique_and_cover_the_tables():
    assert len(set(CONSTANT_NAMES)) == len(CONSTANT_NAMES)
    doc = read_toml(FIXTURES / "aircraft" / "cessna_421c.toml")
    for name in doc["constants"]:
        assert name in CONSTANT_NAMES


def _constants(path="king_air_200.toml"):
    doc = read_toml(FIXTURES / "aircraft" / path)
    c = dict(doc["constants"])
    for phase, row in doc["max_fuel_flow"].items():
        c.update({f"{k}_{phase.upper()}": v for k, v in row.items()})
    return c


def test_missing_constant_is_named():
    c = _constants()
    del c["K16"]
    with pytest.raises(fuelplan.AircraftError, match="K16: missing"):
        Aircraft("x", "turboprop", c)


def test_unknown_constant_is_named():
    c = _constants()
    c["K99"] = 1.0
    with pytest.raises(fuelplan.AircraftError, match="K99: unknown"):
        Aircraft("x", "turboprop", c)


def test_not_finite_constant_is_named():
    c = _constants()
    c["K2"] = math.nan
    with pytest.raises(fuelplan.AircraftError, match=r"constants\.K2: nan is not a finite"):
        Aircraft("x", "turboprop", c)


def test_unknown_engine():
    with pytest.raises(fuelplan.AircraftError, match="engine"):
        Aircraft("x", "rocket", _constants())


def test_unknown_aircraft_name():
    with pytest.raises(fuelplan.AircraftError, match="unknown aircraft 'dc3'"):
        fuelplan.load_aircraft("dc3")


def test_aircraft_file_missing_a_constant(tmp_path):
    text = (FIXTURES / "aircraft" / "cessna_421c.toml").read_text()
    lines = [ln for ln in text.splitlines() if not ln.startswith("K18 ")]
    path = tmp_path / "bad.toml"
    path.write_text("\n".join(lines))
    with pytest.raises(fuelplan.AircraftError, match="K18: missing"):
        fuelplan.load_aircraft(path)
