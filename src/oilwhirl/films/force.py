"""Film forces of one bearing, with both squeeze terms, for every film model.

The film force is written once, here, as compiled scalar kernels that the Python API,
the equilibrium and linear analyses and the transient integrators all call; the model's
own closed forms (the paper's short bearing, eqs. (3)–(10), or the long bearing) come
from :mod:`oilwhirl.films`.

Sign convention (``docs/model.md``): eqs. (8)–(9) as printed give a radial force pointing
from the shell centre towards the journal, i.e. the force the journal exerts on the
shell, ``f_shell``; the force **on the journal** is ``-f_shell``. Only that sign puts the
equilibrium to the +y side and slightly below the shell centre (Fig. 4), and eq. (21)
is written for it.

In the relative displacement ``d = q_J - q_B`` and relative velocity ``u = dq_J - dq_B``
the force is affine in ``u``::

    f_shell(d, u) = A(d) + B(d) u

with the unit vectors ``n = d/|d|`` (line of centres) and ``t = J n`` (``J`` = rotation
by +90 deg, the sense of rotation of the rotor)::

    A = K w [alpha(eps) n + beta(eps) t]
    B = K/c [a(eps) n n' + b(eps) (n t' + t n') + cc(eps) t t']

For the short bearing ``K = eta R L (L/c)^2`` and, with ``s = 1 - eps^2``,
``alpha = eps^2/s^2``, ``beta = -pi eps/(4 s^1.5)``, ``a = pi (1+2 eps^2)/(2 s^2.5)``,
``b = -2 eps/s^2``, ``cc = pi/(2 s^1.5)``: ``B`` is symmetric and positive definite,
and at the centre ``B = K pi/(2c) I``.

References
----------
.. [1] Seed paper, eqs. (3)–(10).
.. [2] E. Kramer, *Dynamics of Rotors and Foundations*, Springer, 1993 (short pi-film).
"""

from __future__ import annotations

import functools
import math
from typing import TYPE_CHECKING

import numpy as np

from oilwhirl.errors import ContactError
from oilwhirl.films import model_index, tabulated
from oilwhirl.films.direct import DIRECT_INDEX, direct_entries
from oilwhirl.films.dispatch import (
    closed_coefficients,
    closed_force_coefficients,
    film_force_coefficients,
)
from oilwhirl.films.dispatch import film_coefficients as model_coefficients
from oilwhirl.films.tabulated_reynolds import REYNOLDS_INDEX, grooved, reynolds_force
from oilwhirl.kernels import kernel

if TYPE_CHECKING:
    from oilwhirl.model.case import Bearing

__all__ = [
    "FilmForce",
    "eccentricity_ratio",
    "film_block",
    "film_coefficients",
    "film_force",
    "film_force_split",
    "film_scale",
    "sommerfeld_number",
]

_TINY = 1e-300
# Every compiled film function takes the array holding the film block and the block's
# offset ``at`` in it. The offset must reach them as a run-time integer (from Python, or
# read from the rotor's parameter vector): a constant in compiled code is a literal type
# to numba, which compiles every film function again for each literal.


@kernel(inline=True)
def _frame(dy: float, dz: float, c: float) -> tuple[float, float, float, float]:
    """(eps, e, n_y, n_z); an arbitrary direction when the journal is exactly centred."""
    e = math.sqrt(dy * dy + dz * dz)  # not hypot: |d| < c, no overflow, and 3x faster
    if e > _TINY:
        inv = 1.0 / e
        return e / c, e, dy * inv, dz * inv
    return 0.0, 0.0, 1.0, 0.0


