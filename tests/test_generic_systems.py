"""The periodic analyses on a system that is not a rotor: the forced Duffing oscillator
``x'' + delta x' + alpha x + beta x^3 = F cos(omega t + phi)``, written on the system
protocol (issue 16, "proof that it is generic"), with a parametric stiffness
``- 2 q cos(omega t + phi) x`` for the damped Mathieu equation. The same ``floquet``,
``continue_periodic`` and ``stability_boundary`` that run the rotor run it, checked
against closed forms, an independent scipy integration and the harmonic-balance
frequency response.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any, ClassVar

import numpy as np
import pytest
from numba import njit
from numpy.testing import assert_allclose, assert_array_equal
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from oilwhirl import InputError, continue_periodic, floquet, stability_boundary
from oilwhirl.solvers.continuation import StepControl
from oilwhirl.solvers.variational import monodromy
from oilwhirl.systems.protocol import (
    GAP_SIGNATURE,
    JACOBIAN_SIGNATURE,
    RHS_SIGNATURE,
    RotorSystem,
    System,
)
from oilwhirl.systems.variational import augmented_size, variational_jacobian, variational_rhs

# Compiled without numba's disk cache: a cached kernel of a test module records the name
# pytest imported it under, and would not load under another.
# parameter vector: delta, alpha, beta, F, omega, phi0
_DELTA, _ALPHA, _BETA, _F, _OMEGA, _PHI0, _PUMP = range(7)
_N = 2


@njit(cache=False)
def _rhs(t, y, p, out):
    c = math.cos(p[_OMEGA] * t + p[_PHI0])
    out[0] = y[1]
    out[1] = (-p[_DELTA] * y[1] - (p[_ALPHA] - 2.0 * p[_PUMP] * c) * y[0]
              - p[_BETA] * y[0] ** 3 + p[_F] * c)
    return 0


@njit(cache=False)
def _jacobian(t, y, p, jac, dfdt):
    c, s = math.cos(p[_OMEGA] * t + p[_PHI0]), math.sin(p[_OMEGA] * t + p[_PHI0])
    jac[0, 0] = 0.0
    jac[0, 1] = 1.0
    jac[1, 0] = -(p[_ALPHA] - 2.0 * p[_PUMP] * c) - 3.0 * p[_BETA] * y[0] ** 2
    jac[1, 1] = -p[_DELTA]
    dfdt[0] = 0.0
    dfdt[1] = -(p[_F] + 2.0 * p[_PUMP] * y[0]) * p[_OMEGA] * s
    return 0


@njit(cache=False)
def _sensitivity(t, y, p, out):
    out[0] = 0.0
    out[1] = -(p[_F] + 2.0 * p[_PUMP] * y[0]) * t * math.sin(p[_OMEGA] * t + p[_PHI0])


@njit(cache=False)
def _sizes(p, out):
    w = max(abs(p[_OMEGA]), 1e-3)
    out[0] = 1.0
    out[1] = w
    return 1.0 / w


def _var_rhs(t, y, p, out):
    return variational_rhs(_rhs, _jacobian, _sensitivity, _N, t, y, p, out)


def _var_jacobian(t, y, p, jac, dfdt):
    return variational_jacobian(_jacobian, _sensitivity, _sizes, _N, t, y, p, jac, dfdt)


def _gap(y, p):
    return 0.0  # the whole plane is the domain


_COMPILED: dict[str, System] = {}


def _compiled(kind: str) -> System:
    if kind not in _COMPILED:
        gap = njit(GAP_SIGNATURE, cache=False)(_gap)
        if kind == "equations":
            _COMPILED[kind] = System("duffing", _N, njit(RHS_SIGNATURE, cache=False)(_rhs.py_func),
                                     njit(JACOBIAN_SIGNATURE, cache=False)(_jacobian.py_func), gap,
                                     second_order=True)
        else:
            jac = (njit(JACOBIAN_SIGNATURE, cache=False)(_var_jacobian)
                   if kind == "variational-jacobian" else None)
            _COMPILED[kind] = System("duffing-variational", augmented_size(_N),
                                     njit(RHS_SIGNATURE, cache=False)(_var_rhs), jac, gap,
                                     variational_of=_N)
    return _COMPILED[kind]


@dataclass(frozen=True)
class Duffing:
    """The forced Duffing oscillator as a system of the protocol."""

    delta: float
    alpha: float
    beta: float
    force: float
    pump: float = 0.0
    size: ClassVar[int] = _N
    name: ClassVar[str] = "duffing"

    def parameters(self, speed: float, *, acceleration: float = 0.0,
                   phase: float = 0.0) -> np.ndarray:
        return np.array([self.delta, self.alpha, self.beta, self.force, speed, phase,
                         self.pump])

    def replace_path(self, path: str, value: float) -> Duffing:
        """The oscillator at another value of one parameter (what a boundary varies)."""
        if path not in ("delta", "alpha", "beta", "force", "pump"):
            raise InputError(f"the Duffing oscillator has no parameter {path!r}")
        return replace(self, **{path: float(value)})

    def equations(self) -> System:
        return _compiled("equations")

    def variational(self, *, with_jacobian: bool) -> System:
        return _compiled("variational-jacobian" if with_jacobian else "variational")

    def state_scale(self, speed: float) -> np.ndarray:
        return np.array([1.0, speed])

    def error_control(self, speed: float, atol: float
                      ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return atol * self.state_scale(speed), np.zeros((0, _N)), np.zeros(0)

    def orbit_measures(self, states: np.ndarray) -> dict[str, Any]:
        return {"amplitude": float(0.5 * np.ptp(states[:, 0]))}

    def linear_amplitude(self, speed: float) -> complex:
        """X of the linear response x = Re(X e^(j omega t)) (beta = 0: exact)."""
        return self.force / (self.alpha - speed**2 + 1j * self.delta * speed)

    def periodic_start(self, speed: float, phase: float) -> np.ndarray:
        x = self.linear_amplitude(speed) * np.exp(1j * phase)
        return np.array([x.real, (1j * speed * x).real])


def _independent_monodromy(system: Duffing, speed: float, x0: np.ndarray) -> np.ndarray:
    """Phi(T) by scipy's DOP853 on the variational equations written again in numpy."""
    d, a, b, f = system.delta, system.alpha, system.beta, system.force

    def rhs(t: float, y: np.ndarray) -> np.ndarray:
        x, v = y[0], y[1]
        jac = np.array([[0.0, 1.0], [-a - 3 * b * x * x, -d]])
        phi = y[2:].reshape(2, 2)
        return np.r_[v, -d * v - a * x - b * x**3 + f * math.cos(speed * t),
                     (jac @ phi).ravel()]

    sol = solve_ivp(rhs, (0.0, 2 * math.pi / speed), np.r_[x0, 1.0, 0.0, 0.0, 1.0],
                    method="DOP853", rtol=1e-12, atol=1e-14)
    return sol.y[2:, -1].reshape(2, 2)


