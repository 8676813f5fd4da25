"""What every periodic-orbit analysis shares: the system it runs on, where Newton
starts, and the shooting problem itself.

``floquet``, ``continue_periodic`` and the branch switching take a model that is either a
case (the rotor it describes, under its law or ``control=``) or any system of the protocol
:class:`~oilwhirl.systems.protocol.RotorSystem` (a textbook oscillator in the tests), and
read everything else from the system. :class:`ShootingProblem` is the one periodic-orbit
problem that ``floquet`` (single and multiple shooting), the forced branches of
``continue_periodic`` (one or two periods) and the whirl branch (autonomous, with a
phase condition) solve, and ``boundary`` through ``floquet``: its integration returns the
monodromy matrix, the sensitivities and the orbit's samples at once.
"""

from __future__ import annotations

import math

import numpy as np

from oilwhirl.analyses.equilibrium import find_equilibrium
from oilwhirl.analyses.linear import linear_unbalance_response
from oilwhirl.errors import ConvergenceError, InputError
from oilwhirl.model.case import Case, Controller
from oilwhirl.solvers.variational import (
    Variational,
    explicit_step_limit,
    integrate_system,
    monodromy,
)
from oilwhirl.systems.protocol import RotorSystem
from oilwhirl.systems.rigid import system_for

__all__ = ["ORBIT_SAMPLES", "START_ECCENTRICITY", "ShootingProblem", "periodic_model",
           "periodic_start"]

ORBIT_SAMPLES = 128
"""Samples per forcing period that a shooting's own dense output gives of its orbit."""
START_ECCENTRICITY = 0.9
"""A start that the linearised response puts beyond this eccentricity ratio (a heavily
loaded rotor, whose linear response may lie outside the clearance) is drawn towards the
equilibrium until it is inside."""


def periodic_model(model: Case | RotorSystem, control: Controller | None
                   ) -> tuple[RotorSystem, Case | None]:
    """The system a periodic analysis runs on, and the case when the model is one."""
    if isinstance(model, Case):
        case = model.with_control(model.control if control is None else control)
        return system_for(case), case
    if not isinstance(model, RotorSystem):
        raise InputError(f"expected a Case or a system, got {type(model).__name__}")
    if control is not None:
        raise InputError("control= applies to a case; a system carries its own law")
    return model, None


def periodic_start(system: RotorSystem, case: Case | None, speed: float, phase: float
                   ) -> np.ndarray:
    """Where Newton starts at the forcing angle ``phase``: the linearised steady
    unbalance response of a case's rotor, or the system's own ``periodic_start``."""
    if case is not None:
        return _inside_the_clearance(system, case, speed,
                                     linear_unbalance_response(case, speed, phase=phase))
    start = getattr(system, "periodic_start", None)
    if start is None:
        raise InputError(f"the {system.name} system has no periodic_start: give a start")
    return np.asarray(start(speed, phase), dtype=float)


def _inside_the_clearance(system: RotorSystem, case: Case, speed: float, x: np.ndarray
                          ) -> np.ndarray:
    """``x`` itself if the film's eccentricity ratio there is below
    :data:`START_ECCENTRICITY`, else the point of the segment from the equilibrium to
    ``x`` where it is (bisection on the segment)."""
    gap, p = system.equations().gap, system.parameters(speed)
    if gap(np.ascontiguousarray(x), p) < START_ECCENTRICITY:
        return x
    rest = system.static_state(find_equilibrium(case, speed))  # type: ignore[attr-defined]
    eq = np.r_[rest, np.zeros_like(rest)]
    lo, hi = 0.0, 1.0
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        if gap(np.ascontiguousarray(eq + mid * (x - eq)), p) < START_ECCENTRICITY:
            lo = mid
        else:
            hi = mid
    return eq + lo * (x - eq)


