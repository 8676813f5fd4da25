"""The finite-length pi-film in every analysis: its modal solution against the
two-dimensional Reynolds solver, its table against the modal solution, its statics
against direct solves, its kernels against finite differences and scipy, and its limits
against the closed-form short film."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import solve_ivp

from oilwhirl import (
    Bearing,
    Case,
    FiniteFilm,
    Rotor,
    bearing_state,
    film_force,
    find_equilibrium,
    linearize,
    paper_case,
    simulate,
    stability_vs_speed,
)
from oilwhirl.errors import FilmModelRangeWarning
from oilwhirl.films import finite_table, reynolds_table, tabulated, tabulated_reynolds
from oilwhirl.films.finite import FilmGrid
from oilwhirl.films.force import film_block
from oilwhirl.films.modal import pi_film_coefficients
from oilwhirl.films.reynolds import solve_film
from oilwhirl.films.table_cache import NODES_PER_OCTAVE, reference_slenderness, series_sum
from oilwhirl.model.case import Controller

PAPER_FINITE = paper_case().replace_path("bearing.model", "finite")


def _slenderness(bearing: Bearing) -> float:
    return bearing.length / (2 * bearing.bore_radius)


@pytest.mark.parametrize(("ld", "eps"), [(0.2, 0.3), (0.2, 0.9), (1.0, 0.3), (1.0, 0.9)])
def test_modal_solution_against_the_two_dimensional_solver(ld: float, eps: float) -> None:
    """Two independent discretisations of the same pi-film: axial modes with tridiagonal
    circumferential problems against the two-dimensional finite volumes (Richardson on
    480x40 and 960x80), within the latter's 2e-5."""
    coarse, fine = (finite_table.direct_coefficients(ld, eps, FilmGrid(n, m))
                    for n, m in ((480, 40), (960, 80)))
    assert_allclose(pi_film_coefficients(ld, eps), (4 * fine - coarse) / 3, rtol=2e-5)


def test_table_against_the_modal_solution() -> None:
    """Between its nodes the table interpolates the modal solution within 2e-5 up to
    e/c = 0.99 and 3e-3 up to 0.9995 (the last solved node is 0.99955; README); the
    ratios obey the pi-film's identities b = -2 alpha/eps and cc = -2 beta/eps (the
    tangential squeeze acts as the omega - 2 phi' of the wedge) and tend to the long
    film at the shell."""
    ld = _slenderness(PAPER_FINITE.bearing)
    block = film_block(PAPER_FINITE.bearing)
    v = finite_table.nodes()
    eps = np.sqrt(1 - (0.5 * (v[1:] + v[:-1])) ** 2)
    for e in eps:
        table = np.array(tabulated.force_coefficients(block, 0, float(e)))
        err = np.abs(table / pi_film_coefficients(ld, float(e)) - 1).max()
        assert err < (2e-5 if e <= 0.99 else 3e-3), e
    for e in (0.0, 0.4, 0.9, 0.999):
        g = tabulated.ratios(block, 0, e)
        assert g[3] == pytest.approx(g[0], rel=1e-8)
        assert g[4] == pytest.approx(g[1], rel=1e-8)
    at_shell = np.array(tabulated.ratios(block, 0, 1.0 - 1e-12)[:5])
    assert_allclose(at_shell, 1.0, atol=1e-5)


def test_finite_statics_against_direct_solves() -> None:
    """oilwhirl's equilibrium and film coefficients with the finite film (the table in
    the compiled kernels) against oilwhirl bearing's direct two-dimensional solves with
    the pi-film condition, extrapolated from 240x20 and 480x40 (Richardson): e/c and
    attitude to 1e-5, stiffness and damping to 1e-4 of their largest entry."""
    speed = 314.0
    eq = find_equilibrium(PAPER_FINITE, speed)
    load = float(np.hypot(*PAPER_FINITE.static_load_per_bearing))
    grids = (FilmGrid(240, 20), FilmGrid(480, 40))
    direct = [bearing_state(PAPER_FINITE.bearing, speed, load=load,
                            film=FiniteFilm(condition="gumbel", grid=g)) for g in grids]

    def extrapolated(get):  # type: ignore[no-untyped-def]
        return (4 * get(direct[1]) - get(direct[0])) / 3

    assert eq.eccentricity_ratio == pytest.approx(
        extrapolated(lambda s: s.eccentricity_ratio), rel=1e-5)
    assert eq.attitude_angle_deg is not None
    assert eq.attitude_angle_deg == pytest.approx(
        extrapolated(lambda s: s.attitude_angle_deg), abs=1e-3)
    lm = linearize(PAPER_FINITE, speed)
    at = [bearing_state(PAPER_FINITE.bearing, speed, eccentricity_ratio=eq.eccentricity_ratio,
                        film=FiniteFilm(condition="gumbel", grid=g)) for g in grids]
    for mine, name in ((lm.film_stiffness, "stiffness"), (lm.film_damping, "damping")):
        ref = (4 * getattr(at[1], name) - getattr(at[0], name)) / 3
        assert np.abs(mine - ref).max() < 1e-4 * np.abs(ref).max(), name


