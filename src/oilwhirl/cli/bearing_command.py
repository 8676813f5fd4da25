"""``oilwhirl bearing``: one bearing's statics, design chart and pressure field."""

from __future__ import annotations

import argparse
import math
import re
import sys
from dataclasses import replace
from typing import Any

from oilwhirl.cli.common import (
    EXIT_OK,
    SPEED,
    add_case_options,
    case_from_args,
    count,
    emit_json,
    plot_target,
    positive,
    quantity,
    start_work,
)
from oilwhirl.errors import InputError
from oilwhirl.films.finite import LOAD_ANGLE, STATIC_CONDITIONS, FilmGrid, FiniteFilm

_DEFAULT_GRID = (120, 20)


def _grid(text: str) -> tuple[int, int]:
    match = re.fullmatch(r"\s*(\d+)\s*[xX×]\s*(\d+)\s*", text)
    if match is None:
        raise argparse.ArgumentTypeError(
            f"cannot read {text!r}; expected CIRCUMFERENTIAL x AXIAL cells such as 120x20")
    return int(match.group(1)), int(match.group(2))


def _eccentricity_ratio(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"cannot read {text!r}; expected a number between 0 and 1 such as 0.6") from None
    if not 0.0 < value < 1.0:
        raise argparse.ArgumentTypeError(
            f"{text!r} is outside (0, 1); the eccentricity ratio e/c of a journal inside "
            "its clearance lies between 0 and 1")
    return value


def register(sub: Any) -> None:
    """Add ``bearing`` to the ``oilwhirl`` parser."""
    p = sub.add_parser(
        "bearing", help="one bearing's statics: Sommerfeld number, attitude, pressure, "
        "flows, friction, stiffness and damping; design chart and pressure field",
        description="One bearing of the case at a given speed and eccentricity ratio or "
        "load (default: its share of the rotor's weight). Every film model answers: the "
        "short and long pi-films from their closed forms, the finite film from the "
        "Reynolds equation.")
    p.add_argument("--speed", type=SPEED, required=True, metavar="W",
                   help="journal speed: rad/s, or with a unit ('3000 rpm')")
    at = p.add_mutually_exclusive_group()
    at.add_argument("--eccentricity-ratio", type=_eccentricity_ratio, metavar="E",
                    help="the journal's eccentricity ratio e/c, between 0 and 1")
    at.add_argument("--load", type=positive("force", "--load", "load"), metavar="F",
                    help="the load on this bearing, N or with a unit ('2 kN'); default: "
                    "its share of the rotor's weight (with [[bearing]] tables: what the "
                    "rotor's static equilibrium at this speed puts on it)")
    p.add_argument("--bearing", type=count(0), default=0, metavar="K",
                   help="which of the case's [[bearing]] tables, 0 for the first (as in "
                   "'bearing[0].length'); default 0")
    add_case_options(p, gains=False)
    g = p.add_argument_group("finite film (--bearing-model finite)")
    g.add_argument("--condition", choices=STATIC_CONDITIONS, default=None,
                   help="cavitation: reynolds = Swift-Stieber, solved as a complementarity "
                   "problem (Raimondi and Boyd's); gumbel = the pi-film of the short and "
                   "long models; jfo = mass-conserving (Jakobsson-Floberg-Olsson: the "
                   "cavity carries its oil to where the film reforms); default: the "
                   "case's [bearing] cavitation ('gumbel')")
    g.add_argument("--grid", type=_grid, default=None, metavar="NxM",
                   help="cells over 360 degrees x cells over the length (default "
                   f"{_DEFAULT_GRID[0]}x{_DEFAULT_GRID[1]})")
    g.add_argument("--grooves", type=count(0), default=None, metavar="N",
                   help="axial grooves over the whole length, evenly spaced (default 0: a "
                   "plain bearing fed at the line of maximum film thickness)")
    g.add_argument("--groove-width", type=positive("angle", "--groove-width", "width"),
                   default=None, metavar="ANGLE", help="each groove's width ('20 deg', "
                   "the default; a bare number is rad)")
    g.add_argument("--groove-angle", type=quantity("angle", "--groove-angle"), default=None,
                   metavar="ANGLE", help="the first groove's centre from the load line in "
                   "the sense of rotation ('90 deg', the default)")
    g.add_argument("--feed-pressure", type=quantity("pressure", "--feed-pressure"),
                   default=None, metavar="P", help="gauge feed pressure at the grooves "
                   "('0.1 MPa'; default the case's [bearing] feed_pressure, or 0)")
    p.add_argument("--chart", metavar="FILE.png",
                   help="write the design chart: S, attitude, friction, stiffness and "
                   "damping against e/c")
    p.add_argument("--pressure", metavar="FILE.png",
                   help="write the film's pressure field and film thickness")
    p.add_argument("--json", action="store_true", help="print one JSON object (SI units)")
    p.set_defaults(handler=_cmd_bearing)


