"""``oilwhirl paper``: the whole paper end to end (quick version) and its file contract."""

from __future__ import annotations

import json

import numpy as np
import pytest

from oilwhirl import find_equilibrium, paper_case
from oilwhirl.cli import main
from oilwhirl.report.paper import FIGURES, MARKER
from oilwhirl.report.paper_whip import WHIP_FIGURES


def _run(capsys, *argv: str):  # type: ignore[no-untyped-def]
    try:
        code = main(list(argv))
    except SystemExit as exc:
        code = int(exc.code or 0)
    return code, *capsys.readouterr()


@pytest.mark.slow
def test_paper_quick_end_to_end(capsys, tmp_path) -> None:  # type: ignore[no-untyped-def]
    out = tmp_path / "paper"
    code, text, err = _run(capsys, "paper", "--quick", "--out", str(out))
    assert code == 0, err
    for name in FIGURES:
        data = (out / name).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n", name
        assert len(data) > 20_000, name
    assert "wrote fig04_equilibrium.png" in err  # progress display
    summary = json.loads((out / "summary.json").read_text())
    assert summary["quick"] is True
    for dist in ("oilwhirl", "numpy", "scipy", "numba", "matplotlib", "pint", "python"):
        assert dist in summary["versions"]
    rows = {r["source"]: r for r in summary["comparison"]}
    assert rows["Section 5, Fig. 15b"]["verdict"] == "agrees"
    assert rows["Section 5, Fig. 15a"]["verdict"] == "agrees"
    assert rows["Section 5, Fig. 16b"]["verdict"] == "agrees"
    assert all(r["source"] for r in summary["comparison"])
    assert len(summary["comparison"]) >= 10
    md = (out / "report.md").read_text()
    for name in FIGURES:
        assert f"]({name})" in md
    assert "1108" in md
    assert "1359" in md
    html = (out / "report.html").read_text()
    assert html.count("data:image/png;base64,") == len(FIGURES)
    # issue 7, item 6: what the report says
    assert "<em>Reducing excessive vibration" in html
    assert "*Reducing" not in html
    assert "QUICK RUN" in md.splitlines()[0]
    assert "(quick run)" in html
    assert "PHYSICS.md" not in md  # users of the package do not have it
    assert "last quarter of the time after the switch-off" in md
    eps = summary["numbers"]["equilibrium"]["eccentricity_ratio"]
    for w in ("314", "733"):  # exact Newton solutions, not a grid interpolation
        assert eps[w] == find_equilibrium(paper_case(), float(w)).eccentricity_ratio
    assert eps["314"] == pytest.approx(0.1213, abs=5e-5)  # PHYSICS.md check value
    # beyond the paper: the unbalance response loses stability between the paper's two
    # transient speeds (stable at 314, period-doubled at 733; test_floquet.py checks it
    # by direct integration)
    assert 314 < summary["numbers"]["floquet"]["period_doubling_speed"] < 733
    assert "Beyond the paper" in md
    # beyond the paper: run-up and run-down (issue 9). Uncontrolled, the half-frequency
    # vibration appears above the Floquet loss of stability (the ramp's growth lag) and
    # stays on the way down; under the PD law the journal is quiet but the film whirls
    # above the PD law's own loss of stability.
    numbers = summary["numbers"]
    runup, floq = numbers["runup"], numbers["floquet"]
    assert floq["period_doubling_speed"] < runup["uncontrolled"]["onset_speed"] < 1000
    assert runup["uncontrolled"]["offset_speed"] is None
    assert runup["slow"]["onset_speed"] < runup["uncontrolled"]["onset_speed"]
    assert runup["pd"]["onset_speed"] is None
    assert 733 < floq["period_doubling_speed_pd"] < 850
    assert floq["period_doubling_speed_pd"] < runup["pd"]["film_onset_speed"]
    assert runup["pd"]["max_eccentricity_ratio"] > 0.5
    assert "run-up and run-down" in md
    below = rows["Section 5, last paragraph"]
    assert below["verdict"] == "agrees in kind, far larger than stated"
    assert "src=\"fig" not in html  # self-contained
    assert not list(out.glob(".*.tmp"))
    assert "agrees" in text
    # an earlier output directory is overwritten without --force; --flexible adds the
    # oil-whip section: its figures, and the run-up's onset and lock-in against the
    # two references it does not come from (tests/test_beam.py checks the same run-up)
    code, _, err = _run(capsys, "paper", "--quick", "--flexible", "--out", str(out))
    assert code == 0, err
    summary = json.loads((out / "summary.json").read_text())
    assert set(WHIP_FIGURES) <= set(summary["figures"])
    assert summary["settings"]["flexible"] is True
    for name in WHIP_FIGURES:
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", name
    whip = summary["numbers"]["flexible_rotor"]
    assert whip["hopf_speed"] < whip["onset_speed"] < 1150.0
    assert 0.47 < whip["onset_ratio"] < 0.53
    assert whip["locked_frequency"] == pytest.approx(whip["bending_frequency_pinned"],
                                                     rel=0.03)
    assert whip["ratio_at_top_speed"] < 0.43
    md = (out / "report.md").read_text()
    assert "oil whip on a flexible rotor" in md
    assert "](whip_frequency.png)" in md


