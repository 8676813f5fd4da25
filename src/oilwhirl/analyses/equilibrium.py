"""Static equilibrium of the journal, eqs. (14)–(15), by Newton–Raphson.

For a rotor loaded by its weight only (velocities and accelerations zero), the shells'
law enters only through the relative position ``d = (1 + kp) q_J`` (eq. 15), so the
film equation ``f_shell(d, 0) = W`` is solved for ``d`` once and the journal and shell
positions follow: ``q_J = d / (1 + kp)``, ``q_B = -kp q_J``.

The start is closed-form for every film model: a plain bearing's static force is
``K w (alpha(eps) n + beta(eps) t)`` (:mod:`oilwhirl.films`), so ``|A(d)|`` depends on
``eps`` alone and the attitude angle is ``atan2(-beta, alpha)`` (for the short bearing
``tan(phi) = pi sqrt(1 - eps^2) / (4 eps)``). A 1-D bracketed root in ``eps`` gives the
start, and Newton–Raphson with the analytic Jacobian of eq. (14) polishes it to machine
precision in the 2-D problem the paper solves. No hand-picked initial guess is needed
at any speed.

References
----------
.. [1] Seed paper, Section 4, eqs. (14)–(15).
.. [2] M. I. Friswell et al., *Dynamics of Rotating Machines*, CUP 2010, Section 5.5.
"""

from __future__ import annotations

import math

import numpy as np

from oilwhirl.errors import EquilibriumError, InputError
from oilwhirl.films.direct import DIRECT_INDEX
from oilwhirl.films.dispatch import closed_coefficients, film_coefficients
from oilwhirl.films.force import (
    closed_jacobian_entries,
    film_scale,
    shell_force_jacobian,
    shell_force_jacobian_entries,
)
from oilwhirl.kernels import kernel
from oilwhirl.model.case import Bearing, Case, Controller
from oilwhirl.results.statics import Equilibrium, EquilibriumLocus
from oilwhirl.results.status import Status
from oilwhirl.solvers.roots import brentq

__all__ = ["Equilibrium", "EquilibriumLocus", "equilibria_over_speeds", "equilibrium_locus",
           "film_equilibrium", "find_equilibrium"]

_EPS_MAX = 1.0 - 1e-12


def _coefficients(model: np.ndarray, eps: float) -> tuple[float, float]:
    """(alpha, beta) at ``eps``, through the closed forms' kernel for a closed-form film
    (the one of every model would compile the tables' code on the paper's first run)."""
    family = closed_coefficients if model[0] <= 1 else film_coefficients
    alpha, beta = family(model, 0, eps)[:2]
    return float(alpha), float(beta)


def _load_function(model: np.ndarray, eps: float) -> float:
    """|A(d)| / (K omega) as a function of eps, e.g. eps sqrt(16 eps^2 + pi^2 s) / (4 s^2)
    for the short bearing."""
    return math.hypot(*_coefficients(model, eps))


def _closed_form_start(load: np.ndarray, speed: float, k0: float, c: float,
                       model: np.ndarray) -> np.ndarray:
    if model[0] == DIRECT_INDEX:
        # a directly solved film has no closed form to start from (with a feed pressure
        # its force at rest is not even proportional to the speed): the short film's
        # start, in its own scale eta R L (L/c)^2 = 4 K / lam, lam = (D/L)^2
        return _closed_form_start(load, speed, 4.0 * k0 / model[1], c, np.zeros(1))
    w = float(np.hypot(*load))
    if w == 0.0:
        return np.zeros(2)
    target = w / (k0 * speed)
    if _load_function(model, _EPS_MAX) < target:
        raise EquilibriumError(
            f"no equilibrium at {speed:g} rad/s: the film cannot carry {w:.6g} N without "
            f"the journal touching the shell (eccentricity ratio would exceed {_EPS_MAX})",
            status=Status.CONTACT)
    eps = brentq(lambda x: math.log(_load_function(model, x) / target), 1e-150, _EPS_MAX,
                 xtol=1e-16, rtol=4 * np.finfo(float).eps) if target > 1e-150 else 0.0
    # The film force at zero velocity points at attitude angle phi behind the line of
    # centres: f = |f| (cos(-phi') n + ...); rotate the load direction back by it.
    alpha, beta = _coefficients(model, eps)
    angle_f_from_n = math.atan2(beta, alpha)
    gamma = math.atan2(load[1], load[0]) - angle_f_from_n
    return eps * c * np.array([math.cos(gamma), math.sin(gamma)])


def _check_speed(speed: float) -> float:
    if not (isinstance(speed, int | float | np.floating) and math.isfinite(speed)
            and speed > 0):
        raise InputError(f"speed must be a positive finite angular speed in rad/s, "
                         f"got {speed!r}")
    return float(speed)


