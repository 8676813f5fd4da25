"""Analysis of a transient run: windows, orbit measures, amplitude spectra, frequencies.

Spectra use a Hann window scaled so that a sinusoid of amplitude A shows a peak of height
A (single-sided amplitude spectrum, mean removed); peak frequencies are refined by
fitting a parabola to the logarithm of the three highest bins, which is exact for a
Gaussian lobe and within a few thousandths of a bin for the Hann lobe.

References
----------
.. [1] F. J. Harris, "On the use of windows for harmonic analysis with the discrete
   Fourier transform", Proc. IEEE 66 (1978) 51-83 (coherent gain of the Hann window).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from oilwhirl.analyses.tapers import hann
from oilwhirl.analyses.transient import Simulation
from oilwhirl.errors import InputError
from oilwhirl.model.options import MIN_SPECTRUM_REVOLUTIONS
from oilwhirl.results.windows import RunSummary, Spectrum, WindowSummary

__all__ = [
    "MIN_SPECTRUM_REVOLUTIONS",
    "RunSummary",
    "Spectrum",
    "WindowSummary",
    "amplitude_spectrum",
    "analyze_window",
    "default_windows",
    "spectrum",
    "summarize",
]




def amplitude_spectrum(t: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Hann-windowed single-sided amplitude spectrum of a uniformly sampled signal.

    Returns frequencies in Hz and amplitudes in the unit of ``x``.

    Examples
    --------
    >>> t = np.arange(4096) / 1000.0
    >>> f, a = amplitude_spectrum(t, 2.5 * np.sin(2 * np.pi * 125.0 * t))
    >>> round(float(a.max()), 3), float(f[a.argmax()])
    (2.5, 125.0)
    """
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    if t.size < 8:
        raise InputError("a spectrum needs at least 8 samples in the window")
    dt = np.diff(t)
    if np.ptp(dt) > 1e-6 * dt.mean():
        raise InputError("a spectrum needs uniformly sampled data")
    w = hann(x.size, periodic=True)
    spec = np.fft.rfft((x - x.mean()) * w)
    amp = np.abs(spec) / w.sum()
    amp[1:] *= 2.0
    return np.fft.rfftfreq(x.size, d=dt.mean()), amp


def _window_mask(sim: Simulation, t_start: float, t_end: float) -> np.ndarray:
    if not (math.isfinite(t_start) and math.isfinite(t_end) and t_end > t_start):
        raise InputError(f"window {t_start:g}:{t_end:g} s is empty; write A:B with A < B")
    if t_start < 0 or t_end > sim.t_end + 1e-9:
        raise InputError(f"window {t_start:g}:{t_end:g} s lies outside the run "
                         f"(0 to {sim.t_end:g} s)")
    # Half-open [t_start, t_end): a window that ends at the switch-off instant must not
    # take the first sample after it. A window ending at the end of the run keeps it.
    mask = (sim.t >= t_start) & (sim.t < t_end)
    if t_end >= sim.t_end:
        mask |= sim.t == sim.t_end
    if np.count_nonzero(mask) < 8:
        raise InputError(f"window {t_start:g}:{t_end:g} s holds fewer than 8 samples"
                         + ("" if sim.complete else
                            f" (the run stopped at {sim.t_reached:.6g} s)"))
    return mask


_QUANTITIES = {
    "y": ("journal_position", 0, "m", "journal displacement y"),
    "z": ("journal_position", 1, "m", "journal displacement z"),
    "force_y": ("film_force", 0, "N", "film force y"),
    "force_z": ("film_force", 1, "N", "film force z"),
}


def spectrum(sim: Simulation, t_start: float, t_end: float, quantity: str = "z") -> Spectrum:
    """Amplitude spectrum of ``quantity`` ("y", "z", "force_y", "force_z") over a window.

    Needs the uniform output (``simulate(..., output="grid")``): samples at every step
    are refused, since interpolating coarse steps would alias the spectrum.
    """
    if quantity not in _QUANTITIES:
        raise InputError(f"quantity must be one of {', '.join(_QUANTITIES)}, got {quantity!r}")
    attr, col, unit, label = _QUANTITIES[quantity]
    mask = _window_mask(sim, t_start, t_end)
    f, a = amplitude_spectrum(sim.t[mask], getattr(sim, attr)[mask, col])
    return Spectrum(frequency_hz=f, amplitude=a, t_start=t_start, t_end=t_end,
                    quantity=quantity, unit=unit, rotor_frequency_hz=sim.rotor_frequency_hz,
                    label=label)


