"""Nonlinear transient response (eq. 2 with eqs. 7–13), with a controller switch-off.

The run is split into phases by a schedule of shell laws in time: by default the law
given (``control``) from t = 0 to ``switch_off_at``, then fixed shells to ``t_end``; in
general any ``schedule`` of (start time, law), e.g. a controller switched back on into a
developed whirl. At the switch-off instant the journal's
position and velocity are continuous, but the shells jump from ``-kp q - kd v`` to 0, so
the relative displacement ``d`` and velocity ``u`` that the film sees jump too: the
integrator stops exactly there and restarts from the same journal state with the new law.
Samples at ``t >= switch_off_at`` belong to the phase after it.

Each phase is integrated in chunks of simulated time by a compiled integrator
(:mod:`oilwhirl.solvers.integrators`), so that progress can be reported and a failure keeps
everything computed before it.
"""

from __future__ import annotations

import itertools
import math
import numbers
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from oilwhirl.analyses.equilibrium import find_equilibrium
from oilwhirl.errors import InputError
from oilwhirl.interrupt import deferred_interrupt
from oilwhirl.model.case import Case, Controller
from oilwhirl.model.options import (
    DEFAULT_ATOL,
    DEFAULT_MAX_STEPS,
    DEFAULT_RTOL,
    DEFAULT_SAMPLES_PER_PERIOD,
    check_tolerance,
    is_real_number,
)
from oilwhirl.resources import available_memory, format_bytes
from oilwhirl.results.status import Status as ResultStatus
from oilwhirl.results.transient import PhaseStats, Simulation
from oilwhirl.solvers.integrators import (
    CONTACT,
    DONE,
    MAX_STEPS,
    N_STATS,
    S_ACCEPTED,
    S_CONTACT_REJECTS,
    S_NFEV,
    S_NJEV,
    S_NLU,
    S_REJECTED,
    STEP_BUFFER_FULL,
    Status,
    compile_kernels,
    integrate_chunk,
    system_derivatives,
)
from oilwhirl.solvers.integrators import METHODS as INTEGRATORS
from oilwhirl.systems.kinematics import shell_motion
from oilwhirl.systems.rigid import system_for

__all__ = [
    "DEFAULT_ATOL",
    "DEFAULT_RTOL",
    "METHODS",
    "PhaseStats",
    "Simulation",
    "auto_method",
    "check_tolerance",
    "simulate",
]

METHODS = ("auto", *INTEGRATORS)
CONTACT_RATIO = 1.0 - 1e-9
"""The run stops when the accepted solution has |d|/c >= this (journal on the shell)."""


AUTO_STIFFNESS_RATIO = 100.0
"""``auto`` takes dp5 while the fastest film mode is slower than this many times omega."""


def auto_method(control: Controller, speed: float, case: Case | None = None) -> str:
    """The integrator ``method="auto"`` starts a phase with, for one shell law at one
    speed (on ``case``, whose bearings may have laws of their own).

    Without a derivative gain the film damping ``B`` acts on the rotor's own 0.78 kg and
    grows without bound towards the shell: the equations are stiff, and the L-stable
    Rodas4 takes 10 to 1000 times fewer steps than an explicit method (measured in
    ``benchmarks/bench_transient.py``). A derivative gain adds the mass ``2 kd B``, which
    caps the fastest film mode at ``(1 + kp) / kd`` whatever ``B`` is; while that is below
    ``AUTO_STIFFNESS_RATIO`` times the speed, Dormand–Prince 5(4) (the paper's method) is
    cheaper per step and takes about as few. Every bearing must be so: one whose own law
    (``[[bearing]]`` ``law``) has no derivative gain keeps its film stiff, whatever the
    law of the phase (a Jeffcott rotor with one bearing under its own P law and the
    other under PD ran dp5 into its 50 M step limit)."""
    laws = [b.control or control for b in case.bearings] if case is not None else []
    for law in laws or [control]:
        if not (law.kd > 0.0 and (1.0 + law.kp) / law.kd < AUTO_STIFFNESS_RATIO * speed):
            return "rodas4"
    return "dp5"