def _film_newton(k0: float, c: float, model: np.ndarray, load: np.ndarray, speed: float,
                 d: np.ndarray, rtol: float, max_iterations: int
                 ) -> tuple[np.ndarray, int, float]:
    """Newton-Raphson on ``f_shell(d, 0) = load`` from ``d``, its steps damped to stay
    inside the clearance: ``(d, iterations, residual)``, the residual (N) counted for
    two bearings as eq. (14) does."""
    w = float(np.hypot(*load))
    iterations = 0
    residual = math.inf
    for iterations in range(max_iterations + 1):  # noqa: B007
        fy, fz, kd, _bm = shell_force_jacobian(d[0], d[1], 0.0, 0.0, speed, k0, c,
                                                model, 0)
        r = np.array([fy, fz]) - load
        residual = 2.0 * float(np.hypot(*r))
        if residual <= rtol * max(w, 1e-300) * 2.0 or w == 0.0:
            break
        step = np.linalg.solve(kd, r)
        if np.hypot(*step) <= 8 * np.finfo(float).eps * np.hypot(*d):
            break  # converged to round-off (ill-conditioned as eps -> 1)
        # Damped step: never let a Newton iterate leave the clearance circle.
        lam = 1.0
        while np.hypot(*(d - lam * step)) >= _EPS_MAX * c and lam > 1e-12:
            lam *= 0.5
        d = d - lam * step
    else:
        raise EquilibriumError(
            f"Newton-Raphson did not converge at {speed:g} rad/s in {max_iterations} "
            f"iterations (force residual {residual:.3g} N)", partial=d, residual=residual)
    return d, iterations, residual


def film_equilibrium(bearing: Bearing, load: np.ndarray, speed: float, *,
                     rtol: float = 1e-13, max_iterations: int = 50) -> np.ndarray:
    """The relative position ``d`` (m) at which one bearing's film at rest carries
    ``load`` (N, y and z: the force the journal puts on the film) at ``speed``."""
    k0, c, model = film_scale(bearing)
    load = np.asarray(load, dtype=float)
    d0 = _closed_form_start(load, speed, k0, c, model)
    return _film_newton(k0, c, model, load, speed, d0, rtol, max_iterations)[0]


def find_equilibrium(case: Case, speed: float, *, control: Controller | None = None,
                     initial: np.ndarray | None = None, rtol: float = 1e-13,
                     max_iterations: int = 50) -> Equilibrium:
    """Static equilibrium of eq. (14) (fixed shells) or eq. (15) (P or PD law).

    Parameters
    ----------
    case : Case
    speed : float
        Rotor angular speed, rad/s (> 0: a film needs rotation).
    control : Controller, optional
        The shell law, instead of the case's own.
    initial : array_like, shape (2,), optional
        Start Newton from this relative position ``d`` (m) instead of the closed form.
    rtol : float
        Newton stops when the force residual is below ``rtol`` times the load.
    max_iterations : int

    Returns
    -------
    Equilibrium

    Raises
    ------
    EquilibriumError
        If the load cannot be carried below eps = 1 - 1e-12 or Newton does not converge.

    Examples
    --------
    >>> from oilwhirl import find_equilibrium, paper_case
    >>> eq = find_equilibrium(paper_case(), 314.0)
    >>> round(eq.eccentricity_ratio, 4)
    0.1213
    """
    speed = _check_speed(speed)
    case = case if control is None else case.with_control(control)
    if case.rotor.model == "beam" or case.tilting:
        from oilwhirl.analyses.beam_statics import beam_equilibrium  # noqa: PLC0415

        return beam_equilibrium(case, speed, rtol=rtol, max_iterations=max_iterations)
    if case.bearings:  # a Jeffcott rotor in two different bearings
        return _jeffcott_equilibrium(case, speed, rtol, max_iterations)
    b = case.bearing
    k0, c, model = film_scale(b)
    # Eq. (14): 2 f_B,journal + f_G = 0 with f_B,journal = -f_shell, so f_shell = W.
    load = np.asarray(case.static_load_per_bearing)
    w = float(np.hypot(*load))
    if initial is None:
        d = _closed_form_start(load, speed, k0, c, model)
    else:
        d = np.array(initial, dtype=float).reshape(2)
        if not np.hypot(*d) < _EPS_MAX * c:
            raise InputError("initial relative position must lie inside the clearance")
    d, iterations, residual = _film_newton(k0, c, model, load, speed, d, rtol,
                                           max_iterations)
    kp = case.control.kp
    q_j = d / (1.0 + kp)
    q_b = -kp * q_j + 0.0  # + 0.0 turns -0.0 into 0.0
    eps = float(np.hypot(*d) / c)
    if w > 0.0:
        ang = math.atan2(d[1], d[0]) - math.atan2(load[1], load[0])
        attitude: float | None = math.degrees((ang + math.pi) % (2 * math.pi) - math.pi)
    else:
        attitude = None
    return Equilibrium(case=case, speed=speed, journal_position=q_j, shell_position=q_b,
                       relative_position=d, eccentricity_ratio=eps,
                       attitude_angle_deg=attitude, iterations=iterations,
                       residual=residual)


