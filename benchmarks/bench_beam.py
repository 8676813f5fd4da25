"""Benchmark: a 20-element beam rotor in two short bearings (issue 18's speed goals).

The rotor is oilwhirl's example beam rotor (``oilwhirl init --rotor beam``) cut into 20
elements, its disc at node 10, reduced to the journals and 8 shaft modes (24 states).
Goals: ``modes`` over 200 speeds < 0.5 s; a 10 s transient < 5 s; one Floquet analysis
(Newton's shooting to convergence) < 50 ms; a 24 s run-up < 10 s.

Baselines, measured in the same run:
- the modes: ROSS (``ROSS_PYTHON``, a scratch environment with ``ross-rotordynamics``;
  skipped if absent) solving the same rotor, unreduced, with the films' stiffness and
  damping at each speed as its bearings' (its own ``run_modal``, timed inside its
  process, the films' coefficients handed to it precomputed);
- the transient: scipy's LSODA with oilwhirl's compiled right-hand side and Jacobian,
  over the first second of the same run at the same tolerances;
- the Floquet analysis: the same on the paper's rigid rotor (4 states), and the same
  rotor with dp5 instead of the DOP853 that "auto" takes on a beam rotor.
Medians of repeated runs; the ratios are what to quote (the machine is shared).

Run: ``python benchmarks/bench_beam.py`` (``--quick``: one round each).
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import textwrap
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

from oilwhirl import find_equilibrium, floquet, modes, paper_case, run_up, simulate
from oilwhirl.films.force import film_scale, shell_force_jacobian
from oilwhirl.model.case import beam_case
from oilwhirl.systems.rigid import system_for

ROSS_PYTHON = os.environ.get("ROSS_PYTHON", "/tmp/rossenv/bin/python")
SPEEDS = np.linspace(100.0, 2500.0, 200)


def beam_rotor():  # type: ignore[no-untyped-def]
    case = beam_case()
    return replace(case, shafts=(replace(case.shafts[0], elements=20),),
                   discs=(replace(case.discs[0], node=10),),
                   bearings=(replace(case.bearings[0], node=0),
                             replace(case.bearings[1], node=20)),
                   name="20-element beam rotor")


def _median(f, rounds: int) -> float:  # type: ignore[no-untyped-def]
    times = []
    for _ in range(rounds):
        start = time.perf_counter()
        f()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


ROSS_TIMED = textwrap.dedent("""
    import json, sys, time, warnings
    warnings.filterwarnings("ignore")
    import ross as rs
    spec = json.load(sys.stdin)
    steel = rs.Material(name="s", rho=spec["rho"], E=spec["E"], G_s=spec["G"])
    shaft = [rs.ShaftElement(L=spec["L"], idl=0.0, odl=spec["od"], material=steel,
                             shear_effects=True, rotary_inertia=True, gyroscopic=True)
             for _ in range(spec["elements"])]
    disc = [rs.DiskElement(n=spec["disc"]["node"], m=spec["disc"]["m"],
                           Id=spec["disc"]["Id"], Ip=spec["disc"]["Ip"])]
    start = time.perf_counter()
    for speed, coefficients in zip(spec["speeds"], spec["films"]):
        bearings = [rs.BearingElement(n=node, scale_factor=1, **c)
                    for node, c in zip(spec["nodes"], coefficients)]
        rs.Rotor(shaft, disc, bearings).run_modal(speed, num_modes=12)
    print(json.dumps({"seconds": time.perf_counter() - start}))
