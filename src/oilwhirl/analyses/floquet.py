"""The periodic unbalance response and its Floquet multipliers, by single shooting.

The unbalance forces the rotor with period ``T = 2 pi / omega``. A periodic response is a
fixed point of the period map ``x0 -> x(T; x0)``; Newton's method on
``x(T; x0) - x0 = 0`` uses the monodromy matrix ``Phi(T) = dx(T)/dx0`` of the
variational equations (:mod:`oilwhirl.solvers.variational`) as its Jacobian (``Phi - I``), and
the eigenvalues of ``Phi`` at the solution are the Floquet multipliers: the response is
stable while all lie inside the unit circle. A multiplier leaving through -1 is a period
doubling (the half-frequency response of the paper's Figs. 9-10).

Newton starts from the steady harmonic response of the linearised rotor (eqs. 16-21)
about the equilibrium. Every result reports its own accuracy: the shooting residual
and Liouville's check of the monodromy matrix.

References
----------
.. [1] R. Seydel, *Practical Bifurcation and Stability Analysis*, 3rd ed., Springer 2010,
   Ch. 7 (periodic solutions, shooting, monodromy matrix).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from oilwhirl.analyses.periodic import ShootingProblem, periodic_model, periodic_start
from oilwhirl.errors import (
    ConvergenceError,
    InputError,
    SimulationError,
    StepSizeError,
    TrajectoryContactError,
)
from oilwhirl.interrupt import check_interrupt
from oilwhirl.model.case import Case, Controller
from oilwhirl.model.options import DEFAULT_ATOL, DEFAULT_RTOL
from oilwhirl.results.periodic import FloquetResult
from oilwhirl.solvers.multipliers import by_modulus
from oilwhirl.solvers.variational import Variational
from oilwhirl.systems.protocol import RotorSystem, orbit_station

__all__ = ["FloquetResult", "floquet"]


_LOOSE_UNTIL = 0.1
"""Scaled shooting residual below which the Newton iterates are integrated at the full
tolerances."""


_SAMPLES = 256
"""Samples of the converged orbit, from the shooting's own dense output."""

_SAMPLE_AFTER = 1e-4
"""Scaled residual after which the next iterate's integration samples the orbit."""


