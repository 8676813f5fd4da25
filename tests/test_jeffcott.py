"""The Jeffcott rotor and the modal analysis that runs on every rotor model.

References of the checks: the paper's closed-form linearisation (eqs. 16-21, in
:mod:`oilwhirl.analyses.linear`) for the generic state matrix; central differences for
the analytic Jacobian; the Jeffcott rotor's linear equations assembled by hand from the
films' stiffness and damping (Friswell et al., *Dynamics of Rotating Machines*, 2010,
Section 5.5) for its state matrix; and two exact limits (a stiff shaft is the rigid
rotor, the journals' antisymmetric motion is a rigid rotor of the journals' mass).
"""

from __future__ import annotations

import itertools
import json
import math
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose

from conftest import OTHER_ROTORS
from oilwhirl import (
    Bearing,
    Case,
    Controller,
    Rotor,
    campbell,
    continue_periodic,
    film_force,
    find_equilibrium,
    floquet,
    hopf_point,
    linearize,
    modes,
    run_up,
    simulate,
    stability_vs_speed,
    summarize,
)
from oilwhirl.analyses.linear import state_matrix, system_state_matrix
from oilwhirl.errors import InputError
from oilwhirl.model.casefile import case_to_toml
from oilwhirl.systems.jeffcott import JeffcottRotor
from oilwhirl.systems.jeffcott_structure import JeffcottStructure
from oilwhirl.systems.rigid import system_for
from real_rotors import JEFFCOTT_ROTORS, TWO_BEARINGS

LAWS = [Controller.none(), Controller.p(2.0), Controller.pd(5.0, 1.0),
        Controller.pd(1.0, 1e-3)]
LAW_IDS = ["none", "p2", "pd5-1", "pd1-1ms"]


def _rigid_of(case: Case, *, mass: float | None = None, gravity: float | None = None
              ) -> Case:
    """The rigid rotor in the same bearings with the same load per bearing."""
    r = case.rotor
    rotor = replace(r, model="rigid", mass=r.total_mass if mass is None else mass)
    return replace(case, rotor=rotor, gravity=case.gravity if gravity is None else gravity)


@pytest.mark.parametrize("law", LAWS, ids=LAW_IDS)
def test_state_matrix_of_the_system_is_the_closed_form(corpus, law) -> None:  # type: ignore[no-untyped-def]
    """The generic derivation (the system's Jacobian at its equilibrium) against the
    rigid rotor's closed form of eqs. (16)-(21), on every rotor of the corpus."""
    for name, case in corpus.items():
        c = case.with_control(law)
        speed = 733.0
        lm = linearize(c, speed)
        closed = state_matrix(c.rotor.mass, lm.stiffness, lm.damping, lm.added_mass)
        generic = system_state_matrix(c, speed, equilibrium=lm.equilibrium)
        assert_allclose(generic, closed, rtol=1e-9, atol=1e-9 * np.abs(closed).max(),
                        err_msg=name)


@pytest.mark.parametrize("law", LAWS, ids=LAW_IDS)
@pytest.mark.parametrize("name", [*sorted(JEFFCOTT_ROTORS), *TWO_BEARINGS])
def test_jeffcott_jacobian_against_central_differences(name, law) -> None:  # type: ignore[no-untyped-def]
    case = {**JEFFCOTT_ROTORS, **TWO_BEARINGS}[name].with_control(law)
    speed = 600.0
    system = system_for(case)
    p = system.parameters(speed, acceleration=30.0)
    eq = find_equilibrium(case, speed)
    size = system.state_scale(speed)  # c and c omega over the law's kinematic gain
    x = system.static_state(eq) + 0.03 * size[:6] * np.arange(1, 7) / 6
    y = np.r_[x, 0.05 * size[6:] * np.cos(np.arange(6))]
    equations = system.equations()
    jac, dfdt = np.empty((12, 12)), np.empty(12)
    assert equations.jacobian(0.01, y, p, jac, dfdt) == 0

    def f(t: float, yy: np.ndarray) -> np.ndarray:
        out = np.empty(12)
        assert equations.rhs(t, np.ascontiguousarray(yy), p, out) == 0
        return out

    scale = size * 1e-7
    fd = np.column_stack([(f(0.01, y + scale[j] * np.eye(12)[j])
                           - f(0.01, y - scale[j] * np.eye(12)[j])) / (2 * scale[j])
                          for j in range(12)])
    col = np.abs(fd).max(axis=0) + 1e-300
    assert np.max(np.abs(jac - fd) / col) < 1e-5
    dt = 1e-7
    assert_allclose(dfdt, (f(0.01 + dt, y) - f(0.01 - dt, y)) / (2 * dt), rtol=1e-5,
                    atol=1e-6 * np.abs(f(0.01, y)).max())


