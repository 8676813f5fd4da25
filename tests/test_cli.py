"""The command line: JSON contract, tables, figures and the bad-input catalogue."""

from __future__ import annotations

import json
import math
import shutil
import subprocess
import sys

import pytest

from oilwhirl.cli import main


def run(capsys, *argv: str) -> tuple[int, str, str]:  # type: ignore[no-untyped-def]
    try:
        code = main(list(argv))
    except SystemExit as exc:  # argparse usage errors
        code = int(exc.code or 0)
    out, err = capsys.readouterr()
    return code, out, err


def test_equilibrium_json(capsys) -> None:  # type: ignore[no-untyped-def]
    code, out, _ = run(capsys, "equilibrium", "--speed", "3000rpm", "--json")
    assert code == 0
    d = json.loads(out)
    for key in ("speed", "journal_position", "shell_position", "eccentricity_ratio",
                "attitude_angle_deg"):
        assert key in d
    assert d["speed"] == pytest.approx(100 * math.pi, rel=1e-15)
    assert d["shell_position"] == [0.0, 0.0]


def test_linearize_json(capsys) -> None:  # type: ignore[no-untyped-def]
    code, out, _ = run(capsys, "linearize", "--speed", "733 rad/s", "--json",
                       "--control", "pd", "--kp", "5", "--kd", "1 s")
    assert code == 0
    d = json.loads(out)
    for key in ("speed", "journal_position", "shell_position", "eccentricity_ratio",
                "attitude_angle_deg", "stiffness", "damping", "added_mass", "eigenvalues"):
        assert key in d
    assert len(d["eigenvalues"]) == 4
    assert all(len(row) == 2 for row in d["added_mass"])
    assert d["added_mass"][0][0] > 1000   # thousands of kg (PHYSICS.md)


def test_stability_acceptance(capsys) -> None:  # type: ignore[no-untyped-def]
    """Issue 2 acceptance: 1359 / 1108 rad/s within 0.5 %; P kp=1 about 1930; PD null."""
    code, out, _ = run(capsys, "stability", "--speed-min", "100", "--speed-max", "3000",
                       "--json")
    assert code == 0
    d = json.loads(out)
    assert d["threshold_speed"] == pytest.approx(1359, rel=5e-3)
    assert d["real_pair_merge_speed"] == pytest.approx(1108, rel=5e-3)
    for key in ("whirl_ratio_at_threshold", "speeds", "max_real_part"):
        assert key in d
    code, out, _ = run(capsys, "stability", "--speed-min", "100", "--speed-max", "3000",
                       "--json", "--control", "p", "--kp", "1")
    assert json.loads(out)["threshold_speed"] == pytest.approx(1930, rel=0.01)
    code, out, _ = run(capsys, "stability", "--speed-min", "100", "--speed-max", "3000",
                       "--json", "--control", "pd", "--kp", "5", "--kd", "1")
    assert json.loads(out)["threshold_speed"] is None


@pytest.mark.slow
def test_tables_and_figures(capsys, tmp_path) -> None:  # type: ignore[no-untyped-def]
    png = tmp_path / "fig15.png"
    code, out, _ = run(capsys, "stability", "--speed-min", "100", "--speed-max", "3000",
                       "--points", "40", "--plot", str(png))
    assert code == 0
    assert "1359." in out
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    code, out, _ = run(capsys, "locus", "--points", "30", "--plot", str(tmp_path / "f4.png"))
    assert code == 0
    assert (tmp_path / "f4.png").stat().st_size > 10_000
    code, out, _ = run(capsys, "gain-sweep", "--law", "pd", "--kp-values", "0", "5",
                       "--points", "30", "--plot", str(tmp_path / "f16.png"), "--json")
    assert code == 0
    assert all(r["threshold_speed"] is None for r in json.loads(out)["results"])
    code, out, _ = run(capsys, "linearize", "--speed", "1000")
    assert code == 0
    assert "eigenvalues" in out


def test_init_writes_a_case_file_that_loads(capsys, tmp_path) -> None:  # type: ignore[no-untyped-def]
    f = tmp_path / "rotor.toml"
    assert run(capsys, "init", str(f))[0] == 0
    code, out, _ = run(capsys, "equilibrium", "--case", str(f), "--speed", "314", "--json")
    assert code == 0
    assert json.loads(out)["eccentricity_ratio"] == pytest.approx(0.1213, abs=5e-5)
    code, _, err = run(capsys, "init", str(f))
    assert code == 2
    assert "exists" in err


