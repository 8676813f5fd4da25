"""Figures. Each function only draws what an analysis computed and returns the Figure.

No pyplot state is used: figures are plain :class:`matplotlib.figure.Figure` objects,
so plotting works headless and never opens a window.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import FuncFormatter

from oilwhirl.report.style import COLORS, figure_title, new_figure, save_figure, styled
from oilwhirl.results.stability import StabilityAnalysis
from oilwhirl.results.statics import EquilibriumLocus
from oilwhirl.results.transient import Simulation
from oilwhirl.results.windows import Spectrum

__all__ = [
    "figure_title",
    "plot_eigenvalues",
    "plot_equilibrium_locus",
    "plot_floquet",
    "plot_max_real_part",
    "plot_orbits",
    "plot_spectra",
    "plot_station_orbits",
    "plot_time_history",
    "save_figure",
    "window_label",
]

@styled
def plot_equilibrium_locus(loci: Sequence[EquilibriumLocus], *,
                           marked_speeds: Sequence[float] = (10, 100, 314, 1000, 10000),
                           paper_figure: str | None = None) -> Figure:
    """Fig. 4: equilibrium of the journal centre vs speed, uncontrolled and P-controlled.

    (a) the locus of the journal centre in the (y, z) plane with the clearance circle;
    (b) its distance from the shell centre (the shell's position without load) vs speed.
    A rotor in several bearings gets one locus panel per bearing's journal, and (b)
    draws each bearing in its own line style.
    """
    several = loci[0].bearing_journal_positions
    bearings = 1 if several is None else several.shape[1]
    fig = new_figure(10.5 if bearings == 1 else 3.9 * bearings + 5.2,
                     4.6 if bearings == 1 else 5.0)
    axes = fig.subplots(1, bearings + 1, width_ratios=[1.0] * bearings + [1.15])
    styles = ("-", "--", ":", "-.")

    def positions(loc: EquilibriumLocus, k: int) -> np.ndarray:
        if loc.bearing_journal_positions is None:
            return loc.journal_positions
        return loc.bearing_journal_positions[:, k]

    for k in range(bearings):
        part = loci[0].case.bearings[k] if several is not None else loci[0].case.bearing
        c_um = part.radial_clearance * 1e6
        own = f", under its own law {part.control.label}" if part.control else ""
        title = (f"(a) locus of the journal centre (+: shell centre, c = {c_um:g} µm)"
                 if several is None else f"({chr(ord('a') + k)}) bearing {k + 1}'s journal "
                 f"centre{own}\n(+: shell centre, c = {c_um:g} µm)")
        _locus_panel(axes[k], loci, [positions(loc, k) for loc in loci], marked_speeds,
                     title, legend=k == 0)
    ax_b = axes[-1]
    for j, loc in enumerate(loci):
        col = COLORS[j % len(COLORS)]
        for k in range(bearings):
            q = positions(loc, k) * 1e6
            r = np.hypot(q[:, 0], q[:, 1])
            ax_b.semilogx(loc.speeds, r, color=col, lw=1.6, ls=styles[k % len(styles)],
                          label=loc.case.control.label if k == 0 else None)
            for w in marked_speeds:
                if loc.speeds[0] <= w <= loc.speeds[-1]:
                    ax_b.plot(w, np.interp(w, loc.speeds, r), "o", ms=3.5, color=col)
    if bearings > 1:
        for k in range(bearings):
            ax_b.plot([], [], color="0.3", lw=1.4, ls=styles[k % len(styles)],
                      label=f"bearing {k + 1}")
    letter = "b" if bearings == 1 else chr(ord("a") + bearings)
    ax_b.set_xlabel("angular speed ω [rad/s]")
    ax_b.set_ylabel("journal displacement $|q_{JEQ}|$ [µm]")
    ax_b.set_title(f"({letter}) distance of the journal centre from the shell centre",
                   fontsize=9.5)
    ax_b.legend(fontsize=8)
    ax_b.set_ylim(bottom=0)
    fig.suptitle(figure_title("Equilibrium position of the uncontrolled and P-controlled "
                              "rotor", loci[0].case.title, paper_figure))
    return fig


def _locus_panel(ax: Any, loci: Sequence[EquilibriumLocus], journal: Sequence[np.ndarray],
                 marked_speeds: Sequence[float], title: str, *, legend: bool = True) -> None:
    """One journal's equilibrium locus (m) under each law, its speeds marked, in a square
    panel (a flat locus, a light rotor's, is no strip)."""
    r_max = max(float(np.hypot(*q.T).max()) for q in journal) * 1e6
    for k, (loc, positions) in enumerate(zip(loci, journal, strict=True)):
        col = COLORS[k % len(COLORS)]
        q = positions * 1e6
        ax.plot(q[:, 0], q[:, 1], color=col, lw=1.6, label=loc.case.control.label)
        for w in marked_speeds:
            if loc.speeds[0] <= w <= loc.speeds[-1]:
                y = np.interp(w, loc.speeds, q[:, 0])
                z = np.interp(w, loc.speeds, q[:, 1])
                ax.plot(y, z, "o", ms=3.5, color=col)
                if float(np.hypot(y, z)) > 0.13 * r_max:  # no labels where dots crowd
                    ax.annotate(f"{w:g}", (y, z), textcoords="offset points",
                                xytext=(6, -2), fontsize=7, color=col)
    ax.plot(0, 0, "+", color="k", ms=9)
    ax.set_aspect("equal")
    allq = np.concatenate(journal) * 1e6
    span = max(np.ptp(allq[:, 0]), np.ptp(allq[:, 1]), 1e-3)
    pad = 0.12 * span
    x_lim = [min(allq[:, 0].min(), 0) - pad, allq[:, 0].max() + 2.5 * pad]
    y_lim = [allq[:, 1].min() - pad, max(allq[:, 1].max(), 0) + pad]
    side = max(x_lim[1] - x_lim[0], y_lim[1] - y_lim[0])
    for lim in (x_lim, y_lim):
        grow = 0.5 * (side - (lim[1] - lim[0]))
        lim[0], lim[1] = lim[0] - grow, lim[1] + grow
    ax.set_xlim(*x_lim)
    ax.set_ylim(*y_lim)
    ax.set_xlabel("journal centre $y_J$ [µm]")
    ax.set_ylabel("journal centre $z_J$ [µm]")
    ax.set_title(title, fontsize=9.5)
    if legend:
        ax.legend(fontsize=8, loc="lower left", title="dots: speed [rad/s]",
                  title_fontsize=7.5)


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


@styled
def plot_eigenvalues(sa: StabilityAnalysis, *, paper_figure: str | None = None) -> Figure:
    """Fig. 15: real (a) and imaginary (b) parts of all four eigenvalues vs speed.

    When some real parts are orders of magnitude larger than others (the paper's rotor:
    about -1e4 1/s against -30 1/s), panel (a) is split into two linear axes so that the
    sign change of the small ones stays readable.
    """
    fig = new_figure(10.5, 4.8)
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
            col = COLORS[k % len(COLORS)]
            ax.plot(sa.speeds, lam[:, k].real, color=col, lw=1.5, ls=styles[j % 2],
                    label=f"λ{k + 1}")
        ax.legend(fontsize=7.5, loc="best", ncols=2)
        _mark_events(ax, sa)
    for k in range(lam.shape[1]):
        ax_b.plot(sa.speeds, lam[:, k].imag, color=COLORS[k % len(COLORS)], lw=1.5,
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
    fig.suptitle(figure_title(f"Eigenvalues of the linearised rotor system, "
                              f"{sa.case.control.label}", sa.case.title, paper_figure))
    return fig


@styled
def plot_max_real_part(families: Sequence[Sequence[StabilityAnalysis]], *,
                       titles: Sequence[str] = ("(a) P controller", "(b) PD controller"),
                       paper_figure: str | None = None) -> Figure:
    """Fig. 16: the largest real part of the eigenvalues vs speed, one panel per family."""
    fig = new_figure(max(6.4, 5.4 * len(families)), 4.6)
    axes = np.atleast_1d(fig.subplots(1, len(families)))
    for ax, family, title in zip(axes, families, titles, strict=False):
        for k, sa in enumerate(family):
            col = COLORS[k % len(COLORS)]
            lab = sa.case.control.label
            if sa.threshold_speed is not None:
                lab += f" (unstable > {sa.threshold_speed:.0f} rad/s)"
                ax.plot(sa.threshold_speed, 0.0, "o", color=col, ms=4)
            ax.plot(sa.speeds, sa.max_real_part, color=col, lw=1.5, label=lab)
        ax.axhline(0.0, color="k", lw=0.8)
        ax.set_xlabel("angular speed ω [rad/s]")
        ax.set_ylabel("largest real part $λ_{Re}$ [1/s]")
        ax.set_title(title)
        ax.legend(fontsize=7.5, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncols=2,
                  frameon=False)
        ax.yaxis.set_major_formatter(FuncFormatter(_plain_number))
    fig.suptitle(figure_title("Largest real part of the eigenvalues with shell control",
                              families[0][0].case.title, paper_figure), fontsize=11)
    return fig


# ----------------------------------------------------------------------------------------
# Transient response (Figs. 5-14)
# ----------------------------------------------------------------------------------------


def _phase_label(sim: Simulation, k: int) -> str:
    if len(sim.schedule) == 1:
        return sim.control.label
    law = sim.schedule[min(k, len(sim.schedule) - 1)][1]
    return "controller off" if law.law == "none" else f"controller on ({law.label})"


def _plain_number(value: float, _position: int) -> str:
    """A tick label as a plain number (a module-level function: a figure that holds a
    lambda cannot be pickled to be drawn in another process)."""
    return f"{value:g}"


def window_label(sim: Simulation, t_start: float, t_end: float) -> str:
    """``controller on (PD kp=5 kd=1 s), 5-10 s``: the law in force over a window."""
    m = (sim.t >= t_start) & (sim.t < t_end)
    k = int(sim.phase[m][0]) if m.any() else 0
    return f"{_phase_label(sim, k)}, {t_start:g}-{t_end:g} s"


def _speed_tag(sim: Simulation, *, law: bool = True,
               window: tuple[float, float] | None = None) -> str:
    """The run in words: rotor (and film model), speed and law, for every title (the
    law left out with ``law=False`` where the title names it already, unless it
    switches). A ramp's speed is given over ``window`` (s), or as its law in time."""
    if sim.acceleration == 0.0:
        speed = f"ω = {sim.speed:g} rad/s"
    elif window is not None:
        lo, hi = sorted(sim.speed + sim.acceleration * np.clip(window, 0.0, sim.t_reached))
        speed = f"ω = {lo:.0f}-{hi:.0f} rad/s (ramp at {sim.acceleration:g} rad/s²)"
    else:
        speed = f"ω = {sim.speed:g} {'+' if sim.acceleration > 0 else '-'} " \
                f"{abs(sim.acceleration):g} t rad/s"
    tag = f"{sim.case.title}, {speed}"
    switches = [f"{'off' if step.law == 'none' else 'on'} at {t:g} s"
                for t, step in sim.schedule[1:]]
    if switches:
        tag += f", {sim.control.label} " + ", ".join(switches)
    elif law and sim.schedule[0][1].law != "none":
        tag += f", {sim.control.label}"
    return tag


def _length_scale(span_m: float) -> tuple[float, str]:
    """(factor, unit) that shows a length of ``span_m`` metres with readable numbers."""
    return (1e9, "nm") if span_m < 1e-7 else (1e6, "µm")


def _window_mask(sim: Simulation, a: float, b: float) -> np.ndarray:
    return (sim.t >= a) & ((sim.t < b) | ((b >= sim.t_end) & (sim.t == sim.t_end)))


def _clearance_axes(ax: Any, c_um: float, *, label: str | None = None) -> None:
    """The clearance circle (dashed), the shell centre (+), equal axes in µm."""
    phi = np.linspace(0, 2 * np.pi, 361)
    # A wide pale band, so that an orbit running next to it stays visible on top of it
    ax.plot(c_um * np.cos(phi), c_um * np.sin(phi), color="0.8", lw=3.0, label=label,
            zorder=1)
    ax.plot(0, 0, "+", color="k", ms=10)
    ax.set_aspect("equal")
    lim = 1.08 * c_um
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_xlabel("journal centre $y_J$ [µm]")
    ax.set_ylabel("journal centre $z_J$ [µm]")


def _enlarged_orbit(ax: Any, q: np.ndarray, color: str, lw: float, title: str) -> None:
    """An orbit about its mean position, in nm or µm as its size needs."""
    centre = q.mean(axis=0)
    scale, unit = _length_scale(float(np.ptp(q, axis=0).max()))
    rel = (q - centre) * scale
    ax.plot(rel[:, 0], rel[:, 1], color=color, lw=lw)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel(f"$y_J - {centre[0] * 1e6:.4g}$ µm [{unit}]")
    ax.set_ylabel(f"$z_J - ({centre[1] * 1e6:.4g}$ µm) [{unit}]")
    ax.set_title(title, fontsize=9.5)


_ORBIT_STYLES = [("#c0392b", 2.0), ("#1f4e9c", 0.9), ("#27864a", 0.9), ("#8e44ad", 0.9)]


@styled
def plot_orbits(sim: Simulation, *, windows: Sequence[tuple[float, float]]) -> Figure:
    """Figs. 5 and 7: orbits of the journal centre, controlled and uncontrolled.

    Panel (a) draws every window's orbit in the clearance circle. Each orbit smaller than
    a quarter of the clearance also gets a panel of its own, enlarged about its mean
    position (in nm when it is below 0.1 µm), so that the controlled orbit, a point in
    (a), shows its shape.
    """
    c = sim.case.bearing.radial_clearance
    orbits = []
    for k, (a, b) in enumerate(windows):
        m = _window_mask(sim, a, b)
        q = sim.journal_position[m]
        col, lw = _ORBIT_STYLES[min(k, len(_ORBIT_STYLES) - 1)]
        orbits.append((q, col, lw, window_label(sim, a, b)))
    small = [o for o in orbits if o[0].size and np.ptp(o[0], axis=0).max() < 0.25 * c]
    fig = new_figure(4.6 * (1 + len(small)) + 0.4, 5.3)
    axes = list(np.atleast_1d(fig.subplots(1, 1 + len(small))))
    ax = axes[0]
    c_um = c * 1e6
    _clearance_axes(ax, c_um, label=f"clearance circle (c = {c_um:g} µm)")
    near = []
    for k, (q, col, lw, label) in enumerate(orbits):
        ax.plot(q[:, 0] * 1e6, q[:, 1] * 1e6, color=col, lw=lw, label=label, zorder=3 - k)
        if q.size and np.ptp(q, axis=0).max() < 0.02 * c:
            ax.plot(*(q.mean(axis=0) * 1e6), "o", color=col, ms=4, zorder=4)
        gap = c - float(np.hypot(*sim.relative_position[_window_mask(sim, *windows[k])].T)
                        .max()) if q.size else c
        if gap < 0.1 * c:  # an orbit on top of the circle: say how close it runs
            near.append(f"{label.split(',')[0]}: within {gap * 1e6:.2g} µm of the shell "
                        f"(e/c up to {1 - gap / c:.3f})")
    if near:
        ax.text(0.5, 0.3, "\n".join(near), transform=ax.transAxes, ha="center",
                va="center", fontsize=8, bbox={"fc": "white", "ec": "0.7", "alpha": 0.9})
    ax.set_title("(a) in the clearance circle (+: shell centre)", fontsize=9.5)
    for letter, axk, (q, col, lw, label) in zip("bcdefg", axes[1:], small, strict=False):
        _enlarged_orbit(axk, q, col, max(lw, 1.2),
                        f"({letter}) enlarged: {label.split(',')[0]}")
    fig.legend(loc="outside lower center", ncols=min(3, len(orbits) + 1), fontsize=8,
               handles=ax.get_legend_handles_labels()[0])
    fig.suptitle(f"Orbits of the journal centre, {_speed_tag(sim)}", fontsize=10)
    return fig


def _named_stations(sim: Simulation) -> list[int]:
    """The stations an orbit figure shows: journals and discs (a beam's plain nodes
    only fill the shape between them)."""
    return [k for k, name in enumerate(sim.stations) if not name.startswith("node ")]


_OWN_SCALE = 5.0
"""A journal's panel takes its clearance's scale where the common one is this many
clearances or more."""


@styled
def plot_station_orbits(sim: Simulation, window: tuple[float, float]) -> Figure:
    """The orbit of every journal and disc of a flexible rotor over one window, each in
    its own panel at one scale (µm); a journal's in its bearing's clearance circle (at
    the clearance's scale where a disc orbits more than 5 clearances out)."""
    if sim.station_position is None:
        raise ValueError("this simulation has no station positions")
    picked = _named_stations(sim)
    m = _window_mask(sim, *window)
    q = sim.station_position[m][:, picked] * 1e6
    centre = 0.5 * (q.min(axis=0) + q.max(axis=0))
    half = max(0.55 * float(np.ptp(q, axis=0).max()), 1e-3)
    bearings = list(sim.case.bearings) or [sim.case.bearing, sim.case.bearing]
    cols = min(len(picked), 4)
    rows = -(-len(picked) // cols)
    fig = new_figure(3.4 * cols + 0.4, 3.5 * rows + 0.9)
    axes = np.atleast_1d(fig.subplots(rows, cols, squeeze=False)).ravel()
    journal = 0
    for ax, k, j in zip(axes, picked, range(len(picked)), strict=False):
        name = sim.stations[k]
        col = COLORS[j % len(COLORS)]
        ax.plot(q[:, j, 0], q[:, j, 1], color=col, lw=1.2)
        ax.plot(*q[0, j], "o", color=col, ms=4)
        if name.startswith("bearing") and journal < len(bearings):
            c_um = bearings[journal].radial_clearance * 1e6
            journal += 1
            phi = np.linspace(0.0, 2.0 * np.pi, 361)
            ax.plot(c_um * np.cos(phi), c_um * np.sin(phi), color="0.75", lw=2.0,
                    zorder=0, label="clearance circle")
            # the common scale, unless a disc's orbit dwarfs the clearance (oil whip):
            # then each journal in its clearance circle, said in its title
            own = half > _OWN_SCALE * c_um
            lim = 1.1 * c_um if own else max(1.1 * c_um, half)
            ax.set_xlim(-lim, lim)
            ax.set_ylim(-lim, lim)
            if own:
                name += " (its clearance's scale)"
            size = float(np.ptp(q[:, j], axis=0).max())
            if size < 0.1 * c_um:  # too small to see in the clearance: a zoomed inset
                _orbit_inset(ax, q[:, j], size, col)
        else:
            ax.set_xlim(centre[j, 0] - half, centre[j, 0] + half)
            ax.set_ylim(centre[j, 1] - half, centre[j, 1] + half)
        ax.set_aspect("equal")
        ax.set_title(name, fontsize=9)
        ax.set_xlabel("y [µm]")
        ax.set_ylabel("z [µm]")
    for ax in axes[len(picked):]:
        ax.set_visible(False)
    fig.supxlabel("dot: the position at the window's start; a journal in its bearing's "
                  "clearance circle, a disc about the middle of its orbit", fontsize=8)
    fig.suptitle(f"Orbits of the journals and discs, {window_label(sim, *window)}, "
                 f"{_speed_tag(sim, law=False, window=window)}", fontsize=10)
    return fig


def _orbit_inset(ax: Any, q: np.ndarray, size: float, color: str) -> None:
    """The orbit ``q`` (µm) magnified in a corner of ``ax``, its own scale in µm."""
    inset = ax.inset_axes((0.6, 0.56, 0.37, 0.37))
    inset.plot(q[:, 0], q[:, 1], color=color, lw=0.9)
    centre = 0.5 * (q.min(axis=0) + q.max(axis=0))
    half = max(0.6 * size, 1e-4)
    inset.set_xlim(centre[0] - half, centre[0] + half)
    inset.set_ylim(centre[1] - half, centre[1] + half)
    inset.set_aspect("equal")
    inset.tick_params(labelsize=6, length=2, pad=1)
    inset.set_title("zoom [µm]", fontsize=6, pad=2)
    inset.set_facecolor("white")


def _detail_windows(sim: Simulation, details: Sequence[float], periods: float
                    ) -> list[tuple[float, float]]:
    """A window of ``periods`` revolutions about each detail time; times the run did
    not reach are dropped, and details that would show the same window are shown once
    (a run that stopped early would otherwise repeat its last window)."""
    t_rev = 2 * np.pi / sim.speed
    span = periods * t_rev
    out: list[tuple[float, float]] = []
    for t0 in details:
        if t0 > sim.t_reached:
            continue
        a = min(max(t0 - span / 2, 0.0), sim.t_reached - span)
        window = (max(a, 0.0), min(a + span, sim.t_reached))
        if all(abs(window[0] - w[0]) > 0.5 * span for w in out):
            out.append(window)
    return out


def _envelope(t: np.ndarray, y: np.ndarray, bins: int = 4000
              ) -> tuple[np.ndarray, np.ndarray]:
    """What a line of many more samples than pixels looks like, drawn from fewer points:
    each of ``bins`` runs of samples is replaced by its minimum and maximum, in their
    order in time, so every peak the eye could see stays (a 40 s run has 300 000
    samples for a panel 1500 pixels wide; drawing them all takes most of a second)."""
    n = t.size
    if n <= 4 * bins:
        return t, y
    k = n // bins
    m = (n // k) * k
    tb, yb = t[:m].reshape(-1, k), y[:m].reshape(-1, k)
    lo, hi = yb.argmin(axis=1), yb.argmax(axis=1)
    first, second = np.minimum(lo, hi), np.maximum(lo, hi)
    rows = np.arange(tb.shape[0])
    tt = np.column_stack([tb[rows, first], tb[rows, second]]).ravel()
    yy = np.column_stack([yb[rows, first], yb[rows, second]]).ravel()
    return np.r_[tt, t[m:]], np.r_[yy, y[m:]]


def _headroom(ax: Any, fraction: float = 0.16) -> None:
    lo, hi = ax.get_ylim()
    ax.set_ylim(lo, hi + fraction * (hi - lo))


def _near_right_edge(ax: Any, t: float, a: float, b: float, sim: Simulation) -> bool:
    """Whether a label at time ``t`` would run past the right edge of the axes (the last
    sixth of the time shown): then it goes to the left of its line."""
    lo, hi = max(a, float(sim.t[0])), min(b, float(sim.t_end))
    return hi > lo and (t - lo) / (hi - lo) > 5 / 6


def _mark_switches(ax: Any, sim: Simulation, a: float = -math.inf, b: float = math.inf
                   ) -> bool:
    """Dashed lines, labelled, where the schedule switches the controller; True if any."""
    marked = False
    shown = 0
    for t, law in sim.schedule[1:]:
        if not a <= t <= b:
            continue
        ax.axvline(t, color="#c0392b", ls="--", lw=1)
        right = _near_right_edge(ax, t, a, b, sim)
        # Successive switches alternate between two rows (the details' labels sit
        # between them), so that labels of close switches do not overlap.
        row = -3 - 22 * (shown % 2)
        shown += 1
        ax.annotate("controller " + ("off" if law.law == "none" else "on"), (t, 1.0),
                    xycoords=("data", "axes fraction"), xytext=(-3 if right else 3, row),
                    textcoords="offset points", va="top", ha="right" if right else "left",
                    fontsize=8, color="#c0392b")
        marked = True
    return marked


@styled
def plot_time_history(sim: Simulation, *, quantity: str = "z", details: Sequence[float] = (),
                      periods: float = 12.0, show_full: bool = True) -> Figure:
    """Figs. 6, 8, 9 (displacement) and 11-14 (film force): the whole history (a) and
    zoomed details around the given times (b, c, ...), each ``periods`` revolutions long
    (``show_full=False`` draws the details only, as in Fig. 9).

    ``quantity``: "y" or "z" (journal displacement, µm or nm, whichever reads better),
    "force_y" or "force_z" (film force on one journal, N).
    """
    if quantity in ("y", "z"):
        raw = sim.journal_position[:, "yz".index(quantity)]
        scale, unit = _length_scale(float(np.ptp(raw)) if raw.size else 1.0)
        data = raw * scale
        ylabel = f"journal displacement ${quantity}_J$ [{unit}]"
        what = f"{quantity} displacement of the journal centre"
    else:
        comp = quantity[-1]
        data = sim.film_force[:, "yz".index(comp)]
        ylabel = f"film force $f_{{B{comp}}}$ on one journal [N]"
        what = f"{comp} component of the hydraulic force"
    wins = _detail_windows(sim, details, periods)
    n = int(show_full) + len(wins)
    fig = new_figure(10.5, 2.6 * n + 0.4)
    axes = list(np.atleast_1d(fig.subplots(n, 1)))
    letters = iter("abcdefgh")
    if show_full:
        ax = axes.pop(0)
        ax.plot(*_envelope(sim.t, data), color="#1f4e9c", lw=0.5, rasterized=True)
        _mark_switches(ax, sim)
        # Detail labels go on the rows between the switches' two, alternating; details
        # closer than a tenth of the axis share one label ("details at 2, 2.09 s").
        gap = 0.1 * (sim.t_end - float(sim.t[0]))
        groups: list[list[float]] = []
        for a, b in sorted(wins):
            mid = 0.5 * (a + b)
            ax.axvline(mid, color="#d68910", lw=1.2, ls=":")
            if groups and mid - groups[-1][0] < gap:
                groups[-1].append(mid)
            else:
                groups.append([mid])
        for row, mids in enumerate(groups):
            right = _near_right_edge(ax, mids[0], -math.inf, math.inf, sim)
            text = ("detail at " if len(mids) == 1 else "details at ") + ", ".join(
                f"{m:.3g}" for m in mids) + " s"
            ax.annotate(text, (mids[0], 1.0), xycoords=("data", "axes fraction"),
                        xytext=(-3 if right else 3, -14 - 22 * (row % 2)),
                        textcoords="offset points", va="top", fontsize=7.5,
                        ha="right" if right else "left", color="#9a6400")
        ax.set_xlim(sim.t[0], sim.t_end)
        rows = 4 if len(wins) > 1 or len(sim.schedule) > 2 else 2
        _headroom(ax, 0.14 * rows)  # the rows of marker labels sit above the data
        ax.set_xlabel("time t [s]")
        ax.set_ylabel(ylabel)
        ax.set_title(f"({next(letters)}) {what}, {_speed_tag(sim)}", fontsize=9.5)
    for ax, (a, b) in zip(axes, wins, strict=True):
        m = (sim.t >= a) & (sim.t <= b)
        ax.plot(sim.t[m], data[m], color="#1f4e9c", lw=1.0)
        if _mark_switches(ax, sim, a, b):
            _headroom(ax)
        ax.set_xlim(a, b)
        ax.set_xlabel("time t [s]")
        ax.set_ylabel(ylabel)
        title = f"({next(letters)}) detail at {0.5 * (a + b):.4g} s ({periods:g} revolutions)"
        if not show_full:
            title += f": {what}, {_speed_tag(sim)}"
        ax.set_title(title, fontsize=9.5)
    return fig


@styled
def plot_spectra(spectra: Sequence[Spectrum], *, titles: Sequence[str] | None = None,
                 subject: str = "", max_ratio: float = 3.0) -> Figure:
    """Fig. 10: amplitude spectra of the z displacement, one panel per window.

    ``titles`` name the panels (e.g. :func:`window_label`); ``subject`` ends the figure
    title (e.g. the speed). Amplitudes below 0.1 µm are drawn in nm.
    """
    fig = new_figure(5.2 * len(spectra), 4.0)
    axes = np.atleast_1d(fig.subplots(1, len(spectra)))
    titles = list(titles) if titles is not None else [
        f"{sp.t_start:g}-{sp.t_end:g} s" for sp in spectra]
    for k, (ax, sp) in enumerate(zip(axes, spectra, strict=True)):
        if sp.unit == "m":
            scale, unit = _length_scale(float(sp.amplitude[1:].max()) if sp.amplitude.size > 1
                                        else 1.0)
        else:
            scale, unit = 1.0, sp.unit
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
        ax.set_title(f"({chr(ord('a') + k)}) {titles[k]}", fontsize=9)
    fig.suptitle("Frequency spectrum of the journal displacement (Hann window)"
                 + (f", {subject}" if subject else ""), fontsize=10)
    return fig


@styled
def plot_floquet(result: Any) -> Figure:
    """The periodic unbalance response in the clearance circle (a), enlarged about its
    mean (b), and its Floquet multipliers with the unit circle (c)."""
    fig = new_figure(14.0, 4.9)
    ax_a, ax_b, ax_c = fig.subplots(1, 3)
    case = result.case
    c_um = case.bearing.radial_clearance * 1e6
    q = result.orbit_position
    phi = np.linspace(0, 2 * np.pi, 361)
    col = "#1f4e9c" if result.stable else "#c0392b"
    _clearance_axes(ax_a, c_um)
    ax_a.plot(q[:, 0] * 1e6, q[:, 1] * 1e6, color=col, lw=1.4)
    ax_a.set_title(f"(a) orbit in the clearance circle (c = {c_um:g} µm)", fontsize=9.5)
    _enlarged_orbit(ax_b, q, col, 1.4,
                    f"(b) enlarged; max e/c = {result.max_eccentricity_ratio:.4f}")
    ax_c.plot(np.cos(phi), np.sin(phi), color="0.4", lw=1.0, label="unit circle")
    mu = result.multipliers
    ax_c.plot(mu.real, mu.imag, "o", color=col, ms=7, label="multipliers")
    listing = "\n".join(f"μ{k + 1} = {z.real:+.4f} {z.imag:+.4f}j  (|μ| = {abs(z):.4f})"
                        for k, z in enumerate(mu))
    # The listing goes in a band added above the unit circle, so that it can hide no
    # multiplier (it covered the circle's upper left, and mu1 with the long film).
    r = max(1.15, 1.1 * float(np.abs(mu).max()))
    band = 0.16 * r * len(mu) / 4 + 0.2 * r
    ax_c.text(0.02, 0.985, listing, transform=ax_c.transAxes, va="top", fontsize=7.5,
              family="monospace", bbox={"fc": "white", "ec": "0.7", "alpha": 0.9})
    ax_c.set_xlim(-r, r)
    ax_c.set_ylim(-r, r + band)
    ax_c.set_aspect("equal")
    ax_c.axhline(0, color="0.8", lw=0.8)
    ax_c.axvline(0, color="0.8", lw=0.8)
    ax_c.set_xlabel("Re μ [1]")
    ax_c.set_ylabel("Im μ [1]")
    verdict = "stable" if result.stable else "unstable"
    ax_c.set_title(f"(c) Floquet multipliers: {verdict}, max |μ| = "
                   f"{result.max_multiplier_modulus:.4f}", fontsize=9.5)
    ax_c.legend(fontsize=8, loc="lower left")
    fig.suptitle(f"Periodic unbalance response, ω = {result.speed:g} rad/s, "
                 f"{case.control.label}: {case.title}", fontsize=10)
    return fig
