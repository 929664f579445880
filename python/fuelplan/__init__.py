"""fuelplan: the fuel-efficient flight planning aid of NASA CR-3533 (Collins, Haines and
Wales, MITRE, 1982), with its dynamic program and fuel model in a compiled Fortran core."""

from importlib import metadata as _metadata

from .aircraft import Aircraft, available_aircraft, load_aircraft
from .errors import (AircraftError, FlightInputError, FuelplanError, InfeasibleFlightError,
                     MissingExtraError, PlanCancelledError)
from .flight import Flight, Plan, Progress, Update, UpdatedPath, Waypoint, Weather, plan
from .flightfile import FlightFile, load_flight, load_flight_file, parse_flight, parse_flight_file
from .batch import plan_many
from .fuel import (density_from_temperature, idle_fuel_flow, isa_density, max_fuel_flow,
                   pressure_altitude, segment_burn)
from .route import Route, RoutePoint, load_route, parse_route
from .routeplan import RoutePlan, plan_route
from .winds import Bulletin, Station, StationForecast, WindLevel, load_fb, read_fb, stations

try:  # the one source of the version is meson.build (pyproject.toml: dynamic = ["version"])
    __version__ = _metadata.version("fuelplan")
except _metadata.PackageNotFoundError:  # pragma: no cover (a source tree not installed)
    __version__ = "unknown"

__all__ = [
    "Route", "RoutePoint", "RoutePlan", "load_route", "parse_route", "plan_route",
    "Flight", "Plan", "Progress", "Update", "UpdatedPath", "Waypoint", "Weather", "plan",
    "FlightFile", "load_flight", "load_flight_file", "parse_flight", "parse_flight_file", "plan_many",
    "Aircraft", "available_aircraft", "load_aircraft",
    "AircraftError", "FlightInputError", "FuelplanError", "InfeasibleFlightError",
    "MissingExtraError", "PlanCancelledError", "density_from_temperature", "idle_fuel_flow", "isa_density", "max_fuel_flow",
    "pressure_altitude", "segment_burn",
    "read_fb", "load_fb", "stations", "Bulletin", "Station", "StationForecast", "WindLevel",
]
