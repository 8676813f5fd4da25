"""Continuation of the periodic unbalance response in speed (issue 10, item 2): the
branch against single shooting at fixed speeds, its period doublings against Brent's
method on the multipliers of independent fixed-speed shootings, and the period-2 branch
switched onto at a period doubling against direct integration."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.optimize import brentq

from oilwhirl import Controller, InputError, paper_case, simulate
from oilwhirl.analyses.continuation import continue_periodic, switch_at_period_doubling
from oilwhirl.analyses.floquet import floquet
from oilwhirl.errors import ConvergenceError

CASE = paper_case()
PD = Controller.pd(5.0, 1.0)


def test_branch_points_are_the_fixed_speed_periodic_responses() -> None:
    """Every third point of the branch and its last, shot again at its own speed from
    the linear response: the same state (to 1e-7 of the clearance) and multipliers
    (1e-6). The branch ends on the range's end, not past it."""
    branch = continue_periodic(CASE, 400.0, 800.0)
    assert branch.status == "ok"
    assert branch.speeds[0] == 400.0
    assert branch.speeds[-1] == pytest.approx(800.0, rel=1e-14)
    assert np.all(np.diff(branch.speeds) > 0)  # no fold on this branch
    assert branch.residuals.max() < 1e-9
    c = CASE.bearing.radial_clearance
    for k in [*range(0, branch.speeds.size, 3), branch.speeds.size - 1]:
        ref = floquet(CASE, float(branch.speeds[k]))
        assert_allclose(branch.states[k, :2], ref.initial_state[:2], atol=1e-7 * c)
        assert_allclose(branch.multipliers[k], ref.multipliers, atol=1e-6)
        assert branch.stable[k] == ref.stable


@pytest.mark.parametrize(("law", "bracket"), [(Controller.none(), (600.0, 733.0)),
                                              (PD, (733.0, 800.0))])
def test_period_doubling_agrees_with_brent_on_fixed_speed_shootings(law, bracket) -> None:  # type: ignore[no-untyped-def]
    """The first loss of stability: a multiplier through -1, located by the branch to
    1e-3 rad/s; Brent's method on the largest multiplier's real part + 1 from separate
    fixed-speed shootings (the report's method) agrees to 0.01 rad/s (its xtol).
    Uncontrolled 687.30 rad/s; under the paper's PD law 771.13 rad/s."""
    branch = continue_periodic(CASE, 500.0, 900.0, control=law)
    first = branch.bifurcations[0]
    assert first.kind == "period_doubling"
    assert not first.gains_stability
    assert abs(abs(first.multiplier) - 1.0) < 1e-6
    reference = brentq(lambda w: floquet(CASE, w, control=law).multipliers[0].real + 1.0,
                       *bracket, xtol=1e-4)
    assert first.speed == pytest.approx(reference, abs=1e-2)


def test_second_multiplier_crossing_is_found_too() -> None:
    """Uncontrolled, a second real multiplier leaves through -1 at 747.8 rad/s (the
    branch is then twice unstable); both crossings are located on the unit circle."""
    branch = continue_periodic(CASE, 600.0, 900.0)
    kinds = [(b.kind, round(b.speed, 1)) for b in branch.bifurcations]
    assert kinds == [("period_doubling", 687.3), ("period_doubling", 747.8)]
    for b in branch.bifurcations:
        assert abs(abs(b.multiplier) - 1.0) < 1e-6


def test_going_down_finds_the_same_point_regaining_stability() -> None:
    """Down from 720 rad/s, in the one spelling of a speed range (``direction``, as
    run_up's) and in the order of travel that scripts wrote before it: one branch."""
    branch = continue_periodic(CASE, 650.0, 720.0, direction="down")
    assert branch.speeds[0] == 720.0
    assert np.all(np.diff(branch.speeds) < 0)
    (b,) = branch.bifurcations
    assert b.kind == "period_doubling"
    assert b.gains_stability
    assert b.speed == pytest.approx(687.304, abs=2e-3)
    assert continue_periodic(CASE, 720.0, 650.0) == branch


def test_bad_input() -> None:
    with pytest.raises(InputError, match="must differ"):
        continue_periodic(CASE, 500.0, 500.0)
    with pytest.raises(InputError, match="positive speed"):
        continue_periodic(CASE, -5.0, 500.0)
    with pytest.raises(InputError, match="'up' or 'down'"):
        continue_periodic(CASE, 500.0, 600.0, direction="both")
    with pytest.raises(InputError, match="from speed_max down"):
        continue_periodic(CASE, 600.0, 500.0, direction="down")


