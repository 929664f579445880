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


def _arrays(*values):
    arrays = np.broadcast_arrays(*[np.asarray(v, dtype=np.float64) for v in values])
    shape = arrays[0].shape
    flat = [np.ascontiguousarray(a.ravel(), dtype=np.float64) for a in arrays]
    return shape, flat


def _result(out: np.ndarray, shape):
    out = out.reshape(shape)
    return float(out) if out.ndim == 0 else out


def segment_burn(aircraft: Aircraft, h1, h2, v1, v2, time, weight, density, *,
                 flap: float = 0.0, gear_down: bool = False,
                 fps_per_kt: float = FPS_PER_KT, ke_fps_per_kt: float | None = None,
                 ke_g: float = G):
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
    """
    shape, (a_h1, a_h2, a_v1, a_v2, a_t, a_w, a_rho) = _arrays(h1, h2, v1, v2, time, weight, density)
    burn = np.zeros(a_h1.size, dtype=np.float64)
    status, message = _api.fuel_burn(aircraft.engine_code, aircraft.ac, a_h1, a_h2, a_v1, a_v2,
                                     a_t, a_w, a_rho, float(flap), int(bool(gear_down)),
                                     float(fps_per_kt),
                                     float(fps_per_kt if ke_fps_per_kt is None else ke_fps_per_kt),
                                     float(ke_g), burn)
    check_status(status, message)
    return _result(burn, shape)


def max_fuel_flow(aircraft: Aircraft, h, phase: str = "cruise"):
    """Maximum fuel flow (lb/s) at altitude h (ft): the A1..A5 row of Table B-1/B-3."""
    if phase not in PHASES:
        raise FlightInputError(f"phase: {phase!r} is not one of {sorted(PHASES)}")
    shape, (a_h,) = _arrays(h)
    flow = np.zeros(a_h.size, dtype=np.float64)
    status, message = _api.fuel_flow_limit(aircraft.ac, a_h, PHASES[phase], flow)
    check_status(status, message)
    return _result(flow, shape)


def idle_fuel_flow(aircraft: Aircraft) -> float:
    """Idle fuel flow WFIDLE (lb/s), the floor of every burn's rate."""
    return aircraft["WFIDLE"]


def isa_density(h, rho0: float = RHO0_ISA):
    """Standard-atmosphere density (slug/ft^3) at density altitude h (ft)."""
    shape, (a_h,) = _arrays(h)
    rho = np.zeros(a_h.size, dtype=np.float64)
    check_status(*_api.density_isa(a_h, float(rho0), rho))
    return _result(rho, shape)


def density_from_temperature(temperature_f, hp):
    """A-14/A-15: density (slug/ft^3) from temperature (deg F) at flight level hp (ft)."""
    shape, (a_t, a_hp) = _arrays(temperature_f, hp)
    rho = np.zeros(a_t.size, dtype=np.float64)
    check_status(*_api.density_actual(a_t, a_hp, rho))
    return _result(rho, shape)


def pressure_altitude(temperature_f):
    """Section 4.3 step 5: pressure altitude (ft) = (Temp_H - 59) / (-.003566)."""
    shape, (a_t,) = _arrays(temperature_f)
    hp = np.zeros(a_t.size, dtype=np.float64)
    check_status(*_api.pressure_altitude(a_t, hp))
    return _result(hp, shape)
