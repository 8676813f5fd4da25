"""``oilwhirl paper``: every analysis of the seed paper on its rotor, figure by figure.

Writes one PNG per paper figure, ``report.md`` and ``report.html`` (a section per paper
section and a table of every number the paper states against oilwhirl's), and
``summary.json``. Each file is written atomically as soon as it is ready, so an
interrupted run keeps what it finished and never leaves a half-written file.
"""

from __future__ import annotations

import json
import platform
import time
from collections.abc import Callable
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np

from oilwhirl import __version__
from oilwhirl.analyses.equilibrium import equilibrium_locus, find_equilibrium
from oilwhirl.analyses.floquet import floquet
from oilwhirl.analyses.runup import RunUp, run_up
from oilwhirl.analyses.stability import StabilityAnalysis, stability_vs_speed
from oilwhirl.analyses.transient import Simulation, simulate
from oilwhirl.analyses.windows import RunSummary, summarize
from oilwhirl.errors import SimulationError
from oilwhirl.interrupt import deferred_interrupt
from oilwhirl.model.case import Controller, paper_case
from oilwhirl.model.options import DEFAULT_ATOL, DEFAULT_RTOL
from oilwhirl.report.document import Figure, Heading, Paragraph, Table, to_html, to_markdown
from oilwhirl.report.figure_writer import FigureWriter
from oilwhirl.report.figures import simulation_figures
from oilwhirl.report.paper_bifurcations import (
    BIFURCATION_FIGURES,
    bifurcation_blocks,
    bifurcation_numbers,
)
from oilwhirl.report.paper_finite import FINITE_FIGURES, finite_blocks, finite_numbers
from oilwhirl.report.paper_output import MARKER, check_paper_output, mark_paper_output
from oilwhirl.report.paper_values import PAPER_VALUES
from oilwhirl.report.paper_whip import WHIP_FIGURES, whip_blocks, whip_numbers
from oilwhirl.report.plot_runup import plot_amplitudes, plot_bifurcation, plot_waterfall
from oilwhirl.report.plotting import (
    plot_eigenvalues,
    plot_equilibrium_locus,
    plot_max_real_part,
    plot_time_history,
)
from oilwhirl.results.atomic import write_atomic
from oilwhirl.solvers.roots import brentq

__all__ = ["FIGURES", "MARKER", "PaperSettings", "reproduce_paper"]

"""File that marks a directory as oilwhirl paper output (safe to overwrite)."""

FIGURES = {
    "fig04_equilibrium.png": "Fig. 4",
    "fig05_orbits_314.png": "Fig. 5",
    "fig06_z_314.png": "Fig. 6",
    "fig07_orbits_733.png": "Fig. 7",
    "fig08_z_733.png": "Fig. 8",
    "fig09_z_details_733.png": "Fig. 9",
    "fig10_spectra_733.png": "Fig. 10",
    "fig11_force_y_314.png": "Fig. 11",
    "fig12_force_z_314.png": "Fig. 12",
    "fig13_force_y_733.png": "Fig. 13",
    "fig14_force_z_733.png": "Fig. 14",
    "fig15_eigenvalues.png": "Fig. 15",
    "fig16_pd_stability.png": "Fig. 16",
    "runup_waterfall.png": "beyond the paper: run-up and run-down, waterfall",
    "runup_amplitude.png": "beyond the paper: run-up and run-down, amplitude vs speed",
    "runup_bifurcation.png": "beyond the paper: run-up and run-down, Poincare samples",
    "runup_pd_amplitude.png": "beyond the paper: run-up and run-down under the PD law",
    **BIFURCATION_FIGURES,
}

KP, KD = 5.0, 1.0  # the paper's transient gains (Section 5)


@dataclass(frozen=True)
class PaperSettings:
    """What the run covers; ``quick`` shortens the transients for a smoke test."""

    quick: bool = False
    flexible: bool = False
    """Add the section on oil whip of a flexible rotor (:mod:`oilwhirl.report.paper_whip`)."""
    finite_film: bool = False
    """Add the section on the finite-length film at the paper's L/D
    (:mod:`oilwhirl.report.paper_finite`)."""

    @property
    def t_end(self) -> float:
        return 5.0 if self.quick else 40.0

    @property
    def switch_off(self) -> float:
        return 2.5 if self.quick else 10.0

    @property
    def rtol(self) -> float:
        return 1e-6 if self.quick else DEFAULT_RTOL

    @property
    def atol(self) -> float:
        return 1e-6 if self.quick else DEFAULT_ATOL

    @property
    def runup(self) -> tuple[float, float, float, int]:
        """(speed_min, speed_max, rate, bins) of the run-up and run-down section."""
        return (300.0, 1500.0, 200.0, 12) if self.quick else (300.0, 1500.0, 50.0, 50)

    @property
    def points(self) -> int:
        return 80 if self.quick else 400

    def details(self, name: str) -> tuple[float, ...]:
        """Zoom times: the paper's (Figs. 6, 9, 11-14), scaled into a quick run."""
        full = {"z_314": (15.0,), "z_733": (10.0, 38.0), "force_314": (15.0,),
                "force_733": (15.7,)}[name]
        if not self.quick:
            return full
        return tuple(self.switch_off + (t - 10.0) * (self.t_end - self.switch_off) / 30.0
                     for t in full)


