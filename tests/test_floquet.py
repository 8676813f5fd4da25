"""Floquet stability of the periodic unbalance response (a first piece of issue 10):
closed forms, and direct integration confirming what the multipliers say."""

from __future__ import annotations

import json
from dataclasses import replace
from typing import Any

import numpy as np
import pytest
from numpy.testing import assert_allclose

from oilwhirl import (
    Case,
    Controller,
    InputError,
    linearize,
    paper_case,
    simulate,
)
from oilwhirl.analyses.floquet import floquet
from oilwhirl.cli import main

CASE = paper_case()
C = CASE.bearing.radial_clearance


def test_lti_case_multipliers_are_exp_lambda_t() -> None:
    """A balanced rotor: the periodic 'response' is the equilibrium and the multipliers
    are exp(lambda T) of eq. (21)'s eigenvalues (an independent code path), to 1e-7."""
    case = replace(CASE, rotor=replace(CASE.rotor, unbalance_eccentricity=0.0))
    f = floquet(case, 600.0, rtol=1e-12, atol=1e-12)
    lam = linearize(case, 600.0).eigenvalues
    expected = np.exp(lam * f.period)
    assert_allclose(np.sort_complex(f.multipliers), np.sort_complex(expected), rtol=1e-7,
                    atol=1e-12)
    assert f.shooting_residual < 1e-9


def test_pd_controller_pole_multiplier() -> None:
    """Under PD the controller's double pole -(1 + kp)/kd gives two multipliers
    exp(-(1 + kp) T / kd) (here exp(-6 T) = 0.9499 at 733 rad/s)."""
    f = floquet(CASE, 733.0, control=Controller.pd(5.0, 1.0))
    near = f.multipliers[np.argsort(np.abs(f.multipliers - np.exp(-6.0 * f.period)))[:2]]
    assert_allclose(near, np.exp(-6.0 * f.period), rtol=1e-5)
    assert f.stable


def _distance_after(f, periods: int, kick: float) -> float:  # type: ignore[no-untyped-def]
    """|x - orbit| / c after ``periods`` revolutions of direct integration from the orbit
    plus a small kick along y (the orbit is periodic: compare at whole periods)."""
    x0 = f.initial_state + np.array([kick * C, 0.0, 0.0, 0.0])
    sim = simulate(f.case, f.speed, t_end=periods * f.period, initial=x0, rtol=1e-10,
                   atol=1e-10, output_dt=f.period)
    return float(np.hypot(*(sim.journal_position[-1] - f.initial_state[:2])) / C)


def test_direct_integration_agrees_with_the_multipliers() -> None:
    """314 rad/s: stable (|mu| = 0.53), a kick of 1e-4 c decays; 733 rad/s: unstable
    through a multiplier below -1 (period doubling, the paper's Figs. 9-10), the kick
    grows. Checked on both sides of the loss of stability."""
    stable, unstable = floquet(CASE, 314.0), floquet(CASE, 733.0)
    assert stable.stable
    assert not unstable.stable
    assert unstable.multipliers[0].real < -1.0
    assert abs(unstable.multipliers[0].imag) < 1e-12
    assert _distance_after(stable, 20, 1e-4) < 1e-4 * 0.6**20 * 10
    assert _distance_after(unstable, 60, 1e-6) > 1e-6 * 1.05**60 * 0.1


def test_period_doubling_speed_is_bracketed_by_direct_integration() -> None:
    """The largest multiplier crosses -1 between 500 and 733 rad/s; direct integration
    around the speed Floquet finds decays just below and grows just above it."""
    from scipy.optimize import brentq  # noqa: PLC0415

    w_pd = brentq(lambda w: floquet(CASE, w).multipliers[0].real + 1.0, 500.0, 733.0,
                  xtol=0.01)
    below, above = floquet(CASE, w_pd - 30.0), floquet(CASE, w_pd + 30.0)
    assert below.stable
    assert not above.stable
    assert _distance_after(below, 80, 1e-6) < 1e-6
    assert _distance_after(above, 80, 1e-6) > 1e-6


