"""Shared fixtures: the paper's rotor and rotors unlike it."""

from __future__ import annotations

import contextlib
import math
import os
import pty
import select
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from oilwhirl import Bearing, Case, Rotor, film_force, paper_case


@pytest.fixture
def paper() -> Case:
    """The seed paper's rotor, Section 2."""
    return paper_case()


OTHER_ROTORS = {
    # Friswell et al. (2010) Example 5.5.1 bearing, carrying 525 N per bearing.
    "friswell": Case(rotor=Rotor(mass=2 * 525 / 9.81, unbalance_eccentricity=10e-6),
                     bearing=Bearing(journal_diameter=99.8e-3, length=30e-3,
                                     radial_clearance=0.1e-3, viscosity=0.1),
                     name="friswell"),
    # A light, loosely fitted rotor in thin oil.
    "light": Case(rotor=Rotor(mass=0.2, unbalance_eccentricity=0.0),
                  bearing=Bearing(journal_diameter=12e-3, length=4e-3,
                              radial_clearance=25e-6, viscosity=0.0015),
                  name="light"),
    # A heavy rotor in viscous oil under stronger gravity.
    "heavy": Case(rotor=Rotor(mass=40.0, unbalance_eccentricity=30e-6),
                  bearing=Bearing(journal_diameter=60e-3, length=25e-3,
                              radial_clearance=80e-6, viscosity=0.03),
                  gravity=11.0, name="heavy"),
    # An L/D = 1 bearing, where neither closed form holds, under the finite film with
    # the Reynolds condition (its force is not affine in the velocity).
    "finite": Case(rotor=Rotor(mass=12.0, unbalance_eccentricity=15e-6),
                   bearing=Bearing(journal_diameter=40e-3, length=40e-3,
                                   radial_clearance=60e-6, viscosity=0.01, model="finite",
                                   cavitation="reynolds"),
                   name="finite"),
    # A long bearing (L/D = 2.4) under the long-bearing film model.
    "long": Case(rotor=Rotor(mass=100.0, unbalance_eccentricity=20e-6),
                 bearing=Bearing(journal_diameter=50e-3, length=120e-3,
                                 radial_clearance=100e-6, viscosity=0.004, model="long"),
                 name="long"),
}


@pytest.fixture
def corpus() -> dict[str, Case]:
    """Every rotor of the tests: the paper's and the others."""
    return {**OTHER_ROTORS, "paper": paper_case()}


@pytest.fixture(params=sorted(OTHER_ROTORS))
def other(request: pytest.FixtureRequest) -> Case:
    """Rotors other than the paper's."""
    return OTHER_ROTORS[request.param]


def _interrupt_on_a_terminal(argv: list[str], cwd: Path, *, wait_for: bytes = b"simulating [",
                             after: float = 1.5, timeout: float = 180.0
                             ) -> tuple[int, str, bytes]:
    """Run ``argv`` with stderr on a real terminal (a pty), send a real SIGINT ``after``
    seconds once ``wait_for`` (the progress bar) has appeared, and return the exit
    status, the terminal's text and stdout."""
    master, slave = pty.openpty()
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=slave,
                            stdin=subprocess.DEVNULL, cwd=cwd)
    os.close(slave)
    seen = b""
    deadline = time.monotonic() + timeout
    while wait_for not in seen and time.monotonic() < deadline:
        ready, _, _ = select.select([master], [], [], 1.0)
        if ready:
            seen += os.read(master, 4096)
    assert wait_for in seen, seen
    time.sleep(after)
    proc.send_signal(signal.SIGINT)
    stdout, _ = proc.communicate(timeout=60)
    with contextlib.suppress(OSError):
        while select.select([master], [], [], 0.2)[0]:
            chunk = os.read(master, 4096)
            if not chunk:
                break
            seen += chunk
    os.close(master)
    return proc.returncode, seen.decode(errors="replace").replace("\r", "\n"), stdout


@pytest.fixture
def interrupt_on_a_terminal() -> Callable[..., tuple[int, str, bytes]]:
    """:func:`_interrupt_on_a_terminal`: a real SIGINT to a real process on a pty."""
    return _interrupt_on_a_terminal


