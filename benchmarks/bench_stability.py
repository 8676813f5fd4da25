"""Benchmark: a 2000-speed stability sweep (issue 2: "well under a second once imported").

Baseline, measured in the same run: the same sweep written the way a first script would
do it -- eqs. (7)-(9) in plain Python, the equilibrium by ``scipy.optimize.fsolve`` from a
fixed guess, and the coefficients by central finite differences. Both are timed as
medians of repeated runs; the ratio is what to quote (this machine is shared and noisy).

Run: ``python benchmarks/bench_stability.py``
"""

from __future__ import annotations

import math
import statistics
import time

import numpy as np
from scipy.optimize import fsolve

from oilwhirl import paper_case, stability_vs_speed

CASE = paper_case()
SPEEDS = np.linspace(100.0, 3000.0, 2000)


def _naive_force(d: np.ndarray, u: np.ndarray, w: float) -> np.ndarray:
    b = CASE.bearing
    c = b.radial_clearance
    e = math.hypot(d[0], d[1])
    eps, g = e / c, math.atan2(d[1], d[0])
    ed = (d @ u) / (e * c)
    gd = (d[0] * u[1] - d[1] * u[0]) / e**2
    k = b.film_coefficient
    s = 1 - eps**2
    fr = k * ((w - 2 * gd) * eps**2 / s**2 + math.pi * (1 + 2 * eps**2) * ed / (2 * s**2.5))
    ft = -k * ((w - 2 * gd) * math.pi * eps / (4 * s**1.5) + 2 * eps * ed / s**2)
    return np.array([fr * math.cos(g) - ft * math.sin(g), fr * math.sin(g) + ft * math.cos(g)])


def naive_max_real(w: float) -> float:
    c = CASE.bearing.radial_clearance
    load = np.array([0.0, -0.5 * CASE.rotor.mass * CASE.gravity])
    z0 = np.zeros(2)
    d = fsolve(lambda x: (_naive_force(x * c, z0, w) - load) / 4.0, [0.3, -0.3], xtol=1e-12)
    d = d * c
    k = np.empty((2, 2))
    cm = np.empty((2, 2))
    for j in range(2):
        e = np.zeros(2)
        e[j] = 1e-6 * c
        k[:, j] = (_naive_force(d + e, z0, w) - _naive_force(d - e, z0, w)) / (2e-6 * c)
        e[j] = 1e-6 * c * w
        cm[:, j] = (_naive_force(d, e, w) - _naive_force(d, -e, w)) / (2e-6 * c * w)
    m = CASE.rotor.mass
    a = np.block([[np.zeros((2, 2)), np.eye(2)], [-2 * k / m, -2 * cm / m]])
    return float(np.linalg.eigvals(a).real.max())


def median_time(fn, repeats: int) -> float:  # type: ignore[no-untyped-def]
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def main() -> None:
    t0 = time.perf_counter()
    stability_vs_speed(CASE, SPEEDS[:10])  # import, compile or load numba's cache
    first = time.perf_counter() - t0
    ours = median_time(lambda: stability_vs_speed(CASE, SPEEDS), 7)
    sub = SPEEDS[::10]  # the baseline is slow: time 200 speeds and scale
    base = median_time(lambda: [naive_max_real(w) for w in sub], 3) * SPEEDS.size / sub.size
    sa = stability_vs_speed(CASE, SPEEDS)
    print(f"first call (numba cache load/compile): {first:.3f} s")
    print(f"oilwhirl  2000-speed sweep, threshold refined: median {ours * 1e3:8.1f} ms")
    print(f"baseline  2000-speed sweep (fsolve + FD), no refinement: {base * 1e3:8.1f} ms")
    print(f"ratio baseline/oilwhirl: {base / ours:.1f}x")
    print(f"threshold {sa.threshold_speed:.4f} rad/s, merge {sa.real_pair_merge_speed:.4f} rad/s")


if __name__ == "__main__":
    main()
