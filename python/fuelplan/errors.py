"""Exceptions, and the one place where the core's status codes become them."""

from __future__ import annotations

__all__ = ["FuelplanError", "FlightInputError", "AircraftError", "InfeasibleFlightError",
           "MissingExtraError", "LogbookError", "check_status"]


class FuelplanError(Exception):
    """Base class of every error fuelplan raises."""


class FlightInputError(FuelplanError, ValueError):
    """An input is invalid; the message names the field and the value."""


class AircraftError(FlightInputError):
    """An aircraft file or constant is missing, unknown or invalid."""


class InfeasibleFlightError(FuelplanError):
    """No path through the node matrix satisfies the constraints of Section 4.3."""


class LogbookError(FlightInputError):
    """The flight log cannot be used, or a record is not in it; the message names ``db``,
    ``tail`` or ``flight_id``."""


class MissingExtraError(FuelplanError, ImportError):
    """An optional extra (``fuelplan[plot]``, ``fuelplan[dataframe]``) is not installed; the
    message names the extra to install."""


# The codes of fortran/status.f90.
FP_OK = 0
FP_ERR_SIZE = 1
FP_ERR_VALUE = 2
FP_ERR_ORDER = 3
FP_ERR_COUNT = 4
FP_ERR_AIRCRAFT = 5
FP_ERR_WEATHER = 6
FP_ERR_INFEASIBLE = 7

_EXCEPTION = {
    FP_ERR_SIZE: FlightInputError,
    FP_ERR_VALUE: FlightInputError,
    FP_ERR_ORDER: FlightInputError,
    FP_ERR_COUNT: FlightInputError,
    FP_ERR_AIRCRAFT: AircraftError,
    FP_ERR_WEATHER: FlightInputError,
    FP_ERR_INFEASIBLE: InfeasibleFlightError,
}


def check_status(status: int, message: str | bytes) -> None:
    """Raise the exception of a non-zero core status, with the core's message."""
    if status == FP_OK:
        return
    if isinstance(message, bytes):
        message = message.decode("ascii", "replace")
    raise _EXCEPTION.get(int(status), FuelplanError)(message.strip() or f"core status {status}")
