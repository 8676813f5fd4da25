"""Stability vs speed: the paper's Section 5 numbers and Figs. 15–16."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from oilwhirl import Controller, InputError, linearize, paper_case, speed_grid, stability_vs_speed
from oilwhirl.report.paper_values import PAPER_VALUES

GRID = np.linspace(100.0, 3000.0, 146)


@pytest.fixture(scope="module")
def uncontrolled():  # type: ignore[no-untyped-def]
    return stability_vs_speed(paper_case(), GRID)


def test_paper_threshold_1359(uncontrolled) -> None:  # type: ignore[no-untyped-def]
    """Section 5: the largest real part becomes positive above 1359 rad/s (4 digits)."""
    assert PAPER_VALUES["threshold_speed"].agrees(uncontrolled.threshold_speed)


def test_paper_real_pair_merge_1108(uncontrolled) -> None:  # type: ignore[no-untyped-def]
    """Section 5: at 1108 rad/s both real eigenvalues become complex (Fig. 15b)."""
    assert PAPER_VALUES["real_pair_merge_speed"].agrees(uncontrolled.real_pair_merge_speed)
    below = linearize(uncontrolled.case, 1100.0).eigenvalues
    above = linearize(uncontrolled.case, 1120.0).eigenvalues
    assert np.sum(below.imag == 0) == 2
    assert np.sum(above.imag == 0) == 0


def test_threshold_is_refined_not_read_off_the_grid(paper) -> None:
    """Two unrelated grids give the same threshold to 0.01 rad/s, and the largest real
    part vanishes there."""
    a = stability_vs_speed(paper, np.linspace(1000, 2000, 7)).threshold_speed
    b = stability_vs_speed(paper, np.geomspace(150, 2900, 400)).threshold_speed
    assert a == pytest.approx(b, abs=0.01)
    assert abs(linearize(paper, a).eigenvalues[0].real) < 1e-4


def test_half_frequency_whirl_at_threshold(uncontrolled) -> None:  # type: ignore[no-untyped-def]
    """Oil whirl of a lightly loaded plain bearing sets on at about half the rotor speed
    (the classical half-frequency whirl, Newkirk & Taylor 1925); here eps = 0.04."""
    assert PAPER_VALUES["whirl_ratio_at_threshold"].agrees(uncontrolled.whirl_ratio_at_threshold)


@pytest.mark.parametrize(("kp", "expected"), [(1.0, 1923.0), (2.0, 2356.0)])
def test_physics_md_p_thresholds(paper, kp, expected) -> None:  # type: ignore[no-untyped-def]
    """PHYSICS.md: kp = 1 / 2 raise the threshold to about 1923 / 2356 rad/s."""
    sa = stability_vs_speed(paper.with_control(Controller.p(kp)), np.linspace(100, 4000, 60))
    assert sa.threshold_speed == pytest.approx(expected, abs=1.0)


def test_fig16a_threshold_rises_with_kp(paper) -> None:
    """Fig. 16a: increasing the proportional gain extends the stable speed range."""
    grid = np.linspace(100, 6000, 80)
    thresholds = [stability_vs_speed(paper.with_control(
        Controller.p(kp) if kp else Controller.none()), grid).threshold_speed
        for kp in (0.0, 1.0, 2.0, 5.0)]
    assert all(t is not None for t in thresholds)
    assert np.all(np.diff(thresholds) > 0)


@pytest.mark.parametrize("kp", [0.0, 1.0, 5.0, 10.0])
def test_fig16b_pd_stable_over_the_whole_range(paper, kp) -> None:  # type: ignore[no-untyped-def]
    """Fig. 16b: with kd = 1 s the equilibrium is stable at every speed studied,
    whatever kp."""
    sa = stability_vs_speed(paper.with_control(Controller.pd(kp, 1.0)), GRID)
    assert sa.threshold_speed is None
    assert sa.stable_at_start
    assert np.all(sa.max_real_part < 0)
    assert "stable over the whole range" in sa.message


def test_zero_gravity_is_unstable_everywhere(paper) -> None:
    """A centred short-bearing journal has pure cross-coupled stiffness (no direct term):
    an unloaded rigid rotor whirls at any speed."""
    sa = stability_vs_speed(replace(paper, gravity=0.0), GRID)
    assert not sa.stable_at_start
    assert sa.threshold_speed is None
    assert "unstable already" in sa.message


def test_branches_are_continuous(uncontrolled) -> None:  # type: ignore[no-untyped-def]
    jumps = np.abs(np.diff(uncontrolled.eigenvalues, axis=0)).max(axis=0)
    assert np.all(jumps < 0.2 * np.abs(uncontrolled.eigenvalues).max())


@pytest.mark.parametrize(("lo", "hi", "n"), [(100, 100, 10), (300, 100, 10), (-1, 100, 10),
                                             (100, 200, 1), (float("nan"), 100, 5)])
def test_bad_ranges(lo, hi, n) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(InputError):
        speed_grid(lo, hi, n)
