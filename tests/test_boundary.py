"""Stability boundaries traced in parameter planes (oilwhirl.analyses.boundary, issue 10 item 4):
each traced point against independent fixed-point computations on both sides of it."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from oilwhirl import Controller, paper_case
from oilwhirl.analyses.boundary import stability_boundary
from oilwhirl.analyses.floquet import floquet
from oilwhirl.analyses.hopf import hopf_point
from oilwhirl.analyses.linear import linearize

CASE = paper_case()


@pytest.fixture(scope="module")
def speed_unbalance() -> object:
    return stability_boundary(CASE, "speed", "rotor.unbalance_eccentricity", (300.0, 2500.0),
                              (0.5e-6, 30e-6))


@pytest.mark.slow
def test_forced_boundary_points_separate_stable_from_unstable(speed_unbalance) -> None:  # type: ignore[no-untyped-def]
    """Every fifth traced point of the uncontrolled period-doubling curve: the forced
    response (oilwhirl.analyses.floquet, shot afresh) is stable 0.2 % below its speed and
    unstable 0.2 % above; the curve passes the paper's unbalance (16.5 um) at the
    continuation's 687.30 rad/s (to 0.5 rad/s: interpolation between traced points)."""
    curves = [c for c in speed_unbalance.curves if c.kind == "period_doubling"]
    assert len(curves) == 1
    points = curves[0].points
    for w, e in points[::5]:
        case = CASE.replace_path("rotor.unbalance_eccentricity", float(e))
        assert floquet(case, 0.998 * w).stable
        assert not floquet(case, 1.002 * w).stable
    order = np.argsort(points[:, 1])
    at_paper = float(np.interp(16.5e-6, points[order, 1], points[order, 0]))
    assert at_paper == pytest.approx(687.30, abs=0.5)
    # Less unbalance, later loss: the curve rises towards the Hopf speed as e -> 0.
    assert np.all(np.diff(points[order, 0]) < 0)
    assert points[order[0], 0] < hopf_point(CASE).hopf_speed


def test_hopf_line_does_not_depend_on_the_unbalance(speed_unbalance) -> None:  # type: ignore[no-untyped-def]
    """The balanced rotor's Hopf curve in (speed, e) is the vertical line at the linear
    threshold (the unbalance is set to zero for it): to 1e-6 relative."""
    hopf = [c for c in speed_unbalance.curves if c.kind == "hopf"]
    assert len(hopf) == 1
    assert hopf[0].points[:, 1].min() == pytest.approx(0.5e-6)
    assert hopf[0].points[:, 1].max() == pytest.approx(30e-6)
    assert_speed = hopf_point(CASE).hopf_speed
    assert np.abs(hopf[0].points[:, 0] / assert_speed - 1).max() < 1e-6


def test_hopf_boundary_in_the_gain_plane() -> None:
    """(kp, kd) at 3000 rad/s under PD: every traced point of the Hopf curve has the
    largest real part of the linearised eigenvalues (eqs. 16-21) changing sign across
    it in kp."""
    case = CASE.with_control(Controller.pd(1.0, 1e-4))
    result = stability_boundary(case, "control.kp", "control.kd", (0.0, 10.0), (1e-5, 1e-2),
                                kinds=("hopf",), speed=3000.0, log_y=True)
    assert result.curves
    for curve in result.curves:
        for (kp, kd), below in zip(curve.points[::4], curve.stable_below_x[::4], strict=True):
            if kp < 1e-3:  # on the plane's edge kp = 0, where there is no smaller kp
                continue
            sides = []
            for factor in (0.99, 1.01):
                c = CASE.with_control(Controller.pd(max(kp * factor, 0.0), float(kd)))
                c = c.replace_path("rotor.unbalance_eccentricity", 0.0)
                sides.append(linearize(c, 3000.0).eigenvalues[0].real)
            assert sides[0] * sides[1] < 0
            assert (sides[0] < 0) == bool(below)


