"""The ``oilwhirl`` command: a thin shell over the API.

Every subcommand reads a case (``--case FILE``, default the paper's rotor), applies the
control overrides, runs one analysis and prints a table or, with ``--json``, one JSON
object in SI units. Errors in what the user typed give one line on stderr and exit 2.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, NoReturn

import numpy as np

from . import __version__
from .atomic import write_atomic
from .casefile import case_to_toml, load_case
from .errors import ContactError, EquilibriumError, InputError, OilwhirlError
from .model import CONTROL_LAWS, Case, Controller, paper_case
from .options import DEFAULT_ATOL, DEFAULT_RTOL, TOLERANCE_RANGE, check_tolerance
from .paths import check_writable_dir
from .units import parse_quantity

EXIT_OK = 0
EXIT_USAGE = 2
EXIT_FAILED = 3  # the analysis ran but could not finish (contact, no equilibrium)
EXIT_INTERRUPTED = 130  # Ctrl-C; a transient keeps and writes what it finished


class _Parser(argparse.ArgumentParser):
    """argparse that reports a usage error in one line, not a usage block, and reads
    ``-1e-6`` as a (negative) number, not as an option, so that its check can say why
    it is refused."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message} (see '{self.prog} --help')\n")


def _quantity(kind: str, name: str) -> Callable[[str], float]:
    def convert(text: str) -> float:
        try:
            return parse_quantity(text, kind, name)
        except InputError as exc:
            raise argparse.ArgumentTypeError(str(exc).split(": ", 1)[-1]) from None

    convert.__name__ = name  # argparse names the type in its messages
    return convert


def _window(text: str) -> tuple[float, float]:
    parts = text.split(":")
    expected = "expected A:B with two times, e.g. 5:10 or '5 s:10 s'"
    if len(parts) != 2:
        raise argparse.ArgumentTypeError(f"{expected}, got {text!r}")
    try:
        a, b = (parse_quantity(x, "time", "window") for x in parts)
    except InputError:
        bad = next(x for x in parts if not _is_time(x))
        raise argparse.ArgumentTypeError(f"{bad.strip()!r} in {text!r} is not a time; "
                                         f"{expected}") from None
    if not b > a:
        raise argparse.ArgumentTypeError(f"window {text!r} is empty: A must be less than B")
    return a, b


def _is_time(text: str) -> bool:
    try:
        parse_quantity(text, "time", "window")
    except InputError:
        return False
    return True


def _tolerance(name: str) -> Callable[[str], float]:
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


def _contact_ratio(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number such as 0.95, got {text!r}"
                                         ) from None
    if not 0.0 < value <= 1.0:
        raise argparse.ArgumentTypeError(f"expected an eccentricity ratio in (0, 1], got "
                                         f"{text!r}")
    return value


def _count(minimum: int) -> Callable[[str], int]:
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


def _positive(kind: str, name: str) -> Callable[[str], float]:
    base = _quantity(kind, name)

    def convert(text: str) -> float:
        v = base(text)
        if not v > 0:
            raise argparse.ArgumentTypeError(f"expected a positive value, got {text!r}")
        return v

    convert.__name__ = name
    return convert


_SPEED = _quantity("angular_speed", "speed")
_POSITIVE_TIME = _positive("time", "time")
_TIME_VALUE = _quantity("time", "time")
_GAIN = _quantity("dimensionless", "kp")
_TIME = _quantity("time", "kd")


def _add_case_options(p: argparse.ArgumentParser, *, gains: bool = True) -> None:
    g = p.add_argument_group("case")
    g.add_argument("--case", metavar="FILE", help="TOML case file (default: the paper's rotor)")
    if gains:
        g.add_argument("--control", choices=CONTROL_LAWS,
                       help="shell law, overriding the case file's")
        g.add_argument("--kp", type=_GAIN, metavar="K", help="proportional gain (plain number)")
        g.add_argument("--kd", type=_TIME, metavar="SECONDS",
                       help="derivative gain, e.g. 1, '10 ms'")


