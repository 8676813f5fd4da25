"""The rotor–bearing case: frozen, validated parameter objects in SI units.

Nothing here solves anything. Defaults are the seed paper's rotor (Section 2): a rigid,
symmetric 0.780 kg rotor in two identical short journal bearings.

References
----------
.. [1] Seed paper, Section 2 (parameters) and eqs. (3), (10)–(13).
"""

from __future__ import annotations

import difflib
import math
import re
import warnings
from dataclasses import dataclass, field, fields, replace
from typing import Any, Literal

from oilwhirl.errors import FilmModelRangeWarning, InputError
from oilwhirl.films import FILM_MODEL_DOCS, FILM_MODEL_RANGES, FILM_MODELS, model_index
from oilwhirl.films.finite import CONDITIONS as CAVITATION_CONDITIONS
from oilwhirl.films.finite import FORCE_EVALUATIONS, Groove, even_grooves
from oilwhirl.model.beam import Disc, ShaftSection, check_node
from oilwhirl.model.fields import check_all, check_choice, choice, param
from oilwhirl.model.options import is_real_number
from oilwhirl.model.units import KINDS, parse_quantity

__all__ = [
    "CONTROL_LAWS",
    "FILM_MODELS",
    "MAX_CLEARANCE_RATIO",
    "MAX_SURFACE_SPEED",
    "MAX_UNBALANCE_CLEARANCES",
    "PARAMETERS",
    "PART_PARAMETERS",
    "ROTOR_MODELS",
    "STANDARD_GRAVITY",
    "Bearing",
    "Case",
    "Controller",
    "Parameter",
    "Rotor",
    "beam_case",
    "jeffcott_case",
    "paper_case",
    "parameter",
    "split_path",
]

STANDARD_GRAVITY = 9.81
"""Gravity of the paper's rotor, m/s^2 (the paper does not state it; 9.81 is assumed)."""

MAX_CLEARANCE_RATIO = 0.05
"""Largest radial clearance over journal radius accepted: real bearings have about 1e-3,
and the film models assume c << R."""
MAX_UNBALANCE_CLEARANCES = 100.0
"""Largest unbalance eccentricity accepted, in radial clearances: beyond it the rotor
could not turn in its bearing (a value typed in m that was meant in um)."""
MAX_SURFACE_SPEED = 500.0
"""Largest journal surface speed omega R accepted for a computed speed, m/s: plain journal
bearings run below about 150 m/s, so more is a speed typed in the wrong unit."""

BEARING_MODELS = (*FILM_MODELS, "linear")
LINEAR_COEFFICIENTS = ("kyy", "kyz", "kzy", "kzz", "cyy", "cyz", "czy", "czz")
"""A linear bearing's stiffness (N/m) and damping (N s/m) keys."""
"""A bearing's models: the films, and a linear support (beam and tilting rotors only)."""

CONTROL_LAWS = ("none", "p", "pd")
ControlLaw = Literal["none", "p", "pd"]


ROTOR_MODELS = ("rigid", "jeffcott", "beam")
"""Rotor models: the paper's rigid rotor, a disc on a flexible massless shaft, and a
shaft of Timoshenko beam elements with discs in several bearings."""


