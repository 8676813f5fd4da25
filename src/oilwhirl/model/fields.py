"""Case parameters as dataclass fields: one description per field, and its checks.

Every field made by :func:`param` or :func:`choice` carries its quantity kind, unit, meaning
and display in its metadata; the case-file schema, the ``init`` templates, the run
metadata and path lookups (:mod:`oilwhirl.model.case`) are derived from it.
"""

from __future__ import annotations

import math
from dataclasses import field, fields
from typing import Any

from oilwhirl.errors import InputError
from oilwhirl.model.options import is_real_number
from oilwhirl.model.units import KINDS

__all__ = ["check_all", "check_choice", "choice", "param"]


def _check(owner: str, name: str, value: object, unit: str, *, allow_zero: bool = False,
           signed: bool = False) -> float:
    """``value`` as a float if it is a finite (positive, non-negative, or with
    ``signed`` any) real number.

    numpy scalars are numbers too (``numbers.Real``); booleans are not."""
    number = float(value) if is_real_number(value) else math.nan
    ok = math.isfinite(number) and (signed or (number >= 0 if allow_zero else number > 0))
    if not ok:
        need = "a" if signed else "a non-negative" if allow_zero else "a positive"
        where = "" if unit == "1" else f" in {unit}"  # a plain number has no unit to name
        raise InputError(f"{owner}.{name} must be {need} finite number{where}, got {value!r}")
    return number


def param(default: float, *, kind: str, doc: str, display: tuple[float, str] | None = None,
          zero_ok: bool = False, signed: bool = False) -> Any:
    """A case parameter: a dataclass field whose metadata is the one description of it.

    ``kind`` is a quantity kind of :data:`oilwhirl.model.units.KINDS` (its SI unit is the
    field's unit); ``display`` the scale and unit a person reads it in (``(1e6, "um")``);
    ``zero_ok`` whether 0 is allowed, ``signed`` whether any sign is (a cross-coupled
    stiffness). The case-file schema, the ``init`` template, the run metadata and
    :meth:`Case.replace_path` are all derived from these fields.
    """
    return field(default=default, metadata={"kind": kind, "doc": doc, "display": display,
                                            "zero_ok": zero_ok or signed, "signed": signed})


def choice(default: str, *, choices: tuple[str, ...], doc: str) -> Any:
    """A case parameter that is one of a few names (a control law, a film model)."""
    return field(default=default, metadata={"kind": "choice", "choices": choices,
                                            "doc": doc, "display": None, "zero_ok": False})


_ELSEWHERE = {
    ("cavitation", "jfo"): "the mass-conserving film (JFO) is for one bearing's statics "
                           "(oilwhirl bearing --bearing-model finite --condition jfo)",
}
"""Names a case parameter refuses that oilwhirl knows elsewhere: where to find them."""


def check_choice(path: str, value: object, choices: tuple[str, ...]) -> str:
    """``value`` lower-cased if it names one of ``choices``, else InputError naming them."""
    if not isinstance(value, str) or value.lower() not in choices:
        where = (_ELSEWHERE.get((path.rsplit(".", 1)[-1], value.lower()))
                 if isinstance(value, str) else None)
        raise InputError(f"{path}: expected one of {', '.join(map(repr, choices))}, "
                         f"got {value!r}" + (f"; {where}" if where else ""))
    return value.lower()


def check_all(obj: object, owner: str) -> None:
    for f in fields(obj):  # type: ignore[arg-type]
        if f.metadata.get("kind") == "choice":
            object.__setattr__(obj, f.name, check_choice(f"{owner}.{f.name}",
                                                         getattr(obj, f.name),
                                                         f.metadata["choices"]))
        elif "kind" in f.metadata:
            value = _check(owner, f.name, getattr(obj, f.name), KINDS[f.metadata["kind"]][0],
                           allow_zero=f.metadata["zero_ok"],
                           signed=f.metadata.get("signed", False))
            object.__setattr__(obj, f.name, value)  # frozen: store the plain float
