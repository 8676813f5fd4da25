"""``oilwhirl runup``: a speed ramp up, down or both, its bins, files and diagrams."""

from __future__ import annotations

import argparse
import math
from typing import Any

from oilwhirl.cli.common import (
    SPEED,
    Progress,
    add_case_options,
    add_output_options,
    case_from_args,
    clearance_fraction,
    count,
    emit_json,
    plot_prefix,
    positive,
    run_exit_status,
    start_work,
    write_figures,
)
from oilwhirl.cli.simulate import (
    add_file_options,
    add_schedule_options,
    add_solver_options,
    check_switch_times,
    schedule_from_args,
)
from oilwhirl.errors import InputError
from oilwhirl.model.options import DEFAULT_BINS, DEFAULT_ONSET_THRESHOLD
from oilwhirl.results.paths import check_output_path

RATE = positive("angular_acceleration", "rate")


def register(sub: Any) -> None:
    """Add ``runup`` to the ``oilwhirl`` parser."""

    p = sub.add_parser("runup", help="run-up / run-down through a speed ramp: waterfall, "
                       "hysteresis, bifurcation diagram")
    p.add_argument("--speed-min", type=SPEED, required=True, metavar="A",
                   help="lowest speed of the ramp (rad/s, or with a unit: '3000 rpm')")
    p.add_argument("--speed-max", type=SPEED, required=True, metavar="B",
                   help="highest speed of the ramp")
    p.add_argument("--rate", type=RATE, required=True, metavar="R",
                   help="speed change per second: rad/s^2, or with a unit ('100 rpm/s')")
    way = p.add_mutually_exclusive_group()
    way.add_argument("--down", action="store_true", help="run down from B to A instead")
    way.add_argument("--both", action="store_true",
                     help="run up from A to B, then down again from the state reached")
    p.add_argument("--bins", type=count(2), default=DEFAULT_BINS, metavar="N",
                   help=f"speed bins per ramp (default {DEFAULT_BINS}: 2 %% of the range)")
    p.add_argument("--onset-threshold", type=clearance_fraction, default=DEFAULT_ONSET_THRESHOLD,
                   metavar="X",
                   help="subsynchronous amplitude, as a fraction of the clearance in (0, 1), "
                   "that marks onset (up) and offset (down) of self-excited vibration "
                   f"(default {DEFAULT_ONSET_THRESHOLD:g})")
    p.add_argument("--keep", choices=("all", "decimated", "bins"), default="all",
                   help="what each ramp keeps of its history once binned: every sample "
                   "(default), every 8th (enough for the time-history figure), or none "
                   "(the bins only; no --out data and no history figure)")
    add_schedule_options(p)
    add_solver_options(p)
    add_file_options(p)
    add_case_options(p)
    add_output_options(p)
    p.add_argument("--plot", metavar="PREFIX",
                   help="write PREFIX_waterfall.png, PREFIX_amplitude.png, "
                   "PREFIX_bifurcation.png, PREFIX_history.png")
    p.set_defaults(handler=_cmd_runup)


def _direction(args: argparse.Namespace) -> str:
    return "both" if args.both else "down" if args.down else "up"


def _check(args: argparse.Namespace) -> None:
    if not args.speed_max > args.speed_min:
        raise InputError(f"--speed-max ({args.speed_max:g} rad/s) must be above --speed-min "
                         f"({args.speed_min:g} rad/s); --down runs from the maximum to the "
                         "minimum")
    duration = (args.speed_max - args.speed_min) / args.rate
    check_switch_times(args, duration * (2 if args.both else 1), "the end of the run")


def _write(ru: Any, out: Any, report: dict[str, Any]) -> list[str]:
    from oilwhirl.results.files import write_simulation  # noqa: PLC0415

    written: list[str] = []
    for ramp in ru.ramps:
        target = out if len(ru.ramps) == 1 else out.with_name(
            f"{out.stem}_{ramp.direction}{out.suffix}")
        summary = {"runup": {k: v for k, v in report.items() if k not in ("out", "figures")},
                   "ramp": ramp.direction, "t_offset": ramp.t_offset}
        written += [str(f) for f in write_simulation(ramp.simulation, target, summary)]
    return written


