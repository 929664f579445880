"""Shared test helpers. Tests run against the installed package; the golden files are read
from the repository's fixtures/ folder (the same files the package ships)."""

import sys
from pathlib import Path

import pytest

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

FIXTURES = Path(__file__).resolve().parents[1] / "fixtures"


def read_toml(path):
    with open(path, "rb") as fh:
        return tomllib.load(fh)


@pytest.fixture(scope="session")
def table_d1():
    return read_toml(FIXTURES / "appendix_d" / "table_d1.toml")


@pytest.fixture(scope="session")
def king_air():
    import fuelplan

    return fuelplan.load_aircraft("king_air_200")


@pytest.fixture(scope="session")
def cessna():
    import fuelplan

    return fuelplan.load_aircraft("cessna_421c")


@pytest.fixture(scope="session")
def sample_plan():
    from fuelplan.flight import plan
    from fuelplan.flightfile import load_flight

    return plan(load_flight(FIXTURES / "flights" / "appendix_d.toml"))
