"""``oilwhirl continue``: a branch of periodic orbits followed in speed: the unbalance
response (``--orbit forced``) with the speeds where it loses or regains stability, or the
balanced rotor's whirl limit cycle from its Hopf point (``--orbit whirl``) with its folds."""

from __future__ import annotations

import argparse
from typing import Any

from oilwhirl.cli.common import (
    SPEED,
    Progress,
    add_case_options,
    add_output_options,
    case_from_args,
    contact_ratio,
    count,
    emit_json,
    plot_target,
    positive,
    result_out,
    run_exit_status,
    save_result,
    start_work,
)
from oilwhirl.interrupt import deferred_interrupt
from oilwhirl.model.options import (
    MAX_ECCENTRICITY_RATIO,
    MAX_POINTS_FORCED,
    MAX_POINTS_WHIRL,
    SPEED_TOL,
)

SPEED_TOLERANCE = positive("angular_speed", "speed tolerance")


def register(sub: Any) -> None:
    """Add ``continue`` to the ``oilwhirl`` parser."""
    p = sub.add_parser("continue", help="follow the periodic unbalance response (or the "
                       "whirl limit cycle) in speed by pseudo-arclength and locate period "
                       "doubling, fold, Neimark-Sacker and Hopf points")
    p.add_argument("--speed-min", type=SPEED, required=True, metavar="A",
                   help="where the branch starts (rad/s, or with a unit)")
    p.add_argument("--speed-max", type=SPEED, required=True, metavar="B",
                   help="where it ends")
    p.add_argument("--orbit", choices=("forced", "whirl"), default="forced",
                   help="forced: the periodic unbalance response, from A to B (default); "
                   "whirl: the balanced rotor's limit cycle, from its Hopf point (which must "
                   "lie in A-B) until it leaves A-B or nears the shell")
    p.add_argument("--down", action="store_true", help="start at B and go down to A "
                   "(forced orbit)")
    p.add_argument("--switch", action="store_true",
                   help="forced orbit: at each period doubling also follow the period-2 "
                   "orbit born there (the half-frequency response), over A-B")
    p.add_argument("--max-eccentricity", type=contact_ratio, metavar="E",
                   help="whirl orbit: stop when the film's e/c exceeds this "
                   f"(default {MAX_ECCENTRICITY_RATIO:g})")
    p.add_argument("--max-points", type=count(2), metavar="N",
                   help="stop a branch after N points, saying so (default "
                   f"{MAX_POINTS_FORCED} for the forced orbit, {MAX_POINTS_WHIRL} for the "
                   "whirl cycle)")
    p.add_argument("--speed-tol", type=SPEED_TOLERANCE, default=SPEED_TOL, metavar="DW",
                   help=f"rad/s to which bifurcations are located (default {SPEED_TOL:g})")
    add_case_options(p)
    add_output_options(p, plot=True, out=True)
    p.set_defaults(handler=_cmd_continue)


def _cmd_continue(args: argparse.Namespace) -> int:
    from oilwhirl.errors import InputError  # noqa: PLC0415

    case = case_from_args(args)
    if not args.speed_max > args.speed_min:
        raise InputError(f"--speed-max ({args.speed_max:g} rad/s) must be above --speed-min "
                         f"({args.speed_min:g} rad/s); --down goes from the maximum down")
    target = plot_target(args.plot, "continue")
    out = result_out(args)
    if args.orbit == "whirl":
        for flag, given in (("--down", args.down), ("--switch", args.switch)):
            if given:
                raise InputError(f"{flag} applies to --orbit forced; the whirl branch starts "
                                 "at its Hopf point and goes where the cycle goes")
        start_work()
        with deferred_interrupt():
            return _continue_whirl(args, case, target, out)
    if args.max_eccentricity is not None:
        raise InputError("--max-eccentricity applies to --orbit whirl; the forced branch "
                         "stops where its orbit touches the shell")
    start_work()
    branch, switched, failed, interrupted = _follow_forced(args, case)
    if target is not None:
        _draw_forced(case, _ends(args), branch, switched, target)
    status, message = _outcome(branch, switched, failed, interrupted)
    report = branch.as_dict()
    # The run's own outcome, which the exit status gives too; the period-1 branch's
    # ending is its "branch_status".
    report["branch_status"], report["branch_message"] = branch.status, branch.message
    report["status"], report["message"] = status, message
    report["complete"] = status == "ok"
    if args.switch:
        report["period_doubled_branches"] = [s.as_dict() for s in switched] + failed
    report["figures"] = [str(target)] if target is not None else []
    save_result(report, out, "periodic unbalance response continued in speed",
                announce=not args.json)
    if args.json:
        emit_json(report)
    else:
        _print_forced(args, case, branch, switched, failed, target)
    return run_exit_status("continue", status, message, report["figures"])


