"""Benchmark of the finite-length film (issue 19's speed goals), with ratios measured in
this run. Run: python benchmarks/bench_bearing.py

- one static Reynolds solve (Swift-Stieber, plain bearing, L/D = 1/2, e/c = 0.6) on a
  100 x 20 grid: oilwhirl's primal-dual active set on its banded LU against the same
  active-set iteration written with scipy.sparse (spsolve on the same finite volumes),
  the first thing one writes with scipy; goal < 1 ms;
- one finite pi-film table (one L/D): by axial modes (what oilwhirl does) against the
  two-dimensional solver on the grids that reach the same accuracy; goal < 10 s;
- the paper's 40 s transient at 733 rad/s (PD off at 10 s) and one Floquet shooting at
  733 rad/s with the finite film against the short film; goals < 2x and < 20 ms;
- one evaluation of the film force and its Jacobian inside compiled code (finite
  against short); goal < 200 ns;
- a grooved bearing (two 20-degree grooves at the horizontal split) against the plain
  one under the Reynolds condition: the table's build, a Floquet shooting at 733 rad/s
  and a 2 s transient at 1300 rad/s;
- the same grooves solved at every evaluation (``forces = "direct"``, what a feed
  pressure needs) against their table: one evaluation, the linear threshold over 17
  speeds, a 0.01 s transient at 1300 rad/s and one period of the variational equations
  at 733 rad/s (dp5 at rtol 1e-7 and 1e-9: the active set's node-by-node moves are
  kinks in the force, which cost a tight tolerance rejected steps).

Medians of repeated runs: this machine is shared and noisy. ``--direct`` runs the last
rows alone.
"""

from __future__ import annotations

import math
import statistics
import time

import numpy as np
import scipy.sparse as sp
from numba import njit
from scipy.sparse.linalg import spsolve

from oilwhirl import Controller, floquet, paper_case, simulate
from oilwhirl.films import finite_table
from oilwhirl.films.finite import FilmGrid
from oilwhirl.films.force import film_block, shell_force_jacobian_entries, shell_force_split
from oilwhirl.films.reynolds import solve_film


def median_time(f, repeat: int) -> float:  # type: ignore[no-untyped-def]
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def scipy_active_set(ld: float, eps: float, n: int, m: int) -> np.ndarray:
    """The same finite volumes and active-set iteration with scipy.sparse's spsolve."""
    theta = math.pi + 2 * math.pi * np.arange(n + 1) / n
    dth, dz = theta[1] - theta[0], 1.0 / m
    lam = 1.0 / ld ** 2

    def h(t: np.ndarray) -> np.ndarray:
        return 1.0 - eps * np.cos(t)

    aw, ae = h(theta - dth / 2) ** 3 / dth ** 2, h(theta + dth / 2) ** 3 / dth ** 2
    az = lam * h(theta) ** 3 / dz ** 2
    b = -(h(theta + dth / 2) - h(theta - dth / 2)) / dth
    interior = np.arange(1, n)
    index = {(i, j): k for k, (i, j) in enumerate((i, j) for i in interior for j in range(m))}
    size = len(index)
    rows, cols, vals = [], [], []
    for (i, j), k in index.items():
        rows.append(k)
        cols.append(k)
        vals.append(aw[i] + ae[i] + 2 * az[i])
        for (ii, jj), coef in (((i - 1, j), aw[i]), ((i + 1, j), ae[i]),
                               ((i, j + 1), az[i] * (2 if j == 0 else 1)),
                               ((i, j - 1), az[i])):
            if (ii, jj) in index:
                rows.append(k)
                cols.append(index[(ii, jj)])
                vals.append(-coef)
    matrix = sp.csr_matrix((vals, (rows, cols)), shape=(size, size))
    rhs = np.array([b[i] for (i, _j) in index])
    active = np.zeros(size, dtype=bool)
    identity = sp.identity(size, format="csr")
    for _ in range(200):
        keep = sp.diags((~active).astype(float))
        system = keep @ matrix + sp.diags(active.astype(float)) @ identity
        p = spsolve(system.tocsc(), np.where(active, 0.0, rhs))
        w = matrix @ p - rhs
        new = np.where(active, w > 0.0, p < 0.0)
        if np.array_equal(new, active):
            return p
        active = new
    raise RuntimeError("no convergence")


