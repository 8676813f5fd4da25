"""Benchmarks of the transient integrators (issue 3). Run: python benchmarks/bench_transient.py

Case: the paper's rotor, 733 rad/s, PD kp = 5, kd = 1 s until 10 s, then off, to 40 s.

1. First-call cost: a fresh process with an empty numba cache (compiles) and a second
   process on the same cache (loads), each timing import + a tiny run.
2. The whole 40 s case: median wall time of repeated runs, with steps and evaluations.
3. Tolerance study: the late-orbit (35-40 s) maximum eccentricity ratio and 1 - eps
   against a 1e-10 reference; the loosest tolerance that keeps 4 significant digits when
   halved is reported.
4. Against scipy.integrate.solve_ivp(method="RK45") with a plain Python right-hand side
   at the same tolerance over the first 11 s, side by side in this run (the baseline is
   slow: it takes minutes). ``--quick`` skips it.
"""

from __future__ import annotations

import math
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

from oilwhirl import Controller, paper_case
from oilwhirl.transient import simulate

CASE = paper_case()
W = 733.0
PD = Controller.pd(5.0, 1.0)
C = CASE.bearing.radial_clearance


def run(t_end: float = 40.0, tol: float = 1e-7, method: str = "auto", **kw):  # type: ignore[no-untyped-def]
    return simulate(CASE, W, t_end=t_end, control=PD, switch_off_at=10.0, method=method,
                    rtol=tol, atol=tol, **kw)


def first_call_times() -> tuple[float, float]:
    code = ("import time; t = time.perf_counter(); "
            "from oilwhirl import paper_case, Controller; from oilwhirl.transient import simulate; "
            "simulate(paper_case(), 733.0, t_end=0.05, control=Controller.pd(5, 1), "
            "switch_off_at=0.02); print(time.perf_counter() - t)")
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        cold = float(subprocess.check_output([sys.executable, "-c", code], env=env))
        warm = float(subprocess.check_output([sys.executable, "-c", code], env=env))
    return cold, warm


def late_max_eps(sim) -> float:  # type: ignore[no-untyped-def]
    return float(sim.eccentricity_ratio[sim.t >= 35.0].max())


def python_rhs():  # type: ignore[no-untyped-def]
    """Eq. (2) with eqs. (7)-(12) in plain Python floats, the PD law until 10 s."""
    b, r = CASE.bearing, CASE.rotor
    m, c, g = r.mass, b.radial_clearance, CASE.gravity
    k0 = b.film_coefficient
    me = m * r.unbalance_eccentricity * W * W

    def film(dy, dz, uy, uz):  # force on the journal, eqs. (7)-(9) with the sign flipped
        e = math.hypot(dy, dz)
        eps, gam = e / c, math.atan2(dz, dy)
        ed = (dy * uy + dz * uz) / (e * c)
        gd = (dy * uz - dz * uy) / (e * e)
        s = 1 - eps * eps
        fr = k0 * ((W - 2 * gd) * eps**2 / s**2 + math.pi * (1 + 2 * eps**2) * ed / (2 * s**2.5))
        ft = -k0 * ((W - 2 * gd) * math.pi * eps / (4 * s**1.5) + 2 * eps * ed / s**2)
        cg, sg = math.cos(gam), math.sin(gam)
        return -(fr * cg - ft * sg), -(fr * sg + ft * cg)

    def rhs(t, y):  # type: ignore[no-untyped-def]
        kp, kd = (5.0, 1.0) if t < 10.0 else (0.0, 0.0)
        dy, dz = (1 + kp) * y[0] + kd * y[2], (1 + kp) * y[1] + kd * y[3]
        uy, uz = (1 + kp) * y[2], (1 + kp) * y[3]
        f0 = film(dy, dz, uy, uz)
        ey, ez = me * math.cos(W * t), me * math.sin(W * t) - m * g
        if kd == 0.0:
            return np.array([y[2], y[3], (2 * f0[0] + ey) / m, (2 * f0[1] + ez) / m])
        fy = film(dy, dz, uy + 1.0, uz)
        fz = film(dy, dz, uy, uz + 1.0)
        mat = np.array([[m - 2 * kd * (fy[0] - f0[0]), -2 * kd * (fz[0] - f0[0])],
                        [-2 * kd * (fy[1] - f0[1]), m - 2 * kd * (fz[1] - f0[1])]])
        a = np.linalg.solve(mat, [2 * f0[0] + ey, 2 * f0[1] + ez])
        return np.array([y[2], y[3], a[0], a[1]])

    return rhs


