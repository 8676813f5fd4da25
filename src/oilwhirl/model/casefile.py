"""TOML case files: read a :class:`~oilwhirl.model.case.Case`, write a commented template.

Values are plain SI numbers or strings with units (``"40.5 um"``). A key left out takes
the paper's value. Unknown sections and keys are errors that name the closest valid key.
"""

from __future__ import annotations

import difflib
import json
import math
import tomllib
from pathlib import Path
from typing import Any

from oilwhirl.errors import InputError
from oilwhirl.model.case import (
    PARAMETERS,
    Bearing,
    Case,
    Controller,
    Parameter,
    Rotor,
    check_choice,
    parameter,
)
from oilwhirl.model.units import parse_quantity

__all__ = ["SCHEMA", "case_from_dict", "case_to_toml", "load_case"]

def _schema() -> dict[str, dict[str, str]]:
    out: dict[str, dict[str, str]] = {}
    for spec in PARAMETERS:
        section, key = spec.path.split(".")
        out.setdefault(section, {})[key] = spec.kind
    return out


SCHEMA: dict[str, dict[str, str]] = _schema()
"""section -> key -> quantity kind (see oilwhirl.model.units.KINDS; "choice" is a name), derived
from the model's field metadata."""
_TOP_LEVEL = ("name",)


def _unknown(what: str, key: str, valid: list[str]) -> InputError:
    hint = difflib.get_close_matches(key, valid, n=1)
    suggestion = f" (did you mean {hint[0]!r}?)" if hint else ""
    return InputError(f"unknown {what} {key!r}{suggestion}; valid: {', '.join(valid)}")


def case_from_dict(data: dict[str, Any], *, source: str = "case") -> Case:
    """Build a :class:`Case` from a parsed TOML mapping, checking every key and unit."""
    for key, value in data.items():
        if key in _TOP_LEVEL:
            continue
        if key not in SCHEMA:
            raise _unknown(f"section in {source}:", key, [*SCHEMA, *_TOP_LEVEL])
        if not isinstance(value, dict):
            raise InputError(f"{source}: [{key}] must be a table of keys, got {value!r}")
        for sub in value:
            if sub not in SCHEMA[key]:
                raise _unknown(f"key in {source} [{key}]:", sub, list(SCHEMA[key]))
    values: dict[str, dict[str, Any]] = {}
    for section, keys in SCHEMA.items():
        table = data.get(section, {})
        values[section] = {}
        for key, kind in keys.items():
            if key not in table:
                continue
            raw = table[key]
            name = f"{section}.{key}"
            if kind == "choice":
                values[section][key] = check_choice(name, raw, parameter(name).choices)
            else:
                values[section][key] = parse_quantity(raw, kind, name)
    ctl = values["control"]
    law = ctl.get("law", "pd" if "kd" in ctl else "p" if "kp" in ctl else "none")
    needed = {"none": (), "p": ("kp",), "pd": ("kp", "kd")}[law]
    missing = [k for k in needed if k not in ctl]
    if missing:
        raise InputError(f"{source}: [control] law = {law!r} needs "
                         f"{' and '.join(missing)} (its gains are not assumed to be 0)")
    name = data.get("name", Path(source).stem if source != "case" else "case")
    if not isinstance(name, str):
        raise InputError(f"{source}: name must be a string, got {name!r}")
    env = values["environment"]
    return Case(
        rotor=Rotor(**values["rotor"]),
        bearing=Bearing(**values["bearing"]),
        control=Controller(law=law, kp=ctl.get("kp", 0.0), kd=ctl.get("kd", 0.0)),
        name=name,
        **({"gravity": env["gravity"]} if "gravity" in env else {}),
    )


def load_case(path: str | Path) -> Case:
    """Read a TOML case file.

    Raises
    ------
    InputError
        Missing or unreadable file, TOML syntax error, unknown key, wrong unit or value.
    """
    p = Path(path)
    if not p.is_file():
        raise InputError(f"case file {str(p)!r} does not exist"
                         + (" (it is a directory)" if p.is_dir() else ""))
    try:
        data = tomllib.loads(p.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"case file {str(p)!r} is not valid TOML: {exc}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"cannot read case file {str(p)!r}: {exc}") from None
    return case_from_dict(data, source=str(p))


def _num(x: float) -> str:
    """Shortest text that reads back as the same float, without conversion noise."""
    tidy = float(f"{x:.15g}")
    return repr(tidy if abs(tidy - x) <= 2 * math.ulp(x) else x).removesuffix(".0")


def _value(spec: Parameter, value: float) -> str:
    scale, unit = spec.display or (1.0, spec.unit)
    return _num(value * scale) if not unit else f'"{_num(value * scale)} {unit}"'


def case_to_toml(case: Case) -> str:
    """A commented TOML case file describing ``case`` (what ``oilwhirl init`` writes).

    Generated from the model's parameter descriptions, so every parameter appears with
    its unit and meaning.
    """
    rotor = ("a Jeffcott rotor (a disc on a flexible shaft)" if case.rotor.model == "jeffcott"
             else "a rigid symmetric rotor")
    lines = [f"# oilwhirl case file: {rotor} in two identical journal bearings.",
             '# Values are plain SI numbers or strings with units ("40.5 um", "0.004 Pa*s", '
             '"1 s").',
             "# A key left out takes the value of the seed paper's rotor, except the gains of",
             '# a control law: law = "p" needs kp, law = "pd" needs kp and kd.',
             f"name = {json.dumps(case.name)}"]
    section = ""
    law = case.control.law
    for spec in PARAMETERS:
        sec, key = spec.path.split(".")
        if sec != section:
            lines += ["", f"[{sec}]"]
            section = sec
        if spec.kind == "choice":
            lines.append(f'{key} = "{case.get_path(spec.path)}"   # {spec.doc}')
            continue
        value = case.get_path(spec.path)
        used = sec != "control" or (key == "kp" and law in ("p", "pd")) or (
            key == "kd" and law == "pd")
        if not used:  # the paper's gains, ready to switch on
            paper = {"kp": 5.0, "kd": 1.0}[key]
            lines.append(f"# {key} = {_value(spec, paper)}   # {spec.doc} (the paper's value)")
            continue
        lines.append(f"{key} = {_value(spec, value)}   # {spec.doc}")
    return "\n".join(lines) + "\n"
