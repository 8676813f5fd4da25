"""oilwhirl: oil whirl and oil whip of rotors in hydrodynamic journal bearings.

The public API, in the order the analyses build on each other:

- the case: :class:`Rotor`, :class:`Bearing`, :class:`Controller`, :class:`Case`,
  :func:`paper_case`;
- the film: :func:`film_force`, :func:`film_force_split`, :func:`film_coefficients`;
  one bearing's statics for any film model, the finite-length Reynolds film included:
  :func:`bearing_state`, :func:`bearing_chart` (:class:`FiniteFilm`, :func:`solve_film`);
- statics: :func:`find_equilibrium`, :func:`equilibrium_locus`;
- linear analysis: :func:`linearize`, :func:`stability_vs_speed`;
- transients: :func:`simulate` (a :class:`Simulation`), analysed by :func:`summarize`;
  :func:`run_up`; :func:`integrate_variational`;
- periodic orbits and bifurcations: :func:`floquet`, :func:`continue_periodic`,
  :func:`switch_at_period_doubling`, :func:`switch_at_period_doublings`,
  :func:`hopf_point`, :func:`continue_whirl`, :func:`stability_boundary`;
- parameter studies: :func:`load_study`, :func:`sweep`;
- how things end: :class:`Status` and the errors of :mod:`oilwhirl.errors`.

Each name is imported from its module on first use, so that ``import oilwhirl`` (and the
command line's start) loads only what is used.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from oilwhirl._caches import ensure_cache_dirs

ensure_cache_dirs()  # before numba and matplotlib are imported by the modules below

_EXPORTS: dict[str, str] = {
    # the case
    "Bearing": "oilwhirl.model.case",
    "Case": "oilwhirl.model.case",
    "Controller": "oilwhirl.model.case",
    "Rotor": "oilwhirl.model.case",
    "paper_case": "oilwhirl.model.case",
    "Study": "oilwhirl.model.study",
    "load_study": "oilwhirl.model.study",
    # the film
    "FilmForce": "oilwhirl.films.force",
    "eccentricity_ratio": "oilwhirl.films.force",
    "film_coefficients": "oilwhirl.films.force",
    "film_force": "oilwhirl.films.force",
    "film_force_split": "oilwhirl.films.force",
    "sommerfeld_number": "oilwhirl.films.force",
    "FilmGrid": "oilwhirl.films.finite",
    "FiniteFilm": "oilwhirl.films.finite",
    "solve_film": "oilwhirl.films.reynolds",
    "BearingState": "oilwhirl.results.bearing",
    "BearingChart": "oilwhirl.results.bearing",
    "bearing_state": "oilwhirl.analyses.bearing",
    "bearing_chart": "oilwhirl.analyses.bearing",
    # analyses and their results
    "Equilibrium": "oilwhirl.results.statics",
    "EquilibriumLocus": "oilwhirl.results.statics",
    "equilibrium_locus": "oilwhirl.analyses.equilibrium",
    "find_equilibrium": "oilwhirl.analyses.equilibrium",
    "LinearModel": "oilwhirl.analyses.linear",
    "linearize": "oilwhirl.analyses.linear",
    "ModalAnalysis": "oilwhirl.results.modes",
    "modes": "oilwhirl.analyses.modes",
    "CampbellDiagram": "oilwhirl.results.modes",
    "campbell": "oilwhirl.analyses.modes",
    "jeffcott_case": "oilwhirl.model.case",
    "StabilityAnalysis": "oilwhirl.results.stability",
    "speed_grid": "oilwhirl.analyses.stability",
    "stability_vs_speed": "oilwhirl.analyses.stability",
    "Simulation": "oilwhirl.results.transient",
    "simulate": "oilwhirl.analyses.transient",
    "RunSummary": "oilwhirl.results.windows",
    "WindowSummary": "oilwhirl.results.windows",
    "summarize": "oilwhirl.analyses.windows",
    "RunUp": "oilwhirl.results.runup",
    "run_up": "oilwhirl.analyses.runup",
    "Variational": "oilwhirl.solvers.variational",
    "integrate_variational": "oilwhirl.solvers.variational",
    "FloquetResult": "oilwhirl.results.periodic",
    "floquet": "oilwhirl.analyses.floquet",
    "Bifurcation": "oilwhirl.results.periodic",
    "Branch": "oilwhirl.results.periodic",
    "continue_periodic": "oilwhirl.analyses.continuation",
    "switch_at_period_doubling": "oilwhirl.analyses.continuation",
    "switch_at_period_doublings": "oilwhirl.analyses.continuation",
    "HopfPoint": "oilwhirl.results.hopf",
    "hopf_point": "oilwhirl.analyses.hopf",
    "WhirlBranch": "oilwhirl.results.periodic",
    "continue_whirl": "oilwhirl.analyses.whirl",
    "StabilityBoundary": "oilwhirl.results.boundary",
    "stability_boundary": "oilwhirl.analyses.boundary",
    "sweep": "oilwhirl.sweeps.execution",
    # how things end
    "Status": "oilwhirl.results.status",
    "OilwhirlError": "oilwhirl.errors",
    "InputError": "oilwhirl.errors",
    "ContactError": "oilwhirl.errors",
    "ConvergenceError": "oilwhirl.errors",
    "EquilibriumError": "oilwhirl.errors",
    "FilmModelRangeWarning": "oilwhirl.errors",
    "NotFoundError": "oilwhirl.errors",
    "SimulationError": "oilwhirl.errors",
    "StepLimitError": "oilwhirl.errors",
    "StepSizeError": "oilwhirl.errors",
    "TrajectoryContactError": "oilwhirl.errors",
}

__all__ = [
    "Bearing",
    "Bifurcation",
    "Branch",
    "CampbellDiagram",
    "Case",
    "ContactError",
    "Controller",
    "ConvergenceError",
    "Equilibrium",
    "EquilibriumError",
    "EquilibriumLocus",
    "FilmForce",
    "FilmModelRangeWarning",
    "FloquetResult",
    "HopfPoint",
    "InputError",
    "LinearModel",
    "ModalAnalysis",
    "NotFoundError",
    "OilwhirlError",
    "Rotor",
    "RunSummary",
    "RunUp",
    "Simulation",
    "SimulationError",
    "StabilityAnalysis",
    "StabilityBoundary",
    "Status",
    "StepLimitError",
    "StepSizeError",
    "Study",
    "TrajectoryContactError",
    "Variational",
    "WhirlBranch",
    "WindowSummary",
    "__version__",
    "campbell",
    "continue_periodic",
    "continue_whirl",
    "eccentricity_ratio",
    "equilibrium_locus",
    "film_coefficients",
    "film_force",
    "film_force_split",
    "find_equilibrium",
    "floquet",
    "hopf_point",
    "integrate_variational",
    "jeffcott_case",
    "linearize",
    "load_study",
    "modes",
    "paper_case",
    "run_up",
    "simulate",
    "sommerfeld_number",
    "speed_grid",
    "stability_boundary",
    "stability_vs_speed",
    "summarize",
    "sweep",
    "switch_at_period_doubling",
    "switch_at_period_doublings",
]


def __getattr__(name: str) -> Any:
    if name == "__version__":  # read on use: importlib.metadata takes 0.07 s to load
        from importlib.metadata import version  # noqa: PLC0415

        value = globals()[name] = version("oilwhirl")
        return value
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'oilwhirl' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value  # once: later look-ups do not come here
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *_EXPORTS})


if TYPE_CHECKING:  # what static checkers and IDEs see
    from oilwhirl.analyses.boundary import StabilityBoundary, stability_boundary
    from oilwhirl.analyses.continuation import (
        Bifurcation,
        Branch,
        continue_periodic,
        switch_at_period_doubling,
        switch_at_period_doublings,
    )
    from oilwhirl.analyses.equilibrium import (
        Equilibrium,
        EquilibriumLocus,
        equilibrium_locus,
        find_equilibrium,
    )
    from oilwhirl.analyses.floquet import FloquetResult, floquet
    from oilwhirl.analyses.hopf import hopf_point
    from oilwhirl.analyses.linear import LinearModel, linearize
    from oilwhirl.analyses.modes import campbell, modes
    from oilwhirl.analyses.runup import RunUp, run_up
    from oilwhirl.analyses.stability import StabilityAnalysis, speed_grid, stability_vs_speed
    from oilwhirl.analyses.transient import Simulation, simulate
    from oilwhirl.analyses.whirl import WhirlBranch, continue_whirl
    from oilwhirl.analyses.windows import RunSummary, WindowSummary, summarize
    from oilwhirl.errors import (
        ContactError,
        ConvergenceError,
        EquilibriumError,
        FilmModelRangeWarning,
        InputError,
        NotFoundError,
        OilwhirlError,
        SimulationError,
        StepLimitError,
        StepSizeError,
        TrajectoryContactError,
    )
    from oilwhirl.films.force import (
        FilmForce,
        eccentricity_ratio,
        film_coefficients,
        film_force,
        film_force_split,
        sommerfeld_number,
    )
    from oilwhirl.model.case import Bearing, Case, Controller, Rotor, jeffcott_case, paper_case
    from oilwhirl.model.study import Study, load_study
    from oilwhirl.results.hopf import HopfPoint
    from oilwhirl.results.modes import CampbellDiagram, ModalAnalysis
    from oilwhirl.results.status import Status
    from oilwhirl.solvers.variational import Variational, integrate_variational
    from oilwhirl.sweeps.execution import sweep
