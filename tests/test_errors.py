"""Failures typed by cause, one status type, the top-level API and the defaults the
command line shows (issue 16, items 4-6)."""

from __future__ import annotations

import inspect
import json

import numpy as np
import pytest

import oilwhirl
from oilwhirl import (
    ContactError,
    ConvergenceError,
    NotFoundError,
    SimulationError,
    Status,
    TrajectoryContactError,
    floquet,
    integrate_variational,
    paper_case,
)
from oilwhirl.analyses.hopf import find_hopf
from oilwhirl.cli import build_parser
from oilwhirl.errors import StepLimitError, status_of
from oilwhirl.model import options

CASE = paper_case()
C = CASE.bearing.radial_clearance


def test_status_is_a_string_with_a_meaning() -> None:
    assert Status.CONTACT == "contact"
    assert json.dumps({"status": Status.NO_CONVERGENCE}) == '{"status": "no_convergence"}'
    assert all(s.meaning for s in Status)
    assert Status.OK.complete
    assert not Status.INTERRUPTED.complete


def test_a_trajectory_on_the_shell_is_both_a_contact_and_a_stopped_integration() -> None:
    x0 = np.r_[1.001 * C, 0.0, 0.0, 0.0]
    with pytest.raises(TrajectoryContactError) as info:
        integrate_variational(CASE, 733.0, x0, 0.05, method="rodas4")
    assert isinstance(info.value, SimulationError)
    assert isinstance(info.value, ContactError)
    assert info.value.status is Status.CONTACT
    assert info.value.time == 0.0


def test_running_out_of_steps_is_its_own_error() -> None:
    x0 = np.r_[0.05 * C, -0.01 * C, 0.0, 0.0]
    with pytest.raises(StepLimitError) as info:
        integrate_variational(CASE, 733.0, x0, 0.05, max_steps=3)
    assert status_of(info.value) is Status.STEP_LIMIT


def test_shooting_that_does_not_converge_keeps_its_last_iterate() -> None:
    with pytest.raises(ConvergenceError) as info:
        floquet(CASE, 733.0, max_iterations=1)
    assert info.value.status is Status.NO_CONVERGENCE
    assert info.value.partial.shape == (4,)
    assert info.value.residual > 0


def test_no_hopf_point_in_the_range_is_not_found() -> None:
    # the paper's rotor is stable up to 1359 rad/s (PHYSICS.md, check values)
    with pytest.raises(NotFoundError, match="stays stable up to 1000") as info:
        find_hopf(CASE, 100.0, 1000.0)
    assert info.value.status is Status.NOT_FOUND


def test_a_singular_newton_matrix_is_no_convergence() -> None:
    assert status_of(np.linalg.LinAlgError("singular")) is Status.NO_CONVERGENCE
    assert status_of(RuntimeError("other")) is Status.FAILED


def test_every_name_of_the_package_resolves() -> None:
    missing = [name for name in oilwhirl.__all__ if not hasattr(oilwhirl, name)]
    assert missing == []
    assert oilwhirl.floquet is floquet
    with pytest.raises(AttributeError):
        _ = oilwhirl.no_such_name  # type: ignore[attr-defined]


@pytest.mark.parametrize(("argv", "option", "function", "parameter"), [
    (["continue", "--speed-min", "300", "--speed-max", "900", "--orbit", "whirl"],
     "max_eccentricity", oilwhirl.continue_whirl, "max_eccentricity_ratio"),
    (["continue", "--speed-min", "300", "--speed-max", "900"], "max_points",
     oilwhirl.continue_periodic, "max_points"),
    (["continue", "--speed-min", "300", "--speed-max", "900", "--orbit", "whirl"],
     "max_points", oilwhirl.continue_whirl, "max_points"),
    (["continue", "--speed-min", "300", "--speed-max", "900"], "speed_tol",
     oilwhirl.continue_periodic, "speed_tol"),
    (["hopf"], "speed_min", oilwhirl.hopf_point, "speed_min"),
    (["hopf"], "speed_max", oilwhirl.hopf_point, "speed_max"),
    (["boundary", "--y", "speed", "--y-range", "300:900"], "step",
     oilwhirl.stability_boundary, "step"),
    (["simulate", "--speed", "314", "--t-end", "1"], "max_steps", oilwhirl.simulate,
     "max_steps"),
    (["simulate", "--speed", "314", "--t-end", "1"], "samples_per_period",
     oilwhirl.simulate, "samples_per_period"),
])
def test_command_line_defaults_are_the_analyses_own(argv: list[str], option: str,
                                                    function: object, parameter: str
                                                    ) -> None:
    """An option left out takes the analysis's default: either the parser's default is
    it, or the parser leaves None (an option that only one of a command's analyses
    takes) and the command reads the same constant of model.options that the analysis
    has as its default."""
    args = build_parser().parse_args(argv)
    default = inspect.signature(function).parameters[parameter].default  # type: ignore[arg-type]
    value = getattr(args, option)
    if value is None:
        value = {("max_eccentricity", "whirl"): options.MAX_ECCENTRICITY_RATIO,
                 ("max_points", "forced"): options.MAX_POINTS_FORCED,
                 ("max_points", "whirl"): options.MAX_POINTS_WHIRL}[
            option, getattr(args, "orbit", "forced")]
    assert value == default


@pytest.mark.parametrize("call", [
    lambda case, **kw: oilwhirl.find_equilibrium(case, 733.0, **kw).journal_position,
    lambda case, **kw: oilwhirl.equilibrium_locus(case, np.array([300.0, 733.0]),
                                                  **kw).journal_positions,
    lambda case, **kw: oilwhirl.linearize(case, 733.0, **kw).eigenvalues,
    lambda case, **kw: oilwhirl.stability_vs_speed(case, np.linspace(300, 3000, 20),
                                                   **kw).max_real_part,
    lambda case, **kw: oilwhirl.floquet(case, 733.0, **kw).multipliers,
], ids=["find_equilibrium", "equilibrium_locus", "linearize", "stability_vs_speed",
        "floquet"])
def test_control_is_accepted_wherever_the_law_matters(call) -> None:  # type: ignore[no-untyped-def]
    """Issue 16, item 6: `control=` on every analysis whose answer depends on the law,
    meaning the same as the case with that law."""
    law = oilwhirl.Controller.pd(5.0, 1e-2)
    case = oilwhirl.paper_case()
    np.testing.assert_array_equal(call(case, control=law), call(case.with_control(law)))
    assert not np.array_equal(call(case, control=law), call(case))
