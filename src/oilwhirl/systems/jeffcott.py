"""A Jeffcott rotor in two journal bearings: a disc on a flexible massless shaft.

The disc (mass ``m_d``, unbalance ``e``) sits at mid-span of a massless shaft of
stiffness ``k`` between two journals of mass ``m_j``, each in its own bearing under its
own shell law. With ``s = k (q_d - (q_1 + q_2) / 2)`` the shaft's force on the disc is
``-s`` and on each journal ``s / 2`` (a massless shaft is in equilibrium), so::

    m_d a_d = -s + f_U(t) - m_d g e_z
    m_j a_i = s / 2 - F_i(d_i, u_i) - m_j g e_z          (i = 1, 2)

with each journal's film force ``F_i`` and shell law as in the paper's eqs. (2), (7)-(13)
(:mod:`oilwhirl.systems.journal`). As ``k`` grows the rotor becomes the paper's rigid one
of mass ``m_d + 2 m_j``.

State (12): positions ``(q_d, q_1, q_2)`` (y, z each), then their velocities.

References
----------
.. [1] H. H. Jeffcott, "The lateral vibration of loaded shafts in the neighbourhood of a
   whirling speed", *Phil. Mag.* 37 (1919) 304-314.
.. [2] M. I. Friswell et al., *Dynamics of Rotating Machines*, CUP 2010, Sections 3.5
   and 5.5 (the Jeffcott rotor in fluid bearings).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np
from numba import njit

from oilwhirl.films import tabulated
from oilwhirl.films.dispatch import closed_force_coefficients, prefactor_of
from oilwhirl.films.force import (
    closed_jacobian_entries,
    film_block,
    tabulated_jacobian_entries,
)
from oilwhirl.kernels import UNCOUNTED
from oilwhirl.model.case import Bearing, Case, Controller
from oilwhirl.systems.journal import journal_acceleration, journal_jacobian_rows
from oilwhirl.systems.kinematics import (
    kinematic_gain,
    relative_motion,
    shell_motion,
    speed_and_phase,
    unbalance_speed_sensitivity,
    unbalance_with_rate,
)
from oilwhirl.systems.protocol import (
    GAP_SIGNATURE,
    JACOBIAN_SIGNATURE,
    RHS_SIGNATURE,
    System,
    compile_function,
)
from oilwhirl.systems.variational import augmented_size, variational_jacobian, variational_rhs

if TYPE_CHECKING:
    from oilwhirl.results.statics import Equilibrium

__all__ = ["JeffcottRotor", "jeffcott_kernel_takes", "jeffcott_outputs", "jeffcott_parameters",
           "jeffcott_system", "jeffcott_variational_system"]

# Parameter vector: the rotor's slots, then one block of _BEARING_SLOTS per bearing, then
# the bearings' film blocks (each bearing's slot B_FILM_AT holds its block's offset).
(P_DISC_MASS, P_JOURNAL_MASS, P_SHAFT_STIFFNESS, P_ECCENTRICITY, P_GRAVITY, P_OMEGA,
 P_ALPHA, P_PHASE0) = range(8)
P_BEARINGS = 8
(B_VISCOSITY, B_BORE_RADIUS, B_LENGTH, B_C, B_KP, B_KD, B_FILM_MODEL,
 B_FILM_AT) = range(8)
_BEARING_SLOTS = 8
N_BEARINGS = 2
_N = 12
N_VARIATIONAL = augmented_size(_N)
STATIONS = (("disc", 0), ("bearing 1", 2), ("bearing 2", 4))
"""The rotor's stations: name and the index of its y position in the state."""


def jeffcott_bearings(case: Case, control: Controller) -> list[tuple[Bearing, Controller]]:
    """The left and the right journal's bearing and shell law: the case's two
    ``[[bearing]]`` tables (each its own law, or ``control``), or its one ``[bearing]``
    table twice under ``control``."""
    if case.bearings:
        return [(b, b.control or control) for b in case.bearings]
    return [(case.bearing, control)] * N_BEARINGS


def jeffcott_kernel_takes(case: Case) -> bool:
    """Whether this module's kernel runs ``case``'s films: all of one family and affine
    in the velocity. Otherwise the Jeffcott rotor runs on the structure's equations
    (:mod:`oilwhirl.systems.jeffcott_structure`)."""
    bearings = case.bearings or (case.bearing,)
    return (all(b.cavitation != "reynolds" for b in bearings)
            and len({b.model == "finite" for b in bearings}) == 1)


