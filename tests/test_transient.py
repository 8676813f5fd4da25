"""Transient response: the paper's Section 5 observations (Figs. 5-14) and the run API."""

from __future__ import annotations

import json
import math
from dataclasses import replace

import numpy as np
import pytest
from numpy.testing import assert_allclose

from oilwhirl import Controller, InputError, find_equilibrium, paper_case
from oilwhirl.analyses.tapers import hann
from oilwhirl.analyses.transient import simulate
from oilwhirl.analyses.windows import (
    Spectrum,
    amplitude_spectrum,
    default_windows,
    spectrum,
    summarize,
)
from oilwhirl.cli import main
from oilwhirl.report.paper_values import PAPER_VALUES

PD = Controller.pd(5.0, 1.0)


@pytest.fixture(scope="module")
def run_314():  # type: ignore[no-untyped-def]
    return simulate(paper_case(), 314.0, t_end=40.0, control=PD, switch_off_at=10.0)


@pytest.fixture(scope="module")
def run_733():  # type: ignore[no-untyped-def]
    return simulate(paper_case(), 733.0, t_end=40.0, control=PD, switch_off_at=10.0)


def test_314_forced_vibration_small_change(run_314) -> None:  # type: ignore[no-untyped-def]
    """Paper, Figs. 5, 6, 11, 12: at 314 rad/s the controlled orbit is a point, after
    switch-off the rotor keeps a forced vibration at the rotor frequency and the change of
    the film forces is negligible. oilwhirl: controlled orbit 0.005 um peak to peak,
    uncontrolled 1.6 um, frequency ratio 1.000 in both, force amplitudes +0.6 % (y)
    and +1.3 % (z)."""
    s = summarize(run_314)
    before, after = s.windows
    c = paper_case().bearing.radial_clearance
    assert run_314.complete
    assert before.peak_to_peak_z < 1e-3 * c
    assert after.peak_to_peak_z > 100 * before.peak_to_peak_z
    assert after.max_eccentricity_ratio < 0.2
    assert before.frequency_ratio == pytest.approx(1.0, abs=2e-3)
    assert after.frequency_ratio == pytest.approx(1.0, abs=2e-3)
    ry, rz = s.force_amplitude_ratio
    assert ry == pytest.approx(1.0, abs=0.03)
    assert rz == pytest.approx(1.0, abs=0.03)


def test_733_self_excited_period_doubling(run_733) -> None:  # type: ignore[no-untyped-def]
    """Paper, Figs. 7-10, 13, 14: at 733 rad/s the amplitude grows after switch-off until
    the orbit fills the bearing gap, with twice the period of rotation (dominant frequency
    omega/(4 pi)), and the film-force amplitudes rise ("by about 70 %"). oilwhirl: max
    e/c 0.9936, frequency ratio 0.5000, force amplitudes +45 % (y) and +37 % (z) over
    the last quarter of the run (the paper reads its figures; see the report)."""
    s = summarize(run_733)
    before, after = s.windows
    assert run_733.complete
    assert before.max_eccentricity_ratio < 0.15
    assert after.max_eccentricity_ratio > 0.99
    assert before.frequency_ratio == pytest.approx(1.0, abs=2e-3)
    assert after.frequency_ratio == pytest.approx(0.5, abs=2e-3)
    assert PAPER_VALUES["frequency_ratio_733_off"].agrees(after.frequency_ratio)
    ry, rz = s.force_amplitude_ratio
    assert 1.2 < ry < 2.0
    assert 1.2 < rz < 2.0


def test_controlled_forces_balance_the_unbalance(run_733) -> None:  # type: ignore[no-untyped-def]
    """Under PD control the journal hardly moves, so the film force on each journal is
    minus half of weight plus unbalance force: amplitude m e w^2 / 2 = 3.457 N."""
    r = paper_case().rotor
    s = summarize(run_733).windows[0]
    expected = r.mass * r.unbalance_eccentricity * 733.0**2 / 2
    assert s.force_amplitude_y == pytest.approx(expected, rel=1e-3)
    assert s.force_amplitude_z == pytest.approx(expected, rel=1e-3)