def _add_output_options(p: argparse.ArgumentParser, *, plot: bool = False) -> None:
    p.add_argument("--json", action="store_true", help="print one JSON object (SI units)")
    if plot:
        p.add_argument("--plot", metavar="FILE.png", help="write the figure to this file")


def _add_range(p: argparse.ArgumentParser, lo: float | None, hi: float | None,
               points: int) -> None:
    p.add_argument("--speed-min", type=_SPEED, required=lo is None, default=lo, metavar="A",
                   help="lowest speed (rad/s, or with a unit: '1000 rpm')"
                   + (f"; default {lo:g} rad/s" if lo else ""))
    p.add_argument("--speed-max", type=_SPEED, required=hi is None, default=hi, metavar="B",
                   help="highest speed" + (f"; default {hi:g} rad/s" if hi else ""))
    p.add_argument("--points", type=_count(2), default=points, metavar="N",
                   help=f"speeds in the grid (default {points})")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``oilwhirl`` command."""
    parser = _Parser(prog="oilwhirl", description=(
        "Oil whirl and oil whip of a rigid rotor in two short journal bearings whose "
        "shells may be moved by a P or PD controller."))
    parser.add_argument("--version", action="version", version=f"oilwhirl {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND",
                                parser_class=_Parser)

    p = sub.add_parser("init", help="write a commented case file of the paper's rotor")
    p.add_argument("file", metavar="FILE")
    p.add_argument("--force", action="store_true", help="overwrite an existing file")

    p = sub.add_parser("equilibrium", help="static equilibrium at one speed (eqs. 14-15)")
    p.add_argument("--speed", type=_SPEED, required=True, metavar="W",
                   help="rotor speed: rad/s, or with a unit ('3000 rpm')")
    _add_case_options(p)
    _add_output_options(p)

    p = sub.add_parser("linearize", help="stiffness, damping, added mass and eigenvalues")
    p.add_argument("--speed", type=_SPEED, required=True, metavar="W",
                   help="rotor speed: rad/s, or with a unit ('3000 rpm')")
    _add_case_options(p)
    _add_output_options(p)

    p = sub.add_parser("stability", help="eigenvalues vs speed and the stability threshold")
    _add_range(p, None, None, 300)
    _add_case_options(p)
    _add_output_options(p, plot=True)

    p = sub.add_parser("locus", help="equilibrium locus vs speed, uncontrolled and P (Fig. 4)")
    _add_range(p, 10.0, 10000.0, 300)
    p.add_argument("--kp-values", type=_GAIN, nargs="+", default=[0.0, 1.0, 2.0, 5.0],
                   metavar="K", help="P gains to compare; 0 = uncontrolled (default 0 1 2 5)")
    _add_case_options(p, gains=False)
    _add_output_options(p, plot=True)

    p = sub.add_parser("gain-sweep",
                       help="largest real part vs speed for families of gains (Fig. 16)")
    _add_range(p, 100.0, 3000.0, 300)
    p.add_argument("--law", choices=("p", "pd"), default="p", help="controller family")
    p.add_argument("--kp-values", type=_GAIN, nargs="+", default=[0.0, 1.0, 2.0, 5.0],
                   metavar="K", help="proportional gains (default 0 1 2 5)")
    p.add_argument("--kd-values", type=_TIME, nargs="+", metavar="S",
                   help="derivative gains for --law pd (default 1 s)")
    _add_case_options(p, gains=False)
    _add_output_options(p, plot=True)

    p = sub.add_parser("paper", help="reproduce the whole seed paper: figures, report, summary")
    p.add_argument("--out", default="oilwhirl-paper", metavar="DIR",
                   help="output directory (default ./oilwhirl-paper)")
    p.add_argument("--quick", action="store_true",
                   help="a fast smoke version: 5 s transients, coarse sweeps")
    p.add_argument("--force", action="store_true",
                   help="write into a non-empty directory that is not earlier output")

    p = sub.add_parser("simulate", help="nonlinear transient response (Figs. 5-14)")
    p.add_argument("--speed", type=_SPEED, required=True, metavar="W",
                   help="rotor speed: rad/s, or with a unit ('3000 rpm')")
    p.add_argument("--t-end", type=_POSITIVE_TIME, required=True, metavar="T",
                   help="end of the run (s, or with a unit)")
    p.add_argument("--switch-off", type=_TIME_VALUE, action="append", metavar="T0",
                   help="switch the controller off at this time (s); repeatable, "
                   "alternating with --switch-on")
    p.add_argument("--switch-on", type=_TIME_VALUE, action="append", metavar="T1",
                   help="switch the controller (back) on at this time (s), e.g. into a "
                   "developed whirl; repeatable")
    p.add_argument("--window", type=_window, action="append", metavar="A:B",
                   help="time window to analyse, repeatable (default: the settled part "
                   "before switch-off and the last quarter of the run)")
    p.add_argument("--method", choices=("auto", "dp5", "rodas4"), default="auto",
                   help="integrator: dp5 (Dormand-Prince 5(4), the paper's), rodas4 "
                   "(L-stable Rosenbrock), auto = dp5 under control, rodas4 after "
                   "(default)")
    lo, hi = TOLERANCE_RANGE
    p.add_argument("--rtol", type=_tolerance("--rtol"), default=DEFAULT_RTOL, metavar="R",
                   help=f"relative tolerance, {lo:g} to {hi:g} (default {DEFAULT_RTOL:g})")
    p.add_argument("--atol", type=_tolerance("--atol"), default=DEFAULT_ATOL, metavar="A",
                   help="absolute tolerance in clearances of the film's relative "
                   "displacement; the journal's own state is held tighter by the "
                   f"controller's gain (default {DEFAULT_ATOL:g})")
    p.add_argument("--max-steps", type=_count(1), default=50_000_000, metavar="N",
                   help="step budget per phase, accepted and rejected (default 50000000)")
    p.add_argument("--contact-ratio", type=_contact_ratio, metavar="E",
                   help="stop on contact when the film's eccentricity ratio reaches E, in "
                   "(0, 1] (default 1 - 1e-9: the journal on the shell; lower it to stop at "
                   "a minimum film thickness)")
    p.add_argument("--samples-per-period", type=_count(4), default=64, metavar="N",
                   help="output samples per revolution (default 64)")
    p.add_argument("--every-step", action="store_true",
                   help="output at every accepted step instead of the uniform grid")
    p.add_argument("--out", metavar="FILE",
                   help="write the time history: FILE.npz (arrays + metadata JSON inside) "
                   "or FILE.csv (+ FILE.csv.json)")
    p.add_argument("--force", action="store_true", help="overwrite --out if it exists")
    p.add_argument("--detail", type=_TIME_VALUE, action="append", metavar="T",
                   help="time of a zoomed detail in the --plot figures, repeatable")
    _add_case_options(p)
    _add_output_options(p)
    p.add_argument("--plot", metavar="PREFIX",
                   help="write PREFIX_orbits.png, PREFIX_z.png, PREFIX_spectra.png, "
                   "PREFIX_force_y.png, PREFIX_force_z.png")
    return parser


# ----------------------------------------------------------------------------------------


def _case(args: argparse.Namespace) -> Case:
    """The case file (or the paper's rotor) with the command line's control overrides.

    ``--control p`` needs ``--kp`` and ``--control pd`` needs ``--kp`` and ``--kd``; a gain
    left out is taken from the case file only when the case has that same law.
    """
    case = load_case(args.case) if args.case else paper_case()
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


def _emit_json(obj: dict[str, Any]) -> None:
    sys.stdout.write(json.dumps(obj, indent=2, allow_nan=False) + "\n")


def _plot_target(path: str | None) -> Path | None:
    if path is None:
        return None
    p = Path(path)
    if p.suffix.lower() not in {".png", ".pdf", ".svg"}:
        raise InputError(f"--plot {path!r}: expected a file name ending in .png, .pdf or .svg")
    check_writable_dir(p.parent, path)
    return p


def _fmt_vec(v: np.ndarray, scale: float = 1e6) -> str:
    return f"({v[0] * scale:+.4f}, {v[1] * scale:+.4f})"


def _cmd_init(args: argparse.Namespace) -> int:
    p = Path(args.file)
    check_writable_dir(p.parent, args.file)
    if p.is_dir():
        raise InputError(f"{args.file!r} is a directory; expected a file name such as "
                         "rotor.toml")
    if p.exists() and not args.force:
        raise InputError(f"{args.file!r} exists; use --force to overwrite it")
    write_atomic(p, case_to_toml(paper_case()).encode("utf-8"))
    print(f"wrote {p}: the paper's rotor; edit it and pass it with --case {p}")
    return EXIT_OK


def _cmd_equilibrium(args: argparse.Namespace) -> int:
    from .equilibrium import find_equilibrium  # noqa: PLC0415

    case = _case(args)
    eq = find_equilibrium(case, args.speed)
    if args.json:
        _emit_json(eq.as_dict())
        return EXIT_OK
    att = "n/a" if eq.attitude_angle_deg is None else f"{eq.attitude_angle_deg:.3f} deg"
    print(f"{case.name}, {case.control.label}, speed {eq.speed:g} rad/s "
          f"({eq.speed * 30 / math.pi:g} rpm)")
    print(f"  journal position (y, z)  {_fmt_vec(eq.journal_position)} um")
    print(f"  shell position (y, z)    {_fmt_vec(eq.shell_position)} um")
    print(f"  eccentricity ratio e/c   {eq.eccentricity_ratio:.6f}")
    print(f"  attitude angle           {att}")
    print(f"  Newton iterations        {eq.iterations} (residual {eq.residual:.2e} N)")
    return EXIT_OK


def _matrix_lines(name: str, m: np.ndarray, unit: str) -> list[str]:
    return [f"  {name:<12} [{m[0, 0]:+.6e} {m[0, 1]:+.6e}]  {unit}",
            f"  {'':<12} [{m[1, 0]:+.6e} {m[1, 1]:+.6e}]"]


def _cmd_linearize(args: argparse.Namespace) -> int:
    from .linear import linearize  # noqa: PLC0415

    case = _case(args)
    lm = linearize(case, args.speed)
    if args.json:
        _emit_json(lm.as_dict())
        return EXIT_OK
    eq = lm.equilibrium
    print(f"{case.name}, {case.control.label}, speed {eq.speed:g} rad/s, "
          f"eccentricity ratio {eq.eccentricity_ratio:.6f}")
    print("per bearing, rows/columns (y, z), derivatives w.r.t. the journal's own motion:")
    lines = (_matrix_lines("stiffness", lm.stiffness, "N/m")
             + _matrix_lines("damping", lm.damping, "N s/m")
             + _matrix_lines("added mass", lm.added_mass, "kg")
             + _matrix_lines("film K", lm.film_stiffness, "N/m (film alone)")
             + _matrix_lines("film C", lm.film_damping, "N s/m (film alone)"))
    print("\n".join(lines))
    print("eigenvalues [1/s]:")
    for z in lm.eigenvalues:
        print(f"  {z.real:+.6e} {z.imag:+.6e}j")
    print("stable" if lm.is_stable else "UNSTABLE")
    return EXIT_OK


def _cmd_stability(args: argparse.Namespace) -> int:
    from .stability import speed_grid, stability_vs_speed  # noqa: PLC0415

    case = _case(args)
    target = _plot_target(args.plot)
    grid = speed_grid(args.speed_min, args.speed_max, args.points)
    progress = _Progress(sys.stderr.isatty() and not args.json, "eigenvalues", "speeds")
    try:
        sa = stability_vs_speed(case, grid, progress=progress)
    finally:
        progress.close()
    if target is not None:
        from .plotting import plot_eigenvalues, save_figure  # noqa: PLC0415

        save_figure(plot_eigenvalues(sa), target)
    if args.json:
        _emit_json(sa.as_dict())
        return EXIT_OK

    def show(v: float | None, unit: str, fmt: str = ".2f") -> str:
        return "none in range" if v is None else f"{v:{fmt}} {unit}".rstrip()

    print(f"{case.name}, {case.control.label}, "
          f"{args.speed_min:g}-{args.speed_max:g} rad/s, {args.points} speeds")
    print(f"  stability threshold      {show(sa.threshold_speed, 'rad/s')}")
    print(f"  real pair merges         {show(sa.real_pair_merge_speed, 'rad/s')}")
    print(f"  whirl ratio at threshold {show(sa.whirl_ratio_at_threshold, '', '.4f')}")
    print(f"  {sa.message}")
    if target is not None:
        print(f"  figure: {target}")
    return EXIT_OK


def _cmd_locus(args: argparse.Namespace) -> int:
    from .equilibrium import equilibrium_locus  # noqa: PLC0415
    from .stability import speed_grid  # noqa: PLC0415

    base = _case(args)
    target = _plot_target(args.plot)
    speed_grid(args.speed_min, args.speed_max, args.points)  # the range checks
    speeds = np.geomspace(args.speed_min, args.speed_max, args.points)
    loci = [equilibrium_locus(base.with_control(Controller.proportional(kp)), speeds)
            for kp in args.kp_values]
    if target is not None:
        from .plotting import plot_equilibrium_locus, save_figure  # noqa: PLC0415

        save_figure(plot_equilibrium_locus(loci), target)
    if args.json:
        _emit_json({"loci": [loc.as_dict() for loc in loci]})
        return EXIT_OK
    print(f"{base.name}: equilibrium journal position (y, z) in um")
    header = "  speed [rad/s]" + "".join(f"{loc.case.control.label:>26}" for loc in loci)
    print(header)
    for w in np.geomspace(args.speed_min, args.speed_max, 7):
        row = f"  {w:13.4g}"
        for loc in loci:
            y = np.interp(w, loc.speeds, loc.journal_positions[:, 0]) * 1e6
            z = np.interp(w, loc.speeds, loc.journal_positions[:, 1]) * 1e6
            row += f"{f'({y:+.3f}, {z:+.3f})':>26}"
        print(row)
    if target is not None:
        print(f"  figure: {target}")
    return EXIT_OK


def _cmd_gain_sweep(args: argparse.Namespace) -> int:
    from .stability import speed_grid, stability_vs_speed  # noqa: PLC0415

    base = _case(args)
    target = _plot_target(args.plot)
    grid = speed_grid(args.speed_min, args.speed_max, args.points)
    if args.law == "p":
        if args.kd_values is not None:
            raise InputError("--kd-values needs --law pd (the P law has no derivative "
                             "gain)")
        controllers = [Controller.proportional(kp) for kp in args.kp_values]
    else:
        controllers = [Controller.pd(kp, kd) for kp in args.kp_values
                       for kd in (args.kd_values or [1.0])]
    family = [stability_vs_speed(base.with_control(c), grid) for c in controllers]
    if target is not None:
        from .plotting import plot_max_real_part, save_figure  # noqa: PLC0415

        title = "(a) P controller" if args.law == "p" else "(b) PD controller"
        save_figure(plot_max_real_part([family], titles=[title]), target)
    if args.json:
        _emit_json({"law": args.law, "speeds": grid.tolist(), "results": [
            {"control": sa.case.control.as_dict(),
             "threshold_speed": sa.threshold_speed,
             "real_pair_merge_speed": sa.real_pair_merge_speed,
             "whirl_ratio_at_threshold": sa.whirl_ratio_at_threshold,
             "max_real_part": sa.max_real_part.tolist(), "message": sa.message}
            for sa in family]})
        return EXIT_OK
    print(f"{base.name}, {args.speed_min:g}-{args.speed_max:g} rad/s")
    for sa in family:
        thr = ("none in range" if sa.threshold_speed is None
               else f"{sa.threshold_speed:.2f} rad/s")
        print(f"  {sa.case.control.label:<24} threshold {thr}")
    if target is not None:
        print(f"  figure: {target}")
    return EXIT_OK


class _Progress:
    """A one-line progress bar with an ETA on stderr, on a terminal after the first second.

    ``progress(done, total)`` with any unit of work (simulated seconds, speeds).
    """

    def __init__(self, enabled: bool, what: str = "simulating", unit: str = "s") -> None:
        self.enabled = enabled
        self.what = what
        self.unit = unit
        self.start = time.perf_counter()
        self.last = 0.0
        self.shown = False

    def __call__(self, done: float, total: float) -> None:
        now = time.perf_counter()
        if not self.enabled or now - self.start < 1.0 or now - self.last < 0.1:
            return
        self.last = now
        frac = min(1.0, done / total)
        bar = "#" * int(30 * frac)
        eta = (now - self.start) * (1.0 - frac) / frac if frac > 0 else math.inf
        eta_text = f"{eta:6.0f} s left" if math.isfinite(eta) else ""
        count = (f"t = {done:7.3f} / {total:g} s" if self.unit == "s"
                 else f"{done:.0f} / {total:.0f} {self.unit}")
        sys.stderr.write(f"\r  {self.what} [{bar:<30}] {100 * frac:5.1f}%  {count}  "
                         f"{eta_text}")
        sys.stderr.flush()
        self.shown = True

    def close(self) -> None:
        if self.shown:
            sys.stderr.write("\n")
            sys.stderr.flush()


def _plot_prefix(prefix: str | None) -> Path | None:
    if prefix is None:
        return None
    p = Path(prefix)
    check_writable_dir(p.parent, f"{prefix}_*.png")
    return p


def _check_simulate_args(args: argparse.Namespace) -> None:
    from .analysis import MIN_SPECTRUM_REVOLUTIONS  # noqa: PLC0415

    for flag, times in (("--switch-off", args.switch_off), ("--switch-on", args.switch_on)):
        for t in times or []:
            if not 0 < t < args.t_end:
                raise InputError(f"{flag} must lie in (0, --t-end = {args.t_end:g} s), "
                                 f"got {t:g} s")
    revolution = 2 * math.pi / args.speed
    for a, b in args.window or []:
        if a < 0 or b > args.t_end:
            raise InputError(f"--window {a:g}:{b:g} lies outside the run (0 to "
                             f"{args.t_end:g} s)")
        if (b - a) / revolution < MIN_SPECTRUM_REVOLUTIONS:
            raise InputError(
                f"--window {a:g}:{b:g} spans {(b - a) / revolution:.2g} revolutions at "
                f"{args.speed:g} rad/s; a frequency needs at least "
                f"{MIN_SPECTRUM_REVOLUTIONS} ({MIN_SPECTRUM_REVOLUTIONS * revolution:.3g} s)")
    for t in args.detail or []:
        if not 0 <= t <= args.t_end:
            raise InputError(f"--detail {t:g} lies outside the run (0 to {args.t_end:g} s)")
        if args.plot is None:
            raise InputError("--detail sets a zoom of the --plot figures; add --plot PREFIX")


def _simulation_report(sim: Any, summary: Any, summary_dict: dict[str, Any]
                       ) -> dict[str, Any]:
    return {
        **summary_dict,
        "status": sim.status, "complete": sim.complete, "message": sim.message,
        **sim.totals(), "wall_time_s": sim.wall_time_s, "compile_time_s": sim.compile_time_s,
        "speed": sim.speed, "t_end": sim.t_end, "t_reached": sim.t_reached,
        "switch_off_at": sim.switch_off_at,
        "schedule": [{"t_start": t, "control": law.as_dict()} for t, law in sim.schedule],
        "control": sim.control.as_dict(),
        "rotor_frequency_hz": sim.rotor_frequency_hz,
        "rtol": sim.rtol, "atol": sim.atol,
        "phases": [ph.as_dict() for ph in sim.phases],
        "out": [], "figures": [],
    }


def _simulation_figures(sim: Any, windows: list[tuple[float, float]], prefix: Path,
                        details: list[float] | None, every_step: bool) -> list[str]:
    from .analysis import spectrum  # noqa: PLC0415
    from .plotting import (  # noqa: PLC0415
        plot_orbits,
        plot_spectra,
        plot_time_history,
        save_figure,
        window_label,
    )

    details = details or [t for t, _law in sim.schedule[1:]] + [0.95 * sim.t_reached]
    figs = {
        "orbits": plot_orbits(sim, windows=windows),
        "z": plot_time_history(sim, quantity="z", details=details),
        "force_y": plot_time_history(sim, quantity="force_y", details=details),
        "force_z": plot_time_history(sim, quantity="force_z", details=details),
    }
    if not every_step:  # a spectrum needs the uniform grid
        figs["spectra"] = plot_spectra(
            [spectrum(sim, a, b) for a, b in windows],
            titles=[window_label(sim, a, b) for a, b in windows],
            subject=f"ω = {sim.speed:g} rad/s: {sim.case.name}")
    written = []
    for name, fig in figs.items():
        target = prefix.with_name(f"{prefix.name}_{name}.png")
        save_figure(fig, target)
        written.append(str(target))
    return written


def _print_simulation(case: Case, sim: Any, summary: Any, written: list[str]) -> None:
    totals = sim.totals()
    switches = ", ".join(f"{'off' if law.law == 'none' else 'on'} at {t:g} s"
                         for t, law in sim.schedule[1:])
    print(f"{case.name}, {sim.speed:g} rad/s, {sim.control.label}"
          + (f" switched {switches}" if switches else "")
          + f", 0-{sim.t_end:g} s: {sim.status} ({sim.message})")
    print(f"  {totals['steps']} steps, {totals['rejected_steps']} rejected, "
          f"{totals['rhs_evaluations']} rhs and {totals['jacobian_evaluations']} "
          f"Jacobian evaluations, {sim.wall_time_s:.3f} s")
    for w in summary.windows if summary else []:
        freq = (f"no frequency ({w.note})" if w.frequency_ratio is None else
                f"dominant {w.dominant_frequency_hz:.3f} Hz "
                f"({w.frequency_ratio:.4f} x rotor)")
        print(f"  window {w.t_start:g}-{w.t_end:g} s: max e/c {w.max_eccentricity_ratio:.5f}"
              f", p-p z {w.peak_to_peak_z * 1e6:.4g} um, {freq}, "
              f"force amplitude y/z {w.force_amplitude_y:.4f}/{w.force_amplitude_z:.4f} N")
    if summary and summary.force_amplitude_ratio:
        ry, rz = summary.force_amplitude_ratio
        print(f"  film-force amplitude ratio last/first window: y {ry:.4f}, z {rz:.4f}")
    for f in written:
        print(f"  wrote {f}")


def _schedule(args: argparse.Namespace, case: Case) -> list[tuple[float, Controller]] | None:
    """The law in time from --switch-off/--switch-on (None: the law throughout).

    The controller starts on unless the first switch is an --switch-on; switches must
    alternate."""
    events = sorted([(t, "off") for t in args.switch_off or []]
                    + [(t, "on") for t in args.switch_on or []])
    if not events:
        return None
    law = case.control
    if law.law == "none":
        raise InputError("switching needs a controller: the law is 'none'; give --control "
                         "p or pd with its gains")
    state = "on" if events[0][1] == "off" else "off"
    schedule = [(0.0, law if state == "on" else Controller.none())]
    for t, what in events:
        if what == state:
            raise InputError(f"--switch-{what} {t:g} s: the controller is already {what} "
                             "then (switches must alternate)")
        if t == schedule[-1][0]:
            raise InputError(f"two switches at {t:g} s")
        state = what
        schedule.append((t, law if what == "on" else Controller.none()))
    return schedule


def _cmd_simulate(args: argparse.Namespace) -> int:
    from .analysis import default_windows, summarize  # noqa: PLC0415
    from .results_io import check_output_path, write_simulation  # noqa: PLC0415
    from .transient import simulate  # noqa: PLC0415

    case = _case(args)
    _check_simulate_args(args)
    out = check_output_path(args.out, force=args.force) if args.out else None
    prefix = _plot_prefix(args.plot)
    progress = _Progress(sys.stderr.isatty() and not args.json)
    try:
        sim = simulate(case, args.speed, t_end=args.t_end, schedule=_schedule(args, case),
                       method=args.method, rtol=args.rtol, atol=args.atol,
                       max_steps=args.max_steps, samples_per_period=args.samples_per_period,
                       contact_ratio=args.contact_ratio,
                       output="steps" if args.every_step else "grid", progress=progress)
    finally:
        progress.close()
    windows = args.window or default_windows(sim)
    if not sim.complete:  # keep what was computed: clip the windows to the reached time
        windows = [(a, min(b, sim.t_reached)) for a, b in windows
                   if min(b, sim.t_reached) - a > 16 * (2 * math.pi / sim.speed)]
    summary = summarize(sim, windows) if windows else None
    summary_dict = summary.as_dict() if summary else {"windows": []}
    report = _simulation_report(sim, summary, summary_dict)
    for w in summary.windows if summary else []:
        if w.note:
            print(f"oilwhirl simulate: warning: window {w.t_start:g}-{w.t_end:g} s: {w.note}",
                  file=sys.stderr)
    if out is not None:
        report["out"] = [str(f) for f in write_simulation(sim, out, summary_dict)]
    if prefix is not None and summary is not None:
        report["figures"] = _simulation_figures(sim, windows, prefix, args.detail,
                                                args.every_step)
    if args.json:
        _emit_json(report)
    else:
        _print_simulation(case, sim, summary, report["out"] + report["figures"])
    if not sim.complete:
        written = report["out"] + report["figures"]
        kept = f"; partial results in {', '.join(written)}" if written else ""
        print(f"oilwhirl simulate: stopped early: {sim.message}{kept}", file=sys.stderr)
    if sim.status == "interrupted":
        return EXIT_INTERRUPTED
    return EXIT_OK if sim.complete else EXIT_FAILED


def _cmd_paper(args: argparse.Namespace) -> int:
    from .paper import reproduce_paper  # noqa: PLC0415

    def show(msg: str) -> None:
        print(msg, file=sys.stderr, flush=True)

    summary = reproduce_paper(args.out, quick=args.quick, force=args.force, progress=show)
    print(f"oilwhirl paper: wrote {len(summary['figures'])} figures, report.md, report.html "
          f"and summary.json to {args.out} in {summary['wall_time_s']:.1f} s")
    for r in summary["comparison"]:
        print(f"  {r['verdict']:<28} {r['quantity']}: paper {r['paper']}, "
              f"oilwhirl {r['oilwhirl']}")
    return EXIT_OK


_COMMANDS: dict[str, Callable[[argparse.Namespace], int]] = {
    "init": _cmd_init,
    "equilibrium": _cmd_equilibrium,
    "linearize": _cmd_linearize,
    "stability": _cmd_stability,
    "locus": _cmd_locus,
    "gain-sweep": _cmd_gain_sweep,
    "simulate": _cmd_simulate,
    "paper": _cmd_paper,
}


_COMPILE_NOTICE = "oilwhirl: compiling numerical kernels (once, up to a minute)..."


def _announce_compiling() -> None:
    """Say so on stderr, once, when numba really compiles (not when it loads its cache).

    numba emits a ``numba:compile`` event for each compilation and none for a cache hit.
    """
    from numba.core import event  # noqa: PLC0415 - not needed by `init`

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


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``oilwhirl`` command; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command != "init":
        _announce_compiling()
    try:
        return _COMMANDS[args.command](args)
    except InputError as exc:
        print(f"oilwhirl {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except (EquilibriumError, ContactError) as exc:
        print(f"oilwhirl {args.command}: failed: {exc}", file=sys.stderr)
        return EXIT_FAILED
    except OilwhirlError as exc:
        print(f"oilwhirl {args.command}: failed: {exc}", file=sys.stderr)
        return EXIT_FAILED
    except OSError as exc:  # the output went away or filled up after the checks
        where = f" {exc.filename!r}" if exc.filename else ""
        print(f"oilwhirl {args.command}: error: cannot write{where}: "
              f"{exc.strerror or exc}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print(f"oilwhirl {args.command}: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED


if __name__ == "__main__":
    sys.exit(main())
