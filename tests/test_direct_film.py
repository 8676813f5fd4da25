"""The Reynolds condition's film solved at every evaluation (``[bearing] forces =
"direct"``), and with it a feed pressure at the grooves in the rotor's analyses (issue
19: "bearings with axial grooves (number, positions, widths, feed pressure)" in every
analysis; a fed film is not homogeneous in the squeeze velocity, so no table of it is
exact). Checked against the solver's own Python API and ``oilwhirl bearing``'s direct
statics, which assemble the same solutions apart from the rotor's kernels, and against
central differences."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest

from oilwhirl import (
    Bearing,
    Controller,
    FiniteFilm,
    bearing_state,
    find_equilibrium,
    linearize,
    paper_case,
    solve_film,
    stability_vs_speed,
)
from oilwhirl.films.direct import direct_block, direct_entries
from oilwhirl.films.finite import LOAD_ANGLE, TABLE_GRID, even_grooves
from oilwhirl.films.force import film_scale
from oilwhirl.systems.rigid import system_for

FEED = 1e5
"""Pa: 1 bar at the grooves, 0.22 of the film's pressure scale 6 eta w (R/c)^2 of the
paper's bearing at 733 rad/s."""


def _fed(feed: float = FEED, **changes: object) -> Bearing:
    return Bearing(model="finite", cavitation="reynolds", grooves=2, groove_angle=0.0,
                   forces="direct", feed_pressure=feed, **changes)  # type: ignore[arg-type]


FED = replace(paper_case(), bearing=_fed(), name="paper rotor, two grooves fed at 1 bar")


def _direct_film(case=FED) -> FiniteFilm:  # type: ignore[no-untyped-def]
    """The same film for ``oilwhirl bearing``'s statics (grooves placed from the load
    line, on the rotor's grid)."""
    b = case.bearing
    return FiniteFilm(condition="reynolds", grid=TABLE_GRID, grooves=int(b.grooves),
                      groove_width=b.groove_width, groove_angle=b.groove_angle - LOAD_ANGLE,
                      feed_pressure=b.feed_pressure)


@pytest.mark.parametrize(("grooves", "feed"), [
    ((), 0.0), (even_grooves(2, 0.0, math.radians(20.0)), 300.0),
    (even_grooves(3, 0.3, math.radians(30.0)), 800.0)], ids=["plain", "two fed", "three fed"])
def test_entries_are_the_solvers_force_and_its_derivatives(grooves, feed: float) -> None:  # type: ignore[no-untyped-def]
    """The compiled entries against ``solve_film`` (the same solution: 1e-12) and against
    central differences of themselves in the position, the velocity and the speed: 1e-7
    of each column (a plain bearing's grid turns with the line of centres, which the
    solver's derivative at a fixed grid leaves out; observed 1e-10 to 6e-9)."""
    c, k0, w = 40e-6, 2.0, 500.0
    block = direct_block(0.5, grooves, feed)
    x = np.array([0.3 * c, -0.4 * c, 0.002, -0.003])
    r = np.array(direct_entries(*x, w, k0, c, block, 0))
    s = solve_film(0.5, (x[0] / c, x[1] / c), (x[2] / c, x[3] / c), w, grid=TABLE_GRID,
                   grooves=grooves, feed=feed)
    np.testing.assert_allclose(r[:2], 6.0 * k0 * s.force, rtol=1e-12)

    def force(v: np.ndarray, speed: float = w) -> np.ndarray:
        return np.array(direct_entries(*v, speed, k0, c, block, 0)[:2])

    differences = np.empty((2, 5))
    for j in range(4):
        h = np.zeros(4)
        h[j] = 1e-6 * c if j < 2 else 1e-5
        differences[:, j] = (force(x + h) - force(x - h)) / (2 * h[j])
    differences[:, 4] = (force(x, w + 1e-3) - force(x, w - 1e-3)) / 2e-3
    analytic = np.array([[r[2], r[3], r[6], r[7], r[10]], [r[4], r[5], r[8], r[9], r[11]]])
    error = np.abs(analytic - differences).max(axis=0) / np.abs(analytic).max(axis=0)
    assert error.max() < 1e-7


