"""The finite-length Reynolds film and one bearing's statics, against published tables,
closed forms, an independent complementarity solver and finite differences."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from oilwhirl import Bearing, bearing_state, film_coefficients, find_equilibrium, paper_case
from oilwhirl.errors import ContactError, InputError
from oilwhirl.films import long, short
from oilwhirl.films.finite import FilmGrid, FiniteFilm, Groove
from oilwhirl.films.raimondi_boyd import FULL_BEARING, LONG_BEARING
from oilwhirl.films.reynolds import solve_film

FINE = FilmGrid(240, 40)


def _bearing(slenderness: float) -> Bearing:
    b = Bearing()
    return replace(b, length=slenderness * b.journal_diameter)


@pytest.mark.parametrize("slenderness", sorted(FULL_BEARING))
def test_full_bearing_against_raimondi_and_boyd(slenderness: float) -> None:
    """Raimondi and Boyd (1958), full 360 deg plain bearing fed at the line of maximum
    film thickness, Reynolds condition (films/raimondi_boyd.py): S, attitude, friction
    variable, flow variable and side-flow ratio. Their relaxation solution is printed to
    three figures and was coarse at e/c = 0.97: 2 % on S and the friction (3.5 % at 0.97),
    0.6 deg on the attitude, 0.5 % on the flow and 1 % on the side-flow ratio."""
    b = _bearing(slenderness)
    for eps, s, attitude, friction, flow, side in FULL_BEARING[slenderness]:
        st = bearing_state(b, 314.0, eccentricity_ratio=eps, model="finite",
                           film=FiniteFilm(condition="reynolds", grid=FINE))
        loose = 1.75 if eps > 0.95 else 1.0
        assert st.sommerfeld_number == pytest.approx(s, rel=0.02 * loose), eps
        assert st.attitude_angle_deg == pytest.approx(attitude, abs=0.6), eps
        assert st.friction_variable == pytest.approx(friction, rel=0.02 * loose), eps
        assert st.flow_variable == pytest.approx(flow, rel=0.005), eps
        assert st.inlet_flow is not None
        assert st.side_flow / st.inlet_flow == pytest.approx(side, rel=0.01), eps


def test_infinitely_long_bearing_against_raimondi_and_boyd() -> None:
    """Their L/D = infinity row, under the Reynolds condition: the solver without its
    axial term (L/D = 1e8, so (D/L)^2 = 1e-16) is the infinitely long film; the pressure
    is then the same along the length, and the trapezoidal weights, which end at the
    edge node P = 0, are divided out. S to 1 % and the attitude to 0.4 deg up to e/c =
    0.9. At 0.97 the grid-converged solution (S = 0.003746, 18.22 deg, to 1e-5 over
    four grids) lies 6 % and 1.8 deg from the table, where their relaxation was coarsest;
    that row is not tested."""
    weights = 1.0 / (1.0 - 0.5 / 2)  # two axial cells on the half length
    for eps, s, attitude in LONG_BEARING:
        if eps > 0.95:
            continue
        forces = [solve_film(1e8, (eps, 0.0), (0.0, 0.0), 1.0, grid=FilmGrid(n, 4)).force
                  for n in (960, 1920)]
        f = 6 * weights * (4 * forces[1] - forces[0]) / 3
        assert 1 / (math.pi * np.hypot(*f)) == pytest.approx(s, rel=0.01), eps
        assert math.degrees(-math.atan2(f[1], f[0])) == pytest.approx(attitude, abs=0.4)


def test_grid_convergence_is_second_order() -> None:
    """The finite volumes are second order: halving the cells in both directions cuts the
    change in the load by about four (observed order between 1.7 and 2.3)."""
    loads = [float(np.hypot(*solve_film(1.0, (0.6, 0.0), (0.0, 0.0), 1.0,
                                        grid=FilmGrid(n, m)).force))
             for n, m in ((60, 10), (120, 20), (240, 40))]
    order = math.log2((loads[0] - loads[1]) / (loads[1] - loads[2]))
    assert 1.7 < order < 2.3, order


def _pi_film_coefficients(ld: float, eps: float, grid: FilmGrid) -> np.ndarray:
    """(alpha, beta, a, b, cc) of the finite pi-film in the long film's scale
    K = eta R^3 L / c^2 (films/long.py), from the force and its velocity derivatives."""
    s = solve_film(ld, (eps, 0.0), (0.0, 0.0), 1.0, condition="gumbel", grid=grid,
                   jacobian=True)
    f, jac = 6 * s.force, 6 * s.force_jacobian
    assert jac[0, 3] == pytest.approx(jac[1, 2], rel=1e-12)  # the damping is symmetric
    return np.array([f[0], f[1], jac[0, 2], jac[0, 3], jac[1, 3]])


@pytest.mark.parametrize("eps", [0.2, 0.5, 0.8])
def test_pi_film_tends_to_the_short_film(eps: float) -> None:
    """As L/D -> 0 the finite pi-film tends to the short one (films/short.py, whose
    K = eta R L^3 / c^2 is 4 (L/D)^2 times the long one's). The wedge terms and b, cc
    converge as (L/D)^2; a, the radial squeeze, as L/D: the fixed arc's ends hold p = 0
    where the short film's squeeze pressure is not zero (a boundary layer of width L/D).
    Richardson in the grid removes the discretisation error first."""
    errors = []
    for ld in (0.05, 0.025):
        ref = 4 * ld ** 2 * np.array(short.force_coefficients(eps))
        coarse = _pi_film_coefficients(ld, eps, FilmGrid(240, 20))
        fine = _pi_film_coefficients(ld, eps, FilmGrid(480, 40))
        errors.append(np.abs((4 * fine - coarse) / 3 / ref - 1))
    ratio = errors[0] / errors[1]
    assert np.all(errors[1][[0, 1, 3, 4]] < 4e-3)
    assert np.all(ratio[[0, 1, 3, 4]] > 3.0), ratio  # second order in L/D
    assert errors[1][2] < 0.05
    assert 1.6 < ratio[2] < 2.4, ratio  # first order


@pytest.mark.slow
@pytest.mark.parametrize("eps", [0.2, 0.5, 0.8])
def test_pi_film_tends_to_the_long_film(eps: float) -> None:
    """As L/D -> infinity the finite pi-film tends to the long one (films/long.py, the
    closed form of Sommerfeld's solution with the same arc), every coefficient as D/L:
    doubling L/D halves the error, and the extrapolation in D/L lands within 0.2 %."""
    ref = np.array(long.force_coefficients(eps))
    values = [_pi_film_coefficients(ld, eps, FilmGrid(200, 400)) for ld in (20.0, 40.0)]
    errors = [np.abs(v / ref - 1) for v in values]
    assert np.all((errors[0] / errors[1] > 1.8) & (errors[0] / errors[1] < 2.2))
    assert np.all(np.abs((2 * values[1] - values[0]) / ref - 1) < 2e-3)


@pytest.mark.parametrize(("condition", "grooves", "feed"), [
    ("reynolds", (), 0.0), ("gumbel", (), 0.0),
    ("reynolds", (Groove(0.5 * math.pi, math.radians(20)),
                  Groove(1.5 * math.pi, math.radians(20))), 0.05)])
@pytest.mark.parametrize(("position", "velocity"), [((0.5, 0.2), (0.0, 0.0)),
                                                    ((0.3, -0.4), (0.05, -0.1))])
def test_perturbation_jacobian_against_finite_differences(condition, grooves, feed,  # type: ignore[no-untyped-def]
                                                          position, velocity) -> None:
    """The force's derivatives from the perturbed Reynolds equation on the converged
    active set match central differences of the solver (step 1e-6, its truncation and
    rounding about 1e-9 of the largest), with the feed line held where it is."""
    s = solve_film(0.5, position, velocity, 1.0, condition=condition, grooves=grooves,
                   feed=feed, jacobian=True)
    assert s.force_jacobian is not None
    x = np.array([*position, *velocity])
    h = 1e-6
    numeric = np.empty((2, 4))
    for k in range(4):
        step = np.zeros(4)
        step[k] = h
        f = [solve_film(0.5, tuple(y[:2]), tuple(y[2:]), 1.0, condition=condition,
                        grooves=grooves, feed=feed, start_angle=s.theta[0]).force
             for y in (x + step, x - step)]
        numeric[:, k] = (f[0] - f[1]) / (2 * h)
    assert np.abs(numeric - s.force_jacobian).max() < 1e-7 * np.abs(numeric).max()


@pytest.mark.parametrize("condition", ["reynolds", "gumbel"])
def test_plain_bearing_stiffness_turns_with_the_line_of_centres(condition: str) -> None:
    """A plain bearing's film (its feed line at the maximum film thickness, or its
    pi-film arc) turns with the line of centres: oilwhirl bearing's stiffness is the
    derivative of that force, checked by central differences of the solver with the
    film's boundary moving with the journal."""
    b = Bearing()
    d = np.array([0.3, -0.4]) * b.radial_clearance
    film = FiniteFilm(condition=condition)
    state = bearing_state(b, 314.0, eccentricity_ratio=0.5, model="finite", film=film)
    d = state.relative_position
    h = 1e-7 * b.radial_clearance

    def force(x: np.ndarray) -> np.ndarray:
        s = solve_film(b.length / (2 * b.bore_radius), tuple(x / b.radial_clearance),
                       (0.0, 0.0), 314.0, condition=condition)
        return 6 * b.viscosity * b.bore_radius ** 3 * b.length / b.radial_clearance ** 2 * (
            s.force)

    numeric = np.column_stack([(force(d + h * e) - force(d - h * e)) / (2 * h)
                               for e in np.eye(2)])
    assert np.abs(state.stiffness - numeric).max() < 1e-6 * np.abs(numeric).max()


def _psor(theta: np.ndarray, lam: float, m: int, eps: float, sweeps: int) -> np.ndarray:
    """An independent solver of the same discrete complementarity problem: Christopherson's
    projected Gauss-Seidel (over-relaxed), written from the equation in plain numpy."""
    n = theta.size
    dth, dz = theta[1] - theta[0], 1.0 / m
    h = lambda t: 1.0 - eps * np.cos(t)  # noqa: E731 - the film along +y
    hw, he, hn = h(theta - dth / 2) ** 3, h(theta + dth / 2) ** 3, h(theta) ** 3
    aw, ae, az = hw / dth ** 2, he / dth ** 2, lam * hn / dz ** 2
    b = -(h(theta + dth / 2) - h(theta - dth / 2)) / dth
    p = np.zeros((n, m + 1))
    for _ in range(sweeps):
        for i in range(1, n - 1):
            for j in range(m):
                south = p[i, j - 1] if j > 0 else p[i, 1]
                gs = (b[i] + aw[i] * p[i - 1, j] + ae[i] * p[i + 1, j]
                      + az[i] * (p[i, j + 1] + south)) / (aw[i] + ae[i] + 2 * az[i])
                p[i, j] = max(0.0, p[i, j] + 1.7 * (gs - p[i, j]))
    return p


def test_active_set_solution_against_projected_gauss_seidel() -> None:
    """The primal-dual active set's pressure is the complementarity problem's solution:
    an independent projected Gauss-Seidel on the same small grid converges to it."""
    s = solve_film(1.0, (0.6, 0.0), (0.0, 0.0), 1.0, grid=FilmGrid(48, 8))
    reference = _psor(s.theta, 1.0, 4, 0.6, 1500)
    assert np.abs(s.pressure - reference).max() < 1e-9 * s.pressure.max()
    assert s.pressure.min() >= 0.0
    assert s.lcp_residual < 1e-12
    assert 0.3 < s.cavitated_fraction < 0.6


@pytest.mark.parametrize("model", ["short", "long"])
def test_closed_form_models_answer_as_the_rest_of_oilwhirl(model: str) -> None:
    """The pi-films' bearing statics are the film models of every other analysis: the
    paper's equilibrium (eqs. 14-15, found by oilwhirl's Newton) carries its share of
    the weight at the same e/c and attitude, with the same K and C; the sampled
    closed-form pressure integrates to the load (to the trapezoidal rule's 2e-4 on this
    grid)."""
    case = paper_case().replace_path("bearing.model", model)
    eq = find_equilibrium(case, 314.0)
    load = float(np.hypot(*case.static_load_per_bearing))
    st = bearing_state(case.bearing, 314.0, load=load,
                       film=FiniteFilm(grid=FilmGrid(480, 80)))
    assert st.eccentricity_ratio == pytest.approx(eq.eccentricity_ratio, rel=1e-9)
    assert eq.attitude_angle_deg is not None
    assert st.attitude_angle_deg == pytest.approx(eq.attitude_angle_deg, abs=1e-7)
    k, c = film_coefficients(case.bearing, 314.0, eq.relative_position)
    np.testing.assert_allclose(st.stiffness, k, rtol=1e-8)
    np.testing.assert_allclose(st.damping, c, rtol=1e-8)
    f = st.field
    b = case.bearing
    dth, dz = f.theta[1] - f.theta[0], f.zeta[1] - f.zeta[0]
    wt = np.full(f.theta.size, dth)
    wt[[0, -1]] /= 2
    wz = np.full(f.zeta.size, dz)
    wz[[0, -1]] /= 2
    weights = wt[:, None] * wz[None, :] * b.bore_radius * b.length
    force = [np.sum(weights * f.pressure * g(f.theta)[:, None]) for g in (np.cos, np.sin)]
    assert np.hypot(*force) == pytest.approx(load, rel=3e-4)


def test_short_film_side_flow_and_petroff_friction() -> None:
    """Closed forms of the short film: the side flow is the difference of the Couette
    flows at the ends of the pi-film, omega R c eps L (Hamrock et al., ch. 10), and at
    small e/c the friction variable tends to Petroff's 2 pi^2 S."""
    b = Bearing()
    st = bearing_state(b, 314.0, eccentricity_ratio=0.4, model="short",
                       film=FiniteFilm(grid=FilmGrid(960, 8)))
    expected = 314.0 * b.bore_radius * b.radial_clearance * 0.4 * b.length
    assert st.side_flow == pytest.approx(expected, rel=1e-4)
    for model in ("short", "long", "finite"):
        small = bearing_state(b, 314.0, eccentricity_ratio=0.01, model=model)
        petroff = 2 * math.pi ** 2 * small.sommerfeld_number
        assert small.friction_variable == pytest.approx(petroff, rel=2e-3), model


def test_grooved_bearing_carries_its_load_on_the_load_line() -> None:
    """Two axial grooves at 90 and 270 deg from the load, fed at 20 kPa: Newton puts the
    journal where the film's force balances the load in both components."""
    b = Bearing()
    film = FiniteFilm(condition="reynolds", grooves=2, feed_pressure=2e4)
    st = bearing_state(b, 314.0, load=20.0, model="finite", film=film)
    assert st.load == pytest.approx(20.0, rel=1e-10)
    at_eps = bearing_state(b, 314.0, eccentricity_ratio=st.eccentricity_ratio,
                           model="finite", film=film)
    assert at_eps.load == pytest.approx(20.0, rel=1e-6)
    assert at_eps.attitude_angle_deg == pytest.approx(st.attitude_angle_deg, abs=1e-5)


@pytest.mark.parametrize(("make", "message"), [
    (lambda: FilmGrid(12, 20), "at least 24"),
    (lambda: FilmGrid(120, 21), "must be even"),
    (lambda: FilmGrid(122, 20), "multiple of 4"),
    (lambda: FiniteFilm(grooves=2, groove_width=math.radians(200)), "overlap"),
    (lambda: FiniteFilm(grooves=2, groove_width=math.radians(1)), "narrower than one"),
    (lambda: bearing_state(Bearing(), 314.0, load=3.0, model="finite",
                           film=FiniteFilm(grooves=2)), "--condition reynolds"),
    (lambda: FiniteFilm(feed_pressure=-1.0), "zero or positive"),
    (lambda: FiniteFilm(condition="gumbel", grooves=2), "plain bearing"),
    (lambda: FiniteFilm(condition="elrod"), "one of"),
    (lambda: bearing_state(Bearing(), 314.0, eccentricity_ratio=1.2), "between 0 and 1"),
    (lambda: bearing_state(Bearing(), 314.0), "one of them"),
    (lambda: bearing_state(Bearing(), 314.0, load=3.0, model="finit"), "one of"),
])
def test_bad_film_input(make, message: str) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(InputError, match=message):
        make()


def test_a_load_the_film_cannot_carry_is_contact() -> None:
    with pytest.raises(ContactError, match="cannot carry"):
        bearing_state(Bearing(), 10.0, load=1e5, model="finite")


# Lund and Thomsen (1978), "A calculation method and data for the dynamic coefficients
# of oil-lubricated journal bearings", two-axial-groove bearing (two 20 deg grooves at
# the horizontal split, 160 deg pads, Swift-Stieber condition), as transcribed in ROSS's
# literature tests (petrobras/ross, ross/tests/test_fluid_film_literature.py). Rows:
# S, e/c, attitude (deg), Kxx, Kxy, Kyx, Kyy, Bxx, Bxy, Byy in their frame (x along the
# load, y horizontal), K = k c / W and B = b c omega / W.
LUND_THOMSEN_TWO_GROOVE = {
    0.5: [(1.656, 0.244, 65.85, 1.69, 5.06, -2.20, 1.95, 9.93, 2.15, 4.80),
          (0.917, 0.372, 57.45, 2.12, 4.01, -1.30, 1.85, 7.70, 2.06, 3.23),
          (0.580, 0.477, 51.01, 2.67, 3.70, -0.78, 1.75, 6.96, 1.94, 2.40),
          (0.379, 0.570, 45.43, 3.33, 3.64, -0.43, 1.68, 6.76, 1.87, 1.89),
          (0.244, 0.655, 40.25, 4.21, 3.74, -0.13, 1.64, 6.87, 1.82, 1.54)],
    1.0: [(0.991, 0.150, 70.58, 1.56, 7.29, -2.16, 1.52, 14.66, 1.58, 4.49),
          (0.635, 0.224, 63.54, 1.62, 5.33, -1.57, 1.56, 10.80, 1.70, 3.41),
          (0.235, 0.460, 49.27, 2.19, 3.57, -0.80, 1.55, 7.36, 1.89, 2.19),
          (0.159, 0.559, 44.33, 2.73, 3.36, -0.48, 1.48, 6.94, 1.78, 1.74),
          (0.108, 0.650, 39.72, 3.45, 3.34, -0.23, 1.44, 6.89, 1.72, 1.43)],
}


@pytest.mark.slow
@pytest.mark.parametrize("slenderness", sorted(LUND_THOMSEN_TWO_GROOVE))
def test_two_axial_groove_bearing_against_lund_and_thomsen(slenderness: float) -> None:
    """The grooved bearing under its load at Lund and Thomsen's Sommerfeld numbers: e/c
    to 0.005, the attitude to 0.8 deg (oilwhirl's is 0.3-0.6 deg larger throughout) and
    the eight coefficients to 7 % (their 1978 finite-difference table; ROSS's engine
    passes the same rows at 6 %). Their x is oilwhirl's -z (the load) and their y is +y,
    so Kxx = K_zz, Kxy = -K_zy, Kyx = -K_yz, Kyy = K_yy, and alike for damping."""
    d, viscosity, omega = 0.1, 0.02, 100 * math.pi
    b = Bearing(journal_diameter=d, length=slenderness * d, radial_clearance=100e-6,
                viscosity=viscosity, model="finite")
    film = FiniteFilm(condition="reynolds", grooves=2, grid=FINE)
    for s, eps, attitude, *coefficients in LUND_THOMSEN_TWO_GROOVE[slenderness]:
        load = viscosity * 50.0 * slenderness * d * d * (0.5 * d / 100e-6) ** 2 / s
        st = bearing_state(b, omega, load=load, film=film)
        k, c = st.stiffness_dimensionless, st.damping_dimensionless
        mine = [k[1, 1], -k[1, 0], -k[0, 1], k[0, 0], c[1, 1], -c[1, 0], c[0, 0]]
        assert st.eccentricity_ratio == pytest.approx(eps, abs=0.005), s
        assert st.attitude_angle_deg == pytest.approx(attitude, abs=0.8), s
        for got, ref in zip(mine, coefficients, strict=True):
            assert got == pytest.approx(ref, rel=0.07, abs=0.07), (s, mine, coefficients)
