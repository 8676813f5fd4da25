"""Variational equations (issue 8, item 2): Phi and the speed sensitivity against finite
differences of whole trajectories, Liouville's formula, and the closed form exp(A T) of
the linear, time-invariant system at a balanced rotor's equilibrium."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
import scipy.linalg
from numpy.testing import assert_allclose

from oilwhirl import Controller, SimulationError, find_equilibrium, linearize, paper_case, simulate
from oilwhirl.solvers.variational import integrate_variational

CASE = paper_case()
C = CASE.bearing.radial_clearance
METHODS = ["dp5", "rodas4"]


def end_state(speed: float, x0: np.ndarray, t_end: float, law: Controller) -> np.ndarray:
    sim = simulate(CASE, speed, t_end=t_end, control=law, initial=x0, rtol=1e-12,
                   atol=1e-12, output_dt=t_end)
    return np.r_[sim.journal_position[-1], sim.journal_velocity[-1]]


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize(("speed", "law"), [(314.0, Controller.none()),
                                            (733.0, Controller.pd(5.0, 1e-3))],
                         ids=["uncontrolled-314", "pd-733"])
def test_phi_and_speed_sensitivity_against_trajectory_differences(method, speed, law) -> None:  # type: ignore[no-untyped-def]
    """Off the equilibrium, over one revolution: each column of Phi against central
    differences of end states (perturbations 1e-4 of the state's scale), and dx/d omega
    against a difference of runs at omega +- 0.01 rad/s."""
    eq = find_equilibrium(CASE.with_control(law), speed)
    scale = np.array([C, C, C * speed, C * speed]) / (1 + law.kp + law.kd * speed)
    x0 = np.r_[eq.journal_position, 0.0, 0.0] + 0.05 * scale * np.array([1, -1, 0.5, 1])
    period = 2 * np.pi / speed
    v = integrate_variational(CASE, speed, x0, period, control=law, method=method,
                              rtol=1e-10, atol=1e-10)
    fd = np.column_stack([
        (end_state(speed, x0 + 1e-4 * scale[j] * np.eye(4)[j], period, law)
         - end_state(speed, x0 - 1e-4 * scale[j] * np.eye(4)[j], period, law))
        / (2e-4 * scale[j]) for j in range(4)])
    norm = np.abs(fd * scale[None, :] / scale[:, None]).max()  # Phi in scaled units
    assert np.abs((v.phi - fd) * scale[None, :] / scale[:, None]).max() < 1e-5 * norm
    dw = 0.01
    # the speed sensitivity holds x0 fixed: a run at another speed from the same state
    ds = (end_state(speed + dw, x0, period, law)
          - end_state(speed - dw, x0, period, law)) / (2 * dw)
    assert np.abs((v.d_state_d_speed - ds) / scale).max() < 1e-5 * np.abs(ds / scale).max()
    assert_allclose(v.state, end_state(speed, x0, period, law), rtol=0, atol=1e-9 * scale.max())


@pytest.mark.parametrize("method", METHODS)
def test_liouville_formula(method) -> None:  # type: ignore[no-untyped-def]
    """det Phi = exp(int tr J dt) where the determinant is well conditioned (PD control:
    no strongly contracting film mode), to the tolerance."""
    law = Controller.pd(5.0, 1.0)
    eq = find_equilibrium(CASE.with_control(law), 733.0)
    v = integrate_variational(CASE, 733.0, np.r_[eq.journal_position, 0, 0], 0.05,
                              control=law, method=method, rtol=1e-9, atol=1e-9)
    assert v.liouville_error < 1e-6
    assert np.linalg.det(v.phi) == pytest.approx(np.exp(v.trace_integral), rel=1e-6)


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("law", [Controller.none(), Controller.pd(5.0, 1.0)],
                         ids=lambda c: c.law)
def test_linear_time_invariant_case_is_exp_of_the_state_matrix(method, law) -> None:  # type: ignore[no-untyped-def]
    """A balanced rotor at its equilibrium stays there, and its variational equations are
    linear with constant coefficients: Phi(T) = expm(A T), A the state matrix of eq. (21)
    from oilwhirl.linearize (an independent code path), and the multipliers exp(lambda T)."""
    case = replace(CASE, rotor=replace(CASE.rotor, unbalance_eccentricity=0.0))
    lm = linearize(case.with_control(law), 600.0)
    t_end = 2 * np.pi / 600.0
    v = integrate_variational(case, 600.0, np.r_[lm.equilibrium.journal_position, 0, 0],
                              t_end, control=law, method=method, rtol=1e-11, atol=1e-11)
    expected = scipy.linalg.expm(lm.state_matrix * t_end)
    scale = np.array([C, C, C * 600, C * 600])
    assert np.abs((v.phi - expected) * scale[None, :] / scale[:, None]).max() < 1e-7
    mu = np.sort_complex(np.linalg.eigvals(v.phi))
    assert_allclose(mu, np.sort_complex(np.exp(lm.eigenvalues * t_end)), rtol=1e-6,
                    atol=1e-9)


def test_contact_is_an_error_not_nan() -> None:
    x0 = np.r_[1.001 * C, 0.0, 0.0, 0.0]  # the journal outside the film
    with pytest.raises(SimulationError, match="journal touches the shell"):
        integrate_variational(CASE, 733.0, x0, 0.05, method="rodas4")