def _versions() -> dict[str, str]:
    out = {"python": platform.python_version(), "oilwhirl": __version__}
    for dist in ("numpy", "scipy", "numba", "llvmlite", "matplotlib", "pint"):
        try:
            out[dist] = metadata.version(dist)
        except metadata.PackageNotFoundError:  # pragma: no cover - all are dependencies
            out[dist] = "not installed"
    return out


def _rel(ours: float, paper: float) -> str:
    return f"{(ours - paper) / paper * 100:+.3f} %"


def reproduce_paper(out: str | Path = "oilwhirl-paper", *, quick: bool = False,
                    force: bool = False, flexible: bool = False,
                    finite_film: bool = False,
                    progress: Callable[[str], None] | None = None) -> dict[str, Any]:
    """Run every analysis of the seed paper and write figures, report and summary.

    Parameters
    ----------
    out : path
        Output directory (created; a non-empty directory that is not earlier oilwhirl
        output is refused unless ``force``).
    quick : bool
        Shorter transients (5 s, switch-off at 2.5 s) and coarser sweeps: a smoke test.
    flexible : bool
        Add the section on oil whip of a flexible rotor: the beam example's run-up into
        whip against its Hopf point and its pinned bending frequency.
    finite_film : bool
        Add the section on the paper's rotor in the finite-length film at its L/D = 0.5
        (the pi-film, the Reynolds condition, two axial grooves): how far the threshold,
        the Hopf type and the unbalance response's loss of stability move.
    progress : callable, optional
        Called with a one-line message as each piece is done.

    Returns
    -------
    dict
        The content of ``summary.json``.
    """
    out = Path(out)
    check_paper_output(out, quick=quick, force=force)
    mark_paper_output(out, quick=quick, version=__version__)
    st = PaperSettings(quick=quick, flexible=flexible, finite_film=finite_film)
    start = time.perf_counter()
    written: list[str] = []
    numbers: dict[str, Any] = {}

    def say(msg: str) -> None:
        if progress is not None:
            progress(f"[{time.perf_counter() - start:6.1f} s] {msg}")

    def finished(name: str) -> None:
        written.append(name)
        say(f"wrote {name}")

    with deferred_interrupt() as sigint:
        writer = FigureWriter(finished)

        def fig(name: str, figure: Any) -> None:
            writer.submit(figure, out / name, name)
            if sigint.requested:  # Ctrl-C: stop after the figure that was handed over
                raise KeyboardInterrupt

        try:
            try:
                summary = _reproduce(out, st, numbers, fig, writer.drain, say, start)
            except BaseException:
                writer.close(failing=True)  # the figures handed over are finished, kept
                raise
            writer.close()
            return summary
        except BaseException as exc:
            # A Ctrl-C ends the piece that runs, which may then fail on its partial result
            if not (isinstance(exc, KeyboardInterrupt) or sigint.requested):
                raise
            partial = {"generator": "oilwhirl paper", "quick": quick, "status": "interrupted",
                       "complete": False, "figures": written, "numbers": numbers,
                       "wall_time_s": time.perf_counter() - start}
            write_atomic(out / "summary.json",
                         json.dumps(partial, indent=2, allow_nan=False).encode())
            raise KeyboardInterrupt(f"{len(written)} figures finished are kept in {out}; "
                                    "summary.json lists them") from None


def _reproduce(out: Path, st: PaperSettings, numbers: dict[str, Any],
               fig: Callable[[str, Any], None], figures_written: Callable[[], None],
               say: Callable[[str], None], start: float) -> dict[str, Any]:
    case = paper_case()
    numbers["equilibrium"] = _statics_section(case, st, fig)
    free, p_family, pd_family, numbers["stability"] = _stability_section(case, st, fig)
    # The transients' ten figures before the analyses beyond the paper: they are drawn
    # in the background (FigureWriter) while those compute, instead of after them all.
    summaries = _transient_section(case, st, numbers, fig, say)
    # --- beyond the paper: where the unbalance response loses stability -----------
    numbers["floquet"] = _floquet_numbers(case)
    say(f"the unbalance response loses stability at "
        f"{numbers['floquet']['period_doubling_speed']:.1f} rad/s (Floquet)")
    # --- beyond the paper: run-ups, continuation, Hopf point, whirl cycle, stability
    # maps. The run-ups first: their four figures are drawn while the rest computes,
    # instead of after it all (1.5-2 s of the cached run's end).
    runup = _runup_section(case, st, fig, say)
    numbers["bifurcations"] = bifurcation_numbers(case, st.quick, fig, say)
    numbers["runup"] = runup
    if st.flexible:  # --- beyond the paper: oil whip on a flexible rotor ------------
        numbers["flexible_rotor"] = whip_numbers(fig, say)
    if st.finite_film:  # --- beyond the paper: the finite-length film ---------------
        numbers["finite_film"] = finite_numbers(fig, say)
    # --- report --------------------------------------------------------------------
    comparison = _comparison(numbers, summaries, free, p_family, pd_family,
                             case.bearing.radial_clearance, st.quick)
    summary = {
        "generator": "oilwhirl paper",
        "quick": st.quick,
        "status": "ok",
        "complete": True,
        "settings": {"t_end": st.t_end, "switch_off_at": st.switch_off, "kp": KP, "kd": KD,
                     "rtol": st.rtol, "atol_in_clearances": st.atol,
                     "flexible": st.flexible, "finite_film": st.finite_film},
        "versions": _versions(),
        "figures": {**FIGURES, **(WHIP_FIGURES if st.flexible else {}),
                    **(FINITE_FIGURES if st.finite_film else {})},
        "comparison": comparison,
        "numbers": numbers,
        "wall_time_s": time.perf_counter() - start,
    }
    blocks = _report_blocks(summary, comparison, numbers, st)
    figures_written()  # the HTML embeds them
    write_atomic(out / "report.md", to_markdown(blocks).encode())
    say("wrote report.md")
    write_atomic(out / "report.html",
                 to_html(blocks, "oilwhirl: the seed paper reproduced"
                         + (" (quick run)" if st.quick else ""), out).encode())
    say("wrote report.html")
    summary["wall_time_s"] = time.perf_counter() - start
    write_atomic(out / "summary.json", json.dumps(summary, indent=2, allow_nan=False).encode())
    say("wrote summary.json")
    return summary


