"""Bifurcation diagrams: branches of periodic orbits against speed and stability
boundaries in parameter planes (:mod:`oilwhirl.analyses.continuation`,
:mod:`oilwhirl.analyses.whirl`, :mod:`oilwhirl.analyses.boundary`); drawing only."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from oilwhirl.report.style import COLORS, length_unit, new_figure, styled

__all__ = ["BIFURCATION_NAMES", "plot_boundary", "plot_branch", "plot_film_models", "plot_hopf",
           "plot_whirl_branch"]

BIFURCATION_NAMES = {"period_doubling": "period doubling", "fold": "fold",
          "neimark_sacker": "Neimark–Sacker", "hopf": "Hopf"}


_LABELLED_PERIOD_TWO = 3
"""At most this many bifurcations of the period-2 orbits get a label of their own."""


def _stability_line(ax: Any, x: np.ndarray, y: np.ndarray, stable: np.ndarray, color: str,
                    label: str) -> None:
    """One line per run of points of equal stability: solid stable, dashed unstable (a run
    is drawn to the first point of the next so that the line is unbroken)."""
    seen: set[bool] = set()
    start = 0
    for end in range(1, x.size + 1):
        if end < x.size and stable[end] == stable[start]:
            continue
        kind = bool(stable[start])
        stop = min(end + 1, x.size)
        name = None if kind in seen or not label else f"{'stable' if kind else 'unstable'} {label}"
        ax.plot(x[start:stop], y[start:stop], "-" if kind else "--", color=color, lw=1.6,
                label=name)
        seen.add(kind)
        start = end


def _nearest(x: np.ndarray, y: np.ndarray, at: float) -> float:
    if np.all(np.diff(x) > 0):
        return float(np.interp(at, x, y))
    return float(y[np.argmin(abs(x - at))])


@styled
def plot_branch(branch: Any, threshold: float | None = None,
                switched: Sequence[Any] = ()) -> Figure:
    """A branch of periodic responses: (a) the orbit's amplitude against speed, stable
    solid and unstable dashed, with the bifurcations, the period-2 branches ``switched``
    onto at period doublings and the equilibrium's linear threshold marked; (b) the
    moduli of the Floquet multipliers against 1."""
    fig = new_figure(7.5, 6.8)
    ax_a, ax_m = fig.subplots(2, 1, sharex=True, height_ratios=(3, 2))
    c = branch.case.bearing.radial_clearance
    amp = branch.amplitudes / c
    _stability_line(ax_a, branch.speeds, amp, branch.stable, COLORS[0], "periodic response")
    # A period-2 orbit's own bifurcations are labelled one by one only while they are
    # few: a rotor whose period-2 orbits double again and again (the three-bearing beam:
    # nine of them within 350 rad/s) gets one legend entry instead of a pile of labels.
    marks = [(b, float(s.amplitudes[np.argmin(abs(s.speeds - b.speed))] / c))
             for s in switched for b in s.bifurcations]
    for i, s in enumerate(switched):
        stable = np.r_[s.stable[1:2], s.stable[1:]]  # the switch point itself is neutral
        _stability_line(ax_a, s.speeds, s.amplitudes / c, stable, COLORS[4],
                        "period-2 orbit" if i == 0 else "")
    for b, y in marks:
        ax_a.plot([b.speed], [y], "D", ms=6, mfc="none", mec=COLORS[4], mew=1.4)
        if len(marks) <= _LABELLED_PERIOD_TWO:
            ax_a.annotate(f"{BIFURCATION_NAMES[b.kind]} of the period-2 orbit\n"
                          f"{b.speed:.2f} rad/s",
                          (b.speed, y), xytext=(12, -24), textcoords="offset points",
                          fontsize=8)
    if len(marks) > _LABELLED_PERIOD_TWO:
        kinds = sorted({BIFURCATION_NAMES[b.kind] for b, _y in marks})
        ax_a.plot([], [], "D", ms=6, mfc="none", mec=COLORS[4], mew=1.4, ls="none",
                  label=f"{len(marks)} bifurcations of the period-2 orbits "
                        f"({', '.join(kinds)}), {min(b.speed for b, _y in marks):.0f}–"
                        f"{max(b.speed for b, _y in marks):.0f} rad/s")
    for i, b in enumerate(branch.bifurcations):
        y = _nearest(branch.speeds, amp, b.speed)
        for ax, value in ((ax_a, y), (ax_m, abs(b.multiplier))):
            ax.plot([b.speed], [value], "s", ms=7, mfc="none", mec="k", mew=1.4)
        # Labels above the branch, staggered, so that they stay inside the axes and off
        # the curve they mark.
        ax_a.annotate(f"{BIFURCATION_NAMES[b.kind]}\n{b.speed:.2f} rad/s", (b.speed, y),
                      xytext=(-70 if i % 2 == 0 else 12, 22 + 26 * (i % 2)),
                      textcoords="offset points", fontsize=8,
                      bbox={"boxstyle": "round,pad=0.2", "fc": "white", "ec": "none",
                            "alpha": 0.85},
                      arrowprops={"arrowstyle": "-", "color": "0.4", "lw": 0.6})
    speeds = np.concatenate([branch.speeds, *[s.speeds for s in switched]])
    lo, hi = float(speeds.min()), float(speeds.max())
    pad = 0.03 * (hi - lo)
    ax_a.set_xlim(lo - pad, hi + pad)  # the data's range, not the threshold's
    if threshold is not None:
        inside = lo - pad <= threshold <= hi + pad
        if inside:
            for ax in (ax_a, ax_m):
                ax.axvline(threshold, color=COLORS[1], lw=1.0, ls=":")
        ax_a.plot([], [], ":", color=COLORS[1],
                  label=f"linear threshold of the equilibrium, {threshold:.0f} rad/s"
                  + ("" if inside else " (beyond this range)"))
    # room above the branches for a legend of five entries when the period-2 orbits'
    # bifurcations are summed up in it
    headroom = 1.7 if len(marks) > _LABELLED_PERIOD_TWO else 1.25
    ax_a.set_ylim(bottom=0.0, top=headroom * float(np.nanmax(np.concatenate(
        [amp, *[s.amplitudes / c for s in switched]]))))
    ax_a.set_ylabel(f"{_station_of(branch)}'s orbit, half peak-to-peak / c [-]")
    ax_a.legend(fontsize=8, loc="upper right" if switched else "upper left")
    ax_a.set_title("(a) amplitude of the periodic unbalance response", fontsize=10)
    mods = np.abs(branch.multipliers)
    for k in range(min(2, mods.shape[1])):
        ax_m.plot(branch.speeds, mods[:, k], "-o", ms=2.5, lw=1.2, color=COLORS[k + 2],
                  label=f"|multiplier {k + 1}|")
    ax_m.axhline(1.0, color="0.3", lw=0.9, ls="--", label="|μ| = 1")
    ax_m.set_xlabel("rotor speed [rad/s]")
    ax_m.set_ylabel("|Floquet multiplier| [-]")
    ax_m.set_title("(b) its largest Floquet multipliers", fontsize=10)
    ax_m.legend(fontsize=8, loc="upper left")
    fig.suptitle(f"Periodic unbalance response continued in speed: "
                 f"{branch.case.control.label}, {branch.case.title}"
                 f"{_partial(branch.status)}", fontsize=11)
    return fig


@styled
def plot_whirl_branch(branch: Any) -> Figure:
    """The balanced rotor's whirl limit cycles: (a) amplitude against speed, stable solid
    and unstable dashed, the Hopf point and folds marked, and the basin radius of the
    equilibrium where the cycle is unstable; (b) the largest non-trivial multiplier."""
    fig = new_figure(7.5, 6.8)
    ax_a, ax_m = fig.subplots(2, 1, sharex=True, height_ratios=(3, 2))
    hp = branch.hopf
    c = hp.case.bearing.radial_clearance
    amp = branch.amplitudes / c
    # The Hopf point is neutral: draw it in the style of the cycles next to it.
    stable = np.r_[branch.stable[1:2], branch.stable[1:]]
    _stability_line(ax_a, branch.speeds, amp, stable, COLORS[0], "whirl cycle")
    # The basin radius is the equilibrium's: it means something only where the
    # equilibrium is stable (below a subcritical Hopf point, above a supercritical one).
    unstable = ~branch.stable
    below = branch.speeds < hp.hopf_speed
    equilibrium_stable = below if hp.hopf_type == "subcritical" else ~below
    if (unstable & equilibrium_stable)[1:].any():
        basin = np.where(unstable & equilibrium_stable, branch.basin_radius / c, np.nan)
        ax_a.plot(branch.speeds, basin, ":", color=COLORS[2], lw=1.4,
                  label="basin radius of the equilibrium (unstable cycle)")
    ax_a.axvline(hp.hopf_speed, color=COLORS[1], lw=1.0, ls=":",
                 label=f"linear threshold, {hp.hopf_speed:.1f} rad/s")
    for i, b in enumerate(branch.bifurcations):
        y = b.amplitude / c
        ax_a.plot([b.speed], [y], "s", ms=7, mfc="none", mec="k", mew=1.4,
                  clip_on=False)  # the Hopf point sits on the axis
        text = f"{BIFURCATION_NAMES[b.kind]}\n{b.speed:.2f} rad/s"
        if b.kind == "hopf":
            text = f"{hp.hopf_type} Hopf\n{b.speed:.2f} rad/s"
        ax_a.annotate(text, (b.speed, y), xytext=(-70, 20) if i % 2 == 0 else (10, 16),
                      textcoords="offset points", fontsize=8,
                      arrowprops={"arrowstyle": "-", "color": "0.4", "lw": 0.6})
    ax_a.set_ylabel(f"size / c [-] at the {_station_of(branch)}: cycle's half\n"
                    "peak-to-peak, equilibrium's basin radius")
    ax_a.set_ylim(bottom=0)
    ax_a.legend(fontsize=8, loc="best")
    ax_a.set_title(f"(a) whirl limit cycle of the balanced rotor "
                   f"(l1 = {hp.first_lyapunov_coefficient:.3g})", fontsize=10)
    mods = np.abs(branch.multipliers)[:, 0]
    ax_m.plot(branch.speeds[1:], mods[1:], "-o", ms=2.5, lw=1.2, color=COLORS[3],
                  label="largest non-trivial |multiplier|")
    ax_m.axhline(1.0, color="0.3", lw=0.9, ls="--", label="|μ| = 1")
    ax_m.axvline(hp.hopf_speed, color=COLORS[1], lw=1.0, ls=":")
    ax_m.set_xlabel("rotor speed [rad/s]")
    ax_m.set_ylabel("|Floquet multiplier| [-]")
    ax_m.set_title("(b) stability of the cycle", fontsize=10)
    ax_m.legend(fontsize=8, loc="best")
    fig.suptitle(f"Whirl limit cycle from the Hopf point: {hp.case.control.label}, "
                 f"{hp.case.title}{_partial(branch.status)}", fontsize=11)
    return fig


def _station_of(branch: Any) -> str:
    """The station a branch's sizes are measured at (older results: the journal)."""
    return str(getattr(branch, "station", "journal"))


