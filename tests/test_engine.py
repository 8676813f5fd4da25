"""The rotor as a system of the generic engine (issue 8): speed as a function of time,
one parameter per slot, the analytic Jacobian and time derivative against finite
differences, with a speed ramp and under every shell law."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from oilwhirl import Controller, find_equilibrium, paper_case
from oilwhirl.dynamics import (
    P_ALPHA,
    P_OMEGA,
    rotor_parameters,
    rotor_system,
    speed_at,
    unbalance_force,
)

ROTOR = rotor_system()
LAWS = [Controller.none(), Controller.p(2.0), Controller.pd(5.0, 1.0),
        Controller.pd(1.0, 1e-3)]


def test_parameters_hold_one_case_parameter_per_slot() -> None:
    case = paper_case()
    base = rotor_parameters(case, 733.0, Controller.none())
    for path, value in (("bearing.viscosity", "0.006 Pa*s"), ("rotor.mass", "2 kg"),
                        ("bearing.radial_clearance", "30 um"), ("environment.gravity", 0)):
        changed = rotor_parameters(case.replace_path(path, value), 733.0, Controller.none())
        moved = np.flatnonzero(changed != base)
        # one slot per parameter, except the clearance, which also moves the bore radius
        assert moved.size == (2 if path == "bearing.radial_clearance" else 1), path


def test_speed_and_phase_of_a_ramp() -> None:
    """omega(t) = omega0 + alpha t and its integral, the unbalance phase (closed form)."""
    p = rotor_parameters(paper_case(), 300.0, Controller.none(), acceleration=50.0)
    for t in (0.0, 0.37, 2.0, 24.0):
        w, alpha, phase = speed_at(t, p)
        assert w == pytest.approx(300.0 + 50.0 * t, rel=1e-15)
        assert alpha == 50.0
        assert phase == pytest.approx(300.0 * t + 25.0 * t * t, rel=1e-15)


@pytest.mark.parametrize("alpha", [0.0, 50.0, -120.0])
def test_unbalance_force_is_minus_m_times_the_cg_acceleration(alpha) -> None:  # type: ignore[no-untyped-def]
    """m e (phi'^2 cos phi + phi'' sin phi, ...) against -m d^2/dt^2 of the centre of
    gravity e (cos phi, sin phi), by central differences; at constant speed it is the
    m e w^2 (cos wt, sin wt) of eq. (1); and its time derivative by differences too."""
    case = paper_case()
    m, e = case.rotor.mass, case.rotor.unbalance_eccentricity
    p = rotor_parameters(case, 733.0, Controller.none(), acceleration=alpha)

    def cg(t: float) -> np.ndarray:
        _w, _a, ph = speed_at(t, p)
        return e * np.array([math.cos(ph), math.sin(ph)])

    h = 1e-5
    for t in (0.0, 0.4, 3.1):
        fy, fz, dfy, dfz = unbalance_force(t, p)
        accel = (cg(t + h) - 2 * cg(t) + cg(t - h)) / h**2
        assert_allclose([fy, fz], -m * accel, rtol=1e-5, atol=1e-6 * m * e * 733.0**2)
        ht = 1e-7  # (w ht)^2 / 6 = 1e-9: no truncation error at this tolerance
        later, earlier = unbalance_force(t + ht, p), unbalance_force(t - ht, p)
        fd = (np.array(later[:2]) - np.array(earlier[:2])) / (2 * ht)
        assert_allclose([dfy, dfz], fd, rtol=1e-6, atol=1e-6 * m * e * 733.0**3)
        if alpha == 0.0:
            assert_allclose([fy, fz], m * e * 733.0**2 * np.array([math.cos(733.0 * t),
                                                                    math.sin(733.0 * t)]),
                            rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("law", LAWS, ids=lambda c: c.label)
@pytest.mark.parametrize("alpha", [0.0, 80.0])
def test_analytic_jacobian_and_time_derivative(law, alpha) -> None:  # type: ignore[no-untyped-def]
    """d f / d y and d f / d t of the compiled system against central differences of its
    right-hand side, off the equilibrium and during a ramp (the film's A grows with the
    speed: the alpha term of d f / d t)."""
    case = paper_case()
    p = rotor_parameters(case, 733.0, law, acceleration=alpha)
    eq = find_equilibrium(case.with_control(law), 733.0)
    c = case.bearing.radial_clearance
    y = np.r_[eq.journal_position + 0.05 * c / (1 + law.kp), 0.3 * c * 733.0 / (1 + law.kp
                                                                                + law.kd * 733),
              -0.2 * c * 733.0 / (1 + law.kp + law.kd * 733)]
    t = 0.123
    jac, dfdt = np.empty((4, 4)), np.empty(4)
    assert ROTOR.jacobian(t, y, p, jac, dfdt) == 0

    def f(tt: float, yy: np.ndarray) -> np.ndarray:
        out = np.empty(4)
        assert ROTOR.rhs(tt, np.ascontiguousarray(yy), p, out) == 0
        return out

    scale = np.array([c, c, c * 733.0, c * 733.0]) * 1e-6
    fd = np.column_stack([(f(t, y + scale[j] * np.eye(4)[j]) - f(t, y - scale[j] * np.eye(4)[j]))
                          / (2 * scale[j]) for j in range(4)])
    assert_allclose(jac, fd, rtol=2e-5, atol=1e-6 * np.abs(fd).max())
    ht = 1e-7
    assert_allclose(dfdt, (f(t + ht, y) - f(t - ht, y)) / (2 * ht), rtol=2e-5,
                    atol=1e-6 * np.abs(dfdt).max())


def test_constant_speed_is_the_zero_ramp() -> None:
    p = rotor_parameters(paper_case(), 500.0, Controller.none())
    assert p[P_OMEGA] == 500.0
    assert p[P_ALPHA] == 0.0
