"""Parameter studies at scale: every point of a study's grid, on local processes or a Dask
cluster, recorded as it finishes, gathered into an xarray Dataset.

Execution. Points (C order over the grid) go out in batches, many more batches than
workers, so that the pool balances them as they finish (their cost varies many-fold:
a Floquet shooting near the shell takes a hundred times one far from it). The first
point runs in this process before any worker starts: it compiles (or loads) the numba
kernels once and writes numba's on-disk cache, so the workers only read it and never
race to write it; local workers are forked from this process on Linux and so inherit
the loaded kernels (elsewhere, and on a cluster, each worker loads them once, in its
initializer or before its first task, not per point).
``workers = 1`` runs in this process; a ``scheduler`` address sends the batches to an
existing ``dask.distributed`` cluster instead, with the same results point by point.

Nothing lost. Each finished batch is appended to a store beside the results
(``RESULTS.nc.points.jsonl``: a header with the study's fingerprint, then one JSON line
per point) and flushed to disk with ``fsync`` before the next is taken. A sweep killed
at any moment, SIGKILL included, and run again with the same command computes only the
points missing from the store (a line cut short by the kill is dropped) and ends with
the same Dataset. A store of another study is refused.
"""

from __future__ import annotations

import itertools
import json
import math
import os
import signal
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from multiprocessing import get_context
from pathlib import Path
from typing import Any

import numpy as np

from oilwhirl import __version__
from oilwhirl.errors import InputError, OilwhirlError, SimulationError, status_of
from oilwhirl.model.options import DEFAULT_ONSET_THRESHOLD, DEFAULT_SAMPLES_PER_PERIOD
from oilwhirl.model.study import Study
from oilwhirl.resources import die_with_parent, forking_is_safe
from oilwhirl.results.status import Status

__all__ = ["RESULTS", "STORE_SUFFIX", "ResultStore", "check_study", "evaluate_point",
           "run_sweep", "sweep", "to_dataset"]

# analysis -> (result name, unit, meaning)
RESULTS: dict[str, tuple[tuple[str, str, str], ...]] = {
    "stability": (("threshold_speed", "rad/s", "where the equilibrium loses stability"),
                  ("real_pair_merge_speed", "rad/s", "where two real film modes merge"),
                  ("whirl_ratio_at_threshold", "1", "whirl frequency over speed there"),
                  ("stable_at_start", "1", "1 if the equilibrium is stable at speed_min")),
    "floquet": (("max_multiplier_modulus", "1", "largest |Floquet multiplier|"),
                ("stable", "1", "1 if the periodic unbalance response is stable"),
                ("max_eccentricity_ratio", "1", "largest e/c of the film on the orbit")),
    "simulate": (("max_eccentricity_ratio", "1", "largest e/c of the film, last window"),
                 ("frequency_ratio", "1", "dominant frequency over rotor frequency"),
                 ("peak_to_peak_z", "m", "vertical orbit peak-to-peak, last window"),
                 ("max_transmitted_force", "N", "largest force on the casing, last window")),
    "runup": (("onset_speed", "rad/s", "where subsynchronous vibration appears"),
              ("max_eccentricity_ratio", "1", "largest e/c of the film on the way up"),
              ("max_subsynchronous_amplitude", "m", "largest subsynchronous line")),
}
STORE_SUFFIX = ".points.jsonl"
_STORE_FORMAT = "oilwhirl-sweep-store"


class _StoppedEarlyError(SimulationError):
    """A run that stopped early, with the status it stopped with."""

    def __init__(self, status: str, message: str) -> None:
        super().__init__(message)
        self.status = Status(status)


def _number(value: Any) -> float | None:
    if value is None:
        return None
    value = float(value)
    return value if math.isfinite(value) else None


