"""A result's JSON form as an xarray Dataset (``oilwhirl.results.files.write_report``
writes either to a file).

Every result says what it is in one place, ``as_dict()`` (the ``--json`` output, SI
units); the Dataset is built from that dict by fixed rules, so that the NetCDF file and
the JSON never disagree:

- numbers, strings and booleans become attributes (None becomes the string "null"), and
  nested tables flatten into dotted attribute names (``control.kp``);
- a list of numbers, or of equally shaped lists of numbers, becomes a variable; lists as
  long as the result's ``speeds`` share its dimension ``point``, others get their own;
- a list of tables (bifurcations, boundary curves) becomes one variable per key along a
  dimension named after the list (``bifurcations``), or, where the tables' arrays differ
  in length (curves of different lengths), one group of variables per table
  (``curves_0_points``, ...).

xarray is imported only when a Dataset is asked for.
"""

from __future__ import annotations

import json
from typing import Any

import numpy as np

__all__ = ["UNITS", "report_dataset"]

UNITS = {"speeds": "rad/s", "speed": "rad/s", "hopf_speed": "rad/s", "fold_speed": "rad/s",
         "period": "s", "periods": "s", "amplitude": "m", "amplitudes": "m",
         "basin_radius": "m", "whirl_frequency": "rad/s", "x_range": "", "y_range": ""}


def _array(value: list[Any]) -> np.ndarray | None:
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError):
        return None
    return arr if arr.dtype != object else None


def _add_list(variables: dict[str, Any], name: str, value: list[Any], n_points: int | None,
              first: str | None = None) -> bool:
    """A list of numbers (any depth) as one variable; False if it is not one."""
    arr = _array(value)
    if arr is None:
        return False
    if first is None:
        first = "point" if n_points is not None and arr.ndim and arr.shape[0] == n_points \
            else f"{name}_index"
    dims = (first, *(f"{name}_axis{k}" for k in range(1, arr.ndim)))
    variables[name] = (dims, arr, {"units": UNITS.get(name, "")})
    return True


def _flatten(prefix: str, table: dict[str, Any], attrs: dict[str, Any]) -> None:
    for key, value in table.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            _flatten(f"{name}.", value, attrs)
        elif value is None:
            attrs[name] = "null"
        elif isinstance(value, bool):
            attrs[name] = int(value)
        elif isinstance(value, str | int | float):
            attrs[name] = value
        else:
            attrs[name] = json.dumps(value)


def _add_tables(variables: dict[str, Any], attrs: dict[str, Any], name: str,
                tables: list[dict[str, Any]]) -> None:
    keys = list(tables[0])
    columns = {k: [t.get(k) for t in tables] for k in keys}
    for key, column in columns.items():
        arr = _array(column)
        if arr is not None:
            dims = (name, *(f"{name}_{key}_axis{k}" for k in range(1, arr.ndim)))
            variables[f"{name}_{key}"] = (dims, arr, {"units": UNITS.get(key, "")})
        elif all(isinstance(v, str) for v in column):
            variables[f"{name}_{key}"] = ((name,), np.array(column, dtype=str), {})
        else:  # arrays of different lengths: one group per table
            for i, v in enumerate(column):
                if not (isinstance(v, list) and _add_list(variables, f"{name}_{i}_{key}", v,
                                                          None, f"{name}_{i}_point")):
                    _flatten(f"{name}_{i}_{key}", {"": v}, attrs)


def report_dataset(report: dict[str, Any], title: str) -> Any:
    """The xarray Dataset of a result's ``as_dict()`` (see the module's rules)."""
    import xarray as xr  # noqa: PLC0415 - only for those who ask for a Dataset

    speeds = report.get("speeds")
    n_points = len(speeds) if isinstance(speeds, list) else None
    variables: dict[str, Any] = {}
    attrs: dict[str, Any] = {"title": title, "conventions": "oilwhirl result, SI units"}
    for key, value in report.items():
        if isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
            _add_tables(variables, attrs, key, value)
        elif isinstance(value, list) and value and _add_list(variables, key, value, n_points):
            continue
        elif isinstance(value, dict):
            _flatten(f"{key}.", value, attrs)
        else:
            _flatten("", {key: value}, attrs)
    return xr.Dataset({k: xr.Variable(*v) for k, v in variables.items()}, attrs=attrs)