def _print(ru: Any, written: list[str]) -> None:
    c = ru.case.bearing.radial_clearance
    totals = ru.totals()
    print(f"{ru.case.title}, {ru.case.control.label}, {ru.speed_min:g}-{ru.speed_max:g} "
          f"rad/s at {ru.rate:g} rad/s^2: {ru.status} ({ru.message})")
    print(f"  {totals.get('steps', 0)} steps, {totals.get('rejected_steps', 0)} rejected, "
          f"{sum(r.simulation.wall_time_s for r in ru.ramps):.3f} s")
    for ramp in ru.ramps:
        kind = "onset" if ramp.direction == "up" else "offset"
        cross = ("none in the range" if ramp.crossing_speed is None
                 else f"{ramp.crossing_speed:.1f} rad/s")
        print(f"  run-{ramp.direction}: {kind} of subsynchronous vibration "
              f"(> {ru.onset_threshold:g} c): {cross}")
        print("     speed [rad/s]  amp y/c  amp z/c   1x/c  sub/c  sub ratio  max e/c")
        step = max(1, ramp.speeds.size // 12)
        for i in range(0, ramp.speeds.size, step):
            if not math.isfinite(ramp.amplitude_y[i]):
                continue
            print(f"     {ramp.speeds[i]:13.1f}  {ramp.amplitude_y[i] / c:7.4f}  "
                  f"{ramp.amplitude_z[i] / c:7.4f}  {ramp.synchronous_amplitude[i] / c:5.3f}"
                  f"  {ramp.subsynchronous_amplitude[i] / c:5.3f}  "
                  + (f"{ramp.subsynchronous_ratio[i]:9.3f}" if ramp.subsynchronous_amplitude[i]
                     >= 0.1 * ru.onset_threshold * c else f"{'-':>9}")
                  + f"  {ramp.max_eccentricity_ratio[i]:7.4f}")
    if ru.hysteresis is not None:
        print(f"  hysteresis (onset - offset): {ru.hysteresis:.1f} rad/s")
    for f in written:
        print(f"  wrote {f}")


def _cmd_runup(args: argparse.Namespace) -> int:
    case = case_from_args(args)
    _check(args)
    if args.keep == "bins" and args.out:
        raise InputError("--keep bins keeps no history to write with --out (keep "
                         "'decimated' or 'all')")
    out = check_output_path(args.out, force=args.force) if args.out else None
    if out is not None and args.both:
        for d in ("up", "down"):
            check_output_path(out.with_name(f"{out.stem}_{d}{out.suffix}"), force=args.force)
    prefix = plot_prefix(args.plot, "runup")
    start_work()
    from oilwhirl.analyses.runup import run_up  # noqa: PLC0415

    progress = Progress(not args.json)
    try:
        ru = run_up(case, args.speed_min, args.speed_max, args.rate,
                    direction=_direction(args), bins=args.bins,
                    onset_threshold=args.onset_threshold,
                    schedule=schedule_from_args(args, case), method=args.method,
                    rtol=args.rtol, atol=args.atol, samples_per_period=args.samples_per_period,
                    max_steps=args.max_steps, contact_ratio=args.contact_ratio,
                    keep=args.keep, progress=progress)
    finally:
        progress.close()
    report = ru.as_dict()
    report["out"] = _write(ru, out, report) if out is not None else []
    if prefix is not None:
        from oilwhirl.report.plot_runup import runup_figures  # noqa: PLC0415

        report["figures"] = write_figures(runup_figures(ru), prefix)
    else:
        report["figures"] = []
    if args.json:
        emit_json(report)
    else:
        _print(ru, report["out"] + report["figures"])
    return run_exit_status("runup", ru.status, ru.message, report["out"] + report["figures"])