def _film_options(args: argparse.Namespace, model: str) -> FiniteFilm:
    finite_only = [flag for flag, value in (
        ("--condition", args.condition), ("--grid", args.grid), ("--grooves", args.grooves),
        ("--groove-width", args.groove_width), ("--groove-angle", args.groove_angle),
        ("--feed-pressure", args.feed_pressure)) if value is not None]
    if model != "finite" and finite_only:
        raise InputError(f"{', '.join(finite_only)} only go with --bearing-model finite "
                         f"(the {model} pi-film has no such option)")
    if not args.grooves and any(v is not None for v in (args.groove_width,
                                                        args.groove_angle)):
        raise InputError("--groove-width and --groove-angle need --grooves N")
    if args.feed_pressure is not None and args.feed_pressure < 0:
        raise InputError(f"--feed-pressure must be zero or positive (gauge), got "
                         f"{args.feed_pressure:g} Pa")
    grid = FilmGrid(*(args.grid or _DEFAULT_GRID))
    options: dict[str, Any] = {"grid": grid}
    for key, value in (("condition", args.condition), ("grooves", args.grooves),
                       ("groove_width", args.groove_width),
                       ("groove_angle", args.groove_angle),
                       ("feed_pressure", args.feed_pressure)):
        if value is not None:
            options[key] = value
    return FiniteFilm(**options)


def _chosen_bearing(case: Any, index: int) -> Any:
    """The bearing ``--bearing`` names: one of the case's [[bearing]] tables, or its
    two identical bearings' ``[bearing]``."""
    if not case.bearings:
        if index:
            raise InputError(f"--bearing {index}: this case has two identical bearings "
                             "([bearing]); --bearing picks one of a case's [[bearing]] "
                             "tables")
        return case.bearing
    if index >= len(case.bearings):
        raise InputError(f"--bearing {index}: this case has {len(case.bearings)} "
                         f"[[bearing]] tables, 0 to {len(case.bearings) - 1}")
    bearing = case.bearings[index]
    if not bearing.is_film:
        raise InputError(f"--bearing {index} is a linear support (model 'linear'): it has "
                         "no film to solve; pick one of the film bearings")
    return bearing


def _static_load(case: Any, index: int, speed: float) -> tuple[float, float]:
    """The static load (y, z) on the bearing's film, N: half the weight of a rotor in
    two identical bearings; else what the rotor's equilibrium at ``speed`` puts on it
    (the share of a beam's or a tilting rotor's weight depends on where its bearings
    are and, with three or more, on their films; it need not be vertical)."""
    if not case.bearings:
        return case.static_load_per_bearing
    from oilwhirl.analyses.equilibrium import find_equilibrium  # noqa: PLC0415

    load: Any = find_equilibrium(case, speed).bearings[index]["load"]
    return float(load[0]), float(load[1])


