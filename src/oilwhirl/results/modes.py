"""Result of the modal analysis at one speed: damped natural frequencies and mode shapes.

Frozen result types only: the analyses (:mod:`oilwhirl.analyses`) compute them, drawing
and files read them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from oilwhirl.model.case import Case
from oilwhirl.results.base import ComparableResult

__all__ = ["CampbellDiagram", "ModalAnalysis"]


@dataclass(frozen=True, eq=False)
class ModalAnalysis(ComparableResult):
    """The linearised rotor's modes about its static equilibrium at one speed.

    Attributes
    ----------
    case : Case
    speed : float
        rad/s.
    eigenvalues : ndarray, shape (n,)
        Every eigenvalue of the state matrix, 1/s, largest real part first.
    natural_frequencies : ndarray, shape (m,)
        Damped natural frequencies ``Im(lambda) > 0`` of the oscillating modes, rad/s,
        ascending.
    real_parts : ndarray, shape (m,)
        ``Re(lambda)`` of those modes, 1/s (> 0: the mode grows).
    log_decrements : ndarray, shape (m,)
        ``-2 pi Re(lambda) / Im(lambda)`` (< 0: the mode grows).
    damping_ratios : ndarray, shape (m,)
        ``-Re(lambda) / |lambda|``.
    whirl_directions : tuple of str
        ``"forward"`` (in the sense of rotation, y towards z) or ``"backward"``, read at
        the station that moves most.
    stations : tuple of str
        The rotor's stations (journals, discs), in the order of the shapes' second axis.
    mode_shapes : ndarray, shape (m, stations, 2), complex
        Each mode's complex amplitudes (y, z) at each station, scaled so that the largest
        station amplitude is 1 with zero phase in y.
    overdamped : ndarray, shape (k,)
        The real eigenvalues (modes that do not oscillate), 1/s.
    axial_positions : ndarray, shape (stations,), or None
        A beam rotor's stations (its nodes) along the shaft from its left end, m.
    """

    case: Case
    speed: float
    eigenvalues: np.ndarray
    natural_frequencies: np.ndarray
    real_parts: np.ndarray
    log_decrements: np.ndarray
    damping_ratios: np.ndarray
    whirl_directions: tuple[str, ...]
    stations: tuple[str, ...]
    mode_shapes: np.ndarray
    overdamped: np.ndarray
    axial_positions: np.ndarray | None = None

    @property
    def is_stable(self) -> bool:
        """Whether every eigenvalue has a negative real part."""
        return bool(np.all(self.eigenvalues.real < 0))

    @property
    def dominant_stations(self) -> tuple[str, ...]:
        """The station that moves most in each mode (where its whirl direction is read):
        the largest ``sqrt(|Y|^2 + |Z|^2)``."""
        sizes = np.sqrt((np.abs(self.mode_shapes) ** 2).sum(axis=2))
        return tuple(self.stations[int(k)] for k in sizes.argmax(axis=1))

    def as_dict(self) -> dict[str, object]:
        """JSON-ready, SI units (the ``oilwhirl modes --json`` keys); complex numbers as
        ``[re, im]``."""
        def pair(z: complex) -> list[float]:
            return [float(z.real), float(z.imag)]

        return {
            "rotor_model": self.case.rotor.model,
            "control": self.case.control.as_dict(),
            "speed": self.speed,
            "stable": self.is_stable,
            "natural_frequencies": self.natural_frequencies.tolist(),
            "real_parts": self.real_parts.tolist(),
            "log_decrements": self.log_decrements.tolist(),
            "damping_ratios": self.damping_ratios.tolist(),
            "whirl_directions": list(self.whirl_directions),
            "stations": list(self.stations),
            "mode_shapes": [{name: {"y": pair(shape[k, 0]), "z": pair(shape[k, 1])}
                             for k, name in enumerate(self.stations)}
                            for shape in self.mode_shapes],
            "overdamped": self.overdamped.tolist(),
            "eigenvalues": [pair(z) for z in self.eigenvalues],
            **({} if self.axial_positions is None else
               {"station_axial_positions": self.axial_positions.tolist()}),
        }


@dataclass(frozen=True, eq=False)
class CampbellDiagram(ComparableResult):
    """Damped natural frequencies and log decrements against speed.

    Column k follows one oscillating mode from speed to speed (modes whose frequencies
    cross keep their columns), in the order of their frequencies where they first
    appear; NaN where a mode is not there (a real pair that has not merged yet).

    Attributes
    ----------
    case : Case
    speeds : ndarray, shape (n,)
        rad/s.
    natural_frequencies, log_decrements : ndarray, shape (n, m)
        rad/s, and ``-2 pi Re(lambda) / Im(lambda)``.
    whirl_directions : ndarray of str, shape (n, m)
        ``"forward"``, ``"backward"`` or ``""`` where there is no mode.
    critical_speeds : tuple of (float, int)
        Speeds (rad/s, refined between grid speeds) where a forward mode's frequency
        equals the speed, with the mode's column: the synchronous unbalance response
        peaks near them.
    """

    case: Case
    speeds: np.ndarray
    natural_frequencies: np.ndarray
    log_decrements: np.ndarray
    whirl_directions: np.ndarray
    critical_speeds: tuple[tuple[float, int], ...]

    @property
    def growing_from(self) -> float | None:
        """The first grid speed where a mode has a negative log decrement (rad/s), or
        None; a speed where every mode is overdamped (a row of NaN) has none."""
        growing = np.flatnonzero((self.log_decrements < 0).any(axis=1))
        return float(self.speeds[growing[0]]) if growing.size else None

    def as_dict(self) -> dict[str, object]:
        """JSON-ready, SI units (the ``oilwhirl campbell --json`` keys); no mode is
        ``null``."""
        def listed(a: np.ndarray) -> list[list[float | None]]:
            return [[None if np.isnan(x) else float(x) for x in row] for row in a]

        return {
            "rotor_model": self.case.rotor.model,
            "control": self.case.control.as_dict(),
            "speeds": self.speeds.tolist(),
            "natural_frequencies": listed(self.natural_frequencies),
            "log_decrements": listed(self.log_decrements),
            "whirl_directions": [[d or None for d in row] for row in self.whirl_directions],
            "critical_speeds": [{"speed": s, "mode": k + 1} for s, k in self.critical_speeds],
        }
