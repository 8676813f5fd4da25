"""Every run can be trusted: regression tests of issue 7, met the way a user meets them.

Real processes for the command line, a real SIGINT on a real terminal for Ctrl-C, a real
read-only directory and an unprivileged user for permissions.
"""

from __future__ import annotations

import contextlib
import inspect
import json
import os
import stat
import subprocess
import sys
import time
from collections.abc import Iterator
from importlib.metadata import version
from pathlib import Path

import numpy as np
import pytest

import oilwhirl
from oilwhirl import Controller, InputError, paper_case, simulate, summarize
from oilwhirl.cli import main
from oilwhirl.model.options import DEFAULT_RTOL

OILWHIRL = [sys.executable, "-m", "oilwhirl"]
NOBODY = 65534


def cli(capsys, *argv: str) -> tuple[int, str, str]:  # type: ignore[no-untyped-def]
    try:
        code = main(list(argv))
    except SystemExit as exc:
        code = int(exc.code or 0)
    out, err = capsys.readouterr()
    return code, out, err


def one_line_error(code: int, err: str, expected: str) -> None:
    assert code == 2, err
    assert "Traceback" not in err
    assert len(err.strip().splitlines()) == 1, err
    assert expected in err, err


# --- 1. accuracy while a controller acts ----------------------------------------------

SUMMARY_KEYS = ("max_eccentricity_ratio", "min_film_gap_ratio", "max_journal_displacement",
                "peak_to_peak_y", "peak_to_peak_z", "dominant_frequency_hz",
                "force_amplitude_y", "force_amplitude_z", "max_transmitted_force",
                "max_shell_displacement", "max_shell_velocity")


def relative_changes(speed: float, control: Controller, t_end: float, switch_off: float
                     ) -> dict[str, float]:
    """Every window number at the default tolerances against both divided by 100."""
    runs = [simulate(paper_case(), speed, t_end=t_end, control=control,
                     switch_off_at=switch_off, rtol=r, atol=r)
            for r in (DEFAULT_RTOL, DEFAULT_RTOL / 100)]
    windows = [(0.5 * switch_off, switch_off), (t_end - 0.5 * switch_off, t_end)]
    a, b = (summarize(s, windows) for s in runs)
    out = {}
    for k, (wa, wb) in enumerate(zip(a.windows, b.windows, strict=True)):
        da, db = wa.as_dict(), wb.as_dict()
        for key in SUMMARY_KEYS:
            x, y = float(da[key]), float(db[key])  # type: ignore[arg-type]
            out[f"w{k}.{key}"] = 0.0 if x == y else abs(x - y) / abs(y)
    return out


@pytest.mark.parametrize(("speed", "control"), [
    (1500.0, Controller.pd(5.0, 1.0)),     # the case: d is dominated by kd v
    (733.0, Controller.pd(0.0, 10.0)),     # the largest derivative gain asked for
    (3000.0, Controller.pd(5.0, 1e-4)),    # the smallest one, at the top speed
    (1500.0, Controller.p(1.0)),           # P only: stiff, no added mass
], ids=["pd-1500", "pd-kd10-733", "pd-kd1e-4-3000", "p-1500"])
def test_default_tolerance_is_converged_under_control(speed, control) -> None:  # type: ignore[no-untyped-def]
    """Issue 7, item 1: at the defaults every summary number moves by < 0.1 % when both
    tolerances are divided by 100, in the controlled and in the uncontrolled window.
    Before the fix, PD kd = 10 s at 733 rad/s moved max e/c by 4.7 % and p-p y by 60 %."""
    changes = relative_changes(speed, control, t_end=2.0, switch_off=1.0)
    worst = max(changes, key=changes.__getitem__)
    assert changes[worst] < 1e-3, (worst, changes[worst])


def test_one_default_tolerance_in_api_and_cli() -> None:
    from oilwhirl.cli import build_parser  # noqa: PLC0415

    sig = inspect.signature(simulate).parameters
    args = build_parser().parse_args(["simulate", "--speed", "733", "--t-end", "1"])
    assert sig["rtol"].default == args.rtol == 1e-7
    assert sig["atol"].default == args.atol == 1e-7