def jeffcott_parameters(case: Case, speed: float, control: Controller, *,
                        acceleration: float = 0.0, phase: float = 0.0) -> np.ndarray:
    """Pack what the compiled right-hand side needs, SI units; the speed, its rate and
    the unbalance phase at t = 0 as for the rigid rotor
    (:func:`oilwhirl.systems.rigid.rotor_parameters`)."""
    r = case.rotor
    pairs = jeffcott_bearings(case, control)
    films = [film_block(b) for b, _law in pairs]
    header = P_BEARINGS + N_BEARINGS * _BEARING_SLOTS
    p = np.empty(header + sum(f.size for f in films))
    p[:P_BEARINGS] = (r.mass, r.journal_mass, r.shaft_stiffness, r.unbalance_eccentricity,
                      case.gravity, speed, acceleration, phase)
    at = header
    for i, ((b, law), film) in enumerate(zip(pairs, films, strict=True)):
        p[at:at + film.size] = film
        start = P_BEARINGS + i * _BEARING_SLOTS
        p[start:start + _BEARING_SLOTS] = (b.viscosity, b.bore_radius, b.length,
                                           b.radial_clearance, law.kp, law.kd, film[0], at)
        at += film.size
    return p


@njit(cache=True, error_model="numpy", inline="always")
def _bearing(p, i):
    """Bearing ``i``'s (k0, c, kp, kd, film offset)."""
    b = P_BEARINGS + i * _BEARING_SLOTS
    k0 = prefactor_of(p[b + B_FILM_MODEL], p[b + B_VISCOSITY], p[b + B_BORE_RADIUS],
                      p[b + B_LENGTH], p[b + B_C])
    return k0, p[b + B_C], p[b + B_KP], p[b + B_KD], int(p[b + B_FILM_AT])


@njit(cache=True, error_model="numpy", inline="always")
def jeffcott_gap(y, p):
    """The larger of the two films' eccentricity ratios |d_i| / c_i."""
    gap = 0.0
    for i in range(N_BEARINGS):
        b = P_BEARINGS + i * _BEARING_SLOTS
        kp1, kd = 1.0 + p[b + B_KP], p[b + B_KD]
        dy = kp1 * y[2 + 2 * i] + kd * y[8 + 2 * i]
        dz = kp1 * y[3 + 2 * i] + kd * y[9 + 2 * i]
        gap = max(gap, np.sqrt(dy * dy + dz * dz) / p[b + B_C])
    return gap


@njit(cache=True, error_model="numpy", inline="always")
def _shaft_force(y, p):
    """``s = k (q_d - (q_1 + q_2) / 2)``: minus the shaft's force on the disc."""
    k = p[P_SHAFT_STIFFNESS]
    return (k * (y[0] - 0.5 * (y[2] + y[4])), k * (y[1] - 0.5 * (y[3] + y[5])))


@njit(cache=True, error_model="numpy", inline="always")
def _journal(t, y, p, i, w, sy, sz, force_coefficients):
    """Journal ``i``'s :func:`~oilwhirl.systems.journal.journal_acceleration`."""
    k0, c, kp, kd, at = _bearing(p, i)
    mj = p[P_JOURNAL_MASS]
    return journal_acceleration(mj, 1.0, 0.5 * sy, 0.5 * sz - mj * p[P_GRAVITY], kp, kd,
                                y[2 + 2 * i], y[3 + 2 * i], y[8 + 2 * i], y[9 + 2 * i], w,
                                k0, c, p, at, force_coefficients)


@njit(cache=True, error_model="numpy", inline="always")
def jeffcott_rhs(t, y, p, out, force_coefficients):
    """dy/dt into ``out``; 1 (``out`` untouched) if a journal touches its shell."""
    if jeffcott_gap(y, p) >= 1.0:
        return 1
    w, alpha, ph = speed_and_phase(t, p[P_OMEGA], p[P_ALPHA], p[P_PHASE0])
    md = p[P_DISC_MASS]
    fuy, fuz, _dfy, _dfz = unbalance_with_rate(w, alpha, ph, md * p[P_ECCENTRICITY])
    sy, sz = _shaft_force(y, p)
    for j in range(6):
        out[j] = y[6 + j]
    out[6] = (fuy - sy) / md
    out[7] = (fuz - sz) / md - p[P_GRAVITY]
    for i in range(N_BEARINGS):
        ay, az, _i11, _i12, _i21, _i22, _a1y, _a1z = _journal(t, y, p, i, w, sy, sz,
                                                              force_coefficients)
        out[8 + 2 * i] = ay
        out[9 + 2 * i] = az
    return 0


