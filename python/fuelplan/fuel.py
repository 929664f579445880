"""The fuel-burn model of Section 2 and Appendix A, computed by the Fortran core.

Every function broadcasts its array arguments (scalars or numpy arrays) and returns a
float64 array of the broadcast shape (a float for all-scalar input). Units are the report's:
feet, knots (true airspeed), seconds, pounds, slugs per cubic foot, degrees Fahrenheit.
"""

from __future__ import annotations

import numpy as np

from . import _wrapped
from .aircraft import Aircraft
from .errors import FlightInputError, check_status
from .validation import (ALTITUDE_MAX, ALTITUDE_MIN, DENSITY_MAX, SPEED_MAX, TEMPERATURE_MAX, TEMPERATURE_MIN,
                         WEIGHT_MAX, Number, shorten, validate)

__all__ = ["segment_burn", "max_fuel_flow", "idle_fuel_flow", "isa_density",
           "density_from_temperature", "pressure_altitude", "FPS_PER_KT", "FPS_PER_KT_6080",
           "RHO0_ISA", "RHO0_B4", "PHASES", "G", "KE_FPS_PER_KT_1982", "KE_G_1982"]

_api = _wrapped.Fuelplan_Api

#: 1 kt in ft/s with the international nautical mile (6076.1155 ft): the dynamic program's.
FPS_PER_KT = 6076.1155 / 3600.0
#: 1 kt in ft/s with a 6080 ft nautical mile: what Table B-2 was computed with.
FPS_PER_KT_6080 = 6080.0 / 3600.0
#: Gravitational acceleration, ft/s^2.
G = 32.174
#: The kinetic-energy term's knot (ft/s) and g (ft/s^2) in the 1982 program (F-28).
KE_FPS_PER_KT_1982 = 1.68
KE_G_1982 = 32.17
#: ISA sea-level density, slug/ft^3.
RHO0_ISA = 0.0023769
#: The sea-level density that reproduces Table B-4.
RHO0_B4 = 0.002377
#: Rows of the maximum fuel flow polynomial (Tables B-1, B-3).
PHASES = {"takeoff": 1, "climb": 2, "cruise": 3}


#: The altitudes (ft) the density laws give air at: A-14's and the ISA law's bases reach zero
#: near 145,500 ft; the same width below sea level (no physical meaning, but finite).
LAW_ALTITUDE_MAX = 145000.0


def _arrays(*values, names=None):
    names = names or [f"argument {i + 1}" for i in range(len(values))]
    arrays = []
    for name, v in zip(names, values):
        try:
            a = np.asarray(v, dtype=np.float64)
        except (TypeError, ValueError, OverflowError):
            raise FlightInputError(f"{name}: {shorten(v)} is not a number or an array of numbers") from None
        arrays.append(a)
    try:
        arrays = np.broadcast_arrays(*arrays)
    except ValueError:
        shapes = ", ".join(f"{n} {a.shape}" for n, a in zip(names, arrays))
        raise FlightInputError(f"arrays: the shapes do not broadcast ({shapes})") from None
    shape = arrays[0].shape
    if arrays[0].size > _MAX_ELEMENTS:
        raise FlightInputError(f"arrays: {arrays[0].size} elements; at most {_MAX_ELEMENTS}")
    flat = [np.ascontiguousarray(a.ravel(), dtype=np.float64) for a in arrays]
    return shape, flat


_MAX_ELEMENTS = 50_000_000


def _domain(name: str, a: np.ndarray, lo: float, hi: float, unit: str, *, lo_open: bool = False,
            why: str = "") -> None:
    """Every element of ``a`` finite and within [lo, hi] (lo excluded with lo_open)."""
    ok = np.isfinite(a) & (a >= lo) & (a <= hi)
    if lo_open:
        ok &= a > lo
    if not ok.all():
        k = int(np.flatnonzero(~ok)[0])
        where = f"[{k}]" if a.size > 1 else ""
        rel = "above" if lo_open else "from"
        raise FlightInputError(f"{name}{where}: {a[k]!r} {unit} is outside the model's domain "
                               f"({rel} {lo:g} to {hi:g} {unit}{'; ' + why if why else ''})")