def test_switch_off_jump_is_explicit() -> None:
    """At switch-off the journal state is continuous (a Taylor step from the last sample
    before lands on the first sample after); the shells jump from -kp q - kd v to 0."""
    sim = simulate(paper_case(), 733.0, t_end=2.5, control=PD, switch_off_at=2.0,
                   output_dt=1e-4, rtol=1e-10, atol=1e-10)
    i = int(np.argmin(np.abs(sim.t - 2.0)))
    assert sim.t[i] == pytest.approx(2.0, abs=1e-12)
    assert sim.phase[i - 1] == 0
    assert sim.phase[i] == 1
    q, v, a = sim.journal_position, sim.journal_velocity, sim.journal_acceleration
    dt = sim.t[i] - sim.t[i - 1]
    taylor = q[i - 1] + v[i - 1] * dt + 0.5 * a[i - 1] * dt**2
    assert np.abs(q[i] - taylor).max() < 1e-3 * np.abs(v[i - 1]).max() * dt
    assert_allclose(sim.shell_position[i - 1], -5 * q[i - 1] - 1.0 * v[i - 1], rtol=1e-12)
    assert np.abs(sim.shell_position[i - 1]).max() > 1e-7
    assert np.all(sim.shell_position[i:] == 0.0)
    assert_allclose(sim.relative_position[i:], q[i:], rtol=0, atol=0)


def test_methods_agree_on_the_paper_case() -> None:
    """dp5 alone, rodas4 alone and auto give the same run at 314 rad/s to 12 s; auto
    integrates the controlled phase with dp5 and starts the fixed shells' with rodas4
    (at this tolerance, 1e-9, its steps are short enough for dp5 to take over: see
    test_auto_hands_a_phase_that_is_not_stiff_to_dp5)."""
    runs = [simulate(paper_case(), 314.0, t_end=12.0, control=PD, switch_off_at=10.0,
                     method=m, rtol=1e-9, atol=1e-9) for m in ("dp5", "rodas4", "auto")]
    c = paper_case().bearing.radial_clearance
    for other in runs[1:]:
        assert_allclose(other.journal_position, runs[0].journal_position, rtol=0,
                        atol=1e-5 * c)
        assert_allclose(other.film_force, runs[0].film_force, rtol=0, atol=1e-3)
    assert [ph.method for ph in runs[2].phases] == ["dp5", "rodas4+dp5"]


def test_default_initial_state_is_the_equilibrium_at_rest() -> None:
    sim = simulate(paper_case(), 500.0, t_end=0.05, control=PD)
    eq = find_equilibrium(paper_case().with_control(PD), 500.0)
    assert_allclose(sim.journal_position[0], eq.journal_position, rtol=1e-14)
    assert_allclose(sim.journal_velocity[0], 0.0, atol=0)


def test_balanced_rotor_stays_at_equilibrium() -> None:
    """No unbalance, below the threshold: the equilibrium is a solution of eq. (2)."""
    case = paper_case()
    case = replace(case, rotor=replace(case.rotor, unbalance_eccentricity=0.0))
    sim = simulate(case, 600.0, t_end=0.2, method="rodas4", rtol=1e-10, atol=1e-12)
    eq = find_equilibrium(case, 600.0)
    assert np.abs(sim.journal_position - eq.journal_position).max() < 1e-9 * 40.5e-6


