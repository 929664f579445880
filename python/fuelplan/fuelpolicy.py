"""Fuel planning for route files (issue 17, FIDELITY F-48): taxi, trip, reserve and alternate fuel, checked
against the fuel on board, the tanks' usable capacity and the maximum takeoff weight.

Rules (each printed with its numbers in the plan):

- **Reserve**: ``[reserve] minutes = 45`` (the default: 14 CFR 91.167's 45 minutes at normal
  cruising speed, for IFR) flown level at the trip's normal cruise, the level segment of the
  plan flown longest (its pressure altitude and TAS), unless ``altitude``/``velocity`` are
  given; the burn is the core's fuel model (Appendix A) at the landing weight in ISA air at that
  altitude. Or ``fuel = lb``, a fixed amount.
- **Alternate**: the WGS-84 distance from the arrival to the alternate, flown level at
  ``altitude``/``velocity`` (default: the reserve's cruise) in still ISA air at the landing
  weight; climb and descent are not modelled (FIDELITY F-48).
- **Capacity**: the ``[fuel]`` table of the aircraft file (US gal times lb/US gal, both cited
  there).

Too little fuel for the trip itself, or more than the tanks hold, is an error; less than trip +
reserve + alternate, or a takeoff weight above MTOW, is a warning that says by how much.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from .aircraft import tomllib
from .errors import FlightInputError

__all__ = ["FuelCapacity", "FuelPlan", "fuel_capacity", "cruise_burn"]


@dataclass(frozen=True)
class FuelCapacity:
    """Usable fuel of an aircraft file's ``[fuel]`` table."""

    capacity_us_gal: float
    density_lb_per_us_gal: float
    source: str

    @property
    def capacity_lb(self) -> float:
        return self.capacity_us_gal * self.density_lb_per_us_gal


def fuel_capacity(aircraft_name_or_path: str | Path) -> FuelCapacity | None:
    """The ``[fuel]`` table of a shipped aircraft or an aircraft file, None if it has none."""
    from ._data import data_path

    path = Path(aircraft_name_or_path)
    if not (path.suffix == ".toml" or path.exists()):
        path = data_path("aircraft", f"{aircraft_name_or_path}.toml")
    with open(path, "rb") as fh:
        doc = tomllib.load(fh)
    fuel = doc.get("fuel")
    if fuel is None:
        return None
    try:
        return FuelCapacity(float(fuel["capacity_us_gal"]), float(fuel["density_lb_per_us_gal"]),
                            str(fuel.get("source", path)))
    except (KeyError, TypeError, ValueError) as exc:
        raise FlightInputError(f"fuel: the [fuel] table of {path} needs capacity_us_gal and "
                               f"density_lb_per_us_gal ({exc})") from None


def cruise_burn(aircraft, altitude_ft: float, tas_kt: float, minutes: float, weight_lb: float) -> float:
    """Fuel (lb) for ``minutes`` of level flight at ``altitude_ft`` (pressure altitude, ISA air)
    and ``tas_kt`` at ``weight_lb``, by the core's fuel model, no less than idle flow."""
    import numpy as np

    from . import _wrapped
    from .errors import check_status
    from .fuel import idle_fuel_flow, segment_burn

    api = _wrapped.Fuelplan_Api
    rho = np.zeros(1)
    hd = np.zeros(1)
    temp = np.zeros(1)
    status, message = api.isa_temperature(np.array([float(altitude_ft)]), temp)
    check_status(status, message)
    status, message = api.physical_air(np.array([float(altitude_ft)]), temp, rho, hd)
    check_status(status, message)
    t = minutes * 60.0
    burn = float(segment_burn(aircraft, altitude_ft, altitude_ft, tas_kt, tas_kt, t, weight_lb, float(rho[0])))
    return max(burn, float(idle_fuel_flow(aircraft)) * t)


@dataclass(frozen=True)
class FuelPlan:
    """The fuel of a route plan, lb. ``warnings`` say by how much a rule is broken."""

    taxi: float
    trip: float
    reserve: float
    reserve_rule: str
    alternate: float
    alternate_rule: str
    fuel_on_board: float          #: at the ramp
    capacity: float | None
    capacity_source: str
    ramp_weight: float
    takeoff_weight: float
    landing_weight: float
    zero_fuel_weight: float
    mtow: float
    given: str                    #: "fuel_on_board" or "landing_weight"
    warnings: tuple[str, ...] = ()

    @classmethod
    def checked(cls, **values) -> "FuelPlan":
        """The fuel plan of ``values``, raising for fuel that cannot work and carrying a
        warning for each rule broken (see :meth:`check`)."""
        plan = cls(**values)
        return cls(**values, warnings=tuple(plan.check()))

    @property
    def required(self) -> float:
        """Taxi + trip + reserve + alternate, lb."""
        return self.taxi + self.trip + self.reserve + self.alternate

    @property
    def extra(self) -> float:
        """Fuel on board above the required fuel, lb (negative: short)."""
        return self.fuel_on_board - self.required

    @property
    def landing_fuel(self) -> float:
        return self.fuel_on_board - self.taxi - self.trip

    def check(self) -> list[str]:
        """Errors for fuel that cannot work; the warnings for rules broken, each by how much."""
        warnings = []
        if self.capacity is not None and self.fuel_on_board > self.capacity + 1e-9:
            raise FlightInputError(
                f"fuel_on_board: {self.fuel_on_board:.1f} lb is {self.fuel_on_board - self.capacity:.1f} lb "
                f"more than the tanks hold ({self.capacity:.1f} lb usable; {self.capacity_source})")
        if self.given == "fuel_on_board" and self.fuel_on_board < self.taxi + self.trip:
            raise FlightInputError(
                f"fuel_on_board: {self.fuel_on_board:.1f} lb is {self.taxi + self.trip - self.fuel_on_board:.1f} lb "
                f"short of taxi and trip fuel ({self.taxi:.1f} + {self.trip:.1f} lb)")
        if self.extra < -1e-9:
            warnings.append(
                f"FUEL SHORT: {self.fuel_on_board:.1f} lb on board is {-self.extra:.1f} lb less than the "
                f"{self.required:.1f} lb required (taxi + trip + reserve + alternate)")
        if self.takeoff_weight > self.mtow:
            warnings.append(
                f"ABOVE MTOW: takeoff weight {self.takeoff_weight:.1f} lb is {self.takeoff_weight - self.mtow:.1f} lb "
                f"above the maximum takeoff weight {self.mtow:.1f} lb")
        return warnings

    def as_dict(self) -> dict:
        return {
            "taxi_fuel_lb": self.taxi, "trip_fuel_lb": self.trip, "reserve_fuel_lb": self.reserve,
            "reserve_rule": self.reserve_rule, "alternate_fuel_lb": self.alternate,
            "alternate_rule": self.alternate_rule, "required_fuel_lb": self.required,
            "fuel_on_board_lb": self.fuel_on_board, "extra_fuel_lb": self.extra,
            "landing_fuel_lb": self.landing_fuel, "usable_capacity_lb": self.capacity,
            "ramp_weight_lb": self.ramp_weight, "takeoff_weight_lb": self.takeoff_weight,
            "landing_weight_lb": self.landing_weight, "zero_fuel_weight_lb": self.zero_fuel_weight,
            "mtow_lb": self.mtow, "warnings": list(self.warnings),
        }
