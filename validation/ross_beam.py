"""Cross-check oilwhirl's beam rotors against ROSS, the Python rotordynamics library.

ROSS (``pip install ross-rotordynamics`` into a scratch environment, never beside
oilwhirl; with ``plotly<6``, which ROSS 2.3 imports) builds its own Timoshenko shaft
elements, discs and bearings. The same rotors are built in both, and ROSS's damped
natural frequencies and logarithmic decrements are compared with oilwhirl's:

1. a steel shaft of 6 elements with two discs in anisotropic undamped linear supports,
   at rest and at 400 rad/s (gyroscopic moments): oilwhirl's assembled matrices
   (:mod:`oilwhirl.systems.beam_matrices`) with the supports added;
2. a stepped hollow shaft of 12 elements and a disc in damped linear supports, at rest
   and at 1000 rad/s;
3. oilwhirl's example beam rotor (``oilwhirl init --rotor beam``) in its nonlinear short
   films at 800 rad/s: oilwhirl's :func:`~oilwhirl.modes` linearises the films at the
   static equilibrium inside its own equations; ROSS gets those films' stiffness and
   damping (8 coefficients per bearing) as its bearings' and solves its own model.

ROSS's axes are ``x`` = oilwhirl's ``y``, ``y`` = oilwhirl's ``z``, ``z`` the shaft's axis;
its shafts carry axial and torsional degrees of freedom too, whose modes oilwhirl has
not: each oilwhirl frequency is compared with ROSS's nearest.

Run: ``python validation/ross_beam.py`` with ``ROSS_PYTHON`` pointing at the scratch
environment's interpreter (default ``/tmp/rossenv/bin/python``). It prints the table
quoted in README.md and exits non-zero if a frequency or log decrement differs by more
than 1e-6 (relative; 1e-6 absolute for log decrements near zero).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from dataclasses import replace
from typing import Any

import numpy as np

from oilwhirl import find_equilibrium, modes
from oilwhirl.films.force import film_scale, shell_force_jacobian
from oilwhirl.model.beam import Disc, ShaftSection
from oilwhirl.model.case import beam_case
from oilwhirl.systems.beam_matrices import assemble

ROSS_PYTHON = os.environ.get("ROSS_PYTHON", "/tmp/rossenv/bin/python")
TOLERANCE = 1e-6

ROSS_SIDE = textwrap.dedent("""
    import json, sys, warnings
    warnings.filterwarnings("ignore")
    import numpy as np
    import ross as rs
    out = []
    for spec in json.load(sys.stdin):
        material = rs.Material(name="m", rho=spec["rho"], E=spec["E"], G_s=spec["G"])
        shaft = [rs.ShaftElement(L=e["L"], idl=e["id"], odl=e["od"], material=material,
                                 shear_effects=True, rotary_inertia=True, gyroscopic=True)
                 for e in spec["elements"]]
        discs = [rs.DiskElement(n=d["node"], m=d["m"], Id=d["Id"], Ip=d["Ip"])
                 for d in spec["discs"]]
        bearings = [rs.BearingElement(n=b["node"], scale_factor=1,
                                      **{"cxx": 0.0, **b["coefficients"]})
                    for b in spec["bearings"]]
        rotor = rs.Rotor(shaft, discs, bearings)
        found = []
        for speed in spec["speeds"]:
            m = rotor.run_modal(speed, num_modes=2 * spec["modes"] + 12)
            found.append({"wd": np.asarray(m.wd).tolist(),
                          "log_dec": np.asarray(m.log_dec).tolist()})
        out.append(found)
    json.dump(out, sys.stdout)
""")


def _ross(specs: list[dict[str, Any]]) -> list[list[dict[str, list[float]]]]:
    run = subprocess.run([ROSS_PYTHON, "-c", ROSS_SIDE], input=json.dumps(specs),
                         capture_output=True, text=True, check=False)
    if run.returncode != 0:
        sys.exit(f"ROSS failed ({ROSS_PYTHON}):\n{run.stderr[-2000:]}")
    return json.loads(run.stdout.strip().splitlines()[-1])


def _eigen(m: np.ndarray, c: np.ndarray, k: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    n = m.shape[0]
    a = np.block([[np.zeros((n, n)), np.eye(n)],
                  [-np.linalg.solve(m, k), -np.linalg.solve(m, c)]])
    lam = np.linalg.eigvals(a)
    lam = lam[lam.imag > 1e-6 * np.abs(lam)]
    lam = lam[np.argsort(lam.imag)]
    return lam.imag, -2.0 * np.pi * lam.real / lam.imag


def _spec(sections: list[tuple[ShaftSection, int]], discs: list[Disc],
          bearings: list[tuple[int, dict[str, float]]], speeds: list[float],
          modes_wanted: int) -> dict[str, Any]:
    s0 = sections[0][0]
    elements = [{"L": s.length / s.elements, "id": s.inner_diameter, "od": s.outer_diameter}
                for s, _n in sections for _ in range(s.elements)]
    return {"rho": s0.density, "E": s0.young_modulus, "G": s0.shear_modulus,
            "elements": elements,
            "discs": [{"node": d.node, "m": d.mass, "Id": d.diametral_inertia,
                       "Ip": d.polar_inertia} for d in discs],
            "bearings": [{"node": node, "coefficients": coef} for node, coef in bearings],
            "speeds": speeds, "modes": modes_wanted}


def _linear_supported(sections: tuple[ShaftSection, ...], discs: tuple[Disc, ...],
                      bearings: list[tuple[int, dict[str, float]]], speed: float
                      ) -> tuple[np.ndarray, np.ndarray]:
    """oilwhirl's matrices of the shaft (no reduction) with ROSS-style linear supports."""
    m, k, g, _x = assemble(sections, discs)
    c = speed * g
    for node, coef in bearings:
        y, z = 4 * node, 4 * node + 1
        k[y, y] += coef.get("kxx", 0.0)
        k[z, z] += coef.get("kyy", 0.0)
        k[y, z] += coef.get("kxy", 0.0)
        k[z, y] += coef.get("kyx", 0.0)
        c[y, y] += coef.get("cxx", 0.0)
        c[z, z] += coef.get("cyy", 0.0)
        c[y, z] += coef.get("cxy", 0.0)
        c[z, y] += coef.get("cyx", 0.0)
    return _eigen(m, c, k)