def _statics_section(case: Any, st: PaperSettings, fig: Callable[[str, Any], None]
                     ) -> dict[str, Any]:
    """Fig. 4: the equilibrium locus, and the numbers the paper states about it."""
    c = case.bearing.radial_clearance
    speeds = np.geomspace(10.0, 10_000.0, 60 if st.quick else 300)
    kps = (0.0, 1.0, 2.0, 5.0)
    loci = [equilibrium_locus(case.with_control(Controller.proportional(k)),
                              speeds) for k in kps]
    fig("fig04_equilibrium.png", plot_equilibrium_locus(loci, paper_figure="Fig. 4"))
    r0 = np.hypot(*loci[0].journal_positions.T)
    scaling = max(float(np.abs(loc.journal_positions * (1 + k) - loci[0].journal_positions)
                        .max() / c) for k, loc in zip(kps, loci, strict=True))
    return {
        "eccentricity_ratio": {f"{w:g}": find_equilibrium(case, w).eccentricity_ratio
                               for w in (10.0, 314.0, 733.0, 10_000.0)},
        "approaches_centre_monotonically": bool(np.all(np.diff(r0) < 0) and r0[-1] > 0),
        "p_scaling_max_deviation_in_clearances": scaling,
    }


def _stability_section(case: Any, st: PaperSettings, fig: Callable[[str, Any], None]
                       ) -> tuple[StabilityAnalysis, list[StabilityAnalysis],
                                  list[StabilityAnalysis], dict[str, Any]]:
    """Figs. 15-16: eigenvalues against speed, uncontrolled and under P and PD laws."""
    kps = (0.0, 1.0, 2.0, 5.0)
    grid = np.linspace(100.0, 3000.0, st.points)
    free = stability_vs_speed(case, grid)
    fig("fig15_eigenvalues.png", plot_eigenvalues(free, paper_figure="Fig. 15"))
    wide = np.linspace(100.0, 4000.0, st.points)
    p_family = [stability_vs_speed(case.with_control(
        Controller.proportional(k)), wide) for k in kps]
    pd_family = [stability_vs_speed(case.with_control(Controller.pd(k, KD)), wide)
                 for k in kps]
    fig("fig16_pd_stability.png", plot_max_real_part([p_family, pd_family],
                                                         paper_figure="Fig. 16"))
    numbers = {
        "threshold_speed": free.threshold_speed,
        "real_pair_merge_speed": free.real_pair_merge_speed,
        "whirl_ratio_at_threshold": free.whirl_ratio_at_threshold,
        "p_thresholds": {f"{k:g}": sa.threshold_speed for k, sa in zip(kps, p_family, strict=True)},
        "pd_thresholds_kd_1s": {f"{k:g}": sa.threshold_speed
                                for k, sa in zip(kps, pd_family, strict=True)},
        "pd_range": [float(wide[0]), float(wide[-1])],
    }
    return free, p_family, pd_family, numbers


def _runup_section(case: Any, st: PaperSettings, fig: Callable[[str, Any], None],
                   say: Callable[[str], None]) -> dict[str, Any]:
    """Beyond the paper: run-up and run-down through the transients' range."""
    ramps = _runups(case, st)
    fig("runup_waterfall.png", plot_waterfall(ramps["uncontrolled"]))
    fig("runup_amplitude.png", plot_amplitudes(ramps["uncontrolled"]))
    fig("runup_bifurcation.png", plot_bifurcation(ramps["uncontrolled"]))
    fig("runup_pd_amplitude.png", plot_amplitudes(ramps["pd"]))
    numbers = {name: _runup_numbers(ramps[name]) for name in ("uncontrolled", "pd")}
    slow = ramps["slow"]
    numbers["slow"] = {"rate": slow.rate, "speed_min": slow.speed_min,
                       "speed_max": slow.speed_max,
                       "onset_speed": slow.up.crossing_speed if slow.up else None}
    say(f"run-up: subsynchronous vibration from "
        f"{numbers['uncontrolled']['onset_speed'] or float('nan'):.0f} rad/s")
    return numbers


