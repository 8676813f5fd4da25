"""Oil whip of a Jeffcott rotor: oilwhirl against an independent code on the same rotor.

The independent code is Gerrit Nowald's *transient_rotordynamic*
(github.com/gerritnowald/transient_rotordynamic, MIT licence), whose
``run_Jeffcott_journal_bearing_short.py`` runs a Jeffcott rotor up through oil whip with
scipy's LSODA: a 0.1 kg disc on a 1e5 N/m shaft, 20 um of unbalance, journals of 1e-5 kg
in two short bearings (3.5 mm long, 7 mm across, 15 um clearance, 0.01 Pa s), from rest
to 700 Hz in 2 s. Its film is van de Vrande's short bearing (2001), whose cavitation
boundary moves with the squeeze velocity; oilwhirl's is the paper's pi-film. The script
runs the reference's own module (``TR_DIR``, the repository; ``TR_PYTHON``, an
interpreter with numpy, scipy and numba: a scratch environment, never oilwhirl's) with its
shaft damping set to 0 (oilwhirl's Jeffcott shaft has none), then oilwhirl's Jeffcott
rotor on the same parameters and ramp, and prints the disc's dominant subsynchronous
frequency and amplitude in 0.08 s windows (Hann, zero-padded eightfold), side by side.

Run: ``python validation/transient_rotordynamic_whip.py``. Its output is quoted in
README.md. It exits non-zero if the locked whip frequencies above 3000 rad/s differ by
more than 2 %.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap

import numpy as np

from oilwhirl import Bearing, Case, Rotor, hopf_point, simulate

TR_DIR = os.environ.get("TR_DIR", "/work/.mirror/gerritnowald+transient_rotordynamic/repo")
TR_PYTHON = os.environ.get("TR_PYTHON", "/tmp/rossenv/bin/python")
RATE = 2 * np.pi * 700 / 2  # rad/s^2: 700 Hz in 2 s, the reference's ramp
C = 15e-6

REFERENCE = textwrap.dedent("""
    import json, subprocess, sys, types
    import numpy as np
    from scipy.integrate import solve_ivp
    from scipy.linalg import block_diag
    from numba import njit
    source = subprocess.run(["git", "-C", sys.argv[1], "show", "HEAD:rotordynamic.py"],
                            capture_output=True, text=True, check=True).stdout
    rd = types.ModuleType("rotordynamic")
    exec(compile(source, "rotordynamic.py", "exec"), rd.__dict__)
    g, m, mj, eps, cs, d = 9.81, 0.1, 1e-5, 0.1 * 2e-5, 1e5, 0.0
    BB, DB, CB, eta, tmax = 3.5e-3, 7e-3, 15e-6, 1e-2, 2.0
    arot = 2 * np.pi * 700 / tmax
    M = np.diag([mj, m, mj, m]); O = np.array([[1, -1], [-1, 1]])
    A, Minv = rd.state_space(M, block_diag(d * O, d * O), block_diag(cs * O, cs * O))
    gvec = g * np.hstack((np.zeros(4), 0, 0, 1, 1))
    bearing, unbalance = rd.bearing_journal_short, rd.unbalance_const_acc
    @njit
    def rotor(t, q):
        qB = np.zeros(6); qB[0:4] = [q[0], q[2], q[4], q[6]]; qB[4] = arot * t
        FB = bearing(qB, BB, DB, CB, eta)
        FU = unbalance(t, eps, arot)
        qd = A @ q - gvec; qd[4:] += Minv @ np.array([2 * FB[0], FU[0], 2 * FB[1], FU[1]])
        return qd
    res = solve_ivp(rotor, [0, tmax], np.zeros(8) + 1e-10,
                    t_eval=np.linspace(0, tmax, 200001), rtol=1e-6, atol=1e-6,
                    method="LSODA")
    print(json.dumps({"t": res.t.tolist(), "z": res.y[3].tolist()}))
""")


def windows(t: np.ndarray, z: np.ndarray, speed: np.ndarray, window: float = 0.08,
            pad: int = 8) -> list[tuple[float, float, float]]:
    """(mean speed, dominant frequency in 0.1-0.8 x, its amplitude in clearances)."""
    dt = float(t[1] - t[0])
    n = round(window / dt)
    out = []
    for a in range(0, t.size - n, n):
        seg = z[a:a + n] - z[a:a + n].mean()
        hann = np.hanning(n)
        spec = 2 * np.abs(np.fft.rfft(seg * hann, pad * n)) / hann.sum()
        f = np.fft.rfftfreq(pad * n, dt) * 2 * np.pi
        s = float(speed[a:a + n].mean())
        band = np.flatnonzero((f > 0.1 * s) & (f < 0.8 * s))
        k = band[np.argmax(spec[band])]
        out.append((s, float(f[k]), float(spec[k] / C)))
    return out


def main() -> int:
    run = subprocess.run([TR_PYTHON, "-c", REFERENCE, TR_DIR], capture_output=True,
                         text=True, check=False)
    if run.returncode != 0:
        sys.exit(f"the reference failed ({TR_PYTHON}, {TR_DIR}):\n{run.stderr[-2000:]}")
    ref = json.loads(run.stdout.strip().splitlines()[-1])
    t_ref, z_ref = np.asarray(ref["t"]), np.asarray(ref["z"])
    reference = windows(t_ref, z_ref, RATE * t_ref)
    case = Case(rotor=Rotor(model="jeffcott", mass=0.1, journal_mass=5e-6,
                            shaft_stiffness=1e5, unbalance_eccentricity=2e-5),
                bearing=Bearing(journal_diameter=7e-3, length=3.5e-3, radial_clearance=C,
                                viscosity=1e-2), name="transient_rotordynamic's Jeffcott")
    start = float(RATE * t_ref[1])
    sim = simulate(case, start, t_end=2.0 - t_ref[1], acceleration=RATE, output_dt=1e-5)
    ours = windows(sim.t, sim.station_position[:, 0, 1], start + RATE * sim.t)  # type: ignore[index]
    print(f"oilwhirl's Hopf point {hopf_point(case).hopf_speed:.1f} rad/s; sqrt(k/m) = 1000 "
          "rad/s")
    print(f"{'speed':>8} | {'reference: whirl':>17} {'amp/c':>7} | {'oilwhirl: whirl':>16} "
          f"{'amp/c':>7}")
    worst = 0.0
    for (s, f_r, a_r), (_s, f_o, a_o) in zip(reference, ours, strict=False):
        print(f"{s:8.0f} | {f_r:17.1f} {a_r:7.2f} | {f_o:16.1f} {a_o:7.2f}")
        if s > 3000.0:
            worst = max(worst, abs(f_o / f_r - 1))
    print(f"locked whip frequency above 3000 rad/s: largest difference {worst:.1%}")
    return 0 if worst <= 0.02 else 1


if __name__ == "__main__":
    raise SystemExit(main())
