"""One journal in its film under a shell law: its acceleration and its Jacobian rows.

Every rotor model is made of journals: the rigid rotor is one journal in two identical
films, a Jeffcott rotor has a journal in each of its bearings. For a film affine in the
relative velocity, ``f_shell = w A1(d) + B(d) u`` (:mod:`oilwhirl.films.force`), with
``d = (1 + kp) q + kd v`` and ``u = (1 + kp) v + kd a`` (eqs. 11-12), a journal of mass
``m`` in ``count`` identical films under the external force ``e`` obeys::

    (m I + count kd B) a = e - count (w A1 + (1 + kp) B v)

and its Jacobian rows follow from differentiating that identity::

    (m I + count kd B) da/dq = -count (1 + kp) K(d, u)      (+ de/dq)
    (m I + count kd B) da/dv = -count (kd K(d, u) + (1 + kp) B)

with ``K = df_shell/dd`` at the actual relative velocity. The kernels are inlined into
each rotor model's compiled right-hand side and Jacobian.
"""

from __future__ import annotations

import math

from numba import njit

from oilwhirl.films.force import affine_force_split

__all__ = ["NEWTON_RTOL", "journal_acceleration", "journal_jacobian_rows", "newton_converged"]


@njit(cache=True, error_model="numpy", inline="always")
def journal_acceleration(mass, count, ey, ez, kp, kd, qy, qz, vy, vz, w, k0, c, film, at,
                         force_coefficients):
    """``(ay, az, i11, i12, i21, i22, a1y, a1z)``: the journal's acceleration, the entries
    of ``(m I + count kd B)^-1`` and the film's ``A1 = dF/dw`` (the position part at unit
    speed), for a film affine in the velocity with its family's ``force_coefficients``
    (:mod:`oilwhirl.films.dispatch`); ``k0``, ``c`` and ``film[at:]`` are the film's scale,
    clearance and block."""
    kp1 = 1.0 + kp
    dy, dz = kp1 * qy + kd * vy, kp1 * qz + kd * vz
    a1y, a1z, byy, byz, bzz = affine_force_split(dy, dz, 1.0, k0, c, film, at,
                                                 force_coefficients)
    ry = ey - count * (w * a1y + kp1 * (byy * vy + byz * vz))
    rz = ez - count * (w * a1z + kp1 * (byz * vy + bzz * vz))
    if kd == 0.0:
        inv_m = 1.0 / mass
        return ry * inv_m, rz * inv_m, inv_m, 0.0, 0.0, inv_m, a1y, a1z
    m11 = mass + count * kd * byy
    m12 = count * kd * byz
    m22 = mass + count * kd * bzz
    inv_det = 1.0 / (m11 * m22 - m12 * m12)
    i11, i12, i22 = m22 * inv_det, -m12 * inv_det, m11 * inv_det
    return i11 * ry + i12 * rz, i12 * ry + i22 * rz, i11, i12, i12, i22, a1y, a1z


@njit(cache=True, error_model="numpy", inline="always")
def journal_jacobian_rows(jac, row, col_q, col_v, count, kp1, kd, i11, i12, i21, i22,
                          k00, k01, k10, k11, b00, b01, b10, b11):
    """Write ``da/dq`` (columns ``col_q``, ``col_q + 1``) and ``da/dv`` (``col_v``, ...) of
    the film's part into rows ``row``, ``row + 1`` of ``jac``; ``k..`` and ``b..`` are
    ``df_shell/dd`` and ``df_shell/du`` at the journal's relative motion."""
    for j in range(2):
        k0j, k1j = (k00, k10) if j == 0 else (k01, k11)
        b0j, b1j = (b00, b10) if j == 0 else (b01, b11)
        gq0 = -count * kp1 * k0j
        gq1 = -count * kp1 * k1j
        gv0 = -count * (kd * k0j + kp1 * b0j)
        gv1 = -count * (kd * k1j + kp1 * b1j)
        jac[row, col_q + j] = i11 * gq0 + i12 * gq1
        jac[row + 1, col_q + j] = i21 * gq0 + i22 * gq1
        jac[row, col_v + j] = i11 * gv0 + i12 * gv1
        jac[row + 1, col_v + j] = i21 * gv0 + i22 * gv1


NEWTON_RTOL = 1e-13
"""Relative accuracy of the journals' accelerations solved by Newton where a film is not
affine in the velocity (the Reynolds condition)."""


@njit(cache=True, error_model="numpy", inline="always")
def newton_converged(size, last, scale):
    """Whether a Newton on the journals' accelerations may stop after a step of 1-norm
    ``size`` (the one before: ``last``, infinite after the first step) at an iterate of
    1-norm ``scale``: the step is below the tolerance, or the contraction
    ``theta = size / last`` says the next one would be, ``theta / (1 - theta) size``
    (Hairer & Wanner, *Solving ODEs II*, Sec. IV.8). Under Newton's quadratic
    convergence that saves the last film evaluation, whose step is some 1e-18 of the
    acceleration."""
    tol = NEWTON_RTOL * scale + 1e-300
    if size <= tol:
        return True
    if not last < math.inf:  # the first step: no contraction to go by
        return False
    theta = size / last
    return theta < 1.0 and theta / (1.0 - theta) * size <= tol