@pytest.mark.slow
def test_command_json_and_bad_range(tmp_path) -> None:  # type: ignore[no-untyped-def]
    run = [sys.executable, "-m", "oilwhirl", "continue"]
    out = subprocess.run([*run, "--speed-min", "600", "--speed-max", "800", "--json",
                          "--switch", "--plot", str(tmp_path / "b.png")],
                         capture_output=True, text=True, check=False, timeout=300)
    assert out.returncode == 0, out.stderr
    report = json.loads(out.stdout)
    assert report["complete"] is True
    assert [b["type"] for b in report["bifurcations"]] == ["period_doubling"] * 2
    assert report["bifurcations"][0]["speed"] == pytest.approx(687.304, abs=2e-3)
    n = len(report["speeds"])
    for key in ("max_multiplier_modulus", "stable", "max_eccentricity_ratio", "multipliers"):
        assert len(report[key]) == n, key
    assert 0.05 < min(report["max_eccentricity_ratio"]) < 0.2  # the forced orbit, e/c ~ 0.1
    doubled = report["period_doubled_branches"]
    assert [d["period_multiple"] for d in doubled] == [2, 2]
    assert doubled[0]["speeds"][0] == report["bifurcations"][0]["speed"]
    assert not any(doubled[0]["stable"][1:])
    assert (tmp_path / "b.png").stat().st_size > 10_000
    bad = subprocess.run([*run, "--speed-min", "800", "--speed-max", "600"],
                         capture_output=True, text=True, check=False, timeout=300)
    assert bad.returncode == 2
    assert bad.stderr.count("\n") == 1
    assert "--speed-max (600 rad/s) must be above --speed-min" in bad.stderr


def test_bifurcation_speeds_do_not_move_with_the_tolerances() -> None:
    """Tolerances of the variational equations divided by 10, a finer first step and a
    tighter shooting residual: the two period doublings move by 1e-8 rad/s (measured;
    asserted below 1e-6 rad/s), far inside the default speed_tol of 1e-3 rad/s: the
    regula falsi lands on |mu| = 1 itself, not just within the bracket."""
    default = continue_periodic(CASE, 600.0, 760.0)
    tight = continue_periodic(CASE, 600.0, 760.0, rtol=1e-10, atol=1e-10, step=0.01,
                              tol=1e-11, speed_tol=1e-5)
    assert len(default.bifurcations) == len(tight.bifurcations) == 2
    for a, b in zip(default.bifurcations, tight.bifurcations, strict=True):
        assert a.kind == b.kind
        assert a.speed == pytest.approx(b.speed, abs=1e-6)


def test_period_two_branch_is_subcritical_and_bounds_the_basin() -> None:
    """Switching at the uncontrolled period doubling (687.30 rad/s) gives a true period-2
    orbit (x(2T) = x(0) to the shooting tolerance, x(T) far from x(0)) that exists below
    the doubling and is unstable: a subcritical period doubling. Direct integration
    (simulate, not the shooting) agrees: at 646.6 rad/s, started half-way between the
    stable period-1 orbit and the period-2 one the journal returns to the period-1 orbit;
    started 1.5 times as far it leaves for a whip near the shell; and just above the
    doubling (700 rad/s) a small disturbance of the period-1 orbit also ends in whip, not
    in a small half-frequency orbit."""
    case = CASE
    c = case.bearing.radial_clearance
    branch = continue_periodic(case, 500.0, 720.0)
    pd = branch.bifurcations[0]
    two = switch_at_period_doubling(branch, pd, speed_min=600.0)
    assert two.period_multiple == 2
    assert two.speeds[0] == pd.speed
    assert np.all(two.speeds[1:] < pd.speed)
    assert not two.stable[1:].any()
    assert two.residuals.max() < 1e-9
    k = int(np.argmin(abs(two.speeds - 650.0)))
    w, x2 = float(two.speeds[k]), two.states[k]
    period = 2 * math.pi / w
    half = simulate(case, w, t_end=period, initial=x2, rtol=1e-10, atol=1e-12)
    assert np.abs(half.journal_position[-1] - x2[:2]).max() > 0.05 * c
    x1 = floquet(case, w).initial_state
    ends = {}
    for factor in (0.5, 1.5):
        sim = simulate(case, w, t_end=200 * period, initial=x1 + factor * (x2 - x1),
                       samples_per_period=32)
        tail = sim.journal_position[sim.t > sim.t[-1] - 4 * period]
        ends[factor] = 0.5 * float(np.ptp(tail, axis=0).max()) / c
    period_one = 0.5 * float(np.ptp(floquet(case, w).orbit_position, axis=0).max()) / c
    assert ends[0.5] == pytest.approx(period_one, rel=0.02)
    assert ends[1.5] > 0.8
    w = 700.0
    period = 2 * math.pi / w
    sim = simulate(case, w, t_end=800 * period, initial=floquet(case, w).initial_state
                   + np.array([1e-7, 0.0, 0.0, 0.0]), samples_per_period=32)
    tail = sim.journal_position[sim.t > sim.t[-1] - 4 * period]
    assert 0.5 * float(np.ptp(tail, axis=0).max()) / c > 0.8


