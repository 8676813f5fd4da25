"""Compiled adaptive integrators: Dormand–Prince 5(4) and 8(5,3), and the Rosenbrock
method Rodas4.

All three are written here by hand, compiled with numba, because scipy's integrators call a
Python right-hand side at every stage (microseconds each) while the rotor's state has four
components: the overhead, not the arithmetic, would dominate. The kernels:

- ``dp5``: the explicit Dormand–Prince 5(4) pair (the paper's method) with the PI step
  size control and the 4th-order dense output of Hairer's DOPRI5.
- ``dop853``: the explicit Dormand–Prince 8(5,3) of Hairer's DOP853 (12 stages, an error
  estimate from embedded 5th- and 3rd-order solutions, 7th-order dense output from three
  more stages in the steps that hold an output instant): at tight tolerances it takes
  several times fewer steps than dp5 for the same accuracy on a non-stiff orbit.
- ``rodas4``: the L-stable, stiffly accurate Rosenbrock method of Hairer & Wanner
  (order 4, embedded order 3) with an analytic Jacobian and time derivative, the
  predictive (Gustafsson) step size control of RODAS, and its stiff-aware dense output.

All three output on a given time grid (dense output) and/or at every accepted step, stop
exactly at ``t_end``, reject a step whose trial stage puts the journal on the shell and
retry smaller, and stop with a status when the accepted solution comes within
``1 - contact_ratio`` of the shell or the step size collapses. They never return NaN.

References
----------
.. [1] E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential Equations I*,
   2nd ed., Springer 1993, Section II.5 and II.6 (DOPRI5, dense output).
.. [2] E. Hairer, G. Wanner, *Solving Ordinary Differential Equations II*, 2nd ed.,
   Springer 1996, Section IV.7 (RODAS; coefficients as in rodas.f, METH = 1).
.. [3] J. R. Dormand, P. J. Prince, "A family of embedded Runge-Kutta formulae",
   J. Comput. Appl. Math. 6 (1980) 19-26.
.. [4] Hairer et al. (ref. 1), Section II.10 (DOP853); the tableau is in
   :mod:`oilwhirl.solvers.dop853_tableau`.
"""

from __future__ import annotations

import enum
import functools
import math
import time
from typing import Any

import numpy as np
from numba import njit, types

from oilwhirl.kernels import UNCOUNTED
from oilwhirl.results.status import Status as ResultStatus
from oilwhirl.solvers.dop853_tableau import E3 as _E8_3
from oilwhirl.solvers.dop853_tableau import E5 as _E8_5
from oilwhirl.solvers.dop853_tableau import A as _A8
from oilwhirl.solvers.dop853_tableau import B as _B8
from oilwhirl.solvers.dop853_tableau import C as _C8
from oilwhirl.solvers.dop853_tableau import D as _D8
from oilwhirl.systems.protocol import (
    GAP_SIGNATURE,
    JACOBIAN_SIGNATURE,
    RHS_SIGNATURE,
    System,
)

__all__ = ["METHODS", "Status", "compile_kernels", "integrate_chunk", "system_derivatives"]

class Status(enum.IntEnum):
    """Why a compiled integrator returned (the kernels' return codes); ``label`` is the
    :class:`~oilwhirl.results.status.Status` users see in results."""

    DONE = 0
    CONTACT = 1
    COLLAPSE = 2
    MAX_STEPS = 3
    STEP_BUFFER_FULL = 4

    @property
    def label(self) -> ResultStatus:
        return _LABELS[self]


_LABELS = {Status.DONE: ResultStatus.OK, Status.CONTACT: ResultStatus.CONTACT,
           Status.COLLAPSE: ResultStatus.STEP_SIZE_COLLAPSE,
           Status.MAX_STEPS: ResultStatus.STEP_LIMIT, Status.STEP_BUFFER_FULL: ResultStatus.OK}
# plain ints for the compiled kernels
DONE, CONTACT, COLLAPSE, MAX_STEPS, STEP_BUFFER_FULL = (int(s) for s in Status)
# stats layout
S_ACCEPTED, S_REJECTED, S_NFEV, S_NJEV, S_NLU, S_CONTACT_REJECTS = range(6)
N_STATS = 6
METHODS = ("dp5", "dop853", "rodas4")


@njit(cache=True, error_model="numpy", **UNCOUNTED)
def _err_norm(err, y0, y1, rtol, atol, ew, eatol):
    """RMS of the local error, scaled, over the state and the monitored combinations.

    Row ``r`` of ``ew`` is a linear combination of the state whose error is controlled
    too, with absolute tolerance ``eatol[r]`` (for the rotor under a shell law: the
    relative displacement ``d = (1 + kp) q + kd v`` that the film sees).
    """
    n = err.size
    s = 0.0
    for i in range(n):
        sc = atol[i] + rtol * max(abs(y0[i]), abs(y1[i]))
        x = err[i] / sc
        s += x * x
    m = eatol.size
    for r in range(m):
        e = 0.0
        a = 0.0
        b = 0.0
        for i in range(n):
            e += ew[r, i] * err[i]
            a += ew[r, i] * y0[i]
            b += ew[r, i] * y1[i]
        sc = eatol[r] + rtol * max(abs(a), abs(b))
        x = e / sc
        s += x * x
    return math.sqrt(s / (n + m))


