"""Result of the modal analysis at one speed: damped natural frequencies and mode shapes.

Frozen result types only: the analyses (:mod:`oilwhirl.analyses`) compute them, drawing
and files read them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from oilwhirl.model.case import Case
from oilwhirl.results.base import ComparableResult

__all__ = ["ModalAnalysis"]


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

    @property
    def is_stable(self) -> bool:
        """Whether every eigenvalue has a negative real part."""
        return bool(np.all(self.eigenvalues.real < 0))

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
        }
