"""The finite-length pi-film inside compiled code: the long film's closed forms times
smooth tabulated ratios.

The finite film with the pi-film condition (:mod:`oilwhirl.films.reynolds`, ``"gumbel"``)
has the affine structure of every film model here, with five coefficient functions of
the eccentricity ratio for each L/D. Each is tabulated as its ratio ``g = finite/long``
to the long film's coefficient (:mod:`oilwhirl.films.long`, the same scale
``K = eta R^3 L / c^2``). The ratio is bounded, and it tends to 1 at the shell: as
eps -> 1 the pressure spike becomes narrow beside the length and the film turns
two-dimensional, so the long film's closed form carries the singularity exactly. It is
splined in ``v = sqrt(1 - eps^2)``, which is analytic in ``eps^2`` at the centre and
resolves the approach to the shell; the node ``v = 0`` holds the exact limit ``g = 1``.

Layout of the film block (float64): ``[index, n, v (n), g (5 x n), g' (5 x n)]``, the
nodes ``v = 0`` and then uniform from the second node to ``v = 1``, ratios in the order
alpha, beta, a, b, cc, slopes ``dg/dv``. Every function takes the array holding the
block and the block's offset ``at`` in it.
:mod:`oilwhirl.films.finite_table` builds it.
"""

from __future__ import annotations

import math

from oilwhirl.films import long
from oilwhirl.kernels import kernel

__all__ = ["HEADER", "coefficients", "force_coefficients", "ratios"]

HEADER = 2
"""Entries before the nodes: the model's index and the number of nodes."""
_EPS_FLOOR = 1e-8


@kernel(inline=True)
def _interval(film, at, v):
    """The node interval holding ``v``: the nodes are ``0`` and then uniform from the
    second node to 1, so the index is computed, not searched."""
    n = int(film[at + 1])
    v1 = film[at + HEADER + 1]
    if v < v1:
        return 0
    i = 1 + int((v - v1) * (n - 2) / (1.0 - v1))
    return min(i, n - 2)


@kernel
def _hermite(film, nodes, values, slopes, i, v):
    """A ratio and its v-derivative at ``v`` in node interval ``i``, from the offsets of
    the nodes, of the ratio's values and of its slopes (run-time integers, computed by
    the caller: a literal component index would compile this once per component)."""
    v0, v1 = film[nodes + i], film[nodes + i + 1]
    h = v1 - v0
    t = (v - v0) / h
    g0, g1 = film[values + i], film[values + i + 1]
    s0, s1 = film[slopes + i] * h, film[slopes + i + 1] * h
    t2 = t * t
    t3 = t2 * t
    value = ((2.0 * t3 - 3.0 * t2 + 1.0) * g0 + (t3 - 2.0 * t2 + t) * s0
             + (-2.0 * t3 + 3.0 * t2) * g1 + (t3 - t2) * s1)
    slope = ((6.0 * t2 - 6.0 * t) * g0 + (3.0 * t2 - 4.0 * t + 1.0) * s0
             + (-6.0 * t2 + 6.0 * t) * g1 + (3.0 * t2 - 2.0 * t) * s1) / h
    return value, slope


@kernel(inline=True)
def ratios(film, at, eps):
    """The five ratios (alpha, beta, a, b, cc) and their eps-derivatives at ``eps``."""
    v = math.sqrt(max(1.0 - eps * eps, 0.0))
    i = _interval(film, at, v)
    n = int(film[at + 1])
    nodes = at + HEADER
    values, slopes = nodes + n, nodes + 6 * n
    ga, sa = _hermite(film, nodes, values, slopes, i, v)
    gb, sb = _hermite(film, nodes, values + n, slopes + n, i, v)
    gaa, saa = _hermite(film, nodes, values + 2 * n, slopes + 2 * n, i, v)
    gbb, sbb = _hermite(film, nodes, values + 3 * n, slopes + 3 * n, i, v)
    gc, sc = _hermite(film, nodes, values + 4 * n, slopes + 4 * n, i, v)
    dv = -eps / v if v > 0.0 else 0.0  # dv/deps
    return ga, gb, gaa, gbb, gc, sa * dv, sb * dv, saa * dv, sbb * dv, sc * dv


@kernel
def force_coefficients(film, at, eps):
    """``(alpha, beta, a, b, cc)``: see :func:`oilwhirl.films.dispatch.film_force_coefficients`.
    An ordinary call: inlined, its patches would be compiled into every kernel."""
    alpha, beta, a, b, cc = long.force_coefficients(eps)
    ga, gb, gaa, gbb, gc, _da, _db, _daa, _dbb, _dc = ratios(film, at, eps)
    return ga * alpha, gb * beta, gaa * a, gbb * b, gc * cc


@kernel
def coefficients(film, at, eps):
    """See :func:`oilwhirl.films.dispatch.film_coefficients` for the tuple returned.

    ``(a - cc)/eps`` is ``ga (a_L - cc_L)/eps + (ga - gc) cc_L / eps``: the finite arc's
    squeeze damping is not isotropic at the centre (as the long film's), so it is
    evaluated with eps no smaller than 1e-8 (:data:`oilwhirl.films.NOT_SMOOTH_AT_CENTRE`).
    """
    (alpha, beta, dalpha, dbeta, alpha_e, beta_e, a, b, cc, da, db, dcc, amc_e,
     b_e) = long.coefficients(eps)
    ga, gb, gaa, gbb, gc, sa, sb, saa, sbb, sc = ratios(film, at, eps)
    e = max(eps, _EPS_FLOOR)
    return (ga * alpha, gb * beta, sa * alpha + ga * dalpha, sb * beta + gb * dbeta,
            ga * alpha_e, gb * beta_e, gaa * a, gbb * b, gc * cc,
            saa * a + gaa * da, sbb * b + gbb * db, sc * cc + gc * dcc,
            gaa * amc_e + (gaa - gc) * cc / e, gbb * b_e)