@pytest.mark.parametrize("law", LAWS, ids=LAW_IDS)
@pytest.mark.parametrize("name", sorted(JEFFCOTT_ROTORS))
def test_jeffcott_state_matrix_against_hand_assembly(name, law) -> None:  # type: ignore[no-untyped-def]
    """M a + C v + K x = 0 written out: the disc on the shaft, each journal on the shaft
    and its film under the law (stiffness (1 + kp) Kf, damping kd Kf + (1 + kp) Cf,
    added mass kd Cf, eq. 20); the films' Kf and Cf from the rigid rotor of the same
    load per bearing, whose equilibrium is the journals'."""
    case = JEFFCOTT_ROTORS[name].with_control(law)
    speed = 900.0
    lm = linearize(_rigid_of(case), speed)
    r, i2 = case.rotor, np.eye(2)
    k = r.shaft_stiffness
    mass = np.zeros((6, 6))
    damping = np.zeros((6, 6))
    stiffness = np.kron(np.array([[1.0, -0.5, -0.5], [-0.5, 0.25, 0.25],
                                  [-0.5, 0.25, 0.25]]) * k, i2)
    mass[:2, :2] = r.mass * i2
    for j in (1, 2):
        s = slice(2 * j, 2 * j + 2)
        mass[s, s] = r.journal_mass * i2 + lm.added_mass
        damping[s, s] = lm.damping
        stiffness[s, s] += lm.stiffness
    minv = np.linalg.inv(mass)
    expected = np.block([[np.zeros((6, 6)), np.eye(6)], [-minv @ stiffness, -minv @ damping]])
    got = system_state_matrix(case, speed)
    assert_allclose(got, expected, rtol=1e-9, atol=1e-9 * np.abs(expected).max())


@pytest.mark.parametrize("law", [Controller.none(), Controller.p(1.0)], ids=["none", "p1"])
@pytest.mark.parametrize("name", ["jeffcott-paper", "jeffcott-heavy"])
def test_stiff_shaft_reproduces_the_rigid_threshold(name, law) -> None:  # type: ignore[no-untyped-def]
    """Issue 18's check: a Jeffcott rotor on a shaft 1e8 times stiffer than its films
    loses stability where the rigid rotor of its mass does, to 1e-6."""
    case = JEFFCOTT_ROTORS[name].with_control(law)
    stiff = replace(case, rotor=replace(case.rotor, shaft_stiffness=1e14))
    speeds = np.linspace(100.0, 8000.0, 80)
    flexible = stability_vs_speed(stiff, speeds, xtol=1e-9)
    rigid = stability_vs_speed(_rigid_of(case), speeds, xtol=1e-9)
    assert rigid.threshold_speed is not None
    assert flexible.threshold_speed == pytest.approx(rigid.threshold_speed, rel=1e-6)
    assert flexible.whirl_ratio_at_threshold == pytest.approx(
        rigid.whirl_ratio_at_threshold, rel=1e-6)


def test_a_softer_shaft_loses_stability_sooner() -> None:
    """Flexibility lowers the threshold (Friswell et al. 2010, Section 5.5; Muszynska,
    *Rotordynamics*, 2005, ch. 5): monotonic in the shaft's stiffness."""
    base = JEFFCOTT_ROTORS["jeffcott-paper"]
    thresholds = []
    for k in (1e8, 1e7, 1e6, 3e5):
        case = replace(base, rotor=replace(base.rotor, shaft_stiffness=k))
        sa = stability_vs_speed(case, np.linspace(100.0, 3000.0, 59))
        assert sa.threshold_speed is not None
        thresholds.append(sa.threshold_speed)
    assert all(a > b for a, b in itertools.pairwise(thresholds))


@pytest.mark.parametrize("name", sorted(JEFFCOTT_ROTORS))
def test_antisymmetric_journal_motion_is_a_rigid_rotor_of_the_journals_mass(name) -> None:  # type: ignore[no-untyped-def]
    """Journals moving opposite to each other leave the disc and the shaft at rest, so
    each rides its film alone: the eigenvalues of a rigid rotor of mass 2 m_j whose
    gravity gives it the Jeffcott journal's load, (m_d / 2 + m_j) g, are exact
    eigenvalues of the Jeffcott rotor."""
    case = JEFFCOTT_ROTORS[name]
    r = case.rotor
    gravity = case.gravity * (0.5 * r.mass + r.journal_mass) / r.journal_mass
    rigid = linearize(_rigid_of(case, mass=2 * r.journal_mass, gravity=gravity), 700.0)
    jeffcott = modes(case, 700.0).eigenvalues
    for lam in rigid.eigenvalues:
        assert np.min(np.abs(jeffcott - lam)) <= 1e-9 * abs(lam)