def test_cli_floquet_keys(capsys) -> None:  # type: ignore[no-untyped-def]
    assert main(["floquet", "--speed", "733", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    for key in ("multipliers", "max_multiplier_modulus", "stable", "max_eccentricity_ratio",
                "max_journal_displacement", "period", "shooting_residual",
                "multiplier_check"):
        assert key in d
    assert d["stable"] is False
    assert d["max_multiplier_modulus"] > 1.0


@pytest.mark.slow
def test_both_integrators_give_the_same_multipliers() -> None:
    """dp5 (what "auto" takes here) and rodas4 with the augmented Jacobian: an
    independent path through the engine, the same orbit and multipliers to 1e-7."""
    a = floquet(CASE, 500.0, method="dp5")
    b = floquet(CASE, 500.0, method="rodas4")
    assert_allclose(a.multipliers, b.multipliers, rtol=0, atol=1e-7)
    assert_allclose(a.initial_state[:2], b.initial_state[:2], rtol=0, atol=1e-9 * C)


def test_cli_floquet_plot(capsys, tmp_path) -> None:  # type: ignore[no-untyped-def]
    png = tmp_path / "fq.png"
    assert main(["floquet", "--speed", "314", "--plot", str(png)]) == 0
    out, err = capsys.readouterr()
    assert "stable" in out
    # nothing but the compile notice of a process with an empty numba cache
    assert [line for line in err.splitlines() if "compiling numerical kernels" not in line] == []
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_multiple_shooting_gives_the_same_orbit_and_bifurcation() -> None:
    """Multiple shooting (2, 4 and 8 arcs, each started on the linearised response at its
    phase) finds the orbit and multipliers of single shooting (to 1e-8: the arcs'
    integration errors compound differently), and the period doubling located by Brent
    on either moves by less than 1e-5 rad/s between 1 and 4 arcs."""
    from scipy.optimize import brentq  # noqa: PLC0415

    one = floquet(CASE, 733.0)
    c = CASE.bearing.radial_clearance
    for n in (2, 4, 8):
        many = floquet(CASE, 733.0, segments=n)
        assert np.abs(many.initial_state[:2] - one.initial_state[:2]).max() < 1e-8 * c
        np.testing.assert_allclose(many.multipliers, one.multipliers, atol=1e-8)
        assert many.shooting_residual < 1e-9
    w = [brentq(lambda s, n=n: floquet(CASE, s, segments=n).multipliers[0].real + 1.0,
                680.0, 700.0, xtol=1e-7) for n in (1, 4)]
    assert abs(w[0] - w[1]) < 1e-5
    with pytest.raises(InputError, match="segments"):
        floquet(CASE, 733.0, segments=0)


@pytest.mark.slow
def test_shooting_converges_on_the_corpus_of_rotors(corpus: dict[str, Case]) -> None:
    """Every rotor of the corpus (heavy and light, short and long bearings, small and
    large clearances) under no law, P and PD, on a grid of speeds: the damped Newton
    (iterates kept inside the clearance, a start drawn inside it, multiple shooting when
    one arc is too sensitive) converges, with Liouville's check of the monodromy matrix;
    where it does not, it says so as a convergence failure, never as a contact."""
    laws = (Controller.none(), Controller.p(1.0), Controller.pd(5.0, 1e-3))
    for name, case in corpus.items():
        for speed in (300.0, 600.0, 900.0, 1200.0, 1500.0):
            for law in laws:
                result = floquet(case, speed, control=law)
                assert result.shooting_residual < 1e-9, (name, speed, law.law)
                assert result.multiplier_check < 1e-6
                assert result.max_eccentricity_ratio < 1.0


@pytest.mark.parametrize(("law", "start", "speed"), [(Controller.p(1.0), 900.0, 1200.0),
                                                     (Controller.pd(5.0, 1e-3), 1200.0,
                                                      1500.0)], ids=["p", "pd"])
def test_an_orbit_no_start_reaches_is_followed_from_a_nearby_speed(
        corpus: dict[str, Case], law: Controller, start: float, speed: float) -> None:
    """The long film's rotor of the corpus (100 kg, L/D 2.4) under P at 1200 rad/s and
    under PD at 1500 rad/s: neither the linearised start nor multiple shooting from it
    converges (issue 17, item 1: "a start that is valid where the linear response is
    not"), but the forced branch passes through both speeds. floquet follows the orbit
    from a speed where the start converges and finds the branch's orbit: the same one
    that a shooting started on the branch's nearest point converges to."""
    from oilwhirl import continue_periodic  # noqa: PLC0415

    case = corpus["long"].with_control(law)
    found = floquet(case, speed)
    branch = continue_periodic(case, start, speed + 100.0)
    nearest = int(np.argmin(np.abs(branch.speeds - speed)))
    assert abs(branch.speeds[nearest] - speed) < 5.0
    reference = floquet(case, speed, initial=branch.states[nearest])
    scale = np.abs(reference.initial_state).max()
    assert np.abs(found.initial_state - reference.initial_state).max() < 1e-9 * scale
    assert np.abs(found.multipliers - reference.multipliers).max() < 1e-8


def _scipy_multipliers(rhs_of: Any, monodromy: Any, case: Case, speed: float,
                       x0: np.ndarray, period: float) -> np.ndarray:
    """Floquet multipliers computed independently of oilwhirl's kernels: the monodromy
    matrix by central differences of trajectories that scipy's DOP853 integrates at
    rtol 1e-13 on the literal right-hand side of conftest (eqs. 2, 7-12). At rtol 1e-12
    the integration's own error, over the difference step, reached 1.2e-6 of the
    multipliers (the L/D = 1 Reynolds rotor at 1000 rad/s: a table rebuilt with entries
    2e-13 apart moved this reference from 8e-8 to 1.2e-6 off oilwhirl's, which did not
    move); at 1e-13 it is 6e-8."""
    law = case.control
    rhs = rhs_of(case, speed, law.kp, law.kd)
    c = case.bearing.radial_clearance
    scale = np.array([c, c, c * speed, c * speed])
    phi = monodromy(rhs, x0, period, 1e-5 * scale, rtol=1e-13, atol=1e-15 * scale,
                    first_step=period / 2000, max_step=period / 40)
    mu = np.linalg.eigvals(phi)
    return mu[np.lexsort((np.angle(mu), -np.abs(mu)))]


@pytest.mark.slow
def test_multipliers_on_the_corpus_against_scipy(corpus: dict[str, Case],
                                                 literal_rotor_rhs: Any,
                                                 monodromy_by_differences: Any) -> None:
    """Issue 17, item 1: at two speeds per rotor of the corpus, the multipliers of
    oilwhirl's shooting (its own variational equations) agree with the independent
    scipy computation above to 1e-6 (central differences of 1e-5 of the state's scale
    leave about 1e-9 of truncation and 1e-7 of rounding)."""
    for name, case in corpus.items():
        for speed in (500.0, 1000.0):
            result = floquet(case, speed)
            mu = result.multipliers[np.lexsort((np.angle(result.multipliers),
                                                -np.abs(result.multipliers)))]
            ref = _scipy_multipliers(literal_rotor_rhs, monodromy_by_differences, case, speed,
                                     result.initial_state,
                                     result.period)
            assert np.abs(mu - ref).max() < 1e-6, (name, speed, mu, ref)
