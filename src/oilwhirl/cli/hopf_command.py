"""``oilwhirl hopf``: where the balanced rotor's equilibrium loses stability, and whether
the whirl born there is subcritical or supercritical."""

from __future__ import annotations

import argparse
from typing import Any

from oilwhirl.cli.common import (
    EXIT_OK,
    SPEED,
    add_case_options,
    add_output_options,
    case_from_args,
    emit_json,
    plot_target,
    result_out,
    save_result,
    start_work,
)
from oilwhirl.interrupt import deferred_interrupt
from oilwhirl.model.options import HOPF_SPEED_RANGE


def register(sub: Any) -> None:
    """Add the subcommand to the ``oilwhirl`` parser."""
    p = sub.add_parser("hopf", help="Hopf point of the balanced rotor: speed, whirl ratio and "
                       "first Lyapunov coefficient (subcritical or supercritical)")
    p.add_argument("--speed-min", type=SPEED, default=HOPF_SPEED_RANGE[0], metavar="A",
                   help=f"lowest speed searched (default {HOPF_SPEED_RANGE[0]:g} rad/s)")
    p.add_argument("--speed-max", type=SPEED, default=HOPF_SPEED_RANGE[1], metavar="B",
                   help=f"highest speed searched (default {HOPF_SPEED_RANGE[1]:g} rad/s)")
    add_case_options(p)
    add_output_options(p, plot=True, out=True)
    p.set_defaults(handler=_cmd_hopf)


def _cmd_hopf(args: argparse.Namespace) -> int:
    from oilwhirl.errors import InputError  # noqa: PLC0415

    case = case_from_args(args)
    if not args.speed_max > args.speed_min:
        raise InputError(f"--speed-max ({args.speed_max:g} rad/s) must be above --speed-min "
                         f"({args.speed_min:g} rad/s)")
    out = result_out(args)
    target = plot_target(args.plot, "hopf")
    start_work()
    from oilwhirl.analyses.hopf import hopf_point  # noqa: PLC0415
    from oilwhirl.errors import NotFoundError  # noqa: PLC0415

    try:
        with deferred_interrupt():  # Ctrl-C between speeds, never inside numba
            hp = hopf_point(case, speed_min=args.speed_min, speed_max=args.speed_max)
    except NotFoundError as exc:  # no Hopf point in the range is an answer, not a failure
        report: dict[str, Any] = {"control": case.control.as_dict(), "hopf_speed": None,
                                  "status": "not_found", "message": str(exc),
                                  "speed_range": [args.speed_min, args.speed_max],
                                  "figures": []}  # nothing to draw
        save_result(report, out, "Hopf point of the balanced rotor",
                    announce=not args.json)
        if args.json:
            emit_json(report)
        else:
            print(f"{case.title}, {case.control.label}, without unbalance: no Hopf point in "
                  f"{args.speed_min:g}-{args.speed_max:g} rad/s: {exc}")
        return EXIT_OK
    report = {**hp.as_dict(), "status": "ok", "message": "found", "speed_range": [
        args.speed_min, args.speed_max], "figures": [] if target is None else [str(target)]}
    if target is not None:
        import numpy as np  # noqa: PLC0415

        from oilwhirl.analyses.hopf import balanced  # noqa: PLC0415
        from oilwhirl.analyses.stability import stability_vs_speed  # noqa: PLC0415
        from oilwhirl.report.plot_bifurcations import plot_hopf  # noqa: PLC0415
        from oilwhirl.report.style import save_figure  # noqa: PLC0415

        near = np.linspace(max(args.speed_min, 0.6 * hp.hopf_speed),
                           min(args.speed_max, 1.4 * hp.hopf_speed), 200)
        save_figure(plot_hopf(hp, stability_vs_speed(balanced(case), near)), target)
    save_result(report, out, "Hopf point of the balanced rotor",
                announce=not args.json)
    if args.json:
        emit_json(report)
        return EXIT_OK
    print(f"{case.title}, {case.control.label}, without unbalance: Hopf point at "
          f"{hp.hopf_speed:.6f} rad/s")
    print(f"  whirl frequency {hp.whirl_frequency:.4f} rad/s, whirl ratio {hp.whirl_ratio:.5f}")
    print(f"  first Lyapunov coefficient {hp.first_lyapunov_coefficient:+.6g} "
          f"(+- {hp.lyapunov_accuracy:.1g}): {hp.hopf_type}")
    if hp.hopf_type == "subcritical":
        print("  an unstable whirl cycle exists below this speed: a large enough "
              "disturbance starts whirl there (oilwhirl continue --orbit whirl)")
    else:
        print("  a small stable whirl grows from this speed on"
              " (oilwhirl continue --orbit whirl follows it)")
    return EXIT_OK