AUTO_PROBE = 1.0
"""Where ``auto`` starts a phase with rodas4, it hands the next chunk to dp5 when the
Rodas4 steps of the chunk just integrated times the largest modulus of the Jacobian's
eigenvalues (at its samples) stay below this: dp5 is then stable at those steps (its
region reaches about 3.3 along the negative real axis) and, of higher order, takes as
few or fewer where it is not stiff."""
RODAS4_TRANSIENT_STEP_COST = 1.5
"""A Rodas4 step of a transient against a dp5 step, about (measured 2026-12-24 over the
corpus of ``tests/real_rotors.py``: 1.2 for a grooved film, whose force is most of
either step, 1.6 for the paper's rotor, 2.2 for a beam rotor). A dp5 chunk gets this
many times the steps Rodas4 took per second in its last chunk; where it needs more, the
film has become stiff, and Rodas4 takes over at the step where dp5 ran out."""
_BACKOFF_MAX = 64
"""Chunks at most that rodas4 keeps a phase after dp5 lost it, before dp5 is tried
again (doubling from one after each loss)."""
_PROBE_WAIT_MAX = 8
"""Chunks at most between two probes of a phase found stiff (doubling from one after
each): a probe costs about 0.13 ms a state (the Jacobian and its eigenvalues), 12 % of
the paper's 40 s run when made after each of its 120 chunks, 1 % so."""


CHUNK_STEPS = 100_000
"""At most this many steps per compiled call, so that Ctrl-C and progress are prompt."""
SOLVED_FILM_CHUNK_STEPS = 50
"""The same for a rotor with a film solved at every evaluation (``forces = "direct"``,
about 2 ms each: 50 steps are a second, where 100 000 were 20 minutes of waiting for a
Ctrl-C)."""


def chunk_steps(case: Case) -> int:
    """The most steps of one compiled call for ``case``'s films."""
    bearings = case.bearings or (case.bearing,)
    solved = any(b.is_film and b.forces == "direct" for b in bearings)
    return SOLVED_FILM_CHUNK_STEPS if solved else CHUNK_STEPS
BYTES_PER_SAMPLE = 260
"""Memory one output sample takes through the run and its analysis (state, derivative,
film and shell outputs, masks), measured; used to refuse runs that cannot fit."""


def _check_positive(name: str, value: float) -> float:
    if not (is_real_number(value) and math.isfinite(value) and value > 0):
        raise InputError(f"{name} must be a positive finite number, got {value!r}")
    return float(value)


def output_samples(t_end: float, speed: float, samples_per_period: int,
                   output_dt: float | None) -> int:
    """Number of samples on the uniform output grid of a run (0 to t_end inclusive)."""
    dt = output_dt if output_dt is not None else 2 * math.pi / speed / samples_per_period
    return max(1, round(t_end / dt)) + 1


_MEMORY_HINT = ("lower t_end or samples_per_period (--t-end, --samples-per-period), or use "
                "a coarser output_dt")


def check_memory(n_samples: int, lower: str = _MEMORY_HINT) -> None:
    """InputError unless ``n_samples`` output samples fit in memory; ``lower`` says
    which options make the run smaller."""
    need = n_samples * BYTES_PER_SAMPLE
    have = available_memory()
    if need > 0.8 * have:
        raise InputError(
            f"the output grid would hold {n_samples:.4g} samples, about "
            f"{format_bytes(need)} in memory, but {format_bytes(have)} is available; "
            f"{lower}")


def _output_grid(t_end: float, speed: float, samples_per_period: int,
                 output_dt: float | None) -> np.ndarray:
    """Uniform grid from 0 to t_end inclusive; the step is nudged so that t_end is on it."""
    return np.linspace(0.0, t_end, output_samples(t_end, speed, samples_per_period,
                                                  output_dt))


