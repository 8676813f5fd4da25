"""Continuation in speed of the periodic unbalance response, with its bifurcations.

The response is a zero of ``F(x0, w) = x(2 pi / w; x0, w) - x0``, four equations in five
unknowns. Pseudo-arclength continuation (Keller) follows the curve of zeros through
folds: from a point and the unit tangent ``t`` (the null vector of ``[dF/dx0, dF/dw]``),
a predictor ``u + h t`` and a Newton corrector on ``F = 0`` with ``t . (u - u_pred) = 0``.
The Jacobian comes from the variational equations in one integration per iterate:
``dF/dx0 = Phi - I`` and ``dF/dw = s(T) + f(x(T)) dT/dw`` with ``s = dx/dw`` at fixed time
and ``dT/dw = -T/w`` (the period moves with the speed). Unknowns are scaled by the
clearance (``c omega_0`` for velocities, the start speed for the speed).

Along the branch the multipliers (eigenvalues of ``Phi``) are monitored. Where the count
outside the unit circle changes, the multiplier that crossed says what happened: through
-1 a period doubling, through +1 a fold, as a complex pair a Neimark-Sacker bifurcation.
The crossing is located to ``speed_tol`` by the secant method on ``|mu| - 1`` along the
arclength, each trial point corrected onto the branch.

References
----------
.. [1] H. B. Keller, "Numerical solution of bifurcation and nonlinear eigenvalue
   problems", in *Applications of Bifurcation Theory*, Academic Press 1977.
.. [2] R. Seydel, *Practical Bifurcation and Stability Analysis*, 3rd ed., Springer
   2010, Ch. 4 (continuation) and Ch. 7 (periodic solutions, multipliers).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace
from typing import Any

import numpy as np

from oilwhirl.analyses.floquet import floquet
from oilwhirl.analyses.periodic import ShootingProblem, periodic_model, periodic_start
from oilwhirl.errors import ConvergenceError, InputError, SimulationError
from oilwhirl.model.case import Case, Controller
from oilwhirl.model.options import DEFAULT_ATOL, DEFAULT_RTOL, MAX_POINTS_FORCED, SPEED_TOL
from oilwhirl.results.periodic import Bifurcation, Branch
from oilwhirl.solvers.arclength import correct, correct_at, locate_zero, tangent
from oilwhirl.solvers.continuation import Step, StepControl, follow
from oilwhirl.solvers.multipliers import by_modulus, crossing_kind, outside_unit_circle
from oilwhirl.solvers.variational import Variational, explicit_method
from oilwhirl.systems.protocol import RotorSystem, orbit_station

__all__ = ["Bifurcation", "Branch", "already_followed", "continue_periodic",
           "switch_at_period_doubling",
           "switch_at_period_doublings"]

_KINDS = {"period_doubling": "a multiplier through -1",
          "fold": "a multiplier through +1",
          "neimark_sacker": "a complex pair through the unit circle"}


def _forced(system: RotorSystem, case: Case | None, w_ref: float, rtol: float, atol: float,
            periods: int = 1) -> ShootingProblem:
    """The forced orbit's shooting problem, integrated by the system's explicit method
    (a branch's points are accuracy-bound, not stiff, up to its end near the shell)."""
    return ShootingProblem(system, w_ref, case=case, periods=periods,
                           method=explicit_method(system), rtol=rtol, atol=atol,
                           max_steps=200_000 * periods)


def continue_periodic(model: Case | RotorSystem, speed_min: float, speed_max: float, *,
                      direction: str = "up", control: Controller | None = None,
                      step: float = 0.02, max_step: float = 0.1, tol: float = 1e-9,
                      speed_tol: float = SPEED_TOL, max_points: int = MAX_POINTS_FORCED,
                      rtol: float = DEFAULT_RTOL * 1e-2, atol: float = DEFAULT_ATOL * 1e-2,
                      progress: Callable[[float, float], None] | None = None) -> Branch:
    """Follow the periodic unbalance response over ``[speed_min, speed_max]``, up from
    ``speed_min`` or down from ``speed_max``.

    Parameters
    ----------
    model : Case or RotorSystem
        The rotor (a case) or any system of the protocol, forced at the speed.
    speed_min, speed_max : float
        rad/s, as every analysis over a range of speeds spells it (:func:`run_up`,
        :func:`hopf_point`, ...); the branch starts at one end (by shooting from the
        linearised response) and stops where it passes the other (or turns back beyond
        its start). Given in the order of travel, highest first (``continue_periodic(case,
        720.0, 650.0)``, as scripts wrote it before ``direction``), it goes down.
    direction : {"up", "down"}
        From ``speed_min`` up, or from ``speed_max`` down (the command's ``--down``).
    control : Controller, optional
        Overrides the case's law.
    step, max_step : float
        First and largest arclength step, in the scaled unknowns (the speed is scaled by
        the starting speed, so 0.02 is about 2 % of it along a flat branch).
    tol : float
        Scaled shooting residual of every corrected point.
    speed_tol : float
        rad/s to which a bifurcation's speed is located.

    Returns
    -------
    Branch
        ``status`` "contact" or "no_convergence" when the branch could not go on (the
        points up to there are kept).
    """
    for name, value in (("speed_min", speed_min), ("speed_max", speed_max)):
        if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
            raise InputError(f"{name} must be a positive speed in rad/s, got {value!r}")
    if speed_min == speed_max:
        raise InputError("speed_min and speed_max must differ")
    if direction not in ("up", "down"):
        raise InputError(f"direction must be 'up' or 'down', got {direction!r}")
    if speed_min > speed_max:
        if direction == "down":
            raise InputError(f"direction 'down' goes from speed_max down to speed_min; "
                             f"got speed_min {speed_min:g} > speed_max {speed_max:g}")
        start, end = float(speed_min), float(speed_max)  # the order of travel
    else:
        start, end = ((float(speed_max), float(speed_min)) if direction == "down"
                      else (float(speed_min), float(speed_max)))
    if not (0 < step <= max_step):
        raise InputError("need 0 < step <= max_step")
    system, case = periodic_model(model, control)
    problem = _forced(system, case, start, rtol, atol)
    u, jac, v, res = _first_point(problem, system, case, start, tol)
    lo, hi = sorted((start, end))
    return _follow(problem, u, v, res, tangent(jac, None, 1.0 if end > start else -1.0), lo,
                   hi, step=step, max_step=max_step, tol=tol, speed_tol=speed_tol,
                   max_points=max_points, progress=progress)


def switch_at_period_doubling(branch: Branch, bifurcation: Bifurcation, *,
                              speed_min: float | None = None,
                              speed_max: float | None = None, step: float = 0.02,
                              max_step: float = 0.1, tol: float = 1e-9,
                              speed_tol: float = SPEED_TOL, max_points: int = MAX_POINTS_FORCED,
                              rtol: float = DEFAULT_RTOL * 1e-2,
                              atol: float = DEFAULT_ATOL * 1e-2,
                              progress: Callable[[float, float], None] | None = None
                              ) -> Branch:
    """Follow the period-2 orbit born at a period doubling of ``branch``.

    At the period doubling the monodromy matrix ``Phi`` of one forcing period has the
    multiplier -1 with eigenvector ``e``, so ``Phi^2`` has +1 there: the two-period map
    has a pitchfork, its old branch (the period-1 orbit) and a new one leaving along
    ``e``. The new branch starts from the bifurcation with the predictor along ``e``
    made orthogonal to the old branch's tangent (so that the corrector's hyperplane does
    not cut the old branch nearby) and is followed like any other, its multipliers
    those of two periods. It stops where it leaves ``[speed_min, speed_max]`` (default:
    the speed range of ``branch``) or where it rejoins ``branch`` at another of its
    period doublings (the two doublings are then the ends of one period-2 branch).
    """
    if bifurcation.kind != "period_doubling":
        raise InputError(f"branch switching needs a period doubling, not a "
                         f"{bifurcation.kind.replace('_', ' ')}")
    w_pd = bifurcation.speed
    system = branch.system
    if system is None:
        raise InputError("the branch does not say which system it was followed on")
    lo = float(branch.speeds.min()) if speed_min is None else float(speed_min)
    hi = float(branch.speeds.max()) if speed_max is None else float(speed_max)
    if not lo < w_pd < hi:
        raise InputError(f"the speed range {lo:g}-{hi:g} rad/s must contain the period "
                         f"doubling at {w_pd:.6g} rad/s")
    one = _forced(system, branch.case, w_pd, rtol, atol)
    u_pd = np.r_[bifurcation.initial_state / one.scale, 1.0]
    _r, jac1, v1 = one.evaluate(u_pd)
    old_tangent = tangent(jac1, None, 1.0)
    mu, vecs = np.linalg.eig(v1.phi)
    near = np.flatnonzero(np.abs(mu + 1.0) < 1e-2)
    if near.size > 1:
        raise ConvergenceError(
            f"{near.size} multipliers cross -1 together at {w_pd:.6g} rad/s (a degenerate "
            f"period doubling, as of a rotor whose film behaves isotropically): the period-2 "
            f"orbits form a family, not one branch to switch onto")
    k = int(np.argmin(np.abs(mu + 1.0)))
    e = np.r_[np.real(vecs[:, k]) / one.scale, 0.0]
    e -= (e @ old_tangent) * old_tangent
    e /= np.linalg.norm(e)
    two = _forced(system, branch.case, w_pd, rtol, atol, periods=2)
    h = step
    while True:
        try:
            u, jac, v, _n, res = correct(two.evaluate, u_pd + h * e, e, tol, 12)
            break
        except (ConvergenceError, SimulationError, np.linalg.LinAlgError) as exc:
            if h < 1e-4:
                raise ConvergenceError(f"no period-2 orbit found next to the period "
                                       f"doubling at {w_pd:.6g} rad/s: {exc}") from exc
            h *= 0.5
    along = tangent(jac, e, 1.0)
    others = tuple(b for b in branch.bifurcations
                   if b.kind == "period_doubling" and b is not bifurcation)
    return _follow(two, u, v, res, along, lo, hi, step=step, max_step=max_step, tol=tol,
                   speed_tol=speed_tol, max_points=max_points, progress=progress,
                   first=(bifurcation.initial_state, w_pd), ends=others)


def switch_at_period_doublings(branch: Branch, **options: Any) -> list[Branch]:
    """:func:`switch_at_period_doubling` at each period doubling of ``branch``, except one
    where an earlier period-2 branch already ended (the two doublings are the ends of one
    branch, followed once). Options as for that function."""
    out: list[Branch] = []
    for b in branch.bifurcations:
        if b.kind == "period_doubling" and not already_followed(
                out, b, options.get("speed_tol", SPEED_TOL)):
            out.append(switch_at_period_doubling(branch, b, **options))
    return out


def already_followed(switched: list[Branch], bifurcation: Bifurcation, speed_tol: float
                     ) -> bool:
    """Whether a period-2 branch of ``switched`` ended at ``bifurcation`` (to 10
    ``speed_tol``, the accuracy both were located to): a branch that leaves one period
    doubling and rejoins at the other is one branch, followed once."""
    return any(abs(s.speeds[-1] - bifurcation.speed) <= 10 * speed_tol for s in switched)


def _follow(problem: ShootingProblem, u: np.ndarray, v: Variational, res: float,
            along: np.ndarray, lo: float, hi: float, *, step: float, max_step: float,
            tol: float, speed_tol: float, max_points: int,
            progress: Callable[[float, float], None] | None,
            first: tuple[np.ndarray, float] | None = None,
            ends: tuple[Bifurcation, ...] = ()) -> Branch:
    """The predictor-corrector loop from the corrected point ``u`` along ``along`` until
    the branch leaves [lo, hi] (or, for a branch that starts at one end, turns back
    past it). ``first`` is a point recorded before ``u`` (the period doubling a switched
    branch starts from); the branch also ends when it reaches one of ``ends`` (another
    period doubling of the parent branch, where a period-2 branch rejoins it)."""
    targets = [np.r_[b.initial_state / problem.scale, b.speed / problem.w_ref] for b in ends]
    speeds: list[float] = []
    states: list[np.ndarray] = []
    mus: list[np.ndarray] = []
    residuals: list[float] = []
    bifurcations: list[Bifurcation] = []
    measures: list[dict[str, Any]] = []

    def record(u_: np.ndarray, v_: Variational, res_: float) -> np.ndarray:
        x, w = problem.state(u_)
        mu = by_modulus(np.linalg.eigvals(v_.phi))
        measures.append(problem.system.orbit_measures(v_.samples))
        speeds.append(w)
        states.append(x)
        mus.append(mu)
        residuals.append(res_)
        return mu

    if first is not None:
        x_first, w_first = first
        v_first = problem.integrate(w_first, x_first)
        record(np.r_[x_first / problem.scale, w_first / problem.w_ref], v_first, 0.0)
    mu_prev = record(u, v, res)
    w_start = speeds[0]
    total = hi - lo

    def on_step(taken: Step) -> str | None:
        nonlocal mu_prev
        mu_new = by_modulus(np.linalg.eigvals(taken.extra_new.phi))
        n_prev, n_new = outside_unit_circle(mu_prev), outside_unit_circle(mu_new)
        k = min(n_prev, n_new)
        crossed: list[Bifurcation] = []
        while k < max(n_prev, n_new):  # each multiplier that crossed in this step
            # (a trial point off a long step may fail: the driver shortens the step)
            found = _locate(problem, taken.u, taken.along, taken.h, mu_prev, mu_new, k, tol,
                            speed_tol)
            crossed.append(found)
            k += 2 if found.kind == "neimark_sacker" else 1
        w_from, w = problem.state(taken.u)[1], problem.state(taken.u_new)[1]
        if w >= hi or w <= lo:
            reached = hi if w >= hi else lo
            if reached != w_start:  # the last point lands on the range's end
                _land(problem, taken, reached, tol, crossed, record, bifurcations,
                      (n_prev, n_new), speed_tol)
                if progress is not None:
                    progress(total, total)
                return f"reached {reached:g} rad/s"
        bifurcations.extend(_counted(crossed, n_prev, n_new, w_from, speed_tol))
        mu_prev = record(taken.u_new, taken.extra_new, taken.residual)
        if progress is not None:
            progress(min(abs(w - w_start), total), total)
        if w >= hi or w <= lo:
            return f"the branch turned back past the start ({w:.6g} rad/s)"
        near = [k for k, t in enumerate(targets)
                if np.linalg.norm(taken.u_new - t) < 1.5 * taken.h]
        if near:
            end = ends[near[0]]
            record(targets[near[0]], problem.integrate(end.speed, end.initial_state), 0.0)
            return (f"rejoined the period-1 response at its period doubling at "
                    f"{end.speed:.6g} rad/s")
        return None

    ended = follow(problem.evaluate, u, along,
                   StepControl(step=step, max_step=max_step, min_step=1e-5, tol=tol),
                   on_step=on_step, points=lambda: len(speeds), max_points=max_points,
                   describe=lambda _u: f"{speeds[-1]:.6g} rad/s")
    status, message = ended.status, ended.message
    ecc = np.array([m.get("max_eccentricity_ratio", math.nan) for m in measures])
    amp = np.array([m.get("amplitude", math.nan) for m in measures])
    return Branch(case=problem.case, system=problem.system, speeds=np.array(speeds),
                  states=np.array(states),
                  multipliers=np.array(mus), stable=np.array([np.abs(m).max() < 1.0
                                                              for m in mus]),
                  residuals=np.array(residuals), max_eccentricity_ratios=ecc,
                  amplitudes=amp, bifurcations=tuple(bifurcations), status=status,
                  message=message, period_multiple=problem.periods,
                  station=orbit_station(problem.system))


def _land(problem: ShootingProblem, taken: Step, end: float, tol: float,
          crossed: list[Bifurcation], record: Callable[..., np.ndarray],
          bifurcations: list[Bifurcation], counts: tuple[int, int],
          speed_tol: float) -> None:
    """Record the step's point at the speed ``end`` of the range it crossed (corrected
    at that speed) and the step's crossings that lie before it; where that correction
    fails, the step's own last point past the end."""
    w_from = problem.state(taken.u)[1]
    inside = [b for b in crossed if min(w_from, end) <= b.speed <= max(w_from, end)]
    try:
        u, _jac, v, _n, res = correct_at(problem.evaluate, taken.u, taken.u_new,
                                         problem.n, end / problem.w_ref, tol)
    except (ConvergenceError, SimulationError, np.linalg.LinAlgError):
        u, v, res, inside = taken.u_new, taken.extra_new, taken.residual, crossed
    if len(inside) == len(crossed):
        bifurcations.extend(_counted(crossed, *counts, w_from, speed_tol))
    else:  # the crossings past the end are not on this branch's range
        n_end = outside_unit_circle(by_modulus(np.linalg.eigvals(v.phi)))
        bifurcations.extend(_counted(inside, counts[0], n_end, w_from, speed_tol))
    record(u, v, res)


def _first_point(problem: ShootingProblem, system: RotorSystem, case: Case | None, speed: float,
                 tol: float) -> tuple[np.ndarray, np.ndarray, Variational, float]:
    """The branch's first point: Newton at fixed speed (the tangent's speed row held)
    from the linearised response, or, where that start is not good enough (a heavily
    loaded rotor whose linear response leaves the clearance), from the orbit that
    :func:`~oilwhirl.analyses.floquet.floquet` finds with its damped and multiple
    shooting."""
    fixed = np.zeros(problem.n + 1)
    fixed[problem.n] = 1.0
    x0 = periodic_start(system, case, speed, 0.0)
    try:
        u, jac, v, _n, res = correct(problem.evaluate, np.r_[x0 / problem.scale, 1.0],
                                     fixed, tol, 30)
    except (ConvergenceError, SimulationError, np.linalg.LinAlgError):
        orbit = floquet(case if case is not None else system, speed, rtol=problem.rtol,
                        atol=problem.atol, tol=tol)
        u, jac, v, _n, res = correct(problem.evaluate,
                                     np.r_[orbit.initial_state / problem.scale, 1.0],
                                     fixed, tol, 30)
    return u, jac, v, res


def _counted(crossed: list[Bifurcation], n_prev: int, n_new: int, w_from: float,
             speed_tol: float) -> list[Bifurcation]:
    """The crossings of one step in the order the branch meets them, each with the
    number of multipliers outside the unit circle on either side; crossings of the same
    kind at one speed (within 10 speed_tol: a pair crossing together) merged into one."""
    out: list[Bifurcation] = []
    n = n_prev
    for b in sorted(crossed, key=lambda b: abs(b.speed - w_from)):
        width = 2 if b.kind == "neimark_sacker" else 1
        after = n + width if n_new > n_prev else n - width
        if out and out[-1].kind == b.kind and abs(out[-1].speed - b.speed) <= 10 * speed_tol:
            last = out.pop()
            out.append(replace(last, multiplicity=last.multiplicity + 1, unstable_after=after,
                               gains_stability=after < last.unstable_before))
        else:
            out.append(replace(b, unstable_before=n, unstable_after=after,
                               gains_stability=after < n))
        n = after
    return out


def _locate(problem: ShootingProblem, u: np.ndarray, along: np.ndarray, h: float,
            mu_a: np.ndarray, mu_b: np.ndarray, k: int, tol: float, speed_tol: float
            ) -> Bifurcation:
    """Where ``|mu_k| = 1`` between ``u`` and ``u + h along``. With the multipliers sorted
    by modulus and n of them outside the unit circle on the stable side, the ones that
    cross are numbers k = n, n + 1, ... (0-based): the k-th modulus is continuous along
    the branch, whatever the others do."""
    def g(_u: np.ndarray, _jac: np.ndarray, v: Variational) -> float:
        return float(abs(by_modulus(np.linalg.eigvals(v.phi))[k]) - 1.0)

    u_best, _jac, v = locate_zero(problem.evaluate, u, along, h, g, abs(mu_a[k]) - 1.0,
                                  abs(mu_b[k]) - 1.0, tol, speed_tol / problem.w_ref)
    mu_best = complex(by_modulus(np.linalg.eigvals(v.phi))[k])
    x, w = problem.state(u_best)
    return Bifurcation(kind=crossing_kind(mu_best), speed=w, multiplier=mu_best, initial_state=x,
                       gains_stability=outside_unit_circle(mu_b) < outside_unit_circle(mu_a))
