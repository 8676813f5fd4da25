"""The variational equations of any system of n states, as compiled kernels.

State of the augmented system, ``(n + 1)^2`` values::

    x (n) | Phi = dx/dx0 (n x n, row-major) | s = dx/d omega0 (n) | tau (1)

with ``x' = f``, ``Phi' = J Phi``, ``s' = J s + df/d omega0`` and ``tau' = tr J``, so that
``Phi(T)`` over a period is the monodromy matrix and ``det Phi(T) = exp(tau(T))`` checks
it (Liouville). The kernels take the system's own compiled functions as arguments and are
inlined into two small wrappers that each system module defines at module level (see
:mod:`oilwhirl.systems.rigid`): inlined, the wrappers are cached on disk by numba like any
other kernel, while a jitted function that received the dispatchers as run-time values
would be compiled again in every process.

A system provides, with ``p`` its parameter vector:

- ``rhs(t, x, p, out) -> int`` and ``jacobian(t, x, p, jac, dfdt) -> int`` (non-zero:
  ``x`` outside the system's domain), as for the integrators;
- ``sensitivity(t, x, p, out)``: ``df/d omega0`` (the speed parameter);
- ``scale(p, out) -> float``: the size of each state into ``out`` and a time scale, for
  the difference steps of the Jacobian's coupling terms.

References
----------
.. [1] E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential Equations I*,
   Section I.14 (variational equations), 2nd ed., Springer 1993.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = [
    "augmented_size",
    "initial_augmented_state",
    "split_augmented_state",
    "variational_jacobian",
    "variational_rhs",
]


BLAS_FROM = 16
"""From this many states on, the product J Phi is BLAS's (dgemm); below, plain loops."""


def augmented_size(n: int) -> int:
    """The number of values of the variational system of an n-state system."""
    return (n + 1) * (n + 1)


def initial_augmented_state(x0: np.ndarray) -> np.ndarray:
    """``(x0, I, 0, 0)``: the variational system's state at the start of a trajectory."""
    n = x0.size
    return np.concatenate([x0, np.eye(n).ravel(), np.zeros(n), [0.0]])


def split_augmented_state(y: np.ndarray, n: int
                          ) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """``(x, Phi, s, tau)`` of an augmented state (copies)."""
    return (y[:n].copy(), y[n:n + n * n].reshape(n, n).copy(),
            y[n + n * n:2 * n + n * n].copy(), float(y[2 * n + n * n]))


@njit(cache=True, error_model="numpy", inline="always")
def variational_rhs(rhs, jacobian, sensitivity, n, t, y, p, out):
    """d/dt of the augmented state of an ``n``-state system into ``out``; 1 where ``x``
    leaves the domain. ``n`` is passed as the system's constant, so that the compiler
    sees fixed loop bounds once this is inlined.

    ``out`` is the only scratch: J is written into the block of Phi', df/dt into that of
    x' and f_w into that of s', each overwritten by its own result once J's row is no
    longer needed (x' = f comes last). Below :data:`BLAS_FROM` states no array is made,
    so that the rigid and Jeffcott rotors' variational equations compile without
    numba's reference counting (the branch to BLAS is pruned for their constant ``n``);
    from it on, BLAS forms the product of J's lower rows and Phi."""
    phi0, sens0, tau = n, n + n * n, 2 * n + n * n
    x = y[:n]
    jac = out[phi0:sens0].reshape((n, n))
    if jacobian(t, x, p, jac, out[:n]) != 0:
        return 1
    sensitivity(t, x, p, out[sens0:tau])
    # Every system is second order, y = (q, v) with q' = v: the upper half of J is
    # (0, I), so J Phi's upper half is Phi's lower half and J s + f_w's is s's lower half
    # (what the full product gives, bit for bit, at half its cost).
    h = n // 2
    trace = 0.0
    for i in range(h, n):
        trace += jac[i, i]
    for i in range(h):
        out[sens0 + i] += y[sens0 + i + h]
    for i in range(h, n):
        acc = out[sens0 + i]
        for k in range(n):
            acc += jac[i, k] * y[sens0 + k]
        out[sens0 + i] = acc
    if n >= BLAS_FROM:  # a flexible rotor's: BLAS's product is 3x faster at 24 states
        product = np.dot(jac[h:], y[phi0:sens0].reshape((n, n)))
        for i in range(h, n):
            for j in range(n):
                out[phi0 + n * i + j] = product[i - h, j]
    else:  # a rigid or Jeffcott rotor's: a call to BLAS costs more than the loops
        for i in range(h, n):
            row = phi0 + n * i
            for k in range(n):  # J's row, out of the way of Phi's (x' is written last)
                out[k] = out[row + k]
            for j in range(n):
                out[row + j] = 0.0
            for k in range(n):
                a = out[k]
                if a == 0.0:
                    continue
                col = phi0 + n * k
                for j in range(n):
                    out[row + j] += a * y[col + j]
    for i in range(h):
        for j in range(n):
            out[phi0 + n * i + j] = y[phi0 + n * (i + h) + j]
    out[tau] = trace
    return rhs(t, x, p, out[:n])


