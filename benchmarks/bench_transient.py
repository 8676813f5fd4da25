"""Benchmarks of the transient integrators. Run: python benchmarks/bench_transient.py

Paper case: the paper's rotor at 733 rad/s, PD kp = 5, kd = 1 s until 10 s, then fixed
shells, to 40 s.

1. First-call cost: a fresh process with an empty numba cache (compiles) and a second
   process on the same cache (loads), each timing import + a tiny run.
2. The 40 s paper case at the default tolerances: median integration time of 5 runs, and,
   with ``--against REV``, the same measured in the same run for the commit REV checked
   out in a temporary ``git worktree`` (a subprocess importing that tree's ``src``).
   Then (not with ``--quick``) the 40 s case's run summary at the default tolerances
   against rtol = atol = 1e-10, every number (goal: within 0.1 %).
3. Tolerance study: for speeds 100-3000 rad/s, uncontrolled, P and PD with kd from 1e-4
   to 10 s (a controlled first second, then fixed shells), every number of the run
   summary at the default tolerances against both divided by 100. Printed: the largest
   relative change per case (``--full``: every number). The goal is < 0.1 %.
4. Against what a user writes first: ``scipy.integrate.solve_ivp(method="RK45")`` with a
   numpy right-hand side at rtol 1e-6, atol 1e-12, over 0-1 s (PD to 0.5 s, then fixed
   shells), side by side in this run; both are compared with a reference (oilwhirl at
   rtol = atol = 1e-11), and oilwhirl is run again at the loosest tolerance that is as
   accurate as RK45, so that the speed ratio is quoted at equal or better accuracy.
5. The per-law choice of ``method="auto"``: dp5 against rodas4 over 1 s for P and PD
   laws at 100-3000 rad/s (steps and time), the measurement behind ``auto_method``.
   ``--quick`` skips 3, 4 and 5.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

from oilwhirl import Controller, paper_case, simulate, summarize
from oilwhirl.model.options import DEFAULT_ATOL, DEFAULT_RTOL

CASE = paper_case()
W = 733.0
PD = Controller.pd(5.0, 1.0)
C = CASE.bearing.radial_clearance
KEYS = ("max_eccentricity_ratio", "min_film_gap_ratio", "max_journal_displacement",
        "peak_to_peak_y", "peak_to_peak_z", "dominant_frequency_hz", "force_amplitude_y",
        "force_amplitude_z", "max_transmitted_force", "max_shell_displacement",
        "max_shell_velocity")

PAPER_CASE_SNIPPET = """
import statistics, sys, time
from oilwhirl import Controller, paper_case, simulate
case, pd = paper_case(), Controller.pd(5.0, 1.0)
simulate(case, 733.0, t_end=0.5, control=pd, switch_off_at=0.2)
walls = []
for _ in range(5):
    sim = simulate(case, 733.0, t_end=40.0, control=pd, switch_off_at=10.0,
                   rtol=1e-7, atol=1e-7)
    walls.append(sim.wall_time_s)
