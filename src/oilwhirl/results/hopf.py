"""The result of :func:`oilwhirl.analyses.hopf.hopf_point`: the balanced rotor's Hopf
point and its type."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from oilwhirl.model.case import Case
from oilwhirl.results.base import ComparableResult

__all__ = ["HopfPoint"]


@dataclass(frozen=True, eq=False)
class HopfPoint(ComparableResult):
    """Where the balanced rotor's equilibrium loses stability, and how (SI units).

    Attributes
    ----------
    case : Case
        The balanced case (unbalance eccentricity zero).
    hopf_speed : float
        rad/s: the linear threshold, located to ``1e-10`` relative.
    whirl_frequency : float
        omega_0, the imaginary part of the critical pair there, rad/s.
    whirl_ratio : float
        omega_0 / hopf_speed.
    equilibrium_state : ndarray, shape (n,)
        The static state at the Hopf point (the rigid rotor's ``(q_y, q_z, 0, 0)``).
    eigenvector : ndarray of complex, shape (n,)
        q, scaled state, ``|q| = 1``, phase such that ``Re q . Im q = 0`` and
        ``|Re q| >= |Im q|``.
    adjoint : ndarray of complex, shape (n,)
        p with ``<p, q> = 1``.
    first_lyapunov_coefficient : float
        l1, dimensionless (see the module docstring).
    lyapunov_accuracy : float
        How much Richardson's extrapolation moved l1 from its value at the smaller
        difference step: an estimate of the error of that value.
    growth_rate_derivative : float
        d Re lambda / d omega at the Hopf point (1/s per rad/s); > 0 when the pair
        crosses into the right half-plane with speed.
    hopf_type : {"subcritical", "supercritical"}
    scale : ndarray, shape (n,)
        The state's scaling (c, c, c omega_H, c omega_H for the rigid rotor) in which
        ``eigenvector`` and l1 are given.
    equilibrium_position : ndarray, shape (2,)
        (y, z) of the station that stands for the rotor (the rigid rotor's journal, a
        Jeffcott or beam rotor's first disc) at the Hopf point's equilibrium, m.
    """

    case: Case
    hopf_speed: float
    whirl_frequency: float
    whirl_ratio: float
    equilibrium_state: np.ndarray
    eigenvector: np.ndarray
    adjoint: np.ndarray
    first_lyapunov_coefficient: float
    lyapunov_accuracy: float
    growth_rate_derivative: float
    hopf_type: str
    scale: np.ndarray
    equilibrium_position: np.ndarray

    def cycle_speed_offset(self, amplitude: float) -> float:
        """omega - omega_H (rad/s) of the normal form's cycle whose scaled state has
        amplitude ``2 |z|`` = ``amplitude``: ``-omega_0 l1 |z|^2 / (d Re lambda/d omega)``."""
        z2 = (0.5 * amplitude) ** 2
        return -(self.whirl_frequency * self.first_lyapunov_coefficient * z2
                 / self.growth_rate_derivative)

    def as_dict(self) -> dict[str, object]:
        """The ``oilwhirl hopf --json`` keys."""
        return {
            "control": self.case.control.as_dict(),
            "hopf_speed": self.hopf_speed, "whirl_frequency": self.whirl_frequency,
            "whirl_ratio": self.whirl_ratio,
            "first_lyapunov_coefficient": self.first_lyapunov_coefficient,
            "lyapunov_accuracy": self.lyapunov_accuracy,
            "hopf_type": self.hopf_type,
            "growth_rate_derivative": self.growth_rate_derivative,
            "equilibrium_position": self.equilibrium_position.tolist(),
        }