LINEAR = Duffing(delta=0.1, alpha=1.0, beta=0.0, force=0.2)
HARDENING = Duffing(delta=0.05, alpha=1.0, beta=0.1, force=0.1)


def test_the_oscillator_is_a_system_of_the_protocol() -> None:
    assert isinstance(HARDENING, RotorSystem)


@pytest.mark.parametrize("speed", [0.5, 1.0, 1.7])
def test_linear_oscillator_orbit_and_multipliers_are_the_closed_forms(speed: float) -> None:
    result = floquet(LINEAR, speed)
    x = LINEAR.linear_amplitude(speed)
    assert_allclose(result.initial_state, [x.real, (1j * speed * x).real], atol=1e-9)
    # the free oscillator's eigenvalues lambda^2 + delta lambda + alpha = 0, over T
    lam = np.roots([1.0, LINEAR.delta, LINEAR.alpha])
    expected = np.exp(lam * 2 * math.pi / speed)
    assert_allclose(np.sort_complex(result.multipliers), np.sort_complex(expected),
                    rtol=1e-8, atol=1e-10)
    assert result.case is None
    # sampled at 256 instants: half the peak-to-peak is low by at most 1 - cos(pi / 256)
    assert result.measures["amplitude"] <= abs(x) * (1 + 1e-9)
    assert result.measures["amplitude"] >= abs(x) * math.cos(math.pi / 256)


@pytest.mark.parametrize("speed", [0.9, 1.3])
def test_nonlinear_multipliers_match_scipy_and_liouville(speed: float) -> None:
    result = floquet(HARDENING, speed)
    period = 2 * math.pi / speed
    # Liouville: det Phi = exp(integral of tr J) = exp(-delta T), a closed form, to what
    # floquet's integration (rtol 1e-9 per step) holds over one period
    assert np.prod(result.multipliers).real == pytest.approx(
        math.exp(-HARDENING.delta * period), rel=2e-8)
    assert result.multiplier_check < 1e-7
    reference = np.linalg.eigvals(_independent_monodromy(HARDENING, speed,
                                                         result.initial_state))
    assert_allclose(np.sort_complex(result.multipliers), np.sort_complex(reference),
                    rtol=1e-6, atol=1e-9)


