"""Finite-length journal bearings: the Reynolds equation on the unwrapped film.

The film between a journal of radius R turning at ``omega`` and a shell of length L, both
moving sideways, with the journal's centre at ``d = (dy, dz)`` clearances from the
shell's and moving at ``u = (uy, uz)`` clearances per second, has the thickness
``H = h/c = 1 - dy cos T - dz sin T`` (the angle ``T`` from the y axis in the sense of
rotation) and, with ``Z = 2 z / L`` and ``p = 6 eta (R/c)^2 P``::

    d/dT (H^3 dP/dT) + (D/L)^2 d/dZ (H^3 dP/dZ) = omega dH/dT + 2 dH/dt

(``P`` in 1/s). It is discretised by finite volumes on ``n_circumferential`` cells over
the full circle and ``n_axial`` cells over the length (the film is symmetric about the
mid-plane, so only half is solved), second order in both directions. The force on the
shell is ``F = 6 eta R^3 L / c^2 * int_0^1 int P (cos T, sin T) dT dZ``.

Conditions at the film's edges:

- ``"reynolds"``: Swift–Stieber, solved as the complementarity problem ``P >= 0``,
  ``M P - b >= 0``, ``P (M P - b) = 0`` (``M`` the discrete operator, an M-matrix) by a
  primal–dual active set, exactly (no clipping after a linear solve). A plain bearing
  is fed at the line of maximum film thickness, as in Raimondi and Boyd; a grooved one
  at its grooves, at the feed pressure.
- ``"gumbel"``: the pi-film of :mod:`oilwhirl.films.short` and :mod:`oilwhirl.films.long`,
  the equation solved on the converging half ``(T0, T0 + pi)`` from the line of maximum
  film thickness with ``P = 0`` at both ends, linear in the velocities; it tends to the
  short film as L/D -> 0 and to the long one as L/D -> infinity.

The linear solves use a banded LU without pivoting: written here because the operator
is an M-matrix (no pivoting needed), its band is only ``n_axial/2`` wide, and a solve
costs tens of microseconds inside one compiled call, where scipy's banded solver would
cost more in call overhead than in arithmetic. The derivatives of the force with respect
to the position and the velocity follow from the same factors on the converged active
set (the first-order perturbation of the Reynolds equation, as in Lund's method).

References
----------
.. [1] A. A. Raimondi and J. Boyd, A solution for the finite journal bearing and its
       application to analysis and design, ASLE Transactions 1 (1958) 159–209.
.. [2] J. W. Lund and K. K. Thomsen, A calculation method and data for the dynamic
       coefficients of oil-lubricated journal bearings, ASME Topics in Fluid Film
       Bearing and Rotor Bearing System Design and Optimization (1978) 1–28.
.. [3] M. Hintermueller, K. Ito and K. Kunisch, The primal-dual active set strategy as a
       semismooth Newton method, SIAM J. Optim. 13 (2003) 865–888.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np

from oilwhirl.errors import ContactError, InputError
from oilwhirl.films.finite import CONDITIONS, MIN_CIRCUMFERENTIAL_CELLS, FilmGrid, Groove
from oilwhirl.kernels import kernel

__all__ = ["FilmSolution", "check_gap", "fixed_nodes", "pressure_force", "solve_film",
           "trapezoid_weights"]

_MAX_ACTIVE_SET_ITERATIONS = 200


@dataclass(frozen=True)
class FilmSolution:
    """The pressure field of one film and what follows from it, in the solver's units.

    ``pressure`` is ``P`` (1/s; ``p = 6 eta (R/c)^2 P``) on ``theta`` x ``zeta`` (from the
    mid-plane ``zeta = 0`` to the edge ``zeta = 1``); ``force`` is
    ``int_0^1 int P (cos T, sin T) dT dZ`` (multiply by ``6 eta R^3 L / c^2`` for newtons
    on the shell); ``force_jacobian`` its derivatives with respect to ``(dy, dz, uy, uz)``
    (clearances and clearances per second) and ``force_speed_derivative`` with respect
    to ``omega`` when asked for; ``fill_fraction`` the
    fraction of the gap the oil fills, on the same grid (the mass-conserving film of
    :mod:`oilwhirl.films.jfo` only).
    """

    theta: np.ndarray
    zeta: np.ndarray
    pressure: np.ndarray
    film: np.ndarray
    force: np.ndarray
    force_jacobian: np.ndarray | None
    condition: str
    iterations: int
    cavitated_fraction: float
    lcp_residual: float = field(default=0.0)
    fill_fraction: np.ndarray | None = None
    force_series: np.ndarray | None = None
    """When asked for (``slenderness_orders``), ``(orders + 1, 2)``: the force's Taylor
    coefficients in ``delta = lam / lam_0 - 1`` with ``lam = (D/L)^2`` on the converged
    active set, row 0 the force itself: ``force(lam) = sum_j series[j] delta^j``."""
    force_speed_derivative: np.ndarray | None = None


def _domain(grid: FilmGrid, condition: str, dy: float, dz: float,
            grooves: tuple[Groove, ...]) -> tuple[float, float, int]:
    """Start angle, span and number of cells of the solved arc."""
    eps = math.hypot(dy, dz)
    max_film = math.atan2(dz, dy) + math.pi if eps > 0.0 else math.pi
    if condition == "gumbel":
        return max_film, math.pi, grid.n_circumferential // 2
    if grooves:
        return grooves[0].angle, 2.0 * math.pi, grid.n_circumferential
    return max_film, 2.0 * math.pi, grid.n_circumferential


def fixed_nodes(theta: np.ndarray, grooves: tuple[Groove, ...], feed: float
                ) -> np.ndarray:
    """The value of ``P`` at each circumferential node held fixed (NaN where free)."""
    angles, widths = _groove_arrays(grooves)
    return _fixed(np.asarray(theta, dtype=float), angles, widths, float(feed))


def _groove_arrays(grooves: tuple[Groove, ...]) -> tuple[np.ndarray, np.ndarray]:
    return (np.array([g.angle for g in grooves], dtype=float),
            np.array([g.width for g in grooves], dtype=float))


@functools.lru_cache(maxsize=64)
def _levels(n: int, m: int) -> tuple[np.ndarray, np.ndarray]:
    """The grids of the nested iteration, coarsest first and ``(n, m)`` last: each
    direction halved while it can be (an even count, above its least)."""
    sizes = [(n, m)]
    while True:
        nk, mk = sizes[-1]
        nc = nk // 2 if nk % 2 == 0 and nk // 2 >= MIN_CIRCUMFERENTIAL_CELLS // 2 else nk
        mc = mk // 2 if mk % 2 == 0 and mk >= 4 else mk
        if (nc, mc) == (nk, mk):
            break
        sizes.append((nc, mc))
    sizes.reverse()
    return (np.array([a for a, _ in sizes], dtype=np.int64),
            np.array([b for _, b in sizes], dtype=np.int64))


def solve_film(length_to_diameter: float, position: tuple[float, float],
               velocity: tuple[float, float], omega: float, *,
               condition: str = "reynolds", grid: FilmGrid | None = None,
               grooves: tuple[Groove, ...] = (), feed: float = 0.0,
               jacobian: bool = False, start_angle: float | None = None,
               slenderness_orders: int = 0) -> FilmSolution:
    """Solve the film at ``position`` (clearances) and ``velocity`` (clearances per
    second) for a journal turning at ``omega`` (rad/s).

    ``feed`` is the feed pressure in the solver's units (``p_feed / (6 eta (R/c)^2)``);
    ``start_angle`` holds the plain bearing's feed line where it is (the perturbation
    of a converged film keeps its boundary); ``slenderness_orders > 0`` adds the
    force's Taylor series in ``(D/L)^2`` (:attr:`FilmSolution.force_series`). Raises
    :class:`ContactError` when the journal reaches the shell and :class:`InputError` for
    a film it cannot solve.
    """
    grid = grid or FilmGrid()
    if condition not in CONDITIONS:
        raise InputError(f"condition must be one of {', '.join(CONDITIONS)}, "
                         f"got {condition!r}")
    if condition == "gumbel" and (grooves or feed):
        raise InputError("the pi-film (gumbel) condition is defined for a plain bearing "
                         "without feed pressure; use condition 'reynolds' with grooves")
    dy, dz = float(position[0]), float(position[1])
    check_gap((dy, dz))
    start, span, n = _domain(grid, condition, dy, dz, grooves)
    if start_angle is not None:
        start = float(start_angle)
    lam = 1.0 / length_to_diameter ** 2  # (2R/L)^2 from Z = 2z/L
    cavitate = condition == "reynolds"
    levels_n, levels_m = _levels(n, grid.n_axial // 2) if cavitate else (
        np.array([n]), np.array([grid.n_axial // 2]))
    angles, widths = _groove_arrays(grooves)
    p, dforce, iterations, residual, series, theta, fixed = _nested_solve(
        start, span, levels_n, levels_m, angles, widths, float(feed), lam, dy, dz,
        float(velocity[0]), float(velocity[1]), float(omega), cavitate, jacobian,
        int(slenderness_orders))
    m = grid.n_axial // 2
    if iterations < 0:
        raise InputError("the Reynolds complementarity problem did not settle in "
                         f"{_MAX_ACTIVE_SET_ITERATIONS} active-set iterations "
                         "(a grid too coarse for this eccentricity?)")
    zeta = np.linspace(0.0, 1.0, m + 1)
    force = pressure_force(theta, p)
    film = 1.0 - dy * np.cos(theta) - dz * np.sin(theta)
    free = np.isnan(fixed)
    cavitated = float(np.mean(p[free, :m] <= 0.0)) if condition == "reynolds" else 0.0
    return FilmSolution(theta, zeta, p, film, force, dforce[:, :4] if jacobian else None,
                        condition, int(iterations), cavitated, float(residual),
                        force_series=series if slenderness_orders > 0 else None,
                        force_speed_derivative=dforce[:, 4] if jacobian else None)


def check_gap(position: tuple[float, float]) -> None:
    """:class:`ContactError` where the journal at ``position`` (clearances) touches the
    shell."""
    eps = math.hypot(*position)
    if not eps < 1.0:
        raise ContactError(f"journal touches the shell: eccentricity ratio {eps:.6g} >= 1",
                           eccentricity_ratio=eps)


def pressure_force(theta: np.ndarray, pressure: np.ndarray) -> np.ndarray:
    """``int_0^1 int P (cos T, sin T) dT dZ`` of a pressure field on ``theta`` x the
    half length (trapezoidal in both directions)."""
    weights = _weights(theta, pressure.shape[1] - 1)
    return np.array([np.sum(weights * pressure * np.cos(theta)[:, None]),
                     np.sum(weights * pressure * np.sin(theta)[:, None])])


def trapezoid_weights(theta: np.ndarray, m: int) -> tuple[np.ndarray, np.ndarray]:
    """The trapezoidal weights along the arc ``theta`` and along the half length (``m``
    cells from the mid-plane to the edge), whose product integrates the pressure."""
    dth = theta[1] - theta[0]
    wt = np.full(theta.size, dth)
    wt[0] = wt[-1] = 0.5 * dth
    wz = np.full(m + 1, 1.0 / m)
    wz[0] = wz[-1] = 0.5 / m
    return wt, wz


def _weights(theta: np.ndarray, m: int) -> np.ndarray:
    wt, wz = trapezoid_weights(theta, m)
    return wt[:, None] * wz[None, :]


# ----------------------------------------------------------------------------------------
# compiled kernels
# ----------------------------------------------------------------------------------------


@kernel
def _coefficients(theta, dy, dz, lam, m):
    """``(a_w, a_e, a_z)`` of each circumferential node: the west and east conductances
    ``H^3`` at the cell faces over dT^2 and the axial one ``lam H^3`` over dZ^2."""
    n = theta.size
    dth = theta[1] - theta[0]
    dzeta = 1.0 / m
    aw = np.empty(n)
    ae = np.empty(n)
    az = np.empty(n)
    for i in range(n):
        hw = 1.0 - dy * math.cos(theta[i] - 0.5 * dth) - dz * math.sin(theta[i] - 0.5 * dth)
        he = 1.0 - dy * math.cos(theta[i] + 0.5 * dth) - dz * math.sin(theta[i] + 0.5 * dth)
        hn = 1.0 - dy * math.cos(theta[i]) - dz * math.sin(theta[i])
        aw[i] = hw * hw * hw / (dth * dth)
        ae[i] = he * he * he / (dth * dth)
        az[i] = lam * hn * hn * hn / (dzeta * dzeta)
    return aw, ae, az


@kernel
def _coefficient_derivatives(theta, dy, dz, lam, m, direction):
    """Derivatives of :func:`_coefficients` along ``dy`` (direction 0) or ``dz`` (1)."""
    n = theta.size
    dth = theta[1] - theta[0]
    dzeta = 1.0 / m
    out_w = np.empty(n)
    out_e = np.empty(n)
    out_z = np.empty(n)
    for i in range(n):
        for k, t in enumerate((theta[i] - 0.5 * dth, theta[i] + 0.5 * dth, theta[i])):
            h = 1.0 - dy * math.cos(t) - dz * math.sin(t)
            dh = -math.cos(t) if direction == 0 else -math.sin(t)
            value = 3.0 * h * h * dh
            if k == 0:
                out_w[i] = value / (dth * dth)
            elif k == 1:
                out_e[i] = value / (dth * dth)
            else:
                out_z[i] = lam * value / (dzeta * dzeta)
    return out_w, out_e, out_z


@kernel
def _source(theta, dy, dz, uy, uz, omega):
    """``b = -(omega dH/dT + 2 dH/dt)`` at each circumferential node, the wedge term as
    the difference of the face thicknesses (conservative)."""
    n = theta.size
    dth = theta[1] - theta[0]
    b = np.empty(n)
    for i in range(n):
        tw, te, t = theta[i] - 0.5 * dth, theta[i] + 0.5 * dth, theta[i]
        hw = 1.0 - dy * math.cos(tw) - dz * math.sin(tw)
        he = 1.0 - dy * math.cos(te) - dz * math.sin(te)
        hdot = -(uy * math.cos(t) + uz * math.sin(t))
        b[i] = -(omega * (he - hw) / dth + 2.0 * hdot)
    return b


@kernel
def _apply(aw, ae, az, p, m, i, j):
    """``(M p)`` at node ``(i, j)``: the discrete operator, sign flipped to an M-matrix;
    the mid-plane ``j = 0`` mirrors its axial neighbour, the edge ``j = m`` is 0."""
    north = p[i, j + 1] if j + 1 < m else 0.0
    south = p[i, j - 1] if j > 0 else p[i, 1] if m > 1 else 0.0
    return ((aw[i] + ae[i] + 2.0 * az[i]) * p[i, j] - aw[i] * p[i - 1, j]
            - ae[i] * p[i + 1, j] - az[i] * (north + south))


@kernel
def _assemble(aw, ae, az, fixed, active, m, band):
    """The band (rows = unknowns, ``band[r, k]`` the coefficient of unknown
    ``r + k - m``) of the operator with fixed and cavitated nodes as identity rows."""
    n = fixed.size
    band[:, :] = 0.0
    for i in range(n):
        for j in range(m):
            r = i * m + j
            if not math.isnan(fixed[i]) or active[i, j]:
                band[r, m] = 1.0
                continue
            band[r, m] = aw[i] + ae[i] + 2.0 * az[i]
            band[r, 0] = -aw[i]
            band[r, 2 * m] = -ae[i]
            if j + 1 < m:
                band[r, m + 1] = -az[i] * (2.0 if j == 0 else 1.0)
            if j > 0:
                band[r, m - 1] = -az[i]


@kernel
def _factor(band, m):
    """In-place LU of the band matrix without pivoting (an M-matrix needs none); the
    pivot row is copied out so that the row updates do not alias it and vectorise."""
    rows = band.shape[0]
    pivot_row = np.empty(m + 1)
    for k in range(rows):
        inv = 1.0 / band[k, m]
        top = min(m, rows - 1 - k)
        for q in range(1, top + 1):
            pivot_row[q] = band[k, m + q]
        for lk in range(1, top + 1):
            r = k + lk
            factor = band[r, m - lk] * inv
            if factor == 0.0:
                continue
            band[r, m - lk] = factor
            base = m - lk
            for q in range(1, top + 1):
                band[r, base + q] -= factor * pivot_row[q]


@kernel
def _band_solve(band, m, rhs):
    """Solve with the factors of :func:`_factor`; ``rhs`` is overwritten."""
    rows = band.shape[0]
    for r in range(rows):
        acc = rhs[r]
        for col in range(max(0, r - m), r):
            acc -= band[r, col - r + m] * rhs[col]
        rhs[r] = acc
    for r in range(rows - 1, -1, -1):
        acc = rhs[r]
        for col in range(r + 1, min(rows, r + m + 1)):
            acc -= band[r, col - r + m] * rhs[col]
        rhs[r] = acc / band[r, m]


@kernel
def _linear_solve(aw, ae, az, b, fixed, active, m, band, p):
    """``p`` on the free nodes from ``M p = b``, ``p`` fixed and 0 where cavitated."""
    n = fixed.size
    _assemble(aw, ae, az, fixed, active, m, band)
    _factor(band, m)
    rhs = np.empty(n * m)
    for i in range(n):
        for j in range(m):
            if not math.isnan(fixed[i]):
                rhs[i * m + j] = fixed[i]
            elif active[i, j]:
                rhs[i * m + j] = 0.0
            else:
                rhs[i * m + j] = b[i]
    # a fixed neighbour's value is moved to the right-hand side through its identity row:
    # the band keeps its coefficient, so the elimination carries it.
    _band_solve(band, m, rhs)
    for i in range(n):
        for j in range(m):
            p[i, j] = rhs[i * m + j]
        p[i, m] = 0.0


@kernel
def _fixed(theta, angles, widths, feed):
    """:func:`fixed_nodes` on arrays of the grooves' centres and widths."""
    fixed = np.full(theta.size, np.nan)
    fixed[0] = fixed[-1] = feed
    for g in range(angles.size):
        for i in range(theta.size):
            x = theta[i] - angles[g]
            if abs(math.atan2(math.sin(x), math.cos(x))) <= 0.5 * widths[g] + 1e-12:
                fixed[i] = feed
    return fixed


