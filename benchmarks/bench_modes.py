"""Benchmark: the modes of a Jeffcott rotor over 200 speeds, and its Campbell diagram
(issue 18: "modes over 200 speeds < 0.5 s" for a 20-element beam; this is the first
rotor model with a flexible shaft, 12 states).

Baseline, measured in the same run: the same eigenvalues the way a rotordynamics script
assembles them (ROSS does it so): the films' stiffness and damping from
:func:`oilwhirl.linearize` of the rigid rotor with the same load per bearing, then
M a + C v + K x = 0 written out with numpy and its state matrix's eigenvalues. Medians of
repeated runs; the ratio is what to quote (this machine is shared and noisy).

Run: ``python benchmarks/bench_modes.py``
"""

from __future__ import annotations

import statistics
import time
from dataclasses import replace

import numpy as np

from oilwhirl import campbell, jeffcott_case, linearize, modes

CASE = jeffcott_case()
SPEEDS = np.linspace(100.0, 2500.0, 200)


def assembled_eigenvalues(speed: float) -> np.ndarray:
    """The Jeffcott rotor's eigenvalues from the films' K and C, assembled by hand."""
    r = CASE.rotor
    rigid = replace(CASE, rotor=replace(r, model="rigid", mass=r.total_mass))
    lm = linearize(rigid, speed)
    i2, k = np.eye(2), r.shaft_stiffness
    mass, damping = np.zeros((6, 6)), np.zeros((6, 6))
    stiffness = np.kron(np.array([[1.0, -0.5, -0.5], [-0.5, 0.25, 0.25],
                                  [-0.5, 0.25, 0.25]]) * k, i2)
    mass[:2, :2] = r.mass * i2
    for j in (1, 2):
        s = slice(2 * j, 2 * j + 2)
        mass[s, s] = r.journal_mass * i2 + lm.added_mass
        damping[s, s] = lm.damping
        stiffness[s, s] += lm.stiffness
    minv = np.linalg.inv(mass)
    a = np.block([[np.zeros((6, 6)), np.eye(6)], [-minv @ stiffness, -minv @ damping]])
    return np.linalg.eigvals(a)


def _median(f, rounds: int = 5) -> float:  # type: ignore[no-untyped-def]
    times = []
    for _ in range(rounds):
        start = time.perf_counter()
        f()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main() -> None:
    modes(CASE, 1000.0)  # load the kernels
    check = max(np.min(np.abs(modes(CASE, w).eigenvalues[:, None]
                              - assembled_eigenvalues(w)[None, :]), axis=1).max()
                / np.abs(assembled_eigenvalues(w)).max() for w in (300.0, 1500.0))
    t_modes = _median(lambda: [modes(CASE, float(w)) for w in SPEEDS])
    t_campbell = _median(lambda: campbell(CASE, SPEEDS))
    t_base = _median(lambda: [assembled_eigenvalues(float(w)) for w in SPEEDS])
    print(f"Jeffcott rotor (12 states), {SPEEDS.size} speeds, medians of 5:")
    print(f"  modes at every speed (eigenvalues, vectors, shapes)  {t_modes:.3f} s")
    print(f"  Campbell diagram (the same, followed, critical speeds) {t_campbell:.3f} s")
    print(f"  baseline: K, C by linearize, M C K by hand, numpy eig  {t_base:.3f} s")
    print(f"  ratio modes / baseline: {t_modes / t_base:.2f} "
          f"(eigenvalues agree to {check:.1e} of the largest)")


if __name__ == "__main__":
    main()