@kernel
def reynolds_entries(dy, dz, uy, uz, omega, k0, c, film, at):
    """The finite film under the Reynolds condition at ``(d, u)``: ``(fy, fz, k00, k01,
    k10, k11, b00, b01, b10, b11, wy, wz)`` with ``k = df/dd``, ``b = df/du`` (not
    symmetric in general) and ``w = df/domega``, all at the actual velocity (the force is
    not affine in it; :mod:`oilwhirl.films.tabulated_reynolds`)."""
    eps, e, ny, nz = _frame(dy, dz, c)
    ty, tz = -nz, ny
    un = (ny * uy + nz * uz) / c
    ut = (ty * uy + tz * uz) / c
    phi = math.atan2(nz, ny) if grooved(film, at) else 0.0
    (fn, ft, fn_e, ft_e, fn_un, ft_un, fn_ut, ft_ut, fn_w, ft_w, fn_phi,
     ft_phi) = reynolds_force(film, at, eps, un, ut, omega, phi)
    fy = k0 * (fn * ny + ft * ty)
    fz = k0 * (fn * nz + ft * tz)
    g = k0 / c
    # in the frame (n, t): columns along n (eps grows) and along t (n turns by dt / e:
    # u_n and u_t turn with it, and so does the force's frame; a grooved bearing's film
    # changes with the angle phi of n too)
    inv_e = 1.0 / max(e, 1e-8 * c)
    c_nn, c_tn = g * fn_e, g * ft_e
    c_nt = (k0 * (fn_un * ut - fn_ut * un) - k0 * ft + k0 * fn_phi) * inv_e
    c_tt = (k0 * (ft_un * ut - ft_ut * un) + k0 * fn + k0 * ft_phi) * inv_e
    k00 = c_nn * ny * ny + c_nt * ny * ty + c_tn * ty * ny + c_tt * ty * ty
    k01 = c_nn * ny * nz + c_nt * ny * tz + c_tn * ty * nz + c_tt * ty * tz
    k10 = c_nn * nz * ny + c_nt * nz * ty + c_tn * tz * ny + c_tt * tz * ty
    k11 = c_nn * nz * nz + c_nt * nz * tz + c_tn * tz * nz + c_tt * tz * tz
    m_nn, m_nt, m_tn, m_tt = g * fn_un, g * fn_ut, g * ft_un, g * ft_ut
    b00 = m_nn * ny * ny + m_nt * ny * ty + m_tn * ty * ny + m_tt * ty * ty
    b01 = m_nn * ny * nz + m_nt * ny * tz + m_tn * ty * nz + m_tt * ty * tz
    b10 = m_nn * nz * ny + m_nt * nz * ty + m_tn * tz * ny + m_tt * tz * ty
    b11 = m_nn * nz * nz + m_nt * nz * tz + m_tn * tz * nz + m_tt * tz * tz
    wy = k0 * (fn_w * ny + ft_w * ty)
    wz = k0 * (fn_w * nz + ft_w * tz)
    return fy, fz, k00, k01, k10, k11, b00, b01, b10, b11, wy, wz


@kernel(inline=True)
def affine_force_split(dy, dz, omega, k0, c, film, at, force_coefficients):
    """A(d) and B(d) of ``f_shell = A + B u`` for a film affine in ``u`` (every model but
    the Reynolds-condition film): (ay, az, byy, byz, bzz); B is symmetric.

    ``k0`` is the model's force scale K (:func:`oilwhirl.films.film_prefactor`),
    ``film[at:]`` its film block and ``force_coefficients`` its family's
    (:mod:`oilwhirl.films.dispatch`: the closed forms' or the table's)."""
    eps, _e, ny, nz = _frame(dy, dz, c)
    ty, tz = -nz, ny
    alpha, beta, a, b, cc = force_coefficients(film, at, eps)
    ay = k0 * omega * (alpha * ny + beta * ty)
    az = k0 * omega * (alpha * nz + beta * tz)
    g = k0 / c
    byy = g * (a * ny * ny + 2.0 * b * ny * ty + cc * ty * ty)
    byz = g * (a * ny * nz + b * (ny * tz + ty * nz) + cc * ty * tz)
    bzz = g * (a * nz * nz + 2.0 * b * nz * tz + cc * tz * tz)
    return ay, az, byy, byz, bzz


@kernel(inline=True)
def shell_force_split(dy, dz, omega, k0, c, film, at):
    """:func:`affine_force_split` of any model; for the Reynolds-condition film, whose
    force is not affine in ``u``, its tangent at ``u = 0`` (B symmetrised)."""
    if film[at] == REYNOLDS_INDEX:
        (fy, fz, _k00, _k01, _k10, _k11, b00, b01, b10, b11, _wy,
         _wz) = reynolds_entries(dy, dz, 0.0, 0.0, omega, k0, c, film, at)
        return fy, fz, b00, 0.5 * (b01 + b10), b11
    return affine_force_split(dy, dz, omega, k0, c, film, at, film_force_coefficients)