def floquet(model: Case | RotorSystem, speed: float, *, control: Controller | None = None,
            initial: np.ndarray | None = None, method: str = "auto",
            rtol: float = DEFAULT_RTOL * 1e-2, atol: float = DEFAULT_ATOL * 1e-2,
            tol: float = 1e-9, max_iterations: int = 30, segments: int = 1
            ) -> FloquetResult:
    """Find the periodic unbalance response at ``speed`` and its Floquet multipliers.

    Parameters
    ----------
    model, speed
        The rotor (a :class:`~oilwhirl.model.case.Case`, or any system of the protocol
        :class:`~oilwhirl.systems.protocol.RotorSystem`) and the forcing frequency omega
        (rad/s); ``control`` overrides a case's law.
    initial : array_like, shape (n,), optional
        A state near the orbit at t = 0 (default: the linearised steady response of a
        case, or the system's ``periodic_start``).
    method : {"auto", "dp5", "dop853", "rodas4"}
        Integrator of the variational equations. "auto" takes the system's explicit
        method (:func:`~oilwhirl.solvers.variational.explicit_method`: dp5 on rigid and
        Jeffcott rotors, 5-8 times faster than rodas4 on the paper's forced responses at
        e/c about 0.1, the same multipliers to 6 digits; DOP853 on beam rotors, 1.4-2.1
        times faster than dp5 there), and switches to rodas4 when it runs out of steps on
        a stiff orbit near the shell.
    rtol, atol
        Their tolerances (tighter than a transient's: the multipliers need Phi).
    tol : float
        Newton stops when the scaled shooting residual is below this.
    segments : int
        1 for single shooting; more for multiple shooting over that many equal arcs of
        the period (each arc's start an unknown, continuity of the arcs the equations,
        started on the linearised response at each arc's phase), which keeps the Newton
        matrix well conditioned when one arc over the whole period is not, for strongly
        unstable orbits near the shell. The monodromy matrix is the product of the
        arcs'.

    Raises
    ------
    ConvergenceError
        Newton does not converge (the result of the last iterate is in ``partial``).
    SimulationError
        The orbit meets the shell.
    """
    if not (isinstance(max_iterations, int) and max_iterations >= 1):
        raise InputError("max_iterations must be a positive integer")
    if not (isinstance(segments, int) and 1 <= segments <= 64):
        raise InputError(f"segments must be an integer from 1 to 64, got {segments!r}")
    if not (math.isfinite(speed) and speed > 0):
        raise InputError(f"speed must be a positive angular speed, got {speed!r}")
    system, case = periodic_model(model, control)
    problem = ShootingProblem(system, speed, case=case, method=method, rtol=rtol, atol=atol)
    if segments > 1:
        return _multiple_shooting(problem, speed, initial, segments, tol, max_iterations)
    try:
        return _single_shooting(problem, speed, initial, tol, max_iterations)
    except ConvergenceError as single:
        if initial is not None:
            raise
        # One arc over the whole period too sensitive (a strongly unstable orbit): the
        # same Newton over shorter arcs, each started on the linearised response.
        tried = [f"one arc: {single}"]
        for arcs in _FALLBACK_ARCS:
            try:
                return _multiple_shooting(problem, speed, None, arcs, tol, max_iterations)
            except (ConvergenceError, SimulationError) as exc:
                tried.append(f"{arcs} arcs: {exc}")
        try:
            return _followed(problem, speed, tol, max_iterations)
        except (ConvergenceError, SimulationError) as exc:
            tried.append(str(exc))
        raise ConvergenceError(
            f"the periodic response at {speed:g} rad/s was not found from the linearised "
            f"start by single or multiple shooting, nor followed from a speed where that "
            f"start converges ({'; '.join(tried)})",
            partial=single.partial, residual=single.residual) from single


_FALLBACK_ARCS = (4, 16)
"""Multiple shootings tried, in order, when single shooting from the linearised start does
not converge."""

_APPROACH = (0.8, 1.25, 0.6, 1.6, 0.4)
"""Speeds, as fractions of the one asked for, from which :func:`_followed` tries to follow
the orbit when no shooting converges from the linearised start there."""

_FOLLOW_STEPS = 8
"""The first step of :func:`_followed` is this fraction of the way; it halves where a
shooting fails and grows by half where one converges."""

_FOLLOW_SHOOTINGS = 60
"""Shootings per approach: a speed with no orbit is given up in bounded time (a step's
Newton keeps its full iterations: the long pi-film's orbits, not smooth at the bearing
centre, converge slowly even from a near start)."""


def _followed(problem: ShootingProblem, speed: float, tol: float, max_iterations: int
              ) -> FloquetResult:
    """The orbit at ``speed`` followed in speed from a nearby speed where the linearised
    start converges: each shooting starts from the last orbits' secant, as a
    continuation's predictor (the linearised response of a heavily loaded rotor can lie
    far from the orbit at one speed and near it at another; issue 17 found the long
    film's under P and PD orbits that the branch passes through but no start reached)."""
    tried = []
    for fraction in _APPROACH:
        w = fraction * speed
        try:
            found = _single_shooting(problem, w, None, tol, max_iterations)
        except (ConvergenceError, SimulationError) as exc:
            tried.append(f"{w:g} rad/s: {exc}")
            continue
        ws, xs = [w], [found.initial_state]
        step = (speed - w) / _FOLLOW_STEPS
        for _shooting in range(_FOLLOW_SHOOTINGS):
            if abs(step) <= 1e-6 * speed:
                break
            target = speed if abs(speed - ws[-1]) <= abs(step) else ws[-1] + step
            guess = xs[-1] if len(xs) == 1 else xs[-1] + (target - ws[-1]) * (
                (xs[-1] - xs[-2]) / (ws[-1] - ws[-2]))
            try:
                found = _single_shooting(problem, target, guess, tol, max_iterations)
            except (ConvergenceError, SimulationError):
                step *= 0.5
                continue
            if target == speed:
                return found
            ws.append(target)
            xs.append(found.initial_state)
            step *= 1.5
        tried.append(f"followed from {w:g} rad/s to {ws[-1]:g} rad/s, where the steps "
                     "became too short or too many")
    raise ConvergenceError("following the orbit from a nearby speed: " + "; ".join(tried))