@kernel
def _nested_solve(start, span, levels_n, levels_m, angles, widths, feed, lam, dy, dz, uy,
                  uz, omega, cavitate, want_jacobian, orders):
    """:func:`_solve` on the last of the grids ``levels``, its first active set from the
    same problem on the grids before it, each half as fine (nested iteration: the
    active set then needs only a few corrections, each one LU, instead of moving the
    cavitation boundary node by node from a full film). Returns what :func:`_solve`
    does and the last grid's angles and fixed values. One compiled call: the solver's
    Python around it had cost as much as its arithmetic."""
    # one call of _solve for every grid (two call sites had LLVM compile it twice over,
    # 12 s on first use): the coarse ones without derivatives or series
    active = np.zeros((levels_n[0] + 1, levels_m[0]), dtype=np.bool_)
    last = levels_n.size - 1
    k = 0
    while True:
        nk, mk = levels_n[k], levels_m[k]
        theta = start + span * np.arange(nk + 1) / nk
        fixed = _fixed(theta, angles, widths, feed)
        p, dforce, iterations, residual, series = _solve(
            theta, fixed, lam, mk, dy, dz, uy, uz, omega, cavitate,
            want_jacobian and k == last, active, orders if k == last else 0)
        if k == last:
            break
        # cavitated at a finer node where the coarse pressure, linear in each halved
        # direction (first axially, then around), is not positive; loops, as numba
        # compiles strided slices slowly
        nf, mf = levels_n[k + 1], levels_m[k + 1]
        active = np.empty((nf + 1, mf), dtype=np.bool_)
        for i in range(nf + 1):
            i0 = i // 2 if nf != nk else i
            for j in range(mf):
                j0 = j // 2 if mf != mk else j
                lo = p[i0, j0] if mf == mk or j % 2 == 0 else 0.5 * (p[i0, j0] + p[i0, j0 + 1])
                if nf == nk or i % 2 == 0:
                    value = lo
                else:
                    hi = (p[i0 + 1, j0] if mf == mk or j % 2 == 0
                          else 0.5 * (p[i0 + 1, j0] + p[i0 + 1, j0 + 1]))
                    value = 0.5 * (lo + hi)
                active[i, j] = value <= 0.0
        k += 1
    return p, dforce, iterations, residual, series, theta, fixed


