"""``oilwhirl bearing`` met as a user meets it: a real process, real files."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from oilwhirl.films.raimondi_boyd import FULL_BEARING

CLI = [sys.executable, "-m", "oilwhirl"]
KEYS = {"sommerfeld_number", "eccentricity_ratio", "attitude_angle_deg", "load",
        "max_pressure", "min_film_thickness", "side_flow", "friction_coefficient",
        "stiffness", "damping", "stiffness_dimensionless", "damping_dimensionless"}


def _run(argv: list[str], cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([*CLI, "bearing", "--speed", "314", *argv], capture_output=True,
                          text=True, cwd=cwd, timeout=600, check=False)


def test_the_paper_bearing_under_its_share_of_the_weight(tmp_path: Path) -> None:
    """By default the case's own film (the paper's short bearing) under half the rotor's
    weight: the paper's equilibrium, e/c = 0.1213 at 314 rad/s (README, eqs. 14-15)."""
    done = _run(["--json"], tmp_path)
    assert done.returncode == 0, done.stderr
    out = json.loads(done.stdout)
    assert set(out) >= KEYS
    assert out["model"] == "short"
    assert out["load"] == pytest.approx(0.5 * 0.78 * 9.81, rel=1e-12)
    assert out["eccentricity_ratio"] == pytest.approx(0.1213, abs=5e-5)
    assert len(out["stiffness"]) == 2
    assert len(out["damping"][0]) == 2


@pytest.mark.slow
def test_finite_film_with_its_figures(tmp_path: Path) -> None:
    """The finite film at e/c = 0.6 answers Raimondi and Boyd's L/D = 1/2 row (the
    paper's bearing has L/D = 0.501: 1.5 %), and writes both figures."""
    (tmp_path / "figs").mkdir()
    done = _run(["--bearing-model", "finite", "--condition", "reynolds",
                 "--eccentricity-ratio", "0.6", "--chart", "chart.png", "--pressure", "figs/",
                 "--json"], tmp_path)
    assert done.returncode == 0, done.stderr
    out = json.loads(done.stdout)
    row = next(r for r in FULL_BEARING[0.5] if r[0] == 0.6)
    assert out["sommerfeld_number"] == pytest.approx(row[1], rel=0.015)
    assert out["attitude_angle_deg"] == pytest.approx(row[2], abs=0.6)
    assert out["condition"] == "reynolds"
    assert out["inlet_flow"] > out["side_flow"] > 0
    assert out["figures"] == ["chart.png", str(Path("figs") / "bearing-pressure.png")]
    for name in out["figures"]:
        assert (tmp_path / name).read_bytes()[:4] == b"\x89PNG"


def test_grooved_bearing_text_report(tmp_path: Path) -> None:
    done = _run(["--bearing-model", "finite", "--condition", "reynolds", "--grooves", "2",
                 "--feed-pressure", "0.2 bar", "--load", "20 N"], tmp_path)
    assert done.returncode == 0, done.stderr
    assert "2 grooves" in done.stdout
    assert "20 N" in done.stdout
    assert "inlet flow" not in done.stdout  # a plain bearing's measure