def test_modes_of_the_paper_rotor() -> None:
    """The rigid rotor's oscillating modes are eq. (21)'s complex pairs (one below the
    merge at 1108 rad/s, two above it), and the mode that loses stability at 1359 rad/s,
    the oil whirl, whirls forward (Muszynska 2005, ch. 5: in the sense of rotation)."""
    from oilwhirl import paper_case  # noqa: PLC0415

    for speed, count in ((733.0, 1), (1500.0, 2)):
        ma = modes(paper_case(), speed)
        lm = linearize(paper_case(), speed)
        upper = np.sort(lm.eigenvalues.imag[lm.eigenvalues.imag > 0])
        assert upper.size == count
        assert_allclose(ma.natural_frequencies, upper, rtol=1e-12)
        least_damped = int(np.argmin(ma.log_decrements))
        assert ma.whirl_directions[least_damped] == "forward"
        assert ma.is_stable == lm.is_stable == (speed < 1359.35)
        assert (ma.log_decrements[least_damped] > 0) == (speed < 1359.35)
        sizes = np.sqrt((abs(ma.mode_shapes) ** 2).sum(axis=2))
        assert_allclose(sizes.max(axis=1), 1.0)


def test_jeffcott_modes_hold_the_bending_mode() -> None:
    """With films far stiffer than the shaft, the bending pair lies just below the disc's
    own sqrt(k / m_d) on rigid supports (Jeffcott 1919), forward and backward, and moves
    the disc most."""
    case = JEFFCOTT_ROTORS["jeffcott-paper"]
    ma = modes(case, 1000.0)
    bending = math.sqrt(case.rotor.shaft_stiffness / case.rotor.mass)
    near = np.flatnonzero(np.abs(ma.natural_frequencies / bending - 1) < 0.01)
    assert near.size == 2
    assert {ma.whirl_directions[k] for k in near} == {"forward", "backward"}
    assert all(np.argmax(np.abs(ma.mode_shapes[k]).sum(axis=1)) == 0 for k in near)
    assert ma.stations == ("disc", "bearing 1", "bearing 2")


def test_two_bearing_tables_alike_are_the_one_bearing_table() -> None:
    """The paper's bearing given twice as [[bearing]] tables: the same eigenvalues and
    static state, bit for bit."""
    one = JEFFCOTT_ROTORS["jeffcott-paper"]
    two = replace(one, bearings=(one.bearing, one.bearing))
    assert_allclose(modes(two, 900.0).eigenvalues, modes(one, 900.0).eigenvalues, rtol=0,
                    atol=0)
    s_one, s_two = system_for(one), system_for(two)
    assert_allclose(s_two.static_state(find_equilibrium(two, 900.0)),
                    s_one.static_state(find_equilibrium(one, 900.0)), rtol=1e-15)


def test_two_different_bearings_each_carry_half_the_disc() -> None:
    """Statically determinate (a massless shaft, the disc at mid-span): each film carries
    half the disc and its journal whatever the films; the journals sit where their own
    films do under that load (the rigid rotor's statics per bearing), the disc below the
    line through them by m_d g / k."""
    case = TWO_BEARINGS["jeffcott-two-bearings"]
    eq = find_equilibrium(case, 800.0)
    r = case.rotor
    load = (0.5 * r.mass + r.journal_mass) * case.gravity
    for state, bearing in zip(eq.bearings, case.bearings, strict=True):
        assert state["load"][1] == pytest.approx(-load, rel=1e-15)
        law = bearing.control or case.control
        alone = find_equilibrium(Case(rotor=Rotor(mass=2 * load / case.gravity),
                                      bearing=replace(bearing, control=None), control=law),
                                 800.0)
        assert_allclose(state["journal_position"], alone.journal_position, rtol=1e-12)
    x = system_for(case).static_state(eq)
    assert_allclose(x[:2], 0.5 * (x[2:4] + x[4:6]) + [0.0, -r.mass * case.gravity
                                                       / r.shaft_stiffness], rtol=1e-12)
    assert eq.bearings[0]["eccentricity_ratio"] != pytest.approx(
        eq.bearings[1]["eccentricity_ratio"], rel=1e-3)
    # its balanced dynamics are at rest there
    balanced = case.replace_path("rotor.unbalance_eccentricity", 0.0)
    system = system_for(balanced)
    y = np.r_[system.static_state(find_equilibrium(balanced, 800.0)), np.zeros(6)]
    out = np.empty(12)
    assert system.equations().rhs(0.0, y, system.parameters(800.0), out) == 0
    assert np.abs(out[6:]).max() < 1e-9


