"""The figure set of a transient run, built once for ``oilwhirl simulate --plot`` and for
the paper's Figs. 5-14: orbits, time histories of z and of the film force with zoomed
details, and the spectra of the analysed windows. It computes the spectra
(:mod:`oilwhirl.analyses.windows`) and leaves the drawing to :mod:`oilwhirl.report.plotting`."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from matplotlib.figure import Figure

from oilwhirl.analyses.transient import Simulation
from oilwhirl.analyses.windows import spectrum
from oilwhirl.report.plotting import (
    plot_orbits,
    plot_spectra,
    plot_station_orbits,
    plot_time_history,
    window_label,
)

__all__ = ["simulation_figures"]


def simulation_figures(sim: Simulation, windows: Sequence[tuple[float, float]], *,
                       details: Mapping[str, Sequence[float]] | Sequence[float] | None = None,
                       subject: str | None = None) -> dict[str, Figure]:
    """``{"orbits", "z", "force_y", "force_z"[, "spectra"][, "stations"]}`` for ``sim``;
    ``"stations"`` (every journal's and disc's orbit in the last window) for a rotor with
    more than one.

    ``details`` are the times of the zoomed panels: one sequence for every history, or a
    mapping with ``"z"`` and ``"force"`` entries; by default each switch of the schedule
    and the end of the run. ``subject`` ends the spectra's title (default: the speed and
    the case's name). No spectra for output at every step (no uniform grid).
    """
    if details is None:
        details = [t for t, _law in sim.schedule[1:]] + [0.95 * sim.t_reached]
    per = details if isinstance(details, Mapping) else {"z": details, "force": details}
    figs = {
        "orbits": plot_orbits(sim, windows=windows),
        "z": plot_time_history(sim, quantity="z", details=per.get("z", ())),
        "force_y": plot_time_history(sim, quantity="force_y", details=per.get("force", ())),
        "force_z": plot_time_history(sim, quantity="force_z", details=per.get("force", ())),
    }
    if sim.station_position is not None and len(sim.stations) > 1 and windows:
        figs["stations"] = plot_station_orbits(sim, windows[-1])
    dt = sim.t[1:] - sim.t[:-1] if sim.t.size > 1 else sim.t
    if dt.size and float(dt.max() - dt.min()) <= 1e-6 * float(dt.mean()):
        figs["spectra"] = plot_spectra(
            [spectrum(sim, a, b) for a, b in windows],
            titles=[window_label(sim, a, b) for a, b in windows],
            subject=subject or f"ω = {sim.speed:g} rad/s: {sim.case.name}")
    return figs
