"""Cross-check oilwhirl's period doublings of the unbalance response against AUTO-07p.

The forced rotor is made autonomous for AUTO-07p the usual way: two more states obey
``s' = s + W c - s (s^2 + c^2)``, ``c' = -W s + c - c (s^2 + c^2)``, whose attracting
solution is ``(s, c) = (sin W tau, cos W tau)``, and the unbalance force
``m e w^2 (cos wt, sin wt)`` is written with them. AUTO follows the periodic response
(orthogonal collocation, its own Floquet multipliers) from 300 rad/s, started from the
linearised response, and detects period doublings (PD); switched onto the period-2
branch at the first one (ISW = -1) it detects that branch's fold (LP). The rotor's
equations are the balanced ones of ``auto07p_whirl.py`` plus the forcing.

Run: ``python validation/auto07p_forced.py`` (needs ``/usr/lib/auto-07p``).
"""

from __future__ import annotations

import shutil
import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from auto07p_whirl import AUTO_DIR, FORTRAN, OMEGA_REF, _points, _run

from oilwhirl import paper_case
from oilwhirl.analyses.continuation import continue_periodic, switch_at_period_doublings
from oilwhirl.analyses.linear import linearize

START = 300.0

FORCED = (FORTRAN.replace("DOUBLE PRECISION, PARAMETER :: G = {G!r}, GRAV = {GRAV!r}",
                          "DOUBLE PRECISION, PARAMETER :: G = {G!r}, GRAV = {GRAV!r}, "
                          "EC = {EC!r}\n  DOUBLE PRECISION R2")
          .replace("""         - GRAV
END SUBROUTINE FUNC""", """         - GRAV + EC * W**2 * U(5)
  F(3) = F(3) + EC * W**2 * U(6)
  R2 = U(5)**2 + U(6)**2
  F(5) = U(5) + W * U(6) - U(5) * R2
  F(6) = -W * U(5) + U(6) - U(6) * R2
END SUBROUTINE FUNC"""))
STPNT = """SUBROUTINE STPNT(NDIM,U,PAR,T)
  IMPLICIT NONE
  INTEGER, INTENT(IN) :: NDIM
  DOUBLE PRECISION, INTENT(INOUT) :: U(NDIM), PAR(*)
  DOUBLE PRECISION, INTENT(IN) :: T
  DOUBLE PRECISION, PARAMETER :: PI = 3.141592653589793D0
  DOUBLE PRECISION PH
  ! The linearised steady response (eqs. 16-21) as the starting orbit, T in [0, 1].
  PH = 2D0 * PI * T
  PAR(1) = {W0!r}
  PAR(11) = 2D0 * PI / {W0!r}
  U(1) = {Y0!r} + {AY!r} * COS(PH) - {BY!r} * SIN(PH)
  U(2) = {Z0!r} + {AZ!r} * COS(PH) - {BZ!r} * SIN(PH)
  U(3) = -{W0!r} * ({AY!r} * SIN(PH) + {BY!r} * COS(PH))
  U(4) = -{W0!r} * ({AZ!r} * SIN(PH) + {BZ!r} * COS(PH))
  U(5) = SIN(PH)
  U(6) = COS(PH)
END SUBROUTINE STPNT
"""

CONSTANTS = """NDIM= 6, IPS= 2, IRS= {IRS}, ILP= 1, ISW= {ISW}
ICP= [1, 11]
NTST= 60, NCOL= 4, IAD= 3, ISP= 2, IPLT= 0, NBC= 0, NINT= 0
NMX= {NMX}, NPR= 1000, MXBF= 0, IID= 2, ITMX= 8, ITNW= 7, NWTN= 3, JAC= 0
EPSL= 1e-9, EPSU= 1e-9, EPSS= 1e-6
DS= {DS}, DSMIN= 1e-7, DSMAX= 0.01, IADS= 1
UZSTOP= {{1: [{LO}, {HI}]}}
"""