# --- 2. never "ok" when the answer is impossible ----------------------------------------

@pytest.mark.parametrize(("argv", "expected"), [
    (["--rtol", "0.1", "--atol", "0.1"], "must lie in [1e-13, 0.01]"),
    (["--rtol", "10"], "must lie in [1e-13, 0.01]"),
    (["--rtol", "-1e-6"], "must lie in [1e-13, 0.01], got -1e-06"),
    (["--atol", "-1"], "must lie in"),
    (["--atol", "nan"], "must lie in"),
    (["--rtol", "inf"], "must lie in"),
    (["--rtol", "1e-20"], "must lie in"),
    (["--rtol", "loose"], "expected a number"),
])
def test_meaningless_tolerances_are_refused(capsys, argv, expected) -> None:  # type: ignore[no-untyped-def]
    code, out, err = cli(capsys, "simulate", "--speed", "733", "--t-end", "5", *argv)
    one_line_error(code, err, expected)
    assert out == ""


def test_no_sample_outside_the_shell_at_the_loosest_tolerance() -> None:
    """At rtol = atol = 1e-2 (the loosest accepted) neither a step nor a dense-output
    sample may put the journal outside the shell: before, rtol 0.1 gave e/c = 1.0033
    with status ok."""
    sim = simulate(paper_case(), 733.0, t_end=5.0, rtol=1e-2, atol=1e-2)
    assert sim.status in ("ok", "contact")
    assert float(sim.eccentricity_ratio.max()) < 1.0
    assert np.all(np.isfinite(sim.film_force))


def test_api_refuses_meaningless_tolerances() -> None:
    for bad in (0.1, 0.0, -1e-6, float("nan"), True):
        with pytest.raises(InputError, match="rtol must lie in"):
            simulate(paper_case(), 733.0, t_end=1.0, rtol=bad)


# --- 3. a real Ctrl-C keeps what was finished -------------------------------------------

@pytest.mark.slow
def test_real_sigint_on_a_terminal_keeps_the_finished_part(  # type: ignore[no-untyped-def]
        tmp_path, interrupt_on_a_terminal) -> None:
    """A SIGINT sent to a real `oilwhirl simulate` process while the compiled integrator
    runs: exit 130, one line on stderr, and the file holds the finished part marked
    incomplete. Before the fix: SystemError from the numba dispatcher, exit 1, no file.
    stderr is a real terminal, so the progress bar says when integration is under way."""
    out = tmp_path / "run.npz"
    subprocess.run([*OILWHIRL, "simulate", "--speed", "733", "--t-end", "0.01"],
                   check=True, capture_output=True)  # kernels compiled or loaded
    code, text, _stdout = interrupt_on_a_terminal(
        [*OILWHIRL, "simulate", "--speed", "733", "--t-end", "300", "--switch-off", "10",
         "--control", "pd", "--kp", "5", "--kd", "1", "--out", str(out)], tmp_path)
    assert code == 130, text
    assert "Traceback" not in text
    assert "SystemError" not in text
    assert "stopped early: interrupted at t =" in text
    meta = json.loads(str(np.load(out)["metadata"]))
    assert meta["complete"] is False
    assert meta["status"] == "interrupted"
    assert 0.0 < meta["t_reached"] < 300.0
    data = np.load(out)
    assert data["t"][-1] <= meta["t_reached"]
    assert np.all(np.isfinite(data["film_force_z"]))


# --- 4. no traceback, no lost integration -----------------------------------------------

@contextlib.contextmanager
def reachable_by_others(paths: list[Path]) -> Iterator[None]:
    """Let an unprivileged user traverse the directories above ``paths`` (this machine's
    Python lives under /root, mode 700), restoring every mode afterwards."""
    changed: list[tuple[Path, int]] = []
    try:
        for p in paths:
            for d in [p, *p.parents]:
                mode = d.stat().st_mode
                if d.is_dir() and not mode & stat.S_IXOTH:
                    changed.append((d, mode))
                    d.chmod(mode | stat.S_IXOTH)
        yield
    finally:
        for d, mode in reversed(changed):
            d.chmod(stat.S_IMODE(mode))


