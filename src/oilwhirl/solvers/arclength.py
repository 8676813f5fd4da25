"""Pseudo-arclength continuation: the pieces every branch of oilwhirl is followed with.

A branch is a curve of zeros of ``F(u) = 0``, ``n`` equations in ``n + 1`` scaled
unknowns whose last is the continuation parameter (the speed, or a second parameter for a
boundary curve). From a point and its unit tangent ``t`` (the null vector of ``dF/du``)
a predictor ``u + h t`` is corrected by Newton's method on ``F = 0`` with
``t . (u - u_pred) = 0`` (Keller), which passes folds where the parameter turns back.
A problem is any callable ``evaluate(u) -> (F, dF/du, extra)``; ``extra`` is whatever the
problem computed on the way (the variational solution, the multipliers) and is handed
back with the point.

References
----------
.. [1] H. B. Keller, "Numerical solution of bifurcation and nonlinear eigenvalue
   problems", in *Applications of Bifurcation Theory*, Academic Press 1977.
.. [2] E. L. Allgower, K. Georg, *Introduction to Numerical Continuation Methods*, SIAM
   2003, Ch. 2 (predictor-corrector methods).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from oilwhirl.errors import ConvergenceError

__all__ = ["Evaluate", "correct", "locate_zero", "tangent"]

Evaluate = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray, Any]]


def tangent(jac: np.ndarray, previous: np.ndarray | None, direction: float) -> np.ndarray:
    """The unit null vector of ``jac`` (n x n+1), oriented along ``previous`` or, for the
    first point, so that the parameter (last unknown) moves in ``direction``."""
    _u, _s, vt = np.linalg.svd(jac)
    t = vt[-1]
    if previous is not None:
        return t if t @ previous >= 0 else -t
    return t if t[-1] * direction >= 0 else -t


def correct(evaluate: Evaluate, predicted: np.ndarray, along: np.ndarray, tol: float,
            max_iterations: int) -> tuple[np.ndarray, np.ndarray, Any, int, float]:
    """Newton on ``F(u) = 0``, ``along . (u - predicted) = 0``.

    Returns (u, dF/du, extra, iterations, max |F|). Raises ConvergenceError when the
    residual is not below ``tol`` after ``max_iterations``.
    """
    u = predicted.copy()
    res = float("inf")
    for iteration in range(1, max_iterations + 1):
        r, jac, extra = evaluate(u)
        res = float(np.abs(r).max())
        if res < tol:
            return u, jac, extra, iteration, res
        system = np.vstack([jac, along])
        rhs = -np.r_[r, along @ (u - predicted)]
        u = u + np.linalg.solve(system, rhs)
    raise ConvergenceError(f"the corrector did not converge in {max_iterations} iterations "
                           f"(scaled residual {res:.3g})", partial=u, residual=res)


def correct_at(evaluate: Evaluate, u0: np.ndarray, u1: np.ndarray, row: int, value: float,
               tol: float, max_iterations: int = 30
               ) -> tuple[np.ndarray, np.ndarray, Any, int, float]:
    """The branch's point where unknown ``row`` equals ``value``, between the points
    ``u0`` and ``u1`` that bracket it: Newton from their linear interpolation with that
    unknown held (where a branch leaves its range, its last point lands on the range's
    end instead of past it). Returns what :func:`correct` does."""
    s = (value - u0[row]) / (u1[row] - u0[row])
    guess = u0 + s * (u1 - u0)
    guess[row] = value
    hold = np.zeros(guess.size)
    hold[row] = 1.0
    return correct(evaluate, guess, hold, tol, max_iterations)


def locate_zero(evaluate: Evaluate, u: np.ndarray, along: np.ndarray, h: float,
                g: Callable[[np.ndarray, np.ndarray, Any], float], g0: float, g1: float,
                tol: float, parameter_tol: float, g_tol: float = 1e-10
                ) -> tuple[np.ndarray, np.ndarray, Any]:
    """A zero of the test function ``g(u, dF/du, extra)`` between ``u`` (value ``g0``) and
    the next point ``u + h along`` (``g1``), by regula falsi (Illinois) on the arclength,
    every trial point corrected onto the branch.

    Stops when the bracket is narrower than ``parameter_tol`` in the last unknown or
    ``|g| < g_tol``. Returns the corrected point of smallest ``|g|``, its Jacobian and
    extra.
    """
    s0, s1 = 0.0, h
    best: tuple[np.ndarray, np.ndarray, Any] | None = None
    best_value = float("inf")
    side = 0
    for _ in range(60):
        s = s1 - g1 * (s1 - s0) / (g1 - g0) if g1 != g0 else 0.5 * (s0 + s1)
        if not min(s0, s1) < s < max(s0, s1):
            s = 0.5 * (s0 + s1)
        u_s, jac_s, extra_s, _it, _res = correct(evaluate, u + s * along, along, tol, 12)
        value = g(u_s, jac_s, extra_s)
        if abs(value) < best_value:
            best, best_value = (u_s, jac_s, extra_s), abs(value)
        if (value < 0) == (g0 < 0):
            s0, g0 = s, value
            if side == -1:
                g1 *= 0.5
            side = -1
        else:
            s1, g1 = s, value
            if side == 1:
                g0 *= 0.5
            side = 1
        if abs(value) < g_tol:
            break
        if abs(s1 - s0) * abs(along[-1]) < parameter_tol:
            # The bracket is narrow enough: its secant point is the best estimate.
            s = s1 - g1 * (s1 - s0) / (g1 - g0) if g1 != g0 else 0.5 * (s0 + s1)
            u_s, jac_s, extra_s, _it, _res = correct(evaluate, u + s * along, along, tol, 12)
            if abs(g(u_s, jac_s, extra_s)) < best_value:
                best = (u_s, jac_s, extra_s)
            break
    assert best is not None
    return best
