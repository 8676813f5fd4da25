"""A beam rotor's mass, stiffness and gyroscopic matrices, and their reduction.

Timoshenko beam elements of uniform circular (hollow) section: shear through Cowper's
coefficient, rotary inertia, gyroscopic moments (Nelson's element as written in Friswell
et al., Section 5.4). Each node has four degrees of freedom ``(y, z, psi_y, psi_z)``, the
displacements and the section's rotations in the planes x-y and x-z, signed as the slopes
``dy/dx`` and ``dz/dx``, so that both planes share one element matrix. With the rotor
spinning at ``Omega`` about +x (from y towards z, as the films assume) a disc of polar
inertia ``I_p`` obeys ``I_d psi_y'' + Omega I_p psi_z' = Q_y`` and
``I_d psi_z'' - Omega I_p psi_y' = Q_z``: the gyroscopic matrix ``G`` is skew with
``G[psi_y, psi_z] = +I_p``, and in a run-up the angular momentum's rate adds
``Omega' G x`` (:mod:`oilwhirl.systems.structure`). A free disc then nutates forward at
``Omega I_p / I_d``.

The reduction keeps the bearings' journal displacements physical (the films act on them
exactly) and replaces the rest of the shaft by its fixed-interface modes (Craig-Bampton):
with ``b`` the journals' y and z and ``i`` every other degree of freedom::

    x_full = T [x_b; eta],   T = [[I, 0], [-K_ii^-1 K_ib, Phi_i]]

``Phi_i`` the lowest ``retained_modes`` modes of ``(K_ii, M_ii)``. With every mode kept
the reduction is a change of basis and exact; ``retained_modes = 0`` skips it.

References
----------
.. [1] H. D. Nelson, "A finite rotating shaft element using Timoshenko beam theory",
   *J. Mech. Des.* 102 (1980) 793-803.
.. [2] M. I. Friswell, J. E. T. Penny, S. D. Garvey, A. W. Lees, *Dynamics of Rotating
   Machines*, CUP 2010, Sections 5.4 (beam elements) and 6.7 (model reduction).
.. [3] G. R. Cowper, "The shear coefficient in Timoshenko's beam theory", *J. Appl.
   Mech.* 33 (1966) 335-340.
.. [4] R. R. Craig, M. C. C. Bampton, "Coupling of substructures for dynamic analyses",
   *AIAA J.* 6 (1968) 1313-1319.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from oilwhirl.model.beam import Disc, ShaftSection

__all__ = ["BeamModel", "assemble", "element_matrices", "reduce"]

DOF_PER_NODE = 4
Y, Z, PSI_Y, PSI_Z = range(DOF_PER_NODE)


def _plane_matrices(length: float, area: float, inertia: float, density: float,
                    young: float, phi: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Translational mass, rotary mass and stiffness (4x4) of one plane of a Timoshenko
    element, degrees of freedom ``(w_1, psi_1, w_2, psi_2)`` (Friswell eqs. 5.101-5.104)."""
    L, f = length, phi
    mt = density * area * L / (840.0 * (1.0 + f) ** 2) * np.array([
        [312 + 588 * f + 280 * f**2, (44 + 77 * f + 35 * f**2) * L,
         108 + 252 * f + 140 * f**2, -(26 + 63 * f + 35 * f**2) * L],
        [(44 + 77 * f + 35 * f**2) * L, (8 + 14 * f + 7 * f**2) * L**2,
         (26 + 63 * f + 35 * f**2) * L, -(6 + 14 * f + 7 * f**2) * L**2],
        [108 + 252 * f + 140 * f**2, (26 + 63 * f + 35 * f**2) * L,
         312 + 588 * f + 280 * f**2, -(44 + 77 * f + 35 * f**2) * L],
        [-(26 + 63 * f + 35 * f**2) * L, -(6 + 14 * f + 7 * f**2) * L**2,
         -(44 + 77 * f + 35 * f**2) * L, (8 + 14 * f + 7 * f**2) * L**2]])
    mr = density * inertia / (30.0 * L * (1.0 + f) ** 2) * np.array([
        [36, (3 - 15 * f) * L, -36, (3 - 15 * f) * L],
        [(3 - 15 * f) * L, (4 + 5 * f + 10 * f**2) * L**2, -(3 - 15 * f) * L,
         (-1 - 5 * f + 5 * f**2) * L**2],
        [-36, -(3 - 15 * f) * L, 36, -(3 - 15 * f) * L],
        [(3 - 15 * f) * L, (-1 - 5 * f + 5 * f**2) * L**2, -(3 - 15 * f) * L,
         (4 + 5 * f + 10 * f**2) * L**2]])
    k = young * inertia / (L**3 * (1.0 + f)) * np.array([
        [12, 6 * L, -12, 6 * L],
        [6 * L, (4 + f) * L**2, -6 * L, (2 - f) * L**2],
        [-12, -6 * L, 12, -6 * L],
        [6 * L, (2 - f) * L**2, -6 * L, (4 + f) * L**2]])
    return mt, mr, k


