"""The linearisation, the whirl limit cycle and the stability boundary on real rotors
(Jeffcott, tilting and beam rotors in bearings that differ), the corpus of
``tests/real_rotors.py``.

References of the checks:
- central differences of the public film force (:func:`oilwhirl.film_force`) at each
  bearing's static relative position, for each bearing's coefficients, and the shell
  law's kinematics (eq. 20 of the seed paper) for their transformation;
- the same rotor with every film replaced by a linear bearing of the coefficients that
  ``linearize`` reports: its modes come from the structure's own K and C matrices, not
  from the films' Jacobians, and must be the film rotor's eigenvalues;
- scipy's DOP853 on the system's right-hand side (an integrator independent of
  oilwhirl's) for each whirl cycle's return to its start after one period;
- the Hopf points that :func:`oilwhirl.hopf_point` finds row by row, for the points of a
  traced Hopf curve, and the same curve with the plane's axes swapped.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import solve_ivp

from oilwhirl import Bearing, Case, Controller, film_force, hopf_point, linearize, modes, simulate
from oilwhirl.analyses.boundary import stability_boundary
from oilwhirl.analyses.whirl import continue_whirl
from oilwhirl.model.case import jeffcott_case
from oilwhirl.model.casefile import case_to_toml
from oilwhirl.systems.rigid import system_for
from real_rotors import BEAM_ROTORS, JEFFCOTT_ROTORS, REAL_ROTORS, TILTING_ROTORS, TWO_BEARINGS

SPEED = 700.0  # rad/s: below every corpus rotor's threshold, above its first critical


def _film_coefficients_by_differences(bearing: Bearing, d: np.ndarray, speed: float
                                      ) -> tuple[np.ndarray, np.ndarray]:
    """K_f, C_f of the force on the shell by central differences of the public film
    force in the relative position and velocity (steps 1e-6 c and 1e-6 c omega)."""
    c = bearing.radial_clearance

    def force(dd: np.ndarray, u: np.ndarray) -> np.ndarray:
        return film_force(bearing, speed, dd, u).on_shell

    k = np.empty((2, 2))
    damping = np.empty((2, 2))
    for j in range(2):
        e = np.eye(2)[j]
        h, hv = 1e-6 * c, 1e-6 * c * speed
        k[:, j] = (force(d + h * e, np.zeros(2)) - force(d - h * e, np.zeros(2))) / (2 * h)
        damping[:, j] = (force(d, hv * e) - force(d, -hv * e)) / (2 * hv)
    return k, damping


@pytest.mark.parametrize("name", sorted(REAL_ROTORS))
def test_each_bearings_coefficients_are_differences_of_its_film_force(name: str) -> None:
    case = REAL_ROTORS[name]
    lm = linearize(case, SPEED)
    bearings = case.bearings or (case.bearing, case.bearing)
    assert len(lm.bearings) == len(bearings)
    states = lm.equilibrium.bearings
    for i, (b, coefficients) in enumerate(zip(bearings, lm.bearings, strict=True)):
        if not b.is_film:
            assert_allclose(coefficients.stiffness, b.stiffness_matrix, rtol=0)
            assert_allclose(coefficients.damping, b.damping_matrix, rtol=0)
            continue
        d = np.asarray(states[i]["relative_position"] if states
                       else lm.equilibrium.relative_position)
        kf, cf = _film_coefficients_by_differences(b, d, SPEED)
        scale_k, scale_c = np.abs(kf).max(), np.abs(cf).max()
        assert_allclose(coefficients.film_stiffness, kf, rtol=0, atol=1e-6 * scale_k)
        assert_allclose(coefficients.film_damping, cf, rtol=0, atol=1e-6 * scale_c)
        law = b.control or case.control
        # eq. (20): d = (1 + kp) q + kd v, u = (1 + kp) v + kd a
        assert_allclose(coefficients.stiffness, (1 + law.kp) * coefficients.film_stiffness,
                        rtol=1e-14)
        assert_allclose(coefficients.added_mass, law.kd * coefficients.film_damping,
                        rtol=1e-14)
    assert lm.eigenvalues.shape == (system_for(case).size,)
    assert lm.state_matrix.shape == (system_for(case).size,) * 2


def _on_linear_bearings(case: Case, lm: object) -> Case:
    """The same rotor with each film replaced by a linear bearing of the film's
    coefficients as ``linearize`` reports them (at its node or position)."""
    out = []
    for b, k in zip(case.bearings, lm.bearings, strict=True):  # type: ignore[attr-defined]
        if not b.is_film:
            out.append(b)
            continue
        s, c = k.stiffness, k.damping
        out.append(Bearing(node=b.node, position=b.position, model="linear",
                           kyy=s[0, 0], kyz=s[0, 1], kzy=s[1, 0], kzz=s[1, 1],
                           cyy=c[0, 0], cyz=c[0, 1], czy=c[1, 0], czz=c[1, 1]))
    return replace(case, bearings=tuple(out))


@pytest.mark.parametrize("name", sorted({**BEAM_ROTORS, **TILTING_ROTORS}))
def test_the_eigenvalues_are_the_rotors_on_linear_bearings_of_those_coefficients(
        name: str) -> None:
    """Two independent paths to the same linear system: the films' Jacobians inside the
    nonlinear equations, and the structure's K and C with linear bearings."""
    case = BEAM_ROTORS.get(name) or TILTING_ROTORS[name]
    if any((b.control or case.control).kd > 0 for b in case.bearings if b.is_film):
        pytest.skip("a PD law adds mass, which a linear bearing has no coefficient for")
    lm = linearize(case, SPEED)
    linear = modes(_on_linear_bearings(case, lm), SPEED).eigenvalues
    key = np.lexsort((linear.imag, linear.real))
    ref = np.sort_complex(lm.eigenvalues)
    found = np.sort_complex(linear[key])
    assert_allclose(found, ref, rtol=1e-8, atol=1e-8 * np.abs(ref).max())