def _follow_forced(args: argparse.Namespace, case: Any
                   ) -> tuple[Any, list[Any], list[dict[str, Any]], bool]:
    """The forced branch and, with ``--switch``, the period-2 branches at its doublings;
    the doublings no branch could be switched onto; whether Ctrl-C stopped the run."""
    from oilwhirl.analyses.continuation import (  # noqa: PLC0415
        already_followed,
        continue_periodic,
        switch_at_period_doubling,
    )
    from oilwhirl.errors import ConvergenceError, SimulationError, status_of  # noqa: PLC0415

    progress = Progress(not args.json, what="continuing", unit="rad/s")
    switched: list[Any] = []
    failed: list[dict[str, Any]] = []
    max_points = args.max_points or MAX_POINTS_FORCED
    # One Ctrl-C region over the branch and its switches: a Ctrl-C stops the piece that
    # runs and every piece after it, and what finished is reported and drawn.
    with deferred_interrupt() as sigint:
        try:
            branch = continue_periodic(case, args.speed_min, args.speed_max,
                                       direction="down" if args.down else "up",
                                       speed_tol=args.speed_tol, max_points=max_points,
                                       progress=progress)
            for b in branch.bifurcations if args.switch else ():
                if sigint.requested:
                    break
                if b.kind != "period_doubling" or already_followed(switched, b,
                                                                   args.speed_tol):
                    continue
                try:
                    switched.append(switch_at_period_doubling(
                        branch, b, speed_min=args.speed_min, speed_max=args.speed_max,
                        speed_tol=args.speed_tol, max_points=max_points))
                except (ConvergenceError, SimulationError) as exc:
                    failed.append({"from_speed": b.speed, "status": status_of(exc),
                                   "message": str(exc)})
        finally:
            progress.close()
        return branch, switched, failed, sigint.requested


def _ends(args: argparse.Namespace) -> tuple[float, float]:
    return ((args.speed_max, args.speed_min) if args.down
            else (args.speed_min, args.speed_max))


def _outcome(branch: Any, switched: list[Any], failed: list[dict[str, Any]],
             interrupted: bool) -> tuple[str, str]:
    """The run's status and message: the first branch that did not finish decides them,
    then the first doubling no branch could be switched onto, then a Ctrl-C."""
    worst = next((s for s in switched if s.status != "ok"), branch)
    status, message = worst.status, worst.message
    if failed and status == "ok":
        status, message = failed[0]["status"], failed[0]["message"]
    if interrupted and status != "interrupted":
        status, message = "interrupted", ("interrupted before the period-2 branches were "
                                          "all followed; those finished are kept")
    return status, message


def _draw_forced(case: Any, ends: tuple[float, float], branch: Any, switched: list[Any],
                 target: Any) -> None:
    import numpy  # noqa: PLC0415 - not needed to read the command line

    from oilwhirl.analyses.stability import stability_vs_speed  # noqa: PLC0415
    from oilwhirl.report.plot_bifurcations import plot_branch  # noqa: PLC0415
    from oilwhirl.report.style import save_figure  # noqa: PLC0415

    lo, hi = min(ends), max(ends)
    threshold = stability_vs_speed(case, numpy.linspace(lo, max(hi, 2 * hi), 400)
                                   ).threshold_speed
    save_figure(plot_branch(branch, threshold, switched), target)


def _print_forced(args: argparse.Namespace, case: Any, branch: Any, switched: list[Any],
                  failed: list[dict[str, Any]], target: Any) -> None:
    start, end = _ends(args)
    print(f"{case.title}, {case.control.label}: periodic unbalance response from "
          f"{start:g} to {end:g} rad/s, {branch.speeds.size} points: {branch.status} "
          f"({branch.message})")
    for b in branch.bifurcations:
        pair = " (two multipliers cross together)" if b.multiplicity > 1 else ""
        print(f"  {b.kind.replace('_', ' ')} at {b.speed:.4f} rad/s: the response "
              f"{b.change}{pair} (multiplier {b.multiplier.real:+.6f} "
              f"{b.multiplier.imag:+.6f}j)")
    if not branch.bifurcations:
        stable = "stable" if branch.stable.all() else "unstable"
        print(f"  no bifurcation: the response is {stable} all along")
    for s in switched:
        _print_switched(s, case.bearing.radial_clearance)
    for f in failed:
        print(f"  no period-2 branch from {f['from_speed']:.4f} rad/s: {f['message']}")
    if target is not None:
        print(f"  figure: {target}")


