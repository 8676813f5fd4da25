"""The infinitely long bearing with a pi-film (Sommerfeld's solution, Guembel's condition).

The long-bearing Reynolds equation ``d/dpsi (h^3 dp/dpsi) = 12 eta R^2 (w/2 dh/dpsi +
dh/dt)`` is linear in its sources, so on the pressure arc ``psi`` in ``(-pi, 0)`` (the
converging half, from the maximum film to the minimum), with ``p = 0`` at both ends, the
force is affine in the relative velocity with the same structure as the short bearing::

    A = K w (alpha n + beta t)      B = K/c (a n n' + b (n t' + t n') + cc t t')

with ``K = eta R^3 L / c^2``, ``q = 2 + eps^2`` and ``s = 1 - eps^2``::

    alpha = 12 eps^2 / (q s)        beta = -6 pi eps / (q sqrt(s))
    a = 6 pi / s^1.5 - 96 / (pi q s^1.5)
    b = -24 eps / (q s) = -2 alpha / eps     cc = 12 pi / (q sqrt(s)) = -2 beta / eps

The wedge part is Sommerfeld's full-film pressure, which vanishes at both ends of the arc
by itself; the squeeze part solves the same equation with ``p = 0`` at both ends, so the
damping matrix is symmetric (the operator is self-adjoint on the fixed arc). The static
part reproduces the textbook half-Sommerfeld long bearing: load
``W = 6 eta w R^3 L eps sqrt(pi^2 (1 - eps^2) + 4 eps^2) / (c^2 (2 + eps^2)(1 - eps^2))``
and attitude angle ``tan phi = pi sqrt(1 - eps^2) / (2 eps)`` (Hamrock, Schmid and
Jacobson, *Fundamentals of Fluid Film Lubrication*, 2nd ed., Marcel Dekker 2004, ch. 10,
infinitely long journal bearing, half-Sommerfeld solution).

Unlike the short bearing, the squeeze damping at the centre is not isotropic: ``a(0) =
6 pi - 48/pi`` against ``cc(0) = 6 pi``, because the squeeze pressure over a half arc is
not local in ``psi``. With the pi-film arc tied to the line of centres, ``B`` therefore
depends on the direction of ``d`` as ``eps -> 0``, and its derivative along the tangent,
``(a - cc)/eps``, grows like ``1/eps`` there; it is evaluated with eps no smaller than
``1e-8``. That is the model's property, not a numerical choice: a loaded journal does
not pass through the centre.
"""

from __future__ import annotations

import math

from oilwhirl.kernels import kernel

_PI = math.pi
_EPS_FLOOR = 1e-8


@kernel(inline=True)
def prefactor(viscosity, bore_radius, length, clearance):
    """K = eta R^3 L / c^2, N s."""
    r_c = bore_radius / clearance
    return viscosity * bore_radius * length * r_c * r_c


@kernel(inline=True)
def force_coefficients(eps):
    """See :func:`oilwhirl.films.film_force_coefficients`."""
    e2 = eps * eps
    inv_q = 1.0 / (2.0 + e2)
    inv_s = 1.0 / (1.0 - e2)
    inv_rs = math.sqrt(inv_s)
    return (12.0 * e2 * inv_q * inv_s, -6.0 * _PI * eps * inv_q * inv_rs,
            (6.0 * _PI - 96.0 / _PI * inv_q) * inv_s * inv_rs, -24.0 * eps * inv_q * inv_s,
            12.0 * _PI * inv_q * inv_rs)


@kernel(inline=True)
def coefficients(eps):
    """See :func:`oilwhirl.films.film_coefficients` for the tuple returned."""
    e2 = eps * eps
    q = 2.0 + e2
    s = 1.0 - e2
    rs = math.sqrt(s)
    s15 = s * rs
    qs = q * s
    alpha = 12.0 * e2 / qs
    beta = -6.0 * _PI * eps / (q * rs)
    dalpha = 24.0 * eps * (2.0 + e2 * e2) / (qs * qs)
    dbeta = -6.0 * _PI * (2.0 - e2 + 2.0 * e2 * e2) / (q * q * s15)
    alpha_e = 12.0 * eps / qs
    beta_e = -6.0 * _PI / (q * rs)
    a = 6.0 * _PI / s15 - 96.0 / (_PI * q * s15)
    b = -24.0 * eps / qs
    cc = 12.0 * _PI / (q * rs)
    da = 18.0 * _PI * eps / (s15 * s) - 96.0 * eps * (4.0 + 5.0 * e2) / (_PI * q * q * s15 * s)
    db = -24.0 * (2.0 + e2 + 3.0 * e2 * e2) / (qs * qs)
    dcc = 36.0 * _PI * eps * e2 / (q * q * s15)
    ef = max(eps, _EPS_FLOOR)
    amc_e = (18.0 * _PI * ef - 96.0 / (_PI * ef)) / (q * s15)
    b_e = -24.0 / qs
    return (alpha, beta, dalpha, dbeta, alpha_e, beta_e,
            a, b, cc, da, db, dcc, amc_e, b_e)
