"""Benchmark of the run-up. Run: python benchmarks/bench_runup.py

The issue's case: the paper's rotor, uncontrolled, run up from 300 to 1500 rad/s at
50 rad/s^2 (24 s of rotor time, through the half-frequency whip near the shell; goal:
integration under 2 s), then the same up and down again, and under the paper's PD law.
Beside them, measured in the same run as the baseline, the fixed-speed 40 s paper case
(733 rad/s, PD off at 10 s). Medians of 5 runs after a warm-up; integration time is the
integrators' wall time, "binning" the rest of ``run_up`` (speed bins, order spectra,
Poincare samples).
"""

from __future__ import annotations

import statistics
import time

from oilwhirl import Controller, paper_case, simulate
from oilwhirl.analyses.runup import run_up

CASE = paper_case()
PD = Controller.pd(5.0, 1.0)
REPEAT = 5


def fixed_speed() -> tuple[float, int]:
    walls, steps = [], 0
    for _ in range(REPEAT):
        sim = simulate(CASE, 733.0, t_end=40.0, control=PD, switch_off_at=10.0)
        walls.append(sim.wall_time_s)
        steps = sim.totals()["steps"]
    return statistics.median(walls), steps


def ramp(law: Controller, direction: str) -> tuple[float, float, int, float | None]:
    integ, total, steps, onset = [], [], 0, None
    for _ in range(REPEAT):
        start = time.perf_counter()
        ru = run_up(CASE.with_control(law), 300.0, 1500.0, 50.0, direction=direction)
        total.append(time.perf_counter() - start)
        integ.append(sum(r.simulation.wall_time_s for r in ru.ramps))
        steps = ru.totals()["steps"]
        onset = ru.up.crossing_speed if ru.up is not None else None
    return statistics.median(integ), statistics.median(total), steps, onset


def main() -> None:
    run_up(CASE, 300.0, 400.0, 50.0, bins=4)  # compile or load the kernels
    simulate(CASE, 733.0, t_end=0.05, control=PD, switch_off_at=0.02)
    base, base_steps = fixed_speed()
    print("run-up benchmark, median of 5 (s); ratio = integration / fixed-speed 40 s case")
    print(f"   {'case':<52} {'integration':>11} {'total':>7} {'steps':>8} {'ratio':>6}")
    print(f"   {'fixed speed: 733 rad/s, 40 s, PD off at 10 s':<52} {base:11.3f} "
          f"{'':>7} {base_steps:>8} {1.0:6.2f}")
    for label, law, direction in (
            ("run-up 300-1500 rad/s at 50 rad/s^2, uncontrolled", Controller.none(), "up"),
            ("  up and down again", Controller.none(), "both"),
            ("run-up 300-1500 rad/s at 50 rad/s^2, PD", PD, "up"),
            ("  up and down again", PD, "both")):
        integ, total, steps, onset = ramp(law, direction)
        print(f"   {label:<52} {integ:11.3f} {total:7.3f} {steps:>8} {integ / base:6.2f}"
              + (f"   onset {onset:.0f} rad/s" if onset else ""))
    print("goal: the uncontrolled run-up integrates in under 2 s")


if __name__ == "__main__":
    main()