def _partial(status: str) -> str:
    """What a title adds when the run did not finish, so a figure cannot pass for whole."""
    return "" if status == "ok" else "\n(partial: interrupted)" if status == "interrupted" \
        else f"\n(partial: stopped early, {status.replace('_', ' ')})"


def _axis_label(path: str, unit: str, span: tuple[float, float]) -> tuple[str, float, str]:
    """Label, scale and unit to show an axis over ``span`` in (lengths in µm, mm or m
    by their size)."""
    if path == "speed":
        return "rotor speed", 1.0, "rad/s"
    if unit == "m":
        return (path, *length_unit(max(abs(span[0]), abs(span[1]))))
    return path, 1.0, unit or "-"


def _stable_side(curve: Any, x_range: tuple[float, float], y_range: tuple[float, float]
                 ) -> list[tuple[str, np.ndarray, np.ndarray, np.ndarray]]:
    """The region between a curve and the plane's edge on its stable side, where the
    curve is a graph over y (or else over x) with one stable side all along. Where the
    curve ends on the opposite edge, the strip beyond its end is stable throughout."""
    x, y = curve.points[:, 0], curve.points[:, 1]
    if x.size < 2:
        return []
    for axis, along, across, side, (lo, hi), (t_lo, t_hi) in (
            ("y", y, x, curve.stable_below_x, x_range, y_range),
            ("x", x, y, curve.stable_below_y, y_range, x_range)):
        order = np.argsort(along)
        t, v = along[order], across[order]
        if not (np.all(np.diff(t) > 0) and (side.all() or not side.any())):
            continue
        edge, far = (lo, hi) if side.all() else (hi, lo)
        out = [(axis, t, np.full(t.size, edge), v)]
        tol = 1e-6 * (hi - lo)
        for end, beyond in ((0, (t_lo, t[0])), (-1, (t[-1], t_hi))):
            if abs(v[end] - far) < tol and beyond[1] > beyond[0]:
                strip = np.array(beyond)
                out.append((axis, strip, np.full(2, lo), np.full(2, hi)))
        return out
    return []