def test_a_repeated_evaluation_is_the_last_one() -> None:
    """The block keeps its last evaluation (a variational right-hand side asks three
    times at one state): the same arguments give the same twelve numbers, others a new
    solve."""
    c, k0 = 40e-6, 2.0
    block = direct_block(0.5, even_grooves(2, 0.0, 0.35), 200.0)
    first = direct_entries(1e-5, -1e-5, 0.0, 0.0, 733.0, k0, c, block, 0)
    assert direct_entries(1e-5, -1e-5, 0.0, 0.0, 733.0, k0, c, block, 0) == first
    moved = direct_entries(1e-5, -1e-5, 0.0, 0.0, 734.0, k0, c, block, 0)
    assert moved != first
    fresh = direct_block(0.5, even_grooves(2, 0.0, 0.35), 200.0)
    assert direct_entries(1e-5, -1e-5, 0.0, 0.0, 734.0, k0, c, fresh, 0) == moved


@pytest.mark.parametrize("law", [Controller.none(), Controller.p(1.0), Controller.pd(4.0, 2e-4)],
                         ids=["none", "p", "pd"])
def test_the_rotors_right_hand_side_is_eq_2_with_the_solved_film(law: Controller) -> None:
    """The rotor's compiled right-hand side with the fed film against eq. (2) with eqs.
    (11)-(12) written here, the film force from ``solve_film`` at ``d = (1 + kp) q + kd
    v`` and ``u = (1 + kp) v + kd a`` (under PD ``a`` is the right-hand side's own, which
    the equation then has to satisfy): 1e-10 of the weight at states out to e/c 0.7."""
    case = FED.with_control(law)
    b, m, g = case.bearing, case.rotor.mass, case.gravity
    c, w = b.radial_clearance, 900.0
    system = system_for(case)
    rhs, p = system.equations().rhs, system.parameters(w)
    scale = 6.0 * b.viscosity * b.bore_radius ** 3 * b.length / c ** 2
    feed = b.feed_pressure / (6.0 * b.viscosity * (b.bore_radius / c) ** 2)
    slenderness = b.length / (2.0 * b.bore_radius)
    rng = np.random.default_rng(5)
    kp1, kd = 1.0 + law.kp, law.kd
    me = m * case.rotor.unbalance_eccentricity * w * w
    for _ in range(6):
        radius, angle = rng.uniform(0.0, 0.7) * c / kp1, rng.uniform(-math.pi, math.pi)
        y = np.array([radius * math.cos(angle), radius * math.sin(angle),
                      *rng.normal(scale=0.05 * c * w / kp1, size=2)])
        if kd:
            y[2:] *= 0.01  # d = (1 + kp) q + kd v stays inside the clearance
        out = np.empty(4)
        assert rhs(0.3e-3, y, p, out) == 0
        a = out[2:]
        d = kp1 * y[:2] + kd * y[2:]
        u = kp1 * y[2:] + kd * a
        film = solve_film(slenderness, tuple(d / c), tuple(u / c), w, grid=TABLE_GRID,
                          grooves=b.groove_list, feed=feed)
        on_journal = -scale * film.force
        t = 0.3e-3
        ext = np.array([me * math.cos(w * t), me * math.sin(w * t) - m * g])
        residual = m * a - 2.0 * on_journal - ext
        assert np.abs(residual).max() < 1e-10 * m * g


