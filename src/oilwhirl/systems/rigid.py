"""Equations of motion of the rotor (eqs. 2, 7–13) as compiled kernels.

State ``y = (q_y, q_z, v_y, v_z)``: the journal's position and velocity. Under the shell
law ``q_B = -kp q - kd v`` (eqs. 11–12; kp = kd = 0 for fixed shells, eq. 13) the film
sees ``d = (1 + kp) q + kd v`` and ``u = (1 + kp) v + kd a``. With ``f_shell = A + B u``
(see :mod:`oilwhirl.films.force`) the acceleration appears on both sides of eq. (2); it is a 2x2
linear solve, not a DAE::

    (m I + 2 kd B(d)) a = -2 A(d) - 2 (1 + kp) B(d) v + f_G + f_U(t)

The analytic Jacobian follows from differentiating that identity::

    (m I + 2 kd B) da/dq = -2 (1 + kp) K(d, u)
    (m I + 2 kd B) da/dv = -2 kd K(d, u) - 2 (1 + kp) B(d)

with ``K(d, u) = d f_shell / d d`` at the actual relative velocity ``u``.

:func:`rotor_system` hands these kernels to the generic integrators
(:mod:`oilwhirl.systems.protocol`).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np
from numba import njit

from oilwhirl.errors import InputError
from oilwhirl.films import tabulated
from oilwhirl.films.direct import direct_entries
from oilwhirl.films.dispatch import closed_force_coefficients, prefactor_of
from oilwhirl.films.force import (
    closed_jacobian_entries,
    direct_jacobian_entries,
    film_block,
    reynolds_entries,
    reynolds_jacobian_entries,
    tabulated_jacobian_entries,
)
from oilwhirl.kernels import UNCOUNTED
from oilwhirl.model.case import Case, Controller
from oilwhirl.systems.journal import (
    journal_acceleration,
    journal_jacobian_rows,
    newton_converged,
)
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
    ModalSystem,
    System,
    compile_function,
)
from oilwhirl.systems.variational import augmented_size, variational_jacobian, variational_rhs

if TYPE_CHECKING:
    from oilwhirl.results.statics import Equilibrium

__all__ = [
    "FILM_FAMILIES",
    "RigidRotor",
    "film_family",
    "kinematic_gain",
    "require_rigid",
    "rotor_error_control",
    "rotor_outputs",
    "rotor_parameters",
    "rotor_system",
    "rotor_variational_system",
    "speed_sensitivity",
    "state_scale",
    "system_for",
]

# Layout of the rotor parameter vector: one case parameter per slot, in SI units.
# P_FILM_MODEL holds the compiled index of the bearing's film (the film block's first
# entry), P_PHASE0 the unbalance phase at t = 0; from P_FILM on, the film block
# (oilwhirl.films.dispatch: the index again, then what the model needs, e.g. its table).
# P_FILM_AT holds P_FILM: the kernels read the film block's offset at run time (a
# constant would be a literal to numba and compile every film function once more).
(P_MASS, P_ECCENTRICITY, P_GRAVITY, P_VISCOSITY, P_BORE_RADIUS, P_LENGTH, P_C, P_OMEGA,
 P_ALPHA, P_KP, P_KD, P_FILM_MODEL, P_PHASE0, P_FILM_AT) = range(14)
N_ROTOR_PARAMETERS = 14
P_FILM = N_ROTOR_PARAMETERS


def require_rigid(case: Case) -> None:
    """InputError unless the case's rotor is the rigid one: the analyses written for its
    closed forms (the whirl cycle, the boundaries, the closed-form linearisation) do
    not run on another model yet."""
    if not case.symmetric_rigid:
        what = "a rigid rotor on [[bearing]] positions" if case.tilting else repr(
            case.rotor.model)
        raise InputError(
            f"this analysis runs on rotor.model = 'rigid' only so far, not on "
            f"{what}; 'modes', 'campbell', 'stability', 'simulate', "
            "'runup', 'floquet', 'hopf' and 'continue' (the forced orbit) run on every "
            "rotor model")


def rotor_parameters(case: Case, speed: float, control: Controller, *,
                     acceleration: float = 0.0, phase: float = 0.0) -> np.ndarray:
    """Pack what the compiled right-hand side needs, SI units.

    The speed is ``omega(t) = speed + acceleration t`` (rad/s, rad/s^2), the unbalance
    phase its integral ``phase + speed t + acceleration t^2 / 2`` (rad): a run that
    continues another (a run-down after a run-up) starts at the phase the first reached.
    """
    require_rigid(case)
    b = case.bearing
    film = film_block(b)
    p = np.empty(N_ROTOR_PARAMETERS + film.size)
    p[P_FILM:] = film
    p[P_FILM_AT] = P_FILM
    p[P_MASS] = case.rotor.mass
    p[P_ECCENTRICITY] = case.rotor.unbalance_eccentricity
    p[P_GRAVITY] = case.gravity
    p[P_VISCOSITY] = b.viscosity
    p[P_BORE_RADIUS] = b.bore_radius
    p[P_LENGTH] = b.length
    p[P_C] = b.radial_clearance
    p[P_OMEGA] = speed
    p[P_ALPHA] = acceleration
    p[P_KP] = control.kp
    p[P_KD] = control.kd
    p[P_FILM_MODEL] = film[0]  # the compiled index: the Reynolds film has its own
    p[P_PHASE0] = phase
    return p


@njit(cache=True, error_model="numpy", inline="always")
def _film_coefficient(p):
    """The film model's force scale K, e.g. eta R L (L/c)^2 (eqs. 8-9), from its
    parameters."""
    return prefactor_of(p[P_FILM_MODEL], p[P_VISCOSITY], p[P_BORE_RADIUS], p[P_LENGTH],
                          p[P_C])


@njit(cache=True, error_model="numpy", inline="always")
def speed_at(t, p):
    """(omega, d omega / dt, phase) at time ``t``: the speed, its rate and its integral."""
    return speed_and_phase(t, p[P_OMEGA], p[P_ALPHA], p[P_PHASE0])


@njit(cache=True, error_model="numpy", inline="always")
def unbalance_force(t, p):
    """The unbalance force on the rotor (y, z), N, and its time derivative
    (:func:`oilwhirl.systems.kinematics.unbalance_with_rate`)."""
    w, alpha, ph = speed_at(t, p)
    return unbalance_with_rate(w, alpha, ph, p[P_MASS] * p[P_ECCENTRICITY])


def state_scale(case: Case, speed: float, control: Controller | None = None) -> np.ndarray:
    """The size of the rotor's state ``(q_y, q_z, v_y, v_z)``: ``(c, c, c omega, c omega)``,
    divided by the :func:`kinematic_gain` of ``control`` when one is given (the journal's
    own motion under that law). Shooting residuals, Newton steps, tolerances and the
    Lyapunov coefficient's normalisation are all measured in it."""
    c = case.bearing.radial_clearance
    scale = np.array([c, c, c * speed, c * speed])
    return scale if control is None else scale / kinematic_gain(control, speed)


