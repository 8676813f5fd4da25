"""``oilwhirl sweep``: a parameter study on all local cores or a Dask cluster, resumable,
written as an xarray Dataset (NetCDF); ``oilwhirl plot``: its maps and lines."""

from __future__ import annotations

import argparse
import os
import re
import sys
from pathlib import Path
from typing import Any

from oilwhirl.cli.common import EXIT_OK, Progress, count, emit_json, plot_prefix, start_work

# Dask's address forms: PROTOCOL://HOST:PORT (tcp, tls, ucx, ws, wss, inproc) or HOST:PORT
_SCHEDULER = re.compile(r"^(?:(?:tcp|tls|ucx|ws|wss)://)?(?:\[[0-9A-Fa-f:.]+\]|[\w.-]+):\d{1,5}$"
                        r"|^inproc://\S+$")


def register(sub: Any) -> None:
    """Add ``sweep`` and ``plot`` to the ``oilwhirl`` parser."""
    p = sub.add_parser("sweep", help="run a parameter study (TOML) over a grid of any case "
                       "parameters, on local processes or a Dask cluster; resumable")
    p.add_argument("study", metavar="STUDY.toml", help="the study file")
    p.add_argument("--out", required=True, metavar="RESULTS.nc",
                   help="results (NetCDF); finished points are kept beside it in "
                   "RESULTS.nc.points.jsonl, and the same command resumes from them")
    p.add_argument("--workers", type=count(1), metavar="N",
                   help="local worker processes (default: all cores; 1 runs in this "
                   "process)")
    p.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                   help="run on this Dask scheduler's workers instead")
    p.add_argument("--csv", metavar="FILE.csv", help="also write the points as CSV")
    p.add_argument("--plot", metavar="PREFIX", help="write the result maps to PREFIX_*.png")
    p.add_argument("--json", action="store_true", help="print a JSON summary")
    p.set_defaults(handler=_cmd_sweep)
    q = sub.add_parser("plot", help="maps and lines of a sweep's results file")
    q.add_argument("results", metavar="RESULTS.nc")
    q.add_argument("--prefix", metavar="PREFIX",
                   help="figure names PREFIX_<result>.png (default: beside the results)")
    q.set_defaults(handler=_cmd_plot)


def _checked_outputs(args: argparse.Namespace) -> tuple[Path, Path | None, int | None]:
    """The results file, the figures' prefix and the local workers, checked before the
    study is even read: a bad output is found before any work."""
    from oilwhirl.errors import InputError  # noqa: PLC0415
    from oilwhirl.results.paths import check_writable_dir  # noqa: PLC0415

    if args.scheduler is not None and not _SCHEDULER.match(args.scheduler):
        raise InputError(f"--scheduler {args.scheduler!r}: expected a Dask scheduler address "
                         "such as tcp://10.0.0.5:8786 or 10.0.0.5:8786")
    if args.workers is not None and args.scheduler is not None:
        raise InputError("--workers and --scheduler exclude each other (the cluster has its "
                         "own workers)")
    out = Path(args.out)
    if out.is_dir():
        raise InputError(f"--out {args.out!r} is a directory; expected a file name ending "
                         "in .nc")
    if out.suffix.lower() != ".nc":
        raise InputError(f"--out {args.out!r}: expected a file name ending in .nc")
    check_writable_dir(out.parent, args.out)
    if args.csv is not None:
        check_writable_dir(Path(args.csv).parent, args.csv)
    prefix = plot_prefix(args.plot, out.stem)
    workers = args.workers
    cores = os.cpu_count() or 1
    if workers is not None and workers > cores:
        print(f"oilwhirl sweep: note: --workers {workers} is more than this machine's "
              f"{cores} cores, which would only slow it down; using {cores}",
              file=sys.stderr)
        workers = cores
    return out, prefix, workers


