"""Beam rotors: Timoshenko shafts with discs, in several different bearings.

References of the checks:
- ROSS 2.3.0 (the Python rotordynamics library; ``validation/ross_beam.py`` builds the
  same rotors in it, in a scratch environment, on 2026-12-18): the damped natural
  frequencies and log decrements quoted below, which oilwhirl's assembly reproduces to
  1e-11 and its films' linearisation inside the nonlinear equations to 1e-10;
- the exact frequency equation of a simply supported uniform Timoshenko beam (Han,
  Benaroya & Wei, J. Sound Vib. 225 (1999) 935, eq. 51);
- the lever rule of a simply supported beam for the load each of two bearings carries;
- an independent root finder (scipy's ``fsolve`` on oilwhirl's public film force) for
  three bearings, where the load sharing depends on the films' compliance;
- the Jeffcott rotor's own kernel (``oilwhirl.systems.jeffcott``) for the structure
  kernel, which must reproduce it exactly when given the Jeffcott rotor's matrices;
- central differences for the analytic Jacobian; an independent monodromy matrix by
  scipy's DOP853 for the Floquet multipliers.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
import tomllib
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from numpy.testing import assert_allclose

from oilwhirl import (
    Bearing,
    Case,
    Controller,
    Rotor,
    film_force,
    find_equilibrium,
    floquet,
    hopf_point,
    jeffcott_case,
    modes,
    paper_case,
    run_up,
    simulate,
)
from oilwhirl.errors import InputError
from oilwhirl.films.force import film_block
from oilwhirl.model.beam import Disc, ShaftSection
from oilwhirl.model.case import beam_case
from oilwhirl.model.casefile import case_from_dict, case_to_toml
from oilwhirl.report.paper_whip import pinned_bending_frequency
from oilwhirl.systems.beam_matrices import assemble, element_matrices, reduce
from oilwhirl.systems.protocol import ModalSystem
from oilwhirl.systems.rigid import system_for
from oilwhirl.systems.structure import structure_parameters, structure_system
from real_rotors import BEAM_ROTORS, LAWS, STEEL, TILTING_ROTORS

# ----------------------------------------------------------------------------------------
# the shaft's matrices


def _eigen(m: np.ndarray, c: np.ndarray, k: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    n = m.shape[0]
    a = np.block([[np.zeros((n, n)), np.eye(n)],
                  [-np.linalg.solve(m, k), -np.linalg.solve(m, c)]])
    lam = np.linalg.eigvals(a)
    lam = lam[lam.imag > 1e-6 * np.abs(lam)]
    lam = lam[np.argsort(lam.imag)]
    return lam.imag, -2.0 * np.pi * lam.real / lam.imag


def _supported(sections, discs, supports, speed):  # type: ignore[no-untyped-def]
    m, k, g, _x = assemble(sections, discs)
    c = speed * g
    for node, (kyy, kzz, cyy, czz) in supports:
        k[4 * node, 4 * node] += kyy
        k[4 * node + 1, 4 * node + 1] += kzz
        c[4 * node, 4 * node] += cyy
        c[4 * node + 1, 4 * node + 1] += czz
    return _eigen(m, c, k)


ROSS_TWO_DISCS = {  # ROSS 2.3.0: 1.5 m, 50 mm steel, 6 elements, two discs, k = 1 / 0.8 MN/m
    0.0: [91.7962953169, 96.2887377741, 274.567776787, 296.502363751, 722.928089493,
          765.03402126],
    400.0: [91.6437214754, 96.3975786407, 268.161746043, 302.711773969, 674.689296677,
            807.942054374],
}
ROSS_STEPPED = {  # ROSS 2.3.0: stepped hollow shaft, 12 elements, one disc, damped supports
    0.0: ([560.643406627, 578.246659602, 2178.76019532, 2320.30650614],
          [0.04229145839, 0.03462582191, 0.3210720849, 0.2786272389]),
    1000.0: ([560.639067177, 578.250970495, 2019.43261484, 2481.41293533],
             [0.04228722243, 0.03463014431, 0.2732399646, 0.3285130289]),
}


@pytest.mark.parametrize("speed", [0.0, 400.0])
def test_two_disc_rotor_against_ross(speed: float) -> None:
    """Frequencies at rest and with gyroscopic moments, to ROSS's 12 digits."""
    rig = ShaftSection(length=1.5, outer_diameter=0.05, elements=6, **STEEL)
    discs = (Disc(node=2, mass=32.59, diametral_inertia=0.178, polar_inertia=0.329),
             Disc(node=4, mass=32.59, diametral_inertia=0.178, polar_inertia=0.329))
    wd, _ld = _supported((rig,), discs, [(0, (1e6, 0.8e6, 0, 0)), (6, (1e6, 0.8e6, 0, 0))],
                         speed)
    assert_allclose(wd[:6], ROSS_TWO_DISCS[speed], rtol=1e-10)


@pytest.mark.parametrize("speed", [0.0, 1000.0])
def test_stepped_hollow_shaft_with_damped_supports_against_ross(speed: float) -> None:
    sections = (ShaftSection(length=0.2, outer_diameter=0.04, elements=3, **STEEL),
                ShaftSection(length=0.4, outer_diameter=0.06, inner_diameter=0.02,
                             elements=6, **STEEL),
                ShaftSection(length=0.2, outer_diameter=0.04, elements=3, **STEEL))
    discs = (Disc(node=6, mass=12.0, diametral_inertia=0.06, polar_inertia=0.11),)
    support = (2e7, 1.5e7, 2000.0, 1500.0)
    wd, ld = _supported(sections, discs, [(0, support), (12, support)], speed)
    frequencies, decrements = ROSS_STEPPED[speed]
    assert_allclose(wd[:4], frequencies, rtol=1e-10)
    assert_allclose(ld[:4], decrements, rtol=1e-8)


