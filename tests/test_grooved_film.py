"""Bearings with axial grooves in the rotor's dynamics (issue 19: "bearings with axial
grooves (number, positions, widths...)" in every analysis): the Reynolds condition's
film with its grooves fixed in the bearing, tabulated over e/c, the direction of the
line of centres and the direction of the squeeze, against the direct solver of
``oilwhirl bearing`` and against an integration apart from oilwhirl's kernels.

The table of a geometry takes 8-15 s to build once (12 352 solves); the tests that
need it are in the slow tier and share it through the disk cache."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import solve_ivp

from oilwhirl import (
    Bearing,
    Case,
    Controller,
    FiniteFilm,
    InputError,
    bearing_state,
    find_equilibrium,
    floquet,
    hopf_point,
    linearize,
    paper_case,
)
from oilwhirl.films import reynolds_table, tabulated_reynolds
from oilwhirl.films.finite import LOAD_ANGLE, even_grooves
from oilwhirl.films.force import film_block, reynolds_entries
from oilwhirl.model.casefile import case_to_toml, load_case

GROOVED = replace(paper_case(), bearing=Bearing(model="finite", cavitation="reynolds",
                                                grooves=2, groove_angle=0.0),
                  name="paper rotor, two-axial-groove bearings")
"""The paper's rotor in two-axial-groove bearings, 20 degree grooves at the horizontal
split (the classical design of Lund and Thomsen's tables)."""


def _direct_film(case: Case = GROOVED) -> FiniteFilm:
    """The same grooves for ``oilwhirl bearing``'s direct solve, which places them from
    the load line (-z) and solves on the table's grid."""
    b = case.bearing
    return FiniteFilm(condition="reynolds", grid=reynolds_table.GRID, grooves=2,
                      groove_width=b.groove_width, groove_angle=b.groove_angle - LOAD_ANGLE)


def _load() -> float:
    return float(np.hypot(*GROOVED.static_load_per_bearing))


def _table_against_direct(bearing: Bearing, block: np.ndarray, seed: int, count: int
                          ) -> list[tuple[tuple[float, float, float], np.ndarray, float]]:
    """The table's force against direct solves of ``bearing``'s grooves on its grid at
    ``count`` random (e/c <= 0.95, phi, psi): each point, its direct ``G`` and the
    table's error over the largest component."""
    ld = bearing.length / (2.0 * bearing.bore_radius)
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(count):
        eps, phi, psi = (rng.uniform(0.0, 0.95), rng.uniform(-math.pi, math.pi),
                         rng.uniform(-math.pi, math.pi))
        direct = reynolds_table.unit_squeeze_force(ld, eps, psi, grooves=bearing.groove_list,
                                                   phi=phi)
        table = tabulated_reynolds.reynolds_force(block, 0, eps, 0.5 * math.sin(psi),
                                                  -0.5 * math.cos(psi), 0.0, phi)[:2]
        error = float(np.abs(np.array(table) - direct).max() / np.abs(direct).max())
        out.append(((eps, phi, psi), direct, error))
    return out


@pytest.mark.parametrize(("count", "width_deg"), [(0, 0.0), (1, 15.0), (2, 20.0), (3, 30.0)])
def test_mirror_image_that_the_tables_are_built_on(count: int, width_deg: float) -> None:
    """The symmetry that halves a table's solves (``reynolds_table._grooved_row``,
    ``_plain_row``): evenly spaced grooves of one width, like a plain bearing, are their
    own mirror image in the first groove's centre (the line of centres), which takes the
    line of centres from phi to -phi and the squeeze from psi to pi - psi, so
    ``G(eps, -phi, pi - psi) = (G_n, -G_t)(eps, phi, psi)``. A theorem of the
    discretisation (the grid starts at the mirror's axis), so to rounding: 1e-12."""
    grooves = even_grooves(count, 0.0, math.radians(width_deg))
    rng = np.random.default_rng(count)
    for _ in range(4):
        eps, phi, psi = (rng.uniform(0.02, 0.97), rng.uniform(0.0, 2 * math.pi),
                         rng.uniform(-math.pi, math.pi))
        if not grooves:
            phi = 0.0
        one = reynolds_table.unit_squeeze_force(0.5, eps, psi, grooves=grooves, phi=phi)
        image = reynolds_table.unit_squeeze_force(0.5, eps, math.pi - psi, grooves=grooves,
                                                  phi=-phi)
        assert_allclose(image * [1.0, -1.0], one, rtol=0, atol=1e-12 * np.abs(one).max())


@pytest.mark.slow
def test_grooved_table_against_direct_solves() -> None:
    """The table over (e/c, direction of the line of centres, direction of the squeeze)
    against direct solves on its own grid at random points: 3e-3 of the force, the
    median 3e-4 (observed 2.5e-3 and 1.8e-4; the plain bearing's table: 2e-3, 2e-4),
    and periodic with the grooves' spacing."""
    b = GROOVED.bearing
    block = film_block(b)
    errors = [error for _point, _direct, error in _table_against_direct(b, block, 5, 40)]
    assert max(errors) < 3e-3
    assert float(np.median(errors)) < 3e-4
    one = tabulated_reynolds.reynolds_force(block, 0, 0.4, 0.1, -0.3, 300.0, 0.3)
    turned = tabulated_reynolds.reynolds_force(block, 0, 0.4, 0.1, -0.3, 300.0,
                                               0.3 + math.pi)
    np.testing.assert_allclose(turned, one, rtol=1e-12, atol=1e-12 * abs(one[0]))


@pytest.mark.slow
def test_grooved_jacobian_is_the_derivative_of_its_force() -> None:
    """The analytic derivatives (with the term of the line of centres' direction, which
    a plain bearing does not have) against central differences of the interpolated
    force in position and velocity: 1e-6 of the largest entry."""
    b = GROOVED.bearing
    k0, c, block = b.film_coefficient, b.radial_clearance, film_block(b)
    x0 = np.array([0.31 * c, -0.42 * c, 0.7 * c, -0.4 * c])
    omega = 600.0
    out = reynolds_entries(*x0, omega, k0, c, block, 0)
    analytic = np.array([[out[2], out[3], out[6], out[7]], [out[4], out[5], out[8], out[9]]])
    fd = np.empty((2, 4))
    for j in range(4):
        h = 1e-6 * c
        up, down = x0.copy(), x0.copy()
        up[j] += h
        down[j] -= h
        fp = np.array(reynolds_entries(*up, omega, k0, c, block, 0)[:2])
        fm = np.array(reynolds_entries(*down, omega, k0, c, block, 0)[:2])
        fd[:, j] = (fp - fm) / (2 * h)
    assert np.abs(analytic - fd).max() < 1e-6 * np.abs(fd).max()


@pytest.mark.slow
@pytest.mark.parametrize(("speed", "angle", "k_tol"), [
    (314.0, 0.0, 1e-3), (733.0, 0.0, 1e-3), (1500.0, 0.0, 1e-3), (733.0, 0.3, 5e-3)])
def test_grooved_statics_against_direct_solves(speed: float, angle: float,
                                               k_tol: float) -> None:
    """Equilibrium and the film's stiffness and damping in the kernels (the table)
    against oilwhirl bearing's direct solve of the same grooves on the same grid: e/c to
    3e-4, the attitude to 0.01 deg, K to 1e-3 and C to 8e-3 of their largest entries
    (observed 1.1e-4, 0.003 deg, 2.8e-4 and 5.8e-3; the plain table's bounds 2e-4, 1e-3,
    5e-3: C is the table's derivative across the squeeze direction). Grooves turned off
    the horizontal split (0.3 rad) read the same table from their angle: their K to 5e-3
    (observed 3.2e-3; over angles 0-1 rad 1e-4 to 3.2e-3, where the equilibrium falls
    between the table's nodes in phi; a table built for those grooves alone, as before
    the tables were shared, gave 4.7e-3)."""
    case = replace(GROOVED, bearing=replace(GROOVED.bearing, groove_angle=angle))
    lm = linearize(case, speed)
    st = bearing_state(case.bearing, speed, load=_load(), film=_direct_film(case))
    eq = lm.equilibrium
    assert eq.eccentricity_ratio == pytest.approx(st.eccentricity_ratio, rel=3e-4)
    assert eq.attitude_angle_deg == pytest.approx(st.attitude_angle_deg, abs=0.01)
    k, c = np.asarray(st.stiffness), np.asarray(st.damping)
    assert np.abs(lm.film_stiffness - k).max() < k_tol * np.abs(k).max()
    assert np.abs(lm.film_damping - c).max() < 8e-3 * np.abs(c).max()


@pytest.mark.slow
def test_grooved_threshold_against_the_direct_linear_analysis(threshold_against_direct  # type: ignore[no-untyped-def]
                                                              ) -> None:
    """The stability threshold of the kernels against the eigenvalues assembled from
    oilwhirl bearing's direct equilibrium, K and C at the speed found: the growth rate
    there is 0 to 1e-3 of the whirl frequency; the Hopf point is that threshold."""
    w, growth = threshold_against_direct(GROOVED, np.linspace(600.0, 2500.0, 60),
                                         _direct_film())
    assert growth < 1e-3
    assert hopf_point(GROOVED).hopf_speed == pytest.approx(w, rel=1e-6)


@pytest.mark.slow
@pytest.mark.parametrize("law", [Controller.none(), Controller.p(1.0)], ids=["none", "p"])
def test_grooved_transient_against_scipy(law: Controller, transient_against_scipy) -> None:  # type: ignore[no-untyped-def]
    """The transient at 1300 rad/s (above the grooved film's Hopf point) with the film
    force from oilwhirl.film_force, integrated by scipy apart from oilwhirl's kernels:
    1e-6 c after 0.02 s."""
    case = GROOVED.with_control(law)
    assert transient_against_scipy(case, 1300.0) < 1e-6 * case.bearing.radial_clearance


@pytest.mark.slow
@pytest.mark.parametrize("law", [Controller.none(), Controller.pd(4.0, 2e-4)],
                         ids=["none", "pd"])
def test_grooved_floquet_multipliers_against_differences_of_the_flow(law: Controller
                                                                     ) -> None:
    """The unbalance response's multipliers from oilwhirl's variational equations
    against central differences of trajectories that scipy's DOP853 integrates on the
    same right-hand side (its own step control, no variational equations): 1e-6."""
    case = GROOVED.with_control(law)
    result = floquet(case, 733.0)
    assert result.shooting_residual < 1e-9
    from oilwhirl.systems.rigid import system_for  # noqa: PLC0415

    system = system_for(case)
    rhs, p = system.equations().rhs, system.parameters(733.0)

    def f(t: float, y: np.ndarray) -> np.ndarray:
        out = np.empty(4)
        rhs(t, np.ascontiguousarray(y), p, out)
        return out

    c = case.bearing.radial_clearance
    scale = np.array([c, c, c * 733.0, c * 733.0])
    phi = np.empty((4, 4))
    for j in range(4):
        h = 1e-5 * scale[j]
        ends = []
        for sign in (1.0, -1.0):
            y0 = result.initial_state.copy()
            y0[j] += sign * h
            sol = solve_ivp(f, (0.0, result.period), y0, method="DOP853", rtol=1e-12,
                            atol=1e-14 * scale)
            ends.append(sol.y[:, -1])
        phi[:, j] = (ends[0] - ends[1]) / (2 * h)
    ref = np.linalg.eigvals(phi)
    mu = result.multipliers
    assert np.abs(np.sort_complex(mu) - np.sort_complex(ref)).max() < 1e-6


@pytest.mark.slow
def test_grooves_lower_the_papers_threshold() -> None:
    """What the grooves do to the paper's rotor at its L/D = 0.5 (README): the film of a
    plain bearing under the Reynolds condition loses stability at a higher speed, through
    a subcritical Hopf point; with grooves at the horizontal split, lower and
    supercritical (a small whirl grows from it)."""
    plain = hopf_point(replace(GROOVED, bearing=replace(GROOVED.bearing, grooves=0)))
    grooved = hopf_point(GROOVED)
    assert grooved.hopf_speed < 0.85 * plain.hopf_speed
    assert grooved.first_lyapunov_coefficient < 0.0 < plain.first_lyapunov_coefficient
    eq = find_equilibrium(GROOVED, grooved.hopf_speed)
    assert 0.0 < eq.eccentricity_ratio < 0.1


@pytest.mark.slow
def test_the_equilibriums_json_names_the_grooves(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """``oilwhirl equilibrium --json`` on a grooved case file, in a real process: its
    ``film`` says which film carries the journal, grooves and their angles included
    (a plain and a grooved bearing of one model gave the same keys before)."""
    (tmp_path / "g.toml").write_text(case_to_toml(GROOVED))
    run = subprocess.run([sys.executable, "-m", "oilwhirl", "equilibrium", "--speed", "733",
                          "--case", "g.toml", "--json"], cwd=tmp_path, text=True,
                         capture_output=True, timeout=600, check=False)
    assert run.returncode == 0, run.stderr
    film = json.loads(run.stdout)["film"]
    assert film == {"model": "finite", "cavitation": "reynolds", "grooves": 2,
                    "groove_angle_deg": 0.0,
                    "groove_width_deg": pytest.approx(20.0, rel=1e-14)}


def test_a_grooved_case_file_reads_back() -> None:
    """The keys in a case file, written back by ``case_to_toml`` (and commented out for
    a plain bearing, as ``oilwhirl init`` writes them)."""
    text = case_to_toml(GROOVED)
    assert "\ngrooves = 2" in text
    assert 'groove_width = "20 deg"' in text
    assert "# grooves = 0" in case_to_toml(paper_case())


def test_a_grooved_case_file_round_trips(tmp_path) -> None:  # type: ignore[no-untyped-def]
    path = tmp_path / "g.toml"
    path.write_text(case_to_toml(GROOVED))
    back = load_case(str(path))
    assert back.bearing.grooves == 2
    for read, written in zip(back.bearing.groove_list, GROOVED.bearing.groove_list,
                             strict=True):  # "20 deg" reads back to the last bit or two
        assert (read.angle, read.width) == pytest.approx((written.angle, written.width),
                                                         rel=1e-15, abs=1e-15)
    assert np.array_equal(film_block(back.bearing), film_block(GROOVED.bearing))


@pytest.mark.parametrize(("text", "message"), [
    ('[bearing]\ngrooves = 2\n', "bearing.grooves need model = 'finite' and cavitation = "
                                  "'reynolds'"),
    ('[bearing]\nmodel = "finite"\ngrooves = 2\n', "bearing.grooves need model"),
    ('[bearing]\nmodel = "finite"\ncavitation = "reynolds"\ngrooves = 2.5\n',
     "bearing.grooves must be a whole number from 0 to 8"),
    ('[bearing]\nmodel = "finite"\ncavitation = "reynolds"\ngrooves = 9\n',
     "bearing.grooves must be a whole number from 0 to 8"),
    ('[bearing]\nmodel = "finite"\ncavitation = "reynolds"\ngrooves = 2\n'
     'groove_width = "200 deg"\n', "bearing.groove_width: 2 grooves 200 deg wide overlap"),
    ('[bearing]\nmodel = "finite"\ncavitation = "reynolds"\ngrooves = 2\n'
     'groove_width = "1 deg"\n', "narrower than one grid cell"),
    ('[bearing]\nmodel = "finite"\ncavitation = "reynolds"\ngrooves = 2\n'
     'groove_width = "20 mm"\n', "bearing.groove_width"),
    ('[bearing]\nmodel = "finite"\ncavitation = "reynolds"\ngrooves = -1\n',
     "bearing.grooves must be a non-negative finite number, got -1"),  # no "in 1"
], ids=["short", "gumbel", "fraction", "too many", "overlap", "narrow", "unit", "negative"])
def test_bad_grooves_are_one_line_and_exit_2(case_file_error, text: str,  # type: ignore[no-untyped-def]
                                             message: str) -> None:
    assert message in case_file_error(text, ("equilibrium", "--speed", "314"))


def test_bearing_checks_its_grooves_in_python() -> None:
    with pytest.raises(InputError, match="need model = 'finite'"):
        Bearing(grooves=2)
    assert Bearing(model="finite", cavitation="reynolds", grooves=3.0).grooves == 3


def test_the_table_rows_forked_to_every_core_are_the_rows_solved_here() -> None:
    """A grooved table's rows are solved on forked workers, one per core (a real
    process, so that nothing of pytest's threads stops the fork): the same numbers to
    the bit as the same solves in the process itself."""
    import subprocess  # noqa: PLC0415
    import sys  # noqa: PLC0415

    script = (
        "import functools, math, numpy as np\n"
        "from oilwhirl.films import reynolds_table as rt\n"
        "from oilwhirl.films.finite import even_grooves\n"
        "g = even_grooves(2, 0.0, math.radians(20))\n"
        "f = functools.partial(rt.unit_squeeze_force, 0.5, psi=0.3, grooves=g, phi=0.2)\n"
        "eps = np.array([0.1, 0.5, 0.8, 0.9])\n"
        "from oilwhirl.films.table_cache import each_node\n"
        "forked = each_node(f, eps)\n"
        "print(all(np.array_equal(a, f(float(e))) for a, e in zip(forked, eps)))\n")
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          timeout=300, check=True)
    assert done.stdout.strip() == "True"


@pytest.mark.slow
def test_turned_grooves_read_the_same_table() -> None:
    """Grooves turned by 0.3 rad (not a multiple of the table's spacing in phi) hold the
    same table, read from their first groove's angle, so that a sweep over groove_angle
    builds it once. The solver's grid starts at the first groove, so the turned problem
    is the same problem: direct solves of the turned grooves at phi equal the unturned
    ones' at phi - 0.3 to rounding (observed 4e-15); the blocks differ only in that
    angle; the turned table's force against the turned direct solves is the unturned
    table's error (median below 3e-4; the largest of these 24 points 6.4e-3, at e/c
    0.87, where the tables' error grows)."""
    b = replace(GROOVED.bearing, groove_angle=0.3)
    block, plain = film_block(b), film_block(GROOVED.bearing)
    assert block[6] == 0.3
    assert plain[6] == 0.0
    assert np.array_equal(np.delete(block, 6), np.delete(plain, 6))
    ld = b.length / (2.0 * b.bore_radius)
    points = _table_against_direct(b, block, 7, 24)
    for (eps, phi, psi), direct, _error in points:
        unturned = reynolds_table.unit_squeeze_force(
            ld, eps, psi, grooves=GROOVED.bearing.groove_list, phi=phi - 0.3)
        np.testing.assert_allclose(direct, unturned, rtol=0,
                                   atol=1e-13 * np.abs(direct).max())
    errors = [error for _point, _direct, error in points]
    assert max(errors) < 1e-2
    assert float(np.median(errors)) < 3e-4
    one = tabulated_reynolds.reynolds_force(plain, 0, 0.5, 0.1, -0.3, 300.0, 0.2)
    turned = tabulated_reynolds.reynolds_force(block, 0, 0.5, 0.1, -0.3, 300.0, 0.5)
    np.testing.assert_allclose(turned, one, rtol=1e-12, atol=1e-12 * abs(one[0]))
