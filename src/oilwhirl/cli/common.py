"""What the commands share: exit statuses, the one-line-error parser, the argument types
that read quantities with units, the option groups (case and control, output, speed
range), the case the options describe, JSON output and the progress bar."""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any, NoReturn

from oilwhirl.errors import InputError
from oilwhirl.films import CLOSED_FORM_MODELS, FILM_MODEL_DOCS, FILM_MODELS
from oilwhirl.model.case import (
    CONTROL_LAWS,
    MAX_SURFACE_SPEED,
    Case,
    Controller,
    paper_case,
)
from oilwhirl.model.casefile import load_case
from oilwhirl.model.options import check_tolerance
from oilwhirl.model.units import parse_quantity
from oilwhirl.results.paths import check_output_path, check_writable_dir

if TYPE_CHECKING:
    import numpy as np

EXIT_OK = 0
EXIT_USAGE = 2
EXIT_FAILED = 3  # the analysis ran but could not finish (contact, no equilibrium)
EXIT_INTERRUPTED = 130  # Ctrl-C; a transient keeps and writes what it finished


class Parser(argparse.ArgumentParser):
    """argparse that reports a usage error in one line, not a usage block, and reads
    ``-1e-6`` as a (negative) number, not as an option, so that its check can say why
    it is refused."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message} (see '{self.prog} --help')\n")


def quantity(kind: str, name: str) -> Callable[[str], float]:
    def convert(text: str) -> float:
        try:
            return parse_quantity(text, kind, name)
        except InputError as exc:
            raise argparse.ArgumentTypeError(str(exc).split(": ", 1)[-1]) from None

    convert.__name__ = name  # argparse names the type in its messages
    return convert


def window(text: str) -> tuple[float, float]:
    parts = text.split(":")
    expected = "expected A:B with two times, e.g. 5:10 or '5 s:10 s'"
    if len(parts) != 2:
        raise argparse.ArgumentTypeError(f"{expected}, got {text!r}")
    try:
        a, b = (parse_quantity(x, "time", "window") for x in parts)
    except InputError:
        bad = next(x for x in parts if not is_time(x))
        raise argparse.ArgumentTypeError(f"{bad.strip()!r} in {text!r} is not a time; "
                                         f"{expected}") from None
    if not b > a:
        raise argparse.ArgumentTypeError(f"window {text!r} is empty: A must be less than B")
    return a, b


def is_time(text: str) -> bool:
    try:
        parse_quantity(text, "time", "window")
    except InputError:
        return False
    return True


def tolerance(name: str) -> Callable[[str], float]:
    def convert(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number such as 1e-7, got {text!r}"
                                             ) from None
        try:
            return check_tolerance(name, value)
        except InputError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    convert.__name__ = name
    return convert


def _unit_interval(text: str, what: str, example: str, *, include_one: bool) -> float:
    """A number in (0, 1] (or (0, 1) without ``include_one``), else an argparse error."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected {example}, got {text!r}") from None
    if not (0.0 < value <= 1.0 if include_one else 0.0 < value < 1.0):
        interval = "(0, 1]" if include_one else "(0, 1)"
        raise argparse.ArgumentTypeError(f"expected {what} in {interval}, got {text!r}")
    return value


def contact_ratio(text: str) -> float:
    return _unit_interval(text, "an eccentricity ratio", "a number such as 0.95",
                          include_one=True)


def clearance_fraction(text: str) -> float:
    return _unit_interval(text, "a fraction of the clearance",
                          "a fraction of the clearance such as 0.05", include_one=False)


def count(minimum: int) -> Callable[[str], int]:
    def convert(text: str) -> int:
        try:
            n = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}"
                                             ) from None
        if n < minimum:
            raise argparse.ArgumentTypeError(f"expected at least {minimum}, got {n}")
        return n

    convert.__name__ = "count"
    return convert


def positive(kind: str, name: str, what: str = "value") -> Callable[[str], float]:
    base = quantity(kind, name)

    def convert(text: str) -> float:
        v = base(text)
        if not v > 0:
            raise argparse.ArgumentTypeError(f"expected a positive {what}, got {text!r}")
        return v

    convert.__name__ = name
    return convert


SPEED = positive("angular_speed", "speed", "speed")  # no analysis has a rotor at rest
POSITIVE_TIME = positive("time", "time")
TIME_VALUE = quantity("time", "time")
GAIN = quantity("dimensionless", "kp")
TIME = quantity("time", "kd")


