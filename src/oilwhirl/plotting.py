"""Figures. Each function only draws what an analysis computed and returns the Figure.

No pyplot state is used: figures are plain :class:`matplotlib.figure.Figure` objects,
so plotting works headless and never opens a window.
"""

from __future__ import annotations

import functools
import io
import os
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, ParamSpec, TypeVar

import matplotlib as mpl
import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import FuncFormatter

from .analysis import Spectrum
from .atomic import write_atomic
from .equilibrium import EquilibriumLocus
from .stability import StabilityAnalysis
from .transient import Simulation

__all__ = [
    "plot_eigenvalues",
    "plot_equilibrium_locus",
    "plot_max_real_part",
    "plot_orbits",
    "plot_spectra",
    "plot_time_history",
    "save_figure",
]

P = ParamSpec("P")
R = TypeVar("R")
_STYLE: dict[str, Any] = {"font.size": 10, "axes.grid": True, "grid.alpha": 0.3}
_COLORS = ["#1f4e9c", "#c0392b", "#27864a", "#8e44ad", "#d68910", "#17a2b8", "#555555"]


def _styled(func: Callable[P, R]) -> Callable[P, R]:
    """Draw under oilwhirl's style without touching the caller's matplotlib settings."""

    @functools.wraps(func)
    def wrapper(*args: P.args, **kwargs: P.kwargs) -> R:
        with mpl.rc_context(_STYLE):  # type: ignore[arg-type]
            return func(*args, **kwargs)

    return wrapper


def _figure(width: float, height: float) -> Figure:
    return Figure(figsize=(width, height), dpi=150, layout="constrained")


def save_figure(fig: Figure, path: str | os.PathLike[str]) -> Path:
    """Write ``fig`` to ``path`` atomically; the format follows the suffix (png, pdf, svg)."""
    target = Path(path)
    buf = io.BytesIO()
    fig.savefig(buf, format=target.suffix.lstrip(".") or "png")
    return write_atomic(target, buf.getvalue())


@_styled
def plot_equilibrium_locus(loci: Sequence[EquilibriumLocus], *,
                           marked_speeds: Sequence[float] = (10, 100, 314, 1000, 10000),
                           ) -> Figure:
    """Fig. 4: equilibrium of the journal centre vs speed, uncontrolled and P-controlled.

    (a) the locus of the journal centre in the (y, z) plane with the clearance circle;
    (b) its distance from the shell centre's reference position vs speed.
    """
    fig = _figure(10.5, 4.6)
    ax_a, ax_b = fig.subplots(1, 2, width_ratios=[1.0, 1.15])
    c_um = loci[0].case.bearing.radial_clearance * 1e6
    for k, loc in enumerate(loci):
        col = _COLORS[k % len(_COLORS)]
        q = loc.journal_positions * 1e6
        lab = loc.case.control.label
        ax_a.plot(q[:, 0], q[:, 1], color=col, lw=1.6, label=lab)
        ax_b.semilogx(loc.speeds, np.hypot(q[:, 0], q[:, 1]), color=col, lw=1.6, label=lab)
        for w in marked_speeds:
            if loc.speeds[0] <= w <= loc.speeds[-1]:
                y = np.interp(w, loc.speeds, q[:, 0])
                z = np.interp(w, loc.speeds, q[:, 1])
                ax_a.plot(y, z, "o", ms=3.5, color=col)
                if k == 0 and w in (marked_speeds[0], marked_speeds[1],
                                    marked_speeds[2]):
                    ax_a.annotate(f"{w:g} rad/s", (y, z), textcoords="offset points",
                                  xytext=(7, -3), fontsize=7.5, color=col)
    ax_a.plot(0, 0, "+", color="k", ms=9)
    ax_a.set_aspect("equal")
    allq = np.concatenate([loc.journal_positions for loc in loci]) * 1e6
    span = max(np.ptp(allq[:, 0]), np.ptp(allq[:, 1]), 1e-3)
    pad = 0.12 * span
    ax_a.set_xlim(min(allq[:, 0].min(), 0) - pad, allq[:, 0].max() + 2.5 * pad)
    ax_a.set_ylim(allq[:, 1].min() - pad, max(allq[:, 1].max(), 0) + pad)
    ax_a.set_xlabel("journal centre $y_J$ [µm]")
    ax_a.set_ylabel("journal centre $z_J$ [µm]")
    ax_a.set_title(f"(a) locus of the journal centre (+: shell centre, c = {c_um:g} µm)",
                   fontsize=9.5)
    ax_a.legend(fontsize=8, loc="lower left")
    ax_b.set_xlabel("angular speed ω [rad/s]")
    ax_b.set_ylabel("journal displacement $|q_{JEQ}|$ [µm]")
    ax_b.set_title("(b) distance from the reference position")
    ax_b.legend(fontsize=8)
    ax_b.set_ylim(bottom=0)
    fig.suptitle("Equilibrium position of the uncontrolled and P-controlled rotor (Fig. 4)")
    return fig