def _check_schedule(case: Case, t_end: float, control: Controller | None,
                    switch_off_at: float | None,
                    schedule: Sequence[tuple[float, Controller]] | None
                    ) -> list[tuple[float, Controller]]:
    """The schedule as [(start, law), ...], from either form, checked."""
    if schedule is not None:
        if control is not None or switch_off_at is not None:
            raise InputError("give either schedule or control/switch_off_at, not both")
        events = [(float(t), law) for t, law in schedule]
        if not events or events[0][0] != 0.0:
            raise InputError("a schedule starts at t = 0")
        for (ta, _a), (tb, _b) in itertools.pairwise(events):
            if not tb > ta:
                raise InputError(f"schedule times must increase, got {ta:g} then {tb:g}")
        for t, law in events:
            if not isinstance(law, Controller):
                raise InputError(f"schedule entry at {t:g} s: expected a Controller, got "
                                 f"{law!r}")
            if not (math.isfinite(t) and t < t_end):
                raise InputError(f"schedule time {t:g} s must lie in [0, t_end = "
                                 f"{t_end:g} s)")
        return events
    control = case.control if control is None else control
    if switch_off_at is None:
        return [(0.0, control)]
    switch_off_at = float(switch_off_at)
    if not (math.isfinite(switch_off_at) and 0.0 < switch_off_at < t_end):
        raise InputError(f"switch-off time must lie in (0, t_end = {t_end:g} s), "
                         f"got {switch_off_at!r}")
    if control.law == "none":
        raise InputError("switching off needs a controller: the law before switch-off "
                         "is 'none'")
    return [(0.0, control), (switch_off_at, Controller.none())]


def _initial_state(case: Case, speed: float, control: Controller,
                   initial: np.ndarray | None) -> np.ndarray:
    model = system_for(case, control)
    if initial is None:
        eq = find_equilibrium(case.with_control(control), speed)
        x = model.static_state(eq)
        return np.r_[x, np.zeros_like(x)]
    y0 = np.asarray(initial, dtype=float).ravel()
    if y0.size != model.size or not np.all(np.isfinite(y0)):
        what = ("(q_y, q_z, v_y, v_z)" if model.size == 4 else
                "(the stations' positions, then their velocities)")
        raise InputError(f"initial state must be {model.size} finite numbers {what}")
    return y0


def _stop_message(status: int, t: float, h: float, eps: float, max_steps: int,
                  method: str) -> str:
    if status == CONTACT:
        return (f"journal touches the shell at t = {t:.9g} s (eccentricity ratio "
                f"{eps:.10f}); results up to that time are kept")
    if status == MAX_STEPS:
        hint = (f"; {method} is limited by stability where the film is stiff: method "
                "'rodas4' is the method for this ('auto' starts with dp5 only where "
                "every bearing's derivative gain keeps its film slow)"
                if method in ("dp5", "dop853") else "")
        return (f"step limit of {max_steps} steps per phase reached at t = {t:.9g} s "
                f"(raise it with --max-steps / max_steps){hint}")
    near = ("; the orbit has run into the shell, where the film's force outgrows any "
            "step: a lower contact_ratio (--contact-ratio) ends such a run as contact"
            if eps > 0.9999 else "")
    return (f"step size collapsed to {h:.3g} s at t = {t:.9g} s (eccentricity ratio "
            f"{eps:.6f}){near}")


@dataclass(frozen=True)
class _PhaseRun:
    """What integrating one interval of the schedule gave."""

    t: np.ndarray
    y_out: np.ndarray
    yp_out: np.ndarray
    y: np.ndarray
    h: float
    status: int
    interrupted: bool
    stats: PhaseStats