@kernel
def shell_force_jacobian_entries(dy, dz, uy, uz, omega, k0, c, film, at):
    """f_shell and its analytic Jacobians as a flat tuple (no allocation, for hot loops).

    Returns ``(fy, fz, k00, k01, k10, k11, b00, b01, b10, b11)`` with
    ``k_ij = d f_i / d d_j`` and ``b_ij = d f_i / d u_j`` (B is symmetric for the
    affine films, ``b10 = b01``; the Reynolds-condition film's, interpolated, is not
    quite). An ordinary call, compiled once for every caller: Jacobians are evaluated
    once a step.
    """
    if film[at] == REYNOLDS_INDEX:
        return reynolds_jacobian_entries(dy, dz, uy, uz, omega, k0, c, film, at)
    return affine_jacobian_entries(dy, dz, uy, uz, omega, k0, c, film, at,
                                   model_coefficients)


@kernel
def closed_jacobian_entries(dy, dz, uy, uz, omega, k0, c, film, at):
    """:func:`shell_force_jacobian_entries` of the closed-form films (short, long)."""
    return affine_jacobian_entries(dy, dz, uy, uz, omega, k0, c, film, at,
                                   closed_coefficients)


@kernel
def tabulated_jacobian_entries(dy, dz, uy, uz, omega, k0, c, film, at):
    """:func:`shell_force_jacobian_entries` of the finite pi-film (its table)."""
    return affine_jacobian_entries(dy, dz, uy, uz, omega, k0, c, film, at,
                                   tabulated.coefficients)


@kernel
def reynolds_jacobian_entries(dy, dz, uy, uz, omega, k0, c, film, at):
    """:func:`shell_force_jacobian_entries` of the Reynolds-condition film."""
    (fy, fz, k00, k01, k10, k11, b00, b01, b10, b11, _wy,
     _wz) = reynolds_entries(dy, dz, uy, uz, omega, k0, c, film, at)
    return fy, fz, k00, k01, k10, k11, b00, b01, b10, b11


@kernel
def direct_jacobian_entries(dy, dz, uy, uz, omega, k0, c, film, at):
    """:func:`shell_force_jacobian_entries` of the directly solved film."""
    return direct_entries(dy, dz, uy, uz, omega, k0, c, film, at)[:10]


@kernel(inline=True)
def affine_jacobian_entries(dy, dz, uy, uz, omega, k0, c, film, at, coefficients):
    """:func:`shell_force_jacobian_entries` of a film affine in ``u`` (B symmetric), from
    its family's ``coefficients`` (:mod:`oilwhirl.films.dispatch`)."""
    eps, _e, ny, nz = _frame(dy, dz, c)
    ty, tz = -nz, ny
    # alpha/eps and beta/eps enter through dn/dd = t t'/e and dt/dd = -n t'/e.
    (alpha, beta, dalpha, dbeta, alpha_e, beta_e,
     a, b, cc, da, db, dcc, amc_e, b_e) = coefficients(film, at, eps)
    un = ny * uy + nz * uz
    ut = ty * uy + tz * uz
    w = k0 * omega
    g = k0 / c
    P = a * un + b * ut
    Q = b * un + cc * ut
    fy = w * (alpha * ny + beta * ty) + g * (P * ny + Q * ty)
    fz = w * (alpha * nz + beta * tz) + g * (P * nz + Q * tz)
    # d f / d d = c_nn n n' + c_nt n t' + c_tn t n' + c_tt t t'  (all divided by c)
    c_nn = (w * dalpha + g * (da * un + db * ut)) / c
    c_tn = (w * dbeta + g * (db * un + dcc * ut)) / c
    c_nt = (-w * beta_e + g * (amc_e * ut - 2.0 * b_e * un)) / c
    c_tt = (w * alpha_e + g * (amc_e * un + 2.0 * b_e * ut)) / c
    k00 = c_nn * ny * ny + c_nt * ny * ty + c_tn * ty * ny + c_tt * ty * ty
    k01 = c_nn * ny * nz + c_nt * ny * tz + c_tn * ty * nz + c_tt * ty * tz
    k10 = c_nn * nz * ny + c_nt * nz * ty + c_tn * tz * ny + c_tt * tz * ty
    k11 = c_nn * nz * nz + c_nt * nz * tz + c_tn * tz * nz + c_tt * tz * tz
    b00 = g * (a * ny * ny + 2.0 * b * ny * ty + cc * ty * ty)
    b01 = g * (a * ny * nz + b * (ny * tz + ty * nz) + cc * ty * tz)
    b11 = g * (a * nz * nz + 2.0 * b * nz * tz + cc * tz * tz)
    return fy, fz, k00, k01, k10, k11, b00, b01, b01, b11