@dataclass(frozen=True, kw_only=True)
class Rotor:
    """The rotor: rigid and symmetric (the paper's), or a Jeffcott rotor.

    Parameters
    ----------
    model : {"rigid", "jeffcott", "beam"}
        ``"rigid"``: one rigid body, each bearing carries half of it. ``"jeffcott"``: a
        disc of ``mass`` at mid-span of a massless shaft of stiffness ``shaft_stiffness``
        between two journals of ``journal_mass`` each, one in each bearing. ``"beam"``:
        the case's ``shafts``, ``discs`` and ``bearings`` (:class:`Case`); ``mass``,
        ``unbalance_eccentricity``, ``shaft_stiffness`` and ``journal_mass`` are unused.
    mass : float
        The rigid rotor's total mass, or the Jeffcott rotor's disc, kg.
    unbalance_eccentricity : float
        Distance e_T of the centre of gravity (of the disc) from the axis of rotation, m
        (0 = balanced).
    shaft_stiffness : float
        Jeffcott rotor only: the force per deflection of the disc relative to the line
        through the journals, N/m (48 E I / l^3 for a mid-span disc on a simply supported
        shaft of length l).
    journal_mass : float
        Jeffcott rotor only: the mass of each journal, kg (> 0: the films act on it).
    retained_modes : int
        Beam rotor only: the shaft's fixed-interface modes kept beside the journals'
        displacements (Craig-Bampton, :mod:`oilwhirl.systems.beam_matrices`); 0 keeps every
        degree of freedom.
    polar_inertia, diametral_inertia : float
        A rigid rotor on two ``[[bearing]]`` tables at axial positions: its moments of
        inertia about its axis and about a diameter through its centre of mass, kg m^2
        (it tilts; :mod:`oilwhirl.systems.tilting`).
    """

    model: str = choice("rigid", choices=ROTOR_MODELS, doc=(
        '"rigid" = the paper\'s rigid symmetric rotor; "jeffcott" = a disc on a flexible '
        'massless shaft between two journals; "beam" = Timoshenko beam elements, '
        "[[shaft]], [[disc]] and [[bearing]] tables"))
    mass: float = param(0.780, kind="mass",
                        doc="rigid: the total mass, each bearing carries half; jeffcott: "
                            "the disc's", display=(1.0, "kg"))
    unbalance_eccentricity: float = param(
        16.5e-6, kind="length", doc="e_T (of the disc), 0 = balanced", display=(1e6, "um"),
        zero_ok=True)
    shaft_stiffness: float = param(
        1.0e6, kind="stiffness", doc="jeffcott only: the disc's stiffness relative to the "
        "journals' line, 48 E I / l^3 at mid-span", display=(1e-6, "MN/m"))
    journal_mass: float = param(0.05, kind="mass", doc="jeffcott only: each journal's mass",
                                display=(1.0, "kg"))
    retained_modes: float = param(
        8.0, kind="dimensionless", doc="beam only: the shaft's modes kept beside the "
        "journals (Craig-Bampton), 0 = every degree of freedom", display=(1.0, ""),
        zero_ok=True)
    polar_inertia: float = param(
        0.0, kind="inertia", doc="rigid on [[bearing]] positions only: I_p about the "
        "axis", display=(1.0, "kg*m^2"), zero_ok=True)
    diametral_inertia: float = param(
        0.0, kind="inertia", doc="rigid on [[bearing]] positions only: I_d about a "
        "diameter through the centre of mass", display=(1.0, "kg*m^2"), zero_ok=True)

    def __post_init__(self) -> None:
        check_all(self, "rotor")
        if not float(self.retained_modes).is_integer():
            raise InputError("rotor.retained_modes must be a whole number (0 = no "
                             f"reduction), got {self.retained_modes!r}")

    @property
    def total_mass(self) -> float:
        """The whole rotor's mass, kg: the disc and both journals of a Jeffcott rotor."""
        return self.mass + (2.0 * self.journal_mass if self.model == "jeffcott" else 0.0)


