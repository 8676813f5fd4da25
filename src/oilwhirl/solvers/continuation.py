"""One continuation driver: predictor, corrector, step control and the retry on failure,
for every branch and curve oilwhirl follows.

A problem hands :func:`follow` its ``evaluate(u) -> (F, dF/du, extra)`` (see
:mod:`oilwhirl.solvers.arclength`), a corrected first point with its tangent, a
:class:`StepControl` and a callback ``on_step(step)`` that looks at each corrected point
before it is accepted: it detects and locates bifurcations, records the point, and says
whether the branch ends there. The driver owns the loop that the forced branch, the whirl
cycle and the boundary curves used to write each for themselves: the predictor
``u + h t``, Keller's corrector, the step growing after easy corrections and shrinking
after hard ones, and the step halved and retried when a correction (or what the callback
does with its point) fails, until the step is too short and the branch ends with the
failure's status. (The shape follows BifurcationKit's ``continuation(problem, algorithm,
options)``.)
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from oilwhirl.errors import ConvergenceError, SimulationError, status_of
from oilwhirl.interrupt import InterruptFlag, deferred_interrupt
from oilwhirl.results.status import Status
from oilwhirl.solvers.arclength import Evaluate, correct, tangent

__all__ = ["FAILURES", "Continued", "Step", "StepControl", "follow"]

FAILURES = (ConvergenceError, SimulationError, np.linalg.LinAlgError)
"""What a correction may raise that shortens the step instead of ending the branch."""


@dataclass(frozen=True)
class StepControl:
    """How the arclength step changes (in the problem's scaled unknowns).

    After a correction that took at most ``easy`` Newton iterations the step grows by
    ``grow`` (up to ``max_step``); after more than ``hard`` it shrinks by ``shrink``; a
    failed correction halves it (``retry``) and tries again while it is longer than
    ``min_step``. ``max_iterations`` bounds each correction, ``tol`` its scaled residual.
    """

    step: float
    max_step: float
    min_step: float
    tol: float
    max_iterations: int = 8
    easy: int = 3
    hard: int = 5
    grow: float = 1.5
    shrink: float = 0.7
    retry: float = 0.5

    def next(self, h: float, iterations: int) -> float:
        """The step after a correction of ``iterations`` Newton iterations."""
        if iterations <= self.easy:
            return min(self.max_step, h * self.grow)
        return h * self.shrink if iterations > self.hard else h


@dataclass
class Step:
    """One corrected point, before the callback accepts it."""

    u: np.ndarray
    """The last accepted point."""
    along: np.ndarray
    """Its unit tangent."""
    h: float
    """The step taken from it."""
    u_new: np.ndarray
    jac_new: np.ndarray
    extra_new: Any
    along_new: np.ndarray
    """The new point's tangent, oriented along ``along``."""
    iterations: int
    residual: float


@dataclass(frozen=True)
class Continued:
    """How a branch ended: its last point and tangent, the status and why."""

    u: np.ndarray
    along: np.ndarray
    status: Status
    message: str


def _retraces(history: list[tuple[np.ndarray, np.ndarray]], u_new: np.ndarray,
              along_new: np.ndarray, h: float) -> bool:
    """Whether the corrected point goes back over ground already covered: it lies within
    half a step of an accepted point other than the last two, heading the other way.
    That is a predictor that stepped over a fold and a corrector that landed on the
    branch behind it, after which a branch runs along its own stable part again and
    again; a closed loop comes back heading the same way and is not refused."""
    if len(history) < 3:
        return False
    us = np.array([p for p, _ in history[:-2]])
    alongs = np.array([t for _, t in history[:-2]])
    near = np.linalg.norm(us - u_new, axis=1) < 0.5 * h
    return bool(np.any(near & (alongs @ along_new < 0)))


def follow(evaluate: Evaluate, u: np.ndarray, along: np.ndarray, control: StepControl, *,
           on_step: Callable[[Step], str | None], points: Callable[[], int],
           max_points: int, describe: Callable[[np.ndarray], str],
           noun: str = "branch",
           measure: Callable[[np.ndarray, Any], Any] | None = None,
           limit: Callable[[np.ndarray, np.ndarray, float], float] | None = None
           ) -> Continued:
    """Follow the branch from the corrected point ``u`` along ``along``.

    ``on_step(step)`` handles each corrected point: it may raise one of
    :data:`FAILURES` (a bifurcation it could not locate inside a long step), which
    shortens the step like a failed correction; it returns ``None`` to go on or the
    message with which the branch ends (normally). ``points()`` is the number of points
    recorded so far, ``max_points`` the limit (then the status is ``point_limit``),
    ``describe(u)`` where the branch (or curve: ``noun``) stops, for its message.
    ``measure(u, extra)``, if given, runs inside the retry (an orbit's sizes, which can
    fail too) and its value is handed on as ``step.extra_new = (extra, value)``.
    ``limit(u, along, h)`` may shorten the step before the prediction (to land on the
    edge of a plane). Ctrl-C ends the branch at its last accepted point, with status
    ``interrupted`` (:mod:`oilwhirl.interrupt`).
    """
    with deferred_interrupt() as sigint:
        return _follow(evaluate, u, along, control, on_step, points, max_points, describe,
                       noun, measure, limit, sigint)


def _follow(evaluate: Evaluate, u: np.ndarray, along: np.ndarray, control: StepControl,
            on_step: Callable[[Step], str | None], points: Callable[[], int],
            max_points: int, describe: Callable[[np.ndarray], str], noun: str,
            measure: Callable[[np.ndarray, Any], Any] | None,
            limit: Callable[[np.ndarray, np.ndarray, float], float] | None,
            sigint: InterruptFlag) -> Continued:
    h = control.step
    history = [(u, along)]  # the accepted points and their tangents
    while points() < max_points:
        if sigint.requested:
            return Continued(u, along, Status.INTERRUPTED,
                             f"interrupted at {describe(u)}; the {noun} up to there is kept")
        if limit is not None:
            h = limit(u, along, h)
        try:
            u_new, jac_new, extra, iterations, res = correct(
                evaluate, u + h * along, along, control.tol, control.max_iterations)
            along_new = tangent(jac_new, along, 1.0)
            if _retraces(history, u_new, along_new, h):
                raise ConvergenceError(f"the {noun} turns back along itself at "
                                       f"{describe(u_new)} (a step over a fold)")
            if measure is not None:
                extra = (extra, measure(u_new, extra))
            step = Step(u, along, h, u_new, jac_new, extra, along_new, iterations, res)
            done = on_step(step)
        except FAILURES as exc:
            if h > control.min_step:
                h *= control.retry
                continue
            return Continued(u, along, status_of(exc),
                             f"the {noun} stops at {describe(u)}: {exc}")
        u, along = step.u_new, step.along_new
        history.append((u, along))
        if done is not None:
            return Continued(u, along, Status.OK, done)
        h = control.next(h, iterations)
    return Continued(u, along, Status.POINT_LIMIT,
                     f"stopped after {max_points} points at {describe(u)}")
