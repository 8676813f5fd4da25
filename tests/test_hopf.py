"""The balanced rotor's Hopf point, its first Lyapunov coefficient and the whirl limit
cycle born there (oilwhirl.analyses.hopf, oilwhirl.analyses.whirl)."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from oilwhirl import paper_case, simulate, stability_vs_speed
from oilwhirl.analyses.equilibrium import find_equilibrium
from oilwhirl.analyses.hopf import (
    balanced,
    critical_eigenpair,
    first_lyapunov_coefficient,
    hopf_point,
)
from oilwhirl.analyses.whirl import continue_whirl
from oilwhirl.model.case import Controller

PAPER = paper_case()
# The same bearings under a 30 kg rotor: at its threshold the journal sits at e/c 0.54,
# where the pi-film's Hopf point is supercritical (the paper's 0.78 kg rotor sits at e/c
# 0.029 and its Hopf point is subcritical).
HEAVY = paper_case().replace_path("rotor.mass", "30 kg")


class _Planar:
    """x' = -w y + f(x, y), y' = w x + g(x, y) with quadratic and cubic terms."""

    w = 2.5
    f2 = (0.7, -0.4, 0.3)  # f = a x^2 + b x y + c y^2 + 0.8 x^3 + 0.3 x y^2
    g2 = (0.5, 0.9, -0.6)  # g = a x^2 + b x y + c y^2 - 1.1 y^3 - 0.2 x^2 y

    def jacobian(self, xi: np.ndarray) -> np.ndarray:
        x, y = xi
        (a1, a2, a3), (b1, b2, b3) = self.f2, self.g2
        fx = 2 * a1 * x + a2 * y + 2.4 * x * x + 0.3 * y * y
        fy = a2 * x + 2 * a3 * y + 0.6 * x * y
        gx = 2 * b1 * x + b2 * y - 0.4 * x * y
        gy = b2 * x + 2 * b3 * y - 3.3 * y * y - 0.2 * x * x
        return np.array([[fx, -self.w + fy], [self.w + gx, gy]])


def test_lyapunov_coefficient_matches_the_planar_closed_form() -> None:
    """Guckenheimer & Holmes (1983), eq. (3.4.11), gives the normal-form coefficient a of
    a planar Hopf point from the second and third partial derivatives of f and g;
    Kuznetsov's l1 with |q| = 1 is 2 a / w. The quadratic terms exercise the B terms of
    eq. (3.20), the cubic ones C. Differences of an exact Jacobian: 1e-9."""
    field = _Planar()
    a = field.jacobian(np.zeros(2))
    lam, q, p = critical_eigenpair(a)
    l1 = first_lyapunov_coefficient(field, np.zeros(2), a, q, p, abs(lam.imag), 1e-4)
    (a1, a2, a3), (b1, b2, b3) = field.f2, field.g2
    fxx, fxy, fyy, gxx, gxy, gyy = 2 * a1, a2, 2 * a3, 2 * b1, b2, 2 * b3
    fxxx, fxyy, gxxy, gyyy = 4.8, 0.6, -0.4, -6.6
    w = field.w
    a_gh = ((fxxx + fxyy + gxxy + gyyy) / 16
            + (fxy * (fxx + fyy) - gxy * (gxx + gyy) - fxx * gxx + fyy * gyy) / (16 * w))
    assert l1 == pytest.approx(2 * a_gh / w, abs=1e-9)


@pytest.mark.parametrize("law", [Controller.none(), Controller.p(1.0),
                                 Controller.pd(1.0, 1e-3)])
def test_hopf_speed_is_the_linear_threshold(law: Controller) -> None:
    """The Hopf speed is the core's linear threshold (stability_vs_speed, eqs. 16-21,
    refined by Brent to 1e-6 rad/s): to 1e-6 relative, as the issue asks; the whirl
    ratio is its |Im lambda| / omega."""
    hp = hopf_point(PAPER, control=law)
    sa = stability_vs_speed(balanced(PAPER.with_control(law)), np.linspace(500, 4000, 71))
    assert sa.threshold_speed is not None
    assert hp.hopf_speed == pytest.approx(sa.threshold_speed, rel=1e-6)
    assert hp.whirl_ratio == pytest.approx(sa.whirl_ratio_at_threshold, rel=1e-6)
    assert hp.growth_rate_derivative > 0


def test_lyapunov_coefficient_is_converged_in_its_difference_step() -> None:
    """The extrapolated l1 moves by less than 1e-5 relative when the difference step is
    halved (its own accuracy estimate says so too)."""
    a = hopf_point(PAPER)
    b = hopf_point(PAPER, step=2.5e-3)
    assert a.first_lyapunov_coefficient == pytest.approx(b.first_lyapunov_coefficient,
                                                         rel=1e-5)
    assert a.lyapunov_accuracy < 1e-4 * abs(a.first_lyapunov_coefficient)


def test_normal_form_predicts_the_small_cycles() -> None:
    """Near the Hopf point the shooting's cycle of amplitude a (scaled state) lies at
    omega_H - omega_0 l1 (a/2)^2 / (d Re lambda / d omega): the normal form [Kuznetsov
    (3.20)] and the shooting are independent, and their difference is O(a) relative,
    so it halves with a (measured 1.2 %, 0.68 %, 0.29 % at a = 0.01, 0.005, 0.0025)."""
    hp = hopf_point(PAPER)
    errors = []
    for a in (0.01, 0.0025):
        branch = continue_whirl(PAPER, hopf=hp, start_amplitude=a, max_points=2)
        predicted = hp.cycle_speed_offset(a)
        errors.append(abs(branch.speeds[1] - hp.hopf_speed - predicted) / abs(predicted))
    assert errors[1] < 0.005
    assert errors[1] < 0.5 * errors[0]


def test_whirl_branch_of_a_nearly_centred_rotor(literal_rotor_rhs) -> None:  # type: ignore[no-untyped-def]
    """A 0.1 kg rotor in 15 um bearings sits at e/c 3e-4 at its Hopf point: the whirl
    eigenvalue's real part hardly changes with speed there, so the normal form puts the
    default first cycle (0.01 c) 26 Hopf speeds below it, at a negative speed (no branch
    was found). The first cycle is now taken where the normal form puts it within 2 % of
    the Hopf speed, and agrees with it (O(a), as for the paper's rotor); a cycle of the
    branch integrated apart (scipy's DOP853 on the equations written apart) closes on
    itself after its period to 1e-7 of its amplitude."""
    from scipy.integrate import solve_ivp  # noqa: PLC0415

    centred = (PAPER.replace_path("rotor.mass", "0.1 kg")
               .replace_path("bearing.radial_clearance", "15 um"))
    hp = hopf_point(centred)
    assert abs(hp.cycle_speed_offset(0.01)) > 20 * hp.hopf_speed
    branch = continue_whirl(centred, hopf=hp, max_points=8)
    assert branch.residuals.max() < 1e-9
    assert abs(branch.speeds[1] - hp.hopf_speed) < 0.03 * hp.hopf_speed
    assert np.all(branch.speeds[1:] < hp.hopf_speed)  # subcritical: below it
    k = len(branch.speeds) - 1
    w, x0, period = branch.speeds[k], branch.states[k], branch.periods[k]
    rhs = literal_rotor_rhs(centred.replace_path("rotor.unbalance_eccentricity", 0.0), w,
                            0.0, 0.0)
    end = solve_ivp(rhs, (0.0, period), x0, method="DOP853", rtol=1e-12, atol=1e-20,
                    first_step=period / 1000, max_step=period / 50).y[:, -1]
    c = centred.bearing.radial_clearance
    assert np.abs(end[:2] - x0[:2]).max() < 1e-7 * branch.amplitudes[k] + 1e-12 * c
    assert branch.amplitudes[k] > 5 * branch.amplitudes[1]  # grown from the first


@pytest.mark.parametrize(("case", "hopf_type"), [(PAPER, "subcritical"),
                                                 (HEAVY, "supercritical")])
def test_branch_leaves_the_hopf_point_as_l1_says(case, hopf_type) -> None:  # type: ignore[no-untyped-def]
    """Subcritical (l1 > 0): the cycles exist below the threshold and are unstable;
    supercritical (l1 < 0): above it and stable."""
    hp = hopf_point(case)
    assert hp.hopf_type == hopf_type
    assert (hp.first_lyapunov_coefficient > 0) == (hopf_type == "subcritical")
    branch = continue_whirl(case, hopf=hp, max_eccentricity_ratio=0.3 + 0.5 * (
        hopf_type == "supercritical"), max_points=12)
    first = slice(1, 4)
    if hopf_type == "subcritical":
        assert np.all(branch.speeds[first] < hp.hopf_speed)
        assert not branch.stable[first].any()
    else:
        assert np.all(branch.speeds[first] > hp.hopf_speed)
        assert branch.stable[first].all()
    # An autonomous orbit has one multiplier 1 (the phase shift), away from the Hopf
    # point where the others come close to 1 too.
    # A fold of cycles has a second multiplier at 1, which makes the two inseparable
    # (to sqrt(eps)): fold points are left out.
    far = branch.amplitudes > 0.05 * case.bearing.radial_clearance
    for b in branch.bifurcations:
        if b.kind == "fold":
            far &= branch.speeds != b.speed
    assert far.any()
    assert branch.trivial_multiplier_error[far].max() < 1e-8
    assert branch.residuals.max() < 1e-9


def test_heavy_rotor_cycle_folds_and_transient_lands_on_it() -> None:
    """The 30 kg rotor's stable cycle grows from its supercritical Hopf point and folds
    back (a speed maximum), beyond which it is unstable. Between Hopf and fold a transient
    from next to the equilibrium (simulate, independent of the shooting) ends on the
    stable cycle: its half peak-to-peak agrees with the branch's to 1 %."""
    hp = hopf_point(HEAVY)
    branch = continue_whirl(HEAVY, hopf=hp, max_eccentricity_ratio=0.8)
    folds = [b for b in branch.bifurcations if b.kind == "fold"]
    assert len(folds) == 1
    assert folds[0].speed_turn == "maximum"
    assert branch.fold_speed == folds[0].speed
    assert hp.hopf_speed < folds[0].speed < 1.1 * hp.hopf_speed
    k = int(np.argmax(branch.speeds))  # the fold itself, recorded on the branch
    assert branch.speeds[k] == folds[0].speed
    assert branch.stable[1:k].all()
    assert not branch.stable[k + 1:].any()
    speed = hp.hopf_speed + 0.5 * (folds[0].speed - hp.hopf_speed)
    on_stable = slice(1, k + 1)
    expected = float(np.interp(speed, branch.speeds[on_stable], branch.amplitudes[on_stable]))
    x0 = hp.equilibrium_state + np.array([1e-7, 0.0, 0.0, 0.0])
    c = HEAVY.bearing.radial_clearance
    period = 2 * math.pi / speed
    sim = simulate(HEAVY.replace_path("rotor.unbalance_eccentricity", 0.0), speed,
                   t_end=1200 * period, initial=x0, samples_per_period=64)
    tail = sim.journal_position[sim.t > sim.t[-1] - 8 * period]
    assert 0.5 * np.ptp(tail, axis=0).max() == pytest.approx(expected, rel=0.01)
    assert expected > 0.05 * c


def test_subcritical_cycle_bounds_the_basin_below_the_threshold() -> None:
    """The paper's rotor at 0.97 of its threshold, balanced: started from the unstable
    cycle's point moved towards the equilibrium (half-way) the journal settles; moved
    away (1.5 times as far) it whirls off: the cycle separates the two, as its
    instability says. Checked by simulate, not by the shooting."""
    hp = hopf_point(PAPER)
    branch = continue_whirl(PAPER, hopf=hp, speed_min=0.95 * hp.hopf_speed,
                            max_eccentricity_ratio=0.5)
    speed = 0.97 * hp.hopf_speed
    k = int(np.argmin(abs(branch.speeds - speed)))
    speed, x_cycle = float(branch.speeds[k]), branch.states[k]
    assert not branch.stable[k]
    case = balanced(PAPER)
    x_eq = np.r_[find_equilibrium(case, speed).journal_position, 0.0, 0.0]
    c = PAPER.bearing.radial_clearance
    period = 2 * math.pi / speed
    outcome = {}
    for factor in (0.5, 1.5):
        x0 = x_eq + factor * (x_cycle - x_eq)
        sim = simulate(case, speed, t_end=150 * period, initial=x0, samples_per_period=32)
        tail = sim.journal_position[sim.t > sim.t[-1] - 4 * period]
        outcome[factor] = float(np.hypot(*(tail - x_eq[:2]).T).max() / c)
    start = float(np.hypot(*(x_cycle[:2] - x_eq[:2])) / c)
    assert outcome[0.5] < 0.2 * start
    assert outcome[1.5] > 3.0 * start


def test_the_whirl_branch_ends_on_its_range() -> None:
    """Down to 0.9 of the Hopf speed the branch's last point is the cycle at that
    speed, not the step's point past it: integrated one period by simulate (not the
    shooting's variational equations) it returns to its start to 1e-6 c."""
    hp = hopf_point(PAPER)
    branch = continue_whirl(PAPER, hopf=hp, speed_min=0.9 * hp.hopf_speed)
    assert branch.speeds[-1] == pytest.approx(0.9 * hp.hopf_speed, rel=1e-13)
    assert "left" in branch.message
    assert branch.speeds.min() >= 0.9 * hp.hopf_speed * (1 - 1e-13)
    c = PAPER.bearing.radial_clearance
    sim = simulate(balanced(PAPER), float(branch.speeds[-1]), t_end=float(branch.periods[-1]),
                   initial=branch.states[-1], rtol=1e-11, atol=1e-11, output="steps")
    assert np.abs(sim.journal_position[-1] - branch.states[-1][:2]).max() < 1e-6 * c


@pytest.mark.slow
def test_commands_hopf_and_whirl_branch(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """Real processes: ``oilwhirl hopf --json`` and ``oilwhirl continue --orbit whirl``
    carry the issue's keys; a range without a Hopf point is a failed computation, not a
    usage error: one line saying so, exit 3."""
    run = [sys.executable, "-m", "oilwhirl"]
    out = subprocess.run([*run, "hopf", "--json"], capture_output=True, text=True,
                         check=False, timeout=300)
    assert out.returncode == 0, out.stderr
    report = json.loads(out.stdout)
    assert report["hopf_type"] == "subcritical"
    assert report["hopf_speed"] == pytest.approx(1359.3467, abs=1e-3)
    assert report["whirl_ratio"] == pytest.approx(0.50025, abs=1e-5)
    assert report["first_lyapunov_coefficient"] > 0
    heavy = tmp_path / "heavy.toml"
    heavy.write_text('name = "heavy"\n[rotor]\nmass = "30 kg"\n')
    out = subprocess.run([*run, "continue", "--orbit", "whirl", "--case", str(heavy),
                          "--speed-min", "1000", "--speed-max", "2000",
                          "--max-eccentricity", "0.7", "--json", "--plot",
                          str(tmp_path / "w.png")],
                         capture_output=True, text=True, check=False, timeout=300)
    assert out.returncode == 0, out.stderr
    report = json.loads(out.stdout)
    assert report["hopf_type"] == "supercritical"
    assert report["fold_speed"] == pytest.approx(1333.855, abs=0.01)
    assert [b["type"] for b in report["bifurcations"]] == ["hopf", "fold"]
    assert report["bifurcations"][1]["speed_turn"] == "maximum"
    for key in ("speeds", "max_multiplier_modulus", "stable", "max_eccentricity_ratio",
                "basin_radius", "whirl_ratios"):
        assert len(report[key]) == len(report["speeds"]), key
    assert (tmp_path / "w.png").stat().st_size > 10_000
    bad = subprocess.run([*run, "continue", "--orbit", "whirl", "--speed-min", "100",
                          "--speed-max", "1000"], capture_output=True, text=True,
                         check=False, timeout=300)
    assert bad.returncode == 3, bad.stderr
    assert bad.stderr.count("\n") == 1
    assert "stays stable up to 1000" in bad.stderr
