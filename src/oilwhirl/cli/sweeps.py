"""``oilwhirl stability``, ``locus`` and ``gain-sweep``: analyses over a speed range."""

from __future__ import annotations

import argparse
from typing import Any

from oilwhirl.cli.common import (
    EXIT_OK,
    GAIN,
    TIME,
    Progress,
    add_case_options,
    add_output_options,
    add_range,
    case_from_args,
    emit_json,
    plot_target,
    start_work,
)
from oilwhirl.errors import InputError
from oilwhirl.model.case import Controller
from oilwhirl.model.options import check_speed_range


def register(sub: Any) -> None:
    """Add the subcommands of this module to the ``oilwhirl`` parser."""
    p = sub.add_parser("stability", help="eigenvalues vs speed and the stability threshold")
    add_range(p, None, None, 300)
    add_case_options(p)
    add_output_options(p, plot=True)
    p.set_defaults(handler=_cmd_stability)

    p = sub.add_parser("locus", help="equilibrium locus vs speed, uncontrolled and P (Fig. 4)")
    add_range(p, 10.0, 10000.0, 300)
    p.add_argument("--kp-values", type=GAIN, nargs="+", default=[0.0, 1.0, 2.0, 5.0],
                   metavar="K", help="P gains to compare; 0 = uncontrolled (default 0 1 2 5)")
    add_case_options(p, gains=False)
    add_output_options(p, plot=True)
    p.set_defaults(handler=_cmd_locus)

    p = sub.add_parser("gain-sweep",
                       help="largest real part vs speed for families of gains (Fig. 16)")
    add_range(p, 100.0, 3000.0, 300)
    p.add_argument("--law", choices=("p", "pd"), default="p", help="controller family")
    p.add_argument("--kp-values", type=GAIN, nargs="+", default=[0.0, 1.0, 2.0, 5.0],
                   metavar="K", help="proportional gains (default 0 1 2 5)")
    p.add_argument("--kd-values", type=TIME, nargs="+", metavar="S",
                   help="derivative gains for --law pd (default 1 s)")
    add_case_options(p, gains=False)
    add_output_options(p, plot=True)
    p.set_defaults(handler=_cmd_gain_sweep)


def _cmd_stability(args: argparse.Namespace) -> int:
    case = case_from_args(args)
    target = plot_target(args.plot, args.command)
    check_speed_range(args.speed_min, args.speed_max)
    start_work()
    from oilwhirl.analyses.stability import speed_grid, stability_vs_speed  # noqa: PLC0415

    grid = speed_grid(args.speed_min, args.speed_max, args.points)
    progress = Progress(not args.json, "eigenvalues", "speeds")
    try:
        sa = stability_vs_speed(case, grid, progress=progress)
    finally:
        progress.close()
    if target is not None:
        from oilwhirl.report.plotting import plot_eigenvalues  # noqa: PLC0415
        from oilwhirl.report.style import save_figure  # noqa: PLC0415

        save_figure(plot_eigenvalues(sa), target)
    if args.json:
        emit_json(sa.as_dict())
        return EXIT_OK

    def show(v: float | None, unit: str, fmt: str = ".2f") -> str:
        return "none in range" if v is None else f"{v:{fmt}} {unit}".rstrip()

    print(f"{case.title}, {case.control.label}, "
          f"{args.speed_min:g}-{args.speed_max:g} rad/s, {args.points} speeds")
    print(f"  stability threshold      {show(sa.threshold_speed, 'rad/s')}")
    print(f"  real pair merges         {show(sa.real_pair_merge_speed, 'rad/s')}")
    print(f"  whirl ratio at threshold {show(sa.whirl_ratio_at_threshold, '', '.4f')}")
    print(f"  {sa.message}")
    if target is not None:
        print(f"  figure: {target}")
    return EXIT_OK


def _cmd_locus(args: argparse.Namespace) -> int:
    base = case_from_args(args)
    target = plot_target(args.plot, args.command)
    check_speed_range(args.speed_min, args.speed_max)
    start_work()
    import numpy as np  # noqa: PLC0415

    from oilwhirl.analyses.equilibrium import equilibrium_locus  # noqa: PLC0415
    from oilwhirl.analyses.stability import speed_grid  # noqa: PLC0415

    speed_grid(args.speed_min, args.speed_max, args.points)  # the memory check
    speeds = np.geomspace(args.speed_min, args.speed_max, args.points)
    loci = [equilibrium_locus(base.with_control(Controller.proportional(kp)), speeds)
            for kp in args.kp_values]
    if target is not None:
        from oilwhirl.report.plotting import plot_equilibrium_locus  # noqa: PLC0415
        from oilwhirl.report.style import save_figure  # noqa: PLC0415

        save_figure(plot_equilibrium_locus(loci), target)
    if args.json:
        emit_json({"loci": [loc.as_dict() for loc in loci]})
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
    base = case_from_args(args)
    target = plot_target(args.plot, args.command)
    check_speed_range(args.speed_min, args.speed_max)
    if args.law == "p" and args.kd_values is not None:
        raise InputError("--kd-values needs --law pd (the P law has no derivative gain)")
    start_work()
    from oilwhirl.analyses.stability import speed_grid, stability_vs_speed  # noqa: PLC0415

    grid = speed_grid(args.speed_min, args.speed_max, args.points)
    if args.law == "p":
        controllers = [Controller.proportional(kp) for kp in args.kp_values]
    else:
        controllers = [Controller.pd(kp, kd) for kp in args.kp_values
                       for kd in (args.kd_values or [1.0])]
    family = [stability_vs_speed(base.with_control(c), grid) for c in controllers]
    if target is not None:
        from oilwhirl.report.plotting import plot_max_real_part  # noqa: PLC0415
        from oilwhirl.report.style import save_figure  # noqa: PLC0415

        title = "(a) P controller" if args.law == "p" else "(b) PD controller"
        save_figure(plot_max_real_part([family], titles=[title]), target)
    if args.json:
        emit_json({"law": args.law, "speeds": grid.tolist(), "results": [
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

