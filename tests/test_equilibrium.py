"""Static equilibrium, eqs. (14)–(15), and its locus vs speed (Fig. 4)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from numpy.testing import assert_allclose

from oilwhirl import (
    Controller,
    EquilibriumError,
    InputError,
    equilibrium_locus,
    film_force,
    find_equilibrium,
    linearize,
    paper_case,
)
from real_rotors import BEAM_ROTORS


@pytest.mark.parametrize(("speed", "y", "z", "eps"), [
    (314.0, 0.1199, -0.0187, 0.1213),
    (733.0, 0.0533, -0.0036, 0.0534),
])
def test_physics_md_check_values(paper, speed, y, z, eps) -> None:  # type: ignore[no-untyped-def]
    """PHYSICS.md check values (independent model, 4 decimals): (y, z)/c and eps."""
    eq = find_equilibrium(paper, speed)
    c = paper.bearing.radial_clearance
    assert_allclose(eq.journal_position / c, [y, z], atol=5e-5)
    assert eq.eccentricity_ratio == pytest.approx(eps, abs=5e-5)


def test_force_balance_eq_14(other) -> None:  # type: ignore[no-untyped-def]
    """2 f_B + f_G = 0 with the film force evaluated independently."""
    for w in (20.0, 400.0, 9000.0):
        eq = find_equilibrium(other, w)
        f = film_force(other.bearing, w, eq.relative_position).on_journal
        weight = other.rotor.mass * other.gravity
        assert_allclose(2 * f + [0.0, -weight], 0.0, atol=1e-11 * weight)


def test_textbook_closed_forms(other) -> None:  # type: ignore[no-untyped-def]
    """Attitude angle and load of the model's textbook closed form, at three speeds.

    Short bearing, Ocvirk (Friswell et al., *Dynamics of Rotating Machines*, 2010,
    Section 5.5): tan(phi) = pi sqrt(1-e^2)/(4e),
    W = eta w R L^3/(4 c^2) e sqrt(16 e^2 + pi^2 (1-e^2)) / (1-e^2)^2.
    Long bearing, half-Sommerfeld (Hamrock, Schmid & Jacobson, *Fundamentals of Fluid
    Film Lubrication*, 2004, ch. 10): tan(phi) = pi sqrt(1-e^2)/(2e),
    W = 6 eta w R^3 L e sqrt(pi^2 (1-e^2) + 4 e^2) / (c^2 (2+e^2)(1-e^2))."""
    b = other.bearing
    if b.model == "finite":
        pytest.skip("the finite film has no closed form: tests/test_finite_film.py checks "
                    "it against the modal and two-dimensional solutions")
    c = b.radial_clearance
    for w in (50.0, 700.0, 5000.0):
        eq = find_equilibrium(other, w)
        e = eq.eccentricity_ratio
        s = 1 - e * e
        if b.model == "short":
            phi = math.degrees(math.atan2(math.pi * math.sqrt(s), 4 * e))
            load = (b.viscosity * w * b.bore_radius * b.length**3 / (4 * c**2)
                    * e * math.sqrt(16 * e * e + math.pi**2 * s) / s**2)
        else:
            phi = math.degrees(math.atan2(math.pi * math.sqrt(s), 2 * e))
            load = (6 * b.viscosity * w * b.bore_radius**3 * b.length * e
                    * math.sqrt(math.pi**2 * s + 4 * e * e) / (c**2 * (2 + e * e) * s))
        assert eq.attitude_angle_deg == pytest.approx(phi, abs=1e-9)
        assert load == pytest.approx(0.5 * other.rotor.mass * other.gravity, rel=1e-12)


def test_newton_from_a_poor_start_converges_quadratically(paper) -> None:
    """Newton-Raphson of eq. (14) started far from the root reaches the closed form."""
    ref = find_equilibrium(paper, 733.0)
    c = paper.bearing.radial_clearance
    eq = find_equilibrium(paper, 733.0, initial=[0.4 * c, 0.3 * c])
    assert_allclose(eq.relative_position, ref.relative_position, rtol=1e-12)
    assert 3 <= eq.iterations <= 12
    assert eq.residual < 1e-12


@pytest.mark.parametrize("kp", [0.5, 1.0, 5.0, 20.0])
def test_p_control_scaling_eq_15(paper, kp) -> None:  # type: ignore[no-untyped-def]
    """Eq. (15): the film sees (1 + kp) q_J, so q_eq(kp) = q_eq(0)/(1 + kp), q_B = -kp q_J."""
    free = find_equilibrium(paper, 500.0)
    eq = find_equilibrium(paper.with_control(Controller.p(kp)), 500.0)
    assert_allclose(eq.journal_position, free.journal_position / (1 + kp), rtol=1e-13)
    assert_allclose(eq.shell_position, -kp * eq.journal_position, rtol=1e-13)
    assert_allclose(eq.relative_position, free.relative_position, rtol=1e-13)
    pd = find_equilibrium(paper.with_control(Controller.pd(kp, 1.0)), 500.0)
    assert_allclose(pd.journal_position, eq.journal_position, rtol=0, atol=0)


def test_locus_from_10_to_10000_rad_s(paper) -> None:
    """Fig. 4: the journal approaches the shell centre as speed rises, never reaching it;
    it sits to the +y side and below the centre (PHYSICS.md)."""
    speeds = np.geomspace(10, 10_000, 400)
    loc = equilibrium_locus(paper, speeds)
    r = np.hypot(*loc.journal_positions.T)
    assert np.all(np.diff(r) < 0)
    assert np.all(r > 0)
    assert np.all(loc.journal_positions[:, 0] > 0)
    assert np.all(loc.journal_positions[:, 1] < 0)
    assert np.all(np.diff(loc.attitude_angles_deg) > 0)   # tends to 90 deg
    assert loc.attitude_angles_deg[-1] < 90.0
    kp = equilibrium_locus(paper.with_control(Controller.p(2.0)), speeds)
    assert_allclose(kp.journal_positions, loc.journal_positions / 3, rtol=1e-13)


def test_bad_speeds_and_impossible_equilibria(paper) -> None:
    for bad in (0.0, -1.0, float("nan"), float("inf")):
        with pytest.raises(InputError, match="speed"):
            find_equilibrium(paper, bad)
    with pytest.raises(EquilibriumError, match="cannot carry"):
        find_equilibrium(paper, 1e-25)
    # A slow but possible equilibrium converges, with the journal close to the shell.
    assert 1 - find_equilibrium(paper, 1e-9).eccentricity_ratio < 1e-5


def test_zero_gravity_sits_at_the_centre(paper) -> None:
    eq = find_equilibrium(replace(paper, gravity=0.0), 300.0)
    assert eq.eccentricity_ratio == 0.0
    assert eq.attitude_angle_deg is None


@pytest.mark.parametrize("case", [paper_case(),
                                  paper_case().with_control(Controller.pd(5.0, 1.0)),
                                  paper_case().replace_path("bearing.model", "long")])
def test_batched_equilibria_and_state_matrices_match_the_single_ones(case) -> None:  # type: ignore[no-untyped-def]
    """The compiled batch (each Newton started from the previous speed's solution) gives
    find_equilibrium's relative positions and linearize's state matrices over a sweep,
    to 1e-13 of the clearance and of the largest entry, in any speed order."""
    from oilwhirl.analyses.equilibrium import equilibria_over_speeds  # noqa: PLC0415
    from oilwhirl.analyses.linear import state_matrices_over_speeds  # noqa: PLC0415

    speeds = np.r_[np.geomspace(10.0, 10_000.0, 40), [733.0, 50.0, 5000.0]]
    c = case.bearing.radial_clearance
    d = equilibria_over_speeds(case, speeds)
    a = state_matrices_over_speeds(case, speeds)
    for k, w in enumerate(speeds):
        assert np.abs(d[k] - find_equilibrium(case, float(w)).relative_position).max() < 1e-13 * c
        ref = linearize(case, float(w)).state_matrix
        assert np.abs(a[k] - ref).max() < 1e-13 * np.abs(ref).max()


def test_the_json_names_the_film_of_every_rotor(corpus) -> None:  # type: ignore[no-untyped-def]
    """Each equilibrium's JSON says what carries the journal: the rigid rotor's two
    identical bearings in ``film``, a rotor with a list of bearings in each entry of
    ``bearings`` (a linear support as ``model = "linear"`` alone)."""
    for case in corpus.values():
        film = find_equilibrium(case, 733.0).as_dict()["film"]
        assert film == {"model": case.bearing.model, "cavitation": case.bearing.cavitation,
                        "grooves": 0}
    beam = BEAM_ROTORS["beam-linear-support"]
    entries = find_equilibrium(beam, 733.0).as_dict()["bearings"]
    assert [e["model"] for e in entries] == [b.model for b in beam.bearings]
    for e, b in zip(entries, beam.bearings, strict=True):
        assert ("cavitation" in e) == b.is_film