@njit(cache=True, error_model="numpy", inline="always")
def jeffcott_jacobian(t, y, p, jac, dfdt, force_coefficients, jacobian_entries):
    """Analytic d(dy/dt)/dy into ``jac`` (12x12) and d(dy/dt)/dt into ``dfdt``."""
    if jeffcott_gap(y, p) >= 1.0:
        return 1
    w, alpha, ph = speed_and_phase(t, p[P_OMEGA], p[P_ALPHA], p[P_PHASE0])
    md, k = p[P_DISC_MASS], p[P_SHAFT_STIFFNESS]
    _fuy, _fuz, dfuy, dfuz = unbalance_with_rate(w, alpha, ph, md * p[P_ECCENTRICITY])
    sy, sz = _shaft_force(y, p)
    for r in range(_N):
        dfdt[r] = 0.0
        for j in range(_N):
            jac[r, j] = 0.0
    for j in range(6):
        jac[j, 6 + j] = 1.0
    for d in range(2):  # the disc: -s / m_d
        jac[6 + d, d] = -k / md
        jac[6 + d, 2 + d] = 0.5 * k / md
        jac[6 + d, 4 + d] = 0.5 * k / md
    dfdt[6] = dfuy / md
    dfdt[7] = dfuz / md
    for i in range(N_BEARINGS):
        ay, az, i11, i12, i21, i22, a1y, a1z = _journal(t, y, p, i, w, sy, sz,
                                                        force_coefficients)
        k0, c, kp, kd, at = _bearing(p, i)
        row, col_q, col_v = 8 + 2 * i, 2 + 2 * i, 8 + 2 * i
        dy, dz, uy, uz = relative_motion(kp, kd, y[col_q], y[col_q + 1], y[col_v],
                                         y[col_v + 1], ay, az)
        _fy, _fz, k00, k01, k10, k11, b00, b01, b10, b11 = jacobian_entries(
            dy, dz, uy, uz, w, k0, c, p, at)
        journal_jacobian_rows(jac, row, col_q, col_v, 1.0, 1.0 + kp, kd, i11, i12, i21, i22,
                              k00, k01, k10, k11, b00, b01, b10, b11)
        # the shaft: d(s/2)/dq_d = k/2, d(s/2)/dq_1 = d(s/2)/dq_2 = -k/4, through M^-1
        for col, g in ((0, 0.5 * k), (2, -0.25 * k), (4, -0.25 * k)):
            jac[row, col] += i11 * g
            jac[row, col + 1] += i12 * g
            jac[row + 1, col] += i21 * g
            jac[row + 1, col + 1] += i22 * g
        dfdt[row] = -alpha * (i11 * a1y + i12 * a1z)  # the film's A grows during a ramp
        dfdt[row + 1] = -alpha * (i21 * a1y + i22 * a1z)
    return 0


@njit(cache=True, error_model="numpy", inline="always")
def jeffcott_speed_sensitivity(t, y, p, out, force_coefficients):
    """d f / d omega0: the unbalance on the disc, and each film's ``-A1`` through its
    journal's ``M^-1`` (the mass matrices do not depend on the speed)."""
    w, alpha, ph = speed_and_phase(t, p[P_OMEGA], p[P_ALPHA], p[P_PHASE0])
    md = p[P_DISC_MASS]
    uy, uz = unbalance_speed_sensitivity(t, w, alpha, ph, md * p[P_ECCENTRICITY])
    sy, sz = _shaft_force(y, p)
    for j in range(6):
        out[j] = 0.0
    out[6] = uy / md
    out[7] = uz / md
    for i in range(N_BEARINGS):
        _ay, _az, i11, i12, i21, i22, a1y, a1z = _journal(t, y, p, i, w, sy, sz,
                                                          force_coefficients)
        out[8 + 2 * i] = -(i11 * a1y + i12 * a1z)
        out[9 + 2 * i] = -(i21 * a1y + i22 * a1z)