def add_speed(p: argparse.ArgumentParser) -> None:
    """The one-speed option of equilibrium, linearize and simulate."""
    p.add_argument("--speed", type=SPEED, required=True, metavar="W",
                   help="rotor speed: rad/s, or with a unit ('3000 rpm')")


def add_case_options(p: argparse.ArgumentParser, *, gains: bool = True) -> None:
    """``--case``, ``--bearing-model`` and, with ``gains``, the control overrides."""
    g = p.add_argument_group("case")
    g.add_argument("--case", metavar="FILE", help="TOML case file (default: the paper's rotor)")
    g.add_argument("--bearing-model", choices=FILM_MODELS,
                   help="film model, overriding the case file's [bearing] model: "
                   + "; ".join(f"{n} = {FILM_MODEL_DOCS[n]}" for n in FILM_MODELS))
    if gains:
        g.add_argument("--control", choices=CONTROL_LAWS,
                       help="shell law, overriding the case file's")
        g.add_argument("--kp", type=GAIN, metavar="K", help="proportional gain (plain number)")
        g.add_argument("--kd", type=TIME, metavar="SECONDS",
                       help="derivative gain, e.g. 1, '10 ms'")


def add_output_options(p: argparse.ArgumentParser, *, plot: bool = False,
                       out: bool = False) -> None:
    p.add_argument("--json", action="store_true", help="print one JSON object (SI units)")
    if plot:
        p.add_argument("--plot", metavar="FILE.png", help="write the figure to this file")
    if out:
        p.add_argument("--out", metavar="FILE.json|FILE.nc",
                       help="save the result: JSON (the --json object) or NetCDF (the same, "
                       "as an xarray Dataset)")
        p.add_argument("--force", action="store_true", help="overwrite an existing --out")


def result_out(args: argparse.Namespace) -> Path | None:
    """The checked ``--out`` of a command that saves its result, before any work."""
    if getattr(args, "out", None) is None:
        return None
    return check_output_path(args.out, force=args.force, suffixes=(".json", ".nc"))


def save_result(report: dict[str, Any], out: Path | None, title: str, *,
                announce: bool) -> None:
    """Write ``report`` to ``--out`` (JSON or NetCDF) and list it under ``"out"``; with
    ``announce`` (not under ``--json``) say so on stdout."""
    report["out"] = [] if out is None else [str(out)]
    if out is not None:
        from oilwhirl.results.files import write_report  # noqa: PLC0415

        write_report(report, out, title)
        if announce:
            print(f"result saved to {out}")


def add_range(p: argparse.ArgumentParser, lo: float | None, hi: float | None,
               points: int) -> None:
    p.add_argument("--speed-min", type=SPEED, required=lo is None, default=lo, metavar="A",
                   help="lowest speed (rad/s, or with a unit: '1000 rpm')"
                   + (f"; default {lo:g} rad/s" if lo else ""))
    p.add_argument("--speed-max", type=SPEED, required=hi is None, default=hi, metavar="B",
                   help="highest speed" + (f"; default {hi:g} rad/s" if hi else ""))
    p.add_argument("--points", type=count(2), default=points, metavar="N",
                   help=f"speeds in the grid (default {points})")


_COMPILE_NOTICE = "oilwhirl: compiling numerical kernels (once, up to a minute)..."


def start_work() -> None:
    """The input is read and checked; the computation starts. From here on, say so on
    stderr, once, when numba really compiles (not when it loads its cache).

    numba emits a ``numba:compile`` event for each compilation and none for a cache hit.
    Every command calls it after its checks and before it imports an analysis, so that
    a bad input is refused without loading numba or scipy (0.5-1.5 s).
    """
    from numba.core import event  # noqa: PLC0415 - only once the input is good

    class Notice(event.Listener):
        def on_start(self, event: event.Event) -> None:
            if not _COMPILE_STATE["said"]:
                _COMPILE_STATE["said"] = True
                print(_COMPILE_NOTICE, file=sys.stderr, flush=True)

        def on_end(self, event: event.Event) -> None:
            pass

    if not _COMPILE_STATE["listening"]:
        _COMPILE_STATE["listening"] = True
        event.register("numba:compile", Notice())


_COMPILE_STATE = {"listening": False, "said": False}