def _literal_rotor_rhs(case, w, kp, kd):  # type: ignore[no-untyped-def]
    """Eq. (2) with eqs. (7)-(12), written independently: film force from
    oilwhirl.film_force at (d, u), the acceleration solved from its affine dependence."""
    m = case.rotor.mass
    me = m * case.rotor.unbalance_eccentricity * w * w

    def rhs(t, y):  # type: ignore[no-untyped-def]
        q, v = y[:2], y[2:]
        d = (1 + kp) * q + kd * v
        ext = np.array([me * math.cos(w * t), me * math.sin(w * t) - m * case.gravity])
        film = film_force(case.bearing, w, d, (1 + kp) * v)
        f0 = film.on_journal
        if kd == 0.0:  # no acceleration in the film's velocity: m a = 2 F + ext
            return np.array([v[0], v[1], *((2 * f0 + ext) / m)])
        # F(u + kd a) = F(u) + kd dF/du a for a film affine in u: on the journal
        # F = -(A + B u), so dF/du = -B (one call instead of two probes of F).
        a = np.linalg.solve(m * np.eye(2) + 2 * kd * film.velocity_matrix, 2 * f0 + ext)
        return np.r_[v, a]

    return rhs


@pytest.fixture
def literal_rotor_rhs() -> Callable[..., Callable[[float, np.ndarray], np.ndarray]]:
    """:func:`_literal_rotor_rhs`: the rotor's equations written apart from its kernels,
    for scipy to integrate."""
    return _literal_rotor_rhs


def _monodromy_by_differences(rhs, x0, period, steps, **solver):  # type: ignore[no-untyped-def]
    """The monodromy matrix of ``dy/dt = rhs(t, y)`` over ``period`` from ``x0``, by
    central differences of steps ``steps`` (one per state) of the flow that scipy's
    DOP853 integrates (``solver``: its rtol, atol per state, max_step, ...).

    The 2 n perturbed trajectories are integrated as one system of 2 n^2 states, so that
    scipy's per-step work is paid once, not 2 n times, and every pair of the difference
    shares one step sequence (their error then cancels in the difference, as in internal
    numerical differentiation); ``rhs`` is still called once per trajectory."""
    from scipy.integrate import solve_ivp  # noqa: PLC0415

    n = x0.size
    starts = np.repeat(x0[:, None], 2 * n, axis=1)
    for j in range(n):
        starts[j, 2 * j] += steps[j]
        starts[j, 2 * j + 1] -= steps[j]

    def batched(t, y):  # type: ignore[no-untyped-def]
        states = y.reshape(n, 2 * n)
        return np.column_stack([rhs(t, states[:, k]) for k in range(2 * n)]).ravel()

    if "atol" in solver:
        solver["atol"] = np.repeat(np.broadcast_to(solver["atol"], n), 2 * n)
    sol = solve_ivp(batched, (0.0, period), starts.ravel(), method="DOP853", **solver)
    assert sol.success, sol.message
    ends = sol.y[:, -1].reshape(n, 2 * n)
    return (ends[:, 0::2] - ends[:, 1::2]) / (2 * np.asarray(steps))


@pytest.fixture
def monodromy_by_differences() -> Callable[..., np.ndarray]:
    """:func:`_monodromy_by_differences`: a monodromy matrix independent of the
    variational equations."""
    return _monodromy_by_differences


def _transient_against_scipy(case, speed, t_end=0.02):  # type: ignore[no-untyped-def]
    """The largest distance (m) after ``t_end`` between oilwhirl's transient (tight
    tolerances) and scipy's DOP853 on :func:`_literal_rotor_rhs`, from the same start."""
    from scipy.integrate import solve_ivp  # noqa: PLC0415

    from oilwhirl import simulate  # noqa: PLC0415

    law = case.control
    run = simulate(case, speed, t_end=t_end, rtol=1e-10, atol=1e-12)
    y0 = np.r_[run.journal_position[0], run.journal_velocity[0]]
    ref = solve_ivp(_literal_rotor_rhs(case, speed, law.kp, law.kd), (0.0, t_end), y0,
                    method="DOP853", rtol=1e-11, atol=1e-14)
    return float(np.abs(run.journal_position[-1] - ref.y[:2, -1]).max())


@pytest.fixture
def transient_against_scipy() -> Callable[..., float]:
    """:func:`_transient_against_scipy`: a transient checked apart from the kernels."""
    return _transient_against_scipy


def _threshold_against_direct(case, speeds, film):  # type: ignore[no-untyped-def]
    """The kernels' linear threshold over ``speeds`` and the growth rate over the whirl
    frequency there of the eigenvalues assembled from ``oilwhirl bearing``'s direct
    equilibrium, K and C (``film``: its FiniteFilm)."""
    from oilwhirl import bearing_state, stability_vs_speed  # noqa: PLC0415
    from oilwhirl.analyses.linear import eigenvalues_of, state_matrix  # noqa: PLC0415

    sa = stability_vs_speed(case, speeds)
    assert sa.threshold_speed is not None
    w = sa.threshold_speed
    st = bearing_state(case.bearing, w, load=float(np.hypot(*case.static_load_per_bearing)),
                       film=film)
    lam = eigenvalues_of(state_matrix(case.rotor.mass, st.stiffness, st.damping,
                                      np.zeros((2, 2))))
    return w, abs(lam[0].real) / abs(lam[0].imag)