def _analyse(study: Study, case: Any, speed: float | None) -> dict[str, float | None]:
    opts = study.options
    if study.analysis == "stability":
        from oilwhirl.analyses.stability import speed_grid, stability_vs_speed  # noqa: PLC0415

        sa = stability_vs_speed(case, speed_grid(opts["speed_min"], opts["speed_max"],
                                                 opts["points"]))
        return {"threshold_speed": _number(sa.threshold_speed),
                "real_pair_merge_speed": _number(sa.real_pair_merge_speed),
                "whirl_ratio_at_threshold": _number(sa.whirl_ratio_at_threshold),
                "stable_at_start": float(sa.stable_at_start)}
    assert speed is not None or study.analysis == "runup"
    if study.analysis == "floquet":
        from oilwhirl.analyses.floquet import floquet  # noqa: PLC0415

        r = floquet(case, float(speed), segments=opts["segments"])  # type: ignore[arg-type]
        return {"max_multiplier_modulus": r.max_multiplier_modulus, "stable": float(r.stable),
                "max_eccentricity_ratio": r.max_eccentricity_ratio}
    if study.analysis == "simulate":
        from oilwhirl.analyses.transient import simulate  # noqa: PLC0415
        from oilwhirl.analyses.windows import summarize  # noqa: PLC0415

        switch = opts["switch_off_at"]
        sim = simulate(case, float(speed), t_end=opts["t_end"],  # type: ignore[arg-type]
                       switch_off_at=switch if switch >= 0 else None,
                       contact_ratio=opts["contact_ratio"])
        if not sim.complete:
            raise _StoppedEarlyError(sim.status, sim.message)
        w = summarize(sim).windows[-1]
        return {"max_eccentricity_ratio": _number(w.max_eccentricity_ratio),
                "frequency_ratio": _number(w.frequency_ratio),
                "peak_to_peak_z": _number(w.peak_to_peak_z),
                "max_transmitted_force": _number(w.max_transmitted_force)}
    from oilwhirl.analyses.runup import run_up  # noqa: PLC0415

    ru = run_up(case, opts["speed_min"], opts["speed_max"], opts["rate"], bins=opts["bins"],
                contact_ratio=opts["contact_ratio"])
    if ru.status != "ok" or ru.up is None:
        raise _StoppedEarlyError(ru.status, ru.message)
    up = ru.up
    return {"onset_speed": _number(up.crossing_speed),
            "max_eccentricity_ratio": _number(np.nanmax(up.max_eccentricity_ratio)),
            "max_subsynchronous_amplitude": _number(np.nanmax(up.subsynchronous_amplitude))}


def check_study(study: Study) -> None:
    """The analysis's own input checks at every corner of the grid, before any point
    runs: a study whose options would fail at every point (a run too long to hold, a
    ramp too fast to bin) is refused in one line that names its keys."""
    corners = {int(np.ravel_multi_index(c, study.shape))
               for c in itertools.product(*[(0, d.values.size - 1) for d in study.dims])}
    for index in sorted(corners) if study.dims else [0]:
        case, grid = study.point(index)
        try:
            _check_point(study, case, grid.get("speed", study.options.get("speed")))
        except InputError as exc:
            where = ", ".join(f"{name} = {value:g}" for name, value in grid.items())
            raise InputError(f"[options]: {exc}"
                             + (f" (at the grid point {where})" if where else "")) from None


def _check_point(study: Study, case: Any, speed: float | None) -> None:
    opts = study.options
    if study.analysis == "stability":
        from oilwhirl.analyses.stability import speed_grid  # noqa: PLC0415

        speed_grid(opts["speed_min"], opts["speed_max"], opts["points"])
    elif study.analysis == "floquet":
        if not 1 <= opts["segments"] <= 64:
            raise InputError(f"segments must lie in 1-64, got {opts['segments']}")
    elif study.analysis == "simulate":
        from oilwhirl.analyses.transient import check_memory, output_samples  # noqa: PLC0415

        assert speed is not None
        switch = opts["switch_off_at"]
        if switch >= 0 and not switch < opts["t_end"]:
            raise InputError(f"switch_off_at ({switch:g} s) must come before t_end "
                             f"({opts['t_end']:g} s)")
        check_memory(output_samples(opts["t_end"], speed, DEFAULT_SAMPLES_PER_PERIOD, None),
                     lower="lower t_end")
    else:
        from oilwhirl.analyses.runup import check_ramp_inputs  # noqa: PLC0415
        from oilwhirl.analyses.transient import check_memory, output_samples  # noqa: PLC0415

        duration = (opts["speed_max"] - opts["speed_min"]) / opts["rate"]
        check_ramp_inputs(opts["speed_min"], opts["speed_max"], opts["rate"], "up",
                          opts["bins"], DEFAULT_ONSET_THRESHOLD)
        check_memory(output_samples(duration, opts["speed_max"], DEFAULT_SAMPLES_PER_PERIOD,
                                    None), lower="raise rate")


