"""Run-up and run-down (issue 9): the ramp in the engine, the bins against fixed-speed
references, continuity of a run-down after a run-up, robustness of the onset, and the
command as a user meets it."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest
from numpy.testing import assert_allclose

from oilwhirl import Controller, InputError, paper_case, simulate
from oilwhirl.analyses.floquet import floquet
from oilwhirl.analyses.runup import MIN_BIN_REVOLUTIONS, _crossing, run_up

CASE = paper_case()
C = CASE.bearing.radial_clearance


def test_free_rotor_keeps_its_centre_of_gravity_still_under_acceleration() -> None:
    """Closed form: with no gravity and a film a billion times too thin to matter, the
    journal is driven by the unbalance force alone, m q'' = f_U, and f_U = -m e
    d^2/dt^2 (cos phi, sin phi). Started with the centre of gravity at rest at the shell
    centre, q(t) = -e (cos phi(t), sin phi(t)) for all t, with phi = w0 t + alpha t^2/2.
    Without the angular-acceleration term of the force, q would drift off this circle by
    ~alpha t^2 e / w; here it stays on it to the tolerance over a 300 -> 1500 rad/s ramp."""
    free = (CASE.replace_path("environment.gravity", 0.0)
            .replace_path("bearing.viscosity", "1e-12 Pa*s"))
    e = free.rotor.unbalance_eccentricity
    w0, alpha, t_end = 300.0, 500.0, 2.4
    y0 = np.array([-e, 0.0, 0.0, -e * w0])
    sim = simulate(free, w0, t_end=t_end, acceleration=alpha, initial=y0, rtol=1e-10,
                   atol=1e-10, method="dp5")
    assert sim.complete, sim.message
    phi = w0 * sim.t + 0.5 * alpha * sim.t**2
    assert_allclose(sim.unbalance_phase, phi, rtol=1e-15, atol=1e-12)
    exact = -e * np.column_stack([np.cos(phi), np.sin(phi)])
    assert np.abs(sim.journal_position - exact).max() < 1e-5 * e
    # The same run with the force of a constant speed would leave the circle: the alpha
    # term is what keeps it there (it is 500 / 300^2 = 0.6 % of the centripetal part).
    assert sim.speeds[-1] == pytest.approx(1500.0, rel=1e-14)


def test_phase_is_the_integral_of_the_speed_in_the_written_file(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """The trapezoidal integral of the `speed` column (exact for a linear speed) is the
    `unbalance_phase` column, in a run-up's output file."""
    ru = run_up(CASE, 500.0, 560.0, 60.0, bins=2)
    sim = ru.up.simulation  # type: ignore[union-attr]
    integral = np.concatenate([[0.0], np.cumsum(0.5 * (sim.speeds[1:] + sim.speeds[:-1])
                                                * np.diff(sim.t))])
    assert_allclose(sim.unbalance_phase, sim.initial_phase + integral, rtol=1e-12,
                    atol=1e-9)


def _sync_amplitude(t: np.ndarray, q: np.ndarray, phase: np.ndarray) -> float:
    """The 1x amplitude (larger of y, z) over whole periods: 2 |mean(q e^{-j phi})|."""
    x = q - q.mean(axis=0)
    return float((2 * np.abs((x * np.exp(-1j * phase)[:, None]).mean(axis=0))).max())


