"""How oilwhirl's figures look, shared by every module that draws: the style, the colours,
a new figure, its title and an atomic save. Drawing modules import these, never each
other's private helpers."""

from __future__ import annotations

import functools
import io
import os
import textwrap
from collections.abc import Callable
from pathlib import Path
from typing import Any, ParamSpec, TypeVar

import matplotlib as mpl
from matplotlib.figure import Figure

from oilwhirl.results.atomic import write_atomic

__all__ = ["COLORS", "STYLE", "figure_title", "length_unit", "new_figure", "save_figure",
           "styled"]

P = ParamSpec("P")
R = TypeVar("R")
STYLE: dict[str, Any] = {"font.size": 10, "axes.grid": True, "grid.alpha": 0.3,
                         # tick labels say their values: no "1e-6 + 5.0039e-1" offset
                         "axes.formatter.useoffset": False}
"""matplotlib settings in force while oilwhirl draws (the caller's are left alone)."""
COLORS = ["#1f4e9c", "#c0392b", "#27864a", "#8e44ad", "#d68910", "#17a2b8", "#555555"]
"""The line colours, in order."""


def styled(func: Callable[P, R]) -> Callable[P, R]:
    """Draw under oilwhirl's style without touching the caller's matplotlib settings."""

    @functools.wraps(func)
    def wrapper(*args: P.args, **kwargs: P.kwargs) -> R:
        with mpl.rc_context(STYLE):  # type: ignore[arg-type]
            return func(*args, **kwargs)

    return wrapper


def new_figure(width: float, height: float) -> Figure:
    """A figure of ``width`` x ``height`` inches at 150 dpi, laid out by matplotlib."""
    return Figure(figsize=(width, height), dpi=150, layout="constrained")


def length_unit(largest: float) -> tuple[float, str]:
    """The factor and unit to show lengths of up to ``largest`` metres in: micrometres
    below a millimetre (clearances, eccentricities), millimetres below a metre (a
    bearing's length, a journal's diameter), else metres."""
    largest = abs(largest)
    if largest < 1e-3:
        return 1e6, "µm"
    if largest < 1.0:
        return 1e3, "mm"
    return 1.0, "m"


def figure_title(what: str, case_name: str, paper_figure: str | None) -> str:
    """The paper's figure number for the paper's own figures, else the case's name."""
    return f"{what} ({paper_figure})" if paper_figure else f"{what}: {case_name}"


def _wrap_title(fig: Figure) -> None:
    """Break a figure title that is wider than the figure into lines (a long case name
    would otherwise run off both edges)."""
    title = getattr(fig, "_suptitle", None)  # matplotlib keeps no public setter
    if title is None or not title.get_text():
        return
    width = int(fig.get_figwidth() * 72 / (0.55 * title.get_fontsize()))
    lines = [textwrap.fill(line, width) for line in title.get_text().split("\n")]
    title.set_text("\n".join(lines))


def save_figure(fig: Figure, path: str | os.PathLike[str]) -> Path:
    """Write ``fig`` to ``path`` atomically; the format follows the suffix (png, pdf, svg)."""
    _wrap_title(fig)
    target = Path(path)
    buf = io.BytesIO()
    fig.savefig(buf, format=target.suffix.lstrip(".") or "png")
    return write_atomic(target, buf.getvalue())
