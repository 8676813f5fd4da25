"""Quantities typed by people: strings with units ("40.5 um", "3000 rpm") or SI numbers.

pint is used only here, at the boundary; everything inside oilwhirl is SI floats.
"""

from __future__ import annotations

import math
import re
from functools import cache
from typing import Any

from oilwhirl.errors import InputError

__all__ = ["COMMON_UNITS", "KINDS", "parse_quantity"]

# kind -> (SI unit, pint dimensionality, human name, example)
KINDS: dict[str, tuple[str, str, str, str]] = {
    "length": ("m", "[length]", "a length", "'40.5 um'"),
    "mass": ("kg", "[mass]", "a mass", "'0.78 kg'"),
    "viscosity": ("Pa*s", "[mass] / [length] / [time]", "a dynamic viscosity", "'0.004 Pa*s'"),
    "acceleration": ("m/s^2", "[length] / [time] ** 2", "an acceleration", "'9.81 m/s^2'"),
    "time": ("s", "[time]", "a time", "'10 ms'"),
    "angular_speed": ("rad/s", "1 / [time]", "an angular speed", "'3000 rpm' or '314 rad/s'"),
    "angular_acceleration": ("rad/s^2", "1 / [time] ** 2", "an angular acceleration",
                             "'50 rad/s^2' or '100 rpm/s'"),
    "force": ("N", "[length] * [mass] / [time] ** 2", "a force", "'3.8 N' or '2 kN'"),
    "stiffness": ("N/m", "[mass] / [time] ** 2", "a stiffness", "'2e6 N/m' or '2 MN/m'"),
    "pressure": ("Pa", "[mass] / [length] / [time] ** 2", "a pressure", "'0.1 MPa' or '2 bar'"),
    "dimensionless": ("1", "dimensionless", "a plain number", "'5'"),
    "angle": ("rad", "dimensionless", "an angle", "'20 deg'"),
    "density": ("kg/m^3", "[mass] / [length] ** 3", "a density", "'7850 kg/m^3'"),
    "inertia": ("kg*m^2", "[mass] * [length] ** 2", "a moment of inertia", "'0.02 kg*m^2'"),
    "damping": ("N*s/m", "[mass] / [time]", "a damping coefficient", "'500 N*s/m'"),
}


_MICRO = ("u", "\u00b5", "\u03bc")  # "u", the micro sign and the Greek mu
_REV = 2 * math.pi
# The units people type most, read without pint: its registry takes about a second to
# build, which a command line that answers at once cannot spend. Every entry is checked
# against pint in tests/test_units.py; anything else goes to pint.
COMMON_UNITS: dict[str, tuple[str, float]] = {
    "m": ("length", 1.0), "cm": ("length", 1e-2), "mm": ("length", 1e-3),
    **{f"{mu}m": ("length", 1e-6) for mu in _MICRO}, "micron": ("length", 1e-6),
    "nm": ("length", 1e-9),
    "kg": ("mass", 1.0), "g": ("mass", 1e-3),
    "Pa*s": ("viscosity", 1.0), "Pa s": ("viscosity", 1.0),
    "mPa*s": ("viscosity", 1e-3), "mPa s": ("viscosity", 1e-3), "cP": ("viscosity", 1e-3),
    "m/s^2": ("acceleration", 1.0), "m/s**2": ("acceleration", 1.0),
    "s": ("time", 1.0), "ms": ("time", 1e-3), **{f"{mu}s": ("time", 1e-6) for mu in _MICRO},
    "min": ("time", 60.0),
    "rad/s": ("angular_speed", 1.0), "rpm": ("angular_speed", _REV / 60),
    "rev/min": ("angular_speed", _REV / 60), "rev/s": ("angular_speed", _REV),
    "rad/s^2": ("angular_acceleration", 1.0), "rad/s**2": ("angular_acceleration", 1.0),
    "rpm/s": ("angular_acceleration", _REV / 60),
    "N": ("force", 1.0), "kN": ("force", 1e3),
    "N/m": ("stiffness", 1.0), "kN/m": ("stiffness", 1e3), "MN/m": ("stiffness", 1e6),
    "N/um": ("stiffness", 1e6),
    "Pa": ("pressure", 1.0), "kPa": ("pressure", 1e3), "MPa": ("pressure", 1e6),
    "bar": ("pressure", 1e5), "GPa": ("pressure", 1e9),
    "kg/m^3": ("density", 1.0), "kg/m**3": ("density", 1.0), "g/cm^3": ("density", 1e3),
    "kg*m^2": ("inertia", 1.0), "kg*m**2": ("inertia", 1.0), "kg m^2": ("inertia", 1.0),
    "N*s/m": ("damping", 1.0), "N s/m": ("damping", 1.0), "kN*s/m": ("damping", 1e3),
    "deg": ("angle", math.pi / 180), "rad": ("angle", 1.0),
}
_NUMBER_AND_UNIT = re.compile(
    r"^([-+]?(?:(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|inf|infinity|nan))\s*(.*?)$",
    re.IGNORECASE)


