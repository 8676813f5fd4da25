"""oilwhirl: oil whirl and oil whip of rigid rotors in short journal bearings."""
from .errors import ContactError, EquilibriumError, InputError, OilwhirlError
from .film import (FilmForce, eccentricity_ratio, film_coefficients, film_force,
                   film_force_split, sommerfeld_number)
from .model import Bearing, Case, Controller, Rotor, paper_case
__version__ = "0.1.0"
from .equilibrium import Equilibrium, EquilibriumLocus, equilibrium_locus, find_equilibrium
from .linear import LinearModel, linearize
from .stability import StabilityAnalysis, speed_grid, stability_vs_speed
