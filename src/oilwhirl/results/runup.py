"""Results of a run-up or run-down: its ramps binned in speed.

Frozen result types only: the analyses (:mod:`oilwhirl.analyses`) compute them, drawing
and files read them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from oilwhirl.model.case import Case, Controller
from oilwhirl.results.base import ComparableResult

if TYPE_CHECKING:
    from oilwhirl.results.transient import Simulation

__all__ = ["SUBSYNCHRONOUS_BAND", "RampResult", "RunUp"]


SUBSYNCHRONOUS_BAND = (0.1, 0.9)
"""Frequencies, in multiples of the rotor frequency, searched for subsynchronous peaks."""


@dataclass(frozen=True, eq=False)
class RampResult(ComparableResult):
    """One ramp (up or down) of a :class:`RunUp`, binned in speed.

    Bin arrays have one entry per bin, in the order of the ramp (increasing speed for
    "up", decreasing for "down"); bins the run did not finish are NaN.

    Attributes
    ----------
    direction : {"up", "down"}
    simulation : Simulation
        The ramp's transient; its time starts at 0 (``t_offset`` in the whole run).
    t_offset : float
        Start of this ramp in the whole run, s.
    speeds : ndarray
        Bin centres, rad/s.
    edges : ndarray, shape (bins + 1,)
        Bin edges in the order of the ramp, rad/s.
    crossing_speed : float or None
        Onset (up) or offset (down) of subsynchronous vibration, rad/s.
    film_crossing_speed : float or None
        The same for the film's relative motion (differs under a shell law).
    poincare_speeds, poincare_y, poincare_z : ndarray
        Once per revolution (unbalance phase a multiple of 2 pi): the speed and the
        journal position, rad/s and m.
    spectra : tuple of (frequencies_hz, amplitude_y, amplitude_z) per bin
        The bins' Hann amplitude spectra, for the waterfall.
    """

    direction: str
    simulation: Simulation
    t_offset: float
    speeds: np.ndarray
    edges: np.ndarray
    amplitude_y: np.ndarray
    amplitude_z: np.ndarray
    max_eccentricity_ratio: np.ndarray
    synchronous_amplitude: np.ndarray
    subsynchronous_amplitude: np.ndarray
    subsynchronous_ratio: np.ndarray
    max_transmitted_force: np.ndarray
    max_shell_displacement: np.ndarray
    max_shell_velocity: np.ndarray
    subsynchronous_film_amplitude: np.ndarray
    crossing_speed: float | None
    film_crossing_speed: float | None
    poincare_speeds: np.ndarray
    poincare_y: np.ndarray
    poincare_z: np.ndarray
    spectra: tuple[tuple[np.ndarray, np.ndarray, np.ndarray], ...] = field(repr=False)

    def as_dict(self) -> dict[str, Any]:
        """The ``up`` / ``down`` object of ``oilwhirl runup --json`` (SI; null = no bin)."""
        def listed(a: np.ndarray) -> list[float | None]:
            return [None if not math.isfinite(v) else float(v) for v in a]

        crossing = "onset_speed" if self.direction == "up" else "offset_speed"
        sim = self.simulation
        return {
            "speeds": listed(self.speeds),
            "amplitude_y": listed(self.amplitude_y),
            "amplitude_z": listed(self.amplitude_z),
            "max_eccentricity_ratio": listed(self.max_eccentricity_ratio),
            "synchronous_amplitude": listed(self.synchronous_amplitude),
            "subsynchronous_amplitude": listed(self.subsynchronous_amplitude),
            "subsynchronous_ratio": listed(self.subsynchronous_ratio),
            "max_transmitted_force": listed(self.max_transmitted_force),
            "max_shell_displacement": listed(self.max_shell_displacement),
            "max_shell_velocity": listed(self.max_shell_velocity),
            "subsynchronous_film_amplitude": listed(self.subsynchronous_film_amplitude),
            crossing: self.crossing_speed,
            f"film_{crossing}": self.film_crossing_speed,
            "speed_start": sim.speed,
            "rate": sim.acceleration,
            "t_start": self.t_offset,
            "t_end": self.t_offset + sim.t_end,
            "t_reached": self.t_offset + sim.t_reached,
            "status": sim.status, "complete": sim.complete, "message": sim.message,
            **sim.totals(), "wall_time_s": sim.wall_time_s,
            "phases": [ph.as_dict() for ph in sim.phases],
        }


@dataclass(frozen=True, eq=False)
class RunUp(ComparableResult):
    """A run-up, a run-down, or both, of one case under one schedule of laws.

    Attributes
    ----------
    case : Case
    speed_min, speed_max : float
        rad/s.
    rate : float
        |d omega / dt|, rad/s^2.
    onset_threshold : float
        Subsynchronous amplitude of onset and offset, in clearances.
    schedule : tuple of (float, Controller)
        The law from each time on, in the time of the whole run.
    up, down : RampResult or None
    status, message : str
        Of the last ramp run ("ok" when every ramp finished).
    """

    case: Case
    speed_min: float
    speed_max: float
    rate: float
    onset_threshold: float
    schedule: tuple[tuple[float, Controller], ...]
    up: RampResult | None
    down: RampResult | None
    status: str
    message: str

    @property
    def complete(self) -> bool:
        """True if every ramp asked for ran to its end."""
        return self.status == "ok"

    @property
    def ramps(self) -> tuple[RampResult, ...]:
        """The ramps run, in time order."""
        return tuple(r for r in (self.up, self.down) if r is not None)

    @property
    def hysteresis(self) -> float | None:
        """Onset minus offset speed, rad/s, when both exist: how far below its onset a
        self-excited vibration persists on the way down."""
        if self.up is None or self.down is None:
            return None
        on, off = self.up.crossing_speed, self.down.crossing_speed
        return None if on is None or off is None else on - off

    def totals(self) -> dict[str, int]:
        """Solver counters over all ramps."""
        out: dict[str, int] = {}
        for ramp in self.ramps:
            for k, v in ramp.simulation.totals().items():
                out[k] = out.get(k, 0) + v
        return out

    def as_dict(self) -> dict[str, Any]:
        """What ``oilwhirl runup --json`` prints (SI units)."""
        out: dict[str, Any] = {
            "speed_min": self.speed_min, "speed_max": self.speed_max, "rate": self.rate,
            "bins": int(self.ramps[0].speeds.size) if self.ramps else 0,
            "onset_threshold": self.onset_threshold,
            "subsynchronous_band": list(SUBSYNCHRONOUS_BAND),
            "schedule": [{"t_start": t, "control": law.as_dict()} for t, law in self.schedule],
            "status": self.status, "complete": self.complete, "message": self.message,
            **self.totals(),
            "wall_time_s": sum(r.simulation.wall_time_s for r in self.ramps),
        }
        if self.up is not None:
            out["up"] = self.up.as_dict()
        if self.down is not None:
            out["down"] = self.down.as_dict()
        if self.up is not None and self.down is not None:
            out["hysteresis"] = self.hysteresis
        return out