def _mark_events(ax: Any, sa: StabilityAnalysis) -> None:
    if sa.real_pair_merge_speed is not None:
        ax.axvline(sa.real_pair_merge_speed, color="0.45", ls=":", lw=1)
    if sa.threshold_speed is not None:
        ax.axvline(sa.threshold_speed, color="#c0392b", ls="--", lw=1)


def _split_branches(lam: np.ndarray) -> list[list[int]]:
    """Group eigenvalue branches whose real parts are of very different size."""
    med = np.median(np.abs(lam.real), axis=0) + 1e-300
    order = list(np.argsort(med))
    ratios = [med[order[i + 1]] / med[order[i]] for i in range(len(order) - 1)]
    if not ratios or max(ratios) < 10.0:
        return [order]
    cut = int(np.argmax(ratios)) + 1
    return [order[:cut], order[cut:]]


@_styled
def plot_eigenvalues(sa: StabilityAnalysis) -> Figure:
    """Fig. 15: real (a) and imaginary (b) parts of all four eigenvalues vs speed.

    When some real parts are orders of magnitude larger than others (the paper's rotor:
    about -1e4 1/s against -30 1/s), panel (a) is split into two linear axes so that the
    sign change of the small ones stays readable.
    """
    fig = _figure(10.5, 4.8)
    lam = sa.eigenvalues
    groups = _split_branches(lam)
    if len(groups) == 2:
        axd = fig.subplot_mosaic([["re0", "im"], ["re1", "im"]],
                                 height_ratios=[2.0, 1.0], sharex=True)
        re_axes = [axd["re0"], axd["re1"]]
    else:
        axd = fig.subplot_mosaic([["re0", "im"]])
        re_axes = [axd["re0"]]
    ax_b = axd["im"]
    styles = ["-", (0, (5, 3))]
    for ax, group in zip(re_axes, groups, strict=True):
        for j, k in enumerate(group):
            col = _COLORS[k % len(_COLORS)]
            ax.plot(sa.speeds, lam[:, k].real, color=col, lw=1.5, ls=styles[j % 2],
                    label=f"λ{k + 1}")
        ax.legend(fontsize=7.5, loc="best", ncols=2)
        _mark_events(ax, sa)
    for k in range(lam.shape[1]):
        ax_b.plot(sa.speeds, lam[:, k].imag, color=_COLORS[k % len(_COLORS)], lw=1.5,
                  label=f"λ{k + 1}")
    re_axes[0].axhline(0.0, color="k", lw=0.8)
    _mark_events(ax_b, sa)
    for ax in (*re_axes, ax_b):
        ax.set_xlim(sa.speeds[0], sa.speeds[-1])
    re_axes[-1].set_xlabel("angular speed ω [rad/s]")
    ax_b.set_xlabel("angular speed ω [rad/s]")
    for ax in re_axes:
        ax.set_ylabel("$λ_{Re}$ [1/s]")
    re_axes[0].set_title("(a) real parts" + (" (two scales)" if len(re_axes) == 2 else ""))
    ax_b.set_ylabel("imaginary part $λ_{Im}$ [rad/s]")
    ax_b.set_title("(b) imaginary parts")
    notes = []
    if sa.real_pair_merge_speed is not None:
        notes.append(f"real pair merges at {sa.real_pair_merge_speed:.1f} rad/s (dotted)")
    if sa.threshold_speed is not None:
        notes.append(f"unstable above {sa.threshold_speed:.1f} rad/s (dashed)")
    if notes:
        ax_b.text(0.02, 0.98, "\n".join(notes), transform=ax_b.transAxes, va="top",
                  fontsize=8, bbox={"fc": "white", "ec": "0.7", "alpha": 0.9})
    ax_b.legend(fontsize=7.5, loc="lower left", ncols=2)
    fig.suptitle(f"Eigenvalues of the linearised rotor system, {sa.case.control.label} "
                 "(Fig. 15)")
    return fig


@_styled
def plot_max_real_part(families: Sequence[Sequence[StabilityAnalysis]], *,
                       titles: Sequence[str] = ("(a) P controller", "(b) PD controller"),
                       ) -> Figure:
    """Fig. 16: the largest real part of the eigenvalues vs speed, one panel per family."""
    fig = _figure(max(6.4, 5.4 * len(families)), 4.6)
    axes = np.atleast_1d(fig.subplots(1, len(families)))
    for ax, family, title in zip(axes, families, titles, strict=False):
        for k, sa in enumerate(family):
            col = _COLORS[k % len(_COLORS)]
            lab = sa.case.control.label
            if sa.threshold_speed is not None:
                lab += f" (unstable > {sa.threshold_speed:.0f} rad/s)"
                ax.plot(sa.threshold_speed, 0.0, "o", color=col, ms=4)
            ax.plot(sa.speeds, sa.max_real_part, color=col, lw=1.5, label=lab)
        ax.axhline(0.0, color="k", lw=0.8)
        ax.set_xlabel("angular speed ω [rad/s]")
        ax.set_ylabel("largest real part $λ_{Re}$ [1/s]")
        ax.set_title(title)
        ax.legend(fontsize=7.5, loc="best")
        ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _p: f"{v:g}"))
    fig.suptitle("Largest real part of the eigenvalues with shell control (Fig. 16)",
                 fontsize=11)
    return fig


