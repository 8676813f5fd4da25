"""Run-up and run-down: the nonlinear rotor through a linear speed ramp, read in speed bins.

A ramp is one transient of :func:`~oilwhirl.analyses.transient.simulate` with
``omega(t) = omega_0 + alpha t``: the unbalance phase is the integral of the speed, its
force carries the angular-acceleration term, and the film sees the instantaneous speed.
A run-down after a run-up starts from the state and the unbalance phase the run-up
reached, so there is no restart transient. A ramp starts on the linearised rotor's
steady unbalance response, so what decays at the start is only the small nonlinear
correction, not a start from rest. Where that response comes near the shell (a heavy
rotor's can swing past it) the ramp starts as a periodic orbit's Newton does: on the
segment from the equilibrium towards it, as far as e/c 0.9 allows
(:data:`~oilwhirl.analyses.periodic.START_ECCENTRICITY`; at the equilibrium if that
is beyond).

What each speed bin reports (the operators' view of a run-up):

- ``amplitude_y``, ``amplitude_z``: half the peak-to-peak of the journal's motion about
  its equilibrium, m (a linear trend over the bin, the equilibrium moving with the
  speed, is removed first);
- ``synchronous_amplitude``: the larger, over y and z, of the 1x component, by order
  tracking: demodulation with the unbalance phase itself (exact under a ramp), Hann
  weighted, after removing a linear trend (the equilibrium moves with the speed);
- ``subsynchronous_amplitude`` and ``subsynchronous_ratio``: the largest peak of the
  Hann amplitude spectra of y and z in orders (the signal resampled on a uniform grid
  of the unbalance phase, so that a whirl that follows the speed stays one line; zero-
  padded four times, so the peak is read to within 1 %) between the orders of
  :data:`SUBSYNCHRONOUS_BAND`, and its order (frequency over rotor frequency);
- the largest eccentricity ratio, transmitted force, shell displacement and velocity;
- ``subsynchronous_film_amplitude``: the same subsynchronous line in the film's relative
  motion ``d = q_J - q_B``. Under a shell law the journal can stay quiet while the film,
  and the shells with it, whirl: this is where that shows.

Onset (run-up) and offset (run-down) are where the subsynchronous amplitude crosses
``onset_threshold`` times the clearance, interpolated between bin centres linearly in
the logarithm of the amplitude (a growing vibration is exponential in time); the
default :data:`DEFAULT_ONSET_THRESHOLD` = 0.05 sits far above what a bin shows without
self-excited vibration (leakage of the 1x line and of the start: below 1e-3 c on the
paper's rotor) and far below a developed whirl or whip (0.3-0.9 c in the paper's
Figs. 9-10), so the crossing does not depend on its exact value.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import replace
from typing import Any

import numpy as np
from scipy.fft import next_fast_len, rfft
from scipy.interpolate import CubicHermiteSpline

from oilwhirl.analyses.periodic import periodic_start
from oilwhirl.analyses.tapers import hann
from oilwhirl.analyses.transient import Simulation, check_memory, output_samples, simulate
from oilwhirl.errors import InputError
from oilwhirl.model.case import Case, Controller
from oilwhirl.model.options import (
    DEFAULT_ATOL,
    DEFAULT_BINS,
    DEFAULT_MAX_STEPS,
    DEFAULT_ONSET_THRESHOLD,
    DEFAULT_RTOL,
    DEFAULT_SAMPLES_PER_PERIOD,
)
from oilwhirl.results.runup import SUBSYNCHRONOUS_BAND, RampResult, RunUp
from oilwhirl.systems.rigid import system_for

__all__ = [
    "DEFAULT_BINS",
    "DEFAULT_ONSET_THRESHOLD",
    "DIRECTIONS",
    "MIN_BIN_REVOLUTIONS",
    "RAMP_MEMORY_HINT",
    "SUBSYNCHRONOUS_BAND",
    "RampResult",
    "RunUp",
    "check_ramp_inputs",
    "run_up",
]

DIRECTIONS = ("up", "down", "both")
KEEP = ("all", "decimated", "bins")
"""What a ramp keeps of its history (:func:`run_up`'s ``keep``)."""
DECIMATION = 8
"""Every how many samples ``keep="decimated"`` keeps: 8 of the 64 per revolution at the
top speed, enough to draw the history, an eighth of the memory."""
MIN_BIN_REVOLUTIONS = 20
"""Revolutions a bin needs so that a peak at 0.9x is resolved from the 1x line (the Hann
window's main lobe is 4 frequency bins wide: 4 / 20 = 0.2x)."""


RAMP_MEMORY_HINT = ("raise the rate or lower the samples per revolution (--rate, "
                    "--samples-per-period)")


def check_ramp_inputs(speed_min: float, speed_max: float, rate: float, direction: str,
                       bins: int, onset_threshold: float) -> None:
    for name, value in (("speed_min", speed_min), ("speed_max", speed_max), ("rate", rate)):
        if not (isinstance(value, int | float | np.floating) and math.isfinite(value)
                and value > 0):
            unit = "rad/s^2" if name == "rate" else "rad/s"
            raise InputError(f"{name} must be a positive finite number in {unit}, "
                             f"got {value!r}")
    if not speed_max > speed_min:
        raise InputError(f"speed_max ({speed_max:g} rad/s) must be above speed_min "
                         f"({speed_min:g} rad/s): a run-up goes from speed_min to speed_max, "
                         "a run-down back")
    if direction not in DIRECTIONS:
        raise InputError(f"direction must be one of {', '.join(DIRECTIONS)}, "
                         f"got {direction!r}")
    if not (isinstance(bins, int | np.integer) and bins >= 2):
        raise InputError(f"bins must be an integer >= 2, got {bins!r}")
    if not (isinstance(onset_threshold, int | float | np.floating)
            and 0.0 < onset_threshold < 1.0):
        raise InputError(f"onset_threshold must lie in (0, 1) clearances, "
                         f"got {onset_threshold!r}")
    width = (speed_max - speed_min) / bins
    revolutions = (speed_min + 0.5 * width) * (width / rate) / (2 * math.pi)
    if revolutions < MIN_BIN_REVOLUTIONS:
        raise InputError(
            f"the lowest speed bin spans only {revolutions:.3g} revolutions at {rate:g} "
            f"rad/s^2 with {bins} bins; a subsynchronous peak needs "
            f"{MIN_BIN_REVOLUTIONS}: lower the rate or the number of bins")


def _shift(events: Sequence[tuple[float, Controller]], start: float, end: float
           ) -> list[tuple[float, Controller]]:
    """The schedule of the whole run seen from ``start`` (times relative to it)."""
    law_at_start = [law for t, law in events if t <= start][-1]
    later = [(t - start, law) for t, law in events if start < t < end]
    return [(0.0, law_at_start), *later]


def _schedule_events(case: Case, schedule: Sequence[tuple[float, Controller]] | None
                     ) -> list[tuple[float, Controller]]:
    if schedule is None:
        return [(0.0, case.control)]
    events = [(float(t), law) for t, law in schedule]
    if not events or events[0][0] != 0.0:
        raise InputError("a schedule starts at t = 0")
    return events


def _poincare(sim: Simulation) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Speed and journal position once per revolution, by cubic Hermite interpolation
    of the dense output (positions and velocities at the samples): O(h^4)."""
    if sim.t.size < 4:
        empty = np.empty(0)
        return empty, empty, empty
    phase = sim.unbalance_phase
    k = np.arange(math.ceil(phase[0] / (2 * math.pi)),
                  math.floor(phase[-1] / (2 * math.pi)) + 1)
    target = 2 * math.pi * k - sim.initial_phase
    w0, alpha = sim.speed, sim.acceleration
    if alpha == 0.0:
        times = target / w0
    else:  # w0 t + alpha t^2 / 2 = target, the root on the run's side of t = 0
        times = 2 * target / (w0 + np.sqrt(np.maximum(w0 * w0 + 2 * alpha * target, 0.0)))
    times = times[(times >= sim.t[0]) & (times <= sim.t[-1])]
    q, v = sim.journal_position, sim.journal_velocity
    py = CubicHermiteSpline(sim.t, q[:, 0], v[:, 0])(times)
    pz = CubicHermiteSpline(sim.t, q[:, 1], v[:, 1])(times)
    return sim.speed + alpha * times, py, pz


def _bins(sim: Simulation, edges: np.ndarray
          ) -> tuple[dict[str, np.ndarray], list[tuple[np.ndarray, np.ndarray, np.ndarray]]]:
    """Bin statistics and spectra along the ramp (edges in the ramp's order)."""
    n = edges.size - 1
    names = ("amplitude_y", "amplitude_z", "max_eccentricity_ratio", "synchronous_amplitude",
             "subsynchronous_amplitude", "subsynchronous_ratio", "max_transmitted_force",
             "max_shell_displacement", "max_shell_velocity", "subsynchronous_film_amplitude")
    stats = {name: np.full(n, np.nan) for name in names}
    spectra: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
    phase = sim.unbalance_phase
    reached = sim.speed + sim.acceleration * sim.t_reached
    rising = edges[-1] > edges[0]
    # The speed is monotonic in time: each bin is a slice of the samples (a view), found
    # by bisection on the edges' times.
    edge_times = (edges - sim.speed) / sim.acceleration
    lo_index = np.searchsorted(sim.t, edge_times[:-1], side="left")
    hi_index = np.searchsorted(sim.t, edge_times[1:], side="right")
    for i in range(n):
        a, b = sorted((edges[i], edges[i + 1]))
        finished = (reached >= edges[i + 1] - 1e-9 * b) if rising else (
            reached <= edges[i + 1] + 1e-9 * b)
        mask = slice(int(lo_index[i]), int(hi_index[i]))  # an edge sample counts in both
        if not finished or mask.stop - mask.start < 16:
            spectra.append((np.empty(0), np.empty(0), np.empty(0)))
            continue
        t = sim.t[mask]
        q = sim.journal_position[mask]
        tt = t - t.mean()
        detrended = q - _linear_fit(tt, q)
        stats["amplitude_y"][i] = 0.5 * np.ptp(detrended[:, 0])
        stats["amplitude_z"][i] = 0.5 * np.ptp(detrended[:, 1])
        stats["max_eccentricity_ratio"][i] = sim.eccentricity_ratio[mask].max()
        stats["max_transmitted_force"][i] = np.hypot(*sim.transmitted_force[mask].T).max()
        stats["max_shell_displacement"][i] = np.hypot(*sim.shell_position[mask].T).max()
        stats["max_shell_velocity"][i] = np.hypot(*sim.shell_velocity[mask].T).max()
        w = hann(t.size, periodic=False)
        rot = np.exp(-1j * phase[mask])
        sync = 2 * np.abs((w[:, None] * detrended * rot[:, None]).sum(axis=0)) / w.sum()
        stats["synchronous_amplitude"][i] = sync.max()
        ph = phase[mask]
        amp_sub, order = _subsynchronous(ph, detrended, w)
        stats["subsynchronous_amplitude"][i] = amp_sub
        stats["subsynchronous_ratio"][i] = order
        d = sim.relative_position[mask]
        stats["subsynchronous_film_amplitude"][i] = _subsynchronous(
            ph, d - _linear_fit(tt, d), w)[0]
        # The waterfall shows the time-domain spectrum (Hz), as a cascade plot does.
        dt = (t[-1] - t[0]) / (t.size - 1)
        nfft = next_fast_len(t.size, real=True)
        freqs = np.fft.rfftfreq(nfft, d=dt)
        amp_t = 2 * np.abs(rfft(w[:, None] * detrended, n=nfft, axis=0)) / w.sum()
        keep = freqs <= 1.6 * 0.5 * (a + b) / (2 * math.pi)
        spectra.append((freqs[keep], amp_t[keep, 0], amp_t[keep, 1]))
    return stats, spectra


def _subsynchronous(phase: np.ndarray, x: np.ndarray, window: np.ndarray
                    ) -> tuple[float, float]:
    """Largest line of ``x`` (columns y, z) between the orders of SUBSYNCHRONOUS_BAND, and
    its order, by order tracking: resampled on a uniform grid of the unbalance phase, a
    component that follows the speed (whirl near 0.5x) is one sharp line in orders however
    much the speed changes across the bin."""
    grid = np.linspace(phase[0], phase[-1], phase.size)
    resampled = np.column_stack([np.interp(grid, phase, x[:, k]) for k in (0, 1)])
    nfft = next_fast_len(4 * phase.size, real=True)
    orders = np.fft.rfftfreq(nfft, d=(grid[1] - grid[0]) / (2 * math.pi))
    amp = 2 * np.abs(rfft(window[:, None] * resampled, n=nfft, axis=0)) / window.sum()
    lo_band, hi_band = SUBSYNCHRONOUS_BAND
    band = (orders >= lo_band) & (orders <= hi_band)
    peak = amp[band].max(axis=1)
    j = int(np.argmax(peak))
    return float(peak[j]), float(orders[band][j])


def _linear_fit(t: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Least-squares line through each column of ``q`` against ``t`` (mean-free)."""
    slope = (t[:, None] * q).sum(axis=0) / (t * t).sum()
    return q.mean(axis=0) + t[:, None] * slope


def _crossing(speeds: np.ndarray, amplitude: np.ndarray, threshold: float, *,
              rising: bool) -> float | None:
    """First speed along the ramp where ``amplitude`` goes above (rising) or back below
    ``threshold``, interpolated between bin centres, linearly in log amplitude."""
    above = amplitude >= threshold
    valid = np.isfinite(amplitude)
    for i in range(speeds.size):
        if not valid[i]:
            return None
        if rising and above[i]:
            if i == 0:
                return float(speeds[0])
            break
        if not rising and i > 0 and above[i - 1] and not above[i]:
            break
    else:
        return None
    # In log amplitude: a growing or decaying vibration is exponential in time, so
    # linear in log between bins (the crossing then hardly depends on the bin size).
    a0, a1 = max(amplitude[i - 1], 1e-300), max(amplitude[i], 1e-300)
    frac = math.log(threshold / a0) / math.log(a1 / a0)
    return float(speeds[i - 1] + frac * (speeds[i] - speeds[i - 1]))


def _ramp(case: Case, start: float, end: float, rate: float, events: list[tuple[float,
          Controller]], t_offset: float, initial: np.ndarray | None, initial_phase: float,
          bins: int, threshold: float, progress: Callable[[float, float], None] | None,
          **solver: Any) -> RampResult:
    duration = abs(end - start) / rate
    schedule = _shift(events, t_offset, t_offset + duration)
    if initial is None:  # the linear response, pulled inside the clearance if it is not
        first = case.with_control(schedule[0][1])
        initial = periodic_start(system_for(first), first, start, initial_phase)
    sim = simulate(case, start, t_end=duration, schedule=schedule, initial=initial,
                   acceleration=math.copysign(rate, end - start), initial_phase=initial_phase,
                   progress=progress, **solver)
    edges = np.linspace(start, end, bins + 1)
    c = case.bearing.radial_clearance
    stats, spectra = _bins(sim, edges)
    ps, py, pz = _poincare(sim)
    direction = "up" if end > start else "down"
    centres = 0.5 * (edges[1:] + edges[:-1])
    return RampResult(
        direction=direction, simulation=sim, t_offset=t_offset,
        speeds=centres, edges=edges, **stats,
        crossing_speed=_crossing(centres, stats["subsynchronous_amplitude"] / c, threshold,
                                 rising=direction == "up"),
        film_crossing_speed=_crossing(centres, stats["subsynchronous_film_amplitude"] / c,
                                      threshold, rising=direction == "up"),
        poincare_speeds=ps, poincare_y=py, poincare_z=pz, spectra=tuple(spectra))


def run_up(case: Case, speed_min: float, speed_max: float, rate: float, *,
           control: Controller | None = None, keep: str = "all",
           direction: str = "up", bins: int = DEFAULT_BINS,
           onset_threshold: float = DEFAULT_ONSET_THRESHOLD,
           schedule: Sequence[tuple[float, Controller]] | None = None,
           method: str = "auto", rtol: float = DEFAULT_RTOL, atol: float = DEFAULT_ATOL,
           samples_per_period: int = DEFAULT_SAMPLES_PER_PERIOD, max_steps: int = DEFAULT_MAX_STEPS,
           contact_ratio: float | None = None,
           progress: Callable[[float, float], None] | None = None,
           memory_hint: str = RAMP_MEMORY_HINT) -> RunUp:
    """Run the rotor up, down, or up and then down, through a linear speed ramp.

    Parameters
    ----------
    case : Case
        Its control law is the law throughout unless ``schedule`` is given.
    control : Controller, optional
        The law instead of the case's own (throughout, unless ``schedule`` is given).
    keep : {"all", "decimated", "bins"}
        What each ramp keeps of its history once it is binned: every sample, every
        :data:`DECIMATION`-th (enough to draw the time history), or only its first and
        last sample (the bins' results are whole either way; the memory needed while a
        ramp runs is the same).
    speed_min, speed_max : float
        The ramp's range, rad/s (``speed_min > 0``).
    rate : float
        |d omega / dt|, rad/s^2 (> 0).
    direction : {"up", "down", "both"}
        "both" runs up and then down from the state and unbalance phase reached.
    bins : int
        Speed bins per ramp; each needs :data:`MIN_BIN_REVOLUTIONS` revolutions.
    onset_threshold : float
        Subsynchronous amplitude, in clearances, in (0, 1), of onset and offset.
    schedule : sequence of (float, Controller), optional
        The law in force from each time on, in the time of the whole run (for "both",
        the run-down starts at ``(speed_max - speed_min) / rate``).
    method, rtol, atol, samples_per_period, max_steps, contact_ratio
        As for :func:`~oilwhirl.analyses.transient.simulate` (``samples_per_period`` counts
        revolutions at the top speed).
    progress : callable, optional
        ``progress(t_reached, t_total)`` over the whole run.
    memory_hint : str
        What to change when the ramp's output would not fit in memory, in the caller's
        words, for the error.

    Returns
    -------
    RunUp
        A ramp that stops early (contact, Ctrl-C, solver failure) keeps its finished
        bins; a run-down after an unfinished run-up is not started.

    Raises
    ------
    InputError
        Bad ranges, rate, bins or threshold, or a run too long to hold in memory.

    Examples
    --------
    >>> from oilwhirl import paper_case
    >>> ru = run_up(paper_case(), 600.0, 700.0, 50.0, bins=5)
    >>> ru.up.crossing_speed is None  # no self-excited vibration up to 700 rad/s
    True
    """
    case = case if control is None else case.with_control(control)
    check_ramp_inputs(speed_min, speed_max, rate, direction, bins, onset_threshold)
    if keep not in KEEP:
        raise InputError(f"keep must be one of {', '.join(KEEP)}, got {keep!r}")
    events = _schedule_events(case, schedule)
    duration = (speed_max - speed_min) / rate
    ramps = 2 if direction == "both" else 1
    n = ramps * output_samples(duration, speed_max, int(samples_per_period), None)
    check_memory(n, memory_hint)
    solver = {"method": method, "rtol": rtol, "atol": atol,
              "samples_per_period": samples_per_period, "max_steps": max_steps,
              "contact_ratio": contact_ratio}
    total = ramps * duration

    def scaled(offset: float) -> Callable[[float, float], None] | None:
        if progress is None:
            return None
        return lambda t, _end: progress(offset + t, total)

    up = down = None
    if direction in ("up", "both"):
        up = _ramp(case, speed_min, speed_max, rate, events, 0.0, None, 0.0, bins,
                   onset_threshold, scaled(0.0), **solver)
        last = up.simulation
    if direction == "down":
        down = _ramp(case, speed_max, speed_min, rate, events, 0.0, None, 0.0, bins,
                     onset_threshold, scaled(0.0), **solver)
        last = down.simulation
    if direction == "both" and up is not None and up.simulation.complete:
        sim = up.simulation
        state = sim.final_state
        down = _ramp(case, speed_max, speed_min, rate, events, duration, state,
                     float(sim.unbalance_phase[-1]), bins, onset_threshold,
                     scaled(duration), **solver)
        last = down.simulation
    return RunUp(case=case, speed_min=float(speed_min), speed_max=float(speed_max),
                 rate=float(rate), onset_threshold=float(onset_threshold),
                 schedule=tuple(events), up=_kept(up, keep), down=_kept(down, keep),
                 status=last.status, message=last.message)


def _kept(ramp: RampResult | None, keep: str) -> RampResult | None:
    if ramp is None or keep == "all":
        return ramp
    sim = ramp.simulation
    every = DECIMATION if keep == "decimated" else max(1, sim.t.size)
    return replace(ramp, simulation=sim.decimated(every))
