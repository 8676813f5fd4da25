"""Floquet multipliers as every periodic analysis reads them: ordered, counted, named.

References
----------
.. [1] R. Seydel, *Practical Bifurcation and Stability Analysis*, 3rd ed., Springer 2010,
   Section 7.4 (how a multiplier leaves the unit circle).
"""

from __future__ import annotations

import numpy as np

__all__ = ["by_modulus", "crossing_kind", "outside_unit_circle"]


def by_modulus(mu: np.ndarray) -> np.ndarray:
    """The multipliers, largest modulus first (ties in their given order)."""
    return mu[np.argsort(-np.abs(mu), kind="stable")]


def outside_unit_circle(mu: np.ndarray) -> int:
    """How many multipliers lie outside the unit circle."""
    return int(np.count_nonzero(np.abs(mu) > 1.0))


def crossing_kind(z: complex) -> str:
    """What a multiplier on the unit circle means: through -1 a period doubling, through
    +1 a fold, a complex pair a Neimark-Sacker bifurcation.

    Nearly double real multipliers (two crossing -1 together, as under the paper's PD
    law) come out of the eigenvalue solver with imaginary parts ~ sqrt(eps): 1e-3
    relative tells them from a complex pair.
    """
    if abs(z.imag) > 1e-3 * abs(z):
        return "neimark_sacker"
    return "period_doubling" if z.real < 0 else "fold"