@dataclass
class _AutoSwitch:
    """``auto``'s integrator chunk by chunk within a phase that it starts with rodas4:
    dp5 where the chunk just integrated says it is not stiff (:data:`AUTO_PROBE`),
    rodas4 again from where dp5 runs out of the steps Rodas4 would have cost
    (:data:`RODAS4_TRANSIENT_STEP_COST`), and dp5 tried again only after a wait that
    doubles with each loss; a probe that finds the film stiff waits for the next one the
    same way (:data:`_PROBE_WAIT_MAX`). Decided by step counts and eigenvalues, not
    times: a rerun takes the same steps."""

    system: Any
    p: np.ndarray
    method: str = "rodas4"
    rodas4_rate: float = 0.0
    """Accepted Rodas4 steps per simulated second in its last chunk."""
    wait: int = 1
    """Rodas4 chunks to wait after dp5's next loss."""
    probe_wait: int = 1
    """Rodas4 chunks to wait after the next probe that finds the film stiff."""
    backoff: int = 0
    """Rodas4 chunks still to wait before the next probe."""
    steps: dict[str, int] = field(default_factory=lambda: {"rodas4": 0, "dp5": 0})

    def race(self, t: float, stop: float) -> int | None:
        """The steps dp5 may take from ``t`` to ``stop`` (None while rodas4 runs)."""
        if self.method != "dp5":
            return None
        return max(1, math.ceil(RODAS4_TRANSIENT_STEP_COST * self.rodas4_rate * (stop - t)))

    def after(self, t0: float, t1: float, accepted: int, lost: bool,
              samples: list[tuple[float, np.ndarray]] | None) -> None:
        """Account a chunk from ``t0`` to ``t1`` and choose the next one's method from
        its ``samples`` (None: the phase stops here); ``lost``: dp5 ran out of its
        race's steps."""
        self.steps[self.method] += accepted
        if samples is None:
            return
        if self.method == "dp5":
            if lost:
                self.method, self.backoff = "rodas4", self.wait
                self.wait = min(2 * self.wait, _BACKOFF_MAX)
            else:
                self.wait = 1
            return
        if accepted == 0 or not t1 > t0:
            return
        self.rodas4_rate = accepted / (t1 - t0)
        if self.backoff > 0:
            self.backoff -= 1
        elif (t1 - t0) / accepted * self._radius(samples) < AUTO_PROBE:
            compile_kernels(("dp5",))
            self.method, self.probe_wait = "dp5", 1
        else:
            self.backoff = self.probe_wait
            self.probe_wait = min(2 * self.probe_wait, _PROBE_WAIT_MAX)

    def _radius(self, samples: list[tuple[float, np.ndarray]]) -> float:
        """The largest modulus of the Jacobian's eigenvalues at the states given."""
        n = self.system.size
        jac, dfdt = np.zeros((n, n)), np.zeros(n)
        radius = 0.0
        for t, y in samples:
            self.system.jacobian(t, np.ascontiguousarray(y), self.p, jac, dfdt)
            if not np.all(np.isfinite(jac)):
                return math.inf
            radius = max(radius, float(np.abs(np.linalg.eigvals(jac)).max()))
        return radius

    @property
    def split(self) -> tuple[tuple[str, int], ...]:
        """Each method's accepted steps, in the order first used, where the phase used
        both; empty where it used one."""
        used = tuple((m, k) for m, k in self.steps.items() if k > 0)
        return used if len(used) > 1 else ()

    @property
    def label(self) -> str:
        """The methods the phase used, in the order first used ("rodas4+dp5")."""
        return "+".join(m for m, k in self.steps.items() if k > 0) or self.method


_PROBE_SAMPLES = 3
"""Output samples of a chunk at which :class:`_AutoSwitch` evaluates the Jacobian,
besides its last state."""


def _chunk_samples(t_out: np.ndarray, y_out: np.ndarray, i0: int, i1: int, t: float,
                   y: np.ndarray) -> list[tuple[float, np.ndarray]]:
    """Up to :data:`_PROBE_SAMPLES` output samples of rows ``[i0, i1)``, evenly
    spaced, and the chunk's last state: where the orbit is in its period is arbitrary
    at each, and over the chunks that a phase probes they cover it."""
    if i1 <= i0:
        return [(t, y)]
    rows = np.unique(np.linspace(i0, i1 - 1, _PROBE_SAMPLES).astype(int))
    return [*((float(t_out[k]), y_out[k]) for k in rows), (t, y)]