@dataclass(frozen=True, kw_only=True)
class Bearing:
    """Plain journal bearing with a pi-film (half-Sommerfeld) cavitation model.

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
    model : {"short", "long", "finite", "linear"}
        Film model (:mod:`oilwhirl.films`): the paper's short bearing (default), the
        infinitely long bearing or the finite-length film of the Reynolds equation; or
        ``"linear"``, a support of constant stiffness ``kyy`` ... ``kzz`` and damping
        ``cyy`` ... ``czz`` (a seal, a squeeze-film damper, a check against a linear
        code), for the bearings of a beam or a tilting rotor.
    cavitation : {"gumbel", "reynolds"}
        The film's cavitation condition: the pi-film (default; the short and long
        models' only one) or, for the finite film, Swift-Stieber.
    """

    journal_diameter: float = param(29.94e-3, kind="length", doc="2 r_J",
                                    display=(1e3, "mm"))
    length: float = param(15e-3, kind="length",
                          doc="axial length L; short-bearing theory wants L/D small",
                          display=(1e3, "mm"))
    radial_clearance: float = param(40.5e-6, kind="length", doc="c = R - r_J",
                                    display=(1e6, "um"))
    viscosity: float = param(0.004, kind="viscosity", doc="dynamic viscosity of the oil",
                             display=(1.0, "Pa*s"))
    model: str = choice("short", choices=BEARING_MODELS, doc="film model: " + "; ".join(
        f'"{name}" = {FILM_MODEL_DOCS[name]}' for name in FILM_MODELS) + '; "linear" = '
        "constant kyy ... czz ([[bearing]] tables only)")
    cavitation: str = choice("gumbel", choices=CAVITATION_CONDITIONS, doc=(
        'cavitation condition: "gumbel" = the pi-film (the paper\'s, and the only one '
        'of the short and long models); "reynolds" = Swift-Stieber, for the finite '
        "film"))
    grooves: float = param(0.0, kind="dimensionless", doc=(
        'axial grooves over the whole length, evenly spaced, at feed_pressure (model = '
        '"finite", cavitation = "reynolds"); 0 = a plain bearing fed at its line of '
        "maximum film thickness"), display=(1.0, ""), zero_ok=True)
    groove_angle: float = param(0.0, kind="angle", doc=(
        "the first groove's centre, from +y (horizontal) in the sense of rotation: 0 with "
        "2 grooves is the horizontal split"), display=(180 / math.pi, "deg"), signed=True)
    groove_width: float = param(math.radians(20.0), kind="angle", doc="each groove's width",
                                display=(180 / math.pi, "deg"))
    feed_pressure: float = param(0.0, kind="pressure", doc=(
        "gauge pressure of the oil fed to the grooves; above 0 needs forces = \"direct\" "
        "(a table cannot hold a fed film)"), display=(1e-3, "kPa"), zero_ok=True)
    forces: str = choice("table", choices=FORCE_EVALUATIONS, doc=(
        'how the Reynolds condition\'s film force is evaluated (model = "finite", '
        'cavitation = "reynolds"): "table" = interpolated in a table built once per '
        'geometry (0.2 us); "direct" = the film solved at every evaluation (about 2 ms: '
        "statics and linear analyses at once, transients and Floquet slowly), for any "
        "feed pressure, or to check the table"))
    kyy: float = param(0.0, kind="stiffness", doc='model = "linear" only: force in y per '
                       "displacement in y (the support's force on the journal is -K q - C v)",
                       display=(1e-6, "MN/m"), signed=True)
    kyz: float = param(0.0, kind="stiffness", doc='"linear": force in y per displacement '
                       "in z", display=(1e-6, "MN/m"), signed=True)
    kzy: float = param(0.0, kind="stiffness", doc='"linear": force in z per displacement '
                       "in y", display=(1e-6, "MN/m"), signed=True)
    kzz: float = param(0.0, kind="stiffness", doc='"linear": force in z per displacement '
                       "in z", display=(1e-6, "MN/m"), signed=True)
    cyy: float = param(0.0, kind="damping", doc='"linear": force in y per velocity in y',
                       display=(1.0, "N*s/m"), signed=True)
    cyz: float = param(0.0, kind="damping", doc='"linear": force in y per velocity in z',
                       display=(1.0, "N*s/m"), signed=True)
    czy: float = param(0.0, kind="damping", doc='"linear": force in z per velocity in y',
                       display=(1.0, "N*s/m"), signed=True)
    czz: float = param(0.0, kind="damping", doc='"linear": force in z per velocity in z',
                       display=(1.0, "N*s/m"), signed=True)
    node: int | None = None
    """Beam rotor only: the shaft's node the bearing sits at (0 = the left end)."""
    position: float | None = None
    """Tilting rigid rotor only: the bearing's axial position from the rotor's centre of
    mass, m (signed: one bearing on each side, or both on one for an overhung rotor)."""
    control: Controller | None = None
    """A bearing of a beam or tilting rotor under its own shell law (``law``, ``kp``,
    ``kd`` in its ``[[bearing]]`` table); None: the case's law."""

    def __post_init__(self) -> None:
        check_all(self, "bearing")
        if self.node is not None:
            object.__setattr__(self, "node", check_node("bearing", self.node))
        if self.control is not None and not isinstance(self.control, Controller):
            raise InputError(f"bearing.control must be a Controller, got {self.control!r}")
        if self.position is not None:
            x = float(self.position) if is_real_number(self.position) else math.nan
            if not math.isfinite(x):
                raise InputError("bearing.position must be a finite axial position in m "
                                 f"from the centre of mass, got {self.position!r}")
            object.__setattr__(self, "position", x)
        if self.cavitation != "gumbel" and self.model != "finite":
            raise InputError(f"bearing.cavitation = {self.cavitation!r} needs model = "
                             f"'finite': the {self.model} film is a pi-film (cavitation "
                             "'gumbel')")
        if self.grooves:
            self._check_grooves()
        self._check_forces()
        linear_given = any(getattr(self, key) for key in LINEAR_COEFFICIENTS)
        if self.model == "linear":
            if self.control is not None:
                raise InputError("a linear bearing has no shell to move: its [[bearing]] "
                                 "table takes no law, kp or kd")
            if not linear_given:
                raise InputError("bearing.model = 'linear' needs its stiffness or damping: "
                                 "kyy, kyz, kzy, kzz (N/m) and cyy, cyz, czy, czz (N*s/m)")
            return
        if linear_given:
            raise InputError(f"bearing.kyy ... czz need model = 'linear'; a {self.model} "
                             "film's stiffness and damping come from the film")
        lo, hi = FILM_MODEL_RANGES[self.model]
        if not lo <= self.slenderness <= hi:
            # Python shows a warning once per message: a sweep says it once, not per point
            # (and the command line one per model, where the L/D varies)
            meant = f"L/D >= {lo:g}" if hi == math.inf else f"L/D <= {hi:g}"
            warnings.warn(FilmModelRangeWarning(
                f"the {self.model} film model is meant for {meant}; this bearing has "
                f"L/D = {self.slenderness:.4g}, so its numbers are the model's, not the "
                "bearing's", model=self.model, slenderness=self.slenderness), stacklevel=2)
        ratio = self.radial_clearance / (self.journal_diameter / 2)
        if ratio > MAX_CLEARANCE_RATIO:
            raise InputError(
                "bearing.radial_clearance must be much smaller than the journal radius "
                f"({self.journal_diameter / 2:g} m; the film theory holds for c/R up to "
                f"about {MAX_CLEARANCE_RATIO:g}), got {self.radial_clearance:g} m, "
                f"c/R = {ratio:.3g} (bare numbers are SI: m; write '{self.radial_clearance:g} "
                "um' for micrometres)")

    def _check_grooves(self) -> None:
        from oilwhirl.films.finite import MAX_GROOVES, TABLE_GRID, FiniteFilm  # noqa: PLC0415

        if not (float(self.grooves).is_integer() and 0 < self.grooves <= MAX_GROOVES):
            raise InputError(f"bearing.grooves must be a whole number from 0 to "
                             f"{MAX_GROOVES}, got {self.grooves!r}")
        object.__setattr__(self, "grooves", int(self.grooves))
        if self.model != "finite" or self.cavitation != "reynolds":
            raise InputError("bearing.grooves need model = 'finite' and cavitation = "
                             f"'reynolds', got model = {self.model!r}, cavitation = "
                             f"{self.cavitation!r} (the pi-film is a plain bearing's)")
        try:
            FiniteFilm(condition="reynolds", grid=TABLE_GRID, grooves=int(self.grooves),
                       groove_width=self.groove_width)
        except InputError as exc:
            raise InputError(f"bearing.groove_width: {exc}") from None

    def _check_forces(self) -> None:
        if self.forces == "direct" and (self.model != "finite"
                                        or self.cavitation != "reynolds"):
            raise InputError("bearing.forces = 'direct' solves the Reynolds condition's "
                             "film: it needs model = 'finite' and cavitation = 'reynolds', "
                             f"got model = {self.model!r}, cavitation = {self.cavitation!r}")
        if self.feed_pressure > 0.0:
            if not self.grooves:
                raise InputError("bearing.feed_pressure needs grooves to feed (bearing."
                                 "grooves >= 1): a plain bearing is fed at ambient pressure "
                                 "at its line of maximum film thickness")
            if self.forces != "direct":
                raise InputError("bearing.feed_pressure above 0 needs bearing.forces = "
                                 "'direct': a fed film is not homogeneous in the squeeze "
                                 "velocity, so no table over it is exact (each force is "
                                 "then a solve, about 2 ms)")

    @property
    def groove_list(self) -> tuple[Groove, ...]:
        """The bearing's grooves at their angles from +y (empty for a plain bearing)."""
        return even_grooves(int(self.grooves), self.groove_angle, self.groove_width)

    @property
    def is_film(self) -> bool:
        """Whether an oil film carries the journal (every model but ``"linear"``)."""
        return self.model != "linear"

    def film_description(self) -> dict[str, object]:
        """What carries the journal, for results' JSON: ``model`` and, for a film, its
        ``cavitation`` condition and ``grooves`` (with their first centre's angle and
        width in degrees, when there are any); a directly solved film adds ``forces``
        and ``feed_pressure`` (Pa)."""
        if not self.is_film:
            return {"model": self.model}
        grooves = int(self.grooves)
        return {"model": self.model, "cavitation": self.cavitation, "grooves": grooves,
                **({"groove_angle_deg": math.degrees(self.groove_angle),
                    "groove_width_deg": math.degrees(self.groove_width)} if grooves else {}),
                **({"forces": "direct", "feed_pressure": self.feed_pressure}
                   if self.forces == "direct" else {})}

    @property
    def stiffness_matrix(self) -> Any:
        """A linear support's ``[[kyy, kyz], [kzy, kzz]]``, N/m (zeros for a film)."""
        import numpy as np  # noqa: PLC0415

        return np.array([[self.kyy, self.kyz], [self.kzy, self.kzz]])

    @property
    def damping_matrix(self) -> Any:
        """A linear support's ``[[cyy, cyz], [czy, czz]]``, N s/m (zeros for a film)."""
        import numpy as np  # noqa: PLC0415

        return np.array([[self.cyy, self.cyz], [self.czy, self.czz]])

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
        """The film model's force scale K, N s: eta R L (L/c)^2 in front of eqs. (8)–(9)
        for the short bearing, eta R^3 L / c^2 for the long and the finite ones."""
        import numpy as np  # noqa: PLC0415

        from oilwhirl.films.dispatch import film_prefactor  # noqa: PLC0415 - numba on use

        return float(film_prefactor(np.array([float(model_index(self.model))]),
                                    self.viscosity, self.bore_radius, self.length,
                                    self.radial_clearance))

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

    law: ControlLaw = choice(
        "none", choices=CONTROL_LAWS,
        doc='"none" (fixed shells), "p" or "pd": q_B = -kp q_J - kd dq_J/dt')
    kp: float = param(0.0, kind="dimensionless", doc="proportional gain, dimensionless",
                      display=(1.0, ""), zero_ok=True)
    kd: float = param(0.0, kind="time", doc='derivative gain, used by law = "pd" only',
                      display=(1.0, "s"), zero_ok=True)

    def __post_init__(self) -> None:
        check_all(self, "control")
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

    def as_dict(self) -> dict[str, Any]:
        """``{"law": ..., "kp": ..., "kd": ...}`` (JSON-ready, SI)."""
        return {"law": self.law, "kp": self.kp, "kd": self.kd}

    @property
    def label(self) -> str:
        """Short human-readable description, e.g. ``PD kp=5 kd=1 s``."""
        if self.law == "none":
            return "uncontrolled"
        if self.law == "p":
            return f"P kp={self.kp:g}"
        return f"PD kp={self.kp:g} kd={self.kd:g} s"