print(statistics.median(walls), sum(p.accepted_steps for p in sim.phases))
"""


def first_call_times() -> tuple[float, float]:
    code = ("import time; t = time.perf_counter(); "
            "from oilwhirl import paper_case, Controller, simulate; "
            "simulate(paper_case(), 733.0, t_end=0.05, control=Controller.pd(5, 1), "
            "switch_off_at=0.02); print(time.perf_counter() - t)")
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        cold = float(subprocess.check_output([sys.executable, "-c", code], env=env))
        warm = float(subprocess.check_output([sys.executable, "-c", code], env=env))
    return cold, warm


def paper_case_in(src: Path) -> tuple[float, int]:
    """Median integration time and steps of the 40 s case, importing oilwhirl from ``src``."""
    env = dict(os.environ, PYTHONPATH=str(src))
    with tempfile.TemporaryDirectory() as cache:
        env["NUMBA_CACHE_DIR"] = cache  # the other tree compiles its own kernels
        out = subprocess.check_output([sys.executable, "-c", PAPER_CASE_SNIPPET], env=env,
                                      cwd=src.parent, text=True)
    wall, steps = out.split()
    return float(wall), int(steps)


@contextlib.contextmanager
def worktree(rev: str) -> Iterator[Path]:
    """The ``src`` of commit ``rev``, checked out in a temporary git worktree."""
    here = Path(__file__).resolve().parents[1]
    with tempfile.TemporaryDirectory() as tmp:
        tree = Path(tmp) / "baseline"
        subprocess.run(["git", "worktree", "add", "--detach", str(tree), rev],
                       check=True, capture_output=True, cwd=here)
        try:
            yield tree / "src"
        finally:
            subprocess.run(["git", "worktree", "remove", "--force", str(tree)],
                           check=False, capture_output=True, cwd=here)


def side_by_side(rev: str | None) -> None:
    here = Path(__file__).resolve().parents[1] / "src"
    rows = [("this tree", *paper_case_in(here))]
    if rev is not None:
        with worktree(rev) as src:
            rows.append((f"{rev} (worktree)", *paper_case_in(src)))
    print("2. 40 s paper case (733 rad/s, PD off at 10 s), rtol = atol = 1e-7, median of 5")
    print("   tree                         integration [s]   steps")
    for name, wall, steps in rows:
        print(f"   {name:<28} {wall:14.3f}   {steps:>7}")
    if len(rows) == 2:
        print(f"   ratio this/baseline: {rows[0][1] / rows[1][1]:.3f}")


def paper_case_accuracy() -> float:
    """The 40 s case's run summary at the defaults against rtol = atol = 1e-10 (issue
    20: every number within 0.1 %); returns the largest relative difference."""
    runs = [simulate(CASE, W, t_end=40.0, control=PD, switch_off_at=10.0, rtol=tol, atol=tol)
            for tol in (DEFAULT_RTOL, 1e-10)]
    a, b = (summarize(s) for s in runs)
    worst, which = 0.0, ""
    for k, (wa, wb) in enumerate(zip(a.windows, b.windows, strict=True)):
        da, db = wa.as_dict(), wb.as_dict()
        for key in KEYS:
            x, y = float(da[key]), float(db[key])  # type: ignore[arg-type]
            rel = 0.0 if x == y else abs(x - y) / abs(y)
            if rel > worst:
                worst, which = rel, f"w{k} {key}"
    steps = [sum(p.accepted_steps for p in s.phases) for s in runs]
    print(f"2b. the 40 s case at the defaults ({steps[0]} steps) against rtol = atol = 1e-10 "
          f"({steps[1]} steps): largest relative difference of its summary {worst:.1e} "
          f"({which}; {'meets' if worst < 1e-3 else 'MISSES'} the 0.1 % goal)")
    return worst


def study_cases() -> list[tuple[float, Controller]]:
    laws = [Controller.none(), Controller.p(1.0), Controller.pd(5.0, 1e-4),
            Controller.pd(5.0, 1e-2), Controller.pd(5.0, 1.0), Controller.pd(0.0, 10.0)]
    return [(w, law) for w in (100.0, 733.0, 1500.0, 3000.0) for law in laws]


def tolerance_study(full: bool) -> float:
    print(f"3. tolerance study: default rtol = atol = {DEFAULT_RTOL:g} against /100; 0-2 s, "
          "law to 1 s, then fixed shells; windows 0.5-1 s (w0) and 1.5-2 s (w1)")
    print(f"   {'case':<32} {'quantity':<28} {'default':>14} {'tight':>14} {'rel. change':>11}")
    worst_all = 0.0
    for w, law in study_cases():
        switch = 1.0 if law.law != "none" else None
        runs = [simulate(CASE, w, t_end=2.0, control=law, switch_off_at=switch, rtol=r,
                         atol=a) for r, a in ((DEFAULT_RTOL, DEFAULT_ATOL),
                                              (DEFAULT_RTOL / 100, DEFAULT_ATOL / 100))]
        label = f"{w:g} rad/s, {law.label}"
        if not all(s.complete for s in runs):
            print(f"   {label:<32} stopped early: {runs[0].message}")
            continue
        windows = [(0.5, 1.0), (1.5, 2.0)]
        a, b = (summarize(s, windows) for s in runs)
        rows = []
        for k, (wa, wb) in enumerate(zip(a.windows, b.windows, strict=True)):
            da, db = wa.as_dict(), wb.as_dict()
            for key in KEYS:
                x, y = float(da[key]), float(db[key])  # type: ignore[arg-type]
                rel = 0.0 if x == y else abs(x - y) / abs(y)
                rows.append((f"w{k} {key}", x, y, rel))
        rows.sort(key=lambda r: -r[3])
        for q, x, y, rel in rows if full else rows[:1]:
            print(f"   {label:<32} {q:<28} {x:14.7g} {y:14.7g} {rel:11.1e}")
        worst_all = max(worst_all, rows[0][3])
    print(f"   largest relative change over all cases and numbers: {worst_all:.1e} "
          f"({'meets' if worst_all < 1e-3 else 'MISSES'} the 0.1 % goal)")
    return worst_all


def numpy_rhs(switch_off: float):  # type: ignore[no-untyped-def]
    """Eq. (2) with eqs. (7)-(12) as a user would first write it with numpy: the baseline.

    The PD law acts until ``switch_off``; the acceleration under it comes from the film
    force being affine in the relative velocity.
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
        kp, kd = (5.0, 1.0) if t < switch_off else (0.0, 0.0)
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