@pytest.mark.slow
def test_command_json_and_bad_parameter(tmp_path) -> None:  # type: ignore[no-untyped-def]
    run = [sys.executable, "-m", "oilwhirl", "boundary"]
    out = subprocess.run([*run, "--y", "rotor.unbalance_eccentricity", "--y-range",
                          "5 um:20 um", "--x-range", "400:1500", "--curves", "forced",
                          "--step", "0.1", "--json", "--plot", str(tmp_path / "b.png")],
                         capture_output=True, text=True, check=False, timeout=300)
    assert out.returncode == 0, out.stderr
    report = json.loads(out.stdout)
    assert [c["type"] for c in report["curves"]] == ["period_doubling"]
    assert all(len(p) == 2 for p in report["curves"][0]["points"])
    assert (tmp_path / "b.png").stat().st_size > 10_000
    for args, words in (
            (["--y", "rotor.unbalance", "--y-range", "1:2"], "unknown case parameter"),
            (["--y", "rotor.unbalance_eccentricity", "--y-range", "1 s:2 s"], "length"),
            (["--y", "rotor.unbalance_eccentricity", "--y-range", "5 um"], "expected A:B"),
            (["--x", "control.kp", "--y", "control.kd", "--y-range", "0:1",
              "--x-range", "0:5"], "needs a fixed speed")):
        bad = subprocess.run([*run, *args], capture_output=True, text=True, check=False,
                             timeout=300)
        assert bad.returncode == 2, (args, bad.stderr)
        assert bad.stderr.count("\n") == 1, bad.stderr
        assert words in bad.stderr, bad.stderr


def test_cycle_fold_curve_rows_are_the_whirl_branch_folds() -> None:
    """The cycle_fold curve in (speed, rotor mass) takes one whirl branch per row: its
    30 kg point is the fold the whirl continuation finds on its own (1333.855 rad/s, to
    1e-9 relative: the same computation), and on these supercritical rows the fold lies
    above the Hopf speed (by 5 % at 30 kg)."""
    result = stability_boundary(CASE, "speed", "rotor.mass", (1000.0, 2000.0), (25.0, 35.0),
                                kinds=("cycle_fold", "hopf"), step=0.5)
    folds = [c for c in result.curves if c.kind == "cycle_fold"]
    assert len(folds) == 1
    speeds, masses = folds[0].points.T
    np.testing.assert_allclose(masses, [25.0, 30.0, 35.0])
    assert speeds[1] == pytest.approx(1333.8548, rel=1e-7)
    for w, m in zip(speeds, masses, strict=True):
        hopf = hopf_point(CASE.replace_path("rotor.mass", float(m))).hopf_speed
        assert hopf < w < 1.1 * hopf


def _distance_to(points: np.ndarray, polyline: np.ndarray, scale: np.ndarray) -> float:
    """Largest distance, in units of ``scale`` per axis, from ``points`` to ``polyline``."""
    p, q = points / scale, polyline / scale
    a, b = q[:-1], q[1:]
    worst = 0.0
    for x in p:
        t = np.clip(np.einsum("ij,ij->i", x - a, b - a)
                    / np.maximum(np.einsum("ij,ij->i", b - a, b - a), 1e-300), 0.0, 1.0)
        worst = max(worst, float(np.min(np.hypot(*(a + t[:, None] * (b - a) - x).T))))
    return worst