# ----------------------------------------------------------------------------------------
# Transient response (Figs. 5-14)
# ----------------------------------------------------------------------------------------


def _phase_label(sim: Simulation, k: int) -> str:
    if sim.switch_off_at is None:
        return sim.control.label
    return f"controlled ({sim.control.label})" if k == 0 else "controller switched off"


def _speed_tag(sim: Simulation) -> str:
    tag = f"ω = {sim.speed:g} rad/s"
    if sim.switch_off_at is not None:
        tag += f", {sim.control.label} off at {sim.switch_off_at:g} s"
    return tag


@_styled
def plot_orbits(sim: Simulation, *, windows: Sequence[tuple[float, float]]) -> Figure:
    """Figs. 5 and 7: orbits of the journal centre, controlled and uncontrolled together.

    ``windows`` are the time windows drawn, first the controlled one. When the orbits are
    small against the clearance an inset shows them enlarged.
    """
    fig = _figure(5.8, 5.6)
    ax = fig.subplots()
    c_um = sim.case.bearing.radial_clearance * 1e6
    phi = np.linspace(0, 2 * np.pi, 361)
    ax.plot(c_um * np.cos(phi), c_um * np.sin(phi), color="0.55", ls="--", lw=0.9,
            label=f"clearance circle (c = {c_um:g} µm)")
    styles = [("#c0392b", 2.4), ("#1f4e9c", 0.9)]
    drawn = []
    for k, (a, b) in enumerate(windows):
        m = (sim.t >= a) & ((sim.t < b) | ((b >= sim.t_end) & (sim.t == sim.t_end)))
        q = sim.journal_position[m] * 1e6
        col, lw = styles[min(k, 1)]
        label = f"{_phase_label(sim, int(sim.phase[m][0]) if m.any() else k)}, {a:g}-{b:g} s"
        ax.plot(q[:, 0], q[:, 1], color=col, lw=lw, label=label, zorder=3 - k)
        if np.ptp(q) < 0.02 * c_um:
            ax.plot(q[:, 0].mean(), q[:, 1].mean(), "o", color=col, ms=4, zorder=4)
        drawn.append((q, col, lw))
    ax.plot(0, 0, "+", color="k", ms=10)
    ax.set_aspect("equal")
    lim = 1.12 * c_um
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_xlabel("journal centre $y_J$ [µm]")
    ax.set_ylabel("journal centre $z_J$ [µm]")
    ax.legend(fontsize=7, loc="lower left", framealpha=0.95)
    ax.set_title(f"Orbits of the journal centre, {_speed_tag(sim)}", fontsize=9)
    allq = np.concatenate([q for q, _c, _w in drawn]) if drawn else np.zeros((1, 2))
    span = max(np.ptp(allq[:, 0]), np.ptp(allq[:, 1]))
    if 0 < span < 0.25 * c_um:
        ins = ax.inset_axes((0.6, 0.56, 0.38, 0.38))
        for q, col, lw in drawn:
            ins.plot(q[:, 0], q[:, 1], color=col, lw=lw)
            if np.ptp(q) < 0.02 * span:
                ins.plot(q[:, 0].mean(), q[:, 1].mean(), "o", color=col, ms=4)
        ins.plot(0, 0, "+", color="k", ms=8)
        pad = 0.15 * span
        ins.set_xlim(min(allq[:, 0].min(), 0) - pad, max(allq[:, 0].max(), 0) + pad)
        ins.set_ylim(min(allq[:, 1].min(), 0) - pad, max(allq[:, 1].max(), 0) + pad)
        ins.set_aspect("equal", adjustable="datalim")
        ins.tick_params(labelsize=6.5)
        ins.text(0.04, 0.94, "enlarged [µm]", transform=ins.transAxes, fontsize=7,
                 va="top")
    return fig


def _detail_windows(sim: Simulation, details: Sequence[float], periods: float
                    ) -> list[tuple[float, float]]:
    t_rev = 2 * np.pi / sim.speed
    span = periods * t_rev
    out = []
    for t0 in details:
        a = min(max(t0 - span / 2, 0.0), sim.t_reached - span)
        out.append((max(a, 0.0), min(a + span, sim.t_reached)))
    return out


