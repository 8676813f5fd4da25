"""What the film tables share: their disk cache (one ``.npy`` file per table, keyed by
what built it), their Taylor series in the slenderness, and the workers that build them.

A table is read back only if it has the expected size and is finite; a damaged file is
rebuilt, not trusted. Files are written atomically, so a run interrupted while writing
leaves no half table behind.
"""

from __future__ import annotations

import hashlib
import io
import math
import multiprocessing
import os
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool

import numpy as np

from oilwhirl._caches import data_cache_dir
from oilwhirl.resources import forking_is_safe
from oilwhirl.results.atomic import write_atomic

__all__ = ["cached_table", "check_slenderness", "each_node", "series_sum"]


def check_slenderness(slenderness: float) -> float:
    """``slenderness`` (L over the bore's diameter) as a float, if it is positive."""
    if not (math.isfinite(slenderness) and slenderness > 0):
        raise ValueError(f"slenderness must be positive, got {slenderness!r}")
    return float(slenderness)


def series_sum(series: np.ndarray, slenderness: float, reference: float) -> np.ndarray:
    """The table at ``slenderness`` from its Taylor series (axis 0) in ``lam = (D/L)^2``
    about ``reference``: ``sum_j series[j] delta^j`` with ``delta = lam / lam_ref - 1``.

    A table is built at the journal's slenderness ``L/D_J`` and read at the bore's,
    ``L/(D_J + 2c)``: the clearance moves ``lam`` by ``(1 + 2c/D_J)^2 - 1``, about 5e-3,
    and a series of the third order misses by 1e-9 of it (a node's side of the
    cavitation boundary stays the reference's, which leaves 2e-6 of the Reynolds film's
    force: the tests state it): one table serves every clearance of a bearing."""
    delta = (reference / slenderness) ** 2 - 1.0
    total = np.zeros_like(series[0])
    for coefficient in series[::-1]:  # Horner
        total = total * delta + coefficient
    return total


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


def each_node(function: Callable[[float], np.ndarray], values: np.ndarray
          ) -> list[np.ndarray]:
    """``function`` at every value, on forked workers, one per core (a grooved table is
    12 352 solves, the pi-film's 59 nodes four modal solutions each): where this process
    may fork (Linux, a single thread, not itself a pool's worker) and has more than one
    core; else here. The workers inherit the compiled solver; the results are the
    same."""
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else 1
    if cores < 2 or not forking_is_safe() or multiprocessing.current_process().daemon:
        return [function(float(v)) for v in values]
    try:
        with ProcessPoolExecutor(max_workers=min(cores, len(values)),
                                 mp_context=multiprocessing.get_context("fork")) as pool:
            return list(pool.map(function, [float(v) for v in values]))
    except (OSError, BrokenProcessPool):  # no processes here, or a worker was lost
        return [function(float(v)) for v in values]