def _drop_to_nobody() -> None:
    os.setgroups([])
    os.setgid(NOBODY)
    os.setuid(NOBODY)


@pytest.fixture
def as_user():  # type: ignore[no-untyped-def]
    """Run a command as an unprivileged user: `nobody` when the tests run as root (as in
    CI), else the current (already unprivileged) user."""
    root = os.geteuid() == 0
    env = dict(os.environ, HOME="/nonexistent") if root else dict(os.environ)
    env.pop("NUMBA_CACHE_DIR", None)
    roots = [Path(sys.executable).resolve().parent, Path(oilwhirl.__file__).resolve().parent,
             Path(sys.prefix)]

    def run(argv: list[str], cwd: Path) -> subprocess.CompletedProcess[str]:
        return subprocess.run(argv, capture_output=True, text=True, cwd=cwd, env=env,
                              preexec_fn=_drop_to_nobody if root else None, timeout=120,
                              check=False)

    with reachable_by_others(roots if root else []):
        yield run


@pytest.mark.parametrize(("argv", "target"), [
    (["simulate", "--speed", "733", "--t-end", "40", "--out", "{ro}/run.npz"], "run.npz"),
    (["simulate", "--speed", "733", "--t-end", "40", "--plot", "{ro}/run"], "run_*.png"),
    (["stability", "--speed-min", "100", "--speed-max", "3000", "--plot", "{ro}/f.png"],
     "f.png"),
    (["init", "{ro}/rotor.toml"], "rotor.toml"),
    (["paper", "--out", "{ro}/paper"], "paper"),
    (["paper", "--out", "{ro}"], "report.md"),
], ids=["simulate-out", "simulate-plot", "stability-plot", "init", "paper-new", "paper-ro"])
@pytest.mark.slow
def test_read_only_directory_as_an_unprivileged_user(as_user, tmp_path, argv, target) -> None:  # type: ignore[no-untyped-def]
    """Before the work starts, one line and exit 2 (before: PermissionError traceback,
    and `simulate` lost its finished integration)."""
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    start = time.perf_counter()
    with reachable_by_others([tmp_path] if os.geteuid() == 0 else []):
        p = as_user([*OILWHIRL, *(a.format(ro=ro) for a in argv)], cwd=Path("/"))
    assert p.returncode == 2, p.stderr
    assert "Traceback" not in p.stderr
    assert len(p.stderr.strip().splitlines()) == 1, p.stderr
    assert "not writable" in p.stderr
    assert target in p.stderr
    assert time.perf_counter() - start < 30  # refused before any integration


def test_unwritable_special_directory(capsys) -> None:  # type: ignore[no-untyped-def]
    code, _out, err = cli(capsys, "simulate", "--speed", "733", "--t-end", "1", "--plot",
                          "/proc/x.png")
    one_line_error(code, err, "'/proc' is not writable")


@pytest.mark.slow
def test_unsearchable_parent_as_an_unprivileged_user(as_user, tmp_path) -> None:  # type: ignore[no-untyped-def]
    """A directory above the output that the user may not enter: one line, exit 2."""
    if os.geteuid() != 0:
        pytest.skip("needs a directory that only root may enter")
    locked = tmp_path / "locked"
    (locked / "sub").mkdir(parents=True)
    locked.chmod(0o700)
    with reachable_by_others([tmp_path]):
        p = as_user([*OILWHIRL, "init", str(locked / "sub" / "rotor.toml")], cwd=Path("/"))
    assert p.returncode == 2, p.stderr
    assert "is not accessible (Permission denied)" in p.stderr
    assert len(p.stderr.strip().splitlines()) == 1


