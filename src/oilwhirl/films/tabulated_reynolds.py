"""The finite film under the Reynolds condition inside compiled code: a table over the
eccentricity ratio and the direction of the squeeze, exact up to interpolation.

In the frame of the line of centres (``n`` from the shell's centre to the journal's,
``t = J n``) a plain bearing fed at its line of maximum film thickness sees the source
``b = A sin T + B cos T`` (``T`` from ``n``), ``A = 2 u_t - omega eps``, ``B = 2 u_n``
(velocities in clearances per second). Its complementarity problem is positively
homogeneous of degree 1 in ``(A, B)``, so with ``(-A, B) = r (cos psi, sin psi)`` the
force on the shell is ``K r G(eps, psi)``, ``K = eta R^3 L / c^2``. At rest ``psi = 0``
and ``r = omega eps``. ``G`` is tabulated times ``v^3`` (``v = sqrt(1 - eps^2)``, the
strongest singularity, the radial squeeze's) on a uniform grid in
``w = 1 - sqrt(1 - eps)`` (linear in eps at the centre, resolving the ``sqrt(1 - eps)``
scale of the pressure peak at the shell) and in ``psi`` (periodic), and interpolated by
bicubic Hermite patches from values and derivatives at the nodes, so its derivatives
are those of the interpolant, as Rodas4 and the variational equations need. Past the
last node in ``w`` the table continues along its tangent. The force is not affine in
the velocity; :mod:`oilwhirl.systems.rigid` solves the acceleration under a PD law by
Newton.

A bearing with axial grooves (at ambient pressure: with a feed pressure the problem is
not homogeneous) is the same problem with the grooves' nodes held at ``P = 0``, fixed in
the bearing while the line of centres turns: its ``G(eps, phi, psi)`` depends on the
angle ``phi`` of ``n`` from the y axis too, periodically with the grooves' spacing, and
is interpolated by tricubic Hermite patches; the derivative along ``phi`` enters the
stiffness across the line of centres.

The grooved film's solution turns with its grooves (the solver's grid starts at the
first groove), so ``G(eps, phi, psi)`` of grooves whose first centre is at ``phi0`` is
that of the same grooves from ``phi = 0`` at ``phi - phi0``: one table serves every
angle of the same grooves, read at ``phi - phi0``.

Layout of the film block (float64): ``[index, nw, npsi, w_max, nphi, phi_period, phi0,
f]``. A plain bearing has ``nphi = 0`` and ``f`` the four arrays ``f, f_w, f_psi, f_wpsi``
of the two components (n, t), each ``nw x npsi``; a grooved one has ``nphi`` nodes over
``phi_period`` (from ``phi = phi0``) and the eight arrays of the derivatives in w, phi and
psi (array ``d`` holds the derivative ``d & 1`` in w, ``d & 2`` in phi, ``d & 4`` in psi)
of both components, each ``nw x nphi x npsi``. Every function takes the array holding
the block and the block's offset ``at`` in it. :mod:`oilwhirl.films.reynolds_table`
builds it.
"""

from __future__ import annotations

import math

from oilwhirl.kernels import kernel

__all__ = ["HEADER", "REYNOLDS_INDEX", "grooved", "reynolds_force", "static_coefficients"]

HEADER = 7
REYNOLDS_INDEX = 3
"""The compiled index of the finite film under the Reynolds condition (after the
indices of :data:`oilwhirl.films.FILM_MODELS`)."""
_TWO_PI = 2.0 * math.pi
_R_FLOOR = 1e-300


@kernel(inline=True)
def _basis(s):
    s2 = s * s
    s3 = s2 * s
    return (2.0 * s3 - 3.0 * s2 + 1.0, -2.0 * s3 + 3.0 * s2, s3 - 2.0 * s2 + s, s3 - s2,
            6.0 * s2 - 6.0 * s, -6.0 * s2 + 6.0 * s, 3.0 * s2 - 4.0 * s + 1.0, 3.0 * s2 - 2.0 * s)


@kernel(inline=True)
def _weights(s, h):
    """A cubic Hermite cell's weights at ``s`` in [0, 1] (cell width ``h``): of the two
    corners' values and derivatives ``(v0, d0, v1, d1)`` for the value and, divided by
    ``h``, for the derivative."""
    b = _basis(s)
    return (b[0], b[2] * h, b[1], b[3] * h), (b[4] / h, b[6], b[5] / h, b[7])