@pytest.mark.parametrize("speed", [420.0, 520.0, 620.0])
def test_slow_ramp_matches_the_periodic_response(speed) -> None:  # type: ignore[no-untyped-def]
    """A slow ramp is quasi-static: in a stable range its bins carry the periodic
    unbalance response at the bin's centre speed, as found independently by Floquet
    shooting at that fixed speed.

    Slow enough: the response lags the speed by about 1/sigma (sigma = 24 to 60 1/s here,
    the least damped mode's decay rate), so at 10 rad/s^2 the bin reads the orbit of a
    speed 0.2-0.4 rad/s lower, a 0.03 % change of amplitude. The bins are 8 rad/s wide
    (90-130 revolutions). Half the peak-to-peak over a bin is the largest orbit in it,
    near the bin's upper edge for a response that grows with speed: 4 rad/s above the
    centre, where the orbit is up to 0.7 % larger (it grows by 0.17 % per rad/s here);
    the Hann-weighted 1x component is centred. Tolerances: 0.3 % for the 1x amplitude,
    1.5 % for the half peak-to-peak."""
    ru = run_up(CASE, speed - 20.0, speed + 20.0, 10.0, bins=5)
    up = ru.up
    assert up is not None
    assert ru.complete
    i = int(np.argmin(np.abs(up.speeds - speed)))
    assert up.speeds[i] == pytest.approx(speed)
    orbit = floquet(CASE, speed)
    assert orbit.stable
    q = orbit.orbit_position
    period_t = np.linspace(0.0, 2 * math.pi / speed, q.shape[0], endpoint=False)
    sync = _sync_amplitude(period_t, q, speed * period_t)
    assert up.synchronous_amplitude[i] == pytest.approx(sync, rel=3e-3)
    assert up.amplitude_z[i] == pytest.approx(0.5 * np.ptp(q[:, 1]), rel=1.5e-2)
    assert up.amplitude_y[i] == pytest.approx(0.5 * np.ptp(q[:, 0]), rel=1.5e-2)
    assert up.subsynchronous_amplitude[i] < 1e-3 * C
    assert up.crossing_speed is None


def test_run_down_continues_the_run_up_without_a_restart() -> None:
    """The run-down starts from the run-up's last state and unbalance phase, so state and
    force are continuous; the first once-per-revolution samples of the run-down continue
    the run-up's."""
    ru = run_up(CASE, 400.0, 600.0, 100.0, direction="both", bins=4)
    up, down = ru.up, ru.down
    assert up is not None
    assert down is not None
    assert ru.complete
    a, b = up.simulation, down.simulation
    assert_allclose(b.journal_position[0], a.journal_position[-1], rtol=0, atol=0)
    assert_allclose(b.journal_velocity[0], a.journal_velocity[-1], rtol=0, atol=0)
    assert b.initial_phase == a.unbalance_phase[-1]
    assert b.speed == a.speeds[-1] == 600.0
    assert down.t_offset == pytest.approx(a.t_end)
    # unbalance force continuous: the same phase and speed; and acceleration jumps only
    # by the alpha term of the force, m e alpha (|2 alpha| here).
    jump = np.abs(b.journal_acceleration[0] - a.journal_acceleration[-1]).max()
    m, e = CASE.rotor.mass, CASE.rotor.unbalance_eccentricity
    assert jump <= 2 * 100.0 * e * 1.0001 + 1e-9 * m
    # Poincare samples across the joint: no transient, the orbit just goes on.
    dz = np.abs(np.diff(np.r_[a.journal_position[-64:, 1], b.journal_position[:64, 1]]))
    assert dz.max() < 0.2 * 2 * up.amplitude_z[-1]


def test_onset_is_insensitive_to_bins_and_tolerances() -> None:
    """The run-up's onset (paper rotor, 600 -> 1000 rad/s at 50 rad/s^2) moves by less
    than 3 rad/s (0.4 %) between 20 and 38 bins and when both tolerances are halved:
    the crossing is interpolated between bin centres in log amplitude, and the
    subsynchronous amplitude grows exponentially through it."""
    base = run_up(CASE, 600.0, 1000.0, 50.0, bins=20).up
    fine = run_up(CASE, 600.0, 1000.0, 50.0, bins=38).up
    tight = run_up(CASE, 600.0, 1000.0, 50.0, bins=20, rtol=5e-8, atol=5e-8).up
    assert base is not None
    assert fine is not None
    assert tight is not None
    onset = base.crossing_speed
    assert onset is not None
    assert 700.0 < onset < 850.0
    assert fine.crossing_speed == pytest.approx(onset, abs=3.0)
    assert tight.crossing_speed == pytest.approx(onset, abs=3.0)
    # Whirl at half the rotor speed (Fig. 10's half-frequency vibration).
    above = np.flatnonzero(base.subsynchronous_amplitude > 0.5 * C)
    assert above.size
    assert np.allclose(base.subsynchronous_ratio[above], 0.5, atol=0.01)


