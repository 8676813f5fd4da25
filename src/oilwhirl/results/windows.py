"""What a transient's windows measure: spectra and window summaries.

Frozen result types only: the analyses (:mod:`oilwhirl.analyses`) compute them, drawing
and files read them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from oilwhirl.results.base import ComparableResult

if TYPE_CHECKING:
    pass

__all__ = ["RunSummary", "Spectrum", "WindowSummary"]


@dataclass(frozen=True, eq=False)
class Spectrum(ComparableResult):
    """Single-sided amplitude spectrum of one signal over one time window."""

    frequency_hz: np.ndarray
    amplitude: np.ndarray
    t_start: float
    t_end: float
    quantity: str
    unit: str
    rotor_frequency_hz: float
    label: str

    def peaks(self, count: int = 3, min_relative: float = 0.02) -> list[tuple[float, float]]:
        """The ``count`` largest local maxima (refined frequency in Hz, amplitude)."""
        a = self.amplitude
        if a.size < 3:
            return []
        idx = np.flatnonzero((a[1:-1] > a[:-2]) & (a[1:-1] >= a[2:])) + 1
        idx = idx[a[idx] >= min_relative * a[1:].max()]
        idx = idx[np.argsort(-a[idx])][:count]
        df = self.frequency_hz[1] - self.frequency_hz[0]
        out = []
        for i in idx:
            la, lb, lc = np.log(np.maximum(a[i - 1:i + 2], 1e-300))
            den = la - 2 * lb + lc
            delta = 0.5 * (la - lc) / den if den < 0 else 0.0
            out.append((float(self.frequency_hz[i] + delta * df), float(a[i])))
        return out


@dataclass(frozen=True)
class WindowSummary:
    """Measures of the response over one time window (SI units).

    ``force_amplitude_*`` is half the peak-to-peak of the film force on one journal.
    ``frequency_ratio`` is the dominant frequency of the journal's z displacement over
    the rotor frequency omega / (2 pi) (1 = synchronous, 0.5 = period doubling); both are
    None for output at every step, which cannot give a spectrum.
    """

    t_start: float
    t_end: float
    samples: int
    max_eccentricity_ratio: float
    max_journal_displacement: float
    orbit_y_range: tuple[float, float]
    orbit_z_range: tuple[float, float]
    peak_to_peak_y: float
    peak_to_peak_z: float
    dominant_frequency_hz: float | None
    frequency_ratio: float | None
    peaks: tuple[tuple[float, float], ...]
    force_amplitude_y: float
    force_amplitude_z: float
    max_transmitted_force: float
    max_shell_displacement: float
    max_shell_velocity: float
    revolutions: float = math.nan
    note: str | None = None

    def as_dict(self) -> dict[str, object]:
        """JSON-ready (the ``windows`` entries of ``oilwhirl simulate --json``)."""
        return {
            "t_start": self.t_start, "t_end": self.t_end, "samples": self.samples,
            "max_eccentricity_ratio": self.max_eccentricity_ratio,
            "min_film_gap_ratio": 1.0 - self.max_eccentricity_ratio,
            "max_journal_displacement": self.max_journal_displacement,
            "orbit_y_range": list(self.orbit_y_range),
            "orbit_z_range": list(self.orbit_z_range),
            "peak_to_peak_y": self.peak_to_peak_y, "peak_to_peak_z": self.peak_to_peak_z,
            "dominant_frequency_hz": self.dominant_frequency_hz,
            "frequency_ratio": self.frequency_ratio,
            "spectral_peaks": [{"frequency_hz": f, "frequency_ratio": r, "amplitude": a}
                               for f, a, r in ((f, a, self._ratio(f)) for f, a in self.peaks)],
            "force_amplitude_y": self.force_amplitude_y,
            "force_amplitude_z": self.force_amplitude_z,
            "max_transmitted_force": self.max_transmitted_force,
            "max_shell_displacement": self.max_shell_displacement,
            "max_shell_velocity": self.max_shell_velocity,
            "revolutions": self.revolutions,
            "note": self.note,
        }

    def _ratio(self, f: float) -> float | None:
        if not self.dominant_frequency_hz or self.frequency_ratio is None:
            return None
        return f / self.dominant_frequency_hz * self.frequency_ratio


@dataclass(frozen=True)
class RunSummary:
    """Window summaries and, with two windows, the ratio of film-force amplitudes."""

    windows: tuple[WindowSummary, ...]
    force_amplitude_ratio: tuple[float, float] | None

    def as_dict(self) -> dict[str, object]:
        """JSON-ready."""
        out: dict[str, object] = {"windows": [w.as_dict() for w in self.windows]}
        if self.force_amplitude_ratio is not None:
            out["force_amplitude_ratio"] = {"y": self.force_amplitude_ratio[0],
                                            "z": self.force_amplitude_ratio[1]}
        return out