@kernel
def _solve(theta, fixed, lam, m, dy, dz, uy, uz, omega, cavitate, want_jacobian, active,
           orders):
    """Pressure field, force derivatives, iterations (-1 if the active set cycled), the
    complementarity residual (relative to the largest pressure) and the force's Taylor
    series in ``(D/L)^2`` to ``orders`` (:func:`_slenderness_series`), from the first
    guess ``active`` of the cavitated nodes (updated in place)."""
    n = theta.size
    aw, ae, az = _coefficients(theta, dy, dz, lam, m)
    b = _source(theta, dy, dz, uy, uz, omega)
    band = np.empty((n * m, 2 * m + 1))
    p = np.zeros((n, m + 1))
    iterations = 0
    _linear_solve(aw, ae, az, b, fixed, active, m, band, p)
    if cavitate:
        while True:
            iterations += 1
            changed = False
            for i in range(n):
                if not math.isnan(fixed[i]):
                    continue
                for j in range(m):
                    if active[i, j]:
                        # the multiplier: the flow the film would have to take in
                        if _apply(aw, ae, az, p, m, i, j) - b[i] < 0.0:
                            active[i, j] = False
                            changed = True
                    elif p[i, j] < 0.0:
                        active[i, j] = True
                        changed = True
            if not changed:
                break
            if iterations > _MAX_ACTIVE_SET_ITERATIONS:
                return p, np.zeros((2, 5)), -1, math.inf, np.zeros((orders + 1, 2))
            _linear_solve(aw, ae, az, b, fixed, active, m, band, p)
    scale = 0.0
    residual = 0.0
    for i in range(n):
        for j in range(m):
            scale = max(scale, abs(p[i, j]))
    for i in range(n):
        if not math.isnan(fixed[i]):
            continue
        for j in range(m):
            w = _apply(aw, ae, az, p, m, i, j) - b[i]
            r = min(p[i, j], w) if cavitate else w
            residual = max(residual, abs(r))
    residual /= max(scale * (aw.max() + ae.max() + 2.0 * az.max()), 1e-300)
    dforce = np.zeros((2, 5))
    if want_jacobian:
        dforce = _force_derivatives(theta, fixed, active, lam, m, dy, dz, omega, p, band)
    series = (_slenderness_series(theta, fixed, active, az, m, p, band, orders)
              if orders > 0 else np.zeros((1, 2)))
    return p, dforce, iterations, residual, series