def test_what_cannot_fit_in_memory_is_refused(capsys) -> None:  # type: ignore[no-untyped-def]
    code, _out, err = cli(capsys, "simulate", "--speed", "733", "--t-end", "1e9")
    one_line_error(code, err, "--samples-per-period")
    assert "in memory" in err
    code, _out, err = cli(capsys, "stability", "--speed-min", "100", "--speed-max", "3000",
                          "--points", "100000000")
    one_line_error(code, err, "lower --points")


def test_step_limit_says_how_to_go_on(capsys) -> None:  # type: ignore[no-untyped-def]
    """dp5 on the stiff P-controlled rotor hits --max-steps; the message names the option
    and the method for it (before: a fixed 50 M limit and no hint)."""
    code, out, err = cli(capsys, "simulate", "--speed", "3000", "--t-end", "1", "--control",
                         "p", "--kp", "1", "--method", "dp5", "--max-steps", "20000",
                         "--json")
    assert code == 3
    d = json.loads(out)
    assert d["status"] == "step_limit"
    assert d["steps"] + d["rejected_steps"] == 20000
    assert "--max-steps" in d["message"]
    assert "'auto'" in d["message"]
    assert len(err.strip().splitlines()) == 1


# --- 5. say what the user asked for, or refuse it ---------------------------------------

@pytest.mark.slow
def test_json_out_and_figures_are_separate_and_always_present(capsys, tmp_path) -> None:  # type: ignore[no-untyped-def]
    code, out, _ = cli(capsys, "simulate", "--speed", "733", "--t-end", "0.5", "--json")
    assert code == 0
    d = json.loads(out)
    assert d["out"] == []
    assert d["figures"] == []
    npz, prefix = tmp_path / "r.npz", tmp_path / "f"
    code, out, err = cli(capsys, "simulate", "--speed", "733", "--t-end", "0.5", "--json",
                         "--out", str(npz), "--plot", str(prefix))
    assert code == 0
    # no stray library messages (matplotlib's aspect warning, ...); the compile notice
    # of a process with an empty numba cache aside (checked below)
    assert [line for line in err.splitlines() if "compiling numerical kernels" not in line] == []
    d = json.loads(out)
    assert d["out"] == [str(npz)]
    assert sorted(Path(f).name for f in d["figures"]) == [
        f"f_{n}.png" for n in ("force_y", "force_z", "orbits", "spectra", "z")]


def test_a_law_needs_its_gains(capsys, tmp_path) -> None:  # type: ignore[no-untyped-def]
    code, _o, err = cli(capsys, "simulate", "--speed", "733", "--t-end", "1", "--control", "p")
    one_line_error(code, err, "--control p needs --kp")
    code, _o, err = cli(capsys, "linearize", "--speed", "733", "--control", "pd", "--kp", "5")
    one_line_error(code, err, "--control pd needs --kd")
    case = tmp_path / "p.toml"
    case.write_text("[control]\nlaw = 'pd'\nkp = 2\nkd = '0.5 s'\n")
    code, out, _ = cli(capsys, "linearize", "--speed", "733", "--case", str(case),
                       "--control", "pd", "--kp", "3", "--json")
    assert code == 0
    assert json.loads(out)["control"] == {"law": "pd", "kp": 3.0, "kd": 0.5}  # kd: the file's
    bad = tmp_path / "bad.toml"
    bad.write_text("[control]\nlaw = 'pd'\nkp = 2\n")
    code, _o, err = cli(capsys, "linearize", "--speed", "733", "--case", str(bad))
    one_line_error(code, err, "law = 'pd' needs kd")


def test_gain_sweep_refuses_what_it_would_ignore(capsys) -> None:  # type: ignore[no-untyped-def]
    code, _o, err = cli(capsys, "gain-sweep", "--law", "p", "--kd-values", "1")
    one_line_error(code, err, "--kd-values needs --law pd")


