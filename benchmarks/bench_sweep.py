"""Benchmark of parameter studies. Run: python benchmarks/bench_sweep.py [--quick]

1. The issue's map: the PD stability threshold of the paper's rotor over 100 kp x 100 kd
   (kp 0-10, kd 0.1 ms-1 s log; threshold between 100 and 6000 rad/s by a 60-speed
   bracket and Brent), on all local cores (goal: under 60 s on this 2-core machine).
2. Speed-ups measured in the same run on a 30 x 30 part of that map: 2 local workers
   over 1 (in-process), and a 2-worker local Dask cluster (processes, one thread each)
   over the 2-worker local pool.
3. A 64-speed x 30-unbalance Floquet map (400-900 rad/s, 2-30 um) on the local pool.
4. Scheduling overhead: the pool's wall time times its workers, less the points' own
   time (measured in-process), per task.

Every sweep writes to a fresh temporary directory (no resume). Wall times of one run
each (they take seconds to tens of seconds); the machine is shared, so the ratios are
what to quote.
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

from oilwhirl.model.study import study_from_dict
from oilwhirl.sweeps.execution import _batches, sweep

QUICK = "--quick" in sys.argv


def _stability(n_kp: int, n_kd: int) -> object:
    return study_from_dict({
        "analysis": "stability", "set": {"control.law": "pd"},
        "grid": {"control.kp": {"start": 0, "stop": 10, "num": n_kp},
                 "control.kd": {"start": "0.1 ms", "stop": "1 s", "num": n_kd, "log": True}},
        "options": {"speed_min": "100 rad/s", "speed_max": "6000 rad/s", "points": 60}})


def _floquet(n_w: int, n_e: int) -> object:
    return study_from_dict({
        "analysis": "floquet",
        "grid": {"speed": {"start": 400, "stop": 900, "num": n_w},
                 "rotor.unbalance_eccentricity": {"start": "2 um", "stop": "30 um",
                                                  "num": n_e}}})


def _timed(study: object, **kw: object) -> tuple[float, object]:
    with tempfile.TemporaryDirectory() as tmp:
        t = time.perf_counter()
        ds = sweep(study, Path(tmp) / "r.nc", **kw)  # type: ignore[arg-type]
        return time.perf_counter() - t, ds


def main() -> None:
    n = 40 if QUICK else 100
    t_map, ds = _timed(_stability(n, n))
    ok = int((ds["status"].values == "ok").sum())  # type: ignore[index]
    print(f"{n} x {n} (kp, kd) PD threshold map, all local cores: {t_map:.1f} s "
          f"({ok} of {n * n} points ok; goal for 100 x 100: under 60 s)")
    part = _stability(60, 60) if not QUICK else _stability(30, 30)
    side = 60 if not QUICK else 30
    t1, a = _timed(part, workers=1)
    t2, b = _timed(part, workers=2)
    print(f"{side} x {side} part: 1 worker (in-process) {t1:.2f} s, 2 local workers "
          f"{t2:.2f} s: {t1 / t2:.2f}x; same results: {a.identical(b)}")  # type: ignore[attr-defined]
    try:
        from distributed import LocalCluster  # noqa: PLC0415
    except ImportError:
        print("dask.distributed not installed: no cluster timing")
    else:
        with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                          dashboard_address=None) as cluster:
            t_d, c = _timed(part, scheduler=cluster.scheduler_address)
        print(f"{side} x {side} part on a 2-worker local Dask cluster (started "
              f"beforehand): {t_d:.2f} s: {t2 / t_d:.2f}x the local pool (includes the "
              f"workers' first kernel load); same results: "
              f"{c.identical(b)}")  # type: ignore[attr-defined]
    nw, ne = (16, 10) if QUICK else (64, 30)
    t_f, f = _timed(_floquet(nw, ne))
    stable = int(f["stable"].sum())  # type: ignore[index]
    print(f"{nw} x {ne} (speed, unbalance) Floquet map, all local cores: {t_f:.1f} s "
          f"({stable} stable points)")
    # Scheduling overhead: the pool's worker-seconds beyond the points' own, less its
    # start (a 2-point study on 2 workers against the same in-process).
    tiny = _stability(1, 2)
    start = _timed(tiny, workers=2)[0] - _timed(tiny, workers=1)[0]
    tasks = len(_batches(list(range(part.size - 1)), 2))  # type: ignore[attr-defined]
    overhead = max(0.0, 2 * (t2 - start) - t1) / tasks
    print(f"local pool: start {start * 1e3:.0f} ms; scheduling overhead "
          f"{overhead * 1e3:.1f} ms per task of {part.size // tasks} points ({tasks} tasks), "  # type: ignore[attr-defined]
          f"{overhead / (t1 / part.size):.1f} points' worth")  # type: ignore[attr-defined]


if __name__ == "__main__":
    main()
