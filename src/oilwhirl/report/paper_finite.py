"""``oilwhirl paper --finite-film``: the paper's rotor in the finite-length film at its
real L/D, beyond the paper.

The paper's short-bearing theory is exact only as L/D -> 0; its bearing has L/D = 0.5
(15 mm long, 29.94 mm journal). The same rotor, uncontrolled, in four films of the
same bearing: the paper's short pi-film, the finite pi-film (the same cavitation
condition, the length solved properly), the finite film under the Reynolds condition
(Swift-Stieber: the film ruptures where the pressure gradient vanishes), and the same
with two 20-degree axial grooves at the horizontal split, the usual design. For each:
the linear threshold, the Hopf point's whirl ratio and type (its first Lyapunov
coefficient), and where the periodic unbalance response loses stability (Floquet, by
continuation from 300 rad/s to 1.3 times the Hopf speed).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from typing import Any

import numpy as np

from oilwhirl.analyses.continuation import continue_periodic
from oilwhirl.analyses.hopf import hopf_point
from oilwhirl.analyses.stability import stability_vs_speed
from oilwhirl.model.case import paper_case
from oilwhirl.report.document import Figure, Heading, Paragraph, Table
from oilwhirl.report.plot_bifurcations import BIFURCATION_NAMES, plot_film_models

__all__ = ["FILMS", "FINITE_FIGURES", "finite_blocks", "finite_numbers"]

FILMS: dict[str, dict[str, Any]] = {
    "short pi-film (the paper's)": {"model": "short"},
    "finite pi-film": {"model": "finite"},
    "finite, Reynolds condition": {"model": "finite", "cavitation": "reynolds"},
    "finite, Reynolds, 2 axial grooves": {"model": "finite", "cavitation": "reynolds",
                                          "grooves": 2},
}
"""The films compared, as changes to the paper's ``[bearing]``."""

FINITE_FIGURES = {
    "finite_film_stability.png": "beyond the paper: the paper's rotor in four film models "
                                 "of its bearing, linear stability and the unbalance "
                                 "response's Floquet multipliers against speed",
}

_SPEEDS = np.linspace(100.0, 3000.0, 291)
_RESPONSE_FROM = 300.0
_RESPONSE_BEYOND_HOPF = 1.3


def _case(changes: dict[str, Any]) -> Any:
    case = paper_case()
    return replace(case, bearing=replace(case.bearing, **changes))


def finite_numbers(fig: Callable[[str, Any], None], say: Callable[[str], None]
                   ) -> dict[str, Any]:
    """Each film's threshold, Hopf point and loss of stability of the unbalance
    response (rad/s), and the section's figure."""
    rows, stability, branches, hopfs = [], [], [], []
    for label, changes in FILMS.items():
        case = _case(changes)
        hp = hopf_point(case)
        sa = stability_vs_speed(case, _SPEEDS)
        top = min(_RESPONSE_BEYOND_HOPF * hp.hopf_speed, float(_SPEEDS[-1]))
        branch = continue_periodic(case, _RESPONSE_FROM, top)
        loss = next((b for b in branch.bifurcations if not b.gains_stability), None)
        rows.append({
            "film": label, "model": "short", "cavitation": "gumbel", "grooves": 0,
            **changes,
            "threshold_speed": sa.threshold_speed, "hopf_speed": hp.hopf_speed,
            "whirl_ratio": hp.whirl_ratio, "hopf_type": hp.hopf_type,
            "first_lyapunov_coefficient": hp.first_lyapunov_coefficient,
            "response_loses_stability_at": None if loss is None else loss.speed,
            "response_bifurcation": None if loss is None else loss.kind,
            "response_followed_to": float(branch.speeds.max()),
            "response_status": branch.status})
        stability.append(sa)
        branches.append(branch)
        hopfs.append(hp.hopf_speed)
        say(f"finite film: {label}: Hopf {hp.hopf_speed:.1f} rad/s ({hp.hopf_type}); the "
            "unbalance response " + (f"loses stability at {loss.speed:.1f} rad/s"
                                     if loss is not None else
                                     f"stays stable to {branch.speeds.max():.0f} rad/s"))
    fig("finite_film_stability.png",
        plot_film_models(list(FILMS), stability, branches, hopfs))
    return {"slenderness": paper_case().bearing.slenderness, "films": rows}


