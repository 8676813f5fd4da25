"""Figures of a sweep's Dataset (:mod:`oilwhirl.sweeps.execution`); drawing only.

One figure per numeric result: a line against the swept parameter for one dimension; a
map over the first two dimensions otherwise, faceted over (up to four values of) the
third, any further dimensions sliced at their first value (said in the title). Failed
points are blank. Flags (``stable``, ``stable_at_start``) are drawn as two colours with
the boundary between them contoured; numbers with a colour bar and, for stability
results, the contour of where a value exists (a threshold in range).
"""

from __future__ import annotations

import itertools
from typing import Any

import numpy as np
from matplotlib.colors import ListedColormap
from matplotlib.figure import Figure

from oilwhirl.report.style import COLORS, length_unit, new_figure, styled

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
    """Coordinate values and axis label, lengths in µm, mm or m by their size."""
    unit = ds[name].attrs.get("units", "")
    values = np.asarray(ds[name].values, dtype=float)
    if unit == "m":
        scale, shown = length_unit(float(np.nanmax(np.abs(values), initial=0.0)))
        return values * scale, f"{name} [{shown}]"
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


def _cell_edges(v: np.ndarray) -> np.ndarray:
    """Edges of the cells that ``shading="nearest"`` draws around the values ``v``
    (midpoints, in the logarithm for a geometric grid)."""
    w = np.log(v) if _is_log(v) else v
    mid = 0.5 * (w[1:] + w[:-1])
    edges = np.r_[2 * w[0] - mid[0], mid, 2 * w[-1] - mid[-1]] if v.size > 1 else \
        np.r_[w[0] - 0.5, w[0] + 0.5]
    return np.exp(edges) if _is_log(v) else edges


def _edge_contour(ax: Any, x: np.ndarray, y: np.ndarray, field: np.ndarray,
                  **style: Any) -> None:
    """The 0.5 contour of a cell field drawn along the cells' edges (a staircase), not
    through their centres: each cell is split into 8 x 8 sub-cells of its value."""
    sub = 8
    xe, ye = _cell_edges(x), _cell_edges(y)

    def fine(edges: np.ndarray) -> np.ndarray:
        t = (np.arange(sub) + 0.5) / sub
        return np.concatenate([a + t * (b - a) for a, b in itertools.pairwise(edges)])

    ax.contour(fine(xe), fine(ye), np.repeat(np.repeat(field, sub, 0), sub, 1),
               levels=[0.5], **style)


_MAX_FACETS = 8


def _facet_indices(n: int) -> list[int]:
    """Every value of the facet dimension up to :data:`_MAX_FACETS`, else that many
    spread evenly (the title says how many are shown)."""
    if n <= _MAX_FACETS:
        return list(range(n))
    return list(np.unique(np.linspace(0, n - 1, _MAX_FACETS).round().astype(int)))


def _value_with_unit(ds: Any, name: str, k: int) -> str:
    values, label = _scaled(ds, name)
    unit = label[label.rfind("[") + 1:-1]
    return f"{name} = {values[k]:.4g}" + ("" if unit == "-" else f" {unit}")


@styled
def _maps(ds: Any, var: str, dims: list[str]) -> Figure:
    xd, yd = dims[1], dims[0]
    facet = dims[2] if len(dims) > 2 else None
    sliced = dict.fromkeys(dims[3:], 0)
    facets: list[int | None] = ([None] if facet is None
                                else list(_facet_indices(ds.sizes[facet])))
    ncols = min(4, len(facets))
    nrows = -(-len(facets) // ncols)
    fig = new_figure(4.2 * ncols + 1.4, 3.9 * nrows + 0.8)
    grid = fig.subplots(nrows, ncols, squeeze=False, sharex=True, sharey=True)
    axes = list(grid.ravel())
    for ax in axes[len(facets):]:
        ax.set_visible(False)
    x, xl = _scaled(ds, xd)
    y, yl = _scaled(ds, yd)
    flag = var in _FLAGS
    missing = False
    fields = []
    for k in facets:
        sel = dict(sliced)
        if facet is not None and k is not None:
            sel[facet] = int(k)
        fields.append(ds[var].isel(sel).transpose(yd, xd).values.astype(float))
    # one colour scale for every facet, so that the colour bar reads them all
    finite = np.concatenate([f[np.isfinite(f)] for f in fields])
    vmin, vmax = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 1.0)
    for ax, k, field in zip(axes, facets, fields, strict=False):
        missing |= bool(np.isnan(field).any())
        if flag:
            mesh = ax.pcolormesh(x, y, field, shading="nearest", vmin=0, vmax=1,
                                 cmap=ListedColormap(["#f4c7c3", "#cfe8d3"]))
            if np.nanmin(field) < 0.5 < np.nanmax(field):
                _edge_contour(ax, x, y, field, colors="k", linewidths=1.2)
        else:
            mesh = ax.pcolormesh(x, y, field, shading="nearest", cmap="viridis",
                                 vmin=vmin, vmax=vmax)
            exists = np.isfinite(field).astype(float)
            if 0 < exists.mean() < 1:
                _edge_contour(ax, x, y, exists, colors="w", linewidths=1.0,
                              linestyles="--")
        ax.set_facecolor("0.8")
        if _is_log(x):
            ax.set_xscale("log")
        if _is_log(y):
            ax.set_yscale("log")
        if facet is not None and k is not None:
            ax.set_title(_value_with_unit(ds, facet, int(k)), fontsize=9)
    for col in range(ncols):  # the lowest map of each column carries the x axis
        lowest = max(r for r in range(nrows) if r * ncols + col < len(facets))
        grid[lowest, col].set_xlabel(xl)
        grid[lowest, col].xaxis.set_tick_params(labelbottom=True)
    for ax in grid[:, 0]:
        ax.set_ylabel(yl)
    if flag:  # a yes/no result: two colours, two labels, no scale between them
        bar = fig.colorbar(mesh, ax=axes[:len(facets)], shrink=0.9, ticks=[0.25, 0.75],
                           boundaries=[0, 0.5, 1])
        bar.ax.set_yticklabels(["unstable", "stable"])
    else:
        bar = fig.colorbar(mesh, ax=axes[:len(facets)], shrink=0.9)
        bar.set_label(_label(ds, var))
    notes = []
    if facet is not None and len(facets) < ds.sizes[facet]:
        notes.append(f"{len(facets)} of the {ds.sizes[facet]} values of {facet} shown")
    notes += [f"{_value_with_unit(ds, d, 0)} (the first of {ds.sizes[d]})" for d in sliced]
    if missing:
        notes.append("grey: no value (none in range, or the point failed)")
    fig.suptitle(f"{ds.attrs.get('analysis', 'sweep')}: {var}"
                 + (f"\n{'; '.join(notes)}" if notes else ""), fontsize=10)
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
