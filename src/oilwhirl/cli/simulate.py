"""``oilwhirl simulate``: the nonlinear transient, its summary, files and figures."""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Any

from oilwhirl.cli.common import (
    POSITIVE_TIME,
    TIME_VALUE,
    Progress,
    add_case_options,
    add_output_options,
    add_speed,
    case_from_args,
    contact_ratio,
    count,
    emit_json,
    plot_prefix,
    run_exit_status,
    start_work,
    tolerance,
    window,
    write_figures,
)
from oilwhirl.errors import InputError
from oilwhirl.model.case import Case, Controller
from oilwhirl.model.options import (
    DEFAULT_ATOL,
    DEFAULT_MAX_STEPS,
    DEFAULT_RTOL,
    DEFAULT_SAMPLES_PER_PERIOD,
    MIN_SPECTRUM_REVOLUTIONS,
    TOLERANCE_RANGE,
)
from oilwhirl.results.paths import check_output_path


def register(sub: Any) -> None:
    """Add the subcommands of this module to the ``oilwhirl`` parser."""
    p = sub.add_parser("simulate", help="nonlinear transient response (Figs. 5-14)")
    add_speed(p)
    p.add_argument("--t-end", type=POSITIVE_TIME, required=True, metavar="T",
                   help="end of the run (s, or with a unit)")
    add_schedule_options(p)
    p.add_argument("--window", type=window, action="append", metavar="A:B",
                   help="time window to analyse, repeatable (default: the settled part "
                   "before switch-off and the last quarter of the run)")
    add_solver_options(p)
    p.add_argument("--every-step", action="store_true",
                   help="output at every accepted step instead of the uniform grid")
    add_file_options(p)
    p.add_argument("--detail", type=TIME_VALUE, action="append", metavar="T",
                   help="time of a zoomed detail in the --plot figures, repeatable")
    add_case_options(p)
    add_output_options(p)
    p.add_argument("--plot", metavar="PREFIX",
                   help="write PREFIX_orbits.png, PREFIX_z.png, PREFIX_spectra.png, "
                   "PREFIX_force_y.png, PREFIX_force_z.png (and, for a flexible rotor, "
                   "PREFIX_stations.png: every journal's and disc's orbit)")
    p.set_defaults(handler=_cmd_simulate)


def add_schedule_options(p: argparse.ArgumentParser) -> None:
    """--switch-off / --switch-on: the controller's schedule (:func:`schedule_from_args`)."""
    p.add_argument("--switch-off", type=TIME_VALUE, action="append", metavar="T0",
                   help="switch the controller off at this time (s); repeatable, "
                   "alternating with --switch-on")
    p.add_argument("--switch-on", type=TIME_VALUE, action="append", metavar="T1",
                   help="switch the controller (back) on at this time (s), e.g. into a "
                   "developed whirl; repeatable")


def add_solver_options(p: argparse.ArgumentParser) -> None:
    """The integrator's options, shared by every command that integrates the rotor."""
    p.add_argument("--method", choices=("auto", "dp5", "dop853", "rodas4"), default="auto",
                   help="integrator: dp5 (Dormand-Prince 5(4), the paper's), dop853 "
                   "(Dormand-Prince 8(5,3), for tight tolerances where the film is not "
                   "stiff), rodas4 (L-stable Rosenbrock), auto = dp5 under a derivative gain, "
                   "else rodas4, handing each chunk of the run to dp5 where the film is "
                   "not stiff (default)")
    lo, hi = TOLERANCE_RANGE
    p.add_argument("--rtol", type=tolerance("--rtol"), default=DEFAULT_RTOL, metavar="R",
                   help=f"relative tolerance, {lo:g} to {hi:g} (default {DEFAULT_RTOL:g})")
    p.add_argument("--atol", type=tolerance("--atol"), default=DEFAULT_ATOL, metavar="A",
                   help="absolute tolerance in clearances of the film's relative "
                   "displacement; the journal's own state is held tighter by the "
                   f"controller's gain (default {DEFAULT_ATOL:g})")
    p.add_argument("--max-steps", type=count(1), default=DEFAULT_MAX_STEPS, metavar="N",
                   help="step budget per phase, accepted and rejected "
                   f"(default {DEFAULT_MAX_STEPS})")
    p.add_argument("--contact-ratio", type=contact_ratio, metavar="E",
                   help="stop on contact when the film's eccentricity ratio reaches E, in "
                   "(0, 1] (default 1 - 1e-9: the journal on the shell; lower it to stop at "
                   "a minimum film thickness)")
    p.add_argument("--samples-per-period", type=count(4), default=DEFAULT_SAMPLES_PER_PERIOD,
                   metavar="N",
                   help=f"output samples per revolution (default {DEFAULT_SAMPLES_PER_PERIOD})")


def add_file_options(p: argparse.ArgumentParser) -> None:
    """--out FILE and --force."""
    p.add_argument("--out", metavar="FILE",
                   help="write the time history: FILE.npz (arrays + metadata JSON inside) "
                   "or FILE.csv (+ FILE.csv.json)")
    p.add_argument("--force", action="store_true", help="overwrite --out if it exists")


def check_switch_times(args: argparse.Namespace, t_end: float, end_name: str) -> None:
    """Every --switch-off / --switch-on lies inside the run (0, t_end)."""
    for flag, times in (("--switch-off", args.switch_off), ("--switch-on", args.switch_on)):
        for t in times or []:
            if not 0 < t < t_end:
                raise InputError(f"{flag} must lie in (0, {end_name} = {t_end:g} s), "
                                 f"got {t:g} s")


def _check_simulate_args(args: argparse.Namespace) -> None:
    check_switch_times(args, args.t_end, "--t-end")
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
                        details: list[float] | None) -> list[str]:
    from oilwhirl.report.figures import simulation_figures  # noqa: PLC0415

    return write_figures(simulation_figures(sim, windows, details=details), prefix)


def _print_simulation(case: Case, sim: Any, summary: Any, written: list[str]) -> None:
    totals = sim.totals()
    switches = ", ".join(f"{'off' if law.law == 'none' else 'on'} at {t:g} s"
                         for t, law in sim.schedule[1:])
    print(f"{case.title}, {sim.speed:g} rad/s, {sim.control.label}"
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


def schedule_from_args(args: argparse.Namespace, case: Case
                       ) -> list[tuple[float, Controller]] | None:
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
    case = case_from_args(args)
    _check_simulate_args(args)
    out = check_output_path(args.out, force=args.force) if args.out else None
    prefix = plot_prefix(args.plot, "simulate")
    start_work()
    from oilwhirl.analyses.transient import simulate  # noqa: PLC0415
    from oilwhirl.analyses.windows import default_windows, summarize  # noqa: PLC0415
    from oilwhirl.results.files import write_simulation  # noqa: PLC0415

    progress = Progress(not args.json)
    try:
        sim = simulate(case, args.speed, t_end=args.t_end, schedule=schedule_from_args(args, case),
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
        report["figures"] = _simulation_figures(sim, windows, prefix, args.detail)
    if args.json:
        emit_json(report)
    else:
        _print_simulation(case, sim, summary, report["out"] + report["figures"])
    return run_exit_status("simulate", sim.status, sim.message,
                           report["out"] + report["figures"])