@njit(cache=True, error_model="numpy", **UNCOUNTED)
def _initial_step(f, p, t, y, f0, rtol, atol, order, hmax, tmp, f1):
    """Hairer's HINIT: a first step that makes the local error about the tolerance."""
    n = y.size
    dnf = 0.0
    dny = 0.0
    for i in range(n):
        sk = atol[i] + rtol * abs(y[i])
        dnf += (f0[i] / sk) ** 2
        dny += (y[i] / sk) ** 2
    h = 1e-6 if dnf <= 1e-10 or dny <= 1e-10 else 0.01 * math.sqrt(dny / dnf)
    h = min(h, hmax)
    for i in range(n):
        tmp[i] = y[i] + h * f0[i]
    if f(t + h, tmp, p, f1) != 0:
        return min(h, hmax) * 1e-3
    der2 = 0.0
    for i in range(n):
        sk = atol[i] + rtol * abs(y[i])
        der2 += ((f1[i] - f0[i]) / sk) ** 2
    der2 = math.sqrt(der2) / h
    der12 = max(der2, math.sqrt(dnf))
    h1 = max(1e-6, abs(h) * 1e-3) if der12 <= 1e-15 else (0.01 / der12) ** (1.0 / order)
    return min(100.0 * h, h1, hmax)


@njit(cache=True, error_model="numpy", **UNCOUNTED)
def _lu_factor(a, piv):
    """In-place LU with partial pivoting of a small dense matrix; False if singular.

    The diagonal holds U's reciprocals, so that :func:`_lu_solve` multiplies where it
    would divide: Rodas4 solves six times per factorisation, and the divisions of a
    back substitution are one dependent chain."""
    n = a.shape[0]
    for k in range(n):
        m = k
        big = abs(a[k, k])
        for i in range(k + 1, n):
            if abs(a[i, k]) > big:
                big = abs(a[i, k])
                m = i
        piv[k] = m
        if big == 0.0:
            return False
        if m != k:
            for j in range(n):
                tmp = a[k, j]
                a[k, j] = a[m, j]
                a[m, j] = tmp
        inv = 1.0 / a[k, k]
        for i in range(k + 1, n):
            a[i, k] *= inv
            lik = a[i, k]
            for j in range(k + 1, n):
                a[i, j] -= lik * a[k, j]
        a[k, k] = inv
    return True


# An ordinary call: inlined, its loops were compiled into both solvers that use it and
# into W's solve twice more (0.4 s of every first run), for a call of a few nanoseconds.
@njit(cache=True, error_model="numpy", **UNCOUNTED)
def _lu_solve(a, piv, b):
    n = a.shape[0]
    for k in range(n):
        m = piv[k]
        if m != k:
            tmp = b[k]
            b[k] = b[m]
            b[m] = tmp
    for i in range(n):
        s = b[i]
        for j in range(i):
            s -= a[i, j] * b[j]
        b[i] = s
    for i in range(n - 1, -1, -1):
        s = b[i]
        for j in range(i + 1, n):
            s -= a[i, j] * b[j]
        b[i] = s * a[i, i]


@njit(cache=True, error_model="numpy", **UNCOUNTED)
def _schur_factor(jac, a):
    """For y = (x, x') in R^4 with J = [[0, I], [J1, J2]]: the inverse of the 2x2 Schur
    complement S = a I - J2 - J1 / a of W = a I - J (Hairer's M1 = M2 = 2 structure), as
    (ok, s00, s01, s10, s11). Half the work of factoring W itself."""
    ia = 1.0 / a
    m00 = a - jac[2, 2] - jac[2, 0] * ia
    m01 = -jac[2, 3] - jac[2, 1] * ia
    m10 = -jac[3, 2] - jac[3, 0] * ia
    m11 = a - jac[3, 3] - jac[3, 1] * ia
    det = m00 * m11 - m01 * m10
    if det == 0.0:
        return False, 0.0, 0.0, 0.0, 0.0
    idet = 1.0 / det
    return True, m11 * idet, -m01 * idet, -m10 * idet, m00 * idet


@njit(cache=True, error_model="numpy", inline="always")
def _schur_solve(jac, a, s00, s01, s10, s11, b):
    """Solve W x = b in place with the factors of :func:`_schur_factor`."""
    ia = 1.0 / a
    r0 = b[2] + (jac[2, 0] * b[0] + jac[2, 1] * b[1]) * ia
    r1 = b[3] + (jac[3, 0] * b[0] + jac[3, 1] * b[1]) * ia
    x2 = s00 * r0 + s01 * r1
    x3 = s10 * r0 + s11 * r1
    b[0] = (b[0] + x2) * ia
    b[1] = (b[1] + x3) * ia
    b[2] = x2
    b[3] = x3


@njit(cache=True, error_model="numpy", **UNCOUNTED)
def _variational_solve(eb, piv, nb, jac, a, b, tmp):
    """Solve W x = b in place for the variational system of an ``nb``-state system
    (state x, Phi row by row, dx/d omega, the integral of tr J: size (nb + 1)^2), given
    the LU factors ``eb`` of its diagonal block ``a I - J`` alone and the Jacobian in
    compact form (its first ``nb`` columns).

    W = a I - J_aug is block lower triangular: every block on its diagonal is that
    ``nb x nb`` matrix (``a`` for the integral) and the only couplings are the
    derivatives with respect to x, in the first ``nb`` columns
    (:func:`oilwhirl.systems.variational.variational_jacobian`). Forward substitution
    by blocks is the same solve for one ``nb x nb`` factorisation instead of one of
    size (nb + 1)^2: O(nb^3) instead of O(nb^6)."""
    phi0, sens0, tau = nb, nb + nb * nb, 2 * nb + nb * nb
    for i in range(nb):
        tmp[i] = b[i]
    _lu_solve(eb, piv, tmp)
    for i in range(nb):
        b[i] = tmp[i]
    for col in range(nb + 1):  # the columns of Phi, then dx/d omega
        for i in range(nb):
            r = phi0 + nb * i + col if col < nb else sens0 + i
            acc = b[r]
            for m in range(nb):
                acc += jac[r, m] * b[m]
            tmp[i] = acc
        _lu_solve(eb, piv, tmp)
        for i in range(nb):
            b[phi0 + nb * i + col if col < nb else sens0 + i] = tmp[i]
    acc = b[tau]
    for m in range(nb):
        acc += jac[tau, m] * b[m]
    b[tau] = acc / a  # the integral of tr J does not enter its own rate