@kernel
def _slenderness_series(theta, fixed, active, az, m, p, band, orders):
    """The force's Taylor coefficients in ``delta = lam / lam_0 - 1`` (``lam = (D/L)^2``)
    on the converged active set, rows ``0 .. orders``. The operator is
    ``M = M_T + lam M_1`` with ``lam_0 M_1 = A_Z`` its axial part (the ``az`` terms), so
    the coefficients ``P_j = lam_0^j / j! d^j P / d lam^j`` solve ``M P_j = -A_Z P_(j-1)``
    on the free nodes, each a back substitution with the LU of the last solve. (The
    fixed and cavitated nodes stay where they are: a node that would change sides within
    ``delta`` is not followed; its pressure is near zero there.)"""
    n = theta.size
    out = np.zeros((orders + 1, 2))
    zero = np.zeros(n)
    previous = p.copy()
    for order in range(orders + 1):
        if order > 0:
            rhs = np.zeros(n * m)
            for i in range(n):
                if not math.isnan(fixed[i]):
                    continue
                for j in range(m):
                    if not active[i, j]:
                        rhs[i * m + j] = -_apply(zero, zero, az, previous, m, i, j)
            _band_solve(band, m, rhs)
            for i in range(n):
                for j in range(m):
                    previous[i, j] = rhs[i * m + j]
                previous[i, m] = 0.0
        out[order, 0], out[order, 1] = _integrated(theta, previous, m)
    return out


