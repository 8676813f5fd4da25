"""Checks of output locations, made before any work starts so that nothing is lost.

A directory is writable when a file can really be created in it: ``os.access`` says
yes to root on a read-only bind mount and knows nothing of ``/proc``, so the check
creates (and removes) a temporary file, as the atomic writes later will.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from oilwhirl.errors import InputError

__all__ = ["check_output_path", "check_writable_dir"]


def check_writable_dir(directory: str | os.PathLike[str], target: str) -> Path:
    """Raise InputError (one line) unless files can be created in ``directory``.

    ``target`` names what is to be written there, for the message.
    """
    d = Path(directory)
    try:
        exists = d.is_dir()
    except OSError as exc:  # a parent that may not be searched (EACCES)
        raise InputError(f"cannot write {target!r}: directory {str(d)!r} is not accessible "
                         f"({exc.strerror or type(exc).__name__})") from None
    if not exists:
        raise InputError(f"cannot write {target!r}: directory {str(d)!r} does not exist")
    try:
        with tempfile.NamedTemporaryFile(dir=d, prefix=".oilwhirl-probe-"):
            pass
    except OSError as exc:
        reason = exc.strerror or type(exc).__name__
        raise InputError(f"cannot write {target!r}: directory {str(d)!r} is not writable "
                         f"({reason})") from None
    return d


def check_output_path(path: str | os.PathLike[str], *, force: bool,
                      suffixes: tuple[str, ...] = (".npz", ".csv")) -> Path:
    """Refuse a missing directory, an unknown format or (without ``force``) an existing file."""
    p = Path(path)
    if p.is_dir():
        raise InputError(f"--out {str(p)!r} is a directory; expected a file name ending in "
                         f"{' or '.join(suffixes)}")
    if p.suffix.lower() not in suffixes:
        raise InputError(f"--out {str(p)!r}: expected a file name ending in "
                         f"{' or '.join(suffixes)}")
    check_writable_dir(p.parent, str(p))
    if p.exists() and not force:
        raise InputError(f"{str(p)!r} exists; use --force to overwrite it")
    return p
