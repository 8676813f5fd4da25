"""Results of statics: the equilibrium, its locus against speed, and the linearisation
about it.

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

__all__ = ["BearingCoefficients", "Equilibrium", "EquilibriumLocus", "LinearModel"]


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
            **({"bearings": [dict(b) for b in self.bearings]} if self.bearings
               else {"film": self.case.bearing.film_description()}),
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
        Of the first bearing's journal (the rotor's only pair for the paper's rotor).
    bearing_journal_positions : ndarray, shape (n, bearings, 2), or None
        A rotor in several ``[[bearing]]`` tables: each bearing's journal, m.
    bearing_eccentricity_ratios : ndarray, shape (n, bearings), or None
    """

    case: Case
    speeds: np.ndarray
    journal_positions: np.ndarray
    shell_positions: np.ndarray
    eccentricity_ratios: np.ndarray
    attitude_angles_deg: np.ndarray
    bearing_journal_positions: np.ndarray | None = None
    bearing_eccentricity_ratios: np.ndarray | None = None

    def as_dict(self) -> dict[str, object]:
        """JSON-ready, SI units; a rotor in several bearings adds ``"bearings"``, each
        ``{"journal_positions", "eccentricity_ratios"}`` over the speeds."""
        out: dict[str, object] = {
            "control": self.case.control.as_dict(),
            "speeds": self.speeds.tolist(),
            "journal_positions": self.journal_positions.tolist(),
            "shell_positions": self.shell_positions.tolist(),
            "eccentricity_ratios": self.eccentricity_ratios.tolist(),
            "attitude_angles_deg": self.attitude_angles_deg.tolist(),
        }
        if self.bearing_journal_positions is not None:
            assert self.bearing_eccentricity_ratios is not None
            out["bearings"] = [
                {"journal_positions": self.bearing_journal_positions[:, k].tolist(),
                 "eccentricity_ratios": self.bearing_eccentricity_ratios[:, k].tolist()}
                for k in range(self.bearing_journal_positions.shape[1])]
        return out


@dataclass(frozen=True, eq=False)
class BearingCoefficients(ComparableResult):
    """One bearing's linear coefficients at the static equilibrium, rows and columns
    (y, z), as derivatives of the force the journal puts on the bearing with respect to
    the journal's own motion (eq. 20: under a shell law they include the controller).

    Attributes
    ----------
    bearing : int
        Its place in the case's list (0 for the first).
    node : int or None
        A beam rotor's node, else None.
    model : str
        Its film model, or ``"linear"``.
    stiffness, damping, added_mass : ndarray, shape (2, 2)
        ``-D_K`` (N/m), ``-D_B`` (N s/m) and ``-D_M`` (kg, zero unless kd > 0).
    film_stiffness, film_damping : ndarray, shape (2, 2)
        The film's own coefficients at the relative position (no controller); a linear
        bearing's given ones.
    """

    bearing: int
    node: int | None
    model: str
    stiffness: np.ndarray
    damping: np.ndarray
    added_mass: np.ndarray
    film_stiffness: np.ndarray
    film_damping: np.ndarray

    def as_dict(self) -> dict[str, object]:
        """JSON-ready, SI units."""
        return {"bearing": self.bearing, "node": self.node, "model": self.model,
                "stiffness": self.stiffness.tolist(), "damping": self.damping.tolist(),
                "added_mass": self.added_mass.tolist(),
                "film_stiffness": self.film_stiffness.tolist(),
                "film_damping": self.film_damping.tolist()}


@dataclass(frozen=True, eq=False)
class LinearModel(ComparableResult):
    """The rotor linearised about its static equilibrium at one speed.

    Attributes
    ----------
    equilibrium : Equilibrium
        The operating point.
    stiffness, damping, added_mass, film_stiffness, film_damping : ndarray, shape (2, 2)
        The first film bearing's coefficients (:class:`BearingCoefficients`): the
        paper's rotor's bearing, one of its two identical ones.
    eigenvalues : ndarray
        The linearised system's, 1/s, largest real part first (eq. 21 for the paper's
        rotor: 4 of them; 2n for a rotor of n coordinates).
    state_matrix : ndarray, shape (2n, 2n)
        The first-order matrix of the linearised motion, state (positions, velocities);
        its eigenvalues are ``eigenvalues``.
    bearings : tuple of BearingCoefficients
        Every bearing's, in the case's order (the paper's rotor: its bearing twice).
    """

    equilibrium: Equilibrium
    stiffness: np.ndarray
    damping: np.ndarray
    added_mass: np.ndarray
    film_stiffness: np.ndarray
    film_damping: np.ndarray
    eigenvalues: np.ndarray
    state_matrix: np.ndarray
    bearings: tuple[BearingCoefficients, ...] = ()

    @property
    def speed(self) -> float:
        """rad/s."""
        return self.equilibrium.speed

    @property
    def is_stable(self) -> bool:
        """True if every eigenvalue has a negative real part."""
        return bool(np.max(self.eigenvalues.real) < 0.0)

    def as_dict(self) -> dict[str, object]:
        """JSON-ready summary, SI units (the ``oilwhirl linearize --json`` keys)."""
        out = self.equilibrium.as_dict()
        out.update({
            "stiffness": self.stiffness.tolist(),
            "damping": self.damping.tolist(),
            "added_mass": self.added_mass.tolist(),
            "film_stiffness": self.film_stiffness.tolist(),
            "film_damping": self.film_damping.tolist(),
            "eigenvalues": [[float(z.real), float(z.imag)] for z in self.eigenvalues],
            "stable": self.is_stable,
            "bearing_coefficients": [b.as_dict() for b in self.bearings],
        })
        return out