@pytest.mark.parametrize(("argv", "message"), [
    (["--eccentricity-ratio", "1.2"], "outside (0, 1)"),
    (["--eccentricity-ratio", "0.5", "--load", "3"], "not allowed with"),
    (["--load", "3 m"], "is a length"),
    (["--load", "-3"], "positive"),
    (["--bearing-model", "finite", "--grid", "10x4"], "at least 24"),
    (["--bearing-model", "finite", "--grid", "120x21"], "even"),
    (["--bearing-model", "finite", "--grid", "big"], "cannot read"),
    (["--bearing-model", "finite", "--condition", "reynolds", "--grooves", "2",
      "--groove-width", "200 deg"], "overlap"),
    (["--bearing-model", "finite", "--condition", "reynolds", "--grooves", "2",
      "--groove-width", "20"], "'20 deg'"),
    (["--bearing-model", "finite", "--grooves", "2"], "--condition reynolds"),
    (["--bearing-model", "finite", "--groove-width", "20 deg"], "need --grooves"),
    (["--bearing-model", "finite", "--feed-pressure", "-1 bar"], "zero or positive"),
    (["--bearing-model", "finite", "--condition", "gumbel", "--grooves", "2"],
     "plain bearing"),
    (["--feed-pressure", "1 bar"], "only go with --bearing-model finite"),
    (["--chart", "chart.txt"], "--chart 'chart.txt'"),
], ids=lambda a: " ".join(a)[:40] if isinstance(a, list) else a)
def test_bad_input_is_one_line_and_exit_2(argv: list[str], message: str,
                                          tmp_path: Path) -> None:
    done = _run(argv, tmp_path)
    assert done.returncode == 2, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1, done.stderr
    assert message in lines[0], done.stderr
    assert "Traceback" not in done.stderr


def test_a_load_beyond_the_film_is_exit_3(tmp_path: Path) -> None:
    """The solver says why it cannot answer: the journal would touch the shell."""
    done = _run(["--bearing-model", "finite", "--load", "100 kN"], tmp_path)
    assert done.returncode == 3
    assert "cannot carry" in done.stderr
    assert "Traceback" not in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1


def _oilwhirl(argv: list[str], cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([*CLI, *argv], capture_output=True, text=True, cwd=cwd,
                          timeout=600, check=False)


def test_each_bearing_of_a_beam_under_what_its_statics_put_on_it(tmp_path: Path) -> None:
    """`oilwhirl bearing` on a beam rotor answered for the paper's 0.78 kg (3.83 N) on
    whichever bearing came first. ``--bearing K`` picks a [[bearing]] table, and its
    default load is what the rotor's equilibrium at that speed puts on it: here the beam
    example with its disc moved off centre, whose two short bearings carry different
    shares; each bearing's load and e/c are the equilibrium's (the short film's closed
    form in both: 1e-9)."""
    from oilwhirl import find_equilibrium  # noqa: PLC0415
    from oilwhirl.model.casefile import load_case  # noqa: PLC0415

    assert _oilwhirl(["init", "--rotor", "beam", "beam.toml"], tmp_path).returncode == 0
    text = (tmp_path / "beam.toml").read_text()
    assert text.count("node = 5 ") == 1
    (tmp_path / "beam.toml").write_text(text.replace("node = 5 ", "node = 3 "))
    equilibrium = find_equilibrium(load_case(str(tmp_path / "beam.toml")), 600.0)
    loads = []
    for k in (0, 1):
        done = _oilwhirl(["bearing", "--speed", "600", "--case", "beam.toml", "--bearing",
                          str(k), "--json"], tmp_path)
        assert done.returncode == 0, done.stderr
        state = json.loads(done.stdout)
        statics = equilibrium.bearings[k]
        assert state["bearing_index"] == k
        assert state["load"] == pytest.approx(float(np.hypot(*statics["load"])), rel=1e-9)
        assert state["eccentricity_ratio"] == pytest.approx(statics["eccentricity_ratio"],
                                                            rel=1e-9)
        loads.append(state["load"])
    assert loads[0] > 1.2 * loads[1]
    for argv, says in ((["--bearing", "2"], "has 2 [[bearing]] tables, 0 to 1"),
                       (["--bearing", "-1"], "expected at least 0")):
        done = _oilwhirl(["bearing", "--speed", "600", "--case", "beam.toml", *argv],
                        tmp_path)
        assert done.returncode == 2
        assert says in done.stderr
        assert "Traceback" not in done.stderr
        assert len(done.stderr.strip().splitlines()) == 1
    done = _oilwhirl(["bearing", "--speed", "600", "--bearing", "1"], tmp_path)
    assert done.returncode == 2
    assert "two identical bearings" in done.stderr
