"""Exceptions raised by oilwhirl, typed by cause.

Every failure a user can meet has its own class, raised where it arises, so that
scripts catch exactly what they expect and the command line and the sweeps read the
cause from the class (``exc.status``, a :class:`~oilwhirl.results.status.Status`), never
from the message's text:

- :class:`InputError` — a wrong parameter, unit, key or option;
- :class:`ContactError` — the journal reaches the shell (statics or a trajectory);
- :class:`ConvergenceError` — an iteration did not converge; ``partial`` holds its last
  iterate and ``residual`` its residual. :class:`EquilibriumError` is the one of the
  static equilibrium;
- :class:`SimulationError` — an integration that an analysis needs whole stopped early:
  :class:`StepSizeError` (the step size collapsed), :class:`StepLimitError` (the steps
  ran out) and :class:`TrajectoryContactError` (the trajectory reached the shell, also a
  :class:`ContactError`);
- :class:`NotFoundError` — what was searched for does not exist in the range (a Hopf
  point, a crossing).
"""

from __future__ import annotations

from typing import Any

from oilwhirl.results.status import Status

__all__ = [
    "ContactError",
    "ConvergenceError",
    "EquilibriumError",
    "FilmModelRangeWarning",
    "InputError",
    "NotFoundError",
    "OilwhirlError",
    "SimulationError",
    "StepLimitError",
    "StepSizeError",
    "TrajectoryContactError",
    "status_of",
]


class OilwhirlError(Exception):
    """Base class of every error oilwhirl raises on purpose."""

    status: Status = Status.FAILED


class InputError(OilwhirlError, ValueError):
    """A parameter, unit, key or option is wrong; the message says what is expected."""

    status = Status.INPUT


class ContactError(OilwhirlError):
    """The journal reaches the shell (eccentricity ratio >= 1): the film model ends there."""

    status = Status.CONTACT

    def __init__(self, message: str, *, eccentricity_ratio: float | None = None) -> None:
        super().__init__(message)
        self.eccentricity_ratio = eccentricity_ratio


class ConvergenceError(OilwhirlError):
    """An iteration did not converge; ``partial`` is its last iterate, ``residual`` the
    residual it reached (in the iteration's own scaled measure), when known."""

    status = Status.NO_CONVERGENCE

    def __init__(self, message: str, *, partial: Any = None,
                 residual: float | None = None) -> None:
        super().__init__(message)
        self.partial = partial
        self.residual = residual


class EquilibriumError(ConvergenceError):
    """No static equilibrium was found; ``partial`` holds the last Newton iterate if any.

    ``status`` is :attr:`Status.CONTACT` when the film cannot carry the load inside the
    clearance, :attr:`Status.NO_CONVERGENCE` when Newton's method did not converge."""

    def __init__(self, message: str, *, partial: Any = None, residual: float | None = None,
                 status: Status = Status.NO_CONVERGENCE) -> None:
        super().__init__(message, partial=partial, residual=residual)
        self.status = status


class SimulationError(OilwhirlError):
    """A transient that an analysis needs whole stopped early; ``time`` is where."""

    def __init__(self, message: str, *, time: float | None = None) -> None:
        super().__init__(message)
        self.time = time


class StepSizeError(SimulationError):
    """The integrator's step size collapsed."""

    status = Status.STEP_SIZE_COLLAPSE


class StepLimitError(SimulationError):
    """The integrator ran out of steps."""

    status = Status.STEP_LIMIT


class TrajectoryContactError(SimulationError, ContactError):
    """A trajectory reached the shell (catchable as either parent)."""

    status = Status.CONTACT

    def __init__(self, message: str, *, time: float | None = None,
                 eccentricity_ratio: float | None = None) -> None:
        SimulationError.__init__(self, message, time=time)
        self.eccentricity_ratio = eccentricity_ratio


class NotFoundError(OilwhirlError):
    """What was searched for does not exist in the range searched."""

    status = Status.NOT_FOUND


class FilmModelRangeWarning(UserWarning):
    """A film model used outside the bearing proportions it was derived for (the short
    bearing for large L/D, the long bearing for small): the numbers are the model's, and
    the model is not the bearing's. ``model`` and ``slenderness`` (L/D) say which."""

    def __init__(self, message: str, model: str = "", slenderness: float = float("nan")
                 ) -> None:
        super().__init__(message)
        self.model = model
        self.slenderness = slenderness


def status_of(exc: BaseException) -> Status:
    """The status of a failure: its own for oilwhirl's errors; a singular Newton matrix
    (:class:`numpy.linalg.LinAlgError`) is a corrector that did not converge."""
    if isinstance(exc, OilwhirlError):
        return exc.status
    if type(exc).__name__ == "LinAlgError":
        return Status.NO_CONVERGENCE
    return Status.FAILED