def _timoshenko_simply_supported(section: ShaftSection, length: float, n: int) -> float:
    """The lower root of the exact frequency equation of a simply supported Timoshenko
    beam (Han, Benaroya & Wei 1999, eq. 51), rad/s."""
    ro, ri = section.outer_diameter / 2, section.inner_diameter / 2
    area, inertia = math.pi * (ro**2 - ri**2), math.pi * (ro**4 - ri**4) / 4
    nu, m2 = section.poisson_ratio, (ri / ro) ** 2
    kappa = 6 * (1 + nu) * (1 + m2) ** 2 / ((7 + 6 * nu) * (1 + m2) ** 2 + (20 + 12 * nu) * m2)
    rho, e, g = section.density, section.young_modulus, section.shear_modulus
    k = n * math.pi / length
    a = rho**2 * inertia / (kappa * g)
    b = -(rho * area + rho * inertia * k**2 + rho * e * inertia * k**2 / (kappa * g))
    c = e * inertia * k**4
    return math.sqrt((-b - math.sqrt(b * b - 4 * a * c)) / (2 * a))


def _pinned_frequencies(section: ShaftSection) -> np.ndarray:
    m, k, _g, _x = assemble((section,), ())
    n = m.shape[0]
    keep = np.setdiff1d(np.arange(n), [0, 1, n - 4, n - 3])
    w2 = np.sort(np.linalg.eigvals(np.linalg.solve(m[np.ix_(keep, keep)],
                                                   k[np.ix_(keep, keep)])).real)
    return np.sqrt(w2[::2][:3])  # each frequency twice, once per plane


def test_a_simply_supported_shaft_rings_at_the_timoshenko_frequencies() -> None:
    """A stocky shaft (L/D = 10: shear and rotary inertia move its modes by a few per
    cent) pinned at both ends by removing the ends' translations."""
    section = ShaftSection(length=0.5, outer_diameter=0.05, **STEEL)
    exact = np.array([_timoshenko_simply_supported(section, 0.5, j) for j in (1, 2, 3)])
    euler = (math.pi / 0.5) ** 2 * math.sqrt(section.young_modulus * math.pi * 0.05**4 / 64
                                             / (section.density * math.pi * 0.025**2))
    assert exact[0] < 0.99 * euler  # the check is one of Timoshenko's, not Euler's
    coarse, fine = (_pinned_frequencies(replace(section, elements=e)) for e in (40, 80))
    # second order in the element size (the consistent mass of static shape functions;
    # ROSS's element converges alike), and Richardson's extrapolation hits them to 5e-7
    assert_allclose((coarse - exact) / (fine - exact), 4.0, rtol=0.01)
    assert_allclose((4.0 * fine - coarse) / 3.0, exact, rtol=5e-7)


def test_element_matrices_are_symmetric_and_gyroscopic_is_skew() -> None:
    section = ShaftSection(length=0.3, outer_diameter=0.04, inner_diameter=0.01, **STEEL)
    m, k, g = element_matrices(section, 0.1)
    assert_allclose(m, m.T, atol=1e-18)
    assert_allclose(k, k.T, rtol=1e-12)
    assert_allclose(g, -g.T, atol=1e-18)
    # a rigid translation carries the element's mass and costs no strain energy
    ty = np.tile([1.0, 0.0, 0.0, 0.0], 2)
    ro, ri = 0.02, 0.005
    assert ty @ m @ ty == pytest.approx(STEEL["density"] * math.pi * (ro**2 - ri**2) * 0.1,
                                        rel=1e-12)
    assert_allclose(k @ ty, 0.0, atol=1e-6 * np.abs(k).max())


def test_craig_bampton_converges_to_the_full_model() -> None:
    """The first four frequencies of the example in linear supports, against retained
    modes: monotone convergence from above (a Rayleigh-Ritz basis), and every mode kept
    is a change of basis (exact)."""
    case = beam_case()
    m, k, g, x = assemble(case.shafts, case.discs)
    full = reduce(m, k, g, x, (0, 10), 0)

    def first(model):  # type: ignore[no-untyped-def]
        supports = np.zeros_like(model.stiffness)
        for j in range(4):  # the journals' translations, the first coordinates
            supports[j, j] = 2e7
        return _eigen(model.mass, 900.0 * model.gyroscopic, model.stiffness + supports)[0][:4]

    exact = first(full)
    errors = []
    for retained in (2, 4, 8, 16):
        found = first(reduce(m, k, g, x, (0, 10), retained))
        assert np.all(found >= exact * (1 - 1e-12))
        errors.append(np.max(np.abs(found / exact - 1)))
    assert errors == sorted(errors, reverse=True)
    assert errors[2] < 1e-3  # 8 modes, the default
    assert errors[3] < 1e-5
    assert_allclose(first(reduce(m, k, g, x, (0, 10), 40)), exact, rtol=1e-10)