def test_switching_refuses_a_degenerate_doubling() -> None:
    """Under the paper's PD law two multipliers cross -1 at the same speed (771.13
    rad/s): the switch says so instead of returning an arbitrary orbit of the family."""
    branch = continue_periodic(CASE, 740.0, 800.0, control=PD)
    with pytest.raises(ConvergenceError, match="multipliers cross -1 together"):
        switch_at_period_doubling(branch, branch.bifurcations[0])
    with pytest.raises(InputError, match="must contain"):
        switch_at_period_doubling(branch, branch.bifurcations[0], speed_min=780.0)


@pytest.mark.slow
def test_continue_starts_anywhere_on_the_corpus(corpus) -> None:  # type: ignore[no-untyped-def]
    """Issue 17, item 1: `continue` starts at either end of 300-1500 rad/s, up or down,
    on every rotor of the corpus under no law, P and PD. The heavy rotor's linearised
    start at 1500 rad/s under P and PD leaves the clearance, and the long rotor's at
    either end too; their first point comes from floquet's damped and multiple shooting,
    and the long pi-film's under PD at 1500 rad/s, which no start reaches, from floquet's
    following of the orbit from a nearby speed."""
    from oilwhirl import Controller, continue_periodic  # noqa: PLC0415

    for name, case in corpus.items():
        for law in (Controller.none(), Controller.p(1.0), Controller.pd(5.0, 1e-2)):
            for start, direction in ((300.0, "up"), (1500.0, "down")):
                branch = continue_periodic(case.with_control(law), 300.0, 1500.0,
                                           direction=direction, max_points=6)
                assert branch.speeds[0] == pytest.approx(start, rel=1e-12)
                assert branch.speeds.size >= 2, (name, law.label, start, branch.message)


def test_many_bifurcations_of_period_two_orbits_share_one_legend_entry() -> None:
    """The three-bearing beam's period-2 orbits doubled again and again (six points
    within 150 rad/s): one label each piled up into an unreadable block. A few keep
    their labels (the paper's one fold); more are marked and summed up in the legend."""
    from types import SimpleNamespace  # noqa: PLC0415

    from oilwhirl.report.plot_bifurcations import plot_branch  # noqa: PLC0415

    case = paper_case()
    c = case.bearing.radial_clearance
    speeds = np.linspace(400.0, 1000.0, 31)

    def bif(kind: str, speed: float) -> SimpleNamespace:
        return SimpleNamespace(kind=kind, speed=speed, multiplier=complex(-1.0, 0.0))

    def branch(s: np.ndarray, n_bifurcations: int) -> SimpleNamespace:
        return SimpleNamespace(
            case=case, speeds=s, amplitudes=0.1 * c + 0.0 * s, stable=s < 700.0,
            multipliers=np.column_stack([0.5 + s / 1400.0, 0.4 + 0.0 * s]),
            status="ok", station="journal",
            bifurcations=[bif("period_doubling", float(v))
                          for v in np.linspace(s.min() + 10, s.max() - 10, n_bifurcations)])

    for count, labelled in ((1, True), (6, False)):
        side = branch(np.linspace(700.0, 900.0, 21), count)
        side.amplitudes = np.linspace(0.1, 0.4, 21) * c
        fig = plot_branch(branch(speeds, 1), None, [side])
        ax = fig.axes[0]
        texts = [t.get_text() for t in ax.texts]
        own = [t for t in texts if "of the period-2 orbit" in t]
        legend = [t.get_text() for t in ax.get_legend().get_texts()]
        assert len(own) == (count if labelled else 0), texts
        assert any(f"{count} bifurcations of the period-2 orbits" in t for t in legend) \
            is not labelled, legend
