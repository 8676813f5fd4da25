"""Linearisation (eqs. 16–21): coefficients, controller terms and eigenvalues."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg
from numpy.testing import assert_allclose

from oilwhirl import Controller, film_force, linearize

LAWS = [Controller.none(), Controller.p(1.0), Controller.p(5.0),
        Controller.pd(5.0, 1.0), Controller.pd(0.5, 2e-3)]


def _journal_force(case, w, q, v, a):  # type: ignore[no-untyped-def]
    """Force on the journal of eq. (18): the film sees (1+kp) q + kd v and (1+kp) v + kd a."""
    kp, kd = case.control.kp, case.control.kd
    d = (1 + kp) * q + kd * v
    u = (1 + kp) * v + kd * a
    return film_force(case.bearing, w, d, u).on_journal


@pytest.mark.parametrize("law", LAWS, ids=lambda c: c.label)
def test_coefficients_match_finite_differences(other, law) -> None:  # type: ignore[no-untyped-def]
    """-D_K, -D_B, -D_M of eq. (20) = central differences of the nonlinear force, 1e-6."""
    case = other.with_control(law)
    for w in (60.0, 900.0):
        lm = linearize(case, w)
        q0 = lm.equilibrium.journal_position
        c = case.bearing.radial_clearance
        z0 = np.zeros(2)
        kp, kd = case.control.kp, case.control.kd
        # Steps that move the film's d by ~1e-6 c and its u by ~1e-6 c w.
        h_v = 1e-6 * c / max(kd, (1 + kp) / w)
        h_a = 1e-6 * c * w / max(kd, 1 / w) / w
        for name, slot, h in (("stiffness", 0, 1e-6 * c / (1 + kp)), ("damping", 1, h_v),
                              ("added_mass", 2, h_a)):
            num = np.empty((2, 2))
            for j in range(2):
                e = np.zeros(2)
                e[j] = h
                args_p = [q0.copy(), z0.copy(), z0.copy()]
                args_m = [q0.copy(), z0.copy(), z0.copy()]
                args_p[slot] = args_p[slot] + e
                args_m[slot] = args_m[slot] - e
                num[:, j] = -(_journal_force(case, w, *args_p)
                              - _journal_force(case, w, *args_m)) / (2 * h)
            got = getattr(lm, name)
            scale = max(np.abs(num).max(), 1e-300)
            assert_allclose(got, num, rtol=0, atol=1e-6 * scale, err_msg=name)


def test_p_control_scales_the_film_coefficients(paper) -> None:
    """Under P control the stiffness is (1 + kp) times the film's (issue 2, item 3)."""
    lm = linearize(paper.with_control(Controller.p(3.0)), 800.0)
    assert_allclose(lm.stiffness, 4.0 * lm.film_stiffness, rtol=1e-15)
    assert_allclose(lm.damping, 4.0 * lm.film_damping, rtol=1e-15)
    assert_allclose(lm.added_mass, 0.0, atol=0)


def test_physics_md_eigenvalues_733(paper) -> None:
    """PHYSICS.md: -13122, -11609, -26.49 +/- 368.72j 1/s (uncontrolled, 733 rad/s)."""
    lam = linearize(paper, 733.0).eigenvalues
    assert lam[0].real == pytest.approx(-26.49, abs=0.005)
    assert abs(lam[0].imag) == pytest.approx(368.72, abs=0.005)
    assert sorted(lam[2:].real) == pytest.approx([-13122, -11609], abs=0.5)


@pytest.mark.parametrize("law", LAWS, ids=lambda c: c.label)
def test_eigenvalues_solve_the_papers_pencil_eq_21(paper, law) -> None:
    """The roots of eq. (21), written as the paper prints it (a 4x4 pencil with
    D = the negatives of the coefficient matrices), equal the state-matrix eigenvalues."""
    lm = linearize(paper.with_control(law), 1200.0)
    m = paper.rotor.mass * np.eye(2)
    o = np.zeros((2, 2))
    mm = m + 2 * lm.added_mass
    a = np.block([[o, mm], [mm, 2 * lm.damping]])
    b = np.block([[-mm, o], [o, 2 * lm.stiffness]])
    roots = scipy.linalg.eigvals(-b, a)
    key = lambda z: (round(z.real, 3), round(z.imag, 3))  # noqa: E731
    assert_allclose(sorted(roots, key=key), sorted(lm.eigenvalues, key=key), rtol=1e-9)
