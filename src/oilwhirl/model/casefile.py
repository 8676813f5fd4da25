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
from oilwhirl.model.beam import Disc, ShaftSection
from oilwhirl.model.case import (
    PARAMETERS,
    PART_PARAMETERS,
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
_LISTS = ("shaft", "disc")
"""A beam rotor's lists of tables ([[shaft]], [[disc]]; [[bearing]] is a list too)."""


_NOT_IN_CASES: dict[str, str] = {}
"""Keys a user may reasonably write that a case does not take, and why."""


def _unknown(what: str, key: str, valid: list[str]) -> InputError:
    if key in _NOT_IN_CASES:
        return InputError(f"unknown {what} {key!r}: {_NOT_IN_CASES[key]}")
    hint = difflib.get_close_matches(key, valid, n=1)
    suggestion = f" (did you mean {hint[0]!r}?)" if hint else ""
    return InputError(f"unknown {what} {key!r}{suggestion}; valid: {', '.join(valid)}")


def _parse_table(table: dict[str, Any], section: str, label: str, source: str,
                 specs: dict[str, Parameter], extra: tuple[str, ...] = (),
                 positions: tuple[str, ...] = ()) -> dict[str, Any]:
    """The values of one table, units parsed; ``label`` names it in errors
    (``"bearing[1]"``), ``extra`` its keys that are whole numbers (``node``),
    ``positions`` its signed lengths (``position``)."""
    if not isinstance(table, dict):
        raise InputError(f"{source}: [{label}] must be a table of keys, got {table!r}")
    valid = [*specs, *extra, *positions]
    out: dict[str, Any] = {}
    for key, raw in table.items():
        if key not in valid:
            raise _unknown(f"key in {source} [{label}]:", key, valid)
        name = f"{label}.{key}"
        if key in positions:
            out[key] = parse_quantity(raw, "length", name)
        elif key in extra:
            if isinstance(raw, bool) or not isinstance(raw, int):
                raise InputError(f"{source}: {name} must be a whole number, got {raw!r}")
            out[key] = raw
        elif specs[key].kind == "choice":
            out[key] = check_choice(name, raw, specs[key].choices)
        else:
            out[key] = parse_quantity(raw, specs[key].kind, name)
    return out


def _specs(section: str) -> dict[str, Parameter]:
    return {spec.path.split(".")[1]: spec for spec in (*PARAMETERS, *PART_PARAMETERS)
            if spec.path.split(".")[0] == section}


def _list(data: dict[str, Any], section: str, source: str) -> list[dict[str, Any]]:
    tables = data.get(section, [])
    if not isinstance(tables, list):
        raise InputError(f"{source}: {section} must be a list of tables, written "
                         f"[[{section}]] (one per {section}), not [{section}]")
    return tables


def _parts(data: dict[str, Any], source: str
           ) -> tuple[tuple[ShaftSection, ...], tuple[Disc, ...], tuple[Bearing, ...]]:
    """A beam rotor's [[shaft]], [[disc]] and [[bearing]] tables, checked key by key."""
    shafts = []
    for i, table in enumerate(_list(data, "shaft", source)):
        values = _parse_table(table, "shaft", f"shaft[{i}]", source, _specs("shaft"))
        if "elements" in values:
            n = values["elements"]
            values["elements"] = int(n) if float(n).is_integer() else n
        shafts.append(_built(ShaftSection, values, f"shaft[{i}]"))
    discs = [_built(Disc, _parse_table(table, "disc", f"disc[{i}]", source, _specs("disc"),
                                       ("node",)), f"disc[{i}]")
             for i, table in enumerate(_list(data, "disc", source))]
    bearings = []
    if isinstance(data.get("bearing"), list):
        specs = {**_specs("bearing"), **_specs("control")}
        for i, table in enumerate(data["bearing"]):
            label = f"bearing[{i}]"
            values = _parse_table(table, "bearing", label, source, specs, ("node",),
                                  ("position",))
            gains: dict[str, Any] = {key: values.pop(key) for key in ("law", "kp", "kd")
                                     if key in values}
            if gains:
                values["control"] = _controller(gains, f"{source}: [{label}]")
            bearings.append(_built(Bearing, values, label))
    return tuple(shafts), tuple(discs), tuple(bearings)


def _built(cls: type, values: dict[str, Any], label: str) -> Any:
    """``cls(**values)``, its errors naming the table (``shaft.length`` -> ``shaft[1].length``)."""
    section = label.split("[", maxsplit=1)[0]
    try:
        return cls(**values)
    except InputError as exc:
        raise InputError(str(exc).replace(f"{section}.", f"{label}.", 1)) from None


def _controller(ctl: dict[str, Any], where: str) -> Controller:
    """A shell law from a table's ``law``, ``kp`` and ``kd`` (the law inferred from the
    gains given; a law's gains are never assumed to be 0)."""
    law = ctl.get("law", "pd" if "kd" in ctl else "p" if "kp" in ctl else "none")
    needed = {"none": (), "p": ("kp",), "pd": ("kp", "kd")}[law]
    missing = [k for k in needed if k not in ctl]
    if missing:
        raise InputError(f"{where} law = {law!r} needs {' and '.join(missing)} (its gains "
                         "are not assumed to be 0)")
    return Controller(law=law, kp=ctl.get("kp", 0.0), kd=ctl.get("kd", 0.0))


def case_from_dict(data: dict[str, Any], *, source: str = "case") -> Case:
    """Build a :class:`Case` from a parsed TOML mapping, checking every key and unit."""
    for key, value in data.items():
        if key in _TOP_LEVEL or key in _LISTS or (key == "bearing" and isinstance(value, list)):
            continue
        if key not in SCHEMA:
            raise _unknown(f"section in {source}:", key, [*SCHEMA, *_LISTS, *_TOP_LEVEL])
        if not isinstance(value, dict):
            raise InputError(f"{source}: [{key}] must be a table of keys, got {value!r}")
        for sub in value:
            if sub not in SCHEMA[key]:
                raise _unknown(f"key in {source} [{key}]:", sub, list(SCHEMA[key]))
    values: dict[str, dict[str, Any]] = {}
    for section, keys in SCHEMA.items():
        table = data.get(section, {})
        values[section] = {}
        if not isinstance(table, dict):
            continue
        for key, kind in keys.items():
            if key not in table:
                continue
            raw = table[key]
            name = f"{section}.{key}"
            if kind == "choice":
                values[section][key] = check_choice(name, raw, parameter(name).choices)
            else:
                values[section][key] = parse_quantity(raw, kind, name)
    control = _controller(values["control"], f"{source}: [control]")
    name = data.get("name", Path(source).stem if source != "case" else "case")
    if not isinstance(name, str):
        raise InputError(f"{source}: name must be a string, got {name!r}")
    env = values["environment"]
    shafts, discs, bearings = _parts(data, source)
    return Case(
        rotor=Rotor(**values["rotor"]),
        bearing=bearings[0] if bearings else Bearing(**values["bearing"]),
        control=control,
        name=name, shafts=shafts, discs=discs, bearings=bearings,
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


def _value(spec: Parameter, value: Any) -> str:
    if spec.kind == "choice":
        return f'"{value}"'
    scale, unit = spec.display or (1.0, spec.unit)
    return _num(value * scale) if not unit else f'"{_num(value * scale)} {unit}"'


_BEAM_ROTOR_KEYS = ("model", "retained_modes")
_LINEAR_KEYS = ("kyy", "kyz", "kzy", "kzz", "cyy", "cyz", "czy", "czz")
"""A linear bearing's keys: written commented out for a film."""
_GROOVE_KEYS = ("grooves", "groove_angle", "groove_width", "feed_pressure")
"""A grooved finite film's keys: written commented out for a plain bearing."""


def _left_out(part: Any, key: str) -> bool:
    """Whether a bearing's ``key`` is written commented out: a linear support's
    coefficients for a film, the grooves' keys for a plain bearing, how the Reynolds
    condition's film is evaluated for any other film."""
    return ((key in _LINEAR_KEYS and getattr(part, "model", "") != "linear")
            or (key in _GROOVE_KEYS and not getattr(part, "grooves", 0))
            or (key == "forces" and getattr(part, "cavitation", "") != "reynolds"))
"""The [rotor] keys a beam rotor uses (its masses are in its [[shaft]] and [[disc]] tables)."""


def _part_lines(section: str, part: object, specs: dict[str, Parameter]) -> list[str]:
    lines = ["", f"[[{section}]]"]
    node = getattr(part, "node", None)
    if node is not None:
        lines.append(f"node = {node}   # the shaft's node it sits at, 0 = the left end")
    law = getattr(part, "control", None)
    if law is not None:
        lines.append(f'law = "{law.law}"   # this bearing\'s own shell law (else [control])')
        if law.law != "none":
            lines.append(f"kp = {_num(law.kp)}   # its proportional gain")
        if law.law == "pd":
            lines.append(f'kd = "{_num(law.kd)} s"   # its derivative gain')
    position = getattr(part, "position", None)
    if position is not None:
        lines.append(f'position = "{_num(position * 1e3)} mm"   # axial position from the '
                     "rotor's centre of mass (signed)")
    for key, spec in specs.items():
        value = getattr(part, key)
        if _left_out(part, key):
            lines.append(f"# {key} = {_value(spec, value)}   # {spec.doc}")
        elif key == "elements":
            lines.append(f"elements = {value}   # {spec.doc}")
        elif spec.kind == "choice":
            lines.append(f'{key} = "{value}"   # {spec.doc}')
        else:
            lines.append(f"{key} = {_value(spec, value)}   # {spec.doc}")
    return lines


def case_to_toml(case: Case) -> str:
    """A commented TOML case file describing ``case`` (what ``oilwhirl init`` writes).

    Generated from the model's parameter descriptions, so every parameter appears with
    its unit and meaning.
    """
    beam = case.rotor.model == "beam"
    listed = bool(case.bearings)
    rotor = {"jeffcott": "a Jeffcott rotor (a disc on a flexible shaft) in two identical "
                         "journal bearings",
             "beam": "a beam rotor (shaft sections, discs and bearings at nodes)"}.get(
        case.rotor.model, "a rigid rotor that tilts, on two bearings at axial positions"
        if listed else "a rigid symmetric rotor in two identical journal bearings")
    lines = [f"# oilwhirl case file: {rotor}.",
             '# Values are plain SI numbers or strings with units ("40.5 um", "0.004 Pa*s", '
             '"1 s").',
             "# A key left out takes the value of the seed paper's rotor, except the gains of",
             '# a control law: law = "p" needs kp, law = "pd" needs kp and kd.',
             f"name = {json.dumps(case.name)}"]
    if beam:
        lines += ["# Nodes are numbered from 0 at the left end; a [[shaft]] section of "
                  "`elements` elements", "# adds that many nodes."]
    section = ""
    law = case.control.law
    for spec in PARAMETERS:
        sec, key = spec.path.split(".")
        if beam and sec == "rotor" and key not in _BEAM_ROTOR_KEYS:
            continue
        if listed and sec == "bearing":
            if section != "bearing":
                for name, parts in (("shaft", case.shafts), ("disc", case.discs),
                                    ("bearing", case.bearings)):
                    for part in parts:
                        lines += _part_lines(name, part, _specs(name))
                section = "bearing"
            continue
        if sec != section:
            lines += ["", f"[{sec}]"]
            section = sec
        value = case.get_path(spec.path)
        if sec == "bearing" and _left_out(case.bearing, key):
            lines.append(f"# {key} = {_value(spec, value)}   # {spec.doc}")
            continue
        if spec.kind == "choice":
            lines.append(f'{key} = "{value}"   # {spec.doc}')
            continue
        used = sec != "control" or (key == "kp" and law in ("p", "pd")) or (
            key == "kd" and law == "pd")
        if not used:  # the paper's gains, ready to switch on
            paper = {"kp": 5.0, "kd": 1.0}[key]
            lines.append(f"# {key} = {_value(spec, paper)}   # {spec.doc} (the paper's value)")
            continue
        lines.append(f"{key} = {_value(spec, value)}   # {spec.doc}")
    return "\n".join(lines) + "\n"
