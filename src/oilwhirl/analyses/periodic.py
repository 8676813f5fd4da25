"""What every periodic-orbit analysis shares: the system it runs on and where Newton
starts.

``floquet``, ``continue_periodic`` and the branch switching take a model that is either a
case (the rotor it describes, under its law or ``control=``) or any system of the protocol
:class:`~oilwhirl.systems.protocol.RotorSystem` (a textbook oscillator in the tests), and
read everything else from the system.
"""

from __future__ import annotations

import numpy as np

from oilwhirl.analyses.equilibrium import find_equilibrium
from oilwhirl.analyses.linear import linear_unbalance_response
from oilwhirl.errors import InputError
from oilwhirl.model.case import Case, Controller
from oilwhirl.systems.protocol import RotorSystem
from oilwhirl.systems.rigid import system_for

__all__ = ["ORBIT_SAMPLES", "START_ECCENTRICITY", "periodic_model", "periodic_start"]

ORBIT_SAMPLES = 128
"""Samples per forcing period that a shooting's own dense output gives of its orbit."""
START_ECCENTRICITY = 0.9
"""A start that the linearised response puts beyond this eccentricity ratio (a heavily
loaded rotor, whose linear response may lie outside the clearance) is drawn towards the
equilibrium until it is inside."""


def periodic_model(model: Case | RotorSystem, control: Controller | None
                   ) -> tuple[RotorSystem, Case | None]:
    """The system a periodic analysis runs on, and the case when the model is one."""
    if isinstance(model, Case):
        case = model.with_control(model.control if control is None else control)
        return system_for(case), case
    if not isinstance(model, RotorSystem):
        raise InputError(f"expected a Case or a system, got {type(model).__name__}")
    if control is not None:
        raise InputError("control= applies to a case; a system carries its own law")
    return model, None


def periodic_start(system: RotorSystem, case: Case | None, speed: float, phase: float
                   ) -> np.ndarray:
    """Where Newton starts at the forcing angle ``phase``: the linearised steady
    unbalance response of a case's rotor, or the system's own ``periodic_start``."""
    if case is not None:
        return _inside_the_clearance(system, case, speed,
                                     linear_unbalance_response(case, speed, phase=phase))
    start = getattr(system, "periodic_start", None)
    if start is None:
        raise InputError(f"the {system.name} system has no periodic_start: give a start")
    return np.asarray(start(speed, phase), dtype=float)


def _inside_the_clearance(system: RotorSystem, case: Case, speed: float, x: np.ndarray
                          ) -> np.ndarray:
    """``x`` itself if the film's eccentricity ratio there is below
    :data:`START_ECCENTRICITY`, else the point of the segment from the equilibrium to
    ``x`` where it is (bisection on the segment)."""
    gap, p = system.equations().gap, system.parameters(speed)
    if gap(np.ascontiguousarray(x), p) < START_ECCENTRICITY:
        return x
    rest = system.static_state(find_equilibrium(case, speed))  # type: ignore[attr-defined]
    eq = np.r_[rest, np.zeros_like(rest)]
    lo, hi = 0.0, 1.0
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        if gap(np.ascontiguousarray(eq + mid * (x - eq)), p) < START_ECCENTRICITY:
            lo = mid
        else:
            hi = mid
    return eq + lo * (x - eq)
