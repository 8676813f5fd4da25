"""What the command line promises, met as a user meets it (a real process): a bad input is
refused before any heavy library loads, the exit status and the JSON always agree, an
option a command would ignore is refused, and a search that finds nothing is an answer."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

CLI = [sys.executable, "-m", "oilwhirl"]

LOADED = """
import sys
from oilwhirl.cli import main
try:
    status = main({argv!r})
except SystemExit as exc:
    status = exc.code
heavy = sorted(m for m in ("numba", "scipy", "pint", "matplotlib", "xarray", "numpy")
               if m in sys.modules)
print(status, ",".join(heavy))
"""


def _run(argv: list[str], cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([*CLI, *argv], capture_output=True, text=True, cwd=cwd,
                          timeout=600, check=False)


@pytest.mark.parametrize("argv", [
    ["--help"],
    ["continue", "--help"],
    ["equilibrium", "--speed", "fast"],
    ["equilibrium", "--speed", "3000 rpm", "--kd", "10 kg", "--control", "pd"],
    ["floquet", "--speed", "0 rpm"],
    ["stability", "--speed-min", "300", "--speed-max", "200"],
    ["continue", "--speed-min", "300", "--speed-max", "1000", "--orbit", "whirl",
     "--switch"],
    ["boundary", "--x", "control.kp", "--x-range", "0:5", "--y", "bearing.model",
     "--y-range", "1:2"],
    ["simulate", "--speed", "300", "--t-end", "1", "--out", "."],
    ["bearing", "--help"],
    ["bearing", "--speed", "314", "--bearing-model", "finite", "--grid", "10x4"],
    ["bearing", "--speed", "314", "--bearing-model", "finite", "--grooves", "2",
     "--groove-width", "200 deg"],
], ids=lambda a: " ".join(a)[:40])
def test_a_bad_input_loads_no_heavy_library(argv: list[str], tmp_path: Path) -> None:
    """Help and every refusal (exit 0 or 2) come before numba, scipy, pint, matplotlib
    or numpy is imported: what made `--help` take 2 s and an error 3 s (issue 20)."""
    done = subprocess.run([sys.executable, "-c", LOADED.format(argv=argv)],
                          capture_output=True, text=True, cwd=tmp_path, timeout=120,
                          check=False)
    status, heavy = done.stdout.split("\n")[-2].split(" ", 1) if " " in done.stdout else (
        done.stdout.strip(), "")
    assert status in ("0", "2"), done.stderr
    assert heavy == "", f"{argv}: loaded {heavy}"


@pytest.mark.parametrize(("argv", "message"), [
    (["continue", "--speed-min", "300", "--speed-max", "1000", "--max-eccentricity",
      "0.9"], "--max-eccentricity applies to --orbit whirl"),
    (["continue", "--speed-min", "300", "--speed-max", "1000", "--orbit", "whirl",
      "--switch"], "--switch applies to --orbit forced"),
    (["floquet", "--speed", "0"], "expected a positive speed"),
    (["hopf", "--speed-min", "0"], "expected a positive speed"),
    (["simulate", "--speed", "300", "--t-end", "1", "--out", "."], "is a directory"),
    (["runup", "--speed-min", "300", "--speed-max", "1500", "--rate", "50", "--keep",
      "bins", "--out", "r.npz"], "--keep bins keeps no history to write"),
    (["sweep", "s.toml", "--out", "d.nc"], "--out 'd.nc' is a directory"),
    (["boundary", "--x", "speed", "--x-range", "300:1500", "--y", "control.kp",
      "--y-range", "0:5", "--speed", "700"], "the speed is an axis"),
    (["sweep", "s.toml", "--out", "r.nc", "--scheduler", "foo"],
     "expected a Dask scheduler address"),
    # Issue 17, item 5: a bare number is SI, so values typed in the wrong unit are caught
    # by a plausible range relative to the case, and the message names the unit assumed.
    (["equilibrium", "--speed", "300000"], "beyond the 500 m/s of any plain journal"),
    (["boundary", "--x", "speed", "--x-range", "300:1500", "--y",
      "rotor.unbalance_eccentricity", "--y-range", "1:30"],
     "radial clearances (4.05e-05 m); more than 100"),
])
def test_refusals_are_one_line_and_exit_2(argv: list[str], message: str,
                                          tmp_path: Path) -> None:
    (tmp_path / "d.nc").mkdir()  # an output path that is a directory
    done = _run(argv, tmp_path)
    assert done.returncode == 2, done.stderr
    assert message in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1, done.stderr


def test_paper_quick_never_replaces_a_full_run(tmp_path: Path) -> None:
    """A folder that a full `oilwhirl paper` wrote is refused to `--quick` unless
    `--force`; the check comes before any work."""
    out = tmp_path / "paper"
    out.mkdir()
    (out / ".oilwhirl-paper").write_text(json.dumps({"generator": "oilwhirl paper",
                                                     "quick": False}))
    (out / "fig04_equilibrium.png").write_bytes(b"a full run's figure")
    done = _run(["paper", "--quick", "--out", str(out)], tmp_path)
    assert done.returncode == 2
    assert "holds a full run" in done.stderr
    assert (out / "fig04_equilibrium.png").read_bytes() == b"a full run's figure"


@pytest.mark.slow
def test_no_hopf_point_in_the_range_is_an_answer(tmp_path: Path) -> None:
    """The paper's rotor is stable up to 1359 rad/s (its linear threshold, eq. (20)), so
    there is no Hopf point below 1000 rad/s: exit 0, `hopf_speed` null and why."""
    done = _run(["hopf", "--speed-max", "1000", "--json"], tmp_path)
    assert done.returncode == 0, done.stderr
    report = json.loads(done.stdout)
    assert report["hopf_speed"] is None
    assert report["status"] == "not_found"
    assert "stays stable up to 1000" in report["message"]


@pytest.mark.slow
@pytest.mark.parametrize("argv", [
    ["--switch", "--control", "pd", "--kp", "5", "--kd", "1"],
    ["--max-points", "6"],
], ids=["pd-switch", "point-limit"])
def test_exit_status_and_json_agree(argv: list[str], tmp_path: Path) -> None:
    """Exit 0 exactly when the JSON says complete, 3 with the JSON's status otherwise; a
    branch stopped by --max-points says point_limit (issue 17, item 2)."""
    done = _run(["continue", "--speed-min", "300", "--speed-max", "1000", "--json", *argv],
                tmp_path)
    report = json.loads(done.stdout)
    assert report["complete"] is (report["status"] == "ok")
    assert done.returncode == (0 if report["complete"] else 3), done.stderr
    if "--max-points" in argv:
        assert report["status"] == "point_limit"
        assert len(report["speeds"]) == 6
        assert "stopped after 6 points" in done.stderr


def test_a_clearance_typed_in_metres_is_refused(tmp_path: Path) -> None:
    """`radial_clearance = 40` in a case file is 40 m (bare numbers are SI): refused with
    c/R and the unit assumed, instead of computing a rotor in a 40 m gap."""
    case = tmp_path / "c.toml"
    case.write_text("[bearing]\nradial_clearance = 40\n")
    done = _run(["equilibrium", "--speed", "300", "--case", str(case)], tmp_path)
    assert done.returncode == 2
    assert "c/R = 2.67e+03" in done.stderr
    assert "bare numbers are SI: m" in done.stderr


@pytest.mark.slow
@pytest.mark.parametrize("argv", [
    ["floquet", "--speed", "733"],
    ["hopf"],
    ["continue", "--speed-min", "600", "--speed-max", "800"],
    ["boundary", "--x", "speed", "--x-range", "600:800", "--y",
     "rotor.unbalance_eccentricity", "--y-range", "10 um:20 um", "--curves", "forced"],
], ids=lambda a: a[0])
def test_results_are_saved_as_json_and_netcdf(argv: list[str], tmp_path: Path) -> None:
    """Issue 17, item 6: floquet, hopf, continue and boundary save their result with
    --out: the JSON file is the --json object, and the NetCDF file holds the same numbers
    (the per-point arrays as variables, the scalars as attributes); floquet and continue
    name the station whose orbit they measure ("journal" on the paper's rotor)."""
    import xarray as xr  # noqa: PLC0415

    printed = _run([*argv, "--json", "--out", str(tmp_path / "r.json")], tmp_path)
    assert printed.returncode == 0, printed.stderr
    report = json.loads(printed.stdout)
    assert report["out"] == [str(tmp_path / "r.json")]
    assert json.loads((tmp_path / "r.json").read_text()) == report
    nc = _run([*argv, "--out", str(tmp_path / "r.nc")], tmp_path)
    assert nc.returncode == 0, nc.stderr
    assert f"result saved to {tmp_path / 'r.nc'}" in nc.stdout
    ds = xr.load_dataset(tmp_path / "r.nc", engine="scipy")
    if "speeds" in report:
        np.testing.assert_array_equal(ds["speeds"].values, report["speeds"])
    for key in ("speed", "hopf_speed", "max_multiplier_modulus", "status", "station"):
        if report.get(key) is not None and not isinstance(report[key], list):
            assert ds.attrs[key] == report[key]
    if argv[0] in ("floquet", "continue"):
        assert report["station"] == "journal"
    again = _run([*argv, "--out", str(tmp_path / "r.nc")], tmp_path)
    assert again.returncode == 2
    assert "use --force" in again.stderr


def test_plot_names_what_a_file_is_not(tmp_path: Path) -> None:
    """`oilwhirl plot` on a file that is not NetCDF says so (it suggested installing
    netcdf4), and on a directory says that."""
    text = tmp_path / "notes.nc"
    text.write_text("not a dataset\n")
    done = _run(["plot", str(text)], tmp_path)
    assert done.returncode == 2
    assert "is not a NetCDF file; oilwhirl sweep writes its results as NetCDF 3" in done.stderr
    assert "netcdf4" not in done.stderr
    done = _run(["plot", str(tmp_path)], tmp_path)
    assert done.returncode == 2
    assert "is a directory, not a results file" in done.stderr


@pytest.mark.slow
def test_a_plot_directory_gets_named_figures(tmp_path: Path) -> None:
    """`--plot DIR/` writes DIR/<name>_<figure>.png, not DIR/_<figure>.png."""
    study = tmp_path / "s.toml"
    study.write_text('analysis = "floquet"\n[grid]\n"speed" = [400, 500]\n')
    (tmp_path / "figs").mkdir()
    done = _run(["sweep", str(study), "--out", str(tmp_path / "r.nc"), "--plot", "figs/"],
                tmp_path)
    assert done.returncode == 0, done.stderr
    names = sorted(p.name for p in (tmp_path / "figs").iterdir())
    assert names
    assert all(n.startswith("r_") for n in names), names


@pytest.mark.slow
def test_hopf_draws_its_point(tmp_path: Path) -> None:
    """Issue 17, item 6: `hopf --plot` draws the growth rate through zero and the
    normal form's cycles; with no Hopf point in the range nothing is drawn."""
    done = _run(["hopf", "--json", "--plot", str(tmp_path / "h.png")], tmp_path)
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["figures"] == [str(tmp_path / "h.png")]
    assert (tmp_path / "h.png").stat().st_size > 20_000
    none = _run(["hopf", "--json", "--speed-max", "1000", "--plot", str(tmp_path / "n.png")],
                tmp_path)
    assert json.loads(none.stdout)["figures"] == []
    assert not (tmp_path / "n.png").exists()
