"""Result of the linear stability analysis against speed.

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

__all__ = ["StabilityAnalysis"]


@dataclass(frozen=True, eq=False)
class StabilityAnalysis(ComparableResult):
    """Eigenvalues of the linearised system over a speed range and the speeds that matter.

    Attributes
    ----------
    case : Case
    speeds : ndarray, shape (n,)
        rad/s.
    eigenvalues : ndarray, shape (n, 4)
        1/s; column k follows one eigenvalue branch continuously from speed to speed.
    max_real_part : ndarray, shape (n,)
        Largest real part at each speed, 1/s.
    threshold_speed : float or None
        Lowest speed in the range where the largest real part crosses zero upwards, rad/s
        (to ``xtol``); None if there is none.
    real_pair_merge_speed : float or None
        Lowest speed where two real eigenvalues merge into a complex pair, rad/s.
    whirl_ratio_at_threshold : float or None
        |Im(lambda)| / omega of the critical eigenvalue at the threshold.
    stable_at_start : bool
        Whether the equilibrium is stable at the lowest speed of the range.
    crossings : tuple of (float, int)
        Every zero crossing of the largest real part: (speed, +1 upwards / -1 downwards).
    message : str
        One sentence saying what was found.
    """

    case: Case
    speeds: np.ndarray
    eigenvalues: np.ndarray
    max_real_part: np.ndarray
    threshold_speed: float | None
    real_pair_merge_speed: float | None
    whirl_ratio_at_threshold: float | None
    stable_at_start: bool
    crossings: tuple[tuple[float, int], ...]
    message: str

    def as_dict(self) -> dict[str, object]:
        """JSON-ready, SI units (the ``oilwhirl stability --json`` keys)."""
        ctl = self.case.control
        return {
            "control": ctl.as_dict(),
            "threshold_speed": self.threshold_speed,
            "real_pair_merge_speed": self.real_pair_merge_speed,
            "whirl_ratio_at_threshold": self.whirl_ratio_at_threshold,
            "stable_at_start": self.stable_at_start,
            "crossings": [{"speed": s, "direction": "unstable" if d > 0 else "stable"}
                          for s, d in self.crossings],
            "message": self.message,
            "speeds": self.speeds.tolist(),
            "max_real_part": self.max_real_part.tolist(),
            "eigenvalues": [[[float(z.real), float(z.imag)] for z in row]
                            for row in self.eigenvalues],
        }
