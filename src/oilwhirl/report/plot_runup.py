"""Figures of a run-up / run-down (:mod:`oilwhirl.analyses.runup`); drawing only."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from oilwhirl.report.style import COLORS, new_figure, styled
from oilwhirl.results.runup import RampResult, RunUp

__all__ = ["plot_amplitudes", "plot_bifurcation", "plot_oil_whip", "plot_runup_history",
           "plot_waterfall", "runup_figures", "station_amplitudes"]

_RAMP_COLOR = {"up": COLORS[0], "down": COLORS[1]}


def _title(ru: RunUp, what: str) -> str:
    law = ru.case.control.label if len(ru.schedule) == 1 else "scheduled control"
    partial = ("" if ru.status == "ok" else " (partial: interrupted)"
               if ru.status == "interrupted" else f" (partial: {ru.status.replace('_', ' ')})")
    return f"{what}: {ru.case.title}, {law}, {ru.rate:g} rad/s²{partial}"


def _um(c: float) -> float:
    return 1e6 * c


@styled
def plot_waterfall(ru: RunUp) -> Figure:
    """Cascade of the bins' amplitude spectra of y and z against speed, 1x and 0.5x
    marked; one column per ramp."""
    ramps = ru.ramps
    fig = new_figure(5.2 * len(ramps) + 0.6, 7.0)
    axes = fig.subplots(2, len(ramps), squeeze=False, sharex=True, sharey=True)
    c = ru.case.bearing.radial_clearance
    span = ru.speed_max - ru.speed_min
    scale = 0.12 * span / c  # a clearance of amplitude rises 12 % of the speed range
    f_top = 1.25 * ru.speed_max / (2 * math.pi)
    for col, ramp in enumerate(ramps):
        for row, (axis, idx) in enumerate((("y", 1), ("z", 2))):
            ax = axes[row, col]
            order = np.argsort(ramp.speeds)[::-1]  # draw the fastest first, behind
            for rank, i in enumerate(order):
                spec = ramp.spectra[i]
                if spec[0].size == 0:
                    continue
                base = ramp.speeds[i]
                # A slower trace lies in front of the faster ones its peaks rise into,
                # in either ramp's order (the run-down's were stacked the wrong way
                # round, which cut its peaks into hatches).
                ax.fill_between(spec[0], base, base + scale * spec[idx], color="white",
                                zorder=2 * rank + 2)
                ax.plot(spec[0], base + scale * spec[idx], color=_RAMP_COLOR[ramp.direction],
                        lw=0.7, zorder=2 * rank + 3)
            speeds = np.array([ru.speed_min, ru.speed_max])
            ax.plot(speeds / (2 * math.pi), speeds, "--", color="0.35", lw=0.9, zorder=999,
                    label="1x (rotor)")
            ax.plot(speeds / (4 * math.pi), speeds, ":", color="0.35", lw=1.2, zorder=999,
                    label="0.5x")
            ax.set_xlim(0, f_top)
            ax.set_ylim(ru.speed_min - 0.02 * span, ru.speed_max + 0.16 * span)
            ax.set_title(f"run-{ramp.direction}, journal {axis}", fontsize=10)
            if row == 1:
                ax.set_xlabel("frequency [Hz]")
            if col == 0:
                ax.set_ylabel("rotor speed [rad/s]  (+ amplitude)")
            ax.grid(False)
    # The legend goes where no trace is (low speeds, high frequencies: right of the 1x
    # line), and the amplitude scale, which has no symbol, into the title.
    axes[-1, -1].legend(loc="lower right", fontsize=8, framealpha=0.95).set_zorder(1000)
    fig.suptitle(f"{_title(ru, 'Waterfall')}\namplitude scale: a trace rising "
                 f"{0.12 * span:.0f} rad/s above its bin's speed is 1 clearance "
                 f"({_um(c):.4g} µm) of amplitude", fontsize=10)
    return fig


_SUB_FLOOR = 1e-6
"""Subsynchronous amplitudes below this (in clearances) are drawn at it: they are the
spectrum's floor, not a measurement."""


