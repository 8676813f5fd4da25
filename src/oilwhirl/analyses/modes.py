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

import math

import numpy as np

from oilwhirl.analyses.linear import system_state_matrix
from oilwhirl.errors import InputError
from oilwhirl.model.case import Case, Controller
from oilwhirl.results.modes import CampbellDiagram, ModalAnalysis
from oilwhirl.solvers.roots import brentq
from oilwhirl.systems.rigid import system_for

__all__ = ["CampbellDiagram", "ModalAnalysis", "campbell", "modes"]

REAL_TOLERANCE = 1e-4
"""An eigenvalue with |Im| <= this times its modulus does not oscillate (damping ratio
above 1 - 5e-9): under a PD law the actuator's pole -(1 + kp)/kd is double, and rounding
splits it into a "pair" with |Im| about sqrt(machine epsilon times the state matrix's
norm), 1e-6 of its modulus on the paper's rotor, which is no mode."""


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
    half = vectors.shape[0] // 2
    shapes = np.empty((picked.size, len(names), 2), dtype=complex)
    directions = []
    for k, j in enumerate(picked):
        shape = system.station_motion(vectors[:half, j])  # (stations, 2): (Y, Z) at each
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
                         mode_shapes=shapes, overdamped=np.sort(lam[real].real),
                         axial_positions=getattr(system, "axial_positions", None))


def _tracks(found: list[ModalAnalysis]) -> np.ndarray:
    """The oscillating eigenvalues of each speed in columns that follow one mode each
    (an optimal assignment to the previous speed's, by distance in the complex plane,
    so that modes whose frequencies cross keep their columns); NaN where a mode is not
    there (a real pair not yet merged). Columns in the order of their first frequency."""
    from scipy.optimize import linear_sum_assignment  # noqa: PLC0415

    columns: list[list[complex]] = []
    last: list[complex] = []
    n = len(found)
    for i, ma in enumerate(found):
        lam = ma.real_parts + 1j * ma.natural_frequencies
        taken = np.zeros(lam.size, dtype=bool)
        if last and lam.size:
            cost = np.abs(np.asarray(last)[:, None] - lam[None, :])
            rows, cols = linear_sum_assignment(cost)
            for r, c in zip(rows, cols, strict=True):
                columns[r][i] = lam[c]
                last[r] = lam[c]
                taken[c] = True
        for c in np.flatnonzero(~taken):
            columns.append([complex(np.nan, np.nan)] * n)
            columns[-1][i] = lam[c]
            last.append(lam[c])
    if not columns:
        return np.zeros((n, 0), dtype=complex)
    out = np.array(columns, dtype=complex).T
    first = [np.nan_to_num(out[np.flatnonzero(~np.isnan(out[:, k]))[0], k].imag)
             for k in range(out.shape[1])]
    return out[:, np.argsort(first, kind="stable")]


def campbell(case: Case, speeds: np.ndarray, *, control: Controller | None = None,
             xtol: float = 1e-6) -> CampbellDiagram:
    """The Campbell diagram over ``speeds`` (rad/s, increasing): each speed's
    :func:`modes`, followed from speed to speed, and the critical speeds where a
    forward mode crosses 1x, refined by Brent's method to ``xtol`` rad/s.

    Examples
    --------
    >>> import numpy as np
    >>> from oilwhirl import campbell, jeffcott_case
    >>> cd = campbell(jeffcott_case(), np.linspace(200.0, 2000.0, 19))
    >>> [round(s) for s, _mode in cd.critical_speeds]
    [1213]
    """
    case = case if control is None else case.with_control(control)
    speeds = np.asarray(speeds, dtype=float)
    if speeds.ndim != 1 or speeds.size < 2 or np.any(np.diff(speeds) <= 0):
        raise InputError("speeds must be an increasing 1-D grid of at least 2 speeds")
    found = [modes(case, float(w)) for w in speeds]
    lam = _tracks(found)
    whirl = np.full(lam.shape, "", dtype=object)
    for i, ma in enumerate(found):
        for column in np.flatnonzero(~np.isnan(lam[i])):
            nearest = np.abs(ma.real_parts + 1j * ma.natural_frequencies - lam[i, column])
            whirl[i, column] = ma.whirl_directions[int(np.argmin(nearest))]

    def excess(w: float, guess: complex) -> float:
        ma = modes(case, w)
        if not ma.natural_frequencies.size:
            return math.nan
        j = int(np.argmin(np.abs(ma.real_parts + 1j * ma.natural_frequencies - guess)))
        return float(ma.natural_frequencies[j] - w)

    critical: list[tuple[float, int]] = []
    for k in range(lam.shape[1]):
        g = lam[:, k].imag - speeds
        for step in np.flatnonzero((g[:-1] > 0) & (g[1:] <= 0)):
            if whirl[step, k] == whirl[step + 1, k] == "forward":
                guess = complex(0.5 * (lam[step, k] + lam[step + 1, k]))

                def crossing(w: float, z: complex = guess) -> float:
                    return excess(w, z)

                speed = brentq(crossing, float(speeds[step]), float(speeds[step + 1]),
                               xtol=xtol)
                critical.append((float(speed), k))
    return CampbellDiagram(case=case, speeds=speeds, natural_frequencies=lam.imag,
                           log_decrements=-2.0 * np.pi * lam.real / lam.imag,
                           whirl_directions=whirl, critical_speeds=tuple(sorted(critical)))