ALL_REYNOLDS = replace(
    BEAM_ROTORS["beam-example"], name="beam, two Reynolds films",
    bearings=tuple(replace(b, model="finite", cavitation="reynolds")
                   for b in BEAM_ROTORS["beam-example"].bearings))
"""The beam example with both its bearings finite films under the Reynolds condition (the
corpus's Reynolds rotors have it at a later bearing than the first)."""


@pytest.mark.parametrize("law", ["none", "pd"])
@pytest.mark.parametrize("name", [*sorted(REAL_ROTORS), ALL_REYNOLDS.name])
def test_each_bearings_transient_history_is_its_film_force(name: str, law: str) -> None:
    """Every bearing's sampled force on its journal is the public film force at its
    sampled (d, u), a linear support's -K q - C v. Tolerance: the beam and tilting rotors
    evaluate the film at (d, u), so to rounding (1e-12); the Jeffcott rotor takes the
    force from its journal's equation of motion with the dense output's acceleration
    (:func:`oilwhirl.systems.jeffcott.jeffcott_outputs`), which is accurate to the
    integration's tolerance (rtol 1e-6 here, so 1e-4 of the force)."""
    case = REAL_ROTORS.get(name, ALL_REYNOLDS)
    if law == "pd":
        case = case.with_control(Controller.pd(2.0, 1e-4))
    sim = simulate(case, 800.0, t_end=0.02)
    assert sim.complete
    bearings = case.bearings or (case.bearing, case.bearing)  # a Jeffcott's one [bearing]
    assert len(sim.bearings) == len(bearings) == sim.bearing_film_force.shape[1]
    tol = 1e-4 if case.rotor.model == "jeffcott" else 1e-12
    samples = range(0, sim.t.size, max(1, sim.t.size // 12))
    for i, b in enumerate(bearings):
        assert sim.bearings[i].startswith(f"bearing {i + 1}")
        d, u = sim.bearing_relative_position[:, i], sim.bearing_relative_velocity[:, i]
        if not b.is_film:
            expected = -(d @ b.stiffness_matrix.T + u @ b.damping_matrix.T)
            assert_allclose(sim.bearing_film_force[:, i], expected, rtol=1e-13)
            assert np.isnan(sim.bearing_eccentricity_ratio[:, i]).all()
            continue
        for k in samples:
            f = film_force(b, 800.0, d[k], u[k])
            assert_allclose(sim.bearing_film_force[k, i], f.on_journal, rtol=0,
                            atol=tol * np.abs(f.on_journal).max())
            assert sim.bearing_eccentricity_ratio[k, i] == pytest.approx(
                f.eccentricity_ratio, rel=1e-12)
    first = next(i for i, b in enumerate(bearings) if b.is_film)
    assert_allclose(sim.film_force, sim.bearing_film_force[:, first], rtol=1e-15)
    assert_allclose(sim.eccentricity_ratio, np.nanmax(sim.bearing_eccentricity_ratio, axis=1),
                    rtol=1e-15)


def test_the_papers_rotor_linearises_as_before(paper: Case) -> None:
    """Its two identical bearings and eq. (21), unchanged."""
    lm = linearize(paper, 733.0)
    assert len(lm.bearings) == 2
    assert_allclose(lm.bearings[1].stiffness, lm.stiffness, rtol=0)
    assert lm.eigenvalues.shape == (4,)


def _returns_after_one_period(case: Case, speed: float, x0: np.ndarray, period: float
                              ) -> float:
    """The largest scaled distance between x0 and where scipy's DOP853 takes it after
    one period of the system's own right-hand side."""
    system = system_for(case)
    rhs = system.equations().rhs
    p = system.parameters(speed)

    def f(_t: float, y: np.ndarray) -> np.ndarray:
        out = np.empty(y.size)
        assert rhs(0.0, np.ascontiguousarray(y), p, out) == 0
        return out

    # small first and largest steps: a trial stage must not leave the clearance
    sol = solve_ivp(f, (0.0, period), x0, method="DOP853", rtol=1e-11,
                    atol=1e-12 * system.state_scale(speed), first_step=1e-6 * period,
                    max_step=period / 200)
    return float(np.abs((sol.y[:, -1] - x0) / system.state_scale(speed)).max())


WHIRL_ROTORS = {"jeffcott-two-bearings": TWO_BEARINGS["jeffcott-two-bearings"],
                "tilting-offset": TILTING_ROTORS["tilting-offset"],
                "beam-example": BEAM_ROTORS["beam-example"]}


@pytest.mark.parametrize("name", sorted(WHIRL_ROTORS))
def test_whirl_cycles_of_real_rotors_are_periodic_orbits(name: str) -> None:
    case = WHIRL_ROTORS[name].balanced()
    hp = hopf_point(case)
    branch = continue_whirl(case, hopf=hp, max_points=6)
    assert branch.speeds.size >= 4
    # born at the Hopf point with the critical pair's period
    assert branch.periods[1] == pytest.approx(2 * math.pi / hp.whirl_frequency, rel=0.05)
    assert branch.max_eccentricity_ratios[0] == pytest.approx(
        system_for(case).orbit_measures(hp.equilibrium_state[None, :])
        ["max_eccentricity_ratio"], rel=1e-12)
    for k in (1, branch.speeds.size - 1):
        gap = _returns_after_one_period(case, float(branch.speeds[k]), branch.states[k],
                                        float(branch.periods[k]))
        assert gap < 1e-6
        assert branch.trivial_multiplier_error[k] < 1e-5
    assert np.all(branch.amplitudes[1:] > 0)
    # the sizes name the station they are the rotor's at (README: the journal, a
    # Jeffcott or beam rotor's first disc, a tilting rotor's centre of mass)
    expected = {"jeffcott-two-bearings": "disc", "tilting-offset": "centre of mass",
                "beam-example": "disc 1 (node 5)"}[name]
    assert branch.station == branch.as_dict()["station"] == expected


def test_a_hopf_curve_of_a_jeffcott_rotor_is_its_hopf_points() -> None:
    """The threshold against the shaft's stiffness: each traced point is where
    hopf_point finds the threshold of that row, and swapping the axes traces the same
    curve."""
    case = JEFFCOTT_ROTORS["jeffcott-paper"]
    x_range, y_range = (900.0, 1600.0), (3e5, 3e6)
    found = stability_boundary(case, x="speed", y="rotor.shaft_stiffness", x_range=x_range,
                               y_range=y_range, kinds=("hopf",), log_y=True)
    assert found.status == "ok", found.message
    (curve,) = [c for c in found.curves if c.kind == "hopf"]
    assert len(curve.points) >= 5
    for speed, stiffness in curve.points[:: max(1, len(curve.points) // 4)]:
        row = replace(case, rotor=replace(case.rotor, shaft_stiffness=float(stiffness)))
        assert hopf_point(row).hopf_speed == pytest.approx(speed, rel=1e-6)
    swapped = stability_boundary(case, x="rotor.shaft_stiffness", y="speed",
                                 x_range=y_range, y_range=x_range, kinds=("hopf",),
                                 log_x=True)
    (other,) = [c for c in swapped.curves if c.kind == "hopf"]
    ends = np.sort(other.points[[0, -1]][:, ::-1], axis=0)
    assert_allclose(ends, np.sort(curve.points[[0, -1]], axis=0), rtol=1e-6)


def _oilwhirl(*argv: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "oilwhirl", *argv], cwd=cwd,
                          capture_output=True, text=True, timeout=600, check=False)


@pytest.mark.slow
def test_a_user_linearises_and_follows_the_whirl_of_a_jeffcott_rotor(tmp_path: Path) -> None:
    """The commands as a user runs them, in a real process, on a case file."""
    (tmp_path / "j.toml").write_text(case_to_toml(jeffcott_case()))
    run = _oilwhirl("linearize", "--speed", "700", "--case", "j.toml", "--json", cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    report = json.loads(run.stdout)
    assert len(report["bearing_coefficients"]) == 2
    assert len(report["eigenvalues"]) == system_for(jeffcott_case()).size
    text = _oilwhirl("linearize", "--speed", "700", "--case", "j.toml", cwd=tmp_path)
    assert "bearing 1" in text.stdout
    whirl = _oilwhirl("continue", "--orbit", "whirl", "--case", "j.toml", "--speed-min",
                      "800", "--speed-max", "1600", "--max-points", "5", "--json",
                      "--plot", "w.png", cwd=tmp_path)
    assert whirl.returncode in (0, 3), whirl.stderr
    branch = json.loads(whirl.stdout)
    assert len(branch["speeds"]) >= 4
    assert (tmp_path / "w.png").stat().st_size > 10_000


@pytest.mark.parametrize("name", sorted(REAL_ROTORS))
def test_the_case_as_results_carry_it_is_json(name: str) -> None:
    """Every result's metadata carries ``case.as_dict()``: a bearing's own shell law in it
    is its ``Controller.as_dict()``, so that the metadata is JSON (it was the Controller
    object, and writing a run of such a rotor ended in a TypeError)."""
    case = REAL_ROTORS[name]
    data = json.loads(json.dumps(case.as_dict(), allow_nan=False))
    for part, bearing in zip(data.get("bearings", []), case.bearings, strict=True):
        assert part["control"] == (None if bearing.control is None
                                   else bearing.control.as_dict())


def test_a_user_writes_a_run_of_a_rotor_whose_bearing_has_its_own_law(tmp_path: Path) -> None:
    """``simulate --out`` on a case file whose second bearing has its own P law, in a real
    process (before the fix: a traceback, exit 1, nothing written)."""
    (tmp_path / "r.toml").write_text(case_to_toml(TWO_BEARINGS["jeffcott-two-bearings"]))
    run = _oilwhirl("simulate", "--speed", "800", "--t-end", "0.02", "--out", "run.npz",
                    "--case", "r.toml", cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    meta = json.loads(str(np.load(tmp_path / "run.npz")["metadata"]))
    assert [b["control"] for b in meta["case"]["bearings"]] == [
        None, {"law": "p", "kp": 1.5, "kd": 0.0}]


def test_the_locus_of_a_rotor_in_several_bearings_follows_every_journal() -> None:
    """Fig. 4 and ``oilwhirl locus`` on a rotor in three bearings of their own
    clearances: each bearing's journal is the equilibrium's own (``find_equilibrium``'s
    bearings, exactly), the first also the locus's fields, the JSON lists all three and
    the figure draws one panel per journal with its clearance (it drew the first only,
    and said nothing about it). The paper's rotor keeps its two panels."""
    from oilwhirl.analyses.equilibrium import equilibrium_locus, find_equilibrium  # noqa: PLC0415
    from oilwhirl.report.plotting import plot_equilibrium_locus  # noqa: PLC0415

    case = BEAM_ROTORS["beam-three-bearings"]
    speeds = np.array([50.0, 300.0, 2000.0])
    locus = equilibrium_locus(case, speeds)
    assert locus.bearing_journal_positions is not None
    for i, w in enumerate(speeds):
        for k, bearing in enumerate(find_equilibrium(case, float(w)).bearings):
            assert_allclose(locus.bearing_journal_positions[i, k], bearing["journal_position"],
                            rtol=0, atol=0)
    assert_allclose(locus.bearing_journal_positions[:, 0], locus.journal_positions,
                    rtol=0, atol=0)
    data = json.loads(json.dumps(locus.as_dict()))
    assert [len(b["journal_positions"]) for b in data["bearings"]] == [3, 3, 3]
    titles = [ax.get_title() for ax in plot_equilibrium_locus([locus]).axes]
    clearances = [f"c = {b.radial_clearance * 1e6:g} µm" for b in case.bearings]
    assert len(titles) == 4
    assert all(c in t for c, t in zip(clearances, titles, strict=False))
    paper = equilibrium_locus(Case(), speeds)
    assert paper.bearing_journal_positions is None
    assert "bearings" not in paper.as_dict()
    assert len(plot_equilibrium_locus([paper]).axes) == 2
