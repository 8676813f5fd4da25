"""Static equilibrium of a beam rotor in several bearings, by Newton-Raphson.

The weight ``f_g`` (:attr:`oilwhirl.systems.beam.BeamRotor.static_force`) is carried by
the shaft's stiffness and the films: with ``d_i = (1 + kp) q_i`` the film of bearing
``i`` at rest pushes back with ``f_i(d_i)`` (eq. 14 for each bearing), so::

    R(x) = K x + sum_i U_i f_i((1 + kp) U_i' x) - f_g = 0,
    dR/dx = K + (1 + kp) sum_i U_i K_i U_i'

The start needs no guess. On rigid supports the bearings' reactions follow from a linear
solve of ``[[K, U], [U', 0]]``; each film's own equilibrium under its reaction
(:func:`oilwhirl.analyses.equilibrium.film_equilibrium`) places its journal, and the
same solve with those journal positions places the shaft. For two bearings the rotor is
statically determinate and that start is the answer; with more, Newton moves the loads
between the films until the shaft and the films agree.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from oilwhirl.errors import EquilibriumError
from oilwhirl.films.force import film_scale, shell_force_jacobian
from oilwhirl.model.case import Case
from oilwhirl.results.statics import Equilibrium
from oilwhirl.results.status import Status

__all__ = ["beam_equilibrium"]

_EPS_MAX = 1.0 - 1e-12


def _saddle(k: np.ndarray, selection: np.ndarray, force: np.ndarray,
            positions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(x, r)`` with ``K x + U r = force`` and ``U' x = positions``."""
    n, m = k.shape[0], selection.shape[1]
    a = np.block([[k, selection], [selection.T, np.zeros((m, m))]])
    sol = np.linalg.solve(a, np.r_[force, positions])
    return sol[:n], sol[n:]


def _attitude(d: np.ndarray, load: np.ndarray) -> float | None:
    if not np.hypot(*load) > 0.0:
        return None
    ang = math.atan2(d[1], d[0]) - math.atan2(load[1], load[0])
    return math.degrees((ang + math.pi) % (2 * math.pi) - math.pi)


def beam_equilibrium(case: Case, speed: float, *, rtol: float = 1e-13,
                     max_iterations: int = 50) -> Equilibrium:
    """The static equilibrium of a beam rotor at ``speed`` (rad/s) under its case's law.

    Raises
    ------
    EquilibriumError
        A film cannot carry its load, or Newton does not converge (with the residual).
    """
    from oilwhirl.analyses.equilibrium import film_equilibrium  # noqa: PLC0415
    from oilwhirl.systems.rigid import system_for  # noqa: PLC0415

    rotor: Any = system_for(case)
    bm = rotor.model
    n = bm.size
    journals = [j for _i, j, _b, _law in rotor.films]  # the films'; linear supports are in K
    gains = [1.0 + law.kp for _i, _j, _b, law in rotor.films]  # eq. (15): d = (1 + kp) q
    selection = np.zeros((n, 2 * len(journals)))
    for i, j in enumerate(journals):
        selection[j, 2 * i] = selection[j + 1, 2 * i + 1] = 1.0
    k, f_g = bm.stiffness + rotor.supports[0], rotor.static_force
    films = [film_scale(b) for _i, _j, b, _law in rotor.films]
    _x, reactions = _saddle(k, selection, f_g, np.zeros(2 * len(journals)))
    d = np.array([film_equilibrium(b, reactions[2 * i:2 * i + 2], speed)
                  for i, (_k, _j, b, _law) in enumerate(rotor.films)]).reshape(-1, 2)
    x, _r = _saddle(k, selection, f_g, (d / np.array(gains).reshape(-1, 1)).ravel())
    x, iterations, residual = _newton(k, f_g, x, list(zip(journals, gains, films, strict=True)),
                                      speed, rtol, max_iterations)
    states = _bearing_states(rotor, x, bm.stiffness @ x - f_g)
    films_states = [s for s in states if "eccentricity_ratio" in s]
    if not films_states:  # linear supports only: the first journal, no film
        q0 = np.array(states[0]["journal_position"])
        return Equilibrium(case=case, speed=speed, journal_position=q0,
                           shell_position=np.zeros(2), relative_position=q0.copy(),
                           eccentricity_ratio=0.0, attitude_angle_deg=None,
                           iterations=iterations, residual=residual, static_positions=x,
                           bearings=tuple(states))
    first = films_states[0]
    q0 = np.array(first["journal_position"])
    eps_all = [s["eccentricity_ratio"] for s in films_states]
    if max(eps_all) >= 1.0:  # pragma: no cover - the damped steps stay inside
        raise EquilibriumError("a journal touches its shell", status=Status.CONTACT)
    return Equilibrium(case=case, speed=speed, journal_position=q0,
                       shell_position=np.array(first["shell_position"]),
                       relative_position=np.array(first["relative_position"]),
                       eccentricity_ratio=float(first["eccentricity_ratio"]),
                       attitude_angle_deg=first["attitude_angle_deg"],
                       iterations=iterations, residual=residual, static_positions=x,
                       bearings=tuple(states))