def _stable_mask(fills: list[tuple[str, np.ndarray, np.ndarray, np.ndarray]],
                 owners: list[int], gx: np.ndarray, gy: np.ndarray) -> np.ndarray:
    """Where every curve's stable side covers the point (the intersection over curves of
    the union of each curve's pieces), on the grid gx x gy."""
    xx, yy = np.meshgrid(gx, gy)
    stable = np.ones(xx.shape, dtype=bool)
    for owner in sorted(set(owners)):
        side = np.zeros(xx.shape, dtype=bool)
        for (axis, t, a, b), k in zip(fills, owners, strict=True):
            if k != owner:
                continue
            along, across = (yy, xx) if axis == "y" else (xx, yy)
            inside = (along >= t[0]) & (along <= t[-1])
            lo = np.interp(along, t, np.minimum(a, b))
            hi = np.interp(along, t, np.maximum(a, b))
            side |= inside & (across >= lo) & (across <= hi)
        stable &= side
    return stable


def draw_boundary(ax: Any, boundary: Any, x_unit: str, y_unit: str, *,
                  legend: bool = True) -> None:
    """The traced curves of one plane into ``ax``, the region that every curve's stable
    side covers shaded."""
    (x0, x1), (y0, y1) = boundary.x_range, boundary.y_range
    xl, xs, xu = _axis_label(boundary.x, x_unit, boundary.x_range)
    yl, ys, yu = _axis_label(boundary.y, y_unit, boundary.y_range)
    colors = {"period_doubling": COLORS[0], "fold": COLORS[2],
              "neimark_sacker": COLORS[3], "hopf": COLORS[1], "cycle_fold": COLORS[4]}
    seen: set[str] = set()
    fills: list[tuple[str, np.ndarray, np.ndarray, np.ndarray]] = []
    owners: list[int] = []
    usable = True
    for k, curve in enumerate(boundary.curves):
        x, y = curve.points[:, 0], curve.points[:, 1]
        label = None if curve.kind in seen else (
            "Hopf (balanced rotor's linear threshold)" if curve.kind == "hopf"
            else "fold of the balanced rotor's whirl cycles" if curve.kind == "cycle_fold"
            else f"{BIFURCATION_NAMES[curve.kind]} of the unbalance response")
        seen.add(curve.kind)
        ax.plot(x * xs, y * ys, {"hopf": ":", "cycle_fold": "-."}.get(curve.kind, "-"),
                color=colors[curve.kind], lw=1.8, label=label)
        if curve.kind == "cycle_fold":
            continue  # no stable side of its own
        pieces = _stable_side(curve, (x0, x1), (y0, y1))
        usable &= bool(pieces)
        fills.extend(pieces)
        owners.extend([k] * len(pieces))
    known = getattr(boundary, "status", "ok") == "ok"  # every crossing traced
    if fills and usable and known:
        gx = np.geomspace(x0, x1, 400) if boundary.log_x else np.linspace(x0, x1, 400)
        gy = np.geomspace(y0, y1, 400) if boundary.log_y else np.linspace(y0, y1, 400)
        mask = _stable_mask(fills, owners, gx, gy)
        ax.contourf(gx * xs, gy * ys, mask.astype(float), levels=[0.5, 1.5],
                    colors=[COLORS[2]], alpha=0.15)
        ax.fill_between([], [], color=COLORS[2], alpha=0.15,
                        label="stable: no self-excited vibration")
    elif boundary.curves:
        why = ("a curve is not single-valued" if known and not usable
               else "a boundary crossing was not traced" if not known
               else "no stable side found")
        ax.text(0.02, 0.02, f"{why}: the stable region is not shaded",
                transform=ax.transAxes, fontsize=8, color="0.3")
    ax.set_xlim(x0 * xs, x1 * xs)
    ax.set_ylim(y0 * ys, y1 * ys)
    if boundary.log_x:
        ax.set_xscale("log")
    if boundary.log_y:
        ax.set_yscale("log")
    ax.set_xlabel(f"{xl} [{xu}]")
    ax.set_ylabel(f"{yl} [{yu}]")
    if not boundary.curves:
        ax.text(0.5, 0.5, "no boundary crosses this plane\n" + "\n".join(
            m.split(": ", 1)[1] for m in boundary.messages if "no curve in the plane" in m),
            transform=ax.transAxes, ha="center", va="center", fontsize=9, color="0.3")
    elif legend:
        ax.legend(fontsize=8, loc="upper right")


