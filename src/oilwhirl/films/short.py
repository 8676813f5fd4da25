"""The short-bearing pi-film of the seed paper, eqs. (8)–(9) (Ocvirk's short bearing).

Coefficients of ``A = K w (alpha n + beta t)`` and ``B = K/c (a n n' + b (n t' + t n') +
cc t t')`` as functions of the eccentricity ratio, with ``K = eta R L^3 / c^2`` and
``s = 1 - eps^2``::

    alpha = eps^2 / s^2            beta = -pi eps / (4 s^1.5)
    a = pi (1 + 2 eps^2) / (2 s^2.5)     b = -2 eps / s^2     cc = pi / (2 s^1.5)

References
----------
.. [1] Seed paper, eqs. (8)–(9).
.. [2] E. Kramer, *Dynamics of Rotors and Foundations*, Springer, 1993 (short pi-film).
"""

from __future__ import annotations

import math

from oilwhirl.kernels import kernel

_PI = math.pi


@kernel(inline=True)
def prefactor(viscosity, bore_radius, length, clearance):
    """K = eta R L (L/c)^2, N s: the factor in front of eqs. (8)–(9)."""
    ell_c = length / clearance
    return viscosity * bore_radius * length * ell_c * ell_c


@kernel(inline=True)
def force_coefficients(eps):
    """See :func:`oilwhirl.films.film_force_coefficients`."""
    e2 = eps * eps
    inv_s = 1.0 / (1.0 - e2)
    inv_s15 = inv_s / math.sqrt(1.0 - e2)  # two divisions in all: this is the hot loop
    return (e2 * inv_s * inv_s, -0.25 * _PI * eps * inv_s15,
            0.5 * _PI * (1.0 + 2.0 * e2) * inv_s15 * inv_s, -2.0 * eps * inv_s * inv_s,
            0.5 * _PI * inv_s15)


@kernel(inline=True)
def coefficients(eps):
    """See :func:`oilwhirl.films.film_coefficients` for the tuple returned."""
    e2 = eps * eps
    s = 1.0 - e2
    s2 = s * s
    s15 = s * math.sqrt(s)  # s**1.5 without pow(): this is the hot loop
    s25 = s15 * s
    alpha = e2 / s2
    beta = -_PI * eps / (4.0 * s15)
    dalpha = 2.0 * eps * (1.0 + e2) / (s2 * s)
    dbeta = -_PI * (1.0 + 2.0 * e2) / (4.0 * s25)
    alpha_e = eps / s2
    beta_e = -_PI / (4.0 * s15)
    a = _PI * (1.0 + 2.0 * e2) / (2.0 * s25)
    b = -2.0 * eps / s2
    cc = _PI / (2.0 * s15)
    da = 3.0 * _PI * eps * (3.0 + 2.0 * e2) / (2.0 * s25 * s)
    db = -2.0 * (1.0 + 3.0 * e2) / (s2 * s)
    dcc = 3.0 * _PI * eps / (2.0 * s25)
    amc_e = 3.0 * _PI * eps / (2.0 * s25)
    b_e = -2.0 / s2
    return (alpha, beta, dalpha, dbeta, alpha_e, beta_e,
            a, b, cc, da, db, dcc, amc_e, b_e)