def test_the_fed_threshold_is_that_of_the_bearings_direct_coefficients(
        threshold_against_direct) -> None:  # type: ignore[no-untyped-def]
    """The kernels' linear threshold of the fed bearing against the eigenvalues
    assembled from ``oilwhirl bearing``'s direct equilibrium, K and C there: the growth
    rate is 0 to 1e-8 of the whirl frequency (the same solutions, assembled apart; the
    table's own bound in tests/test_grooved_film.py is 1e-3)."""
    _w, growth = threshold_against_direct(FED, np.linspace(400.0, 2000.0, 17),
                                          _direct_film())
    assert growth < 1e-8


def test_direct_forces_agree_with_the_table_without_feed() -> None:
    """At ambient feed the two ways of evaluating one film differ by the table's
    interpolation alone: e/c at 733 rad/s to 3e-4 (observed 1.1e-4) and the threshold to
    1 % (observed 0.43 %: 1180.52 rad/s solved, 1175.48 tabulated; README)."""
    direct = replace(FED, bearing=_fed(0.0))
    table = replace(FED, bearing=replace(direct.bearing, forces="table"))
    assert (find_equilibrium(direct, 733.0).eccentricity_ratio
            == pytest.approx(find_equilibrium(table, 733.0).eccentricity_ratio, rel=3e-4))
    speeds = np.linspace(600.0, 2000.0, 15)
    solved = stability_vs_speed(direct, speeds).threshold_speed
    tabulated = stability_vs_speed(table, speeds).threshold_speed
    assert solved == pytest.approx(tabulated, rel=1e-2)


def test_the_feed_pressure_lifts_the_journal_and_lowers_the_threshold() -> None:
    """What 1 bar at the grooves does to the paper's rotor (README): e/c at 733 rad/s
    from 0.0606 to 0.0394, the threshold from 1180.5 to 744.0 rad/s; and the film at rest
    carries the weight (eq. 14, to 1e-12)."""
    ambient = replace(FED, bearing=_fed(0.0))
    eq = find_equilibrium(FED, 733.0)
    assert eq.eccentricity_ratio == pytest.approx(0.03943, abs=2e-5)
    assert find_equilibrium(ambient, 733.0).eccentricity_ratio == pytest.approx(0.06058,
                                                                                abs=2e-5)
    k0, c, block = film_scale(FED.bearing)
    f = direct_entries(*eq.relative_position, 0.0, 0.0, 733.0, k0, c, block.copy(), 0)
    np.testing.assert_allclose(f[:2], FED.static_load_per_bearing, rtol=1e-12, atol=1e-12)
    speeds = np.linspace(400.0, 2000.0, 17)
    assert stability_vs_speed(FED, speeds).threshold_speed == pytest.approx(744.0, rel=1e-3)
    assert stability_vs_speed(ambient, speeds).threshold_speed == pytest.approx(1180.5,
                                                                                rel=1e-3)


def test_linearize_gives_the_bearings_coefficients() -> None:
    """The film's K and C in ``linearize`` against ``bearing_state``'s at the same load:
    1e-9 of their largest entries (two assemblies of one solution)."""
    lm = linearize(FED, 733.0)
    st = bearing_state(FED.bearing, 733.0, load=float(np.hypot(*FED.static_load_per_bearing)),
                       film=_direct_film())
    assert lm.equilibrium.eccentricity_ratio == pytest.approx(st.eccentricity_ratio, rel=1e-9)
    k, c = np.asarray(st.stiffness), np.asarray(st.damping)
    assert np.abs(lm.film_stiffness - k).max() < 1e-9 * np.abs(k).max()
    assert np.abs(lm.film_damping - c).max() < 1e-9 * np.abs(c).max()


