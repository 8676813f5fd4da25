"""One description of the case parameters (issue 8, item 5): everything derives from it."""

from __future__ import annotations

import json
import tomllib
from dataclasses import fields

import numpy as np
import pytest

from oilwhirl import (
    Bearing,
    Case,
    Controller,
    InputError,
    Rotor,
    find_equilibrium,
    paper_case,
    simulate,
    stability_vs_speed,
)
from oilwhirl.model.beam import Disc, ShaftSection
from oilwhirl.model.case import PARAMETERS, PART_PARAMETERS, parameter
from oilwhirl.model.casefile import SCHEMA, case_from_dict, case_to_toml


def test_every_numeric_field_is_described_once() -> None:
    described = {p.path for p in PARAMETERS}
    expected = ({f"rotor.{f.name}" for f in fields(Rotor)}
                | {f"bearing.{f.name}" for f in fields(Bearing)
                   if f.name not in ("node", "position", "control")}
                | {f"control.{f.name}" for f in fields(Controller)}
                | {"environment.gravity"})
    assert described == expected
    assert len(described) == len(PARAMETERS)
    # a beam rotor's parts: every field but the node they sit at (a bearing's node,
    # position and own law place and drive it: no parameters either)
    parts = {p.path for p in PART_PARAMETERS}
    assert parts == ({f"shaft.{f.name}" for f in fields(ShaftSection)}
                     | {f"disc.{f.name}" for f in fields(Disc) if f.name != "node"})
    assert parameter("shaft[3].young_modulus").unit == "Pa"
    assert parameter("bearing.radial_clearance").unit == "m"
    assert parameter("control.kd").unit == "s"
    assert parameter("bearing.viscosity").unit == "Pa*s"


def test_schema_template_and_metadata_derive_from_it() -> None:
    assert {f"{s}.{k}" for s, keys in SCHEMA.items() for k in keys} == {p.path for p in PARAMETERS}
    case = paper_case().replace_path("control.law", "pd").replace_path("control.kp", 3)
    case = case.replace_path("control.kd", "20 ms")
    text = case_to_toml(case)
    for p in PARAMETERS:
        assert f"{p.path.split('.')[1]} = " in text  # every parameter in the template
    assert case_from_dict(tomllib.loads(text)) == case.__class__(**{
        **{f.name: getattr(case, f.name) for f in fields(case)}, "name": case.name})
    d = case.as_dict()
    assert d["bearing"]["radial_clearance"] == 40.5e-6
    assert d["control"] == {"law": "pd", "kp": 3.0, "kd": 0.02}
    json.dumps(d, allow_nan=False)


def test_replace_path_with_units_and_validation() -> None:
    case = paper_case()
    new = case.replace_path("bearing.radial_clearance", "30 um")
    assert new.bearing.radial_clearance == 30e-6
    assert case.bearing.radial_clearance == 40.5e-6  # the original is untouched
    assert case.replace_path("environment.gravity", 0).gravity == 0.0
    assert case.replace_path("rotor.mass", "1.2 kg").get_path("rotor.mass") == 1.2
    with pytest.raises(InputError, match=r"did you mean 'bearing\.radial_clearance'"):
        case.replace_path("bearing.clearance", 1e-5)
    with pytest.raises(InputError, match="is a mass, expected a length"):
        case.replace_path("bearing.length", "3 kg")
    with pytest.raises(InputError, match="must be a positive"):
        case.replace_path("bearing.viscosity", -1.0)
    with pytest.raises(InputError, match=r"control\.kp and control\.kd need law"):
        case.replace_path("control.kp", 5)  # the paper's case is uncontrolled


def test_results_compare_with_arrays() -> None:
    """== on results that hold arrays raised ValueError before; timings do not count."""
    assert find_equilibrium(paper_case(), 314.0) == find_equilibrium(paper_case(), 314.0)
    assert find_equilibrium(paper_case(), 314.0) != find_equilibrium(paper_case(), 315.0)
    grid = np.linspace(100, 3000, 20)
    assert stability_vs_speed(paper_case(), grid) == stability_vs_speed(paper_case(), grid)
    a = simulate(paper_case(), 733.0, t_end=0.05)
    assert a == simulate(paper_case(), 733.0, t_end=0.05)
    assert a != simulate(paper_case(), 733.0, t_end=0.05, rtol=1e-9)
    with pytest.raises(TypeError):
        hash(a)
    assert Case() == paper_case()
