"""What the machine can hold: memory available to this process, whether it may fork
workers (and how they end with it), and byte counts for people."""

from __future__ import annotations

import os
import sys
import threading

__all__ = ["available_memory", "die_with_parent", "forking_is_safe", "format_bytes"]


def forking_is_safe() -> bool:
    """Whether a worker forked from this process inherits a consistent state: on Linux,
    from a single-threaded process (a notebook or a threaded caller is not: a lock held
    by another thread stays held in the child). Forked, not spawned: a spawned worker
    runs the caller's main module again."""
    return sys.platform == "linux" and threading.active_count() == 1


def die_with_parent(parent: int) -> None:
    """In a pool's worker process (its initializer): be killed when the process
    ``parent`` that started it dies.

    A parent killed outright (``kill -9``, the OOM killer, a job scheduler's time limit)
    cannot stop its pool, and its forked workers hold both ends of the pool's pipes, so
    they wait for work forever (found: two table builders' workers of 90 MB each, still
    there minutes after their command was killed). Linux's ``PR_SET_PDEATHSIG`` sends
    them SIGKILL instead; a parent already gone when this runs ends the worker at once.
    Elsewhere nothing is done (workers are spawned there, and end with their pipes)."""
    if sys.platform != "linux":
        return
    import ctypes  # noqa: PLC0415 - only in workers
    import signal  # noqa: PLC0415

    pr_set_pdeathsig = 1
    ctypes.CDLL(None, use_errno=True).prctl(pr_set_pdeathsig, int(signal.SIGKILL), 0, 0, 0)
    if os.getppid() != parent:  # the parent died before the request was made
        os._exit(1)


def available_memory() -> int:
    """Bytes of memory available to a new allocation (``MemAvailable`` on Linux)."""
    try:
        with open("/proc/meminfo", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return int(os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):  # not POSIX: assume a small machine
        return 4 << 30


def format_bytes(n: float) -> str:
    """``1.5 GiB``, ``320 MiB``, ... (binary units)."""
    for unit in ("B", "KiB", "MiB", "GiB", "TiB", "PiB"):
        if abs(n) < 1024 or unit == "PiB":
            return f"{n:.3g} {unit}" if unit != "B" else f"{int(n)} B"
        n /= 1024
    raise AssertionError("unreachable")