def _print_switched(s: Any, c: float) -> None:
    w0 = s.speeds[0]
    side = "above" if s.speeds[1] > w0 else "below"
    stable = s.stable[1:]
    state = ("stable" if stable.all() else "unstable" if not stable.any()
             else "stable in parts")
    kind = ("supercritical: the half-frequency response grows gently from it" if
            side == "above" and stable[:3].all() else
            "subcritical: the period-2 orbit leaves it backwards, unstable, so the response "
            "jumps to a distant orbit" if side == "below" and not stable[:3].any() else
            "neither plainly sub- nor supercritical")
    print(f"  period-2 orbit from {w0:.4f} rad/s: it leaves {side} it, {state}; {kind}")
    k = int(s.amplitudes.argmax())
    print(f"    {s.speeds.size} points, {s.speeds.min():.4g}-{s.speeds.max():.4g} rad/s, "
          f"largest {s.amplitudes[k] / c:.4f} c at {s.speeds[k]:.4g} rad/s; {s.status}: "
          f"{s.message}")
    for b in s.bifurcations:
        print(f"    {b.kind.replace('_', ' ')} of the period-2 orbit at {b.speed:.4f} rad/s")


def _continue_whirl(args: argparse.Namespace, case: Any, target: Any, out: Any) -> int:
    from oilwhirl.analyses.hopf import hopf_point  # noqa: PLC0415
    from oilwhirl.analyses.whirl import continue_whirl  # noqa: PLC0415

    hp = hopf_point(case, speed_min=args.speed_min, speed_max=args.speed_max)
    progress = Progress(not args.json, what="following the cycle",
                        unit="e/c")
    try:
        branch = continue_whirl(case, hopf=hp, speed_min=args.speed_min,
                                speed_max=args.speed_max, speed_tol=args.speed_tol,
                                max_eccentricity_ratio=(args.max_eccentricity
                                                        or MAX_ECCENTRICITY_RATIO),
                                max_points=args.max_points or MAX_POINTS_WHIRL,
                                progress=progress)
    finally:
        progress.close()
    if target is not None:
        from oilwhirl.report.plot_bifurcations import plot_whirl_branch  # noqa: PLC0415
        from oilwhirl.report.style import save_figure  # noqa: PLC0415

        save_figure(plot_whirl_branch(branch), target)
    report = branch.as_dict()
    report["figures"] = [str(target)] if target is not None else []
    save_result(report, out, "whirl limit cycle continued from the Hopf point",
                announce=not args.json)
    if args.json:
        emit_json(report)
    else:
        c = case.bearing.radial_clearance
        print(f"{case.title}, {case.control.label}, without unbalance: whirl limit cycle "
              f"from the {hp.hopf_type} Hopf point at {hp.hopf_speed:.4f} rad/s (first "
              f"Lyapunov coefficient {hp.first_lyapunov_coefficient:+.4g}), "
              f"{branch.speeds.size} points: {branch.status} ({branch.message})")
        for b in branch.bifurcations[1:]:
            turn = {"minimum": ": no cycle of the branch below this speed",
                    "maximum": ": the cycle ends above this speed"}.get(b.speed_turn or "", "")
            print(f"  {b.kind.replace('_', ' ')} of the cycle at {b.speed:.4f} rad/s, "
                  f"amplitude {b.amplitude / c:.4f} c{turn}")
        if branch.fold_speed is None:
            print("  no fold of cycles on the branch")
        stable = branch.stable[1:]
        state = ("stable" if stable.all() else "unstable" if not stable.any()
                 else "stable in parts")
        print(f"  the cycle is {state}; at the last point {branch.speeds[-1]:.4g} rad/s, "
              f"e/c {branch.max_eccentricity_ratios[-1]:.4f}, amplitude "
              f"{branch.amplitudes[-1] / c:.4f} c (amplitudes at the {branch.station})")
        if target is not None:
            print(f"  figure: {target}")
    return run_exit_status("continue", branch.status, branch.message, report["figures"])
