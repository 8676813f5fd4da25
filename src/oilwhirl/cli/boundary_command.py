"""``oilwhirl boundary``: stability boundaries traced in a plane of two parameters."""

from __future__ import annotations

import argparse
from typing import Any

from oilwhirl.cli.common import (
    SPEED,
    Progress,
    add_case_options,
    add_output_options,
    case_from_args,
    emit_json,
    plot_target,
    positive,
    result_out,
    run_exit_status,
    save_result,
    start_work,
)
from oilwhirl.model.options import BOUNDARY_STEP

STEP = positive("dimensionless", "step")


def register(sub: Any) -> None:
    """Add the subcommand to the ``oilwhirl`` parser."""
    p = sub.add_parser("boundary", help="trace stability boundaries (period doubling, fold, "
                       "Neimark-Sacker of the unbalance response; Hopf of the balanced "
                       "rotor) in a plane of two parameters")
    p.add_argument("--x", default="speed", metavar="PARAM",
                   help="horizontal axis: 'speed' (default) or a dotted case path")
    p.add_argument("--x-range", metavar="A:B",
                   help="its range, with units ('300:2500', '0:10'); default 300:3000 "
                   "rad/s for the speed")
    p.add_argument("--y", required=True, metavar="PARAM",
                   help="vertical axis: a dotted case path such as "
                   "rotor.unbalance_eccentricity, control.kp, control.kd, or 'speed'")
    p.add_argument("--y-range", required=True, metavar="A:B",
                   help="its range, with units ('1 um:30 um', '1 ms:1 s')")
    p.add_argument("--speed", type=SPEED, metavar="W",
                   help="the fixed speed when neither axis is the speed")
    p.add_argument("--log-x", action="store_true", help="trace in log x")
    p.add_argument("--log-y", action="store_true", help="trace in log y")
    p.add_argument("--curves", default="forced,hopf", metavar="LIST",
                   help="which boundaries, comma-separated: forced (the unbalance "
                   "response's), hopf (the balanced rotor's), cycle_fold (the fold of its "
                   "whirl cycles, speed on x); default forced,hopf")
    p.add_argument("--step", type=STEP, default=BOUNDARY_STEP, metavar="S",
                   help=f"arclength step as a fraction of the plane (default {BOUNDARY_STEP:g})")
    add_case_options(p)
    add_output_options(p, plot=True, out=True)
    p.set_defaults(handler=_cmd_boundary)


def _range(text: str | None, path: str, option: str) -> tuple[float, float]:
    from oilwhirl.errors import InputError  # noqa: PLC0415
    from oilwhirl.model.case import parameter  # noqa: PLC0415
    from oilwhirl.model.units import parse_quantity  # noqa: PLC0415

    if text is None:
        if path == "speed":
            return 300.0, 3000.0
        raise InputError(f"{option} is needed for {path!r} (e.g. {option} 0:10)")
    kind = "angular_speed" if path == "speed" else parameter(path).kind
    if kind == "choice":
        raise InputError(f"{option.replace('-range', '')} {path!r} is a choice, not a number: "
                         "a boundary's axes are numeric case parameters or speed")
    parts = text.split(":")
    if len(parts) != 2:
        raise InputError(f"{option} {text!r}: expected A:B, e.g. '1 um:30 um'")
    lo, hi = (parse_quantity(part.strip(), kind, option) for part in parts)
    if not hi > lo:
        raise InputError(f"{option} {text!r}: the end must be above the start")
    return lo, hi


def _cmd_boundary(args: argparse.Namespace) -> int:
    from oilwhirl.errors import InputError  # noqa: PLC0415

    case = case_from_args(args)
    kinds = tuple(k.strip() for k in args.curves.split(",") if k.strip())
    if not kinds:
        raise InputError("--curves: expected forced, hopf or forced,hopf")
    if args.speed is not None and "speed" in (args.x, args.y):
        raise InputError("--speed fixes the speed of a plane without it; here the speed is "
                         "an axis (drop --speed, or give its range with --x-range/--y-range)")
    x_range = _range(args.x_range, args.x, "--x-range")
    y_range = _range(args.y_range, args.y, "--y-range")
    target = plot_target(args.plot, "boundary")
    out = result_out(args)
    start_work()
    from oilwhirl.analyses.boundary import axis_unit, stability_boundary  # noqa: PLC0415

    progress = Progress(not args.json, what="tracing",
                        unit="curves")
    try:
        result = stability_boundary(case, args.x, args.y, x_range, y_range, kinds=kinds,
                                    speed=args.speed, log_x=args.log_x, log_y=args.log_y,
                                    step=args.step, progress=progress)
    finally:
        progress.close()
    if target is not None:
        from oilwhirl.report.plot_bifurcations import plot_boundary  # noqa: PLC0415
        from oilwhirl.report.style import save_figure  # noqa: PLC0415

        save_figure(plot_boundary(result, axis_unit(args.x), axis_unit(args.y)), target)
    report = result.as_dict()
    report["figures"] = [str(target)] if target is not None else []
    save_result(report, out, f"stability boundaries in ({args.x}, {args.y})",
                announce=not args.json)
    if args.json:
        emit_json(report)
        return run_exit_status("boundary", result.status, result.message, report["figures"])
    print(f"{case.title}, {case.control.label}: stability boundaries in ({args.x}, "
          f"{args.y}), {len(result.curves)} curve(s)")
    for curve in result.curves:
        (xa, ya), (xb, yb) = curve.points[0], curve.points[-1]
        print(f"  {curve.kind.replace('_', ' ')}: {curve.points.shape[0]} points from "
              f"({xa:.6g}, {ya:.6g}) to ({xb:.6g}, {yb:.6g})")
    for message in result.messages:
        print(f"  {message}")
    if target is not None:
        print(f"  figure: {target}")
    return run_exit_status("boundary", result.status, result.message, report["figures"])
