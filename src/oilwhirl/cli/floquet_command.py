"""``oilwhirl floquet``: the periodic unbalance response at one speed and its stability."""

from __future__ import annotations

import argparse
from typing import Any

from oilwhirl.cli.common import (
    EXIT_OK,
    add_case_options,
    add_output_options,
    add_speed,
    case_from_args,
    count,
    emit_json,
    plot_target,
    result_out,
    save_result,
    start_work,
)
from oilwhirl.interrupt import deferred_interrupt


def register(sub: Any) -> None:
    """Add the subcommand to the ``oilwhirl`` parser."""
    p = sub.add_parser("floquet", help="periodic unbalance response and its Floquet "
                       "multipliers (shooting)")
    add_speed(p)
    p.add_argument("--segments", type=count(1), default=1, metavar="N",
                   help="multiple shooting over N arcs of the period (default 1: single "
                   "shooting); for strongly unstable orbits near the shell")
    add_case_options(p)
    add_output_options(p, plot=True, out=True)
    p.set_defaults(handler=_cmd_floquet)


def _cmd_floquet(args: argparse.Namespace) -> int:
    case = case_from_args(args)
    target = plot_target(args.plot, "floquet")
    out = result_out(args)
    if args.segments > 64:
        from oilwhirl.errors import InputError  # noqa: PLC0415

        raise InputError(f"--segments must be at most 64, got {args.segments}")
    start_work()
    from oilwhirl.analyses.floquet import floquet  # noqa: PLC0415

    with deferred_interrupt():  # Ctrl-C between Newton iterations, never inside numba
        result = floquet(case, args.speed, segments=args.segments)
    if target is not None:
        from oilwhirl.report.plotting import plot_floquet  # noqa: PLC0415
        from oilwhirl.report.style import save_figure  # noqa: PLC0415

        save_figure(plot_floquet(result), target)
    report = {**result.as_dict(), "figures": [str(target)] if target is not None else []}
    save_result(report, out, f"Floquet analysis at {result.speed:g} rad/s",
                announce=not args.json)
    if args.json:
        emit_json(report)
        return EXIT_OK
    print(f"{case.title}, {case.control.label}, speed {result.speed:g} rad/s: periodic "
          f"unbalance response (period {result.period * 1e3:.4g} ms)")
    for z in result.multipliers:
        print(f"  multiplier {z.real:+.6f} {z.imag:+.6f}j   |mu| = {abs(z):.6f}")
    verdict = "stable" if result.stable else "UNSTABLE"
    print(f"  {verdict}: largest |multiplier| {result.max_multiplier_modulus:.6f}; max e/c "
          f"on the orbit {result.max_eccentricity_ratio:.5f}")
    print(f"  shooting residual {result.shooting_residual:.1e} (scaled), multiplier check "
          f"{result.multiplier_check:.1e}, {result.newton_iterations} Newton iterations")
    if target is not None:
        print(f"  figure: {target}")
    return EXIT_OK
