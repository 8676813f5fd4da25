"""Case files (TOML) and quantities with units."""

from __future__ import annotations

import math

import pytest

from oilwhirl import Bearing, Controller, InputError, Rotor, paper_case
from oilwhirl.model.casefile import case_from_dict, case_to_toml, load_case
from oilwhirl.model.units import parse_quantity


@pytest.mark.parametrize(("text", "kind", "value"), [
    ("40.5 um", "length", 40.5e-6),
    ("40.5 µm", "length", 40.5e-6),
    ("0.004 Pa*s", "viscosity", 0.004),
    ("4 cP", "viscosity", 0.004),
    ("1 s", "time", 1.0),
    ("10 ms", "time", 0.01),
    ("3000rpm", "angular_speed", 100 * math.pi),
    ("3000 rev/min", "angular_speed", 100 * math.pi),
    ("314 rad/s", "angular_speed", 314.0),
    ("9.81 m/s^2", "acceleration", 9.81),
    ("5", "dimensionless", 5.0),
    (4.05e-5, "length", 4.05e-5),
    ("2.5e-5", "length", 2.5e-5),
])
def test_quantities(text, kind, value) -> None:  # type: ignore[no-untyped-def]
    assert parse_quantity(text, kind, "x") == pytest.approx(value, rel=1e-15)


@pytest.mark.parametrize(("text", "kind", "message"), [
    ("40.5 kg", "length", "is a mass, expected a length"),
    ("abc", "length", "cannot read 'abc'"),
    ("nan", "length", "not finite"),
    ("inf um", "length", "not finite"),
    ("50 Hz", "angular_speed", "ambiguous"),
    ("5 m", "dimensionless", "expected a plain number"),
    (True, "mass", "not a number"),
    ([1], "mass", "not a number"),
])
def test_bad_quantities(text, kind, message) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(InputError, match=message):
        parse_quantity(text, kind, "x")


def test_template_round_trips(tmp_path) -> None:  # type: ignore[no-untyped-def]
    for case in (paper_case(), paper_case().with_control(Controller.pd(5, 1)),
                 paper_case().with_control(Controller.p(2.5))):
        f = tmp_path / "c.toml"
        f.write_text(case_to_toml(case))
        assert load_case(f) == case


def test_units_and_defaults() -> None:
    case = case_from_dict({"bearing": {"radial_clearance": "0.05 mm", "viscosity": 0.01},
                           "control": {"law": "pd", "kp": 2, "kd": "20 ms"}})
    assert case.bearing == Bearing(radial_clearance=5e-5, viscosity=0.01)
    assert case.rotor == Rotor()
    assert case.control == Controller.pd(2.0, 0.02)


@pytest.mark.parametrize(("data", "message"), [
    ({"bearing": {"clearance": "40 um"}}, "did you mean 'radial_clearance'"),
    ({"bearings": {}}, "did you mean 'bearing'"),
    ({"rotor": {"mass": "-1 kg"}}, "rotor.mass must be a positive"),
    ({"rotor": {"mass": 0}}, "rotor.mass must be a positive"),
    ({"rotor": {"mass": "heavy"}}, "cannot read 'heavy'"),
    ({"bearing": {"radial_clearance": "40.5 kg"}}, "is a mass, expected a length"),
    ({"bearing": {"viscosity": "nan"}}, "not finite"),
    ({"control": {"law": "pid"}}, "expected one of"),
    ({"control": {"law": "none", "kp": 1}}, "need law = 'p' or 'pd'"),
    ({"control": {"law": "p", "kp": -1}}, "control.kp must be a non-negative"),
    ({"environment": {"gravity": "-9.81 m/s^2"}}, "gravity must be a non-negative"),
    ({"rotor": 3}, "must be a table"),
])
def test_bad_case_files(data, message) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(InputError, match=message):
        case_from_dict(data)


def test_missing_and_malformed_files(tmp_path) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(InputError, match="does not exist"):
        load_case(tmp_path / "nope.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("[rotor\nmass = 1\n")
    with pytest.raises(InputError, match="not valid TOML"):
        load_case(bad)