def start_point_work(args: argparse.Namespace, case: Case) -> None:
    """:func:`start_work` for a command that computes one static point. When the program
    itself (not a caller of :func:`oilwhirl.cli.main`, whose process goes on) computes
    it for the paper's rotor on a closed-form film, its kernels run as Python and numba
    is never loaded (:mod:`oilwhirl.kernels`): microseconds of arithmetic instead of
    0.7-1 s of loading compiled code."""
    from oilwhirl import kernels  # noqa: PLC0415 - oilwhirl itself: its version is lazy

    if (getattr(args, "program", False) and case.symmetric_rigid
            and case.bearing.model in CLOSED_FORM_MODELS and kernels.interpret()):
        return
    start_work()


def case_from_args(args: argparse.Namespace) -> Case:
    """The case file (or the paper's rotor) with the command line's control overrides.

    ``--control p`` needs ``--kp`` and ``--control pd`` needs ``--kp`` and ``--kd``; a gain
    left out is taken from the case file only when the case has that same law. A
    ``--speed`` at which the journal's surface would run faster than any plain bearing's
    is refused (a speed typed in the wrong unit).
    """
    case = _case_with_overrides(args)
    speed = getattr(args, "speed", None)
    surface = None if speed is None else speed * case.bearing.journal_radius
    if surface is not None and surface > MAX_SURFACE_SPEED:
        raise InputError(f"--speed {speed:g} rad/s turns the journal's surface at "
                         f"{surface:.3g} m/s, beyond the {MAX_SURFACE_SPEED:g} m/s of any "
                         "plain journal bearing (a bare number is rad/s; '3000 rpm' is "
                         f"{3000 * math.pi / 30:.4g} rad/s)")
    return case


def _case_with_overrides(args: argparse.Namespace) -> Case:
    case = load_case(args.case) if args.case else paper_case()
    if getattr(args, "bearing_model", None):
        case = case.replace_path("bearing.model", args.bearing_model)
    law = getattr(args, "control", None)
    kp = getattr(args, "kp", None)
    kd = getattr(args, "kd", None)
    if law is None and kp is None and kd is None:
        return case
    own = case.control
    if law is None:  # gains alone adjust the case's own law
        law = own.law
        if law == "none":
            raise InputError("--kp and --kd need --control p or pd (the case's law is "
                             "'none')")
    if law == "none":
        if kp is not None or kd is not None:
            raise InputError("--kp and --kd need --control p or pd, not none")
        return case.with_control(Controller.none())
    if law == "p" and kd is not None:
        raise InputError("--kd needs --control pd (the P law has no derivative gain)")
    same = own.law == law
    kp = own.kp if kp is None and same else kp
    kd = own.kd if kd is None and same and law == "pd" else kd
    missing = [flag for flag, v in (("--kp", kp), ("--kd", kd if law == "pd" else 0.0))
               if v is None]
    if missing:
        source = "" if args.case is None else f"; the case file's law is {own.law!r}"
        raise InputError(f"--control {law} needs {' and '.join(missing)}{source}")
    assert kp is not None
    if law == "p":
        return case.with_control(Controller.p(kp))
    assert kd is not None
    return case.with_control(Controller.pd(kp, kd))


def emit_json(obj: dict[str, Any]) -> None:
    sys.stdout.write(json.dumps(obj, indent=2, allow_nan=False) + "\n")


def plot_target(path: str | None, default: str = "figure", option: str = "--plot"
                ) -> Path | None:
    """The figure file to write; a directory (existing, or written with a trailing
    slash, made if new) gets ``DIR/<default>.png``."""
    if path is None:
        return None
    if _names_a_directory(path):
        return _figure_directory(path, str(Path(path) / f"{default}.png")) / f"{default}.png"
    p = Path(path)
    if p.suffix.lower() not in {".png", ".pdf", ".svg"}:
        raise InputError(f"{option} {path!r}: expected a file name ending in .png, .pdf "
                         "or .svg")
    check_writable_dir(p.parent, path)
    return p


def fmt_vec(v: np.ndarray, scale: float = 1e6) -> str:
    return f"({v[0] * scale:+.4f}, {v[1] * scale:+.4f})"


PROGRESS_INTERVAL = 10.0
"""Seconds between the progress lines of a long command whose stderr is not a terminal
(``OILWHIRL_PROGRESS_INTERVAL`` overrides it), so that a batch job is never silent."""