def test_rotor_jacobian_with_the_finite_film(rotor_jacobian_and_differences) -> None:  # type: ignore[no-untyped-def]
    """The compiled rotor system's analytic Jacobian under PD control against central
    differences of its right-hand side: the table's slopes are the derivatives of its
    values."""
    law = Controller.pd(2.0, 1e-3)
    jac, fd = rotor_jacobian_and_differences(PAPER_FINITE.with_control(law), 500.0, law)
    assert_allclose(jac, fd, rtol=1e-5, atol=1e-6 * np.abs(fd).max())


@pytest.mark.slow
@pytest.mark.parametrize("law", [Controller.none(), Controller.pd(1.0, 5e-4)],
                         ids=["none", "pd"])
def test_transient_against_scipy(law: Controller, literal_rotor_rhs) -> None:  # type: ignore[no-untyped-def]
    """The nonlinear transient at 733 rad/s with the finite film: oilwhirl's kernels
    against scipy's DOP853 on the rotor's equations written apart from them (conftest),
    with the film force taken from oilwhirl.film_force, to 1e-6 c after 0.05 s."""
    case = PAPER_FINITE.with_control(law)
    speed, t_end = 733.0, 0.05
    run = simulate(case, speed, t_end=t_end, rtol=1e-10, atol=1e-12)
    y0 = np.r_[run.journal_position[0], run.journal_velocity[0]]
    ref = solve_ivp(literal_rotor_rhs(case, speed, law.kp, law.kd), (0.0, t_end), y0,
                    method="DOP853", rtol=1e-11, atol=1e-14)
    c = case.bearing.radial_clearance
    assert run.t[-1] == pytest.approx(t_end)
    assert np.abs(run.journal_position[-1] - ref.y[:2, -1]).max() < 1e-6 * c


def test_finite_film_tends_to_the_short_film_in_the_stability_threshold() -> None:
    """On a short bearing the finite film's linear stability threshold approaches the
    short film's, the gap about halving with L/D (first order: the radial squeeze's
    boundary layer at the pi-film's ends, see test_bearing.py). The rate holds below
    L/D = 0.1, where the gap changes sign (README); the thresholds there are the model's
    (tens of thousands of rad/s on the paper's rotor)."""
    gaps = []
    for ld in (0.05, 0.025):
        base = paper_case()
        b = replace(base.bearing, length=ld * base.bearing.journal_diameter)
        thresholds = []
        for model in ("short", "finite"):
            case = replace(base, bearing=replace(b, model=model))
            sa = stability_vs_speed(case, np.geomspace(100.0, 1e5, 300))
            assert sa.threshold_speed is not None
            thresholds.append(sa.threshold_speed)
        gaps.append(abs(thresholds[1] / thresholds[0] - 1))
    assert gaps[1] < 0.05
    assert 1.5 < gaps[0] / gaps[1] < 2.5, gaps


PAPER_REYNOLDS = PAPER_FINITE.replace_path("bearing.cavitation", "reynolds")