def _run_phase(system: Any, p: np.ndarray, law: Controller, ta: float, tb: float,
               y: np.ndarray, grid: tuple[np.ndarray, np.ndarray, np.ndarray], *,
               error_control: tuple[np.ndarray, np.ndarray, np.ndarray], method: str,
               output: str, rtol: float, chunk: float, max_steps: int, contact: float,
               sigint: Any, progress: Callable[[float, float], None] | None,
               t_end: float, switch: _AutoSwitch | None = None,
               steps_per_call: int = CHUNK_STEPS) -> _PhaseRun:
    """Integrate one interval in chunks (of simulated time and of steps), writing the
    dense output into ``grid`` (or collecting every step), until ``tb``, a stop, or
    Ctrl-C between chunks; ``switch`` chooses the method of each chunk (``auto``)."""
    atol_vec, err_w, err_atol = error_control
    t_out, y_out, yp_out = grid
    stats = np.zeros(N_STATS, dtype=np.int64)
    i_out, h, t = 0, 0.0, ta
    status = DONE
    wall = time.perf_counter()
    n = y.size
    if output == "steps":
        t_out = np.array([ta])  # the phase's first state, then every accepted step
        y_out, yp_out = np.empty((1, n)), np.empty((1, n))
        step_t, step_y = np.empty(65_536), np.empty((65_536, n))
    else:
        step_t, step_y = np.zeros(0), np.zeros((0, n))
    step_parts: list[tuple[np.ndarray, np.ndarray]] = []
    i_step = 0
    interrupted = False
    while True:
        stop = min(tb, t + chunk)
        if tb - stop <= 1e-12 * max(abs(tb), chunk):  # no sliver of rounding left over
            stop = tb
        left = max_steps - int(stats[S_ACCEPTED] + stats[S_REJECTED])
        budget = min(left, steps_per_call)
        race = switch.race(t, stop) if switch is not None else None
        raced = False
        if race is not None and race < budget:
            budget, raced = race, True
        t_chunk, accepted, i_chunk = t, int(stats[S_ACCEPTED]), i_out
        status, t, y, h, i_out, i_step = integrate_chunk(
            system, method if switch is None else switch.method, p, t, y, stop, h0=h,
            hmax=math.inf, rtol=rtol, atol=atol_vec, error_weights=err_w,
            error_atol=err_atol, t_out=t_out, y_out=y_out, yp_out=yp_out, i_out=i_out,
            step_t=step_t, step_y=step_y, i_step=i_step, max_steps=budget,
            contact_ratio=contact, stats=stats)
        if status == MAX_STEPS and budget < left:  # the chunk's budget, not the run's
            status = DONE
        if switch is not None:
            switch.after(t_chunk, t, int(stats[S_ACCEPTED]) - accepted, raced and t < stop,
                         _chunk_samples(t_out, y_out, i_chunk, i_out, t, y)
                         if status == DONE else None)
        interrupted = sigint.requested
        if progress is not None and not interrupted:
            try:
                progress(t, t_end)
            except KeyboardInterrupt:
                interrupted = True
        buffer_full = status == STEP_BUFFER_FULL
        if output == "steps" and i_step > 0 and (
                interrupted or status != DONE or stop >= tb or buffer_full):
            step_parts.append((step_t[:i_step].copy(), step_y[:i_step].copy()))
            i_step = 0
        if buffer_full:
            status = DONE
        if interrupted or status != DONE or (stop >= tb and t >= tb):
            break
    if output == "steps":
        t_out = np.concatenate([t_out[:i_out], *(st for st, _sy in step_parts)])
        y_out = np.concatenate([y_out[:i_out], *(sy for _st, sy in step_parts)])
        yp_out = np.empty_like(y_out)
        system_derivatives(system, t_out, y_out, p, yp_out)
        i_out = t_out.size
    wall = time.perf_counter() - wall
    name = ResultStatus.INTERRUPTED if interrupted else Status(status).label
    phase_stats = PhaseStats(
        control=law, method=method if switch is None else switch.label, t_start=ta,
        t_end=t, status=name,
        accepted_steps=int(stats[S_ACCEPTED]), rejected_steps=int(stats[S_REJECTED]),
        rhs_evaluations=int(stats[S_NFEV]), jacobian_evaluations=int(stats[S_NJEV]),
        lu_decompositions=int(stats[S_NLU]), contact_rejections=int(stats[S_CONTACT_REJECTS]),
        wall_time_s=wall, steps_by_method=() if switch is None else switch.split)
    return _PhaseRun(t=t_out[:i_out], y_out=y_out[:i_out], yp_out=yp_out[:i_out], y=y, h=h,
                     status=status, interrupted=interrupted, stats=phase_stats)


def _eccentricity(equations: Any, y: np.ndarray, p: np.ndarray) -> float:
    """The films' largest eccentricity ratio at state ``y`` (the system's gap)."""
    return float(equations.gap(np.ascontiguousarray(y), p))


