"""Film models as plug-ins (issue 8, item 3): the long bearing against an independent
finite-difference solution of its Reynolds equation and against the textbook closed
forms, and every analysis running with it, from the API and the command line."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest
import scipy.linalg
from numpy.testing import assert_allclose

from oilwhirl import (
    Bearing,
    Case,
    Controller,
    Rotor,
    film_coefficients,
    film_force,
    find_equilibrium,
    linearize,
    simulate,
    stability_vs_speed,
)
from oilwhirl.films import FILM_MODELS
from oilwhirl.films.dispatch import film_coefficients as model_coefficients
from oilwhirl.films.force import film_block

LONG = Case(rotor=Rotor(mass=100.0, unbalance_eccentricity=20e-6),
            bearing=Bearing(journal_diameter=50e-3, length=120e-3, radial_clearance=100e-6,
                            viscosity=0.004, model="long"),
            name="long")
"""The long-bearing rotor of ``conftest.OTHER_ROTORS`` (L/D = 2.4, 490 N per bearing)."""
BEARING = LONG.bearing
C = BEARING.radial_clearance


def _reynolds_force(bearing: Bearing, speed: float, d: np.ndarray, u: np.ndarray,
                    n: int) -> np.ndarray:
    """f_shell from a second-order finite-volume solution of the long-bearing Reynolds
    equation d/dpsi (h^3 dp/dpsi) = 12 eta R^2 (w/2 dh/dpsi + dh/dt) on the pi-film arc
    psi in (-pi, 0) from the line of centres, p = 0 at both ends, h = c - d.r(psi),
    dh/dt = -u.r(psi): the equation itself, none of the closed form's algebra."""
    eta, r, ell, c = (bearing.viscosity, bearing.bore_radius, bearing.length,
                      bearing.radial_clearance)
    nvec = d / np.hypot(*d)
    tvec = np.array([-nvec[1], nvec[0]])
    psi = np.linspace(-math.pi, 0.0, n + 1)
    h_step = psi[1] - psi[0]

    def radial(x: np.ndarray) -> np.ndarray:
        return np.cos(x)[:, None] * nvec + np.sin(x)[:, None] * tvec

    def film(x: np.ndarray) -> np.ndarray:
        return c - radial(x) @ d

    mid = 0.5 * (psi[1:] + psi[:-1])
    h3 = film(mid) ** 3
    inner = psi[1:-1]
    dh_dpsi = -(-np.sin(inner)[:, None] * nvec + np.cos(inner)[:, None] * tvec) @ d
    rhs = 12 * eta * r * r * (0.5 * speed * dh_dpsi - radial(inner) @ u) * h_step**2
    band = np.zeros((3, n - 1))
    band[0, 1:] = h3[1:-1]
    band[1] = -(h3[:-1] + h3[1:])
    band[2, :-1] = h3[1:-1]
    p = np.zeros(n + 1)
    p[1:-1] = scipy.linalg.solve_banded((1, 1), band, rhs)
    return r * ell * np.trapezoid(p[:, None] * radial(psi), psi, axis=0)


def _richardson(bearing: Bearing, speed: float, d: np.ndarray, u: np.ndarray) -> np.ndarray:
    coarse = _reynolds_force(bearing, speed, d, u, 2000)
    fine = _reynolds_force(bearing, speed, d, u, 4000)
    return fine + (fine - coarse) / 3.0  # both errors are O(h^2): O(h^4) remains


@pytest.mark.parametrize("eps", [0.05, 0.3, 0.6, 0.9])
def test_long_bearing_force_solves_its_reynolds_equation(eps) -> None:  # type: ignore[no-untyped-def]
    """Position and velocity parts, in three directions of d and with a velocity in every
    direction, against the finite-difference Reynolds solution (Richardson-extrapolated
    from 2000 and 4000 cells, so good to about 1e-9 relative)."""
    speed = 400.0
    rng = np.random.default_rng(int(eps * 100))
    for angle in (-1.2, 0.4, 2.9):
        d = eps * C * np.array([math.cos(angle), math.sin(angle)])
        for u in (np.zeros(2), 0.3 * C * speed * rng.standard_normal(2)):
            ref = _richardson(BEARING, speed, d, u)
            got = film_force(BEARING, speed, d, u).on_shell
            assert_allclose(got, ref, rtol=2e-8, atol=2e-8 * np.abs(ref).max())


