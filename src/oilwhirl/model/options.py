"""Solver options people type: the one default tolerance and the range that is accepted.

Kept apart from the compiled modules so that the command line can check an option
without loading numba.
"""

from __future__ import annotations

import math
import numbers
import sys
from typing import TypeGuard

from oilwhirl.errors import InputError

__all__ = [
    "BOUNDARY_STEP",
    "DEFAULT_ATOL",
    "DEFAULT_BINS",
    "DEFAULT_MAX_STEPS",
    "DEFAULT_ONSET_THRESHOLD",
    "DEFAULT_RTOL",
    "DEFAULT_SAMPLES_PER_PERIOD",
    "HOPF_SPEED_RANGE",
    "MAX_ECCENTRICITY_RATIO",
    "MAX_POINTS_FORCED",
    "MAX_POINTS_WHIRL",
    "MIN_SPECTRUM_REVOLUTIONS",
    "SPEED_TOL",
    "TOLERANCE_RANGE",
    "check_speed_range",
    "check_tolerance",
    "is_real_number",
]

DEFAULT_RTOL = 1e-7
"""Default relative tolerance of ``simulate`` and ``oilwhirl simulate`` (one default).

Chosen by the tolerance study in ``benchmarks/bench_transient.py``: at 1e-7 every number
of the run summary moves by less than 0.1 % when both tolerances are divided by 100, for
speeds 100-3000 rad/s, uncontrolled, P and PD with kd from 1e-4 to 10 s, in both phases.
"""
DEFAULT_ATOL = 1e-7
"""Default absolute tolerance, in clearances (see
``oilwhirl.systems.rigid.rotor_error_control``)."""
TOLERANCE_RANGE = (1e-13, 1e-2)
"""Tolerances outside this range are refused: looser cannot give a meaningful orbit near
the shell, tighter is below what double precision resolves over a run."""

# The analyses' defaults that the command line shows as its own: one value each, read by
# both (the command line without loading the analyses).
DEFAULT_MAX_STEPS = 50_000_000
"""Accepted plus rejected steps per phase of a transient or ramp."""
DEFAULT_SAMPLES_PER_PERIOD = 64
"""Output samples per revolution of a transient or ramp."""
SPEED_TOL = 1e-3
"""rad/s to which a continuation locates its bifurcations."""
MAX_ECCENTRICITY_RATIO = 0.98
"""A whirl branch stops when the film's eccentricity ratio on its orbit exceeds this."""
MAX_POINTS_FORCED = 2000
"""Points after which a branch of forced orbits stops (status point_limit)."""
MAX_POINTS_WHIRL = 400
"""Points after which a branch of whirl cycles stops."""
HOPF_SPEED_RANGE = (10.0, 1e5)
"""rad/s searched for the Hopf point of the balanced rotor."""
BOUNDARY_STEP = 0.04
"""First step of a traced boundary, as a fraction of the plane's scaled size."""
DEFAULT_BINS = 50
"""Speed bins of a ramp: 2 % of the range each."""
DEFAULT_ONSET_THRESHOLD = 0.05
"""Subsynchronous amplitude, in clearances, that marks self-excited vibration."""
MIN_SPECTRUM_REVOLUTIONS = 4
"""A window shorter than this many revolutions gives no dominant frequency: the Hann
window's main lobe is 4 bins wide, so fewer revolutions cannot tell 1x from 0.5x."""


def is_real_number(value: object) -> TypeGuard[float]:
    """Whether ``value`` is a real number: numpy scalars are (``numbers.Real``), booleans
    (Python's or numpy's) are not.

    numpy is consulted only if something has imported it already: a value cannot be a
    numpy scalar otherwise, and reading the command line should not load numpy.
    """
    if not isinstance(value, numbers.Real) or isinstance(value, bool):
        return False
    np = sys.modules.get("numpy")
    return np is None or not isinstance(value, np.bool_)


def check_speed_range(speed_min: float, speed_max: float) -> None:
    """InputError unless ``0 < speed_min < speed_max``, both finite (rad/s): the one check
    of a speed range, shared by every analysis and the command line."""
    for name, v in (("speed-min", speed_min), ("speed-max", speed_max)):
        if not (is_real_number(v) and math.isfinite(v) and v > 0):
            raise InputError(f"{name} must be a positive finite angular speed, got {v!r}")
    if not speed_max > speed_min:
        raise InputError(f"the speed range is empty: speed-max ({speed_max:g} rad/s) must "
                         f"exceed speed-min ({speed_min:g} rad/s)")


def check_tolerance(name: str, value: float) -> float:
    """``value`` as a float if it is a usable tolerance, else InputError saying the range."""
    lo, hi = TOLERANCE_RANGE
    ok = is_real_number(value) and math.isfinite(value) and lo <= value <= hi
    if not ok:
        raise InputError(f"{name} must lie in [{lo:g}, {hi:g}], got {value!r}"
                         + (" (looser cannot resolve the film near the shell)"
                            if isinstance(value, numbers.Real) and value > hi else ""))
    return float(value)
