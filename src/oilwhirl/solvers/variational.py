"""The rotor's state with its sensitivities: the variational equations, integrated.

Along a trajectory ``x(t)`` from ``x0`` the monodromy-type matrix ``Phi(t) = dx(t)/dx0``
and the speed sensitivity ``s(t) = dx(t)/d omega`` obey ``Phi' = J Phi`` and
``s' = J s + df/d omega`` with the analytic Jacobian ``J`` of the rotor; ``Phi(T)`` over
one period of a periodic orbit is its monodromy matrix, whose eigenvalues are the
Floquet multipliers. Liouville's formula ``det Phi(t) = exp(int_0^t tr J dt)`` is carried
along as a check of the result.

Both integrators work: DP5 on the 25 states as they are; Rodas4 with the augmented
system's Jacobian (exact diagonal blocks, the coupling ``d(J Phi)/dx`` by central
differences of the analytic ``J``), i.e. the simultaneous corrector, which keeps
Rodas4's order for the sensitivities as well as for the state (a block-diagonal
Jacobian would make it a W-method of lower order).

References
----------
.. [1] E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential Equations I*,
   Section I.14 (variational equations), 2nd ed., Springer 1993.
.. [2] T. Maly, L. R. Petzold, "Numerical methods and software for sensitivity
   analysis of differential-algebraic systems", Appl. Numer. Math. 20 (1996) 57-79
   (simultaneous corrector).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from oilwhirl.errors import InputError, StepLimitError, StepSizeError, TrajectoryContactError
from oilwhirl.model.case import Case, Controller
from oilwhirl.model.options import DEFAULT_ATOL, DEFAULT_RTOL, check_tolerance
from oilwhirl.results.base import ComparableResult
from oilwhirl.solvers.integrators import (
    CONTACT,
    DONE,
    MAX_STEPS,
    METHODS,
    N_STATS,
    S_ACCEPTED,
    S_REJECTED,
    compile_kernels,
    integrate_chunk,
)
from oilwhirl.systems.protocol import RotorSystem
from oilwhirl.systems.rigid import system_for
from oilwhirl.systems.variational import (
    augmented_size,
    initial_augmented_state,
    split_augmented_state,
)

__all__ = ["Variational", "explicit_method", "explicit_step_limit", "integrate_system",
           "integrate_variational", "monodromy"]


@dataclass(frozen=True, eq=False)
class Variational(ComparableResult):
    """The end of a trajectory with its sensitivities (SI units).

    Attributes
    ----------
    t_end : float
        s.
    state : ndarray, shape (n,)
        x(t_end), n the system's size (the rigid rotor: (q_y, q_z, v_y, v_z)).
    phi : ndarray, shape (n, n)
        d x(t_end) / d x(0).
    d_state_d_speed : ndarray, shape (n,)
        d x(t_end) / d omega, per rad/s (the speed held at omega over the run).
    trace_integral : float
        The integral of tr J over the run.
    liouville_error : float
        ``|det Phi - exp(trace_integral)|`` over ``exp(trace_integral) + rtol prod_i
        |Phi_i|`` (Liouville's formula; the second term is what the rows of ``phi``, each
        known to about rtol, can resolve of a determinant: a strongly contracting film
        mode makes ``exp(trace_integral)`` far smaller than that).
    steps, rejected_steps : int
    method : str
    sample_times : ndarray, shape (k,)
        s: ``k`` uniform instants of ``[0, t_end)`` at which the trajectory was sampled
        from the same integration's dense output (none unless asked for).
    samples : ndarray, shape (k, n)
        The state at those instants.
    """

    t_end: float
    state: np.ndarray
    phi: np.ndarray
    d_state_d_speed: np.ndarray
    trace_integral: float
    liouville_error: float
    steps: int
    rejected_steps: int
    method: str
    sample_times: np.ndarray = field(default_factory=lambda: np.zeros(0))
    samples: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))


def integrate_variational(case: Case, speed: float, initial: np.ndarray, t_end: float, *,
                          control: Controller | None = None, method: str = "dp5",
                          rtol: float = DEFAULT_RTOL, atol: float = DEFAULT_ATOL,
                          max_steps: int = 10_000_000, phase: float = 0.0) -> Variational:
    """Integrate the rotor from ``initial`` over ``[0, t_end]`` with its variational
    equations, the unbalance at angle ``phase`` (rad) at the start (an arc that starts
    later in the period, for multiple shooting).

    Raises
    ------
    SimulationError
        The journal reaches the shell, the step size collapses or the steps run out.
    """
    if method not in METHODS:
        raise InputError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    if not (math.isfinite(t_end) and t_end > 0):
        raise InputError(f"t_end must be a positive finite time, got {t_end!r}")
    rtol = check_tolerance("rtol", rtol)
    atol = check_tolerance("atol", atol)
    return integrate_system(system_for(case, control), speed, initial, t_end, method=method,
                            rtol=rtol, atol=atol, max_steps=max_steps, phase=phase)


def integrate_system(system: RotorSystem, speed: float, initial: np.ndarray, t_end: float, *,
                     method: str, rtol: float, atol: float, max_steps: int = 10_000_000,
                     phase: float = 0.0, samples: int = 0) -> Variational:
    """:func:`integrate_variational` on any system, options already checked; with
    ``samples`` > 0 the trajectory is also sampled at that many uniform instants of
    ``[0, t_end)`` from the same integration (the orbit of a shooting, never integrated
    a second time)."""
    n = system.size
    x0 = np.asarray(initial, dtype=float).reshape(n)
    p = system.parameters(speed, phase=phase)
    atol_x, w_x, eatol = system.error_control(speed, atol)
    scale = atol_x / atol  # per-component size of the state, so Phi_ij ~ scale_i/scale_j
    atol_vec = np.concatenate([atol_x, (atol * scale[:, None] / scale[None, :]).ravel(),
                               atol * scale / max(speed, 1.0), [atol]])
    size = augmented_size(n)
    weights = np.zeros((w_x.shape[0], size))
    weights[:, :n] = w_x
    y0 = initial_augmented_state(x0)
    stats = np.zeros(N_STATS, dtype=np.int64)
    compile_kernels((method,))
    t_out = np.arange(samples) * (float(t_end) / samples) if samples else np.zeros(0)
    y_out = np.empty((t_out.size, size))
    status, t, y, h, _i, _j = integrate_chunk(
        system.variational(with_jacobian=method == "rodas4"), method, p, 0.0, y0,
        float(t_end), h0=0.0,
        hmax=math.inf, rtol=rtol, atol=atol_vec, error_weights=weights, error_atol=eatol,
        t_out=t_out, y_out=y_out,
        yp_out=np.empty_like(y_out), i_out=0, step_t=np.zeros(0),
        step_y=np.zeros((0, size)), i_step=0, max_steps=max_steps,
        contact_ratio=1.0 - 1e-9, stats=stats)
    if status != DONE:
        where = f"the variational equations stopped at t = {t:.9g} s"
        if status == CONTACT:
            raise TrajectoryContactError(f"{where}: the journal touches the shell", time=t)
        if status == MAX_STEPS:
            raise StepLimitError(f"{where}: the step limit was reached", time=t)
        raise StepSizeError(f"{where}: the step size collapsed to {h:.3g} s", time=t)
    state, phi, sensitivity, tau = split_augmented_state(y, n)
    det = float(np.linalg.det(phi))
    resolvable = rtol * float(np.prod(np.linalg.norm(phi, axis=1)))
    return Variational(
        t_end=float(t_end), state=state, phi=phi, d_state_d_speed=sensitivity,
        trace_integral=tau,
        liouville_error=abs(det - math.exp(tau)) / (math.exp(tau) + resolvable),
        steps=int(stats[S_ACCEPTED]), rejected_steps=int(stats[S_REJECTED]), method=method,
        sample_times=t_out, samples=y_out[:, :n].copy())


_EXPLICIT_EVALUATIONS_PER_PERIOD = 120_000
"""Above this many right-hand-side evaluations of an explicit method in one period of a
4-state system the orbit is stiff (dp5's 20 000 steps, DOP853's 10 000): "auto" takes
rodas4. For n states the limit is n / 4 times as many: a Rodas4 step of the variational
equations costs about n / 4 times what it costs the rigid rotor relative to an explicit
step (the Jacobian's n + 1 directions), and a flexible rotor's orbit near the shell takes
~20 000 dp5 steps per period with either method (its bending and local modes must be
followed, not only damped), where dp5 is 10 times cheaper (24 states)."""

_STAGES = {"dp5": 6, "dop853": 12}

RODAS4_STEP_COST = 4
"""A Rodas4 step of the variational equations against an explicit one, about (one
period at 733 rad/s, rtol 1e-9, measured 2026-12-18): 2.3-3.4 for the rigid rotor, 4-8.4
for the Jeffcott rotor, 3.4-4.8 for a beam rotor against DOP853's step."""


def _explicit_step_limit(method: str, n: int) -> int:
    return _EXPLICIT_EVALUATIONS_PER_PERIOD // _STAGES[method] * max(1, n // 4)


def explicit_step_limit(system: RotorSystem) -> int:
    """The steps of :func:`explicit_method` beyond which "auto" suspects stiffness on
    ``system`` (:data:`_EXPLICIT_EVALUATIONS_PER_PERIOD`)."""
    return _explicit_step_limit(explicit_method(system), system.size)


def explicit_method(system: RotorSystem) -> str:
    """The explicit integrator "auto" tries first on ``system``: its ``explicit_method``
    if it names one, else dp5. Measured per rotor model (the corpus of
    ``tests/real_rotors.py``, one Floquet shooting at 400 and 800 rad/s): a beam rotor's
    orbit is accuracy-bound (its bending modes must be followed), where DOP853 takes 4-5
    times fewer steps than dp5 at the shooting's 1e-9 and 1.4-2.1 times less time; the
    rigid, tilting and Jeffcott rotors' are bound by the film's stiffness, where dp5's
    cheaper step does as well or up to 1.2 times better."""
    method = getattr(system, "explicit_method", "dp5")
    return method if method in _STAGES else "dp5"


def monodromy(system: RotorSystem, speed: float, x0: np.ndarray, period: float, method: str,
              rtol: float, atol: float, phase: float = 0.0, samples: int = 0,
              explicit_steps: int | None = None) -> Variational:
    """The variational equations of ``system`` over one period (or one arc of it,
    starting at the unbalance angle ``phase``), sampled at ``samples`` instants.

    "auto" tries :func:`explicit_method` within ``explicit_steps`` steps (default: the
    stiffness limit, :func:`explicit_step_limit`). Where it runs out, rodas4 races it
    over the arc it covered, in :data:`RODAS4_STEP_COST` times fewer steps (what a step
    costs more): rodas4 integrates the period if it covers the arc in those, else the
    explicit method does, without a limit. A stiff orbit goes to rodas4 at once; one
    whose explicit steps are bound by accuracy, not stability, stays explicit (a
    Jeffcott rotor in grooved bearings, its whirl cycle at e/c 0.96: rodas4 290 000
    steps and 33 s a period, dp5 125 000 and 3.2 s). Deterministic: steps are compared,
    not times."""
    if method != "auto":
        return integrate_system(system, speed, x0, period, method=method, rtol=rtol,
                                atol=atol, phase=phase, samples=samples)
    explicit = explicit_method(system)
    limit = explicit_steps or explicit_step_limit(system)
    try:
        return integrate_system(system, speed, x0, period, method=explicit, rtol=rtol,
                                atol=atol, max_steps=limit, phase=phase, samples=samples)
    except StepLimitError as exc:
        covered = float(exc.time or 0.0)
    try:
        if covered > 0.0:
            integrate_system(system, speed, x0, covered, method="rodas4", rtol=rtol,
                             atol=atol, max_steps=max(1, limit // RODAS4_STEP_COST),
                             phase=phase)
        stiff = True
    except StepLimitError:
        stiff = False
    return integrate_system(system, speed, x0, period, method="rodas4" if stiff else explicit,
                            rtol=rtol, atol=atol, phase=phase, samples=samples)
