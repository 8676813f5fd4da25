"""The corpus of real rotors that every analysis of the tests runs on besides the
paper's and ``conftest.OTHER_ROTORS`` (rigid rotors in two identical bearings): Jeffcott
rotors, tilting rigid rotors and beam rotors, heavy and light, in bearings that differ
from each other (short, finite and linear), uncontrolled and each bearing under its own
law. Test modules import it by name (``pythonpath = ["tests"]`` in ``pyproject.toml``).
"""

from __future__ import annotations

import math
from dataclasses import replace

from oilwhirl import Bearing, Case, Controller, Rotor
from oilwhirl.model.beam import Disc, ShaftSection
from oilwhirl.model.case import beam_case

JEFFCOTT_ROTORS = {
    # The paper's rotor as a 0.68 kg disc and two 0.05 kg journals on a 1 MN/m shaft.
    "jeffcott-paper": Case(rotor=Rotor(model="jeffcott", mass=0.68, journal_mass=0.05,
                                       shaft_stiffness=1e6), name="jeffcott-paper"),
    # The heavy rotor's bearings and oil, with most of its mass on a soft shaft.
    "jeffcott-heavy": Case(rotor=Rotor(model="jeffcott", mass=36.0, journal_mass=2.0,
                                       shaft_stiffness=2e7, unbalance_eccentricity=30e-6),
                           bearing=Bearing(journal_diameter=60e-3, length=25e-3,
                                           radial_clearance=80e-6, viscosity=0.03), gravity=11.0,
                           name="jeffcott-heavy"),
    # An L/D = 1 finite pi-film (its table) and a light disc.
    "jeffcott-finite": Case(rotor=Rotor(model="jeffcott", mass=8.0, journal_mass=1.0,
                                        shaft_stiffness=5e6, unbalance_eccentricity=15e-6),
                            bearing=Bearing(journal_diameter=40e-3, length=40e-3,
                                            radial_clearance=60e-6, viscosity=0.01,
                                            model="finite"),
                            name="jeffcott-finite"),
}
"""Jeffcott rotors (a disc on a flexible shaft): the paper's, and in the bearings of
``conftest.OTHER_ROTORS``' heavy rotor and of an L/D = 1 finite pi-film."""

TWO_BEARINGS = {
    # the paper's Jeffcott rotor with its right journal in a longer, tighter bearing
    # under its own P law
    "jeffcott-two-bearings": Case(
        rotor=Rotor(model="jeffcott", mass=0.68, journal_mass=0.05, shaft_stiffness=1e6),
        bearings=(Bearing(), Bearing(length=20e-3, radial_clearance=35e-6, viscosity=0.006,
                                     control=Controller.p(1.5))),
        name="jeffcott-two-bearings"),
    # the same with its right journal in a finite film (L/D = 1) under the Reynolds
    # condition: two film families, one not affine in the velocity (the structure's
    # equations, systems/jeffcott_structure.py)
    "jeffcott-reynolds": Case(
        rotor=Rotor(model="jeffcott", mass=0.68, journal_mass=0.05, shaft_stiffness=1e6),
        bearings=(Bearing(), Bearing(length=20e-3, radial_clearance=35e-6, viscosity=0.006,
                                     model="finite", cavitation="reynolds",
                                     control=Controller.p(1.5))),
        name="jeffcott-reynolds"),
}
"""Jeffcott rotors in two different ``[[bearing]]`` tables."""


STEEL = {"density": 7810.0, "young_modulus": 211e9, "shear_modulus": 81.2e9}


def _stepped(**changes: object) -> Case:
    """A stepped hollow shaft in three bearings of different films and oils."""
    shafts = (ShaftSection(length=0.15, outer_diameter=0.03, elements=3, **STEEL),
              ShaftSection(length=0.3, outer_diameter=0.04, inner_diameter=0.015,
                           elements=6, **STEEL),
              ShaftSection(length=0.15, outer_diameter=0.03, elements=3, **STEEL))
    bearings = (Bearing(journal_diameter=0.03, length=0.012, radial_clearance=50e-6,
                        viscosity=0.01, node=0),
                Bearing(journal_diameter=0.04, length=0.02, radial_clearance=60e-6,
                        viscosity=0.006, node=6),
                Bearing(journal_diameter=0.03, length=0.03, radial_clearance=45e-6,
                        viscosity=0.01, model="finite", node=12))
    discs = (Disc(node=3, mass=3.0, polar_inertia=6e-3, diametral_inertia=3e-3,
                  unbalance_eccentricity=8e-6),
             Disc(node=9, mass=1.5, polar_inertia=2e-3, diametral_inertia=1e-3,
                  unbalance_eccentricity=5e-6, unbalance_phase=math.pi / 2))
    case = Case(rotor=Rotor(model="beam", retained_modes=6), shafts=shafts, discs=discs,
                bearings=bearings, name="stepped, three bearings")
    return replace(case, **changes)  # type: ignore[arg-type]


