"""Benchmarks of the transient integrators (issue 3). Run: python benchmarks/bench_transient.py

Case: the paper's rotor, 733 rad/s, PD kp = 5, kd = 1 s until 10 s, then off, to 40 s.

1. First-call cost: a fresh process with an empty numba cache (compiles) and a second
   process on the same cache (loads), each timing import + a tiny run.
2. The whole 40 s case: median wall time of repeated runs, with steps and evaluations.
3. Tolerance study: the late-orbit (35-40 s) maximum eccentricity ratio and 1 - eps
   against a 1e-10 reference; the loosest tolerance that keeps 4 significant digits when
   halved is reported.
4. Against scipy.integrate.solve_ivp(method="RK45") with a plain numpy right-hand side
   at the same tolerance over the first 11 s, side by side in this run (the baseline is
   slow: it takes minutes). ``--quick`` skips it.
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np
from scipy.integrate import solve_ivp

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


def numpy_rhs():  # type: ignore[no-untyped-def]
    """Eq. (2) with eqs. (7)-(12) as a user would first write it with numpy: the baseline.

    The PD law acts until 10 s; the acceleration under it comes from the film force being
    affine in the relative velocity (PHYSICS.md).
    """
    b, r = CASE.bearing, CASE.rotor
    m, c, g = r.mass, b.radial_clearance, CASE.gravity
    k0 = b.film_coefficient
    me = m * r.unbalance_eccentricity * W * W

    def film_on_journal(d, u):  # type: ignore[no-untyped-def]
        e = np.linalg.norm(d)
        eps = e / c
        gam = np.arctan2(d[1], d[0])
        eps_dot = np.dot(d, u) / (e * c)
        gam_dot = (d[0] * u[1] - d[1] * u[0]) / e**2
        s = 1.0 - eps**2
        fr = k0 * ((W - 2 * gam_dot) * eps**2 / s**2
                   + np.pi * (1 + 2 * eps**2) * eps_dot / (2 * s**2.5))
        ft = -k0 * ((W - 2 * gam_dot) * np.pi * eps / (4 * s**1.5) + 2 * eps * eps_dot / s**2)
        rot = np.array([[np.cos(gam), -np.sin(gam)], [np.sin(gam), np.cos(gam)]])
        return -(rot @ np.array([fr, ft]))

    def rhs(t, y):  # type: ignore[no-untyped-def]
        kp, kd = (5.0, 1.0) if t < 10.0 else (0.0, 0.0)
        q, v = y[:2], y[2:]
        d = (1 + kp) * q + kd * v
        u = (1 + kp) * v
        f_ext = np.array([me * np.cos(W * t), me * np.sin(W * t) - m * g])
        f0 = film_on_journal(d, u)
        if kd == 0.0:
            a = (2 * f0 + f_ext) / m
        else:
            dfdu = np.column_stack([film_on_journal(d, u + e) - f0 for e in np.eye(2)])
            a = np.linalg.solve(m * np.eye(2) - 2 * kd * dfdu, 2 * f0 + f_ext)
        return np.concatenate([v, a])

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

    print("   per-phase choice of method, 0-12 s (switch-off at 10 s), rtol 1e-7:")
    for method in ("dp5", "rodas4"):
        s12 = run(t_end=12.0, tol=1e-7, method=method)
        for ph in s12.phases:
            print(f"     {method:>6} {ph.control.label:<18} {ph.t_start:4.0f}-{ph.t_end:<4.0f} s: "
                  f"{ph.accepted_steps:>8} steps, {ph.wall_time_s:.3f} s")
    print("     -> auto = dp5 while a controller acts, rodas4 on fixed shells")
    if quick:
        return
    tol = 1e-7
    atol = np.array([tol * C, tol * C, tol * C * W, tol * C * W])
    timings = {}
    for method in ("auto", "dp5"):
        ts = []
        for _ in range(3):
            t = time.perf_counter()
            ours = run(t_end=11.0, tol=tol, method=method)
            ts.append(time.perf_counter() - t)
        timings[method] = (statistics.median(ts), ours)
    y0 = np.r_[timings["auto"][1].journal_position[0], 0.0, 0.0]
    with np.errstate(all="ignore"):  # trial stages past the shell give NaN: RK45 rejects them
        t = time.perf_counter()
        ref_ivp = solve_ivp(numpy_rhs(), (0.0, 11.0), y0, method="RK45", rtol=tol, atol=atol)
        t_ivp = time.perf_counter() - t
    print(f"4. first 11 s (switch-off at 10 s), rtol = {tol:g}: scipy RK45 + numpy rhs "
          f"{t_ivp:.1f} s ({ref_ivp.t.size - 1} steps, {ref_ivp.nfev} rhs, {ref_ivp.message})")
    for method, (wall, ours) in timings.items():
        end = ours.journal_position[-1]
        print(f"   oilwhirl {method:>4}: median {wall:.3f} s ({ours.totals()['steps']} steps): "
              f"{t_ivp / wall:.0f}x faster; end state differs by "
              f"{np.abs(end - ref_ivp.y[:2, -1]).max() / C:.1e} c")


if __name__ == "__main__":
    main()