@pytest.mark.parametrize(("text", "message"), [
    ('[bearing]\nmodel = "finite"\ncavitation = "reynolds"\ngrooves = 2\n'
     'feed_pressure = "1 bar"\n', "bearing.feed_pressure above 0 needs bearing.forces = "
     "'direct'"),
    ('[bearing]\nmodel = "finite"\ncavitation = "reynolds"\nforces = "direct"\n'
     'feed_pressure = "1 bar"\n', "bearing.feed_pressure needs grooves to feed"),
    ('[bearing]\nforces = "direct"\n', "bearing.forces = 'direct' solves the Reynolds "
     "condition's film: it needs model = 'finite' and cavitation = 'reynolds'"),
    ('[bearing]\nmodel = "finite"\ncavitation = "reynolds"\ngrooves = 2\nforces = "direct"\n'
     'feed_pressure = "-1 bar"\n', "bearing.feed_pressure must be a non-negative"),
    ('[bearing]\nmodel = "finite"\ncavitation = "reynolds"\nforces = "solved"\n',
     "bearing.forces: expected one of 'table', 'direct'"),
    ('[bearing]\nmodel = "finite"\ncavitation = "reynolds"\ngrooves = 2\nforces = "direct"\n'
     'feed_pressure = "1 mm"\n', "bearing.feed_pressure"),
], ids=["table", "plain", "short", "negative", "unknown", "unit"])
def test_bad_feed_or_forces_are_one_line_and_exit_2(case_file_error, text: str,  # type: ignore[no-untyped-def]
                                                    message: str) -> None:
    assert message in case_file_error(text, ("equilibrium", "--speed", "314"))


