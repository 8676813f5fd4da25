"""Cross-check oilwhirl's film models against ROSS's fluid-film bearing, side by side.

ROSS (``pip install ross-rotordynamics`` into a scratch environment, never beside
oilwhirl; see ``validation/ross_beam.py``) solves a plain journal bearing's Reynolds
equation by finite differences (``ross.bearings.fluid_flow.FluidFlow``: the full 360°
film, its negative pressures clipped to zero afterwards), finds the equilibrium under a
load by a numerical search, and fits stiffness and damping to the forces along a small
orbit. For a bearing of L/D <= 1/4 it takes the short-bearing closed forms instead.

Both are given the same bearing, speed and load:

1. the paper's bearing (L/D = 1/2) and a heavier one (L/D = 5/12) against oilwhirl's
   finite film with the pi-film condition (``condition = "gumbel"``: the Reynolds
   equation on the converging half from the line of maximum film). Without squeeze a
   plain bearing's full-film pressure is antisymmetric about the line of centres, so
   ROSS's clipped solution and oilwhirl's pi-film are the same problem: e/c, attitude
   and stiffness compare the two solvers; the damping compares two cavitation
   treatments of the squeeze terms (clipping the full film after the solve, or the
   fixed pi arc), which differ;
2. an L/D = 1/5 bearing against oilwhirl's short film: ROSS's short-bearing closed
   forms against oilwhirl's (:mod:`oilwhirl.films.short`), the same theory written
   apart.

ROSS's axes are ``x`` = oilwhirl's ``y`` (horizontal), ``y`` = oilwhirl's ``z`` (up); both
give K and C of the force on the journal with the same signs and sense of rotation.

Run: ``python validation/ross_fluid_film.py`` with ``ROSS_PYTHON`` pointing at the
scratch environment's interpreter (default ``/tmp/rossenv/bin/python``). ROSS needs
about a minute per finite bearing. It prints the tables quoted in README.md and exits
non-zero if e/c differs by more than 1 %, the attitude by more than 2°, or the
short-bearing closed forms by more than 1e-6. ``--grid-study`` solves the first bearing
on ROSS's grids of 15 x 91, 30 x 181 and 60 x 361 points instead: ROSS's attitude
converges at first order towards oilwhirl's, which is what the 1° of the default grid
and, through it, the direct stiffness terms' differences are.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import textwrap
import time
from typing import Any

import numpy as np

from oilwhirl import Bearing
from oilwhirl.analyses.bearing import bearing_state
from oilwhirl.films.finite import FiniteFilm

ROSS_PYTHON = os.environ.get("ROSS_PYTHON", "/tmp/rossenv/bin/python")

ROSS_SIDE = textwrap.dedent("""
    import json, sys, time, warnings
    warnings.filterwarnings("ignore")
    import numpy as np
    from ross.bearings.fluid_flow import FluidFlow
    from ross.bearings.fluid_flow_coefficients import (
        calculate_short_damping_matrix, calculate_short_stiffness_matrix,
        calculate_stiffness_and_damping_coefficients)
    out = []
    for s in json.load(sys.stdin):
        start = time.perf_counter()
        ff = FluidFlow(nz=s["nz"], ntheta=s["ntheta"], length=s["length"],
                       omega=s["speed"], p_in=0.0, p_out=0.0, radius_rotor=s["r"],
                       radius_stator=s["r"] + s["c"], viscosity=s["mu"], density=860.0,
                       load=s["load"])
        static = time.perf_counter() - start
        if ff.bearing_type == "short_bearing":
            k = calculate_short_stiffness_matrix(ff)
            c = calculate_short_damping_matrix(ff)
        else:
            k, c = calculate_stiffness_and_damping_coefficients(ff)
        out.append({"type": ff.bearing_type, "eps": float(ff.eccentricity_ratio),
                    "attitude": float(np.degrees(ff.attitude_angle)),
                    "k": [float(v) for v in k], "c": [float(v) for v in c],
                    "static_s": static, "total_s": time.perf_counter() - start})
    json.dump(out, sys.stdout)