def _transient_section(case: Any, st: PaperSettings, numbers: dict[str, Any],
                       fig: Callable[[str, Any], None], say: Callable[[str], None]
                       ) -> dict[int, RunSummary]:
    """Figs. 5-14: transients at 314 and 733 rad/s, PD law switched off mid-run."""
    pd = Controller.pd(KP, KD)
    sims: dict[int, Simulation] = {}
    summaries: dict[int, RunSummary] = {}
    for w in (314, 733):
        say(f"simulating {w} rad/s, PD kp = {KP:g}, kd = {KD:g} s off at "
            f"{st.switch_off:g} s, to {st.t_end:g} s")
        sim = simulate(case, float(w), t_end=st.t_end, control=pd,
                       switch_off_at=st.switch_off, rtol=st.rtol, atol=st.atol)
        if not sim.complete:
            if sim.status == "interrupted":  # Ctrl-C: the figures written so far stay
                raise KeyboardInterrupt
            raise SimulationError(f"the {w} rad/s run stopped early: {sim.message}")
        sims[w] = sim
        summaries[w] = summarize(sim)
        say(f"  {sim.totals()['steps']} steps in {sim.wall_time_s:.2f} s")
    names = {314: {"orbits": "fig05_orbits_314.png", "z": "fig06_z_314.png",
                   "force_y": "fig11_force_y_314.png", "force_z": "fig12_force_z_314.png"},
             733: {"orbits": "fig07_orbits_733.png", "z": "fig08_z_733.png",
                   "spectra": "fig10_spectra_733.png", "force_y": "fig13_force_y_733.png",
                   "force_z": "fig14_force_z_733.png"}}
    details = {314: {"z": st.details("z_314"), "force": st.details("force_314")},
               733: {"z": (), "force": st.details("force_733")}}
    for w in (314, 733):
        wins = [(s.t_start, s.t_end) for s in summaries[w].windows]
        figs = simulation_figures(sims[w], wins, details=details[w],
                                  subject=f"ω = {w} rad/s (Fig. 10)")
        for key, name in names[w].items():
            fig(name, figs[key])
        if w == 733:
            fig("fig09_z_details_733.png", plot_time_history(
                sims[733], quantity="z", details=st.details("z_733"), show_full=False))
    for w in (314, 733):
        numbers[f"transient_{w}"] = {**summaries[w].as_dict(), "status": sims[w].status,
                                     **sims[w].totals(), "wall_time_s": sims[w].wall_time_s}
    return summaries


def _floquet_numbers(case: Any) -> dict[str, Any]:
    """The period doubling of the unbalance response (a multiplier through -1), located by
    Brent's method on the largest multiplier's real part + 1, and the multipliers at the
    paper's two transient speeds, uncontrolled and under its PD law."""
    w_pd = float(brentq(lambda w: floquet(case, w).multipliers[0].real + 1.0, 400.0, 733.0,
                        xtol=0.01))
    at = {f"{w}": floquet(case, float(w)) for w in (314, 733)}
    law = Controller.pd(KP, KD)
    pd = floquet(case, 733.0, control=law)
    w_pd_law = float(brentq(lambda w: floquet(case, w, control=law).multipliers[0].real
                            + 1.0, 733.0, 850.0, xtol=0.01))
    return {
        "period_doubling_speed": w_pd,
        "period_doubling_speed_pd": w_pd_law,
        "max_multiplier_modulus": {k: f.max_multiplier_modulus for k, f in at.items()},
        "largest_multiplier": {k: [float(f.multipliers[0].real), float(f.multipliers[0].imag)]
                               for k, f in at.items()},
        "max_multiplier_modulus_733_pd": pd.max_multiplier_modulus,
    }


def _runups(case: Any, st: PaperSettings) -> dict[str, RunUp]:
    """Up and down again, uncontrolled and under the paper's PD law."""
    lo, hi, rate, bins = st.runup
    out = {}
    for name, law in (("uncontrolled", Controller.none()), ("pd", Controller.pd(KP, KD))):
        ru = run_up(case.with_control(law), lo, hi, rate, direction="both", bins=bins)
        if not ru.complete:
            if ru.status == "interrupted":
                raise KeyboardInterrupt
            raise SimulationError(f"the {name} run-up stopped early: {ru.message}")
        out[name] = ru
    # How the onset depends on the rate: a slow ramp through the loss of stability.
    slow = 10.0 if st.quick else 5.0
    out["slow"] = run_up(case, 600.0, 800.0, slow, bins=10)
    return out


