"""Results of statics: the equilibrium and its locus against speed.

Frozen result types only: the analyses (:mod:`oilwhirl.analyses`) compute them, drawing
and files read them.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from oilwhirl.model.case import Case
from oilwhirl.results.base import ComparableResult

if TYPE_CHECKING:
    pass

__all__ = ["Equilibrium", "EquilibriumLocus"]


@dataclass(frozen=True, eq=False)
class Equilibrium(ComparableResult):
    """Static equilibrium of one case at one speed.

    Attributes
    ----------
    case : Case
    speed : float
        rad/s.
    journal_position : ndarray, shape (2,)
        q_JEQ (y, z), m.
    shell_position : ndarray, shape (2,)
        q_BEQ = -kp q_JEQ (y, z), m.
    relative_position : ndarray, shape (2,)
        d = q_J - q_B, m: what the film sees.
    eccentricity_ratio : float
        |d| / c.
    attitude_angle_deg : float or None
        Angle from the static load to the line of centres, in the sense of rotation, deg;
        None when there is no static load.
    iterations : int
        Newton–Raphson iterations after the closed-form start.
    residual : float
        Norm of the force balance 2 f_B + f_G at the solution, N.
    static_positions : ndarray or None
        A beam rotor's static coordinates (:mod:`oilwhirl.systems.beam`); None for the
        rigid and the Jeffcott rotor, whose static state follows from ``journal_position``.
    bearings : tuple of dict
        Each bearing's statics (``node``, ``journal_position``, ``relative_position``,
        ``eccentricity_ratio``, ``attitude_angle_deg``, ``load`` (N, y and z, the force
        the journal puts on its film)); the first bearing is also the fields above.
    """

    case: Case
    speed: float
    journal_position: np.ndarray
    shell_position: np.ndarray
    relative_position: np.ndarray
    eccentricity_ratio: float
    attitude_angle_deg: float | None
    iterations: int
    residual: float
    static_positions: np.ndarray | None = None
    bearings: tuple[dict[str, object], ...] = ()

    def as_dict(self) -> dict[str, object]:
        """JSON-ready summary in SI units (the ``oilwhirl equilibrium --json`` keys)."""
        return {
            "speed": self.speed,
            "journal_position": self.journal_position.tolist(),
            "shell_position": self.shell_position.tolist(),
            "relative_position": self.relative_position.tolist(),
            "eccentricity_ratio": self.eccentricity_ratio,
            "attitude_angle_deg": self.attitude_angle_deg,
            "newton_iterations": self.iterations,
            "residual_N": self.residual,
            "control": self.case.control.as_dict(),
            **({"bearings": [dict(b) for b in self.bearings]} if self.bearings else {}),
        }


@dataclass(frozen=True, eq=False)
class EquilibriumLocus(ComparableResult):
    """Equilibria of one case over a range of speeds (Fig. 4).

    Attributes
    ----------
    case : Case
    speeds : ndarray, shape (n,)
        rad/s.
    journal_positions : ndarray, shape (n, 2)
        m.
    shell_positions : ndarray, shape (n, 2)
        m.
    eccentricity_ratios : ndarray, shape (n,)
    attitude_angles_deg : ndarray, shape (n,)
    """

    case: Case
    speeds: np.ndarray
    journal_positions: np.ndarray
    shell_positions: np.ndarray
    eccentricity_ratios: np.ndarray
    attitude_angles_deg: np.ndarray

    def as_dict(self) -> dict[str, object]:
        """JSON-ready, SI units."""
        return {
            "control": self.case.control.as_dict(),
            "speeds": self.speeds.tolist(),
            "journal_positions": self.journal_positions.tolist(),
            "shell_positions": self.shell_positions.tolist(),
            "eccentricity_ratios": self.eccentricity_ratios.tolist(),
            "attitude_angles_deg": self.attitude_angles_deg.tolist(),
        }