class ShootingProblem:
    """The periodic orbits of a system by shooting, in scaled unknowns.

    Forced (``t_ref`` None): the orbit of ``periods`` forcing periods, unknowns
    ``u = (x0 / S, w / w_ref)`` and residual ``(x(T; x0) - x0) / S`` with
    ``T = periods 2 pi / w``. Autonomous (``t_ref`` given, the balanced rotor's whirl):
    unknowns ``u = (x0 / S, T / t_ref, w / w_ref)``, the residual and a phase condition
    (the hyperplane through a point of the branch, normal to its flow: :meth:`set_phase`).
    ``S`` is the system's state scale at ``w_ref``.

    ``method`` "auto" integrates by :func:`~oilwhirl.solvers.variational.monodromy`
    (the system's explicit method, rodas4 where that runs out of steps and rodas4 is
    cheaper) and stays on rodas4 once a point needed it (the branch has become stiff);
    where the explicit method won, its budget grows to twice the steps it took. A named
    method is used throughout, within ``max_steps``.
    """

    def __init__(self, system: RotorSystem, w_ref: float, *, case: Case | None = None,
                 periods: int = 1, t_ref: float | None = None, method: str = "auto",
                 rtol: float, atol: float, max_steps: int = 10_000_000) -> None:
        self.system, self.case, self.w_ref, self.t_ref = system, case, w_ref, t_ref
        self.periods, self.method, self.rtol, self.atol = periods, method, rtol, atol
        self.max_steps = max_steps
        # "auto": the explicit method's step budget once raised above its stiffness limit
        self.explicit_steps: int | None = None
        self.n = n = system.size
        self.scale = system.state_scale(w_ref)
        self.equations = system.equations()
        self.phase_normal = np.zeros(n)
        self.phase_origin = np.zeros(n)

    def unpack(self, u: np.ndarray) -> tuple[np.ndarray, float, float]:
        """(x0, period, speed) of the unknowns ``u``."""
        n = self.n
        if self.t_ref is None:
            w = float(u[n] * self.w_ref)
            return u[:n] * self.scale, self.periods * 2 * math.pi / w, w
        return u[:n] * self.scale, float(u[n] * self.t_ref), float(u[n + 1] * self.w_ref)

    def state(self, u: np.ndarray) -> tuple[np.ndarray, float]:
        """(x0, speed) of the unknowns ``u``."""
        x0, _period, w = self.unpack(u)
        return x0, w

    def flow(self, x: np.ndarray, w: float) -> np.ndarray:
        out = np.empty(self.n)
        self.equations.rhs(0.0, np.ascontiguousarray(x), self.system.parameters(w), out)
        return out

    def integrate(self, w: float, x0: np.ndarray, period: float | None = None, *,
                  phase: float = 0.0, samples: int | None = None,
                  tolerance_factor: float = 1.0) -> Variational:
        """The variational equations from ``x0`` over ``period`` (default: the forced
        orbit's at ``w``) from the forcing angle ``phase``, the orbit sampled by the same
        integration (:data:`ORBIT_SAMPLES` per forcing period unless ``samples``)."""
        period = self.periods * 2 * math.pi / w if period is None else period
        if samples is None:
            samples = max(2, round(ORBIT_SAMPLES * w * period / (2 * math.pi)))
        rtol, atol = self.rtol * tolerance_factor, self.atol * tolerance_factor
        if self.method == "auto":
            budget = self.explicit_steps or explicit_step_limit(self.system)
            v = monodromy(self.system, w, x0, period, "auto", rtol, atol, phase=phase,
                          samples=samples, explicit_steps=budget)
            if v.method == "rodas4":
                self.method = "rodas4"  # the branch has become stiff: no more retries
            elif v.steps + v.rejected_steps > budget:
                # the explicit method won the race against rodas4 (bound by accuracy,
                # not stiffness): the next points give it room before racing again
                self.explicit_steps = 2 * (v.steps + v.rejected_steps)
            return v
        return integrate_system(self.system, w, x0, period, method=self.method, rtol=rtol,
                                atol=atol, max_steps=self.max_steps, phase=phase,
                                samples=samples)

    def set_phase(self, u: np.ndarray) -> None:
        """The phase condition's hyperplane: through u's start, normal to its flow."""
        x0, _t, w = self.unpack(u)
        normal = self.flow(x0, w) / self.scale
        self.phase_normal = normal / np.linalg.norm(normal)
        self.phase_origin = u[:self.n].copy()

    def evaluate(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray, Variational]:
        """The residual, its Jacobian in the unknowns, and the integration."""
        x0, period, w = self.unpack(u)
        if not (w > 0 and period > 0):
            raise ConvergenceError(f"the branch reached a non-positive speed or period "
                                   f"({w:g} rad/s, {period:g} s)")
        v = self.integrate(w, x0, period)
        n = self.n
        residual = (v.state - x0) / self.scale
        d_phi = (v.phi - np.eye(n)) * self.scale[None, :] / self.scale[:, None]
        f_end = np.empty(n)
        self.equations.rhs(period, v.state, self.system.parameters(w), f_end)
        if self.t_ref is None:
            jac = np.empty((n, n + 1))
            jac[:, :n] = d_phi
            # T = periods 2 pi / w moves with w: x(T) moves by f(x(T)) dT/dw
            jac[:, n] = (v.d_state_d_speed + f_end * (-period / w)) * self.w_ref / self.scale
            return residual, jac, v
        r = np.r_[residual, self.phase_normal @ (u[:n] - self.phase_origin)]
        jac = np.zeros((n + 1, n + 2))
        jac[:n, :n] = d_phi
        jac[:n, n] = f_end * self.t_ref / self.scale
        jac[:n, n + 1] = v.d_state_d_speed * self.w_ref / self.scale
        jac[n, :n] = self.phase_normal
        return r, jac, v
