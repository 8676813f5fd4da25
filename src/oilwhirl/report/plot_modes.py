"""Figures of the modal analysis: the Campbell diagram and the mode shapes."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from oilwhirl.report.style import COLORS, figure_title, new_figure, styled
from oilwhirl.results.modes import CampbellDiagram, ModalAnalysis

__all__ = ["plot_campbell", "plot_mode_shapes"]

_MARKERS = {"forward": ("^", "forward whirl"), "backward": ("v", "backward whirl")}


@styled
def plot_campbell(cd: CampbellDiagram) -> Figure:
    """(a) damped natural frequencies against speed, forward and backward whirl apart,
    with the 1x and 0.5x lines and the critical speeds; (b) their log decrements (below
    zero a mode grows)."""
    fig = new_figure(8.0, 6.4)
    ax_f, ax_d = fig.subplots(2, 1, sharex=True, height_ratios=[3, 2])
    w = cd.speeds
    for k in range(cd.natural_frequencies.shape[1]):
        col = COLORS[k % len(COLORS)]
        ax_f.plot(w, cd.natural_frequencies[:, k], color=col, lw=1.0, alpha=0.6)
        ax_d.plot(w, cd.log_decrements[:, k], color=col, lw=1.2, label=f"mode {k + 1}")
        for direction, (marker, _label) in _MARKERS.items():
            on = cd.whirl_directions[:, k] == direction
            step = max(1, w.size // 40)
            picked = np.flatnonzero(on)[::step]
            ax_f.plot(w[picked], cd.natural_frequencies[picked, k], ls="none",
                      marker=marker, ms=4, color=col,
                      mfc=col if direction == "forward" else "white")
    for direction, (marker, label) in _MARKERS.items():
        ax_f.plot([], [], ls="none", marker=marker, color="k",
                  mfc="k" if direction == "forward" else "white", label=label)
    ax_f.plot(w, w, color="k", lw=1.0, ls="--", label="1x (synchronous)")
    ax_f.plot(w, 0.5 * w, color="k", lw=0.8, ls=":", label="0.5x (half speed)")
    top = np.nanmax(cd.natural_frequencies) if np.isfinite(cd.natural_frequencies).any() else 1
    ax_f.set_ylim(0.0, 1.08 * max(top, w[-1]))
    for s, k in cd.critical_speeds:
        for ax in (ax_f, ax_d):
            ax.axvline(s, color=COLORS[k % len(COLORS)], lw=0.8, ls="-.")
        ax_f.annotate(f"critical {s:.0f} rad/s", (s, s), xytext=(6, -14),
                      textcoords="offset points", fontsize=8)
    ax_d.axhline(0.0, color="k", lw=0.8)
    ax_f.set_ylabel("damped natural frequency [rad/s]")
    ax_d.set_ylabel("log decrement [-]")
    ax_d.set_xlabel("rotor speed ω [rad/s]")
    ax_f.set_xlim(w[0], w[-1])
    ax_f.legend(fontsize=7.5, loc="upper left")
    ax_d.legend(fontsize=7.5, loc="best", ncols=2)
    ax_f.set_title("(a) damped natural frequencies")
    ax_d.set_title("(b) log decrements (below zero: the mode grows)")
    fig.suptitle(figure_title(f"Campbell diagram, {cd.case.rotor.model} rotor, "
                              f"{cd.case.control.label}", cd.case.title, None))
    return fig


@styled
def plot_mode_shapes(ma: ModalAnalysis) -> Figure:
    """Each mode's orbit at every station over one period of its whirl, scaled to the
    largest station, with its frequency, log decrement and whirl direction."""
    m = ma.natural_frequencies.size
    cols = max(1, min(m, 4))
    rows = max(1, -(-m // cols))
    fig = new_figure(2.6 * cols + 0.6, 2.7 * rows + 0.5)
    axes = np.atleast_1d(fig.subplots(rows, cols, squeeze=False)).ravel()
    phase = np.exp(1j * np.linspace(0.0, 2.0 * np.pi, 121))
    styles = ["-", (0, (5, 3)), ":"]  # symmetric modes put the bearings on one curve
    for k in range(m):
        ax = axes[k]
        orbits = (ma.mode_shapes[k][:, :, None] * phase[None, None, :]).real
        orbits /= np.abs(orbits).max()  # the largest excursion of any station is 1
        for s, name in enumerate(ma.stations):
            y, z = orbits[s, 0], orbits[s, 1]
            col = COLORS[s % len(COLORS)]
            ax.plot(y, z, color=col, lw=1.4, ls=styles[s % len(styles)], label=name)
            ax.plot(y[0], z[0], "o", color=col, ms=4)  # where the whirl starts: t = 0
            ax.annotate("", (y[8], z[8]), (y[4], z[4]),
                        arrowprops={"arrowstyle": "->", "color": col, "lw": 1.2})
        ax.set_aspect("equal")
        ax.set_xlim(-1.1, 1.1)
        ax.set_ylim(-1.1, 1.1)
        ax.set_xlabel("y / largest excursion [-]")
        ax.set_ylabel("z / largest excursion [-]")
        ax.set_title(f"mode {k + 1}: {ma.natural_frequencies[k]:.4g} rad/s\n"
                     f"δ = {ma.log_decrements[k]:.3g}, {ma.whirl_directions[k]}",
                     fontsize=9)
        if k == 0:
            ax.legend(fontsize=7, loc="lower right")
    for ax in axes[m:]:
        ax.set_visible(False)
    fig.supxlabel("dot: the station at t = 0; arrow: its sense of whirl (forward = y "
                  "towards z, the sense of rotation)", fontsize=8)
    fig.suptitle(figure_title(f"mode shapes at {ma.speed:g} rad/s, {ma.case.rotor.model} "
                              f"rotor, {ma.case.control.label}", ma.case.title, None))
    return fig
