"""What the machine can hold: memory available to this process, whether it may fork
workers, and byte counts for people."""

from __future__ import annotations

import os
import sys
import threading

__all__ = ["available_memory", "forking_is_safe", "format_bytes"]


def forking_is_safe() -> bool:
    """Whether a worker forked from this process inherits a consistent state: on Linux,
    from a single-threaded process (a notebook or a threaded caller is not: a lock held
    by another thread stays held in the child). Forked, not spawned: a spawned worker
    runs the caller's main module again."""
    return sys.platform == "linux" and threading.active_count() == 1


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
