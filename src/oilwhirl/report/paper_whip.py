"""``oilwhirl paper --flexible``: oil whip on a flexible rotor, beyond the paper.

The paper's rigid rotor can whirl but not whip: whip is the whirl locking onto a bending
mode of the shaft once half the speed has passed that mode's frequency (Muszynska,
*Rotordynamics*, CRC 2005, Section 4.4). The beam example of ``oilwhirl init --rotor
beam`` (a 0.5 m, 25 mm steel shaft, a 2 kg disc at mid-span, the paper's bearings at its
ends) is run up through its threshold, and the report compares what the run-up shows
with the two references that do not come from it: the equilibrium's Hopf point, and the
shaft's first bending frequency with its bearings pinned (``modes`` of the same shaft on
rigid supports).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from typing import Any

import numpy as np

from oilwhirl.analyses.hopf import hopf_point
from oilwhirl.analyses.modes import modes
from oilwhirl.analyses.runup import run_up
from oilwhirl.errors import SimulationError
from oilwhirl.model.case import Bearing, Case, beam_case
from oilwhirl.report.document import Figure, Heading, Paragraph
from oilwhirl.report.plot_runup import plot_oil_whip, plot_waterfall, station_amplitudes
from oilwhirl.report.plotting import plot_station_orbits
from oilwhirl.results.runup import RunUp

__all__ = ["RUN_UP", "WHIP_FIGURES", "pinned_bending_frequency", "whip_blocks", "whip_numbers"]

RUN_UP = (900.0, 1900.0, 300.0, 20)
"""(speed_min, speed_max, rate, bins): through the Hopf point (984 rad/s) to well past
twice the bending frequency (1450 rad/s), as README's example."""

WHIP_FIGURES = {
    "whip_frequency.png": "beyond the paper: oil whip on a flexible rotor, whirl frequency "
                          "and amplitudes against speed",
    "whip_waterfall.png": "beyond the paper: oil whip on a flexible rotor, waterfall",
    "whip_stations.png": "beyond the paper: oil whip on a flexible rotor, orbits in whip",
}

_PINNED = 1e12
"""N/m: a support this stiff is a pin for a shaft whose own stiffness is ~1e6 N/m."""

_LOCKED_ABOVE = 1.2
"""The whip's locked frequency is read in the bins above this multiple of twice the
bending frequency (the lock-in is complete there)."""


def pinned_bending_frequency(case: Case) -> float:
    """The shaft's first bending frequency on its bearings' nodes pinned, at rest, rad/s:
    ``modes`` of the same shaft with each bearing a support of 1e12 N/m."""
    pins = tuple(Bearing(node=b.node, model="linear", kyy=_PINNED, kzz=_PINNED)
                 for b in case.bearings)
    return float(modes(replace(case, bearings=pins), 1e-6).natural_frequencies[0])


def whip_numbers(fig: Callable[[str, Any], None], say: Callable[[str], None]
                 ) -> dict[str, Any]:
    """Run the beam example up through whip, draw the section's figures, and return its
    numbers (rad/s, m)."""
    case = beam_case()
    hp = hopf_point(case)
    bending = pinned_bending_frequency(case)
    say(f"flexible rotor: Hopf point {hp.hopf_speed:.1f} rad/s, pinned bending frequency "
        f"{bending:.1f} rad/s; running up {RUN_UP[0]:g}-{RUN_UP[1]:g} rad/s")
    w_min, w_max, rate, bins = RUN_UP
    ru = run_up(case, w_min, w_max, rate, bins=bins)
    if not ru.complete:
        if ru.status == "interrupted":
            raise KeyboardInterrupt
        raise SimulationError(f"the flexible rotor's run-up stopped early: {ru.message}")
    fig("whip_frequency.png", plot_oil_whip(ru, hp.hopf_speed, bending))
    fig("whip_waterfall.png", plot_waterfall(ru))
    ramp = ru.up
    assert ramp is not None
    sim = ramp.simulation
    last = (float(sim.t[-1] - 40 * 2 * np.pi / w_max), float(sim.t[-1]))
    fig("whip_stations.png", plot_station_orbits(sim, last))
    numbers = _ramp_numbers(ru, bending)
    numbers.update({"case": case.name, "hopf_speed": hp.hopf_speed,
                    "hopf_whirl_ratio": hp.whirl_ratio, "hopf_type": hp.hopf_type,
                    "bending_frequency_pinned": bending})
    say(f"flexible rotor: whirl from {numbers['onset_speed']:.0f} rad/s, locked at "
        f"{numbers['locked_frequency']:.0f} rad/s")
    return numbers