def test_hann_spectrum_amplitude_and_frequency() -> None:
    """A sinusoid of amplitude A at a non-bin frequency: peak A within the Hann
    scalloping loss (<= 15 %, Harris 1978) and frequency refined to 1e-3 of a bin."""
    t = np.arange(8192) / 2000.0
    f0 = 58.3333
    freq, amp = amplitude_spectrum(t, 3.0 * np.sin(2 * np.pi * f0 * t) + 0.5)
    assert 3.0 * 0.85 <= amp.max() <= 3.0 * 1.0001
    sp = Spectrum(frequency_hz=freq, amplitude=amp, t_start=0, t_end=1, quantity="z",
                  unit="m", rotor_frequency_hz=116.67, label="x")
    assert sp.peaks(1)[0][0] == pytest.approx(f0, abs=1e-3 * (freq[1] - freq[0]) * 50)


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"t_end": 0.0}, "t_end"), ({"t_end": float("nan")}, "t_end"),
    ({"t_end": 1.0, "rtol": 0.0}, "rtol"), ({"t_end": 1.0, "atol": -1.0}, "atol"),
    ({"t_end": 1.0, "switch_off_at": 1.0}, "switch-off"),
    ({"t_end": 1.0, "switch_off_at": 0.0}, "switch-off"),
    ({"t_end": 1.0, "method": "rk4"}, "method"),
    ({"t_end": 1.0, "initial": [0, 0, float("nan"), 0]}, "initial"),
])
def test_bad_simulation_input(kwargs, message) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(InputError, match=message):
        simulate(paper_case(), 300.0, control=PD, **kwargs)
    with pytest.raises(InputError, match="speed"):
        simulate(paper_case(), -3.0, t_end=1.0)


def _cli(capsys, *argv: str):  # type: ignore[no-untyped-def]
    try:
        code = main(list(argv))
    except SystemExit as exc:
        code = int(exc.code or 0)
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.slow
def test_cli_simulate_json_and_files(capsys, tmp_path) -> None:  # type: ignore[no-untyped-def]
    out = tmp_path / "run.npz"
    code, text, err = _cli(capsys, "simulate", "--speed", "733", "--t-end", "3",
                           "--switch-off", "1.5", "--control", "pd", "--kp", "5", "--kd",
                           "1 s", "--json", "--out", str(out), "--plot", str(tmp_path / "f"))
    assert code == 0, err
    # no progress bar with --json or off a terminal (the first run in a process with an
    # empty numba cache says that it compiles: tests/test_trust.py checks that notice)
    assert [line for line in err.splitlines() if "compiling numerical kernels" not in line] == []
    d = json.loads(text)
    for key in ("windows", "status", "steps", "rejected_steps", "rhs_evaluations",
                "wall_time_s"):
        assert key in d
    for w in d["windows"]:
        for key in ("t_start", "t_end", "max_eccentricity_ratio", "max_journal_displacement",
                    "peak_to_peak_z", "dominant_frequency_hz", "frequency_ratio",
                    "force_amplitude_y", "force_amplitude_z", "max_shell_displacement"):
            assert key in w
    data = np.load(out)
    meta = json.loads(str(data["metadata"]))
    assert meta["complete"] is True
    assert meta["columns"]["journal_z"] == "m"
    assert data["t"].size == data["journal_z"].size
    for name in ("orbits", "z", "spectra", "force_y", "force_z"):
        assert (tmp_path / f"f_{name}.png").stat().st_size > 10_000
    # refuses to overwrite without --force
    code, _, err = _cli(capsys, "simulate", "--speed", "733", "--t-end", "1", "--out",
                        str(out))
    assert code == 2
    assert "--force" in err


def test_cli_simulate_csv_with_sidecar(capsys, tmp_path) -> None:  # type: ignore[no-untyped-def]
    out = tmp_path / "run.csv"
    code, _text, err = _cli(capsys, "simulate", "--speed", "400", "--t-end", "0.5",
                            "--out", str(out))
    assert code == 0, err
    meta = json.loads((tmp_path / "run.csv.json").read_text())
    header = out.read_text().splitlines()[0]
    assert header.startswith("t [s],journal_y [m]")
    assert meta["status"] == "ok"


