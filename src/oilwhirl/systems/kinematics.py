"""The shell law's kinematics (eqs. 11–13), written once for every part of oilwhirl.

Under ``q_B = -kp q_J - kd dq_J/dt`` the film sees the relative displacement and velocity
``d = q_J - q_B = (1 + kp) q + kd v`` and ``u = (1 + kp) v + kd a``, and the actuators
must deliver ``q_B`` and ``dq_B/dt = -kp v - kd a``; fixed shells are kp = kd = 0. The
kernels are compiled (they run inside the integrators) and callable from Python.
"""

from __future__ import annotations

from numba import njit

__all__ = ["relative_motion", "shell_motion"]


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