@styled
def plot_boundary(boundary: Any, x_unit: str, y_unit: str) -> Figure:
    """The traced bifurcation curves in a parameter plane, the region on every curve's
    stable side shaded."""
    fig = new_figure(7.2, 5.4)
    draw_boundary(fig.subplots(), boundary, x_unit, y_unit)
    where = "" if boundary.speed is None else f" at {boundary.speed:g} rad/s"
    fig.suptitle(f"Stability boundaries{where}: {_law_label(boundary)}, "
                 f"{boundary.case.title}{_partial(boundary.status)}", fontsize=11)
    return fig


def _law_label(boundary: Any) -> str:
    """The law, naming as swept the gains that are axes (not their value in the case)."""
    law = boundary.case.control
    swept = {boundary.x, boundary.y}
    if law.law == "none":
        return "uncontrolled"
    gains = [f"{name} swept" if f"control.{name}" in swept
             else f"{name}={value:g}{' s' if name == 'kd' else ''}"
             for name, value in (("kp", law.kp), ("kd", law.kd))
             if name == "kp" or law.law == "pd"]
    return f"{law.law.upper()} law, {', '.join(gains)}"


@styled
def plot_hopf(hp: Any, stability: Any) -> Figure:
    """The balanced rotor's Hopf point: (a) the largest real part of the linearised
    eigenvalues against speed (``stability``, a StabilityAnalysis of the balanced rotor)
    through zero at the Hopf speed; (b) the small cycles that the normal form predicts
    there, stable (supercritical) or unstable (subcritical), beside the equilibrium."""
    fig = new_figure(10.5, 4.4)
    ax_g, ax_n = fig.subplots(1, 2)
    w_h = hp.hopf_speed
    ax_g.plot(stability.speeds, stability.max_real_part, color=COLORS[0], lw=1.6,
              label="largest real part of the eigenvalues")
    ax_g.axhline(0.0, color="0.3", lw=0.9, ls="--")
    ax_g.plot([w_h], [0.0], "s", ms=7, mfc="none", mec="k", mew=1.4,
              label=f"Hopf point {w_h:.2f} rad/s, whirl ratio {hp.whirl_ratio:.4f}")
    ax_g.set_xlabel("rotor speed [rad/s]")
    ax_g.set_ylabel("max Re λ [1/s]")
    ax_g.set_title("(a) growth rate of the balanced rotor's equilibrium", fontsize=9.5)
    ax_g.legend(fontsize=8, loc="best")
    # The normal form holds next to the point: its cycles are drawn over the speeds of
    # panel (a) only, and up to 0.2 at most.
    lo, hi = float(stability.speeds[0]), float(stability.speeds[-1])
    a = np.linspace(0.0, 0.2, 401)
    w = w_h + np.array([hp.cycle_speed_offset(float(x)) for x in a])
    inside = (w >= lo) & (w <= hi)
    a, w = a[inside], w[inside]
    sub = hp.hopf_type == "subcritical"
    ax_n.plot([lo, w_h], [0, 0], "-", color=COLORS[2], lw=1.8, label="stable equilibrium")
    ax_n.plot([w_h, hi], [0, 0], "--", color=COLORS[2], lw=1.8, label="unstable equilibrium")
    ax_n.plot(w, a, "--" if sub else "-", color=COLORS[1], lw=1.6,
              label=f"{'unstable' if sub else 'stable'} cycle ({hp.hopf_type}, "
              f"l1 = {hp.first_lyapunov_coefficient:+.3g})")
    ax_n.plot([w_h], [0.0], "s", ms=7, mfc="none", mec="k", mew=1.4, clip_on=False)
    ax_n.set_xlim(lo, hi)
    ax_n.set_ylim(-0.01 * max(a.max(), 0.01), 1.08 * max(a.max(), 0.01))
    ax_n.set_xlabel("rotor speed [rad/s]")
    ax_n.set_ylabel("cycle amplitude, scaled state [-]\n(clearances and c ω_H)", fontsize=9)
    ax_n.set_title("(b) the cycles the normal form predicts next to it", fontsize=9.5)
    ax_n.legend(fontsize=8, loc="best")
    fig.suptitle(f"Hopf point of the balanced rotor: {hp.case.control.label}, "
                 f"{hp.case.title}", fontsize=11)
    return fig