def _jeffcott_equilibrium(case: Case, speed: float, rtol: float, max_iterations: int
                          ) -> Equilibrium:
    """A Jeffcott rotor in two different bearings: the massless shaft passes half the
    disc's weight to each journal whatever the films (statically determinate), so each
    film carries that and its journal's weight (eq. 14 per bearing); the disc sags below
    the line through the journals by its weight over the shaft's stiffness."""
    from oilwhirl.systems.jeffcott import jeffcott_bearings  # noqa: PLC0415

    r = case.rotor
    load = np.array([0.0, -(0.5 * r.mass + r.journal_mass) * case.gravity])
    states, journals, total, residual = [], [], 0, 0.0
    for i, (b, law) in enumerate(jeffcott_bearings(case, case.control)):
        k0, c, model = film_scale(b)
        d, iterations, res = _film_newton(k0, c, model, load, speed,
                                          _closed_form_start(load, speed, k0, c, model),
                                          rtol, max_iterations)
        q = d / (1.0 + law.kp)
        journals.append(q)
        total, residual = total + iterations, max(residual, res)
        ang = math.atan2(d[1], d[0]) - math.atan2(load[1], load[0])
        states.append({"bearing": i, "node": None, "position": None,
                       **b.film_description(),
                       "journal_position": q.tolist(),
                       "shell_position": (-law.kp * q + 0.0).tolist(),
                       "relative_position": d.tolist(), "control": law.as_dict(),
                       "eccentricity_ratio": float(np.hypot(*d) / c),
                       "attitude_angle_deg": math.degrees((ang + math.pi) % (2 * math.pi)
                                                          - math.pi),
                       "load": load.tolist()})
    sag = np.array([0.0, -r.mass * case.gravity / r.shaft_stiffness])
    first = states[0]
    return Equilibrium(case=case, speed=speed, journal_position=journals[0],
                       shell_position=np.array(first["shell_position"]),
                       relative_position=np.array(first["relative_position"]),
                       eccentricity_ratio=float(first["eccentricity_ratio"]),
                       attitude_angle_deg=float(first["attitude_angle_deg"]),
                       iterations=total, residual=residual,
                       static_positions=np.r_[0.5 * (journals[0] + journals[1]) + sag,
                                              journals[0], journals[1]],
                       bearings=tuple(states))


def equilibrium_locus(case: Case, speeds: np.ndarray, *, control: Controller | None = None
                      ) -> EquilibriumLocus:
    """Equilibrium of ``case`` (under ``control`` instead of its own law, if given) at
    every speed in ``speeds`` (rad/s), Fig. 4.

    Raises
    ------
    EquilibriumError
        At the first speed where no equilibrium is found.
    """
    speeds = np.asarray(speeds, dtype=float)
    if speeds.ndim != 1 or speeds.size == 0:
        raise InputError("speeds must be a non-empty 1-D array of angular speeds in rad/s")
    case = case if control is None else case.with_control(control)
    eqs = [find_equilibrium(case, float(w)) for w in speeds]
    nan = float("nan")
    several = len(eqs[0].bearings) > 1
    return EquilibriumLocus(
        case=case,
        speeds=speeds,
        journal_positions=np.array([e.journal_position for e in eqs]),
        shell_positions=np.array([e.shell_position for e in eqs]),
        eccentricity_ratios=np.array([e.eccentricity_ratio for e in eqs]),
        attitude_angles_deg=np.array([nan if e.attitude_angle_deg is None
                                      else e.attitude_angle_deg for e in eqs]),
        bearing_journal_positions=np.array(
            [[b["journal_position"] for b in e.bearings] for e in eqs], dtype=float)
        if several else None,
        bearing_eccentricity_ratios=np.array(
            [[b["eccentricity_ratio"] for b in e.bearings] for e in eqs], dtype=float)
        if several else None,
    )


