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
from .energy_state import EnergyState
from .errors import FlightInputError
from .flight import Plan
from .review import Review
from .section7 import MethodComparison, read_handbook

__all__ = ["plot_plan", "fuel_map", "plot_profiles", "plot_review", "plot_procedures", "plot_energy_state", "plot_tradeoff"]


def _pyplot():
    """matplotlib.pyplot on the file backend; MissingExtraError naming fuelplan[plot] without it."""
    matplotlib = require("matplotlib", "plot", "--plot")
    matplotlib.use("Agg")
    return require("matplotlib.pyplot", "plot", "--plot")


def _check_suffix(path: Path) -> None:
    """A file a plot may be written to: .png or .svg, in a directory that exists
    (validation.check_plot_path)."""
    from .validation import check_plot_path

    check_plot_path(path)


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
                 f"burn {float(np.sum(plan.segment_burn)):.1f} lb, the sum of the segments' "
                 f"({plan.flight.mode} mode)")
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

# ---- issue 12: the standard procedures (procedures.py), analogues of Franco et al. Figs. 3-10 ----

def plot_procedures(kind: str, cases: list, path) -> None:
    """Climb: Fig. 1-2 (V(h), gamma(h), h(x)) and Fig. 3-4 (fuel, time, range against W_i).
    Cruise: Fig. 5-6 (V(x) and the rating pi(x)) and Fig. 7 (fuel against t_f for each W_i).
    Descent: Fig. 8-9 (V(x), gamma(h), h(x)) and Fig. 10 (range, time against W). Solid lines
    the optimum, dashed the procedure, as in the paper."""
    path = Path(path)
    _check_suffix(path)
    plt = _pyplot()
    fig, axes = plt.subplots(2, 3, figsize=(15, 8))
    ax = axes.ravel()
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, c in enumerate(cases):
        col = colors[i % len(colors)]
        o, p = c.optimum, c.procedure
        if kind == "cruise":
            lab = f"{c.weight_kn:.0f} kN, {c.arrival_time_h:g} h"
            ax[0].plot(o.x / 1000, o.v, color=col, label=lab)
            ax[0].plot(p.x / 1000, p.v, "--", color=col)
            ax[1].plot(o.x / 1000, o.rating, color=col)
            ax[1].plot(p.x / 1000, p.rating, "--", color=col)
            ax[2].plot(o.x / 1000, o.mach, color=col)
            ax[2].plot(p.x / 1000, p.mach, "--", color=col)
        else:
            lab = f"{c.weight_kn:.0f} kN"
            if kind == "climb":
                ax[0].plot(o.v, o.h, color=col, label=lab)
                ax[0].plot(p.v, p.h, "--", color=col)
            else:
                ax[0].plot(o.x / 1000, o.v, color=col, label=lab)
                ax[0].plot(p.x / 1000, p.v, "--", color=col)
            ax[1].plot(np.degrees(o.gamma), o.h, color=col)
            ax[1].plot(np.degrees(p.gamma), p.h, "--", color=col)
            ax[2].plot(o.x / 1000, o.h, color=col)
            ax[2].plot(p.x / 1000, p.h, "--", color=col)
    if kind == "cruise":
        ax[0].set(xlabel="x (km)", ylabel="V (m/s TAS)", title="Fig. 5a/6a analogue: speed")
        ax[1].set(xlabel="x (km)", ylabel="pi = T / T_M", title="Fig. 5b/6b analogue: control")
        ax[2].set(xlabel="x (km)", ylabel="Mach", title="Mach number")
        weights = sorted({c.weight_kn for c in cases})
        for w in weights:
            sel = sorted((c for c in cases if c.weight_kn == w), key=lambda c: c.arrival_time_h)
            t = [c.arrival_time_h for c in sel]
            ln, = ax[3].plot(t, [c.optimal_fuel_kg for c in sel], label=f"{w:.0f} kN")
            ax[3].plot(t, [c.fuel_kg for c in sel], "--", color=ln.get_color())
            ax[4].plot(t, [c.fuel_kg - c.optimal_fuel_kg for c in sel], "o-", color=ln.get_color())
        ax[3].set(xlabel="t_f (h)", ylabel="fuel (kg)", title="Fig. 7 analogue")
        ax[4].set(xlabel="t_f (h)", ylabel="procedure - optimum (kg)", title="fuel difference")
        ax[3].legend(fontsize=7)
    else:
        w = [c.weight_kn for c in cases]
        if kind == "climb":
            ax[0].set(xlabel="V (m/s TAS)", ylabel="h (m)", title="Fig. 1 analogue: V(h)")
            ax[3].plot(w, [c.optimal_fuel_kg for c in cases], "o-", label="optimum")
            ax[3].plot(w, [c.fuel_kg for c in cases], "s--", label="CAS/Mach")
            ax[3].set(xlabel="W_i (kN)", ylabel="fuel (kg)", title="Fig. 3 analogue")
            ax[4].plot(w, [c.optimal_time_s for c in cases], "o-")
            ax[4].plot(w, [c.time_s for c in cases], "s--")
            ax[4].set(xlabel="W_i (kN)", ylabel="time (s)", title="Fig. 4a analogue")
            ax[5].plot(w, np.array([c.optimal_range_m for c in cases]) / 1000, "o-")
            ax[5].plot(w, np.array([c.range_m for c in cases]) / 1000, "s--")
            ax[5].set(xlabel="W_i (kN)", ylabel="range (km)", title="Fig. 4b analogue")
        else:
            ax[0].set(xlabel="x (km)", ylabel="V (m/s TAS)", title="Fig. 8 analogue: V(x)")
            ax[3].plot(w, np.array([c.optimal_range_m for c in cases]) / 1000, "o-", label="optimum")
            ax[3].plot(w, np.array([c.range_m for c in cases]) / 1000, "s--", label="constant CAS")
            ax[3].set(xlabel="W (kN)", ylabel="range (km)", title="Fig. 10a analogue")
            ax[4].plot(w, [c.optimal_time_s for c in cases], "o-")
            ax[4].plot(w, [c.time_s for c in cases], "s--")
            ax[4].set(xlabel="W (kN)", ylabel="time (s)", title="Fig. 10b analogue")
            ax[5].plot(w, [c.cas_kt for c in cases], "s--")
            ax[5].set(xlabel="W (kN)", ylabel="CAS_d* (kt)", title="optimized CAS")
        ax[1].set(xlabel="gamma (deg)", ylabel="h (m)", title="Fig. 2a/9a analogue: gamma(h)")
        ax[2].set(xlabel="x (km)", ylabel="h (m)", title="Fig. 2b/9b analogue: h(x)")
        ax[3].legend(fontsize=8)
    ax[0].legend(fontsize=7)
    if kind == "cruise":
        ax[5].axis("off")
    if cases and getattr(cases[0], "turboprop", False):
        fig.suptitle(f"Solid: optimum; dashed: book procedure (F-107), {cases[0].aircraft}; SI units")
    else:
        fig.suptitle("Solid: optimum; dashed: standard procedure (Franco, Valenzuela and Rivas, B767-300ER)")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)