def _newton(k: np.ndarray, f_g: np.ndarray, x: np.ndarray, films: list[tuple[int, float, Any]],
            speed: float, rtol: float, max_iterations: int) -> tuple[np.ndarray, int, float]:
    """Newton on ``K x + sum_i f_i((1 + kp_i) x_i) = f_g`` from ``x``, its steps halved
    while a film would leave its clearance; ``films`` holds each film's journal
    coordinate, gain ``1 + kp`` and (K, c, film block). Returns x, the iterations and
    the force residual (N)."""
    scale = max(float(np.linalg.norm(f_g)), 1e-300)
    residual = math.inf
    for iterations in range(max_iterations + 1):
        r = k @ x - f_g
        jac = k.copy()
        for j, g, (k0, c, film) in films:
            fy, fz, kf, _b = shell_force_jacobian(g * x[j], g * x[j + 1], 0.0, 0.0,
                                                   speed, k0, c, film, 0)
            r[j] += fy
            r[j + 1] += fz
            jac[j:j + 2, j:j + 2] += g * kf
        residual = float(np.linalg.norm(r))
        # the shaft's elastic forces cancel each other to the weight: their own size
        # sets how small the residual can get in floating point
        if residual <= rtol * (scale + float(np.linalg.norm(np.abs(k) @ np.abs(x)))):
            return x, iterations, residual
        step = np.linalg.solve(jac, r)
        lam = 1.0
        while lam > 1e-12 and any(np.hypot(*(g * (x - lam * step)[j:j + 2])) >= _EPS_MAX * c
                                  for j, g, (_k0, c, _f) in films):
            lam *= 0.5
        if np.linalg.norm(lam * step) <= 8 * np.finfo(float).eps * np.linalg.norm(x):
            return x, iterations, residual  # converged to round-off
        x = x - lam * step
    raise EquilibriumError(
        f"Newton-Raphson did not converge at {speed:g} rad/s in {max_iterations} "
        f"iterations (force residual {residual:.3g} N)", partial=x, residual=residual)


def _bearing_states(rotor: Any, x: np.ndarray, shaft: np.ndarray) -> list[dict[str, Any]]:
    """Each bearing's static state at the coordinates ``x``: journal, shell, relative
    position, e/c, attitude and load (what the shaft puts on it, ``-shaft``)."""
    states = []
    for i, (j, b, law) in enumerate(zip(rotor.journals, rotor.bearings, rotor.laws,
                                        strict=True)):
        q = x[j:j + 2].copy()
        load = -shaft[j:j + 2]
        if not b.is_film:
            states.append({"bearing": i, "node": b.node, "position": b.position,
                           **b.film_description(), "journal_position": q.tolist(),
                           "load": load.tolist()})
            continue
        rel = (1.0 + law.kp) * q
        states.append({"bearing": i, "node": b.node, "position": b.position,
                       **b.film_description(), "journal_position": q.tolist(),
                       "shell_position": (-law.kp * q + 0.0).tolist(),
                       "relative_position": rel.tolist(), "control": law.as_dict(),
                       "eccentricity_ratio": float(np.hypot(*rel) / b.radial_clearance),
                       "attitude_angle_deg": _attitude(rel, load),
                       "load": load.tolist()})
    return states