def evaluate_point(study: Study, index: int) -> dict[str, Any]:
    """One point: ``{"i", "status", "message", "values"}``; a point that fails (contact,
    no equilibrium, no convergence) is recorded with its reason instead of raising."""
    try:
        case, grid = study.point(index)
        speed = grid.get("speed", study.options.get("speed"))
        values = _analyse(study, case, speed)
        return {"i": index, "status": "ok", "message": "", "values": values}
    except (OilwhirlError, np.linalg.LinAlgError) as exc:
        return {"i": index, "status": str(status_of(exc)), "message": str(exc),
                "values": {}}


def run_batch(study: Study, indices: Sequence[int]) -> list[dict[str, Any]]:
    """The points of one task (what a worker runs)."""
    return [evaluate_point(study, int(i)) for i in indices]


def warm_up(study: Study, parent: int | None = None) -> None:
    """A worker's initializer: for a local pool's, end with the command ``parent`` if it
    is killed outright (a Dask worker's life is its nanny's); leave Ctrl-C to the
    command (a terminal sends it to the whole process group; the command stops the pool
    and keeps the finished points, while a worker that took it would die with a
    traceback); then load (or compile) the kernels the study's analysis uses."""
    if parent is not None:
        die_with_parent(parent)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    evaluate_point(study, 0)


class ResultStore:
    """The append-only record of finished points beside the results file."""

    def __init__(self, path: Path, study: Study) -> None:
        self.path = path
        self.study = study
        self.records: dict[int, dict[str, Any]] = {}
        header = {"format": _STORE_FORMAT, "version": 1, "fingerprint": study.fingerprint,
                  "analysis": study.analysis, "size": study.size}
        if path.exists():
            self._load(header)
        else:
            with open(path, "w", encoding="utf-8") as fh:
                fh.write(json.dumps(header) + "\n")
                fh.flush()
                os.fsync(fh.fileno())

    def _load(self, header: dict[str, Any]) -> None:
        good = 0
        with open(self.path, "rb") as fh:
            data = fh.read()
        lines = data.split(b"\n")
        try:
            first = json.loads(lines[0])
        except (json.JSONDecodeError, UnicodeDecodeError):
            raise InputError(f"{str(self.path)!r} is not an oilwhirl results store; remove it "
                             "or choose another --out") from None
        if first.get("format") != _STORE_FORMAT:
            raise InputError(f"{str(self.path)!r} is not an oilwhirl results store")
        if first.get("fingerprint") != header["fingerprint"]:
            raise InputError(
                f"the results store {str(self.path)!r} belongs to another study (its "
                f"fingerprint {first.get('fingerprint')}, {first.get('analysis')} over "
                f"{first.get('size')} points; this study's {header['fingerprint']}, "
                f"{header['analysis']} over {header['size']}): remove it or choose another "
                "--out")
        good = len(lines[0]) + 1
        for line in lines[1:]:
            if not line.endswith(b"}"):
                break  # the last line, cut short by a kill
            try:
                record = json.loads(line)
            except (json.JSONDecodeError, UnicodeDecodeError):
                break
            self.records[int(record["i"])] = record
            good += len(line) + 1
        if good < len(data):
            with open(self.path, "r+b") as fh:  # drop the torn tail before appending
                fh.truncate(good)

    def append(self, records: Iterable[dict[str, Any]]) -> None:
        lines = []
        for record in records:
            self.records[int(record["i"])] = record
            lines.append(json.dumps(record, allow_nan=False))
        if not lines:
            return
        with open(self.path, "a", encoding="utf-8") as fh:
            fh.write("\n".join(lines) + "\n")
            fh.flush()
            os.fsync(fh.fileno())

    @property
    def missing(self) -> list[int]:
        return [i for i in range(self.study.size) if i not in self.records]