def test_windows_details_and_their_reasons(capsys, tmp_path) -> None:  # type: ignore[no-untyped-def]
    code, _o, err = cli(capsys, "simulate", "--speed", "733", "--t-end", "1", "--detail", "5",
                        "--plot", str(tmp_path / "f"))
    one_line_error(code, err, "--detail 5 lies outside the run")
    code, _o, err = cli(capsys, "simulate", "--speed", "733", "--t-end", "1", "--window",
                        "0.5:0.51")
    one_line_error(code, err, "a frequency needs at least 4")
    code, _o, err = cli(capsys, "simulate", "--speed", "733", "--t-end", "1", "--window",
                        "x:y")
    one_line_error(code, err, "is not a time; expected A:B with two times")
    # a run too short for the default windows: warned on stderr and marked in JSON
    code, out, err = cli(capsys, "simulate", "--speed", "733", "--t-end", "0.02", "--json")
    assert code == 0
    w = json.loads(out)["windows"][-1]
    assert w["frequency_ratio"] is None
    assert w["dominant_frequency_hz"] is None
    assert "too few for a frequency" in w["note"]
    assert w["revolutions"] == pytest.approx(0.25 * 0.02 * 733 / (2 * np.pi))
    assert "warning" in err
    assert "too few" in err


@pytest.mark.slow
def test_compiling_is_announced_once_on_stderr_only(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """A fresh numba cache: the notice goes to stderr, once; stdout stays pure JSON.
    A second run on the same cache loads the kernels and says nothing."""
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path))
    # a locus: one equilibrium runs interpreted, without numba (tests/test_kernels.py)
    argv = [*OILWHIRL, "locus", "--points", "3", "--kp-values", "0", "--json"]
    first = subprocess.run(argv, capture_output=True, text=True, env=env, check=True)
    assert first.stderr.count("compiling numerical kernels (once, up to a minute)") == 1
    assert json.loads(first.stdout)["loci"][0]["speeds"][0] == 10.0
    second = subprocess.run(argv, capture_output=True, text=True, env=env, check=True)
    assert second.stderr == ""


@pytest.mark.slow
def test_a_filled_cache_compiles_nothing_for_transients_and_floquet(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """Every kernel a transient (both integrators) and a Floquet shooting use is in
    numba's cache after one run: a second process compiles nothing and says nothing.
    Handing the integrators lazily compiled dispatchers once recompiled the rotor's
    right-hand side and Jacobian in every process (4.4 s), silently."""
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path))
    runs = ([*OILWHIRL, "simulate", "--speed", "733", "--t-end", "0.4", "--control", "pd",
             "--kp", "5", "--kd", "1", "--switch-off", "0.1", "--json"],
            [*OILWHIRL, "floquet", "--speed", "314", "--json"])
    for argv in runs:
        first = subprocess.run(argv, capture_output=True, text=True, env=env, check=True)
        assert "compiling numerical kernels" in first.stderr
    for argv in runs:
        again = subprocess.run(argv, capture_output=True, text=True, env=env, check=True)
        assert again.stderr == "", again.stderr


def test_numpy_scalars_are_numbers() -> None:
    ctl = Controller.p(np.int64(5))
    assert ctl.kp == 5.0
    assert type(ctl.kp) is float
    assert Controller.pd(np.float32(1.5), np.float64(0.25)).kd == 0.25
    with pytest.raises(InputError):
        Controller.p(np.bool_(True))  # type: ignore[arg-type]


def test_real_pair_merge_is_the_film_modes_not_the_controller_pole(capsys) -> None:  # type: ignore[no-untyped-def]
    """Under PD kd = 1 s the pole -(1 + kp)/kd is double and only rounding makes it a
    'complex pair' (20.4 rad/s was reported for kp 0): no merge of the film modes. With
    kd = 1 ms the fast film pair (-5720, -5969 1/s at 10 rad/s) does merge, near 742."""
    def merge(*ctl: str) -> float | None:
        code, out, _ = cli(capsys, "stability", "--speed-min", "5", "--speed-max", "3000",
                           "--json", *ctl)
        assert code == 0
        return json.loads(out)["real_pair_merge_speed"]

    assert merge("--control", "pd", "--kp", "0", "--kd", "1") is None
    assert merge("--control", "pd", "--kp", "5", "--kd", "1") is None
    assert merge("--control", "pd", "--kp", "5", "--kd", "1 ms") == pytest.approx(741.6, abs=0.5)
    assert merge() == pytest.approx(1108.4, abs=0.1)  # paper, Section 5: 1108


