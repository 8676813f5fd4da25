"""Benchmark of one Floquet shooting (the periodic unbalance response and its multipliers).
Run: python benchmarks/bench_floquet.py

oilwhirl: Newton on the period map with the monodromy matrix of the compiled variational
equations (``oilwhirl.analyses.floquet``). Baseline, in the same run: what a user writes first,
scipy's ``solve_ivp`` with a numpy right-hand side (the one of ``bench_transient.py``)
integrating the period from x0 and from four perturbed states for a finite-difference
monodromy matrix, the same Newton iteration and start. Both at the paper's rotor, 314
rad/s (stable response) and 733 rad/s (period-doubled, unstable); medians of 5 (1 for
the baseline, which takes seconds), and the multipliers of both side by side.
"""

from __future__ import annotations

import statistics
import sys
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


def main() -> None:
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
