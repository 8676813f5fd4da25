"""The one continuation driver on curves known in closed form: it passes folds, closes
loops, never runs back over its own track, and stops where it is told (issue 17,
item 2)."""

from __future__ import annotations

import numpy as np

from oilwhirl.results.status import Status
from oilwhirl.solvers.arclength import tangent
from oilwhirl.solvers.continuation import StepControl, _retraces, follow


def _parabola(u: np.ndarray) -> tuple[np.ndarray, np.ndarray, None]:
    """lambda = x^2: one fold, at the origin."""
    x, lam = u
    return np.array([lam - x * x]), np.array([[-2 * x, 1.0]]), None


def _circle(u: np.ndarray) -> tuple[np.ndarray, np.ndarray, None]:
    """x^2 + lambda^2 = 1: a closed loop with two folds."""
    x, lam = u
    return np.array([x * x + lam * lam - 1.0]), np.array([[2 * x, 2 * lam]]), None


def _follow(evaluate, u0, direction, step, stop, max_points=200):  # type: ignore[no-untyped-def]
    track = [u0]

    def on_step(s):  # type: ignore[no-untyped-def]
        track.append(s.u_new)
        return stop(s.u_new, len(track))

    ended = follow(evaluate, u0, tangent(evaluate(u0)[1], None, direction),
                   StepControl(step=step, max_step=step, min_step=step / 64, tol=1e-12,
                               grow=1.0),
                   on_step=on_step, points=lambda: len(track), max_points=max_points,
                   describe=lambda u: f"({u[0]:.3g}, {u[1]:.3g})")
    return ended, np.array(track)


def test_a_fold_is_passed_once_in_order() -> None:
    """Along lambda = x^2 from x = -2 the branch goes through the fold at the origin
    and up the other arm: x grows at every point, whatever the step."""
    for step in (0.1, 0.5, 2.5, 6.0):
        ended, track = _follow(_parabola, np.array([-2.0, 4.0]), -1.0, step,
                               lambda u, n: "past" if u[0] > 0 and u[1] > 4 else None)
        assert ended.status == Status.OK
        assert np.all(np.diff(track[:, 0]) > 0), step
        np.testing.assert_allclose(track[:, 1], track[:, 0] ** 2, atol=1e-11)


def test_a_closed_loop_is_not_a_retrace() -> None:
    """Round the unit circle twice: coming back to the start heading the same way is a
    closed loop, which the retrace test must let through."""
    ended, track = _follow(_circle, np.array([1.0, 0.0]), 1.0, 0.3,
                           lambda u, n: None, max_points=50)
    assert ended.status == Status.POINT_LIMIT
    angle = np.unwrap(np.arctan2(track[:, 1], track[:, 0]))
    assert angle[-1] > 4 * np.pi  # more than two turns, all one way
    assert np.all(np.diff(angle) > 0)


def test_retrace_is_going_back_over_the_track() -> None:
    """A point half a step from an earlier one (not the last two) heading the other way
    is a retrace; the same point heading the same way (a loop) is not."""
    east, west = np.array([1.0, 0.0]), np.array([-1.0, 0.0])
    history = [(np.array([x, 0.0]), east) for x in (0.0, 0.1, 0.2, 0.3, 0.4)]
    assert _retraces(history, np.array([0.11, 0.0]), west, 0.1)
    assert not _retraces(history, np.array([0.11, 0.0]), east, 0.1)
    assert not _retraces(history, np.array([0.5, 0.0]), west, 0.1)  # nothing near
    assert not _retraces(history[:2], np.array([0.0, 0.0]), west, 0.1)  # too short
