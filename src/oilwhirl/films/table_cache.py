"""The film tables' disk cache: one ``.npy`` file per table, keyed by what built it.

A table is read back only if it has the expected size and is finite; a damaged file is
rebuilt, not trusted. Files are written atomically, so a run interrupted while writing
leaves no half table behind.
"""

from __future__ import annotations

import hashlib
import io
import math
from collections.abc import Callable

import numpy as np

from oilwhirl._caches import data_cache_dir
from oilwhirl.results.atomic import write_atomic

__all__ = ["cached_table", "check_slenderness"]


def check_slenderness(slenderness: float) -> float:
    """``slenderness`` (L over the bore's diameter) as a float, if it is positive."""
    if not (math.isfinite(slenderness) and slenderness > 0):
        raise ValueError(f"slenderness must be positive, got {slenderness!r}")
    return float(slenderness)


def cached_table(name: str, key: object, size: int,
                 build: Callable[[], np.ndarray]) -> np.ndarray:
    """The table ``name`` for ``key`` (its ``repr`` is hashed) from the disk cache, or
    ``build()`` and cached."""
    digest = hashlib.sha256(repr(key).encode()).hexdigest()[:20]
    path = data_cache_dir("films") / f"{name}-{digest}.npy"
    if path.exists():
        try:
            block = np.load(path, allow_pickle=False)
            if block.shape == (size,) and np.all(np.isfinite(block)):
                return block
        except (OSError, ValueError):
            pass  # a damaged file is rebuilt
    block = build()
    buf = io.BytesIO()
    np.save(buf, block, allow_pickle=False)
    write_atomic(path, buf.getvalue())
    return block