BAD_SIM = [
    (["simulate", "--speed", "733", "--t-end", "0"], "positive"),
    (["simulate", "--speed", "733", "--t-end", "-1"], "positive"),
    (["simulate", "--speed", "733", "--t-end", "nan"], "not finite"),
    (["simulate", "--speed", "733", "--t-end", "10", "--switch-off", "12",
      "--control", "pd", "--kp", "5", "--kd", "1"], "--switch-off must lie"),
    (["simulate", "--speed", "733", "--t-end", "10", "--rtol", "0"], "must lie in"),
    (["simulate", "--speed", "733", "--t-end", "10", "--window", "5:2"], "empty"),
    (["simulate", "--speed", "733", "--t-end", "10", "--window", "5:20"], "outside"),
    (["simulate", "--speed", "733", "--t-end", "10", "--out", "/nope/run.npz"],
     "does not exist"),
    (["simulate", "--speed", "733", "--t-end", "10", "--out", "run.txt"], "ending in"),
    (["simulate", "--speed", "733", "--t-end", "10", "--switch-off", "5"],
     "needs a controller"),
]


@pytest.mark.parametrize(("argv", "message"), BAD_SIM, ids=[" ".join(a) for a, _ in BAD_SIM])
def test_cli_simulate_bad_input(capsys, argv, message) -> None:  # type: ignore[no-untyped-def]
    code, out, err = _cli(capsys, *argv)
    assert code == 2
    assert message in err
    assert len(err.strip().splitlines()) == 1
    assert out == ""


def test_default_windows(run_733) -> None:  # type: ignore[no-untyped-def]
    assert default_windows(run_733) == [(5.0, 10.0), (32.5, 40.0)]
    assert math.isclose(run_733.t[-1], 40.0)


@pytest.mark.slow
def test_every_step_output_and_its_derivatives() -> None:
    """output="steps": a sample per accepted step (plus each phase's start, so the
    switch-off instant appears twice, once per law); forces from the equation of motion
    agree with the uniform-grid run."""
    kw = {"t_end": 0.6, "control": PD, "switch_off_at": 0.3, "rtol": 1e-9, "atol": 1e-9}
    steps = simulate(paper_case(), 733.0, output="steps", **kw)
    grid = simulate(paper_case(), 733.0, **kw)
    n_steps = sum(ph.accepted_steps for ph in steps.phases)
    assert steps.t.size == n_steps + 2
    assert np.all(np.diff(steps.t) >= 0)
    assert np.count_nonzero(steps.t == 0.3) == 2
    late = grid.t > 0.35  # where the steps are short enough to interpolate linearly
    fz = np.interp(grid.t[late], steps.t, steps.film_force[:, 1])
    assert np.abs(fz - grid.film_force[late, 1]).max() < 0.05
    summary = summarize(steps)  # orbit and force measures work; a spectrum does not
    assert summary.windows[1].max_eccentricity_ratio > 0.0
    assert summary.windows[0].frequency_ratio is None
    with pytest.raises(InputError, match="uniform"):
        spectrum(steps, 0.0, 0.3)


def test_interruption_keeps_what_was_finished() -> None:
    """Ctrl-C (here raised from the progress callback) ends the run between chunks: the
    result keeps every sample before it, marked as interrupted."""

    def stop_after_one_second(t: float, _t_end: float) -> None:
        if t > 1.0:
            raise KeyboardInterrupt

    sim = simulate(paper_case(), 733.0, t_end=4.0, control=PD, switch_off_at=2.0,
                   progress=stop_after_one_second)
    assert sim.status == "interrupted"
    assert not sim.complete
    assert 1.0 < sim.t_reached < 2.0
    assert sim.t[-1] <= sim.t_reached
    assert np.all(np.isfinite(sim.film_force))