def _relative(value: float | None, reference: float | None) -> str:
    if value is None or reference is None:
        return "—"
    return f"{100.0 * (value / reference - 1.0):+.0f} %"


_PAPER_SPEED = 733.0
"""The speed of the paper's transients, where its controller is switched off."""


def _story(f: dict[str, Any]) -> str:
    """One film's outcome in a sentence, from its numbers."""
    loss, hopf = f["response_loses_stability_at"], f["hopf_speed"]
    head = (f"{f['film'][0].upper()}{f['film'][1:]}: the equilibrium loses stability at "
            f"{hopf:.0f} rad/s ({f['hopf_type']}), ")
    if loss is None:
        return head + (f"and the unbalance response stays stable past it, to "
                       f"{f['response_followed_to']:.0f} rad/s, so at the paper's "
                       f"{_PAPER_SPEED:g} rad/s no self-excited vibration starts from it.")
    at_paper = "already unstable" if loss < _PAPER_SPEED else "still stable"
    kind = BIFURCATION_NAMES.get(f["response_bifurcation"], f["response_bifurcation"])
    return head + (f"the unbalance response at {loss:.0f} rad/s ({kind}, "
                   f"{loss / hopf:.2f} of the Hopf speed), {at_paper} at the paper's "
                   f"{_PAPER_SPEED:g} rad/s.")


def finite_blocks(n: dict[str, Any]) -> list[Any]:
    """The report's section from :func:`finite_numbers`'s numbers."""
    films = n["films"]
    short = films[0]
    header = ("film", "Hopf point [rad/s]", "vs the short film", "whirl ratio",
              "Hopf type (l1)", "the unbalance response loses stability at")
    rows = []
    for f in films:
        loss = f["response_loses_stability_at"]
        rows.append((
            f["film"], f"{f['hopf_speed']:.1f}", _relative(f["hopf_speed"],
                                                        short["hopf_speed"]),
            f"{f['whirl_ratio']:.3f}",
            f"{f['hopf_type']} ({f['first_lyapunov_coefficient']:+.3g})",
            (f"{loss:.1f} rad/s ({BIFURCATION_NAMES.get(f['response_bifurcation'], '?')}; "
             f"{_relative(loss, short['response_loses_stability_at'])})" if loss is not None
             else f"nowhere up to {f['response_followed_to']:.0f} rad/s")))
    text = (
        f"The paper's bearing has L/D = {n['slenderness']:.2f}, where the short-bearing "
        "theory is an approximation. The same rotor, uncontrolled, in four films of the "
        "same bearing (`[bearing] model`, `cavitation`, `grooves`): the paper's short "
        "π-film; the finite π-film, the same cavitation condition with the length solved "
        "properly; the finite film under the Reynolds condition, where the film ruptures "
        "as real films do; and the same with two 20° axial grooves at the horizontal "
        "split. The linear threshold is each equilibrium's Hopf point (its whirl ratio "
        "and the sign of its first Lyapunov coefficient l1: positive is subcritical, an "
        "unstable whirl cycle below it); the unbalance response is followed from "
        f"{_RESPONSE_FROM:g} rad/s to {_RESPONSE_BEYOND_HOPF:g} times the Hopf speed and "
        "its first loss of stability located (Floquet). "
        + " ".join(_story(f) for f in films)
        + " README states how each film is checked (the direct solver of `oilwhirl "
        "bearing`, Raimondi and Boyd's and Lund and Thomsen's tables).")
    return [
        Heading("Beyond the paper: the finite-length film at the paper's L/D"),
        Paragraph(text),
        Table(header, tuple(rows)),
        Figure("finite_film_stability.png", "The paper's rotor in four films of its "
               "bearing: (a) the largest real part of the equilibrium's eigenvalues "
               "against speed, each Hopf point marked; (b) the largest Floquet multiplier "
               "of the periodic unbalance response, its first loss of stability marked."),
    ]
