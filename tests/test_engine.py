"""The rotor as a system of the generic engine (issue 8): speed as a function of time,
one parameter per slot, the analytic Jacobian and time derivative against finite
differences, with a speed ramp and under every shell law."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest
from numpy.testing import assert_allclose

from oilwhirl import Controller, find_equilibrium, paper_case
from oilwhirl.systems.rigid import (
    P_ALPHA,
    P_OMEGA,
    rotor_parameters,
    rotor_system,
    speed_at,
    unbalance_force,
)

ROTOR = rotor_system()
LAWS = [Controller.none(), Controller.p(2.0), Controller.pd(5.0, 1.0),
        Controller.pd(1.0, 1e-3)]


def test_parameters_hold_one_case_parameter_per_slot() -> None:
    case = paper_case()
    base = rotor_parameters(case, 733.0, Controller.none())
    for path, value in (("bearing.viscosity", "0.006 Pa*s"), ("rotor.mass", "2 kg"),
                        ("bearing.radial_clearance", "30 um"), ("environment.gravity", 0)):
        changed = rotor_parameters(case.replace_path(path, value), 733.0, Controller.none())
        moved = np.flatnonzero(changed != base)
        # one slot per parameter, except the clearance, which also moves the bore radius
        assert moved.size == (2 if path == "bearing.radial_clearance" else 1), path


def test_speed_and_phase_of_a_ramp() -> None:
    """omega(t) = omega0 + alpha t and its integral, the unbalance phase (closed form)."""
    p = rotor_parameters(paper_case(), 300.0, Controller.none(), acceleration=50.0)
    for t in (0.0, 0.37, 2.0, 24.0):
        w, alpha, phase = speed_at(t, p)
        assert w == pytest.approx(300.0 + 50.0 * t, rel=1e-15)
        assert alpha == 50.0
        assert phase == pytest.approx(300.0 * t + 25.0 * t * t, rel=1e-15)


@pytest.mark.parametrize("alpha", [0.0, 50.0, -120.0])
def test_unbalance_force_is_minus_m_times_the_cg_acceleration(alpha) -> None:  # type: ignore[no-untyped-def]
    """m e (phi'^2 cos phi + phi'' sin phi, ...) against -m d^2/dt^2 of the centre of
    gravity e (cos phi, sin phi), by central differences; at constant speed it is the
    m e w^2 (cos wt, sin wt) of eq. (1); and its time derivative by differences too."""
    case = paper_case()
    m, e = case.rotor.mass, case.rotor.unbalance_eccentricity
    p = rotor_parameters(case, 733.0, Controller.none(), acceleration=alpha)

    def cg(t: float) -> np.ndarray:
        _w, _a, ph = speed_at(t, p)
        return e * np.array([math.cos(ph), math.sin(ph)])

    h = 1e-5
    for t in (0.0, 0.4, 3.1):
        fy, fz, dfy, dfz = unbalance_force(t, p)
        accel = (cg(t + h) - 2 * cg(t) + cg(t - h)) / h**2
        assert_allclose([fy, fz], -m * accel, rtol=1e-5, atol=1e-6 * m * e * 733.0**2)
        ht = 1e-7  # (w ht)^2 / 6 = 1e-9: no truncation error at this tolerance
        later, earlier = unbalance_force(t + ht, p), unbalance_force(t - ht, p)
        fd = (np.array(later[:2]) - np.array(earlier[:2])) / (2 * ht)
        assert_allclose([dfy, dfz], fd, rtol=1e-6, atol=1e-6 * m * e * 733.0**3)
        if alpha == 0.0:
            assert_allclose([fy, fz], m * e * 733.0**2 * np.array([math.cos(733.0 * t),
                                                                    math.sin(733.0 * t)]),
                            rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("law", LAWS, ids=lambda c: c.label)
@pytest.mark.parametrize("alpha", [0.0, 80.0])
def test_analytic_jacobian_and_time_derivative(law, alpha) -> None:  # type: ignore[no-untyped-def]
    """d f / d y and d f / d t of the compiled system against central differences of its
    right-hand side, off the equilibrium and during a ramp (the film's A grows with the
    speed: the alpha term of d f / d t)."""
    case = paper_case()
    p = rotor_parameters(case, 733.0, law, acceleration=alpha)
    eq = find_equilibrium(case.with_control(law), 733.0)
    c = case.bearing.radial_clearance
    y = np.r_[eq.journal_position + 0.05 * c / (1 + law.kp), 0.3 * c * 733.0 / (1 + law.kp
                                                                                + law.kd * 733),
              -0.2 * c * 733.0 / (1 + law.kp + law.kd * 733)]
    t = 0.123
    jac, dfdt = np.empty((4, 4)), np.empty(4)
    assert ROTOR.jacobian(t, y, p, jac, dfdt) == 0

    def f(tt: float, yy: np.ndarray) -> np.ndarray:
        out = np.empty(4)
        assert ROTOR.rhs(tt, np.ascontiguousarray(yy), p, out) == 0
        return out

    scale = np.array([c, c, c * 733.0, c * 733.0]) * 1e-6
    fd = np.column_stack([(f(t, y + scale[j] * np.eye(4)[j]) - f(t, y - scale[j] * np.eye(4)[j]))
                          / (2 * scale[j]) for j in range(4)])
    assert_allclose(jac, fd, rtol=2e-5, atol=1e-6 * np.abs(fd).max())
    ht = 1e-7
    assert_allclose(dfdt, (f(t + ht, y) - f(t - ht, y)) / (2 * ht), rtol=2e-5,
                    atol=1e-6 * np.abs(dfdt).max())


def test_constant_speed_is_the_zero_ramp() -> None:
    p = rotor_parameters(paper_case(), 500.0, Controller.none())
    assert p[P_OMEGA] == 500.0
    assert p[P_ALPHA] == 0.0


# --- control schedules (issue 8, item 4) --------------------------------------------------

def test_a_schedule_switches_off_and_on_again() -> None:
    """P kp = 0.05 off at 1 s and on again at 2 s at 733 rad/s: three phases, one per
    interval with its law; the journal's state is continuous at each switch (a Taylor
    step from the sample before lands on the sample at it); the shells follow -kp q
    again after 2 s."""
    from oilwhirl import simulate  # noqa: PLC0415

    p = Controller.p(0.05)
    sim = simulate(paper_case(), 733.0, t_end=2.5, output_dt=2e-5,
                   schedule=[(0.0, p), (1.0, Controller.none()), (2.0, p)])
    assert sim.complete
    assert [ph.control for ph in sim.phases] == [p, Controller.none(), p]
    assert sim.switch_off_at == 1.0
    assert sim.control == p
    assert sorted(set(sim.phase.tolist())) == [0, 1, 2]
    q, v, a = sim.journal_position, sim.journal_velocity, sim.journal_acceleration
    for t_switch in (1.0, 2.0):
        i = int(np.argmin(np.abs(sim.t - t_switch)))
        assert sim.t[i] == pytest.approx(t_switch, abs=1e-12)
        dt = sim.t[i] - sim.t[i - 1]
        taylor = q[i - 1] + v[i - 1] * dt + 0.5 * a[i - 1] * dt**2
        assert np.abs(q[i] - taylor).max() < 1e-3 * np.abs(v[i - 1]).max() * dt
    late = sim.t >= 2.0
    assert_allclose(sim.shell_position[late], -0.05 * q[late], rtol=1e-12, atol=0)
    mid = (sim.t >= 1.0) & (sim.t < 2.0)
    assert np.all(sim.shell_position[mid] == 0.0)


def test_switching_on_into_a_whirl_reports_the_contact(capsys) -> None:  # type: ignore[no-untyped-def]
    """PD kd = 1 s switched on into the developed whirl: the shells would have to jump
    by kd v, about 13 mm, against a 40.5 um clearance. Contact, said as such, exit 3."""
    import json  # noqa: PLC0415

    from oilwhirl.cli import main  # noqa: PLC0415

    code = main(["simulate", "--speed", "733", "--t-end", "3", "--control", "pd", "--kp",
                 "5", "--kd", "1", "--switch-off", "1", "--switch-on", "2", "--json"])
    out, err = capsys.readouterr()
    assert code == 3
    d = json.loads(out)
    assert d["status"] == "contact"
    assert "would move the shells by" in d["message"]
    assert [ph["control"]["law"] for ph in d["phases"]] == ["pd", "none", "pd"]
    assert [s["t_start"] for s in d["schedule"]] == [0.0, 1.0, 2.0]
    assert d["t_reached"] == 2.0
    # one line on stderr for the stop; the notice that kernels are being compiled comes
    # first when this test is the first in its process to need them
    said = [line for line in err.strip().splitlines() if "compiling" not in line]
    assert len(said) == 1


@pytest.mark.parametrize(("argv", "message"), [
    (["--switch-off", "1", "--switch-off", "2"], "already off"),
    (["--switch-on", "1", "--switch-on", "2"], "already on"),
    (["--switch-off", "1", "--switch-on", "1"], "two switches at 1 s"),
    (["--switch-on", "5"], "must lie in (0, --t-end"),
])
def test_bad_schedules(capsys, argv, message) -> None:  # type: ignore[no-untyped-def]
    from oilwhirl.cli import main  # noqa: PLC0415

    try:
        code = main(["simulate", "--speed", "733", "--t-end", "3", "--control", "p", "--kp",
                     "1", *argv])
    except SystemExit as exc:
        code = int(exc.code or 0)
    _out, err = capsys.readouterr()
    assert code == 2
    assert message in err
    assert len(err.strip().splitlines()) == 1


def test_api_schedule_checks() -> None:
    from oilwhirl import InputError, simulate  # noqa: PLC0415

    p = Controller.p(1.0)
    for schedule, message in (([(0.5, p)], "starts at t = 0"),
                              ([(0.0, p), (0.5, p), (0.2, p)], "must increase"),
                              ([(0.0, p), (2.0, p)], "must lie in"),
                              ([(0.0, "p")], "expected a Controller")):
        with pytest.raises(InputError, match=message):
            simulate(paper_case(), 733.0, t_end=1.0, schedule=schedule)
    with pytest.raises(InputError, match="not both"):
        simulate(paper_case(), 733.0, t_end=1.0, schedule=[(0.0, p)], switch_off_at=0.5)


_LINKED_FILMS = r"""
import warnings
from oilwhirl.systems import rigid
warnings.simplefilter("ignore")
closed = rigid.rotor_system("closed")
variational = rigid.rotor_variational_system(False, "closed")
for f in (closed.rhs, closed.jacobian, variational.rhs):
    code = "".join(f.inspect_llvm().values())
    assert len(code) > 10_000, "compiled here, not loaded from a cache"
    assert "tabulated" not in code and "reynolds" not in code