def test_methods_agree_at_733_through_the_switch_off() -> None:
    """dp5 and rodas4 on the stiff growth after switch-off at 733 rad/s (to 10.6 s)."""
    runs = [simulate(paper_case(), 733.0, t_end=10.6, control=PD, switch_off_at=10.0,
                     method=m, rtol=1e-9, atol=1e-9) for m in ("dp5", "rodas4")]
    c = paper_case().bearing.radial_clearance
    late = runs[0].t > 10.0
    assert_allclose(runs[1].journal_position[late], runs[0].journal_position[late], rtol=0,
                    atol=1e-4 * c)
    assert_allclose(runs[1].film_force[late], runs[0].film_force[late], rtol=0, atol=0.02)


def test_cli_partial_run_is_written_and_marked(capsys, tmp_path) -> None:  # type: ignore[no-untyped-def]
    """A run that stops early (here: contact declared at e/c = 0.5, so that the 733 rad/s
    whirl after switch-off reaches it) exits 3 with one line on stderr, and its file holds
    every sample up to the stop, marked incomplete."""
    out = tmp_path / "partial.npz"
    code, text, err = _cli(capsys, "simulate", "--speed", "733", "--t-end", "6",
                           "--switch-off", "1", "--control", "pd", "--kp", "5", "--kd", "1",
                           "--contact-ratio", "0.5", "--out", str(out), "--json")
    assert code == 3
    assert len(err.strip().splitlines()) == 1
    assert "touches the shell" in err
    d = json.loads(text)
    assert d["status"] == "contact"
    assert d["complete"] is False
    data = np.load(out)
    meta = json.loads(str(data["metadata"]))
    assert meta["complete"] is False
    assert 1.0 < meta["t_reached"] < 6.0
    assert data["t"][-1] <= meta["t_reached"]
    assert np.all(np.isfinite(data["film_force_z"]))


def test_details_past_an_early_stop_are_not_drawn_again() -> None:
    """Issue 17, item 7: a run that stopped early (switching PD on into a whirl moves the
    shells onto the journal) drew its last window once per detail time past the stop."""
    from oilwhirl.report.plotting import _detail_windows  # noqa: PLC0415

    sim = simulate(paper_case(), 733.0, t_end=4.0, schedule=[
        (0.0, Controller.pd(5.0, 1.0)), (1.0, Controller.none()),
        (1.5, Controller.pd(5.0, 1.0))])
    assert sim.status == "contact"
    assert sim.t_reached == pytest.approx(1.5)
    wins = _detail_windows(sim, [1.0, 1.5, 2.0, 2.3, 3.0], 12.0)
    assert len(wins) == 2  # 1.0 and the one ending at the stop; 2.0-3.0 were not reached
    assert wins[-1][1] == pytest.approx(sim.t_reached)


def test_the_drawn_envelope_keeps_every_peak() -> None:
    """The whole-run history is drawn from each run of samples' minimum and maximum:
    every extreme of the signal is among the drawn points, in time order."""
    from oilwhirl.report.plotting import _envelope  # noqa: PLC0415

    t = np.linspace(0.0, 40.0, 300_001)
    y = np.sin(2 * np.pi * 58.3 * t) * np.exp(0.05 * t)
    tt, yy = _envelope(t, y)
    assert tt.size <= 8_100
    assert np.all(np.diff(tt) >= 0)
    assert yy.max() == y.max()
    assert yy.min() == y.min()
    small = np.arange(10.0)
    assert _envelope(small, small)[0] is small  # few samples: drawn as they are


@pytest.mark.parametrize("n", [1, 2, 3, 8, 101, 4096])
def test_the_hann_taper_is_scipys(n: int) -> None:
    """The spectra's and the run-up's taper against scipy.signal's ``get_window``, the
    independent definition (periodic: ``fftbins=True``), to rounding."""
    from scipy.signal import get_window  # noqa: PLC0415 - the reference only

    assert_allclose(hann(n, periodic=True), get_window("hann", n, fftbins=True),
                    rtol=0, atol=1e-15)
    assert_allclose(hann(n, periodic=False), get_window("hann", n, fftbins=False),
                    rtol=0, atol=1e-15)


