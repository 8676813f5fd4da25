"""The film model chosen by its index, inside compiled code.

numba cannot call a function chosen at run time from a table without losing inlining, so
each dispatcher branches on the index of :data:`oilwhirl.films.FILM_MODELS`.
"""

from __future__ import annotations

from numba import njit

from oilwhirl.films import long, short

__all__ = ["film_coefficients", "film_force_coefficients", "film_prefactor"]


@njit(cache=True, error_model="numpy", inline="always")
def film_prefactor(model, viscosity, bore_radius, length, clearance):
    """The model's force scale K (N s) from eta (Pa s), R, L and c (m)."""
    if model == 1:
        return long.prefactor(viscosity, bore_radius, length, clearance)
    return short.prefactor(viscosity, bore_radius, length, clearance)


@njit(cache=True, error_model="numpy", inline="always")
def film_force_coefficients(model, eps):
    """``(alpha, beta, a, b, cc)`` at eccentricity ratio ``eps``: what the force needs."""
    if model == 1:
        return long.force_coefficients(eps)
    return short.force_coefficients(eps)


@njit(cache=True, error_model="numpy")
def film_coefficients(model, eps):
    """The model's dimensionless coefficient functions at eccentricity ratio ``eps``.

    Returns ``(alpha, beta, dalpha, dbeta, alpha/eps, beta/eps, a, b, cc, da, db, dcc,
    (a - cc)/eps, b/eps)``, derivatives with respect to eps; the ratios are returned in a
    form that is finite (or, where the model is singular, bounded) at eps = 0.

    An ordinary call, not inlined: only the Jacobians need it, once a step, and one
    compiled copy instead of one per caller saves seconds of first-use compiling.
    """
    if model == 1:
        return long.coefficients(eps)
    return short.coefficients(eps)