@styled
def plot_amplitudes(ru: RunUp) -> Figure:
    """Amplitudes against speed, up and down in one figure: total half peak-to-peak,
    the 1x component and the subsynchronous component, in clearances, with onset and
    offset marked (the hysteresis loop)."""
    fig = new_figure(7.5, 6.2)
    ax_total, ax_sub = fig.subplots(2, 1, sharex=True)
    c = ru.case.bearing.radial_clearance
    # Under a shell law the shells follow the journal, so the whirl lives in the film's
    # relative motion: draw it, and how far the shells move, beside the journal's.
    shells = any(law.law != "none" for _t, law in ru.schedule)
    floor = _SUB_FLOOR
    for ramp in ru.ramps:
        color = _RAMP_COLOR[ramp.direction]
        total = np.fmax(ramp.amplitude_y, ramp.amplitude_z) / c
        ax_total.plot(ramp.speeds, total, "-", color=color, lw=1.6,
                      label=f"run-{ramp.direction}: journal, half p-p about the "
                      "drifting equilibrium")
        ax_total.plot(ramp.speeds, ramp.synchronous_amplitude / c, "--", color=color, lw=1.0,
                      label=f"run-{ramp.direction}: journal, 1x component")
        if shells:
            ax_total.plot(ramp.speeds, ramp.max_shell_displacement / c, ":", color=color,
                          lw=1.4, label=f"run-{ramp.direction}: largest shell displacement")
        ax_sub.plot(ramp.speeds, np.fmax(ramp.subsynchronous_amplitude / c, floor), "-",
                    color=color, lw=1.6, label=f"run-{ramp.direction}: journal")
        if shells:
            ax_sub.plot(ramp.speeds, np.fmax(ramp.subsynchronous_film_amplitude / c, floor),
                        "-.", color=color, lw=1.3,
                        label=f"run-{ramp.direction}: film (journal relative to shell)")
        if ramp.crossing_speed is not None:
            kind = "onset" if ramp.direction == "up" else "offset"
            for ax in (ax_total, ax_sub):
                ax.axvline(ramp.crossing_speed, color=color, lw=0.8, ls=":")
            ax_sub.annotate(f"{kind} {ramp.crossing_speed:.0f} rad/s",
                            (ramp.crossing_speed, ru.onset_threshold), xytext=(6, 10),
                            textcoords="offset points", color=color, fontsize=8)
    ax_sub.axhline(ru.onset_threshold, color="0.4", lw=0.8, ls="--",
                   label=f"onset threshold {ru.onset_threshold:g} c")
    # Half the peak-to-peak of the motion about the equilibrium, which drifts within a
    # bin as the speed changes, can pass 1 c although e/c stays below 1: say so.
    ax_total.set_ylabel("amplitude / c [-]\n(larger of y, z; may pass 1 c\nas the "
                        "equilibrium drifts)", fontsize=9)
    ax_sub.set_ylabel(f"subsynchronous amplitude / c [-]\n(below {floor:g} drawn at "
                      f"{floor:g})", fontsize=9)
    ax_sub.set_xlabel("rotor speed [rad/s]")
    ax_sub.set_yscale("log")
    ax_sub.set_ylim(0.5 * floor, 2.0)
    series = [np.fmax(r.amplitude_y, r.amplitude_z) / c for r in ru.ramps]
    if shells:
        series += [r.max_shell_displacement / c for r in ru.ramps]
    tops = [float(np.nanmax(v)) for v in series if np.isfinite(v).any()]
    # The data's own scale: a law that holds the journal still must not leave the
    # panel empty under a 1 c axis.
    ax_total.set_ylim(0, 1.12 * max(tops, default=1.0))
    ax_total.legend(fontsize=7.5, loc="best", framealpha=0.95)
    ax_sub.legend(fontsize=7.5, loc="lower right")
    hyst = ru.hysteresis
    extra = f"; hysteresis {hyst:.0f} rad/s" if hyst is not None else ""
    fig.suptitle(_title(ru, "Amplitude vs speed") + extra, fontsize=11)
    return fig