def element_matrices(section: ShaftSection, length: float
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(M, K, G)`` (8x8) of one element of ``section`` of ``length`` (m), degrees of
    freedom ``(y, z, psi_y, psi_z)`` at its left node, then at its right node."""
    ro, ri = section.outer_diameter / 2.0, section.inner_diameter / 2.0
    area = np.pi * (ro**2 - ri**2)
    inertia = np.pi * (ro**4 - ri**4) / 4.0
    nu = section.poisson_ratio
    m2 = (ri / ro) ** 2
    kappa = 6.0 * (1.0 + nu) * (1.0 + m2) ** 2 / (
        (7.0 + 6.0 * nu) * (1.0 + m2) ** 2 + (20.0 + 12.0 * nu) * m2)  # Cowper
    phi = 12.0 * section.young_modulus * inertia / (
        kappa * section.shear_modulus * area * length**2)
    mt, mr, k = _plane_matrices(length, area, inertia, section.density,
                                section.young_modulus, phi)
    y_plane = [Y, PSI_Y, DOF_PER_NODE + Y, DOF_PER_NODE + PSI_Y]
    z_plane = [Z, PSI_Z, DOF_PER_NODE + Z, DOF_PER_NODE + PSI_Z]
    m, kk, g = (np.zeros((2 * DOF_PER_NODE, 2 * DOF_PER_NODE)) for _ in range(3))
    for plane in (y_plane, z_plane):
        m[np.ix_(plane, plane)] = mt + mr
        kk[np.ix_(plane, plane)] = k
    g[np.ix_(y_plane, z_plane)] = 2.0 * mr  # polar = 2 x diametral per unit length
    g[np.ix_(z_plane, y_plane)] = -2.0 * mr
    return m, kk, g


@dataclass(frozen=True)
class BeamModel:
    """The assembled (or reduced) matrices of a beam rotor.

    ``x_full = basis @ x``: the reduced coordinates ``x`` are the journals' displacements
    (y, z per bearing, in bearing order) and then the retained modes' amplitudes (m: each
    mode is scaled to a largest translation of 1)."""

    mass: np.ndarray
    stiffness: np.ndarray
    gyroscopic: np.ndarray
    basis: np.ndarray
    """``T`` (full degrees of freedom x reduced coordinates)."""
    nodes: int
    node_positions: np.ndarray
    """Axial position of each node from the left end, m."""
    journals: tuple[int, ...]
    """The reduced coordinate of each bearing's journal y (z follows)."""
    unit_weight: np.ndarray
    """The generalized force of the rotor's weight per m/s^2 of gravity along -z,
    ``-T' M_full e_z`` (exact for the consistent mass matrix), N s^2/m."""

    @property
    def size(self) -> int:
        return self.mass.shape[0]

    def node_rows(self, node: int) -> np.ndarray:
        """The rows of :attr:`basis` of a node's y and z."""
        return np.array([DOF_PER_NODE * node + Y, DOF_PER_NODE * node + Z])


def assemble(sections: tuple[ShaftSection, ...], discs: tuple[Disc, ...]
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``(M, K, G, node_positions)`` of the whole shaft with its discs (full degrees of
    freedom, 4 per node)."""
    lengths = [s.length / s.elements for s in sections for _ in range(s.elements)]
    owners = [s for s in sections for _ in range(s.elements)]
    nodes = len(lengths) + 1
    n = DOF_PER_NODE * nodes
    m, k, g = np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, n))
    for e, (section, length) in enumerate(zip(owners, lengths, strict=True)):
        me, ke, ge = element_matrices(section, length)
        dofs = slice(DOF_PER_NODE * e, DOF_PER_NODE * (e + 2))
        m[dofs, dofs] += me
        k[dofs, dofs] += ke
        g[dofs, dofs] += ge
    for disc in discs:
        at = DOF_PER_NODE * disc.node
        m[at + Y, at + Y] += disc.mass
        m[at + Z, at + Z] += disc.mass
        m[at + PSI_Y, at + PSI_Y] += disc.diametral_inertia
        m[at + PSI_Z, at + PSI_Z] += disc.diametral_inertia
        g[at + PSI_Y, at + PSI_Z] += disc.polar_inertia
        g[at + PSI_Z, at + PSI_Y] -= disc.polar_inertia
    return m, k, g, np.r_[0.0, np.cumsum(lengths)]


def reduce(m: np.ndarray, k: np.ndarray, g: np.ndarray, node_positions: np.ndarray,
           bearing_nodes: tuple[int, ...], retained_modes: int) -> BeamModel:
    """The Craig-Bampton reduction (module docstring) about the bearings' translations,
    keeping ``retained_modes`` fixed-interface modes (0: all degrees of freedom, no
    reduction; more than there are: all of them)."""
    n = m.shape[0]
    boundary = np.array([DOF_PER_NODE * b + d for b in bearing_nodes for d in (Y, Z)])
    interior = np.setdiff1d(np.arange(n), boundary)
    nb = boundary.size
    if retained_modes <= 0 or retained_modes >= interior.size:
        basis = np.zeros((n, n))
        basis[boundary, np.arange(nb)] = 1.0
        basis[interior, nb + np.arange(interior.size)] = 1.0
    else:
        kii = k[np.ix_(interior, interior)]
        constraint = -np.linalg.solve(kii, k[np.ix_(interior, boundary)])
        _w2, shapes = scipy.linalg.eigh(kii, m[np.ix_(interior, interior)],
                                        subset_by_index=(0, retained_modes - 1))
        translations = np.isin(interior % DOF_PER_NODE, (Y, Z))
        shapes = shapes / np.abs(shapes[translations]).max(axis=0)
        basis = np.zeros((n, nb + retained_modes))
        basis[boundary, np.arange(nb)] = 1.0
        basis[interior, :nb] = constraint
        basis[interior, nb:] = shapes
    mr, kr, gr = (basis.T @ a @ basis for a in (m, k, g))
    ez = np.zeros(n)
    ez[Z::DOF_PER_NODE] = 1.0
    return BeamModel(mass=0.5 * (mr + mr.T), stiffness=0.5 * (kr + kr.T),
                     gyroscopic=0.5 * (gr - gr.T), basis=basis,
                     nodes=n // DOF_PER_NODE, node_positions=node_positions,
                     journals=tuple(range(0, nb, 2)), unit_weight=-basis.T @ (m @ ez))