""")

# name, bearing, speed (rad/s), load (N), ROSS's grid (nz, ntheta)
CASES = [
    ("paper's, 314 rad/s", Bearing(), 314.0, 0.39 * 9.81, (30, 181)),
    ("paper's, 733 rad/s", Bearing(), 733.0, 0.39 * 9.81, (30, 181)),
    ("60 x 25 mm, 80 um, 1000 rad/s", Bearing(journal_diameter=60e-3, length=25e-3,
                                           radial_clearance=80e-6, viscosity=0.03),
     1000.0, 198.0, (30, 181)),
    ("L/D = 1/5, short, 733 rad/s", Bearing(length=6e-3), 733.0, 0.39 * 9.81, (30, 181)),
]


def _ross(specs: list[dict[str, Any]]) -> list[dict[str, Any]]:
    run = subprocess.run([ROSS_PYTHON, "-c", ROSS_SIDE], input=json.dumps(specs),
                         capture_output=True, text=True, check=False)
    if run.returncode != 0:
        sys.exit(f"ROSS failed ({ROSS_PYTHON}):\n{run.stderr[-2000:]}")
    return json.loads(run.stdout.strip().splitlines()[-1])


def _oilwhirl(bearing: Bearing, speed: float, load: float, short: bool
              ) -> tuple[dict[str, Any], float]:
    """oilwhirl's state (e/c, attitude, K and C in ROSS's order) and the median time of
    five solves once compiled and its tables are built."""
    def solve() -> Any:
        if short:
            return bearing_state(bearing, speed, load=load, model="short")
        return bearing_state(bearing, speed, load=load, model="finite",
                             film=FiniteFilm(condition="gumbel"))

    s = solve()
    times = []
    for _ in range(5):
        t = time.perf_counter()
        solve()
        times.append(time.perf_counter() - t)
    k, c = np.asarray(s.stiffness), np.asarray(s.damping)
    return ({"eps": s.eccentricity_ratio, "attitude": s.attitude_angle_deg,
             "k": [k[0, 0], k[0, 1], k[1, 0], k[1, 1]],
             "c": [c[0, 0], c[0, 1], c[1, 0], c[1, 1]]}, float(np.median(times)))


def _spec(b: Bearing, w: float, load: float, nz: int, nt: int) -> dict[str, Any]:
    return {"r": b.journal_radius, "c": b.radial_clearance, "length": b.length,
            "mu": b.viscosity, "speed": w, "load": load, "nz": nz, "ntheta": nt}


def grid_study() -> int:
    """ROSS's e/c and attitude for the paper's bearing at 314 rad/s on three grids (the
    finest takes ROSS about 7 minutes) against oilwhirl's."""
    _name, b, w, load, _grid = CASES[0]
    grids = [(15, 91), (30, 181), (60, 361)]
    ross = _ross([_spec(b, w, load, nz, nt) for nz, nt in grids])
    ours, _t = _oilwhirl(b, w, load, short=False)
    print(f"{'grid':<10} {'e/c':>10} {'attitude [deg]':>15} {'ROSS time [s]':>14}")
    for (nz, nt), r in zip(grids, ross, strict=True):
        print(f"{nz:>3} x {nt:<5} {r['eps']:10.6f} {r['attitude']:15.4f} {r['static_s']:14.1f}")
    # ROSS converges at first order: extrapolate from the two finest grids
    eps = 2 * ross[2]["eps"] - ross[1]["eps"]
    att = 2 * ross[2]["attitude"] - ross[1]["attitude"]
    print(f"{'extrapolated':<10} {eps:10.6f} {att:15.4f}")
    print(f"{'oilwhirl':<10} {ours['eps']:10.6f} {ours['attitude']:15.4f}")
    return 0


def main() -> int:
    if "--grid-study" in sys.argv[1:]:
        return grid_study()
    specs = [_spec(b, w, load, nz, nt) for _n, b, w, load, (nz, nt) in CASES]
    ross = _ross(specs)
    failed = False
    names = ("xx", "xy", "yx", "yy")
    for (name, b, w, load, grid), r in zip(CASES, ross, strict=True):
        short = r["type"] == "short_bearing"
        ours, seconds = _oilwhirl(b, w, load, short)
        model = "short film, closed forms" if short else (
            f"finite pi-film; ROSS's grid {grid[0]} x {grid[1]}")
        print(f"\n{name} (L/D = {b.length / b.journal_diameter:.3g}, load {load:.4g} N; "
              f"{model})")
        print(f"  {'':<10} {'oilwhirl':>14} {'ROSS':>14} {'difference':>12}")
        d_eps = ours["eps"] / r["eps"] - 1
        d_att = ours["attitude"] - r["attitude"]
        print(f"  {'e/c':<10} {ours['eps']:14.6f} {r['eps']:14.6f} {100 * d_eps:+11.3f} %")
        print(f"  {'attitude':<10} {ours['attitude']:14.4f} {r['attitude']:14.4f} "
              f"{d_att:+10.3f} deg")
        worst_short = 0.0
        for what, unit in (("k", "N/m"), ("c", "N s/m")):
            scale = max(abs(v) for v in r[what])
            for label, mine, theirs in zip(names, ours[what], r[what], strict=True):
                rel = (mine - theirs) / abs(theirs) if theirs else math.inf
                worst_short = max(worst_short, abs(mine - theirs) / scale)
                print(f"  {what + label + ' [' + unit + ']':<10} {mine:14.6g} {theirs:14.6g} "
                      f"{100 * rel:+11.2f} %")
        print(f"  time per solve: oilwhirl {1e3 * seconds:.2f} ms (compiled, tables built), "
              f"ROSS {r['total_s']:.2f} s ({r['static_s']:.2f} s for the equilibrium)")
        failed |= abs(d_eps) > 0.01 or abs(d_att) > 2.0
        if short:
            failed |= abs(d_eps) > 1e-6 or worst_short > 1e-6
    print("\nwithin the limits of the module docstring" if not failed else "\nOUTSIDE the limits")
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