def test_ramp_starts_inside_the_clearance_where_the_linear_response_is_not() -> None:
    """A 20 kg rotor in 150 um bearings at 300 rad/s sits at e/c 0.92, and its linear
    unbalance response (where a ramp starts) swings past the shell (e/c 1.003): the ramp
    starts where a periodic orbit's Newton does, on the segment from the equilibrium to
    that state, inside the clearance (it reported contact at t = 0 before), and runs."""
    heavy = (CASE.replace_path("rotor.mass", "20 kg")
             .replace_path("bearing.radial_clearance", "150 um"))
    from oilwhirl.analyses.linear import linear_unbalance_response  # noqa: PLC0415
    from oilwhirl.systems.rigid import system_for  # noqa: PLC0415

    system = system_for(heavy)
    linear = linear_unbalance_response(heavy, 300.0)
    assert system.equations().gap(linear, system.parameters(300.0)) > 1.0
    ru = run_up(heavy, 300.0, 400.0, 100.0, bins=2)
    sim = ru.up.simulation  # type: ignore[union-attr]
    assert sim.complete, sim.message
    assert 0.9 < sim.eccentricity_ratio[0] < 1.0


def test_crossing_interpolates_between_bin_centres() -> None:
    """Onset on the way up, offset on the way down, between bin centres linearly in log
    amplitude (exact for exponential growth); None without a crossing, or when the bins
    stop (an unfinished run) before one."""
    speeds = np.array([100.0, 200.0, 300.0, 400.0])
    rising = 1e-3 * np.exp(0.02 * speeds)  # 0.0074, 0.055, 0.40, 3.0
    assert _crossing(speeds, rising, 0.1, rising=True) == pytest.approx(
        math.log(100.0) / 0.02)
    assert _crossing(speeds, rising, 5.0, rising=True) is None
    falling = np.array([0.9, 0.5, 0.01, 0.0])
    down = speeds[::-1]
    assert _crossing(down, falling, 0.05, rising=False) == pytest.approx(
        300.0 - 100.0 * math.log(0.5 / 0.05) / math.log(0.5 / 0.01))
    assert _crossing(down, np.array([0.9, 0.8, np.nan, np.nan]), 0.05, rising=False) is None
    assert _crossing(speeds, np.array([0.2, 0.3, 0.4, 0.5]), 0.05, rising=True) == 100.0


def test_api_refuses_bad_ramps() -> None:
    for kwargs, text in (({"rate": 0.0}, "rate must be a positive"),
                         ({"rate": -5.0}, "rate must be a positive"),
                         ({"speed_min": 900.0}, "must be above speed_min"),
                         ({"onset_threshold": 1.0}, "onset_threshold must lie in (0, 1)"),
                         ({"onset_threshold": 0.0}, "onset_threshold must lie in (0, 1)"),
                         ({"direction": "sideways"}, "direction must be one of"),
                         ({"bins": 400}, f"needs {MIN_BIN_REVOLUTIONS}")):
        args = {"speed_min": 300.0, "speed_max": 800.0, "rate": 50.0, **kwargs}
        with pytest.raises(InputError, match=text.replace("(", r"\(").replace(")", r"\)")):
            run_up(CASE, args.pop("speed_min"), args.pop("speed_max"), args.pop("rate"),
                   **args)


def _oilwhirl(*argv: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "oilwhirl", *argv], capture_output=True,
                          text=True, timeout=600, check=False)


@pytest.mark.parametrize(("argv", "message"), [
    (["--rate", "0"], "expected a positive value"),
    (["--rate", "-50"], "expected a positive value"),
    (["--rate", "50 rad/s"], "is an angular speed, expected an angular acceleration"),
    (["--speed-min", "900"], "--speed-max (800 rad/s) must be above --speed-min"),
    (["--onset-threshold", "1.2"], "in (0, 1)"),
    (["--bins", "300"], "lower the rate or the number of bins"),
    (["--samples-per-period", "100000", "--rate", "0.01"],
     "raise the rate or lower the samples per revolution (--rate, --samples-per-period)"),
    (["--switch-off", "30", "--control", "pd", "--kp", "5", "--kd", "1"],
     "--switch-off must lie in (0, the end of the run = 10 s)"),
])
@pytest.mark.slow
def test_bad_input_is_one_line_and_exit_2(argv, message) -> None:  # type: ignore[no-untyped-def]
    base = ["runup", "--speed-min", "300", "--speed-max", "800", "--rate", "50"]
    out = _oilwhirl(*base, *argv)
    assert out.returncode == 2, out.stderr
    assert "Traceback" not in out.stderr
    assert out.stderr.count("\n") == 1, out.stderr
    assert message in out.stderr