def _write(folder: Path, case) -> None:  # type: ignore[no-untyped-def]
    b = case.bearing
    c = b.radial_clearance
    k = b.viscosity * b.bore_radius * b.length * (b.length / c) ** 2
    lm = linearize(case, START)
    m = case.rotor.mass
    dyn = (-START**2 * (m * np.eye(2) + 2.0 * lm.added_mass) + 2j * START * lm.damping
           + 2.0 * lm.stiffness)
    x = np.linalg.solve(dyn, m * case.rotor.unbalance_eccentricity * START**2
                        * np.array([1.0, -1.0j])) / c
    eq = lm.equilibrium.journal_position / c
    w0 = START / OMEGA_REF
    head, _, rest = FORCED.partition("SUBROUTINE STPNT")
    _, _, tail = rest.partition("END SUBROUTINE STPNT")
    text = head + STPNT + tail
    values = {"G": k / (m * c * OMEGA_REF), "GRAV": case.gravity / (c * OMEGA_REF**2),
              "EC": case.rotor.unbalance_eccentricity / c, "W0": w0, "Y0": float(eq[0]),
              "Z0": float(eq[1]), "AY": float(x[0].real), "BY": float(x[0].imag),
              "AZ": float(x[1].real), "BZ": float(x[1].imag)}
    for key, value in values.items():
        text = text.replace("{" + key + "!r}", f"({float(value)!r})")
    (folder / "rotor.f90").write_text(text.replace("e-", "D-").replace("e+", "D+"))


def main() -> int:
    if not (AUTO_DIR / "cmds" / "@r").exists():
        print(f"AUTO-07p not found in {AUTO_DIR} (apt install auto-07p gfortran)")
        return 2
    case = paper_case()
    branch = continue_periodic(case, START, 1000.0)
    ours_pd = [b.speed for b in branch.bifurcations if b.kind == "period_doubling"]
    two = switch_at_period_doublings(branch, speed_min=START, speed_max=1000.0)
    ours_fold = [b.speed for s in two for b in s.bifurcations if b.kind == "fold"]
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        _write(folder, case)
        forced = _run(folder, CONSTANTS.format(IRS=0, ISW=1, NMX=400, DS=0.002,
                                               LO=0.25, HI=1.0))
        pts = _points(forced)
        pd = [(lab, par) for typ, lab, par, _ in pts if typ == 7]
        shutil.copy(folder / "s.out", folder / "s.forced")
        lp2 = []
        if pd:
            doubled = _run(folder, CONSTANTS.format(IRS=pd[0][0], ISW=-1, NMX=600,
                                                    DS=-0.002, LO=0.25, HI=1.0), "forced")
            lp2 = [par for typ, _lab, par, _ in _points(doubled) if typ == 5]
    auto_pd = [par * OMEGA_REF for _lab, par in pd]
    failures = 0
    for k, (a, o) in enumerate(zip(auto_pd, ours_pd, strict=False)):
        print(f"period doubling {k + 1}: AUTO {a:.6f} rad/s, oilwhirl {o:.6f} rad/s "
              f"(relative difference {abs(a / o - 1):.1e})")
        failures += abs(a / o - 1) > 1e-6
    if len(auto_pd) < len(ours_pd):
        print(f"AUTO found {len(auto_pd)} period doublings, oilwhirl {len(ours_pd)}")
        failures += 1
    for a, o in zip(lp2, ours_fold, strict=False):
        print(f"fold of the period-2 orbit: AUTO {a * OMEGA_REF:.6f} rad/s, oilwhirl "
              f"{o:.6f} rad/s (relative difference {abs(a * OMEGA_REF / o - 1):.1e})")
        failures += abs(a * OMEGA_REF / o - 1) > 1e-6
    if not lp2:
        print("AUTO found no fold on the period-2 branch")
        failures += 1
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
