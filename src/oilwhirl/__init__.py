"""oilwhirl: oil whirl and oil whip of rigid rotors in short journal bearings.

The public API, in the order the analyses build on each other:

- the case: :class:`Rotor`, :class:`Bearing`, :class:`Controller`, :class:`Case`,
  :func:`paper_case`;
- the film: :func:`film_force`, :func:`film_force_split`, :func:`film_coefficients`;
- statics: :func:`find_equilibrium`, :func:`equilibrium_locus`;
- linear analysis: :func:`linearize`, :func:`stability_vs_speed`;
- transients: :func:`simulate` (a :class:`Simulation`), analysed by :func:`summarize`.
"""

from importlib.metadata import version as _version

from ._caches import ensure_cache_dirs

ensure_cache_dirs()  # before numba and matplotlib are imported by the modules below

from .analysis import RunSummary, WindowSummary, summarize
from .equilibrium import Equilibrium, EquilibriumLocus, equilibrium_locus, find_equilibrium
from .errors import ContactError, EquilibriumError, InputError, OilwhirlError, SimulationError
from .film import (
    FilmForce,
    eccentricity_ratio,
    film_coefficients,
    film_force,
    film_force_split,
    sommerfeld_number,
)
from .linear import LinearModel, linearize
from .model import Bearing, Case, Controller, Rotor, paper_case
from .stability import StabilityAnalysis, speed_grid, stability_vs_speed
from .transient import Simulation, simulate

__version__ = _version("oilwhirl")

from .study import Study, load_study
from .sweeping import sweep

__all__ = [
    "Bearing",
    "Case",
    "ContactError",
    "Controller",
    "Equilibrium",
    "EquilibriumError",
    "EquilibriumLocus",
    "FilmForce",
    "InputError",
    "LinearModel",
    "OilwhirlError",
    "Rotor",
    "RunSummary",
    "Simulation",
    "SimulationError",
    "StabilityAnalysis",
    "Study",
    "WindowSummary",
    "__version__",
    "eccentricity_ratio",
    "equilibrium_locus",
    "film_coefficients",
    "film_force",
    "film_force_split",
    "find_equilibrium",
    "linearize",
    "load_study",
    "paper_case",
    "simulate",
    "sommerfeld_number",
    "speed_grid",
    "stability_vs_speed",
    "summarize",
    "sweep",
]
