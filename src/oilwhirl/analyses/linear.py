"""Linearisation about the static equilibrium, eqs. (16)–(21).

As in eq. (20), the Jacobians are taken with respect to the journal's own displacement,
velocity and acceleration, so under a shell law they include the controller. With
``d = (1 + kp) q + kd v`` and ``u = (1 + kp) v + kd a`` (eqs. 11–12) and the film's own
coefficients ``K_f = d f_shell / d d`` and ``C_f = d f_shell / d u`` at the equilibrium::

    stiffness  = -D_K = (1 + kp) K_f
    damping    = -D_B = kd K_f + (1 + kp) C_f
    added_mass = -D_M = kd C_f

per bearing, and the linearised equation of motion of the paper's rotor is
``(m I + 2 M_a) a + 2 C v + 2 K q = 0``, whose eigenvalues are those of eq. (21). Any
other rotor (a tilting, Jeffcott or beam rotor, bearings that differ) is linearised
from its own compiled equations of motion, whose Jacobian at the static state is its
state matrix; its bearings' coefficients are each bearing's own, as above.

References
----------
.. [1] Seed paper, eqs. (16)–(21).
"""

from __future__ import annotations

import math

import numpy as np

from oilwhirl.analyses.equilibrium import equilibria_over_speeds, find_equilibrium
from oilwhirl.errors import ContactError
from oilwhirl.films.direct import DIRECT_INDEX
from oilwhirl.films.force import (
    closed_jacobian_entries,
    direct_jacobian_entries,
    film_scale,
    shell_force_jacobian,
    shell_force_jacobian_entries,
)
from oilwhirl.kernels import kernel
from oilwhirl.model.case import Bearing, Case, Controller
from oilwhirl.results.statics import BearingCoefficients, Equilibrium, LinearModel

__all__ = ["BearingCoefficients", "LinearModel", "eigenvalues_of", "linear_unbalance_response",
           "linearize", "state_matrices_over_speeds", "state_matrix", "system_state_matrix",
           "unbalance_response_state"]

# The systems (and with them numba and the integrators) are imported where a
# rotor other than the paper's needs its equations of motion, so that linearising the
# paper's rotor at one point runs interpreted (:mod:`oilwhirl.kernels`).


def state_matrix(mass: float, stiffness: np.ndarray, damping: np.ndarray,
                 added_mass: np.ndarray) -> np.ndarray:
    """4x4 first-order matrix of ``(m I + 2 M_a) a + 2 C v + 2 K q = 0``, state (q, v)."""
    m_total = mass * np.eye(2) + 2.0 * added_mass
    minv = np.linalg.inv(m_total)
    a = np.zeros((4, 4))
    a[:2, 2:] = np.eye(2)
    a[2:, :2] = -2.0 * minv @ stiffness
    a[2:, 2:] = -2.0 * minv @ damping
    return a


def eigenvalues_of(a: np.ndarray) -> np.ndarray:
    """Eigenvalues of one or a stack of state matrices, largest real part first."""
    lam = np.linalg.eigvals(a)
    order = np.argsort(-lam.real, axis=-1, kind="stable")
    return np.take_along_axis(lam, order, axis=-1)


def _bearing_coefficients(index: int, bearing: Bearing, law: Controller,
                          relative_position: np.ndarray, speed: float
                          ) -> BearingCoefficients:
    """One bearing's coefficients with respect to its journal's motion (eq. 20): with
    ``d = (1 + kp) q + kd v`` and ``u = (1 + kp) v + kd a`` the film's ``K_f`` and
    ``C_f`` become ``(1 + kp) K_f``, ``kd K_f + (1 + kp) C_f`` and ``kd C_f``."""
    if not bearing.is_film:
        k, c = bearing.stiffness_matrix, bearing.damping_matrix
        return BearingCoefficients(index, bearing.node, "linear", k, c, np.zeros((2, 2)),
                                   k, c)
    d = relative_position
    _fy, _fz, kf, cf = shell_force_jacobian(d[0], d[1], 0.0, 0.0, speed,
                                            *film_scale(bearing), 0)
    kp, kd = law.kp, law.kd
    return BearingCoefficients(index, bearing.node, bearing.model, (1.0 + kp) * kf,
                               kd * kf + (1.0 + kp) * cf, kd * cf, kf, cf)


def _bearings_and_laws(case: Case) -> list[tuple[Bearing, Controller]]:
    """Each bearing with the law its shell follows: its own, else the case's; the single
    ``[bearing]`` table is two identical bearings."""
    if case.bearings:
        return [(b, b.control or case.control) for b in case.bearings]
    return [(case.bearing, case.control)] * 2