@njit(cache=False)
def _force_loop(film, n):  # type: ignore[no-untyped-def]
    acc = 0.0
    for k in range(n):
        dy = 0.3 + 1e-9 * k
        fy, fz, k00, _k01, _k10, _k11, b00, _b01, _b10, _b11 = shell_force_jacobian_entries(
            dy * 1e-5, -0.4e-5, 1e-4, -2e-4, 733.0, 1.0, 1e-5, film, 0)
        ay, az, byy, byz, bzz = shell_force_split(dy * 1e-5, -0.4e-5, 1.0, 1.0, 1e-5, film, 0)
        acc += fy + fz + k00 + b00 + ay + az + byy + byz + bzz
    return acc


def main() -> None:
    print("oilwhirl finite-length film, medians; ratio = baseline / oilwhirl\n")
    solve_film(0.5, (0.6, 0.0), (0.0, 0.0), 1.0, grid=FilmGrid(100, 20))
    ours = median_time(lambda: solve_film(0.5, (0.6, 0.0), (0.0, 0.0), 1.0,
                                          grid=FilmGrid(100, 20)), 200)
    base = median_time(lambda: scipy_active_set(0.5, 0.6, 100, 10), 5)
    print(f"static Reynolds solve, 100x20        {ours * 1e3:8.3f} ms   scipy.sparse "
          f"active set {base * 1e3:8.1f} ms   ratio {base / ours:6.0f}x   goal < 1 ms")

    t = time.perf_counter()
    finite_table._series(0.5)  # the table with its series in (D/L)^2, as built
    table = time.perf_counter() - t
    t = time.perf_counter()
    grids = (FilmGrid(480, 40), FilmGrid(960, 80))
    for e in np.sqrt(1 - np.linspace(0.1, 1.0, 6) ** 2):  # 6 of the 59 nodes
        for g in grids:
            finite_table.direct_coefficients(0.5, max(float(e), 1e-4), g)
    direct = (time.perf_counter() - t) * (finite_table.NODES - 1) / 6
    print(f"finite pi-film table, one L/D        {table:8.2f} s    2-D solver on "
          f"480x40+960x80 {direct:6.1f} s   ratio {direct / table:6.0f}x   goal < 10 s")

    short, finite = paper_case(), paper_case().replace_path("bearing.model", "finite")
    pd = Controller.pd(5.0, 1.0)
    for case in (short, finite):
        simulate(case, 733.0, t_end=0.5, control=pd, switch_off_at=0.2)
        floquet(case, 733.0)
    runs = {name: median_time(lambda c=case: simulate(c, 733.0, t_end=40.0, control=pd,
                                                      switch_off_at=10.0, output="steps"), 3)
            for name, case in (("short", short), ("finite", finite))}
    print(f"40 s transient, finite film          {runs['finite']:8.3f} s    short film "
          f"{runs['short']:8.3f} s    ratio {runs['finite'] / runs['short']:6.2f}    "
          "goal < 2")
    shoot = {name: median_time(lambda c=case: floquet(c, 733.0), 7)
             for name, case in (("short", short), ("finite", finite))}
    print(f"Floquet shooting at 733 rad/s        {shoot['finite'] * 1e3:8.2f} ms   short "
          f"film {shoot['short'] * 1e3:8.2f} ms   ratio "
          f"{shoot['finite'] / shoot['short']:6.2f}    goal < 20 ms")

    n = 1_000_000
    per = {}
    for name, case in (("short", short), ("finite", finite)):
        block = film_block(case.bearing)
        _force_loop(block, 10)
        per[name] = median_time(lambda b=block: _force_loop(b, n), 5) / n
    print(f"film force + Jacobian, compiled      {per['finite'] * 1e9:8.0f} ns   short "
          f"film {per['short'] * 1e9:8.0f} ns   ratio {per['finite'] / per['short']:6.2f}"
          "    goal < 200 ns")

    grooved_rows()
    direct_rows()