def rotor_error_control(case: Case, speed: float, control: Controller, atol: float
                        ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Absolute tolerances of the state and the monitored combinations for one shell law.

    ``atol`` is in clearances. The film sees ``d = (1 + kp) q + kd v``, not the journal's
    own ``q``: under a law the journal moves less than the film by the kinematic gain
    ``G = sqrt((1 + kp)^2 + (kd omega)^2)`` (harmonic motion at the rotor speed), so the
    state is held to ``atol c / G`` (``atol c omega / G`` for velocities) and the error of
    ``d`` itself to ``atol c``. Without the law (G = 1, d = q) this is the plain scaling.

    Returns ``(atol_state, error_weights, error_atol)`` for the integrators.
    """
    c = case.bearing.radial_clearance
    kp1, kd = 1.0 + control.kp, control.kd
    a_q = atol * c / kinematic_gain(control, speed)
    atol_state = np.array([a_q, a_q, a_q * speed, a_q * speed])  # atol * state_scale
    if control.law == "none":
        return atol_state, np.zeros((0, 4)), np.zeros(0)
    weights = np.array([[kp1, 0.0, kd, 0.0], [0.0, kp1, 0.0, kd]])
    return atol_state, weights, np.full(2, atol * c)


@njit(cache=True, error_model="numpy", inline="always")
def _relative(y, p):
    dy, dz, _uy, _uz = relative_motion(p[P_KP], p[P_KD], y[0], y[1], y[2], y[3], 0.0, 0.0)
    return dy, dz


@njit(cache=True, error_model="numpy", inline="always")
def rotor_gap(y, p):
    """Eccentricity ratio |d| / c of the state ``y``."""
    dy, dz = _relative(y, p)
    return math.sqrt(dy * dy + dz * dz) / p[P_C]


@njit(cache=True, error_model="numpy", inline="always")
def _solved_acceleration(t, y, p, entries):
    """:func:`_affine_acceleration` for a film whose force is not affine in the velocity
    (the Reynolds condition, its table's or solved directly by ``entries``):
    ``m a + 2 F(d, (1 + kp) v + kd a) = f`` solved for ``a`` by Newton with the film's
    own ``dF/du`` (at once without a derivative gain). Returns the same as
    :func:`_affine_acceleration`, with ``dF/domega`` at the solution for ``A1``."""
    m, c, k0 = p[P_MASS], p[P_C], _film_coefficient(p)
    kp1, kd = 1.0 + p[P_KP], p[P_KD]
    w, _alpha, _ph = speed_at(t, p)
    dy, dz = _relative(y, p)
    fuy, fuz, _dfy, _dfz = unbalance_force(t, p)
    ey, ez = fuy, fuz - m * p[P_GRAVITY]
    ay, az = 0.0, 0.0
    i11, i12, i21, i22 = 1.0 / m, 0.0, 0.0, 1.0 / m
    wy, wz = 0.0, 0.0
    last = math.inf
    for _ in range(30):
        uy, uz = kp1 * y[2] + kd * ay, kp1 * y[3] + kd * az
        (fy, fz, _k00, _k01, _k10, _k11, b00, b01, b10, b11, wy,
         wz) = entries(dy, dz, uy, uz, w, k0, c, p, int(p[P_FILM_AT]))
        ry, rz = m * ay + 2.0 * fy - ey, m * az + 2.0 * fz - ez
        m11, m12 = m + 2.0 * kd * b00, 2.0 * kd * b01
        m21, m22 = 2.0 * kd * b10, m + 2.0 * kd * b11
        inv_det = 1.0 / (m11 * m22 - m12 * m21)
        sy = (m22 * ry - m12 * rz) * inv_det
        sz = (-m21 * ry + m11 * rz) * inv_det
        ay -= sy
        az -= sz
        i11, i12, i21, i22 = m22 * inv_det, -m12 * inv_det, -m21 * inv_det, m11 * inv_det
        size = abs(sy) + abs(sz)
        if kd == 0.0 or newton_converged(size, last, abs(ay) + abs(az)):
            break
        last = size
    return ay, az, i11, i12, i21, i22, wy, wz


@njit(cache=True, error_model="numpy")
def _reynolds_acceleration(t, y, p):
    """:func:`_solved_acceleration` of the Reynolds condition's table."""
    return _solved_acceleration(t, y, p, reynolds_entries)


@njit(cache=True, error_model="numpy")
def _direct_acceleration(t, y, p):
    """:func:`_solved_acceleration` of the Reynolds condition's film solved directly."""
    return _solved_acceleration(t, y, p, direct_entries)


@njit(cache=True, error_model="numpy", inline="always")
def _affine_acceleration(t, y, p, force_coefficients):
    """(ay, az), the entries (i11, i12, i21, i22) of (m I + 2 kd B)^-1, and A(d) at unit
    speed (= dF/domega), for a film affine in the velocity with the family's
    ``force_coefficients``: the journal in its two identical films
    (:func:`oilwhirl.systems.journal.journal_acceleration`).

    The film's position part is linear in the speed, ``A(d, omega) = omega A1(d)``."""
    m = p[P_MASS]
    w, _alpha, _ph = speed_at(t, p)
    fuy, fuz, _dfy, _dfz = unbalance_force(t, p)
    return journal_acceleration(m, 2.0, fuy, fuz - m * p[P_GRAVITY], p[P_KP], p[P_KD],
                                y[0], y[1], y[2], y[3], w, _film_coefficient(p), p[P_C], p,
                                int(p[P_FILM_AT]), force_coefficients)


@njit(cache=True, error_model="numpy", inline="always")
def _closed_acceleration(t, y, p):
    """:func:`_affine_acceleration` of the closed-form films (short, long)."""
    return _affine_acceleration(t, y, p, closed_force_coefficients)


@njit(cache=True, error_model="numpy", inline="always")
def _tabulated_acceleration(t, y, p):
    """:func:`_affine_acceleration` of the finite pi-film (its table)."""
    return _affine_acceleration(t, y, p, tabulated.force_coefficients)


@njit(cache=True, error_model="numpy", inline="always")
def rotor_rhs(t, y, p, out, acceleration):
    """dy/dt into ``out``; returns 1 (and leaves ``out``) if the journal touches the shell.
    ``acceleration`` is the film family's (:func:`_affine_acceleration` or
    :func:`_reynolds_acceleration`)."""
    dy, dz = _relative(y, p)
    if dy * dy + dz * dz >= p[P_C] * p[P_C]:
        return 1
    acc_y, acc_z, _i11, _i12, _i21, _i22, _a1y, _a1z = acceleration(t, y, p)
    out[0] = y[2]
    out[1] = y[3]
    out[2] = acc_y
    out[3] = acc_z
    return 0


@njit(cache=True, error_model="numpy", inline="always")
def rotor_jacobian(t, y, p, jac, dfdt, acceleration, jacobian_entries):
    """Analytic d(dy/dt)/dy into ``jac`` (4x4) and d(dy/dt)/dt into ``dfdt``, with the film
    family's ``acceleration`` and force ``jacobian_entries``."""
    if rotor_gap(y, p) >= 1.0:
        return 1
    c = p[P_C]
    w, alpha, _ph = speed_at(t, p)
    kp1, kd = 1.0 + p[P_KP], p[P_KD]
    if kd == 0.0 and alpha == 0.0:
        # fixed or P-law shells at a fixed speed: the Jacobian needs neither the
        # acceleration (u = (1 + kp) v) nor dF/domega, and 1/m is the whole of
        # (m I + 2 kd B)^-1: 158 ns instead of 192 ns on the paper rotor's whip
        inv_m = 1.0 / p[P_MASS]
        acc_y, acc_z, i11, i12, i21, i22, a1y, a1z = 0.0, 0.0, inv_m, 0.0, 0.0, inv_m, 0.0, 0.0
    else:
        acc_y, acc_z, i11, i12, i21, i22, a1y, a1z = acceleration(t, y, p)
    dy, dz, uy, uz = relative_motion(p[P_KP], kd, y[0], y[1], y[2], y[3], acc_y, acc_z)
    _fy, _fz, k00, k01, k10, k11, b00, b01, b10, b11 = jacobian_entries(
        dy, dz, uy, uz, w, _film_coefficient(p), c, p, int(p[P_FILM_AT]))
    for i in range(4):
        for j in range(4):
            jac[i, j] = 0.0
    jac[0, 2] = 1.0
    jac[1, 3] = 1.0
    journal_jacobian_rows(jac, 2, 0, 2, 2.0, kp1, kd, i11, i12, i21, i22, k00, k01, k10,
                          k11, b00, b01, b10, b11)
    _fuy, _fuz, dfuy, dfuz = unbalance_force(t, p)
    gy = dfuy - 2.0 * alpha * a1y  # the film's A grows with the speed during a ramp
    gz = dfuz - 2.0 * alpha * a1z
    dfdt[0] = 0.0
    dfdt[1] = 0.0
    dfdt[2] = i11 * gy + i12 * gz
    dfdt[3] = i21 * gy + i22 * gz
    return 0


@njit(cache=True, error_model="numpy")
def rotor_outputs(t, y, yp, params, phase):
    """Per sample, from the dense output ``y`` and its derivative ``yp``: relative position,
    film force on one journal, shell position and velocity, eccentricity ratio.
    Sample k uses the parameter row ``params[phase[k]]`` (the law in force then).

    The film force is taken from the equation of motion, ``F = (m a - f_G - f_U) / 2``,
    with the acceleration ``a`` of the smooth dense output, not from ``F(d, u)`` of the
    interpolated state: near the shell the film damping reaches 1e9 N s/m, so a velocity
    error at the tolerance (1e-6 m/s) would show up as kilonewtons of spurious force.
    """
    n = t.size
    d = np.empty((n, 2))
    force = np.empty((n, 2))
    shell = np.empty((n, 2))
    shell_v = np.empty((n, 2))
    eps = np.empty(n)
    for k in range(n):  # scalar indexing only: a row view per sample costs more than this
        j = phase[k]
        m, c = params[j, P_MASS], params[j, P_C]
        kp, kd = params[j, P_KP], params[j, P_KD]
        qy, qz, vy, vz = y[k, 0], y[k, 1], y[k, 2], y[k, 3]
        ay, az = yp[k, 2], yp[k, 3]
        dy, dz, _uy, _uz = relative_motion(kp, kd, qy, qz, vy, vz, ay, az)
        eps[k] = math.sqrt(dy * dy + dz * dz) / c
        d[k, 0], d[k, 1] = dy, dz
        fuy, fuz, _dfy, _dfz = unbalance_force(t[k], params[j])
        force[k, 0] = 0.5 * (m * ay - fuy)
        force[k, 1] = 0.5 * (m * az - fuz + m * params[j, P_GRAVITY])
        shell[k, 0], shell[k, 1], shell_v[k, 0], shell_v[k, 1] = shell_motion(
            kp, kd, qy, qz, vy, vz, ay, az)
    return d, force, shell, shell_v, eps


@njit(cache=True, error_model="numpy", inline="always")
def speed_sensitivity(t, y, p, out, acceleration):
    """d f / d omega0 of the rotor (the speed parameter; the phase moves by t per rad/s),
    with the film family's ``acceleration``.

    The film's position part is omega A1(d) and the unbalance force m e (omega^2 cos phi +
    alpha sin phi, ...) with phi = omega0 t + alpha t^2 / 2; the mass matrix
    m I + 2 kd B(d) does not depend on the speed.
    """
    _ay, _az, i11, i12, i21, i22, a1y, a1z = acceleration(t, y, p)
    w, alpha, ph = speed_at(t, p)
    uy, uz = unbalance_speed_sensitivity(t, w, alpha, ph, p[P_MASS] * p[P_ECCENTRICITY])
    gy = uy - 2.0 * a1y
    gz = uz - 2.0 * a1z
    out[0] = 0.0
    out[1] = 0.0
    out[2] = i11 * gy + i12 * gz
    out[3] = i21 * gy + i22 * gz


_N = 4  # states: (q_y, q_z, v_y, v_z)
N_VARIATIONAL = augmented_size(_N)


# ----------------------------------------------------------------------------------------
# The compiled systems, one per family of films: the closed forms (short, long), the
# finite pi-film's table (both affine in the velocity: the acceleration in closed form),
# and the Reynolds-condition film (a Newton solve). Each family's kernels link only their
# own film's code: one set of kernels branching to all of them made the paper's
# right-hand side a sixth slower, and every process that loads the kernels paid for the
# code of films it does not use.
# ----------------------------------------------------------------------------------------
FILM_FAMILIES = ("closed", "tabulated", "reynolds", "direct")


def film_family(case: Case) -> str:
    """The family of compiled kernels the case's film runs on (:data:`FILM_FAMILIES`)."""
    b = case.bearing
    if b.model != "finite":
        return "closed"
    if b.cavitation != "reynolds":
        return "tabulated"
    return "direct" if b.forces == "direct" else "reynolds"


# Each family's right-hand side, Jacobian and speed sensitivity as ordinary calls, for
# the variational equations (the Jacobian is called ten times there, and inlining each
# copy made its compilation take half a minute); the right-hand side and the Jacobian are
# the rotor's own protocol functions too (_RHS_AT, _JACOBIAN_AT), without reference
# counting (they allocate nothing).
@njit(cache=True, error_model="numpy", **UNCOUNTED)
def _closed_rhs_at(t, y, p, out):
    return rotor_rhs(t, y, p, out, _closed_acceleration)


@njit(cache=True, error_model="numpy", **UNCOUNTED)
def _tabulated_rhs_at(t, y, p, out):
    return rotor_rhs(t, y, p, out, _tabulated_acceleration)


@njit(cache=True, error_model="numpy", **UNCOUNTED)
def _reynolds_rhs_at(t, y, p, out):
    return rotor_rhs(t, y, p, out, _reynolds_acceleration)


@njit(cache=True, error_model="numpy", **UNCOUNTED)
def _closed_jacobian_at(t, y, p, jac, dfdt):
    return rotor_jacobian(t, y, p, jac, dfdt, _closed_acceleration, closed_jacobian_entries)


@njit(cache=True, error_model="numpy", **UNCOUNTED)
def _tabulated_jacobian_at(t, y, p, jac, dfdt):
    return rotor_jacobian(t, y, p, jac, dfdt, _tabulated_acceleration,
                          tabulated_jacobian_entries)


@njit(cache=True, error_model="numpy", **UNCOUNTED)
def _reynolds_jacobian_at(t, y, p, jac, dfdt):
    return rotor_jacobian(t, y, p, jac, dfdt, _reynolds_acceleration,
                          reynolds_jacobian_entries)


# the directly solved film allocates its solver's arrays: counted references
@njit(cache=True, error_model="numpy")
def _direct_rhs_at(t, y, p, out):
    return rotor_rhs(t, y, p, out, _direct_acceleration)


@njit(cache=True, error_model="numpy")
def _direct_jacobian_at(t, y, p, jac, dfdt):
    return rotor_jacobian(t, y, p, jac, dfdt, _direct_acceleration, direct_jacobian_entries)


@njit(cache=True, error_model="numpy")
def _closed_speed_sensitivity_at(t, y, p, out):
    speed_sensitivity(t, y, p, out, _closed_acceleration)


@njit(cache=True, error_model="numpy")
def _tabulated_speed_sensitivity_at(t, y, p, out):
    speed_sensitivity(t, y, p, out, _tabulated_acceleration)


@njit(cache=True, error_model="numpy")
def _reynolds_speed_sensitivity_at(t, y, p, out):
    speed_sensitivity(t, y, p, out, _reynolds_acceleration)


@njit(cache=True, error_model="numpy")
def _direct_speed_sensitivity_at(t, y, p, out):
    speed_sensitivity(t, y, p, out, _direct_acceleration)


@njit(cache=True, error_model="numpy")
def _state_sizes(p, out):
    """(c, c, c w, c w) into ``out`` and 1/w, w = max(|omega0|, 1 rad/s): the scales of
    the difference steps in the variational Jacobian."""
    c, w = p[P_C], max(abs(p[P_OMEGA]), 1.0)
    out[0] = c
    out[1] = c
    out[2] = c * w
    out[3] = c * w
    return 1.0 / w


_RHS_AT = (_closed_rhs_at, _tabulated_rhs_at, _reynolds_rhs_at, _direct_rhs_at)
_JACOBIAN_AT = (_closed_jacobian_at, _tabulated_jacobian_at, _reynolds_jacobian_at,
                _direct_jacobian_at)
"""Each film family's right-hand side and Jacobian (in :data:`FILM_FAMILIES`' order): the
rotor's own protocol functions, and what its variational equations call. One kernel
serves both, so that each compiles once (a wrapper of its own for the protocol took
0.75 s more of every first run and a call more in every Jacobian: 113 -> 81 ns)."""


def _family_functions(family: int) -> tuple[Any, Any, Any]:
    """The protocol's other functions of one film family (its index in
    :data:`FILM_FAMILIES`): the rotor's gap, and the right-hand side and Jacobian of its
    variational equations (the rotor's own right-hand side and Jacobian are
    :data:`_RHS_AT` and :data:`_JACOBIAN_AT`).

    ``family`` is a closure constant: numba prunes the other families' branches before
    typing them, so each family's kernels compile and link only its own film (and the
    constant, unlike a function, keys numba's disk cache the same in every process).
    The variational equations call, not inline, the rotor's kernels: inlining them made
    theirs the longest compilation of all (10 s) for a few per cent of speed.
    """

    def gap(y, p):
        return rotor_gap(y, p)

    def variational(t, y, p, out):
        if family == 0:
            return variational_rhs(_closed_rhs_at, _closed_jacobian_at,
                                   _closed_speed_sensitivity_at, _N, t, y, p, out)
        if family == 1:
            return variational_rhs(_tabulated_rhs_at, _tabulated_jacobian_at,
                                   _tabulated_speed_sensitivity_at, _N, t, y, p, out)
        if family == 2:
            return variational_rhs(_reynolds_rhs_at, _reynolds_jacobian_at,
                                   _reynolds_speed_sensitivity_at, _N, t, y, p, out)
        return variational_rhs(_direct_rhs_at, _direct_jacobian_at,
                               _direct_speed_sensitivity_at, _N, t, y, p, out)

    def variational_jac(t, y, p, jac, dfdt):
        if family == 0:
            return variational_jacobian(_closed_jacobian_at, _closed_speed_sensitivity_at,
                                        _state_sizes, _N, t, y, p, jac, dfdt)
        if family == 1:
            return variational_jacobian(_tabulated_jacobian_at,
                                        _tabulated_speed_sensitivity_at, _state_sizes, _N,
                                        t, y, p, jac, dfdt)
        if family == 2:
            return variational_jacobian(_reynolds_jacobian_at,
                                        _reynolds_speed_sensitivity_at, _state_sizes, _N,
                                        t, y, p, jac, dfdt)
        return variational_jacobian(_direct_jacobian_at, _direct_speed_sensitivity_at,
                                    _state_sizes, _N, t, y, p, jac, dfdt)

    return gap, variational, variational_jac


def _variational_gap(y, p):
    return rotor_gap(y[:_N], p)


@functools.cache
def rotor_system(family: str = "closed") -> System:
    """The rotor's equations of motion for a film ``family`` (:func:`film_family`) as a
    :class:`~oilwhirl.systems.protocol.System`.

    Compiled for the fixed signatures on first use (and cached on disk by numba), not at
    import, so that the command line can announce the compilation. The integrators get
    dispatchers compiled for exactly those signatures: a lazily compiled dispatcher
    passed as a first-class function is compiled again in every process, outside
    numba's cache.
    """
    index = FILM_FAMILIES.index(family)
    gap, _v, _vj = _family_functions(index)
    rhs, jacobian = _RHS_AT[index], _JACOBIAN_AT[index]
    rhs.compile(RHS_SIGNATURE)  # the same kernels the variational equations call
    jacobian.compile(JACOBIAN_SIGNATURE)
    return System(name="rotor" if family == "closed" else f"rotor-{family}", size=_N,
                  rhs=rhs, jacobian=jacobian,
                  gap=compile_function(GAP_SIGNATURE, gap), second_order=True)


@functools.cache
def rotor_variational_system(with_jacobian: bool = True, family: str = "closed") -> System:
    """The rotor with its variational equations (25 states: x, Phi, dx/d omega0, the
    integral of tr J) for a film ``family`` as a
    :class:`~oilwhirl.systems.protocol.System`.

    Its Jacobian, which only Rodas4 needs, takes most of the compiling (about 10 s on
    first use): ``with_jacobian=False`` leaves it out, for DP5.
    """
    _g, rhs, jacobian = _family_functions(FILM_FAMILIES.index(family))
    name = "rotor-variational" if family == "closed" else f"rotor-{family}-variational"
    return System(name=name, size=N_VARIATIONAL,
                  rhs=compile_function(RHS_SIGNATURE, rhs),
                  jacobian=(compile_function(JACOBIAN_SIGNATURE, jacobian, allocates=True)
                            if with_jacobian else None),
                  gap=compile_function(GAP_SIGNATURE, _variational_gap), second_order=False,
                  variational_of=_N)


@dataclass(frozen=True)
class RigidRotor:
    """The paper's rotor as a system (:class:`~oilwhirl.systems.protocol.RotorSystem`):
    rigid, symmetric, in two identical bearings under one shell law.

    State ``(q_y, q_z, v_y, v_z)``: the journal's position and velocity (eqs. 2, 7-13).
    """

    case: Case
    control: Controller
    size: ClassVar[int] = 4
    name: ClassVar[str] = "rigid"
    stations: ClassVar[tuple[tuple[str, int], ...]] = (("journal", 0),)
    journals: ClassVar[tuple[int, ...]] = (0,)

    def parameters(self, speed: float, *, acceleration: float = 0.0,
                   phase: float = 0.0) -> np.ndarray:
        """The compiled functions' parameter vector (:func:`rotor_parameters`)."""
        return rotor_parameters(self.case, speed, self.control, acceleration=acceleration,
                                phase=phase)

    def equations(self) -> System:
        """Right-hand side, Jacobian and gap, compiled for the integrators."""
        return rotor_system(film_family(self.case))

    def variational(self, *, with_jacobian: bool) -> System:
        """The state with Phi, dx/d omega0 and the integral of tr J (any n: the generic
        kernels of :mod:`oilwhirl.systems.variational`)."""
        return rotor_variational_system(with_jacobian=with_jacobian,
                                        family=film_family(self.case))

    def state_scale(self, speed: float) -> np.ndarray:
        """The size of each state under this system's law (:func:`state_scale`)."""
        return state_scale(self.case, speed, self.control)

    def error_control(self, speed: float, atol: float
                      ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Absolute tolerances of the state and monitored combinations
        (:func:`rotor_error_control`)."""
        return rotor_error_control(self.case, speed, self.control, atol)

    orbit_station: ClassVar[str] = "journal"

    def orbit_measures(self, states: np.ndarray) -> dict[str, Any]:
        """What a periodic orbit's samples (rows of ``states``) say about the rotor: the
        film's largest eccentricity ratio ``|d| / c`` (``d = (1 + kp) q + kd v``, eqs.
        11-12), the journal's largest displacement (m), ``amplitude`` (half the
        peak-to-peak of its larger axis, m) and its path ``orbit_position``."""
        q, v = states[:, :2], states[:, 2:4]
        d = (1.0 + self.control.kp) * q + self.control.kd * v
        c = self.case.bearing.radial_clearance
        return {"max_eccentricity_ratio": float(np.hypot(*d.T).max() / c),
                "max_journal_displacement": float(np.hypot(*q.T).max()),
                "amplitude": float(0.5 * np.ptp(q, axis=0).max()),
                "orbit_position": q.copy()}

    def static_state(self, equilibrium: Equilibrium) -> np.ndarray:
        """The static positions: the journal's equilibrium itself."""
        return np.asarray(equilibrium.journal_position, dtype=float).copy()

    def station_motion(self, positions: np.ndarray) -> np.ndarray:
        """The journal's (y, z) from the positions (..., 2): shape (..., 1, 2)."""
        return np.asarray(positions)[..., None, :2]

    def transient_outputs(self, t: np.ndarray, y: np.ndarray, yp: np.ndarray,
                          params: np.ndarray, phase: np.ndarray) -> dict[str, Any]:
        """What a transient's samples show (:func:`rotor_outputs`), by the names of
        :class:`~oilwhirl.results.transient.Simulation`'s fields."""
        d, film, shell, shell_v, eps = rotor_outputs(t, y, yp, params, phase)
        return {"journal_position": y[:, :2], "journal_velocity": y[:, 2:],
                "journal_acceleration": yp[:, 2:], "shell_position": shell,
                "shell_velocity": shell_v, "relative_position": d, "film_force": film,
                "eccentricity_ratio": eps, "station_position": y[:, None, :2]}


def system_for(case: Case, control: Controller | None = None) -> ModalSystem:
    """The system that a case describes (``[rotor] model``), under ``control`` (default:
    the case's law).

    The one place an analysis learns which equations of motion it runs on."""
    law = case.control if control is None else control
    if case.rotor.model == "beam":
        from oilwhirl.systems.beam import BeamRotor  # noqa: PLC0415

        return BeamRotor(case=case, control=law)
    if case.tilting:
        from oilwhirl.systems.tilting import TiltingRotor  # noqa: PLC0415

        return TiltingRotor(case=case, control=law)
    if case.rotor.model == "jeffcott":
        from oilwhirl.systems.jeffcott import JeffcottRotor, jeffcott_kernel_takes  # noqa: PLC0415

        if jeffcott_kernel_takes(case):
            return JeffcottRotor(case=case, control=law)
        from oilwhirl.systems.jeffcott_structure import JeffcottStructure  # noqa: PLC0415

        return JeffcottStructure(case=case, control=law)
    return RigidRotor(case=case, control=law)
