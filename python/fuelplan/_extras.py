"""The optional extras of pyproject.toml (``plot``: matplotlib, ``dataframe``: pandas), and
the one message a missing one gives: which extra to install."""

from __future__ import annotations

import importlib

from .errors import MissingExtraError

__all__ = ["require"]


def require(module: str, extra: str, feature: str):
    """Import ``module`` for ``feature``; when it is missing, raise
    :class:`~fuelplan.errors.MissingExtraError` naming the extra that installs it."""
    try:
        return importlib.import_module(module)
    except ImportError:
        raise MissingExtraError(
            f"{feature} needs {module.split('.')[0]}, which is not installed: "
            f"pip install fuelplan[{extra}]") from None
