"""Exceptions, and the one place where the core's status codes become them."""

from __future__ import annotations

__all__ = ["FuelplanError", "FlightInputError", "AircraftError", "InfeasibleFlightError", "PlanCancelledError",
           "MissingExtraError", "LogbookError", "check_status"]


class FuelplanError(Exception):
    """Base class of every error fuelplan raises."""


class FlightInputError(FuelplanError, ValueError):
    """An input is invalid; the message names the field and the value."""


class AircraftError(FlightInputError):
    """An aircraft file or constant is missing, unknown or invalid."""


class InfeasibleFlightError(FuelplanError):
    """No path through the node matrix satisfies the constraints of Section 4.3."""


class PlanCancelledError(FuelplanError):
    """A long solve was stopped through its control array (Ctrl-C: flight.plan raises
    KeyboardInterrupt itself); the message says the stage it stopped in."""


class LogbookError(FlightInputError):
    """The flight log cannot be used, or a record is not in it; the message names ``db``,
    ``tail`` or ``flight_id``."""


class MissingExtraError(FuelplanError, ImportError):
    """An optional extra (``fuelplan[plot]``, ``fuelplan[dataframe]``) is not installed; the
    message names the extra to install."""


def _status_codes() -> dict[str, int]:
    """The core's status codes by name (fortran/status.f90), asked of the core: one source."""
    from . import _wrapped

    api = _wrapped.Fuelplan_Api
    codes = {}
    for code in range(int(api.status_last()) + 1):
        name = api.status_code_name(code)
        if isinstance(name, bytes):
            name = name.decode()
        codes[name.strip()] = code
    return codes


#: The core's status codes, FP_OK = 0, FP_ERR_SIZE, ... by name.
STATUS_CODES: dict[str, int] = _status_codes()
# FP_OK, FP_ERR_SIZE, ... FP_ERR_INFEASIBLE as module constants, as before, from the core.
globals().update(STATUS_CODES)
FP_OK = STATUS_CODES["FP_OK"]

# Which exception each code raises; a code not named here is a FlightInputError.
_RAISES = {"FP_ERR_AIRCRAFT": AircraftError, "FP_ERR_INFEASIBLE": InfeasibleFlightError,
           "FP_ERR_CANCELLED": PlanCancelledError}
_EXCEPTION = {code: _RAISES.get(name, FlightInputError) for name, code in STATUS_CODES.items()
              if code != FP_OK}


def check_status(status: int, message: str | bytes) -> None:
    """Raise the exception of a non-zero core status, with the core's message."""
    if status == FP_OK:
        return
    if isinstance(message, bytes):
        message = message.decode("ascii", "replace")
    raise _EXCEPTION.get(int(status), FuelplanError)(message.strip() or f"core status {status}")