def analyze_window(sim: Simulation, t_start: float, t_end: float) -> WindowSummary:
    """Orbit, frequency and force measures of ``sim`` over ``[t_start, t_end)`` (s; the
    last sample of the run is included when ``t_end`` is the end of the run)."""
    mask = _window_mask(sim, t_start, t_end)
    q = sim.journal_position[mask]
    f = sim.film_force[mask]
    dt = np.diff(sim.t[mask])
    revolutions = (min(t_end, sim.t_reached) - t_start) * sim.rotor_frequency_hz
    note = None
    dom: float | None = None
    peaks: tuple[tuple[float, float], ...] = ()
    if np.ptp(dt) > 1e-6 * dt.mean():
        note = "output at every step gives no spectrum"
    elif revolutions < MIN_SPECTRUM_REVOLUTIONS:
        note = (f"{revolutions:.3g} revolutions are too few for a frequency (at least "
                f"{MIN_SPECTRUM_REVOLUTIONS})")
    else:
        peaks = tuple(spectrum(sim, t_start, t_end, "z").peaks(4))
        dom = peaks[0][0] if peaks else 0.0
    return WindowSummary(
        t_start=float(t_start), t_end=float(t_end), samples=int(mask.sum()),
        max_eccentricity_ratio=float(sim.eccentricity_ratio[mask].max()),
        max_journal_displacement=float(np.hypot(q[:, 0], q[:, 1]).max()),
        orbit_y_range=(float(q[:, 0].min()), float(q[:, 0].max())),
        orbit_z_range=(float(q[:, 1].min()), float(q[:, 1].max())),
        peak_to_peak_y=float(np.ptp(q[:, 0])), peak_to_peak_z=float(np.ptp(q[:, 1])),
        dominant_frequency_hz=dom,
        frequency_ratio=None if dom is None else dom / sim.rotor_frequency_hz,
        peaks=peaks,
        force_amplitude_y=float(np.ptp(f[:, 0]) / 2), force_amplitude_z=float(np.ptp(f[:, 1]) / 2),
        max_transmitted_force=float(np.hypot(*sim.transmitted_force[mask].T).max()),
        max_shell_displacement=float(np.hypot(*sim.shell_position[mask].T).max()),
        max_shell_velocity=float(np.hypot(*sim.shell_velocity[mask].T).max()),
        revolutions=float(revolutions), note=note,
    )


def default_windows(sim: Simulation) -> list[tuple[float, float]]:
    """The settled part of each interval of the schedule: the second half of every
    interval but the last, and the last quarter of the last (with the paper's one
    switch-off: the second half of the controlled phase and the last quarter of the time
    after the switch-off)."""
    end = sim.t_reached
    starts = [t for t, _law in sim.schedule if t < end]
    bounds = [*starts[1:], end]
    windows = [(0.5 * (a + b), b) for a, b in zip(starts[:-1], bounds[:-1], strict=True)]
    windows.append((max(starts[-1], end - 0.25 * (end - starts[-1])), end))
    return windows


def summarize(sim: Simulation,
              windows: Sequence[tuple[float, float]] | None = None) -> RunSummary:
    """Analyse ``windows`` (default :func:`default_windows`); the force-amplitude ratio is
    last window over first ("after/before switch-off" with the default windows)."""
    wins = list(windows) if windows else default_windows(sim)
    summaries = tuple(analyze_window(sim, a, b) for a, b in wins)
    ratio = None
    if len(summaries) >= 2:
        first, last = summaries[0], summaries[-1]
        ratio = (last.force_amplitude_y / first.force_amplitude_y,
                 last.force_amplitude_z / first.force_amplitude_z)
    return RunSummary(windows=summaries, force_amplitude_ratio=ratio)
