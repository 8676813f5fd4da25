"""A linear structure in nonlinear journal bearings: the equations of a beam rotor and of
a rigid rotor that tilts.

The rotor is ``n`` generalized coordinates ``x`` (:mod:`oilwhirl.systems.beam_matrices`:
the journals' displacements, then modal amplitudes) with constant mass, damping,
gyroscopic and stiffness matrices; bearing ``i`` acts on the journal at coordinates
``(j_i, j_i + 1)`` under its own shell law and film::

    M a + (C + Omega G) v + Omega' G x + K x = f_g + f_U(t) - sum_i U_i f_i(d_i, u_i)

with ``d_i = (1 + kp_i) q_i + kd_i v_i``, ``u_i = (1 + kp_i) v_i + kd_i a_i`` (eqs. 11-12)
and ``f_i = w A1_i + B_i u_i`` (:mod:`oilwhirl.films.force`). Under a PD law the films'
``B`` moves to the left, ``(M + sum_i kd_i U_i B_i U_i') a = r``: with ``M^-1`` known once,
that is ``a = M^-1 (r - U z)`` with ``(I + D S) z = D U' M^-1 r``, ``D = diag(kd_i B_i)``
and ``S = U' M^-1 U`` the journals' block of ``M^-1`` (2 per bearing: a 4x4 solve for two
bearings instead of an n x n one). The Jacobian follows by differentiating that identity,
as :mod:`oilwhirl.systems.journal` does for one journal.

The Reynolds condition's film is not affine in ``u``: with it the journals'
accelerations are found by Newton on ``M a = r - sum_i U_i f_i(d_i, u_i)`` (the
``reynolds`` family, which takes any film), and ``B_i = df_i/du`` at the solution
(not symmetric) serves the Jacobian in the same identity.

Linear bearings (``model = "linear"``) are part of ``K`` and ``C``; the films' bearings
are the ones in the parameter vector. State ``(x, v)``, 2n values. One compiled kernel
serves every size: ``n``, the number of films and the offsets of the matrices are read
from the parameter vector, which ends in the kernels' scratch (:func:`_scratch`): they
make no array of their own, and compile without numba's reference counting.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from numba import njit

from oilwhirl.films.direct import DIRECT_INDEX
from oilwhirl.films.dispatch import closed_force_coefficients, film_force_coefficients, prefactor_of
from oilwhirl.films.force import (
    affine_force_split,
    closed_jacobian_entries,
    direct_entries,
    direct_jacobian_entries,
    reynolds_entries,
    shell_force_jacobian_entries,
)
from oilwhirl.films.tabulated_reynolds import REYNOLDS_INDEX
from oilwhirl.kernels import UNCOUNTED
from oilwhirl.systems.journal import newton_converged
from oilwhirl.systems.kinematics import (
    relative_motion,
    speed_and_phase,
    unbalance_speed_sensitivity,
    unbalance_with_rate,
)
from oilwhirl.systems.protocol import (
    GAP_SIGNATURE,
    JACOBIAN_SIGNATURE,
    RHS_SIGNATURE,
    System,
    compile_function,
)
from oilwhirl.systems.variational import variational_jacobian, variational_rhs

__all__ = ["FAMILIES", "bearing_entries", "structure_parameters", "structure_system",
           "structure_variational_system"]

# Header of the parameter vector; the blocks follow at the offsets it holds.
(H_N, H_NB, H_NU, H_OMEGA, H_ALPHA, H_PHASE0, H_MINV, H_AK, H_AC, H_AG, H_G0, H_UNB,
 H_BEARINGS, H_SCALE, H_SCRATCH) = range(15)
_HEADER = 15
(B_VISCOSITY, B_BORE_RADIUS, B_LENGTH, B_C, B_KP, B_KD, B_FILM_MODEL, B_FILM_AT,
 B_INDEX) = range(9)
BEARING_SLOTS = 9
FAMILIES = ("closed", "mixed", "reynolds", "direct")
"""The closed-form films only (short, long), any film affine in the velocity, any
tabulated film (the Reynolds condition's too, by a Newton solve of the journals'
accelerations), or any film with the directly solved one among them (its kernels alone
link the Reynolds solver)."""


def structure_parameters(mass: np.ndarray, damping: np.ndarray, gyroscopic: np.ndarray,
                         stiffness: np.ndarray, static_force: np.ndarray,
                         unbalances: Sequence[tuple[float, float, np.ndarray, np.ndarray]],
                         bearings: Sequence[tuple[tuple[float, ...], np.ndarray]],
                         scale: np.ndarray, speed: float, acceleration: float,
                         phase: float) -> np.ndarray:
    """Pack a structure for the kernels (module docstring).

    ``unbalances``: ``(m e, angle at t = 0, f_y, f_z)`` with ``f_y``, ``f_z`` the
    generalized forces of a unit force along y and z at its node; ``bearings``:
    ``((viscosity, R, L, c, kp, kd, journal's coordinate), film block)``; ``scale``: the
    size of each coordinate (for the variational equations' difference steps)."""
    n = mass.shape[0]
    minv = np.linalg.inv(mass)
    # an undamped shaft (the usual beam rotor) stores no damping block: its kernels skip
    # a third of the structure's arithmetic (H_AC < 0)
    damped = bool(np.any(damping))
    # M^-1 K, M^-1 C and M^-1 G column by column: the right-hand side adds them to the
    # accelerations a column at a time, a loop over contiguous entries that vectorizes
    # where a row's dot product of a dozen entries did not
    blocks = [minv.ravel(), (minv @ stiffness).T.ravel(),
              (minv @ damping).T.ravel() if damped else np.zeros(0),
              (minv @ gyroscopic).T.ravel(), minv @ static_force]
    unbalance = [np.r_[me, angle, minv @ fy, minv @ fz] for me, angle, fy, fz in unbalances]
    header = np.zeros(_HEADER)
    header[H_N], header[H_NB], header[H_NU] = n, len(bearings), len(unbalances)
    header[H_OMEGA], header[H_ALPHA], header[H_PHASE0] = speed, acceleration, phase
    at = _HEADER
    for slot, block in zip((H_MINV, H_AK, H_AC, H_AG, H_G0), blocks, strict=True):
        header[slot] = at if block.size or slot != H_AC else -1
        at += block.size
    header[H_UNB] = at
    at += sum(u.size for u in unbalance)
    header[H_BEARINGS] = at
    at += BEARING_SLOTS * len(bearings)
    header[H_SCALE] = at
    at += n
    rows = []
    for (viscosity, radius, length, c, kp, kd, index), film in bearings:
        rows.append(np.array([viscosity, radius, length, c, kp, kd, film[0], at, index]))
        at += film.size
    header[H_SCRATCH] = at
    return np.concatenate([header, *blocks, *unbalance, *rows, scale,
                           *(film for _b, film in bearings),
                           np.zeros(_scratch_size(n, len(bearings)))])


def _scratch_size(n: int, nb: int) -> int:
    """Values of the kernels' scratch at the end of the parameter vector: the films'
    (a1y, a1z, B) per bearing, the accelerations, the coupling's matrix and its
    Gauss-Jordan work (2 nb x 4 nb), and two vectors of 2 nb (:func:`_scratch`)."""
    m = 2 * nb
    return 6 * nb + n + m * m + 2 * m * m + 2 * m


@njit(cache=True, error_model="numpy", inline="always")
def bearing_entries(p, i):
    """Bearing ``i``'s (k0, c, kp, kd, film offset, journal's coordinate)."""
    b = int(p[H_BEARINGS]) + i * BEARING_SLOTS
    k0 = prefactor_of(p[b + B_FILM_MODEL], p[b + B_VISCOSITY], p[b + B_BORE_RADIUS],
                      p[b + B_LENGTH], p[b + B_C])
    return k0, p[b + B_C], p[b + B_KP], p[b + B_KD], int(p[b + B_FILM_AT]), int(p[b + B_INDEX])


@njit(cache=True, error_model="numpy", inline="always")
def _scratch(p):
    """The films' and the accelerations' scratch that :func:`structure_parameters` leaves
    at the end of the parameter vector: views ``(films (nb x 6), accelerations (n))``.
    The right-hand side and the Jacobian make no array of their own, so that they
    compile without numba's reference counting (:data:`oilwhirl.kernels.UNCOUNTED`);
    each call writes its scratch before it reads it, and numba's kernels hold the GIL,
    so one vector is never in two calls at once."""
    n, nb = int(p[H_N]), int(p[H_NB])
    at = int(p[H_SCRATCH])
    return p[at:at + 6 * nb].reshape((nb, 6)), p[at + 6 * nb:at + 6 * nb + n]


@njit(cache=True, error_model="numpy", inline="always")
def _coupling_scratch(p):
    """The rest of the scratch, for shells with a derivative gain: views ``(coupling
    (m x m), its work (m x 2m), dx (m), z (m))``, m = 2 nb (taken apart from
    :func:`_scratch`: each view of a matrix costs the right-hand side a call)."""
    n, nb = int(p[H_N]), int(p[H_NB])
    m = 2 * nb
    at = int(p[H_SCRATCH]) + 6 * nb + n
    inv = p[at:at + m * m].reshape((m, m))
    at += m * m
    work = p[at:at + 2 * m * m].reshape((m, 2 * m))
    at += 2 * m * m
    return inv, work, p[at:at + m], p[at + m:at + 2 * m]


@njit(cache=True, error_model="numpy", inline="always")
def structure_gap(y, p):
    """The largest of the films' eccentricity ratios |d_i| / c_i."""
    n = int(p[H_N])
    gap = 0.0
    for i in range(int(p[H_NB])):
        b = int(p[H_BEARINGS]) + i * BEARING_SLOTS
        kp1, kd, j = 1.0 + p[b + B_KP], p[b + B_KD], int(p[b + B_INDEX])
        dy = kp1 * y[j] + kd * y[n + j]
        dz = kp1 * y[j + 1] + kd * y[n + j + 1]
        gap = max(gap, np.sqrt(dy * dy + dz * dz) / p[b + B_C])
    return gap


@njit(cache=True, error_model="numpy", inline="always")
def _add_unbalance(p, n, at, fy, fz, out):
    """``out += M^-1 (T_y fy + T_z fz)``: one unbalance's force (or its rate, or its
    speed sensitivity) through its block at ``at``; the offset of the next block."""
    for r in range(n):
        out[r] += fy * p[at + 2 + r] + fz * p[at + 2 + n + r]
    return at + 2 + 2 * n


@njit(cache=True, error_model="numpy", inline="always")
def _structural_acceleration(t, y, p, a):
    """``M^-1`` times every force but the films' into ``a``; ``(w, alpha)``."""
    n = int(p[H_N])
    w, alpha, ph = speed_and_phase(t, p[H_OMEGA], p[H_ALPHA], p[H_PHASE0])
    ak, ac, ag = int(p[H_AK]), int(p[H_AC]), int(p[H_AG])
    g0 = int(p[H_G0])
    for r in range(n):
        a[r] = p[g0 + r]
    for k in range(n):
        x, v = y[k], y[n + k]
        g = w * v + alpha * x
        col = k * n
        if ac < 0:
            for r in range(n):
                a[r] -= p[ak + col + r] * x + p[ag + col + r] * g
        else:
            for r in range(n):
                a[r] -= p[ak + col + r] * x + p[ac + col + r] * v + p[ag + col + r] * g
    at = int(p[H_UNB])
    for _u in range(int(p[H_NU])):
        fy, fz, _dy, _dz = unbalance_with_rate(w, alpha, ph + p[at + 1], p[at])
        at = _add_unbalance(p, n, at, fy, fz, a)
    return w, alpha


@njit(cache=True, error_model="numpy", inline="always")
def _affine_films(y, p, films, force_coefficients):
    """Per bearing ``(a1y, a1z, byy, byz, bzy, bzz)`` into ``films``, for films affine in
    the velocity, with their family's ``force_coefficients``."""
    n = int(p[H_N])
    for i in range(int(p[H_NB])):
        k0, c, kp, kd, film_at, j = bearing_entries(p, i)
        kp1 = 1.0 + kp
        dy, dz = kp1 * y[j] + kd * y[n + j], kp1 * y[j + 1] + kd * y[n + j + 1]
        a1y, a1z, byy, byz, bzz = affine_force_split(dy, dz, 1.0, k0, c, p, film_at,
                                                     force_coefficients)
        films[i, 0], films[i, 1], films[i, 2] = a1y, a1z, byy
        films[i, 3], films[i, 4], films[i, 5] = byz, byz, bzz


@njit(cache=True, error_model="numpy", inline="always")
def _free_acceleration(t, y, p, a, films, force_coefficients):
    """``M^-1 r`` into ``a`` (r: every force but the films' ``kd B a``) and, per bearing,
    ``(a1y, a1z, byy, byz, bzy, bzz)`` into ``films``; ``(w, alpha)``. For films affine
    in the velocity, with their family's ``force_coefficients``."""
    n, nb = int(p[H_N]), int(p[H_NB])
    w, alpha = _structural_acceleration(t, y, p, a)
    _affine_films(y, p, films, force_coefficients)
    minv = int(p[H_MINV])
    for i in range(nb):
        _k0, _c, kp, _kd, _at, j = bearing_entries(p, i)
        kp1 = 1.0 + kp
        a1y, a1z, byy, byz, bzz = (films[i, 0], films[i, 1], films[i, 2], films[i, 3],
                                   films[i, 5])
        vy, vz = y[n + j], y[n + j + 1]
        ey = -(w * a1y + kp1 * (byy * vy + byz * vz))
        ez = -(w * a1z + kp1 * (byz * vy + bzz * vz))
        for r in range(n):
            a[r] += p[minv + r * n + j] * ey + p[minv + r * n + j + 1] * ez
    return w, alpha


@njit(cache=True, error_model="numpy")
def _any_film(dy, dz, uy, uz, w, k0, c, p, at):
    """Any film at ``(d, u)``: ``(fy, fz, b00, b01, b10, b11, wy, wz)``, the force on the
    shell, ``B = df/du`` and ``df/domega``, at the actual velocity (exact for the
    Reynolds condition's film, which is not affine in it)."""
    if p[at] == REYNOLDS_INDEX:
        (fy, fz, _k00, _k01, _k10, _k11, b00, b01, b10, b11, wy,
         wz) = reynolds_entries(dy, dz, uy, uz, w, k0, c, p, at)
        return fy, fz, b00, b01, b10, b11, wy, wz
    a1y, a1z, byy, byz, bzz = affine_force_split(dy, dz, 1.0, k0, c, p, at,
                                                 film_force_coefficients)
    return (w * a1y + byy * uy + byz * uz, w * a1z + byz * uy + bzz * uz, byy, byz, byz,
            bzz, a1y, a1z)


@njit(cache=True, error_model="numpy")
def _any_or_direct_film(dy, dz, uy, uz, w, k0, c, p, at):
    """:func:`_any_film` and the directly solved film."""
    if p[at] == DIRECT_INDEX:
        (fy, fz, _k00, _k01, _k10, _k11, b00, b01, b10, b11, wy,
         wz) = direct_entries(dy, dz, uy, uz, w, k0, c, p, at)
        return fy, fz, b00, b01, b10, b11, wy, wz
    return _any_film(dy, dz, uy, uz, w, k0, c, p, at)


@njit(cache=True, error_model="numpy")
def _any_or_direct_jacobian_entries(dy, dz, uy, uz, omega, k0, c, film, at):
    """:func:`oilwhirl.films.force.shell_force_jacobian_entries` and the directly solved
    film's."""
    if film[at] == DIRECT_INDEX:
        return direct_jacobian_entries(dy, dz, uy, uz, omega, k0, c, film, at)
    return shell_force_jacobian_entries(dy, dz, uy, uz, omega, k0, c, film, at)


@njit(cache=True, error_model="numpy")
def _reynolds_free(t, y, p, a, films):
    return _solved_free(t, y, p, a, films, _any_film)


@njit(cache=True, error_model="numpy")
def _direct_free(t, y, p, a, films):
    return _solved_free(t, y, p, a, films, _any_or_direct_film)


@njit(cache=True, error_model="numpy", inline="always")
def _solved_free(t, y, p, a, films, any_film):
    """:func:`_free_acceleration` for films that need not be affine in the velocity:
    ``M a = r - sum_i U_i f_i(d_i, (1 + kp_i) v_i + kd_i a_i)`` solved for the journals'
    accelerations by Newton (its matrix ``I + S diag(kd_i B_i)``, ``S`` the journals'
    block of ``M^-1``; at once without a derivative gain), as the rigid rotor's
    :func:`oilwhirl.systems.rigid._reynolds_acceleration` does for one journal. ``a`` is
    returned in :func:`_free_acceleration`'s convention, so that :func:`_correct` with
    the films' ``B`` at the solution gives the solution back; ``films`` holds
    ``df/domega`` for ``A1``."""
    n, nb = int(p[H_N]), int(p[H_NB])
    w, alpha = _structural_acceleration(t, y, p, a)
    minv = int(p[H_MINV])
    m = 2 * nb
    index = np.empty(m, dtype=np.int64)
    any_kd = False
    for i in range(nb):
        j = bearing_entries(p, i)[5]
        index[2 * i], index[2 * i + 1] = j, j + 1
        any_kd = any_kd or bearing_entries(p, i)[3] != 0.0
    s = np.empty((m, m))
    for r in range(m):
        for k in range(m):
            s[r, k] = p[minv + index[r] * n + index[k]]
    free = np.empty(m)
    for r in range(m):
        free[r] = a[index[r]]
    aj = free.copy()
    f = np.empty(m)
    newton = np.empty((m, m))
    residual = np.empty(m)
    last = math.inf
    for _iteration in range(30):
        for i in range(nb):
            k0, c, kp, kd, film_at, j = bearing_entries(p, i)
            kp1 = 1.0 + kp
            dy, dz = kp1 * y[j] + kd * y[n + j], kp1 * y[j + 1] + kd * y[n + j + 1]
            uy = kp1 * y[n + j] + kd * aj[2 * i]
            uz = kp1 * y[n + j + 1] + kd * aj[2 * i + 1]
            (f[2 * i], f[2 * i + 1], b00, b01, b10, b11, films[i, 0],
             films[i, 1]) = any_film(dy, dz, uy, uz, w, k0, c, p, film_at)
            films[i, 2], films[i, 3], films[i, 4], films[i, 5] = b00, b01, b10, b11
        if not any_kd:
            for r in range(m):
                acc = free[r]
                for k in range(m):
                    acc -= s[r, k] * f[k]
                aj[r] = acc
            break
        for r in range(m):
            acc = aj[r] - free[r]
            for k in range(m):
                acc += s[r, k] * f[k]
            residual[r] = acc
            for col in range(nb):
                kd = bearing_entries(p, col)[3]
                s_y, s_z = s[r, 2 * col], s[r, 2 * col + 1]
                newton[r, 2 * col] = kd * (s_y * films[col, 2] + s_z * films[col, 4])
                newton[r, 2 * col + 1] = kd * (s_y * films[col, 3] + s_z * films[col, 5])
            newton[r, r] += 1.0
        step = np.linalg.solve(newton, residual)
        size = 0.0
        scale = 0.0
        for r in range(m):
            aj[r] -= step[r]
            size += abs(step[r])
            scale += abs(aj[r])
        if newton_converged(size, last, scale):
            break
        last = size
    # every film's force on the structure, then the convention's kd B a back in
    for i in range(nb):
        _k0, _c, _kp, kd, _at, j = bearing_entries(p, i)
        ey = -f[2 * i] + kd * (films[i, 2] * aj[2 * i] + films[i, 3] * aj[2 * i + 1])
        ez = -f[2 * i + 1] + kd * (films[i, 4] * aj[2 * i] + films[i, 5] * aj[2 * i + 1])
        for r in range(n):
            a[r] += p[minv + r * n + j] * ey + p[minv + r * n + j + 1] * ez
    return w, alpha


@njit(cache=True, error_model="numpy")
def _reynolds_films(t, y, p, films):
    return _solved_films(t, y, p, films, _any_film)


@njit(cache=True, error_model="numpy")
def _direct_films(t, y, p, films):
    return _solved_films(t, y, p, films, _any_or_direct_film)


@njit(cache=True, error_model="numpy", inline="always")
def _solved_films(t, y, p, films, any_film):
    """:func:`_solved_free`'s ``films`` alone, for shells without a derivative gain
    (then the films' velocity ``(1 + kp) v`` does not depend on the accelerations)."""
    n = int(p[H_N])
    w, alpha, _ph = speed_and_phase(t, p[H_OMEGA], p[H_ALPHA], p[H_PHASE0])
    for i in range(int(p[H_NB])):
        k0, c, kp, _kd, film_at, j = bearing_entries(p, i)
        kp1 = 1.0 + kp
        (_fy, _fz, films[i, 2], films[i, 3], films[i, 4], films[i, 5], films[i, 0],
         films[i, 1]) = any_film(kp1 * y[j], kp1 * y[j + 1], kp1 * y[n + j],
                                 kp1 * y[n + j + 1], w, k0, c, p, film_at)
    return w, alpha


@njit(cache=True, error_model="numpy", inline="always")
def _any_derivative_gain(p):
    """Whether some bearing's shell law has a derivative gain (a film's ``kd B a`` to
    move to the left); without one the coupling is the identity and costs nothing."""
    for i in range(int(p[H_NB])):  # noqa: SIM110 - a loop numba compiles, unlike any()
        if p[int(p[H_BEARINGS]) + i * BEARING_SLOTS + B_KD] != 0.0:
            return True
    return False


@njit(cache=True, error_model="numpy")
def _coupling(p, films, inv, work):
    """The inverse of ``I + D S`` (2 nb square) into ``inv``, ``D = diag(kd_i B_i)`` and
    ``S`` the journals' block of ``M^-1``, for shells with a derivative gain. By
    Gauss-Jordan with partial pivoting on ``[I + D S | I]`` in ``work`` (2 nb x 4 nb):
    a matrix of four to eight rows, where LAPACK's inverse would make arrays."""
    n, nb = int(p[H_N]), int(p[H_NB])
    m = 2 * nb
    minv = int(p[H_MINV])
    for r in range(m):
        for k in range(2 * m):
            work[r, k] = 1.0 if k == r or k == r + m else 0.0
    for i in range(nb):
        _k0, _c, _kp, kd, _at, ji = bearing_entries(p, i)
        if kd == 0.0:
            continue
        b00, b01, b10, b11 = films[i, 2], films[i, 3], films[i, 4], films[i, 5]
        for col in range(nb):
            jc = bearing_entries(p, col)[5]
            for dc in range(2):
                s_y = p[minv + ji * n + jc + dc]
                s_z = p[minv + (ji + 1) * n + jc + dc]
                work[2 * i, 2 * col + dc] += kd * (b00 * s_y + b01 * s_z)
                work[2 * i + 1, 2 * col + dc] += kd * (b10 * s_y + b11 * s_z)
    for col in range(m):
        pivot = col
        for r in range(col + 1, m):
            if abs(work[r, col]) > abs(work[pivot, col]):
                pivot = r
        if pivot != col:
            for k in range(2 * m):
                work[col, k], work[pivot, k] = work[pivot, k], work[col, k]
        scale = 1.0 / work[col, col]
        for k in range(2 * m):
            work[col, k] *= scale
        for r in range(m):
            if r == col:
                continue
            factor = work[r, col]
            if factor == 0.0:
                continue
            for k in range(2 * m):
                work[r, k] -= factor * work[col, k]
    for r in range(m):
        for k in range(m):
            inv[r, k] = work[r, m + k]


@njit(cache=True, error_model="numpy")
def _correct(p, films, inv, x, stride, columns, dx, z):
    """``x <- x - M^-1 U z`` with ``z = inv D U' x``, column by column of ``x`` (n x
    ``columns``, row stride ``stride``): the PD law's films' ``kd B a`` moved to the left
    (``dx`` and ``z``, 2 nb each, its scratch)."""
    n, nb = int(p[H_N]), int(p[H_NB])
    minv = int(p[H_MINV])
    for col in range(columns):
        for i in range(nb):
            _k0, _c, _kp, kd, _at, j = bearing_entries(p, i)
            xy, xz = x[j * stride + col], x[(j + 1) * stride + col]
            dx[2 * i] = kd * (films[i, 2] * xy + films[i, 3] * xz)
            dx[2 * i + 1] = kd * (films[i, 4] * xy + films[i, 5] * xz)
        for r in range(2 * nb):
            acc = 0.0
            for k in range(2 * nb):
                acc += inv[r, k] * dx[k]
            z[r] = acc
        for r in range(n):
            acc = 0.0
            for i in range(nb):
                j = bearing_entries(p, i)[5]
                acc += p[minv + r * n + j] * z[2 * i] + p[minv + r * n + j + 1] * z[2 * i + 1]
            x[r * stride + col] -= acc


@njit(cache=True, error_model="numpy", inline="always")
def structure_rhs(t, y, p, out, free_acceleration):
    """dy/dt into ``out``; 1 (``out`` untouched) if a journal touches its shell."""
    if structure_gap(y, p) >= 1.0:
        return 1
    n = int(p[H_N])
    a = out[n:]  # the accelerations, in place (a view: no allocation in the hot loop)
    films, _a = _scratch(p)
    free_acceleration(t, y, p, a, films)
    if _any_derivative_gain(p):
        inv, work, dx, z = _coupling_scratch(p)
        _coupling(p, films, inv, work)
        _correct(p, films, inv, a, 1, 1, dx, z)
    for r in range(n):
        out[r] = y[n + r]
    return 0


@njit(cache=True, error_model="numpy", inline="always")
def structure_jacobian(t, y, p, jac, dfdt, free_acceleration, film_terms, jacobian_entries):
    """Analytic d(dy/dt)/dy into ``jac`` (2n x 2n) and d(dy/dt)/dt into ``dfdt``.

    The accelerations enter only through a derivative gain's ``u = ... + kd a``: without
    one only the films' terms are computed (``film_terms(t, y, p, films)``), not the
    structure's forces."""
    if structure_gap(y, p) >= 1.0:
        return 1
    n, nb = int(p[H_N]), int(p[H_NB])
    films, a = _scratch(p)
    coupled = _any_derivative_gain(p)
    if coupled:
        inv, work, dx, z = _coupling_scratch(p)
        w, alpha = free_acceleration(t, y, p, a, films)
        _coupling(p, films, inv, work)
        _correct(p, films, inv, a, 1, 1, dx, z)
    else:
        for r in range(n):
            a[r] = 0.0
        w, alpha = film_terms(t, y, p, films)
    ak, ac, ag, minv = int(p[H_AK]), int(p[H_AC]), int(p[H_AG]), int(p[H_MINV])
    _w, _alpha, ph = speed_and_phase(t, p[H_OMEGA], p[H_ALPHA], p[H_PHASE0])
    # the lower half of jac, before M_eff^-1's correction: M^-1 (dr/dx, dr/dv), written
    # in place (views, no copies: a 24-state rotor's Jacobian is mostly memory traffic)
    m = 2 * n
    low = jac.reshape(m * m)[n * m:]  # row-major n x 2n
    rate = dfdt[n:]
    for r in range(n):
        acc = 0.0
        for k in range(n):  # the blocks are stored column by column
            at = k * n + r
            low[r * m + k] = -(p[ak + at] + alpha * p[ag + at])
            low[r * m + n + k] = -((p[ac + at] if ac >= 0 else 0.0) + w * p[ag + at])
            acc -= alpha * p[ag + at] * y[n + k]
        rate[r] = acc
    at = int(p[H_UNB])
    for _u in range(int(p[H_NU])):
        _fy, _fz, dfy, dfz = unbalance_with_rate(w, alpha, ph + p[at + 1], p[at])
        at = _add_unbalance(p, n, at, dfy, dfz, rate)
    for i in range(nb):
        k0, c, kp, kd, film_at, j = bearing_entries(p, i)
        kp1 = 1.0 + kp
        dy, dz, uy, uz = relative_motion(kp, kd, y[j], y[j + 1], y[n + j], y[n + j + 1],
                                         a[j], a[j + 1])
        _f0, _f1, k00, k01, k10, k11, b00, b01, b10, b11 = jacobian_entries(
            dy, dz, uy, uz, w, k0, c, p, film_at)
        gq = ((kp1 * k00, kp1 * k01), (kp1 * k10, kp1 * k11))
        gv = ((kd * k00 + kp1 * b00, kd * k01 + kp1 * b01),
              (kd * k10 + kp1 * b10, kd * k11 + kp1 * b11))
        for r in range(n):
            my, mz = p[minv + r * n + j], p[minv + r * n + j + 1]
            for d in range(2):
                low[r * m + j + d] -= my * gq[0][d] + mz * gq[1][d]
                low[r * m + n + j + d] -= my * gv[0][d] + mz * gv[1][d]
            rate[r] -= alpha * (my * films[i, 0] + mz * films[i, 1])
    if coupled:
        inv, _work, dx, z = _coupling_scratch(p)
        _correct(p, films, inv, low, m, m, dx, z)
        _correct(p, films, inv, rate, 1, 1, dx, z)
    for r in range(n):
        for k in range(m):
            jac[r, k] = 0.0
        jac[r, n + r] = 1.0
        dfdt[r] = 0.0
    return 0


@njit(cache=True, error_model="numpy", inline="always")
def structure_speed_sensitivity(t, y, p, out, free_acceleration):
    """d f / d omega0: the unbalances', the gyroscopic moments' ``-G v`` and each film's
    ``-A1``, through ``M_eff^-1``."""
    n, nb = int(p[H_N]), int(p[H_NB])
    a = np.empty(n)
    films = np.empty((nb, 6))
    w, alpha = free_acceleration(t, y, p, a, films)
    _w, _alpha, ph = speed_and_phase(t, p[H_OMEGA], p[H_ALPHA], p[H_PHASE0])
    ag, minv = int(p[H_AG]), int(p[H_MINV])
    s = np.empty(n)
    for r in range(n):
        acc = 0.0
        for k in range(n):
            acc -= p[ag + k * n + r] * y[n + k]
        s[r] = acc
    at = int(p[H_UNB])
    for _u in range(int(p[H_NU])):
        uy, uz = unbalance_speed_sensitivity(t, w, alpha, ph + p[at + 1], p[at])
        at = _add_unbalance(p, n, at, uy, uz, s)
    for i in range(nb):
        j = bearing_entries(p, i)[5]
        for r in range(n):
            s[r] -= p[minv + r * n + j] * films[i, 0] + p[minv + r * n + j + 1] * films[i, 1]
    if _any_derivative_gain(p):
        inv, work, dx, z = _coupling_scratch(p)
        _coupling(p, films, inv, work)
        _correct(p, films, inv, s, 1, 1, dx, z)
    for r in range(n):
        out[r] = 0.0
        out[n + r] = s[r]


@njit(cache=True, error_model="numpy")
def _state_sizes(p, out):
    """Each coordinate's size, then times w, and 1/w (w = max(|omega0|, 1 rad/s))."""
    n, w = int(p[H_N]), max(abs(p[H_OMEGA]), 1.0)
    at = int(p[H_SCALE])
    for r in range(n):
        out[r] = p[at + r]
        out[n + r] = p[at + r] * w
    return 1.0 / w


# Each family's kernels as ordinary calls: compiled once each and called by the rest
# (inlined into every kernel they were compiled three times, 6 s more per family).
@njit(cache=True, error_model="numpy")
def _closed_free(t, y, p, a, films):
    return _free_acceleration(t, y, p, a, films, closed_force_coefficients)


@njit(cache=True, error_model="numpy")
def _mixed_free(t, y, p, a, films):
    return _free_acceleration(t, y, p, a, films, film_force_coefficients)


@njit(cache=True, error_model="numpy")
def _closed_films(t, y, p, films):
    _affine_films(y, p, films, closed_force_coefficients)
    w, alpha, _ph = speed_and_phase(t, p[H_OMEGA], p[H_ALPHA], p[H_PHASE0])
    return w, alpha


@njit(cache=True, error_model="numpy")
def _mixed_films(t, y, p, films):
    _affine_films(y, p, films, film_force_coefficients)
    w, alpha, _ph = speed_and_phase(t, p[H_OMEGA], p[H_ALPHA], p[H_PHASE0])
    return w, alpha


@njit(cache=True, error_model="numpy", **UNCOUNTED)
def _closed_rhs_at(t, y, p, out):
    return structure_rhs(t, y, p, out, _closed_free)


@njit(cache=True, error_model="numpy", **UNCOUNTED)
def _mixed_rhs_at(t, y, p, out):
    return structure_rhs(t, y, p, out, _mixed_free)


@njit(cache=True, error_model="numpy", **UNCOUNTED)
def _closed_jacobian_at(t, y, p, jac, dfdt):
    return structure_jacobian(t, y, p, jac, dfdt, _closed_free, _closed_films,
                              closed_jacobian_entries)


@njit(cache=True, error_model="numpy", **UNCOUNTED)
def _mixed_jacobian_at(t, y, p, jac, dfdt):
    return structure_jacobian(t, y, p, jac, dfdt, _mixed_free, _mixed_films,
                              shell_force_jacobian_entries)


@njit(cache=True, error_model="numpy")
def _closed_sensitivity_at(t, y, p, out):
    structure_speed_sensitivity(t, y, p, out, _closed_free)


@njit(cache=True, error_model="numpy")
def _mixed_sensitivity_at(t, y, p, out):
    structure_speed_sensitivity(t, y, p, out, _mixed_free)


@njit(cache=True, error_model="numpy")
def _reynolds_rhs_at(t, y, p, out):
    return structure_rhs(t, y, p, out, _reynolds_free)


@njit(cache=True, error_model="numpy")
def _reynolds_jacobian_at(t, y, p, jac, dfdt):
    return structure_jacobian(t, y, p, jac, dfdt, _reynolds_free, _reynolds_films,
                              shell_force_jacobian_entries)


@njit(cache=True, error_model="numpy")
def _reynolds_sensitivity_at(t, y, p, out):
    structure_speed_sensitivity(t, y, p, out, _reynolds_free)


@njit(cache=True, error_model="numpy")
def _direct_rhs_at(t, y, p, out):
    return structure_rhs(t, y, p, out, _direct_free)


@njit(cache=True, error_model="numpy")
def _direct_jacobian_at(t, y, p, jac, dfdt):
    return structure_jacobian(t, y, p, jac, dfdt, _direct_free, _direct_films,
                              _any_or_direct_jacobian_entries)


@njit(cache=True, error_model="numpy")
def _direct_sensitivity_at(t, y, p, out):
    structure_speed_sensitivity(t, y, p, out, _direct_free)


_RHS_AT = (_closed_rhs_at, _mixed_rhs_at, _reynolds_rhs_at, _direct_rhs_at)
_JACOBIAN_AT = (_closed_jacobian_at, _mixed_jacobian_at, _reynolds_jacobian_at,
                _direct_jacobian_at)
"""Each family's right-hand side and Jacobian: the structure's protocol functions and what
its variational equations call, compiled once (as :data:`oilwhirl.systems.rigid._RHS_AT`).
The closed and mixed families' scratch is the parameter vector's (:func:`_scratch`) and
they compile without reference counting; the Reynolds condition's films make the arrays
of their Newton solve, and keep it."""


def _family_functions(family: int) -> tuple[Any, Any, Any]:
    """The protocol's other functions of one film family, as in
    :func:`oilwhirl.systems.rigid._family_functions`."""

    def gap(y, p):
        return structure_gap(y, p)

    def variational(t, y, p, out):
        n = 2 * int(p[H_N])
        if family == 0:
            return variational_rhs(_closed_rhs_at, _closed_jacobian_at,
                                   _closed_sensitivity_at, n, t, y, p, out)
        if family == 1:
            return variational_rhs(_mixed_rhs_at, _mixed_jacobian_at, _mixed_sensitivity_at,
                                   n, t, y, p, out)
        if family == 2:
            return variational_rhs(_reynolds_rhs_at, _reynolds_jacobian_at,
                                   _reynolds_sensitivity_at, n, t, y, p, out)
        return variational_rhs(_direct_rhs_at, _direct_jacobian_at, _direct_sensitivity_at,
                               n, t, y, p, out)

    def variational_jac(t, y, p, jac, dfdt):
        n = 2 * int(p[H_N])
        if family == 0:
            return variational_jacobian(_closed_jacobian_at, _closed_sensitivity_at,
                                        _state_sizes, n, t, y, p, jac, dfdt)
        if family == 1:
            return variational_jacobian(_mixed_jacobian_at, _mixed_sensitivity_at,
                                        _state_sizes, n, t, y, p, jac, dfdt)
        if family == 2:
            return variational_jacobian(_reynolds_jacobian_at, _reynolds_sensitivity_at,
                                        _state_sizes, n, t, y, p, jac, dfdt)
        return variational_jacobian(_direct_jacobian_at, _direct_sensitivity_at,
                                    _state_sizes, n, t, y, p, jac, dfdt)

    return gap, variational, variational_jac


def _variational_gap(y, p):
    return structure_gap(y[:2 * int(p[H_N])], p)


@functools.cache
def structure_system(family: str = "closed") -> System:
    """The structure's equations of motion for a film ``family`` (:data:`FAMILIES`), for
    any size (``System.size`` is set by the rotor that uses it)."""
    index = FAMILIES.index(family)
    gap, _v, _vj = _family_functions(index)
    rhs, jacobian = _RHS_AT[index], _JACOBIAN_AT[index]
    rhs.compile(RHS_SIGNATURE)  # the same kernels the variational equations call
    jacobian.compile(JACOBIAN_SIGNATURE)
    return System(name=f"structure-{family}", size=0, rhs=rhs, jacobian=jacobian,
                  gap=compile_function(GAP_SIGNATURE, gap), second_order=True)


@functools.cache
def structure_variational_system(with_jacobian: bool = True,
                                 family: str = "closed") -> System:
    """The structure with its variational equations (``size`` set by the rotor)."""
    _g, rhs, jacobian = _family_functions(FAMILIES.index(family))
    return System(name=f"structure-{family}-variational", size=0,
                  rhs=compile_function(RHS_SIGNATURE, rhs, allocates=True),
                  jacobian=(compile_function(JACOBIAN_SIGNATURE, jacobian, allocates=True)
                            if with_jacobian else None),
                  gap=compile_function(GAP_SIGNATURE, _variational_gap), second_order=False)