def linearize(case: Case, speed: float, *, control: Controller | None = None,
              equilibrium: Equilibrium | None = None) -> LinearModel:
    """Linearise ``case`` about its static equilibrium at ``speed`` (eqs. 16–21), any
    rotor model.

    Every bearing's stiffness, damping and added mass are the film's analytic Jacobians
    at its own static relative position, transformed by its own shell law (eq. 20). The
    eigenvalues are those of the whole rotor: for the paper's rotor the closed form of
    eq. (21), ``(m I + 2 M_a) a + 2 C v + 2 K q = 0``; for any other the Jacobian of its
    compiled equations of motion at the static state (:func:`system_state_matrix`),
    which the tests check against the same matrices assembled from these coefficients.

    Parameters
    ----------
    case : Case
    speed : float
        rad/s.
    control : Controller, optional
        The shell law, instead of the case's own.
    equilibrium : Equilibrium, optional
        Reuse an equilibrium already found for this case and speed.

    Returns
    -------
    LinearModel

    Examples
    --------
    >>> from oilwhirl import linearize, paper_case
    >>> lm = linearize(paper_case(), 733.0)
    >>> lam = complex(lm.eigenvalues[0])
    >>> round(lam.real, 1), round(abs(lam.imag), 1)
    (-26.5, 368.7)
    """
    case = case if control is None else case.with_control(control)
    eq = equilibrium if equilibrium is not None else find_equilibrium(case, speed)
    # each film's static relative position (a linear bearing has none: its own K, C)
    where = ([s.get("relative_position", (0.0, 0.0)) for s in eq.bearings] if eq.bearings
             else [eq.relative_position] * 2)
    bearings = tuple(
        _bearing_coefficients(i, b, law, np.asarray(d, dtype=float), eq.speed)
        for i, ((b, law), d) in enumerate(zip(_bearings_and_laws(case), where, strict=True)))
    first = next((b for b in bearings if b.model != "linear"), bearings[0])
    if case.symmetric_rigid:
        a = state_matrix(case.rotor.mass, first.stiffness, first.damping, first.added_mass)
    else:
        a = system_state_matrix(case, eq.speed, equilibrium=eq)
    return LinearModel(equilibrium=eq, stiffness=first.stiffness, damping=first.damping,
                       added_mass=first.added_mass, film_stiffness=first.film_stiffness,
                       film_damping=first.film_damping, eigenvalues=eigenvalues_of(a),
                       state_matrix=a, bearings=bearings)


def system_state_matrix(case: Case, speed: float, *, control: Controller | None = None,
                        equilibrium: Equilibrium | None = None) -> np.ndarray:
    """The state matrix (n x n) of the case's rotor about its static equilibrium at
    ``speed`` (rad/s): the Jacobian of its equations of motion there."""
    case = case if control is None else case.with_control(control)
    eq = equilibrium if equilibrium is not None else find_equilibrium(case, speed)
    # balanced: the unbalance force does not enter the state matrix, but at t = 0 it
    # would accelerate the journal, and under PD the film would be linearised at that
    # acceleration's relative velocity instead of at rest
    from oilwhirl.systems.rigid import system_for  # noqa: PLC0415 - numba off the paper's rotor only

    system = system_for(case.balanced())
    x = system.static_state(eq)
    y = np.ascontiguousarray(np.r_[x, np.zeros_like(x)])
    n = y.size
    jac, dfdt = np.empty((n, n)), np.empty(n)
    if system.equations().jacobian(0.0, y, system.parameters(speed), jac, dfdt) != 0:
        raise ContactError(f"the static equilibrium at {speed:g} rad/s touches the shell")
    return jac


def linear_unbalance_response(case: Case, speed: float, phase: float = 0.0) -> np.ndarray:
    """The state of the linearised rotor's steady unbalance response when the unbalance
    is at angle ``phase`` (rad), for every rotor model: where a periodic orbit is best
    started.

    About the static state ``y0`` the equations are ``y' = A (y - y0) + b(t)``, the
    unbalance's part ``b`` exactly linear in its force (the films are affine in the
    velocity), so ``b = Re(B e^(j phi))`` with ``B = b(0) - j b(pi/2)`` read off the
    system's own right-hand side, and the response is ``Re((j w I - A)^-1 B e^(j phase))``.
    """
    eq = find_equilibrium(case, speed)
    a = system_state_matrix(case, speed, equilibrium=eq)
    from oilwhirl.systems.rigid import system_for  # noqa: PLC0415 - numba off the paper's rotor only

    system = system_for(case)
    balanced = system_for(case.balanced())
    x = system.static_state(eq)
    y0 = np.ascontiguousarray(np.r_[x, np.zeros_like(x)])
    rhs = system.equations().rhs

    def f(p: np.ndarray) -> np.ndarray:
        out = np.empty(y0.size)
        if rhs(0.0, y0, p, out) != 0:
            raise ContactError(f"the static equilibrium at {speed:g} rad/s touches the shell")
        return out

    rest = f(balanced.parameters(speed))
    b0 = f(system.parameters(speed, phase=0.0)) - rest
    b90 = f(system.parameters(speed, phase=0.5 * math.pi)) - rest
    response = np.linalg.solve(1j * speed * np.eye(y0.size) - a, b0 - 1j * b90)
    return y0 + (response * np.exp(1j * phase)).real