def _plain(value: Any) -> Any:
    """A part's field as JSON carries it: a bearing's own shell law as its
    :meth:`Controller.as_dict`, numbers and names as they are."""
    return value.as_dict() if isinstance(value, Controller) else value


@dataclass(frozen=True, kw_only=True)
class Case:
    """A rotor in its bearings, under gravity, with a shell controller.

    The rigid and the Jeffcott rotor run in two identical bearings (``bearing``); a beam
    rotor (``rotor.model = "beam"``) is ``shafts`` and ``discs`` in ``bearings``, each at
    its own node, and its ``bearing`` is the first of them (the scale its results are
    drawn in). Use :func:`dataclasses.replace` (or :meth:`with_control`) to make variants.
    """

    rotor: Rotor = field(default_factory=Rotor)
    bearing: Bearing = field(default_factory=Bearing)
    gravity: float = param(STANDARD_GRAVITY, kind="acceleration", doc="acts in -z",
                           display=(1.0, "m/s^2"), zero_ok=True)
    control: Controller = field(default_factory=Controller)
    name: str = "paper rotor"
    shafts: tuple[ShaftSection, ...] = ()
    """Beam rotor: the shaft's sections from left to right."""
    discs: tuple[Disc, ...] = ()
    """Beam rotor: its rigid discs."""
    bearings: tuple[Bearing, ...] = ()
    """Beam rotor: its bearings, each at its ``node``."""

    def __post_init__(self) -> None:
        check_all(self, "environment")
        for attr, cls in (("rotor", Rotor), ("bearing", Bearing), ("control", Controller)):
            if not isinstance(getattr(self, attr), cls):
                raise InputError(f"case.{attr} must be a {cls.__name__}")
        if not isinstance(self.name, str):
            raise InputError(f"case name must be a string, got {self.name!r}")
        kinds: tuple[tuple[str, type], ...] = (("shafts", ShaftSection), ("discs", Disc),
                                               ("bearings", Bearing))
        for attr, kind in kinds:
            parts = tuple(getattr(self, attr))
            object.__setattr__(self, attr, parts)
            if not all(isinstance(part, kind) for part in parts):
                raise InputError(f"case.{attr} must hold {kind.__name__} objects")
        if self.rotor.model == "beam":
            self._check_beam()
        elif self.rotor.model == "rigid" and self.bearings:
            self._check_tilting()
        elif self.rotor.model == "jeffcott" and self.bearings:
            self._check_jeffcott_bearings()
        else:
            self._check_two_bearings()

    def _check_two_bearings(self) -> None:
        if self.shafts or self.discs:
            raise InputError("[[shaft]] and [[disc]] tables need rotor.model = 'beam'; a "
                             f"{self.rotor.model} rotor is described in [rotor]")
        if (self.bearings or self.bearing.node is not None or self.bearing.position is not None
                or self.bearing.control is not None):
            raise InputError("bearing.node, bearing.position and a bearing's own law belong "
                             "in [[bearing]] tables (of a beam, a tilting rigid or a "
                             "Jeffcott rotor)")
        if not self.bearing.is_film:
            raise InputError("bearing.model = 'linear' is for the [[bearing]] tables of a "
                             "beam or a tilting rotor; the paper's rotor and the Jeffcott "
                             "rotor run in films")
        self._check_unbalance("rotor", self.rotor.unbalance_eccentricity,
                              self.bearing.radial_clearance)

    def _check_jeffcott_bearings(self) -> None:
        """A Jeffcott rotor's two [[bearing]] tables: its left and its right journal's."""
        if self.shafts or self.discs:
            raise InputError("[[shaft]] and [[disc]] tables need rotor.model = 'beam'")
        if len(self.bearings) != 2:
            raise InputError(f"a Jeffcott rotor takes two [[bearing]] tables (its left and "
                             f"its right journal's), got {len(self.bearings)}")
        for i, b in enumerate(self.bearings):
            if b.node is not None or b.position is not None:
                raise InputError(f"bearing[{i}]: a Jeffcott rotor's bearings are its left "
                                 "and right journals' in table order, without node or "
                                 "position")
            if not b.is_film:
                raise InputError(f"bearing[{i}]: a Jeffcott rotor runs in oil films (model "
                                 "'short', 'long' or 'finite'); a beam rotor takes linear "
                                 "supports")
        self._check_unbalance("rotor", self.rotor.unbalance_eccentricity,
                              min(b.radial_clearance for b in self.bearings))
        self._pick_bearing()

    def _check_tilting(self) -> None:
        if self.shafts or self.discs:
            raise InputError("[[shaft]] and [[disc]] tables need rotor.model = 'beam'")
        if len(self.bearings) != 2:
            raise InputError(f"a rigid rotor on [[bearing]] positions needs exactly two "
                             f"bearings, got {len(self.bearings)} (a rigid body on three "
                             "is statically indeterminate: describe it as a beam)")
        for i, b in enumerate(self.bearings):
            if b.node is not None:
                raise InputError(f"bearing[{i}].node needs rotor.model = 'beam'; a rigid "
                                 "rotor's bearings take a position")
            if b.position is None:
                raise InputError(f"bearing[{i}].position is missing: the axial position "
                                 "from the rigid rotor's centre of mass, m")
        x0, x1 = (float(bb.position) for bb in self.bearings)  # type: ignore[arg-type]
        if x0 == x1:
            raise InputError(f"bearing[0] and bearing[1] are both at position {x0:g} m: a "
                             "rigid rotor needs them apart")
        if not self.rotor.diametral_inertia > 0:
            raise InputError("a rigid rotor on [[bearing]] positions tilts: give "
                             "rotor.diametral_inertia (kg*m^2, > 0) and rotor.polar_inertia")
        self._check_unbalance("rotor", self.rotor.unbalance_eccentricity,
                              min(bb.radial_clearance for bb in self.bearings))
        self._pick_bearing()

    def _pick_bearing(self) -> None:
        """``bearing``: the first film's (the scale results are drawn in), or the first
        bearing's when every one is linear."""
        films = [b for b in self.bearings if b.is_film]
        object.__setattr__(self, "bearing", (films or list(self.bearings))[0])

    def _check_beam(self) -> None:
        if not self.shafts:
            raise InputError("rotor.model = 'beam' needs [[shaft]] tables: its sections from "
                             "left to right, each with length, outer_diameter, ...")
        nodes = self.nodes
        if nodes < 3:
            raise InputError("a beam rotor needs at least 2 elements, got 1: give its "
                             "[[shaft]] elements = 2 or more, or add a section")
        if len(self.bearings) < 2:
            raise InputError(f"a beam rotor needs at least two [[bearing]] tables, each at a "
                             f"node, got {len(self.bearings)}: a rotor in fewer bearings is "
                             "not supported")
        seen: dict[int, int] = {}
        for i, b in enumerate(self.bearings):
            if b.position is not None:
                raise InputError(f"bearing[{i}].position is a rigid rotor's; a beam "
                                 "rotor's bearings sit at a node")
            if b.node is None:
                raise InputError(f"bearing[{i}].node is missing: say which node (0 to "
                                 f"{nodes - 1}) the bearing sits at")
            if b.node >= nodes:
                raise InputError(f"bearing[{i}].node = {b.node} does not exist: the shaft "
                                 f"has nodes 0 to {nodes - 1}")
            if b.node in seen:
                raise InputError(f"bearing[{seen[b.node]}] and bearing[{i}] are both at node "
                                 f"{b.node}: one bearing per node")
            seen[b.node] = i
        for i, disc in enumerate(self.discs):
            if disc.node >= nodes:
                raise InputError(f"disc[{i}].node = {disc.node} does not exist: the shaft "
                                 f"has nodes 0 to {nodes - 1}")
            self._check_unbalance(f"disc[{i}]", disc.unbalance_eccentricity,
                                  min(b.radial_clearance for b in self.bearings))
        self._pick_bearing()

    @staticmethod
    def _check_unbalance(owner: str, e: float, c: float) -> None:
        if e > MAX_UNBALANCE_CLEARANCES * c:
            raise InputError(
                f"{owner}.unbalance_eccentricity = {e:g} m is {e / c:.3g} radial clearances "
                f"({c:g} m); more than {MAX_UNBALANCE_CLEARANCES:g} is no rotor that runs "
                f"in this bearing (bare numbers are SI: m; write '{e:g} um' for "
                "micrometres)")

    @property
    def nodes(self) -> int:
        """A beam rotor's number of nodes (0 for the others)."""
        return sum(s.elements for s in self.shafts) + 1 if self.shafts else 0

    def as_dict(self) -> dict[str, Any]:
        """``{"name", "rotor", "bearing", "environment", "control"}`` in SI units: the case
        file's sections, as the run metadata and JSON outputs carry it; a beam rotor adds
        ``"shafts"``, ``"discs"`` and ``"bearings"``, lists of its tables."""
        out: dict[str, Any] = {"name": self.name}
        for spec in PARAMETERS:
            section, key = spec.path.split(".")
            out.setdefault(section, {})[key] = self.get_path(spec.path)
        if self.bearings:
            for name, parts in (("shafts", self.shafts), ("discs", self.discs),
                                ("bearings", self.bearings)):
                out[name] = [{f.name: _plain(getattr(part, f.name)) for f in fields(part)}
                             for part in parts]
        return out

    def get_path(self, path: str) -> Any:
        """The value of a dotted case path, e.g. ``"bearing.radial_clearance"`` (SI), or
        of one part of a beam rotor, ``"shaft[2].outer_diameter"``, ``"bearing[1].viscosity"``."""
        section, index, key = split_path(path)
        if index is not None:
            return getattr(self._parts(section, path)[index], key)
        return getattr(self if section == "environment" else getattr(self, section), key)

    @property
    def tilting(self) -> bool:
        """A rigid rotor on two bearings at axial positions: it tilts."""
        return self.rotor.model == "rigid" and bool(self.bearings)

    @property
    def symmetric_rigid(self) -> bool:
        """The paper's rotor model: rigid, symmetric, in two identical bearings (the one
        with the closed forms of eqs. 16-21)."""
        return self.rotor.model == "rigid" and not self.bearings

    @property
    def rotor_label(self) -> str:
        """The rotor model as results name it: ``"rigid"``, ``"tilting rigid"``,
        ``"jeffcott"``, ``"beam"``."""
        return "tilting rigid" if self.tilting else self.rotor.model

    def _parts(self, section: str, path: str) -> tuple[Any, ...]:
        parts = {"shaft": self.shafts, "disc": self.discs, "bearing": self.bearings}[section]
        index = split_path(path)[1]
        if index is None or not 0 <= index < len(parts):
            raise InputError(f"{path!r}: this case has {len(parts)} {section} table(s), "
                             f"numbered from 0" if parts else
                             f"{path!r}: this case has no [[{section}]] tables")
        return parts

    def replace_path(self, path: str, value: object) -> Case:
        """A new, validated case with one parameter changed.

        ``path`` is dotted as in a case file (``"bearing.radial_clearance"``,
        ``"control.kd"``, ``"environment.gravity"``), or names one part of a beam rotor
        (``"shaft[2].outer_diameter"``, ``"disc[0].mass"``, ``"bearing[1].viscosity"``;
        ``"bearing.viscosity"`` changes every bearing of a beam rotor); ``value`` a number
        in SI or a string with a unit (``"30 um"``). Raises InputError for an unknown
        path, a wrong unit or an invalid value.

        Examples
        --------
        >>> paper_case().replace_path("bearing.radial_clearance", "30 um").bearing.radial_clearance
        3e-05
        """
        spec = parameter(path)
        section, index, key = split_path(path)
        if spec.kind == "choice":
            new: Any = check_choice(path, value, spec.choices)
        else:
            new = parse_quantity(value, spec.kind, path)
        if key == "elements":
            new = int(new) if float(new).is_integer() else new
        if index is not None:
            parts = list(self._parts(section, path))
            parts[index] = replace(parts[index], **{key: new})
            return replace(self, **{f"{section}s": tuple(parts)})  # type: ignore[arg-type]
        if section == "environment":
            return replace(self, **{key: new})
        if section == "bearing" and self.bearings:
            return replace(self, bearings=tuple(replace(b, **{key: new})
                                                for b in self.bearings))
        return replace(self, **{section: replace(getattr(self, section), **{key: new})})

    @property
    def title(self) -> str:
        """The case's name, with its film model when that is not the paper's short one."""
        model = self.bearing.model
        return self.name if model == "short" else f"{self.name} ({model} bearing)"

    @property
    def static_load_per_bearing(self) -> tuple[float, float]:
        """External static force on the journal at one bearing, (y, z) in N: half the
        rotor's weight, (0, -m g / 2) (for a Jeffcott rotor its disc's half and a
        journal's weight: the massless shaft passes half the disc's weight to each
        journal). A beam rotor's bearings carry what its statics gives them
        (:func:`oilwhirl.analyses.equilibrium.find_equilibrium`)."""
        return (0.0, -0.5 * self.rotor.total_mass * self.gravity)

    def with_control(self, control: Controller) -> Case:
        """The same rotor under another shell law."""
        return replace(self, control=control)

    def balanced(self) -> Case:
        """The same rotor without unbalance: its own and every disc's."""
        return replace(self, rotor=replace(self.rotor, unbalance_eccentricity=0.0),
                       discs=tuple(replace(d, unbalance_eccentricity=0.0)
                                   for d in self.discs))


