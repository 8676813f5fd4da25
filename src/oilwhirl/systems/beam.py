"""A beam rotor (``[rotor] model = "beam"``) as a system that every analysis consumes.

The shaft's matrices (:mod:`oilwhirl.systems.beam_matrices`) go into the equations of a
linear structure in nonlinear bearings (:mod:`oilwhirl.systems.structure`); the bearings,
each at its node with its own film, geometry and oil, act on the journals' physical
displacements, the first coordinates of the reduced model.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np
from numba import njit

from oilwhirl.films.force import film_block, shell_force_jacobian_entries
from oilwhirl.model.beam import Disc, ShaftSection
from oilwhirl.model.case import Bearing, Case, Controller
from oilwhirl.systems.beam_matrices import DOF_PER_NODE, BeamModel, Y, Z, assemble, reduce
from oilwhirl.systems.kinematics import kinematic_gain, relative_motion, shell_motion
from oilwhirl.systems.protocol import System
from oilwhirl.systems.structure import (
    H_ALPHA,
    H_N,
    H_NB,
    H_OMEGA,
    H_PHASE0,
    bearing_entries,
    structure_parameters,
    structure_system,
    structure_variational_system,
)

if TYPE_CHECKING:
    from oilwhirl.results.statics import Equilibrium

__all__ = ["BeamRotor", "beam_model"]

LINEAR_SCALE = 1e-5
"""The size of a coordinate (m) of a rotor with no film, only linear supports."""


@functools.lru_cache(maxsize=16)
def beam_model(shafts: tuple[ShaftSection, ...], discs: tuple[Disc, ...],
               bearing_nodes: tuple[int, ...], retained_modes: int) -> BeamModel:
    """The reduced matrices of a beam rotor (cached: every analysis of a case asks)."""
    m, k, g, positions = assemble(shafts, discs)
    return reduce(m, k, g, positions, bearing_nodes, retained_modes)


def _station_names(case: Case) -> tuple[str, ...]:
    names = [f"node {k}" for k in range(case.nodes)]
    for i, disc in enumerate(case.discs):
        names[disc.node] = f"disc {i + 1} (node {disc.node})"
    for i, b in enumerate(case.bearings):
        names[b.node] = f"bearing {i + 1} (node {b.node})"  # type: ignore[index]
    return tuple(names)


@functools.lru_cache(maxsize=64)
def _parameter_template(kind: type[BeamRotor], case: Case, control: Controller) -> np.ndarray:
    """The parameter vector at rest (its matrices' inverse and products are the costly
    part, the same at every speed)."""
    rotor = kind(case=case, control=control)
    bm = rotor.model
    unbalances = []
    for node, me, angle in rotor.unbalances():
        if me == 0.0:
            continue
        rows = bm.node_rows(node)
        unbalances.append((me, angle, bm.basis[rows[0]].copy(), bm.basis[rows[1]].copy()))
    bearings = [((b.viscosity, b.bore_radius, b.length, b.radial_clearance, law.kp,
                  law.kd, float(j)), film_block(b))
                for _i, j, b, law in rotor.films]
    stiffness, damping = rotor.supports
    p = structure_parameters(bm.mass, damping, bm.gyroscopic, bm.stiffness + stiffness,
                             rotor.static_force, unbalances, bearings, rotor._scale,
                             0.0, 0.0, 0.0)
    p.flags.writeable = False
    return p


@dataclass(frozen=True)
class BeamRotor:
    """A beam rotor in its bearings under one shell law (:class:`ModalSystem`).

    Its stations are the shaft's nodes; its journals the first ``2 x bearings``
    coordinates."""

    case: Case
    control: Controller
    name: ClassVar[str] = "beam"
    explicit_method: ClassVar[str] = "dop853"  # its bending modes bind the step, not the film

    @functools.cached_property
    def model(self) -> BeamModel:
        """The shaft's reduced matrices."""
        c = self.case
        return beam_model(c.shafts, c.discs, tuple(int(b.node) for b in c.bearings),  # type: ignore[arg-type]
                          int(c.rotor.retained_modes))

    @property
    def size(self) -> int:
        return 2 * self.model.size

    @property
    def stations(self) -> tuple[tuple[str, int], ...]:
        """Every node, named by what sits on it; the index is the node's."""
        return tuple((name, k) for k, name in enumerate(self.station_names()))

    def station_names(self) -> tuple[str, ...]:
        """Each node's name: what sits on it."""
        return _station_names(self.case)

    def unbalances(self) -> list[tuple[int, float, float]]:
        """Each unbalance: its node, mass times eccentricity (kg m) and angle at t = 0."""
        return [(d.node, d.mass * d.unbalance_eccentricity, d.unbalance_phase)
                for d in self.case.discs]

    @property
    def axial_positions(self) -> np.ndarray | None:
        """Each node's distance from the shaft's left end, m."""
        return self.model.node_positions

    @property
    def journals(self) -> tuple[int, ...]:
        return self.model.journals

    @property
    def bearings(self) -> tuple[Bearing, ...]:
        """The bearings, in the order of :attr:`journals`."""
        return self.case.bearings

    @property
    def films(self) -> list[tuple[int, int, Bearing, Controller]]:
        """The bearings with an oil film: (index, journal's coordinate, bearing, law)."""
        return [(i, j, b, law) for i, (j, b, law) in
                enumerate(zip(self.journals, self.bearings, self.laws, strict=True))
                if b.is_film]

    @functools.cached_property
    def supports(self) -> tuple[np.ndarray, np.ndarray]:
        """The linear bearings' stiffness and damping in the coordinates (K, C)."""
        n = self.model.size
        k, c = np.zeros((n, n)), np.zeros((n, n))
        for j, b in zip(self.journals, self.bearings, strict=True):
            if not b.is_film:
                k[j:j + 2, j:j + 2] += b.stiffness_matrix
                c[j:j + 2, j:j + 2] += b.damping_matrix
        return k, c

    @property
    def _family(self) -> str:
        if any(b.is_film and b.forces == "direct" for b in self.bearings):
            return "direct"
        if any(b.is_film and b.cavitation == "reynolds" for b in self.bearings):
            return "reynolds"
        closed = all(b.model in ("short", "long", "linear") for b in self.bearings)
        return "closed" if closed else "mixed"

    def station_motion(self, positions: np.ndarray) -> np.ndarray:
        """Each node's (y, z) from the coordinates ``positions`` (..., n): shape
        (..., nodes, 2)."""
        rows = self.model.basis.reshape(self.model.nodes, DOF_PER_NODE, -1)[:, [Y, Z]]
        return np.einsum("ndk,...k->...nd", rows, positions)

    @property
    def static_force(self) -> np.ndarray:
        """The weight's generalized force (N): ``-g T' M_full e_z``, exact for the
        consistent mass matrix."""
        return self.case.gravity * self.model.unit_weight

    @functools.cached_property
    def _scale(self) -> np.ndarray:
        """Each coordinate's size: the clearance for journals and modes (scaled to a
        largest translation of 1 m), a clearance over the shaft's length times pi for a
        rotation kept as a coordinate."""
        c = min((b.radial_clearance for _i, _j, b, _law in self.films), default=LINEAR_SCALE)
        basis = self.model.basis
        translations = basis.reshape(self.model.nodes, DOF_PER_NODE, -1)[:, [Y, Z]]
        moves = np.abs(translations).max(axis=(0, 1))
        span = float(self.model.node_positions[-1])
        return np.where(moves > 1e-12, c / np.maximum(moves, 1e-12), c * math.pi / span)

    def parameters(self, speed: float, *, acceleration: float = 0.0,
                   phase: float = 0.0) -> np.ndarray:
        """The compiled functions' parameter vector
        (:func:`oilwhirl.systems.structure.structure_parameters`): the rotor's blocks,
        built once per case and law, with this speed, rate and phase."""
        p = _parameter_template(type(self), self.case, self.control).copy()  # type: ignore[arg-type]
        p[H_OMEGA], p[H_ALPHA], p[H_PHASE0] = speed, acceleration, phase
        return p

    def equations(self) -> System:
        """Right-hand side, Jacobian and gap, compiled for the integrators."""
        return dataclasses.replace(structure_system(self._family), size=self.size)

    def variational(self, *, with_jacobian: bool) -> System:
        """The state with Phi, dx/d omega0 and the integral of tr J."""
        system = structure_variational_system(with_jacobian=with_jacobian,
                                              family=self._family)
        return dataclasses.replace(system, size=(self.size + 1) ** 2,
                                   variational_of=self.size)

    @property
    def laws(self) -> tuple[Controller, ...]:
        """Each bearing's shell law: its own (``[[bearing]]`` ``law``, ``kp``, ``kd``), or
        the one this system runs under."""
        return tuple(b.control or self.control for b in self.bearings)

    def state_scale(self, speed: float) -> np.ndarray:
        """Each coordinate's size (each journal's divided by its shell law's kinematic
        gain), then times the speed for the velocities."""
        scale = self._scale.copy()
        for j, law in zip(self.journals, self.laws, strict=True):
            scale[j:j + 2] /= kinematic_gain(law, speed)
        return np.r_[scale, scale * speed]

    def error_control(self, speed: float, atol: float
                      ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Absolute tolerances of the state and, for each bearing under a law, of its
        film's ``d``."""
        atol_state = atol * self.state_scale(speed)
        n = self.model.size
        rows, limits = [], []
        for _i, j, b, law in self.films:
            if law.law == "none":
                continue
            for d in range(2):
                row = np.zeros(self.size)
                row[j + d], row[n + j + d] = 1.0 + law.kp, law.kd
                rows.append(row)
                limits.append(atol * b.radial_clearance)
        if not rows:
            return atol_state, np.zeros((0, self.size)), np.zeros(0)
        return atol_state, np.array(rows), np.array(limits)

    def _relative(self, states: np.ndarray, i: int) -> np.ndarray:
        """Bearing ``i``'s film's ``d`` along the rows of ``states``."""
        j, law, n = self.journals[i], self.laws[i], self.model.size
        return (1.0 + law.kp) * states[:, j:j + 2] + law.kd * states[:, n + j:n + j + 2]

    @property
    def _shown_node(self) -> int:
        """The node whose orbit stands for the rotor's: the first disc's, else the
        middle node."""
        return self.case.discs[0].node if self.case.discs else self.model.nodes // 2

    @property
    def orbit_station(self) -> str:
        """The name of the station :meth:`orbit_measures` shows."""
        return self.station_names()[self._shown_node]

    def orbit_measures(self, states: np.ndarray) -> dict[str, Any]:
        """The films' largest eccentricity ratio, the journals' largest displacement (m),
        ``amplitude`` (half the larger peak-to-peak at the first disc, m) and that disc's
        path ``orbit_position``."""
        n = self.model.size
        eps = max((float(np.hypot(*self._relative(states, i).T).max()) / b.radial_clearance
                   for i, _j, b, _law in self.films), default=0.0)
        q = self.station_motion(states[:, :n])[:, self._shown_node]
        return {"max_eccentricity_ratio": eps,
                "max_journal_displacement": float(max(np.hypot(*states[:, j:j + 2].T).max()
                                                      for j in self.journals)),
                "amplitude": float(0.5 * np.ptp(q, axis=0).max()),
                "orbit_position": q.copy()}

    def static_state(self, equilibrium: Equilibrium) -> np.ndarray:
        """The static coordinates, as the equilibrium solved them."""
        if equilibrium.static_positions is None:
            raise ValueError("a beam rotor's equilibrium carries its static_positions")
        return np.asarray(equilibrium.static_positions, dtype=float).copy()

    def transient_outputs(self, t: np.ndarray, y: np.ndarray, yp: np.ndarray,
                          params: np.ndarray, phase: np.ndarray) -> dict[str, Any]:
        """The first film bearing's journal, shell and film (:func:`structure_outputs`;
        a rotor on linear supports only: its first support's), the largest eccentricity
        ratio, every node's position and each bearing's histories."""
        n = self.model.size
        d, u, film, shell, shell_v, eps = structure_outputs(t, y, yp, params, phase)
        j = self.films[0][1] if self.films else self.journals[0]
        histories = self._bearing_histories(y, (d, u, film, shell, shell_v), eps)
        first = self.films[0][0] if self.films else 0
        return {"journal_position": y[:, j:j + 2], "journal_velocity": y[:, n + j:n + j + 2],
                "journal_acceleration": yp[:, n + j:n + j + 2],
                **{name: histories[f"bearing_{name}"][:, first]
                   for name in ("shell_position", "shell_velocity", "relative_position",
                                "film_force")},
                "eccentricity_ratio": eps.max(axis=1) if self.films else np.zeros(t.size),
                "station_position": self.station_motion(y[:, :n]), **histories}

    _HISTORIES = ("relative_position", "relative_velocity", "film_force", "shell_position",
                  "shell_velocity")

    def _bearing_histories(self, y: np.ndarray, films: tuple[np.ndarray, ...],
                           eps: np.ndarray) -> dict[str, Any]:
        """Every bearing's histories in the case's order: the films' from
        :func:`structure_outputs` (``films`` = its d, u, force, shell position and
        velocity, ``eps``, by film), a linear support's from its matrices (its shell
        still)."""
        n, names = self.model.size, self.station_names()
        samples, count = y.shape[0], len(self.bearings)
        out = {name: np.zeros((samples, count, 2)) for name in self._HISTORIES}
        ratio = np.full((samples, count), np.nan)
        by_bearing = {i: k for k, (i, _j, _b, _law) in enumerate(self.films)}
        for i, (j, b) in enumerate(zip(self.journals, self.bearings, strict=True)):
            if i in by_bearing:
                k = by_bearing[i]
                for name, values in zip(self._HISTORIES, films, strict=True):
                    out[name][:, i] = values[:, k]
                ratio[:, i] = eps[:, k]
            else:
                q, v = y[:, j:j + 2], y[:, n + j:n + j + 2]
                out["relative_position"][:, i], out["relative_velocity"][:, i] = q, v
                out["film_force"][:, i] = -(q @ b.stiffness_matrix.T + v @ b.damping_matrix.T)
        return {"bearings": tuple(names[self._bearing_station(i)] for i in range(count)),
                **{f"bearing_{name}": values for name, values in out.items()},
                "bearing_eccentricity_ratio": ratio}

    def _bearing_station(self, i: int) -> int:
        """The station that bearing ``i`` sits at."""
        return int(self.case.bearings[i].node)  # type: ignore[arg-type]


@njit(cache=True, error_model="numpy")
def structure_outputs(t, y, yp, params, phase):
    """Per sample and film bearing: relative position and velocity, the film's force on
    the journal ``-f(d, u)`` at the dense output's acceleration, shell position and
    velocity, eccentricity ratio; sample k under the parameter row ``params[phase[k]]``."""
    samples = t.size
    p0 = params[0]
    n, nb = int(p0[H_N]), int(p0[H_NB])
    d = np.empty((samples, nb, 2))
    u = np.empty((samples, nb, 2))
    force = np.empty((samples, nb, 2))
    shell = np.empty((samples, nb, 2))
    shell_v = np.empty((samples, nb, 2))
    eps = np.empty((samples, nb))
    for k in range(samples):
        p = params[phase[k]]
        w = p[H_OMEGA] + p[H_ALPHA] * t[k]
        for i in range(nb):
            k0, c, kp, kd, film_at, j = bearing_entries(p, i)
            qy, qz, vy, vz = y[k, j], y[k, j + 1], y[k, n + j], y[k, n + j + 1]
            ay, az = yp[k, n + j], yp[k, n + j + 1]
            dy, dz, uy, uz = relative_motion(kp, kd, qy, qz, vy, vz, ay, az)
            # any film, the Reynolds condition's too (not affine in u): at the actual u
            entries = shell_force_jacobian_entries(dy, dz, uy, uz, w, k0, c, p, film_at)
            d[k, i, 0], d[k, i, 1], u[k, i, 0], u[k, i, 1] = dy, dz, uy, uz
            eps[k, i] = math.sqrt(dy * dy + dz * dz) / c
            force[k, i, 0], force[k, i, 1] = -entries[0], -entries[1]
            shell[k, i, 0], shell[k, i, 1], shell_v[k, i, 0], shell_v[k, i, 1] = (
                shell_motion(kp, kd, qy, qz, vy, vz, ay, az))
    return d, u, force, shell, shell_v, eps