def _as_matrices(entries):
    fy, fz, k00, k01, k10, k11, b00, b01, b10, b11 = entries
    kd = np.empty((2, 2))
    kd[0, 0], kd[0, 1], kd[1, 0], kd[1, 1] = k00, k01, k10, k11
    bm = np.empty((2, 2))
    bm[0, 0], bm[0, 1], bm[1, 0], bm[1, 1] = b00, b01, b10, b11
    return fy, fz, kd, bm


_as_matrices_compiled = kernel(inline=True)(_as_matrices)


@kernel
def _closed_shell_force_jacobian(dy, dz, uy, uz, omega, k0, c, film, at):
    return _as_matrices_compiled(closed_jacobian_entries(dy, dz, uy, uz, omega, k0, c,
                                                         film, at))


@kernel
def _direct_shell_force_jacobian(dy, dz, uy, uz, omega, k0, c, film, at):
    return _as_matrices_compiled(direct_jacobian_entries(dy, dz, uy, uz, omega, k0, c,
                                                         film, at))


@kernel
def _any_shell_force_jacobian(dy, dz, uy, uz, omega, k0, c, film, at):
    return _as_matrices_compiled(shell_force_jacobian_entries(dy, dz, uy, uz, omega, k0, c,
                                                              film, at))


def shell_force_jacobian(dy: float, dz: float, uy: float, uz: float, omega: float,
                         k0: float, c: float, film: np.ndarray, at: int
                         ) -> tuple[float, float, np.ndarray, np.ndarray]:
    """f_shell and its analytic Jacobians.

    Returns ``(fy, fz, Kd, B)`` with ``Kd[i, j] = d f_i / d d_j`` (2x2 array) and
    ``B[i, j] = d f_i / d u_j`` (2x2 array). A closed-form film (short, long) goes to a
    kernel that links only the closed forms: one that links every model made the
    paper's first run compile the tables' and the Reynolds film's code too (3-4 s); the
    directly solved film to one of its own, which links the solver. NaN where the
    direct solve fails (:func:`oilwhirl.films.direct.direct_entries`).
    """
    if film[at] <= 1:
        return _closed_shell_force_jacobian(dy, dz, uy, uz, omega, k0, c, film, at)
    if film[at] == DIRECT_INDEX:
        # a copy: the block keeps its last evaluation, and film_scale's is shared
        return _direct_shell_force_jacobian(dy, dz, uy, uz, omega, k0, c, film.copy(), at)
    return _any_shell_force_jacobian(dy, dz, uy, uz, omega, k0, c, film, at)


# ----------------------------------------------------------------------------------------
# Python API
# ----------------------------------------------------------------------------------------


def eccentricity_ratio(bearing: Bearing, relative_position: np.ndarray) -> float:
    """eps = |q_J - q_B| / c (eq. 10), dimensionless."""
    d = np.asarray(relative_position, dtype=float)
    return float(math.hypot(d[0], d[1]) / bearing.radial_clearance)


def sommerfeld_number(bearing: Bearing, speed: float, load: float) -> float:
    """Sommerfeld number S = eta N L D / W (R/c)^2, with N = speed/(2 pi) in rev/s.

    Parameters
    ----------
    bearing : Bearing
    speed : float
        Rotor angular speed, rad/s.
    load : float
        Static load carried by this bearing, N.
    """
    n = speed / (2 * math.pi)
    b = bearing
    return (b.viscosity * n * b.length * b.journal_diameter / load
            * (b.journal_radius / b.radial_clearance) ** 2)