@_styled
def plot_time_history(sim: Simulation, *, quantity: str = "z", details: Sequence[float] = (),
                      periods: float = 12.0, show_full: bool = True) -> Figure:
    """Figs. 6, 8, 9 (displacement) and 11-14 (film force): the whole history (a) and
    zoomed details around the given times (b, c, ...), each ``periods`` revolutions long
    (``show_full=False`` draws the details only, as in Fig. 9).

    ``quantity``: "y" or "z" (journal displacement, µm), "force_y" or "force_z" (film
    force on one journal, N).
    """
    if quantity in ("y", "z"):
        data = sim.journal_position[:, "yz".index(quantity)] * 1e6
        ylabel = f"journal displacement ${quantity}_J$ [µm]"
        what = f"{quantity} displacement of the journal centre"
    else:
        comp = quantity[-1]
        data = sim.film_force[:, "yz".index(comp)]
        ylabel = f"film force $f_{{B{comp}}}$ on one journal [N]"
        what = f"{comp} component of the hydraulic force"
    wins = _detail_windows(sim, details, periods)
    n = int(show_full) + len(wins)
    fig = _figure(10.5, 2.6 * n + 0.4)
    axes = list(np.atleast_1d(fig.subplots(n, 1)))
    letters = iter("abcdefgh")
    if show_full:
        ax = axes.pop(0)
        ax.plot(sim.t, data, color="#1f4e9c", lw=0.5, rasterized=True)
        if sim.switch_off_at is not None:
            ax.axvline(sim.switch_off_at, color="#c0392b", ls="--", lw=1,
                       label=f"controller off at {sim.switch_off_at:g} s")
            ax.legend(fontsize=8, loc="upper left")
        for a, b in wins:
            ax.axvspan(a, b, color="#d68910", alpha=0.25, lw=0)
        ax.set_xlim(sim.t[0], sim.t_end)
        ax.set_xlabel("time t [s]")
        ax.set_ylabel(ylabel)
        ax.set_title(f"({next(letters)}) {what}, {_speed_tag(sim)}", fontsize=9.5)
    for ax, (a, b) in zip(axes, wins, strict=True):
        m = (sim.t >= a) & (sim.t <= b)
        ax.plot(sim.t[m], data[m], color="#1f4e9c", lw=1.0)
        if sim.switch_off_at is not None and a <= sim.switch_off_at <= b:
            ax.axvline(sim.switch_off_at, color="#c0392b", ls="--", lw=1)
        ax.set_xlim(a, b)
        ax.set_xlabel("time t [s]")
        ax.set_ylabel(ylabel)
        title = f"({next(letters)}) detail at {0.5 * (a + b):.4g} s ({periods:g} revolutions)"
        if not show_full:
            title += f": {what}, {_speed_tag(sim)}"
        ax.set_title(title, fontsize=9.5)
    return fig


@_styled
def plot_spectra(spectra: Sequence[Spectrum], *, max_ratio: float = 3.0) -> Figure:
    """Fig. 10: amplitude spectra of the z displacement, one panel per window."""
    fig = _figure(5.2 * len(spectra), 4.0)
    axes = np.atleast_1d(fig.subplots(1, len(spectra)))
    for k, (ax, sp) in enumerate(zip(axes, spectra, strict=True)):
        scale, unit = (1e6, "µm") if sp.unit == "m" else (1.0, sp.unit)
        fmax = max_ratio * sp.rotor_frequency_hz
        m = sp.frequency_hz <= fmax
        ax.plot(sp.frequency_hz[m], sp.amplitude[m] * scale, color="#1f4e9c", lw=1.1)
        for r in (0.5, 1.0, 2.0):
            ax.axvline(r * sp.rotor_frequency_hz, color="0.6", ls=":", lw=0.9)
            ax.text(r * sp.rotor_frequency_hz, 1.0, f" {r:g}×", transform=ax.get_xaxis_transform(),
                    fontsize=7.5, va="top", color="0.35")
        peaks = sp.peaks(1)
        if peaks:
            f0, a0 = peaks[0]
            ax.annotate(f"{f0:.2f} Hz\n= {f0 / sp.rotor_frequency_hz:.3f} × rotor",
                        (f0, a0 * scale), textcoords="offset points", xytext=(12, -18),
                        fontsize=8, arrowprops={"arrowstyle": "-", "color": "0.4"})
        ax.set_xlim(0, fmax)
        ax.set_ylim(bottom=0)
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel(f"amplitude of {sp.label} [{unit}]")
        ax.set_title(f"({chr(ord('a') + k)}) {sp.t_start:g}-{sp.t_end:g} s", fontsize=9.5)
    fig.suptitle("Frequency spectrum of the journal displacement (Hann window)", fontsize=10)
    return fig