class Progress:
    """Progress on stderr: on a terminal a one-line bar with an ETA after the first second
    (unless ``enabled`` is false, as under ``--json``); elsewhere (a batch job, a pipe)
    a plain line every :data:`PROGRESS_INTERVAL` seconds.

    ``progress(done, total)`` with any unit of work (simulated seconds, speeds).
    """

    def __init__(self, enabled: bool, what: str = "simulating", unit: str = "s") -> None:
        self.terminal = sys.stderr.isatty()
        self.enabled = enabled
        self.what = what
        self.unit = unit
        self.start = time.perf_counter()
        self.last = 0.0
        self.shown = False
        self.first: tuple[float, float] | None = None  # the first report of some work
        try:
            self.interval = float(os.environ.get("OILWHIRL_PROGRESS_INTERVAL",
                                                 PROGRESS_INTERVAL))
        except ValueError:
            self.interval = PROGRESS_INTERVAL

    def __call__(self, done: float, total: float) -> None:
        now = time.perf_counter()
        if self.first is None and done > 0:
            self.first = (now, done)
        if self.terminal:
            if not self.enabled or now - self.start < 1.0 or now - self.last < 0.1:
                return
        elif now - max(self.last, self.start) < self.interval:
            return
        self.last = now
        frac = min(1.0, done / total) if total > 0 else 0.0
        eta = self.time_left(now, done, total)
        eta_text = f"{eta:6.0f} s left" if math.isfinite(eta) else ""
        digits = ".0f" if total >= 100 else ".3f"
        count = (f"t = {done:7.3f} / {total:g} s" if self.unit == "s"
                 else f"{done:{digits}} / {total:{digits}} {self.unit}")
        if not self.terminal:
            sys.stderr.write(f"oilwhirl: {self.what} {100 * frac:5.1f}%  {count}  "
                             f"{now - self.start:.0f} s elapsed  {eta_text.strip()}\n")
            sys.stderr.flush()
            return
        bar = "#" * int(30 * frac)
        sys.stderr.write(f"\r  {self.what} [{bar:<30}] {100 * frac:5.1f}%  {count}  "
                         f"{eta_text}")
        sys.stderr.flush()
        self.shown = True

    def time_left(self, now: float, done: float, total: float) -> float:
        """Seconds left at the rate since the first report of some work done: what came
        before it (loading or compiling the kernels, the first point's setup) is not work
        the rest repeats, and counting it made a continuation that compiled for 59 s say
        5846 s left when 68 s were enough. Infinite until there is a rate."""
        if self.first is None:
            return math.inf
        since, base = now - self.first[0], done - self.first[1]
        if since <= 0.0 or base <= 0.0:
            return math.inf
        return max(total - done, 0.0) * since / base

    def close(self) -> None:
        if self.shown:
            sys.stderr.write("\n")
            sys.stderr.flush()


def write_figures(figures: dict[str, Any], prefix: Path) -> list[str]:
    """Save ``{suffix: Figure}`` as ``PREFIX_suffix.png``; the paths written."""
    from oilwhirl.report.style import save_figure  # noqa: PLC0415 - matplotlib only when plotting

    written = []
    for name, fig in figures.items():
        target = prefix.with_name(f"{prefix.name}_{name}.png")
        save_figure(fig, target)
        written.append(str(target))
    return written


def run_exit_status(command: str, status: str, message: str, written: list[str]) -> int:
    """Exit status of a run that keeps what it finished: 0 when complete, 130 when
    interrupted, 3 otherwise, with one line on stderr naming what was kept."""
    if status == "ok":
        return EXIT_OK
    kept = f"; partial results in {', '.join(written)}" if written else ""
    print(f"oilwhirl {command}: stopped early: {message}{kept}", file=sys.stderr)
    return EXIT_INTERRUPTED if status == "interrupted" else EXIT_FAILED


def _names_a_directory(path: str) -> bool:
    return path.endswith(("/", os.sep)) or Path(path).is_dir()


def _figure_directory(path: str, target: str) -> Path:
    """The directory ``path`` names, made (one level, like ``paper --out``) when it is
    new and its parent takes files: the user asked for figures in it."""
    d = Path(path)
    if not d.exists() and d.parent.is_dir():
        check_writable_dir(d.parent, str(d / Path(target).name))
        d.mkdir()
    return check_writable_dir(d, target)


def plot_prefix(prefix: str | None, default: str) -> Path | None:
    """Where ``PREFIX_<figure>.png`` go; a directory (existing, or written with a
    trailing slash, made if new) gets ``DIR/<default>_<figure>.png``."""
    if prefix is None:
        return None
    if _names_a_directory(prefix):
        return _figure_directory(prefix, str(Path(prefix) / f"{default}_*.png")) / default
    p = Path(prefix)
    check_writable_dir(p.parent, f"{prefix}_*.png")
    return p
