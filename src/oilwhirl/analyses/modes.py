"""Modes of the linearised rotor at one speed, for every rotor model.

The state matrix is the Jacobian of the system's own equations of motion
(:mod:`oilwhirl.systems`) at its static equilibrium, so this analysis needs nothing of a
rotor model but its :class:`~oilwhirl.systems.protocol.RotorSystem`: on the paper's rigid
rotor it equals the closed form of eqs. (16)-(21) (:mod:`oilwhirl.analyses.linear`; the
tests check it), on a Jeffcott rotor it holds the shaft's bending too.

The damped natural frequencies are ``Im(lambda) > 0``, the logarithmic decrement of a
mode ``-2 pi Re(lambda) / Im(lambda)``, and a mode whirls forward when its orbit at the
station that moves most turns in the sense of rotation (y towards z): with complex
amplitudes ``(Y, Z)``, when ``Im(Y conj(Z)) > 0``.

References
----------
.. [1] M. I. Friswell et al., *Dynamics of Rotating Machines*, CUP 2010, Sections 3.6
   (forward and backward whirl) and 5.5.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from oilwhirl.analyses.equilibrium import find_equilibrium
from oilwhirl.errors import ContactError
from oilwhirl.model.case import Case, Controller
from oilwhirl.results.modes import ModalAnalysis
from oilwhirl.results.statics import Equilibrium
from oilwhirl.systems.rigid import system_for

__all__ = ["ModalAnalysis", "modes", "system_state_matrix"]

REAL_TOLERANCE = 1e-4
"""An eigenvalue with |Im| <= this times its modulus does not oscillate (damping ratio
above 1 - 5e-9): under a PD law the actuator's pole -(1 + kp)/kd is double, and rounding
splits it into a "pair" with |Im| about sqrt(machine epsilon times the state matrix's
norm), 1e-6 of its modulus on the paper's rotor, which is no mode."""


def system_state_matrix(case: Case, speed: float, *, control: Controller | None = None,
                        equilibrium: Equilibrium | None = None) -> np.ndarray:
    """The state matrix (n x n) of the case's rotor about its static equilibrium at
    ``speed`` (rad/s): the Jacobian of its equations of motion there."""
    case = case if control is None else case.with_control(control)
    eq = equilibrium if equilibrium is not None else find_equilibrium(case, speed)
    # balanced: the unbalance force does not enter the state matrix, but at t = 0 it
    # would accelerate the journal, and under PD the film would be linearised at that
    # acceleration's relative velocity instead of at rest
    system = system_for(replace(case, rotor=replace(case.rotor, unbalance_eccentricity=0.0)))
    x = system.static_state(eq.journal_position)
    y = np.ascontiguousarray(np.r_[x, np.zeros_like(x)])
    n = y.size
    jac, dfdt = np.empty((n, n)), np.empty(n)
    if system.equations().jacobian(0.0, y, system.parameters(speed), jac, dfdt) != 0:
        raise ContactError(f"the static equilibrium at {speed:g} rad/s touches the shell")
    return jac


def modes(case: Case, speed: float, *, control: Controller | None = None) -> ModalAnalysis:
    """Damped natural frequencies, log decrements, whirl directions and mode shapes of
    the linearised rotor at ``speed`` (rad/s).

    Examples
    --------
    >>> from oilwhirl import modes, paper_case
    >>> ma = modes(paper_case(), 733.0)
    >>> round(float(ma.natural_frequencies[0]), 1), ma.whirl_directions[0]
    (368.7, 'forward')
    """
    case = case if control is None else case.with_control(control)
    system = system_for(case)
    a = system_state_matrix(case, speed)
    lam, vectors = np.linalg.eig(a)
    order = np.argsort(-lam.real, kind="stable")
    lam, vectors = lam[order], vectors[:, order]
    oscillating = lam.imag > REAL_TOLERANCE * np.abs(lam)
    real = np.abs(lam.imag) <= REAL_TOLERANCE * np.abs(lam)
    picked = np.flatnonzero(oscillating)
    picked = picked[np.argsort(lam[picked].imag, kind="stable")]
    names = tuple(name for name, _index in system.stations)
    rows = np.array([[index, index + 1] for _name, index in system.stations])
    shapes = np.empty((picked.size, len(names), 2), dtype=complex)
    directions = []
    for k, j in enumerate(picked):
        shape = vectors[rows, j]  # (stations, 2): (Y, Z) at each station
        size = np.sqrt(np.sum(np.abs(shape) ** 2, axis=1))
        top = int(np.argmax(size))
        y_top = shape[top, 0]
        phase = y_top / abs(y_top) if abs(y_top) > 0 else shape[top, 1] / abs(shape[top, 1])
        shapes[k] = shape / (size[top] * phase)
        turn = (shape[top, 0] * np.conj(shape[top, 1])).imag
        directions.append("forward" if turn > 0 else "backward")
    sigma, omega = lam[picked].real, lam[picked].imag
    return ModalAnalysis(case=case, speed=float(speed), eigenvalues=lam,
                         natural_frequencies=omega, real_parts=sigma,
                         log_decrements=-2.0 * np.pi * sigma / omega,
                         damping_ratios=-sigma / np.abs(lam[picked]),
                         whirl_directions=tuple(directions), stations=names,
                         mode_shapes=shapes, overdamped=np.sort(lam[real].real))