def test_modes_in_the_films_against_ross() -> None:
    """The example in its short films at 800 rad/s without reduction: oilwhirl's modes
    (the Jacobian of its nonlinear equations at the static equilibrium) against ROSS
    solving its own model with those films' 8 coefficients as its bearings'
    (``validation/ross_beam.py``)."""
    case = replace(beam_case(), rotor=replace(beam_case().rotor, retained_modes=0))
    ma = modes(case, 800.0)
    assert_allclose(ma.natural_frequencies[:4],
                    [420.75745926, 458.246657561, 678.793901973, 714.289585785], rtol=1e-9)
    assert_allclose(ma.log_decrements[:4],
                    [2.463128755, 0.7375807712, 2.282610089, 0.4364563246], rtol=1e-8)


def test_retained_modes_converge_in_the_films() -> None:
    base = beam_case()
    full = modes(replace(base, rotor=replace(base.rotor, retained_modes=0)), 800.0)
    reduced = modes(base, 800.0)  # the default 8 modes
    assert_allclose(reduced.natural_frequencies[:4], full.natural_frequencies[:4], rtol=1e-5)


# ----------------------------------------------------------------------------------------
# the equations


def _central_jacobian(rhs, t, y, p, scale):  # type: ignore[no-untyped-def]
    n = y.size
    out = np.empty((n, n))
    for k in range(n):
        h = 1e-6 * scale[k]
        up, down = np.empty(n), np.empty(n)
        yp, ym = y.copy(), y.copy()
        yp[k] += h
        ym[k] -= h
        assert rhs(t, yp, p, up) == 0
        assert rhs(t, ym, p, down) == 0
        out[:, k] = (up - down) / (2 * h)
    return out


