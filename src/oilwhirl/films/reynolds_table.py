"""The finite film's table under the Reynolds condition: built once per geometry, cached.

``v^3 G(eps, psi)`` (:mod:`oilwhirl.films.tabulated_reynolds`) is solved by the
two-dimensional Reynolds solver (:mod:`oilwhirl.films.reynolds`) with no rotation and a
unit squeeze in the direction ``psi`` at ``NW`` values of ``w = 1 - sqrt(1 - eps)`` from
0 to :data:`W_MAX` (eps = 0.995) and ``NPSI`` directions, on :data:`GRID` (its
discretisation error is about 3e-3 of the force; the tests state the table's error
against direct solves). Derivatives at the nodes come from cubic splines, periodic in
``psi``. A bearing with evenly spaced axial grooves (at ambient pressure) adds the
direction ``phi`` of the line of centres, over one spacing of the grooves:
:data:`GROOVED_SIZES` nodes in (w, phi, psi), derivatives by splines periodic in phi
and psi. Only the nodes whose mirror image is not already solved are solved (the
mirror symmetry of :func:`_plain_row` and :func:`_grooved_row`), on forked workers.
Each node is solved at the node of L/D nearest the journal's
(:func:`oilwhirl.films.table_cache.reference_slenderness`) with its Taylor series in
``(D/L)^2``, which :func:`film_block` sums to the bore's
(:func:`oilwhirl.films.table_cache.series_sum`): one table for every clearance and every
length near the node. Cached as ``.npy`` under
:func:`oilwhirl._caches.data_cache_dir`.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from oilwhirl.films.finite import TABLE_GRID, FilmGrid, Groove
from oilwhirl.films.table_cache import cached_table, check_slenderness, each_node, series_sum
from oilwhirl.films.tabulated_reynolds import REYNOLDS_INDEX

__all__ = ["GRID", "GROOVED_SIZES", "NPSI", "NW", "W_MAX", "film_block",
           "unit_squeeze_force"]

NW, NPSI = 40, 48
GROOVED_SIZES = (32, 24, 32)
"""Nodes of a grooved bearing's table in w, phi (over one spacing of the grooves) and
psi."""
W_MAX = 1.0 - math.sqrt(0.005)
GRID = TABLE_GRID
_CENTRE = 1e-4
_LAYOUT = 5
SERIES_ORDERS = 3
"""The nodes' Taylor series in ``(D/L)^2`` to the third order (each order one back
substitution with the solver's LU): at a clearance's ``delta`` of 5e-3 it leaves 1e-9,
below what the active set leaves (2e-6, :func:`oilwhirl.films.table_cache.series_sum`)."""
_FLIP = np.array([1.0, -1.0])  # (n, t) of the mirror image


def unit_squeeze_force(slenderness: float, eps: float, psi: float,
                       grid: FilmGrid = GRID, grooves: tuple[Groove, ...] = (),
                       phi: float = 0.0, orders: int = 0) -> np.ndarray:
    """``G(eps, psi)`` (n, t), solved directly: the force over ``K r`` for the unit
    source in the direction ``psi``; for a grooved bearing ``G(eps, phi, psi)``, the line
    of centres at ``phi`` from the y axis. With ``orders > 0``, shape
    ``(orders + 1, 2)``: row 0 that, the rows after its Taylor coefficients in
    ``(D/L)^2`` (:func:`oilwhirl.films.table_cache.series_sum`)."""
    from oilwhirl.films.reynolds import solve_film  # noqa: PLC0415

    # b = A sin T + B cos T with (-A, B) = (cos psi, sin psi): u_t = -cos(psi)/2,
    # u_n = sin(psi)/2 and no rotation
    un, ut = 0.5 * math.sin(psi), -0.5 * math.cos(psi)
    ny, nz = math.cos(phi), math.sin(phi)
    s = solve_film(slenderness, (eps * ny, eps * nz), (un * ny - ut * nz, un * nz + ut * ny),
                   0.0, condition="reynolds", grid=grid, grooves=grooves,
                   slenderness_orders=orders)
    forces = 6.0 * (s.force_series if s.force_series is not None else s.force[None, :])
    fy, fz = forces[:, 0], forces[:, 1]
    out = np.stack([fy * ny + fz * nz, -fy * nz + fz * ny], axis=1)
    return out if orders > 0 else out[0]


def _mirror(k: int, npsi: int) -> int:
    """The node of ``pi - psi`` for the node ``k`` of ``psi`` (``npsi`` even)."""
    return (npsi // 2 - k) % npsi


def _plain_row(slenderness: float, wi: float) -> np.ndarray:
    """``v^3 G`` (2 x npsi) of a plain bearing at one node ``w``.

    A plain bearing is its own mirror image in the line of centres, and the mirror
    takes the squeeze ``(-A, B)`` to ``(A, B)``: ``G(eps, pi - psi) = (G_n, -G_t)(eps,
    psi)``, exactly on the solver's grid (it starts at the line of maximum film, whose
    mirror it is): half the directions are solved, the others mirrored."""
    eps = max(1.0 - (1.0 - wi) ** 2, _CENTRE)
    v3 = (1.0 - eps * eps) ** 1.5
    row = np.empty((SERIES_ORDERS + 1, 2, NPSI))
    for k in range(NPSI):
        km = _mirror(k, NPSI)
        if km < k:
            row[:, :, k] = row[:, :, km] * _FLIP
        else:
            row[:, :, k] = v3 * unit_squeeze_force(
                slenderness, eps, -math.pi + 2 * math.pi * k / NPSI, orders=SERIES_ORDERS)
    return row


def _series(reference: float) -> np.ndarray:
    """``v^3 G`` and its Taylor series in ``(D/L)^2`` about ``reference`` at every node:
    ``(SERIES_ORDERS + 1, 2, NW, NPSI)``."""
    w = np.linspace(0.0, W_MAX, NW)
    return np.stack(each_node(functools.partial(_plain_row, reference), w), axis=2)


def _build(g: np.ndarray) -> np.ndarray:
    """The plain bearing's block from ``v^3 G`` on its nodes (2, NW, NPSI)."""
    from scipy.interpolate import CubicSpline  # noqa: PLC0415

    w = np.linspace(0.0, W_MAX, NW)
    psi = -math.pi + 2 * math.pi * np.arange(NPSI) / NPSI
    g_psi = _periodic_derivative(g, psi, 2.0 * math.pi, 2)
    g_w = CubicSpline(w, g, axis=1)(w, 1)
    g_wpsi = CubicSpline(w, g_psi, axis=1)(w, 1)
    return np.concatenate([[float(REYNOLDS_INDEX), NW, NPSI, W_MAX, 0.0, 0.0, 0.0],
                           *(a.ravel() for a in (g, g_w, g_psi, g_wpsi))])