@kernel
def _patch(film, at, w, psi):
    """``(g, dg/dw, dg/dpsi)`` of both components (n, then t) of a plain bearing's
    ``v^3 G``: the bicubic Hermite patch of its cell."""
    nw, npsi, w_max = int(film[at + 1]), int(film[at + 2]), film[at + 3]
    hw = w_max / (nw - 1)
    hp = _TWO_PI / npsi
    x = w / hw
    beyond = x > nw - 1
    i = nw - 2 if beyond else min(int(x), nw - 2)
    s = 1.0 if beyond else x - i
    y = (psi + math.pi) / hp
    j = math.floor(y)
    t = y - j
    j = j % npsi
    size = nw * npsi
    stride = 2 * size  # from f to f_w, f_psi, f_wpsi
    vw, dw = _weights(s, hw)
    vp, dp = _weights(t, hp)
    jc = (j, (j + 1) % npsi)
    base = at + HEADER
    gn = gn_w = gn_p = gt = gt_w = gt_p = 0.0
    for a in range(2):
        for uw in range(2):  # the corner's value (0) or w-derivative (1)
            ew = 2 * a + uw
            n0 = n1 = t0 = t1 = 0.0
            for b in range(2):
                node = base + (i + a) * npsi + jc[b]
                for up in range(2):
                    ep = 2 * b + up
                    at_d = node + (uw + 2 * up) * stride
                    fn = film[at_d]
                    ft = film[at_d + size]
                    n0 += vp[ep] * fn
                    n1 += dp[ep] * fn
                    t0 += vp[ep] * ft
                    t1 += dp[ep] * ft
            gn += vw[ew] * n0
            gn_w += dw[ew] * n0
            gn_p += vw[ew] * n1
            gt += vw[ew] * t0
            gt_w += dw[ew] * t0
            gt_p += vw[ew] * t1
    if beyond:
        gn += gn_w * (w - w_max)
        gt += gt_w * (w - w_max)
    return gn, gn_w, gn_p, gt, gt_w, gt_p


@kernel
def _patch3(film, at, w, phi, psi):
    """``(g, dg/dw, dg/dphi, dg/dpsi)`` of both components (n, then t) of a grooved
    bearing's ``v^3 G``: the tricubic Hermite patch of its cell, contracted one
    direction at a time (psi, phi, then w: 190 products a component instead of the
    1 000 of summing the 64 terms of the tensor product one by one)."""
    nw, npsi, w_max = int(film[at + 1]), int(film[at + 2]), film[at + 3]
    nphi, period = int(film[at + 4]), film[at + 5]
    hw = w_max / (nw - 1)
    hf = period / nphi
    hp = _TWO_PI / npsi
    x = w / hw
    beyond = x > nw - 1
    i = nw - 2 if beyond else min(int(x), nw - 2)
    s = 1.0 if beyond else x - i
    yf = phi / hf
    j = math.floor(yf)
    tf = yf - j
    j = j % nphi
    yp = (psi + math.pi) / hp
    k = math.floor(yp)
    tp = yp - k
    k = k % npsi
    size = nw * nphi * npsi
    stride = 2 * size  # from one derivative's array to the next
    vw, dw = _weights(s, hw)
    vf, df = _weights(tf, hf)
    vp, dp = _weights(tp, hp)
    kc = (k, (k + 1) % npsi)
    jc = (j, (j + 1) % nphi)
    base = at + HEADER
    gn = gn_w = gn_f = gn_p = 0.0
    gt = gt_w = gt_f = gt_p = 0.0
    for a in range(2):
        for uw in range(2):  # the corner's value (0) or w-derivative (1)
            ew = 2 * a + uw
            n_v = n_f = n_p = t_v = t_f = t_p = 0.0
            for b in range(2):
                for uf in range(2):
                    ef = 2 * b + uf
                    n0 = n1 = t0 = t1 = 0.0
                    for c in range(2):
                        node = base + ((i + a) * nphi + jc[b]) * npsi + kc[c]
                        for up in range(2):
                            ep = 2 * c + up
                            at_d = node + (uw + 2 * uf + 4 * up) * stride
                            fn = film[at_d]
                            ft = film[at_d + size]
                            n0 += vp[ep] * fn
                            n1 += dp[ep] * fn
                            t0 += vp[ep] * ft
                            t1 += dp[ep] * ft
                    n_v += vf[ef] * n0
                    n_f += df[ef] * n0
                    n_p += vf[ef] * n1
                    t_v += vf[ef] * t0
                    t_f += df[ef] * t0
                    t_p += vf[ef] * t1
            gn += vw[ew] * n_v
            gn_w += dw[ew] * n_v
            gn_f += vw[ew] * n_f
            gn_p += vw[ew] * n_p
            gt += vw[ew] * t_v
            gt_w += dw[ew] * t_v
            gt_f += vw[ew] * t_f
            gt_p += vw[ew] * t_p
    if beyond:
        gn += gn_w * (w - w_max)
        gt += gt_w * (w - w_max)
    return gn, gn_w, gn_f, gn_p, gt, gt_w, gt_f, gt_p