def _ramp_numbers(ru: RunUp, bending: float) -> dict[str, Any]:
    ramp = ru.up
    assert ramp is not None
    whirl = ramp.subsynchronous_ratio * ramp.speeds
    locked = ramp.speeds > _LOCKED_ABOVE * 2 * bending
    onset = ramp.crossing_speed
    after = np.flatnonzero(ramp.speeds > onset) if onset is not None else np.arange(0)
    first = int(after[0]) if after.size else None  # the first bin past the onset
    amplitudes = {name: float(a[-1]) for name, a in station_amplitudes(ramp).items()}
    return {
        "run_up": {"speed_min": ru.speed_min, "speed_max": ru.speed_max, "rate": ru.rate,
                   "bins": int(ramp.speeds.size)},
        "onset_speed": onset,
        "onset_ratio": None if first is None else float(ramp.subsynchronous_ratio[first]),
        "locked_frequency": float(np.mean(whirl[locked])) if locked.any() else None,
        "locked_frequency_range": ([float(whirl[locked].min()), float(whirl[locked].max())]
                                   if locked.any() else None),
        "ratio_at_top_speed": float(ramp.subsynchronous_ratio[-1]),
        "amplitudes_at_top_speed": amplitudes,
        "max_eccentricity_ratio_at_top_speed": float(ramp.max_eccentricity_ratio[-1]),
    }


def whip_blocks(n: dict[str, Any]) -> list[Any]:
    """The report's section from :func:`whip_numbers`'s numbers."""
    bending, locked = n["bending_frequency_pinned"], n["locked_frequency"]
    amps = n["amplitudes_at_top_speed"]
    disc = next((a for name, a in amps.items() if name.startswith("disc")), float("nan"))
    journal = max((a for name, a in amps.items() if name.startswith("bearing")),
                  default=float("nan"))
    ru = n["run_up"]
    onset = n["onset_speed"]
    lock_text = (f"From about twice that frequency on the whirl no longer follows the "
                 f"speed: above {_LOCKED_ABOVE * 2 * bending:.0f} rad/s it stays at "
                 f"{n['locked_frequency_range'][0]:.1f}-{n['locked_frequency_range'][1]:.1f} "
                 f"rad/s (mean {locked:.1f}, {100 * (locked / bending - 1):+.1f} % from the "
                 f"bending frequency) while the ratio falls to {n['ratio_at_top_speed']:.3f}x "
                 f"at {ru['speed_max']:g} rad/s: oil whip, the whirl locked onto the first "
                 "bending mode, as Muszynska describes it (*Rotordynamics*, 2005, Section "
                 "4.4)." if locked is not None else
                 "The run-up does not reach twice the bending frequency: no lock-in to read.")
    text = (
        "The paper's rotor is rigid, so its self-excited vibration is oil whirl: the "
        "journal whirls at about half the speed. On a flexible shaft the same film drives "
        "oil whip. The beam example (`oilwhirl init --rotor beam`: a 0.5 m, 25 mm steel "
        "shaft in 10 Timoshenko elements, a 2 kg disc at mid-span, the paper's bearings at "
        f"its ends) loses the stability of its equilibrium at {n['hopf_speed']:.2f} rad/s "
        f"(whirl ratio {n['hopf_whirl_ratio']:.4f}, {n['hopf_type']} Hopf point), and its "
        f"first bending frequency with the bearings pinned is {bending:.1f} rad/s. A run-up "
        f"from {ru['speed_min']:g} to {ru['speed_max']:g} rad/s at {ru['rate']:g} rad/s² "
        f"({ru['bins']} bins) shows subsynchronous vibration from "
        + (f"{onset:.0f} rad/s (the ramp passes a slowly growing whirl: the onset lags the "
           f"Hopf point) at {n['onset_ratio']:.3f}x. " if onset is not None else
           "no speed of the run. ")
        + lock_text
        + f" At the top speed the disc orbits at {1e6 * disc:.0f} µm while the journals "
        f"run at {1e6 * journal:.1f} µm, near their clearance (e/c "
        f"{n['max_eccentricity_ratio_at_top_speed']:.3f}), still growing with the speed: "
        "the whip is the bending mode's, nearly pinned at the journals, and the model's "
        "shaft has no damping of its own, so nothing but the films limits it. Such an "
        "amplitude is the model's, not a machine's (a real shaft would rub its seals or "
        "yield first); what the model shows reliably is the frequency's lock-in. README "
        "compares the onset and the lock with an independent code on a Jeffcott rotor "
        "(`validation/transient_rotordynamic_whip.py`).")
    return [
        Heading("Beyond the paper: oil whip on a flexible rotor"),
        Paragraph(text),
        Figure("whip_frequency.png", "The run-up of the beam example: (a) the frequency of "
               "the subsynchronous vibration against speed, with half the speed, the Hopf "
               "point and the shaft's first bending frequency (pinned at the bearings); "
               "(b) each journal's and the disc's amplitude per speed bin."),
        Figure("whip_waterfall.png", "Waterfall of the journal's spectra on the same "
               "run-up: the half-speed whirl bends into a vertical line at the bending "
               "frequency."),
        Figure("whip_stations.png", "The journals' and the disc's orbits over the run-up's "
               "last 40 revolutions, in whip."),
    ]