def _periodic_derivative(values: np.ndarray, nodes: np.ndarray, period: float,
                         axis: int) -> np.ndarray:
    from scipy.interpolate import CubicSpline  # noqa: PLC0415

    first = np.take(values, [0], axis=axis)
    closed = np.concatenate([values, first], axis=axis)
    return CubicSpline(np.append(nodes, nodes[0] + period), closed, axis=axis,
                       bc_type="periodic")(nodes, 1)


def _grooved_row(slenderness: float, grooves: tuple[Groove, ...], wi: float
                 ) -> np.ndarray:
    """``v^3 G`` (2 x nphi x npsi) of a grooved bearing at one node ``w``.

    Evenly spaced grooves of one width are their own mirror image in the first groove's
    centre (``phi = 0``, where the solver's grid starts), and the mirror takes the line
    of centres at ``phi`` to ``-phi`` and the squeeze ``psi`` to ``pi - psi``:
    ``G(eps, -phi, pi - psi) = (G_n, -G_t)(eps, phi, psi)``, exactly on that grid. Each
    node whose mirror image comes earlier (phi first, then psi) is mirrored instead of
    solved: 386 solves a row instead of 768."""
    _nw, nphi, npsi = GROOVED_SIZES
    period = 2.0 * math.pi / len(grooves)
    eps = max(1.0 - (1.0 - wi) ** 2, _CENTRE)
    v3 = (1.0 - eps * eps) ** 1.5
    row = np.empty((SERIES_ORDERS + 1, 2, nphi, npsi))
    for j in range(nphi):
        jm = (nphi - j) % nphi
        for k in range(npsi):
            km = _mirror(k, npsi)
            if (jm, km) < (j, k):
                row[:, :, j, k] = row[:, :, jm, km] * _FLIP
            else:
                row[:, :, j, k] = v3 * unit_squeeze_force(
                    slenderness, eps, -math.pi + 2 * math.pi * k / npsi, grooves=grooves,
                    phi=period * j / nphi, orders=SERIES_ORDERS)
    return row


def _grooved_series(reference: float, grooves: tuple[Groove, ...]) -> np.ndarray:
    """:func:`_series` of a grooved bearing: ``(SERIES_ORDERS + 1, 2, nw, nphi, npsi)``."""
    w = np.linspace(0.0, W_MAX, GROOVED_SIZES[0])
    return np.stack(each_node(functools.partial(_grooved_row, reference, grooves), w), axis=2)