def _batches(indices: list[int], workers: int) -> list[list[int]]:
    # About 8 batches per worker for balancing, at most 64 points each so that a kill
    # loses little, at least one point.
    size = max(1, min(64, math.ceil(len(indices) / (8 * max(workers, 1)))))
    return [indices[k:k + size] for k in range(0, len(indices), size)]


def _connect(scheduler: str) -> Any:
    try:
        from distributed import Client  # noqa: PLC0415
    except ImportError:
        raise InputError("--scheduler needs dask's distributed package: pip install "
                         "'oilwhirl[cluster]'") from None
    try:
        return Client(scheduler, timeout="5s")
    except (OSError, TimeoutError) as exc:
        raise InputError(f"cannot reach the Dask scheduler at {scheduler!r} within 5 s: "
                         f"{exc}") from None


def run_sweep(study: Study, store: ResultStore, *, workers: int | None = None,
              scheduler: str | None = None,
              progress: Callable[[float, float], None] | None = None) -> None:
    """Compute the points missing from ``store``, appending each finished batch."""
    todo = store.missing
    total = study.size
    done = total - len(todo)
    if not todo:
        return
    client = _connect(scheduler) if scheduler is not None else None  # fail fast
    if progress is not None:
        progress(done, total)
    # The first point here: compiles or loads the kernels once, before any worker reads
    # numba's cache.
    store.append([evaluate_point(study, todo[0])])
    done += 1
    todo = todo[1:]
    n_workers = workers if workers is not None else (os.cpu_count() or 1)
    if scheduler is None and n_workers <= 1:
        for batch in _batches(todo, 1):
            store.append(run_batch(study, batch))
            done += len(batch)
            if progress is not None:
                progress(done, total)
        return
    batches = _batches(todo, n_workers)
    if client is not None:
        try:
            client.run(warm_up, study)
            from distributed import as_completed  # noqa: PLC0415

            futures = [client.submit(run_batch, study, b, pure=False) for b in batches]
            for future in as_completed(futures):
                records = future.result()
                store.append(records)
                done += len(records)
                if progress is not None:
                    progress(done, total)
        finally:
            client.close()
        return
    # Forked workers inherit the kernels this process has just loaded (no import or cache
    # read per worker). Forking is safe only from a single-threaded process (a notebook
    # or a threaded caller is not): otherwise, and off Linux, workers are spawned and load
    # the kernels in the initializer.
    context = get_context("fork" if forking_is_safe() else "spawn")
    pool = ProcessPoolExecutor(max_workers=n_workers, mp_context=context,
                               initializer=warm_up, initargs=(study, os.getpid()))
    pending: set[Future[list[dict[str, Any]]]] = set()
    queue = list(batches)
    try:
        while queue or pending:
            while queue and len(pending) < 2 * n_workers:
                pending.add(pool.submit(run_batch, study, queue.pop(0)))
            finished, pending = wait(pending, return_when=FIRST_COMPLETED)
            for future in finished:
                records = future.result()
                store.append(records)
                done += len(records)
                if progress is not None:
                    progress(done, total)
    except BaseException:
        _stop_at_once(pool)
        raise
    pool.shutdown()


def _stop_at_once(pool: ProcessPoolExecutor) -> None:
    """Ctrl-C or a failure: end the workers now. ``shutdown`` alone waits for the batches
    the workers are running (up to 64 points each, a minute's work on a loaded machine),
    and the workers ignore SIGINT; what they had not finished is not in the store, so
    nothing finished is lost. The executor has no public way to kill its processes
    before Python 3.14 (``terminate_workers``), hence its private process table."""
    for process in list((getattr(pool, "_processes", None) or {}).values()):
        if process.is_alive():
            process.terminate()
    pool.shutdown(wait=True, cancel_futures=True)


