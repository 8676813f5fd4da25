"""Linearisation about the static equilibrium, eqs. (16)–(21).

As in eq. (20), the Jacobians are taken with respect to the journal's own displacement,
velocity and acceleration, so under a shell law they include the controller. With
``d = (1 + kp) q + kd v`` and ``u = (1 + kp) v + kd a`` (eqs. 11–12) and the film's own
coefficients ``K_f = d f_shell / d d`` and ``C_f = d f_shell / d u`` at the equilibrium::

    stiffness  = -D_K = (1 + kp) K_f
    damping    = -D_B = kd K_f + (1 + kp) C_f
    added_mass = -D_M = kd C_f

per bearing, and the linearised equation of motion of the rotor is
``(m I + 2 M_a) a + 2 C v + 2 K q = 0``, whose eigenvalues are those of eq. (21).

References
----------
.. [1] Seed paper, eqs. (16)–(21).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from oilwhirl.analyses.equilibrium import Equilibrium, equilibria_over_speeds, find_equilibrium
from oilwhirl.films.force import film_scale, shell_force_jacobian, shell_force_jacobian_entries
from oilwhirl.model.case import Case, Controller
from oilwhirl.results.base import ComparableResult
from oilwhirl.systems.rigid import require_rigid

__all__ = ["LinearModel", "eigenvalues_of", "linearize", "state_matrices_over_speeds",
           "state_matrix", "unbalance_response_state"]


@dataclass(frozen=True, eq=False)
class LinearModel(ComparableResult):
    """Linearised rotor–bearing system at one speed.

    Attributes
    ----------
    equilibrium : Equilibrium
        The operating point.
    stiffness : ndarray, shape (2, 2)
        ``-D_K`` of one bearing, N/m, rows and columns (y, z).
    damping : ndarray, shape (2, 2)
        ``-D_B`` of one bearing, N s/m.
    added_mass : ndarray, shape (2, 2)
        ``-D_M`` of one bearing, kg (zero unless kd > 0).
    film_stiffness : ndarray, shape (2, 2)
        The film's own stiffness at the relative position (no controller), N/m.
    film_damping : ndarray, shape (2, 2)
        The film's own damping at the relative position, N s/m.
    eigenvalues : ndarray, shape (4,)
        Roots of eq. (21), 1/s, largest real part first.
    """

    equilibrium: Equilibrium
    stiffness: np.ndarray
    damping: np.ndarray
    added_mass: np.ndarray
    film_stiffness: np.ndarray
    film_damping: np.ndarray
    eigenvalues: np.ndarray

    @property
    def speed(self) -> float:
        """rad/s."""
        return self.equilibrium.speed

    @property
    def state_matrix(self) -> np.ndarray:
        """The 4x4 first-order matrix A of the linearised motion, state (q, v): the
        eigenvalues of eq. (21) are its eigenvalues."""
        return state_matrix(self.equilibrium.case.rotor.mass, self.stiffness, self.damping,
                            self.added_mass)

    @property
    def is_stable(self) -> bool:
        """True if every eigenvalue has a negative real part."""
        return bool(np.max(self.eigenvalues.real) < 0.0)

    def as_dict(self) -> dict[str, object]:
        """JSON-ready summary, SI units (the ``oilwhirl linearize --json`` keys)."""
        out = self.equilibrium.as_dict()
        out.update({
            "stiffness": self.stiffness.tolist(),
            "damping": self.damping.tolist(),
            "added_mass": self.added_mass.tolist(),
            "film_stiffness": self.film_stiffness.tolist(),
            "film_damping": self.film_damping.tolist(),
            "eigenvalues": [[float(z.real), float(z.imag)] for z in self.eigenvalues],
            "stable": self.is_stable,
        })
        return out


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


def _coefficients(case: Case, eq: Equilibrium) -> tuple[np.ndarray, ...]:
    b = case.bearing
    d = eq.relative_position
    _fy, _fz, kf, cf = shell_force_jacobian(d[0], d[1], 0.0, 0.0, eq.speed, *film_scale(b),
                                            0)
    kp, kd = case.control.kp, case.control.kd
    stiffness = (1.0 + kp) * kf
    damping = kd * kf + (1.0 + kp) * cf
    added_mass = kd * cf
    return stiffness, damping, added_mass, kf, cf


def linearize(case: Case, speed: float, *, control: Controller | None = None,
              equilibrium: Equilibrium | None = None) -> LinearModel:
    """Linearise ``case`` about its static equilibrium at ``speed`` (eqs. 16–21).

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
    require_rigid(case)  # the others' linear models: oilwhirl.analyses.modes
    eq = equilibrium if equilibrium is not None else find_equilibrium(case, speed)
    stiffness, damping, added_mass, kf, cf = _coefficients(case, eq)
    lam = eigenvalues_of(state_matrix(case.rotor.mass, stiffness, damping, added_mass))
    return LinearModel(equilibrium=eq, stiffness=stiffness, damping=damping,
                       added_mass=added_mass, film_stiffness=kf, film_damping=cf,
                       eigenvalues=lam)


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


@njit(cache=True, error_model="numpy")
def _state_matrices_kernel(speeds, d, mass, kp, kd, k0, c, model, at, out):
    for i in range(speeds.size):
        (_fy, _fz, k00, k01, k10, k11, b00, b01, b10, b11) = shell_force_jacobian_entries(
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


def state_matrices_over_speeds(case: Case, speeds: np.ndarray) -> np.ndarray:
    """The state matrices (n, 4, 4) of :func:`linearize` at many speeds at once (batched
    equilibria and one compiled loop), for sweeps."""
    require_rigid(case)
    speeds = np.ascontiguousarray(speeds, dtype=float)
    d = equilibria_over_speeds(case, speeds)
    k0, c, model = film_scale(case.bearing)
    out = np.empty((speeds.size, 4, 4))
    _state_matrices_kernel(speeds, d, case.rotor.mass, case.control.kp, case.control.kd,
                           k0, c, model, 0, out)
    return out