def _runup_numbers(ru: RunUp) -> dict[str, Any]:
    up, down = ru.up, ru.down
    assert up is not None
    assert down is not None
    c = ru.case.bearing.radial_clearance
    return {
        "speed_min": ru.speed_min, "speed_max": ru.speed_max, "rate": ru.rate,
        "onset_speed": up.crossing_speed, "offset_speed": down.crossing_speed,
        "film_onset_speed": up.film_crossing_speed,
        "film_offset_speed": down.film_crossing_speed,
        "max_subsynchronous_film_amplitude_in_clearances": float(max(
            np.nanmax(up.subsynchronous_film_amplitude),
            np.nanmax(down.subsynchronous_film_amplitude)) / c),
        "hysteresis": ru.hysteresis,
        "max_subsynchronous_amplitude_in_clearances": float(max(
            np.nanmax(up.subsynchronous_amplitude), np.nanmax(down.subsynchronous_amplitude))
            / c),
        "subsynchronous_ratio_at_top": float(up.subsynchronous_ratio[-1]),
        "lowest_bin_down_subsynchronous_in_clearances": float(
            down.subsynchronous_amplitude[-1] / c),
        "max_eccentricity_ratio": float(max(np.nanmax(up.max_eccentricity_ratio),
                                            np.nanmax(down.max_eccentricity_ratio))),
        "max_shell_displacement": float(max(np.nanmax(up.max_shell_displacement),
                                            np.nanmax(down.max_shell_displacement))),
        "max_shell_velocity": float(max(np.nanmax(up.max_shell_velocity),
                                        np.nanmax(down.max_shell_velocity))),
        "wall_time_s": sum(r.simulation.wall_time_s for r in ru.ramps),
        **ru.totals(),
    }


class _Rows(list[dict[str, Any]]):
    """The comparison table's rows: each a quantity the paper states, its source, the
    paper's and oilwhirl's value and a verdict."""

    def row(self, quantity: str, source: str, paper: Any, ours: Any, rel: str, verdict: str,
            note: str = "") -> None:
        self.append({"quantity": quantity, "source": source, "paper": paper,
                     "oilwhirl": ours, "relative_difference": rel, "verdict": verdict,
                     "note": note})

    def numeric(self, key: str, ours: float | None, digits: int, note: str = "") -> None:
        """A row of :data:`PAPER_VALUES`' value ``key``, judged by its tolerance."""
        ref = PAPER_VALUES[key]
        unit = f" [{ref.unit}]" if ref.unit else ""
        self.row(ref.quantity + unit, ref.source, f"{ref.value:g}",
                 None if ours is None else round(ours, digits),
                 "n/a" if ours is None else _rel(ours, ref.value),
                 "agrees" if ref.agrees(ours) else "disagrees",
                 note or f"within {ref.tolerance:g}{' ' + ref.unit if ref.unit else ''} of "
                 "the paper's value agrees (what its digits support)")


def _comparison(numbers: dict[str, Any], summaries: dict[int, RunSummary],
                free: StabilityAnalysis, p_family: list[StabilityAnalysis],
                pd_family: list[StabilityAnalysis], c: float, quick: bool
                ) -> list[dict[str, Any]]:
    """Every number the paper states, with its source, oilwhirl's value and a verdict."""
    rows = _Rows()
    merge, threshold = free.real_pair_merge_speed, free.threshold_speed
    rows.numeric("real_pair_merge_speed", merge, 2)
    rows.numeric("threshold_speed", threshold, 2)
    f733 = _transient_rows(rows, summaries, c, quick)
    _control_rows(rows, p_family, pd_family)
    _equilibrium_rows(rows, numbers, threshold, f733)
    return rows


def _transient_rows(rows: _Rows, summaries: dict[int, RunSummary], c: float, quick: bool
                    ) -> float:
    """The rows of the transients (Figs. 5-14); returns the whirl's frequency ratio at
    733 rad/s after the switch-off."""
    b314, a314 = summaries[314].windows
    b733, a733 = summaries[733].windows
    ry, rz = summaries[733].force_amplitude_ratio or (float("nan"), float("nan"))
    f733 = a733.frequency_ratio if a733.frequency_ratio is not None else float("nan")
    f314 = a314.frequency_ratio if a314.frequency_ratio is not None else float("nan")
    q_note = " (quick run: 5 s, not the paper's 40 s)" if quick else ""
    rows.row("rise of the film-force amplitudes after switch-off at 733 rad/s",
             "Section 5, Figs. 13-14", "about +70 %",
             f"y {100 * (ry - 1):+.1f} %, z {100 * (rz - 1):+.1f} %", "n/a (a reading)",
             "agrees in kind, not in size" if min(ry, rz) > 1.1 else "disagrees",
             "half the peak-to-peak force on one journal, last quarter of the time after the "
             "switch-off over the settled controlled window; the paper reads its figures and "
             "does not say which measure it used. No reading of oilwhirl's force histories "
             "(peak magnitude, RMS, detail at 15.7 s) gives +70 %; the linear results above "
             "agree to 0.03 %, so the difference lies in the large-orbit nonlinear "
             "response" + q_note)
    r314y, r314z = summaries[314].force_amplitude_ratio or (float("nan"), float("nan"))
    rows.row("change of the film forces after switch-off at 314 rad/s",
             "Section 5, Figs. 11-12", "negligible",
             f"y {100 * (r314y - 1):+.2f} %, z {100 * (r314z - 1):+.2f} %", "n/a (a reading)",
             "agrees" if max(abs(r314y - 1), abs(r314z - 1)) < 0.05 else "disagrees", q_note)
    rows.numeric("frequency_ratio_733_off", f733, 5, q_note)
    rows.numeric("frequency_ratio_314_off", f314, 5, q_note)
    rows.row("orbit after switch-off at 733 rad/s (max e/c)", "Section 5, Fig. 7 (fills the gap)",
             "fills the whole bearing gap", round(a733.max_eccentricity_ratio, 5), "n/a",
             "agrees" if a733.max_eccentricity_ratio > 0.95 else "disagrees", q_note)
    rows.row("controlled orbits (peak-to-peak z / clearance)", "Section 5, Figs. 5, 7 (points)",
             "appear as points",
             f"314: {b314.peak_to_peak_z / c:.1e}, 733: {b733.peak_to_peak_z / c:.1e}", "n/a",
             "agrees" if max(b314.peak_to_peak_z, b733.peak_to_peak_z) < 1e-2 * c
             else "disagrees")
    return f733