@njit(cache=True, error_model="numpy")
def _state_sizes(p, out):
    """The states' sizes (c, then c w) and 1/w, w = max(|omega0|, 1 rad/s): the scales
    of the difference steps in the variational Jacobian."""
    c, w = p[P_BEARINGS + B_C], max(abs(p[P_OMEGA]), 1.0)
    for j in range(6):
        out[j] = c
        out[6 + j] = c * w
    return 1.0 / w


# Each family's kernels as ordinary calls (for the variational equations and the
# Jacobians), as in oilwhirl.systems.rigid: the closed forms and the pi-film's table.
@njit(cache=True, error_model="numpy", **UNCOUNTED)
def _closed_rhs_at(t, y, p, out):
    return jeffcott_rhs(t, y, p, out, closed_force_coefficients)


@njit(cache=True, error_model="numpy", **UNCOUNTED)
def _tabulated_rhs_at(t, y, p, out):
    return jeffcott_rhs(t, y, p, out, tabulated.force_coefficients)


@njit(cache=True, error_model="numpy", **UNCOUNTED)
def _closed_jacobian_at(t, y, p, jac, dfdt):
    return jeffcott_jacobian(t, y, p, jac, dfdt, closed_force_coefficients,
                             closed_jacobian_entries)


@njit(cache=True, error_model="numpy", **UNCOUNTED)
def _tabulated_jacobian_at(t, y, p, jac, dfdt):
    return jeffcott_jacobian(t, y, p, jac, dfdt, tabulated.force_coefficients,
                             tabulated_jacobian_entries)


@njit(cache=True, error_model="numpy")
def _closed_sensitivity_at(t, y, p, out):
    jeffcott_speed_sensitivity(t, y, p, out, closed_force_coefficients)


@njit(cache=True, error_model="numpy")
def _tabulated_sensitivity_at(t, y, p, out):
    jeffcott_speed_sensitivity(t, y, p, out, tabulated.force_coefficients)


FAMILIES = ("closed", "tabulated")


_RHS_AT = (_closed_rhs_at, _tabulated_rhs_at)
_JACOBIAN_AT = (_closed_jacobian_at, _tabulated_jacobian_at)
"""Each family's right-hand side and Jacobian: the rotor's protocol functions and what
its variational equations call, compiled once (as :data:`oilwhirl.systems.rigid._RHS_AT`)."""


def _family_functions(family: int) -> tuple[Any, Any, Any]:
    """The protocol's other functions of one film family, as in
    :func:`oilwhirl.systems.rigid._family_functions` (``family`` a closure constant, so
    that each family compiles only its own film)."""

    def gap(y, p):
        return jeffcott_gap(y, p)

    def variational(t, y, p, out):
        if family == 0:
            return variational_rhs(_closed_rhs_at, _closed_jacobian_at,
                                   _closed_sensitivity_at, _N, t, y, p, out)
        return variational_rhs(_tabulated_rhs_at, _tabulated_jacobian_at,
                               _tabulated_sensitivity_at, _N, t, y, p, out)

    def variational_jac(t, y, p, jac, dfdt):
        if family == 0:
            return variational_jacobian(_closed_jacobian_at, _closed_sensitivity_at,
                                        _state_sizes, _N, t, y, p, jac, dfdt)
        return variational_jacobian(_tabulated_jacobian_at, _tabulated_sensitivity_at,
                                    _state_sizes, _N, t, y, p, jac, dfdt)

    return gap, variational, variational_jac


def _variational_gap(y, p):
    return jeffcott_gap(y[:_N], p)


@functools.cache
def jeffcott_system(family: str = "closed") -> System:
    """The Jeffcott rotor's equations of motion for a film ``family`` as a
    :class:`~oilwhirl.systems.protocol.System`, compiled on first use."""
    index = FAMILIES.index(family)
    gap, _v, _vj = _family_functions(index)
    rhs, jacobian = _RHS_AT[index], _JACOBIAN_AT[index]
    rhs.compile(RHS_SIGNATURE)  # the same kernels the variational equations call
    jacobian.compile(JACOBIAN_SIGNATURE)
    return System(name=f"jeffcott-{family}", size=_N, rhs=rhs, jacobian=jacobian,
                  gap=compile_function(GAP_SIGNATURE, gap), second_order=True)


