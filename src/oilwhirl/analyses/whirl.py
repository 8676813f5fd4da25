"""The balanced rotor's whirl limit cycle, from its Hopf point, continued in speed.

Without unbalance the rotor is autonomous and a whirl orbit is a periodic solution of
unknown period ``T``. It is a zero of

    F(x0, T, w) = x(T; x0, w) - x0,    g = f(x_ref) . (x0 - x_ref) = 0,

four equations plus a phase condition (the orbit starts on the hyperplane through the
previous point's start, normal to the flow there) in six unknowns, followed by
pseudo-arclength continuation (:mod:`oilwhirl.solvers.arclength`) through folds. One integration
of the variational equations per iterate gives ``dF/dx0 = Phi - I``, ``dF/dT = f(x(T))``
and ``dF/dw = dx(T)/dw`` at fixed time. Unknowns are scaled by the clearance (``c
omega_H`` for velocities), the Hopf period and the Hopf speed.

The branch starts on the normal form's small cycle next to the Hopf point
(:mod:`oilwhirl.analyses.hopf`), held at a given amplitude for its first correction, and grows
from there. One multiplier of an autonomous orbit is 1 (the phase shift along the orbit);
stability is read off the other three. A fold of cycles is where the speed turns back
along the branch (located by regula falsi on the speed component of the tangent): below
a subcritical Hopf point the unstable cycle bounds the basin of the equilibrium, and the
fold's speed is the lowest at which a self-excited whirl can persist.

References
----------
.. [1] R. Seydel, *Practical Bifurcation and Stability Analysis*, 3rd ed., Springer 2010,
   Sections 7.3-7.6 (shooting for autonomous orbits, phase condition).
.. [2] Yu. A. Kuznetsov, *Elements of Applied Bifurcation Theory*, 3rd ed., Springer
   2004, Ch. 10 (continuation of limit cycles).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from oilwhirl.analyses.equilibrium import find_equilibrium
from oilwhirl.analyses.hopf import hopf_point
from oilwhirl.analyses.periodic import ShootingProblem
from oilwhirl.errors import ConvergenceError, InputError, SimulationError
from oilwhirl.films import NOT_SMOOTH_AT_CENTRE
from oilwhirl.model.case import Case, Controller
from oilwhirl.model.options import (
    DEFAULT_ATOL,
    DEFAULT_RTOL,
    MAX_ECCENTRICITY_RATIO,
    MAX_POINTS_WHIRL,
    SPEED_TOL,
)
from oilwhirl.results.hopf import HopfPoint
from oilwhirl.results.periodic import WhirlBifurcation, WhirlBranch
from oilwhirl.solvers.arclength import correct, correct_at, locate_zero, tangent
from oilwhirl.solvers.continuation import Step, StepControl, follow
from oilwhirl.solvers.multipliers import by_modulus, crossing_kind, outside_unit_circle
from oilwhirl.solvers.variational import Variational
from oilwhirl.systems.protocol import ModalSystem, orbit_station
from oilwhirl.systems.rigid import system_for

__all__ = ["WhirlBifurcation", "WhirlBranch", "continue_whirl"]

START_SPEED_OFFSET = 0.02
"""The first cycle's speed at most this fraction of the Hopf speed from it, by the
normal form (:func:`_first_cycle`)."""


@dataclass
class _Point:
    v: Variational
    multipliers: np.ndarray  # non-trivial, sorted
    trivial_error: float


class _CycleProblem(ShootingProblem):
    """The whirl cycle's shooting problem (:class:`ShootingProblem`, autonomous: unknowns
    ``(x0 / S, T / T_H, w / w_H)``, ``S`` the state scale at the Hopf point, whatever the
    law), its points carrying their non-trivial multipliers."""

    case: Case
    system: ModalSystem
    t_ref: float

    def __init__(self, hopf: HopfPoint, method: str, rtol: float, atol: float) -> None:
        super().__init__(system_for(hopf.case), hopf.hopf_speed, case=hopf.case,
                         t_ref=2 * math.pi / hopf.whirl_frequency, method=method,
                         rtol=rtol, atol=atol)

    def evaluate(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray, _Point]:  # type: ignore[override]
        r, jac, v = super().evaluate(u)
        mu = np.linalg.eigvals(v.phi)
        k = int(np.argmin(np.abs(mu - 1.0)))  # the trivial one: the phase along the orbit
        return r, jac, _Point(v, by_modulus(np.delete(mu, k)), float(abs(mu[k] - 1.0)))


def _at_rest(problem: _CycleProblem, positions: np.ndarray) -> dict[str, Any]:
    """The orbit measures of the rotor held at ``positions`` (the state's first half)."""
    return problem.system.orbit_measures(np.r_[positions, np.zeros_like(positions)][None, :])


def _centre_note(problem: _CycleProblem, hp: HopfPoint) -> str:
    """Why a film whose force is not smooth at the bearing centre may have no cycle to
    start from: the equilibrium at the Hopf point lies closer to the centre than the
    smallest cycle tried."""
    b = hp.case.bearing
    if b.model not in NOT_SMOOTH_AT_CENTRE:
        return ""
    e = _at_rest(problem, hp.equilibrium_state[:problem.n // 2])["max_eccentricity_ratio"]
    return (f"; the equilibrium lies {e:.3g} c from the bearing centre, where the {b.model} "
            f"film's force is not smooth ({NOT_SMOOTH_AT_CENTRE[b.model]}), so cycles "
            "around it follow no normal form")


def continue_whirl(case: Case, *, control: Controller | None = None,
                   hopf: HopfPoint | None = None, speed_min: float | None = None,
                   speed_max: float | None = None, start_amplitude: float = 0.01,
                   step: float = 0.02, max_step: float = 0.1,
                   max_eccentricity_ratio: float = MAX_ECCENTRICITY_RATIO,
                   tol: float = 1e-9, speed_tol: float = SPEED_TOL,
                   max_points: int = MAX_POINTS_WHIRL,
                   method: str = "auto",
                   stop_at_fold: bool = False,
                   rtol: float = DEFAULT_RTOL * 1e-2, atol: float = DEFAULT_ATOL * 1e-2,
                   progress: Callable[[float, float], None] | None = None) -> WhirlBranch:
    """Follow the balanced rotor's whirl limit cycle from its Hopf point.

    Parameters
    ----------
    case : Case
        Its unbalance is set to zero; ``control`` overrides its law.
    hopf : HopfPoint, optional
        Already computed by :func:`oilwhirl.analyses.hopf.hopf_point`.
    speed_min, speed_max : float, optional
        The branch stops when it leaves this speed range (rad/s; default 0.05 and 3 times
        the Hopf speed).
    start_amplitude : float
        Amplitude of the first cycle in clearances (the scaled state's).
    step, max_step : float
        First and largest arclength step in the scaled unknowns.
    max_eccentricity_ratio : float
        The branch stops when an orbit's film eccentricity exceeds this (the pi-film force
        grows without bound at the shell, so a branch may creep towards it).
    tol, speed_tol
        Scaled residual of every point; rad/s to which folds and bifurcations are located.
    stop_at_fold : bool
        End the branch at its first fold of cycles.

    Returns
    -------
    WhirlBranch
    """
    if not (0 < start_amplitude < 0.5):
        raise InputError(f"start_amplitude must be in (0, 0.5) clearances, "
                         f"got {start_amplitude!r}")
    if not (0 < step <= max_step):
        raise InputError("need 0 < step <= max_step")
    if not (0 < max_eccentricity_ratio < 1):
        raise InputError("max_eccentricity_ratio must be in (0, 1)")
    law = case.control if control is None else control
    hp = hopf if hopf is not None else hopf_point(case, control=law)
    w_h = hp.hopf_speed
    lo = 0.05 * w_h if speed_min is None else float(speed_min)
    hi = 3.0 * w_h if speed_max is None else float(speed_max)
    if not 0 < lo < w_h < hi:
        raise InputError(f"the speed range {lo:g}-{hi:g} rad/s must contain the Hopf "
                         f"speed {w_h:.6g} rad/s")
    problem = _CycleProblem(hp, method, rtol, atol)
    u, jac, point, res, hold = _first_cycle(problem, hp, start_amplitude, tol)
    # The branch grows away from the Hopf point: amplitude (along Re q) increasing.
    along = tangent(jac, None, 1.0)
    if along[:problem.n] @ hold[:problem.n] < 0:
        along = -along
    points = _WhirlPoints.at_hopf(problem, hp)

    def measure(u_: np.ndarray, p_: _Point) -> tuple[float, float, float]:
        return _orbit_sizes(problem, problem.unpack(u_)[2], p_)

    points.record(problem, u, point, res, measure(u, point))
    problem.set_phase(u)
    steps = _WhirlSteps(problem=problem, points=points, point=point,
                        eccentricity=points.sizes[-1][1], tol=tol, speed_tol=speed_tol,
                        speed_range=(lo, hi), max_eccentricity_ratio=max_eccentricity_ratio,
                        stop_at_fold=stop_at_fold, progress=progress)
    ended = follow(problem.evaluate, u, along,
                   StepControl(step=step, max_step=max_step, min_step=1e-4, tol=tol,
                               shrink=0.6),
                   on_step=steps, points=lambda: len(points.speeds), max_points=max_points,
                   describe=lambda _u: (f"{points.speeds[-1]:.6g} rad/s, "
                                        f"e/c {steps.eccentricity:.4f}"),
                   measure=measure)
    return points.branch(hp, ended.status, ended.message, orbit_station(problem.system))


def _first_cycle(problem: _CycleProblem, hp: HopfPoint, start_amplitude: float, tol: float
                 ) -> tuple[np.ndarray, np.ndarray, _Point, float, np.ndarray]:
    """The first whirl cycle next to the Hopf point: its unknowns, their Jacobian, the
    point, its residual and the amplitude's hold (the row that fixed it).

    The normal form's cycle of amplitude a is ``x = x_eq + a (Re q cos w0 t - Im q sin w0
    t)`` in scaled state; it starts where the flow is along -Im q, held there by the
    amplitude (the projection on Re q) for its first correction. The normal form holds
    for small cycles, small meaning near the Hopf speed: the amplitude is lowered until
    the normal form puts the cycle within :data:`START_SPEED_OFFSET` of it (a light rotor
    nearly centred in its bearings has a cycle of 0.01 c at 26 times the Hopf speed below
    it, at a negative speed), and if the first correction fails, smaller ones are tried
    before the branch is given up."""
    q, w_h = hp.eigenvector, hp.hopf_speed
    xi_eq = hp.equilibrium_state / problem.scale
    problem.phase_normal = -q.imag / np.linalg.norm(q.imag)
    n = problem.n
    hold = np.zeros(n + 2)
    hold[:n] = q.real / np.linalg.norm(q.real)
    failures = []
    offset = abs(hp.cycle_speed_offset(start_amplitude)) / w_h
    if offset > START_SPEED_OFFSET:  # the offset grows as a^2: a smaller cycle is nearer
        start_amplitude *= math.sqrt(START_SPEED_OFFSET / offset)
    for a in (start_amplitude, start_amplitude / 4, start_amplitude / 16):
        u = np.r_[xi_eq + a * q.real, 1.0, 1.0 + hp.cycle_speed_offset(a) / w_h]
        problem.phase_origin = u[:n].copy()
        try:
            u, jac, point, _n, res = correct(problem.evaluate, u, hold, tol, 30)
            return u, jac, point, res, hold
        except (ConvergenceError, SimulationError, np.linalg.LinAlgError) as exc:
            failures.append(f"{a:g} c: {exc}")
    raise ConvergenceError(f"no whirl cycle found next to the Hopf point at {w_h:.6g} "
                           f"rad/s (started at amplitudes {'; '.join(failures)})"
                           + _centre_note(problem, hp))


@dataclass
class _WhirlPoints:
    """The branch's points so far, the Hopf point first, and its bifurcations."""

    speeds: list[float]
    periods: list[float]
    states: list[np.ndarray]
    mus: list[np.ndarray]
    trivial: list[float]
    residuals: list[float]
    sizes: list[tuple[float, float, float]]
    bifurcations: list[WhirlBifurcation]

    @classmethod
    def at_hopf(cls, problem: _CycleProblem, hp: HopfPoint) -> _WhirlPoints:
        """The branch's first point: the Hopf point, its multipliers those of the
        linearisation over the Hopf period (the trivial one, nearest 1, kept apart)."""
        w_h = hp.hopf_speed
        mu_hopf = np.exp(np.linalg.eigvals(_jacobian_at_equilibrium(problem, hp))
                         * problem.t_ref)
        k = int(np.argmin(np.abs(mu_hopf - 1.0)))
        at_hopf = _at_rest(problem, hp.equilibrium_state[:problem.n // 2])
        return cls(speeds=[w_h], periods=[problem.t_ref],
                   states=[hp.equilibrium_state.copy()],
                   mus=[by_modulus(np.delete(mu_hopf, k))],
                   trivial=[float(abs(mu_hopf[k] - 1.0))], residuals=[0.0],
                   sizes=[(0.0, float(at_hopf["max_eccentricity_ratio"]), 0.0)],
                   bifurcations=[WhirlBifurcation("hopf", w_h, complex(mu_hopf[k]), 0.0)])

    def record(self, problem: _CycleProblem, u: np.ndarray, point: _Point, residual: float,
               size: tuple[float, float, float]) -> None:
        x0, period, w = problem.unpack(u)
        self.sizes.append(size)
        self.speeds.append(w)
        self.periods.append(period)
        self.states.append(x0)
        self.mus.append(point.multipliers)
        self.trivial.append(point.trivial_error)
        self.residuals.append(residual)

    def branch(self, hp: HopfPoint, status: str, message: str, station: str) -> WhirlBranch:
        folds = [b.speed for b in self.bifurcations if b.kind == "fold"]
        mu_arr = np.array(self.mus)
        return WhirlBranch(
            hopf=hp, speeds=np.array(self.speeds), periods=np.array(self.periods),
            states=np.array(self.states), multipliers=mu_arr,
            trivial_multiplier_error=np.array(self.trivial),
            stable=np.r_[False, np.abs(mu_arr[1:]).max(axis=1) < 1.0],
            amplitudes=np.array([s[0] for s in self.sizes]),
            max_eccentricity_ratios=np.array([s[1] for s in self.sizes]),
            basin_radius=np.array([s[2] for s in self.sizes]),
            residuals=np.array(self.residuals), bifurcations=tuple(self.bifurcations),
            fold_speed=min(folds) if folds else None, status=status, message=message,
            station=station)


@dataclass
class _WhirlSteps:
    """What the continuation driver calls after each step of the whirl branch: locate the
    folds and the multipliers' crossings in it, record its points, say why the branch
    ends (the shell, the speed range, a fold when asked)."""

    problem: _CycleProblem
    points: _WhirlPoints
    point: _Point
    eccentricity: float
    tol: float
    speed_tol: float
    speed_range: tuple[float, float]
    max_eccentricity_ratio: float
    stop_at_fold: bool
    progress: Callable[[float, float], None] | None

    def __call__(self, taken: Step) -> str | None:
        problem, points = self.problem, self.points
        p_new, size_new = taken.extra_new
        found, fold_point = self._bifurcations(taken, p_new)
        (lo, hi), w_new = self.speed_range, problem.unpack(taken.u_new)[2]
        left = not lo <= w_new <= hi
        if left:  # the last point lands on the range's end
            taken, p_new, size_new, found = self._landed(taken, hi if w_new > hi else lo,
                                                         found)
            if fold_point is not None and not lo <= problem.unpack(fold_point[0])[2] <= hi:
                fold_point = None
        points.bifurcations.extend(found)
        self.point, self.eccentricity = p_new, size_new[1]
        if fold_point is not None:  # the fold itself is a point of the branch
            x_f = problem.unpack(fold_point[0])[0]
            res_f = float(np.abs((fold_point[1].v.state - x_f) / problem.scale).max())
            points.record(problem, *fold_point[:2], res_f, fold_point[2])
        points.record(problem, taken.u_new, p_new, taken.residual, size_new)
        problem.set_phase(taken.u_new)
        w, (lo, hi), limit = points.speeds[-1], self.speed_range, self.max_eccentricity_ratio
        if self.progress is not None:
            self.progress(min(self.eccentricity, limit), limit)
        if self.eccentricity > limit:
            return (f"the orbit reached e/c {self.eccentricity:.4f} (limit {limit:g}) at "
                    f"{w:.6g} rad/s")
        if left:
            return f"the branch left {lo:.6g}-{hi:.6g} rad/s at {w:.6g} rad/s"
        if self.stop_at_fold and any(b.kind == "fold" for b in points.bifurcations):
            return f"stopped after the fold of cycles, at {w:.6g} rad/s"
        return None

    def _landed(self, taken: Step, end: float, found: list[WhirlBifurcation]
                ) -> tuple[Step, _Point, tuple[float, float, float], list[WhirlBifurcation]]:
        """The step ended at the speed ``end`` of the range it left (corrected there),
        with its bifurcations before that speed; the step as it was where that
        correction fails."""
        problem = self.problem
        w_from = problem.unpack(taken.u)[2]
        try:
            u, _jac, point, _n, res = correct_at(problem.evaluate, taken.u, taken.u_new,
                                                 problem.n + 1, end / problem.w_ref, self.tol)
        except (ConvergenceError, SimulationError, np.linalg.LinAlgError):
            point_new, size_new = taken.extra_new
            return taken, point_new, size_new, found
        size = _orbit_sizes(problem, end, point)
        kept = [b for b in found if min(w_from, end) <= b.speed <= max(w_from, end)]
        return (dataclasses.replace(taken, u_new=u, residual=res, extra_new=(point, size)),
                point, size, kept)

    def _bifurcations(self, taken: Step, p_new: _Point
                      ) -> tuple[list[WhirlBifurcation],
                                 tuple[np.ndarray, _Point, tuple[float, float, float]] | None]:
        """The step's fold (where the speed's tangent turns, with its point) and its
        crossings of the unit circle (a fold's crossing is the fold above)."""
        problem, along, along_new = self.problem, taken.along, taken.along_new
        speed_row = problem.n + 1  # the speed's place in the unknowns
        found: list[WhirlBifurcation] = []
        fold_point = None
        if along_new[speed_row] * along[speed_row] < 0:
            fold, u_fold, p_fold, size_fold = _locate_fold(
                problem, taken.u, along, taken.h, along[speed_row], along_new[speed_row],
                self.tol)
            found.append(fold)
            fold_point = (u_fold, p_fold, size_fold)
        n_prev = outside_unit_circle(self.point.multipliers)
        n_new = outside_unit_circle(p_new.multipliers)
        j = min(n_prev, n_new)
        while j < max(n_prev, n_new):
            crossing = _locate_crossing(problem, taken.u, along, taken.h,
                                        self.point.multipliers, p_new.multipliers, j,
                                        self.tol, self.speed_tol)
            if crossing.kind != "fold":
                found.append(crossing)
            j += 2 if crossing.kind == "neimark_sacker" else 1
        return found, fold_point


def _jacobian_at_equilibrium(problem: _CycleProblem, hp: HopfPoint) -> np.ndarray:
    jac, dfdt = np.empty((problem.n, problem.n)), np.empty(problem.n)
    problem.equations.jacobian(0.0, np.ascontiguousarray(hp.equilibrium_state),
                               problem.system.parameters(hp.hopf_speed), jac, dfdt)
    return jac


def _orbit_sizes(problem: _CycleProblem, w: float, point: _Point
                 ) -> tuple[float, float, float]:
    """Amplitude (half p-p, larger axis), max e/c and basin radius of one orbit, read
    off the samples of the shooting that corrected it: the rotor's shown station's
    (the rigid rotor's journal, a Jeffcott or beam rotor's disc), its basin radius its
    least distance from the same station at equilibrium."""
    system = problem.system
    at_rest = system.static_state(find_equilibrium(problem.case, w))
    eq = _at_rest(problem, at_rest)["orbit_position"][0]
    measures = system.orbit_measures(point.v.samples)
    pos = measures["orbit_position"]
    return (float(measures["amplitude"]), float(measures["max_eccentricity_ratio"]),
            float(np.hypot(*(pos - eq).T).min()))


def _locate_fold(problem: _CycleProblem, u: np.ndarray, along: np.ndarray, h: float,
                 g0: float, g1: float, tol: float
                 ) -> tuple[WhirlBifurcation, np.ndarray, _Point, tuple[float, float, float]]:
    """Where the speed component of the tangent vanishes between u and u + h along: the
    speed is extreme there, so the bracket is narrowed in the arclength, not the speed."""
    def g(_u: np.ndarray, jac: np.ndarray, _p: _Point) -> float:
        return float(tangent(jac, along, 1.0)[problem.n + 1])

    u_f, _jac, p_f = locate_zero(problem.evaluate, u, along, h, g, g0, g1, tol, 0.0,
                                 g_tol=1e-9)
    w = problem.unpack(u_f)[2]
    mu = p_f.multipliers
    k = int(np.argmin(np.abs(mu - 1.0)))
    size = _orbit_sizes(problem, w, p_f)
    fold = WhirlBifurcation("fold", w, complex(mu[k]), size[0],
                            "minimum" if g0 < 0 < g1 else "maximum")
    return fold, u_f, p_f, size


def _locate_crossing(problem: _CycleProblem, u: np.ndarray, along: np.ndarray, h: float,
                     mu_a: np.ndarray, mu_b: np.ndarray, k: int, tol: float,
                     speed_tol: float) -> WhirlBifurcation:
    def g(_u: np.ndarray, _jac: np.ndarray, p: _Point) -> float:
        return float(abs(p.multipliers[k]) - 1.0)

    u_b, _jac, p_b = locate_zero(problem.evaluate, u, along, h, g, abs(mu_a[k]) - 1.0,
                                 abs(mu_b[k]) - 1.0, tol, speed_tol / problem.w_ref)
    w = problem.unpack(u_b)[2]
    z = complex(p_b.multipliers[k])
    return WhirlBifurcation(crossing_kind(z), w, z, _orbit_sizes(problem, w, p_b)[0])