def main() -> None:
    quick = "--quick" in sys.argv
    cold, warm = first_call_times()
    print(f"1. first call in a new process: {cold:.2f} s with an empty numba cache "
          f"(compiles), {warm:.2f} s with the cache from the first (loads)")

    simulate(CASE, W, t_end=0.5, control=PD, switch_off_at=0.2)  # load the compiled kernels
    walls = []
    for _ in range(5):
        t = time.perf_counter()
        sim = run()
        walls.append(time.perf_counter() - t)
    tot = sim.totals()
    print(f"2. 40 s case, rtol = atol = 1e-7, method auto: median {statistics.median(walls):.3f}"
          f" s wall (integration {sim.wall_time_s:.3f} s) over {len(walls)} runs; "
          f"{tot['steps']} steps, {tot['rejected_steps']} rejected, {tot['rhs_evaluations']} "
          f"rhs, {tot['jacobian_evaluations']} Jacobian evaluations")
    for ph in sim.phases:
        print(f"   phase {ph.control.label:<18} {ph.method:>6}: {ph.accepted_steps:>8} steps, "
              f"{ph.rejected_steps:>6} rejected, {ph.wall_time_s:.3f} s")

    ref = late_max_eps(run(tol=1e-10))
    print(f"3. late-orbit (35-40 s) max e/c; reference rtol 1e-10: {ref:.7f} "
          f"(1 - e/c = {1 - ref:.5e})")
    print("   tol      max e/c    1 - e/c      |change| vs ref   wall [s]  steps")
    rows = {}
    for tol in (1e-5, 3e-6, 1e-6, 5e-7, 2.5e-7, 1e-7, 5e-8):
        t = time.perf_counter()
        s = run(tol=tol)
        wall = time.perf_counter() - t
        e = late_max_eps(s)
        rows[tol] = e
        print(f"   {tol:7.1e}  {e:.7f}  {1 - e:.5e}  {abs(e - ref):.2e}          {wall:6.3f}"
              f"  {s.totals()['steps']}")
    ok = [t for t in rows if t / 2 in rows and abs(rows[t] - ref) < 5e-5
          and f"{rows[t]:.4f}" == f"{rows[t / 2]:.4f}" == f"{ref:.4f}"]
    if ok:
        print(f"   loosest tolerance with 4 significant digits of max e/c, confirmed by "
              f"halving: {max(ok):.1e}")

    if quick:
        return
    from scipy.integrate import solve_ivp

    tol = 1e-7
    atol = np.array([tol * C, tol * C, tol * C * W, tol * C * W])
    t = time.perf_counter()
    ours = run(t_end=11.0, tol=tol, method="dp5")
    t_ours = time.perf_counter() - t
    ours_times = []
    for _ in range(3):
        t = time.perf_counter()
        run(t_end=11.0, tol=tol, method="dp5")
        ours_times.append(time.perf_counter() - t)
    t_ours = statistics.median(ours_times)
    y0 = np.r_[ours.journal_position[0], 0.0, 0.0]
    t = time.perf_counter()
    ref_ivp = solve_ivp(python_rhs(), (0.0, 11.0), y0, method="RK45", rtol=tol, atol=atol)
    t_ivp = time.perf_counter() - t
    print(f"4. first 11 s (switch-off at 10 s), rtol = {tol:g}: oilwhirl dp5 median "
          f"{t_ours:.3f} s ({ours.totals()['steps']} steps); scipy RK45 + Python rhs "
          f"{t_ivp:.1f} s ({ref_ivp.t.size - 1} steps, {ref_ivp.nfev} rhs); "
          f"ratio {t_ivp / t_ours:.0f}x")
    end = ours.journal_position[-1]
    print(f"   end states agree to {np.abs(end - ref_ivp.y[:2, -1]).max() / C:.1e} c")


if __name__ == "__main__":
    main()