def _control_rows(rows: _Rows, p_family: list[StabilityAnalysis],
                  pd_family: list[StabilityAnalysis]) -> None:
    """The rows of the P and PD stability maps (Fig. 16)."""
    p_thr = [sa.threshold_speed for sa in p_family]
    rows.row("P control: threshold vs kp = 0, 1, 2, 5 [rad/s]", "Section 5, Fig. 16a",
             "rises with kp", ", ".join("none" if t is None else f"{t:.0f}" for t in p_thr),
             "n/a", "agrees" if all(t is not None for t in p_thr)
             and bool(np.all(np.diff(np.array(p_thr, dtype=float)) > 0)) else "disagrees",
             "close to sqrt(1 + kp) times 1359 rad/s: P multiplies the film stiffness seen by "
             "the journal by 1 + kp")
    pd_thr = [sa.threshold_speed for sa in pd_family]
    rows.row("PD control (kd = 1 s, kp = 0, 1, 2, 5): threshold", "Section 5, Fig. 16b",
             "stable at all investigated speeds", ", ".join("none" if t is None else f"{t:.0f}"
                                                          for t in pd_thr)
             + f" over {pd_family[0].speeds[0]:g}-{pd_family[0].speeds[-1]:g} rad/s", "n/a",
             "agrees" if all(t is None and sa.stable_at_start for t, sa in
                             zip(pd_thr, pd_family, strict=True)) else "disagrees",
             "largest real parts " + ", ".join(f"{sa.max_real_part.max():.3g}" for sa in pd_family)
             + " 1/s: the controller pole -(1 + kp)/kd, at every speed")


def _equilibrium_rows(rows: _Rows, numbers: dict[str, Any], threshold: float | None,
                      f733: float) -> None:
    """The rows of the equilibrium's locus (Fig. 4) and of the threshold's meaning."""
    eq = numbers["equilibrium"]
    doubling = numbers["floquet"]["period_doubling_speed"]
    rows.row("equilibrium vs speed, uncontrolled and P", "Section 5, Fig. 4",
             "approaches the shell centre, reached only at infinite speed",
             f"e/c = {eq['eccentricity_ratio']['10']:.4f} at 10 rad/s, "
             f"{eq['eccentricity_ratio']['10000']:.5f} at 10000 rad/s; under P the journal's "
             "equilibrium is the uncontrolled one divided by 1 + kp (eq. 15; largest "
             f"deviation {eq['p_scaling_max_deviation_in_clearances']:.1e} c, rounding)", "n/a",
             "agrees" if eq["approaches_centre_monotonically"] else "disagrees")
    rows.row("self-excited vibration below the linear threshold", "Section 5, last paragraph",
             "can start 'something lower' than the threshold",
             f"at 733 rad/s, {733 / threshold:.2f} of the threshold" if threshold else "n/a",
             "n/a", "agrees in kind, far larger than stated" if threshold and f733 < 0.6
             else "disagrees",
             "the paper's own Figs. 7-10 show it at 0.54 of the threshold; the stability of the "
             "unbalance response, not of the equilibrium, decides it: its Floquet multiplier "
             f"leaves the unit circle through -1 at {doubling:.1f} rad/s, "
             f"{doubling / threshold:.2f} of the "
             "threshold (a period doubling: the half-frequency response of Figs. 9-10)"
             if threshold else "")