def _harmonic_balance_folds(system: Duffing) -> list[float]:
    """The folds of the first-order harmonic-balance frequency response
    A^2 [(alpha - w^2 + 3/4 beta A^2)^2 + (delta w)^2] = F^2 (Nayfeh & Mook,
    *Nonlinear Oscillations*, 1979, Sec. 4.1): where w^2 as a function of A^2 turns."""
    d, a, b, f = system.delta, system.alpha, system.beta, system.force

    def w2(amp2: float, sign: float) -> float:
        # solve (a - s + k)^2 + d^2 s = f^2/A^2 for s = w^2, k = 3/4 b A^2
        k = 0.75 * b * amp2
        bq = -(2 * (a + k) - d * d)
        cq = (a + k) ** 2 - f * f / amp2
        disc = bq * bq - 4 * cq
        return (-bq + sign * math.sqrt(disc)) / 2

    amp2 = np.linspace(0.05, 4.2, 40_000)
    folds = []
    for sign in (1.0, -1.0):
        values = []
        for x in amp2:
            try:
                values.append(w2(float(x), sign))
            except ValueError:
                values.append(math.nan)
        s = np.gradient(np.array(values), amp2)
        for i in np.flatnonzero(np.sign(s[:-1]) * np.sign(s[1:]) < 0):
            root = brentq(lambda x, sg=sign: (w2(x + 1e-7, sg) - w2(x - 1e-7, sg)),
                          amp2[i], amp2[i + 1])
            folds.append(math.sqrt(w2(root, sign)))
    return sorted(folds)


def test_continuation_finds_the_folds_of_the_frequency_response() -> None:
    branch = continue_periodic(HARDENING, 0.8, 1.8)
    folds = sorted(b.speed for b in branch.bifurcations if b.kind == "fold")
    hb = _harmonic_balance_folds(HARDENING)
    assert len(hb) == 2
    assert len(folds) == 2
    # first-order harmonic balance drops the third harmonic (relative size beta A^2 / 32,
    # about 1e-2 at A = 2); its frequencies are off by the square of that, about 1e-4
    assert_allclose(folds, hb, rtol=2e-3)
    # at each fold a multiplier is +1 and the product stays Liouville's exp(-delta T)
    for b in branch.bifurcations:
        assert b.multiplier == pytest.approx(1.0, abs=1e-3)
    # the branch turns at the folds: stable up to the first turn, unstable between the
    # turns (the middle branch, one multiplier above 1), stable after the second
    turns = np.flatnonzero(np.diff(np.sign(np.diff(branch.speeds))) != 0) + 1
    assert turns.size == 2
    first, second = turns
    assert branch.stable[:first - 1].all()
    assert not branch.stable[first + 1:second - 1].any()
    assert branch.stable[second + 2:].all()
    assert branch.status == "ok"


def test_a_branch_that_reaches_its_point_limit_says_so() -> None:
    branch = continue_periodic(HARDENING, 0.8, 1.8, max_points=5)
    assert branch.speeds.size == 5
    assert branch.status == "point_limit"
    assert branch.message.startswith("stopped after 5 points at ")


def test_the_step_grows_after_easy_corrections_and_shrinks_after_hard_ones() -> None:
    control = StepControl(step=0.02, max_step=0.05, min_step=1e-5, tol=1e-9)
    assert control.next(0.02, 2) == pytest.approx(0.03)
    assert control.next(0.04, 2) == 0.05  # capped
    assert control.next(0.02, 4) == 0.02
    assert control.next(0.02, 6) == pytest.approx(0.014)


def test_the_compact_variational_jacobian_is_the_full_ones_first_columns() -> None:
    """Rodas4 asks a variational system for its Jacobian's first n columns only; they
    are the whole matrix's, and the rest is J's diagonal blocks and zeros."""
    system = _compiled("variational-jacobian")
    p = HARDENING.parameters(1.3)
    rng = np.random.default_rng(3)
    y = rng.normal(size=augmented_size(_N))
    full, compact = np.empty((y.size, y.size)), np.empty((y.size, _N))
    dfdt_full, dfdt_compact = np.empty(y.size), np.empty(y.size)
    assert system.jacobian(0.4, y, p, full, dfdt_full) == 0
    assert system.jacobian(0.4, y, p, compact, dfdt_compact) == 0
    assert_array_equal(compact, full[:, :_N])
    assert_array_equal(dfdt_compact, dfdt_full)
    j = full[:_N, :_N]
    assert_array_equal(full[_N:_N + _N * _N, _N:_N + _N * _N], np.kron(j, np.eye(_N)))