def paper_case() -> Case:
    """The seed paper's rotor (Section 2), uncontrolled."""
    return Case()


def jeffcott_case() -> Case:
    """A Jeffcott rotor in the paper's bearings: the paper's 0.78 kg as a 0.68 kg disc
    and two 0.05 kg journals, on a shaft of 1 MN/m (the disc alone on it would ring at
    sqrt(k / m) = 1213 rad/s, below the rigid rotor's threshold of 1359 rad/s)."""
    return Case(rotor=Rotor(model="jeffcott", mass=0.68, journal_mass=0.05,
                            shaft_stiffness=1.0e6),
                name="Jeffcott rotor in the paper's bearings")


def beam_case() -> Case:
    """A flexible beam rotor in the paper's bearings: a 0.5 m steel shaft of 25 mm in ten
    Timoshenko elements, a 2 kg disc at mid-span with 3 um of unbalance, a journal
    bearing at each end. Its first bending mode (about 700 rad/s) lies far below the
    rigid rotor's threshold, so its oil whip locks onto that mode."""
    journal = Bearing()
    return Case(rotor=Rotor(model="beam"),
                shafts=(ShaftSection(length=0.5, outer_diameter=0.025, density=7850.0,
                                     young_modulus=211e9, shear_modulus=81.2e9,
                                     elements=10),),
                discs=(Disc(node=5, mass=2.0, polar_inertia=3.6e-3,
                            diametral_inertia=1.8e-3, unbalance_eccentricity=3e-6),),
                bearings=(replace(journal, node=0), replace(journal, node=10)),
                name="beam rotor in the paper's bearings")