def _switch_on_contact(model: Any, law: Controller, ta: float, y: np.ndarray,
                       p: np.ndarray) -> str:
    j, half = model.journals[0], y.size // 2
    qy, qz, _vy, _vz = shell_motion(law.kp, law.kd, y[j], y[j + 1], y[half + j],
                                    y[half + j + 1], 0.0, 0.0)
    eps = _eccentricity(model.equations(), y, p)
    return (f"switching {law.label} on at t = {ta:.9g} s would move the shells by "
            f"{math.hypot(qy, qz) * 1e6:.4g} um, further than the clearance allows: the "
            f"journal would be on the shell (eccentricity ratio {eps:.4g});"
            " results up to that time are kept")


def _check_ramp(speed: float, t_end: float, acceleration: object, initial_phase: object
                ) -> tuple[float, float]:
    for name, value in (("acceleration", acceleration), ("initial_phase", initial_phase)):
        if not (isinstance(value, numbers.Real) and math.isfinite(float(value))):
            raise InputError(f"{name} must be a finite number, got {value!r}")
    alpha = float(acceleration)  # type: ignore[arg-type]
    if not speed + alpha * t_end > 0.0:
        raise InputError(f"the speed ramp {speed:g} rad/s {alpha:+g} rad/s^2 x t reaches "
                         f"{speed + alpha * t_end:g} rad/s by t_end = {t_end:g} s: the speed "
                         "must stay positive (a film needs rotation)")
    return alpha, float(initial_phase)  # type: ignore[arg-type]


