"""The rotor–bearing case: frozen, validated parameter objects in SI units.

Nothing here solves anything. Defaults are the seed paper's rotor (Section 2): a rigid,
symmetric 0.780 kg rotor in two identical short journal bearings.

References
----------
.. [1] Seed paper, Section 2 (parameters) and eqs. (3), (10)–(13).
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field, fields, replace
from typing import ClassVar, Literal

import numpy as np

from .errors import InputError

__all__ = [
    "CONTROL_LAWS",
    "STANDARD_GRAVITY",
    "Bearing",
    "Case",
    "Controller",
    "Rotor",
    "paper_case",
]

STANDARD_GRAVITY = 9.81
"""Gravity of the paper's rotor, m/s^2 (the paper does not state it; 9.81 is assumed)."""

CONTROL_LAWS = ("none", "p", "pd")
ControlLaw = Literal["none", "p", "pd"]


def _check(owner: str, name: str, value: object, unit: str, *, allow_zero: bool = False
           ) -> float:
    """``value`` as a float if it is a finite (positive or non-negative) real number.

    numpy scalars are numbers too (``numbers.Real``); booleans are not."""
    number = (float(value) if isinstance(value, numbers.Real)
              and not isinstance(value, bool | np.bool_) else math.nan)
    ok = math.isfinite(number) and (number >= 0 if allow_zero else number > 0)
    if not ok:
        need = "a non-negative" if allow_zero else "a positive"
        raise InputError(f"{owner}.{name} must be {need} finite number in {unit}, got {value!r}")
    return number


def _check_all(obj: object, owner: str, units: dict[str, str], zero_ok: tuple[str, ...]) -> None:
    for f in fields(obj):  # type: ignore[arg-type]
        if f.name in units:
            value = _check(owner, f.name, getattr(obj, f.name), units[f.name],
                           allow_zero=f.name in zero_ok)
            object.__setattr__(obj, f.name, value)  # frozen: store the plain float


@dataclass(frozen=True, kw_only=True)
class Rotor:
    """Rigid symmetric rotor.

    Parameters
    ----------
    mass : float
        Total rotor mass m, kg. Each bearing carries half of it.
    unbalance_eccentricity : float
        Distance e_T of the centre of gravity from the axis of rotation, m (0 = balanced).
    """

    mass: float = 0.780
    unbalance_eccentricity: float = 16.5e-6

    _UNITS: ClassVar[dict[str, str]] = {"mass": "kg", "unbalance_eccentricity": "m"}

    def __post_init__(self) -> None:
        _check_all(self, "rotor", self._UNITS, ("unbalance_eccentricity",))


@dataclass(frozen=True, kw_only=True)
class Bearing:
    """Short plain journal bearing with a pi-film (half-Sommerfeld) cavitation model.

    Parameters
    ----------
    journal_diameter : float
        Diameter 2 r_J of the shaft journal, m.
    length : float
        Axial length L of the bearing, m.
    radial_clearance : float
        c = R - r_J, m (eq. 3).
    viscosity : float
        Dynamic viscosity eta of the oil, Pa s.
    """

    journal_diameter: float = 29.94e-3
    length: float = 15e-3
    radial_clearance: float = 40.5e-6
    viscosity: float = 0.004

    _UNITS: ClassVar[dict[str, str]] = {"journal_diameter": "m", "length": "m",
                                        "radial_clearance": "m", "viscosity": "Pa*s"}

    def __post_init__(self) -> None:
        _check_all(self, "bearing", self._UNITS, ())
        if self.radial_clearance >= self.journal_diameter / 2:
            raise InputError(
                "bearing.radial_clearance must be much smaller than the journal radius "
                f"({self.journal_diameter / 2!r} m), got {self.radial_clearance!r} m"
            )

    @property
    def journal_radius(self) -> float:
        """r_J, m."""
        return self.journal_diameter / 2

    @property
    def bore_radius(self) -> float:
        """Radius R = r_J + c of the hole in the shell, m; the R of eqs. (8)–(9)."""
        return self.journal_radius + self.radial_clearance

    @property
    def film_coefficient(self) -> float:
        """eta R L (L/c)^2, N s: the factor in front of eqs. (8)–(9)."""
        c = self.radial_clearance
        return self.viscosity * self.bore_radius * self.length * (self.length / c) ** 2

    @property
    def slenderness(self) -> float:
        """Length-to-diameter ratio L/D (the short-bearing theory wants it small)."""
        return self.length / self.journal_diameter