def unbalance_response_state(case: Case, speed: float, phase: float = 0.0) -> np.ndarray:
    """State (q, v) of the linearised rotor's steady unbalance response when the unbalance
    is at angle ``phase`` (rad): where a periodic orbit or a ramp is best started.

    The unbalance force ``m e w^2 (cos phi, sin phi)`` is ``Re(m e w^2 (1, -j) e^(j phi))``;
    the response solves ``(-w^2 (m I + 2 M_a) + 2 j w C + 2 K) x = m e w^2 (1, -j)``.
    """
    lm = linearize(case, speed)
    m = case.rotor.mass
    dyn = (-speed**2 * (m * np.eye(2) + 2.0 * lm.added_mass) + 2j * speed * lm.damping
           + 2.0 * lm.stiffness)
    force = m * case.rotor.unbalance_eccentricity * speed**2 * np.array([1.0, -1.0j])
    x = np.linalg.solve(dyn, force) * np.exp(1j * phase)
    return np.r_[lm.equilibrium.journal_position + x.real, (1j * speed * x).real]


@kernel(inline=True)
def _state_matrices(speeds, d, mass, kp, kd, k0, c, model, at, out, entries):
    for i in range(speeds.size):
        (_fy, _fz, k00, k01, k10, k11, b00, b01, b10, b11) = entries(
            d[i, 0], d[i, 1], 0.0, 0.0, speeds[i], k0, c, model, at)
        g = 1.0 + kp
        # per bearing: K = g Kf, C = kd Kf + g Cf, M = kd Cf
        s00, s01, s10, s11 = g * k00, g * k01, g * k10, g * k11
        c00, c01 = kd * k00 + g * b00, kd * k01 + g * b01
        c10, c11 = kd * k10 + g * b10, kd * k11 + g * b11
        m00, m01 = mass + 2.0 * kd * b00, 2.0 * kd * b01
        m10, m11 = 2.0 * kd * b10, mass + 2.0 * kd * b11
        det = m00 * m11 - m01 * m10
        i00, i01, i10, i11 = m11 / det, -m01 / det, -m10 / det, m00 / det
        a = out[i]
        a[:, :] = 0.0
        a[0, 2] = 1.0
        a[1, 3] = 1.0
        a[2, 0] = -2.0 * (i00 * s00 + i01 * s10)
        a[2, 1] = -2.0 * (i00 * s01 + i01 * s11)
        a[3, 0] = -2.0 * (i10 * s00 + i11 * s10)
        a[3, 1] = -2.0 * (i10 * s01 + i11 * s11)
        a[2, 2] = -2.0 * (i00 * c00 + i01 * c10)
        a[2, 3] = -2.0 * (i00 * c01 + i01 * c11)
        a[3, 2] = -2.0 * (i10 * c00 + i11 * c10)
        a[3, 3] = -2.0 * (i10 * c01 + i11 * c11)


# One kernel for the closed-form films, one for any film: the closed forms' links no
# table's code (the paper's first run would compile it).
@kernel
def _closed_state_matrices_kernel(speeds, d, mass, kp, kd, k0, c, model, at, out):
    _state_matrices(speeds, d, mass, kp, kd, k0, c, model, at, out, closed_jacobian_entries)


@kernel
def _any_state_matrices_kernel(speeds, d, mass, kp, kd, k0, c, model, at, out):
    _state_matrices(speeds, d, mass, kp, kd, k0, c, model, at, out,
                    shell_force_jacobian_entries)


@kernel
def _direct_state_matrices_kernel(speeds, d, mass, kp, kd, k0, c, model, at, out):
    _state_matrices(speeds, d, mass, kp, kd, k0, c, model, at, out,
                    direct_jacobian_entries)


def state_matrices_over_speeds(case: Case, speeds: np.ndarray) -> np.ndarray:
    """The state matrices (n, 4, 4) of :func:`linearize` at many speeds at once (batched
    equilibria and one compiled loop), for sweeps."""
    from oilwhirl.systems.rigid import require_rigid  # noqa: PLC0415 - numba off the paper's rotor only

    require_rigid(case)
    speeds = np.ascontiguousarray(speeds, dtype=float)
    d = equilibria_over_speeds(case, speeds)
    k0, c, model = film_scale(case.bearing)
    out = np.empty((speeds.size, 4, 4))
    if model[0] == DIRECT_INDEX:
        model = model.copy()  # it keeps its last evaluation; film_scale's is shared
    kernel = (_closed_state_matrices_kernel if model[0] <= 1
              else _direct_state_matrices_kernel if model[0] == DIRECT_INDEX
              else _any_state_matrices_kernel)
    kernel(speeds, d, case.rotor.mass, case.control.kp, case.control.kd, k0, c, model, 0,
           out)
    return out