@njit(cache=True, error_model="numpy", **UNCOUNTED)
def _block_schur_factor(jac, a, e):
    """For a second-order system of any size, y = (x, x') with J = [[0, I], [J1, J2]]:
    the Schur complement ``S = a I - J2 - J1 / a`` of W = a I - J into ``e`` (half W's
    size), LU-factored by the caller. An eighth of the work of factoring W: the whole
    LU was most of a Rodas4 step of a 48-state beam rotor."""
    half = e.shape[0]
    ia = 1.0 / a
    for i in range(half):
        for j in range(half):
            e[i, j] = -jac[half + i, half + j] - jac[half + i, j] * ia
        e[i, i] += a


@njit(cache=True, error_model="numpy", inline="always")
def _block_schur_solve(e, piv, jac, a, b, tmp):
    """Solve W x = b in place from the LU factors of :func:`_block_schur_factor`'s S:
    ``S x2 = b2 + J1 b1 / a``, then ``x1 = (b1 + x2) / a``."""
    half = e.shape[0]
    ia = 1.0 / a
    for i in range(half):
        acc = 0.0
        for j in range(half):
            acc += jac[half + i, j] * b[j]
        tmp[i] = b[half + i] + acc * ia
    _lu_solve(e, piv, tmp)
    for i in range(half):
        b[i] = (b[i] + tmp[i]) * ia
        b[half + i] = tmp[i]


@njit(cache=True, error_model="numpy", **UNCOUNTED)
def _w_solve(second_order, nb, e, piv, jac, a, s00, s01, s10, s11, b, tmp):
    # An ordinary call, not inlined: Rodas4 solves six times a step, and six inlined
    # copies of both solvers took 8 s of its compilation for no measurable speed.
    if second_order:
        _schur_solve(jac, a, s00, s01, s10, s11, b)
    elif nb > 0:
        _variational_solve(e, piv, nb, jac, a, b, tmp)
    elif 2 * e.shape[0] == b.size:  # the block Schur complement of a second-order system
        _block_schur_solve(e, piv, jac, a, b, tmp)
    else:
        _lu_solve(e, piv, b)


@njit(cache=True, error_model="numpy", **UNCOUNTED)
def _begin(f, gap, p, t, y, f0, t_out, y_out, yp_out, i_out, contact_ratio, stats):
    """Common start of both methods: contact check, f(t0, y0), outputs at t <= t0.

    Returns (False, i_out) if the start is already on the shell."""
    if gap(y, p) >= contact_ratio or f(t, y, p, f0) != 0:
        return False, i_out
    stats[S_NFEV] += 1
    while i_out < t_out.size and t_out[i_out] <= t:
        for k in range(y.size):  # element by element: a slice assignment compiles a
            y_out[i_out, k] = y[k]  # shape check with string formatting (2 s, once)
            yp_out[i_out, k] = f0[k]
        i_out += 1
    return True, i_out


@njit(cache=True, error_model="numpy", **UNCOUNTED)
def _next_step(t, h, hmax, t_end):
    """(h, last, collapsed): the step clipped to hmax and to land exactly on t_end."""
    h = min(h, hmax)
    last = False
    if t + 1.01 * h >= t_end:
        h = t_end - t
        last = True
    collapsed = h <= 16.0 * np.finfo(np.float64).eps * max(abs(t), 1e-300) or h < 1e-300
    return h, last, collapsed


@njit(cache=True, error_model="numpy", **UNCOUNTED)
def _record_step(t, y, step_t, step_y, i_step):
    if step_t.size > 0:
        step_t[i_step] = t
        for k in range(y.size):
            step_y[i_step, k] = y[k]
        i_step += 1
    return i_step


# Dormand–Prince 5(4) coefficients (Dormand & Prince 1980; Hairer et al. 1993, Table 5.2).
_C2, _C3, _C4, _C5 = 0.2, 0.3, 0.8, 8.0 / 9.0
_A21 = 0.2
_A31, _A32 = 3.0 / 40.0, 9.0 / 40.0
_A41, _A42, _A43 = 44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0
_A51, _A52, _A53, _A54 = 19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0
_A61, _A62, _A63 = 9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0
_A64, _A65 = 49.0 / 176.0, -5103.0 / 18656.0
_A71, _A73, _A74 = 35.0 / 384.0, 500.0 / 1113.0, 125.0 / 192.0
_A75, _A76 = -2187.0 / 6784.0, 11.0 / 84.0
_E1, _E3, _E4 = 71.0 / 57600.0, -71.0 / 16695.0, 71.0 / 1920.0
_E5, _E6, _E7 = -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0
_D1, _D3 = -12715105075.0 / 11282082432.0, 87487479700.0 / 32700410799.0
_D4, _D5 = -10690763975.0 / 1880347072.0, 701980252875.0 / 199316789632.0
_D6, _D7 = -1453857185.0 / 822651844.0, 69997945.0 / 29380423.0