def test_rodas4_monodromy_by_blocks_is_the_dp5_one() -> None:
    """The stiff integrator's monodromy (solved by blocks) against DOP853's in scipy."""
    speed = 1.3
    result = floquet(HARDENING, speed)
    v = monodromy(HARDENING, speed, result.initial_state, 2 * math.pi / speed, "rodas4",
                  1e-10, 1e-13)
    assert_allclose(v.phi, _independent_monodromy(HARDENING, speed, result.initial_state),
                    rtol=1e-7, atol=1e-8)


MATHIEU = Duffing(delta=0.1, alpha=1.0, beta=0.0, force=0.1)
"""The damped Mathieu equation ``x'' + 0.1 x' + (a - 2 q cos 2t) x = 0.1 cos 2t`` at
speed 2 (period pi), in the plane of a (alpha) and q (pump)."""


def _mathieu_multiplier(a: float, q: float) -> float:
    """The largest |multiplier| of the damped Mathieu equation over its period, by
    scipy's DOP853 on its fundamental matrix written again in numpy."""
    d = MATHIEU.delta

    def rhs(t: float, y: np.ndarray) -> np.ndarray:
        phi = y.reshape(2, 2)
        jac = np.array([[0.0, 1.0], [-(a - 2 * q * math.cos(2 * t)), -d]])
        return (jac @ phi).ravel()

    sol = solve_ivp(rhs, (0.0, math.pi), np.eye(2).ravel(), method="DOP853", rtol=1e-12,
                    atol=1e-14)
    return float(np.abs(np.linalg.eigvals(sol.y[:, -1].reshape(2, 2))).max())


def test_the_boundary_traces_the_first_mathieu_tongue() -> None:
    """stability_boundary on a system that is not a rotor (issue 16: "the same floquet,
    continuation, Hopf and boundary code"): the forced response's stability boundary in
    the (a, q) plane at speed 2 is the first instability tongue of the damped Mathieu
    equation around a = 1, one curve from the top edge round the tongue's tip and back,
    a period doubling (multiplier -1) all along. Every traced point lies on the boundary
    that scipy finds on its own (|mu| = 1 to 1e-6); the tongue's tip is at q = delta to
    3 % (first-order averaging: a pump of relative depth h = 2q destabilises at h = 4
    zeta, zeta = delta / 2; Nayfeh and Mook, *Nonlinear Oscillations*, 1979, Section
    5.2; observed 0.1013 on the traced points, which sit just above the tip); its edges
    at q = 0.5 lie inside the undamped tongue's, scipy.special.mathieu_b(1, q) and
    mathieu_a(1, q)."""
    from scipy.special import mathieu_a, mathieu_b  # noqa: PLC0415

    result = stability_boundary(MATHIEU, "alpha", "pump", (0.3, 1.6), (0.02, 0.5),
                                kinds=("forced",), speed=2.0)
    assert result.status == "ok", result.message
    (curve,) = result.curves
    assert curve.kind == "period_doubling"
    a, q = curve.points[:, 0], curve.points[:, 1]
    assert q.min() == pytest.approx(MATHIEU.delta, rel=0.03)
    for i in np.linspace(0, a.size - 1, 6).astype(int):
        assert _mathieu_multiplier(float(a[i]), float(q[i])) == pytest.approx(1.0, abs=1e-6)
    at_top = np.sort(a[np.abs(q - 0.5) < 1e-4])  # an end may overshoot the edge by a step
    assert at_top.size == 2
    assert mathieu_b(1, 0.5) < at_top[0] < at_top[1] < mathieu_a(1, 0.5)
    with pytest.raises(InputError, match="forced curve only"):
        stability_boundary(MATHIEU, "alpha", "pump", (0.5, 1.6), (0.02, 0.5),
                           kinds=("hopf",), speed=2.0)
    with pytest.raises(InputError, match="no parameter 'mass'"):
        stability_boundary(MATHIEU, "mass", "pump", (0.5, 1.6), (0.02, 0.5),
                           kinds=("forced",), speed=2.0)