@styled
def plot_bifurcation(ru: RunUp) -> Figure:
    """Once-per-revolution (Poincaré) samples of y and z against speed: one point per
    speed for the 1x response, two for a half-frequency one, a cloud for quasi-periodic
    whirl."""
    fig = new_figure(7.5, 6.2)
    ax_y, ax_z = fig.subplots(2, 1, sharex=True)
    c_um = _um(ru.case.bearing.radial_clearance)
    for ramp in ru.ramps:
        color = _RAMP_COLOR[ramp.direction]
        for ax, values in ((ax_y, ramp.poincare_y), (ax_z, ramp.poincare_z)):
            ax.plot(ramp.poincare_speeds, 1e6 * values, ".", ms=1.2, color=color,
                    alpha=0.6, rasterized=True)
    for ax, axis in ((ax_y, "y"), (ax_z, "z")):
        ax.axhline(c_um, color="0.5", lw=0.7, ls="--")
        ax.axhline(-c_um, color="0.5", lw=0.7, ls="--")
        ax.set_ylabel(f"journal {axis} once per rev [µm]")
        ax.set_ylim(-1.1 * c_um, 1.1 * c_um)
    for ramp in ru.ramps:
        ax_y.plot([], [], ".", color=_RAMP_COLOR[ramp.direction], label=f"run-{ramp.direction}")
    ax_y.plot([], [], "--", color="0.5", lw=0.7, label=f"clearance ±{c_um:.4g} µm")
    ax_y.legend(fontsize=8, loc="upper left", markerscale=3)
    ax_z.set_xlabel("rotor speed [rad/s]")
    fig.suptitle(_title(ru, "Bifurcation diagram (Poincaré section)"), fontsize=11)
    return fig


