"""What a system hands to the integrators: its compiled functions, of fixed signatures.

The integrators (:mod:`oilwhirl.solvers.integrators`) know no physics. A system is an ODE
``y' = f(t, y; p)`` given by three compiled functions and a flag:

- ``rhs(t, y, p, out) -> int``: ``f`` into ``out``; non-zero when ``y`` lies outside the
  system's domain (for the rotor: the journal on or beyond the shell), which makes the
  integrator reject the step and retry smaller;
- ``jacobian(t, y, p, jac, dfdt) -> int``: ``df/dy`` into ``jac`` and ``df/dt`` into
  ``dfdt`` (Rodas4 needs both, exactly);
- ``gap(y, p) -> float``: how far into its domain boundary ``y`` is (for the rotor the
  film's eccentricity ratio; >= the contact ratio stops the run);
- ``second_order``: ``y = (x, x')`` with ``dx/dt`` the second half of ``y``, so that
  Rodas4 may solve through a half-size Schur complement.

``p`` is the system's parameter vector (float64). The signatures below are the contract;
the functions are numba dispatchers compiled for exactly them.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from numba import types

__all__ = ["GAP_SIGNATURE", "JACOBIAN_SIGNATURE", "RHS_SIGNATURE", "System"]

_V = types.float64[::1]
RHS_SIGNATURE = types.int64(types.float64, _V, _V, _V)
JACOBIAN_SIGNATURE = types.int64(types.float64, _V, _V, types.float64[:, ::1], _V)
GAP_SIGNATURE = types.float64(_V, _V)


@dataclass(frozen=True)
class System:
    """A system of ODEs for the integrators (see the module docstring)."""

    name: str
    size: int
    rhs: Any
    jacobian: Any
    gap: Any
    second_order: bool = False
