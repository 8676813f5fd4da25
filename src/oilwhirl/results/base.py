"""What every result type shares: equality that understands numpy arrays, and its
JSON form as an xarray Dataset.

A frozen dataclass compares its fields as a tuple, and ``array == array`` is an array,
so ``==`` on two results holding arrays raises ``ValueError: The truth value of an array
... is ambiguous``. Results inherit :class:`ComparableResult` (with ``eq=False`` on the
dataclass) and compare field by field, arrays with :func:`numpy.array_equal`.
"""

from __future__ import annotations

from dataclasses import fields
from typing import Any

import numpy as np

__all__ = ["ComparableResult"]


def _equal(a: Any, b: Any) -> bool:
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return bool(np.array_equal(a, b, equal_nan=True))
    if isinstance(a, tuple | list) and isinstance(b, tuple | list):
        return len(a) == len(b) and all(_equal(x, y) for x, y in zip(a, b, strict=True))
    return bool(a == b)


class ComparableResult:
    """Mixin: ``==`` compares every dataclass field but those declared with
    ``field(compare=False)`` (timings); arrays element by element, NaN equal to NaN.
    Results are not hashable (they hold arrays)."""

    __hash__ = None  # type: ignore[assignment]

    def __eq__(self, other: object) -> bool:
        if type(other) is not type(self):
            return NotImplemented
        return all(_equal(getattr(self, f.name), getattr(other, f.name))
                   for f in fields(self) if f.compare)  # type: ignore[arg-type]

    def to_dataset(self) -> Any:
        """The result as an xarray Dataset: its ``as_dict()`` (the ``--json`` object) by
        the rules of :mod:`oilwhirl.results.dataset`, titled by the type's summary."""
        from oilwhirl.results.dataset import report_dataset  # noqa: PLC0415 - xarray on use

        title = (type(self).__doc__ or type(self).__name__).strip().splitlines()[0]
        return report_dataset(self.as_dict(), title)  # type: ignore[attr-defined]
