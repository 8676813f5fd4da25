"""The parts of a beam rotor: shaft sections and discs, frozen and validated, SI units.

A beam rotor (``[rotor] model = "beam"``) is a list of ``[[shaft]]`` sections from left to
right, each cut into ``elements`` equal Timoshenko beam elements, with nodes numbered from
0 at the left end; ``[[disc]]`` tables put rigid discs on nodes and ``[[bearing]]`` tables
put journal bearings on nodes (:class:`oilwhirl.model.case.Bearing`, key ``node``). The
matrices are assembled in :mod:`oilwhirl.systems.beam_matrices`.
"""

from __future__ import annotations

from dataclasses import dataclass

from oilwhirl.errors import InputError
from oilwhirl.model.fields import check_all, param

__all__ = ["Disc", "ShaftSection", "check_node"]


def check_node(owner: str, node: object) -> int:
    """``node`` as an int if it is a non-negative whole number, else InputError."""
    if isinstance(node, bool) or not (isinstance(node, int) or (
            isinstance(node, float) and node.is_integer())):
        raise InputError(f"{owner}.node must be a node number (0, 1, 2, ... from the left "
                         f"end of the shaft), got {node!r}")
    if node < 0:
        raise InputError(f"{owner}.node must be >= 0 (nodes are numbered from 0 at the "
                         f"left end of the shaft), got {node!r}")
    return int(node)


@dataclass(frozen=True, kw_only=True)
class ShaftSection:
    """A uniform, possibly hollow, section of shaft: ``elements`` equal Timoshenko
    elements of circular cross-section (shear by Cowper's coefficient, rotary inertia,
    gyroscopic moments)."""

    length: float = param(0.1, kind="length", doc="axial length of the section",
                          display=(1e3, "mm"))
    outer_diameter: float = param(0.02, kind="length", doc="outer diameter",
                                  display=(1e3, "mm"))
    inner_diameter: float = param(0.0, kind="length", doc="bore, 0 = solid",
                                  display=(1e3, "mm"), zero_ok=True)
    density: float = param(7850.0, kind="density", doc="density of the shaft's material",
                           display=(1.0, "kg/m^3"))
    young_modulus: float = param(211e9, kind="pressure", doc="Young's modulus E",
                                 display=(1e-9, "GPa"))
    shear_modulus: float = param(81.2e9, kind="pressure", doc="shear modulus G",
                                 display=(1e-9, "GPa"))
    elements: int = 1
    """How many equal beam elements the section is cut into."""

    def __post_init__(self) -> None:
        check_all(self, "shaft")
        if self.inner_diameter >= self.outer_diameter:
            raise InputError(f"shaft.inner_diameter ({self.inner_diameter:g} m) must be "
                             f"smaller than shaft.outer_diameter ({self.outer_diameter:g} m)")
        n = self.elements
        if isinstance(n, bool) or not isinstance(n, int) or n < 1:
            raise InputError(f"shaft.elements must be a whole number >= 1, got {n!r}")
        nu = self.young_modulus / (2.0 * self.shear_modulus) - 1.0
        if not -1.0 < nu < 0.5:
            raise InputError(
                f"shaft.young_modulus and shear_modulus give Poisson's ratio E/(2G) - 1 = "
                f"{nu:.3g}, outside (-1, 0.5): check their units (steel: E = '211 GPa', "
                "G = '81.2 GPa')")

    @property
    def poisson_ratio(self) -> float:
        """nu = E / (2 G) - 1."""
        return self.young_modulus / (2.0 * self.shear_modulus) - 1.0


@dataclass(frozen=True, kw_only=True)
class Disc:
    """A rigid disc on a node of the shaft, with its unbalance."""

    node: int = 0
    mass: float = param(1.0, kind="mass", doc="the disc's mass", display=(1.0, "kg"))
    polar_inertia: float = param(1e-3, kind="inertia", doc="I_p, about the shaft's axis",
                                 display=(1.0, "kg*m^2"), zero_ok=True)
    diametral_inertia: float = param(5e-4, kind="inertia", doc="I_d, about a diameter",
                                     display=(1.0, "kg*m^2"), zero_ok=True)
    unbalance_eccentricity: float = param(0.0, kind="length",
                                          doc="distance of its centre of mass from the axis",
                                          display=(1e6, "um"), zero_ok=True)
    unbalance_phase: float = param(0.0, kind="angle",
                                   doc="angle of its unbalance at t = 0, in the sense of "
                                       "rotation from +y", display=(180 / 3.141592653589793,
                                                                    "deg"), zero_ok=True)

    def __post_init__(self) -> None:
        object.__setattr__(self, "node", check_node("disc", self.node))
        check_all(self, "disc")