def test_reynolds_table_against_direct_solves() -> None:
    """The Reynolds condition's table over (e/c, direction of the squeeze) against
    direct solves on its own grid at random points: 2e-3 of the force (the median
    1e-4); positively homogeneous, so one table serves every speed and velocity."""
    ld = _slenderness(PAPER_REYNOLDS.bearing)
    block = film_block(PAPER_REYNOLDS.bearing)
    rng = np.random.default_rng(7)
    errors = []
    for _ in range(30):
        eps, psi = rng.uniform(0.0, 0.99), rng.uniform(-math.pi, math.pi)
        direct = reynolds_table.unit_squeeze_force(ld, eps, psi)
        table = tabulated_reynolds.reynolds_force(block, 0, eps, 0.5 * math.sin(psi),
                                                  -0.5 * math.cos(psi), 0.0, 0.0)[:2]
        errors.append(np.abs(np.array(table) - direct).max() / np.abs(direct).max())
    assert max(errors) < 2e-3
    assert float(np.median(errors)) < 2e-4
    at_rest = tabulated_reynolds.reynolds_force(block, 0, 0.5, 0.0, 0.0, 300.0, 0.0)[:2]
    twice = tabulated_reynolds.reynolds_force(block, 0, 0.5, 0.0, 0.0, 600.0, 0.0)[:2]
    assert_allclose(twice, 2 * np.array(at_rest), rtol=1e-12)


def test_reynolds_statics_against_direct_solves() -> None:
    """Equilibrium, stiffness and damping of the Reynolds film in the kernels (the
    table) against oilwhirl bearing's direct solve on the table's grid (120x20): e/c to
    2e-4, K to 1e-3 and C to 5e-3 of their largest entries (C is the table's
    derivative across the squeeze direction)."""
    speed = 314.0
    eq = find_equilibrium(PAPER_REYNOLDS, speed)
    load = float(np.hypot(*PAPER_REYNOLDS.static_load_per_bearing))
    direct = bearing_state(PAPER_REYNOLDS.bearing, speed, load=load,
                           film=FiniteFilm(grid=reynolds_table.GRID))
    assert direct.condition == "reynolds"
    assert eq.eccentricity_ratio == pytest.approx(direct.eccentricity_ratio, rel=2e-4)
    lm = linearize(PAPER_REYNOLDS, speed)
    assert np.abs(lm.film_stiffness - direct.stiffness).max() < 1e-3 * np.abs(
        direct.stiffness).max()
    assert np.abs(lm.film_damping - direct.damping).max() < 5e-3 * np.abs(
        direct.damping).max()


@pytest.mark.parametrize("law", [Controller.none(), Controller.pd(2.0, 1e-3)],
                         ids=["none", "pd"])
def test_rotor_jacobian_with_the_reynolds_film(law: Controller,  # type: ignore[no-untyped-def]
                                               rotor_jacobian_and_differences) -> None:
    """Not affine in the velocity: under PD the acceleration comes from a Newton
    iteration in the right-hand side; the analytic Jacobian (the film's own dF/dd and
    dF/du at the actual velocity) against central differences of that right-hand
    side."""
    jac, fd = rotor_jacobian_and_differences(PAPER_REYNOLDS.with_control(law), 700.0, law)
    # the Jacobian's B is the table's symmetric part (the interpolated dF/du is not
    # exactly symmetric): 1e-3 of the largest entry
    assert np.abs(jac - fd).max() < 1e-3 * np.abs(fd).max()


def test_newtons_stop_on_its_contraction() -> None:
    """The stop of the journals' Newton (Hairer & Wanner's theta / (1 - theta) |step|
    below the tolerance): never after the first step alone, at once below the
    tolerance, after a quadratic step of 1e-9 following one of 1e-5 (the next would be
    1e-18), never while the steps grow."""
    from oilwhirl.systems.journal import NEWTON_RTOL, newton_converged  # noqa: PLC0415

    assert not newton_converged(1e-3, math.inf, 1.0)
    assert newton_converged(0.5 * NEWTON_RTOL, math.inf, 1.0)
    assert newton_converged(1e-9, 1e-5, 10.0)  # theta 1e-4: the next about 1e-13 of 10
    assert not newton_converged(1e-9, 1e-6, 1.0)  # theta 1e-3: the next 1e-12 of 1
    assert not newton_converged(2e-13, 1e-13, 1.0)


