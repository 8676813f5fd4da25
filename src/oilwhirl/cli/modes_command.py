"""``oilwhirl modes``: damped natural frequencies and mode shapes at one speed."""

from __future__ import annotations

import argparse
import math
from typing import Any

from oilwhirl.cli.common import (
    EXIT_OK,
    add_case_options,
    add_output_options,
    add_speed,
    case_from_args,
    emit_json,
    start_work,
)


def register(sub: Any) -> None:
    """Add ``modes`` to the ``oilwhirl`` parser."""
    p = sub.add_parser("modes", help="damped natural frequencies, log decrements, whirl "
                       "directions and mode shapes at one speed, on every rotor model")
    add_speed(p)
    add_case_options(p)
    add_output_options(p)
    p.set_defaults(handler=_cmd_modes)


def _cmd_modes(args: argparse.Namespace) -> int:
    case = case_from_args(args)
    start_work()
    from oilwhirl.analyses.modes import modes  # noqa: PLC0415

    ma = modes(case, args.speed)
    if args.json:
        emit_json(ma.as_dict())
        return EXIT_OK
    print(f"{case.title}, {case.rotor.model} rotor, {case.control.label}, speed "
          f"{ma.speed:g} rad/s ({ma.speed * 30 / math.pi:g} rpm)")
    print(f"  {'mode':>4}  {'frequency [rad/s]':>17}  {'[Hz]':>9}  {'/ speed':>8}  "
          f"{'log dec':>9}  whirl     moves most at")
    for k, freq in enumerate(ma.natural_frequencies):
        sizes = abs(ma.mode_shapes[k]).sum(axis=1)
        station = ma.stations[int(sizes.argmax())]
        print(f"  {k + 1:>4}  {freq:>17.6g}  {freq / (2 * math.pi):>9.5g}  "
              f"{freq / ma.speed:>8.4f}  {ma.log_decrements[k]:>9.4g}  "
              f"{ma.whirl_directions[k]:<8}  {station}")
    if ma.overdamped.size:
        print("  overdamped (real eigenvalues) [1/s]: "
              + ", ".join(f"{x:.6g}" for x in ma.overdamped))
    print("stable" if ma.is_stable else "UNSTABLE: a mode grows (negative log decrement)")
    return EXIT_OK