def against_rk45() -> None:
    t_end, switch = 1.0, 0.5
    ref = simulate(CASE, W, t_end=t_end, control=PD, switch_off_at=switch, rtol=1e-11,
                   atol=1e-11)
    walls = []
    for _ in range(5):
        t = time.perf_counter()
        ours = simulate(CASE, W, t_end=t_end, control=PD, switch_off_at=switch)
        walls.append(time.perf_counter() - t)
    wall = statistics.median(walls)
    y0 = np.r_[ref.journal_position[0], 0.0, 0.0]
    rhs = numpy_rhs(switch)
    with np.errstate(all="ignore"):  # trial stages past the shell give NaN: RK45 rejects them
        t = time.perf_counter()
        parts = [solve_ivp(rhs, (0.0, switch), y0, method="RK45", rtol=1e-6, atol=1e-12,
                           dense_output=True)]
        parts.append(solve_ivp(rhs, (switch, t_end), parts[0].y[:, -1], method="RK45",
                               rtol=1e-6, atol=1e-12, dense_output=True))
        t_ivp = time.perf_counter() - t

    def error(t: np.ndarray, q: np.ndarray) -> float:
        return float(np.abs(q - ref.journal_position[: t.size]).max() / C)

    grid = ref.t
    q_ivp = np.concatenate([parts[0].sol(grid[grid < switch])[:2].T,
                            parts[1].sol(grid[grid >= switch])[:2].T])
    e_ivp, e_ours = error(grid, q_ivp), error(ours.t, ours.journal_position)
    steps_ivp = sum(p.t.size - 1 for p in parts)
    print("4. 0-1 s, PD (kp 5, kd 1 s) to 0.5 s then fixed shells, 733 rad/s")
    print(f"   scipy RK45 + numpy rhs, rtol 1e-6 atol 1e-12: {t_ivp:8.2f} s, {steps_ivp} steps, "
          f"max |q - q_ref| = {e_ivp:.1e} c")
    print(f"   oilwhirl defaults (median of 5):               {wall:8.4f} s, "
          f"{ours.totals()['steps']} steps, max |q - q_ref| = {e_ours:.1e} c")
    verdict = "equal or better accuracy" if e_ours <= e_ivp else "LESS accurate"
    print(f"   oilwhirl is {t_ivp / wall:.0f}x faster at {verdict} "
          "(reference: oilwhirl at rtol = atol = 1e-11)")
    for tol in (5e-8, 3e-8, 2e-8, 1e-8, 5e-9, 2e-9, 1e-9):  # the loosest as accurate
        walls = []
        for _ in range(5):
            t = time.perf_counter()
            tight = simulate(CASE, W, t_end=t_end, control=PD, switch_off_at=switch,
                             rtol=tol, atol=tol)
            walls.append(time.perf_counter() - t)
        e_tight = error(tight.t, tight.journal_position)
        if e_tight <= e_ivp:
            wall = statistics.median(walls)
            print(f"   oilwhirl at rtol = atol = {tol:g} (median of 5):   {wall:8.4f} s, "
                  f"{tight.totals()['steps']} steps, max |q - q_ref| = {e_tight:.1e} c: "
                  f"{t_ivp / wall:.0f}x faster at equal or better accuracy (goal: 1000x)")
            break


def method_choice() -> None:
    from oilwhirl.analyses.transient import auto_method  # noqa: PLC0415

    print("5. dp5 against rodas4 over 0-1 s, default tolerances (what auto picks is marked)")
    print(f"   {'speed':>6} {'law':<22} {'dp5 steps':>10} {'dp5 [s]':>8} {'rodas4 steps':>12}"
          f" {'rodas4 [s]':>10}  auto")
    laws = [Controller.p(1.0), Controller.pd(5.0, 1e-4), Controller.pd(0.0, 1e-3),
            Controller.pd(5.0, 1.0)]
    for w in (100.0, 733.0, 1500.0, 3000.0):
        for law in laws:
            row = {}
            for m in ("dp5", "rodas4"):
                t = time.perf_counter()
                sim = simulate(CASE, w, t_end=1.0, control=law, method=m, max_steps=5_000_000)
                row[m] = (sim.totals()["steps"], time.perf_counter() - t, sim.status)
            faster = min(row, key=lambda k: row[k][1])
            pick = auto_method(law, w)
            print(f"   {w:6g} {law.label:<22} {row['dp5'][0]:>10} {row['dp5'][1]:8.3f} "
                  f"{row['rodas4'][0]:>12} {row['rodas4'][1]:10.3f}  {pick}"
                  + ("" if pick == faster else f" (faster here: {faster})"))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="skip the study and scipy")
    ap.add_argument("--full", action="store_true", help="every row of the tolerance study")
    ap.add_argument("--against", metavar="REV",
                    help="also time the 40 s case for this git revision (e.g. HEAD~1)")
    args = ap.parse_args()
    cold, warm = first_call_times()
    print(f"1. first call in a new process: {cold:.2f} s with an empty numba cache "
          f"(compiles), {warm:.2f} s with the cache from the first (loads)")
    side_by_side(args.against)
    if args.quick:
        return
    paper_case_accuracy()
    tolerance_study(args.full)
    against_rk45()
    method_choice()


if __name__ == "__main__":
    main()
