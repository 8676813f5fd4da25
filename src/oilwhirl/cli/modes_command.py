"""``oilwhirl modes`` and ``campbell``: damped natural frequencies and mode shapes at one
speed, and against speed."""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import Any

from oilwhirl.cli.common import (
    EXIT_OK,
    add_case_options,
    add_output_options,
    add_range,
    add_speed,
    case_from_args,
    emit_json,
    plot_target,
    start_work,
)
from oilwhirl.model.options import check_speed_range


def register(sub: Any) -> None:
    """Add ``modes`` to the ``oilwhirl`` parser."""
    p = sub.add_parser("modes", help="damped natural frequencies, log decrements, whirl "
                       "directions and mode shapes at one speed, on every rotor model")
    add_speed(p)
    add_case_options(p)
    add_output_options(p, plot=True)
    p.set_defaults(handler=_cmd_modes)

    p = sub.add_parser("campbell", help="Campbell diagram: damped natural frequencies and "
                       "log decrements against speed, and the critical speeds")
    add_range(p, None, None, 200)
    add_case_options(p)
    add_output_options(p, plot=True)
    p.set_defaults(handler=_cmd_campbell)


def _draw(target: Path | None, drawing: str, result: Any) -> None:
    """Draw ``result`` with :mod:`oilwhirl.report.plot_modes`' ``drawing`` into
    ``target`` (loading matplotlib only when a figure is asked for)."""
    if target is None:
        return
    from oilwhirl.report import plot_modes  # noqa: PLC0415
    from oilwhirl.report.style import save_figure  # noqa: PLC0415

    save_figure(getattr(plot_modes, drawing)(result), target)


def _cmd_modes(args: argparse.Namespace) -> int:
    case = case_from_args(args)
    target = plot_target(args.plot, args.command)
    start_work()
    from oilwhirl.analyses.modes import modes  # noqa: PLC0415

    ma = modes(case, args.speed)
    _draw(target, "plot_mode_shapes", ma)
    if args.json:
        emit_json(ma.as_dict())
        return EXIT_OK
    print(f"{case.title}, {case.rotor_label} rotor, {case.control.label}, speed "
          f"{ma.speed:g} rad/s ({ma.speed * 30 / math.pi:g} rpm)")
    print(f"  {'mode':>4}  {'frequency [rad/s]':>17}  {'[Hz]':>9}  {'/ speed':>8}  "
          f"{'log dec':>9}  whirl     moves most at")
    for k, (freq, station) in enumerate(zip(ma.natural_frequencies, ma.dominant_stations,
                                            strict=True)):
        print(f"  {k + 1:>4}  {freq:>17.6g}  {freq / (2 * math.pi):>9.5g}  "
              f"{freq / ma.speed:>8.4f}  {ma.log_decrements[k]:>9.4g}  "
              f"{ma.whirl_directions[k]:<8}  {station}")
    if ma.overdamped.size:
        print("  overdamped (real eigenvalues) [1/s]: "
              + ", ".join(f"{x:.6g}" for x in ma.overdamped))
    print("stable" if ma.is_stable else "UNSTABLE: a mode grows (negative log decrement)")
    if target is not None:
        print(f"  figure: {target}")
    return EXIT_OK


def _cmd_campbell(args: argparse.Namespace) -> int:
    case = case_from_args(args)
    target = plot_target(args.plot, args.command)
    check_speed_range(args.speed_min, args.speed_max)
    start_work()
    import numpy as np  # noqa: PLC0415

    from oilwhirl.analyses.modes import campbell  # noqa: PLC0415

    cd = campbell(case, np.linspace(args.speed_min, args.speed_max, args.points))
    _draw(target, "plot_campbell", cd)
    if args.json:
        emit_json(cd.as_dict())
        return EXIT_OK
    print(f"{case.title}, {case.rotor_label} rotor, {case.control.label}, "
          f"{args.speed_min:g}-{args.speed_max:g} rad/s, {args.points} speeds")
    if cd.critical_speeds:
        for s, k in cd.critical_speeds:
            print(f"  critical speed {s:.6g} rad/s ({s * 30 / math.pi:.6g} rpm): mode {k + 1} "
                  "(forward) crosses 1x")
    else:
        print("  no forward mode crosses 1x in the range")
    growing = cd.growing_from
    print("  every mode is damped over the range" if growing is None else
          f"  a mode grows from {growing:g} rad/s on (negative log decrement)")
    if target is not None:
        print(f"  figure: {target}")
    return EXIT_OK