def _dp5(f, gap, p, t, y, t_end, h, hmax, rtol, atol, ew, eatol, t_out, y_out, yp_out, i_out,
         step_t, step_y, i_step, max_steps, contact_ratio, stats):
    n = y.size
    k1 = np.empty(n)
    k2 = np.empty(n)
    k3 = np.empty(n)
    k4 = np.empty(n)
    k5 = np.empty(n)
    k6 = np.empty(n)
    k7 = np.empty(n)
    ys = np.empty(n)
    y_new = np.empty(n)
    err = np.empty(n)
    y = y.copy()
    ok, i_out = _begin(f, gap, p, t, y, k1, t_out, y_out, yp_out, i_out, contact_ratio, stats)
    if not ok:
        return CONTACT, t, y, h, i_out, i_step
    if h <= 0.0:
        h = _initial_step(f, p, t, y, k1, rtol, atol, 5.0, hmax, ys, k2)
        stats[S_NFEV] += 1
    expo1 = 0.2 - 0.04 * 0.75
    beta = 0.04
    facold = 1e-4
    reject = False
    last_contact = False
    steps = 0
    while True:
        if steps >= max_steps:
            return MAX_STEPS, t, y, h, i_out, i_step
        h, last, collapsed = _next_step(t, h, hmax, t_end)
        if collapsed:
            return (CONTACT if last_contact else COLLAPSE), t, y, h, i_out, i_step
        steps += 1
        for i in range(n):
            ys[i] = y[i] + h * _A21 * k1[i]
        bad = f(t + _C2 * h, ys, p, k2)
        if bad == 0:
            for i in range(n):
                ys[i] = y[i] + h * (_A31 * k1[i] + _A32 * k2[i])
            bad = f(t + _C3 * h, ys, p, k3)
        if bad == 0:
            for i in range(n):
                ys[i] = y[i] + h * (_A41 * k1[i] + _A42 * k2[i] + _A43 * k3[i])
            bad = f(t + _C4 * h, ys, p, k4)
        if bad == 0:
            for i in range(n):
                ys[i] = y[i] + h * (_A51 * k1[i] + _A52 * k2[i] + _A53 * k3[i] + _A54 * k4[i])
            bad = f(t + _C5 * h, ys, p, k5)
        if bad == 0:
            for i in range(n):
                ys[i] = y[i] + h * (_A61 * k1[i] + _A62 * k2[i] + _A63 * k3[i]
                                    + _A64 * k4[i] + _A65 * k5[i])
            bad = f(t + h, ys, p, k6)
        if bad == 0:
            for i in range(n):
                y_new[i] = y[i] + h * (_A71 * k1[i] + _A73 * k3[i] + _A74 * k4[i]
                                       + _A75 * k5[i] + _A76 * k6[i])
            bad = f(t + h, y_new, p, k7)
        if bad != 0:
            # A trial stage put the journal on the shell: not a solution, retry smaller.
            stats[S_REJECTED] += 1
            stats[S_CONTACT_REJECTS] += 1
            last_contact = True
            reject = True
            h *= 0.25
            continue
        stats[S_NFEV] += 6
        for i in range(n):
            err[i] = h * (_E1 * k1[i] + _E3 * k3[i] + _E4 * k4[i] + _E5 * k5[i]
                          + _E6 * k6[i] + _E7 * k7[i])
        errn = _err_norm(err, y, y_new, rtol, atol, ew, eatol)
        fac11 = errn**expo1
        if errn <= 1.0:
            # dense output (Hairer's CONTD5) for grid points in (t, t + h]
            t_new = t_end if last else t + h
            j_out = i_out
            outside = False
            while j_out < t_out.size and t_out[j_out] <= t_new:
                th = (t_out[j_out] - t) / h
                th1 = 1.0 - th
                for i in range(n):
                    ydiff = y_new[i] - y[i]
                    bspl = h * k1[i] - ydiff
                    r4 = ydiff - h * k7[i] - bspl
                    r5 = h * (_D1 * k1[i] + _D3 * k3[i] + _D4 * k4[i] + _D5 * k5[i]
                              + _D6 * k6[i] + _D7 * k7[i])
                    g = bspl + th * (r4 + th1 * r5)
                    q = ydiff + th1 * g
                    y_out[j_out, i] = y[i] + th * q
                    dq = -g + th1 * (r4 + (1.0 - 2.0 * th) * r5)
                    yp_out[j_out, i] = (q + th * dq) / h
                if gap(y_out[j_out], p) >= contact_ratio:
                    outside = True
                    break
                j_out += 1
            if outside:
                # The interpolant leaves the film inside the step: not a solution either.
                stats[S_REJECTED] += 1
                stats[S_CONTACT_REJECTS] += 1
                last_contact = True
                reject = True
                h *= 0.5
                continue
            i_out = j_out
            fac = fac11 / facold**beta
            fac = max(0.1, min(5.0, fac / 0.9))
            h_new = h / fac
            if reject:
                h_new = min(h_new, h)
            facold = max(errn, 1e-4)
            stats[S_ACCEPTED] += 1
            t = t_new
            for i in range(n):
                y[i] = y_new[i]
                k1[i] = k7[i]
            i_step = _record_step(t, y, step_t, step_y, i_step)
            reject = False
            last_contact = False
            if gap(y, p) >= contact_ratio:
                return CONTACT, t, y, h_new, i_out, i_step
            if last:
                return DONE, t, y, h_new, i_out, i_step
            h = h_new
            if step_t.size > 0 and i_step >= step_t.size:
                return STEP_BUFFER_FULL, t, y, h, i_out, i_step
        else:
            stats[S_REJECTED] += 1
            h = h / min(5.0, fac11 / 0.9)
            reject = True


@njit(cache=True, error_model="numpy", **UNCOUNTED)
def _accumulate(out, base, h, coef, k, count):
    """``out = base + h sum_j coef[j] k[j]`` over the first ``count`` stages (``base``
    None: from zero), skipping the tableau's zeros, stage by stage (contiguous rows: the
    variational system's stages have hundreds of components). Loops, not slice
    assignments, which compile a shape check with string formatting (seconds, once)."""
    n = out.size
    for i in range(n):
        out[i] = 0.0 if base is None else base[i]
    for j in range(count):
        a = h * coef[j]
        if a != 0.0:
            for i in range(n):
                out[i] += a * k[j, i]