@kernel
def _force_derivatives(theta, fixed, active, lam, m, dy, dz, omega, p, band):
    """``d force / d (dy, dz, uy, uz, omega)`` on the converged active set: the perturbed
    equations ``M dP = db - dM P`` on the free nodes, with the LU of the last solve."""
    n = theta.size
    dth = theta[1] - theta[0]
    out = np.zeros((2, 5))
    dp = np.zeros((n, m + 1))
    dwy, dey, dzy = _coefficient_derivatives(theta, dy, dz, lam, m, 0)
    dwz, dez, dzz = _coefficient_derivatives(theta, dy, dz, lam, m, 1)
    for k in range(5):
        rhs = np.zeros(n * m)
        for i in range(n):
            if not math.isnan(fixed[i]):
                continue
            if k == 4:
                # the wedge term per unit speed, -(H_e - H_w) / dT
                tw, te = theta[i] - 0.5 * dth, theta[i] + 0.5 * dth
                db = (dy * (math.cos(te) - math.cos(tw))
                      + dz * (math.sin(te) - math.sin(tw))) / dth
            elif k < 2:
                tw, te = theta[i] - 0.5 * dth, theta[i] + 0.5 * dth
                # b = -omega (H_e - H_w) / dT: dH/d(dy) = -cos T, dH/d(dz) = -sin T
                if k == 0:
                    db = omega * (math.cos(te) - math.cos(tw)) / dth
                else:
                    db = omega * (math.sin(te) - math.sin(tw)) / dth
            else:
                # b holds +2 (uy cos T + uz sin T), from -2 dH/dt
                db = 2.0 * (math.cos(theta[i]) if k == 2 else math.sin(theta[i]))
            for j in range(m):
                if active[i, j]:
                    continue
                value = db
                if k == 0:
                    value -= _apply(dwy, dey, dzy, p, m, i, j)
                elif k == 1:
                    value -= _apply(dwz, dez, dzz, p, m, i, j)
                rhs[i * m + j] = value
        _band_solve(band, m, rhs)
        for i in range(n):
            for j in range(m):
                dp[i, j] = rhs[i * m + j]
        out[0, k], out[1, k] = _integrated(theta, dp, m)
    return out


@kernel(inline=True)
def _integrated(theta, field, m):
    """``int_0^1 int field (cos T, sin T) dT dZ`` over the free rows ``j < m`` (the edge
    row is 0), trapezoidal in both directions, as :func:`pressure_force`."""
    n = theta.size
    dth = theta[1] - theta[0]
    wz0 = 0.5 / m
    fy, fz = 0.0, 0.0
    for i in range(n):
        wt = dth * (0.5 if i == 0 or i == n - 1 else 1.0)
        ct, st = math.cos(theta[i]), math.sin(theta[i])
        for j in range(m):
            w = wt * (wz0 if j == 0 else 1.0 / m)
            fy += w * field[i, j] * ct
            fz += w * field[i, j] * st
    return fy, fz