@pytest.mark.slow
@pytest.mark.parametrize("argv", [
    ["simulate", "--speed", "733", "--t-end", "0.05", "--json"],
    ["runup", "--speed-min", "700", "--speed-max", "800", "--rate", "50", "--bins", "4",
     "--json"],
], ids=["simulate", "runup"])
def test_transient_commands_start_without_scipy_signal(argv: list[str],
                                                       importtime_run) -> None:  # type: ignore[no-untyped-def]
    """A real process (``-X importtime``): the commands that compute spectra no longer
    import scipy.signal (0.8 s of their start, for one window function)."""
    done, imported = importtime_run(argv)
    assert "oilwhirl.analyses.tapers" in imported
    assert not {m for m in imported if m.startswith("scipy.signal")}
    assert json.loads(done.stdout)


def _reynolds_case():  # type: ignore[no-untyped-def]
    p = paper_case()
    return replace(p, bearing=replace(p.bearing, model="finite", cavitation="reynolds"))


def test_auto_hands_a_phase_that_is_not_stiff_to_dp5() -> None:
    """The paper's rotor in its bearing solved under the Reynolds condition at 1300
    rad/s (below its threshold, e/c <= 0.18): after the first chunk auto goes on with
    dp5, and the run is the Rodas4-only run to the tolerances' accuracy (both were
    measured within 3e-8 c of a rtol = atol = 1e-10 run over 2 s)."""
    case = _reynolds_case()
    auto = simulate(case, 1300.0, t_end=0.75)
    alone = simulate(case, 1300.0, t_end=0.75, method="rodas4")
    phase = auto.phases[0]
    assert phase.method == "rodas4+dp5"
    steps = dict(phase.steps_by_method)
    assert steps["dp5"] > steps["rodas4"] > 0
    assert sum(steps.values()) == phase.accepted_steps
    assert phase.as_dict()["steps_by_method"] == steps
    assert alone.phases[0].as_dict()["steps_by_method"] == {"rodas4": alone.totals()["steps"]}
    c = case.bearing.radial_clearance
    assert_allclose(auto.journal_position, alone.journal_position, rtol=0, atol=1e-6 * c)


def test_auto_keeps_rodas4_where_the_film_is_stiff() -> None:
    """The paper's rotor whipping at 1300 rad/s (e/c up to 0.98): its steps times the
    Jacobian's largest eigenvalue stay far above AUTO_PROBE, so auto is Rodas4 alone,
    step for step the run of method = "rodas4"."""
    auto = simulate(paper_case(), 1300.0, t_end=0.75)
    alone = simulate(paper_case(), 1300.0, t_end=0.75, method="rodas4")
    assert [ph.method for ph in auto.phases] == ["rodas4"]
    assert auto.phases[0].steps_by_method == ()
    assert auto.totals() == alone.totals()
    assert np.array_equal(auto.journal_position, alone.journal_position)


class _Diagonal:
    """A system whose Jacobian is ``-rate I``: the stiffness the switch reads."""

    size = 2

    def __init__(self, rate: float) -> None:
        self.rate = rate

    def jacobian(self, t, y, p, jac, dfdt):  # type: ignore[no-untyped-def]
        jac[:] = -self.rate * np.eye(2)
        return 0