def simulate(case: Case, speed: float, *, t_end: float, control: Controller | None = None,
             switch_off_at: float | None = None, initial: np.ndarray | None = None,
             method: str = "auto", rtol: float = DEFAULT_RTOL, atol: float = DEFAULT_ATOL,
             samples_per_period: int = DEFAULT_SAMPLES_PER_PERIOD, output_dt: float | None = None,
             output: str = "grid", chunk: float = 0.25, max_steps: int = DEFAULT_MAX_STEPS,
             contact_ratio: float | None = None,
             schedule: Sequence[tuple[float, Controller]] | None = None,
             acceleration: float = 0.0, initial_phase: float = 0.0,
             progress: Callable[[float, float], None] | None = None,
             memory_hint: str = _MEMORY_HINT) -> Simulation:
    """Integrate the nonlinear equations of motion of the rotor.

    Parameters
    ----------
    case : Case
    speed : float
        Rotor angular speed omega at t = 0, rad/s.
    t_end : float
        End of the run, s.
    acceleration : float
        d omega / dt, rad/s^2: a linear speed ramp ``omega(t) = speed + acceleration t``
        (a run-up, or a run-down when negative; :mod:`oilwhirl.analyses.runup`). The unbalance
        phase is the integral of the speed and its force includes the angular-acceleration
        term; the film sees the instantaneous speed. The speed must stay positive.
    initial_phase : float
        Unbalance phase at t = 0, rad (to continue a run without a jump in its force).
    control : Controller, optional
        Shell law from t = 0 (default: the case's).
    switch_off_at : float, optional
        Time in (0, t_end) when the controller is switched off (shells fixed after it).
    schedule : sequence of (float, Controller), optional
        The law in force from each start time on, instead of ``control`` and
        ``switch_off_at``: the first entry starts at 0, the times increase and stay below
        ``t_end``. ``[(0, pd), (10, Controller.none()), (20, pd)]`` switches a PD law off
        at 10 s and on again at 20 s. Switching on where the shells would have to jump
        further than the clearance allows ends the run with status "contact".
    initial : array_like, shape (4,), optional
        (q_y, q_z, v_y, v_z) at t = 0 in m and m/s. Default: the static equilibrium of the
        law in force at t = 0, at rest.
    method : {"auto", "dp5", "dop853", "rodas4"}
        "dp5" is the paper's Dormand–Prince 5(4); "dop853" Hairer's Dormand–Prince
        8(5,3), fewer steps at tight tolerances where the film is not stiff; "rodas4" the
        L-stable Rosenbrock method. "auto" chooses per phase (:func:`auto_method`): dp5
        while a derivative gain keeps the film modes slow, rodas4 otherwise.
    rtol : float
        Relative tolerance of the local error, in [1e-13, 1e-2].
    atol : float
        Absolute tolerance in clearances, in [1e-13, 1e-2]: the film's relative
        displacement is held to ``atol c`` and the journal's state to that divided by
        the controller's kinematic gain (:func:`~oilwhirl.systems.rigid.rotor_error_control`).
    samples_per_period : int
        Output samples per revolution on the uniform grid (ignored if ``output_dt``); for
        a ramp, per revolution at the highest speed of the run.
    output_dt : float, optional
        Output sampling interval, s. Either way the grid is uniform from 0 to ``t_end``
        inclusive, its step nudged (by less than half a step over the run) to fit.
    output : {"grid", "steps"}
        "grid": samples on the uniform grid (dense output; needed for spectra).
        "steps": one sample at every accepted step (and at t = 0).
    chunk : float
        Simulated time integrated per compiled call at most, s (progress granularity);
        a call also ends after ``CHUNK_STEPS`` steps.
    max_steps : int
        Step budget per phase: accepted plus rejected steps.
    contact_ratio : float, optional
        The run stops on contact when an accepted state has |d|/c at or above this
        (default ``CONTACT_RATIO`` = 1 - 1e-9).
    progress : callable, optional
        Called as ``progress(t_reached, t_end)`` after each chunk.
    memory_hint : str
        What to lower when the output would not fit in memory, in the caller's words
        (its option names), for the error.

    Returns
    -------
    Simulation
        ``status`` says whether the run finished; a run that ends on contact, or is
        interrupted (Ctrl-C, handled between chunks), keeps every sample up to there.

    Raises
    ------
    InputError
        A bad parameter, or an output grid that cannot fit in memory.
    """
    speed = _check_positive("speed", speed)
    t_end = _check_positive("t_end", t_end)
    acceleration, initial_phase = _check_ramp(speed, t_end, acceleration, initial_phase)
    top_speed = max(speed, speed + acceleration * t_end)
    rtol = check_tolerance("rtol", rtol)
    atol = check_tolerance("atol", atol)
    output_dt, chunk, contact = _check_options(output, method, samples_per_period,
                                               max_steps, output_dt, chunk, contact_ratio)
    events = _check_schedule(case, t_end, control, switch_off_at, schedule)
    control = next((law for _t, law in events if law.law != "none"), events[0][1])
    switch_off_at = next((t for t, law in events[1:] if law.law == "none"), None)
    n_grid = output_samples(t_end, top_speed, int(samples_per_period), output_dt)
    if output == "grid":
        check_memory(n_grid, lower=memory_hint)
    y0 = _initial_state(case, speed, events[0][1], initial)
    t_grid = _output_grid(t_end, top_speed, int(samples_per_period), output_dt)
    phases_spec = [(ta, tb, law) for (ta, law), (tb, _next) in
                   zip(events, [*events[1:], (t_end, events[-1][1])], strict=True)]
    compile_start = time.perf_counter()
    system = system_for(case).equations()
    compile_kernels(tuple(sorted({method if method != "auto"
                                  else auto_method(law, top_speed, case)
                                  for _ta, _tb, law in phases_spec})))
    compile_time = time.perf_counter() - compile_start
    run = _Phases(t_grid=t_grid, ys=np.empty((t_grid.size, system.size)),
                  yps=np.empty((t_grid.size, system.size)), y=y0,
                  message=f"reached t = {t_end:g} s")
    with deferred_interrupt() as sigint:
        for k, (ta, tb, law) in enumerate(phases_spec):
            i0 = int(np.searchsorted(t_grid, ta, side="left"))
            last_phase = k == len(phases_spec) - 1
            i1 = int(np.searchsorted(t_grid, tb, side="right" if last_phase else "left"))
            model = system_for(case, law)
            p = model.parameters(speed, acceleration=acceleration, phase=initial_phase)
            chosen = method if method != "auto" else auto_method(law, top_speed, case)
            phase_run = _run_phase(
                system, p, law, ta, tb, run.y, (t_grid[i0:i1], run.ys[i0:i1], run.yps[i0:i1]),
                error_control=model.error_control(top_speed, atol), method=chosen,
                output=output, rtol=rtol, chunk=chunk, max_steps=max_steps,
                contact=contact, sigint=sigint, progress=progress, t_end=t_end,
                switch=_AutoSwitch(system, p) if method == "auto" and chosen == "rodas4"
                else None, steps_per_call=chunk_steps(case))
            if not run.record(phase_run, k, p, ta, law, model, system, max_steps):
                break
    t_all, y_all, yp_all, phase, params = run.samples(output)
    rotor = system_for(case)
    shown = rotor.transient_outputs(t_all, y_all, yp_all, params, phase)
    return Simulation(
        case=case, speed=speed, control=control, switch_off_at=switch_off_at, t_end=t_end,
        schedule=tuple(events), t=t_all, **shown, transmitted_force=-shown["film_force"],
        phase=phase, status=run.status, message=run.message, t_reached=run.t_reached,
        rtol=rtol, atol=atol, phases=tuple(run.stats), compile_time_s=compile_time,
        acceleration=acceleration, initial_phase=initial_phase,
        stations=tuple(name for name, _index in rotor.stations), final_state=run.y.copy())