@pytest.mark.slow
def test_command_writes_json_files_and_figures(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """`--both --json --out --plot` under the paper's PD law through the range of its
    transients: the contract's keys, one file per ramp with the speed as a column, four
    figures; the PD law keeps the rotor free of subsynchronous vibration both ways."""
    out = _oilwhirl("runup", "--speed-min", "300", "--speed-max", "750", "--rate",
                    "100 rad/s^2", "--both", "--bins", "10", "--control", "pd", "--kp", "5",
                    "--kd", "1 s", "--json", "--out", str(tmp_path / "ramp.csv"), "--plot",
                    str(tmp_path / "ru"))
    assert out.returncode == 0, out.stderr
    report = json.loads(out.stdout)
    for key in ("up", "down", "hysteresis", "status", "complete", "message", "steps"):
        assert key in report
    assert report["complete"] is True
    for ramp, crossing in (("up", "onset_speed"), ("down", "offset_speed")):
        obj = report[ramp]
        for key in ("speeds", "amplitude_y", "amplitude_z", "max_eccentricity_ratio",
                    "synchronous_amplitude", "subsynchronous_amplitude",
                    "subsynchronous_ratio", "max_transmitted_force",
                    "max_shell_displacement", crossing):
            assert key in obj, (ramp, key)
        assert len(obj["speeds"]) == 10
        assert obj[crossing] is None
        assert max(obj["subsynchronous_amplitude"]) < 0.05 * C
        assert min(obj["max_shell_displacement"]) > 0
    assert report["hysteresis"] is None
    assert report["up"]["speeds"][0] == pytest.approx(322.5)
    assert report["down"]["speeds"][0] == pytest.approx(727.5)
    header = (tmp_path / "ramp_up.csv").read_text(encoding="utf-8").splitlines()[0]
    assert header.startswith("t [s],journal_y [m]")
    assert "speed [rad/s]" in header
    table = np.loadtxt(tmp_path / "ramp_down.csv", delimiter=",", skiprows=1)
    speed = table[:, header.split(",").index("speed [rad/s]")]
    assert speed[0] == pytest.approx(750.0)
    assert speed[-1] == pytest.approx(300.0)
    for name in ("waterfall", "amplitude", "bifurcation", "history"):
        assert (tmp_path / f"ru_{name}.png").stat().st_size > 10_000
    assert sorted(report["figures"]) == sorted(str(tmp_path / f"ru_{n}.png") for n in
                                               ("waterfall", "amplitude", "bifurcation",
                                                "history"))


@pytest.mark.slow
def test_uncontrolled_run_up_text_output() -> None:
    out = _oilwhirl("runup", "--speed-min", "600", "--speed-max", "900", "--rate", "75",
                    "--bins", "12")
    assert out.returncode == 0, out.stderr
    assert "run-up: onset of subsynchronous vibration (> 0.05 c):" in out.stdout
    onset = float(out.stdout.split("(> 0.05 c): ")[1].split(" rad/s")[0])
    assert 700.0 < onset < 900.0


@pytest.mark.slow
def test_pd_law_needs_its_gains_on_runup() -> None:
    out = _oilwhirl("runup", "--speed-min", "300", "--speed-max", "800", "--rate", "50",
                    "--control", "pd", "--kp", "5")
    assert out.returncode == 2
    assert "--control pd needs --kd" in out.stderr


def test_schedule_switches_in_the_time_of_the_whole_run() -> None:
    """For --both, a switch time after the run-up lands in the run-down: the PD law is on
    until 2 s of the 4 s run-up and again from 1 s into the run-down."""
    pd = Controller.pd(5.0, 1.0)
    ru = run_up(CASE.with_control(pd), 500.0, 700.0, 50.0, direction="both", bins=4,
                schedule=[(0.0, pd), (2.0, Controller.none()), (5.0, pd)])
    assert ru.up is not None
    assert ru.down is not None
    assert [(t, law.law) for t, law in ru.up.simulation.schedule] == [(0.0, "pd"),
                                                                      (2.0, "none")]
    assert [(t, law.law) for t, law in ru.down.simulation.schedule] == [(0.0, "none"),
                                                                        (1.0, "pd")]


@pytest.mark.slow
def test_onset_tends_to_the_floquet_loss_of_stability_as_the_ramp_slows() -> None:
    """Independent methods agree: the periodic unbalance response loses stability between
    680 and 700 rad/s (Floquet shooting, a multiplier through -1), and a run-up's onset
    lies above that speed by the time the half-frequency vibration takes to grow from
    the small disturbance it starts from to the threshold, ln(threshold/seed)/sigma with
    sigma growing with the distance past the loss of stability: a lag in speed that
    shrinks with the rate. 40, 20, 10, 5 rad/s^2 give 779, 765, 743, 726 rad/s."""
    assert floquet(CASE, 680.0).stable
    assert not floquet(CASE, 700.0).stable
    onsets = []
    for rate in (40.0, 20.0, 10.0, 5.0):
        up = run_up(CASE, 600.0, 800.0, rate, bins=10).up
        assert up is not None
        assert up.crossing_speed is not None
        onsets.append(up.crossing_speed)
    assert onsets[0] > onsets[1] > onsets[2] > onsets[3] > 687.0
    assert onsets[3] < 1.07 * 687.0


@pytest.mark.slow
def test_real_sigint_keeps_the_finished_bins(tmp_path, interrupt_on_a_terminal) -> None:  # type: ignore[no-untyped-def]
    """SIGINT to a real `oilwhirl runup` on a terminal mid-ramp: exit 130, one line saying
    it stopped early, the file written with what was finished, marked incomplete (0.3 s
    after the progress bar: what a ramp keeps at 2 rad/s^2 takes a second to write for
    every 20 s of it)."""
    out = tmp_path / "ramp.npz"
    code, text, stdout = interrupt_on_a_terminal(
        [sys.executable, "-m", "oilwhirl", "runup", "--speed-min", "300", "--speed-max",
         "1500", "--rate", "2", "--bins", "20", "--out", str(out)], tmp_path, after=0.3)
    assert code == 130, text
    assert "Traceback" not in text
    assert "oilwhirl runup: stopped early: interrupted at t =" in text
    meta = json.loads(str(np.load(out)["metadata"]))
    assert meta["complete"] is False
    assert meta["status"] == "interrupted"
    assert meta["summary"]["runup"]["status"] == "interrupted"
    assert b"run-up: onset" in stdout


def test_what_a_ramp_keeps_of_its_history() -> None:
    """Issue 17, item 6: keep="decimated" holds every 8th sample (and the last) and
    keep="bins" only the first and last, with the bins' results unchanged."""
    from oilwhirl.analyses.runup import DECIMATION  # noqa: PLC0415

    full = run_up(paper_case(), 600.0, 700.0, 50.0, bins=5)
    for keep in ("decimated", "bins"):
        ru = run_up(paper_case(), 600.0, 700.0, 50.0, bins=5, keep=keep)
        assert ru.up is not None
        assert full.up is not None
        np.testing.assert_array_equal(ru.up.amplitude_y, full.up.amplitude_y)
        np.testing.assert_array_equal(ru.up.subsynchronous_amplitude,
                                      full.up.subsynchronous_amplitude)
        sim, ref = ru.up.simulation, full.up.simulation
        assert sim.t[-1] == ref.t[-1]
        np.testing.assert_array_equal(sim.journal_position[-1], ref.journal_position[-1])
        if keep == "decimated":
            np.testing.assert_array_equal(sim.t[:-1], ref.t[::DECIMATION][:sim.t.size - 1])
            assert sim.nbytes < ref.nbytes / (DECIMATION - 1)
        else:
            assert sim.t.size == 2
    with pytest.raises(InputError, match="keep must be one of"):
        run_up(paper_case(), 600.0, 700.0, 50.0, bins=5, keep="some")


def test_a_run_up_that_stopped_early_is_drawn_as_partial() -> None:
    """Issue 17, item 7: the figures of a ramp that did not finish say so in their
    titles (here the step limit stops it; Ctrl-C gives 'partial: interrupted')."""
    from oilwhirl.report.plot_runup import runup_figures  # noqa: PLC0415

    ru = run_up(paper_case(), 600.0, 700.0, 50.0, bins=5, max_steps=2000)
    assert ru.status == "step_limit"
    figures = runup_figures(ru)
    assert figures
    for fig in figures.values():
        assert "(partial: step limit)" in fig.get_suptitle()