@pytest.fixture
def threshold_against_direct() -> Callable[..., tuple[float, float]]:
    """:func:`_threshold_against_direct`: a finite film's threshold against the direct
    solver's."""
    return _threshold_against_direct


def _rotor_jacobian_and_differences(case, speed, law):  # type: ignore[no-untyped-def]
    """The compiled rotor system's analytic Jacobian at a state off the equilibrium
    (0.05 c away, moving at 0.1 c omega, all divided by 3), and central differences of
    its right-hand side there (steps 1e-7 of the state's scale)."""
    from oilwhirl import find_equilibrium  # noqa: PLC0415
    from oilwhirl.systems.rigid import rotor_parameters, system_for  # noqa: PLC0415

    c = case.bearing.radial_clearance
    p = rotor_parameters(case, speed, law)
    eq = find_equilibrium(case, speed)
    y = np.r_[eq.journal_position + 0.05 * c, 0.1 * c * speed, -0.1 * c * speed] / 3
    system = system_for(case, law).equations()
    jac, dfdt = np.empty((4, 4)), np.empty(4)
    assert system.jacobian(0.01, y, p, jac, dfdt) == 0

    def f(yy: np.ndarray) -> np.ndarray:
        out = np.empty(4)
        assert system.rhs(0.01, np.ascontiguousarray(yy), p, out) == 0
        return out

    scale = np.array([c, c, c * speed, c * speed]) * 1e-7
    fd = np.column_stack([(f(y + scale[j] * np.eye(4)[j]) - f(y - scale[j] * np.eye(4)[j]))
                          / (2 * scale[j]) for j in range(4)])
    return jac, fd


@pytest.fixture
def rotor_jacobian_and_differences() -> Callable[..., tuple[np.ndarray, np.ndarray]]:
    """:func:`_rotor_jacobian_and_differences`: a rotor's analytic Jacobian and the
    central differences of its right-hand side, for any case, speed and law."""
    return _rotor_jacobian_and_differences


def _case_file_error(directory: Path, text: str,
                     argv: tuple[str, ...] = ("modes", "--speed", "500")) -> str:
    """Write ``text`` as ``rotor.toml`` in ``directory``, run ``oilwhirl ARGV --case
    rotor.toml`` in a real process, check it exits 2 with one line on stderr (a compile
    notice aside) and return that line."""
    (directory / "rotor.toml").write_text(text)
    run = subprocess.run([sys.executable, "-m", "oilwhirl", *argv, "--case", "rotor.toml"],
                         cwd=directory, text=True, capture_output=True, timeout=300,
                         check=False)
    assert run.returncode == 2, run.stderr
    lines = [line for line in run.stderr.splitlines() if "compiling" not in line]
    assert len(lines) == 1, run.stderr
    return lines[0]


@pytest.fixture
def case_file_error(tmp_path: Path) -> Callable[..., str]:
    """:func:`_case_file_error` in the test's own directory."""
    return lambda text, argv=("modes", "--speed", "500"): _case_file_error(tmp_path, text,
                                                                           tuple(argv))


def _importtime_run(argv: list[str], cwd: Path, timeout: float = 600
                    ) -> tuple[subprocess.CompletedProcess[str], set[str]]:
    """``python -X importtime -m oilwhirl ARGV`` in a real process, checked to exit 0:
    the process and the modules it imported."""
    done = subprocess.run([sys.executable, "-X", "importtime", "-m", "oilwhirl", *argv],
                          capture_output=True, text=True, cwd=cwd, timeout=timeout,
                          check=False)
    assert done.returncode == 0, done.stderr[-2000:]
    imported = {line.rsplit("|", 1)[-1].strip() for line in done.stderr.splitlines()
                if line.startswith("import time:")}
    return done, imported


@pytest.fixture
def importtime_run(tmp_path: Path) -> Callable[..., tuple[subprocess.CompletedProcess[str],
                                                          set[str]]]:
    """:func:`_importtime_run` in the test's own directory."""
    return lambda argv, timeout=600: _importtime_run(list(argv), tmp_path, timeout)