def to_dataset(study: Study, records: dict[int, dict[str, Any]]) -> Any:
    """The xarray Dataset of a finished study: one dimension per grid entry, one variable
    per result (NaN where a point failed or has no value), ``status`` and ``message``
    per point, ``units`` on everything, the study and oilwhirl's version as attributes."""
    import xarray as xr  # noqa: PLC0415

    shape = study.shape
    data_vars: dict[str, Any] = {}
    dims = [d.name for d in study.dims]
    for name, unit, meaning in RESULTS[study.analysis]:
        values = np.full(study.size, np.nan)
        for i, record in records.items():
            value = record["values"].get(name)
            if value is not None:
                values[i] = value
        data_vars[name] = (dims, values.reshape(shape), {"units": unit, "long_name": meaning})
    status = np.array([records[i]["status"] if i in records else "missing"
                       for i in range(study.size)], dtype=object).reshape(shape)
    message = np.array([records[i]["message"] if i in records else ""
                        for i in range(study.size)], dtype=object).reshape(shape)
    data_vars["status"] = (dims, status, {"units": "1", "long_name": "ok, contact, "
                                          "no_equilibrium, no_convergence or failed"})
    data_vars["message"] = (dims, message, {"units": "1", "long_name": "why a point failed"})
    coords = {d.name: (d.name, d.values, {"units": d.unit}) for d in study.dims}
    attrs = {"study": study.as_json(), "analysis": study.analysis,
             "fingerprint": study.fingerprint, "oilwhirl_version": __version__,
             "options": json.dumps(study.options, sort_keys=True),
             "case": json.dumps(study.case.as_dict(), sort_keys=True, default=str)}
    return xr.Dataset(data_vars, coords=coords, attrs=attrs)


def store_path(out: Path) -> Path:
    return out.with_name(out.name + STORE_SUFFIX)


def write_netcdf(ds: Any, out: Path) -> None:
    """Atomically (a temporary file renamed over ``out``), NetCDF 3 by scipy."""
    tmp = out.with_name(f".{out.name}.{os.getpid()}.tmp")
    try:
        ds.to_netcdf(tmp, engine="scipy")
        os.replace(tmp, out)
    finally:
        if tmp.exists():
            tmp.unlink()


def write_csv(study: Study, ds: Any, out: Path) -> None:
    import csv  # noqa: PLC0415
    import io  # noqa: PLC0415

    from oilwhirl.results.atomic import write_atomic  # noqa: PLC0415

    names = [name for name, _u, _m in RESULTS[study.analysis]]
    buf = io.StringIO()
    writer = csv.writer(buf)
    writer.writerow([f"{d.name} [{d.unit}]" for d in study.dims]
                    + [f"{n} [{ds[n].attrs['units']}]" for n in names] + ["status", "message"])
    for i in range(study.size):
        _case, grid = study.point(i)
        where = np.unravel_index(i, study.shape)
        row = [repr(grid[d.name]) for d in study.dims]
        row += ["" if np.isnan(v := float(ds[n].values[where])) else repr(v) for n in names]
        row += [str(ds["status"].values[where]), str(ds["message"].values[where])]
        writer.writerow(row)
    write_atomic(out, buf.getvalue().encode())


def sweep(study: Study, out: str | Path | None = None, *, workers: int | None = None,
          scheduler: str | None = None,
          progress: Callable[[float, float], None] | None = None) -> Any:
    """Run ``study`` and return its xarray Dataset.

    With ``out`` the results go to that NetCDF file and the store beside it
    (``out + ".points.jsonl"``) keeps every finished point, so that the same call after
    an interruption computes only what is missing. Without ``out`` the points are kept
    in a temporary store and the Dataset is returned only.
    """
    if out is None:
        import tempfile  # noqa: PLC0415

        with tempfile.TemporaryDirectory() as tmp:
            return sweep(study, Path(tmp) / "results.nc", workers=workers,
                         scheduler=scheduler, progress=progress)
    out = Path(out)
    check_study(study)
    store = ResultStore(store_path(out), study)
    run_sweep(study, store, workers=workers, scheduler=scheduler, progress=progress)
    ds = to_dataset(study, store.records)
    write_netcdf(ds, out)
    return ds