""")


def ross_modes_time(case) -> float | None:  # type: ignore[no-untyped-def]
    if not Path(ROSS_PYTHON).exists():
        return None
    films = []
    for w in SPEEDS:
        eq = find_equilibrium(case, float(w))
        per = []
        for b, state in zip(case.bearings, eq.bearings, strict=True):
            k0, c, film = film_scale(b)
            d = np.asarray(state["relative_position"])
            _fy, _fz, k, bm = shell_force_jacobian(d[0], d[1], 0.0, 0.0, float(w), k0, c,
                                                   film, 0)
            per.append({"kxx": k[0, 0], "kxy": k[0, 1], "kyx": k[1, 0], "kyy": k[1, 1],
                        "cxx": bm[0, 0], "cxy": bm[0, 1], "cyx": bm[1, 0],
                        "cyy": bm[1, 1]})
        films.append(per)
    s, d = case.shafts[0], case.discs[0]
    spec = {"rho": s.density, "E": s.young_modulus, "G": s.shear_modulus,
            "L": s.length / s.elements, "od": s.outer_diameter, "elements": s.elements,
            "disc": {"node": d.node, "m": d.mass, "Id": d.diametral_inertia,
                     "Ip": d.polar_inertia},
            "nodes": [b.node for b in case.bearings], "speeds": SPEEDS.tolist(),
            "films": films}
    run = subprocess.run([ROSS_PYTHON, "-c", ROSS_TIMED], input=json.dumps(spec),
                         capture_output=True, text=True, check=False)
    if run.returncode != 0:
        print(f"  (ROSS failed: {run.stderr.strip().splitlines()[-1]})")
        return None
    return float(json.loads(run.stdout.strip().splitlines()[-1])["seconds"])


def lsoda_seconds(case, speed: float, t_end: float) -> float:  # type: ignore[no-untyped-def]
    system = system_for(case)
    eqs, p = system.equations(), system.parameters(speed)
    eq = find_equilibrium(case, speed)
    y0 = np.r_[system.static_state(eq), np.zeros(system.size // 2)]
    atol, _w, _e = system.error_control(speed, 1e-6)

    def f(t: float, y: np.ndarray) -> np.ndarray:
        out = np.empty(y.size)
        eqs.rhs(t, np.ascontiguousarray(y), p, out)
        return out

    def jac(t: float, y: np.ndarray) -> np.ndarray:
        out, dfdt = np.empty((y.size, y.size)), np.empty(y.size)
        eqs.jacobian(t, np.ascontiguousarray(y), p, out, dfdt)
        return out

    start = time.perf_counter()
    solve_ivp(f, (0.0, t_end), y0, method="LSODA", jac=jac, rtol=1e-6, atol=atol)
    return time.perf_counter() - start


def main() -> None:
    rounds = 1 if "--quick" in sys.argv else 3
    case = beam_rotor()
    n = system_for(case).size
    modes(case, 800.0)
    simulate(case, 800.0, t_end=0.01)
    floquet(case, 800.0)
    floquet(paper_case(), 800.0)
    t_modes = _median(lambda: [modes(case, float(w)) for w in SPEEDS], rounds)
    t_ross = ross_modes_time(case)
    t_sim = _median(lambda: simulate(case, 800.0, t_end=10.0), rounds)
    t_sim1 = _median(lambda: simulate(case, 800.0, t_end=1.0), rounds)
    t_lsoda = lsoda_seconds(case, 800.0, 1.0)
    t_floquet = _median(lambda: floquet(case, 800.0), max(rounds, 5))
    floquet(case, 800.0, method="dp5")
    t_floquet_dp5 = _median(lambda: floquet(case, 800.0, method="dp5"), max(rounds, 5))
    t_paper = _median(lambda: floquet(paper_case(), 800.0), max(rounds, 5))
    t_runup = _median(lambda: run_up(case, 700.0, 1900.0, 50.0, bins=40), 1)
    print(f"{case.name}: {n} states (journals and 8 modes), medians of {rounds}")
    print(f"  modes at 200 speeds           {t_modes:8.3f} s   goal < 0.5 s"
          + ("" if t_ross is None else
             f"; ROSS run_modal on the same rotor {t_ross:.2f} s, ratio "
             f"{t_modes / t_ross:.3f}"))
    print(f"  10 s transient at 800 rad/s   {t_sim:8.3f} s   goal < 5 s; 1 s: {t_sim1:.3f} s "
          f"against scipy LSODA (compiled f and J) {t_lsoda:.2f} s, ratio "
          f"{t_sim1 / t_lsoda:.3f}")
    print(f"  Floquet at 800 rad/s          {1e3 * t_floquet:8.1f} ms  goal < 50 ms; the "
          f"paper's rotor {1e3 * t_paper:.1f} ms, ratio {t_floquet / t_paper:.1f}; "
          f"dp5 instead of auto's DOP853 {1e3 * t_floquet_dp5:.1f} ms, ratio "
          f"{t_floquet / t_floquet_dp5:.2f}")
    print(f"  24 s run-up 700-1900 rad/s    {t_runup:8.2f} s   goal < 10 s (oil whip from "
          "about 1050 rad/s on, e/c up to 0.996)")


if __name__ == "__main__":
    main()
