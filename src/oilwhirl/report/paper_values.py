"""The numbers the seed paper states, where it states them, and the tolerance each
supports: one table that the report's verdicts (``oilwhirl paper``) and the tests read.

The paper prints speeds to 4 digits (1108, 1359 rad/s): they agree when within half a
unit of the last digit plus the spread of g (9.81 or 9.80665 moves them by 0.02 %), i.e.
0.5 % relative is generous and 0.5 rad/s is what the digits support. Frequency ratios
are read off spectra (Fig. 10) and agree within 0.005.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["PAPER_VALUES", "PaperValue"]


@dataclass(frozen=True)
class PaperValue:
    """A number of the paper: ``value`` with the absolute ``tolerance`` its digits or its
    reading support."""

    quantity: str
    source: str
    value: float
    tolerance: float
    unit: str = ""

    def agrees(self, ours: float | None) -> bool:
        """Whether ``ours`` agrees with the paper's value within the tolerance."""
        return ours is not None and abs(ours - self.value) <= self.tolerance


PAPER_VALUES: dict[str, PaperValue] = {
    "real_pair_merge_speed": PaperValue(
        "speed where the two real eigenvalues merge", "Section 5, Fig. 15b", 1108.0, 0.5,
        "rad/s"),
    "threshold_speed": PaperValue(
        "speed where the largest real part becomes positive", "Section 5, Fig. 15a",
        1359.0, 0.5, "rad/s"),
    "frequency_ratio_733_off": PaperValue(
        "dominant frequency / rotor frequency at 733 rad/s, controller off",
        "Section 5, Figs. 9-10 (double period)", 0.5, 5e-3),
    "frequency_ratio_314_off": PaperValue(
        "dominant frequency / rotor frequency at 314 rad/s, controller off",
        "Section 5, Figs. 5-6 (unchanged frequency)", 1.0, 5e-3),
    "whirl_ratio_at_threshold": PaperValue(
        "whirl frequency ratio at the threshold (half-frequency whirl)",
        "Section 5 (oil whirl); classical short-bearing result", 0.5, 0.01),
}
