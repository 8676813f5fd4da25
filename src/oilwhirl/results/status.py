"""How a computation ended: one status type for every result and every failure.

A :class:`Status` is a string enum, so that ``result.status == "contact"`` and JSON
(``"status": "contact"``) keep working, and each value carries the human sentence that
says what it means (:attr:`Status.meaning`). The exceptions of :mod:`oilwhirl.errors`
carry the status of the failure they report, so a caller reads ``exc.status`` instead
of matching the message's text.
"""

from __future__ import annotations

import enum

__all__ = ["Status"]


class Status(enum.StrEnum):
    """Why a computation ended."""

    OK = "ok"
    CONTACT = "contact"
    NO_CONVERGENCE = "no_convergence"
    STEP_SIZE_COLLAPSE = "step_size_collapse"
    STEP_LIMIT = "step_limit"
    POINT_LIMIT = "point_limit"
    NOT_FOUND = "not_found"
    INTERRUPTED = "interrupted"
    INCOMPLETE = "incomplete"
    INPUT = "input"
    FAILED = "failed"

    @property
    def meaning(self) -> str:
        """One sentence for people."""
        return _MEANINGS[self]

    @property
    def complete(self) -> bool:
        """Whether a computation that ended so did all it was asked."""
        return self is Status.OK


_MEANINGS = {
    Status.OK: "finished",
    Status.CONTACT: "the journal reached the shell, where the film model ends",
    Status.NO_CONVERGENCE: "an iteration (Newton, a corrector) did not converge",
    Status.STEP_SIZE_COLLAPSE: "the integrator's step size collapsed",
    Status.STEP_LIMIT: "the integrator ran out of steps",
    Status.POINT_LIMIT: "a continuation stopped at its limit of points",
    Status.NOT_FOUND: "what was looked for does not exist in the range searched",
    Status.INTERRUPTED: "interrupted (Ctrl-C); what was finished is kept",
    Status.INCOMPLETE: "part of what was asked could not be computed; the rest is kept",
    Status.INPUT: "an input was wrong",
    Status.FAILED: "failed",
}
