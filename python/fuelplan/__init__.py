"""fuelplan: the fuel-efficient flight planning aid of NASA CR-3533 (Collins, Haines and
Wales, MITRE, 1982), with its dynamic program and fuel model in a compiled Fortran core."""

from .aircraft import Aircraft, available_aircraft, load_aircraft
from .errors import AircraftError, FlightInputError, FuelplanError, InfeasibleFlightError
from .flight import Flight, Plan, Update, UpdatedPath, Waypoint, Weather, plan
from .flightfile import load_flight, parse_flight
from .fuel import (density_from_temperature, idle_fuel_flow, isa_density, max_fuel_flow,
                   pressure_altitude, segment_burn)
from .winds import Bulletin, Station, StationForecast, WindLevel, load_fb, read_fb, stations

__version__ = "0.1.0"

__all__ = [
    "Flight", "Plan", "Update", "UpdatedPath", "Waypoint", "Weather", "plan",
    "load_flight", "parse_flight",
    "Aircraft", "available_aircraft", "load_aircraft",
    "AircraftError", "FlightInputError", "FuelplanError", "InfeasibleFlightError",
    "density_from_temperature", "idle_fuel_flow", "isa_density", "max_fuel_flow",
    "pressure_altitude", "segment_burn",
    "read_fb", "load_fb", "stations", "Bulletin", "Station", "StationForecast", "WindLevel",
]