def _check_options(output: str, method: str, samples_per_period: int, max_steps: int,
                   output_dt: float | None, chunk: float, contact_ratio: float | None
                   ) -> tuple[float | None, float, float]:
    """:func:`simulate`'s sampling and solver options checked: the output interval,
    the chunk and the contact ratio as numbers."""
    if output not in ("grid", "steps"):
        raise InputError(f"output must be 'grid' or 'steps', got {output!r}")
    if method not in METHODS:
        raise InputError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    if not (isinstance(samples_per_period, numbers.Integral) and samples_per_period >= 4):
        raise InputError("samples_per_period must be an integer >= 4")
    if not (isinstance(max_steps, numbers.Integral) and max_steps >= 1):
        raise InputError(f"max_steps must be a positive integer, got {max_steps!r}")
    if output_dt is not None:
        output_dt = _check_positive("output_dt", output_dt)
    contact = CONTACT_RATIO if contact_ratio is None else float(contact_ratio)
    if not 0.0 < contact <= 1.0:
        raise InputError(f"contact_ratio must lie in (0, 1], got {contact_ratio!r}")
    return output_dt, _check_positive("chunk", chunk), contact


@dataclass
class _Phases:
    """What :func:`simulate`'s phases produced so far. Grid output: the phases fill
    consecutive rows of one set of arrays ``ys``, ``yps`` (no copies)."""

    t_grid: np.ndarray
    ys: np.ndarray
    yps: np.ndarray
    y: np.ndarray
    message: str
    status: str = "ok"
    t_reached: float = 0.0
    parts: list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]] = field(
        default_factory=list)
    params: list[np.ndarray] = field(default_factory=list)
    stats: list[PhaseStats] = field(default_factory=list)

    def record(self, run: _PhaseRun, k: int, p: np.ndarray, ta: float, law: Controller,
               model: Any, system: Any, max_steps: int) -> bool:
        """Keep phase ``k``'s run; False if the run stops there (interrupted, contact,
        a step-size collapse or the step limit), with its status and message."""
        self.y, self.t_reached = run.y, run.stats.t_end
        self.stats.append(run.stats)
        self.parts.append((run.t, run.y_out, run.yp_out,
                           np.full(run.t.size, k, dtype=np.int64)))
        self.params.append(p)
        if run.interrupted:
            self.status = ResultStatus.INTERRUPTED
            self.message = (f"interrupted at t = {self.t_reached:.9g} s; results up to "
                            "that time are kept")
            return False
        if run.status != DONE:
            self.status = Status(run.status).label
            self.message = _stop_message(run.status, self.t_reached, run.h,
                                         _eccentricity(system, self.y, p), max_steps,
                                         run.stats.method)
            if run.status == CONTACT and k > 0 and self.t_reached == ta and law.law != "none":
                self.message = _switch_on_contact(model, law, ta, self.y, p)
            return False
        return True

    def samples(self, output: str
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Times, states, derivatives, phase of each sample and the phases' parameter
        rows."""
        phase = np.concatenate([part[3] for part in self.parts])
        if output == "grid":  # the filled rows are a prefix of the preallocated arrays
            n = phase.size
            return self.t_grid[:n], self.ys[:n], self.yps[:n], phase, np.array(self.params)
        t, y, yp = (np.concatenate([part[i] for part in self.parts]) for i in range(3))
        return t, y, yp, phase, np.array(self.params)
