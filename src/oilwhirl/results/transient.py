"""Result of a transient run: histories and solver diagnostics per phase.

Frozen result types only: the analyses (:mod:`oilwhirl.analyses`) compute them, drawing
and files read them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from oilwhirl.model.case import Case, Controller
from oilwhirl.results.base import ComparableResult

if TYPE_CHECKING:
    pass

__all__ = ["PhaseStats", "Simulation"]


@dataclass(frozen=True)
class PhaseStats:
    """Solver diagnostics of one phase (one shell law)."""

    control: Controller
    method: str
    t_start: float
    t_end: float
    status: str
    accepted_steps: int
    rejected_steps: int
    rhs_evaluations: int
    jacobian_evaluations: int
    lu_decompositions: int
    contact_rejections: int
    wall_time_s: float = field(compare=False)
    steps_by_method: tuple[tuple[str, int], ...] = ()
    """Where ``auto`` changed the integrator within the phase, the accepted steps of
    each method, in the order first used (``method`` is then their names joined by
    "+"); empty for a phase of one method."""

    def as_dict(self) -> dict[str, object]:
        """JSON-ready."""
        return {
            "control": self.control.as_dict(),
            "method": self.method, "t_start": self.t_start, "t_end": self.t_end,
            "status": self.status, "steps": self.accepted_steps,
            "rejected_steps": self.rejected_steps, "rhs_evaluations": self.rhs_evaluations,
            "jacobian_evaluations": self.jacobian_evaluations,
            "lu_decompositions": self.lu_decompositions,
            "contact_rejections": self.contact_rejections, "wall_time_s": self.wall_time_s,
            "steps_by_method": dict(self.steps_by_method) or {self.method: self.accepted_steps},
        }


@dataclass(frozen=True, eq=False)
class Simulation(ComparableResult):
    """A transient run: time histories on the output grid and solver diagnostics.

    Arrays have one row per sample; vectors are (y, z) in SI units. Film forces are per
    bearing (the rotor has two identical ones).

    Attributes
    ----------
    case : Case
    speed : float
        rad/s, at t = 0 (the run's speed unless it is a ramp).
    control : Controller
        The controller of the run: the law in force before ``switch_off_at`` (for the
        whole run if the schedule never changes it).
    switch_off_at : float or None
        First time the controller is switched off, s.
    schedule : tuple of (float, Controller)
        The law in force from each start time on (the first starts at 0); phase k of
        the samples is interval k.
    t : ndarray, shape (n,)
        s.
    journal_position, journal_velocity, journal_acceleration : ndarray, shape (n, 2)
        m, m/s, m/s^2.
    shell_position, shell_velocity : ndarray, shape (n, 2)
        m, m/s (what the actuators must deliver).
    relative_position : ndarray, shape (n, 2)
        d = q_J - q_B, m.
    film_force : ndarray, shape (n, 2)
        Force of the oil film on one journal, N.
    transmitted_force : ndarray, shape (n, 2)
        Force one bearing passes to the stationary part, N: the film force on the shell
        (= -film_force), carried to the casing by the massless shell and its actuator.
    eccentricity_ratio : ndarray, shape (n,)
        |d| / c.
    phase : ndarray of int, shape (n,)
        0 before the switch-off, 1 after.
    status : str
        "ok", "contact", "step_size_collapse", "step_limit" or "interrupted".
    message : str
    t_reached : float
        Time the integration reached (= t_end unless it stopped early).
    phases : tuple of PhaseStats
        Solver counters and integration wall time per phase.
    compile_time_s : float
        Time this call spent compiling or loading the kernels (0 once they are loaded).
    acceleration : float
        d omega / dt, rad/s^2: the speed is ``speed + acceleration t`` (0: constant).
    initial_phase : float
        Unbalance phase at t = 0, rad.
    stations : tuple of str
        The rotor's stations (the rigid rotor's journal; a Jeffcott rotor's disc and
        bearings): the journal, shell, film and eccentricity histories above are those
        of its first bearing, the eccentricity ratio the larger of its bearings'.
    station_position : ndarray, shape (n, stations, 2), or None
        Every station's position, m.
    bearings : tuple of str
        The names of the bearings whose own histories follow (empty for the paper's
        symmetric rotor, whose two bearings do the same: the histories above).
    bearing_relative_position, bearing_relative_velocity, bearing_shell_position,
    bearing_shell_velocity, bearing_film_force : ndarray, shape (n, bearings, 2), or None
        Each bearing's ``d`` (m), ``u`` (m/s), shell position (m) and velocity (m/s) and
        the force on its journal (N): a film's at its ``(d, u)``, a linear support's
        ``-K q - C v`` (its shell does not move).
    bearing_eccentricity_ratio : ndarray, shape (n, bearings), or None
        Each film's ``|d| / c``; NaN for a linear support, which has no clearance.
    final_state : ndarray or None
        The system's whole state where the run stopped (a run that goes on from here
        starts from it).
    """

    case: Case
    speed: float
    control: Controller
    switch_off_at: float | None
    t_end: float
    schedule: tuple[tuple[float, Controller], ...]
    t: np.ndarray
    journal_position: np.ndarray
    journal_velocity: np.ndarray
    journal_acceleration: np.ndarray
    shell_position: np.ndarray
    shell_velocity: np.ndarray
    relative_position: np.ndarray
    film_force: np.ndarray
    transmitted_force: np.ndarray
    eccentricity_ratio: np.ndarray
    phase: np.ndarray
    status: str
    message: str
    t_reached: float
    rtol: float
    atol: float
    phases: tuple[PhaseStats, ...] = field(default_factory=tuple)
    compile_time_s: float = field(default=0.0, compare=False)
    acceleration: float = 0.0
    initial_phase: float = 0.0
    stations: tuple[str, ...] = ("journal",)
    station_position: np.ndarray | None = None
    bearings: tuple[str, ...] = ()
    bearing_relative_position: np.ndarray | None = None
    bearing_relative_velocity: np.ndarray | None = None
    bearing_shell_position: np.ndarray | None = None
    bearing_shell_velocity: np.ndarray | None = None
    bearing_film_force: np.ndarray | None = None
    bearing_eccentricity_ratio: np.ndarray | None = None
    final_state: np.ndarray | None = field(default=None, compare=False)

    @property
    def speeds(self) -> np.ndarray:
        """The rotor speed at each sample, rad/s."""
        return self.speed + self.acceleration * self.t

    @property
    def unbalance_phase(self) -> np.ndarray:
        """The unbalance's angle at each sample, rad: the integral of the speed."""
        return self.initial_phase + (self.speed + 0.5 * self.acceleration * self.t) * self.t

    @property
    def complete(self) -> bool:
        """True if the run reached ``t_end``."""
        return self.status == "ok"

    @property
    def rotor_frequency_hz(self) -> float:
        """omega / (2 pi)."""
        return self.speed / (2 * math.pi)

    @property
    def wall_time_s(self) -> float:
        """Integration wall time, all phases."""
        return sum(ph.wall_time_s for ph in self.phases)

    @property
    def nbytes(self) -> int:
        """Bytes held by the histories."""
        return sum(v.nbytes for v in vars(self).values() if isinstance(v, np.ndarray))

    def decimated(self, every: int) -> Simulation:
        """The same run keeping every ``every``-th sample of its histories (and the
        last, so that the final state stays), e.g. to hold a long ramp's binned results
        without its full history."""
        if not (isinstance(every, int) and every >= 1):
            raise ValueError(f"every must be a positive integer, got {every!r}")
        n = self.t.size
        keep = np.unique(np.r_[np.arange(0, n, every), n - 1]) if n else np.arange(0)
        sliced: dict[str, Any] = {name: value[keep] for name, value in vars(self).items()
                                  if isinstance(value, np.ndarray) and value.shape[:1] == (n,)
                                  and name != "final_state"}
        return replace(self, **sliced)

    def totals(self) -> dict[str, int]:
        """Steps, rejected steps, right-hand-side and Jacobian evaluations, all phases."""
        return {
            "steps": sum(ph.accepted_steps for ph in self.phases),
            "rejected_steps": sum(ph.rejected_steps for ph in self.phases),
            "rhs_evaluations": sum(ph.rhs_evaluations for ph in self.phases),
            "jacobian_evaluations": sum(ph.jacobian_evaluations for ph in self.phases),
        }
