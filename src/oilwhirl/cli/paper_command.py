"""``oilwhirl paper``: the whole seed paper."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from oilwhirl.cli.common import (
    EXIT_OK,
    start_work,
)


def register(sub: Any) -> None:
    """Add the subcommands of this module to the ``oilwhirl`` parser."""
    p = sub.add_parser("paper", help="reproduce the whole seed paper: figures, report, summary")
    p.add_argument("--out", default="oilwhirl-paper", metavar="DIR",
                   help="output directory (default ./oilwhirl-paper)")
    p.add_argument("--quick", action="store_true",
                   help="a fast smoke version: 5 s transients, coarse sweeps")
    p.add_argument("--flexible", action="store_true",
                   help="add the section on oil whip of a flexible rotor: the beam "
                   "example's run-up into whip against its Hopf point and bending "
                   "frequency (about a minute more, half of it compiling on first use)")
    p.add_argument("--finite-film", action="store_true",
                   help="add the section on the paper's rotor in the finite-length film at "
                   "its L/D = 0.5 (pi-film, Reynolds condition, two axial grooves): how "
                   "far the threshold, the Hopf type and the unbalance response's loss of "
                   "stability move (its tables and kernels are built once, about 20-40 s "
                   "on first use; a few seconds after)")
    p.add_argument("--force", action="store_true",
                   help="write into a non-empty directory that is not earlier output")
    p.set_defaults(handler=_cmd_paper)


def _cmd_paper(args: argparse.Namespace) -> int:
    from oilwhirl.report.paper_output import check_paper_output  # noqa: PLC0415

    check_paper_output(Path(args.out), quick=args.quick, force=args.force)
    start_work()
    from oilwhirl.report.paper import reproduce_paper  # noqa: PLC0415

    def show(msg: str) -> None:
        print(msg, file=sys.stderr, flush=True)

    summary = reproduce_paper(args.out, quick=args.quick, force=args.force,
                              flexible=args.flexible, finite_film=args.finite_film,
                              progress=show)
    print(f"oilwhirl paper: wrote {len(summary['figures'])} figures, report.md, report.html "
          f"and summary.json to {args.out} in {summary['wall_time_s']:.1f} s")
    for r in summary["comparison"]:
        print(f"  {r['verdict']:<28} {r['quantity']}: paper {r['paper']}, "
              f"oilwhirl {r['oilwhirl']}")
    return EXIT_OK

