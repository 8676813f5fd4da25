"""The film model chosen by its film block, inside compiled code.

numba cannot call a function chosen at run time from a table without losing inlining, so
each dispatcher branches on the block's first entry, the index of
:data:`oilwhirl.films.FILM_MODELS`. The block (float64) is ``[index]`` for the closed-form
films and ``[index, table...]`` for the finite film (:mod:`oilwhirl.films.tabulated`):
what a model needs beyond the bearing's geometry travels with it, in the rotor's
parameter vector and in every kernel's arguments.
"""

from __future__ import annotations

from numba import njit

from oilwhirl.films import long, short, tabulated

__all__ = ["film_coefficients", "film_force_coefficients", "film_prefactor"]


@njit(cache=True, error_model="numpy", inline="always")
def film_prefactor(film, viscosity, bore_radius, length, clearance):
    """The model's force scale K (N s) from eta (Pa s), R, L and c (m); the finite film's
    table is in the long film's scale."""
    if film[0] == 1 or film[0] == 2:
        return long.prefactor(viscosity, bore_radius, length, clearance)
    return short.prefactor(viscosity, bore_radius, length, clearance)


@njit(cache=True, error_model="numpy", inline="always")
def film_force_coefficients(film, eps):
    """``(alpha, beta, a, b, cc)`` at eccentricity ratio ``eps``: what the force needs."""
    if film[0] == 1:
        return long.force_coefficients(eps)
    if film[0] == 2:
        return tabulated.force_coefficients(film, eps)
    return short.force_coefficients(eps)


@njit(cache=True, error_model="numpy")
def film_coefficients(film, eps):
    """The model's dimensionless coefficient functions at eccentricity ratio ``eps``.

    Returns ``(alpha, beta, dalpha, dbeta, alpha/eps, beta/eps, a, b, cc, da, db, dcc,
    (a - cc)/eps, b/eps)``, derivatives with respect to eps; the ratios are returned in a
    form that is finite (or, where the model is singular, bounded) at eps = 0.

    An ordinary call, not inlined: only the Jacobians need it, once a step, and one
    compiled copy instead of one per caller saves seconds of first-use compiling.
    """
    if film[0] == 1:
        return long.coefficients(eps)
    if film[0] == 2:
        return tabulated.coefficients(film, eps)
    return short.coefficients(eps)