def plot_energy_state(result: EnergyState, path) -> Path:
    """V(E), h(E) and the power against E for the climb and the descent, to path (.png/.svg)."""
    path = Path(path)
    _check_suffix(path)
    plt = _pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.2))
    for seg, style in (("climb", "-"), ("descent", "--")):
        c = getattr(result, seg)
        axes[0].plot(c["tas_kt"], c["energy_ft"], style, label=seg)
        axes[1].plot(c["altitude_ft"], c["energy_ft"], style, label=seg)
        axes[2].plot(c["power_hp"], c["energy_ft"], style, label=seg)
    for ax, xl in zip(axes, ("true airspeed V (kt)", "altitude h (ft)", "thrust power (hp)")):
        ax.set_xlabel(xl)
        ax.set_ylabel("energy E = h + V^2/2g (ft)")
        ax.grid(alpha=0.3)
        ax.legend()
    fig.suptitle(f"Energy-state schedules: fuel {result.fuel_lb:.1f} lb, {result.time_min:.1f} min, "
                 f"E_max {result.e_max_ft:.0f} ft")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path


def plot_tradeoff(t, path, energy_state=None) -> Path:
    """Fuel against time of the trade-off's plans (the analogue of AIAA 75-1124 Fig. 9), the
    cost index of each distinct plan marked; with ``energy_state`` a list of EnergyState, their
    calm-air curve beside it."""
    path = Path(path)
    _check_suffix(path)
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 5.0))
    d = t.distinct
    ax.plot([p.time_min for p in d], [p.fuel_lb for p in d], "o-", label="dynamic program (node grid)")
    for p in d:
        ax.annotate(f"CI {p.cost_index:.0f}" if p.cost_index < 1e5 else "min time", (p.time_min, p.fuel_lb),
                    textcoords="offset points", xytext=(4, 4), fontsize=7)
    if energy_state:
        ax.plot([r.time_min for r in energy_state], [r.fuel_lb for r in energy_state], "s--",
                label="energy state (calm, standard day)")
    ax.set_xlabel("time en route (min)")
    ax.set_ylabel("fuel (lb)")
    ax.set_title("Time-fuel trade-off (cf. AIAA 75-1124 Fig. 9)")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path

