"""Results of the periodic analyses: a Floquet shooting, branches of forced responses and
whirl cycles, their bifurcations.

Frozen result types only: the analyses (:mod:`oilwhirl.analyses`) compute them, drawing
and files read them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from oilwhirl.model.case import Case
from oilwhirl.results.base import ComparableResult

if TYPE_CHECKING:
    from oilwhirl.results.hopf import HopfPoint
    from oilwhirl.systems.protocol import RotorSystem

__all__ = ["Bifurcation", "Branch", "FloquetResult", "WhirlBifurcation", "WhirlBranch"]


@dataclass(frozen=True, eq=False)
class FloquetResult(ComparableResult):
    """A periodic unbalance response and its stability (SI units).

    Attributes
    ----------
    case : Case or None
        The rotor's case (None for a system given directly).
    speed : float
        rad/s.
    period : float
        2 pi / omega, s.
    initial_state : ndarray, shape (4,)
        (q_y, q_z, v_y, v_z) on the orbit at t = 0 (a multiple of the period).
    multipliers : ndarray, shape (4,)
        Eigenvalues of the monodromy matrix, largest modulus first.
    monodromy : ndarray, shape (4, 4)
    max_multiplier_modulus : float
    stable : bool
        All multipliers inside the unit circle.
    max_eccentricity_ratio : float
        Largest |d|/c of the film over the orbit.
    max_journal_displacement : float
        Largest |q_J| over the orbit, m.
    shooting_residual : float
        |x(T) - x(0)| scaled by the clearance (positions) and c omega (velocities).
    multiplier_check : float
        Liouville's check of the monodromy matrix
        (:class:`~oilwhirl.solvers.variational.Variational`).
    newton_iterations : int
    orbit_position : ndarray, shape (k, 2)
        The journal's position over one period (256 samples), m.
    orbit_states : ndarray, shape (k, n)
        The state at those samples, from the converged shooting's own integration.
    measures : dict
        Every scalar measure the system reads off the orbit, by name.
    station : str
        The station ``orbit_position`` follows (the rigid rotor's journal, a Jeffcott
        rotor's disc, a beam rotor's first disc, a tilting rotor's centre of mass).
    """

    case: Case | None
    speed: float
    period: float
    initial_state: np.ndarray
    multipliers: np.ndarray
    monodromy: np.ndarray
    max_multiplier_modulus: float
    stable: bool
    max_eccentricity_ratio: float
    max_journal_displacement: float
    shooting_residual: float
    multiplier_check: float
    newton_iterations: int
    orbit_position: np.ndarray
    orbit_states: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    measures: dict[str, float] = field(default_factory=dict)
    station: str = "journal"

    def as_dict(self) -> dict[str, object]:
        """JSON-ready (the ``oilwhirl floquet --json`` keys)."""
        return {
            "speed": self.speed, "period": self.period, "station": self.station,
            "control": None if self.case is None else self.case.control.as_dict(),
            "multipliers": [[float(z.real), float(z.imag)] for z in self.multipliers],
            "max_multiplier_modulus": self.max_multiplier_modulus, "stable": self.stable,
            "max_eccentricity_ratio": self.max_eccentricity_ratio,
            "max_journal_displacement": self.max_journal_displacement,
            "initial_state": self.initial_state.tolist(),
            "shooting_residual": self.shooting_residual,
            "multiplier_check": self.multiplier_check,
            "newton_iterations": self.newton_iterations,
        }


@dataclass(frozen=True, eq=False)
class Bifurcation(ComparableResult):
    """A loss or gain of stability on the branch.

    Attributes
    ----------
    kind : {"period_doubling", "fold", "neimark_sacker"}
    speed : float
        rad/s, located to the branch's ``speed_tol``.
    multiplier : complex
        The multiplier that crossed, at the located point (modulus ~1).
    initial_state : ndarray, shape (4,)
        The periodic response there.
    gains_stability : bool
        True if fewer multipliers lie outside the unit circle beyond the point, in the
        direction of the branch, than before it.
    unstable_before, unstable_after : int
        How many multipliers lie outside the unit circle before and beyond the point.
    multiplicity : int
        How many multipliers cross here together (2 for the degenerate doubling of the
        paper's PD law, where a pair crosses -1 at once): one point, reported once.
    """

    kind: str
    speed: float
    multiplier: complex
    initial_state: np.ndarray
    gains_stability: bool
    unstable_before: int = 0
    unstable_after: int = 1
    multiplicity: int = 1

    @property
    def change(self) -> str:
        """What the point does to the response's stability, in words."""
        if self.unstable_before == 0:
            return "loses stability"
        if self.unstable_after == 0:
            return "regains stability"
        return (f"stays unstable ({self.unstable_before} -> {self.unstable_after} "
                "multipliers outside the unit circle)")

    def as_dict(self) -> dict[str, Any]:
        return {"type": self.kind, "speed": self.speed,
                "multiplier": [self.multiplier.real, self.multiplier.imag],
                "initial_state": self.initial_state.tolist(),
                "gains_stability": self.gains_stability,
                "unstable_multipliers_before": self.unstable_before,
                "unstable_multipliers_after": self.unstable_after,
                "multiplicity": self.multiplicity, "change": self.change}


@dataclass(frozen=True, eq=False)
class Branch(ComparableResult):
    """A branch of periodic unbalance responses against speed.

    Attributes
    ----------
    case : Case or None
        The rotor's case (None for a system given directly).
    speeds : ndarray, shape (n,)
        rad/s, in the order of the branch (not monotonic past a fold).
    states : ndarray, shape (n, 4)
        The response's state at t = 0 (a multiple of the period).
    multipliers : ndarray of complex, shape (n, 4)
        Largest modulus first.
    stable : ndarray of bool, shape (n,)
    residuals : ndarray, shape (n,)
        Scaled shooting residual of each point.
    max_eccentricity_ratios : ndarray, shape (n,)
        Largest |d|/c of the film over each point's orbit.
    amplitudes : ndarray, shape (n,)
        Half the peak-to-peak of the larger axis of the ``station``'s orbit, m (the
        system's ``amplitude`` measure), read off the orbit's samples from the same
        integration that corrected it.
    bifurcations : tuple of Bifurcation
    status : {"ok", "contact", "no_convergence"}
    message : str
    period_multiple : int
        The orbit repeats after this many forcing periods (2 on a branch switched onto at
        a period doubling: the half-frequency response); its multipliers are those of
        that many periods.
    system : RotorSystem
        The system the branch was followed on.
    station : str
        The station whose orbit ``amplitudes`` measure (the rigid rotor's journal, a
        Jeffcott rotor's disc, a beam rotor's first disc, a tilting rotor's centre of
        mass).
    """

    case: Case | None
    speeds: np.ndarray
    states: np.ndarray
    multipliers: np.ndarray
    stable: np.ndarray
    residuals: np.ndarray
    max_eccentricity_ratios: np.ndarray
    amplitudes: np.ndarray
    bifurcations: tuple[Bifurcation, ...]
    status: str
    message: str
    period_multiple: int = 1
    system: RotorSystem | None = field(default=None, compare=False)
    station: str = "journal"

    def as_dict(self) -> dict[str, Any]:
        """What ``oilwhirl continue --json`` prints (SI units)."""
        return {
            "control": None if self.case is None else self.case.control.as_dict(),
            "period_multiple": self.period_multiple, "station": self.station,
            "status": self.status, "complete": self.status == "ok", "message": self.message,
            "speeds": self.speeds.tolist(),
            "max_multiplier_modulus": np.abs(self.multipliers).max(axis=1).tolist(),
            "multipliers": [[[float(z.real), float(z.imag)] for z in row]
                            for row in self.multipliers],
            "stable": self.stable.tolist(),
            "max_eccentricity_ratio": self.max_eccentricity_ratios.tolist(),
            "amplitude": self.amplitudes.tolist(),
            "shooting_residuals": self.residuals.tolist(),
            "bifurcations": [b.as_dict() for b in self.bifurcations],
        }


@dataclass(frozen=True)
class WhirlBifurcation:
    """A special point of the whirl branch.

    kind : {"hopf", "fold", "period_doubling", "neimark_sacker"}
    speed : float
        rad/s.
    multiplier : complex
        The non-trivial multiplier that crossed the unit circle (1 at a fold, 1 at Hopf).
    amplitude : float
        Half the journal's peak-to-peak, larger axis, m (0 at Hopf).
    speed_turn : {"minimum", "maximum"} or None
        At a fold, whether the branch's speed is least or greatest there: below a
        minimum no cycle of the branch exists; above a maximum the cycle it carried is
        gone and the rotor jumps elsewhere.
    """

    kind: str
    speed: float
    multiplier: complex
    amplitude: float
    speed_turn: str | None = None

    def as_dict(self) -> dict[str, Any]:
        return {"type": self.kind, "speed": self.speed,
                "multiplier": [self.multiplier.real, self.multiplier.imag],
                "amplitude": self.amplitude, "speed_turn": self.speed_turn}


@dataclass(frozen=True, eq=False)
class WhirlBranch(ComparableResult):
    """The balanced rotor's whirl limit cycles against speed (SI units).

    Attributes
    ----------
    hopf : HopfPoint
        Where the branch starts.
    speeds : ndarray, shape (n,)
        rad/s, in the order of the branch (the first point is the Hopf point itself).
    periods : ndarray, shape (n,)
        s.
    states : ndarray, shape (n, 4)
        The orbit's state at its start.
    multipliers : ndarray of complex, shape (n, 3)
        The non-trivial multipliers, largest modulus first.
    trivial_multiplier_error : ndarray, shape (n,)
        ``|mu - 1|`` of the multiplier that belongs to the phase shift.
    stable : ndarray of bool, shape (n,)
        All non-trivial multipliers inside the unit circle (False at the Hopf point, which
        is neutral).
    amplitudes : ndarray, shape (n,)
        Half the peak-to-peak of the larger axis of the ``station``'s orbit, m.
    max_eccentricity_ratios : ndarray, shape (n,)
        Largest |d|/c of the film over each orbit.
    basin_radius : ndarray, shape (n,)
        The smallest distance of the ``station`` on the orbit from its position at
        equilibrium, m: where the cycle is unstable it bounds the equilibrium's basin,
        and a displacement about this large (at the right phase and velocity) starts
        whirl.
    residuals : ndarray, shape (n,)
    bifurcations : tuple of WhirlBifurcation
    fold_speed : float or None
        The lowest speed of a fold of cycles on the branch, rad/s. Where that fold is a
        speed minimum of a branch leaving a subcritical Hopf point, no whirl cycle of the
        branch exists below it: the lowest speed at which self-excited whirl can persist.
    status : {"ok", "contact", "no_convergence"}
    message : str
    station : str
        The station the sizes are the rotor's at (the rigid rotor's journal, a Jeffcott
        rotor's disc, a beam rotor's first disc, a tilting rotor's centre of mass).
    """

    hopf: HopfPoint
    speeds: np.ndarray
    periods: np.ndarray
    states: np.ndarray
    multipliers: np.ndarray
    trivial_multiplier_error: np.ndarray
    stable: np.ndarray
    amplitudes: np.ndarray
    max_eccentricity_ratios: np.ndarray
    basin_radius: np.ndarray
    residuals: np.ndarray
    bifurcations: tuple[WhirlBifurcation, ...]
    fold_speed: float | None
    status: str
    message: str
    station: str = "journal"

    @property
    def whirl_ratios(self) -> np.ndarray:
        """Whirl frequency over rotor speed, (2 pi / T) / omega."""
        return 2 * math.pi / self.periods / self.speeds

    def as_dict(self) -> dict[str, Any]:
        """What ``oilwhirl continue --orbit whirl --json`` prints (SI units)."""
        return {
            "orbit": "whirl", "control": self.hopf.case.control.as_dict(),
            "station": self.station,
            "status": self.status, "complete": self.status == "ok", "message": self.message,
            "hopf_speed": self.hopf.hopf_speed, "hopf_type": self.hopf.hopf_type,
            "first_lyapunov_coefficient": self.hopf.first_lyapunov_coefficient,
            "whirl_ratio_at_hopf": self.hopf.whirl_ratio,
            "fold_speed": self.fold_speed,
            "speeds": self.speeds.tolist(), "periods": self.periods.tolist(),
            "whirl_ratios": self.whirl_ratios.tolist(),
            "max_multiplier_modulus": np.abs(self.multipliers).max(axis=1).tolist(),
            "multipliers": [[[float(z.real), float(z.imag)] for z in row]
                            for row in self.multipliers],
            "trivial_multiplier_error": self.trivial_multiplier_error.tolist(),
            "stable": self.stable.tolist(),
            "max_eccentricity_ratio": self.max_eccentricity_ratios.tolist(),
            "amplitude": self.amplitudes.tolist(),
            "basin_radius": self.basin_radius.tolist(),
            "shooting_residuals": self.residuals.tolist(),
            "bifurcations": [b.as_dict() for b in self.bifurcations],
        }