def direct_rows() -> None:
    """The grooved film solved at every evaluation against its table (module doc)."""
    from oilwhirl import integrate_variational, stability_vs_speed  # noqa: PLC0415
    from oilwhirl.analyses.linear import unbalance_response_state  # noqa: PLC0415
    from oilwhirl.films.direct import direct_entries  # noqa: PLC0415
    from oilwhirl.films.force import film_scale, reynolds_entries  # noqa: PLC0415

    table = paper_case().replace_path("bearing.model", "finite").replace_path(
        "bearing.cavitation", "reynolds").replace_path("bearing.grooves", 2)
    direct = table.replace_path("bearing.forces", "direct")
    k0, c, block = film_scale(direct.bearing)
    block = block.copy()
    _k, _c, tab = film_scale(table.bearing)
    rng = np.random.default_rng(1)
    points = [(*(0.5 * c * rng.uniform(-1, 1, 2)), *(0.01 * rng.uniform(-1, 1, 2)))
              for _ in range(40)]
    per = {}
    for name, entries, film in (("direct", direct_entries, block),
                                ("table", reynolds_entries, tab)):
        entries(*points[0], 733.0, k0, c, film, 0)
        per[name] = median_time(lambda e=entries, f=film: [e(*x, 733.0, k0, c, f, 0)
                                                           for x in points], 5) / 40
    print(f"\ngrooved film, one evaluation        direct {per['direct'] * 1e3:8.3f} ms   table "
          f"{per['table'] * 1e6:8.2f} us   ratio {per['direct'] / per['table']:8.0f}"
          "    (from Python)")
    speeds = np.linspace(400.0, 2000.0, 17)
    for case in (table, direct):
        stability_vs_speed(case, speeds)
        simulate(case, 1300.0, t_end=1e-3)
    thr = {name: median_time(lambda c=case: stability_vs_speed(c, speeds), 3)
           for name, case in (("table", table), ("direct", direct))}
    print(f"threshold over 17 speeds            direct {thr['direct']:8.3f} s    table "
          f"{thr['table']:8.3f} s    ratio {thr['direct'] / thr['table']:8.1f}")
    run = {name: median_time(lambda c=case: simulate(c, 1300.0, t_end=0.01), 3)
           for name, case in (("table", table), ("direct", direct))}
    print(f"0.01 s transient at 1300            direct {run['direct']:8.3f} s    table "
          f"{run['table']:8.3f} s    ratio {run['direct'] / run['table']:8.0f}")
    x0 = unbalance_response_state(table, 733.0)
    for case in (table, direct):  # compiled before the clock starts
        integrate_variational(case, 733.0, x0, 1e-5)
    for rtol in (1e-7, 1e-9):
        row = {}
        for name, case in (("table", table), ("direct", direct)):
            t = time.perf_counter()
            v = integrate_variational(case, 733.0, x0, 2 * math.pi / 733.0, rtol=rtol,
                                      atol=rtol)
            row[name] = (time.perf_counter() - t, v.steps, v.rejected_steps)
        d, tb = row["direct"], row["table"]
        print(f"one period, variational, rtol {rtol:.0e} direct {d[0]:8.3f} s ({d[1]} steps, "
              f"{d[2]} rejected)   table {tb[0]:8.4f} s ({tb[1]}, {tb[2]})")


def grooved_rows() -> None:
    """Two 20-degree grooves at the horizontal split against the plain bearing, both
    under the Reynolds condition: the table's build, a Floquet shooting, a transient."""
    from oilwhirl.films import reynolds_table  # noqa: PLC0415

    plain = paper_case().replace_path("bearing.model", "finite").replace_path(
        "bearing.cavitation", "reynolds")
    grooved = plain.replace_path("bearing.grooves", 2)
    b = grooved.bearing
    t = time.perf_counter()
    reynolds_table._grooved_series(b.slenderness, b.groove_list)
    build = time.perf_counter() - t
    t = time.perf_counter()
    reynolds_table._series(b.slenderness)
    build_plain = time.perf_counter() - t
    print(f"grooved Reynolds table, one geometry {build:8.2f} s    plain bearing's "
          f"{build_plain:8.2f} s    ratio {build / build_plain:6.1f}")
    for case in (plain, grooved):
        floquet(case, 733.0)
        simulate(case, 1300.0, t_end=0.1)
    shoot = {name: median_time(lambda c=case: floquet(c, 733.0), 7)
             for name, case in (("plain", plain), ("grooved", grooved))}
    print(f"Floquet shooting at 733, grooved     {shoot['grooved'] * 1e3:8.2f} ms   plain "
          f"{shoot['plain'] * 1e3:8.2f} ms   ratio {shoot['grooved'] / shoot['plain']:6.2f}")
    runs = {name: median_time(lambda c=case: simulate(c, 1300.0, t_end=2.0), 5)
            for name, case in (("plain", plain), ("grooved", grooved))}
    print(f"2 s transient at 1300, grooved       {runs['grooved']:8.3f} s    plain "
          f"{runs['plain']:8.3f} s    ratio {runs['grooved'] / runs['plain']:6.2f}")


if __name__ == "__main__":
    import sys

    direct_rows() if sys.argv[1:] == ["--direct"] else main()
