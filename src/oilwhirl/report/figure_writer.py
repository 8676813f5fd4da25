"""Figures drawn and written in a second process while the report computes the next.

Drawing and encoding a figure takes about half a second of matplotlib's Python (the
paper's 21 take 10 of its 30 s when cached), all of it independent of what the report
computes next. A :class:`FigureWriter` hands each finished figure, pickled, to one
forked worker process that draws it and writes it atomically
(:func:`oilwhirl.report.style.save_figure`), so that on two cores the drawing overlaps
the computing. A figure that cannot be pickled, or any figure when no worker can be
started, is written in this process as before. The worker ignores SIGINT: a Ctrl-C
reaches the command, which waits for the figures already handed over (each a fraction of
a second) and keeps them.
"""

from __future__ import annotations

import os
import pickle
import signal
from collections.abc import Callable
from concurrent.futures import Future, ProcessPoolExecutor
from multiprocessing import get_context
from pathlib import Path
from typing import Any

from oilwhirl.resources import die_with_parent, forking_is_safe

__all__ = ["FigureWriter"]


def _worker_start(parent: int) -> None:
    die_with_parent(parent)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    from oilwhirl.report import style  # noqa: F401, PLC0415 - matplotlib and the style, once


def _write(pickled: bytes, path: str) -> str:
    from oilwhirl.report.style import save_figure  # noqa: PLC0415

    save_figure(pickle.loads(pickled), path)
    return path


class FigureWriter:
    """Writes figures in order of submission, reporting each name once it is on disk.

    ``on_written(name)`` is called in this process, from :meth:`submit` and
    :meth:`drain`, for every figure finished since the last call."""

    def __init__(self, on_written: Callable[[str], None], *, background: bool = True) -> None:
        self._on_written = on_written
        self._pending: list[tuple[str, Future[str]]] = []
        self._pool: ProcessPoolExecutor | None = None
        # Forked, not spawned: a spawned worker runs the caller's main module again (a
        # user's script without a __main__ guard would run twice). Forking is safe only
        # from a single-threaded process (a notebook or a threaded caller is not):
        # otherwise, and off Linux, the figures are drawn here.
        if background and forking_is_safe():
            try:
                self._pool = ProcessPoolExecutor(max_workers=1, mp_context=get_context("fork"),
                                                 initializer=_worker_start,
                                                 initargs=(os.getpid(),))
            except (OSError, ValueError):  # no processes here: draw in this one
                self._pool = None

    def submit(self, figure: Any, path: Path, name: str) -> None:
        """Draw and write ``figure`` to ``path`` (in the worker if it can go there)."""
        pickled = None
        if self._pool is not None:
            try:
                pickled = pickle.dumps(figure, protocol=pickle.HIGHEST_PROTOCOL)
            except (pickle.PicklingError, TypeError, AttributeError):
                pickled = None
        if pickled is None:
            self.drain()  # keep the order of the names
            from oilwhirl.report.style import save_figure  # noqa: PLC0415

            save_figure(figure, path)
            self._on_written(name)
            return
        assert self._pool is not None
        self._pending.append((name, self._pool.submit(_write, pickled, str(path))))
        self._report(block=False)

    def drain(self) -> None:
        """Wait for every figure handed over; raise what a worker raised (a full disk)."""
        self._report(block=True)

    def _report(self, *, block: bool) -> None:
        while self._pending and (block or self._pending[0][1].done()):
            name, future = self._pending.pop(0)
            future.result()
            self._on_written(name)

    def close(self, *, failing: bool = False) -> None:
        """Wait for the figures handed over and stop the worker. With ``failing`` (the
        report is being abandoned: an error or Ctrl-C) a figure the worker could not
        finish is dropped instead of raised, so that the report's own error stays the
        one shown."""
        try:
            self.drain()
        except Exception:
            if not failing:
                raise
        finally:
            if self._pool is not None:
                self._pool.shutdown(wait=True, cancel_futures=True)
                self._pool = None