BEAM_ROTORS = {
    # oilwhirl init --rotor beam: 2 kg disc at mid-span, paper's bearings at the ends
    "beam-example": beam_case(),
    # heavy and overhung: a 12 kg disc beyond the right bearing, large clearance
    "beam-overhung": Case(
        rotor=Rotor(model="beam", retained_modes=8),
        shafts=(ShaftSection(length=0.6, outer_diameter=0.05, elements=8, **STEEL),),
        discs=(Disc(node=8, mass=12.0, polar_inertia=0.06, diametral_inertia=0.03,
                    unbalance_eccentricity=20e-6),),
        bearings=(Bearing(journal_diameter=0.05, length=0.025, radial_clearance=120e-6,
                          viscosity=0.01, node=0),
                  Bearing(journal_diameter=0.05, length=0.025, radial_clearance=120e-6,
                          viscosity=0.01, node=6)),
        name="overhung"),
    # three different bearings (short, short, finite), two discs, hollow middle
    "beam-three-bearings": _stepped(),
    # the example with its right bearing a linear support (a squeeze-film damper)
    "beam-linear-support": replace(beam_case(), bearings=(
        beam_case().bearings[0],
        Bearing(node=10, model="linear", kyy=5e6, kzz=4e6, kyz=1e5, kzy=-1e5, cyy=200.0,
                czz=150.0)), name="linear support"),
    # the stepped shaft with its finite bearing under the Reynolds condition (a film not
    # affine in the velocity: the journals' accelerations by Newton) beside two short ones
    "beam-reynolds": _stepped(bearings=(
        *_stepped().bearings[:2], replace(_stepped().bearings[2], cavitation="reynolds")),
        name="stepped, Reynolds film"),
    # the example with an actuator under its right bearing only (its own PD law)
    "beam-one-actuator": replace(beam_case(), bearings=(
        beam_case().bearings[0],
        replace(beam_case().bearings[1], control=Controller.pd(4.0, 2e-4))),
        name="one actuator"),
}
LAWS = {"none": Controller.none(), "p": Controller.p(2.0), "pd": Controller.pd(4.0, 2e-4)}

_ROD = 0.78 * 0.06**2 / 2  # a diametral inertia below m a^2: the conical whirl is stiffer
TILTING_ROTORS = {
    # the paper's rotor on bearings 60 mm either side of its centre of mass
    "tilting-symmetric": Case(rotor=Rotor(polar_inertia=2e-4, diametral_inertia=_ROD),
                              bearings=(replace(Bearing(), position=-0.06),
                                        replace(Bearing(), position=0.06)),
                              name="tilting-symmetric"),
    # its centre of mass a third of the way along, bearings that differ
    "tilting-offset": Case(rotor=Rotor(polar_inertia=2e-4, diametral_inertia=_ROD,
                                       unbalance_eccentricity=8e-6),
                           bearings=(replace(Bearing(), position=-0.04),
                                     Bearing(length=0.02, radial_clearance=50e-6,
                                             viscosity=0.006, position=0.08)),
                           name="tilting-offset"),
    # the same with its right bearing a finite film (L/D = 1) under the Reynolds condition
    "tilting-reynolds": Case(rotor=Rotor(polar_inertia=2e-4, diametral_inertia=_ROD,
                                         unbalance_eccentricity=8e-6),
                             bearings=(replace(Bearing(), position=-0.04),
                                       Bearing(journal_diameter=0.02, length=0.02,
                                               radial_clearance=50e-6, viscosity=0.006,
                                               model="finite", cavitation="reynolds",
                                               position=0.08)),
                             name="tilting-reynolds"),
}

REAL_ROTORS = {**JEFFCOTT_ROTORS, **TWO_BEARINGS, **BEAM_ROTORS, **TILTING_ROTORS}
"""Every rotor of the corpus, by name."""