BAD = [
    (["equilibrium", "--speed", "-5"], "speed"),
    (["equilibrium", "--speed", "0"], "speed"),
    (["equilibrium", "--speed", "nan"], "not finite"),
    (["equilibrium", "--speed", "fast"], "cannot read"),
    (["equilibrium", "--speed", "3 m"], "is a length"),
    (["equilibrium", "--speed", "50 Hz"], "ambiguous"),
    (["equilibrium", "--speed", "300", "--kd", "10 kg", "--control", "pd"], "is a mass"),
    (["equilibrium", "--speed", "300", "--kp", "1"], "need --control"),
    (["equilibrium", "--speed", "300", "--control", "pid"], "invalid choice"),
    (["equilibrium", "--speed", "300", "--case", "missing.toml"], "does not exist"),
    (["stability", "--speed-min", "3000", "--speed-max", "100"], "range is empty"),
    (["stability", "--speed-min", "100", "--speed-max", "100"], "range is empty"),
    (["stability", "--speed-min", "100", "--speed-max", "300", "--points", "x"],
     "whole number"),
    (["stability", "--speed-min", "100", "--speed-max", "300", "--plot", "/nope/f.png"],
     "does not exist"),
    (["stability", "--speed-min", "100"], "required"),
    (["frobnicate"], "invalid choice"),
]


@pytest.mark.parametrize(("argv", "message"), BAD, ids=[" ".join(a) for a, _ in BAD])
def test_bad_input_one_line_exit_2(capsys, argv, message) -> None:  # type: ignore[no-untyped-def]
    code, out, err = run(capsys, *argv)
    assert code == 2
    assert out == ""
    assert message in err
    assert len(err.strip().splitlines()) == 1
    assert "Traceback" not in err


BAD_FILES = [
    ("[bearing]\nradial_clearance = '40.5 kg'\n", "is a mass, expected a length"),
    ("[bearing]\nclearance = 4e-5\n", "did you mean 'radial_clearance'"),
    ("[bearing]\nmodel = 'finite'\ncavitation = 'reynolds'\ngrooves = 2\n"
     "feed_pressure = '1 bar'\n", "bearing.feed_pressure above 0 needs bearing.forces = "
     "'direct'"),
    ("[rotor]\nmass = -0.78\n", "rotor.mass must be a positive"),
    ("[rotor]\nmass = 'nan kg'\n", "not finite"),
    ("[rotor]\nmass = 'lots'\n", "cannot read"),
    ("[bearing]\nviscosity = 0\n", "viscosity must be a positive"),
    ("[rotor\n", "not valid TOML"),
]


@pytest.mark.parametrize(("text", "message"), BAD_FILES)
def test_bad_case_file_one_line_exit_2(capsys, tmp_path, text, message) -> None:  # type: ignore[no-untyped-def]
    f = tmp_path / "bad.toml"
    f.write_text(text)
    code, _out, err = run(capsys, "stability", "--case", str(f), "--speed-min", "100",
                         "--speed-max", "200")
    assert code == 2
    assert message in err
    assert len(err.strip().splitlines()) == 1


@pytest.mark.skipif(shutil.which("oilwhirl") is None, reason="console script not installed")
@pytest.mark.slow
def test_installed_command_as_a_new_user(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """The real console script: a wrong unit in a case file, no traceback, exit 2."""
    f = tmp_path / "bad.toml"
    f.write_text("[bearing]\nradial_clearance = '40.5 kg'\n")
    p = subprocess.run(["oilwhirl", "equilibrium", "--case", str(f), "--speed", "300"],
                       capture_output=True, text=True, check=False)
    assert p.returncode == 2
    assert p.stderr.count("\n") == 1
    assert "Traceback" not in p.stderr
    p = subprocess.run([sys.executable, "-m", "oilwhirl.cli", "equilibrium", "--speed",
                        "300", "--json"], capture_output=True, text=True, check=False)
    assert p.returncode == 0
    assert json.loads(p.stdout)["speed"] == 300.0


def test_the_time_left_leaves_out_what_came_before_the_first_work(monkeypatch) -> None:  # type: ignore[no-untyped-def]
    """A continuation that compiled its kernels for 59 s before its first point said
    "5846 s left" at 1 % and took 68 s: the rate is taken from the first report of work
    done on, so the 59 s of start do not count."""
    from oilwhirl.cli.common import Progress  # noqa: PLC0415

    clock = iter([0.0, 59.0, 60.0, 61.0])
    monkeypatch.setattr("oilwhirl.cli.common.time.perf_counter", lambda: next(clock))
    progress = Progress(enabled=False, what="continuing", unit="rad/s")  # starts at 0 s
    progress(0.0, 1200.0)  # at 59 s, compiled: nothing done yet
    assert progress.time_left(60.0, 12.0, 1200.0) == math.inf  # no rate before work
    progress(12.0, 1200.0)  # 60 s: the first point
    assert progress.time_left(61.0, 24.0, 1200.0) == pytest.approx(98.0)  # 12 per s