@pytest.mark.parametrize("law", list(LAWS))
@pytest.mark.parametrize("name", [*BEAM_ROTORS, *TILTING_ROTORS])
def test_beam_jacobian_against_central_differences(name: str, law: str) -> None:
    """Off the equilibrium, in a run-up (the speed's rate enters G and the films' A)."""
    case = {**BEAM_ROTORS, **TILTING_ROTORS}[name].with_control(LAWS[law])
    system = system_for(case)
    speed = 700.0
    eq = find_equilibrium(case, speed)
    scale = system.state_scale(speed)
    rng = np.random.default_rng(7)
    y = np.r_[system.static_state(eq), np.zeros(system.size // 2)]
    y = y + 0.05 * scale * rng.standard_normal(system.size)
    p = system.parameters(speed, acceleration=80.0, phase=0.4)
    eqs = system.equations()
    jac, dfdt = np.empty((system.size, system.size)), np.empty(system.size)
    assert eqs.jacobian(0.01, y, p, jac, dfdt) == 0
    reference = _central_jacobian(eqs.rhs, 0.01, y, p, scale)
    # column by column, relative to the column's size times the state's
    size = np.abs(reference).max(axis=0) + 1e-300
    assert np.max(np.abs(jac - reference) / size) < 2e-6
    up, down, h = np.empty(system.size), np.empty(system.size), 1e-7
    eqs.rhs(0.01 + h, y, p, up)
    eqs.rhs(0.01 - h, y, p, down)
    assert_allclose(dfdt, (up - down) / (2 * h), rtol=1e-5,
                    atol=1e-6 * np.abs(dfdt).max())


@pytest.mark.parametrize("law", list(LAWS))
def test_the_structure_kernel_is_the_jeffcott_rotor_given_its_matrices(law: str) -> None:
    """The Jeffcott rotor written as a structure (journals first, then the disc) runs the
    same right-hand side and Jacobian as its own kernel, to rounding."""
    case = jeffcott_case().with_control(LAWS[law])
    r, b = case.rotor, case.bearing
    md, mj, k = r.mass, r.journal_mass, r.shaft_stiffness
    mass = np.diag([mj, mj, mj, mj, md, md])
    shaft = np.array([[-0.5, 0, -0.5, 0, 1, 0], [0, -0.5, 0, -0.5, 0, 1]])
    g = case.gravity
    static = np.array([0, -mj * g, 0, -mj * g, 0, -md * g])
    unit = np.eye(6)
    law_ = LAWS[law]
    bearings = [((b.viscosity, b.bore_radius, b.length, b.radial_clearance, law_.kp, law_.kd,
                  float(j)), film_block(b)) for j in (0, 2)]
    p = structure_parameters(mass, np.zeros((6, 6)), np.zeros((6, 6)), k * shaft.T @ shaft,
                             static, [(md * r.unbalance_eccentricity, 0.0, unit[4], unit[5])],
                             bearings, np.full(6, b.radial_clearance), 900.0, 30.0, 0.2)
    jeffcott = system_for(case)
    pj = jeffcott.parameters(900.0, acceleration=30.0, phase=0.2)
    rng = np.random.default_rng(2)
    yj = rng.standard_normal(12) * np.r_[np.full(6, 1e-6), np.full(6, 1e-3)]
    order = np.r_[[2, 3, 4, 5, 0, 1], np.array([2, 3, 4, 5, 0, 1]) + 6]
    ys = yj[order]
    out_j, out_s = np.empty(12), np.empty(12)
    assert jeffcott.equations().rhs(0.02, yj, pj, out_j) == 0
    assert structure_system("closed").rhs(0.02, ys, p, out_s) == 0
    assert_allclose(out_s, out_j[order], rtol=1e-13, atol=1e-13 * np.abs(out_j).max())
    jac_j, jac_s, dj, ds = np.empty((12, 12)), np.empty((12, 12)), np.empty(12), np.empty(12)
    jeffcott.equations().jacobian(0.02, yj, pj, jac_j, dj)
    structure_system("closed").jacobian(0.02, ys, p, jac_s, ds)
    assert_allclose(jac_s, jac_j[np.ix_(order, order)], rtol=1e-12,
                    atol=1e-12 * np.abs(jac_j).max())
    assert_allclose(ds, dj[order], rtol=1e-12, atol=1e-12 * np.abs(dj).max())


def test_every_beam_rotor_is_a_modal_system() -> None:
    for case in BEAM_ROTORS.values():
        system = system_for(case)
        assert isinstance(system, ModalSystem)
        assert len(system.stations) == case.nodes
        assert system.size == 2 * (2 * len(case.bearings) + case.rotor.retained_modes)


# ----------------------------------------------------------------------------------------
# statics


def _weight(case: Case) -> tuple[float, float]:
    """Total weight (N) and its moment about the left end (N m)."""
    weight = moment = 0.0
    x0 = 0.0
    for s in case.shafts:
        mass = s.density * math.pi * (s.outer_diameter**2 - s.inner_diameter**2) / 4 * s.length
        weight += mass * case.gravity
        moment += mass * case.gravity * (x0 + s.length / 2)
        x0 += s.length
    nodes = np.r_[0.0, np.cumsum([s.length / s.elements for s in case.shafts
                                  for _ in range(s.elements)])]
    for d in case.discs:
        weight += d.mass * case.gravity
        moment += d.mass * case.gravity * nodes[d.node]
    return weight, moment


@pytest.mark.parametrize("name", ["beam-example", "beam-overhung"])
def test_two_bearings_carry_the_lever_rule_loads(name: str) -> None:
    case = BEAM_ROTORS[name]
    eq = find_equilibrium(case, 600.0)
    weight, moment = _weight(case)
    nodes = system_for(case).model.node_positions  # type: ignore[attr-defined]
    a, b = (nodes[bearing.node] for bearing in case.bearings)
    right = (moment - weight * a) / (b - a)
    loads = [state["load"] for state in eq.bearings]
    assert_allclose([loads[0][1], loads[1][1]], [-(weight - right), -right], rtol=1e-10)
    assert_allclose([loads[0][0], loads[1][0]], 0.0, atol=1e-10 * weight)


def test_three_bearings_share_the_weight_as_an_independent_root_finder_finds() -> None:
    """Statically indeterminate: the films' compliance decides the sharing. scipy's
    fsolve on the full static balance, with oilwhirl's public film force, agrees."""
    from scipy.optimize import fsolve  # noqa: PLC0415

    case = BEAM_ROTORS["beam-three-bearings"]
    speed = 900.0
    eq = find_equilibrium(case, speed)
    rotor = system_for(case)
    k, f_g = rotor.model.stiffness, rotor.static_force  # type: ignore[attr-defined]
    weight, _moment = _weight(case)
    loads = np.array([state["load"] for state in eq.bearings])
    assert loads[:, 1].sum() == pytest.approx(-weight, rel=1e-11)

    def residual(x: np.ndarray) -> np.ndarray:
        r = k @ x - f_g
        for j, b in zip(rotor.journals, case.bearings, strict=True):
            r[j:j + 2] += film_force(b, speed, x[j:j + 2]).on_shell
        return r / weight

    start = eq.static_positions * (1 + 1e-3)  # type: ignore[operator]
    x = fsolve(residual, start, xtol=1e-13)
    assert_allclose(x, eq.static_positions, rtol=1e-8, atol=1e-12)
    assert eq.residual < 1e-11 * weight
    # the stiffer middle bearing carries more than the lever rule of rigid supports
    assert len({round(state["eccentricity_ratio"], 6) for state in eq.bearings}) == 3


@pytest.mark.parametrize("speed", [10.0, 300.0, 3000.0])
def test_statics_converge_without_reduction_at_any_speed(speed: float) -> None:
    """Every degree of freedom kept (44 coordinates): the shaft's elastic forces are
    1e4 times the weight, which Newton's test allows for."""
    base = beam_case()
    case = replace(base, rotor=replace(base.rotor, retained_modes=0))
    eq = find_equilibrium(case, speed)
    weight, _m = _weight(case)
    assert sum(state["load"][1] for state in eq.bearings) == pytest.approx(-weight,
                                                                            rel=1e-10)
    assert eq.iterations <= 6


def test_static_state_is_at_rest_in_the_dynamics() -> None:
    """The balanced equations of motion have zero acceleration at the static state."""
    for case in BEAM_ROTORS.values():
        balanced = replace(case, discs=tuple(replace(d, unbalance_eccentricity=0.0)
                                             for d in case.discs))
        system = system_for(balanced)
        eq = find_equilibrium(balanced, 750.0)
        y = np.r_[system.static_state(eq), np.zeros(system.size // 2)]
        out = np.empty(system.size)
        assert system.equations().rhs(0.0, y, system.parameters(750.0), out) == 0
        assert np.abs(out[system.size // 2:]).max() < 1e-9 * case.gravity


# ----------------------------------------------------------------------------------------
# the analyses on beam rotors


def test_a_stiff_beam_is_the_papers_rigid_rotor() -> None:
    """A 0.78 kg rod in the paper's two bearings: as E grows its Hopf speed tends to the
    rigid rotor's, the gap falling about as 1/E (the shaft's compliance in series with
    the films'); at 1e5 x steel it is below 1e-5 of it."""
    rod = ShaftSection(length=0.2, outer_diameter=math.sqrt(0.78 / (7850 * 0.2) * 4 / math.pi),
                       density=7850.0, young_modulus=211e9, shear_modulus=81.2e9, elements=4)
    rigid = hopf_point(paper_case()).hopf_speed
    gaps = []
    for factor in (1e3, 1e4, 1e5):
        shaft = replace(rod, young_modulus=211e9 * factor, shear_modulus=81.2e9 * factor)
        case = Case(rotor=Rotor(model="beam", retained_modes=2), shafts=(shaft,),
                    bearings=(replace(Bearing(), node=0), replace(Bearing(), node=4)))
        gaps.append(abs(hopf_point(case).hopf_speed / rigid - 1))
    assert gaps[2] < 1e-5
    assert 8.0 < gaps[0] / gaps[1] < 13.0
    assert 8.0 < gaps[1] / gaps[2] < 13.0


@pytest.mark.slow
@pytest.mark.parametrize("name", ["beam-example", "beam-one-actuator", "beam-linear-support"])
def test_floquet_multipliers_against_an_independent_monodromy(
        name: str, monodromy_by_differences: Any) -> None:
    """The variational equations' multipliers against the monodromy matrix of central
    differences of scipy's DOP853 flow (rtol 1e-13), on a 2-mode reduction."""
    base = BEAM_ROTORS[name]
    case = replace(base, rotor=replace(base.rotor, retained_modes=2))
    speed = 0.5 * hopf_point(case).hopf_speed  # where the forced orbit is stable
    fl = floquet(case, speed)
    system = system_for(case)
    p, rhs = system.parameters(speed), system.equations().rhs

    def f(t: float, y: np.ndarray) -> np.ndarray:
        out = np.empty(y.size)
        rhs(t, np.ascontiguousarray(y), p, out)
        return out

    x0 = np.asarray(fl.initial_state)
    scale = system.state_scale(speed)
    # the difference's error falls as h^2: 4e-8 here
    phi = monodromy_by_differences(f, x0, fl.period, 1e-7 * scale, rtol=1e-13, atol=1e-24)
    reference = np.linalg.eigvals(phi)
    found = np.asarray(fl.multipliers)
    for mu in found[np.abs(found) > 1e-3]:
        assert np.min(np.abs(reference - mu)) < 1e-6 * max(1.0, abs(mu))
    # its orbit is its first disc's, and says so
    assert fl.station == fl.as_dict()["station"] == f"disc 1 (node {base.discs[0].node})"


def test_simulate_shows_every_node_and_names_them() -> None:
    case = BEAM_ROTORS["beam-three-bearings"]
    sim = simulate(case, 800.0, t_end=0.05)
    assert sim.status == "ok"
    assert sim.station_position.shape[1:] == (case.nodes, 2)  # type: ignore[union-attr]
    assert sim.stations[0] == "bearing 1 (node 0)"
    assert sim.stations[3] == "disc 1 (node 3)"
    # the first bearing's journal is node 0's position
    assert_allclose(sim.journal_position, sim.station_position[:, 0], rtol=1e-12)  # type: ignore[index]


@pytest.mark.slow
def test_oil_whip_locks_onto_the_first_bending_mode() -> None:
    """A run-up of the example through its threshold (Hopf at 984 rad/s): the whirl
    starts at half the speed and, once half the speed passes the shaft's first bending
    frequency (pinned at its bearings: 725 rad/s), stays near it while the speed goes on
    rising: oil whip (Muszynska, *Rotordynamics*, 2005, Section 4.4: whip locks onto
    the first bending mode above about twice its frequency)."""
    case = beam_case()
    m, k, _g, _x = assemble(case.shafts, case.discs)
    n = m.shape[0]
    keep = np.setdiff1d(np.arange(n), [0, 1, n - 4, n - 3])
    pinned = float(np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(
        m[np.ix_(keep, keep)], k[np.ix_(keep, keep)])).real)[0]))
    # the report's route to it: modes of the reduced shaft on 1e12 N/m supports (the
    # shaft's ~1.5e6 N/m over that, and the reduction, below 2e-6)
    assert pinned_bending_frequency(case) == pytest.approx(pinned, rel=2e-6)
    ru = run_up(case, 900.0, 1900.0, 300.0, bins=20)
    assert ru.complete, ru.message
    ramp = ru.up
    assert ramp is not None
    assert ramp.crossing_speed is not None
    assert hopf_point(case).hopf_speed < ramp.crossing_speed < 1150.0
    onset = int(np.flatnonzero(ramp.speeds > ramp.crossing_speed)[0])
    assert 0.47 < ramp.subsynchronous_ratio[onset] < 0.53
    late = ramp.speeds > 1700.0
    whirl = ramp.subsynchronous_ratio[late] * ramp.speeds[late]
    assert np.all(ramp.subsynchronous_ratio[late] < 0.43)  # no longer half the speed
    assert_allclose(whirl, pinned, rtol=0.03)  # locked onto the bending mode


@pytest.mark.parametrize("speed", [1e-6, 400.0])
def test_linear_supports_through_the_whole_pipeline_against_ross(speed: float) -> None:
    """The two-disc rotor of ROSS's check as a case on two linear bearings: its statics,
    the structure's Jacobian and ``modes`` give ROSS's frequencies (at 1e-6 rad/s the
    gyroscopic moments are below the comparison's digits)."""
    rig = ShaftSection(length=1.5, outer_diameter=0.05, elements=6, **STEEL)
    discs = (Disc(node=2, mass=32.59, diametral_inertia=0.178, polar_inertia=0.329),
             Disc(node=4, mass=32.59, diametral_inertia=0.178, polar_inertia=0.329))
    support = {"model": "linear", "kyy": 1e6, "kzz": 0.8e6}
    case = Case(rotor=Rotor(model="beam", retained_modes=0), shafts=(rig,), discs=discs,
                bearings=(Bearing(node=0, **support), Bearing(node=6, **support)))
    found = modes(case, speed).natural_frequencies[:6]
    assert_allclose(found, ROSS_TWO_DISCS[0.0 if speed < 1.0 else 400.0], rtol=1e-9)
    weight, _m = _weight(case)
    eq = find_equilibrium(case, speed)
    assert_allclose([b["load"][1] for b in eq.bearings], [-weight / 2] * 2, rtol=1e-12)
    assert eq.bearings[0]["model"] == "linear"


def test_the_linear_analyses_leave_the_discs_unbalance_out() -> None:
    """Modes and the Hopf point are the balanced rotor's: under a PD law the films would
    otherwise be linearised at the acceleration the discs' unbalance gives at t = 0."""
    case = BEAM_ROTORS["beam-three-bearings"].with_control(Controller.pd(4.0, 2e-4))
    assert any(d.unbalance_eccentricity for d in case.discs)
    assert_allclose(modes(case, 800.0).eigenvalues, modes(case.balanced(), 800.0).eigenvalues,
                    rtol=0, atol=0)
    assert (hopf_point(case).first_lyapunov_coefficient
            == hopf_point(case.balanced()).first_lyapunov_coefficient)


def test_each_bearing_under_its_own_law() -> None:
    """The case's law given to every bearing as its own is the case's law, exactly; an
    actuator under one bearing only puts the threshold between none and both; the
    command line's law leaves a bearing's own alone."""
    base, pd = beam_case(), Controller.pd(4.0, 2e-4)
    own = replace(base, bearings=tuple(replace(b, control=pd) for b in base.bearings))
    assert_allclose(modes(own, 800.0).eigenvalues, modes(base.with_control(pd), 800.0)
                    .eigenvalues, rtol=0, atol=0)
    one = BEAM_ROTORS["beam-one-actuator"]
    none, both = hopf_point(base).hopf_speed, hopf_point(own).hopf_speed
    assert none < hopf_point(one).hopf_speed < both
    assert hopf_point(one.with_control(pd)).hopf_speed == pytest.approx(both, rel=1e-12)
    eq = find_equilibrium(one, 800.0)
    assert eq.bearings[0]["control"]["law"] == "none"
    assert eq.bearings[1]["control"] == pd.as_dict()
    q = np.asarray(eq.bearings[1]["journal_position"])
    assert_allclose(eq.bearings[1]["shell_position"], -4.0 * q, rtol=1e-15)
    assert_allclose(eq.bearings[1]["relative_position"], 5.0 * q, rtol=1e-15)


# ----------------------------------------------------------------------------------------
# the rigid rotor that tilts


def test_a_symmetric_tilting_rotor_is_the_papers_rotor() -> None:
    """Its cylindrical whirl is the paper's rotor exactly: the same equilibrium, Hopf
    speed, modes among its own, transient and Floquet multipliers among its own."""
    case, paper = TILTING_ROTORS["tilting-symmetric"], paper_case()
    assert hopf_point(case).hopf_speed == pytest.approx(hopf_point(paper).hopf_speed,
                                                        rel=1e-12)
    eq, eq_p = find_equilibrium(case, 500.0), find_equilibrium(paper, 500.0)
    for state in eq.bearings:
        assert_allclose(state["journal_position"], eq_p.journal_position, rtol=1e-12)
    own = modes(case, 733.0).natural_frequencies
    for f in modes(paper, 733.0).natural_frequencies:
        assert np.min(np.abs(own - f)) < 1e-9 * f
    sim, sim_p = simulate(case, 733.0, t_end=0.2), simulate(paper, 733.0, t_end=0.2)
    assert np.abs(sim.journal_position - sim_p.journal_position).max() < 1e-7 * 40.5e-6
    mu = np.asarray(floquet(case, 500.0).multipliers)
    for m in np.asarray(floquet(paper, 500.0).multipliers):
        if abs(m) > 1e-6:
            assert np.min(np.abs(mu - m)) < 1e-7


@pytest.mark.slow
def test_a_symmetric_tilting_rotor_in_reynolds_films_is_the_papers_rotor_in_them() -> None:
    """The Reynolds condition's film is not affine in the velocity: the structure solves
    its journals' accelerations by Newton (``systems/structure.py``), the paper's rigid
    rotor by its own one-journal Newton (``systems/rigid.py``), written apart. On the
    symmetric tilting rotor the two agree: transients under no law, P and PD to 1e-9 c
    (the integrators' tolerance, 1e-7, on different state vectors), Floquet multipliers
    to 1e-7 (the shootings' 1e-9 tolerance times 100 for their different variational
    systems), the Hopf speed to 1e-10."""
    film = replace(Bearing(), model="finite", cavitation="reynolds")
    paper = replace(paper_case(), bearing=film)
    tilting = replace(TILTING_ROTORS["tilting-symmetric"],
                      bearings=tuple(replace(film, position=b.position)
                                     for b in TILTING_ROTORS["tilting-symmetric"].bearings))
    c = film.radial_clearance
    for law in LAWS.values():
        a = simulate(paper.with_control(law), 733.0, t_end=0.05)
        b = simulate(tilting.with_control(law), 733.0, t_end=0.05)
        assert a.status == b.status == "ok"
        assert np.abs(a.journal_position - b.journal_position).max() < 1e-9 * c
    for law in (LAWS["none"], LAWS["pd"]):
        mu = np.asarray(floquet(tilting.with_control(law), 500.0).multipliers)
        for m in np.asarray(floquet(paper.with_control(law), 500.0).multipliers):
            if abs(m) > 1e-6:
                assert np.min(np.abs(mu - m)) < 1e-7
    assert hopf_point(tilting).hopf_speed == pytest.approx(hopf_point(paper).hopf_speed,
                                                           rel=1e-10)


def test_an_offset_centre_of_mass_loads_the_nearer_bearing_more() -> None:
    case = TILTING_ROTORS["tilting-offset"]
    eq = find_equilibrium(case, 600.0)
    w = 0.78 * case.gravity
    loads = [state["load"][1] for state in eq.bearings]
    assert_allclose(loads, [-w * 0.08 / 0.12, -w * 0.04 / 0.12], rtol=1e-11)
    assert system_for(case).stations == (("bearing 1", 0), ("centre of mass", 1),
                                         ("bearing 2", 2))
    # the heavier-loaded bearing's film is stiffer: a threshold above the paper's
    assert hopf_point(case).hopf_speed != pytest.approx(hopf_point(paper_case()).hopf_speed,
                                                        rel=1e-3)


_TILT = '[rotor]\ndiametral_inertia = "0.0014 kg*m^2"\n'


@pytest.mark.parametrize(("text", "message"), [
    (_TILT + '[[bearing]]\nposition = "-60 mm"\n', "needs exactly two bearings, got 1"),
    (_TILT + '[[bearing]]\nposition = "-60 mm"\n[[bearing]]\n', "bearing[1].position is "
     "missing"),
    ('[[bearing]]\nposition = "-60 mm"\n[[bearing]]\nposition = "60 mm"\n',
     "give rotor.diametral_inertia"),
    (_TILT + '[[bearing]]\nposition = "6 cm"\n[[bearing]]\nposition = "60 mm"\n',
     "both at position 0.06 m"),
    (_TILT + '[[bearing]]\nnode = 0\n[[bearing]]\nnode = 3\n', "bearing[0].node needs "
     "rotor.model = 'beam'"),
    (_TILT + '[[bearing]]\nposition = "-60 kg"\n[[bearing]]\nposition = "60 mm"\n',
     "bearing[0].position"),
])
def test_bad_tilting_input_is_one_line_and_exit_2(case_file_error, text: str,  # type: ignore[no-untyped-def]
                                                  message: str) -> None:
    assert message in case_file_error(text)


def test_a_tilting_case_file_reads_back_and_runs(tmp_path: Path) -> None:
    case = TILTING_ROTORS["tilting-offset"]
    (tmp_path / "rotor.toml").write_text(case_to_toml(case))
    assert case_from_dict(tomllib.loads((tmp_path / "rotor.toml").read_text())) == case
    run = _oilwhirl("equilibrium", "--speed", "600", "--case", "rotor.toml", "--json",
                    cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    out = json.loads(run.stdout)
    assert [b["position"] for b in out["bearings"]] == [-0.04, 0.08]


# ----------------------------------------------------------------------------------------
# the case file and the command line


def test_the_beam_example_reads_back_from_its_template() -> None:
    case = beam_case()
    assert case_from_dict(tomllib.loads(case_to_toml(case)), source="beam.toml") == replace(
        case, name=case.name)
    for name in ("beam-three-bearings", "beam-one-actuator", "beam-overhung"):
        other = BEAM_ROTORS[name]
        assert case_from_dict(tomllib.loads(case_to_toml(other))) == other


def test_paths_reach_each_part() -> None:
    case = BEAM_ROTORS["beam-three-bearings"]
    assert case.replace_path("shaft[1].inner_diameter", "10 mm").shafts[1].inner_diameter == 0.01
    assert case.replace_path("bearing[2].viscosity", 0.02).bearings[2].viscosity == 0.02
    assert case.replace_path("bearing.viscosity", 0.02).bearings[0].viscosity == 0.02
    assert case.replace_path("disc[1].mass", "2 kg").discs[1].mass == 2.0
    assert case.get_path("shaft[2].elements") == 3
    with pytest.raises(InputError, match="has 3 shaft table"):
        case.replace_path("shaft[3].length", 0.1)
    with pytest.raises(InputError, match="say which shaft table"):
        case.replace_path("shaft.length", 0.1)


def _oilwhirl(*argv: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "oilwhirl", *argv], cwd=cwd, text=True,
                          capture_output=True, timeout=300, check=False)


def test_a_user_writes_the_beam_example_and_reads_its_statics(tmp_path: Path) -> None:
    made = _oilwhirl("init", "--rotor", "beam", "rotor.toml", cwd=tmp_path)
    assert made.returncode == 0, made.stderr
    run = _oilwhirl("equilibrium", "--speed", "600", "--case", "rotor.toml", "--json",
                    cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    out = json.loads(run.stdout)
    assert [b["node"] for b in out["bearings"]] == [0, 10]
    weight, _m = _weight(beam_case())
    assert sum(b["load"][1] for b in out["bearings"]) == pytest.approx(-weight, rel=1e-12)
    table = _oilwhirl("modes", "--speed", "600", "--case", "rotor.toml", "--json",
                      cwd=tmp_path)
    assert table.returncode == 0, table.stderr
    shapes = json.loads(table.stdout)["mode_shapes"][0]
    assert "disc 1 (node 5)" in shapes
    assert "bearing 2 (node 10)" in shapes
    sim = _oilwhirl("simulate", "--speed", "600", "--t-end", "0.02", "--case", "rotor.toml",
                    "--out", "run.csv", cwd=tmp_path)
    assert sim.returncode == 0, sim.stderr
    meta = json.loads((tmp_path / "run.csv.json").read_text())
    assert meta["bearings"] == ["bearing 1 (node 0)", "bearing 2 (node 10)"]
    assert meta["stations"][5] == "disc 1 (node 5)"
    header = (tmp_path / "run.csv").read_text().split("\n", 1)[0].split(",")
    assert header[:2] == ["t [s]", "journal_y [m]"]  # the old columns keep their places
    assert list(meta["columns"]) == [h.split(" [")[0] for h in header]
    for name in ("station5_z [m]", "bearing2_film_force_z [N]", "bearing2_shell_vy [m/s]",
                 "bearing1_eccentricity_ratio [1]"):
        assert name in header
    data = np.loadtxt(tmp_path / "run.csv", delimiter=",", skiprows=1)
    col = {h.split(" [")[0]: data[:, k] for k, h in enumerate(header)}
    # the first bearing's columns are the old single-bearing ones
    assert_allclose(col["bearing1_film_force_y"], col["film_force_y"], rtol=1e-12)
    # the run starts at the static equilibrium, where the films carry the weight
    weight, _m = _weight(beam_case())
    carried = col["bearing1_film_force_z"] + col["bearing2_film_force_z"]
    assert carried[0] == pytest.approx(weight, rel=1e-8)


_SHAFT = '[[shaft]]\nlength = "0.4 m"\nouter_diameter = "25 mm"\nelements = 4\n'
_DISC = '[[disc]]\nnode = 2\nmass = "2 kg"\n'


def _bearing_tables(*nodes: int) -> str:
    return "".join(f"[[bearing]]\nnode = {n}\n" for n in nodes)


@pytest.mark.parametrize(("text", "message"), [
    (_SHAFT + _DISC + _bearing_tables(0, 7), "bearing[1].node = 7 does not exist: the shaft "
     "has nodes 0 to 4"),
    (_SHAFT + '[[disc]]\nnode = 9\nmass = "2 kg"\n' + _bearing_tables(0, 4),
     "disc[0].node = 9 does not exist"),
    (_SHAFT + _bearing_tables(2, 2), "bearing[0] and bearing[1] are both at node 2"),
    (_SHAFT + _bearing_tables(0), "at least two [[bearing]] tables"),
    ('[[shaft]]\nlength = "0.4 m"\nelements = 1\n' + _bearing_tables(0, 1),
     "at least 2 elements"),
    ('[[shaft]]\nlength = "-0.4 m"\n' + _bearing_tables(0, 1),
     "shaft[0].length must be a positive"),
    ('[[shaft]]\nlength = "0.4 m"\nelements = 0\n' + _bearing_tables(0, 1),
     "shaft[0].elements must be a whole number >= 1"),
    ('[shaft]\nlength = "0.4 m"\n' + _bearing_tables(0, 1), "written [[shaft]]"),
    (_SHAFT + '[[bearing]]\nnode = 0\nnod = 3\n' + _bearing_tables(4),
     "unknown key in rotor.toml [bearing[0]]: 'nod'"),
    (_SHAFT + _bearing_tables(0) + '[[bearing]]\n', "bearing[1].node is missing"),
    (_SHAFT + '[[disc]]\nnode = 2\nmass = "2 m"\n' + _bearing_tables(0, 4), "disc[0].mass"),
    (_SHAFT + '[[bearing]]\nnode = 0\nmodel = "linear"\n' + _bearing_tables(4),
     "needs its stiffness or damping"),
    (_SHAFT + '[[bearing]]\nnode = 0\nkyy = "1 MN/m"\n' + _bearing_tables(4),
     "bearing[0].kyy ... czz need model = 'linear'"),
    (_SHAFT + '[[bearing]]\nnode = 0\nmodel = "linear"\nkyy = "1 MN/m"\nlaw = "p"\n'
     'kp = 2\n' + _bearing_tables(4), "a linear bearing has no shell to move"),
    (_SHAFT + '[[bearing]]\nnode = 0\nkyy = "1 MN/s"\n' + _bearing_tables(4),
     "bearing[0].kyy"),
])
def test_bad_beam_input_is_one_line_and_exit_2(case_file_error, text: str, message: str) -> None:  # type: ignore[no-untyped-def]
    assert message in case_file_error('[rotor]\nmodel = "beam"\n' + text)