def _aircraft(aircraft) -> Aircraft:
    if not isinstance(aircraft, Aircraft):
        raise FlightInputError(f"aircraft: {shorten(aircraft)} is not an Aircraft (fuelplan.load_aircraft)")
    return aircraft


def _result(out: np.ndarray, shape):
    out = out.reshape(shape)
    return float(out) if out.ndim == 0 else out


def segment_burn(aircraft: Aircraft, h1, h2, v1, v2, time, weight, density, *,
                 flap: float = 0.0, gear_down: bool = False,
                 fps_per_kt: float = FPS_PER_KT, ke_fps_per_kt: float | None = None,
                 ke_g: float = G, idle_floor: bool = True):
    """Fuel burn B (lb) over a segment, Figures A-3/A-5/A-7 by the aircraft's engine form.

    Parameters
    ----------
    aircraft : Aircraft
    h1, h2 : array_like
        Altitude at the segment's start and end, ft.
    v1, v2 : array_like
        True airspeed at the start and end, kt.
    time : array_like
        Time T in the segment, s.
    weight : array_like
        Aircraft weight W, lb.
    density : array_like
        Mean air density over the segment, slug/ft^3.
    flap : float
        Flap angle F, degrees (Figure 2-2).
    gear_down : bool
        Landing gear down (R1 from the GD row of Figure 2-2).
    fps_per_kt : float
        ft/s per knot: :data:`FPS_PER_KT` (default) or :data:`FPS_PER_KT_6080`.
    ke_fps_per_kt, ke_g : float
        The knot and g of the kinetic-energy term, W/(2g) (V2^2 - V1^2)/(T V_T): by default
        ``fps_per_kt`` and :data:`G`, which is Figure 2-1 exactly; the 1982 program used
        :data:`KE_FPS_PER_KT_1982` and :data:`KE_G_1982` (docs/fidelity.md F-28).
    idle_floor : bool
        True (default): the burn floored at the idle flow, WFIDLE T (Table 2-1), as the
        planner takes every burn (F-14); a steep descent's raw equation is negative, which
        is not a burn (FIDELITY F-66). False: the raw equation, refused where it is negative.

    Inputs outside the model's domain are refused (FlightInputError): altitudes outside
    :data:`fuelplan.validation.ALTITUDE_MIN`..``ALTITUDE_MAX`` (-2,000 to 65,000 ft), speeds
    not in (0, 1,000] kt, a time or weight not positive, a density not in (0, 0.004] slug/ft^3.
    """
    aircraft = _aircraft(aircraft)
    shape, (a_h1, a_h2, a_v1, a_v2, a_t, a_w, a_rho) = _arrays(
        h1, h2, v1, v2, time, weight, density, names=("h1", "h2", "v1", "v2", "time", "weight", "density"))
    for name, a in (("h1", a_h1), ("h2", a_h2)):
        _domain(name, a, ALTITUDE_MIN, ALTITUDE_MAX, "ft", why="the atmosphere's band")
    for name, a in (("v1", a_v1), ("v2", a_v2)):
        _domain(name, a, 0.0, SPEED_MAX, "kt", lo_open=True)
    _domain("time", a_t, 0.0, 1.0e6, "s", lo_open=True)
    _domain("weight", a_w, 0.0, WEIGHT_MAX, "lb", lo_open=True)
    _domain("density", a_rho, 0.0, DENSITY_MAX, "slug/ft^3", lo_open=True)
    for name, value in (("flap", flap), ("fps_per_kt", fps_per_kt), ("ke_g", ke_g)) + (
            (("ke_fps_per_kt", ke_fps_per_kt),) if ke_fps_per_kt is not None else ()):
        validate(value, Number(), (name,))
    burn = np.zeros(a_h1.size, dtype=np.float64)
    status, message = _api.fuel_burn(aircraft.engine_code, aircraft.ac, a_h1, a_h2, a_v1, a_v2,
                                     a_t, a_w, a_rho, float(flap), int(bool(gear_down)),
                                     float(fps_per_kt),
                                     float(fps_per_kt if ke_fps_per_kt is None else ke_fps_per_kt),
                                     float(ke_g), burn)
    check_status(status, message)
    if idle_floor:
        # Table 2-1: idle fuel flow is the floor of every burn, as the planner takes it (F-14)
        burn = np.maximum(burn, aircraft["WFIDLE"] * a_t)
    else:
        _not_negative("burn", burn, "the raw equation; idle_floor=True gives the planner's burn, "
                      "floored at the idle flow WFIDLE T (Table 2-1)")
    return _result(burn, shape)