print("ok")
"""


_STATICS_COMPILED = r"""
import json
from numba.core import event
from oilwhirl import find_equilibrium, film_force, linearize, paper_case
from oilwhirl.analyses.equilibrium import equilibria_over_speeds
from oilwhirl.analyses.linear import state_matrices_over_speeds
import numpy as np
names = []
class Names(event.Listener):
    def on_start(self, ev):
        names.append(str(ev.data.get("dispatcher", "")).split(" at ")[0])
    def on_end(self, ev):
        pass
event.register("numba:compile", Names())
case = paper_case()
find_equilibrium(case, 314.0)
equilibria_over_speeds(case, np.linspace(100.0, 2000.0, 5))
state_matrices_over_speeds(case, np.linspace(100.0, 2000.0, 5))
linearize(case, 733.0)
film_force(case.bearing, 314.0, [1e-6, -4e-6], [1e-4, 0.0])
print(json.dumps(names))
"""


@pytest.mark.slow
def test_the_papers_statics_compile_no_table(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """Called from Python on a closed-form film, the equilibrium, the batched equilibria
    and state matrices, linearize and film_force compile the closed forms only: kernels
    that took any model compiled the tables' and the Reynolds film's code on the
    paper's first run (3-4 s of its compiling). An empty numba cache, a process of its
    own, numba's compile events."""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    run = subprocess.run([sys.executable, "-c", _STATICS_COMPILED], env=env,
                         capture_output=True, text=True, timeout=600, check=False)
    assert run.returncode == 0, run.stderr[-2000:]
    names = json.loads(run.stdout.strip().splitlines()[-1])
    assert any("closed" in n for n in names)  # it compiled, it did not load
    for word in ("reynolds", "tabulated", "_patch", "static_coefficients", "_any_"):
        assert not [n for n in names if word in n], (word, names)


@pytest.mark.slow
def test_closed_form_kernels_link_no_table(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """The short and long films' kernels (the paper's) are compiled without the finite
    films' tables: linked, their code made the paper's right-hand side a sixth slower
    and every process that loads the kernels load it. Compiled afresh in a process of
    its own with an empty numba cache, so that its code can be read."""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    run = subprocess.run([sys.executable, "-c", _LINKED_FILMS], env=env, capture_output=True,
                         text=True, timeout=600, check=False)
    assert run.returncode == 0, run.stderr[-2000:]
    assert run.stdout.strip() == "ok"