@pytest.mark.parametrize("law", LAWS, ids=LAW_IDS)
@pytest.mark.parametrize("name", [*sorted(JEFFCOTT_ROTORS), "jeffcott-two-bearings"])
def test_the_jeffcott_structure_is_the_jeffcott_kernel(name, law) -> None:  # type: ignore[no-untyped-def]
    """The Jeffcott rotor on the structure's equations (what runs a Reynolds film,
    ``systems/jeffcott_structure.py``) against its own kernel, written apart, in films
    both take: right-hand side and Jacobian at a state off equilibrium to rounding, the
    static state, and the eigenvalues at it to 1e-9."""
    case = {**JEFFCOTT_ROTORS, **TWO_BEARINGS}[name].with_control(law)
    kernel = system_for(case)
    structure = JeffcottStructure(case=case, control=case.control)
    assert isinstance(kernel, JeffcottRotor)
    order = np.r_[[2, 3, 4, 5, 0, 1], np.array([2, 3, 4, 5, 0, 1]) + 6]  # journals first
    speed = 700.0
    eq = find_equilibrium(case, speed)
    assert_allclose(structure.static_state(eq), kernel.static_state(eq)[order[:6]],
                    rtol=1e-15)
    rng = np.random.default_rng(5)
    yk = np.r_[kernel.static_state(eq), np.zeros(6)] + rng.standard_normal(12) * 0.1 * (
        kernel.state_scale(speed))
    ys = yk[order]
    pk = kernel.parameters(speed, acceleration=20.0, phase=0.3)
    ps = structure.parameters(speed, acceleration=20.0, phase=0.3)
    out_k, out_s = np.empty(12), np.empty(12)
    assert kernel.equations().rhs(0.01, yk, pk, out_k) == 0
    assert structure.equations().rhs(0.01, ys, ps, out_s) == 0
    assert_allclose(out_s, out_k[order], rtol=1e-12, atol=1e-12 * np.abs(out_k).max())
    jk, js, dk, ds = np.empty((12, 12)), np.empty((12, 12)), np.empty(12), np.empty(12)
    kernel.equations().jacobian(0.01, yk, pk, jk, dk)
    structure.equations().jacobian(0.01, ys, ps, js, ds)
    assert_allclose(js, jk[np.ix_(order, order)], rtol=1e-11, atol=1e-11 * np.abs(jk).max())
    ek = np.sort_complex(np.linalg.eigvals(_jacobian_at_rest(kernel, eq, speed)))
    es = np.sort_complex(np.linalg.eigvals(_jacobian_at_rest(structure, eq, speed)))
    assert_allclose(es, ek, rtol=1e-9, atol=1e-9 * np.abs(ek).max())


def _jacobian_at_rest(system, eq, speed: float) -> np.ndarray:  # type: ignore[no-untyped-def]
    y = np.r_[system.static_state(eq), np.zeros(6)]
    jac, dfdt = np.empty((12, 12)), np.empty(12)
    system.equations().jacobian(0.0, y, system.parameters(speed), jac, dfdt)
    return jac


def test_a_stiff_jeffcott_rotor_in_reynolds_films_is_the_rigid_rotor_in_them() -> None:
    """The Reynolds condition's film takes the structure's Newton on the journals'
    accelerations; the paper's rigid rotor has its own one-journal Newton
    (``systems/rigid.py``). As the shaft stiffens the Jeffcott rotor's Hopf speed tends
    to the rigid rotor's of its total mass (the limit, as for the affine films above),
    its offset proportional to the shaft's compliance (-2.4e-7 at 1e12 N/m, -2.4e-8 at
    1e13, measured): Richardson's extrapolation in 1/k from those two is the rigid
    rotor's to 1e-9 (observed 2e-11). A stiffer shaft only adds rounding (1e14 and
    1e15 N/m land 1e-8 and 2.4e-8 above it). On its own 1 MN/m shaft it is lower."""
    film = replace(Bearing(), model="finite", cavitation="reynolds")
    case = replace(JEFFCOTT_ROTORS["jeffcott-paper"], bearing=film)
    assert isinstance(system_for(case), JeffcottStructure)

    def on(stiffness: float) -> float:
        return hopf_point(replace(case, rotor=replace(case.rotor,
                                                      shaft_stiffness=stiffness))).hopf_speed

    rigid = hopf_point(_rigid_of(case)).hopf_speed
    w12, w13 = on(1e12), on(1e13)
    assert w13 == pytest.approx(rigid, rel=1e-7)
    assert w13 + (w13 - w12) / 9.0 == pytest.approx(rigid, rel=1e-9)
    assert hopf_point(case).hopf_speed < 0.9 * rigid