@functools.cache
def jeffcott_variational_system(with_jacobian: bool = True,
                                family: str = "closed") -> System:
    """The Jeffcott rotor with its variational equations ((12 + 1)^2 states)."""
    _g, rhs, jacobian = _family_functions(FAMILIES.index(family))
    return System(name=f"jeffcott-{family}-variational", size=N_VARIATIONAL,
                  rhs=compile_function(RHS_SIGNATURE, rhs),
                  jacobian=(compile_function(JACOBIAN_SIGNATURE, jacobian, allocates=True)
                            if with_jacobian else None),
                  gap=compile_function(GAP_SIGNATURE, _variational_gap), second_order=False,
                  variational_of=_N)


@dataclass(frozen=True)
class JeffcottRotor:
    """A Jeffcott rotor (:mod:`oilwhirl.systems.jeffcott`) as a system
    (:class:`~oilwhirl.systems.protocol.RotorSystem`): in the case's two identical
    bearings under one shell law, or in its two ``[[bearing]]`` tables, each with its own
    film, geometry, oil and (optionally) law."""

    case: Case
    control: Controller
    size: ClassVar[int] = _N
    name: ClassVar[str] = "jeffcott"
    stations: ClassVar[tuple[tuple[str, int], ...]] = STATIONS
    journals: ClassVar[tuple[int, ...]] = (2, 4)

    @property
    def _family(self) -> str:
        return "closed" if self.case.bearing.model != "finite" else "tabulated"

    @property
    def _pairs(self) -> list[tuple[Bearing, Controller]]:
        return jeffcott_bearings(self.case, self.control)

    def parameters(self, speed: float, *, acceleration: float = 0.0,
                   phase: float = 0.0) -> np.ndarray:
        """The compiled functions' parameter vector (:func:`jeffcott_parameters`)."""
        return jeffcott_parameters(self.case, speed, self.control,
                                   acceleration=acceleration, phase=phase)

    def equations(self) -> System:
        """Right-hand side, Jacobian and gap, compiled for the integrators."""
        return jeffcott_system(self._family)

    def variational(self, *, with_jacobian: bool) -> System:
        """The state with Phi, dx/d omega0 and the integral of tr J."""
        return jeffcott_variational_system(with_jacobian=with_jacobian, family=self._family)

    def state_scale(self, speed: float) -> np.ndarray:
        """``c`` for every position and ``c omega`` for every velocity; each journal's
        divided by its shell law's kinematic gain, as the rigid rotor's."""
        pairs = self._pairs
        c = min(b.radial_clearance for b, _law in pairs)
        journals = [b.radial_clearance / kinematic_gain(law, speed) for b, law in pairs]
        position = np.array([c, c, journals[0], journals[0], journals[1], journals[1]])
        return np.r_[position, position * speed]

    def error_control(self, speed: float, atol: float
                      ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Absolute tolerances of the state and, for each journal under a law, of its
        film's ``d`` (as :func:`oilwhirl.systems.rigid.rotor_error_control`)."""
        atol_state = atol * self.state_scale(speed)
        rows, limits = [], []
        for i, (b, law) in enumerate(self._pairs):
            if law.law == "none":
                continue
            for d in range(2):
                row = np.zeros(_N)
                row[2 + 2 * i + d], row[8 + 2 * i + d] = 1.0 + law.kp, law.kd
                rows.append(row)
                limits.append(atol * b.radial_clearance)
        if not rows:
            return atol_state, np.zeros((0, _N)), np.zeros(0)
        return atol_state, np.array(rows), np.array(limits)

    orbit_station: ClassVar[str] = "disc"

    def orbit_measures(self, states: np.ndarray) -> dict[str, Any]:
        """What a periodic orbit's samples say: the films' largest eccentricity ratio, the
        journals' largest displacement (m), ``amplitude`` (half the disc's larger
        peak-to-peak, m) and the disc's path ``orbit_position``."""
        eps = max(float(np.hypot(*((1.0 + law.kp) * states[:, 2 + 2 * i:4 + 2 * i]
                                   + law.kd * states[:, 8 + 2 * i:10 + 2 * i]).T).max())
                  / b.radial_clearance for i, (b, law) in enumerate(self._pairs))
        q = states[:, :2]
        return {"max_eccentricity_ratio": eps,
                "max_journal_displacement": float(max(
                    np.hypot(*states[:, 2 + 2 * i:4 + 2 * i].T).max()
                    for i in range(N_BEARINGS))),
                "amplitude": float(0.5 * np.ptp(q, axis=0).max()),
                "orbit_position": q.copy()}

    def station_motion(self, positions: np.ndarray) -> np.ndarray:
        """Each station's (y, z) from the positions (..., 6): shape (..., 3, 2)."""
        positions = np.asarray(positions)
        return positions[..., :6].reshape(*positions.shape[:-1], 3, 2)

    def static_state(self, equilibrium: Equilibrium) -> np.ndarray:
        """The static positions (12 states' first 6): the journals where their films
        carry half the disc and a journal each, the disc sagging by its weight over the
        shaft's stiffness below the line through them."""
        if equilibrium.static_positions is not None:
            return np.asarray(equilibrium.static_positions, dtype=float).copy()
        r = self.case.rotor
        sag = np.array([0.0, -r.mass * self.case.gravity / r.shaft_stiffness])
        q = np.asarray(equilibrium.journal_position, dtype=float)
        return np.r_[q + sag, q, q]

    def transient_outputs(self, t: np.ndarray, y: np.ndarray, yp: np.ndarray,
                          params: np.ndarray, phase: np.ndarray) -> dict[str, Any]:
        """What a transient's samples show, by the names of
        :class:`~oilwhirl.results.transient.Simulation`'s fields: the first bearing's
        journal, shell and film (:func:`jeffcott_outputs`), the larger eccentricity
        ratio of the two, every station's position and each bearing's histories."""
        d, u, film, shell, shell_v, eps = jeffcott_outputs(t, y, yp, params, phase)
        return {"journal_position": y[:, 2:4], "journal_velocity": y[:, 8:10],
                "journal_acceleration": yp[:, 8:10], "shell_position": shell[:, 0],
                "shell_velocity": shell_v[:, 0], "relative_position": d[:, 0],
                "film_force": film[:, 0], "eccentricity_ratio": eps.max(axis=1),
                "station_position": y[:, :6].reshape(-1, 3, 2),
                "bearings": tuple(name for name, _i in STATIONS[1:]),
                "bearing_relative_position": d, "bearing_relative_velocity": u,
                "bearing_shell_position": shell, "bearing_shell_velocity": shell_v,
                "bearing_film_force": film, "bearing_eccentricity_ratio": eps}


@njit(cache=True, error_model="numpy")
def jeffcott_outputs(t, y, yp, params, phase):
    """Per sample and bearing, from the dense output ``y`` and its derivative ``yp``:
    relative position and velocity, the film's force on the journal, shell position and
    velocity, eccentricity ratio; sample k uses the parameter row ``params[phase[k]]``.

    The film force is taken from the journal's equation of motion,
    ``F = m_j a - s / 2 + m_j g e_z``, with the smooth dense output's acceleration (as
    :func:`oilwhirl.systems.rigid.rotor_outputs` does, for the same reason)."""
    n = t.size
    d = np.empty((n, N_BEARINGS, 2))
    u = np.empty((n, N_BEARINGS, 2))
    force = np.empty((n, N_BEARINGS, 2))
    shell = np.empty((n, N_BEARINGS, 2))
    shell_v = np.empty((n, N_BEARINGS, 2))
    eps = np.empty((n, N_BEARINGS))
    for k in range(n):
        p = params[phase[k]]
        mj = p[P_JOURNAL_MASS]
        sy, sz = _shaft_force(y[k], p)
        for i in range(N_BEARINGS):
            b = P_BEARINGS + i * _BEARING_SLOTS
            kp, kd = p[b + B_KP], p[b + B_KD]
            qy, qz = y[k, 2 + 2 * i], y[k, 3 + 2 * i]
            vy, vz = y[k, 8 + 2 * i], y[k, 9 + 2 * i]
            ay, az = yp[k, 8 + 2 * i], yp[k, 9 + 2 * i]
            dy, dz, u[k, i, 0], u[k, i, 1] = relative_motion(kp, kd, qy, qz, vy, vz, ay, az)
            d[k, i, 0], d[k, i, 1] = dy, dz
            eps[k, i] = np.sqrt(dy * dy + dz * dz) / p[b + B_C]
            force[k, i, 0] = mj * ay - 0.5 * sy
            force[k, i, 1] = mj * az - 0.5 * sz + mj * p[P_GRAVITY]
            shell[k, i, 0], shell[k, i, 1], shell_v[k, i, 0], shell_v[k, i, 1] = (
                shell_motion(kp, kd, qy, qz, vy, vz, ay, az))
    return d, u, force, shell, shell_v, eps