@njit(cache=True, error_model="numpy", **UNCOUNTED)
def _dop853_stages(f, p, t, y, h, k, first, last, ys):
    """Stages ``first`` to ``last - 1`` of DOP853 into the rows of ``k``; returns the
    first nonzero code of the right-hand side (a stage on the shell), else 0."""
    for s in range(first, last):
        _accumulate(ys, y, h, _A8[s], k, s)
        if f(t + _C8[s] * h, ys, p, k[s]) != 0:
            return 1
    return 0


def _dop853(f, gap, p, t, y, t_end, h, hmax, rtol, atol, ew, eatol, t_out, y_out, yp_out,
            i_out, step_t, step_y, i_step, max_steps, contact_ratio, stats):
    n = y.size
    k = np.empty((16, n))
    ys = np.empty(n)
    y_new = np.empty(n)
    err5 = np.empty(n)
    err3 = np.empty(n)
    poly = np.empty((7, n))
    y = y.copy()
    ok, i_out = _begin(f, gap, p, t, y, k[0], t_out, y_out, yp_out, i_out, contact_ratio,
                       stats)
    if not ok:
        return CONTACT, t, y, h, i_out, i_step
    if h <= 0.0:
        h = _initial_step(f, p, t, y, k[0], rtol, atol, 8.0, hmax, ys, k[1])
        stats[S_NFEV] += 1
    # Hairer's DOP853 defaults: no PI term (beta = 0, measured: fewer evaluations than 0.04
    # on the rotor), step ratio in [1/6, 3].
    reject = False
    last_contact = False
    steps = 0
    while True:
        if steps >= max_steps:
            return MAX_STEPS, t, y, h, i_out, i_step
        h, last, collapsed = _next_step(t, h, hmax, t_end)
        if collapsed:
            return (CONTACT if last_contact else COLLAPSE), t, y, h, i_out, i_step
        steps += 1
        bad = _dop853_stages(f, p, t, y, h, k, 1, 12, ys)
        if bad == 0:
            _accumulate(y_new, y, h, _B8, k, 12)
            bad = f(t + h, y_new, p, k[12])
        if bad != 0:
            stats[S_REJECTED] += 1
            stats[S_CONTACT_REJECTS] += 1
            last_contact = True
            reject = True
            h *= 0.25
            continue
        stats[S_NFEV] += 12
        _accumulate(err5, None, h, _E8_5, k, 13)
        _accumulate(err3, None, h, _E8_3, k, 13)
        r5 = _err_norm(err5, y, y_new, rtol, atol, ew, eatol)
        r3 = _err_norm(err3, y, y_new, rtol, atol, ew, eatol)
        # Hairer's estimate: the 5th-order error, damped where the 3rd-order one is larger
        errn = 0.0 if r5 == 0.0 else r5 * r5 / math.sqrt(r5 * r5 + 0.01 * r3 * r3)
        fac11 = errn**0.125
        if errn <= 1.0:
            t_new = t_end if last else t + h
            j_out = i_out
            outside = False
            if j_out < t_out.size and t_out[j_out] <= t_new:
                # dense output of order 7 (Hairer's CONTD8): three more stages
                if _dop853_stages(f, p, t, y, h, k, 13, 16, ys) != 0:
                    outside = True
                else:
                    stats[S_NFEV] += 3
                    for i in range(n):
                        dy = y_new[i] - y[i]
                        poly[0, i] = dy
                        poly[1, i] = h * k[0, i] - dy
                        poly[2, i] = 2.0 * dy - h * (k[12, i] + k[0, i])
                    for r in range(4):
                        _accumulate(poly[3 + r], None, h, _D8[r], k, 16)
            while not outside and j_out < t_out.size and t_out[j_out] <= t_new:
                th = (t_out[j_out] - t) / h
                th1 = 1.0 - th
                for i in range(n):
                    # y + th (p0 + th1 (p1 + th (p2 + th1 (p3 + ...)))), by Horner, with
                    # its derivative in th alongside
                    v = 0.0
                    dv = 0.0
                    for r in range(6, -1, -1):
                        g = th if (6 - r) % 2 == 0 else th1
                        dg = 1.0 if (6 - r) % 2 == 0 else -1.0
                        dv = dv * g + (v + poly[r, i]) * dg
                        v = (v + poly[r, i]) * g
                    y_out[j_out, i] = y[i] + v
                    yp_out[j_out, i] = dv / h
                if gap(y_out[j_out], p) >= contact_ratio:
                    outside = True
                    break
                j_out += 1
            if outside:
                stats[S_REJECTED] += 1
                stats[S_CONTACT_REJECTS] += 1
                last_contact = True
                reject = True
                h *= 0.5
                continue
            i_out = j_out
            fac = max(1.0 / 6.0, min(1.0 / 0.333, fac11 / 0.9))
            h_new = h / fac
            if reject:
                h_new = min(h_new, h)
            stats[S_ACCEPTED] += 1
            t = t_new
            for i in range(n):
                y[i] = y_new[i]
                k[0, i] = k[12, i]
            i_step = _record_step(t, y, step_t, step_y, i_step)
            reject = False
            last_contact = False
            if gap(y, p) >= contact_ratio:
                return CONTACT, t, y, h_new, i_out, i_step
            if last:
                return DONE, t, y, h_new, i_out, i_step
            h = h_new
            if step_t.size > 0 and i_step >= step_t.size:
                return STEP_BUFFER_FULL, t, y, h, i_out, i_step
        else:
            stats[S_REJECTED] += 1
            h = h / min(1.0 / 0.333, fac11 / 0.9)
            reject = True