@dataclass(frozen=True)
class Parameter:
    """The description of one case parameter, read off the model's field metadata."""

    path: str
    """Dotted path as in a case file, e.g. ``"bearing.radial_clearance"``."""
    kind: str
    """Quantity kind (:data:`oilwhirl.model.units.KINDS`), or ``"choice"`` (one of
    :attr:`choices`)."""
    unit: str
    """SI unit of the value inside oilwhirl."""
    doc: str
    default: Any
    display: tuple[float, str] | None
    zero_ok: bool
    choices: tuple[str, ...] = ()


def _specs(section: str, owner: type) -> list[Parameter]:
    out = []
    for f in fields(owner):
        if "kind" not in f.metadata:
            continue
        kind = f.metadata["kind"]
        out.append(Parameter(
            path=f"{section}.{f.name}", kind=kind,
            unit="" if kind == "choice" else KINDS[kind][0], doc=f.metadata["doc"],
            default=f.default, display=f.metadata["display"],
            zero_ok=f.metadata["zero_ok"], choices=f.metadata.get("choices", ())))
    return out


def _parameters() -> tuple[Parameter, ...]:
    return tuple(spec for section, owner in (("rotor", Rotor), ("bearing", Bearing),
                                             ("environment", Case), ("control", Controller))
                 for spec in _specs(section, owner))


