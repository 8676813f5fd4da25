"""Benchmark of one Floquet shooting (the periodic unbalance response and its multipliers).
Run: python benchmarks/bench_floquet.py [--against REV]

With ``--against REV``: the same shootings in fresh processes for this tree and for the
commit REV (a temporary git worktree), alternating, each with its own numba cache.

oilwhirl: Newton on the period map with the monodromy matrix of the compiled variational
equations (``oilwhirl.analyses.floquet``). Baseline, in the same run: what a user writes first,
scipy's ``solve_ivp`` with a numpy right-hand side (the one of ``bench_transient.py``)
integrating the period from x0 and from four perturbed states for a finite-difference
monodromy matrix, the same Newton iteration and start. Both at the paper's rotor, 314
rad/s (stable response) and 733 rad/s (period-doubled, unstable); medians of 5 (1 for
the baseline, which takes seconds), and the multipliers of both side by side.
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
from oilwhirl.analyses.floquet import floquet
from oilwhirl.analyses.linear import unbalance_response_state

CASE = paper_case()
C = CASE.bearing.radial_clearance


def baseline(speed: float) -> tuple[np.ndarray, int]:
    bench_transient.W = speed  # the numpy right-hand side reads the module's speed
    rhs = bench_transient.numpy_rhs(switch_off=-1.0)  # fixed shells throughout
    period = 2 * np.pi / speed
    scale = np.array([C, C, C * speed, C * speed])

    def end(x0: np.ndarray) -> np.ndarray:
        sol = solve_ivp(rhs, (0.0, period), x0, method="LSODA", rtol=1e-10,
                        atol=1e-10 * scale)
        return sol.y[:, -1]

    x0 = unbalance_response_state(CASE, speed)
    iteration = 0
    while iteration < 20:
        iteration += 1
        f0 = end(x0)
        r = f0 - x0
        phi = np.column_stack([(end(x0 + 1e-6 * scale[j] * np.eye(4)[j]) - f0)
                               / (1e-6 * scale[j]) for j in range(4)])
        if np.abs(r / scale).max() < 1e-9:
            break
        x0 = x0 + np.linalg.solve(phi - np.eye(4), -r)
    mu = np.linalg.eigvals(phi)
    return mu[np.argsort(-np.abs(mu))], iteration


SHOOTING_SNIPPET = """
import statistics, sys, time
from oilwhirl import paper_case
try:
    from oilwhirl.analyses.floquet import floquet
except ImportError:  # a commit from before the layout by role
    from oilwhirl.floquet import floquet
case = paper_case()
floquet(case, 314.0); floquet(case, 733.0, method="rodas4")  # compile or load
for speed, method in ((314.0, "auto"), (733.0, "auto"), (733.0, "rodas4")):
    times = []
    for _ in range(15):
        t = time.perf_counter()
        floquet(case, speed, method=method)
        times.append(time.perf_counter() - t)
    print(statistics.median(times))
"""


def shooting_in(src: Path) -> list[float]:
    """Median times of one shooting at 314 and 733 rad/s (auto) and 733 rad/s (rodas4),
    importing oilwhirl from ``src`` in a fresh process with its own numba cache."""
    env = dict(os.environ, PYTHONPATH=str(src))
    with tempfile.TemporaryDirectory() as cache:
        env["NUMBA_CACHE_DIR"] = cache
        out = subprocess.check_output(
            [sys.executable, "-c", SHOOTING_SNIPPET], env=env,
            cwd=src.parent, text=True)
    return [float(x) for x in out.split()]


def against(rev: str, rounds: int = 3) -> None:
    """This tree against commit ``rev``, alternating in the same run; medians of rounds."""
    here = Path(__file__).resolve().parents[1] / "src"
    ours: list[list[float]] = []
    theirs: list[list[float]] = []
    with bench_transient.worktree(rev) as src:
        for _ in range(rounds):
            ours.append(shooting_in(here))
            theirs.append(shooting_in(src))
    print(f"one shooting, this tree against {rev}, median of {rounds} rounds of 15")
    for k, label in enumerate(("314 rad/s auto", "733 rad/s auto", "733 rad/s rodas4")):
        a = statistics.median(r[k] for r in ours)
        b = statistics.median(r[k] for r in theirs)
        print(f"   {label:<17} {a * 1e3:7.2f} ms against {b * 1e3:7.2f} ms: ratio {a / b:.3f}")


def main() -> None:
    if "--against" in sys.argv:
        against(sys.argv[sys.argv.index("--against") + 1])
        return
    floquet(CASE, 314.0)  # compile or load the kernels
    for speed in (314.0, 733.0):
        times = []
        for _ in range(5):
            t = time.perf_counter()
            ours = floquet(CASE, speed)
            times.append(time.perf_counter() - t)
        t = time.perf_counter()
        mu_ref, iterations = baseline(speed)
        t_ref = time.perf_counter() - t
        ours_t = statistics.median(times)
        print(f"{speed:g} rad/s: oilwhirl {ours_t * 1e3:.2f} ms ({ours.newton_iterations} "
              f"Newton iterations), scipy LSODA + finite-difference monodromy "
              f"{t_ref:.2f} s ({iterations}): {t_ref / ours_t:.0f}x")
        print(f"   largest multipliers: oilwhirl {ours.multipliers[0].real:+.6f}, "
              f"{ours.multipliers[1].real:+.6f}; baseline {mu_ref[0].real:+.6f}, "
              f"{mu_ref[1].real:+.6f}")


if __name__ == "__main__":
    main()