@styled
def plot_runup_history(ru: RunUp) -> Figure:
    """The journal's z against time over the whole run, with the speed on a second axis."""
    fig = new_figure(8.0, 4.2)
    ax = fig.subplots()
    ax_speed: Any = ax.twinx()
    c_um = _um(ru.case.bearing.radial_clearance)
    for ramp in ru.ramps:
        sim = ramp.simulation
        t = ramp.t_offset + sim.t
        step = max(1, sim.t.size // 200_000)  # enough points for every revolution's swing
        ax.plot(t[::step], 1e6 * sim.journal_position[::step, 1],
                color=_RAMP_COLOR[ramp.direction], lw=0.4, label=f"z, run-{ramp.direction}")
        ax_speed.plot(t[[0, -1]], sim.speeds[[0, -1]], color="0.2", lw=1.4)
    ax_speed.plot([], [], color="0.2", lw=1.4, label="speed")
    ax.axhline(c_um, color="0.5", lw=0.7, ls="--")
    ax.axhline(-c_um, color="0.5", lw=0.7, ls="--")
    ax.set_ylim(-1.3 * c_um, 1.3 * c_um)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("journal centre z [µm]")
    ax_speed.set_ylabel("rotor speed [rad/s]")
    ax_speed.grid(False)
    handles = ax.get_legend_handles_labels()
    extra = ax_speed.get_legend_handles_labels()
    ax.legend(handles[0] + extra[0], handles[1] + extra[1], fontsize=8, loc="lower left")
    fig.suptitle(_title(ru, "Time history"), fontsize=11)
    return fig


def station_amplitudes(ramp: RampResult) -> dict[str, np.ndarray]:
    """Each named station's (journals', discs') amplitude per bin of ``ramp``: half the
    larger peak-to-peak of y and z over the bin's samples, m (NaN for an empty bin)."""
    sim = ramp.simulation
    if sim.station_position is None:
        return {}
    speeds = sim.speeds
    lo, hi = np.minimum(ramp.edges[:-1], ramp.edges[1:]), np.maximum(ramp.edges[:-1],
                                                                      ramp.edges[1:])
    out = {}
    for k, name in enumerate(sim.stations):
        if name.startswith("node "):
            continue
        q = sim.station_position[:, k]
        amp = np.full(ramp.speeds.size, np.nan)
        for b in range(ramp.speeds.size):
            inside = (speeds >= lo[b]) & (speeds < hi[b])
            if inside.sum() > 1:
                amp[b] = 0.5 * float(np.ptp(q[inside], axis=0).max())
        out[name] = amp
    return out


@styled
def plot_oil_whip(ru: RunUp, hopf_speed: float, bending_frequency: float) -> Figure:
    """Oil whirl turning into oil whip on a run-up: (a) the frequency of the
    subsynchronous vibration against speed, with half the speed, the equilibrium's Hopf
    speed and the shaft's first bending frequency; (b) each journal's and disc's
    amplitude per bin."""
    ramp = ru.up if ru.up is not None else ru.ramps[0]
    c = ru.case.bearing.radial_clearance if not ru.case.bearings else min(
        b.radial_clearance for b in ru.case.bearings if b.is_film)
    fig = new_figure(7.5, 6.8)
    ax_f, ax_a = fig.subplots(2, 1, sharex=True)
    whirl = ramp.subsynchronous_ratio * ramp.speeds
    strong = ramp.subsynchronous_amplitude >= ru.onset_threshold * c
    ax_f.plot(ramp.speeds[strong], whirl[strong], "o", color=COLORS[0], ms=5,
              label=f"subsynchronous peak (amplitude above {ru.onset_threshold:g} c)")
    ax_f.plot(ramp.speeds[~strong], whirl[~strong], "o", mfc="none", color=COLORS[0],
              ms=4, alpha=0.6, label="subsynchronous peak, below that")
    span = np.array([ramp.speeds.min(), ramp.speeds.max()])
    ax_f.plot(span, 0.5 * span, ":", color="0.35", lw=1.2, label="0.5x (half the speed)")
    ax_f.axhline(bending_frequency, color=COLORS[1], ls="--", lw=1.2,
                 label=f"first bending frequency, pinned at the bearings "
                 f"({bending_frequency:.0f} rad/s)")
    for ax in (ax_f, ax_a):
        ax.axvline(hopf_speed, color=COLORS[2], lw=1.0, ls="-.")
        ax.axvline(2 * bending_frequency, color=COLORS[1], lw=0.8, ls=":")
    ax_f.annotate(f"Hopf point {hopf_speed:.0f} rad/s", (hopf_speed, 0.5 * hopf_speed),
                  xytext=(6, -30), textcoords="offset points", color=COLORS[2], fontsize=8)
    ax_f.annotate("twice the bending frequency", (2 * bending_frequency,
                                                  bending_frequency),
                  xytext=(6, -40), textcoords="offset points", color=COLORS[1], fontsize=8)
    ax_f.set_ylabel("whirl frequency [rad/s]")
    ax_f.set_ylim(0.0, 1.15 * max(float(np.nanmax(whirl)), bending_frequency,
                                  0.5 * float(span[1])))
    ax_f.legend(fontsize=7.5, loc="upper left", framealpha=0.95)
    for i, (name, amp) in enumerate(station_amplitudes(ramp).items()):
        ax_a.plot(ramp.speeds, 1e6 * amp, "-o", ms=3, lw=1.4, color=COLORS[i % len(COLORS)],
                  label=name)
    ax_a.axhline(_um(c), color="0.4", lw=0.8, ls="--",
                 label=f"radial clearance {_um(c):.1f} µm")
    ax_a.set_ylabel("amplitude (half p-p) [µm]")
    ax_a.set_xlabel("rotor speed [rad/s]")
    ax_a.set_ylim(bottom=0.0)
    ax_a.legend(fontsize=7.5, loc="upper left", framealpha=0.95)
    fig.suptitle(_title(ru, "Oil whirl and oil whip"), fontsize=11)
    return fig


def runup_figures(ru: RunUp) -> dict[str, Figure]:
    """The four figures of ``oilwhirl runup --plot``, by file-name suffix."""
    if not any(r.simulation.t.size for r in ru.ramps):
        return {}
    figures = {"waterfall": plot_waterfall(ru), "amplitude": plot_amplitudes(ru),
               "bifurcation": plot_bifurcation(ru)}
    if any(r.simulation.t.size > 2 for r in ru.ramps):  # a history was kept
        figures["history"] = plot_runup_history(ru)
    return figures