def film_block(bearing: Bearing) -> np.ndarray:
    """The bearing's film block (:mod:`oilwhirl.films.dispatch`): ``[index]`` for the
    closed-form films; for ``"finite"`` its table after its index, built once per node
    of L/D near the journal's (every clearance and every L/D near it read that node's)
    and cached: the pi-film's
    (:mod:`oilwhirl.films.finite_table`) or, under ``cavitation = "reynolds"``, the
    Reynolds condition's over the squeeze direction
    (:mod:`oilwhirl.films.reynolds_table`).

    The Reynolds condition's table is the cached array itself, not a copy (a grooved
    bearing's is 3 MB, and a Floquet shooting packs its parameters nine times): read it,
    never write it. The pi-film's, 5 kB, is a writeable copy of its read-only cache
    (numba compiles a read-only array as another type). Under ``forces = "direct"`` the
    block holds what a solve needs (:mod:`oilwhirl.films.direct`): no table."""
    if bearing.model != "finite":
        return np.array([float(model_index(bearing.model))])
    slenderness = bearing.length / (2.0 * bearing.bore_radius)
    # the table is built at the node nearest the journal's L/D and summed to the
    # bore's: one table for every clearance and every L/D near its node
    # (oilwhirl.films.table_cache.series_sum)
    from oilwhirl.films.table_cache import reference_slenderness  # noqa: PLC0415

    if bearing.forces == "direct":
        from oilwhirl.films.direct import direct_block  # noqa: PLC0415

        # p = 6 eta (R/c)^2 P: the feed in the solver's units (R the bore's)
        feed = bearing.feed_pressure / (6.0 * bearing.viscosity
                                        * (bearing.bore_radius / bearing.radial_clearance) ** 2)
        return direct_block(slenderness, bearing.groove_list, feed)
    reference = reference_slenderness(bearing.slenderness)
    if bearing.cavitation == "reynolds":
        from oilwhirl.films.reynolds_table import film_block as reynolds_block  # noqa: PLC0415

        return reynolds_block(slenderness, bearing.groove_list, reference=reference)
    from oilwhirl.films.finite_table import film_block as finite_block  # noqa: PLC0415

    return finite_block(slenderness, reference=reference).copy()


@functools.lru_cache(maxsize=16)  # as the tables' own caches: a grooved block is 3 MB
def film_scale(bearing: Bearing) -> tuple[float, float, np.ndarray]:
    """``(K, c, film)``: the bearing's force scale (N s), clearance (m) and film block,
    the three bearing arguments of the compiled film kernels; read them, never write
    them.

    Made once per bearing (a frozen dataclass, hashed by its fields): :func:`film_force`
    called from Python, as scipy's references in the tests and users' scripts call it,
    spent a quarter of its 30 us rebuilding them."""
    return bearing.film_coefficient, bearing.radial_clearance, film_block(bearing)


def _require_film(bearing: Bearing, d: np.ndarray) -> None:
    eps = eccentricity_ratio(bearing, d)
    if not eps < 1.0:
        raise ContactError(
            f"journal touches the shell: eccentricity ratio {eps:.6g} >= 1 "
            f"(the {bearing.model}-bearing film force is singular there)",
            eccentricity_ratio=eps,
        )


class FilmForce:
    """Film force of one bearing at a given relative state.

    Attributes
    ----------
    on_journal : ndarray, shape (2,)
        Force on the journal (y, z), N.
    on_shell : ndarray, shape (2,)
        Force transmitted to the shell, N (``= -on_journal``; eqs. 7–9 as printed).
    position_part : ndarray, shape (2,)
        ``A(d)``: the part of ``on_shell`` that depends on the relative position only, N.
    velocity_matrix : ndarray, shape (2, 2)
        ``B(d)``, N s/m: ``on_shell = position_part + velocity_matrix @ u``.
    eccentricity_ratio : float
    """

    __slots__ = ("eccentricity_ratio", "on_journal", "on_shell", "position_part",
                 "velocity_matrix")

    def __init__(self, on_shell: np.ndarray, position_part: np.ndarray,
                 velocity_matrix: np.ndarray, eps: float) -> None:
        self.on_shell = on_shell
        self.on_journal = -on_shell
        self.position_part = position_part
        self.velocity_matrix = velocity_matrix
        self.eccentricity_ratio = eps

    def __repr__(self) -> str:
        return (f"FilmForce(on_journal={self.on_journal!r}, "
                f"eccentricity_ratio={self.eccentricity_ratio:.6g})")