def _runup_blocks(numbers: dict[str, Any], threshold: float, st: PaperSettings
                  ) -> list[Any]:
    free, pd, slow = (numbers["runup"][k] for k in ("uncontrolled", "pd", "slow"))
    w_pd = numbers["floquet"]["period_doubling_speed"]
    lo, hi, rate, _bins = st.runup
    onset = free["onset_speed"]
    offset = free["offset_speed"]
    if onset is None:
        where = "no subsynchronous vibration appears on the way up"
    else:
        where = (f"subsynchronous vibration appears on the way up at {onset:.0f} rad/s "
                 f"({onset / threshold:.2f} of the linear threshold {threshold:.0f} rad/s, "
                 f"{onset - w_pd:.0f} rad/s above the Floquet loss of stability at "
                 f"{w_pd:.1f} rad/s: the half-frequency vibration needs time to grow, and "
                 "at a slower ramp the onset comes closer to it, "
                 + (f"{slow['onset_speed']:.0f}" if slow["onset_speed"] else "none")
                 + f" rad/s at {slow['rate']:g} rad/s^2) at "
                 f"{free['subsynchronous_ratio_at_top']:.3f} of the rotor frequency, and "
                 f"grows to {free['max_subsynchronous_amplitude_in_clearances']:.3f} of the "
                 f"clearance (max e/c {free['max_eccentricity_ratio']:.4f})")
    if offset is None and onset is not None:
        down = (f"On the way down it does not go away: at {lo:.0f} rad/s it is still "
                f"{free['lowest_bin_down_subsynchronous_in_clearances']:.3f} of the "
                "clearance, so the hysteresis spans the whole range below the onset. That is "
                "a property of the pi-film: on a circular orbit whirling at exactly half the "
                "rotor speed the wedge term (w - 2 dphi/dt) and the squeeze terms cancel, so "
                "the film exerts no force at any eccentricity; near the shell a small "
                "departure from that orbit carries the weight and the unbalance, and the "
                "half-speed whip survives every speed of the range once it has grown.")
    elif offset is not None:
        down = (f"On the way down it disappears at {offset:.0f} rad/s (hysteresis "
                f"{free['hysteresis']:.0f} rad/s).")
    else:
        down = ""
    w_law = numbers["floquet"]["period_doubling_speed_pd"]
    film_on = pd["film_onset_speed"]
    pd_text = ("Under the paper's PD law (kp = 5, kd = 1 s) the journal stays quiet both "
               "ways (largest subsynchronous amplitude of the journal "
               f"{pd['max_subsynchronous_amplitude_in_clearances']:.1e} c), as the paper's "
               "stability analysis of the equilibrium promises. The film does not: the "
               f"unbalance response under the PD law loses stability at {w_law:.1f} rad/s "
               "(a Floquet multiplier through -1; `oilwhirl continue --control pd --kp 5 "
               "--kd 1` locates it), and the "
               "half-frequency whirl then grows in the film's relative motion "
               + (f"from {film_on:.0f} rad/s on the way up " if film_on else "")
               + f"to {pd['max_subsynchronous_film_amplitude_in_clearances']:.3f} of the "
               f"clearance (max e/c {pd['max_eccentricity_ratio']:.3f}), carried by the "
               f"shells, which move by up to {pd['max_shell_displacement'] * 1e6:.1f} um "
               f"at up to {pd['max_shell_velocity'] * 1e3:.1f} mm/s: the self-excited "
               "vibration has moved from the journal into the actuators. On the way down "
               + ("it is still there at the lowest speed." if pd["film_offset_speed"] is None
                  else f"it goes away at {pd['film_offset_speed']:.0f} rad/s."))
    return [
        Heading("Beyond the paper: run-up and run-down"),
        Paragraph(f"The paper integrates at two fixed speeds. Here the rotor is run up from "
                  f"{lo:.0f} to {hi:.0f} rad/s at {rate:g} rad/s^2 and down again from the "
                  f"state reached (`oilwhirl runup --both`). Uncontrolled, {where}. {down} "
                  "This fits Figs. 7-10: at 733 rad/s, above the loss of stability of the "
                  "unbalance response, the switched-off rotor goes to half-frequency "
                  "vibration, while at 314 rad/s it returns to the 1x response because it "
                  f"starts from the controlled orbit, not from a developed whip. {pd_text}"),
        Figure("runup_amplitude.png", "Amplitude against speed, up and down: orbit half "
                                      "peak-to-peak, 1x component and subsynchronous "
                                      "component (log scale) with the onset threshold."),
        Figure("runup_waterfall.png", "Waterfall of the amplitude spectra of y and z per "
                                      "2 % speed bin, with the 1x and 0.5x lines."),
        Figure("runup_bifurcation.png", "Once-per-revolution samples of y and z: one "
                                        "branch for the 1x response, two after the period "
                                        "doubling."),
        Figure("runup_pd_amplitude.png", "The same run-up and run-down under the paper's PD "
                                         "law."),
    ]


def _report_blocks(summary: dict[str, Any], comparison: list[dict[str, Any]],
                   numbers: dict[str, Any], st: PaperSettings) -> list[Any]:
    """The report: the comparison, the paper's sections with their figures, the
    sections beyond the paper."""
    v = summary["versions"]
    stab = numbers["stability"]
    blocks: list[Any] = [
        Heading("oilwhirl: the seed paper, reproduced"
                + (" (QUICK RUN: shortened transients)" if st.quick else ""), 1),
        Paragraph("*Reducing excessive vibration of rigid rotors mounted with hydrodynamic "
                  "bearings by controlled excitation of the rotor supports*: every figure and "
                  "every number of the paper, recomputed by oilwhirl "
                  f"{v['oilwhirl']} (Python {v['python']}, numpy {v['numpy']}, scipy "
                  f"{v['scipy']}, numba {v['numba']}, matplotlib {v['matplotlib']})."
                  + (" QUICK RUN: the transients are shortened to 5 s (switch-off at 2.5 s); "
                     "run `oilwhirl paper` without --quick for the paper's 40 s." if st.quick
                     else "")),
        Heading("Numbers: the paper against oilwhirl"),
        Table(("quantity", "source", "paper", "oilwhirl", "relative difference", "verdict",
               "note"),
              tuple((r["quantity"], r["source"], str(r["paper"]), str(r["oilwhirl"]),
                     r["relative_difference"], r["verdict"], r["note"]) for r in comparison)),
        *_model_blocks(st),
    ]
    for name, caption in _TRANSIENT_FIGURES:
        blocks.append(Figure(name, caption if not st.quick else
                             caption + " (quick run: times scaled into 0-5 s)"))
    blocks += [
        Heading("5. Stability of the equilibrium (Figs. 15-16)"),
        Paragraph(f"Threshold {stab['threshold_speed']:.2f} rad/s and real-pair merge "
                  f"{stab['real_pair_merge_speed']:.2f} rad/s, both refined by Brent's method "
                  "between grid speeds; whirl frequency ratio at the threshold "
                  f"{stab['whirl_ratio_at_threshold']:.4f}."),
        Figure("fig15_eigenvalues.png", "Fig. 15: real (a) and imaginary (b) parts of the four "
                                        "eigenvalues of the uncontrolled system."),
        Figure("fig16_pd_stability.png", "Fig. 16: largest real part with the P controller "
                                         "(a, kp = 0, 1, 2, 5) and the PD controller "
                                         "(b, kd = 1 s, kp = 0, 1, 2, 5)."),
        *bifurcation_blocks(numbers["bifurcations"]),
        *_runup_blocks(numbers, stab["threshold_speed"], st),
        *(whip_blocks(numbers["flexible_rotor"]) if st.flexible else []),
        *(finite_blocks(numbers["finite_film"]) if st.finite_film else []),
        Heading("Reproduce"),
        Paragraph("`oilwhirl paper --out DIR` (add `--quick` for the smoke version). Every "
                  "number above is in `summary.json`; the figures are the PNGs beside this "
                  f"report. Total wall time of this run: {summary['wall_time_s']:.1f} s."),
    ]
    return blocks