def test_the_pd_laws_acceleration_solves_the_equation_of_motion() -> None:
    """Under PD the Reynolds film's right-hand side finds the journal's acceleration by
    Newton and stops on its contraction estimate (systems.journal.newton_converged), a
    film evaluation before the step itself is small: the acceleration it returns still
    satisfies ``m a = -m g e_z - 2 f_shell(d, (1 + kp) v + kd a)`` (eq. 2 with eqs. 11-12)
    to 1e-12 of the weight, at states from the equilibrium out to e/c 0.8."""
    from oilwhirl.systems.rigid import rotor_parameters, system_for  # noqa: PLC0415

    law = Controller.pd(2.0, 1e-3)
    case = PAPER_REYNOLDS.replace_path("rotor.unbalance_eccentricity", 0.0).with_control(law)
    w, m, g, c = 700.0, case.rotor.mass, case.gravity, case.bearing.radial_clearance
    p = rotor_parameters(case, w, law)
    system = system_for(case, law).equations()
    eq = find_equilibrium(case, w).journal_position
    rng = np.random.default_rng(7)
    for reach in (0.0, 0.2, 0.5, 0.8):
        q = eq + reach * c * np.array([0.6, -0.8]) / 3.0
        v = rng.normal(size=2) * 0.1 * c * w / 3.0
        out = np.empty(4)
        assert system.rhs(0.0, np.r_[q, v], p, out) == 0
        a = out[2:]
        d, u = 3.0 * q + 1e-3 * v, 3.0 * v + 1e-3 * a
        shell = film_force(case.bearing, w, d, u).on_journal
        residual = m * a - (np.array([0.0, -m * g]) + 2.0 * shell)
        assert np.abs(residual).max() < 1e-12 * m * g, (reach, residual)


@pytest.mark.slow
@pytest.mark.parametrize("law", [Controller.none(), Controller.p(1.0)], ids=["none", "p"])
def test_reynolds_transient_against_scipy(law: Controller, transient_against_scipy) -> None:  # type: ignore[no-untyped-def]
    """The nonlinear transient at 1600 rad/s (above the Reynolds film's Hopf point) with
    the film force from oilwhirl.film_force, integrated by scipy apart from oilwhirl's
    kernels, to 1e-6 c after 0.02 s (five revolutions: scipy calls the Python force).
    (The conftest equations solve a PD law's acceleration from an affine force, so PD
    is checked by the Jacobian above and by Floquet's Liouville check.)"""
    case = PAPER_REYNOLDS.with_control(law)
    assert transient_against_scipy(case, 1600.0) < 1e-6 * case.bearing.radial_clearance


def test_reynolds_threshold_against_the_direct_linear_analysis(threshold_against_direct  # type: ignore[no-untyped-def]
                                                               ) -> None:
    """The paper's rotor under the Reynolds condition: the stability threshold of the
    kernels (the table) against the eigenvalues assembled from oilwhirl bearing's
    direct equilibrium, K and C on the table's grid, at the speed found: the growth rate
    there is 0 to 1e-3 of the whirl frequency."""
    _w, growth = threshold_against_direct(PAPER_REYNOLDS, np.linspace(800.0, 2500.0, 60),
                                          FiniteFilm(grid=reynolds_table.GRID))
    assert growth < 1e-3


@pytest.mark.parametrize(("ld", "eps"), [(0.25, 0.1), (0.5, 0.6), (1.0, 0.95)])
def test_the_modal_series_in_the_slenderness(ld: float, eps: float) -> None:
    """The pi-film's coefficients summed from their third-order Taylor series in
    (D/L)^2 against the modal solution solved at the new L/D: 1e-8 at a relative change
    delta = 5.4e-3 of (D/L)^2 (the paper's bore against its journal, 4c/D), 1e-6 at
    2e-2, 1e-5 at +-5e-2, the farthest a bearing is read from its table's node (half the
    nodes' 4.4 % and the bore's 5e-3; observed 5.6e-6 at L/D 0.25); row 0 is the
    solution itself."""
    series = pi_film_coefficients(ld, eps, orders=finite_table.SERIES_ORDERS)
    assert_allclose(series[0], pi_film_coefficients(ld, eps), rtol=1e-14)
    for delta, tol in ((5.4e-3, 1e-8), (2e-2, 1e-6), (5e-2, 1e-5), (-5e-2, 1e-5)):
        direct = pi_film_coefficients(ld / math.sqrt(1 + delta), eps)
        summed = series_sum(series, ld / math.sqrt(1 + delta), ld)
        assert np.abs(summed - direct).max() < tol * np.abs(direct).max(), delta


