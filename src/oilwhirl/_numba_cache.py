"""Where numba keeps its compiled kernels, for installs the user cannot write to.

numba caches next to the source (``__pycache__``) or, when that is read-only, in the
user's cache directory; when neither is writable (a system-wide install run by an
account without a home, a read-only container) it refuses to decorate the functions at
import time with ``RuntimeError: cannot cache function``. This module runs before numba
is imported and, only in that case, points ``NUMBA_CACHE_DIR`` at a private directory
in the system's temporary directory.
"""

from __future__ import annotations

import os
import sys
import tempfile
from pathlib import Path


def _writable(d: Path) -> bool:
    d = d if d.exists() else d.parent
    return d.is_dir() and os.access(d, os.W_OK | os.X_OK)


def ensure_cache_dir() -> None:
    if os.environ.get("NUMBA_CACHE_DIR"):
        return
    here = Path(__file__).resolve().parent
    user = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    if _writable(here / "__pycache__") or _writable(user / "numba"):
        return
    uid = os.getuid() if hasattr(os, "getuid") else "user"
    private = Path(tempfile.gettempdir()) / f"oilwhirl-numba-cache-{uid}"
    private.mkdir(mode=0o700, exist_ok=True)
    os.environ["NUMBA_CACHE_DIR"] = str(private)
    config = sys.modules.get("numba.core.config")
    if config is not None:  # numba was imported first: its config has been read
        config.CACHE_DIR = str(private)  # type: ignore[attr-defined]