# --- 6. figures of a user's case ---------------------------------------------------------

def test_a_users_figures_name_the_case_not_a_paper_figure(tmp_path) -> None:  # type: ignore[no-untyped-def]
    from oilwhirl.analyses.stability import stability_vs_speed  # noqa: PLC0415
    from oilwhirl.report.plotting import plot_eigenvalues, plot_max_real_part  # noqa: PLC0415

    case = paper_case()
    mine = type(case)(name="my pump", rotor=case.rotor, bearing=case.bearing)
    sa = stability_vs_speed(mine, np.linspace(100, 3000, 30))
    for fig in (plot_eigenvalues(sa), plot_max_real_part([[sa]])):
        title = fig.get_suptitle()
        assert "my pump" in title
        assert "Fig." not in title
    assert "(Fig. 15)" in plot_eigenvalues(sa, paper_figure="Fig. 15").get_suptitle()


# --- 7. repository hygiene ---------------------------------------------------------------

def test_one_version_and_the_top_level_api() -> None:
    assert oilwhirl.__version__ == version("oilwhirl")
    assert oilwhirl.simulate is simulate
    assert callable(oilwhirl.summarize)


def test_no_build_output_is_tracked() -> None:
    top = Path(__file__).resolve().parents[1]
    if not (top / ".git").exists():
        pytest.skip("not a git checkout")
    files = subprocess.run(["git", "ls-files"], cwd=top, capture_output=True, text=True,
                           check=True).stdout.splitlines()
    assert not [f for f in files if ".egg-info/" in f or "__pycache__" in f]


def test_a_rounding_sliver_at_the_end_is_no_step_size_collapse() -> None:
    """A t_end that chunks of simulated time miss by a rounding sliver (here 1e-15 s,
    below the smallest step the integrators take) used to end the run with
    "step_size_collapse" one sliver before t_end; found by a run-up whose duration,
    (speed_max - speed_min) / rate, was not a multiple of the chunk."""
    sim = simulate(paper_case(), 500.0, t_end=0.5 + 1e-15, chunk=0.25)
    assert sim.status == "ok", sim.message
    assert sim.t[-1] == sim.t_end


def test_a_new_figure_directory_is_made_and_the_figures_named_inside_it(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """``--plot figures/`` (a trailing slash: a directory) that does not exist yet is made,
    one level, and the figure is named after the command inside it; two levels missing
    are refused with one line, exit 2, before any work."""
    run = subprocess.run([*OILWHIRL, "floquet", "--speed", "500", "--plot", "figures/"],
                         capture_output=True, text=True, check=False, cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    assert (tmp_path / "figures" / "floquet.png").stat().st_size > 10_000
    deep = subprocess.run([*OILWHIRL, "floquet", "--speed", "500", "--plot", "a/b/"],
                          capture_output=True, text=True, check=False, cwd=tmp_path)
    assert deep.returncode == 2
    assert deep.stderr.count("\n") == 1
    assert "does not exist" in deep.stderr
    assert not (tmp_path / "a").exists()


def test_a_step_size_collapse_against_the_shell_says_so() -> None:
    """A beam rotor whose whip orbit runs into two grooved bearings stopped with "step
    size collapsed to 8.97e-16 s ... (eccentricity ratio 0.999998)" and nothing more:
    there the message says that the orbit has run into the shell and how to end such a
    run as contact instead; elsewhere it stays as it was."""
    from oilwhirl.analyses.transient import _stop_message  # noqa: PLC0415
    from oilwhirl.solvers.integrators import COLLAPSE  # noqa: PLC0415

    near = _stop_message(COLLAPSE, 0.257, 8.97e-16, 0.999998, 1000, "rodas4")
    assert "run into the shell" in near
    assert "--contact-ratio" in near
    assert "run into the shell" not in _stop_message(COLLAPSE, 0.257, 1e-15, 0.6, 1000,
                                                     "rodas4")