def test_a_fed_case_file_round_trips(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """``oilwhirl init``'s writer keeps the feed and the forces (a plain bearing's file
    has them commented out, beside its grooves' keys)."""
    from oilwhirl.model.casefile import case_to_toml, load_case  # noqa: PLC0415

    path = tmp_path / "fed.toml"
    path.write_text(case_to_toml(FED))
    back = load_case(str(path)).bearing
    assert (back.feed_pressure, back.forces, back.grooves) == (FEED, "direct", 2)
    plain = case_to_toml(paper_case())
    assert '# feed_pressure = "0 kPa"' in plain
    assert '# forces = "table"' in plain


@pytest.mark.slow
def test_a_fed_case_file_runs_from_the_command_line(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """A user's case file with a feed pressure, in real processes: ``equilibrium`` says
    what Python says, its JSON names the forces and the feed, and ``oilwhirl bearing``
    solves the case's feed by default (its e/c is the equilibrium's)."""
    path = tmp_path / "fed.toml"
    path.write_text('[bearing]\nmodel = "finite"\ncavitation = "reynolds"\ngrooves = 2\n'
                    'groove_angle = "0 deg"\nforces = "direct"\nfeed_pressure = "1 bar"\n')

    def run(*argv: str) -> dict:  # type: ignore[type-arg]
        done = subprocess.run([sys.executable, "-m", "oilwhirl", *argv, "--json"],
                              capture_output=True, text=True, timeout=600, cwd=tmp_path,
                              check=False)
        assert done.returncode == 0, done.stderr
        return json.loads(done.stdout)  # type: ignore[no-any-return]

    eq = run("equilibrium", "--case", str(path), "--speed", "733")
    expected = find_equilibrium(FED, 733.0)
    assert eq["eccentricity_ratio"] == pytest.approx(expected.eccentricity_ratio, rel=1e-9)
    assert eq["film"]["feed_pressure"] == FEED
    assert eq["film"]["forces"] == "direct"
    state = run("bearing", "--case", str(path), "--speed", "733")
    assert state["eccentricity_ratio"] == pytest.approx(expected.eccentricity_ratio, rel=1e-8)


@pytest.mark.parametrize("law", [Controller.none(), Controller.pd(4.0, 2e-4)],
                         ids=["none", "pd"])
def test_the_rotors_jacobian_is_its_derivative(law: Controller,
                                               rotor_jacobian_and_differences) -> None:  # type: ignore[no-untyped-def]
    """The rigid rotor's analytic Jacobian in the fed film against central differences
    of its right-hand side: 1e-6 of its largest entry (the differences' own error; the
    active set is the same within their steps)."""
    jac, fd = rotor_jacobian_and_differences(FED, 900.0, law)
    assert np.abs(jac - fd).max() < 1e-6 * np.abs(jac).max()


@pytest.mark.slow
def test_a_beam_with_one_fed_bearing() -> None:
    """The beam example (2 kg disc, the paper's bearings at the ends; its unbalance off)
    with its right bearing grooved and fed at 1 bar, solved directly beside the left's
    short film: its statics (each film's Newton, from Python) carry the weight, the fed
    journal sits lower in its clearance than the short film's, and the structure's
    compiled right-hand side of the directly solved film (its own family of kernels)
    accelerates nothing at that equilibrium: 1e-9 of the weight's acceleration."""
    from oilwhirl.model.case import beam_case  # noqa: PLC0415
    from oilwhirl.systems import structure  # noqa: PLC0415

    base = beam_case()
    base = replace(base, discs=tuple(replace(d, unbalance_eccentricity=0.0)
                                     for d in base.discs))
    fed = replace(base.bearings[1], model="finite", cavitation="reynolds", grooves=2,
                  groove_angle=0.0, forces="direct", feed_pressure=FEED)
    case = replace(base, bearings=(base.bearings[0], fed), name="beam, one fed bearing")
    eq, ambient = find_equilibrium(case, 733.0), find_equilibrium(base, 733.0)
    loads = np.array([b["load"] for b in eq.bearings])
    assert np.sum(loads[:, 1]) == pytest.approx(sum(b["load"][1] for b in ambient.bearings),
                                                rel=1e-9)
    assert eq.bearings[1]["eccentricity_ratio"] < ambient.bearings[1]["eccentricity_ratio"]
    system = system_for(case)
    assert system._family == "direct"  # type: ignore[attr-defined]
    # the family's right-hand side alone (the system's equations compile its Jacobian
    # too, 20 s more on first use)
    rhs = structure._RHS_AT[structure.FAMILIES.index("direct")]
    n, p = system.size, system.parameters(733.0)
    accelerations = []
    for y in (np.r_[system.static_state(eq), np.zeros(n // 2)], np.zeros(n)):
        out = np.empty(n)
        assert rhs(0.0, y, p, out) == 0
        accelerations.append(out[n // 2:])
    # at rest on the centre lines only the weight pulls (a centred film, fed evenly at
    # both grooves, pushes nowhere)
    assert np.abs(accelerations[0]).max() < 1e-9 * np.abs(accelerations[1]).max()


@pytest.mark.slow
def test_ctrl_c_stops_a_transient_in_a_solved_film_promptly(tmp_path,  # type: ignore[no-untyped-def]
                                                            interrupt_on_a_terminal) -> None:
    """A real SIGINT on a terminal to ``oilwhirl simulate`` of the fed rotor ends it with
    130 within the fixture's 60 s, keeping what it integrated: a compiled call of the
    directly solved film takes at most 50 steps (about a second). With 100 000 a call,
    the first progress line (after the first call) and the answer to the Ctrl-C came
    after about 4 minutes (this test then took 265 s with a 300 s wait for the line;
    it waits 150 s)."""
    path = tmp_path / "fed.toml"
    path.write_text('[bearing]\nmodel = "finite"\ncavitation = "reynolds"\ngrooves = 2\n'
                    'groove_angle = "0 deg"\nforces = "direct"\nfeed_pressure = "1 bar"\n')
    out = tmp_path / "run.npz"
    code, text, _stdout = interrupt_on_a_terminal(
        [sys.executable, "-m", "oilwhirl", "simulate", "--case", str(path), "--speed",
         "1300", "--t-end", "1", "--out", str(out)], tmp_path, after=3.0, timeout=150.0)
    assert code == 130, text
    assert "Traceback" not in text
    assert "stopped early: interrupted at t =" in text
    meta = json.loads(str(np.load(out)["metadata"]))
    assert meta["status"] == "interrupted"
    assert 0.0 < meta["t_reached"] < 1.0