def _single_shooting(problem: ShootingProblem, speed: float, initial: np.ndarray | None,
                     tol: float, max_iterations: int) -> FloquetResult:
    """Newton on the period map ``x(T; x0) - x0 = 0``, its steps damped to stay inside the
    system's domain."""
    system, case, scale = problem.system, problem.case, problem.scale
    x0 = (periodic_start(system, case, speed, 0.0) if initial is None
          else np.asarray(initial, float).reshape(system.size))
    inside = _domain(system, speed)
    v: Variational | None = None
    residual = math.inf
    iteration = 0
    previous: np.ndarray | None = None  # the last iterate whose trajectory was integrated
    # Far from the orbit a Newton step needs no 1e-9 integration: the first iterate, and
    # any after it while the residual stays above _LOOSE_UNTIL, is integrated at 100
    # times the tolerances (less than half the steps of dp5); only an iterate integrated
    # at the full ones may end the iteration. Measured on the paper's rotor: 3 Newton
    # iterations and about 20 % less time than three at full accuracy.
    # The orbit is sampled (its measures, from the same integration) only where the
    # iterate is likely the last: after a residual below _SAMPLE_AFTER, Newton's next
    # is below the tolerance. The dense output's extra stages cost DOP853 40 % of a
    # beam rotor's variational integration; a rare last iterate without samples takes
    # one more Newton step, sampled.
    loose, sample = True, False
    while iteration < max_iterations:
        iteration += 1
        check_interrupt()
        factor = 100.0 if loose else 1.0
        try:
            v = problem.integrate(speed, x0, samples=_SAMPLES if sample else 0,
                                  tolerance_factor=factor)
        except (TrajectoryContactError, StepSizeError) as exc:
            if previous is None:  # the start itself
                raise ConvergenceError(
                    f"shooting for the periodic response at {speed:g} rad/s did not "
                    f"converge from this start: its trajectory stops ({exc})",
                    partial=x0) from exc
            x0 = previous + 0.5 * (x0 - previous)  # a shorter Newton step
            continue
        previous = x0
        r = v.state - x0
        residual = float(np.abs(r / scale).max())
        if residual < tol and not loose and sample:
            break
        loose = loose and residual > _LOOSE_UNTIL
        sample = not loose and (residual < _SAMPLE_AFTER or sample)
        if residual < tol:
            continue  # converged on the loose integration: confirm at full accuracy
        x0 = _damped(x0, np.linalg.solve(v.phi - np.eye(x0.size), -r), inside)
    if residual >= tol:
        raise ConvergenceError(
            f"shooting for the periodic response at {speed:g} rad/s did not converge in "
            f"{max_iterations} Newton iterations (scaled residual {residual:.3g})",
            partial=x0, residual=residual)
    assert v is not None
    return _result(system, case, speed, x0, v.phi, residual, v.liouville_error, iteration,
                   v.samples)


_INSIDE = 0.99
"""A Newton iterate is kept where the system's gap (the rotor: the film's eccentricity
ratio) is below this."""


def _domain(system: RotorSystem, speed: float) -> Callable[[np.ndarray], bool]:
    """Whether a state lies inside the system's domain (the journal inside the shell)."""
    gap, p = system.equations().gap, system.parameters(speed)
    return lambda x: bool(gap(np.ascontiguousarray(x, dtype=float), p) < _INSIDE)


