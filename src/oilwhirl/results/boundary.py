"""Result of a traced stability boundary: its curves in a parameter plane.

Frozen result types only: the analyses (:mod:`oilwhirl.analyses`) compute them, drawing
and files read them.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from oilwhirl.model.case import Case
from oilwhirl.results.base import ComparableResult

if TYPE_CHECKING:
    pass

__all__ = ["BoundaryCurve", "StabilityBoundary"]


@dataclass(frozen=True, eq=False)
class BoundaryCurve(ComparableResult):
    """One traced curve of one bifurcation type.

    kind : {"period_doubling", "fold", "neimark_sacker", "hopf"}
    points : ndarray, shape (n, 2)
        (x, y) in SI units, in the order traced.
    stable_below_x, stable_below_y : ndarray of bool, shape (n,)
        True where the stable side (G < 0) lies towards smaller x (smaller y).
    """

    kind: str
    points: np.ndarray
    stable_below_x: np.ndarray
    stable_below_y: np.ndarray

    def transposed(self) -> BoundaryCurve:
        """The curve in the plane with its axes swapped."""
        return BoundaryCurve(self.kind, self.points[:, ::-1].copy(), self.stable_below_y,
                             self.stable_below_x)

    def as_dict(self) -> dict[str, Any]:
        return {"type": self.kind, "points": self.points.tolist(),
                "stable_below_x": self.stable_below_x.tolist(),
                "stable_below_y": self.stable_below_y.tolist()}


@dataclass(frozen=True, eq=False)
class StabilityBoundary(ComparableResult):
    """The traced boundaries in one parameter plane.

    Attributes
    ----------
    case : Case
    x, y : str
        The axes: ``"speed"`` or dotted case paths.
    x_range, y_range : tuple of float
        SI units.
    speed : float or None
        The fixed speed when neither axis is the speed, rad/s.
    curves : tuple of BoundaryCurve
    messages : tuple of str
        Why each traced curve ended.
    log_x, log_y : bool
        Whether the axes were traced in their logarithms.
    status : str
        ``"ok"``; ``"incomplete"`` when G changes sign somewhere no traced curve
        accounts for (the curves drawn are right, but the stable region is not known);
        ``"interrupted"`` (Ctrl-C: the curves finished before are kept).
    message : str
        How the tracing ended.
    """

    case: Case
    x: str
    y: str
    x_range: tuple[float, float]
    y_range: tuple[float, float]
    speed: float | None
    curves: tuple[BoundaryCurve, ...]
    messages: tuple[str, ...]
    log_x: bool = False
    log_y: bool = False
    status: str = "ok"
    message: str = "every curve found was traced"

    def as_dict(self) -> dict[str, Any]:
        """What ``oilwhirl boundary --json`` prints (SI units)."""
        return {"status": self.status, "complete": self.status == "ok",
                "message": self.message, "x": self.x, "y": self.y,
                "x_range": list(self.x_range),
                "y_range": list(self.y_range), "speed": self.speed,
                "control": (self.case.control.as_dict() if hasattr(self.case, "control")
                            else None),
                "curves": [c.as_dict() for c in self.curves],
                "messages": list(self.messages)}
