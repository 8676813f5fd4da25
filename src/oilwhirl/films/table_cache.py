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
from oilwhirl.resources import die_with_parent, forking_is_safe
from oilwhirl.results.atomic import write_atomic

__all__ = ["NODES_PER_OCTAVE", "cached_table", "check_slenderness", "each_node",
           "reference_slenderness", "series_sum"]

NODES_PER_OCTAVE = 16
"""The slenderness nodes ``2^(k/16)`` at which the tables are built
(:func:`reference_slenderness`): 4.4 % apart, so that a table serves the L/D within
2.2 % of its node, and 0.25, 0.5, 1 and 2 are nodes."""


def check_slenderness(slenderness: float) -> float:
    """``slenderness`` (L over the bore's diameter) as a float, if it is positive."""
    if not (math.isfinite(slenderness) and slenderness > 0):
        raise ValueError(f"slenderness must be positive, got {slenderness!r}")
    return float(slenderness)


def reference_slenderness(slenderness: float) -> float:
    """The node ``2^(k/16)`` nearest ``slenderness`` in ratio: the L/D at which the table
    of a bearing of that L/D is built (:func:`series_sum` carries it to the bearing's).

    A sweep or a stability boundary over a bearing's length or diameter builds one
    table per node it crosses instead of one per value (a boundary in (speed, length)
    had built 235 tables); a bearing whose journal's L/D is a node (0.5, 1) is read at
    the same distance from its table as before the nodes."""
    k = round(NODES_PER_OCTAVE * math.log2(check_slenderness(slenderness)))
    return 2.0 ** (k / NODES_PER_OCTAVE)


def series_sum(series: np.ndarray, slenderness: float, reference: float) -> np.ndarray:
    """The table at ``slenderness`` from its Taylor series (axis 0) in ``lam = (D/L)^2``
    about ``reference``: ``sum_j series[j] delta^j`` with ``delta = lam / lam_ref - 1``.

    A table is built at the node nearest the journal's slenderness ``L/D_J``
    (:func:`reference_slenderness`) and read at the bore's, ``L/(D_J + 2c)``: the
    node is within 4.4 % of ``lam`` and the clearance moves it by
    ``(1 + 2c/D_J)^2 - 1``, about 5e-3 more. At the third order the pi-film's series
    misses by 3e-6 of its largest coefficient at ``delta = 4.5e-2`` (2e-9 at 5e-3);
    the Reynolds film's by 1e-4 at most and 3e-6 in the median (8e-6 and 4e-10 at
    5e-3), which is where nodes of the grid change sides of the cavitation boundary
    (they stay on the reference's): the tests state both. One table serves every
    clearance of a bearing and every L/D near its node."""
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
                                 mp_context=multiprocessing.get_context("fork"),
                                 initializer=die_with_parent,
                                 initargs=(os.getpid(),)) as pool:
            return list(pool.map(function, [float(v) for v in values]))
    except (OSError, BrokenProcessPool):  # no processes here, or a worker was lost
        return [function(float(v)) for v in values]
