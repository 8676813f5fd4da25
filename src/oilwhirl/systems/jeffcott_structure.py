"""The Jeffcott rotor on the structure's equations, for films whose force is not affine
in the velocity (the Reynolds condition's).

:mod:`oilwhirl.systems.jeffcott` has the Jeffcott rotor's own kernel, one journal per
film and each journal's acceleration from one linear solve; a film whose force is not
affine in the squeeze velocity needs the Newton on the journals' accelerations that
the structure's ``reynolds`` family (:mod:`oilwhirl.systems.structure`) does. So a
Jeffcott rotor with such a film is that structure, given the Jeffcott rotor's matrices in
the coordinates ``x = (q_1, q_2, q_d)`` (the journals first, as the structure's
bearings act on them)::

    M = diag(m_j, m_j, m_j, m_j, m_d, m_d),   K = k S' S,   S = [-I/2, -I/2, I]

(``S x = q_d - (q_1 + q_2) / 2``, the shaft's deflection at the disc), no gyroscopic
and no damping matrix, the weight ``-g (m_j, m_j, m_d)`` along z and the unbalance on
the disc. Given the affine films this is the Jeffcott kernel to rounding
(``tests/test_beam.py``); its stations and their names are that kernel's. It also takes
two bearings of different film families (a closed form beside a table), which the
Jeffcott kernel, compiled per family, does not.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from oilwhirl.model.case import Bearing, Case
from oilwhirl.systems.beam import BeamRotor
from oilwhirl.systems.beam_matrices import DOF_PER_NODE, BeamModel, Y, Z
from oilwhirl.systems.jeffcott import STATIONS, JeffcottRotor

if TYPE_CHECKING:
    from oilwhirl.results.statics import Equilibrium

__all__ = ["JeffcottStructure", "jeffcott_model"]

_COORDINATE = {"disc": 4, "bearing 1": 0, "bearing 2": 2}
"""Each station's y among the coordinates (z follows)."""

_SPANS = np.array([0.5, 0.0, 1.0])
"""The stations' axial places in spans (a Jeffcott rotor has no lengths; no rotation is
a coordinate, so nothing depends on them)."""


@functools.lru_cache(maxsize=16)
def jeffcott_model(case: Case) -> BeamModel:
    """The Jeffcott rotor's matrices in the coordinates of the module docstring."""
    r = case.rotor
    md, mj = r.mass, r.journal_mass
    shaft = np.array([[-0.5, 0.0, -0.5, 0.0, 1.0, 0.0], [0.0, -0.5, 0.0, -0.5, 0.0, 1.0]])
    basis = np.zeros((DOF_PER_NODE * len(STATIONS), 6))
    for node, (name, _index) in enumerate(STATIONS):
        basis[DOF_PER_NODE * node + Y, _COORDINATE[name]] = 1.0
        basis[DOF_PER_NODE * node + Z, _COORDINATE[name] + 1] = 1.0
    return BeamModel(mass=np.diag([mj, mj, mj, mj, md, md]),
                     stiffness=r.shaft_stiffness * shaft.T @ shaft,
                     gyroscopic=np.zeros((6, 6)), basis=basis, nodes=len(STATIONS),
                     node_positions=_SPANS, journals=(0, 2),
                     unit_weight=np.array([0.0, -mj, 0.0, -mj, 0.0, -md]))


@dataclass(frozen=True)
class JeffcottStructure(BeamRotor):
    """A Jeffcott rotor (:mod:`oilwhirl.systems.jeffcott`'s model, stations and names) on
    the structure's equations: what :func:`~oilwhirl.systems.rigid.system_for` gives for
    a Jeffcott rotor in a film under the Reynolds condition, or in two bearings of
    different film families."""

    name: ClassVar[str] = "jeffcott"
    explicit_method: ClassVar[str] = "dp5"  # the Jeffcott kernel's: no bending modes
    orbit_station: ClassVar[str] = "disc"

    @functools.cached_property
    def model(self) -> BeamModel:
        return jeffcott_model(self.case)

    @property
    def bearings(self) -> tuple[Bearing, ...]:
        """The left and the right journal's: the two ``[[bearing]]`` tables, or the one
        ``[bearing]`` table twice."""
        return self.case.bearings or (self.case.bearing, self.case.bearing)

    @property
    def axial_positions(self) -> None:
        """None: a Jeffcott rotor has no lengths."""
        return None

    def station_names(self) -> tuple[str, ...]:
        return tuple(name for name, _index in STATIONS)

    def unbalances(self) -> list[tuple[int, float, float]]:
        """The unbalance, on the disc (station 0)."""
        r = self.case.rotor
        return [(0, r.mass * r.unbalance_eccentricity, 0.0)]

    def _bearing_station(self, i: int) -> int:
        return 1 + i

    @property
    def _shown_node(self) -> int:
        return 0

    def static_state(self, equilibrium: Equilibrium) -> np.ndarray:
        """The Jeffcott kernel's static positions (disc, journals), journals first."""
        q = JeffcottRotor(case=self.case, control=self.control).static_state(equilibrium)
        return np.r_[q[2:6], q[:2]]
