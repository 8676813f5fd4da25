"""The ``oilwhirl`` command: a thin shell over the API.

Every subcommand reads a case (``--case FILE``, default the paper's rotor), applies the
control overrides, runs one analysis and prints a table or, with ``--json``, one JSON
object in SI units. Errors in what the user typed give one line on stderr and exit 2.
Each command lives in its own module and registers its parser here; the options they
share are defined once in :mod:`oilwhirl.cli.common`.
"""

from __future__ import annotations

import argparse
import math
import signal
import sys
import warnings
from collections.abc import Sequence
from typing import Any

from oilwhirl.cli import (
    bearing_command,
    boundary_command,
    continue_command,
    floquet_command,
    hopf_command,
    modes_command,
    paper_command,
    runup_command,
    simulate,
    statics,
    sweep_command,
    sweeps,
)
from oilwhirl.cli.common import EXIT_FAILED, EXIT_INTERRUPTED, EXIT_USAGE, Parser
from oilwhirl.errors import InputError, OilwhirlError

__all__ = ["build_parser", "main"]


class _Version(argparse.Action):
    """``--version``, reading the version only when asked (its lookup costs 0.07 s)."""

    def __call__(self, parser: argparse.ArgumentParser, *_: object) -> None:
        import oilwhirl  # noqa: PLC0415

        print(f"oilwhirl {oilwhirl.__version__}")
        parser.exit()


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``oilwhirl`` command."""
    parser = Parser(prog="oilwhirl", description=(
        "Oil whirl and oil whip of a rigid rotor in two journal bearings whose "
        "shells may be moved by a P or PD controller."))
    parser.add_argument("--version", action=_Version, nargs=0,
                        help="show the program's version number and exit")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND",
                                parser_class=Parser)
    for module in (statics, modes_command, bearing_command, sweeps, paper_command, simulate,
                   runup_command, floquet_command, continue_command, hopf_command,
                   boundary_command, sweep_command):
        module.register(sub)
    return parser


class _OneLineWarnings:
    """Each warning as one line (a user reads sentences, not source lines); of a film
    model's range warnings only the first, and at the end how many more and their L/D:
    a sweep or a boundary over a bearing's length meets one per L/D (43 lines once)."""

    def __init__(self) -> None:
        self.held: dict[str, list[float]] = {}

    def __call__(self, message: Warning | str, category: type[Warning], *_: Any,
                 **__: Any) -> None:
        model = getattr(message, "model", "")
        if model:
            if model in self.held:
                self.held[model].append(float(getattr(message, "slenderness", math.nan)))
                return
            self.held[model] = []
        print(f"oilwhirl: warning: {message}", file=sys.stderr)

    def summary(self) -> None:
        for model, values in self.held.items():
            if values:
                more = "1 more" if len(values) == 1 else f"{len(values)} more"
                print(f"oilwhirl: warning: and {more} of the {model} film model outside its "
                      f"range (L/D {min(values):.4g} to {max(values):.4g}), not shown",
                      file=sys.stderr)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``oilwhirl`` command; returns the exit status."""
    shown = _OneLineWarnings()
    warnings.showwarning = shown
    parser = build_parser()
    args = parser.parse_args(argv)
    args.program = argv is None  # the process is the command's own (see start_point_work)
    try:
        return _run(args)
    finally:
        shown.summary()
        if argv is None:  # the program itself, not a caller's test: its output is out, and
            # a late Ctrl-C must not turn a finished run into a death by signal at exit
            signal.signal(signal.SIGINT, signal.SIG_IGN)
            _forget_handled_interrupt()


def _forget_handled_interrupt() -> None:
    """Clear CPython's record of a KeyboardInterrupt that left code run by ``eval`` or
    ``exec`` of a string (``collections.namedtuple`` does it while numba is imported):
    CPython 3.11 sets ``_Py_UnhandledKeyboardInterrupt`` there even when the program
    catches the interrupt later, and at exit kills itself with SIGINT instead of
    returning the program's status (130 for an interrupted run). An interrupt that
    really escapes :func:`main` sets it again on its way out of ``runpy``."""
    import contextlib  # noqa: PLC0415 - only at exit
    import ctypes  # noqa: PLC0415

    # another interpreter, or a later CPython, may not have it
    with contextlib.suppress(AttributeError, ValueError, OSError):
        ctypes.c_int.in_dll(ctypes.pythonapi, "_Py_UnhandledKeyboardInterrupt").value = 0


def _run(args: argparse.Namespace) -> int:
    try:
        return int(args.handler(args))
    except InputError as exc:
        print(f"oilwhirl {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except OilwhirlError as exc:
        print(f"oilwhirl {args.command}: failed: {exc}", file=sys.stderr)
        return EXIT_FAILED
    except OSError as exc:  # the output went away or filled up after the checks
        where = f" {exc.filename!r}" if exc.filename else ""
        print(f"oilwhirl {args.command}: error: cannot write{where}: "
              f"{exc.strerror or exc}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt as exc:
        kept = f"; {exc}" if str(exc) else ""
        print(f"oilwhirl {args.command}: interrupted{kept}", file=sys.stderr)
        return EXIT_INTERRUPTED
    except (SystemError, ImportError) as exc:
        # A Ctrl-C that landed while a compiled kernel returned (outside the regions of
        # oilwhirl.interrupt, or a second Ctrl-C): numba reports it as a SystemError whose
        # context is the KeyboardInterrupt. One that lands while an extension module
        # initialises (matplotlib's _image, imported when a figure is first drawn) is an
        # ImportError "initialization failed" caused by it.
        if isinstance(exc.__context__ or exc.__cause__, KeyboardInterrupt):
            print(f"oilwhirl {args.command}: interrupted", file=sys.stderr)
            return EXIT_INTERRUPTED
        raise
