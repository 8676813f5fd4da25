"""The balanced rotor's Hopf point and its type: the first Lyapunov coefficient.

Without unbalance the rotor is autonomous, and its equilibrium loses stability where a
complex pair of eigenvalues of the linearised system (eqs. 16-21) crosses the imaginary
axis: a Hopf bifurcation at the linear threshold, whirling at ``omega_0``. Whether the
whirl limit cycle born there is stable and grows gently with speed (supercritical) or is
unstable, exists below the threshold and bounds the equilibrium's basin (subcritical) is
told by the sign of the first Lyapunov coefficient ``l1`` of the normal form [1]_::

    l1 = Re[ <p, C(q, q, conj q)> - 2 <p, B(q, A^-1 B(q, conj q))>
             + <p, B(conj q, (2 i omega_0 - A)^-1 B(q, q))> ] / (2 omega_0)

with ``A q = i omega_0 q``, ``A^T p = -i omega_0 p``, ``<p, q> = conj(p) . q = 1``, and
``B``, ``C`` the second and third derivatives of the right-hand side at the equilibrium.
Both are taken from the rotor's analytic Jacobian (:mod:`oilwhirl.systems.rigid`): ``B(u, v)``
is the derivative of ``J u`` along ``v`` and ``C`` the second one, by central differences
of ``J`` with a step small against the equilibrium's eccentricity ratio, extrapolated
from ``h`` and ``h/2`` (``lyapunov_accuracy`` is what the extrapolation changed).

The state is scaled by ``(c, c, c omega_H, c omega_H)`` and ``|q| = 1`` in that scaling,
which makes ``l1`` dimensionless: near the threshold a cycle whose scaled state is
``2 Re(z q e^{i omega_0 t})`` exists where ``|z|^2 = -Re lambda(omega) / (omega_0 l1)``.

References
----------
.. [1] Yu. A. Kuznetsov, *Elements of Applied Bifurcation Theory*, 3rd ed., Springer
   2004, Section 3.5, eq. (3.20).
"""

from __future__ import annotations

import itertools
import math
from typing import Any

import numpy as np

from oilwhirl.analyses.equilibrium import find_equilibrium
from oilwhirl.analyses.linear import linearize
from oilwhirl.errors import EquilibriumError, InputError, NotFoundError
from oilwhirl.interrupt import check_interrupt
from oilwhirl.model.case import Case, Controller
from oilwhirl.model.options import HOPF_SPEED_RANGE
from oilwhirl.results.hopf import HopfPoint
from oilwhirl.solvers.roots import brentq
from oilwhirl.systems.rigid import state_scale, system_for

__all__ = ["HopfPoint", "balanced", "critical_eigenpair", "find_hopf",
           "first_lyapunov_coefficient", "hopf_point"]


def balanced(case: Case) -> Case:
    """The same rotor without unbalance."""
    return case.balanced()


def _scale(case: Case, speed: float) -> np.ndarray:
    """The state's scale: the rigid rotor's (c, c, c w, c w) as it always was, any other
    rotor's from its system."""
    if case.symmetric_rigid:
        return state_scale(case, speed)
    return system_for(case).state_scale(speed)


def _max_real(case: Case, speed: float) -> float:
    """The largest real part of the linearised eigenvalues: the rigid rotor's by its
    closed form (eqs. 16-21), any other's from its system's state matrix."""
    return float(linearize(case, speed).eigenvalues[0].real)


