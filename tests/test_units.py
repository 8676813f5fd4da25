"""Quantities typed with units: the fast table agrees with pint, the reference it replaces
on the command line's start."""

from __future__ import annotations

import math

import pytest

from oilwhirl.errors import InputError
from oilwhirl.model import units
from oilwhirl.model.units import COMMON_UNITS, KINDS, parse_quantity


@pytest.mark.parametrize("unit", sorted(COMMON_UNITS))
def test_common_units_agree_with_pint(unit: str) -> None:
    """Each unit read without pint gives what pint gives (to two ulps, the tidying that
    parse_quantity applies to both), and pint agrees on its kind."""
    kind, _factor = COMMON_UNITS[unit]
    ureg = units._registry()
    for number in ("1", "40.5", "3000", "2.5e-3"):
        text = f"{number} {unit}"
        fast = parse_quantity(text, kind, "x")
        reference = float(ureg.Quantity(text).to(KINDS[kind][0]).magnitude)
        assert math.isclose(fast, reference, rel_tol=4 * 2.0 ** -52), text


def test_fast_path_does_not_load_pint() -> None:
    """The table is read without building pint's registry (about a second)."""
    units._registry.cache_clear()
    assert parse_quantity("40.5 um", "length", "c") == 4.05e-5
    assert parse_quantity("3000 rpm", "angular_speed", "w") == pytest.approx(100 * math.pi,
                                                                             rel=1e-15)
    assert units._registry.cache_info().currsize == 0


@pytest.mark.parametrize(("text", "kind", "message"), [
    ("3 mm", "angular_speed", "is a length"),
    ("10 kg", "time", "is a mass"),
    ("fast", "angular_speed", "cannot read"),
    ("50 Hz", "angular_speed", "ambiguous"),  # left to pint, which knows Hz
    ("3 wibbles", "length", "cannot read"),
])
def test_wrong_units_are_refused(text: str, kind: str, message: str) -> None:
    with pytest.raises(InputError, match=message):
        parse_quantity(text, kind, "x")


def test_other_units_still_go_to_pint() -> None:
    assert parse_quantity("0.5 inch", "length", "x") == pytest.approx(0.0127, rel=1e-15)
    assert parse_quantity("3000 1/min", "angular_speed", "x") == pytest.approx(50.0, rel=1e-15)