def _cmd_bearing(args: argparse.Namespace) -> int:
    case = case_from_args(args)
    b = _chosen_bearing(case, args.bearing)
    model = b.model
    chart_path = plot_target(args.chart, "bearing-chart", "--chart")
    pressure_path = plot_target(args.pressure, "bearing-pressure", "--pressure")
    film = _film_options(args, model)
    start_work()
    load = args.load
    load_angle = LOAD_ANGLE
    if args.eccentricity_ratio is None and load is None:
        vector = _static_load(case, args.bearing, args.speed)
        load = float(math.hypot(*vector))
        if load > 0.0:
            load_angle = math.atan2(vector[1], vector[0])
    if b.grooves and args.grooves is None:
        # the case's grooves (fixed from +y) seen from the load line, at its feed
        film = replace(film, grooves=int(b.grooves), groove_width=b.groove_width,
                       groove_angle=b.groove_angle - load_angle,
                       feed_pressure=(b.feed_pressure if args.feed_pressure is None
                                      else args.feed_pressure))
    from oilwhirl.analyses.bearing import bearing_chart, bearing_state  # noqa: PLC0415

    state = bearing_state(b, args.speed, eccentricity_ratio=args.eccentricity_ratio,
                          load=None if args.eccentricity_ratio is not None else load,
                          model=model, film=film)
    if args.json:
        written = _figures(state, b, args.speed, model, film, chart_path, pressure_path,
                           bearing_chart)
        emit_json({**state.as_dict(), "bearing_index": args.bearing,
                   "load_angle_deg": math.degrees(load_angle), "figures": written})
        return EXIT_OK
    # the state first: a Ctrl-C during a chart (seconds for a grooved film) keeps it
    title = case.title + (f", bearing {args.bearing} of {len(case.bearings)}"
                          if case.bearings else "")
    _print_state(state, title)
    sys.stdout.flush()
    for path in _figures(state, b, args.speed, model, film, chart_path, pressure_path,
                         bearing_chart):
        print(f"figure written to {path}")
    return EXIT_OK


def _figures(state: Any, bearing: Any, speed: float, model: str, film: Any,
             chart_path: Any, pressure_path: Any, bearing_chart: Any) -> list[str]:
    if chart_path is None and pressure_path is None:
        return []
    from oilwhirl.report.plot_bearing import plot_bearing_chart, plot_pressure_field  # noqa: PLC0415
    from oilwhirl.report.style import save_figure  # noqa: PLC0415

    written = []
    if chart_path is not None:
        chart = bearing_chart(bearing, speed, operating_point=state, model=model,
                              film=film)
        written.append(str(save_figure(plot_bearing_chart(chart), chart_path)))
    if pressure_path is not None:
        written.append(str(save_figure(plot_pressure_field(state), pressure_path)))
    return written


def _print_state(s: Any, title: str) -> None:
    b = s.bearing
    condition = "mass-conserving (JFO)" if s.condition == "jfo" else s.condition
    grooves = f", {s.grooves} groove" + "s" * (s.grooves > 1) if s.grooves else ""
    film = s.model if s.model != "finite" else f"finite, {condition} condition, grid " \
        f"{s.grid[0]}x{s.grid[1]}" + grooves
    print(f"{title}: bearing L/D = {b.slenderness:.4g}, film {film}, speed {s.speed:g} "
          f"rad/s ({s.speed * 30 / math.pi:g} rpm)")
    rows = [
        ("load", f"{s.load:.6g} N"),
        ("eccentricity ratio e/c", f"{s.eccentricity_ratio:.6f}"),
        ("attitude angle", f"{s.attitude_angle_deg:.3f} deg"),
        ("Sommerfeld number S", f"{s.sommerfeld_number:.6g}"),
        ("min film thickness", f"{s.min_film_thickness * 1e6:.4g} um"),
        ("max pressure", f"{s.max_pressure / 1e3:.6g} kPa at "
                         f"{s.max_pressure_angle_deg:.1f} deg from the load line"),
        ("side flow", f"{s.side_flow * 6e4:.4g} l/min"),
        ("friction coefficient", f"{s.friction_coefficient:.5g} ((r/c) f = "
                                 f"{s.friction_variable:.5g}), power loss "
                                 f"{s.power_loss:.4g} W"),
    ]
    if s.inlet_flow is not None:
        rows.insert(7, ("inlet flow", f"{s.inlet_flow * 6e4:.4g} l/min "
                                      f"(Q/(r c N L) = {s.flow_variable:.4g})"))
    if s.recirculating_flow is not None:
        rows.insert(8, ("recirculating flow", f"{s.recirculating_flow * 6e4:.4g} l/min "
                                              "(carried by the cavity back to the feed)"))
    if s.min_fill_fraction is not None:
        rows.insert(len(rows) - 1, ("least fill fraction", f"{s.min_fill_fraction:.4g} "
                                                            "(oil's share of the gap)"))
    for name, value in rows:
        print(f"  {name:<24} {value}")
    for what, m, unit in (("stiffness", s.stiffness, "N/m"), ("damping", s.damping, "N s/m")):
        print(f"  {what} ({unit}), rows and columns (y, z):")
        for row in m:
            print(f"    {row[0]:+.5e}  {row[1]:+.5e}")