def test_long_bearing_static_force_is_hamrocks() -> None:
    """Radial and tangential static force of the half-Sommerfeld long bearing (Hamrock,
    Schmid & Jacobson, *Fundamentals of Fluid Film Lubrication*, 2004, ch. 10):
    W_r = 12 eta w R^3 L eps^2 / (c^2 (2+eps^2)(1-eps^2)),
    W_t = 6 pi eta w R^3 L eps / (c^2 (2+eps^2) sqrt(1-eps^2))."""
    speed = 250.0
    k = BEARING.viscosity * speed * BEARING.bore_radius**3 * BEARING.length / C**2
    for eps in (1e-3, 0.2, 0.5, 0.8, 0.97):
        d = np.array([0.0, -eps * C])  # journal straight down: n = -z, t = +y
        f = film_force(BEARING, speed, d).on_shell
        s = 1 - eps * eps
        w_r = 12 * k * eps**2 / ((2 + eps**2) * s)
        w_t = 6 * math.pi * k * eps / ((2 + eps**2) * math.sqrt(s))
        assert_allclose(f, [-w_t, -w_r], rtol=1e-13)


def test_long_bearing_stiffness_differentiates_the_textbook_force() -> None:
    """K = -d F / d d of the film, against central differences of Hamrock's closed-form
    static force (radial and tangential components as above) rotated into (y, z)."""
    speed = 250.0
    k = BEARING.viscosity * speed * BEARING.bore_radius**3 * BEARING.length / C**2

    def textbook(d: np.ndarray) -> np.ndarray:
        eps = np.hypot(*d) / C
        n = d / np.hypot(*d)
        t = np.array([-n[1], n[0]])
        s = 1 - eps * eps
        return (12 * k * eps**2 / ((2 + eps**2) * s) * n
                - 6 * math.pi * k * eps / ((2 + eps**2) * math.sqrt(s)) * t)

    for eps, angle in ((0.1, -1.0), (0.5, -2.0), (0.85, 0.3)):
        d = eps * C * np.array([math.cos(angle), math.sin(angle)])
        kf, _cf = film_coefficients(BEARING, speed, d)
        h = 1e-6 * C
        num = np.column_stack([(textbook(d + h * e) - textbook(d - h * e)) / (2 * h)
                               for e in np.eye(2)])
        assert_allclose(kf, num, rtol=1e-7, atol=1e-7 * np.abs(num).max())


def test_long_bearing_damping_is_symmetric_positive_and_anisotropic_at_the_centre() -> None:
    """B is symmetric positive definite; at the centre its radial and tangential values
    are K/c (6 pi - 48/pi) and K/c 6 pi (the squeeze pressure over a half arc at eps = 0,
    integrated by hand: 12 (pi/2 - 4/pi) and 12 pi/2)."""
    for eps in (1e-6, 0.1, 0.5, 0.9, 0.99):
        _kf, b = film_coefficients(BEARING, 300.0, [0.0, -eps * C])
        assert_allclose(b, b.T, rtol=1e-14)
        assert np.all(np.linalg.eigvalsh(b) > 0)
    coeffs = model_coefficients(np.array([float(FILM_MODELS.index("long"))]), 0, 0.0)
    assert coeffs[6] == pytest.approx(6 * math.pi - 48 / math.pi, rel=1e-15)
    assert coeffs[8] == pytest.approx(6 * math.pi, rel=1e-15)


@pytest.mark.parametrize("model", FILM_MODELS)
def test_every_model_has_consistent_derivatives(model) -> None:  # type: ignore[no-untyped-def]
    """The derivatives and ratios a model returns, against central differences and
    division of its own coefficient functions (what the Jacobians are assembled from);
    the finite film's tabulated ratios past their last node too (0.99)."""
    index = film_block(Bearing(model=model))
    for eps in (0.02, 0.3, 0.7, 0.95, 0.99):
        c0 = np.array(model_coefficients(index, 0, eps))
        h = 1e-6 * (1 - eps)
        fd = (np.array(model_coefficients(index, 0, eps + h))
              - np.array(model_coefficients(index, 0, eps - h))) / (2 * h)
        for value, deriv in ((0, 2), (1, 3), (6, 9), (7, 10), (8, 11)):
            assert c0[deriv] == pytest.approx(fd[value], rel=1e-6, abs=1e-6), (model, value)
        assert c0[4] * eps == pytest.approx(c0[0], rel=1e-13)
        assert c0[5] * eps == pytest.approx(c0[1], rel=1e-13)
        assert c0[12] * eps == pytest.approx(c0[6] - c0[8], rel=1e-12)
        assert c0[13] * eps == pytest.approx(c0[7], rel=1e-13)