def _cmd_sweep(args: argparse.Namespace) -> int:
    from oilwhirl.model.study import load_study  # noqa: PLC0415

    out, prefix, workers = _checked_outputs(args)
    study = load_study(args.study)
    cores = os.cpu_count() or 1
    start_work()
    from oilwhirl.sweeps.execution import (  # noqa: PLC0415
        ResultStore,
        check_study,
        store_path,
        sweep,
    )

    check_study(study)
    resumed = store_path(out).exists()
    if resumed:
        ResultStore(store_path(out), study)  # refuses a store of another study, first
    on = (f"on the Dask cluster at {args.scheduler}" if args.scheduler
          else f"on {workers or cores} worker(s)")
    print(f"oilwhirl: sweep of {study.size} points of {study.analysis} over "
          f"{len(study.dims)} dimension(s) {on}"
          + ("; resuming, finished points are kept" if resumed else "")
          + "; the time left is shown as the first points finish", file=sys.stderr)
    progress = Progress(not args.json, what="sweeping",
                        unit="points")
    try:
        ds = sweep(study, out, workers=workers, scheduler=args.scheduler,
                   progress=progress)
    except KeyboardInterrupt:
        progress.close()
        print(f"oilwhirl sweep: interrupted; the finished points are kept in "
              f"{store_path(out)}: run the same command again to finish", file=sys.stderr)
        return 130
    progress.close()
    figures: list[str] = []
    if args.csv:
        from oilwhirl.sweeps.execution import write_csv  # noqa: PLC0415

        write_csv(study, ds, Path(args.csv))
    if prefix is not None:
        figures = _plot(ds, str(prefix))
    status = ds["status"].values.ravel()
    failed = int((status != "ok").sum())
    summary = {"out": str(out), "store": str(store_path(out)), "points": study.size,
               "failed": failed, "resumed": resumed, "analysis": study.analysis,
               "dims": {d.name: d.values.size for d in study.dims},
               "csv": args.csv, "figures": figures}
    if args.json:
        emit_json(summary)
    else:
        shape = " x ".join(f"{d.values.size} {d.name}" for d in study.dims) or "1 point"
        print(f"{study.analysis} sweep over {shape}: {study.size} points"
              + (" (resumed)" if resumed else "") + f", {failed} failed; results in {out}")
        for kind in sorted(set(status) - {"ok"}):
            first = ds["message"].values.ravel()[list(status).index(kind)]
            print(f"  {int((status == kind).sum())} {kind}, e.g.: {first}")
        for f in figures:
            print(f"  figure: {f}")
    return EXIT_OK


def _plot(ds: Any, prefix: str) -> list[str]:
    from oilwhirl.report.plot_sweep import sweep_figures  # noqa: PLC0415
    from oilwhirl.report.style import save_figure  # noqa: PLC0415

    written = []
    for name, fig in sweep_figures(ds).items():
        path = Path(f"{prefix}_{name}.png")
        save_figure(fig, path)
        written.append(str(path))
    return written


def _cmd_plot(args: argparse.Namespace) -> int:
    from oilwhirl.errors import InputError  # noqa: PLC0415

    path = Path(args.results)
    if path.is_dir():
        raise InputError(f"{args.results!r} is a directory, not a results file")
    if not path.is_file():
        raise InputError(f"results file {args.results!r} does not exist")
    prefix = plot_prefix(args.prefix or str(path.with_suffix("")), path.stem)
    with open(path, "rb") as fh:
        magic = fh.read(4)
    if magic[:3] != b"CDF":  # NetCDF 3, what oilwhirl sweep writes (scipy's engine)
        kind = ("an HDF5 or NetCDF 4 file" if magic == b"\x89HDF" else
                "empty" if not magic else "not a NetCDF file")
        raise InputError(f"{args.results!r} is {kind}; oilwhirl sweep writes its results "
                         "as NetCDF 3 (--out RESULTS.nc)")
    import xarray as xr  # noqa: PLC0415

    try:
        ds = xr.load_dataset(path, engine="scipy")
    except (OSError, ValueError, TypeError) as exc:
        raise InputError(f"{args.results!r} is not a results file of oilwhirl sweep: "
                         f"{exc}") from None
    if "status" not in ds:
        raise InputError(f"{args.results!r} is not a results file of oilwhirl sweep")
    assert prefix is not None
    for f in _plot(ds, str(prefix)):
        print(f"figure: {f}")
    return EXIT_OK
