"""A cached ``oilwhirl paper`` (the full run, numba's cache filled), side by side.

Run: python benchmarks/bench_paper.py [--against REV] [--rounds N]

Each run is a real process (``python -m oilwhirl paper``) into a fresh directory, with
this tree's ``src`` or, with ``--against``, the ``src`` of commit REV checked out in a
git worktree; the two alternate, round by round, after one run each that fills their
own numba caches. Printed: the median wall time of each and the ratio this/baseline.
Goal (issue 20): cached under 20 s.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from contextlib import nullcontext
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_transient import worktree

SRC = Path(__file__).resolve().parents[1] / "src"


def paper_seconds(src: Path) -> float:
    env = dict(os.environ, PYTHONPATH=str(src))
    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        subprocess.run([sys.executable, "-m", "oilwhirl", "paper", "--out",
                        str(Path(tmp) / "paper")], env=env, stdout=subprocess.DEVNULL,
                       stderr=subprocess.DEVNULL, check=True)
        return time.perf_counter() - start


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--against", metavar="REV", help="also measure this commit, side by side")
    ap.add_argument("--rounds", type=int, default=3, metavar="N")
    args = ap.parse_args()
    trees = {"this tree": SRC}
    with worktree(args.against) if args.against else nullcontext() as base:
        if base is not None:
            trees[args.against] = base
        for src in trees.values():
            paper_seconds(src)  # fill its numba cache
        times: dict[str, list[float]] = {name: [] for name in trees}
        for _ in range(args.rounds):
            for name, src in trees.items():
                times[name].append(paper_seconds(src))
    medians = {name: statistics.median(t) for name, t in times.items()}
    print(f"oilwhirl paper, cached, median of {args.rounds} (goal: under 20 s)")
    for name, m in medians.items():
        print(f"  {name:<12} {m:7.2f} s   runs {', '.join(f'{t:.1f}' for t in times[name])}")
    if args.against:
        print(f"  ratio this/{args.against}: {medians['this tree'] / medians[args.against]:.3f}")


if __name__ == "__main__":
    main()