def test_rotor_jacobian_with_the_long_bearing(rotor_jacobian_and_differences) -> None:  # type: ignore[no-untyped-def]
    """The compiled rotor system's analytic Jacobian under PD control against central
    differences of its right-hand side, with the long film model."""
    law = Controller.pd(2.0, 1e-3)
    jac, fd = rotor_jacobian_and_differences(LONG.with_control(law), 300.0, law)
    assert_allclose(jac, fd, rtol=1e-5, atol=1e-6 * np.abs(fd).max())


def test_long_bearing_linear_and_nonlinear_agree() -> None:
    """A small disturbance of the balanced long-bearing rotor above its threshold follows
    exp(A t) of the linearised system for three whirl periods (growing 190-fold): the
    transient's film kernels against the linearisation's, two code paths of one model.
    The disturbance stays below 3e-4 c, so the nonlinear terms are below 1e-3 of it."""
    balanced = LONG.replace_path("rotor.unbalance_eccentricity", 0.0)
    speed = 600.0
    lm = linearize(balanced, speed)
    a = lm.state_matrix
    lam = np.linalg.eigvals(a)
    lead = lam[np.argmax(lam.real)]
    assert lead.real > 0
    q0 = lm.equilibrium.journal_position
    x0 = np.array([1e-6 * C, 0.0, 0.0, 0.0])
    sim = simulate(balanced, speed, t_end=3 * 2 * math.pi / lead.imag,
                   initial=np.r_[q0, 0.0, 0.0] + x0, rtol=1e-11, atol=1e-11)
    deviation = np.column_stack([sim.journal_position - q0, sim.journal_velocity])
    for k in np.linspace(0, sim.t.size - 1, 25).astype(int)[1:]:
        linear = scipy.linalg.expm(a * sim.t[k]) @ x0
        for part in (slice(0, 2), slice(2, 4)):  # positions, velocities
            assert_allclose(deviation[k, part], linear[part],
                            atol=1e-3 * np.abs(linear[part]).max())
    assert np.abs(deviation[-1, :2]).max() > 100 * x0[0]


def test_long_bearing_threshold_and_whirl_frequency() -> None:
    """The stability sweep runs on the long model and its threshold is where the
    linearisation's leading eigenvalue crosses zero."""
    sa = stability_vs_speed(LONG, np.linspace(50.0, 1000.0, 96))
    thr = sa.threshold_speed
    assert thr is not None
    assert 200.0 < thr < 400.0
    lam = np.linalg.eigvals(linearize(LONG, thr).state_matrix)
    assert abs(lam.real.max()) < 1e-6 * abs(lam[np.argmax(lam.real)].imag)


def _oilwhirl(*argv: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "oilwhirl", *argv], capture_output=True,
                          text=True, timeout=300, check=False)


