"""Film models: the coefficient functions of the oil film, one module each.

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

__all__ = ["CLOSED_FORM_MODELS", "FILM_MODELS", "FILM_MODEL_DOCS", "FILM_MODEL_RANGES",
           "NOT_SMOOTH_AT_CENTRE", "model_index"]

FILM_MODELS: tuple[str, ...] = ("short", "long", "finite")
"""Names of the film models, in the order of their index in the compiled kernels."""

CLOSED_FORM_MODELS: tuple[str, ...] = ("short", "long")
"""The models whose coefficients are closed forms (no table to build or interpolate)."""

FILM_MODEL_DOCS: dict[str, str] = {
    "short": "short-bearing pi-film of the seed paper (Ocvirk), for L/D up to about 0.5",
    "long": "infinitely long pi-film (Sommerfeld, Guembel's condition), for L/D > 2",
    "finite": "finite-length film from the Reynolds equation, any L/D, with the pi-film "
              "or the Reynolds condition ([bearing] cavitation)",
}


FILM_MODEL_RANGES: dict[str, tuple[float, float]] = {
    "short": (0.0, 1.0),
    "long": (2.0, float("inf")),
    "finite": (0.0, float("inf")),
}
"""L/D for which each model describes a real bearing: the short-bearing theory loses its
accuracy as L/D approaches 1 (Ocvirk's load is about twice the finite bearing's there),
the long-bearing one below about 2 (Hamrock, Schmid and Jacobson, *Fundamentals of Fluid
Film Lubrication*, ch. 10: its load is several times the finite bearing's at L/D = 0.5)."""


NOT_SMOOTH_AT_CENTRE: dict[str, str] = {
    "long": "its squeeze damping depends on the direction of the line of centres: "
            "a(0) = 6 pi - 48/pi radially against cc(0) = 6 pi tangentially",
    "finite": "its pi-film arc is tied to the line of centres, so its squeeze damping "
              "differs radially and tangentially at the centre, as the long film's",
}
"""The models whose force has no derivative at the bearing centre, and why."""


def model_index(name: str) -> int:
    """The compiled kernels' index of a film model named in :data:`FILM_MODELS`."""
    return FILM_MODELS.index(name)