@pytest.mark.parametrize("grooved", [False, True], ids=["plain", "grooved"])
def test_the_reynolds_series_in_the_slenderness(grooved: bool) -> None:
    """The Reynolds film's force summed from its third-order series in (D/L)^2 (each
    order a back substitution with the solver's LU) against direct solves at the bore's
    L/D, delta = 5.4e-3 from the journal's: within 1e-5 of the force (observed 2e-6);
    at delta = +5e-2 and -4e-2, the farthest a bearing is read from its table's node,
    within 2e-4 (observed 1.2e-4 at most, 1e-6 to 1e-5 at most points). What is left is
    the active set: a node that would change sides of the cavitation boundary between
    the two L/D keeps the reference's side (where none does, the first two points at
    5.4e-3, the sum misses by its truncation, 3e-10)."""
    from oilwhirl.films.finite import even_grooves  # noqa: PLC0415

    grooves = even_grooves(2, 0.0, math.radians(20.0)) if grooved else ()
    ld = 0.5
    points = [((0.5, -0.3), (0.0, 0.0)), ((0.2, 0.75), (0.3, -0.2)),
              ((0.3, -0.6), (0.1, 0.2)), ((-0.7, 0.1), (0.05, -0.3))]
    for position, velocity in points:
        series = solve_film(ld, position, velocity, 1.0, grooves=grooves,
                            slenderness_orders=reynolds_table.SERIES_ORDERS).force_series
        assert series is not None
        for delta, tol in ((5.4e-3, 1e-5), (5e-2, 2e-4), (-4e-2, 2e-4)):
            bore = ld / math.sqrt(1.0 + delta)
            direct = solve_film(bore, position, velocity, 1.0, grooves=grooves).force
            error = (np.abs(series_sum(series, bore, ld) - direct).max()
                     / np.abs(direct).max())
            assert error < tol, (position, delta, error)


@pytest.fixture
def empty_table_cache(tmp_path, monkeypatch):  # type: ignore[no-untyped-def]
    """An empty disk cache for the Reynolds tables (its directory), which their memory
    caches forget before and after."""
    monkeypatch.setenv("OILWHIRL_CACHE_DIR", str(tmp_path))
    reynolds_table._cached.cache_clear()
    reynolds_table._at.cache_clear()
    yield tmp_path / "films"
    reynolds_table._cached.cache_clear()
    reynolds_table._at.cache_clear()


def _paper_reynolds_blocks(path: str, values: tuple[float, ...]
                           ) -> dict[float, tuple[np.ndarray, float]]:
    """The film block and bore L/D of the paper's bearing in the Reynolds film at each
    of ``values`` of ``path``."""
    bearings = {v: PAPER_REYNOLDS.replace_path(path, v).bearing for v in values}
    return {v: (film_block(b), _slenderness(b)) for v, b in bearings.items()}


def test_every_clearance_of_a_bearing_reads_one_table(empty_table_cache) -> None:  # type: ignore[no-untyped-def]
    """A boundary in (speed, clearance) on a finite film built a table at each of 156
    of its 422 evaluations (L/D = L/(D_J + 2c) moves with c; 188-281 s on the corpus
    against 3-6 s in short films). The table is built at the node of L/D nearest the
    journal's and summed to the bore's: three clearances write one file, and the
    widest's block (c/R = 5.3e-3) equals the one built at its own L/D to 1e-4 of the
    table's largest entry (observed 5.4e-5; 2.3e-5 at the paper's 40.5 um: the active
    set's share, above, growing with delta; the table itself is 2e-3 from direct
    solves)."""
    blocks = _paper_reynolds_blocks("bearing.radial_clearance", (30e-6, 40.5e-6, 80e-6))
    assert len(list(empty_table_cache.glob("*.npy"))) == 1
    block, ld = blocks[80e-6]
    own = reynolds_table.film_block(ld)  # the table solved at the bore's own L/D
    assert np.abs(block - own).max() < 1e-4 * np.abs(own).max()
    assert len(list(empty_table_cache.glob("*.npy"))) == 2


