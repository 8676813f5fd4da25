"""Ctrl-C, one mechanism for every long command (issue 17, item 4): a real SIGINT to a
real process ends it with exit 130 and one line, and what it finished is kept in the
outputs asked for, marked as interrupted. Also the progress lines that a long command
prints when its stderr is not a terminal."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from oilwhirl.interrupt import check_interrupt, deferred_interrupt, interrupt_requested

CLI = [sys.executable, "-m", "oilwhirl"]


def _interrupt_when(argv: list[str], wait_for: str, cwd: Path, *, after: float = 0.0
                    ) -> tuple[int, str, str]:
    """Run the command with its stderr on a pipe and progress lines every 0.05 s, send a
    real SIGINT ``after`` seconds once a stderr line contains ``wait_for``, and return
    the exit status, stderr and stdout."""
    env = dict(os.environ, OILWHIRL_PROGRESS_INTERVAL="0.05")
    proc = subprocess.Popen([*CLI, *argv], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, cwd=cwd, env=env)
    assert proc.stderr is not None
    seen = []
    for line in proc.stderr:
        seen.append(line)
        if wait_for in line:
            break
    assert wait_for in "".join(seen), "".join(seen)
    time.sleep(after)
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=120)
    return proc.returncode, "".join(seen) + stderr, stdout


def _own_lines(stderr: str) -> list[str]:
    """stderr without the progress and compile lines."""
    return [line for line in stderr.splitlines()
            if line.strip() and not line.startswith("oilwhirl: ")]


@pytest.mark.slow
@pytest.mark.parametrize(("argv", "wait_for"), [
    (["continue", "--speed-min", "300", "--speed-max", "1000"], "continuing"),
    (["continue", "--speed-min", "300", "--speed-max", "1000", "--switch"], "continuing"),
    (["continue", "--speed-min", "300", "--speed-max", "3000", "--orbit", "whirl"],
     "following the cycle"),
    (["boundary", "--x", "speed", "--x-range", "300:1500", "--y",
      "rotor.unbalance_eccentricity", "--y-range", "1 um:20 um"], "tracing"),
], ids=["forced", "switch", "whirl", "boundary"])
def test_ctrl_c_keeps_the_branch(argv: list[str], wait_for: str, tmp_path: Path) -> None:
    """The branch (or the curves) finished before Ctrl-C is printed as JSON marked
    interrupted and drawn, with exit 130 and one line saying what was kept."""
    figure = tmp_path / "partial.png"
    status, stderr, stdout = _interrupt_when([*argv, "--json", "--plot", str(figure)],
                                             wait_for, tmp_path)
    assert status == 130, stderr
    assert "Traceback" not in stderr
    assert "SystemError" not in stderr
    lines = _own_lines(stderr)
    assert len(lines) == 1, lines
    assert "interrupted" in lines[0]
    assert str(figure) in lines[0]
    report = json.loads(stdout)
    assert report["status"] == "interrupted"
    assert report["complete"] is False
    assert figure.stat().st_size > 10_000


@pytest.mark.slow
@pytest.mark.parametrize("argv", [["floquet", "--speed", "733", "--segments", "64"],
                                  ["hopf"]], ids=["floquet", "hopf"])
@pytest.mark.parametrize("delay", [0.8, 1.2, 1.6])
def test_ctrl_c_at_any_moment_of_a_short_command(argv: list[str], delay: float,
                                                 tmp_path: Path) -> None:
    """Wherever the SIGINT lands (imports, numba's cache, a shooting, the output), the
    command ends with exit 130 and one line, or, if it had finished, with its result:
    never a traceback (the SystemError numba raised before) nor death by signal."""
    proc = subprocess.Popen([*CLI, *argv, "--json"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, cwd=tmp_path)
    time.sleep(delay)
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=120)
    assert "Traceback" not in stderr, stderr
    assert proc.returncode in (0, 130), (proc.returncode, stderr)
    if proc.returncode == 130:
        assert _own_lines(stderr) == [f"oilwhirl {argv[0]}: interrupted"], stderr
    else:
        assert {"floquet": "multipliers", "hopf": "hopf_speed"}[argv[0]] in json.loads(stdout)


@pytest.mark.slow
def test_ctrl_c_in_the_paper_keeps_the_finished_figures(tmp_path: Path) -> None:
    """`oilwhirl paper` stops after the figure being drawn; summary.json says which
    figures were finished and that the run was interrupted."""
    out = tmp_path / "paper"
    status, stderr, _ = _interrupt_when(["paper", "--quick", "--out", str(out)],
                                        "wrote fig15", tmp_path)
    assert status == 130, stderr
    assert "Traceback" not in stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "interrupted"
    assert summary["complete"] is False
    assert summary["figures"][:2] == ["fig04_equilibrium.png", "fig15_eigenvalues.png"]
    for name in summary["figures"]:
        assert (out / name).stat().st_size > 10_000
    assert "figures finished are kept" in _own_lines(stderr)[-1]


@pytest.mark.slow
def test_progress_lines_without_a_terminal(tmp_path: Path) -> None:
    """A long command in a batch job prints a progress line every few seconds (here
    every 0.05 s) on stderr, and its JSON on stdout stays clean."""
    env = dict(os.environ, OILWHIRL_PROGRESS_INTERVAL="0.05")
    done = subprocess.run([*CLI, "continue", "--speed-min", "300", "--speed-max", "700",
                           "--json"], capture_output=True, text=True, env=env, cwd=tmp_path,
                          timeout=300, check=False)
    assert done.returncode == 0, done.stderr
    progress = [line for line in done.stderr.splitlines()
                if line.startswith("oilwhirl: continuing")]
    assert progress
    assert "rad/s" in progress[0]
    assert "elapsed" in progress[0]
    assert json.loads(done.stdout)["complete"] is True


def _press_ctrl_c() -> None:
    os.kill(os.getpid(), signal.SIGINT)
    time.sleep(0.01)  # the interpreter runs the handler here


def test_regions_nest_and_share_one_flag() -> None:
    """A real SIGINT to this process inside nested regions sets the one flag that both
    see; a second raises KeyboardInterrupt at once; the handler is restored after."""
    before = signal.getsignal(signal.SIGINT)
    with deferred_interrupt() as outer:
        with deferred_interrupt() as inner:
            assert inner is outer
            _press_ctrl_c()
            assert inner.requested
            assert interrupt_requested()
            with pytest.raises(KeyboardInterrupt):
                check_interrupt()
            with pytest.raises(KeyboardInterrupt):
                _press_ctrl_c()  # the second press
        assert outer.requested
    assert signal.getsignal(signal.SIGINT) is before
    assert not interrupt_requested()
    check_interrupt()  # outside a region: nothing pending, nothing raised


def test_a_ctrl_c_inside_an_extension_modules_import_is_an_interrupt(capsys) -> None:  # type: ignore[no-untyped-def]
    """A SIGINT that lands while CPython initialises an extension module (matplotlib's
    ``_image``, first imported when ``bearing --chart`` draws) surfaces as ``ImportError:
    initialization failed`` caused by the KeyboardInterrupt: CI's fresh clone met it in
    ``test_jfo.py``'s real-SIGINT test (a traceback, exit 1). The command reports it as
    the interrupt it is, one line, exit 130; an ImportError of its own stays an error."""
    import argparse  # noqa: PLC0415

    from oilwhirl.cli import _run  # noqa: PLC0415

    def interrupted_import(_args: argparse.Namespace) -> int:
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt as exc:
            raise ImportError("initialization failed") from exc

    def broken_import(_args: argparse.Namespace) -> int:
        raise ImportError("no module named nowhere")

    args = argparse.Namespace(command="bearing", handler=interrupted_import)
    assert _run(args) == 130
    assert capsys.readouterr().err == "oilwhirl bearing: interrupted\n"
    with pytest.raises(ImportError, match="nowhere"):
        _run(argparse.Namespace(command="bearing", handler=broken_import))


_CAUGHT_IN_EVAL = '''
import ctypes, sys
import oilwhirl.cli.floquet_command as command

def interrupted(args):
    exec("raise KeyboardInterrupt")  # as numba's import does in namedtuple's eval

command._cmd_floquet = interrupted
from oilwhirl.cli import main

sys.argv = ["oilwhirl", "floquet", "--speed", "733"]
status = main()
flag = ctypes.c_int.in_dll(ctypes.pythonapi, "_Py_UnhandledKeyboardInterrupt").value
print(f"unhandled flag {flag}", file=sys.stderr)
sys.exit(status)
'''


def test_an_interrupt_caught_after_it_left_an_eval_exits_130(tmp_path: Path) -> None:
    """A Ctrl-C 0.5 s into `python -m oilwhirl floquet` lands in numba's import, inside
    the ``eval`` of ``collections.namedtuple``; oilwhirl catches it and returns 130, but
    CPython 3.11 had marked the interrupt unhandled as it left the eval and, under -m,
    killed itself with SIGINT at exit (status -2, 5 of 12 tries at 0.5-0.55 s). main()
    now clears that mark: the program run as a module, its handler interrupted inside
    an exec of a string, ends with the mark cleared and exit 130."""
    (tmp_path / "caught_in_eval.py").write_text(_CAUGHT_IN_EVAL)
    run = subprocess.run([sys.executable, "-m", "caught_in_eval"], cwd=tmp_path, text=True,
                         capture_output=True, timeout=120, check=False)
    assert run.returncode == 130, (run.returncode, run.stderr)
    assert run.stderr.splitlines() == ["oilwhirl floquet: interrupted",
                                       "unhandled flag 0"], run.stderr


def _alive(pid: int) -> bool:
    """Whether ``pid`` is a process that still runs (a zombie waiting to be reaped by
    whoever adopted it does not)."""
    try:
        with open(f"/proc/{pid}/stat", encoding="ascii") as fh:
            return fh.read().rsplit(")", 1)[1].split()[0] != "Z"
    except FileNotFoundError:
        return False


_SLOW_NODES = """
import sys, time
from oilwhirl.films.table_cache import each_node

def node(v):
    if v == 0.0:
        print("started", flush=True)
    time.sleep(60.0)
    return v

each_node(node, [0.0, 1.0, 2.0, 3.0])
"""


@pytest.mark.skipif(sys.platform != "linux" or len(os.sched_getaffinity(0)) < 2,
                    reason="forked table workers: Linux with two cores")
def test_a_table_builder_killed_outright_leaves_no_worker(tmp_path: Path) -> None:
    """A command killed by SIGKILL (kill -9, the OOM killer, a scheduler's time limit)
    while its forked workers build a table: they held both ends of the pool's pipes and
    waited for work forever (two of 90 MB each, minutes later); now they end with it."""
    proc = subprocess.Popen([sys.executable, "-c", _SLOW_NODES], stdout=subprocess.PIPE,
                            text=True, cwd=tmp_path)
    assert proc.stdout is not None
    assert proc.stdout.readline().strip() == "started"
    with open(f"/proc/{proc.pid}/task/{proc.pid}/children", encoding="ascii") as fh:
        workers = [int(p) for p in fh.read().split()]
    assert len(workers) >= 2
    proc.kill()
    proc.wait(timeout=10)
    deadline = time.monotonic() + 10.0
    while any(_alive(p) for p in workers) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not any(_alive(p) for p in workers)