def _oilwhirl(*argv: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "oilwhirl", *argv], cwd=cwd, text=True,
                          capture_output=True, timeout=300, check=False)


def test_modes_command_on_a_jeffcott_case_file(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """What a user does: write the example, read its modes as JSON."""
    made = _oilwhirl("init", "--rotor", "jeffcott", "rotor.toml", cwd=tmp_path)
    assert made.returncode == 0, made.stderr
    run = _oilwhirl("modes", "--speed", "1000", "--case", "rotor.toml", "--json",
                    cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    out = json.loads(run.stdout)
    for key in ("natural_frequencies", "log_decrements", "whirl_directions", "mode_shapes",
                "stations", "stable"):
        assert key in out
    assert out["natural_frequencies"] == sorted(out["natural_frequencies"])
    assert out["rotor_model"] == "jeffcott"
    assert set(out["whirl_directions"]) <= {"forward", "backward"}
    assert set(out["mode_shapes"][0]) == {"disc", "bearing 1", "bearing 2"}
    table = _oilwhirl("modes", "--speed", "1000", "--case", "rotor.toml", cwd=tmp_path)
    assert table.returncode == 0
    assert "forward" in table.stdout


@pytest.mark.parametrize(("rotor", "argv", "message"), [
    ('model = "flexible"', ["modes", "--speed", "500"], "rotor.model: expected one of"),
    ('model = "jeffcott"\nshaft_stiffness = "-1 N/m"', ["modes", "--speed", "500"],
     "rotor.shaft_stiffness must be a positive"),
    ('model = "jeffcott"\nshaft_stiffness = "2 kg"', ["modes", "--speed", "500"],
     "stiffness"),
    ('model = "jeffcott"\njournal_mass = "-1 kg"', ["linearize", "--speed", "500"],
     "rotor.journal_mass"),
])
def test_bad_rotor_input_is_one_line_and_exit_2(case_file_error, rotor, argv, message) -> None:  # type: ignore[no-untyped-def]
    assert message in case_file_error(f"[rotor]\n{rotor}\n", argv)


_JEFF = '[rotor]\nmodel = "jeffcott"\n'


@pytest.mark.parametrize(("text", "message"), [
    (_JEFF + "[[bearing]]\n" * 3, "takes two [[bearing]] tables"),
    (_JEFF + '[[bearing]]\n[[bearing]]\nmodel = "linear"\nkyy = "1 MN/m"\n',
     "bearing[1]: a Jeffcott rotor runs in oil films"),
    (_JEFF + "[[bearing]]\nnode = 1\n[[bearing]]\n", "without node or position"),
    (_JEFF + '[bearing]\nkyy = "1 MN/m"\n', "need model = 'linear'"),
])
def test_bad_jeffcott_bearings_are_one_line_and_exit_2(case_file_error, text, message) -> None:  # type: ignore[no-untyped-def]
    assert message in case_file_error(text)


def test_a_jeffcott_case_in_two_bearing_tables_runs_from_its_file(tmp_path) -> None:  # type: ignore[no-untyped-def]
    from oilwhirl.model.casefile import case_to_toml  # noqa: PLC0415

    case = TWO_BEARINGS["jeffcott-two-bearings"]
    (tmp_path / "rotor.toml").write_text(case_to_toml(case))
    run = _oilwhirl("equilibrium", "--speed", "800", "--case", "rotor.toml", "--json",
                    cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    out = json.loads(run.stdout)
    assert [b["control"]["law"] for b in out["bearings"]] == ["none", "p"]


def test_every_rotor_model_is_a_modal_system() -> None:
    from oilwhirl import paper_case  # noqa: PLC0415
    from oilwhirl.systems.protocol import ModalSystem  # noqa: PLC0415

    for case in (paper_case(), *JEFFCOTT_ROTORS.values()):
        system = system_for(case)
        assert isinstance(system, ModalSystem)
        assert system.size == 2 * 2 * len(system.stations)


def test_campbell_follows_the_modes_and_finds_the_critical_speed() -> None:
    """Each speed's column set is that speed's modes; the forward bending mode crosses
    1x within 0.1 % of the disc's own sqrt(k / m_d) on rigid supports (Jeffcott 1919:
    the films are ten times stiffer than the shaft), and the first mode with a negative
    log decrement appears where the linear threshold is."""
    case = JEFFCOTT_ROTORS["jeffcott-paper"]
    speeds = np.linspace(200.0, 2000.0, 37)
    cd = campbell(case, speeds)
    for i in (0, 18, 36):
        present = np.sort(cd.natural_frequencies[i][~np.isnan(cd.natural_frequencies[i])])
        assert_allclose(present, modes(case, speeds[i]).natural_frequencies, rtol=1e-12)
    assert len(cd.critical_speeds) == 1
    bending = math.sqrt(case.rotor.shaft_stiffness / case.rotor.mass)
    assert cd.critical_speeds[0][0] == pytest.approx(bending, rel=1e-3)
    sa = stability_vs_speed(case, speeds)
    assert sa.threshold_speed is not None
    assert cd.growing_from is not None
    assert cd.growing_from >= sa.threshold_speed > cd.growing_from - (speeds[1] - speeds[0])
    assert cd.as_dict()["critical_speeds"][0]["mode"] == cd.critical_speeds[0][1] + 1


def test_campbell_command(tmp_path) -> None:  # type: ignore[no-untyped-def]
    made = _oilwhirl("init", "--rotor", "jeffcott", "rotor.toml", cwd=tmp_path)
    assert made.returncode == 0, made.stderr
    run = _oilwhirl("campbell", "--speed-min", "200", "--speed-max", "2000", "--points",
                    "19", "--case", "rotor.toml", "--json", "--plot", "campbell.png",
                    cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    out = json.loads(run.stdout)
    assert len(out["speeds"]) == 19
    assert len(out["natural_frequencies"]) == 19
    assert [round(c["speed"]) for c in out["critical_speeds"]] == [1213]
    assert (tmp_path / "campbell.png").stat().st_size > 10_000
    bad = _oilwhirl("campbell", "--speed-min", "2000", "--speed-max", "200", cwd=tmp_path)
    assert bad.returncode == 2
    assert len(bad.stderr.strip().splitlines()) == 1


def test_campbell_from_overdamped_speeds_warns_of_nothing(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """The 100 kg rotor in long bearings has no oscillating mode below about 60 rad/s: its
    rows of the diagram are all NaN, which once leaked numpy's "All-NaN slice" warning
    to the user's terminal."""
    (tmp_path / "long.toml").write_text(case_to_toml(OTHER_ROTORS["long"]))
    run = _oilwhirl("campbell", "--speed-min", "31", "--speed-max", "619", "--points", "40",
                    "--case", "long.toml", "--json", cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    assert "warning" not in run.stderr.lower(), run.stderr
    out = json.loads(run.stdout)
    assert all(x is None for x in out["natural_frequencies"][0])  # overdamped at 31 rad/s
    cd = campbell(OTHER_ROTORS["long"], np.linspace(31.0, 619.0, 40))
    assert cd.growing_from is not None
    assert out["log_decrements"][-1] == [None if np.isnan(x) else x
                                         for x in cd.log_decrements[-1]]


def _literal_jeffcott_rhs(case: Case, w: float):  # type: ignore[no-untyped-def]
    """The Jeffcott rotor's equations written apart from its kernels (the module
    docstring of oilwhirl.systems.jeffcott), the films from oilwhirl.film_force, the
    journals' accelerations solved from the films' affine dependence on them."""
    r, law = case.rotor, case.control
    kp1, kd = 1.0 + law.kp, law.kd
    me = r.mass * r.unbalance_eccentricity * w * w

    def rhs(t, y):  # type: ignore[no-untyped-def]
        q, v = y[:6].reshape(3, 2), y[6:].reshape(3, 2)
        s = r.shaft_stiffness * (q[0] - 0.5 * (q[1] + q[2]))
        a = np.empty((3, 2))
        a[0] = (np.array([me * math.cos(w * t), me * math.sin(w * t)]) - s) / r.mass
        a[0, 1] -= case.gravity
        for j in (1, 2):
            d = kp1 * q[j] + kd * v[j]
            f0 = film_force(case.bearing, w, d, kp1 * v[j]).on_journal
            dfdu = np.column_stack([film_force(case.bearing, w, d, kp1 * v[j] + e).on_journal
                                    - f0 for e in np.eye(2)])
            ext = 0.5 * s + f0 - np.array([0.0, r.journal_mass * case.gravity])
            a[j] = np.linalg.solve(r.journal_mass * np.eye(2) - kd * dfdu, ext)
        return np.r_[y[6:], a.ravel()]

    return rhs


@pytest.mark.parametrize("law", LAWS, ids=LAW_IDS)
def test_jeffcott_kernels_are_the_literal_equations(law) -> None:  # type: ignore[no-untyped-def]
    """The compiled right-hand side against the equations written out above, at states
    around the equilibrium, for every law."""
    case = JEFFCOTT_ROTORS["jeffcott-paper"].with_control(law)
    speed = 800.0
    system = system_for(case)
    p = system.parameters(speed)
    size = system.state_scale(speed)
    literal = _literal_jeffcott_rhs(case, speed)
    base = np.r_[system.static_state(find_equilibrium(case, speed)),
                 np.zeros(6)]
    rng = np.random.default_rng(18)
    for _ in range(5):
        y = base + 0.2 * size * rng.uniform(-1, 1, 12)
        t = float(rng.uniform(0, 0.01))
        out = np.empty(12)
        assert system.equations().rhs(t, np.ascontiguousarray(y), p, out) == 0
        assert_allclose(out, literal(t, y), rtol=1e-10, atol=1e-12 * np.abs(out).max())


@pytest.mark.slow
@pytest.mark.parametrize("law", [Controller.none(), Controller.pd(5.0, 1.0)],
                         ids=["none", "pd5-1"])
def test_jeffcott_floquet_against_scipy(law, monodromy_by_differences) -> None:  # type: ignore[no-untyped-def]
    """The shooting's orbit is periodic and its multipliers (oilwhirl's variational
    equations, 12 + 144 + 12 + 1 states, by its own integrators) agree with the
    monodromy matrix of central differences of trajectories that scipy's DOP853
    integrates at rtol 1e-12 (its right-hand side the compiled one, checked against the
    literal equations above), to 1e-6."""
    from scipy.integrate import solve_ivp  # noqa: PLC0415

    case = JEFFCOTT_ROTORS["jeffcott-paper"].with_control(law)
    speed = 500.0
    result = floquet(case, speed)
    system = system_for(case)
    p, equations = system.parameters(speed), system.equations()

    def rhs(t: float, y: np.ndarray) -> np.ndarray:
        out = np.empty(12)
        assert equations.rhs(t, np.ascontiguousarray(y), p, out) == 0
        return out

    scale = system.state_scale(speed)
    x0, period = result.initial_state, result.period
    tolerances = {"rtol": 1e-12, "atol": 1e-14 * scale, "max_step": period / 2000}
    end = solve_ivp(rhs, (0.0, period), x0, method="DOP853", **tolerances).y[:, -1]
    assert np.abs((end - x0) / scale).max() < 1e-8
    phi = monodromy_by_differences(rhs, x0, period, 1e-5 * scale, **tolerances)
    ref = np.linalg.eigvals(phi)
    for mu in result.multipliers[np.abs(result.multipliers) > 1e-3]:
        assert np.min(np.abs(ref - mu)) < 1e-6, (mu, ref)


def test_jeffcott_floquet_on_a_stiff_shaft_is_the_rigid_rotors() -> None:
    """On a shaft of 1e10 N/m (its own frequency 160 times the speed) the rigid rotor's
    multipliers, with the same unbalance force, are among the Jeffcott rotor's to
    (speed / shaft frequency)^2 = 4e-5 (measured 1.8e-5)."""
    base = JEFFCOTT_ROTORS["jeffcott-paper"]
    r = base.rotor
    stiff = replace(base, rotor=replace(r, shaft_stiffness=1e10))
    rigid = replace(base, rotor=replace(r, model="rigid", mass=r.total_mass,
                                        unbalance_eccentricity=r.unbalance_eccentricity
                                        * r.mass / r.total_mass))
    flexible = floquet(stiff, 733.0).multipliers
    for mu in floquet(rigid, 733.0).multipliers[:2]:
        assert np.min(np.abs(flexible - mu)) < 4e-5 * abs(mu)


def test_continue_runs_on_a_jeffcott_rotor() -> None:
    """The forced branch of a Jeffcott rotor, followed from 300 to 700 rad/s: its first
    period doubling is where one shooting's largest multiplier passes -1."""
    case = JEFFCOTT_ROTORS["jeffcott-paper"]
    branch = continue_periodic(case, 300.0, 700.0)
    assert branch.status == "ok"
    doublings = [b for b in branch.bifurcations if b.kind == "period_doubling"]
    assert doublings
    first = doublings[0].speed
    below, above = floquet(case, first - 2.0), floquet(case, first + 2.0)
    assert below.stable
    assert not above.stable


def test_oil_whip_locks_onto_the_bending_mode() -> None:
    """Muszynska (*Rotordynamics*, 2005, ch. 5; Phys. 1986): below twice the shaft's
    natural frequency the film drives a whirl at half the speed; above it the whirl
    locks onto that frequency, sqrt(k / m_d) = 1212.7 rad/s here, while the speed goes
    on rising (oil whip), and the disc's deflection takes the film forces to kN."""
    case = JEFFCOTT_ROTORS["jeffcott-paper"]
    bending = math.sqrt(case.rotor.shaft_stiffness / case.rotor.mass)
    whirl = summarize(simulate(case, 2000.0, t_end=1.5)).windows[-1]
    assert whirl.frequency_ratio == pytest.approx(0.5, abs=0.005)
    run = simulate(case, 3200.0, t_end=1.5)
    whip = summarize(run).windows[-1]
    assert 2 * math.pi * whip.dominant_frequency_hz == pytest.approx(bending, rel=0.01)
    assert whip.frequency_ratio < 0.4
    assert run.stations == ("disc", "bearing 1", "bearing 2")
    assert run.station_position is not None
    assert run.station_position.shape == (run.t.size, 3, 2)
    assert_allclose(run.station_position[:, 1], run.journal_position)


def test_jeffcott_transient_film_force_is_the_film_model() -> None:
    """The film force a Jeffcott run reports (from the journal's equation of motion, as
    the rigid rotor's) is the film model's own force at the run's relative position
    and velocity (oilwhirl.film_force), to 1e-4 of its size."""
    case = JEFFCOTT_ROTORS["jeffcott-paper"]
    run = simulate(case, 1000.0, t_end=0.2)
    assert run.status == "ok"
    for k in np.linspace(run.t.size // 2, run.t.size - 1, 7).astype(int):
        expected = film_force(case.bearing, 1000.0, run.relative_position[k],
                              run.journal_velocity[k]).on_journal
        assert_allclose(run.film_force[k], expected, atol=1e-4 * np.abs(expected).max())


def test_a_wrong_initial_state_for_a_jeffcott_rotor() -> None:
    with pytest.raises(InputError, match="12 finite numbers"):
        simulate(JEFFCOTT_ROTORS["jeffcott-paper"], 500.0, t_end=0.1, initial=np.zeros(4))


@pytest.mark.slow
def test_run_up_shows_whirl_then_whip() -> None:
    """Issue 18's check, the waterfall engineers draw: through a run-up from 1000 to
    3200 rad/s the subsynchronous vibration runs at half the speed and then, above
    twice the bending frequency (2425 rad/s), stays locked near it (Muszynska 2005,
    ch. 5) while the speed goes on rising."""
    case = JEFFCOTT_ROTORS["jeffcott-paper"]
    bending = math.sqrt(case.rotor.shaft_stiffness / case.rotor.mass)
    ru = run_up(case, 1000.0, 3200.0, 200.0)
    up = ru.up
    assert up is not None
    whirl = (up.speeds > 1500) & (up.speeds < 2200)
    assert_allclose(up.subsynchronous_ratio[whirl], 0.5, atol=0.01)
    whip = up.speeds > 2800
    assert_allclose(up.subsynchronous_ratio[whip] * up.speeds[whip], bending, rtol=0.02)
    assert up.subsynchronous_ratio[-1] < 0.4


@pytest.mark.slow
@pytest.mark.parametrize("law", [Controller.none(), Controller.pd(5.0, 1.0)],
                         ids=["none", "pd5-1"])
@pytest.mark.parametrize("name", sorted(JEFFCOTT_ROTORS))
def test_shooting_converges_on_every_jeffcott_rotor(name, law) -> None:  # type: ignore[no-untyped-def]
    """Issue 17's corpus goal on the Jeffcott rotors: every shooting on a speed grid from
    300 to 1500 rad/s converges, uncontrolled and under PD, to an orbit inside the
    clearance."""
    case = JEFFCOTT_ROTORS[name].with_control(law)
    for speed in np.linspace(300.0, 1500.0, 7):
        result = floquet(case, float(speed))
        assert result.max_eccentricity_ratio < 1.0


def test_hopf_point_of_a_jeffcott_rotor() -> None:
    """The Hopf point of the balanced Jeffcott rotor is where `stability_vs_speed` finds
    its threshold, and on a stiff shaft it is the rigid rotor's, subcritical as the
    rigid rotor's is (l1 = +13.0 there; l1's size depends on the eigenvector's
    normalisation in 12 states, its sign does not)."""
    case = JEFFCOTT_ROTORS["jeffcott-paper"]
    hp = hopf_point(case)
    sa = stability_vs_speed(replace(case, rotor=replace(case.rotor,
                                                        unbalance_eccentricity=0.0)),
                            np.linspace(100.0, 3000.0, 59), xtol=1e-9)
    assert hp.hopf_speed == pytest.approx(sa.threshold_speed, rel=1e-9)
    assert hp.hopf_type == "subcritical"
    assert hp.lyapunov_accuracy < 1e-3 * abs(hp.first_lyapunov_coefficient)
    stiff = replace(case, rotor=replace(case.rotor, shaft_stiffness=1e10))
    rigid = _rigid_of(case)
    hs, hr = hopf_point(stiff), hopf_point(rigid)
    assert hs.hopf_speed == pytest.approx(hr.hopf_speed, rel=1e-4)
    assert hs.hopf_type == hr.hopf_type == "subcritical"