@styled
def plot_film_models(labels: Sequence[str], stability: Sequence[Any],
                     branches: Sequence[Any], hopf_speeds: Sequence[float]) -> Figure:
    """One rotor in several film models: (a) the largest real part of the equilibrium's
    eigenvalues against speed, each Hopf point marked; (b) the largest Floquet multiplier
    of the unbalance response against speed, the points where it leaves the unit circle
    marked. ``stability`` are StabilityAnalysis results, ``branches`` forced Branches."""
    fig = new_figure(11.0, 4.6)
    ax_lin, ax_flo = fig.subplots(1, 2)
    for k, (label, sa, branch, hopf) in enumerate(zip(labels, stability, branches,
                                                      hopf_speeds, strict=True)):
        col = COLORS[k % len(COLORS)]
        ax_lin.plot(sa.speeds, sa.max_real_part, color=col, lw=1.5,
                    label=f"{label}: Hopf {hopf:.0f} rad/s")
        ax_lin.plot(hopf, 0.0, "o", color=col, ms=5)
        mu = np.abs(branch.multipliers).max(axis=1)
        loss = next((b for b in branch.bifurcations if not b.gains_stability), None)
        if loss is not None:  # the first loss of stability: what the comparison reads
            ax_flo.plot(loss.speed, 1.0, "o", color=col, ms=5)
            tag = f"{BIFURCATION_NAMES.get(loss.kind, loss.kind)} at {loss.speed:.0f} rad/s"
        else:
            tag = f"stable to {branch.speeds.max():.0f} rad/s"
        ax_flo.plot(branch.speeds, mu, color=col, lw=1.5, label=f"{label}: {tag}")
    ax_lin.axhline(0.0, color="k", lw=0.8)
    ax_lin.set_xlabel("angular speed ω [rad/s]")
    ax_lin.set_ylabel("largest real part of the eigenvalues [1/s]")
    ax_lin.set_title("(a) the equilibrium, linearised")
    ax_lin.legend(fontsize=7.5, loc="upper left")
    ax_flo.axhline(1.0, color="k", lw=0.8)
    ax_flo.set_xlabel("angular speed ω [rad/s]")
    ax_flo.set_ylabel("largest |Floquet multiplier| [1]")
    ax_flo.set_title("(b) the unbalance response")
    ax_flo.set_ylim(0.0, max(1.6, min(3.0, 1.1 * max(
        float(np.abs(b.multipliers).max()) for b in branches))))
    ax_flo.legend(fontsize=7.5, loc="upper left")
    case = stability[0].case
    title = case.title[:1].upper() + case.title[1:]
    fig.suptitle(f"{title} in {len(labels)} film models of its bearing, uncontrolled "
                 f"(L/D = {case.bearing.slenderness:.2f})", fontsize=11)
    return fig
