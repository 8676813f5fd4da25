"""The command line's start: ``--help``, every subcommand's help, bad inputs, a cached
``equilibrium`` and ``simulate``, and the overhead from start to the first computed number.

Run: python benchmarks/bench_cli.py [--against REV] [--repeat N]

Each command runs as a real process (``python -m oilwhirl``, with this tree's ``src`` or,
with ``--against``, the ``src`` of commit REV checked out in a git worktree, side by
side in the same run). Printed: the median wall time of N runs per command and, with a
baseline, the ratio this/baseline. Goals (issue 20): help and every bad-input error
under 0.3 s, a cached equilibrium under 0.8 s, and a command's start at most 0.5 s more
than its computation (the computation timed inside one process).
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_transient import worktree

SUBCOMMANDS = ["init", "equilibrium", "linearize", "stability", "locus", "gain-sweep",
               "paper", "simulate", "runup", "floquet", "continue", "hopf", "boundary",
               "sweep", "plot"]
BAD_INPUTS = [
    ["equilibrium", "--speed", "fast"],
    ["equilibrium", "--speed", "3 m"],
    ["equilibrium", "--speed", "3000 rpm", "--kd", "10 kg", "--control", "pd"],
    ["floquet", "--speed", "0"],
    ["hopf", "--speed-min", "0"],
    ["stability", "--speed-min", "300", "--speed-max", "200"],
    ["continue", "--speed-min", "1000", "--speed-max", "300"],
    ["boundary", "--x", "control.kp", "--x-range", "0:5", "--y", "bearing.model",
     "--y-range", "1:2"],
    ["simulate", "--speed", "300", "--t-end", "-1"],
    ["equilibrium", "--speed", "300", "--case", "{bad_case}"],
    ["sweep", "{bad_case}", "--out", "r.nc", "--scheduler", "foo"],
]
CACHED = ["equilibrium", "--speed", "314", "--json"]
LINEARIZE = ["linearize", "--speed", "733", "--json"]
SIMULATE = ["simulate", "--speed", "733", "--t-end", "0.05", "--json"]
IN_PROCESS_COMMAND = """
import contextlib, io, sys, time
from oilwhirl.cli import main
argv = sys.argv[1:]
with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
    main(argv)
    t = time.perf_counter()
    main(argv)
    t = time.perf_counter() - t
print(t)
"""
IN_PROCESS = ("import time; from oilwhirl import find_equilibrium, paper_case; "
              "case = paper_case(); find_equilibrium(case, 314.0); t = time.perf_counter(); "
              "find_equilibrium(case, 314.0); print(time.perf_counter() - t)")


def wall(src: Path, argv: list[str], repeat: int) -> float:
    env = dict(os.environ, PYTHONPATH=str(src))
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        subprocess.run([sys.executable, "-m", "oilwhirl", *argv], env=env,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def measure(src: Path, repeat: int, bad_case: Path) -> dict[str, float]:
    rows: dict[str, float] = {"--help": wall(src, ["--help"], repeat)}
    helps = [wall(src, [c, "--help"], repeat) for c in SUBCOMMANDS]
    rows["slowest subcommand --help"] = max(helps)
    bad = [wall(src, [a.format(bad_case=bad_case) for a in argv], repeat)
           for argv in BAD_INPUTS]
    rows["slowest bad-input error"] = max(bad)
    rows["median bad-input error"] = statistics.median(bad)
    wall(src, CACHED, 1)  # fill the numba cache of this tree
    rows["cached equilibrium --json"] = wall(src, CACHED, repeat)
    wall(src, LINEARIZE, 1)
    rows["cached linearize --json"] = wall(src, LINEARIZE, repeat)
    env = dict(os.environ, PYTHONPATH=str(src))
    compute = float(subprocess.check_output([sys.executable, "-c", IN_PROCESS], env=env,
                                            text=True).split()[-1])
    rows["  start overhead (cached equilibrium - its computation)"] = (
        rows["cached equilibrium --json"] - compute)
    wall(src, SIMULATE, 1)
    rows["cached simulate --t-end 0.05 --json"] = wall(src, SIMULATE, repeat)
    compute = float(subprocess.check_output([sys.executable, "-c", IN_PROCESS_COMMAND,
                                             *SIMULATE], env=env, text=True).split()[-1])
    rows["  start overhead (the same command run again in its process)"] = (
        rows["cached simulate --t-end 0.05 --json"] - compute)
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--against", metavar="REV", help="also measure this commit, side by side")
    ap.add_argument("--repeat", type=int, default=7, help="runs per command (median)")
    args = ap.parse_args()
    here = Path(__file__).resolve().parents[1] / "src"
    bad_case = Path(os.environ.get("TMPDIR", "/tmp")) / "oilwhirl-bench-bad-case.toml"
    bad_case.write_text("[rotor]\nmas = 0.78\n")
    this = measure(here, args.repeat, bad_case)
    base = None
    if args.against:
        with worktree(args.against) as src:
            base = measure(src, args.repeat, bad_case)
    print(f"command-line start, median of {args.repeat} processes [s]")
    head = f"{'':58}{'this tree':>10}"
    if base is not None:
        head += f"{args.against:>12}{'ratio':>8}"
    print(head)
    for name, t in this.items():
        line = f"{name:58}{t:10.3f}"
        if base is not None:
            line += f"{base[name]:12.3f}{t / base[name]:8.2f}"
        print(line)


if __name__ == "__main__":
    main()