def find_hopf(case: Case, speed_min: float = 10.0, speed_max: float = 1e5, *,
              points: int = 200) -> float:
    """The lowest speed in ``[speed_min, speed_max]`` where the equilibrium of ``case``
    loses stability, to 1e-10 relative (rad/s). Raises NotFoundError if none.

    A geometric grid brackets the first sign change of the largest real part of the
    linearised eigenvalues; Brent's method refines it.
    """
    grid = np.geomspace(speed_min, speed_max, points)
    previous = _max_real(case, float(grid[0]))
    if previous >= 0:
        raise NotFoundError(f"the equilibrium is already unstable at {speed_min:g} rad/s")
    for lo, hi in itertools.pairwise(grid):
        check_interrupt()
        try:
            current = _max_real(case, float(hi))
        except EquilibriumError as exc:
            raise NotFoundError(f"no Hopf point below {hi:.6g} rad/s: {exc}") from exc
        if current >= 0:
            return float(brentq(lambda w: _max_real(case, w), lo, hi, xtol=1e-12 * hi,
                                rtol=1e-14))
        previous = current
    raise NotFoundError(f"the equilibrium stays stable up to {speed_max:g} rad/s "
                           f"(largest real part {previous:.3g} 1/s)")


class _ScaledField:
    """The rotor's right-hand side and analytic Jacobian in scaled state xi = x / S."""

    def __init__(self, case: Case, speed: float) -> None:
        system = system_for(case)
        self.system = system.equations()
        self.p = system.parameters(speed)
        self.scale = _scale(case, speed)
        self._jac = np.empty((system.size, system.size))
        self._dfdt = np.empty(system.size)

    def jacobian(self, xi: np.ndarray) -> np.ndarray:
        self.system.jacobian(0.0, np.ascontiguousarray(xi * self.scale), self.p, self._jac,
                             self._dfdt)
        return self._jac * self.scale[None, :] / self.scale[:, None]

    def rhs(self, xi: np.ndarray) -> np.ndarray:
        out = np.empty(self.scale.size)
        self.system.rhs(0.0, np.ascontiguousarray(xi * self.scale), self.p, out)
        return out / self.scale


def _split(v: np.ndarray) -> list[tuple[complex, np.ndarray]]:
    """v = sum of weight * real direction."""
    return [(1.0, v.real), (1j, v.imag)]


def _multilinear_b(field: Any, x: np.ndarray, u: np.ndarray, v: np.ndarray,
                   h: float) -> np.ndarray:
    """B(u, v): the derivative of J(x) u along v (complex u, v)."""
    out = np.zeros(x.size, complex)
    for weight, d in _split(v):
        if not d.any():
            continue
        out += weight * ((field.jacobian(x + h * d) - field.jacobian(x - h * d)) @ u) / (2 * h)
    return out


def _multilinear_c(field: Any, x: np.ndarray, u: np.ndarray, v: np.ndarray,
                   w: np.ndarray, h: float) -> np.ndarray:
    """C(u, v, w): the second derivative of J(x) u along v and w."""
    out = np.zeros(x.size, complex)
    for wv, dv in _split(v):
        for ww, dw in _split(w):
            if not (dv.any() and dw.any()):
                continue
            mixed = (field.jacobian(x + h * dv + h * dw) - field.jacobian(x + h * dv - h * dw)
                     - field.jacobian(x - h * dv + h * dw)
                     + field.jacobian(x - h * dv - h * dw)) / (4 * h * h)
            out += wv * ww * (mixed @ u)
    return out


def first_lyapunov_coefficient(field: Any, x: np.ndarray, a: np.ndarray, q: np.ndarray,
                               p: np.ndarray, omega0: float, h: float) -> float:
    """Kuznetsov's l1 (eq. 3.20 of [1]) of any vector field with a ``jacobian(x)`` method,
    at ``x`` where ``a`` = J(x) has the eigenvalue ``i omega0`` with eigenvector ``q`` and
    adjoint ``p``, ``conj(p) . q = 1``; derivatives by differences of step ``h``."""
    qb = q.conj()
    b_qqb = _multilinear_b(field, x, q, qb, h)
    b_qq = _multilinear_b(field, x, q, q, h)
    c_qqqb = _multilinear_c(field, x, q, q, qb, h)
    term2 = _multilinear_b(field, x, q, np.linalg.solve(a, b_qqb), h)
    term3 = _multilinear_b(field, x, qb,
                           np.linalg.solve(2j * omega0 * np.eye(x.size) - a, b_qq), h)
    value = p.conj() @ c_qqqb - 2 * (p.conj() @ term2) + p.conj() @ term3
    return float(value.real / (2.0 * omega0))


