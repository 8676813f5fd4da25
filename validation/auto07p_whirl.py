"""Cross-check oilwhirl's Hopf point and whirl limit cycles against AUTO-07p.

AUTO-07p (Doedel et al.; Debian package ``auto-07p``, with ``gfortran``) is an
established continuation package that knows nothing of bearings: it is handed the
balanced rotor's equations of motion (the paper's short pi-film, eqs. 2 and 7-9,
written out again in Fortran below, independently of oilwhirl's numba kernels) and
follows the equilibrium in speed to its Hopf point (HB), then the periodic orbits born
there by orthogonal collocation with its own Floquet multipliers, detecting folds (LP).

Run: ``python validation/auto07p_whirl.py`` (needs ``/usr/lib/auto-07p``). It prints
AUTO's Hopf speeds and cycle folds beside oilwhirl's, and the periods of the cycles at a
few speeds, and exits non-zero if they differ by more than the stated tolerances. Its
output is quoted in README.md. Uses AUTO's command-mode scripts (``@r``), not its Python
driver, which predates numpy 2.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from oilwhirl import paper_case
from oilwhirl.analyses.equilibrium import find_equilibrium
from oilwhirl.analyses.hopf import hopf_point
from oilwhirl.analyses.whirl import continue_whirl

AUTO_DIR = Path(os.environ.get("AUTO_DIR", "/usr/lib/auto-07p"))
OMEGA_REF = 1000.0  # rad/s: AUTO's time is OMEGA_REF t, its parameter PAR(1) = w / OMEGA_REF

FORTRAN = """
SUBROUTINE FUNC(NDIM,U,ICP,PAR,IJAC,F,DFDU,DFDP)
  IMPLICIT NONE
  INTEGER, INTENT(IN) :: NDIM, ICP(*), IJAC
  DOUBLE PRECISION, INTENT(IN) :: U(NDIM), PAR(*)
  DOUBLE PRECISION, INTENT(OUT) :: F(NDIM)
  DOUBLE PRECISION, INTENT(INOUT) :: DFDU(NDIM,NDIM), DFDP(NDIM,*)
  DOUBLE PRECISION, PARAMETER :: PI = 3.141592653589793D0
  DOUBLE PRECISION, PARAMETER :: G = {G!r}, GRAV = {GRAV!r}
  DOUBLE PRECISION EPS, S, NY, NZ, TY, TZ, AL, BE, A, B, CC, VN, VT, W
  ! State: X = q / c, V = v / (c OMEGA_REF), time OMEGA_REF t; PAR(1) = w / OMEGA_REF.
  ! Journal force of both films: -2 [K w (alpha n + beta t) + K/c (P n + Q t)]
  ! (the paper's eqs. 8-9 with the sign of the force on the journal), over m c W^2.
  W = PAR(1)
  EPS = SQRT(U(1)**2 + U(2)**2)
  NY = U(1) / EPS
  NZ = U(2) / EPS
  TY = -NZ
  TZ = NY
  S = 1D0 - EPS**2
  AL = EPS**2 / S**2
  BE = -PI * EPS / (4D0 * S**1.5D0)
  A = PI * (1D0 + 2D0 * EPS**2) / (2D0 * S**2.5D0)
  B = -2D0 * EPS / S**2
  CC = PI / (2D0 * S**1.5D0)
  VN = U(3) * NY + U(4) * NZ
  VT = U(3) * TY + U(4) * TZ
  F(1) = U(3)
  F(2) = U(4)
  F(3) = -2D0 * G * (W * (AL * NY + BE * TY) + (A * VN + B * VT) * NY + (B * VN + CC * VT) * TY)
  F(4) = -2D0 * G * (W * (AL * NZ + BE * TZ) + (A * VN + B * VT) * NZ + (B * VN + CC * VT) * TZ) &
         - GRAV
END SUBROUTINE FUNC

SUBROUTINE STPNT(NDIM,U,PAR,T)
  IMPLICIT NONE
  INTEGER, INTENT(IN) :: NDIM
  DOUBLE PRECISION, INTENT(INOUT) :: U(NDIM), PAR(*)
  DOUBLE PRECISION, INTENT(IN) :: T
  PAR(1) = {W0!r}
  U(1) = {Y0!r}
  U(2) = {Z0!r}
  U(3) = 0D0
  U(4) = 0D0
END SUBROUTINE STPNT

SUBROUTINE BCND
END SUBROUTINE BCND
SUBROUTINE ICND
END SUBROUTINE ICND
SUBROUTINE FOPT
END SUBROUTINE FOPT
SUBROUTINE PVLS
END SUBROUTINE PVLS
"""

EQUILIBRIA = """NDIM= 4, IPS= 1, IRS= 0, ILP= 1
ICP= [1]
NTST= 50, NCOL= 4, IAD= 3, ISP= 1, ISW= 1, IPLT= 0, NBC= 0, NINT= 0
NMX= 400, NPR= 400, MXBF= 0, IID= 2, ITMX= 8, ITNW= 7, NWTN= 3, JAC= 0
EPSL= 1e-10, EPSU= 1e-10, EPSS= 1e-8
DS= 0.005, DSMIN= 1e-6, DSMAX= 0.02, IADS= 1
UZSTOP= {{1: [{LO}, {HI}]}}
"""

CYCLES = """NDIM= 4, IPS= 2, IRS= {IRS}, ILP= 1
ICP= [1, 11]
NTST= 80, NCOL= 4, IAD= 3, ISP= 2, ISW= 1, IPLT= 0, NBC= 0, NINT= 0
NMX= {NMX}, NPR= 1000, MXBF= 0, IID= 2, ITMX= 8, ITNW= 7, NWTN= 3, JAC= 0
EPSL= 1e-9, EPSU= 1e-9, EPSS= 1e-6
DS= 0.002, DSMIN= 1e-7, DSMAX= 0.02, IADS= 1
UZSTOP= {{1: [{LO}, {HI}]}}
"""


def _write(folder: Path, case, speed0: float) -> None:
    b = case.bearing
    k = b.viscosity * b.bore_radius * b.length * (b.length / b.radial_clearance) ** 2
    g = k / (case.rotor.mass * b.radial_clearance * OMEGA_REF)
    grav = case.gravity / (b.radial_clearance * OMEGA_REF**2)
    eq = find_equilibrium(case, speed0).journal_position / b.radial_clearance
    (folder / "rotor.f90").write_text(FORTRAN.format(G=g, GRAV=grav, W0=speed0 / OMEGA_REF,
                                                     Y0=float(eq[0]), Z0=float(eq[1]))
                                      .replace("'", "D0").replace("e-", "D-")
                                      .replace("e+", "D+"))


def _run(folder: Path, constants: str, restart: str | None = None) -> str:
    (folder / "c.rotor").write_text(constants)
    env = dict(os.environ, AUTO_DIR=str(AUTO_DIR), PATH=f"{AUTO_DIR}/cmds:{os.environ['PATH']}")
    args = ["sh", str(AUTO_DIR / "cmds" / "@r"), "rotor"]
    if restart:
        shutil.copy(folder / f"s.{restart}", folder / "s.rotor")
    out = subprocess.run(args, cwd=folder, env=env, capture_output=True, text=True,
                         timeout=600, check=False)
    if out.returncode != 0 or not (folder / "fort.7").exists():
        raise RuntimeError(f"AUTO failed: {out.stdout[-2000:]}{out.stderr[-2000:]}")
    for name, new in (("fort.7", "b"), ("fort.8", "s"), ("fort.9", "d")):
        shutil.move(folder / name, folder / f"{new}.out")
    return (folder / "b.out").read_text()


def _points(bfile: str) -> list[tuple[int, int, float, list[float]]]:
    """(type, label, PAR(1), rest of the row) of each printed point of a b-file."""
    rows = []
    for line in bfile.splitlines():
        parts = line.split()
        if len(parts) < 6 or parts[0] in ("0",) or not re.fullmatch(r"-?\d+", parts[0]):
            continue
        try:
            values = [float(p.replace("D", "E")) for p in parts[4:]]
        except ValueError:
            continue
        rows.append((int(parts[2]), int(parts[3]), values[0], values[1:]))
    return rows


def _periods(pts: list[tuple[int, int, float, list[float]]], ours: object
             ) -> dict[float, tuple[float, float]]:
    """The cycle's period at 1200, 1000 and 600 rad/s: AUTO's (its last column, in its
    time, interpolated along the monotone branch) against oilwhirl's."""
    w = np.array([par for _t, _l, par, _r in pts]) * OMEGA_REF
    period = np.array([row[-1] for _t, _l, _p, row in pts]) / OMEGA_REF
    out = {}
    for speed in (1200.0, 1000.0, 600.0):
        k = int(np.flatnonzero((w[:-1] - speed) * (w[1:] - speed) <= 0)[0])
        t_auto = float(np.interp(speed, w[k:k + 2][::-1], period[k:k + 2][::-1]))
        order = np.argsort(ours.speeds[1:])
        t_ours = float(np.interp(speed, ours.speeds[1:][order], ours.periods[1:][order]))
        out[speed] = (t_auto, t_ours)
    return out


def cross_check(mass: float) -> dict[str, Any]:
    case = paper_case().replace_path("rotor.mass", mass).replace_path(
        "rotor.unbalance_eccentricity", 0.0)
    hp = hopf_point(case)
    ours = continue_whirl(case, hopf=hp, max_eccentricity_ratio=0.8)
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        w0 = 0.9 * hp.hopf_speed
        _write(folder, case, w0)
        equilibria = _run(folder, EQUILIBRIA.format(LO=0.1, HI=3.0))
        hb = [(lab, par) for typ, lab, par, _ in _points(equilibria) if typ == 3]
        if not hb:
            raise RuntimeError("AUTO found no Hopf point")
        label, w_hb = hb[0]
        shutil.copy(folder / "s.out", folder / "s.hb")
        cycles = _run(folder, CYCLES.format(IRS=label, NMX=300, LO=0.05, HI=3.0), "hb")
        pts = _points(cycles)
    # AUTO's point types: 3 a Hopf point of equilibria, 5 a fold of periodic orbits.
    lp = [par * OMEGA_REF for typ, _lab, par, _ in pts if typ == 5]
    # The cycles that AUTO computed below oilwhirl's last point (e/c 0.8): where the
    # branch went, for the record.
    result_lowest = min(par for _typ, _lab, par, _ in pts) * OMEGA_REF
    return {"mass": mass, "hopf_auto": w_hb * OMEGA_REF, "hopf_oilwhirl": hp.hopf_speed,
              "fold_auto": lp[0] if lp else None, "fold_oilwhirl": ours.fold_speed,
              "lowest_speed_auto": result_lowest,
              "periods": _periods(pts, ours) if mass < 1 else {},
              "lowest_speed_oilwhirl": float(ours.speeds.min())}


def main() -> int:
    if not (AUTO_DIR / "cmds" / "@r").exists():
        print(f"AUTO-07p not found in {AUTO_DIR} (apt install auto-07p gfortran)")
        return 2
    failures = 0
    for mass in (0.78, 30.0):
        r = cross_check(mass)
        rel = abs(r["hopf_auto"] / r["hopf_oilwhirl"] - 1)
        print(f"m = {mass:g} kg: Hopf speed AUTO {r['hopf_auto']:.6f} rad/s, oilwhirl "
              f"{r['hopf_oilwhirl']:.6f} rad/s (relative difference {rel:.1e})")
        failures += rel > 1e-6
        fa, fo = r["fold_auto"], r["fold_oilwhirl"]
        if fa is not None and fo is not None:
            print(f"  fold of cycles: AUTO {fa:.6f} rad/s, oilwhirl {fo:.6f} rad/s "
                  f"(relative difference {abs(fa / fo - 1):.1e})")
            failures += abs(fa / fo - 1) > 1e-6
        elif fa is None and fo is None:
            print("  no fold of cycles in either")
        else:
            print(f"  fold of cycles: AUTO {fa}, oilwhirl {fo}: they disagree")
            failures += 1
        for speed, (ta, to) in r["periods"].items():
            print(f"  period of the cycle at {speed:g} rad/s: AUTO {ta * 1e3:.6f} ms, "
                  f"oilwhirl {to * 1e3:.6f} ms (relative difference {abs(ta / to - 1):.1e}, "
                  "both interpolated between branch points)")
            failures += abs(ta / to - 1) > 1e-3
        print(f"  AUTO followed the cycles down to {r['lowest_speed_auto']:.1f} rad/s, "
              f"oilwhirl (to e/c 0.8) to {r['lowest_speed_oilwhirl']:.1f} rad/s")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