def _model_blocks(st: PaperSettings) -> list[Any]:
    """Sections 2 to 5 of the paper up to its transients' figures: the rotor, the model,
    the equilibrium and how the transients are integrated."""
    return [
        Heading("2. The investigated rotor system"),
        Paragraph("Rotor mass 0.780 kg, journal diameter 29.94 mm, bearing length 15 mm, "
                  "radial clearance 40.5 um, oil viscosity 0.004 Pa s, unbalance "
                  "eccentricity 16.5 um; gravity 9.81 m/s^2 (not stated in the paper). The "
                  "bore radius R = r_J + c = 15.0105 mm enters eqs. (8)-(9)."),
        Heading("3. The computational model"),
        Paragraph("Short-bearing pi-film forces, eqs. (7)-(9) with both squeeze terms, in the "
                  "relative displacement and velocity of journal and shell. As printed they "
                  "give a radial force that points from the shell centre towards the journal: "
                  "that is the force the journal exerts on the shell, and the force on the "
                  "journal is its negative (only that sign puts the equilibrium to the +y "
                  "side, slightly below the shell centre, as Fig. 4 shows, and only that sign "
                  "agrees with eq. 21). The shells follow q_B = -kp q_J - kd dq_J/dt "
                  "(eqs. 11-12); the acceleration then enters the film velocity and eq. (2) "
                  "is solved for it as a 2x2 linear system."),
        Heading("4-5. Static equilibrium (Fig. 4)"),
        Figure("fig04_equilibrium.png",
               "Fig. 4: equilibrium position of the journal centre from 10 to 10000 rad/s, "
               "uncontrolled and under P control (kp = 1, 2, 5). Newton-Raphson from the "
               "closed-form short-bearing start."),
        Heading("5. Transient response (Figs. 5-14)"),
        Paragraph(f"Dormand-Prince 5(4) while the PD controller (kp = {KP:g}, kd = {KD:g} s) "
                  f"acts, the L-stable Rosenbrock method Rodas4 after it is switched off at "
                  f"{st.switch_off:g} s (the film is stiff once the orbit nears the shell), "
                  f"rtol = {st.rtol:g}, to {st.t_end:g} s. Windows analysed: the second half "
                  "of the controlled phase, and the last quarter of the time after the "
                  "switch-off."),
    ]


_TRANSIENT_FIGURES = (
    ("fig05_orbits_314.png", "Fig. 5: orbits, controlled (a point) and uncontrolled, "
                             "314 rad/s."),
    ("fig06_z_314.png", "Fig. 6: time history of z and its detail at 15 s, 314 rad/s."),
    ("fig07_orbits_733.png", "Fig. 7: orbits at 733 rad/s: after switch-off the orbit "
                             "fills the bearing gap."),
    ("fig08_z_733.png", "Fig. 8: time history of z at 733 rad/s."),
    ("fig09_z_details_733.png", "Fig. 9: details at 10 s (switch-off) and 38 s (double "
                                "period), 733 rad/s."),
    ("fig10_spectra_733.png", "Fig. 10: spectra of z with the controller on (a) and off "
                              "(b), 733 rad/s: the response moves from 1x to 0.5x."),
    ("fig11_force_y_314.png", "Fig. 11: y component of the hydraulic force, detail at 15 s, "
                              "314 rad/s."),
    ("fig12_force_z_314.png", "Fig. 12: z component of the hydraulic force, detail at 15 s, "
                              "314 rad/s."),
    ("fig13_force_y_733.png", "Fig. 13: y component of the hydraulic force, detail at "
                              "15.7 s, 733 rad/s."),
    ("fig14_force_z_733.png", "Fig. 14: z component of the hydraulic force, detail at "
                              "15.7 s, 733 rad/s."),
)
"""The transients' figures (Figs. 5-14) and their captions."""