@dataclass(frozen=True, kw_only=True)
class Controller:
    """Law that moves the bearing shells (eqs. 11–13).

    ``q_B = -kp q_J - kd dq_J/dt``; "none" keeps the shells fixed, "p" uses kp only.

    Parameters
    ----------
    law : {"none", "p", "pd"}
    kp : float
        Proportional gain, dimensionless (>= 0).
    kd : float
        Derivative gain, s (>= 0).
    """

    law: ControlLaw = "none"
    kp: float = 0.0
    kd: float = 0.0

    def __post_init__(self) -> None:
        if self.law not in CONTROL_LAWS:
            raise InputError(
                f"control.law must be one of {', '.join(map(repr, CONTROL_LAWS))}, "
                f"got {self.law!r}"
            )
        object.__setattr__(self, "kp", _check("control", "kp", self.kp, "1 (dimensionless)",
                                              allow_zero=True))
        object.__setattr__(self, "kd", _check("control", "kd", self.kd, "s", allow_zero=True))
        if self.law == "none" and (self.kp or self.kd):
            raise InputError("control.kp and control.kd need law = 'p' or 'pd', "
                             "but law is 'none'")
        if self.law == "p" and self.kd:
            raise InputError("control.kd needs law = 'pd', but law is 'p'")

    @classmethod
    def none(cls) -> Controller:
        """Fixed shells (eq. 13)."""
        return cls()

    @classmethod
    def p(cls, kp: float) -> Controller:
        """Proportional law, ``q_B = -kp q_J``."""
        return cls(law="p", kp=kp)

    @classmethod
    def proportional(cls, kp: float) -> Controller:
        """``p(kp)``, or fixed shells when kp = 0 (a family of P gains that starts at 0)."""
        return cls.p(kp) if kp else cls.none()

    @classmethod
    def pd(cls, kp: float, kd: float) -> Controller:
        """Proportional-derivative law (eqs. 11–12)."""
        return cls(law="pd", kp=kp, kd=kd)

    @property
    def label(self) -> str:
        """Short human-readable description, e.g. ``PD kp=5 kd=1 s``."""
        if self.law == "none":
            return "uncontrolled"
        if self.law == "p":
            return f"P kp={self.kp:g}"
        return f"PD kp={self.kp:g} kd={self.kd:g} s"


@dataclass(frozen=True, kw_only=True)
class Case:
    """A rotor in two identical bearings, under gravity, with a shell controller.

    Use :func:`dataclasses.replace` (or :meth:`with_control`) to make variants.
    """

    rotor: Rotor = field(default_factory=Rotor)
    bearing: Bearing = field(default_factory=Bearing)
    gravity: float = STANDARD_GRAVITY
    control: Controller = field(default_factory=Controller)
    name: str = "paper rotor"

    def __post_init__(self) -> None:
        object.__setattr__(self, "gravity", _check("environment", "gravity", self.gravity,
                                                   "m/s^2", allow_zero=True))
        for attr, cls in (("rotor", Rotor), ("bearing", Bearing), ("control", Controller)):
            if not isinstance(getattr(self, attr), cls):
                raise InputError(f"case.{attr} must be a {cls.__name__}")

    @property
    def static_load_per_bearing(self) -> tuple[float, float]:
        """External static force on the journal at one bearing, (y, z) in N: (0, -m g / 2)."""
        return (0.0, -0.5 * self.rotor.mass * self.gravity)

    def with_control(self, control: Controller) -> Case:
        """The same rotor under another shell law."""
        return replace(self, control=control)


def paper_case() -> Case:
    """The seed paper's rotor (Section 2), uncontrolled."""
    return Case()
