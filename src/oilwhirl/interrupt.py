"""Ctrl-C that ends a compiled computation cleanly, between its pieces, keeping them.

Python runs a signal handler only between bytecodes. A SIGINT that arrives while a numba
kernel runs is noticed when the kernel returns, and the default handler then raises
``KeyboardInterrupt`` while numba is boxing the kernel's result, which surfaces as
``SystemError: ... returned a result with an exception set`` and loses the result. So a
long computation runs inside :func:`deferred_interrupt`, where SIGINT only records the
request, and looks at it between its pieces (a transient's chunk, a continuation's
point, a boundary's curve, a paper's figure), each well under a second of work, where
stopping loses nothing.

The regions nest and share one flag: a transient inside the paper, a branch inside a
command that switches branches, all see the same Ctrl-C and all stop. A second Ctrl-C
while the first is pending raises ``KeyboardInterrupt`` at once, for a user who will
not wait for the piece to end.
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Iterator

__all__ = ["InterruptFlag", "check_interrupt", "deferred_interrupt", "interrupt_requested"]


class InterruptFlag:
    """Set once the user has pressed Ctrl-C (or the process got SIGINT)."""

    __slots__ = ("requested",)

    def __init__(self) -> None:
        self.requested = False


class _Region:
    """The flag of the outermost open region, or None."""

    flag: InterruptFlag | None = None


@contextlib.contextmanager
def deferred_interrupt() -> Iterator[InterruptFlag]:
    """Within the block SIGINT sets ``flag.requested`` instead of raising.

    Nested blocks get the flag of the outermost one. Off the main thread (where Python
    cannot install handlers) the flag is never set and SIGINT keeps its usual meaning.
    The previous handler is restored when the outermost block ends.
    """
    if _Region.flag is not None:
        yield _Region.flag
        return
    flag = InterruptFlag()
    if threading.current_thread() is not threading.main_thread():
        yield flag
        return

    def record(_signum: int, _frame: object) -> None:
        if flag.requested:
            raise KeyboardInterrupt
        flag.requested = True

    previous = signal.signal(signal.SIGINT, record)
    _Region.flag = flag
    try:
        yield flag
    finally:
        _Region.flag = None
        signal.signal(signal.SIGINT, previous)


def interrupt_requested() -> bool:
    """Whether Ctrl-C was pressed inside the open region (False outside any)."""
    return _Region.flag is not None and _Region.flag.requested


def check_interrupt() -> None:
    """Raise ``KeyboardInterrupt`` here, in Python, if Ctrl-C is pending: for a
    computation with nothing partial worth keeping (one Newton solve)."""
    if interrupt_requested():
        raise KeyboardInterrupt