def test_paper_refuses_a_foreign_directory(capsys, tmp_path) -> None:  # type: ignore[no-untyped-def]
    (tmp_path / "thesis.tex").write_text("precious")
    code, _out, err = _run(capsys, "paper", "--quick", "--out", str(tmp_path))
    assert code == 2
    assert "not earlier oilwhirl paper output" in err
    assert len(err.strip().splitlines()) == 1
    assert not (tmp_path / MARKER).exists()


@pytest.mark.parametrize("bad", ["/nonexistent-dir/paper"])
def test_paper_bad_out(capsys, bad) -> None:  # type: ignore[no-untyped-def]
    code, _, err = _run(capsys, "paper", "--quick", "--out", bad)
    assert code == 2
    assert "does not exist" in err


@pytest.mark.slow
def test_the_finite_film_section_reports_what_the_analyses_find(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """``oilwhirl paper --finite-film`` (issue 19, item 7): the paper's rotor at its own
    L/D in four films. Its numbers are those of the analyses run on their own (the Hopf
    points, the unbalance response's first loss of stability: the short film's period
    doubling at 687.30 rad/s, test_floquet's), its figure is written and its text and
    table say what the numbers say."""
    from dataclasses import replace  # noqa: PLC0415

    from oilwhirl import continue_periodic, hopf_point  # noqa: PLC0415
    from oilwhirl.report.document import to_markdown  # noqa: PLC0415
    from oilwhirl.report.paper_finite import (  # noqa: PLC0415
        FILMS,
        FINITE_FIGURES,
        finite_blocks,
        finite_numbers,
    )
    from oilwhirl.report.style import save_figure  # noqa: PLC0415

    figures = {}
    numbers = finite_numbers(figures.__setitem__, lambda _msg: None)
    assert set(figures) == set(FINITE_FIGURES)
    save_figure(figures["finite_film_stability.png"], tmp_path / "f.png")
    assert (tmp_path / "f.png").stat().st_size > 20_000
    rows = {r["film"]: r for r in numbers["films"]}
    assert list(rows) == list(FILMS)
    case = paper_case()
    for label, changes in FILMS.items():
        film = replace(case, bearing=replace(case.bearing, **changes))
        assert rows[label]["hopf_speed"] == pytest.approx(hopf_point(film).hopf_speed,
                                                          rel=1e-12)
    short = rows["short pi-film (the paper's)"]
    assert short["response_loses_stability_at"] == pytest.approx(687.304, abs=2e-3)
    assert short["response_bifurcation"] == "period_doubling"
    reynolds = rows["finite, Reynolds condition"]
    branch = continue_periodic(replace(case, bearing=replace(case.bearing, model="finite",
                                                             cavitation="reynolds")),
                               300.0, reynolds["response_followed_to"])
    assert reynolds["response_loses_stability_at"] is None
    assert bool(np.all(branch.stable))
    text = to_markdown(finite_blocks(numbers))
    assert "stays stable past it" in text
    assert "687.3 rad/s (period doubling; +0 %)" in text