# Rodas4 (Hairer & Wanner, rodas.f METH = 1), transformed form:
# (I/(h g) - J) k_i = f(t + c_i h, y + sum a_ij k_j) + sum (c_ij / h) k_j + h d_i f_t
_GAMMA = 0.25
_RC2, _RC3, _RC4 = 0.386, 0.21, 0.63
_RD1, _RD2, _RD3, _RD4 = 0.25, -0.1043, 0.1035, -0.3620000000000023e-01
_RA21 = 0.1544000000000000e01
_RA31, _RA32 = 0.9466785280815826e00, 0.2557011698983284e00
_RA41, _RA42, _RA43 = 0.3314825187068521e01, 0.2896124015972201e01, 0.9986419139977817e00
_RA51, _RA52 = 0.1221224509226641e01, 0.6019134481288629e01
_RA53, _RA54 = 0.1253708332932087e02, -0.6878860361058950e00
_RC21 = -0.5668800000000000e01
_RC31, _RC32 = -0.2430093356833875e01, -0.2063599157091915e00
_RC41, _RC42, _RC43 = -0.1073529058151375e00, -0.9594562251023355e01, -0.2047028614809616e02
_RC51, _RC52 = 0.7496443313967647e01, -0.1024680431464352e02
_RC53, _RC54 = -0.3399990352819905e02, 0.1170890893206160e02
_RC61, _RC62 = 0.8083246795921522e01, -0.7981132988064893e01
_RC63, _RC64, _RC65 = -0.3152159432874371e02, 0.1631930543123136e02, -0.6058818238834054e01
# continuous extension of order 3, built from the stages (rodas.f, CONTRO): stiff-aware,
# unlike a Hermite cubic, whose f values amplify any error in the stiff direction.
_RD21, _RD22, _RD23 = 0.1012623508344586e02, -0.7487995877610167e01, -0.3480091861555747e02
_RD24, _RD25 = -0.7992771707568823e01, 0.1025137723295662e01
_RD31, _RD32, _RD33 = -0.6762803392801253e00, 0.6087714651680015e01, 0.1643084320892478e02
_RD34, _RD35 = 0.2476722511418386e02, -0.6594389125716872e01


