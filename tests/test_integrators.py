"""The compiled integrators on their own: order, closed forms, stiffness, scipy, contact."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
import scipy.linalg
from numba import njit
from numpy.testing import assert_allclose
from scipy.integrate import solve_ivp

from oilwhirl import Controller, find_equilibrium, paper_case
from oilwhirl.solvers.integrators import (
    CONTACT,
    DONE,
    N_STATS,
    S_ACCEPTED,
    S_CONTACT_REJECTS,
    S_NFEV,
    S_NJEV,
    S_REJECTED,
    integrate_chunk,
)
from oilwhirl.systems.protocol import GAP_SIGNATURE, JACOBIAN_SIGNATURE, RHS_SIGNATURE, System
from oilwhirl.systems.rigid import rotor_parameters, rotor_system

METHODS = ["dp5", "dop853", "rodas4"]
EXPLICIT = ["dp5", "dop853"]


# The verification problem y' = A y + b cos(W t), a system of the integrators' own kind:
# p = (n, W, A row by row, b).
@njit(RHS_SIGNATURE)
def _linear_rhs(t, y, p, out):  # type: ignore[no-untyped-def]
    n = int(p[0])
    cw = math.cos(p[1] * t)
    for i in range(n):
        s = p[2 + n * n + i] * cw
        for j in range(n):
            s += p[2 + i * n + j] * y[j]
        out[i] = s
    return 0


@njit(JACOBIAN_SIGNATURE)
def _linear_jacobian(t, y, p, jac, dfdt):  # type: ignore[no-untyped-def]
    n = int(p[0])
    sw = -p[1] * math.sin(p[1] * t)
    for i in range(n):
        for j in range(n):
            jac[i, j] = p[2 + i * n + j]
        dfdt[i] = p[2 + n * n + i] * sw
    return 0


@njit(GAP_SIGNATURE)
def _no_gap(y, p):  # type: ignore[no-untyped-def]
    return 0.0


LINEAR = System(name="linear", size=0, rhs=_linear_rhs, jacobian=_linear_jacobian,
                gap=_no_gap)


def linear_parameters(a, b, forcing_frequency):  # type: ignore[no-untyped-def]
    a = np.asarray(a, dtype=float)
    return np.concatenate([[float(a.shape[0]), forcing_frequency], a.ravel(),
                           np.asarray(b, float)])


ROTOR = rotor_system()


def run(kind, method, p, y0, t_end, *, rtol=1e-8, atol=1e-10, t_out=None, h0=0.0,
        hmax=math.inf, max_steps=10**7):  # type: ignore[no-untyped-def]
    n = len(y0)
    t_out = np.array([t_end]) if t_out is None else np.asarray(t_out, dtype=float)
    y_out = np.zeros((t_out.size, n))
    yp_out = np.zeros((t_out.size, n))
    stats = np.zeros(N_STATS, dtype=np.int64)
    status, t, y, _h, i_out, _ = integrate_chunk(
        kind, method, p, 0.0, np.asarray(y0, float), t_end, h0=h0, hmax=hmax, rtol=rtol,
        atol=np.full(n, atol), error_weights=np.zeros((0, n)), error_atol=np.zeros(0),
        t_out=t_out, y_out=y_out, yp_out=yp_out, i_out=0,
        step_t=np.zeros(0), step_y=np.zeros((0, n)), i_step=0, max_steps=max_steps,
        contact_ratio=1 - 1e-9, stats=stats)
    return status, t, y, y_out[:i_out], yp_out[:i_out], stats


# y' = A y + b cos(W t): a damped oscillator driven off resonance.
A_OSC = np.array([[0.0, 1.0], [-400.0, -2.0]])
B_OSC = np.array([0.0, 50.0])
W_OSC = 13.0
Y0_OSC = np.array([1.0, 0.0])


def closed_form(a, b, w, y0, t):  # type: ignore[no-untyped-def]
    """exp of the augmented autonomous system (y, cos W t, sin W t): exact solution."""
    n = a.shape[0]
    big = np.zeros((n + 2, n + 2))
    big[:n, :n] = a
    big[:n, n] = b
    big[n, n + 1] = -w
    big[n + 1, n] = w
    z0 = np.r_[y0, 1.0, 0.0]
    zs = np.array([scipy.linalg.expm(big * ti) @ z0 for ti in np.atleast_1d(t)])
    ys = zs[:, :n]
    dys = ys @ a.T + np.outer(zs[:, n], b)
    return ys, dys


@pytest.mark.parametrize(("method", "order"), [("dp5", 5), ("rodas4", 4)])
def test_observed_order_of_convergence(method, order) -> None:  # type: ignore[no-untyped-def]
    """Fixed steps h = T/N (tolerance made irrelevant): the error falls as h^order."""
    p = linear_parameters(A_OSC, B_OSC, W_OSC)
    t_end = 1.0
    exact = closed_form(A_OSC, B_OSC, W_OSC, Y0_OSC, t_end)[0][0]
    hs, errs = [], []
    for n in (100, 200, 400, 800):
        h = t_end / n
        status, _t, y, _yo, _yp, stats = run(LINEAR, method, p, Y0_OSC, t_end, rtol=1e3,
                                            atol=1e3, h0=h, hmax=h)
        assert status == DONE
        assert stats[S_ACCEPTED] in (n, n + 1)
        hs.append(h)
        errs.append(np.abs(y - exact).max())
    slope = np.polyfit(np.log(hs), np.log(errs), 1)[0]
    assert slope == pytest.approx(order, abs=0.25)


def test_dop853_is_of_order_8_on_the_rotor() -> None:
    """DOP853 in fixed steps h = T/N on the paper's (nonlinear) rotor under a PD law, 10 ms
    from a displaced start, against dp5 at rtol 1e-13: the error falls as h^8 (Hairer et
    al. I, Section II.10). On a linear problem it falls faster (as h^9 on the oscillator
    above: a linear problem meets fewer order conditions), so the order is checked here."""
    case = paper_case()
    w, c, law = 733.0, case.bearing.radial_clearance, Controller.pd(0.5, 0.05)
    q0 = find_equilibrium(case.with_control(law), w).journal_position
    y0 = np.r_[q0 + np.array([0.2 * c, 0.1 * c]) / (1 + law.kp), 0.0, 0.0]
    p = rotor_parameters(case, w, law)
    t_end = 0.01
    _s, _t, exact, *_ = run(ROTOR, "dp5", p, y0, t_end, rtol=1e-13, atol=1e-13 * c)
    hs, errs = [], []
    for n in (5, 7, 10, 14):
        h = t_end / n
        status, _t, y, _yo, _yp, stats = run(ROTOR, "dop853", p, y0, t_end, rtol=1e3,
                                            atol=1e3, h0=h, hmax=h)
        assert status == DONE
        assert stats[S_ACCEPTED] in (n, n + 1)
        hs.append(h)
        errs.append(np.abs(y[:2] - exact[:2]).max() / c)
    slope = np.polyfit(np.log(hs), np.log(errs), 1)[0]
    assert slope == pytest.approx(8.0, abs=0.3)


@pytest.mark.parametrize("method", METHODS)
def test_linear_closed_form_and_dense_output(method) -> None:  # type: ignore[no-untyped-def]
    """Adaptive run at rtol 1e-10 against the matrix exponential, at 500 output times
    (dense output) and their derivatives."""
    p = linear_parameters(A_OSC, B_OSC, W_OSC)
    t_out = np.linspace(0.0, 2.0, 501)
    status, _t, y, yo, ypo, stats = run(LINEAR, method, p, Y0_OSC, 2.0, rtol=1e-10,
                                        atol=1e-12, t_out=t_out)
    assert status == DONE
    ys, dys = closed_form(A_OSC, B_OSC, W_OSC, Y0_OSC, t_out)
    scale = np.abs(ys).max()
    assert np.abs(y - ys[-1]).max() < 1e-8 * scale
    assert np.abs(yo - ys).max() < 1e-7 * scale   # dense output between steps
    assert np.abs(ypo - dys).max() < 1e-5 * np.abs(dys).max()
    assert stats[S_NFEV] > 0
    assert (stats[S_NJEV] > 0) == (method == "rodas4")


def test_stiff_linear_system_favours_rodas4() -> None:
    """A decay of -1e6 1/s next to the oscillator: L-stable Rodas4 steps over it, DP5 is
    held to |h lambda| < 3.3 (Hairer & Wanner II, Section IV.2)."""
    a = np.zeros((3, 3))
    a[:2, :2] = A_OSC
    a[2, 2] = -1e6
    a[2, 0] = 1e3
    p = linear_parameters(a, np.r_[B_OSC, 0.0], W_OSC)
    y0 = np.array([1.0, 0.0, 0.5])
    exact = closed_form(a, np.r_[B_OSC, 0.0], W_OSC, y0, 1.0)[0][0]
    res = {m: run(LINEAR, m, p, y0, 1.0, rtol=1e-6, atol=1e-8) for m in METHODS}
    for _status, _t, y, *_rest in res.values():
        assert np.abs(y - exact).max() < 1e-4
    assert res["rodas4"][5][S_ACCEPTED] < 1000
    assert res["dp5"][5][S_ACCEPTED] > 3.3e5 * 0.9 / 3.3
    # DOP853's stability interval on the negative axis is about [-6, 0]
    assert res["dop853"][5][S_ACCEPTED] > 1e6 / 6.2 * 0.9


_SCIPY_REFERENCES: dict[tuple[str, str], np.ndarray] = {}


def _scipy_reference(law: Controller, scipy_method: str, y0: np.ndarray, t_out: np.ndarray,
                     rhs_of: Any) -> np.ndarray:
    """scipy's solution (rtol 1e-12) of the test below, solved once per law and method
    for the three integrators it is compared with (the start is the same for all)."""
    key = (repr(law), scipy_method)
    if key not in _SCIPY_REFERENCES:
        case = paper_case()
        c = case.bearing.radial_clearance
        ref = solve_ivp(rhs_of(case, 733.0, law.kp, law.kd), (0, t_out[-1]), y0,
                        method=scipy_method, rtol=1e-12, atol=1e-14 * c, t_eval=t_out)
        assert ref.success
        _SCIPY_REFERENCES[key] = ref.y
    return _SCIPY_REFERENCES[key]


@pytest.mark.parametrize(("law", "scipy_method"), [
    (Controller.none(), "DOP853"), (Controller.pd(5.0, 1.0), "Radau")])
@pytest.mark.parametrize("method", METHODS)
@pytest.mark.slow
def test_rotor_against_scipy(method, law, scipy_method, literal_rotor_rhs) -> None:  # type: ignore[no-untyped-def]
    """The paper's rotor at 733 rad/s, 0.04 s from a displaced start: oilwhirl's kernels at
    rtol 1e-10 against scipy (DOP853 / Radau, rtol 1e-12) on an independent right-hand side."""
    case = paper_case()
    w = 733.0
    c = case.bearing.radial_clearance
    offset = np.array([0.2 * c, 0.1 * c]) / (1 + law.kp)  # the film sees (1 + kp) q
    q0 = find_equilibrium(case.with_control(law), w).journal_position + offset
    y0 = np.r_[q0, 0.0, 0.0]
    t_out = np.linspace(0, 0.04, 41)
    p = rotor_parameters(case, w, law)
    status, _t, _y, yo, _yp, _stats = run(ROTOR, method, p, y0, 0.04, rtol=1e-10,
                                          atol=1e-10 * c, t_out=t_out)
    assert status == DONE
    ref = _scipy_reference(law, scipy_method, y0, t_out, literal_rotor_rhs)
    assert_allclose(yo[:, :2], ref[:2].T, rtol=0, atol=1e-6 * c)


def test_contact_stops_with_a_status_and_no_nan() -> None:
    """A start on (or beyond) the shell stops at once with a contact status."""
    case = paper_case()
    c = case.bearing.radial_clearance
    p = rotor_parameters(case, 733.0, Controller.none())
    for start in (1.0, 1.0 - 1e-10, 1.2):
        y0 = np.array([start * c, 0.0, 0.0, 0.0])
        for method in METHODS:
            status, t, y, _yo, _yp, _stats = run(ROTOR, method, p, y0, 0.01)
            assert status == CONTACT
            assert t == 0.0
            assert np.all(np.isfinite(y))


def test_trial_stages_on_the_shell_are_rejected_not_nan() -> None:
    """Driven at the shell at 10 m/s from eps = 0.99999, trial stages land beyond the shell:
    they are rejected and retried smaller; whatever the end, nothing is NaN."""
    case = paper_case()
    c = case.bearing.radial_clearance
    p = rotor_parameters(case, 733.0, Controller.none())
    y0 = np.array([0.99999 * c, 0.0, 10.0, 0.0])
    for method in METHODS:
        status, t, y, yo, _yp, stats = run(ROTOR, method, p, y0, 1e-3, max_steps=20_000,
                                           h0=1e-5, t_out=np.linspace(0, 1e-3, 11))
        assert status in (DONE, CONTACT, 3)
        assert np.all(np.isfinite(y))
        assert np.all(np.isfinite(yo))
        assert np.hypot(*y[:2]) < c
        assert 0 < t <= 1e-3
        assert stats[S_REJECTED] > 0
        if method in EXPLICIT:  # the explicit stages overshoot; Rodas4's implicit ones do not
            assert stats[S_CONTACT_REJECTS] > 0


def test_second_order_solve_of_rodas4_equals_a_dense_solve() -> None:
    """The Schur-complement solve of W = a I - J for J = [[0, I], [J1, J2]] (used for the
    rotor's (q, v) state) against numpy's dense solve, on random blocks."""
    from oilwhirl.solvers.integrators import _schur_factor, _schur_solve  # noqa: PLC0415

    rng = np.random.default_rng(7)
    for _ in range(50):
        jac = np.zeros((4, 4))
        jac[0, 2] = jac[1, 3] = 1.0
        jac[2:, :] = rng.normal(scale=10.0 ** rng.uniform(-2, 8), size=(2, 4))
        a = 10.0 ** rng.uniform(0, 7)
        b = rng.normal(size=4)
        ok, s00, s01, s10, s11 = _schur_factor(jac, a)
        assert ok
        x = b.copy()
        _schur_solve(jac, a, s00, s01, s10, s11, x)
        w = a * np.eye(4) - jac
        assert_allclose(w @ x, b, rtol=0, atol=1e-9 * np.abs(w).max() * np.abs(x).max())


@pytest.mark.parametrize("n", [6, 12, 24, 48])
def test_schur_complement_solve_of_any_second_order_system_equals_a_dense_solve(n) -> None:  # type: ignore[no-untyped-def]
    """The block Schur complement of W = a I - J for J = [[0, I], [J1, J2]] of any size
    (Jeffcott, tilting and beam rotors), factored at half W's size, against numpy's
    dense solve of W, on random blocks over many decades."""
    from oilwhirl.solvers.integrators import (  # noqa: PLC0415
        _block_schur_factor,
        _lu_factor,
        _w_solve,
    )

    rng = np.random.default_rng(13)
    half = n // 2
    for _ in range(20):
        jac = np.zeros((n, n))
        jac[:half, half:] = np.eye(half)
        jac[half:, :] = rng.normal(scale=10.0 ** rng.uniform(-2, 8), size=(half, n))
        a = 10.0 ** rng.uniform(0, 7)
        b = rng.normal(size=n)
        e = np.empty((half, half))
        piv = np.empty(half, dtype=np.int64)
        _block_schur_factor(jac, a, e)
        assert _lu_factor(e, piv)
        x = b.copy()
        _w_solve(False, 0, e, piv, jac, a, 0.0, 0.0, 0.0, 0.0, x, np.empty(half))
        w = a * np.eye(n) - jac
        assert_allclose(x, np.linalg.solve(w, b), rtol=1e-9,
                        atol=1e-9 * np.abs(np.linalg.solve(w, b)).max())


def test_rodas4_with_the_schur_complement_is_rodas4_with_the_whole_w() -> None:
    """A beam rotor's transient by Rodas4 on its second-order structure (the half-size
    Schur complement) and on the same equations declared first-order (the whole W
    factored): the same steps and the same trajectory to rounding."""
    import dataclasses  # noqa: PLC0415

    from oilwhirl.model.case import beam_case  # noqa: PLC0415
    from oilwhirl.systems.rigid import system_for  # noqa: PLC0415

    case = beam_case()
    rotor = system_for(case)
    system = rotor.equations()
    assert system.second_order
    assert system.size > 4
    whole = dataclasses.replace(system, second_order=False)
    p = rotor.parameters(900.0)
    y0 = np.r_[rotor.static_state(find_equilibrium(case, 900.0)), np.zeros(system.size // 2)]
    scale = rotor.state_scale(900.0)
    t_out = np.linspace(0.0, 0.05, 51)
    runs = [run(s, "rodas4", p, y0, 0.05, rtol=1e-8, atol=1e-8, t_out=t_out)
            for s in (system, whole)]
    (status_a, _t, _y, ya, _yp, stats_a), (status_b, _t2, _y2, yb, _yp2, stats_b) = runs
    assert status_a == status_b == DONE
    assert stats_a[S_ACCEPTED] == stats_b[S_ACCEPTED]
    assert np.abs((ya - yb) / scale).max() < 1e-9


def test_block_solve_of_rodas4_equals_a_dense_solve() -> None:
    """The variational system's solve by blocks (one n x n LU for a (n + 1)^2 system)
    against numpy's dense solve of the whole W = a I - J_aug, on random J and couplings
    laid out as :func:`oilwhirl.systems.variational.variational_jacobian` lays them."""
    from oilwhirl.solvers.integrators import _lu_factor, _variational_solve  # noqa: PLC0415

    rng = np.random.default_rng(11)
    for n in (2, 4, 7):
        size = (n + 1) ** 2
        phi0, sens0, tau = n, n + n * n, 2 * n + n * n
        for _ in range(10):
            j = rng.normal(scale=10.0 ** rng.uniform(0, 5), size=(n, n))
            full = np.zeros((size, size))
            full[:, :n] = rng.normal(size=(size, n))  # the couplings d(...)/dx
            full[:n, :n] = j
            for i in range(n):
                for k in range(n):
                    full[phi0 + n * i:phi0 + n * i + n, phi0 + n * k:phi0 + n * k + n] += (
                        j[i, k] * np.eye(n))
            full[sens0:sens0 + n, sens0:sens0 + n] = j
            full[tau, n:] = 0.0  # tr J's rate depends on x only
            a = 10.0 ** rng.uniform(0, 6)
            b = rng.normal(size=size)
            e = a * np.eye(n) - j
            piv = np.empty(n, dtype=np.int64)
            assert _lu_factor(e, piv)
            x = b.copy()
            _variational_solve(e, piv, n, np.ascontiguousarray(full[:, :n]), a, x,
                               np.empty(n))
            w = a * np.eye(size) - full
            assert_allclose(x, np.linalg.solve(w, b), rtol=1e-9,
                            atol=1e-12 * np.abs(x).max())


def test_remembered_addresses_are_looked_up_once_and_any_function_still_works() -> None:
    """The integrators memoize numba's address lookups of the system functions: a
    hashable function is looked up once, one that cannot be a dictionary key (numba's
    address protocol allows any object) every time, with the same answers."""
    from oilwhirl.solvers.integrators import _remembered  # noqa: PLC0415

    calls = []

    def lookup(func: object, sig: object) -> int:
        calls.append(func)
        return 42

    remembered = _remembered(lookup)
    assert [remembered("f", "sig") for _ in range(3)] == [42, 42, 42]
    assert calls == ["f"]
    assert [remembered(["unhashable"], "sig") for _ in range(2)] == [42, 42]
    assert len(calls) == 3


@njit(inline="always")
def _negated_copy(t, y, p, out):  # type: ignore[no-untyped-def]
    scratch = np.empty(y.size)
    for i in range(y.size):
        scratch[i] = -y[i]
    out[:] = scratch
    return 0


def _allocating_rhs(t, y, p, out):  # type: ignore[no-untyped-def]
    return _negated_copy(t, y, p, out)


def _allocating_rhs_uncounted(t, y, p, out):  # type: ignore[no-untyped-def]
    return _negated_copy(t, y, p, out)


def test_system_functions_compile_without_reference_counting_unless_they_allocate() -> None:
    """The rotor's functions and the integrators' step helpers allocate nothing and are
    compiled without numba's reference counting (oilwhirl.kernels.UNCOUNTED: its atomic
    counts on every array argument were most of a transient's time), and so are the
    rigid rotor's variational equations, which use their output as scratch, and the
    structure's, whose scratch is at the end of its parameter vector; the variational
    Jacobian and the Reynolds condition's structure, which make arrays, keep it. A function that
    does allocate cannot be compiled without it: the error comes at once, when the
    system is built, not in a run."""
    from numba.core.errors import TypingError  # noqa: PLC0415

    from oilwhirl.solvers import integrators  # noqa: PLC0415
    from oilwhirl.systems.jeffcott import jeffcott_system  # noqa: PLC0415
    from oilwhirl.systems.protocol import compile_function  # noqa: PLC0415
    from oilwhirl.systems.rigid import rotor_variational_system  # noqa: PLC0415
    from oilwhirl.systems.structure import structure_system  # noqa: PLC0415

    def counted(dispatcher: object) -> bool:
        return dispatcher.targetoptions.get("_nrt", True)  # type: ignore[attr-defined]

    for system in (rotor_system("closed"), rotor_system("tabulated"), jeffcott_system()):
        assert not any(counted(f) for f in (system.rhs, system.jacobian, system.gap))
    for helper in (integrators._w_solve, integrators._err_norm, integrators._record_step,
                   integrators._lu_factor, integrators._lu_solve, integrators._dop853_stages):
        assert not counted(helper)
    variational = rotor_variational_system()
    assert not counted(variational.rhs)  # its scratch is its output (variational_rhs)
    assert counted(variational.jacobian)
    assert not counted(variational.gap)
    assert not counted(structure_system("closed").rhs)  # its scratch is in p (_scratch)
    assert not counted(structure_system("mixed").jacobian)
    assert counted(structure_system("reynolds").rhs)  # its films' Newton makes arrays
    assert counted(structure_system("reynolds").jacobian)
    assert counted(compile_function(RHS_SIGNATURE, _allocating_rhs, allocates=True))
    # numba's disk cache does not key on the options: a function compiled once with
    # the counting is loaded again without it, so each case has its own function
    with pytest.raises(TypingError):
        compile_function(RHS_SIGNATURE, _allocating_rhs_uncounted)