@cache
def _registry() -> Any:
    import pint  # noqa: PLC0415 - pint takes 0.2 s to load; only the boundary needs it

    ureg: Any = pint.UnitRegistry()
    ureg.define("rev = revolution")
    return ureg


def _describe(dimensionality: object) -> str:
    for _unit, dim, name, _example in KINDS.values():
        if str(dimensionality) == dim:
            return name
    return f"a quantity of dimension {dimensionality}"


def parse_quantity(value: object, kind: str, name: str) -> float:
    """Convert ``value`` to a float in the SI unit of ``kind``.

    Parameters
    ----------
    value : int, float or str
        A plain number (taken as SI) or a string with a unit such as ``"40.5 um"``.
    kind : str
        One of :data:`KINDS`.
    name : str
        What the value is, for the error message (``"bearing.radial_clearance"``).

    Raises
    ------
    InputError
        Non-numeric text, an unknown unit, a unit of the wrong dimension, NaN or infinity.

    Examples
    --------
    >>> parse_quantity("3000 rpm", "angular_speed", "speed")
    314.1592653589793
    >>> parse_quantity(4.05e-5, "length", "bearing.radial_clearance")
    4.05e-05
    """
    si_unit, _dim, human, example = KINDS[kind]
    expected = f"expected {human} such as {example}"
    if kind != "dimensionless":
        expected += f" or a plain number in {si_unit}"
    if isinstance(value, bool) or not isinstance(value, int | float | str):
        raise InputError(f"{name}: {value!r} is not a number; {expected}")
    if isinstance(value, int | float):
        number = float(value)
    else:
        text = value.strip()
        try:
            number = float(text)
        except ValueError:
            common = _parse_common(text, kind, name, expected)
            number = (common if common is not None
                      else _parse_with_units(text, kind, name, expected))
    if not math.isfinite(number):
        raise InputError(f"{name}: {value!r} is not finite; {expected}")
    # Unit conversion leaves last-digit noise (40.5 um -> 4.0499999999999995e-05): take
    # the 15-digit decimal when it is within two ulps.
    tidy = float(f"{number:.15g}")
    return tidy if abs(tidy - number) <= 2 * math.ulp(number) else number


def _parse_common(text: str, kind: str, name: str, expected: str) -> float | None:
    """``text`` in SI if it is a number and one of :data:`COMMON_UNITS`; None when only
    pint can tell."""
    match = _NUMBER_AND_UNIT.match(text)
    if match is None and not any(ch.isdigit() for ch in text):
        raise InputError(f"{name}: cannot read {text!r} (no number in it); {expected}")
    if match is None or match.group(2) not in COMMON_UNITS:
        return None
    unit_kind, factor = COMMON_UNITS[match.group(2)]
    if unit_kind != kind:
        raise InputError(f"{name}: {text!r} is {KINDS[unit_kind][2]}, {expected}")
    return float(match.group(1)) * factor


def _parse_with_units(text: str, kind: str, name: str, expected: str) -> float:
    import pint  # noqa: PLC0415

    si_unit, dim, _human, _example = KINDS[kind]
    ureg = _registry()
    try:
        q = ureg.Quantity(text)
    except (pint.errors.UndefinedUnitError, pint.errors.DefinitionSyntaxError) as exc:
        raise InputError(f"{name}: cannot read {text!r} ({exc}); {expected}") from None
    except Exception:  # pint's parser raises assorted errors on garbage
        raise InputError(f"{name}: cannot read {text!r}; {expected}") from None
    if not isinstance(q, ureg.Quantity):
        return float(q)
    if kind == "angular_speed" and "hertz" in str(q.units):
        raise InputError(f"{name}: {text!r} is ambiguous for an angular speed; write "
                         f"'{q.magnitude:g} rev/s' or '{q.magnitude:g} rad/s'")
    if str(q.dimensionality) != dim:
        raise InputError(f"{name}: {text!r} is {_describe(q.dimensionality)}, {expected}")
    return float(q.to(si_unit).magnitude)
