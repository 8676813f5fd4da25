"""The hand-written Brent root against scipy's brentq, whose algorithm it follows."""

from __future__ import annotations

import math

import pytest
from scipy.optimize import brentq as scipy_brentq

from oilwhirl.errors import ConvergenceError
from oilwhirl.solvers.roots import brentq

FUNCTIONS = [
    (lambda x: x ** 3 - 2 * x - 5, 2.0, 3.0),  # Wallis's cubic
    (lambda x: math.cos(x) - x, 0.0, 1.0),
    (lambda x: math.exp(x) - 1e-3, -20.0, 5.0),
    (lambda x: math.log(x) + 30, 1e-150, 1.0),  # equilibrium's log-load form
    (lambda x: (x - 0.3) ** 3, 0.0, 1.0),  # a triple root: bisection's turn
    (lambda x: math.atan(1e4 * (x - 0.123)), -1.0, 2.0),  # steep
    (lambda x: x - 1e-300, 0.0, 1.0),
]


@pytest.mark.parametrize("k", range(len(FUNCTIONS)))
@pytest.mark.parametrize("tolerances", [{}, {"xtol": 1e-9}, {"xtol": 1e-16, "rtol": 1e-14}])
def test_same_root_as_scipy(k: int, tolerances: dict[str, float]) -> None:
    """Same steps as scipy's C routine, so the same root to the last bit, or the same
    failure to converge in 100 iterations (the triple root at the tightest tolerance)."""
    f, a, b = FUNCTIONS[k]
    try:
        reference = scipy_brentq(f, a, b, **tolerances)
    except RuntimeError:
        with pytest.raises(ConvergenceError):
            brentq(f, a, b, **tolerances)
        return
    assert brentq(f, a, b, **tolerances) == reference


def test_bracket_and_iteration_limit() -> None:
    with pytest.raises(ValueError, match="different signs"):
        brentq(lambda x: x * x + 1, -1.0, 1.0)
    with pytest.raises(ConvergenceError, match="did not converge in 3"):
        brentq(lambda x: math.cos(x) - x, 0.0, 1.0, maxiter=3)
    assert brentq(lambda x: x, 0.0, 1.0) == 0.0
