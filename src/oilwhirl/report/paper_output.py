"""Where ``oilwhirl paper`` writes: checked before anything is computed or imported.

The folder is marked as oilwhirl's by a small JSON file that also says whether the run
was ``--quick``, so that a quick smoke run never replaces a full run's figures unasked.
"""

from __future__ import annotations

import json
from pathlib import Path

from oilwhirl.errors import InputError
from oilwhirl.results.atomic import write_atomic
from oilwhirl.results.paths import check_writable_dir

__all__ = ["MARKER", "check_paper_output", "mark_paper_output"]

MARKER = ".oilwhirl-paper"


def _earlier_run(out: Path) -> dict[str, object] | None:
    try:
        return json.loads((out / MARKER).read_text())
    except (OSError, ValueError):
        return None


def check_paper_output(out: Path, *, quick: bool, force: bool) -> None:
    """InputError (one line) unless ``out`` may receive the paper's output."""
    if out.exists() and not out.is_dir():
        raise InputError(f"--out {str(out)!r} is a file, expected a directory")
    if out.is_dir():
        earlier = _earlier_run(out)
        if any(out.iterdir()) and earlier is None and not force:
            raise InputError(f"{str(out)!r} is not empty and is not earlier oilwhirl paper "
                             "output; choose another --out or use --force")
        if quick and earlier is not None and earlier.get("quick") is False and not force:
            raise InputError(f"{str(out)!r} holds a full run; --quick would overwrite its "
                             "figures with coarse ones: choose another --out or use --force")
        check_writable_dir(out, str(out / "report.md"))
    else:
        check_writable_dir(out.parent, str(out))


def mark_paper_output(out: Path, *, quick: bool, version: str) -> None:
    """Create ``out`` if need be and mark it as this run's."""
    out.mkdir(exist_ok=True)
    write_atomic(out / MARKER, json.dumps({"generator": "oilwhirl paper", "quick": quick,
                                           "oilwhirl_version": version}).encode())
