"""Exceptions raised by oilwhirl.

Every failure a user can meet has its own class, so that scripts can catch exactly what
they expect and the command line can turn it into a one-line message.
"""

from __future__ import annotations

from typing import Any

__all__ = [
    "ContactError",
    "EquilibriumError",
    "InputError",
    "OilwhirlError",
    "SimulationError",
]


class OilwhirlError(Exception):
    """Base class of every error oilwhirl raises on purpose."""


class InputError(OilwhirlError, ValueError):
    """A parameter, unit, key or option is wrong; the message says what is expected."""


class ContactError(OilwhirlError):
    """The journal reaches the shell (eccentricity ratio >= 1): the film model ends there."""

    def __init__(self, message: str, *, eccentricity_ratio: float | None = None) -> None:
        super().__init__(message)
        self.eccentricity_ratio = eccentricity_ratio


class EquilibriumError(OilwhirlError):
    """No static equilibrium was found; ``partial`` holds the last Newton iterate if any."""

    def __init__(self, message: str, *, partial: Any = None) -> None:
        super().__init__(message)
        self.partial = partial


class SimulationError(OilwhirlError):
    """A transient that an analysis needs whole stopped early (contact, step limit)."""
