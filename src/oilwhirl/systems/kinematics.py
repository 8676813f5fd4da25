"""The shell law's kinematics (eqs. 11–13), written once for every part of oilwhirl.

Under ``q_B = -kp q_J - kd dq_J/dt`` the film sees the relative displacement and velocity
``d = q_J - q_B = (1 + kp) q + kd v`` and ``u = (1 + kp) v + kd a``, and the actuators
must deliver ``q_B`` and ``dq_B/dt = -kp v - kd a``; fixed shells are kp = kd = 0. The
kernels are compiled (they run inside the integrators) and callable from Python.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from numba import njit

if TYPE_CHECKING:
    from oilwhirl.model.case import Controller

__all__ = ["kinematic_gain", "relative_motion", "shell_motion", "speed_and_phase",
           "unbalance_speed_sensitivity", "unbalance_with_rate"]


@njit(cache=True, error_model="numpy", inline="always")
def relative_motion(kp, kd, qy, qz, vy, vz, ay, az):
    """``(dy, dz, uy, uz)``: what the film sees (eqs. 11–12 in ``q_J - q_B``)."""
    kp1 = 1.0 + kp
    return (kp1 * qy + kd * vy, kp1 * qz + kd * vz, kp1 * vy + kd * ay, kp1 * vz + kd * az)


@njit(cache=True, error_model="numpy", inline="always")
def shell_motion(kp, kd, qy, qz, vy, vz, ay, az):
    """``(q_By, q_Bz, v_By, v_Bz)``: where the actuators put the shells (eqs. 11–12)."""
    return (0.0 - kp * qy - kd * vy, 0.0 - kp * qz - kd * vz,  # 0.0 - x: no negative zeros
            0.0 - kp * vy - kd * ay, 0.0 - kp * vz - kd * az)


@njit(cache=True, error_model="numpy", inline="always")
def speed_and_phase(t, w0, alpha, phase0):
    """(omega, d omega / dt, phase) at time ``t`` of the speed ``w0 + alpha t``: the
    speed, its rate and its integral from ``phase0``."""
    return w0 + alpha * t, alpha, phase0 + (w0 + 0.5 * alpha * t) * t


@njit(cache=True, error_model="numpy", inline="always")
def unbalance_with_rate(w, alpha, ph, me):
    """The unbalance force (y, z), N, of ``me`` (mass times eccentricity, kg m) at speed
    ``w``, rate ``alpha`` and phase ``ph``, and its time derivative.

    The centre of gravity sits at ``e (cos phi, sin phi)`` from the axis, so the rotor
    feels ``m e (phi'^2 cos phi + phi'' sin phi, phi'^2 sin phi - phi'' cos phi)``: eq. (1)
    at constant speed, with the angular-acceleration term during a ramp.
    """
    c, s = math.cos(ph), math.sin(ph)
    fy = me * (w * w * c + alpha * s)
    fz = me * (w * w * s - alpha * c)
    dfy = me * (3.0 * alpha * w * c - w * w * w * s)
    dfz = me * (3.0 * alpha * w * s + w * w * w * c)
    return fy, fz, dfy, dfz


@njit(cache=True, error_model="numpy", inline="always")
def unbalance_speed_sensitivity(t, w, alpha, ph, me):
    """d/d omega0 of the unbalance force (y, z) at time ``t`` (the phase moves by ``t``
    per rad/s of the starting speed ``omega0``)."""
    c, s = math.cos(ph), math.sin(ph)
    return (me * (2.0 * w * c - w * w * t * s + alpha * t * c),
            me * (2.0 * w * s + w * w * t * c + alpha * t * s))


def kinematic_gain(control: Controller, speed: float) -> float:
    """``G = |(1 + kp) + j kd omega|``: under a shell law the film sees
    ``d = (1 + kp) q + kd v``, so a journal in harmonic motion at the rotor speed moves G
    times less than the film (G = 1 for fixed shells)."""
    return math.hypot(1.0 + control.kp, control.kd * speed)
