"""The finite film under the Reynolds condition solved directly at every evaluation,
inside compiled code: no table, so any feed pressure at the grooves.

The table of :mod:`oilwhirl.films.tabulated_reynolds` rests on the film being positively
homogeneous of degree 1 in the squeeze velocity, which a feed pressure breaks: the
force then depends on the ratio of the feed to the film's own pressures as well, a
fourth dimension in which the force is not smooth (where the cavity closes, and where
it crosses a groove; a cubic spline of 9 to 25 nodes along it leaves 1e-2 of the force).
Here each evaluation is one nested solve of the complementarity problem
(:func:`oilwhirl.films.reynolds._nested_solve`) with its derivatives on the converged
active set, on :data:`oilwhirl.films.finite.TABLE_GRID`: exact to the grid, and about
2 ms an evaluation where the table takes 0.2 us. The statics and the linear analyses
need a few dozen evaluations; a transient or a Floquet shooting thousands.

Layout of the film block (float64): ``[index, lam, feed, nlevels, levels_n,
levels_m, ngrooves, angles, widths, last]``: ``lam = (D/L)^2`` of the bore, the feed in
the solver's units (``p_feed / (6 eta (R/c)^2)``), the nested iteration's grids
(:func:`oilwhirl.films.reynolds._levels`), the grooves' centres and widths (rad), and
the last evaluation, its seven arguments and twelve results: a variational right-hand
side asks for the film at one state three times (the acceleration, the Jacobian, the
speed sensitivity), Rodas4 twice, and the solve is all the cost. The block is written
to, so each caller holds its own copy: a rotor's parameter vector, or
:func:`oilwhirl.films.force.shell_force_jacobian`'s copy for each call from Python.
"""

from __future__ import annotations

import math

import numpy as np

from oilwhirl.films.finite import TABLE_GRID, FilmGrid, Groove
from oilwhirl.films.reynolds import _integrated, _levels, _nested_solve
from oilwhirl.kernels import kernel

__all__ = ["DIRECT_INDEX", "direct_block", "direct_entries"]

DIRECT_INDEX = 4
"""The compiled index of the directly solved Reynolds film (after
:data:`oilwhirl.films.tabulated_reynolds.REYNOLDS_INDEX`)."""
_NAN12 = (math.nan,) * 12
_KEY = 7  # the last evaluation's arguments (dy, dz, uy, uz, omega, k0, c), then results
_LAST = _KEY + 12


def direct_block(slenderness: float, grooves: tuple[Groove, ...] = (), feed: float = 0.0,
                 grid: FilmGrid = TABLE_GRID) -> np.ndarray:
    """The film block of a bearing of ``slenderness`` (L over the bore's diameter) with
    ``grooves`` fed at ``feed`` (the solver's units), solved on ``grid``."""
    levels_n, levels_m = _levels(grid.n_circumferential, grid.n_axial // 2)
    return np.concatenate([
        [float(DIRECT_INDEX), 1.0 / slenderness ** 2, float(feed), float(levels_n.size)],
        levels_n.astype(float), levels_m.astype(float), [float(len(grooves))],
        [g.angle for g in grooves], [g.width for g in grooves],
        np.full(_LAST, math.nan)])  # NaN arguments: no last evaluation to match


@kernel
def direct_entries(dy, dz, uy, uz, omega, k0, c, film, at):
    """The directly solved film at ``(d, u)``: ``(fy, fz, k00, k01, k10, k11, b00, b01,
    b10, b11, wy, wz)``, the force on the shell, ``k = df/dd``, ``b = df/du`` and
    ``w = df/domega`` at the actual velocity, as
    :func:`oilwhirl.films.force.reynolds_entries` returns them. NaN where the journal
    touches the shell or the active set does not settle: the integrators reject such a
    step."""
    nl = int(film[at + 3])
    last = at + 5 + 2 * nl + 2 * int(film[at + 4 + 2 * nl])
    if (film[last] == dy and film[last + 1] == dz and film[last + 2] == uy
            and film[last + 3] == uz and film[last + 4] == omega and film[last + 5] == k0
            and film[last + 6] == c):
        r = last + _KEY
        return (film[r], film[r + 1], film[r + 2], film[r + 3], film[r + 4], film[r + 5],
                film[r + 6], film[r + 7], film[r + 8], film[r + 9], film[r + 10],
                film[r + 11])
    out = _solved(dy, dz, uy, uz, omega, k0, c, film, at)
    film[last], film[last + 1], film[last + 2], film[last + 3] = dy, dz, uy, uz
    film[last + 4], film[last + 5], film[last + 6] = omega, k0, c
    for k in range(12):
        film[last + _KEY + k] = out[k]
    return out


@kernel(inline=True)
def _solved(dy, dz, uy, uz, omega, k0, c, film, at):
    """:func:`direct_entries` by a solve."""
    x, z = dy / c, dz / c
    e2 = x * x + z * z
    if not e2 < 1.0:
        return _NAN12
    lam, feed, nl = film[at + 1], film[at + 2], int(film[at + 3])
    levels_n = np.empty(nl, dtype=np.int64)
    levels_m = np.empty(nl, dtype=np.int64)
    for k in range(nl):
        levels_n[k] = int(film[at + 4 + k])
        levels_m[k] = int(film[at + 4 + nl + k])
    g0 = at + 4 + 2 * nl
    ng = int(film[g0])
    angles = np.empty(ng)
    widths = np.empty(ng)
    for k in range(ng):
        angles[k] = film[g0 + 1 + k]
        widths[k] = film[g0 + 1 + ng + k]
    e = math.sqrt(e2)
    # a grooved film's grid starts at its first groove, a plain bearing's at its feed
    # line, the line of maximum film thickness
    max_film = math.atan2(z, x) + math.pi if e > 0.0 else math.pi
    start = angles[0] if ng > 0 else max_film
    p, dforce, iterations, _residual, _series, theta, _fixed = _nested_solve(
        start, 2.0 * math.pi, levels_n, levels_m, angles, widths, feed, lam, x, z,
        uy / c, uz / c, omega, True, True, 0)
    if iterations < 0:
        return _NAN12
    sy, sz = _integrated(theta, p, levels_m[nl - 1])
    s = 6.0 * k0
    fy, fz = s * sy, s * sz
    g = s / c
    k00, k01 = g * dforce[0, 0], g * dforce[0, 1]
    k10, k11 = g * dforce[1, 0], g * dforce[1, 1]
    if ng == 0 and e > 0.0:
        # the plain bearing's grid turns with the line of centres, where the solver held
        # it: F(R d, u) = R F(d, R' u), so a step dt across the line turns the force and
        # the velocity it sees, dF/dt = (J F - B J u) / e
        ny, nz = x / e, z / e
        ty, tz = -nz, ny
        ay, az = k00 * ny + k01 * nz, k10 * ny + k11 * nz
        cy = (-fz - g * (dforce[0, 3] * uy - dforce[0, 2] * uz)) / (e * c)
        cz = (fy - g * (dforce[1, 3] * uy - dforce[1, 2] * uz)) / (e * c)
        k00, k01 = ay * ny + cy * ty, ay * nz + cy * tz
        k10, k11 = az * ny + cz * ty, az * nz + cz * tz
    return (fy, fz, k00, k01, k10, k11, g * dforce[0, 2], g * dforce[0, 3],
            g * dforce[1, 2], g * dforce[1, 3], s * dforce[0, 4], s * dforce[1, 4])
