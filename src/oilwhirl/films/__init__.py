"""Film models: the closed-form coefficient functions of the oil film, one module each.

Every model here is a plain circular bearing with its pressure arc tied to the line of
centres, so by rotational symmetry its force on the shell is affine in the relative
velocity ``u`` and depends on the relative position ``d`` through the eccentricity ratio
and the frame ``n = d/|d|``, ``t = J n`` only::

    f_shell = K w (alpha n + beta t) + K/c (a n n' + b (n t' + t n') + cc t t') u

A model supplies ``prefactor(eta, R, L, c) = K``, ``force_coefficients(eps)`` (the five
functions, for the right-hand sides) and ``coefficients(eps)`` (with their
eps-derivatives and the ratios that stay finite at the centre, for the Jacobians);
:mod:`oilwhirl.films.force` assembles forces and analytic Jacobians from them for every solver.

Adding a model is one new module with those two compiled functions and its registration
here: a name in :data:`FILM_MODELS` and a branch in each dispatcher below (numba needs
the branch to compile the call). Nothing in the integrators or the analyses changes.
"""

from __future__ import annotations

from numba import njit

from oilwhirl.films import long, short

__all__ = ["FILM_MODELS", "FILM_MODEL_DOCS", "film_coefficients", "film_force_coefficients",
           "film_prefactor", "model_index"]

FILM_MODELS: tuple[str, ...] = ("short", "long")
"""Names of the film models, in the order of their index in the compiled kernels."""

FILM_MODEL_DOCS: dict[str, str] = {
    "short": "short-bearing pi-film of the seed paper (Ocvirk), for L/D up to about 0.5",
    "long": "infinitely long pi-film (Sommerfeld, Guembel's condition), for L/D > 2",
}


def model_index(name: str) -> int:
    """The compiled kernels' index of a film model named in :data:`FILM_MODELS`."""
    return FILM_MODELS.index(name)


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
