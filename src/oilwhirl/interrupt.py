"""Ctrl-C that ends a compiled computation cleanly between chunks.

Python runs a signal handler only between bytecodes. A SIGINT that arrives while a numba
kernel runs is noticed when the kernel returns, and the default handler then raises
``KeyboardInterrupt`` while numba is boxing the kernel's result, which surfaces as
``SystemError: ... returned a result with an exception set`` and loses the result. So a
long computation installs a handler that only records the request, and checks it
between its chunks (each well under a second of work), where stopping loses nothing.
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Iterator

__all__ = ["InterruptFlag", "deferred_interrupt"]


class InterruptFlag:
    """Set once the user has pressed Ctrl-C (or the process got SIGINT)."""

    __slots__ = ("requested",)

    def __init__(self) -> None:
        self.requested = False


@contextlib.contextmanager
def deferred_interrupt() -> Iterator[InterruptFlag]:
    """Within the block SIGINT sets ``flag.requested`` instead of raising.

    Off the main thread (where Python cannot install handlers) the flag is never set and
    SIGINT keeps its usual meaning. The previous handler is restored on exit.
    """
    flag = InterruptFlag()
    if threading.current_thread() is not threading.main_thread():
        yield flag
        return

    def record(_signum: int, _frame: object) -> None:
        flag.requested = True

    previous = signal.signal(signal.SIGINT, record)
    try:
        yield flag
    finally:
        signal.signal(signal.SIGINT, previous)