def _rodas4(f, jac_fn, gap, second_order, nb, p, t, y, t_end, h, hmax, rtol, atol, ew, eatol,
            t_out, y_out, yp_out, i_out, step_t, step_y, i_step, max_steps, contact_ratio,
            stats):
    n = y.size
    f0 = np.empty(n)
    fs = np.empty(n)
    ft = np.empty(n)
    nb = nb if (nb > 0 and (nb + 1) * (nb + 1) == n) else 0
    block = second_order and n > 4 and n % 2 == 0 and nb == 0
    second_order = second_order and n == 4
    # the matrix that is factored: W's diagonal block, the Schur complement, or W
    m = nb if nb > 0 else (n // 2 if block else n)
    jac = np.empty((n, nb if nb > 0 else n))  # a variational system's compact: nb columns
    e = np.empty((m, m))
    piv = np.empty(m, dtype=np.int64)
    tmp = np.empty(m)
    s00 = s01 = s10 = s11 = 0.0
    k1 = np.empty(n)
    k2 = np.empty(n)
    k3 = np.empty(n)
    k4 = np.empty(n)
    k5 = np.empty(n)
    k6 = np.empty(n)
    ys = np.empty(n)
    y_new = np.empty(n)
    f_new = np.empty(n)
    y = y.copy()
    ok, i_out = _begin(f, gap, p, t, y, f0, t_out, y_out, yp_out, i_out, contact_ratio, stats)
    if not ok:
        return CONTACT, t, y, h, i_out, i_step
    if h <= 0.0:
        h = _initial_step(f, p, t, y, f0, rtol, atol, 4.0, hmax, ys, fs)
        stats[S_NFEV] += 1
    need_jac = True
    reject = False
    last_contact = False
    first = True
    h_acc = h
    err_acc = 1e-2
    steps = 0
    while True:
        if steps >= max_steps:
            return MAX_STEPS, t, y, h, i_out, i_step
        h, last, collapsed = _next_step(t, h, hmax, t_end)
        if collapsed:
            return (CONTACT if last_contact else COLLAPSE), t, y, h, i_out, i_step
        steps += 1
        if need_jac:
            if jac_fn(t, y, p, jac, ft) != 0:
                return CONTACT, t, y, h, i_out, i_step
            stats[S_NJEV] += 1
            need_jac = False
        fac_e = 1.0 / (h * _GAMMA)
        stats[S_NLU] += 1
        if second_order:
            ok, s00, s01, s10, s11 = _schur_factor(jac, fac_e)
        elif block:
            _block_schur_factor(jac, fac_e, e)
            ok = _lu_factor(e, piv)
        else:
            for i in range(m):
                for j in range(m):
                    e[i, j] = -jac[i, j]
                e[i, i] += fac_e
            ok = _lu_factor(e, piv)
        if not ok:
            h *= 0.5
            stats[S_REJECTED] += 1
            continue
        # the stages' coefficients over h, once a step: a division per state and stage
        # was a tenth of a 24-state step's arithmetic
        ih = 1.0 / h
        c21, c31, c32 = _RC21 * ih, _RC31 * ih, _RC32 * ih
        c41, c42, c43 = _RC41 * ih, _RC42 * ih, _RC43 * ih
        c51, c52, c53, c54 = _RC51 * ih, _RC52 * ih, _RC53 * ih, _RC54 * ih
        c61, c62, c63, c64, c65 = _RC61 * ih, _RC62 * ih, _RC63 * ih, _RC64 * ih, _RC65 * ih
        hd1, hd2, hd3, hd4 = h * _RD1, h * _RD2, h * _RD3, h * _RD4
        for i in range(n):
            k1[i] = f0[i] + hd1 * ft[i]
        _w_solve(second_order, nb, e, piv, jac, fac_e, s00, s01, s10, s11, k1, tmp)
        for i in range(n):
            ys[i] = y[i] + _RA21 * k1[i]
        bad = f(t + _RC2 * h, ys, p, fs)
        if bad == 0:
            for i in range(n):
                k2[i] = fs[i] + c21 * k1[i] + hd2 * ft[i]
            _w_solve(second_order, nb, e, piv, jac, fac_e, s00, s01, s10, s11, k2, tmp)
            for i in range(n):
                ys[i] = y[i] + _RA31 * k1[i] + _RA32 * k2[i]
            bad = f(t + _RC3 * h, ys, p, fs)
        if bad == 0:
            for i in range(n):
                k3[i] = fs[i] + c31 * k1[i] + c32 * k2[i] + hd3 * ft[i]
            _w_solve(second_order, nb, e, piv, jac, fac_e, s00, s01, s10, s11, k3, tmp)
            for i in range(n):
                ys[i] = y[i] + _RA41 * k1[i] + _RA42 * k2[i] + _RA43 * k3[i]
            bad = f(t + _RC4 * h, ys, p, fs)
        if bad == 0:
            for i in range(n):
                k4[i] = fs[i] + c41 * k1[i] + c42 * k2[i] + c43 * k3[i] + hd4 * ft[i]
            _w_solve(second_order, nb, e, piv, jac, fac_e, s00, s01, s10, s11, k4, tmp)
            for i in range(n):
                ys[i] = y[i] + _RA51 * k1[i] + _RA52 * k2[i] + _RA53 * k3[i] + _RA54 * k4[i]
            bad = f(t + h, ys, p, fs)
        if bad == 0:
            for i in range(n):
                k5[i] = fs[i] + c51 * k1[i] + c52 * k2[i] + c53 * k3[i] + c54 * k4[i]
            _w_solve(second_order, nb, e, piv, jac, fac_e, s00, s01, s10, s11, k5, tmp)
            for i in range(n):
                ys[i] += k5[i]
            bad = f(t + h, ys, p, fs)
        if bad == 0:
            for i in range(n):
                k6[i] = (fs[i] + c61 * k1[i] + c62 * k2[i] + c63 * k3[i] + c64 * k4[i]
                         + c65 * k5[i])
            _w_solve(second_order, nb, e, piv, jac, fac_e, s00, s01, s10, s11, k6, tmp)
            for i in range(n):
                y_new[i] = ys[i] + k6[i]
            bad = f(t + h, y_new, p, f_new)
        if bad != 0:
            stats[S_REJECTED] += 1
            stats[S_CONTACT_REJECTS] += 1
            last_contact = True
            reject = True
            h *= 0.25
            continue
        stats[S_NFEV] += 6
        errn = _err_norm(k6, y, y_new, rtol, atol, ew, eatol)
        fac = max(1.0 / 6.0, min(5.0, math.sqrt(math.sqrt(errn)) / 0.9))
        h_new = h / fac
        if errn <= 1.0:
            t_new = t_end if last else t + h
            j_out = i_out
            outside = False
            while j_out < t_out.size and t_out[j_out] <= t_new:
                sg = (t_out[j_out] - t) / h
                sg1 = 1.0 - sg
                for i in range(n):
                    r2 = (_RD21 * k1[i] + _RD22 * k2[i] + _RD23 * k3[i] + _RD24 * k4[i]
                          + _RD25 * k5[i])
                    r3 = (_RD31 * k1[i] + _RD32 * k2[i] + _RD33 * k3[i] + _RD34 * k4[i]
                          + _RD35 * k5[i])
                    y_out[j_out, i] = sg1 * y[i] + sg * (y_new[i] + sg1 * (r2 + sg * r3))
                    yp_out[j_out, i] = (y_new[i] - y[i] + (1.0 - 2.0 * sg) * r2
                                        + sg * (2.0 - 3.0 * sg) * r3) / h
                if gap(y_out[j_out], p) >= contact_ratio:
                    outside = True
                    break
                j_out += 1
            if outside:
                stats[S_REJECTED] += 1
                stats[S_CONTACT_REJECTS] += 1
                last_contact = True
                reject = True
                h *= 0.5
                continue
            i_out = j_out
            if not first:
                facgus = (h_acc / h) * math.sqrt(errn / math.sqrt(err_acc)) / 0.9
                facgus = max(1.0 / 6.0, min(5.0, facgus))
                fac = max(fac, facgus)
                h_new = h / fac
            h_acc = h
            err_acc = max(1e-2, errn)
            first = False
            if reject:
                h_new = min(h_new, h)
            stats[S_ACCEPTED] += 1
            t = t_new
            for i in range(n):
                y[i] = y_new[i]
                f0[i] = f_new[i]
            i_step = _record_step(t, y, step_t, step_y, i_step)
            need_jac = True
            reject = False
            last_contact = False
            if gap(y, p) >= contact_ratio:
                return CONTACT, t, y, h_new, i_out, i_step
            if last:
                return DONE, t, y, h_new, i_out, i_step
            h = h_new
            if step_t.size > 0 and i_step >= step_t.size:
                return STEP_BUFFER_FULL, t, y, h, i_out, i_step
        else:
            stats[S_REJECTED] += 1
            h = h_new
            reject = True


_F8 = types.float64
_I8 = types.int64
_V = types.float64[::1]
_M = types.float64[:, ::1]
_RESULT = types.Tuple((_I8, _F8, _V, _F8, _I8, _I8))
_COMMON = (_V, _F8, _V, _F8, _F8, _F8, _F8, _V, _M, _V, _V, _M, _M, _I8, _V, _M, _I8, _I8,
           _F8, types.int64[::1])
_RHS = types.FunctionType(RHS_SIGNATURE)
_JAC = types.FunctionType(JACOBIAN_SIGNATURE)
_GAP = types.FunctionType(GAP_SIGNATURE)


def _remember_function_addresses() -> None:
    """Look each first-class function's addresses up once.

    On every call of a kernel that takes the system's functions, numba finds their
    addresses again (the compile result, then LLVM's symbol table): 30 us per function,
    0.1 ms per integration, a tenth to a fifth of a Floquet shooting of the paper's rotor.
    A compiled signature's addresses never change, so numba's two lookups are memoized
    (private hooks of ``numba.experimental.function_type``; left as they are if a numba
    release renames them, which only costs that time again).
    """
    from numba.experimental import function_type  # noqa: PLC0415

    for name in ("_get_wrapper_address", "_get_jit_address"):
        lookup = getattr(function_type, name, None)
        if callable(lookup) and not hasattr(lookup, "remembered"):
            setattr(function_type, name, _remembered(lookup))


def _remembered(lookup: Any) -> Any:
    """``lookup(func, sig)`` memoized on its arguments; looked up afresh for a function
    that cannot be a dictionary key (an object of numba's address protocol may not)."""
    known: dict[tuple[Any, Any], Any] = {}

    def remembered(func: Any, sig: Any) -> Any:
        try:
            return known[func, sig]
        except KeyError:
            known[func, sig] = address = lookup(func, sig)
            return address
        except TypeError:
            return lookup(func, sig)

    remembered.remembered = True  # type: ignore[attr-defined]
    return remembered


@functools.cache
def _kernel(method: str) -> Any:
    """The compiled integrator, built on first use (not at import: so that the command line
    can say it is compiling) and cached on disk by numba.

    The system's functions are first-class function arguments of a fixed signature, so
    the integrators are compiled once for every system, and numba's cache can hold them
    (a function specialised on another dispatcher's type is recompiled in each process).
    """
    _remember_function_addresses()
    if method in ("dp5", "dop853"):
        sig = _RESULT(_RHS, _GAP, *_COMMON)
        return njit(sig, cache=True, error_model="numpy")(_dp5 if method == "dp5" else _dop853)
    sig = _RESULT(_RHS, _JAC, _GAP, types.boolean, _I8, *_COMMON)
    return njit(sig, cache=True, error_model="numpy")(_rodas4)


def integrate_chunk(system: System, method: str, p: np.ndarray, t0: float, y0: np.ndarray,
                    t_end: float, *, h0: float, hmax: float, rtol: float, atol: np.ndarray,
                    error_weights: np.ndarray, error_atol: np.ndarray, t_out: np.ndarray,
                    y_out: np.ndarray, yp_out: np.ndarray, i_out: int, step_t: np.ndarray,
                    step_y: np.ndarray, i_step: int, max_steps: int, contact_ratio: float,
                    stats: np.ndarray) -> tuple[int, float, np.ndarray, float, int, int]:
    """One call of a compiled integrator on ``system`` from ``t0`` towards ``t_end``.

    ``error_weights`` (m x n) and ``error_atol`` (m) add linear combinations of the state
    to the error control (m may be 0). Returns ``(status, t, y, h_next, i_out, i_step)``;
    ``y_out`` (the dense output) and ``yp_out`` (its time derivative) rows
    ``[i_out_in, i_out)`` and ``step_*`` rows ``[i_step_in, i_step)`` were written,
    ``stats`` updated in place.
    """
    common = (np.ascontiguousarray(p, dtype=float), float(t0),
              np.ascontiguousarray(y0, dtype=float), float(t_end), float(h0), float(hmax),
              float(rtol), np.ascontiguousarray(atol, dtype=float),
              np.ascontiguousarray(error_weights, dtype=float).reshape(-1, len(y0)),
              np.ascontiguousarray(error_atol, dtype=float), t_out, y_out, yp_out,
              int(i_out), step_t, step_y, int(i_step), int(max_steps), float(contact_ratio),
              stats)
    if method in ("dp5", "dop853"):
        result = _kernel(method)(system.rhs, system.gap, *common)
    else:
        result = _kernel("rodas4")(system.rhs, system.jacobian, system.gap,
                                   system.second_order, system.variational_of, *common)
    status, t, y, h, i_out, i_step = result
    return int(status), float(t), y, float(h), int(i_out), int(i_step)


def _derivatives(f, t, y, p, out):
    for k in range(t.size):
        f(t[k], y[k], p, out[k])


@functools.cache
def _derivatives_kernel() -> Any:
    return njit(types.void(_RHS, _V, _M, _V, _M), cache=True, error_model="numpy",
                **UNCOUNTED)(_derivatives)


def system_derivatives(system: System, t: np.ndarray, y: np.ndarray, p: np.ndarray,
                       out: np.ndarray) -> None:
    """``system``'s right-hand side at each sample (rows of ``y``, times ``t``) into the
    rows of ``out``: the derivative at the step points of a run kept step by step."""
    _derivatives_kernel()(system.rhs, np.ascontiguousarray(t, dtype=float),
                          np.ascontiguousarray(y, dtype=float),
                          np.ascontiguousarray(p, dtype=float), out)


def compile_kernels(methods: tuple[str, ...] = METHODS) -> float:
    """Compile (or load from numba's disk cache) the integrators ``methods``, only once
    each in a process; returns the seconds it took. Called before timing a run so that
    its wall time is integration only; a run compiles only the methods it uses (each
    takes 4-7 s to compile on first use)."""
    start = time.perf_counter()
    for method in methods:
        _kernel(method)
    return time.perf_counter() - start
