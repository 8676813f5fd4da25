"""The finite-length film's description: cavitation condition, grid and axial grooves.

Names and checks only (no numpy, no numba), so that the command line refuses a bad grid
or groove layout at once; :mod:`oilwhirl.films.reynolds` solves the film they describe.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from oilwhirl.errors import InputError

__all__ = [
    "CONDITIONS",
    "FORCE_EVALUATIONS",
    "GROOVES_NEED_REYNOLDS",
    "LOAD_ANGLE",
    "MIN_AXIAL_CELLS",
    "MIN_CIRCUMFERENTIAL_CELLS",
    "STATIC_CONDITIONS",
    "TABLE_GRID",
    "FilmGrid",
    "FiniteFilm",
    "Groove",
    "even_grooves",
]

CONDITIONS = ("reynolds", "gumbel")
"""Cavitation conditions of the film in the rotor's dynamics: Swift–Stieber (Reynolds) or
the pi-film (Guembel)."""
FORCE_EVALUATIONS = ("table", "direct")
"""How the rotor's dynamics evaluate the Reynolds condition's film: interpolated in its
table (:mod:`oilwhirl.films.tabulated_reynolds`) or solved each time
(:mod:`oilwhirl.films.direct`)."""
STATIC_CONDITIONS = (*CONDITIONS, "jfo")
"""And for one bearing's statics also the mass-conserving film (Jakobsson–Floberg–Olsson,
:mod:`oilwhirl.films.jfo`), whose cavities carry a memory of their oil that a force
function of the journal's position and velocity cannot have."""

MIN_CIRCUMFERENTIAL_CELLS = 24
"""Fewer cells over 360 degrees leave the pressure peak resolved by two or three nodes."""
MIN_AXIAL_CELLS = 4
"""Fewer cells over the length cannot show the axial pressure profile."""
MAX_GROOVES = 8
GROOVES_NEED_REYNOLDS = ("the pi-film (gumbel) condition is defined for a plain bearing; "
                         "grooves need the Reynolds or the mass-conserving condition "
                         "(--condition reynolds or jfo)")
LOAD_ANGLE = -0.5 * math.pi
"""The direction of the static load on the journal (-z, the rotor's weight), rad."""


@dataclass(frozen=True)
class FilmGrid:
    """The finite-volume grid: cells over the full circle and over the bearing's length
    (``n_axial`` even: half of them are solved, by symmetry about the mid-plane)."""

    n_circumferential: int = 120
    n_axial: int = 20

    def __post_init__(self) -> None:
        for name, value, least in (("n_circumferential", self.n_circumferential,
                                    MIN_CIRCUMFERENTIAL_CELLS),
                                   ("n_axial", self.n_axial, MIN_AXIAL_CELLS)):
            if isinstance(value, bool) or not isinstance(value, int):
                raise InputError(f"grid: {name} must be an integer, got {value!r}")
            if value < least:
                raise InputError(f"grid: {name} must be at least {least} cells to resolve "
                                 f"the pressure, got {value}")
        if self.n_axial % 2:
            raise InputError(f"grid: n_axial must be even (half the length is solved, by "
                             f"symmetry), got {self.n_axial}")
        if self.n_circumferential % 4:
            raise InputError("grid: n_circumferential must be a multiple of 4 (the "
                             "pi-film's half circle is half the grid), got "
                             f"{self.n_circumferential}")


@dataclass(frozen=True)
class Groove:
    """An axial groove over the bearing's whole length, fed at the bearing's feed
    pressure: centred at ``angle`` (rad, absolute, from the y axis in the sense of
    rotation), ``width`` wide (rad)."""

    angle: float
    width: float


def even_grooves(count: int, angle: float, width: float) -> tuple[Groove, ...]:
    """``count`` axial grooves ``width`` wide (rad), evenly spaced, the first centred at
    ``angle`` (rad from the y axis in the sense of rotation)."""
    step = 2.0 * math.pi / max(count, 1)
    return tuple(Groove(angle + k * step, width) for k in range(count))


TABLE_GRID = FilmGrid(120, 20)
"""The grid on which the rotor's dynamics tabulate the Reynolds condition's film
(:mod:`oilwhirl.films.reynolds_table`)."""


@dataclass(frozen=True)
class FiniteFilm:
    """How the finite film is solved: cavitation condition, grid and axial grooves.

    ``grooves`` axial grooves over the whole length, evenly spaced, the first at
    ``groove_angle`` from the load line in the sense of rotation (rad), each
    ``groove_width`` wide (rad), fed at ``feed_pressure`` (Pa, gauge). ``condition``
    None is the bearing's own cavitation condition (``Bearing.cavitation``).
    """

    condition: str | None = None
    grid: FilmGrid = field(default_factory=FilmGrid)
    grooves: int = 0
    groove_width: float = math.radians(20.0)
    groove_angle: float = 0.5 * math.pi
    feed_pressure: float = 0.0

    def __post_init__(self) -> None:
        if self.condition is not None and self.condition not in STATIC_CONDITIONS:
            raise InputError(f"condition must be one of {', '.join(STATIC_CONDITIONS)}, got "
                             f"{self.condition!r}")
        if isinstance(self.grooves, bool) or not isinstance(self.grooves, int) or not (
                0 <= self.grooves <= MAX_GROOVES):
            raise InputError(f"grooves must be a whole number from 0 to {MAX_GROOVES}, got "
                             f"{self.grooves!r}")
        if not self.feed_pressure >= 0.0:
            raise InputError(f"feed pressure must be zero or positive (gauge, Pa), got "
                             f"{self.feed_pressure:g} Pa")
        if self.grooves:
            self._check_grooves()

    def _check_grooves(self) -> None:
        cell = 2 * math.pi / self.grid.n_circumferential
        land = 2 * math.pi / self.grooves - self.groove_width
        if self.groove_width < cell:
            raise InputError(
                f"groove width {math.degrees(self.groove_width):.3g} deg is narrower than "
                f"one grid cell ({math.degrees(cell):.3g} deg); widen it or refine the "
                "grid (a bare number is rad: write '20 deg')")
        if land < 4 * cell:
            raise InputError(
                f"{self.grooves} grooves {math.degrees(self.groove_width):.3g} deg wide "
                "overlap or leave no land between them (each land needs at least "
                f"{math.degrees(4 * cell):.3g} deg, four grid cells; a bare number is rad: "
                "write '20 deg')")
        if self.condition == "gumbel":
            raise InputError(GROOVES_NEED_REYNOLDS)

    def groove_list(self) -> tuple[Groove, ...]:
        """The grooves at their absolute angles (from the y axis)."""
        return even_grooves(self.grooves, LOAD_ANGLE + self.groove_angle, self.groove_width)