def _build_grooved(g: np.ndarray, grooves: tuple[Groove, ...]) -> np.ndarray:
    """The grooved bearing's block from ``v^3 G`` on its nodes (2, nw, nphi, npsi)."""
    from scipy.interpolate import CubicSpline  # noqa: PLC0415

    nw, nphi, npsi = GROOVED_SIZES
    period = 2.0 * math.pi / len(grooves)
    w = np.linspace(0.0, W_MAX, nw)
    phi = period * np.arange(nphi) / nphi
    psi = -math.pi + 2 * math.pi * np.arange(npsi) / npsi

    def d_w(a: np.ndarray) -> np.ndarray:
        return CubicSpline(w, a, axis=1)(w, 1)

    def d_phi(a: np.ndarray) -> np.ndarray:
        return _periodic_derivative(a, phi, period, 2)

    def d_psi(a: np.ndarray) -> np.ndarray:
        return _periodic_derivative(a, psi, 2.0 * math.pi, 3)

    arrays = []
    for d in range(8):  # bit 0: w, bit 1: phi, bit 2: psi (tabulated_reynolds' layout)
        a = g
        if d & 4:
            a = d_psi(a)
        if d & 2:
            a = d_phi(a)
        if d & 1:
            a = d_w(a)
        arrays.append(a.ravel())
    return np.concatenate([[float(REYNOLDS_INDEX), nw, npsi, W_MAX, nphi, period,
                            grooves[0].angle], *arrays])


@functools.lru_cache(maxsize=16)
def _cached(reference: float, grooves: tuple[Groove, ...]) -> np.ndarray:
    """The nodes' series about ``reference`` (:func:`_series`, :func:`_grooved_series`),
    from the disk cache or solved."""
    grid = (GRID.n_circumferential, GRID.n_axial)
    if not grooves:
        key: tuple[object, ...] = (_LAYOUT, round(reference, 12), NW, NPSI, W_MAX, grid,
                                   SERIES_ORDERS)
        shape: tuple[int, ...] = (SERIES_ORDERS + 1, 2, NW, NPSI)
        return cached_table("finite-reynolds", key, math.prod(shape),
                            lambda: _series(reference).ravel()).reshape(shape)
    key = (_LAYOUT, round(reference, 12), GROOVED_SIZES, W_MAX, grid, SERIES_ORDERS,
           tuple((round(g.angle, 12), round(g.width, 12)) for g in grooves))
    shape = (SERIES_ORDERS + 1, 2, *GROOVED_SIZES)
    return cached_table("finite-reynolds-grooved", key, math.prod(shape),
                        lambda: _grooved_series(reference, grooves).ravel()).reshape(shape)


def film_block(slenderness: float, grooves: tuple[Groove, ...] = (),
               reference: float | None = None) -> np.ndarray:
    """The Reynolds-condition block for ``slenderness`` (L over the bore's diameter) and,
    for a grooved bearing, its evenly spaced ``grooves``
    (:func:`oilwhirl.films.finite.even_grooves`), from the table built at ``reference``
    (default: ``slenderness`` itself; a bearing's is the node of L/D nearest its
    journal's, so that one table serves every clearance and every length near it,
    :func:`oilwhirl.films.table_cache.series_sum`).

    The grooves' table is built, and cached, with the first groove at phi = 0 and read
    from its angle (:mod:`oilwhirl.films.tabulated_reynolds`): turning the grooves, as a
    sweep over ``bearing.groove_angle`` does, reuses it instead of solving 12 352 films
    again."""
    slenderness = check_slenderness(slenderness)
    reference = slenderness if reference is None else check_slenderness(reference)
    if not grooves:
        return _at(slenderness, reference, ())
    first = grooves[0].angle
    return _turned(slenderness, reference,
                   tuple(Groove(g.angle - first, g.width) for g in grooves), first)


@functools.lru_cache(maxsize=16)
def _at(slenderness: float, reference: float, grooves: tuple[Groove, ...]) -> np.ndarray:
    """The block at ``slenderness`` from the series about ``reference``, made once."""
    g = series_sum(_cached(reference, grooves), slenderness, reference)
    return _build(g) if not grooves else _build_grooved(g, grooves)


@functools.lru_cache(maxsize=16)
def _turned(slenderness: float, reference: float, grooves: tuple[Groove, ...],
            first: float) -> np.ndarray:
    """The table of ``grooves`` (the first at phi = 0) read from ``first``: a copy
    with the angle in its header, made once per angle."""
    block = _at(slenderness, reference, grooves)
    if first == 0.0:
        return block
    turned = block.copy()
    turned[6] = first
    return turned