def _compare(label: str, ours: tuple[np.ndarray, np.ndarray], ross: dict[str, list[float]],
             count: int) -> float:
    wd, ld = ours
    r_wd, r_ld = np.asarray(ross["wd"]), np.asarray(ross["log_dec"])
    worst = 0.0
    for f, d in zip(wd[:count], ld[:count], strict=True):
        j = int(np.argmin(np.abs(r_wd - f)))
        df = abs(r_wd[j] - f) / f
        dd = abs(r_ld[j] - d) / max(abs(d), 1.0)
        worst = max(worst, df, dd)
        print(f"  {label:<34} {f:14.6f} {r_wd[j]:14.6f} {df:9.1e}   {d:10.6f} {r_ld[j]:10.6f} "
              f"{dd:9.1e}")
    return worst


def main() -> int:
    steel = {"density": 7810.0, "young_modulus": 211e9, "shear_modulus": 81.2e9}
    rig = ShaftSection(length=1.5, outer_diameter=0.05, elements=6, **steel)
    rig_discs = (Disc(node=2, mass=32.59, diametral_inertia=0.178, polar_inertia=0.329),
                 Disc(node=4, mass=32.59, diametral_inertia=0.178, polar_inertia=0.329))
    rig_bearings = [(0, {"kxx": 1e6, "kyy": 0.8e6}), (6, {"kxx": 1e6, "kyy": 0.8e6})]
    stepped = (ShaftSection(length=0.2, outer_diameter=0.04, elements=3, **steel),
               ShaftSection(length=0.4, outer_diameter=0.06, inner_diameter=0.02,
                            elements=6, **steel),
               ShaftSection(length=0.2, outer_diameter=0.04, elements=3, **steel))
    stepped_discs = (Disc(node=6, mass=12.0, diametral_inertia=0.06, polar_inertia=0.11),)
    damped = {"kxx": 2e7, "kyy": 1.5e7, "kxy": 0.0, "kyx": 0.0, "cxx": 2000.0,
              "cyy": 1500.0}
    stepped_bearings = [(0, damped), (12, damped)]

    case = replace(beam_case(), rotor=replace(beam_case().rotor, retained_modes=0))
    speed = 800.0
    eq = find_equilibrium(case, speed)
    film_bearings = []
    for b, state in zip(case.bearings, eq.bearings, strict=True):
        k0, cl, film = film_scale(b)
        d = np.asarray(state["relative_position"])
        _fy, _fz, kf, bf = shell_force_jacobian(d[0], d[1], 0.0, 0.0, speed, k0, cl, film, 0)
        film_bearings.append((int(b.node), {  # type: ignore[arg-type]
            "kxx": kf[0, 0], "kxy": kf[0, 1], "kyx": kf[1, 0], "kyy": kf[1, 1],
            "cxx": bf[0, 0], "cxy": bf[0, 1], "cyx": bf[1, 0], "cyy": bf[1, 1]}))
    specs = [_spec([(rig, 6)], list(rig_discs), rig_bearings, [0.0, 400.0], 8),
             _spec([(s, s.elements) for s in stepped], list(stepped_discs),
                   stepped_bearings, [0.0, 1000.0], 8),
             _spec([(s, s.elements) for s in case.shafts], list(case.discs),
                   film_bearings, [speed], 10)]
    ross = _ross(specs)
    print(f"{'rotor, speed':<36} {'oilwhirl wd':>14} {'ROSS wd':>14} {'rel':>9}   "
          f"{'oilwhirl ld':>10} {'ROSS ld':>10} {'diff':>9}")
    worst = 0.0
    for w, found in zip([0.0, 400.0], ross[0], strict=True):
        worst = max(worst, _compare(f"two discs, {w:g} rad/s",
                                    _linear_supported((rig,), rig_discs, rig_bearings, w),
                                    found, 6))
    for w, found in zip([0.0, 1000.0], ross[1], strict=True):
        worst = max(worst, _compare(f"stepped hollow, {w:g} rad/s",
                                    _linear_supported(stepped, stepped_discs,
                                                      stepped_bearings, w), found, 6))
    ma = modes(case, speed)
    worst = max(worst, _compare(f"example in its films, {speed:g} rad/s",
                                (ma.natural_frequencies, ma.log_decrements), ross[2][0], 6))
    print(f"largest difference {worst:.2e} (tolerance {TOLERANCE:g})")
    return 0 if worst <= TOLERANCE else 1


if __name__ == "__main__":
    raise SystemExit(main())