@njit(cache=True, error_model="numpy", inline="always")
def _diagonal_blocks(j0, f_t, n, jac, dfdt):
    """J and df/dt of the state into the augmented ``jac`` and ``dfdt``; for the whole
    matrix (not its first n columns) also the zeros and the blocks I (x) J and J of Phi
    and s (:func:`variational_jacobian`)."""
    size = dfdt.size
    if jac.shape[1] == n < size:  # compact: the first n columns only
        for i in range(n):
            for k in range(n):
                jac[i, k] = j0[i, k]
            dfdt[i] = f_t[i]
        return
    phi0, sens0 = n, n + n * n
    for a in range(size):
        for b in range(size):
            jac[a, b] = 0.0
    for i in range(n):
        for k in range(n):
            jac[i, k] = j0[i, k]
            for j in range(n):
                jac[phi0 + n * i + j, phi0 + n * k + j] = j0[i, k]
            jac[sens0 + i, sens0 + k] = j0[i, k]
        dfdt[i] = f_t[i]


@njit(cache=True, error_model="numpy", inline="always")
def variational_jacobian(jacobian, sensitivity, scale, n, t, y, p, jac, dfdt):
    """The augmented system's Jacobian into ``jac`` and its time derivative into ``dfdt``.

    ``jac`` is either the whole (size x size) matrix or, with shape (size, n), only its
    first n columns: J and the couplings, all that is not implied by J (the diagonal
    blocks are J, I (x) J, J and 0, every other entry is zero). Rodas4 asks for the
    compact form (:func:`oilwhirl.solvers.integrators._variational_solve`), which spares
    it (n + 1)^4 entries to write at every step.

    The diagonal blocks (J, I (x) J, J) are exact; the couplings d(J Phi)/dx,
    d(J s + f_w)/dx, d tr J/dx and the time derivatives are central differences of the
    analytic J and f_w (no second derivatives by hand; the error is O(delta^2) ~ 1e-12
    relative, below what Rodas4's order conditions notice)."""
    phi0, sens0, tau = n, n + n * n, 2 * n + n * n
    x = y[:n].copy()
    j0 = np.empty((n, n))
    f_t = np.empty(n)
    if jacobian(t, x, p, j0, f_t) != 0:
        return 1
    _diagonal_blocks(j0, f_t, n, jac, dfdt)
    sizes = np.empty(n)
    time_scale = scale(p, sizes)
    jp = np.empty((n, n))
    jm = np.empty((n, n))
    fwp = np.empty(n)
    fwm = np.empty(n)
    scratch = np.empty(n)
    xp = np.empty(n)
    row = np.empty(n)
    for m in range(n + 1):  # the n state directions, then time
        if m < n:
            delta = 1e-6 * max(abs(x[m]), sizes[m])
            for i in range(n):
                xp[i] = x[i]
            xp[m] = x[m] + delta
            ok = jacobian(t, xp, p, jp, scratch) == 0
            sensitivity(t, xp, p, fwp)
            xp[m] = x[m] - delta
            ok = ok and jacobian(t, xp, p, jm, scratch) == 0
            sensitivity(t, xp, p, fwm)
        else:
            delta = 1e-6 * time_scale
            ok = jacobian(t + delta, x, p, jp, scratch) == 0
            sensitivity(t + delta, x, p, fwp)
            ok = ok and jacobian(t - delta, x, p, jm, scratch) == 0
            sensitivity(t - delta, x, p, fwm)
        if not ok:
            return 1
        inv = 0.5 / delta
        trace = 0.0
        for i in range(n):
            for k in range(n):
                jp[i, k] = (jp[i, k] - jm[i, k]) * inv  # dJ/dx_m (or dJ/dt), in place
            trace += jp[i, i]
        for i in range(n):
            # Row i of dJ/dx_m times Phi and s. A film moves only its journal's rows and
            # columns of J, so most of dJ/dx_m is exactly zero: skipping those terms
            # makes this O(n^3 + nonzeros n) instead of O(n^4) per direction.
            for j in range(n):
                row[j] = 0.0
            acc = (fwp[i] - fwm[i]) * inv
            for k in range(n):
                d = jp[i, k]
                if d == 0.0:
                    continue
                col = phi0 + n * k
                for j in range(n):
                    row[j] += d * y[col + j]
                acc += d * y[sens0 + k]
            if m < n:
                for j in range(n):
                    jac[phi0 + n * i + j, m] = row[j]
                jac[sens0 + i, m] = acc
            else:
                for j in range(n):
                    dfdt[phi0 + n * i + j] = row[j]
                dfdt[sens0 + i] = acc
        if m < n:
            jac[tau, m] = trace
        else:
            dfdt[tau] = trace
    return 0