@pytest.mark.slow
def test_swapping_the_axes_gives_the_same_curves() -> None:
    """Issue 17, item 3: in the (kp, speed) plane under a P law the period-doubling curve
    enters and leaves through the side edges, which only the bottom and top were searched
    for, so it was missed and everything below the Hopf line shaded stable. Both
    orientations now find both curves, on top of each other (to 0.2 % of the plane's
    size: the points are exact, the polyline between them is not)."""
    case = CASE.with_control(Controller.proportional(1.0))
    a = stability_boundary(case, "control.kp", "speed", (0.0, 5.0), (300.0, 3000.0))
    b = stability_boundary(case, "speed", "control.kp", (300.0, 3000.0), (0.0, 5.0))
    assert a.status == "ok"
    assert b.status == "ok"
    scale = np.array([5.0, 2700.0])
    for kind in ("period_doubling", "hopf"):
        ca = [c for c in a.curves if c.kind == kind]
        cb = [c for c in b.curves if c.kind == kind]
        assert len(ca) == 1, (kind, a.messages)
        assert len(cb) == 1, (kind, b.messages)
        assert _distance_to(cb[0].points[:, ::-1], ca[0].points, scale) < 2e-3
        assert _distance_to(ca[0].points, cb[0].points[:, ::-1], scale) < 2e-3
    # The response at kp = 1, 1000 rad/s lies above the doubling curve: unstable there.
    pd = next(c for c in a.curves if c.kind == "period_doubling").points
    assert float(np.interp(1.0, pd[:, 0], pd[:, 1])) < 1000.0
    assert not floquet(case, 1000.0).stable


class _CirclePlane:
    """A plane whose G vanishes on a circle inside it, touching no edge: an isola that
    no edge search can find."""

    def __init__(self) -> None:
        self.initial = None

    def g(self, u: np.ndarray) -> tuple[float, complex]:
        return float((u[0] - 0.5) ** 2 + (u[1] - 0.5) ** 2 - 0.09), 1j

    def evaluate(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray, complex]:
        return (np.array([self.g(u)[0]]), np.array([[2 * (u[0] - 0.5), 2 * (u[1] - 0.5)]]),
                1j)

    def to_value(self, _i: int, s: float) -> float:
        return float(s)

    def transposed(self) -> _CirclePlane:
        return self


def test_a_crossing_without_a_curve_is_reported_not_shaded() -> None:
    """Where G changes sign and no traced curve accounts for it, the tracing says so
    (and stability_boundary then reports status incomplete, exit 3, no shading)."""
    from oilwhirl.analyses.boundary import _trace_kind  # noqa: PLC0415
    from oilwhirl.interrupt import InterruptFlag  # noqa: PLC0415

    curves: list[object] = []
    messages: list[str] = []
    missed = _trace_kind(_CirclePlane(), "hopf", 0.04, 1e-10, 24, 200,  # type: ignore[arg-type]
                         curves, messages, InterruptFlag())  # type: ignore[arg-type]
    assert curves == []
    assert missed
    assert all("where no curve was traced" in m for m in missed)


@pytest.mark.parametrize(("path", "span", "label", "shown"), [
    ("bearing.length", (32e-3, 48e-3), "bearing.length [mm]", (32.0, 48.0)),
    ("bearing.radial_clearance", (30e-6, 80e-6), "bearing.radial_clearance [µm]",
     (30.0, 80.0)),
    ("bearing[1].journal_diameter", (0.8, 1.2), "bearing[1].journal_diameter [m]",
     (0.8, 1.2))])
def test_a_length_axis_is_shown_in_a_unit_of_its_size(path, span, label, shown) -> None:  # type: ignore[no-untyped-def]
    """A boundary over the bearing's length (typed "32 mm:48 mm") was drawn from 32000 to
    48000 µm: lengths are shown in µm below a millimetre, mm below a metre, else m."""
    from types import SimpleNamespace  # noqa: PLC0415

    import matplotlib.pyplot as plt  # noqa: PLC0415

    from oilwhirl.report.plot_bifurcations import draw_boundary  # noqa: PLC0415

    curve = SimpleNamespace(kind="hopf", points=np.array([[1000.0, span[0]], [2000.0, span[1]]]),
                            stable_below_x=np.array([True, True]),
                            stable_below_y=np.array([False, False]))
    boundary = SimpleNamespace(x="speed", y=path, x_range=(500.0, 3000.0), y_range=span,
                               curves=(curve,), log_x=False, log_y=False, status="ok")
    fig, ax = plt.subplots()
    draw_boundary(ax, boundary, "rad/s", "m")
    assert ax.get_ylabel() == label
    assert ax.get_xlabel() == "rotor speed [rad/s]"
    np.testing.assert_allclose(ax.get_ylim(), shown, rtol=1e-12)
    plt.close(fig)