@kernel(inline=True)
def _start_kernel(ly, lz, speed, k0, c, model, at, coefficients):
    """The closed-form start (see the module docstring), by bisection in log eps, with
    the film family's ``coefficients``."""
    w = math.sqrt(ly * ly + lz * lz)
    target = w / (k0 * speed)
    lo, hi = -345.0, math.log(_EPS_MAX)  # eps from 1e-150 to 1 - 1e-12
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        alpha, beta = coefficients(model, at, math.exp(mid))[:2]
        if math.sqrt(alpha * alpha + beta * beta) < target:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-15:
            break
    eps = math.exp(0.5 * (lo + hi))
    alpha, beta = coefficients(model, at, eps)[:2]
    gamma = math.atan2(lz, ly) - math.atan2(beta, alpha)
    return eps * c * math.cos(gamma), eps * c * math.sin(gamma)


@kernel(inline=True)
def _equilibria(speeds, ly, lz, k0, c, model, at, rtol, out, coefficients, entries):
    """Newton for each speed from the previous speed's solution (or the closed-form start
    for the first, or after a failure); ``out[i] = (d_y, d_z, iterations)``, -1
    iterations where Newton failed (the caller redoes that speed on its own). The film
    family's ``coefficients`` and force ``entries``."""
    w = math.sqrt(ly * ly + lz * lz)
    have = False
    dy, dz = 0.0, 0.0
    for i in range(speeds.size):
        speed = speeds[i]
        if w == 0.0:
            out[i, 0], out[i, 1], out[i, 2] = 0.0, 0.0, 0.0
            continue
        if not have:
            dy, dz = _start_kernel(ly, lz, speed, k0, c, model, at, coefficients)
        done = -1
        for it in range(50):
            fy, fz, k00, k01, k10, k11, _b0, _b1, _b2, _b3 = entries(
                dy, dz, 0.0, 0.0, speed, k0, c, model, at)
            ry, rz = fy - ly, fz - lz
            if math.sqrt(ry * ry + rz * rz) <= rtol * w:
                done = it
                break
            det = k00 * k11 - k01 * k10
            sy = (k11 * ry - k01 * rz) / det
            sz = (-k10 * ry + k00 * rz) / det
            lam = 1.0
            while (dy - lam * sy) ** 2 + (dz - lam * sz) ** 2 >= (_EPS_MAX * c) ** 2 \
                    and lam > 1e-12:
                lam *= 0.5
            dy -= lam * sy
            dz -= lam * sz
        out[i, 0], out[i, 1], out[i, 2] = dy, dz, float(done)
        have = done >= 0


@kernel
def _closed_equilibria_kernel(speeds, ly, lz, k0, c, model, at, rtol, out):
    _equilibria(speeds, ly, lz, k0, c, model, at, rtol, out, closed_coefficients,
                closed_jacobian_entries)


@kernel
def _any_equilibria_kernel(speeds, ly, lz, k0, c, model, at, rtol, out):
    _equilibria(speeds, ly, lz, k0, c, model, at, rtol, out, film_coefficients,
                shell_force_jacobian_entries)


def equilibria_over_speeds(case: Case, speeds: np.ndarray, *, rtol: float = 1e-13
                           ) -> np.ndarray:
    """Relative positions ``d`` (m, shape (n, 2)) of the equilibria at many speeds at
    once: one compiled Newton per speed, each started from the last speed's solution.

    A speed where that fails is solved alone by :func:`find_equilibrium` (which raises
    EquilibriumError if there is no equilibrium there). Same solutions as
    :func:`find_equilibrium` to its tolerance; for sweeps (about 3 us a speed).
    """
    speeds = np.ascontiguousarray(speeds, dtype=float)
    if speeds.ndim != 1 or not np.all(np.isfinite(speeds)) or np.any(speeds <= 0):
        raise InputError("speeds must be a 1-D array of positive finite speeds in rad/s")
    k0, c, model = film_scale(case.bearing)
    if model[0] == DIRECT_INDEX:
        # each speed a few solves of the film, from the last speed's position: a loop
        # here costs nothing beside them (and links no solver into the batched kernel)
        d = np.empty((speeds.size, 2))
        last = None
        for k, speed in enumerate(speeds):
            last = find_equilibrium(case, float(speed), initial=last,
                                    rtol=rtol).relative_position
            d[k] = last
        return d
    ly, lz = case.static_load_per_bearing
    out = np.empty((speeds.size, 3))
    kernel = _closed_equilibria_kernel if model[0] <= 1 else _any_equilibria_kernel
    kernel(speeds, float(ly), float(lz), k0, c, model, 0, rtol, out)
    d = out[:, :2].copy()
    for i in np.flatnonzero(out[:, 2] < 0):
        d[i] = find_equilibrium(case, float(speeds[i])).relative_position
    return d