@kernel(inline=True)
def _g(film, at, eps, phi, psi):
    """``G`` (n, t) at ``(eps, phi, psi)`` and its derivatives in eps, psi and phi (zero
    for a plain bearing, whose film turns with the line of centres)."""
    root = math.sqrt(max(1.0 - eps, 1e-300))
    w = 1.0 - root
    v3 = (1.0 - eps * eps) * math.sqrt(max(1.0 - eps * eps, 1e-300))
    nphi = int(film[at + 4])
    if nphi == 0:
        gn, gnw, gnp, gt, gtw, gtp = _patch(film, at, w, psi)
        gnf, gtf = 0.0, 0.0
    else:
        phi -= film[at + 6]  # from the first groove
        gn, gnw, gnf, gnp, gt, gtw, gtf, gtp = _patch3(film, at, w, phi, psi)
    inv3 = 1.0 / v3
    dw = 0.5 / root  # dw/deps
    dlog = 3.0 * eps / (1.0 - eps * eps)  # -d ln(v^3)/deps
    # G = g / v^3: dG/deps = (g_w dw + 3 eps g / v^2) / v^3
    return (gn * inv3, gt * inv3, (gnw * dw + gn * dlog) * inv3,
            (gtw * dw + gt * dlog) * inv3, gnp * inv3, gtp * inv3, gnf * inv3, gtf * inv3)


@kernel
def reynolds_force(film, at, eps, un, ut, omega, phi):
    """The force on the shell over ``K`` in the frame (n, t), and its derivatives with
    respect to eps, u_n, u_t (clearances per second), omega and the angle ``phi`` of n
    from the y axis (zero but for a grooved bearing): a tuple of twelve,
    ``(fn, ft, fn_eps, ft_eps, fn_un, ft_un, fn_ut, ft_ut, fn_w, ft_w, fn_phi, ft_phi)``.

    An ordinary call, not inlined: every kernel that reaches the rotor's acceleration
    would otherwise compile its own copy of the table's patches."""
    x = omega * eps - 2.0 * ut  # -A
    y = 2.0 * un  # B
    r = math.sqrt(x * x + y * y)
    psi = math.atan2(y, x)
    gn, gt, gn_e, gt_e, gn_p, gt_p, gn_f, gt_f = _g(film, at, eps, phi, psi)
    rr = max(r, _R_FLOOR)
    # r and psi against (x, y): dr = (x dx + y dy)/r, dpsi = (x dy - y dx)/r^2
    r_x, r_y = x / rr, y / rr
    p_x, p_y = -y / (rr * rr), x / (rr * rr)
    fn, ft = r * gn, r * gt

    def along(dx, dy):
        dr = r_x * dx + r_y * dy
        dp = p_x * dx + p_y * dy
        return gn * dr + r * gn_p * dp, gt * dr + r * gt_p * dp

    fn_eps, ft_eps = along(omega, 0.0)
    fn_eps += r * gn_e
    ft_eps += r * gt_e
    fn_un, ft_un = along(0.0, 2.0)
    fn_ut, ft_ut = along(-2.0, 0.0)
    fn_w, ft_w = along(eps, 0.0)
    return (fn, ft, fn_eps, ft_eps, fn_un, ft_un, fn_ut, ft_ut, fn_w, ft_w, r * gn_f,
            r * gt_f)


@kernel(inline=True)
def grooved(film, at):
    """Whether the block is a grooved bearing's (its force depends on phi)."""
    return film[at + 4] != 0.0


@kernel
def static_coefficients(film, at, eps):
    """``(alpha, beta)`` of the film at rest, ``F = K omega (alpha n + beta t)``: what
    the equilibrium's closed-form start needs. An ordinary call, not inlined (see
    :func:`reynolds_force`)."""
    nphi = int(film[at + 4])
    if nphi == 0:
        gn, gt = _g(film, at, eps, 0.0, 0.0)[:2]
        return eps * gn, eps * gt
    # a grooved bearing's, averaged over the directions of the line of centres: the
    # start of a Newton that finds the direction
    sn, st = 0.0, 0.0
    for j in range(nphi):
        gn, gt = _g(film, at, eps, film[at + 6] + j * film[at + 5] / nphi, 0.0)[:2]
        sn += gn
        st += gt
    return eps * sn / nphi, eps * st / nphi
