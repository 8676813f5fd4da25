"""The finite film's table under the Reynolds condition: built once per L/D, cached.

``v^3 G(eps, psi)`` (:mod:`oilwhirl.films.tabulated_reynolds`) is solved by the
two-dimensional Reynolds solver (:mod:`oilwhirl.films.reynolds`) with no rotation and a
unit squeeze in the direction ``psi`` at ``NW`` values of ``w = 1 - sqrt(1 - eps)`` from
0 to :data:`W_MAX` (eps = 0.995) and ``NPSI`` directions, on :data:`GRID` (its
discretisation error is about 3e-3 of the force; the tests state the table's error
against direct solves). Derivatives at the nodes come from cubic splines, periodic in
``psi``. Cached as ``.npy`` under :func:`oilwhirl._caches.data_cache_dir`.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from oilwhirl.films.finite import FilmGrid
from oilwhirl.films.table_cache import cached_table, check_slenderness
from oilwhirl.films.tabulated_reynolds import HEADER, REYNOLDS_INDEX

__all__ = ["GRID", "NPSI", "NW", "W_MAX", "film_block", "unit_squeeze_force"]

NW, NPSI = 40, 48
W_MAX = 1.0 - math.sqrt(0.005)
GRID = FilmGrid(120, 20)
_CENTRE = 1e-4
_LAYOUT = 2


def unit_squeeze_force(slenderness: float, eps: float, psi: float,
                       grid: FilmGrid = GRID) -> np.ndarray:
    """``G(eps, psi)`` (n, t), solved directly: the force over ``K r`` for the unit
    source in the direction ``psi``."""
    from oilwhirl.films.reynolds import solve_film  # noqa: PLC0415

    # b = A sin T + B cos T with (-A, B) = (cos psi, sin psi): u_t = -cos(psi)/2,
    # u_n = sin(psi)/2 and no rotation
    s = solve_film(slenderness, (eps, 0.0), (0.5 * math.sin(psi), -0.5 * math.cos(psi)),
                   0.0, condition="reynolds", grid=grid)
    return 6.0 * s.force


def _build(slenderness: float) -> np.ndarray:
    from scipy.interpolate import CubicSpline  # noqa: PLC0415

    w = np.linspace(0.0, W_MAX, NW)
    psi = -math.pi + 2 * math.pi * np.arange(NPSI) / NPSI
    g = np.empty((2, NW, NPSI))
    for i, wi in enumerate(w):
        eps = max(1.0 - (1.0 - wi) ** 2, _CENTRE)
        v3 = (1.0 - eps * eps) ** 1.5
        for j, pj in enumerate(psi):
            g[:, i, j] = unit_squeeze_force(slenderness, eps, float(pj)) * v3
    closed = np.concatenate([g, g[:, :, :1]], axis=2)
    around = np.append(psi, math.pi)
    g_psi = CubicSpline(around, closed, axis=2, bc_type="periodic")(psi, 1)
    g_w = CubicSpline(w, g, axis=1)(w, 1)
    g_wpsi = CubicSpline(w, g_psi, axis=1)(w, 1)
    return np.concatenate([[float(REYNOLDS_INDEX), NW, NPSI, W_MAX],
                           *(a.ravel() for a in (g, g_w, g_psi, g_wpsi))])


@functools.lru_cache(maxsize=16)
def _cached(slenderness: float) -> np.ndarray:
    key = (_LAYOUT, round(slenderness, 12), NW, NPSI, W_MAX,
           (GRID.n_circumferential, GRID.n_axial))
    return cached_table("finite-reynolds", key, HEADER + 8 * NW * NPSI,
                        lambda: _build(slenderness))


def film_block(slenderness: float) -> np.ndarray:
    """The Reynolds-condition block for ``slenderness`` (L over the bore's diameter)."""
    return _cached(check_slenderness(slenderness))
