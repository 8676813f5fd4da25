"""The finite pi-film's coefficient table: built once per node of L/D, cached on disk.

For a bearing of slenderness ``L/D`` (D the bore's diameter, as in every force scale of
:mod:`oilwhirl.films`) the five coefficient functions of the finite film with the pi-film
condition are solved by separation into axial modes (:mod:`oilwhirl.films.modal`, to
about 1e-6; the two-dimensional solver of :mod:`oilwhirl.films.reynolds` agrees, and the
tests check it) at ``NODES`` values of ``v = sqrt(1 - eps^2)`` from :data:`V_MIN` to 1,
divided by the long film's closed forms and splined with the exact limit ``g = 1`` at
the shell (:mod:`oilwhirl.films.tabulated`). The ratios are solved with their Taylor
series in ``(D/L)^2`` at the node of L/D nearest the journal's
(:func:`oilwhirl.films.table_cache.reference_slenderness`) and summed to the bore's
(:func:`oilwhirl.films.table_cache.series_sum`), so that every clearance of a bearing,
and every length near the node, reads one table. The series is cached as ``.npy`` under
:func:`oilwhirl._caches.data_cache_dir`, keyed by L/D, the grids and the table's layout,
so a second run loads it in microseconds.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from oilwhirl.films import long, model_index
from oilwhirl.films.finite import FilmGrid
from oilwhirl.films.modal import pi_film_coefficients
from oilwhirl.films.table_cache import cached_table, check_slenderness, each_node, series_sum

__all__ = ["CELLS", "MODES", "NODES", "V_MIN", "direct_coefficients", "film_block",
           "nodes"]

NODES = 60
"""Nodes of the table: ``v = 0`` and ``NODES - 1`` solved ones."""
V_MIN = 0.03
"""The solved node nearest the shell, ``v = sqrt(1 - eps^2)`` (eps = 0.99955); between
it and the shell the spline runs to the exact limit."""
CELLS, MODES = 1600, 120
"""Cells over the arc (and twice as many, for Richardson) and axial modes of the modal
solution."""
_CENTRE = 1e-4  # the ratios are even in eps: at 1e-4 they are their limit to 1e-8
SERIES_ORDERS = 3
"""The ratios' Taylor series in ``(D/L)^2`` to the third order: a clearance's ``delta`` of
5e-3 leaves 1e-9 (each order is another solve of every mode, so the table takes
``SERIES_ORDERS + 1`` times as long)."""
_LAYOUT = 4  # bump when the block's layout or construction changes


def nodes() -> np.ndarray:
    """The table's nodes in ``v = sqrt(1 - eps^2)``, ascending."""
    return np.concatenate([[0.0], np.linspace(V_MIN, 1.0, NODES - 1)])


def direct_coefficients(slenderness: float, eps: float, grid: FilmGrid) -> np.ndarray:
    """``(alpha, beta, a, b, cc)`` of the finite pi-film in the long film's scale
    ``K = eta R^3 L / c^2``, solved directly on ``grid``."""
    from oilwhirl.films.reynolds import solve_film  # noqa: PLC0415 - the solver on use

    s = solve_film(slenderness, (eps, 0.0), (0.0, 0.0), 1.0, condition="gumbel",
                   grid=grid, jacobian=True)
    assert s.force_jacobian is not None
    f, jac = s.force, s.force_jacobian  # the solver's F = 6 eta R^3 L / c^2 int P
    return 6.0 * np.array([f[0], f[1], jac[0, 2], jac[0, 3], jac[1, 3]])


def _series(reference: float) -> np.ndarray:
    """The ratios' Taylor series in ``(D/L)^2`` about ``reference`` at every node,
    ``(SERIES_ORDERS + 1, 5, NODES)``; the shell's node holds the exact limit 1."""
    series = np.zeros((SERIES_ORDERS + 1, 5, NODES))
    series[0, :, 0] = 1.0  # the shell's node: the long film's limit, for every L/D
    series[:, :, 1:] = np.stack(each_node(functools.partial(_node, reference),
                                          nodes()[1:]), axis=2)
    return series


def _node(reference: float, v: float) -> np.ndarray:
    """The ratios' series at the node ``v``, ``(SERIES_ORDERS + 1, 5)``."""
    eps = max(math.sqrt(max(1.0 - v * v, 0.0)), _CENTRE)
    value = pi_film_coefficients(reference, eps, cells=CELLS, modes=MODES,
                                 orders=SERIES_ORDERS)
    return value / np.array(long.force_coefficients(eps))[None, :]


def _block(ratio: np.ndarray) -> np.ndarray:
    from scipy.interpolate import CubicSpline  # noqa: PLC0415 - only to build a table

    v = nodes()
    slopes = CubicSpline(v, ratio, axis=1)(v, 1)
    return np.concatenate([[float(model_index("finite")), NODES], v, ratio.ravel(),
                           slopes.ravel()])


@functools.lru_cache(maxsize=16)
def _cached(reference: float) -> np.ndarray:
    key = (_LAYOUT, round(reference, 12), NODES, V_MIN, CELLS, MODES, SERIES_ORDERS)
    size = (SERIES_ORDERS + 1) * 5 * NODES
    return cached_table("finite-pi-film", key, size,
                        lambda: _series(reference).ravel()).reshape(SERIES_ORDERS + 1, 5,
                                                                    NODES)


@functools.lru_cache(maxsize=64)
def _at(slenderness: float, reference: float) -> np.ndarray:
    block = _block(series_sum(_cached(reference), slenderness, reference))
    block.setflags(write=False)
    return block


def film_block(slenderness: float, reference: float | None = None) -> np.ndarray:
    """The finite pi-film's block for ``slenderness`` (L over the bore's diameter), from
    the table built at ``reference`` (default: ``slenderness`` itself; a bearing's is
    the node of L/D nearest its journal's, so that one table serves every clearance and
    every length near it, :func:`series_sum`)."""
    slenderness = check_slenderness(slenderness)
    reference = slenderness if reference is None else check_slenderness(reference)
    return _at(slenderness, reference)
