"""Benchmark of the continuation of periodic orbits. Run: python benchmarks/bench_continuation.py
[--against REV] (with it: the two branches in fresh processes for this tree and for commit
REV in a temporary git worktree, alternating, each with its own numba cache).

1. The paper rotor's unbalance response continued over 300-1000 rad/s in 200 points
   (pseudo-arclength with a fixed step), through and locating its two period doublings
   (goal: under 2 s).
2. The 30 kg rotor's whirl limit cycle from its supercritical Hopf point to its fold of
   cycles (goal: under 5 s).

Baseline, in the same run: what a user writes first, scipy's ``solve_ivp`` (LSODA) with a
numpy right-hand side and a finite-difference monodromy matrix (``bench_floquet.py``),
Newton at each speed from the previous orbit (natural-parameter continuation). It takes
seconds per speed, so it is timed at every 20th of the 200 speeds and its total is that
median times 200; likewise for the whirl branch with a free period, at three of its
points. Medians of 3 runs for oilwhirl after a warm-up.
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

sys.path.insert(0, str(Path(__file__).parent))
import bench_transient
from oilwhirl import paper_case
from oilwhirl.analyses.continuation import continue_periodic
from oilwhirl.analyses.floquet import floquet
from oilwhirl.analyses.whirl import continue_whirl

CASE = paper_case()
HEAVY = paper_case().replace_path("rotor.mass", "30 kg").replace_path(
    "rotor.unbalance_eccentricity", 0.0)
C = CASE.bearing.radial_clearance


def _median(run, n: int = 3) -> tuple[float, object]:  # type: ignore[no-untyped-def]
    times, out = [], None
    for _ in range(n):
        t = time.perf_counter()
        out = run()
        times.append(time.perf_counter() - t)
    return statistics.median(times), out


def _scipy_end(rhs, x0: np.ndarray, t_end: float, scale: np.ndarray) -> np.ndarray:  # type: ignore[no-untyped-def]
    sol = solve_ivp(rhs, (0.0, t_end), x0, method="LSODA", rtol=1e-10, atol=1e-10 * scale)
    return sol.y[:, -1]


def scipy_forced(speed: float, x0: np.ndarray) -> float:
    """Seconds of the baseline's Newton shooting at one speed from x0."""
    t = time.perf_counter()
    bench_transient.W = speed
    rhs = bench_transient.numpy_rhs(switch_off=-1.0)
    period = 2 * np.pi / speed
    scale = np.array([C, C, C * speed, C * speed])
    for _ in range(20):
        f0 = _scipy_end(rhs, x0, period, scale)
        r = f0 - x0
        if np.abs(r / scale).max() < 1e-9:
            break
        phi = np.column_stack([(_scipy_end(rhs, x0 + 1e-6 * scale[j] * np.eye(4)[j], period,
                                           scale) - f0) / (1e-6 * scale[j])
                               for j in range(4)])
        x0 = x0 + np.linalg.solve(phi - np.eye(4), -r)
    return time.perf_counter() - t


def scipy_whirl(speed: float, x0: np.ndarray, period: float) -> tuple[float, float]:
    """Seconds of the baseline's Newton shooting for the autonomous cycle (free period,
    phase condition v_y = the start's) from a point next to it, and the period found.
    The right-hand side is bench_transient's for the paper rotor with its unbalance
    removed and its accelerations rescaled to the 30 kg rotor (same bearings)."""
    t = time.perf_counter()
    bench_transient.W = speed
    base = bench_transient.numpy_rhs(switch_off=-1.0)
    m = HEAVY.rotor.mass

    def rhs(tt: float, y: np.ndarray) -> np.ndarray:  # balanced: remove the unbalance
        out = np.array(base(tt, y), dtype=float)
        e = CASE.rotor.unbalance_eccentricity
        out[2] -= e * speed**2 * np.cos(speed * tt)
        out[3] -= e * speed**2 * np.sin(speed * tt)
        return out * np.array([1, 1, CASE.rotor.mass / m, CASE.rotor.mass / m]) + np.array(
            [0, 0, 0, (1 - CASE.rotor.mass / m) * -HEAVY.gravity])

    scale = np.array([C, C, C * speed, C * speed])
    for _ in range(20):
        f0 = _scipy_end(rhs, x0, period, scale)
        r = f0 - x0
        if np.abs(r / scale).max() < 1e-9:
            break
        cols = [(_scipy_end(rhs, x0 + 1e-6 * scale[j] * np.eye(4)[j], period, scale) - f0)
                / (1e-6 * scale[j]) for j in range(4)]
        cols.append((_scipy_end(rhs, x0, period * (1 + 1e-6), scale) - f0) / (1e-6 * period))
        jac = np.zeros((5, 5))
        jac[:4, :4] = np.column_stack(cols[:4]) - np.eye(4)
        jac[:4, 4] = cols[4]
        jac[4, 2] = 1.0  # phase: v_y at the start held
        step = np.linalg.solve(jac, -np.r_[r, 0.0])
        x0, period = x0 + step[:4], period + step[4]
    return time.perf_counter() - t, period


