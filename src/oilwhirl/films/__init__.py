"""Film models: the closed-form coefficient functions of the oil film, one module each.

Every model here is a plain circular bearing with its pressure arc tied to the line of
centres, so by rotational symmetry its force on the shell is affine in the relative
velocity ``u`` and depends on the relative position ``d`` through the eccentricity ratio
and the frame ``n = d/|d|``, ``t = J n`` only::

    f_shell = K w (alpha n + beta t) + K/c (a n n' + b (n t' + t n') + cc t t') u

A model supplies ``prefactor(eta, R, L, c) = K``, ``force_coefficients(eps)`` (the five
functions, for the right-hand sides) and ``coefficients(eps)`` (with their
eps-derivatives and the ratios that stay finite at the centre, for the Jacobians);
:mod:`oilwhirl.films.dispatch` selects a model's functions by its index, and
:mod:`oilwhirl.films.force` assembles forces and analytic Jacobians from them for every solver.

Adding a model is one new module with those compiled functions and its registration: a
name in :data:`FILM_MODELS` here and a branch in each dispatcher of
:mod:`oilwhirl.films.dispatch` (numba needs the branch to compile the call). Nothing in
the integrators or the analyses changes.

This module holds only the names, so that reading a case or the command line's options
does not load numba.
"""

from __future__ import annotations

__all__ = ["FILM_MODELS", "FILM_MODEL_DOCS", "model_index"]

FILM_MODELS: tuple[str, ...] = ("short", "long")
"""Names of the film models, in the order of their index in the compiled kernels."""

FILM_MODEL_DOCS: dict[str, str] = {
    "short": "short-bearing pi-film of the seed paper (Ocvirk), for L/D up to about 0.5",
    "long": "infinitely long pi-film (Sommerfeld, Guembel's condition), for L/D > 2",
}


def model_index(name: str) -> int:
    """The compiled kernels' index of a film model named in :data:`FILM_MODELS`."""
    return FILM_MODELS.index(name)
