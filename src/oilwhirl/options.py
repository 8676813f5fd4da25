"""Solver options people type: the one default tolerance and the range that is accepted.

Kept apart from the compiled modules so that the command line can check an option
without loading numba.
"""

from __future__ import annotations

import math
import numbers

import numpy as np

from .errors import InputError

__all__ = ["DEFAULT_ATOL", "DEFAULT_RTOL", "TOLERANCE_RANGE", "check_tolerance"]

DEFAULT_RTOL = 1e-7
"""Default relative tolerance of ``simulate`` and ``oilwhirl simulate`` (one default).

Chosen by the tolerance study in ``benchmarks/bench_transient.py``: at 1e-7 every number
of the run summary moves by less than 0.1 % when both tolerances are divided by 100, for
speeds 100-3000 rad/s, uncontrolled, P and PD with kd from 1e-4 to 10 s, in both phases.
"""
DEFAULT_ATOL = 1e-7
"""Default absolute tolerance, in clearances (see ``oilwhirl.dynamics.rotor_error_control``)."""
TOLERANCE_RANGE = (1e-13, 1e-2)
"""Tolerances outside this range are refused: looser cannot give a meaningful orbit near
the shell, tighter is below what double precision resolves over a run."""

def check_tolerance(name: str, value: float) -> float:
    """``value`` as a float if it is a usable tolerance, else InputError saying the range."""
    lo, hi = TOLERANCE_RANGE
    ok = (isinstance(value, numbers.Real) and not isinstance(value, bool | np.bool_)
          and math.isfinite(value) and lo <= value <= hi)
    if not ok:
        raise InputError(f"{name} must lie in [{lo:g}, {hi:g}], got {value!r}"
                         + (" (looser cannot resolve the film near the shell)"
                            if isinstance(value, numbers.Real) and value > hi else ""))
    return float(value)
