"""The film model chosen by its film block, inside compiled code.

numba cannot call a function chosen at run time from a table without losing inlining, so
each dispatcher branches on the block's first entry, the index of
:data:`oilwhirl.films.FILM_MODELS`. The block (float64) is ``[index]`` for the closed-form
films and ``[index, table...]`` for the finite film (:mod:`oilwhirl.films.tabulated`):
what a model needs beyond the bearing's geometry travels with it, in the rotor's
parameter vector and in every kernel's arguments.
"""

from __future__ import annotations

from oilwhirl.films import long, short, tabulated, tabulated_reynolds
from oilwhirl.kernels import kernel

__all__ = ["closed_coefficients", "closed_force_coefficients", "film_coefficients",
           "film_force_coefficients", "film_prefactor", "prefactor_of"]


@kernel(inline=True)
def prefactor_of(index, viscosity, bore_radius, length, clearance):
    """The force scale K (N s) of the model with compiled ``index`` from eta (Pa s), R,
    L and c (m): the short film's, or the long film's scale, in which the long film and
    both finite films' tables are written."""
    if index >= 1:
        return long.prefactor(viscosity, bore_radius, length, clearance)
    return short.prefactor(viscosity, bore_radius, length, clearance)


@kernel(inline=True)
def film_prefactor(film, viscosity, bore_radius, length, clearance):
    """The model's force scale K (N s), its block's :func:`prefactor_of`."""
    return prefactor_of(film[0], viscosity, bore_radius, length, clearance)


@kernel(inline=True)
def closed_force_coefficients(film, at, eps):
    """``(alpha, beta, a, b, cc)`` at eccentricity ratio ``eps`` of the closed-form films
    (short, long). The block starts at ``film[at]`` (the rotor passes its parameter
    vector and the block's offset, so that no array view is made in the hot loop).

    The rotor's kernels call each family of films apart (closed forms, the finite
    pi-film's table, the Reynolds film), so that none links another's code: a branch to
    a table costs the closed forms' right-hand side a sixth of its time, and every
    process that loads the kernels loads what they link."""
    if film[at] == 1:
        return long.force_coefficients(eps)
    return short.force_coefficients(eps)


@kernel(inline=True)
def film_force_coefficients(film, at, eps):
    """:func:`closed_force_coefficients` of any model; for the Reynolds-condition film,
    which is not affine in the velocity, only its rest (alpha, beta), for the callers
    that ask at u = 0."""
    if film[at] == 3:
        alpha, beta = tabulated_reynolds.static_coefficients(film, at, eps)
        return alpha, beta, 0.0, 0.0, 0.0
    if film[at] == 2:
        return tabulated.force_coefficients(film, at, eps)
    return closed_force_coefficients(film, at, eps)


@kernel
def closed_coefficients(film, at, eps):
    """The closed-form films' coefficient functions at eccentricity ratio ``eps``.

    Returns ``(alpha, beta, dalpha, dbeta, alpha/eps, beta/eps, a, b, cc, da, db, dcc,
    (a - cc)/eps, b/eps)``, derivatives with respect to eps; the ratios are returned in a
    form that is finite (or, where the model is singular, bounded) at eps = 0.

    An ordinary call, not inlined: only the Jacobians need it, once a step, and one
    compiled copy instead of one per caller saves seconds of first-use compiling.
    """
    if film[at] == 1:
        return long.coefficients(eps)
    return short.coefficients(eps)


@kernel
def film_coefficients(film, at, eps):
    """:func:`closed_coefficients` of any model (the finite pi-film's from its table);
    for the Reynolds-condition film, which is not affine, alpha and beta (all the
    equilibrium's start reads) and zeros."""
    if film[at] == 3:
        alpha, beta = tabulated_reynolds.static_coefficients(film, at, eps)
        return (alpha, beta, 0.0, 0.0, alpha / max(eps, 1e-300), beta / max(eps, 1e-300),
                0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    if film[at] == 2:
        return tabulated.coefficients(film, at, eps)
    return closed_coefficients(film, at, eps)