PARAMETERS: tuple[Parameter, ...] = _parameters()
"""Every parameter of a case, in case-file order."""

PART_PARAMETERS: tuple[Parameter, ...] = (
    *_specs("shaft", ShaftSection),
    Parameter(path="shaft.elements", kind="dimensionless", unit="1",
              doc="how many equal beam elements the section is cut into", default=1,
              display=(1.0, ""), zero_ok=False),
    *_specs("disc", Disc))
"""The parameters of a beam rotor's ``[[shaft]]`` and ``[[disc]]`` tables, paths without
their index (``"shaft.outer_diameter"`` for ``"shaft[2].outer_diameter"``)."""

_PATH = re.compile(r"^([a-z_]+)(?:\[(\d+)\])?\.([a-z_]+)$")


def split_path(path: str) -> tuple[str, int | None, str]:
    """``(section, index, key)`` of a case path: ``"shaft[2].length"`` is
    ``("shaft", 2, "length")``, ``"bearing.viscosity"`` ``("bearing", None, "viscosity")``."""
    match = _PATH.match(str(path))
    if match is None:
        return str(path), None, ""
    section, index, key = match.groups()
    return section, None if index is None else int(index), key


def parameter(path: str) -> Parameter:
    """The :class:`Parameter` at a dotted path (one part of a beam rotor by its index,
    ``"shaft[2].outer_diameter"``); InputError naming the closest valid one."""
    section, index, key = split_path(path)
    base = f"{section}.{key}"
    if index is not None and section not in ("shaft", "disc", "bearing"):
        raise InputError(f"{path!r}: only shaft, disc and bearing tables are numbered")
    if section in ("shaft", "disc") and index is None and key:
        raise InputError(f"{path!r}: say which {section} table, numbered from 0, e.g. "
                         f"'{section}[0].{key}'")
    for spec in (*PARAMETERS, *PART_PARAMETERS):
        if spec.path == base:
            return spec
    valid = [p.path for p in PARAMETERS] + [p.path.replace(".", "[0].", 1)
                                            for p in PART_PARAMETERS]
    hint = difflib.get_close_matches(str(path), valid, n=1)
    raise InputError(f"unknown case parameter {path!r}"
                     + (f" (did you mean {hint[0]!r}?)" if hint else "")
                     + f"; valid: {', '.join(valid)}")
