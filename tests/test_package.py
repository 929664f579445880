"""The Python package's shape: read-only results, flight files as explicit objects, one
version, one meaning per option, and a missing optional extra named in one line."""

import dataclasses
import json
import subprocess
import sys

import numpy as np
import pytest

import fuelplan
from fuelplan.flight import W_UNREACHABLE, Flight, plan
from fuelplan.flightfile import FlightFile, load_flight, load_flight_file

from conftest import FIXTURES

APPENDIX_D = FIXTURES / "flights" / "appendix_d.toml"
HANDBOOK = FIXTURES / "flights" / "handbook_300nmi.toml"


def _with_updates(tmp_path):
    path = tmp_path / "upd.toml"
    path.write_text("departure_weight = 11800.0\n" + APPENDIX_D.read_text()
                    + "\n[[updates]]\nnode = 5\nweight = 11500.0\n")
    return path


# ---- results are read-only ------------------------------------------------------------------

def test_plan_arrays_cannot_be_written(sample_plan):
    for name in ("W", "IOP", "IFLAG", "segment_burn", "pressure_altitude", "distance_nodes"):
        with pytest.raises(ValueError, match="read-only"):
            getattr(sample_plan, name)[0] = 0
    updated = sample_plan.update(departure_weight=11800.0)
    with pytest.raises(ValueError, match="read-only"):
        updated.segment_burn[0] = 0.0


def test_restricted_plan_and_fit_arrays_cannot_be_written():
    from fuelplan.section7 import fit_ridge, plan_restricted_move

    rm = plan_restricted_move(load_flight(HANDBOOK))
    with pytest.raises(ValueError, match="read-only"):
        rm.W[0, 0] = 0.0
    fit = fit_ridge()
    with pytest.raises(ValueError, match="read-only"):
        fit.altitude_fit[0] = 0.0


def test_raw_W_keeps_the_sentinel_and_the_view_shows_nan(sample_plan):
    # Section 4.3 step 3: at distance node 1 only the departure node (1,1,1) is a state; the
    # other nodes of stage 1 are never reached, and the core leaves its sentinel there.
    W = sample_plan.W
    assert W[0, 0, 0] < W_UNREACHABLE
    unreachable = W > W_UNREACHABLE
    assert unreachable[:, :, 0].sum() == W.shape[0] * W.shape[1] - 1
    view = sample_plan.node_weight
    assert np.array_equal(np.isnan(view), unreachable)
    assert np.array_equal(view[~unreachable], W[~unreachable])
    assert np.isnan(sample_plan.fuel_to_destination[1, 0, 0])
    with pytest.raises(ValueError, match="read-only"):
        view[0, 0, 0] = 0.0


# ---- a flight file is an explicit object ----------------------------------------------------

def test_flight_file_holds_updates_and_departure_weight(tmp_path):
    file = load_flight_file(_with_updates(tmp_path))
    assert isinstance(file, FlightFile) and isinstance(file.flight, Flight)
    assert file.departure_weight == 11800.0
    assert [(u.node, u.weight) for u in file.updates] == [(5, 11500.0)]
    # The updates travel with the file, not hidden on the frozen flight: a replaced flight
    # planned with them keeps them.
    changed = dataclasses.replace(file.flight, mode="report")
    result = plan(changed, updates=file.updates, departure_weight=file.departure_weight)
    assert result.updated.departure_weight == 11800.0
    assert result.updated.weight[4] == 11500.0
    assert file.plan().updated.weight[4] == 11500.0


def test_load_flight_returns_the_flight_alone(tmp_path):
    flight = load_flight(_with_updates(tmp_path))
    assert isinstance(flight, Flight)
    assert not hasattr(flight, "_updates") and not hasattr(flight, "_departure_weight")
    assert plan(flight).updated is None


# ---- one version, one name a class, one meaning an option ----------------------------------

def test_version_is_the_one_of_meson_build():
    import re
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    meson = re.search(r"version:\s*'([^']+)'", (root / "meson.build").read_text()).group(1)
    assert fuelplan.__version__ == meson
    assert 'dynamic = ["version"]' in (root / "pyproject.toml").read_text()
    run = subprocess.run([sys.executable, "-m", "fuelplan", "--version"], capture_output=True, text=True)
    assert run.stdout.strip() == f"fuelplan {meson}"


def test_no_two_public_classes_share_a_name():
    import importlib
    import inspect

    seen = {}
    for mod in ("flight", "flightfile", "aircraft", "errors", "replay", "section7", "report",
                "export", "plots", "tables", "apple2", "winds", "logbook", "review", "adapt"):
        module = importlib.import_module(f"fuelplan.{mod}")
        for name in getattr(module, "__all__", ()):
            obj = getattr(module, name)
            if inspect.isclass(obj) and obj.__module__ == module.__name__:
                assert name not in seen, f"{name} in {seen.get(name)} and {mod}"
                seen[name] = mod
    assert "MethodComparison" in seen and "Comparison" in seen