@pytest.mark.slow
def test_case_file_and_command_line_select_the_model(tmp_path) -> None:  # type: ignore[no-untyped-def]
    case = tmp_path / "long.toml"
    case.write_text('[bearing]\nmodel = "long"\nlength = "120 mm"\n'
                    'journal_diameter = "50 mm"\nradial_clearance = "100 um"\n'
                    '[rotor]\nmass = "100 kg"\n', encoding="utf-8")
    from_file = _oilwhirl("equilibrium", "--speed", "300", "--case", str(case), "--json")
    assert from_file.returncode == 0, from_file.stderr
    eps_file = json.loads(from_file.stdout)["eccentricity_ratio"]
    expected = find_equilibrium(LONG.replace_path("rotor.unbalance_eccentricity",
                                                  "16.5 um"), 300.0).eccentricity_ratio
    assert eps_file == pytest.approx(expected, rel=1e-12)
    short_file = tmp_path / "short.toml"
    short_file.write_text(case.read_text(encoding="utf-8").replace('"long"', '"short"'),
                          encoding="utf-8")
    flag = _oilwhirl("equilibrium", "--speed", "300", "--case", str(short_file),
                     "--bearing-model", "long", "--json")
    assert json.loads(flag.stdout)["eccentricity_ratio"] == pytest.approx(eps_file, rel=1e-12)
    stab = _oilwhirl("stability", "--case", str(case), "--speed-min", "50", "--speed-max",
                     "1000", "--points", "40", "--json")
    assert stab.returncode == 0, stab.stderr
    bad = _oilwhirl("equilibrium", "--speed", "300", "--bearing-model", "medium")
    assert bad.returncode == 2
    assert "Traceback" not in bad.stderr
    assert "'short', 'long', 'finite'" in bad.stderr
    case.write_text('[bearing]\nmodel = "finte"\n', encoding="utf-8")
    bad = _oilwhirl("equilibrium", "--speed", "300", "--case", str(case))
    assert bad.returncode == 2, bad.stderr
    assert bad.stderr.count("\n") == 1, bad.stderr
    assert ("bearing.model: expected one of 'short', 'long', 'finite', 'linear', got 'finte'"
            in bad.stderr)


def test_a_model_outside_its_range_says_so_once(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """Issue 17, item 8: the paper's L/D = 0.5 is far outside the long model's L/D >= 2;
    a real `oilwhirl` process says so once, in one line, and computes."""
    import subprocess  # noqa: PLC0415
    import sys  # noqa: PLC0415

    done = subprocess.run([sys.executable, "-m", "oilwhirl", "stability", "--speed-min",
                           "100", "--speed-max", "3000", "--bearing-model", "long"],
                          capture_output=True, text=True, cwd=tmp_path, timeout=300,
                          check=False)
    assert done.returncode == 0, done.stderr
    lines = [line for line in done.stderr.splitlines() if "warning" in line]
    assert lines == ["oilwhirl: warning: the long film model is meant for L/D >= 2; this "
                     "bearing has L/D = 0.501, so its numbers are the model's, not the "
                     "bearing's"]


def test_a_study_over_the_length_warns_once_per_model(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """A sweep or boundary over a bearing's length meets the range warning at every L/D,
    each with its own text (43 lines in one boundary): a real `oilwhirl sweep` says the
    first, and at the end how many more and their L/D."""
    import subprocess  # noqa: PLC0415
    import sys  # noqa: PLC0415

    (tmp_path / "study.toml").write_text(
        'analysis = "stability"\n[grid]\n'
        '"bearing.length" = ["30 mm", "35 mm", "40 mm", "45 mm"]\n'
        '[options]\nspeed_min = "300 rad/s"\nspeed_max = "3000 rad/s"\npoints = 20\n')
    done = subprocess.run([sys.executable, "-m", "oilwhirl", "sweep", "study.toml", "--out",
                           "s.nc", "--workers", "1"], capture_output=True, text=True,
                          cwd=tmp_path, timeout=300, check=False)
    assert done.returncode == 0, done.stderr
    lines = [line for line in done.stderr.splitlines() if "warning" in line]
    assert lines == ["oilwhirl: warning: the short film model is meant for L/D <= 1; this "
                     "bearing has L/D = 1.002, so its numbers are the model's, not the "
                     "bearing's",
                     "oilwhirl: warning: and 6 more of the short film model outside its "
                     "range (L/D 1.169 to 1.503), not shown"], done.stderr


def test_the_long_films_whirl_branch_starts_next_to_the_centre() -> None:
    """Issue 17, item 8: under the long model the paper's rotor sits 0.007 c from the
    bearing centre at its Hopf point, where that model's force is not smooth; the cycle
    of 0.01 c found no normal form to start from (the branch ran to -1776 rad/s), a
    smaller one does, and the branch is followed."""
    import warnings  # noqa: PLC0415

    from oilwhirl import continue_whirl, paper_case  # noqa: PLC0415

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        case = paper_case().replace_path("bearing.model", "long")
    branch = continue_whirl(case, speed_min=100.0, speed_max=3000.0, max_points=8)
    assert branch.status == "point_limit"
    assert branch.speeds.size == 8
    assert np.all(branch.speeds > 100.0)
