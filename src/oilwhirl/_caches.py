"""Where numba and matplotlib keep their caches, for accounts that cannot write them.

numba caches next to the source (``__pycache__``) or, when that is read-only, in the
user's cache directory; when neither is writable (a system-wide install run by an
account without a home, a read-only container) it refuses to decorate the functions at
import time with ``RuntimeError: cannot cache function``. matplotlib in the same place
prints three lines on stderr about a temporary config directory. This module runs
before either is imported and, only in that case, points ``NUMBA_CACHE_DIR`` and
``MPLCONFIGDIR`` at private directories in the system's temporary directory.
"""

from __future__ import annotations

import os
import sys
import tempfile
from pathlib import Path

__all__ = ["data_cache_dir", "ensure_cache_dirs"]


def _writable(d: Path) -> bool:
    while not d.exists() and d != d.parent:
        d = d.parent
    return d.is_dir() and os.access(d, os.W_OK | os.X_OK)


def _private(kind: str) -> str:
    uid = os.getuid() if hasattr(os, "getuid") else "user"
    d = Path(tempfile.gettempdir()) / f"oilwhirl-{kind}-{uid}"
    d.mkdir(mode=0o700, exist_ok=True)
    return str(d)


def _home() -> Path:
    try:
        return Path.home()
    except RuntimeError:  # no home directory at all
        return Path("/nonexistent")


def ensure_cache_dirs() -> None:
    """Set NUMBA_CACHE_DIR / MPLCONFIGDIR where the defaults are not writable."""
    home = _home()
    if not os.environ.get("NUMBA_CACHE_DIR"):
        here = Path(__file__).resolve().parent
        user = Path(os.environ.get("XDG_CACHE_HOME") or home / ".cache")
        if not (_writable(here / "__pycache__") or _writable(user / "numba")):
            os.environ["NUMBA_CACHE_DIR"] = _private("numba-cache")
            config = sys.modules.get("numba.core.config")
            if config is not None:  # numba was imported first: its config has been read
                config.CACHE_DIR = os.environ["NUMBA_CACHE_DIR"]  # type: ignore[attr-defined]
    if not os.environ.get("MPLCONFIGDIR"):
        config_home = Path(os.environ.get("XDG_CONFIG_HOME") or home / ".config")
        if not _writable(config_home / "matplotlib"):
            os.environ["MPLCONFIGDIR"] = _private("matplotlib")


def data_cache_dir(kind: str) -> Path:
    """A writable directory for oilwhirl's own cached data of ``kind`` (film tables):
    ``$OILWHIRL_CACHE_DIR/kind``, else ``$XDG_CACHE_HOME/oilwhirl/kind`` (``~/.cache``),
    else a private directory in the system's temporary directory."""
    root = os.environ.get("OILWHIRL_CACHE_DIR")
    if root:
        d = Path(root) / kind
    else:
        d = Path(os.environ.get("XDG_CACHE_HOME") or _home() / ".cache") / "oilwhirl" / kind
    if not _writable(d):
        d = Path(_private("data")) / kind
    d.mkdir(parents=True, exist_ok=True)
    return d