def test_fit_ridge_plane_means_the_restricted_move_plane():
    from fuelplan.cli import main

    # --plane is the Section 7 plane in every command; fit-ridge needs it square.
    run = subprocess.run([sys.executable, "-m", "fuelplan", "fit-ridge", "--plane", "10x8"],
                         capture_output=True, text=True)
    assert run.returncode == 2 and "--plane" in run.stderr and len(run.stderr.splitlines()) == 1
    assert main(["fit-ridge", "--plane", "10x10", "--toml"]) == 0
    run = subprocess.run([sys.executable, "-m", "fuelplan", "plan", str(APPENDIX_D), "--plane", "5x5"],
                         capture_output=True, text=True)
    assert run.returncode == 2 and run.stderr.splitlines() == [
        "fuelplan: error: --plane: the restricted-move plane needs --method restricted-move"]
    run = subprocess.run([sys.executable, "-m", "fuelplan", "plan", str(HANDBOOK), "--method",
                          "restricted-move", "--plane", "5x4", "--json"], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    doc = json.loads(run.stdout)
    assert doc["plane"] == [5, 4] and len(doc["path"]) == 5 + 4 - 1


# ---- a missing optional extra ---------------------------------------------------------------

_HIDE = """
import builtins, sys
_real = builtins.__import__
def _import(name, *a, **k):
    if name.split('.')[0] == {module!r}:
        raise ModuleNotFoundError("No module named " + repr(name), name=name)
    return _real(name, *a, **k)
builtins.__import__ = _import
import importlib
_real_im = importlib.import_module
def _im(name, *a, **k):
    if name.split('.')[0] == {module!r}:
        raise ModuleNotFoundError("No module named " + repr(name), name=name)
    return _real_im(name, *a, **k)
importlib.import_module = _im
sys.argv = ["fuelplan"] + {argv!r}
from fuelplan.cli import main
raise SystemExit(main())
"""


def _without(module, argv):
    return subprocess.run([sys.executable, "-c", _HIDE.format(module=module, argv=argv)],
                          capture_output=True, text=True, timeout=120)


def test_plot_without_matplotlib_prints_the_report_then_names_the_extra(tmp_path):
    out = tmp_path / "p.png"
    run = _without("matplotlib", ["plan", str(APPENDIX_D), "--plot", str(out)])
    assert run.returncode == 2
    assert "DEPARTURE WEIGHT=  11784.3644" in run.stdout  # the report came first (Table D-1)
    assert run.stderr.splitlines() == [
        "fuelplan: error: --plot needs matplotlib, which is not installed: pip install fuelplan[plot]"]
    assert not out.exists()


def test_compare_methods_plot_without_matplotlib(tmp_path):
    run = _without("matplotlib", ["compare-methods", str(HANDBOOK), "--json", "--plot", str(tmp_path / "c.png")])
    assert run.returncode == 2
    assert json.loads(run.stdout)["rows"][0]["name"] == "Section 4"
    assert run.stderr.strip().endswith("pip install fuelplan[plot]")
    assert len(run.stderr.splitlines()) == 1


def test_to_dataframe_without_pandas_names_the_extra(sample_plan, monkeypatch):
    import importlib

    real = importlib.import_module

    def no_pandas(name, *args, **kwargs):
        if name.split(".")[0] == "pandas":
            raise ModuleNotFoundError(f"No module named {name!r}", name=name)
        return real(name, *args, **kwargs)

    monkeypatch.setattr(importlib, "import_module", no_pandas)
    with pytest.raises(fuelplan.MissingExtraError, match=r"pip install fuelplan\[dataframe\]"):
        sample_plan.to_dataframe()


# ---- the layers of docs/architecture.md -----------------------------------------------------

LAYERS = ["errors", "_data", "_extras", "validation", "aircraft", "fuel", "flight", "energy_state", "costindex", "flightfile", "winds", "route",
          "fuelpolicy", "navlog", "routeplan", "section7", "batch", "tables", "logbook", "review", "adapt", "performance",
          "turbojet_fit", "compare_aircraft", "procedures", "report", "export", "plots", "apple2", "replay", "cli"]


def test_modules_import_only_lower_layers():
    import re
    from pathlib import Path

    package = Path(__file__).resolve().parents[1] / "python" / "fuelplan"
    doc = (Path(__file__).resolve().parents[1] / "docs" / "architecture.md").read_text()
    for name in LAYERS:
        assert f"`{name}.py`" in doc, name
    for rank, name in enumerate(LAYERS):
        text = (package / f"{name}.py").read_text()
        imports = re.findall(r"^\s*from \.(\w+) import", text, re.M)
        imports += [m for line in re.findall(r"^\s*from \. import (.+)$", text, re.M)
                    for m in re.split(r"[,\s]+", line.strip()) if m and m not in ("_wrapped", "_core", "__version__")]
        for imported in imports:
            assert imported in LAYERS[:rank], f"{name}.py imports {imported}.py, a higher layer"
