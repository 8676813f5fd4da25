"""Figures of the modal analysis: the Campbell diagram and the mode shapes."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from oilwhirl.report.style import COLORS, figure_title, new_figure, styled
from oilwhirl.results.modes import CampbellDiagram, ModalAnalysis

__all__ = ["plot_campbell", "plot_mode_shapes"]

_MARKERS = {"forward": ("^", "forward whirl"), "backward": ("v", "backward whirl")}
LOG_DECREMENT_TOP = 10.0
"""The Campbell diagram's log decrements are drawn up to this (a mode born from a real
pair starts far above the ones that matter, near zero)."""
CAMPBELL_REACH = 1.5
"""The Campbell diagram draws the modes that come below this many times the top speed
(a beam rotor's high bending modes would flatten the rest)."""


@styled
def plot_campbell(cd: CampbellDiagram) -> Figure:
    """(a) damped natural frequencies against speed, forward and backward whirl apart,
    with the 1x and 0.5x lines and the critical speeds; (b) their log decrements (below
    zero a mode grows)."""
    fig = new_figure(8.0, 6.4)
    ax_f, ax_d = fig.subplots(2, 1, sharex=True, height_ratios=[3, 2])
    w = cd.speeds
    lowest = np.nanmin(np.where(np.isfinite(cd.natural_frequencies), cd.natural_frequencies,
                                np.inf), axis=0)
    shown = np.flatnonzero(lowest <= CAMPBELL_REACH * w[-1])
    for k in shown.tolist():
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
    values = cd.natural_frequencies[:, shown]
    top = np.nanmax(values) if np.isfinite(values).any() else 1.0
    ax_f.set_ylim(0.0, 1.08 * max(min(top, CAMPBELL_REACH * w[-1]), w[-1]))
    for s, k in cd.critical_speeds:
        for ax in (ax_f, ax_d):
            ax.axvline(s, color=COLORS[k % len(COLORS)], lw=0.8, ls="-.")
        ax_f.annotate(f"critical {s:.0f} rad/s", (s, s), xytext=(6, -14),
                      textcoords="offset points", fontsize=8)
    ax_d.axhline(0.0, color="k", lw=0.8)
    decrements = cd.log_decrements[:, shown]
    cut = ""
    if np.isfinite(decrements).any() and np.nanmax(decrements) > LOG_DECREMENT_TOP:
        # a pair just born from two real eigenvalues starts at huge log decrements
        low = float(np.nanmin(decrements))
        ax_d.set_ylim(min(low, 0.0) - 0.05 * LOG_DECREMENT_TOP, LOG_DECREMENT_TOP)
        cut = f"; above {LOG_DECREMENT_TOP:g} cut off"
    ax_f.set_ylabel("damped natural frequency [rad/s]")
    ax_d.set_ylabel("log decrement [-]")
    ax_d.set_xlabel("rotor speed ω [rad/s]")
    ax_f.set_xlim(w[0], w[-1])
    ax_f.legend(fontsize=7.5, loc="upper left")
    ax_d.legend(fontsize=7.5, loc="best", ncols=2)
    left_out = cd.natural_frequencies.shape[1] - shown.size
    ax_f.set_title("(a) damped natural frequencies" + (
        f" ({left_out} modes above {CAMPBELL_REACH:g}x the top speed left out)"
        if left_out else ""))
    ax_d.set_title(f"(b) log decrements (below zero: the mode grows{cut})")
    fig.suptitle(figure_title(f"Campbell diagram, {cd.case.rotor_label} rotor, "
                              f"{cd.case.control.label}", cd.case.title, None))
    return fig


SHAFT_MODES_SHOWN = 8
"""A beam rotor's figure shows its lowest modes only: the rest are the shaft's high
bending modes, far above any running speed."""


def _plot_along_the_shaft(ma: ModalAnalysis) -> Figure:
    """A beam rotor's mode shapes as engineers draw them: the deflection along the shaft
    at the instant y peaks and a quarter period later, and the orbit's semi-major axis
    as an envelope, with the bearings and discs marked."""
    x = 1e3 * np.asarray(ma.axial_positions)
    m = min(ma.natural_frequencies.size, SHAFT_MODES_SHOWN)
    cols = 2 if m > 1 else 1
    rows = max(1, -(-m // cols))
    fig = new_figure(5.2 * cols + 0.4, 2.5 * rows + 0.8)
    axes = np.atleast_1d(fig.subplots(rows, cols, squeeze=False, sharex=True)).ravel()
    bearings = [k for k, name in enumerate(ma.stations) if name.startswith("bearing")]
    discs = [k for k, name in enumerate(ma.stations) if name.startswith("disc")]
    centres = [k for k, name in enumerate(ma.stations) if name == "centre of mass"]
    for k in range(m):
        ax = axes[k]
        shape = ma.mode_shapes[k]
        y, z = shape[:, 0], shape[:, 1]
        major = np.sqrt(0.5 * (np.abs(y) ** 2 + np.abs(z) ** 2 + np.abs(y * y + z * z)))
        top = major.max()
        ax.fill_between(x, -major / top, major / top, color="0.88", lw=0,
                        label="orbit's semi-major axis")
        ax.plot(x, y.real / top, color=COLORS[0], lw=1.5, label="y at t = 0")
        ax.plot(x, z.real / top, color=COLORS[1], lw=1.5, ls="--", label="z at t = 0")
        ax.axhline(0.0, color="k", lw=0.6)
        ax.plot(x[bearings], np.full(len(bearings), -1.08), "^", color="k", ms=7,
                label="bearing")
        for j in discs:
            ax.axvline(x[j], color=COLORS[3], lw=2.0, alpha=0.5,
                       label="disc" if j == discs[0] else None)
        for j in centres:
            ax.axvline(x[j], color="k", lw=1.0, ls=":", label="centre of mass")
        ax.set_ylim(-1.2, 1.2)
        ax.set_ylabel("deflection / largest [-]")
        ax.set_title(f"mode {k + 1}: {ma.natural_frequencies[k]:.4g} rad/s, "
                     f"δ = {ma.log_decrements[k]:.3g}, {ma.whirl_directions[k]}", fontsize=9)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncols=5, fontsize=8)
    for ax in axes[m:]:
        ax.set_visible(False)
    for ax in axes[max(0, m - cols):m]:
        ax.set_xlabel("position along the shaft [mm]")
        ax.xaxis.set_tick_params(labelbottom=True)
    shown = (f"the lowest {m} of {ma.natural_frequencies.size} modes"
             if m < ma.natural_frequencies.size else f"{m} modes")
    fig.suptitle(figure_title(f"mode shapes at {ma.speed:g} rad/s, {ma.case.rotor_label} "
                              f"rotor, {ma.case.control.label}, {shown}", ma.case.title,
                              None))
    return fig


@styled
def plot_mode_shapes(ma: ModalAnalysis) -> Figure:
    """Each mode's orbit at every station over one period of its whirl, scaled to the
    largest station, with its frequency, log decrement and whirl direction; for a beam
    rotor, its lowest modes along the shaft (:func:`_plot_along_the_shaft`)."""
    if ma.axial_positions is not None:
        return _plot_along_the_shaft(ma)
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
    fig.suptitle(figure_title(f"mode shapes at {ma.speed:g} rad/s, {ma.case.rotor_label} "
                              f"rotor, {ma.case.control.label}", ma.case.title, None))
    return fig
