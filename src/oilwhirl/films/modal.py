"""The finite pi-film by separation of variables: axial modes, each a two-point problem.

On the pi-film's arc ``theta`` in ``(0, pi)`` from the line of maximum film thickness
(``H = 1 + eps cos theta``, ``P = 0`` at both ends and at the bearing's edges) neither
``H`` nor the sources depend on the axial position, so the Reynolds equation of
:mod:`oilwhirl.films.reynolds` separates exactly: with ``P = sum_k p_k(theta)
cos(kappa_k Z)``, ``kappa_k = (2k + 1) pi / 2``, each mode solves::

    (H^3 p_k')' - lam kappa_k^2 H^3 p_k = c_k s(theta),   c_k = 2 (-1)^k / kappa_k

(``lam = (D/L)^2``), and ``int_0^1 P dZ = sum_k (-1)^k p_k / kappa_k``. Each mode is a
tridiagonal system (second-order finite volumes, the same as the two-dimensional
solver's circumferential scheme); the modes beyond ``n_modes`` follow from the local
balance ``p_k ~ -c_k s / (lam kappa_k^2 H^3)`` and are summed in closed form
(``sum_k kappa_k^-4 = 1/6``). Thousands of times cheaper than the two-dimensional solve
and independent of it, this builds the finite film's tables
(:mod:`oilwhirl.films.finite_table`); the tests check the two against each other.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["pi_film_coefficients"]


@njit(cache=True, error_model="numpy")
def _modal(lam, eps, n, n_modes, orders):
    """``(alpha, beta, a, b, cc)`` in the long film's scale on ``n`` cells over the arc,
    row 0; rows ``1 .. orders`` their Taylor coefficients in ``delta = lam' / lam - 1``
    (``lam = (D/L)^2``). Mode ``k``'s operator is ``T - lam kappa_k^2 H^3``, so the
    coefficients ``p_j = lam^j / j! d^j p / d lam^j`` solve
    ``(T - lam kappa^2 H^3) p_j = lam kappa^2 H^3 p_(j-1)`` with the same elimination;
    the tail's ``1/lam`` gives ``(-1)^j`` times its value."""
    dth = math.pi / n
    m = n - 1  # interior nodes
    aw = np.empty(m)
    ae = np.empty(m)
    h3 = np.empty(m)
    src = np.empty((3, m))  # wedge (omega = 1), radial squeeze, tangential squeeze
    cos_t = np.empty(m)
    sin_t = np.empty(m)
    for j in range(m):
        t = (j + 1) * dth
        hw = 1.0 + eps * math.cos(t - 0.5 * dth)
        he = 1.0 + eps * math.cos(t + 0.5 * dth)
        hn = 1.0 + eps * math.cos(t)
        aw[j] = hw * hw * hw / (dth * dth)
        ae[j] = he * he * he / (dth * dth)
        h3[j] = hn * hn * hn
        cos_t[j], sin_t[j] = math.cos(t), math.sin(t)
        src[0, j] = (he - hw) / dth
        src[1, j] = 2.0 * cos_t[j]
        src[2, j] = 2.0 * sin_t[j]
    # I[order, s, g] = int_0^1 int P_s g dtheta dZ for the sources s and weights g = cos,
    # sin
    total = np.zeros((orders + 1, 3, 2))
    diag = np.empty(m)
    factor = np.empty(m)
    rhs = np.empty((3, m))
    tail = 1.0 / 6.0
    for k in range(n_modes):
        kappa = (2 * k + 1) * 0.5 * math.pi
        tail -= kappa ** -4
        weight = 2.0 / (kappa * kappa)  # c_k (-1)^k / kappa_k
        for j in range(m):
            diag[j] = -(aw[j] + ae[j]) - lam * kappa * kappa * h3[j]
        # Thomas: sub-diagonal aw[j] (j >= 1), super-diagonal ae[j] (j < m - 1)
        for j in range(1, m):
            factor[j] = aw[j] / diag[j - 1]
            diag[j] -= factor[j] * ae[j - 1]
        for order in range(orders + 1):
            for s in range(3):
                for j in range(m):
                    # rhs holds the previous order's solution
                    rhs[s, j] = (src[s, j] if order == 0
                                 else lam * kappa * kappa * h3[j] * rhs[s, j])
                for j in range(1, m):
                    rhs[s, j] -= factor[j] * rhs[s, j - 1]
                rhs[s, m - 1] /= diag[m - 1]
                for j in range(m - 2, -1, -1):
                    rhs[s, j] = (rhs[s, j] - ae[j] * rhs[s, j + 1]) / diag[j]
                ic, is_ = 0.0, 0.0
                for j in range(m):
                    ic += rhs[s, j] * cos_t[j]
                    is_ += rhs[s, j] * sin_t[j]
                total[order, s, 0] += weight * ic * dth
                total[order, s, 1] += weight * is_ * dth
    # the modes beyond: p_k = -c_k s / (lam kappa_k^2 H^3), summed over k >= n_modes
    for s in range(3):
        ic, is_ = 0.0, 0.0
        for j in range(m):
            ic += src[s, j] * cos_t[j] / h3[j]
            is_ += src[s, j] * sin_t[j] / h3[j]
        for order in range(orders + 1):
            sign = -1.0 if order % 2 else 1.0
            total[order, s, 0] -= sign * 2.0 * tail / lam * ic * dth
            total[order, s, 1] -= sign * 2.0 * tail / lam * is_ * dth
    # F_shell = -6 K int int P (cos n + sin t) in the long film's scale K = eta R^3 L / c^2
    out = np.empty((orders + 1, 5))
    for order in range(orders + 1):
        out[order, 0] = -6.0 * total[order, 0, 0]
        out[order, 1] = -6.0 * total[order, 0, 1]
        out[order, 2] = -6.0 * total[order, 1, 0]
        out[order, 3] = -6.0 * total[order, 1, 1]
        out[order, 4] = -6.0 * total[order, 2, 1]
    return out


def pi_film_coefficients(slenderness: float, eps: float, *, cells: int = 1600,
                         modes: int = 120, orders: int = 0) -> np.ndarray:
    """The finite pi-film's ``(alpha, beta, a, b, cc)`` at ``eps`` for ``slenderness``
    (L over the bore's diameter), in the long film's scale ``K = eta R^3 L / c^2``:
    ``cells`` and ``2 cells`` over the arc, extrapolated (Richardson, second order).
    With ``orders > 0``, shape ``(orders + 1, 5)``: row 0 those, the rows after their
    Taylor coefficients in ``delta = (D/L)'^2 / (D/L)^2 - 1``."""
    lam = 1.0 / slenderness ** 2
    coarse = _modal(lam, eps, cells, modes, orders)
    fine = _modal(lam, eps, 2 * cells, modes, orders)
    series = (4.0 * fine - coarse) / 3.0
    return series if orders > 0 else series[0]
