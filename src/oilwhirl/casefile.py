"""TOML case files: read a :class:`~oilwhirl.model.Case`, write a commented template.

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

from .errors import InputError
from .model import CONTROL_LAWS, Bearing, Case, Controller, Rotor
from .units import parse_quantity

__all__ = ["SCHEMA", "case_from_dict", "case_to_toml", "load_case"]

# section -> key -> quantity kind (see oilwhirl.units.KINDS); "law" is a string
SCHEMA: dict[str, dict[str, str]] = {
    "rotor": {"mass": "mass", "unbalance_eccentricity": "length"},
    "bearing": {"journal_diameter": "length", "length": "length",
                "radial_clearance": "length", "viscosity": "viscosity"},
    "environment": {"gravity": "acceleration"},
    "control": {"law": "law", "kp": "dimensionless", "kd": "time"},
}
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
            if kind == "law":
                if not isinstance(raw, str) or raw.lower() not in CONTROL_LAWS:
                    raise InputError(f"{name}: expected one of "
                                     f"{', '.join(map(repr, CONTROL_LAWS))}, got {raw!r}")
                values[section][key] = raw.lower()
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


def case_to_toml(case: Case) -> str:
    """A commented TOML case file describing ``case`` (what ``oilwhirl init`` writes)."""
    r, b, c = case.rotor, case.bearing, case.control
    if c.law == "none":
        control = ('law = "none"   # "none" (fixed shells), "p" or "pd": '
                   "q_B = -kp q_J - kd dq_J/dt\n"
                   "# kp = 5        # proportional gain, dimensionless (the paper's value)\n"
                   '# kd = "1 s"    # derivative gain, used by law = "pd" only\n')
    else:
        control = (f'law = "{c.law}"   # "none" (fixed shells), "p" or "pd": '
                   "q_B = -kp q_J - kd dq_J/dt\n"
                   f"kp = {_num(c.kp)}   # proportional gain, dimensionless\n"
                   + (f'kd = "{_num(c.kd)} s"   # derivative gain\n'
                      if c.law == "pd" else ""))
    return f'''# oilwhirl case file: a rigid symmetric rotor in two identical short bearings.
# Values are plain SI numbers or strings with units ("40.5 um", "0.004 Pa*s", "1 s").
# A key left out takes the value of the seed paper's rotor.
name = {json.dumps(case.name)}

[rotor]
mass = "{_num(r.mass)} kg"   # total mass; each bearing carries half
unbalance_eccentricity = "{_num(r.unbalance_eccentricity * 1e6)} um"   # e_T, 0 = balanced

[bearing]
journal_diameter = "{_num(b.journal_diameter * 1e3)} mm"   # 2 r_J
length = "{_num(b.length * 1e3)} mm"   # axial length L; short-bearing theory wants L/D small
radial_clearance = "{_num(b.radial_clearance * 1e6)} um"   # c = R - r_J
viscosity = "{_num(b.viscosity)} Pa*s"   # dynamic viscosity of the oil

[environment]
gravity = "{_num(case.gravity)} m/s^2"   # acts in -z

[control]
{control}'''
