"""``oilwhirl init``, ``equilibrium`` and ``linearize``: one case at one speed."""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

from oilwhirl.cli.common import (
    EXIT_OK,
    add_case_options,
    add_output_options,
    add_speed,
    case_from_args,
    emit_json,
    fmt_vec,
    start_point_work,
)
from oilwhirl.errors import InputError
from oilwhirl.model.case import ROTOR_MODELS, beam_case, jeffcott_case, paper_case
from oilwhirl.model.casefile import case_to_toml
from oilwhirl.results.atomic import write_atomic
from oilwhirl.results.paths import check_writable_dir

if TYPE_CHECKING:
    import numpy as np


def register(sub: Any) -> None:
    """Add the subcommands of this module to the ``oilwhirl`` parser."""
    p = sub.add_parser("init", help="write a commented case file of the paper's rotor "
                       "(or, with --rotor jeffcott|beam, of a Jeffcott or a beam rotor)")
    p.add_argument("file", metavar="FILE")
    p.add_argument("--rotor", choices=ROTOR_MODELS, default="rigid",
                   help="the rotor model of the example: the paper's rigid rotor "
                   "(default), a disc on a flexible massless shaft, or a shaft of beam "
                   "elements with a disc, each in the paper's bearings")
    p.add_argument("--force", action="store_true", help="overwrite an existing file")
    p.set_defaults(handler=_cmd_init)

    p = sub.add_parser("equilibrium", help="static equilibrium at one speed (eqs. 14-15)")
    add_speed(p)
    add_case_options(p)
    add_output_options(p)
    p.set_defaults(handler=_cmd_equilibrium)

    p = sub.add_parser("linearize", help="stiffness, damping, added mass and eigenvalues")
    add_speed(p)
    add_case_options(p)
    add_output_options(p)
    p.set_defaults(handler=_cmd_linearize)


def _cmd_init(args: argparse.Namespace) -> int:
    p = Path(args.file)
    check_writable_dir(p.parent, args.file)
    if p.is_dir():
        raise InputError(f"{args.file!r} is a directory; expected a file name such as "
                         "rotor.toml")
    if p.exists() and not args.force:
        raise InputError(f"{args.file!r} exists; use --force to overwrite it")
    case = {"jeffcott": jeffcott_case, "beam": beam_case}.get(args.rotor, paper_case)()
    write_atomic(p, case_to_toml(case).encode("utf-8"))
    what = {"jeffcott": "a Jeffcott rotor", "beam": "a beam rotor"}.get(args.rotor,
                                                                       "the paper's rotor")
    print(f"wrote {p}: {what}; edit it and pass it with --case {p}")
    return EXIT_OK


def _cmd_equilibrium(args: argparse.Namespace) -> int:
    case = case_from_args(args)
    start_point_work(args, case)
    from oilwhirl.analyses.equilibrium import find_equilibrium  # noqa: PLC0415

    eq = find_equilibrium(case, args.speed)
    if args.json:
        emit_json(eq.as_dict())
        return EXIT_OK
    att = "n/a" if eq.attitude_angle_deg is None else f"{eq.attitude_angle_deg:.3f} deg"
    print(f"{case.title}, {case.control.label}, speed {eq.speed:g} rad/s "
          f"({eq.speed * 30 / math.pi:g} rpm)")
    if eq.bearings:
        print("  bearing  node  journal (y, z) [um]      e/c        attitude [deg]  load "
              "(y, z) [N]")
        for b in eq.bearings:
            load = b["load"]
            if "eccentricity_ratio" not in b:
                print(f"  {b['bearing'] + 1:>7}  {b['node']:>4}  "  # type: ignore[operator]
                      f"{fmt_vec(b['journal_position']):<22}  "  # type: ignore[arg-type]
                      f"{'linear support':>31}  ({load[0]:+.4g}, {load[1]:+.4g})")  # type: ignore[index]
                continue
            angle = b["attitude_angle_deg"]
            print(f"  {b['bearing'] + 1:>7}  {b['node']:>4}  "  # type: ignore[operator]
                  f"{fmt_vec(b['journal_position']):<22}  "  # type: ignore[arg-type]
                  f"{b['eccentricity_ratio']:.6f}  "
                  f"{'n/a' if angle is None else f'{angle:.3f}':>14}  "
                  f"({load[0]:+.4g}, {load[1]:+.4g})")  # type: ignore[index]
        print(f"  Newton iterations        {eq.iterations} (residual {eq.residual:.2e} N)")
        return EXIT_OK
    print(f"  journal position (y, z)  {fmt_vec(eq.journal_position)} um")
    print(f"  shell position (y, z)    {fmt_vec(eq.shell_position)} um")
    print(f"  eccentricity ratio e/c   {eq.eccentricity_ratio:.6f}")
    print(f"  attitude angle           {att}")
    print(f"  Newton iterations        {eq.iterations} (residual {eq.residual:.2e} N)")
    return EXIT_OK


def _matrix_lines(name: str, m: np.ndarray, unit: str) -> list[str]:
    return [f"  {name:<12} [{m[0, 0]:+.6e} {m[0, 1]:+.6e}]  {unit}",
            f"  {'':<12} [{m[1, 0]:+.6e} {m[1, 1]:+.6e}]"]


_EIGENVALUES_SHOWN = 12


def _cmd_linearize(args: argparse.Namespace) -> int:
    case = case_from_args(args)
    start_point_work(args, case)
    from oilwhirl.analyses.linear import linearize  # noqa: PLC0415

    lm = linearize(case, args.speed)
    if args.json:
        emit_json(lm.as_dict())
        return EXIT_OK
    eq = lm.equilibrium
    print(f"{case.title}, {case.control.label}, speed {eq.speed:g} rad/s, "
          f"eccentricity ratio {eq.eccentricity_ratio:.6f}")
    print("rows/columns (y, z), derivatives w.r.t. each journal's own motion:")
    shown = lm.bearings[:1] if case.symmetric_rigid else lm.bearings
    for b in shown:
        where = "each of the two identical bearings" if case.symmetric_rigid else (
            f"bearing {b.bearing}" + ("" if b.node is None else f" at node {b.node}")
            + f" ({b.model})")
        print(f" {where}:")
        lines = (_matrix_lines("stiffness", b.stiffness, "N/m")
                 + _matrix_lines("damping", b.damping, "N s/m")
                 + _matrix_lines("added mass", b.added_mass, "kg")
                 + _matrix_lines("film K", b.film_stiffness, "N/m (film alone)")
                 + _matrix_lines("film C", b.film_damping, "N s/m (film alone)"))
        print("\n".join(lines))
    shown_eigenvalues = lm.eigenvalues[:_EIGENVALUES_SHOWN]
    rest = lm.eigenvalues.size - shown_eigenvalues.size
    print("eigenvalues [1/s]" + (f", the {shown_eigenvalues.size} of largest real part "
                                 f"({rest} more with --json)" if rest else "") + ":")
    for z in shown_eigenvalues:
        print(f"  {z.real:+.6e} {z.imag:+.6e}j")
    print("stable" if lm.is_stable else "UNSTABLE")
    return EXIT_OK

