"""A parameter study: a case, an analysis, fixed overrides, a grid, the analysis's options.

Read from TOML (``oilwhirl sweep STUDY.toml``)::

    case = "rotor.toml"            # optional; the paper's rotor by default
    analysis = "stability"         # stability | floquet | simulate | runup
    [set]                          # fixed overrides, dotted case paths, with units
    "control.law" = "pd"
    [grid]                         # one dimension per entry
    "control.kp" = { start = 0, stop = 10, num = 21 }
    "control.kd" = { start = "1 ms", stop = "1 s", num = 13, log = true }
    [options]                      # the analysis's own options
    speed_min = "100 rad/s"

Everything is checked before anything runs: unknown paths or options, empty or
inconsistent grids, units of the wrong dimension, and every grid value against its
parameter's domain, each with one line saying what is wrong. A study has a fingerprint
(a hash of its canonical form) that a results store is tied to.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import tomllib
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from oilwhirl.errors import InputError
from oilwhirl.model.case import Case, paper_case, parameter
from oilwhirl.model.casefile import load_case
from oilwhirl.model.units import parse_quantity

__all__ = ["ANALYSES", "Dimension", "Study", "load_study", "study_from_dict"]

# Each analysis's options: name -> (kind, default; None when required, "default" for the
# analysis's own default). "speed" may be a grid dimension of the analyses that take one
# speed. contact_ratio: the film's e/c at which a run stops as a rub (simulate's option).
ANALYSES: dict[str, dict[str, tuple[str, Any]]] = {
    "stability": {"speed_min": ("angular_speed", 100.0), "speed_max": ("angular_speed", 6000.0),
                  "points": ("count", 60)},
    "floquet": {"speed": ("angular_speed", None), "segments": ("count", 1)},
    "simulate": {"speed": ("angular_speed", None), "t_end": ("time", 1.0),
                 "switch_off_at": ("time", -1.0), "contact_ratio": ("ratio", "default")},
    "runup": {"speed_min": ("angular_speed", None), "speed_max": ("angular_speed", None),
              "rate": ("angular_acceleration", None), "bins": ("count", 50),
              "contact_ratio": ("ratio", "default")},
}
_TAKES_SPEED = ("floquet", "simulate")


@dataclass(frozen=True)
class Dimension:
    """One swept parameter: its dotted path (or "speed"), SI values and unit."""

    name: str
    values: np.ndarray
    unit: str


@dataclass(frozen=True)
class Study:
    """A validated study (SI units throughout)."""

    case: Case
    analysis: str
    dims: tuple[Dimension, ...]
    options: dict[str, Any]
    fixed: dict[str, Any] = field(default_factory=dict)
    source: dict[str, Any] = field(default_factory=dict)

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(d.values.size for d in self.dims)

    @property
    def size(self) -> int:
        return math.prod(self.shape)

    @property
    def fingerprint(self) -> str:
        """A hash of what decides the results: case, analysis, grid, options."""
        canon = json.dumps({"case": self.case.as_dict(), "analysis": self.analysis,
                            "dims": [[d.name, d.values.tolist()] for d in self.dims],
                            "options": self.options}, sort_keys=True, default=str)
        return hashlib.sha256(canon.encode()).hexdigest()[:16]

    def point(self, index: int) -> tuple[Case, dict[str, float]]:
        """The case and the grid values (plus the analysis's speed) of point ``index`` (C
        order over the grid)."""
        where = np.unravel_index(index, self.shape)
        case = self.case
        values = {}
        for dim, k in zip(self.dims, where, strict=True):
            value = float(dim.values[k])
            values[dim.name] = value
            if dim.name != "speed":
                case = case.replace_path(dim.name, value)
        return case, values

    def indices(self) -> Iterator[int]:
        return iter(range(self.size))

    def as_json(self) -> str:
        """The study as written, for the results' attributes."""
        return json.dumps(self.source, sort_keys=True, default=str)


def _kind_of(path: str) -> tuple[str, str]:
    if path == "speed":
        return "angular_speed", "rad/s"
    spec = parameter(path)
    return spec.kind, spec.unit


def _parse(value: object, kind: str, what: str) -> Any:
    if kind == "count":
        if not (isinstance(value, int) and not isinstance(value, bool) and value >= 1):
            raise InputError(f"{what} must be a positive integer, got {value!r}")
        return value
    if kind == "choice":
        return value
    if kind == "ratio":
        if not (isinstance(value, int | float) and not isinstance(value, bool)
                and 0 < value <= 1):
            raise InputError(f"{what} must be a number in (0, 1], got {value!r}")
        return float(value)
    return parse_quantity(value, kind, what)


