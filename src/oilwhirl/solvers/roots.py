"""A bracketed scalar root: Brent's method as scipy's ``brentq`` runs it.

Written here because importing ``scipy.optimize`` costs 0.4-0.7 s, more than a whole
cached ``oilwhirl equilibrium`` may take. The steps are those of scipy's C routine
(``scipy/optimize/Zeros/brentq.c``: inverse quadratic extrapolation, secant, bisection
when a step is not short enough), so the roots are the same to the last bit;
``tests/test_roots.py`` checks that against scipy.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from oilwhirl.errors import ConvergenceError

__all__ = ["brentq"]

_RTOL = 4 * 2.0 ** -52


def brentq(f: Callable[[float], float], a: float, b: float, *, xtol: float = 2e-12,
           rtol: float = _RTOL, maxiter: int = 100) -> float:
    """A root of ``f`` in ``[a, b]``, where ``f(a)`` and ``f(b)`` differ in sign, to
    ``xtol + rtol |x|``.

    Raises ValueError if ``f(a)`` and ``f(b)`` have the same sign and ConvergenceError
    after ``maxiter`` iterations.
    """
    if not (xtol > 0 and rtol >= _RTOL):
        raise ValueError(f"xtol must be > 0 and rtol >= {_RTOL:g}")
    x_pre, x_cur = float(a), float(b)
    f_pre, f_cur = float(f(x_pre)), float(f(x_cur))
    if f_pre == 0:
        return x_pre
    if f_cur == 0:
        return x_cur
    if math.copysign(1.0, f_pre) == math.copysign(1.0, f_cur):
        raise ValueError("f(a) and f(b) must have different signs")
    x_blk = f_blk = s_pre = s_cur = 0.0
    for _ in range(maxiter):
        if f_pre != 0 and f_cur != 0 and (
                math.copysign(1.0, f_pre) != math.copysign(1.0, f_cur)):
            x_blk, f_blk = x_pre, f_pre
            s_pre = s_cur = x_cur - x_pre
        if abs(f_blk) < abs(f_cur):  # keep the best estimate in x_cur
            x_pre, x_cur, x_blk = x_cur, x_blk, x_cur
            f_pre, f_cur, f_blk = f_cur, f_blk, f_cur
        delta = (xtol + rtol * abs(x_cur)) / 2
        s_bis = (x_blk - x_cur) / 2
        if f_cur == 0 or abs(s_bis) < delta:
            return x_cur
        if abs(s_pre) > delta and abs(f_cur) < abs(f_pre):
            if x_pre == x_blk:  # secant
                denominator = f_cur - f_pre
                numerator = -f_cur * (x_cur - x_pre)
            else:  # inverse quadratic extrapolation
                d_pre = (f_pre - f_cur) / (x_pre - x_cur)
                d_blk = (f_blk - f_cur) / (x_blk - x_cur)
                denominator = d_blk * d_pre * (f_blk - f_pre)
                numerator = -f_cur * (f_blk * d_blk - f_pre * d_pre)
            # a flat interpolant (equal values, or products that underflow) has no step:
            # bisect, as scipy's C code does when its step comes out infinite
            s_try = numerator / denominator if denominator != 0 else math.inf
            if 2 * abs(s_try) < min(abs(s_pre), 3 * abs(s_bis) - delta):
                s_pre, s_cur = s_cur, s_try  # a good short step
            else:
                s_pre = s_cur = s_bis
        else:
            s_pre = s_cur = s_bis
        x_pre, f_pre = x_cur, f_cur
        x_cur += s_cur if abs(s_cur) > delta else math.copysign(delta, s_bis)
        f_cur = float(f(x_cur))
    raise ConvergenceError(f"Brent's method did not converge in {maxiter} iterations "
                           f"(bracket [{min(x_cur, x_blk):.17g}, {max(x_cur, x_blk):.17g}])")