def critical_eigenpair(a: np.ndarray) -> tuple[complex, np.ndarray, np.ndarray]:
    """The eigenvalue of largest real part with Im > 0, its eigenvector q (|q| = 1, phase
    such that Re q . Im q = 0, |Re q| >= |Im q|) and the adjoint p, conj(p) . q = 1."""
    lam, vecs = np.linalg.eig(a)
    k = int(np.argmax(np.where(lam.imag > 0, lam.real, -np.inf)))
    q = vecs[:, k] / np.linalg.norm(vecs[:, k])
    # Rotate the phase so that Re q and Im q are orthogonal, Re q the longer.
    theta = 0.5 * math.atan2(-2 * float(q.real @ q.imag),
                             float(q.real @ q.real - q.imag @ q.imag))
    q = q * np.exp(1j * theta)
    if np.linalg.norm(q.real) < np.linalg.norm(q.imag):
        q = q * 1j
    lam_t, wvecs = np.linalg.eig(a.T)
    j = int(np.argmin(np.abs(lam_t - lam[k].conj())))
    p = wvecs[:, j]
    p = p / (p.conj() @ q).conj()
    return complex(lam[k]), q, p


def hopf_point(case: Case, *, control: Controller | None = None,
               speed: float | None = None, speed_min: float = HOPF_SPEED_RANGE[0],
               speed_max: float = HOPF_SPEED_RANGE[1], step: float = 5e-3) -> HopfPoint:
    """The Hopf point of the balanced rotor (the case's unbalance set to zero) and its type.

    Parameters
    ----------
    case : Case
    control : Controller, optional
        Overrides the case's law.
    speed : float, optional
        A Hopf speed already located (rad/s); by default :func:`find_hopf` over
        ``[speed_min, speed_max]``.
    step : float
        Difference step of the second and third derivatives, relative to the
        equilibrium's eccentricity ratio (the scale on which the film force is
        nonlinear; the paper's rotor sits at e/c = 0.029 at its threshold). The result
        is Richardson-extrapolated from ``step`` and ``step / 2``.

    Raises
    ------
    NotFoundError
        No loss of stability in the range.
    EquilibriumError
        The equilibrium is not found.
    """
    law = case.control if control is None else control
    case = balanced(case.with_control(law))
    if not (0 < step < 0.1):
        raise InputError(f"step must be in (0, 0.1), got {step!r}")
    w_h = find_hopf(case, speed_min, speed_max) if speed is None else float(speed)
    eq = find_equilibrium(case, w_h)
    rest = system_for(case).static_state(eq)
    x_eq = np.r_[rest, np.zeros_like(rest)]
    field = _ScaledField(case, w_h)
    xi = x_eq / field.scale
    a = field.jacobian(xi)
    lam, q, p = critical_eigenpair(a)
    omega0 = abs(lam.imag)
    h = step * max(eq.eccentricity_ratio, 1e-3)
    l1_h = first_lyapunov_coefficient(field, xi, a, q, p, omega0, h)
    l1_half = first_lyapunov_coefficient(field, xi, a, q, p, omega0, 0.5 * h)
    l1 = (4.0 * l1_half - l1_h) / 3.0
    dw = 1e-5 * w_h
    slope = (_max_real(case, w_h + dw) - _max_real(case, w_h - dw)) / (2 * dw)
    return HopfPoint(
        case=case, hopf_speed=w_h, whirl_frequency=omega0, whirl_ratio=omega0 / w_h,
        equilibrium_state=x_eq, eigenvector=q, adjoint=p,
        first_lyapunov_coefficient=l1, lyapunov_accuracy=abs(l1 - l1_half),
        growth_rate_derivative=slope,
        hopf_type="subcritical" if l1 > 0 else "supercritical", scale=field.scale.copy(),
        equilibrium_position=np.asarray(system_for(case).orbit_measures(
            x_eq[None, :])["orbit_position"][0], dtype=float))