def _dimension(path: str, spec: object) -> Dimension:
    kind, unit = _kind_of(path)
    what = f"[grid] {path!r}"
    if isinstance(spec, list):
        if not spec:
            raise InputError(f"{what}: an empty list of values")
        if kind == "choice":
            raise InputError(f"{what}: a choice parameter cannot be a grid dimension; put it "
                             "in [set] and run one study per choice")
        values = np.array([_parse(v, kind, what) for v in spec], dtype=float)
    elif isinstance(spec, dict):
        unknown = set(spec) - {"start", "stop", "num", "log"}
        if unknown:
            raise InputError(f"{what}: unknown key {sorted(unknown)[0]!r}; expected start, "
                             "stop, num and optionally log")
        missing = [k for k in ("start", "stop", "num") if k not in spec]
        if missing:
            raise InputError(f"{what}: missing {', '.join(missing)} (e.g. {{ start = 0, "
                             "stop = 10, num = 21 }})")
        if kind == "choice":
            raise InputError(f"{what}: a choice parameter cannot be a grid dimension")
        start, stop = (_parse(spec[k], kind, what) for k in ("start", "stop"))
        num = spec["num"]
        if not (isinstance(num, int) and not isinstance(num, bool) and num >= 1):
            raise InputError(f"{what}: num must be a positive integer, got {num!r}")
        log = spec.get("log", False)
        if not isinstance(log, bool):
            raise InputError(f"{what}: log must be true or false, got {log!r}")
        if log and not (start > 0 and stop > 0):
            raise InputError(f"{what}: a logarithmic grid needs positive start and stop")
        values = np.geomspace(start, stop, num) if log else np.linspace(start, stop, num)
    else:
        raise InputError(f"{what}: expected a list of values or a table {{ start, stop, num "
                         "}}")
    if np.unique(values).size != values.size:
        raise InputError(f"{what}: repeated values")
    return Dimension(path, values, unit)


def study_from_dict(data: dict[str, Any], base: Path | None = None) -> Study:
    """A validated Study from the parsed TOML (``base``: the study file's folder)."""
    unknown = set(data) - {"case", "analysis", "set", "grid", "options"}
    if unknown:
        raise InputError(f"unknown key {sorted(unknown)[0]!r} in the study; expected case, "
                         "analysis, [set], [grid], [options]")
    analysis = data.get("analysis")
    if analysis not in ANALYSES:
        raise InputError(f"analysis must be one of {', '.join(ANALYSES)}, got {analysis!r}")
    if "case" in data:
        path = Path(str(data["case"]))
        case = load_case(path if path.is_absolute() or base is None else base / path)
    else:
        case = paper_case()
    fixed = data.get("set", {})
    if not isinstance(fixed, dict):
        raise InputError("[set] must be a table of dotted case paths and values")
    for path, value in fixed.items():
        if path == "speed":
            raise InputError("[set]: the speed is an option of the analysis ([options] "
                             "speed) or a [grid] dimension, not a case parameter")
        case = case.replace_path(path, value)
    grid = data.get("grid", {})
    if not isinstance(grid, dict):
        raise InputError("[grid] must be a table, one dimension per entry")
    dims = tuple(_dimension(path, spec) for path, spec in grid.items())
    names = [d.name for d in dims]
    overlap = set(names) & set(fixed)
    if overlap:
        raise InputError(f"{sorted(overlap)[0]!r} is both fixed in [set] and swept in [grid]")
    if "speed" in names and analysis not in _TAKES_SPEED:
        raise InputError(f"the {analysis} analysis covers a speed range itself: speed cannot "
                         "be a grid dimension (use speed_min and speed_max in [options])")
    spec = ANALYSES[analysis]
    given = data.get("options", {})
    if not isinstance(given, dict):
        raise InputError("[options] must be a table")
    bad = set(given) - set(spec)
    if bad:
        raise InputError(f"[options]: unknown option {sorted(bad)[0]!r} for {analysis}; "
                         f"expected {', '.join(spec)}")
    options: dict[str, Any] = {}
    for name, (kind, default) in spec.items():
        if name in given:
            if name == "speed" and "speed" in names:
                raise InputError("speed is both a [grid] dimension and an option")
            options[name] = _parse(given[name], kind, f"[options] {name}")
        elif name == "speed" and "speed" in names:
            continue
        elif default is None:
            raise InputError(f"[options]: {analysis} needs {name}")
        else:
            options[name] = None if default == "default" else default
    if "speed_min" in options and "speed_max" in options and not (
            options["speed_max"] > options["speed_min"]):
        raise InputError("[options]: speed_max must be above speed_min")
    if not grid:
        raise InputError("[grid] is empty or missing: a study sweeps at least one "
                         "parameter (for one point, run the analysis's own command)")
    study = Study(case=case, analysis=analysis, dims=dims, options=options, fixed=fixed,
                  source=data)
    if study.size == 0:
        raise InputError("the grid is empty")
    # Every grid value against its parameter's domain, before anything runs: the corners
    # of the grid and each value on its own.
    for dim in dims:
        if dim.name == "speed":
            if np.any(dim.values <= 0):
                raise InputError("[grid] 'speed': speeds must be positive")
            continue
        for value in dim.values:
            case.replace_path(dim.name, float(value))
    for corner in itertools.product(*[(0, d.values.size - 1) for d in dims]):
        study.point(int(np.ravel_multi_index(corner, study.shape)) if dims else 0)
    return study


def load_study(path: str | Path) -> Study:
    """Read and validate a study file (InputError, one line, for anything wrong)."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError(f"study file {str(p)!r} does not exist") from None
    except OSError as exc:
        raise InputError(f"cannot read study file {str(p)!r}: {exc.strerror}") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"study file {str(p)!r} is not valid TOML: {exc}") from None
    return study_from_dict(data, p.parent)
