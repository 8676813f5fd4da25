"""A rigid rotor that tilts: two bearings at axial positions, gyroscopic moments.

The paper's rotor is symmetric, so its bearings carry half of it each and it does not
tilt. Given two ``[[bearing]]`` tables at axial positions ``a_1``, ``a_2`` from its centre
of mass (signed), with its mass ``m``, polar and diametral inertias ``I_p``, ``I_d``,
the rigid body moves in ``r = (Y, Z, psi_y, psi_z)`` (the centre of mass and the
slopes, signed as :mod:`oilwhirl.systems.beam_matrices`'s), with::

    M_r = diag(m, m, I_d, I_d),   G_r[psi_y, psi_z] = I_p = -G_r[psi_z, psi_y]

Its coordinates are the journals' displacements ``x = (y_1, z_1, y_2, z_2)``, as a beam
rotor's (the films act on them exactly): ``y_i = Y + a_i psi_y`` inverts to
``r = A x``, and ``M = A' M_r A``, ``G = A' G_r A``, ``K = 0``. The weight and the
unbalance act at the centre of mass. A symmetric rotor whose bearings are alike has the
paper's rotor as its cylindrical whirl, exactly; the conical whirl comes in beside it.

References
----------
.. [1] M. I. Friswell et al., *Dynamics of Rotating Machines*, CUP 2010, Section 3.5
   (the rigid rotor on flexible supports, with gyroscopic moments).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from oilwhirl.model.case import Case
from oilwhirl.systems.beam import BeamRotor
from oilwhirl.systems.beam_matrices import DOF_PER_NODE, PSI_Y, PSI_Z, BeamModel, Y, Z

__all__ = ["TiltingRotor", "tilting_model"]


def _stations(case: Case) -> list[tuple[float, str]]:
    """(axial position from the centre of mass, name), from left to right."""
    named = [(float(b.position), f"bearing {i + 1}")  # type: ignore[arg-type]
             for i, b in enumerate(case.bearings)]
    return sorted([*named, (0.0, "centre of mass")])


@functools.lru_cache(maxsize=16)
def tilting_model(case: Case) -> BeamModel:
    """The rigid rotor's matrices in its journals' coordinates (module docstring)."""
    r = case.rotor
    a1, a2 = (float(b.position) for b in case.bearings)  # type: ignore[arg-type]
    span = a2 - a1
    # r = A x: psi = (x_2 - x_1) / span, centre = (a_2 x_1 - a_1 x_2) / span, per plane
    a = np.zeros((4, 4))
    for plane, (centre, slope) in enumerate(((0, 2), (1, 3))):
        a[centre, plane] = a2 / span
        a[centre, 2 + plane] = -a1 / span
        a[slope, plane] = -1.0 / span
        a[slope, 2 + plane] = 1.0 / span
    m_r = np.diag([r.mass, r.mass, r.diametral_inertia, r.diametral_inertia])
    g_r = np.zeros((4, 4))
    g_r[2, 3], g_r[3, 2] = r.polar_inertia, -r.polar_inertia
    stations = _stations(case)
    basis = np.zeros((DOF_PER_NODE * len(stations), 4))
    for s, (x, _name) in enumerate(stations):
        body = np.zeros((DOF_PER_NODE, 4))  # (y, z, psi_y, psi_z) at x from r
        body[Y, 0], body[Y, 2], body[Z, 1], body[Z, 3] = 1.0, x, 1.0, x
        body[PSI_Y, 2], body[PSI_Z, 3] = 1.0, 1.0
        basis[DOF_PER_NODE * s:DOF_PER_NODE * (s + 1)] = body @ a
    mass = a.T @ m_r @ a
    left = stations[0][0]
    return BeamModel(mass=0.5 * (mass + mass.T), stiffness=np.zeros((4, 4)),
                     gyroscopic=a.T @ g_r @ a, basis=basis, nodes=len(stations),
                     node_positions=np.array([x - left for x, _n in stations]),
                     journals=(0, 2), unit_weight=a.T @ np.array([0.0, -r.mass, 0.0, 0.0]))


@dataclass(frozen=True)
class TiltingRotor(BeamRotor):
    """A rigid rotor on two bearings at axial positions (:class:`ModalSystem`): the
    equations of :mod:`oilwhirl.systems.structure`, its stations its bearings and its
    centre of mass."""

    name: ClassVar[str] = "rigid"
    explicit_method: ClassVar[str] = "dp5"  # a rigid body: bound by the film's stiffness

    @functools.cached_property
    def model(self) -> BeamModel:
        """The rigid body's matrices in its journals' coordinates."""
        return tilting_model(self.case)

    def station_names(self) -> tuple[str, ...]:
        return tuple(name for _x, name in _stations(self.case))

    def unbalances(self) -> list[tuple[int, float, float]]:
        """The rotor's unbalance, at its centre of mass."""
        r = self.case.rotor
        return [(self._centre, r.mass * r.unbalance_eccentricity, 0.0)]

    def _bearing_station(self, i: int) -> int:
        return self.station_names().index(f"bearing {i + 1}")

    @property
    def _centre(self) -> int:
        return self.station_names().index("centre of mass")

    @property
    def _shown_node(self) -> int:
        return self._centre