def test_the_tables_nodes_in_the_slenderness() -> None:
    """Tables are built at the nodes 2^(k/16) of L/D: the nearest in ratio, 0.25, 0.5,
    1 and 2 among them, no L/D farther than 2^(1/32) from its node."""
    assert [reference_slenderness(x) for x in (0.25, 0.5, 1.0, 2.0)] == [0.25, 0.5, 1.0, 2.0]
    for x in np.geomspace(0.05, 20.0, 997):
        node = reference_slenderness(float(x))
        assert abs(math.log2(node / x)) <= 0.5 / NODES_PER_OCTAVE + 1e-12
        assert node in {2.0 ** (k / NODES_PER_OCTAVE) for k in range(-70, 71)}


def test_the_lengths_near_a_node_read_its_table(empty_table_cache) -> None:  # type: ignore[no-untyped-def]
    """A boundary in (speed, bearing length) on the 12 kg rotor's L/D = 1 Reynolds film
    took 335 s: each of its evaluations at a new length built a table. Tables are built
    at the node of L/D nearest the journal's: three lengths around the paper's 15 mm
    (L/D_J 0.494-0.508, the node 0.5) write one file, and the block of the one farthest
    from the node (delta = -2.5e-2) equals the table solved at its bore's own L/D: its
    force at the nodes to 1e-5 of the largest (observed 2.8e-6), the derivatives its
    splines take from them to 5e-4 of theirs (observed 2.2e-4: they amplify the
    series' active-set share, above); the table itself is 2e-3 from direct solves."""
    blocks = _paper_reynolds_blocks("bearing.length", (14.8e-3, 15e-3, 15.2e-3))
    assert len(list(empty_table_cache.glob("*.npy"))) == 1
    block, ld = blocks[15.2e-3]
    own = reynolds_table.film_block(ld)
    part = 2 * reynolds_table.NW * reynolds_table.NPSI  # G, G_w, G_psi, G_wpsi after a header
    header = block.size - 4 * part
    for k, tol in enumerate((1e-5, 5e-4, 5e-4, 5e-4)):
        ours, theirs = (b[header + k * part: header + (k + 1) * part] for b in (block, own))
        assert np.abs(ours - theirs).max() < tol * np.abs(theirs).max(), k


def _forget_pi_film_tables() -> None:
    finite_table._cached.cache_clear()
    finite_table._at.cache_clear()


def test_a_table_is_built_once_and_read_from_disk(tmp_path, monkeypatch) -> None:  # type: ignore[no-untyped-def]
    """A second process (here: a cleared memory cache) reads the table from disk; a
    damaged file is rebuilt, not trusted."""
    monkeypatch.setenv("OILWHIRL_CACHE_DIR", str(tmp_path))
    _forget_pi_film_tables()
    first = finite_table.film_block(0.7)
    files = list((tmp_path / "films").glob("*.npy"))
    assert len(files) == 1
    _forget_pi_film_tables()
    assert_allclose(finite_table.film_block(0.7), first, rtol=0, atol=0)
    files[0].write_bytes(b"not a table")
    _forget_pi_film_tables()
    assert_allclose(finite_table.film_block(0.7), first, rtol=0, atol=0)
    _forget_pi_film_tables()


def test_heavy_rotor_in_a_long_finite_bearing() -> None:
    """Off the paper's rotor: a 40 kg rotor in an L/D = 1 bearing, where neither closed
    form holds. Each closed form drops one direction in which the pressure is relieved
    (the short film the circumferential flow, the long film the side leakage), so each
    carries more than the finite film at a given e/c (Hamrock et al., ch. 10): under one
    load the finite film runs at the largest e/c of the three."""
    case = Case(rotor=Rotor(mass=40.0, unbalance_eccentricity=20e-6),
                bearing=Bearing(journal_diameter=60e-3, length=60e-3,
                                radial_clearance=80e-6, viscosity=0.03, model="finite"),
                name="heavy-finite")
    eps = {m: find_equilibrium(case.replace_path("bearing.model", m), 500.0)
           .eccentricity_ratio for m in ("short", "finite")}
    with pytest.warns(FilmModelRangeWarning, match="long film model"):
        eps["long"] = find_equilibrium(case.replace_path("bearing.model", "long"),
                                       500.0).eccentricity_ratio
    assert eps["finite"] > max(eps["short"], eps["long"])
