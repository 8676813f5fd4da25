"""The ``oilwhirl`` command: a thin shell over the API.

Every subcommand reads a case (``--case FILE``, default the paper's rotor), applies the
control overrides, runs one analysis and prints a table or, with ``--json``, one JSON
object in SI units. Errors in what the user typed give one line on stderr and exit 2.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, NoReturn

import numpy as np

from . import __version__
from .casefile import case_to_toml, load_case
from .errors import ContactError, EquilibriumError, InputError, OilwhirlError
from .model import CONTROL_LAWS, Case, Controller, paper_case
from .units import parse_quantity

EXIT_OK = 0
EXIT_USAGE = 2
EXIT_FAILED = 3  # the analysis ran but could not finish (contact, no equilibrium)


class _Parser(argparse.ArgumentParser):
    """argparse that reports a usage error in one line, not a usage block."""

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


def _positive_int(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if n < 2:
        raise argparse.ArgumentTypeError(f"expected at least 2, got {n}")
    return n


_SPEED = _quantity("angular_speed", "speed")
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
    p.add_argument("--points", type=_positive_int, default=points, metavar="N",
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
    p.add_argument("--kd-values", type=_TIME, nargs="+", default=[1.0], metavar="S",
                   help="derivative gains for --law pd (default 1 s)")
    _add_case_options(p, gains=False)
    _add_output_options(p, plot=True)
    return parser


# ----------------------------------------------------------------------------------------


def _case(args: argparse.Namespace) -> Case:
    case = load_case(args.case) if args.case else paper_case()
    law = getattr(args, "control", None)
    kp = getattr(args, "kp", None)
    kd = getattr(args, "kd", None)
    if law is None and kp is None and kd is None:
        return case
    law = law or case.control.law
    if law == "none":
        if kp or kd:
            raise InputError("--kp and --kd need --control p or pd (the law is 'none')")
        return case.with_control(Controller.none())
    kp = case.control.kp if kp is None else kp
    if law == "p":
        if kd:
            raise InputError("--kd needs --control pd")
        return case.with_control(Controller.p(kp))
    kd = case.control.kd if kd is None else kd
    return case.with_control(Controller.pd(kp, kd))


def _emit_json(obj: dict[str, Any]) -> None:
    sys.stdout.write(json.dumps(obj, indent=2, allow_nan=False) + "\n")


def _plot_target(path: str | None) -> Path | None:
    if path is None:
        return None
    p = Path(path)
    if not p.parent.is_dir():
        raise InputError(f"cannot write {path!r}: directory {str(p.parent)!r} does not exist")
    if p.suffix.lower() not in {".png", ".pdf", ".svg"}:
        raise InputError(f"--plot {path!r}: expected a file name ending in .png, .pdf or .svg")
    return p


def _fmt_vec(v: np.ndarray, scale: float = 1e6) -> str:
    return f"({v[0] * scale:+.4f}, {v[1] * scale:+.4f})"


def _cmd_init(args: argparse.Namespace) -> int:
    p = Path(args.file)
    if p.exists() and not args.force:
        raise InputError(f"{args.file!r} exists; use --force to overwrite it")
    if not p.parent.is_dir():
        raise InputError(f"cannot write {args.file!r}: directory {str(p.parent)!r} "
                         "does not exist")
    p.write_text(case_to_toml(paper_case()), encoding="utf-8")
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
    sa = stability_vs_speed(case, speed_grid(args.speed_min, args.speed_max, args.points))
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

    base = _case(args)
    target = _plot_target(args.plot)
    speeds = np.geomspace(args.speed_min, args.speed_max, args.points)
    if not args.speed_max > args.speed_min:
        raise InputError("the speed range is empty: speed-max must exceed speed-min")
    loci = [equilibrium_locus(base.with_control(
        Controller.none() if kp == 0 else Controller.p(kp)), speeds)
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
        controllers = [Controller.none() if kp == 0 else Controller.p(kp)
                       for kp in args.kp_values]
    else:
        controllers = [Controller.pd(kp, kd) for kp in args.kp_values
                       for kd in args.kd_values]
    family = [stability_vs_speed(base.with_control(c), grid) for c in controllers]
    if target is not None:
        from .plotting import plot_max_real_part, save_figure  # noqa: PLC0415

        title = "(a) P controller" if args.law == "p" else "(b) PD controller"
        save_figure(plot_max_real_part([family], titles=[title]), target)
    if args.json:
        _emit_json({"law": args.law, "speeds": grid.tolist(), "results": [
            {"control": {"law": sa.case.control.law, "kp": sa.case.control.kp,
                         "kd": sa.case.control.kd},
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


_COMMANDS: dict[str, Callable[[argparse.Namespace], int]] = {
    "init": _cmd_init,
    "equilibrium": _cmd_equilibrium,
    "linearize": _cmd_linearize,
    "stability": _cmd_stability,
    "locus": _cmd_locus,
    "gain-sweep": _cmd_gain_sweep,
}


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``oilwhirl`` command; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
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
    except KeyboardInterrupt:
        print(f"oilwhirl {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
