"""The short-bearing pi-film force (eqs. 3–10) and its analytic Jacobians."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from oilwhirl import (
    Bearing,
    Case,
    ContactError,
    Rotor,
    film_coefficients,
    film_force,
    film_force_split,
    linearize,
)
from oilwhirl.films.force import film_scale, shell_force_jacobian

BEARING = Bearing()
C = BEARING.radial_clearance


def paper_equations_7_to_9(b: Bearing, w: float, d: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Eqs. (4)–(10) of the seed paper typed in literally (polar form), as printed.

    An independent implementation of the force the journal exerts on the shell.
    """
    c = b.radial_clearance
    e = math.hypot(d[0], d[1])
    eps = e / c
    gamma = math.atan2(d[1], d[0])                    # eq. (5)
    eps_dot = (d[0] * u[0] + d[1] * u[1]) / (e * c)   # d/dt of eq. (10)
    gamma_dot = (d[0] * u[1] - d[1] * u[0]) / e**2
    k = b.viscosity * b.bore_radius * b.length * (b.length / c) ** 2
    s = 1 - eps**2
    f_r = k * ((w - 2 * gamma_dot) * eps**2 / s**2
               + math.pi * (1 + 2 * eps**2) * eps_dot / (2 * s**2.5))          # eq. (8)
    f_t = -k * ((w - 2 * gamma_dot) * math.pi * eps / (4 * s**1.5)
                + 2 * eps * eps_dot / s**2)                                   # eq. (9)
    return np.array([f_r * math.cos(gamma) - f_t * math.sin(gamma),
                     f_r * math.sin(gamma) + f_t * math.cos(gamma)])          # eq. (7)


states = st.tuples(
    st.floats(0.01, 0.97),                 # eps
    st.floats(-math.pi, math.pi),          # gamma
    st.floats(-2.0, 2.0),                  # u / (c omega), y
    st.floats(-2.0, 2.0),                  # u / (c omega), z
    st.floats(10.0, 5000.0),               # omega, rad/s
)


def _state(eps: float, gam: float, uy: float, uz: float, w: float):  # type: ignore[no-untyped-def]
    d = eps * C * np.array([math.cos(gam), math.sin(gam)])
    u = C * w * np.array([uy, uz])
    return d, u


@settings(max_examples=300, deadline=None)
@given(states)
def test_force_is_the_papers_eqs_7_to_9(x: tuple[float, ...]) -> None:
    d, u = _state(*x)
    w = x[-1]
    f = film_force(BEARING, w, d, u)
    ref = paper_equations_7_to_9(BEARING, w, d, u)
    # Same closed form, rearranged: agreement to rounding.
    assert_allclose(f.on_shell, ref, rtol=1e-10, atol=1e-12 * np.abs(ref).max())
    assert_allclose(f.on_journal, -f.on_shell, rtol=0, atol=0)


@settings(max_examples=200, deadline=None)
@given(states)
def test_analytic_jacobian_matches_central_differences(x: tuple[float, ...]) -> None:
    d, u = _state(*x)
    w = x[-1]
    _fy, _fz, kd, bm = shell_force_jacobian(d[0], d[1], u[0], u[1], w, *film_scale(BEARING), 0)
    jac = np.hstack([kd, bm])
    z = np.r_[d, u]
    num = np.empty((2, 4))
    for j in range(4):
        h = 1e-7 * (C if j < 2 else C * w)
        zp, zm = z.copy(), z.copy()
        zp[j] += h
        zm[j] -= h
        num[:, j] = (paper_equations_7_to_9(BEARING, w, zp[:2], zp[2:])
                     - paper_equations_7_to_9(BEARING, w, zm[:2], zm[2:])) / (2 * h)
    scale = np.abs(num).max()
    assert_allclose(jac, num, rtol=0, atol=1e-6 * scale)


def test_velocity_part_is_symmetric_positive_definite() -> None:
    for eps in (0.0, 0.1, 0.5, 0.9, 0.99):
        _a, b = film_force_split(BEARING, 500.0, [eps * C * 0.6, -eps * C * 0.8])
        assert_allclose(b, b.T, rtol=1e-14)
        assert np.all(np.linalg.eigvalsh(b) > 0)


def test_centred_journal_limit() -> None:
    """At eps -> 0 the pi-film reduces to K0 pi/(2c) u plus the cross-coupled K0 w pi/(4c) J d.

    Closed form: the leading terms of eqs. (8)–(9) as eps -> 0.
    """
    k0, w = BEARING.film_coefficient, 700.0
    a, b = film_force_split(BEARING, w, [0.0, 0.0])
    assert_allclose(a, 0.0, atol=0)
    assert_allclose(b, k0 * math.pi / (2 * C) * np.eye(2), rtol=1e-15)
    k, _c = film_coefficients(BEARING, w, [0.0, 0.0])
    j = np.array([[0.0, -1.0], [1.0, 0.0]])
    assert_allclose(k, -k0 * w * math.pi / (4 * C) * j, rtol=1e-15, atol=1e-9)


def test_friswell_example_5_5_1() -> None:
    """Friswell, Penny, Garvey & Lees, *Dynamics of Rotating Machines* (CUP 2010),
    Example 5.5.1, p. 200: a short bearing, D = 100 mm, L = 30 mm, c = 0.1 mm,
    eta = 0.1 Pa s, 1500 rev/min, static load 525 N. The book gives
    K = [[12.81, 16.39], [-25.06, 8.815]] MN/m and
    C = [[232.9, -81.92], [-81.92, 294.9]] kN s/m (x horizontal, y vertical), to four
    significant digits. Friswell's R is the bearing radius D/2, so the journal diameter is
    D - 2c here (oilwhirl's R is the bore radius, PHYSICS.md)."""
    case = Case(rotor=Rotor(mass=2 * 525.0 / 9.81, unbalance_eccentricity=0.0),
                bearing=Bearing(journal_diameter=0.1 - 2e-4, length=0.03,
                                radial_clearance=1e-4, viscosity=0.1),
                gravity=9.81)
    lm = linearize(case, 1500 * 2 * math.pi / 60)
    k_book = np.array([[12.81, 16.39], [-25.06, 8.815]]) * 1e6
    c_book = np.array([[232.9, -81.92], [-81.92, 294.9]]) * 1e3
    # Half a unit in the fourth significant digit.
    assert_allclose(lm.stiffness, k_book, rtol=5e-4)
    assert_allclose(lm.damping, c_book, rtol=5e-4)


def test_contact_is_an_error_not_nan() -> None:
    with pytest.raises(ContactError, match="touches the shell"):
        film_force(BEARING, 300.0, [C, 0.0])
    with pytest.raises(ContactError):
        film_coefficients(BEARING, 300.0, [0.0, -1.5 * C])
