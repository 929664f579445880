"""Pictures (matplotlib, the optional extra ``fuelplan[plot]``): a Section 4 plan, and the
profiles of a comparison of the planners (Section 7).

Three panels: the vertical profile (pressure altitude against distance over the node grid,
waypoints marked), true airspeed against distance, and the fuel to destination from every
altitude node at every distance node (the best over the velocity nodes of W(i,j,k) - W(1,1,P)),
drawn as the excess over the best altitude at that distance.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ._extras import require
from .errors import FlightInputError
from .flight import Plan
from .review import Review
from .section7 import MethodComparison, read_handbook

__all__ = ["plot_plan", "fuel_map", "plot_profiles", "plot_review"]


def _pyplot():
    """matplotlib.pyplot on the file backend; MissingExtraError naming fuelplan[plot] without it."""
    matplotlib = require("matplotlib", "plot", "--plot")
    matplotlib.use("Agg")
    return require("matplotlib.pyplot", "plot", "--plot")


def _check_suffix(path: Path) -> None:
    if path.suffix.lower() not in (".png", ".svg"):
        raise FlightInputError(f"plot: {path.name}: the file must end in .png or .svg")


def fuel_map(plan: Plan) -> np.ndarray:
    """Fuel to destination (lb), M x P: the best over the velocity nodes at each altitude
    node and distance node; NaN where no velocity reaches the destination."""
    fuel = plan.fuel_to_destination
    with np.errstate(all="ignore"):
        best = np.nanmin(np.where(np.isnan(fuel), np.inf, fuel), axis=1)
    best[~np.isfinite(best)] = np.nan
    # Stage 1 holds the departure (1,1,1) only (Section 4.3 step 3).
    best[1:, 0] = np.nan
    return best


def plot_plan(plan: Plan, path: str | Path) -> Path:
    """Draw the three panels to ``path`` (.png or .svg); returns the path."""
    path = Path(path)
    _check_suffix(path)
    plt = _pyplot()

    d = plan.distance_nodes
    waypoints = [w.distance for w in plan.flight.waypoints]
    fig, axes = plt.subplots(3, 1, figsize=(8, 10), sharex=True, constrained_layout=True)
    ax = axes[0]
    grid_d, grid_h = np.meshgrid(d, plan.altitude_nodes)
    ax.scatter(grid_d, grid_h, s=8, color="0.8", label="nodes (density altitude)", zorder=1)
    ax.plot(d, plan.pressure_altitude, "o-", color="C0", label="optimum path (pressure altitude)", zorder=3)
    ax.plot(d, plan.density_altitude, ".--", color="C0", alpha=0.5, label="optimum path (density altitude)")
    if plan.updated is not None:
        ax.plot(d, plan.updated.pressure_altitude, "s:", color="C3", label="updated path")
    for x in waypoints:
        ax.axvline(x, color="0.6", lw=0.8, ls=":")
    ax.set_ylabel("altitude (ft)")
    ax.set_title(f"{plan.flight.title}: departure weight {plan.departure_weight:.1f} lb, "
                 f"burn {plan.departure_weight - plan.arrival_weight:.1f} lb ({plan.flight.mode} mode)")
    ax.legend(fontsize=8, loc="lower center")

    ax = axes[1]
    for v in plan.velocity_nodes:
        ax.axhline(v, color="0.9", lw=0.8)
    ax.plot(d, plan.tas, "o-", color="C1", label="optimum path")
    if plan.updated is not None:
        ax.plot(d, plan.updated.tas, "s:", color="C3", label="updated path")
    for x in waypoints:
        ax.axvline(x, color="0.6", lw=0.8, ls=":")
    ax.set_ylabel("true airspeed (kt)")
    ax.legend(fontsize=8)

    ax = axes[2]
    fuel = fuel_map(plan)
    # What each altitude costs: fuel to destination above the best altitude at that distance.
    with np.errstate(all="ignore"):
        excess = fuel - np.nanmin(fuel, axis=0, keepdims=True)
    edges_d = np.concatenate([[d[0]], (d[1:] + d[:-1]) / 2, [d[-1]]])
    h = plan.altitude_nodes
    edges_h = np.concatenate([[h[0] - (h[1] - h[0]) / 2], (h[1:] + h[:-1]) / 2, [h[-1] + (h[-1] - h[-2]) / 2]])
    mesh = ax.pcolormesh(edges_d, edges_h, np.ma.masked_invalid(excess), cmap="magma_r", shading="flat")
    fig.colorbar(mesh, ax=ax, label="fuel to destination above the best altitude (lb)")
    ax.plot(d, plan.density_altitude, "c.-", lw=1, label="optimum path")
    ax.set_ylabel("density altitude node (ft)")
    ax.set_xlabel("distance from departure (nmi)")
    ax.legend(fontsize=8, loc="lower center")
    fig.savefig(path)
    plt.close(fig)
    return path


def plot_profiles(cmp: MethodComparison, path: str | Path, profile: str | Path | None = None) -> None:
    """Altitude and speed against distance for every planner of a comparison, one picture
    (.png or .svg)."""
    path = Path(path)
    _check_suffix(path)
    plt = _pyplot()
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(9, 7.5), sharex=True)
    styles = ["-o", "--s", "-.^", ":v", "-x", "--+"]
    for r, style in zip((r for r in cmp.rows if r.distance is not None), styles):
        ax1.plot(r.distance, r.altitude, style, ms=4, label=r.name)
        ax2.plot(r.distance, r.tas, style, ms=4, label=r.name)
    if profile is not None:
        cols = read_handbook(profile)
        ax1.plot(cols["distance_nmi"], cols["altitude_ft"], "k*", ms=9, label="handbook table (E.3.1)")
        ax2.plot(cols["distance_nmi"], cols["velocity_kt"], "k*", ms=9, label="handbook table (E.3.1)")
    ax1.set_ylabel("density altitude, ft")
    ax2.set_ylabel("true airspeed, kt")
    ax2.set_xlabel("distance from departure, nmi")
    ax1.set_title(f"{cmp.flight.title}: Section 4 and Section 7 (restricted move) profiles")
    for ax in (ax1, ax2):
        ax.grid(True, alpha=0.3)
    ax1.legend(fontsize=8, loc="best")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_review(r: Review, path: str | Path) -> Path:
    """The post-flight review (Table C-4): cumulative fuel (lb) against distance (nmi) for the
    plan, the re-plan and the actuals; below, each leg's actual less planned fuel (lb)."""
    path = Path(path)
    _check_suffix(path)
    plt = _pyplot()
    fig, axes = plt.subplots(2, 1, figsize=(8, 7), sharex=True, constrained_layout=True)
    ax = axes[0]
    pn = r.plan_nodes
    ax.plot(pn["distance_nmi"], pn["fuel_lb"], "o-", label="plan")
    if r.replan_nodes:
        ax.plot(r.replan_nodes["distance_nmi"], r.replan_nodes["fuel_lb"], "s--",
                label="re-plan (conditions met)")
    d = [r.legs[0].d1] + [leg.d2 for leg in r.legs]
    start = float(np.interp(d[0], pn["distance_nmi"], pn["fuel_lb"]))
    ax.plot(d, start + np.concatenate([[0.0], np.cumsum([leg.actual_fuel_lb for leg in r.legs])]),
            "k^-", label="actual")
    ax.set_ylabel("fuel used (lb)")
    ax.set_title(f"flight {r.flight_id} ({r.tail}): planned {r.planned_fuel_lb:.1f} lb, "
                 f"actual {r.actual_fuel_lb:.1f} lb")
    ax.legend(fontsize=8)
    ax = axes[1]
    ax.bar([(leg.d1 + leg.d2) / 2 for leg in r.legs], [leg.actual_fuel_lb - leg.planned_fuel_lb for leg in r.legs],
           width=[max(leg.d2 - leg.d1, 1e-9) * 0.8 for leg in r.legs], color="C3")
    ax.axhline(0.0, color="0.5", lw=0.8)
    ax.set_ylabel("actual - planned fuel per leg (lb)")
    ax.set_xlabel("distance from departure (nmi)")
    fig.savefig(path)
    plt.close(fig)
    return path
