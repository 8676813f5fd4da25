"""Figures of a sweep's Dataset (:mod:`oilwhirl.sweeps.execution`); drawing only.

One figure per numeric result: a line against the swept parameter for one dimension; a
map over the first two dimensions otherwise, faceted over (up to four values of) the
third, any further dimensions sliced at their first value (said in the title). Failed
points are blank. Flags (``stable``, ``stable_at_start``) are drawn as two colours with
the boundary between them contoured; numbers with a colour bar and, for stability
results, the contour of where a value exists (a threshold in range).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.colors import ListedColormap
from matplotlib.figure import Figure

from oilwhirl.report.style import COLORS, new_figure, styled

__all__ = ["sweep_figures"]

_FLAGS = ("stable", "stable_at_start")


def _label(ds: Any, name: str) -> str:
    unit = ds[name].attrs.get("units", "")
    return f"{name} [{unit if unit not in ('', '1') else '-'}]"


def _is_log(values: np.ndarray) -> bool:
    """A geometric grid (as ``log = true`` makes)."""
    if values.size < 3 or np.any(values <= 0):
        return False
    ratios = values[1:] / values[:-1]
    return bool(np.allclose(ratios, ratios[0], rtol=1e-9) and abs(ratios[0] - 1) > 1e-6)


def _scaled(ds: Any, name: str) -> tuple[np.ndarray, str]:
    """Coordinate values and axis label, lengths in micrometres."""
    unit = ds[name].attrs.get("units", "")
    values = np.asarray(ds[name].values, dtype=float)
    if unit == "m":
        return values * 1e6, f"{name} [µm]"
    return values, f"{name} [{unit if unit not in ('', '1') else '-'}]"


@styled
def _line(ds: Any, var: str, dim: str) -> Figure:
    fig = new_figure(6.4, 4.2)
    ax = fig.subplots()
    x, xl = _scaled(ds, dim)
    y = np.asarray(ds[var].values, dtype=float)
    ax.plot(x, y, "-o", ms=3, color=COLORS[0])
    failed = np.asarray(ds["status"].values) != "ok"
    if failed.any():
        ax.plot(x[failed], np.full(failed.sum(), np.nanmin(y) if np.isfinite(y).any() else 0),
                "x", color=COLORS[1], label="failed point")
        ax.legend(fontsize=8)
    if _is_log(x):
        ax.set_xscale("log")
    ax.set_xlabel(xl)
    ax.set_ylabel(_label(ds, var))
    fig.suptitle(f"{ds.attrs.get('analysis', 'sweep')}: {var}", fontsize=11)
    return fig


@styled
def _maps(ds: Any, var: str, dims: list[str]) -> Figure:
    xd, yd = dims[1], dims[0]
    facet = dims[2] if len(dims) > 2 else None
    sliced = dict.fromkeys(dims[3:], 0)
    facets = [None] if facet is None else list(
        np.unique(np.linspace(0, ds.sizes[facet] - 1, min(4, ds.sizes[facet])).astype(int)))
    fig = new_figure(4.6 * len(facets) + 1.2, 4.4)
    axes = fig.subplots(1, len(facets), squeeze=False, sharey=True)[0]
    x, xl = _scaled(ds, xd)
    y, yl = _scaled(ds, yd)
    flag = var in _FLAGS
    for ax, k in zip(axes, facets, strict=True):
        sel = dict(sliced)
        if facet is not None:
            sel[facet] = int(k)  # type: ignore[arg-type]
        field = ds[var].isel(sel).transpose(yd, xd).values.astype(float)
        if flag:
            mesh = ax.pcolormesh(x, y, field, shading="nearest", vmin=0, vmax=1,
                                 cmap=ListedColormap(["#f4c7c3", "#cfe8d3"]))
            if np.nanmin(field) < 0.5 < np.nanmax(field):
                ax.contour(x, y, field, levels=[0.5], colors="k", linewidths=1.2)
        else:
            mesh = ax.pcolormesh(x, y, field, shading="nearest", cmap="viridis")
            exists = np.isfinite(field).astype(float)
            if 0 < exists.mean() < 1:
                ax.contour(x, y, exists, levels=[0.5], colors="w", linewidths=1.0,
                           linestyles="--")
        ax.set_facecolor("0.9")
        if _is_log(x):
            ax.set_xscale("log")
        if _is_log(y):
            ax.set_yscale("log")
        ax.set_xlabel(xl)
        if facet is not None:
            fv, _fl = _scaled(ds, facet)
            ax.set_title(f"{facet} = {fv[int(k)]:.4g}", fontsize=9)  # type: ignore[arg-type]
    axes[0].set_ylabel(yl)
    bar = fig.colorbar(mesh, ax=list(axes), shrink=0.9)
    bar.set_label("1 stable, 0 unstable" if flag else _label(ds, var))
    where = ", ".join(f"{d} = {float(ds[d].values[0]):.4g}" for d in sliced)
    fig.suptitle(f"{ds.attrs.get('analysis', 'sweep')}: {var}"
                 + (f" (at {where})" if where else "")
                 + "; grey: no value (none in range, or the point failed)", fontsize=10)
    return fig


def sweep_figures(ds: Any) -> dict[str, Figure]:
    """``{result name: Figure}`` for every numeric result of the Dataset."""
    dims = list(ds["status"].dims)
    out = {}
    for var in ds.data_vars:
        if var in ("status", "message"):
            continue
        if not np.isfinite(np.asarray(ds[var].values, dtype=float)).any():
            continue
        if len(dims) == 1:
            out[str(var)] = _line(ds, str(var), dims[0])
        elif len(dims) >= 2:
            out[str(var)] = _maps(ds, str(var), dims)
    return out