def film_force_split(bearing: Bearing, speed: float,
                     relative_position: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``A(d)`` (N) and ``B(d)`` (N s/m) with ``f_shell = A + B u``.

    Raises
    ------
    ContactError
        If ``|d| >= c``.
    """
    d = np.asarray(relative_position, dtype=float)
    _require_film(bearing, d)
    k0, c, film = film_scale(bearing)
    if film[0] == DIRECT_INDEX:
        # its tangent at u = 0, B symmetrised, as shell_force_split's for the table
        fy, fz, _kd, bm = shell_force_jacobian(d[0], d[1], 0.0, 0.0, float(speed), k0, c,
                                               film, 0)
        return np.array([fy, fz]), 0.5 * (bm + bm.T)
    split = _closed_force_split if film[0] <= 1 else _any_force_split
    ay, az, byy, byz, bzz = split(d[0], d[1], float(speed), k0, c, film, 0)
    return np.array([ay, az]), np.array([[byy, byz], [byz, bzz]])


# Called from Python, a closed-form film goes to a kernel that links only the closed
# forms (as in shell_force_jacobian): the paper's first run compiles no table's code.
@kernel
def _closed_force_split(dy, dz, omega, k0, c, film, at):
    return affine_force_split(dy, dz, omega, k0, c, film, at, closed_force_coefficients)


@kernel
def _any_force_split(dy, dz, omega, k0, c, film, at):
    return shell_force_split(dy, dz, omega, k0, c, film, at)


def film_force(bearing: Bearing, speed: float, relative_position: np.ndarray,
               relative_velocity: np.ndarray = (0.0, 0.0)) -> FilmForce:  # type: ignore[assignment]
    """Film force at relative position ``d`` and velocity ``u`` (the bearing's model).

    Parameters
    ----------
    bearing : Bearing
    speed : float
        Rotor angular speed omega, rad/s.
    relative_position : array_like, shape (2,)
        ``d = q_J - q_B`` (y, z), m.
    relative_velocity : array_like, shape (2,)
        ``u = dq_J - dq_B`` (y, z), m/s.

    Returns
    -------
    FilmForce

    References
    ----------
    Seed paper, eqs. (4)–(10), for the short bearing; :mod:`oilwhirl.films.long`.

    Examples
    --------
    >>> from oilwhirl import Bearing, film_force
    >>> f = film_force(Bearing(), 314.0, [0.1199 * 40.5e-6, -0.0187 * 40.5e-6])
    >>> round(float(f.on_journal[1]), 2)  # carries half the 0.78 kg rotor's weight
    3.83
    """
    a, b = film_force_split(bearing, speed, relative_position)
    u = np.asarray(relative_velocity, dtype=float)
    if bearing.model == "finite" and bearing.cavitation == "reynolds":
        # not affine in u: the force itself, and its damping at this velocity
        d = np.asarray(relative_position, dtype=float)
        fy, fz, _kd, b = shell_force_jacobian(d[0], d[1], u[0], u[1], float(speed),
                                              *film_scale(bearing), 0)
        return FilmForce(np.array([fy, fz]), a, b,
                         eccentricity_ratio(bearing, relative_position))
    return FilmForce(a + b @ u, a, b, eccentricity_ratio(bearing, relative_position))


def film_coefficients(bearing: Bearing, speed: float,
                      relative_position: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The film's own stiffness and damping at relative position ``d`` (zero velocity).

    ``K[i, j] = -d F_i / d d_j`` and ``C[i, j] = -d F_i / d u_j`` for the force ``F`` on
    the journal, in N/m and N s/m: the classical bearing coefficients, independent of
    any shell controller.
    """
    d = np.asarray(relative_position, dtype=float)
    _require_film(bearing, d)
    _fy, _fz, kd, bm = shell_force_jacobian(d[0], d[1], 0.0, 0.0, float(speed),
                                            *film_scale(bearing), 0)
    return kd, bm