BRANCHES_SNIPPET = """
import statistics, time
from oilwhirl import paper_case
try:
    from oilwhirl.analyses.continuation import continue_periodic
    from oilwhirl.analyses.whirl import continue_whirl
except ImportError:  # a commit from before the layout by role
    from oilwhirl.continuation import continue_periodic
    from oilwhirl.whirl import continue_whirl
case = paper_case()
heavy = case.replace_path("rotor.mass", "30 kg").replace_path(
    "rotor.unbalance_eccentricity", 0.0)
continue_periodic(case, 300.0, 400.0); continue_whirl(heavy, max_points=3)
h = (1000.0 - 300.0) / 300.0 / 200
for run in (lambda: continue_periodic(case, 300.0, 1000.0, step=h, max_step=h),
            lambda: continue_whirl(heavy, stop_at_fold=True)):
    times = []
    for _ in range(3):
        t = time.perf_counter()
        run()
        times.append(time.perf_counter() - t)
    print(statistics.median(times))
"""


def branches_in(src: Path) -> list[float]:
    """Median times of the 200-point forced branch and the heavy rotor's whirl branch,
    importing oilwhirl from ``src`` in a fresh process with its own numba cache."""
    env = dict(os.environ, PYTHONPATH=str(src))
    with tempfile.TemporaryDirectory() as cache:
        env["NUMBA_CACHE_DIR"] = cache
        out = subprocess.check_output([sys.executable, "-c", BRANCHES_SNIPPET], env=env,
                                      cwd=src.parent, text=True)
    return [float(x) for x in out.split()]


def against(rev: str, rounds: int = 3) -> None:
    """This tree against commit ``rev``, alternating in the same run; medians of rounds."""
    here = Path(__file__).resolve().parents[1] / "src"
    ours: list[list[float]] = []
    theirs: list[list[float]] = []
    with bench_transient.worktree(rev) as src:
        for _ in range(rounds):
            ours.append(branches_in(here))
            theirs.append(branches_in(src))
    print(f"branches, this tree against {rev}, median of {rounds} rounds of 3")
    for k, label in enumerate(("forced 300-1000 rad/s", "whirl Hopf to fold, 30 kg")):
        a = statistics.median(r[k] for r in ours)
        b = statistics.median(r[k] for r in theirs)
        print(f"   {label:<27} {a:7.3f} s against {b:7.3f} s: ratio {a / b:.3f}")


def main() -> None:
    if "--against" in sys.argv:
        against(sys.argv[sys.argv.index("--against") + 1])
        return
    continue_periodic(CASE, 300.0, 400.0)  # compile or load the kernels
    span = (1000.0 - 300.0) / 300.0  # the speed's share of the scaled arclength
    h = span / 200
    t_ours, branch = _median(lambda: continue_periodic(CASE, 300.0, 1000.0, step=h,
                                                       max_step=h))
    speeds = np.linspace(300.0, 1000.0, 200)
    baseline = [scipy_forced(float(w), floquet(CASE, float(w)).initial_state * (1 + 1e-3))
                for w in speeds[::20]]
    t_ref = statistics.median(baseline) * 200
    kinds = ", ".join(f"{b.kind} {b.speed:.3f}" for b in branch.bifurcations)  # type: ignore[attr-defined]
    print(f"forced response, 300-1000 rad/s: oilwhirl {t_ours:.2f} s for "
          f"{branch.speeds.size} points ({kinds}); scipy FD shooting "  # type: ignore[attr-defined]
          f"{statistics.median(baseline):.2f} s per speed, {t_ref:.0f} s for 200: "
          f"{t_ref / t_ours:.0f}x")
    continue_whirl(HEAVY, max_points=3)
    t_w, whirl = _median(lambda: continue_whirl(HEAVY, stop_at_fold=True))
    picks = np.linspace(2, whirl.speeds.size - 1, 3).astype(int)  # type: ignore[attr-defined]
    runs = [scipy_whirl(float(whirl.speeds[k]), whirl.states[k] * (1 + 1e-4),  # type: ignore[attr-defined]
                        float(whirl.periods[k])) for k in picks]  # type: ignore[attr-defined]
    base_w = [r[0] for r in runs]
    agree = max(abs(r[1] / whirl.periods[k] - 1) for r, k in zip(runs, picks, strict=True))  # type: ignore[attr-defined]
    corrections = whirl.speeds.size  # type: ignore[attr-defined]
    t_ref_w = statistics.median(base_w) * corrections
    print(f"whirl cycle, 30 kg rotor, Hopf {whirl.hopf.hopf_speed:.3f} to fold "  # type: ignore[attr-defined]
          f"{whirl.fold_speed:.3f} rad/s: oilwhirl {t_w:.2f} s for {corrections} points; "  # type: ignore[attr-defined]
          f"scipy FD shooting {statistics.median(base_w):.2f} s per point, {t_ref_w:.1f} s "
          f"for as many: {t_ref_w / t_w:.0f}x (the baseline's periods agree to {agree:.0e})")


if __name__ == "__main__":
    main()