def _damped(x: np.ndarray, step: np.ndarray, inside: Callable[[np.ndarray], bool]
            ) -> np.ndarray:
    """``x + lambda step`` with the largest ``lambda`` of 1, 1/2, 1/4, ... that stays
    inside the domain: a full Newton step from a heavily loaded rotor's start can leave
    the clearance, where the film model ends."""
    lam = 1.0
    while not inside(x + lam * step) and lam > 1e-4:
        lam *= 0.5
    return x + lam * step


def _result(system: RotorSystem, case: Case | None, speed: float, x0: np.ndarray,
            phi: np.ndarray, residual: float, liouville: float, iterations: int,
            samples: np.ndarray) -> FloquetResult:
    """The result, its measures read off the converged shooting's own samples."""
    measures = system.orbit_measures(samples)
    mu = by_modulus(np.linalg.eigvals(phi))
    return FloquetResult(
        case=case, speed=float(speed), period=2.0 * math.pi / speed,
        initial_state=x0.copy(), multipliers=mu, monodromy=phi,
        max_multiplier_modulus=float(np.abs(mu).max()), stable=bool(np.abs(mu).max() < 1.0),
        max_eccentricity_ratio=float(measures.get("max_eccentricity_ratio", math.nan)),
        max_journal_displacement=float(measures.get("max_journal_displacement", math.nan)),
        shooting_residual=residual, multiplier_check=liouville,
        newton_iterations=iterations,
        orbit_position=np.asarray(measures.get("orbit_position", samples)),
        orbit_states=samples, measures={k: v for k, v in measures.items()
                                        if np.ndim(v) == 0},
        station=orbit_station(system))


def _multiple_shooting(problem: ShootingProblem, speed: float, initial: np.ndarray | None,
                       n: int, tol: float, max_iterations: int) -> FloquetResult:
    """Newton on the n arcs' continuity ``x(t_k+1; x_k) - x_k+1 = 0`` (cyclic), the
    (n m) x (n m) matrix of blocks Phi_k and -I solved densely (n <= 64, m states)."""
    system, case, scale = problem.system, problem.case, problem.scale
    period = 2.0 * math.pi / speed
    arc = period / n
    phases = speed * arc * np.arange(n)
    per_arc = -(-_SAMPLES // n)
    inside = _domain(system, speed)
    xs = np.array([periodic_start(system, case, speed, float(ph)) for ph in phases])
    if initial is not None:
        xs[0] = np.asarray(initial, float)
    residual = math.inf
    arcs: list[Variational] = []
    iterations = 0
    while iterations < max_iterations:
        iterations += 1
        check_interrupt()
        arcs = [problem.integrate(speed, xs[k], arc, phase=float(phases[k]), samples=per_arc)
                for k in range(n)]
        r = np.array([(arcs[k].state - xs[(k + 1) % n]) / scale for k in range(n)])
        residual = float(np.abs(r).max())
        if residual < tol:
            break
        m = scale.size  # the system's states
        jac = np.zeros((m * n, m * n))
        for k in range(n):
            rows = slice(m * k, m * k + m)
            jac[rows, m * k:m * k + m] = arcs[k].phi * scale[None, :] / scale[:, None]
            nxt = (k + 1) % n
            jac[rows, m * nxt:m * nxt + m] -= np.eye(m)
        step = np.linalg.solve(jac, -r.ravel()).reshape(n, m) * scale
        lam = 1.0
        while not all(inside(x) for x in xs + lam * step) and lam > 1e-4:
            lam *= 0.5
        xs = xs + lam * step
    if residual >= tol:
        raise ConvergenceError(
            f"multiple shooting ({n} arcs) for the periodic response at {speed:g} rad/s "
            f"did not converge in {max_iterations} Newton iterations (scaled residual "
            f"{residual:.3g})", partial=xs[0], residual=residual)
    phi = np.eye(scale.size)
    for v in arcs:
        phi = v.phi @ phi
    liouville = max(v.liouville_error for v in arcs)
    return _result(system, case, speed, xs[0], phi, residual, liouville, iterations,
                   np.concatenate([v.samples for v in arcs]))