def test_auto_switch_races_dp5_against_rodas4_and_backs_off() -> None:
    """:class:`_AutoSwitch`'s rules: dp5 after a Rodas4 chunk whose steps times the
    Jacobian's spectral radius are below AUTO_PROBE, and where they are not the next
    probe after 1, 2, 4, then every 8 chunks; a dp5 chunk may take
    RODAS4_TRANSIENT_STEP_COST times Rodas4's steps per second; dp5 that runs out gives
    the phase back to rodas4 for 1, 2, 4, ... chunks (at most 64), and one that wins
    resets the wait."""
    from oilwhirl.analyses.transient import (  # noqa: PLC0415
        AUTO_PROBE,
        RODAS4_TRANSIENT_STEP_COST,
        _AutoSwitch,
    )

    state = [(0.0, np.zeros(2))]
    chunks, probed = [0], []

    class Counted(_AutoSwitch):
        def _radius(self, samples):  # type: ignore[no-untyped-def]
            probed.append(chunks[0])
            return super()._radius(samples)

    stiff = Counted(_Diagonal(rate=2.0 * AUTO_PROBE * 1000.0), np.zeros(1))
    while chunks[0] < 40:  # h = 1 ms, h * rho = 2 AUTO_PROBE: stiff
        chunks[0] += 1
        stiff.after(0.0, 0.25, 250, False, state)
        assert stiff.method == "rodas4"
    assert stiff.race(0.25, 0.5) is None
    assert probed == [1, 3, 6, 11, 20, 29, 38]  # waits 1, 2, 4, 8, 8, ... between probes
    switch = _AutoSwitch(_Diagonal(rate=0.5 * AUTO_PROBE * 1000.0), np.zeros(1))
    switch.after(0.0, 0.25, 250, False, state)
    assert switch.method == "dp5"
    assert switch.race(0.25, 0.5) == math.ceil(RODAS4_TRANSIENT_STEP_COST * 1000.0 * 0.25)
    waits = []
    for _ in range(9):
        switch.after(0.25, 0.3, 375, True, state)  # dp5 ran out: rodas4 for a while
        assert switch.method == "rodas4"
        waits.append(switch.backoff)
        while switch.method == "rodas4":
            switch.after(0.3, 0.55, 250, False, state)
    assert waits == [1, 2, 4, 8, 16, 32, 64, 64, 64]
    switch.after(0.55, 0.8, 300, False, state)  # dp5 won a chunk
    assert switch.method == "dp5"
    assert switch.wait == 1
    assert switch.label == "rodas4+dp5"
    # Rodas4: the first chunk, then after each loss its wait and the chunk that probes
    assert switch.steps == {"rodas4": 250 * (1 + sum(w + 1 for w in waits)),
                            "dp5": 375 * 9 + 300}


def test_auto_starts_with_rodas4_where_a_bearing_has_its_own_law_without_kd() -> None:
    """A Jeffcott rotor whose second bearing has its own P law, under a PD law at the
    case: that bearing's film stays stiff, so auto starts with Rodas4 (0.2 s at 1000
    rad/s: 2 740 steps, where dp5 took 117 982; a run-up under that PD law ran dp5
    into its 50 M step limit at 1.9 s). Under the same law in bearings without laws of
    their own auto keeps dp5."""
    from oilwhirl.analyses.transient import auto_method  # noqa: PLC0415
    from real_rotors import JEFFCOTT_ROTORS, TWO_BEARINGS  # noqa: PLC0415

    law = Controller.pd(2.0, 1e-3)
    mixed = TWO_BEARINGS["jeffcott-two-bearings"]
    assert auto_method(law, 1000.0) == "dp5"
    assert auto_method(law, 1000.0, JEFFCOTT_ROTORS["jeffcott-paper"]) == "dp5"
    assert auto_method(law, 1000.0, mixed) == "rodas4"
    auto = simulate(mixed, 1000.0, t_end=0.2, control=law)
    dp5 = simulate(mixed, 1000.0, t_end=0.2, control=law, method="dp5")
    assert auto.phases[0].method.startswith("rodas4")
    assert 20 * auto.totals()["steps"] < dp5.totals()["steps"]
    c = mixed.bearings[0].radial_clearance
    assert_allclose(auto.journal_position, dp5.journal_position, rtol=0, atol=1e-6 * c)
