"""``method="auto"`` in transients: its hand-over to dp5 within a phase where the film is
not stiff. Run: python benchmarks/bench_auto.py [--against REV] [--rounds N]

Each case is integrated with the default method; with ``--against REV`` the same cases
are run by the commit REV (a temporary git worktree), in fresh processes alternating
with this tree's, and the table prints this tree's median time against REV's and the
ratio, with both trees' steps and methods. Cases: the paper's 40 s run (733 rad/s, PD
kp = 5, kd = 1 s off at 10 s) on the short pi-film, the finite film under the Reynolds
condition and the same with two 20-degree axial grooves; 2 s at 1300 rad/s on the
latter two; 6 s of a heavy rotor in viscous oil (Friswell et al.'s bearing, 500 rad/s)
and of a rotor in long bearings (330 rad/s) uncontrolled.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_transient import worktree

SNIPPET = r"""
import json, sys, time
from dataclasses import replace
from oilwhirl import Bearing, Case, Controller, Rotor, paper_case, simulate
p, pd = paper_case(), Controller.pd(5.0, 1.0)
reynolds = replace(p, bearing=replace(p.bearing, model="finite", cavitation="reynolds"))
grooved = replace(reynolds, bearing=replace(reynolds.bearing, grooves=2))
friswell = Case(rotor=Rotor(mass=2 * 525 / 9.81, unbalance_eccentricity=10e-6),
                bearing=Bearing(journal_diameter=99.8e-3, length=30e-3,
                                radial_clearance=0.1e-3, viscosity=0.1))
long = Case(rotor=Rotor(mass=100.0, unbalance_eccentricity=20e-6),
            bearing=Bearing(journal_diameter=50e-3, length=120e-3, radial_clearance=100e-6,
                            viscosity=0.004, model="long"))
paper_run = dict(t_end=40.0, control=pd, switch_off_at=10.0)
cases = {
    "paper 40 s, short film": (p, 733.0, paper_run),
    "paper 40 s, Reynolds film": (reynolds, 733.0, paper_run),
    "paper 40 s, grooved film": (grooved, 733.0, paper_run),
    "2 s at 1300 rad/s, Reynolds": (reynolds, 1300.0, dict(t_end=2.0)),
    "2 s at 1300 rad/s, grooved": (grooved, 1300.0, dict(t_end=2.0)),
    "6 s heavy rotor, 500 rad/s": (friswell, 500.0, dict(t_end=6.0)),
    "6 s long bearings, 330 rad/s": (long, 330.0, dict(t_end=6.0)),
}
out = {}
for name, (case, w, kw) in cases.items():
    simulate(case, w, t_end=0.3)  # compiled, tables loaded
    walls = []
    for _ in range(int(sys.argv[1])):
        t0 = time.perf_counter()
        sim = simulate(case, w, **kw)
        walls.append(time.perf_counter() - t0)
    out[name] = {"wall": min(walls), "steps": sim.totals()["steps"],
                 "methods": "/".join(ph.method for ph in sim.phases)}
print(json.dumps(out))
"""


def run(src: Path, repeat: int) -> dict[str, dict[str, object]]:
    """The snippet in a fresh process importing ``src``."""
    env = {**os.environ, "PYTHONPATH": str(src)}
    done = subprocess.run([sys.executable, "-c", SNIPPET, str(repeat)], env=env,
                          capture_output=True, text=True, check=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--against", metavar="REV", help="also run the commit REV")
    ap.add_argument("--rounds", type=int, default=3, help="alternating rounds (default 3)")
    ap.add_argument("--repeat", type=int, default=2,
                    help="runs per case in a round, the least time kept (default 2)")
    args = ap.parse_args()
    here = Path(__file__).resolve().parents[1] / "src"
    trees = {"this tree": here}
    with worktree(args.against) if args.against else contextlib.nullcontext() as base:
        if base is not None:
            trees[args.against] = base
        rounds: dict[str, list[dict[str, dict[str, object]]]] = {k: [] for k in trees}
        for _ in range(args.rounds):
            for label, src in trees.items():
                rounds[label].append(run(src, args.repeat))
    names = list(rounds["this tree"][0])
    print(f"auto in transients, medians of {args.rounds} rounds (least of {args.repeat} "
          "runs each)")
    for name in names:
        ours = statistics.median(float(r[name]["wall"]) for r in rounds["this tree"])
        mine = rounds["this tree"][0][name]
        line = f"{name:<30} {ours:7.3f} s  {mine['steps']:>9} steps  {mine['methods']}"
        if args.against:
            theirs = statistics.median(float(r[name]["wall"]) for r in rounds[args.against])
            other = rounds[args.against][0][name]
            line += (f"  | {args.against}: {theirs:7.3f} s  {other['steps']:>9} steps  "
                     f"{other['methods']}  ratio {ours / theirs:.2f}")
        print(line)


if __name__ == "__main__":
    main()
