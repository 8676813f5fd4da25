"""Variational equations (issue 8, item 2): Phi and the speed sensitivity against finite
differences of whole trajectories, Liouville's formula, the closed form exp(A T) of the
linear, time-invariant system at a balanced rotor's equilibrium, and the augmented
right-hand side itself against f, J and differences in the speed on the rotor corpus."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
import scipy.linalg
from numpy.testing import assert_allclose

from oilwhirl import Controller, SimulationError, find_equilibrium, linearize, paper_case, simulate
from oilwhirl.solvers.variational import integrate_variational
from oilwhirl.systems.rigid import system_for
from oilwhirl.systems.variational import augmented_size
from real_rotors import REAL_ROTORS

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


@pytest.mark.parametrize("name", ["paper", "jeffcott-paper", "beam-example", "tilting-offset",
                                  "beam-one-actuator"])
def test_variational_right_hand_side_is_f_j_phi_and_the_speed_derivative(name) -> None:  # type: ignore[no-untyped-def]
    """The augmented right-hand side, which for fewer than BLAS_FROM states uses its own
    output as scratch (J in Phi's block, f_w in s's), is (f, J Phi, J s + df/d omega0,
    tr J) at random Phi and s: against the system's own f and J (products to rounding,
    1e-13) and against central differences of f in the starting speed (1e-6, the
    differences' truncation and rounding). The rigid rotor and the tilting one are below
    BLAS_FROM states, the beam at and above it (its BLAS product)."""
    case = CASE if name == "paper" else REAL_ROTORS[name]
    rotor = system_for(case)
    speed, t = 700.0, 3.1e-3
    equations, variational = rotor.equations(), rotor.variational(with_jacobian=False)
    n = rotor.size
    rng = np.random.default_rng(7)
    q = rotor.static_state(find_equilibrium(case, speed))
    q = q * (1.0 + 0.1 * rng.standard_normal(q.size))  # off equilibrium, in the film
    x = np.concatenate([q, 1e-3 * speed * np.abs(q).max() * rng.standard_normal(q.size)])
    phi, s = rng.standard_normal((n, n)), rng.standard_normal(n)
    y = np.concatenate([x, phi.ravel(), s, [0.0]])
    p = rotor.parameters(speed)
    out = np.empty(augmented_size(n))
    assert variational.rhs(t, y, p, out) == 0
    f, jac, dfdt = np.empty(n), np.empty((n, n)), np.empty(n)
    assert equations.rhs(t, x, p, f) == 0
    assert equations.jacobian(t, x, p, jac, dfdt) == 0
    step = 1e-4 * speed
    f_hi, f_lo = np.empty(n), np.empty(n)
    equations.rhs(t, x, rotor.parameters(speed + step), f_hi)
    equations.rhs(t, x, rotor.parameters(speed - step), f_lo)
    f_w = (f_hi - f_lo) / (2 * step)
    assert_allclose(out[:n], f, rtol=0, atol=0)
    assert_allclose(out[n:n + n * n].reshape(n, n), jac @ phi, rtol=1e-13,
                    atol=1e-13 * np.abs(jac).max() * np.abs(phi).max())
    assert_allclose(out[n + n * n:2 * n + n * n], jac @ s + f_w, rtol=1e-6,
                    atol=1e-6 * np.abs(jac @ s + f_w).max())
    assert out[-1] == pytest.approx(np.trace(jac), rel=1e-14)


def test_auto_races_rodas4_where_the_explicit_method_runs_out() -> None:
    """``monodromy("auto")`` past the explicit method's budget: rodas4 races it over the
    arc it covered in a quarter of its steps and takes the period only if it wins. The
    paper's rotor at 733 rad/s, given a budget of 100 dp5 steps (it needs 401): rodas4
    needs more steps than dp5 there, so dp5 integrates the period, the same integration
    as dp5 alone (to the bit). In oil a thousand times as viscous the film's damping on
    0.78 kg makes the orbit stiff (dp5 32 000 steps, rodas4 1 000): rodas4 takes it."""
    from oilwhirl.analyses.linear import linear_unbalance_response  # noqa: PLC0415
    from oilwhirl.analyses.periodic import ShootingProblem  # noqa: PLC0415
    from oilwhirl.solvers.variational import integrate_system, monodromy  # noqa: PLC0415

    w = 733.0
    period = 2 * np.pi / w
    case = paper_case()
    system = system_for(case)
    x0 = linear_unbalance_response(case, w)
    alone = integrate_system(system, w, x0, period, method="dp5", rtol=1e-9, atol=1e-9)
    raced = monodromy(system, w, x0, period, "auto", 1e-9, 1e-9, explicit_steps=100)
    assert raced.method == "dp5"
    assert raced.steps == alone.steps > 100
    assert np.array_equal(raced.phi, alone.phi)
    viscous = case.replace_path("bearing.viscosity", "4 Pa*s")
    stiff = system_for(viscous)
    v = monodromy(stiff, w, linear_unbalance_response(viscous, w), period, "auto", 1e-9,
                  1e-9)
    assert v.method == "rodas4"
    assert v.steps < 2000
    # A shooting whose explicit method won the race gives it twice its steps next time.
    problem = ShootingProblem(system, w, case=case, rtol=1e-9, atol=1e-9)
    problem.explicit_steps = 100
    problem.integrate(w, x0)
    assert problem.method == "auto"
    assert problem.explicit_steps == 2 * (alone.steps + alone.rejected_steps)
