"""Figures drawn in a second process (``oilwhirl.report.figure_writer``), in a real
process of their own: under pytest-xdist the test process has threads, where the writer
rightly draws in-process instead of forking."""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

SCRIPT = textwrap.dedent("""
    import json, sys
    from pathlib import Path
    import numpy as np
    from matplotlib.ticker import FuncFormatter
    from oilwhirl.report.figure_writer import FigureWriter
    from oilwhirl.report.style import new_figure, save_figure

    out = Path(sys.argv[1])

    def figure(k, unpicklable=False):
        fig = new_figure(4, 3)
        ax = fig.subplots()
        t = np.linspace(0.0, 1.0, 2000)
        ax.plot(t, np.sin(2 * np.pi * (k + 1) * t))
        ax.set_xlabel("t [s]")
        ax.set_ylabel("y [m]")
        if unpicklable:
            ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _p: f"{v:g}"))
        return fig

    order = []
    writer = FigureWriter(order.append)
    background = writer._pool is not None
    for k in range(4):
        writer.submit(figure(k, unpicklable=k == 2), out / f"f{k}.png", f"f{k}.png")
    writer.close()
    for k in range(4):  # the same bytes as drawing here
        save_figure(figure(k, unpicklable=k == 2), out / f"here{k}.png")
    failed = FigureWriter(order.append)
    failed.submit(figure(0), out / "missing" / "x.png", "x.png")
    try:
        failed.close()
        error = None
    except OSError as exc:
        error = type(exc).__name__
    print(json.dumps({"background": background, "order": order, "error": error}))
""")


@pytest.mark.slow
def test_figures_written_in_the_background_are_the_same_and_in_order(tmp_path: Path) -> None:
    """Forked from a single-threaded process, the worker writes each figure with the same
    bytes as drawing it here, the names come back in submission order, a figure that
    cannot be pickled (a lambda formatter) is drawn here in its turn, and a figure the
    worker cannot write raises the worker's error when the writer is closed."""
    done = subprocess.run([sys.executable, "-c", SCRIPT, str(tmp_path)], capture_output=True,
                          text=True, check=False, timeout=300)
    assert done.returncode == 0, done.stderr
    report = json.loads(done.stdout.strip().splitlines()[-1])
    assert report["background"] is (sys.platform == "linux")
    assert report["order"] == ["f0.png", "f1.png", "f2.png", "f3.png"]
    for k in range(4):
        assert (tmp_path / f"f{k}.png").read_bytes() == (tmp_path / f"here{k}.png").read_bytes()
    assert report["error"] == "FileNotFoundError"
    assert not (tmp_path / "missing").exists()