def _not_negative(name: str, values: np.ndarray, why: str) -> None:
    bad = np.flatnonzero(~(np.isfinite(values) & (values >= 0.0)))
    if bad.size:
        k = int(bad[0])
        where = f"[{k}]" if values.size > 1 else ""
        raise FlightInputError(f"{name}{where}: {values[k]!r}, below zero or not a number, is outside the "
                               f"model's domain ({why})")


def max_fuel_flow(aircraft: Aircraft, h, phase: str = "cruise"):
    """Maximum fuel flow (lb/s) at altitude h (ft): the A1..A5 row of Table B-1/B-3."""
    aircraft = _aircraft(aircraft)
    if not isinstance(phase, str) or phase not in PHASES:
        raise FlightInputError(f"phase: {shorten(phase)} is not one of {sorted(PHASES)}")
    shape, (a_h,) = _arrays(h, names=("h",))
    _domain("h", a_h, ALTITUDE_MIN, ALTITUDE_MAX, "ft", why="the atmosphere's band")
    flow = np.zeros(a_h.size, dtype=np.float64)
    status, message = _api.fuel_flow_limit(aircraft.ac, a_h, PHASES[phase], flow)
    check_status(status, message)
    bad = np.flatnonzero(~(flow > 0.0))
    if bad.size:
        k = int(bad[0])
        raise FlightInputError(
            f"h{f'[{k}]' if a_h.size > 1 else ''}: {a_h[k]!r} ft is outside the domain of {aircraft.name}'s "
            f"{phase} polynomial A1..A5 (it gives {flow[k]:.4g} lb/s, not a positive flow)")
    return _result(flow, shape)


def idle_fuel_flow(aircraft: Aircraft) -> float:
    """Idle fuel flow WFIDLE (lb/s), the floor of every burn's rate."""
    return aircraft["WFIDLE"]


def isa_density(h, rho0: float = RHO0_ISA):
    """Standard-atmosphere density (slug/ft^3) at density altitude h (ft), h within
    -50,000 to 145,000 ft: the troposphere law's base 1 - 6.87559e-6 h reaches zero at
    145,442 ft (docs/errors.md)."""
    shape, (a_h,) = _arrays(h, names=("h",))
    _domain("h", a_h, -LAW_ALTITUDE_MAX, LAW_ALTITUDE_MAX, "ft", why="where the density law gives air")
    validate(rho0, Number(0.0, DENSITY_MAX, lo_open=True), ("rho0",))
    rho = np.zeros(a_h.size, dtype=np.float64)
    check_status(*_api.density_isa(a_h, float(rho0), rho))
    return _result(rho, shape)


def density_from_temperature(temperature_f, hp):
    """A-14/A-15: density (slug/ft^3) from temperature (deg F) at flight level hp (ft)."""
    shape, (a_t, a_hp) = _arrays(temperature_f, hp, names=("temperature", "hp"))
    _domain("temperature", a_t, TEMPERATURE_MIN, TEMPERATURE_MAX, "F")
    _domain("hp", a_hp, -LAW_ALTITUDE_MAX, LAW_ALTITUDE_MAX, "ft", why="where A-14's base 1 - .00000687 hp is positive")
    rho = np.zeros(a_t.size, dtype=np.float64)
    check_status(*_api.density_actual(a_t, a_hp, rho))
    return _result(rho, shape)


def pressure_altitude(temperature_f):
    """Section 4.3 step 5: pressure altitude (ft) = (Temp_H - 59) / (-.003566), for a
    temperature within -150 to 150 F (docs/errors.md)."""
    shape, (a_t,) = _arrays(temperature_f, names=("temperature",))
    _domain("temperature", a_t, TEMPERATURE_MIN, TEMPERATURE_MAX, "F")
    hp = np.zeros(a_t.size, dtype=np.float64)
    check_status(*_api.pressure_altitude(a_t, hp))
    return _result(hp, shape)
