"""What a system hands to the integrators: its compiled functions, of fixed signatures.

The integrators (:mod:`oilwhirl.solvers.integrators`) know no physics. A system is an ODE
``y' = f(t, y; p)`` given by three compiled functions and a flag:

- ``rhs(t, y, p, out) -> int``: ``f`` into ``out``; non-zero when ``y`` lies outside the
  system's domain (for the rotor: the journal on or beyond the shell), which makes the
  integrator reject the step and retry smaller;
- ``jacobian(t, y, p, jac, dfdt) -> int``: ``df/dy`` into ``jac`` and ``df/dt`` into
  ``dfdt`` (Rodas4 needs both, exactly);
- ``gap(y, p) -> float``: how far into its domain boundary ``y`` is (for the rotor the
  film's eccentricity ratio; >= the contact ratio stops the run);
- ``second_order``: ``y = (x, x')`` with ``dx/dt`` the second half of ``y``, so that
  Rodas4 may solve through a half-size Schur complement;
- ``variational_of``: for the variational equations of an ``n``-state system (size
  ``(n + 1)^2``, :mod:`oilwhirl.systems.variational`), that ``n``, so that Rodas4 factors
  one ``n x n`` block instead of the whole matrix (0: any other system).

``p`` is the system's parameter vector (float64). The signatures below are the contract;
the functions are numba dispatchers compiled for exactly them.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

import numpy as np
from numba import types

from oilwhirl.kernels import UNCOUNTED

if TYPE_CHECKING:
    from oilwhirl.results.statics import Equilibrium

__all__ = ["GAP_SIGNATURE", "JACOBIAN_SIGNATURE", "RHS_SIGNATURE", "ModalSystem", "RotorSystem",
           "System", "compile_function"]

_V = types.float64[::1]
RHS_SIGNATURE = types.int64(types.float64, _V, _V, _V)
JACOBIAN_SIGNATURE = types.int64(types.float64, _V, _V, types.float64[:, ::1], _V)
GAP_SIGNATURE = types.float64(_V, _V)


def compile_function(signature: Any, function: Any, *, allocates: bool = False) -> Any:
    """``function`` compiled by numba for exactly ``signature`` (cached on disk): one of a
    :class:`System`'s functions.

    A function that allocates no array is compiled without numba's reference counting
    (:data:`oilwhirl.kernels.UNCOUNTED`); ``allocates=True`` (the variational equations,
    which make their scratch) keeps it.
    """
    from numba import njit  # noqa: PLC0415 - numba's compiler only where a system is built

    options: dict[str, Any] = {} if allocates else UNCOUNTED
    return njit(signature, cache=True, error_model="numpy", **options)(function)


@dataclass(frozen=True)
class System:
    """A system of ODEs for the integrators (see the module docstring)."""

    name: str
    size: int
    rhs: Any
    jacobian: Any
    gap: Any
    second_order: bool = False
    variational_of: int = 0


@runtime_checkable
class RotorSystem(Protocol):
    """What every analysis is given: a system that knows its own equations.

    The analyses size everything from ``size`` and never read the case's rotor or
    bearings themselves. Implementations: the paper's rigid rotor
    (:class:`oilwhirl.systems.rigid.RigidRotor`), the Jeffcott rotor
    (:class:`oilwhirl.systems.jeffcott.JeffcottRotor`), beam rotors
    (:class:`oilwhirl.systems.beam.BeamRotor`) and the tilting rigid rotor
    (:class:`oilwhirl.systems.tilting.TiltingRotor`).

    Optionally a system names ``orbit_station``, the station whose path
    :meth:`orbit_measures` gives as ``amplitude`` and ``orbit_position`` (results and
    figures name it; :func:`orbit_station`), and ``explicit_method`` (``"dp5"`` or
    ``"dop853"``), the explicit integrator that the periodic-orbit analyses' ``"auto"``
    tries first (:func:`oilwhirl.solvers.variational.explicit_method`; dp5 if it names
    none).
    """

    @property
    def size(self) -> int:
        """Number of states."""
        ...

    @property
    def name(self) -> str:
        """The model's name (``"rigid"``, ``"jeffcott"``, ``"beam"``)."""
        ...

    def parameters(self, speed: float, *, acceleration: float = 0.0,
                   phase: float = 0.0) -> np.ndarray:
        """The compiled functions' parameter vector at ``speed`` (rad/s), its rate
        ``acceleration`` (rad/s^2) and the unbalance angle ``phase`` at t = 0."""
        ...

    def equations(self) -> System:
        """Right-hand side, Jacobian and gap, compiled for the integrators."""
        ...

    def variational(self, *, with_jacobian: bool) -> System:
        """The state with Phi = dx/dx0, dx/d omega0 and the integral of tr J."""
        ...

    def state_scale(self, speed: float) -> np.ndarray:
        """The size of each state (residuals, Newton steps and tolerances are measured
        in it)."""
        ...

    def error_control(self, speed: float, atol: float
                      ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(atol_state, error_weights, error_atol)`` for the integrators, ``atol`` in
        the units of :meth:`state_scale`."""
        ...

    def orbit_measures(self, states: np.ndarray) -> dict[str, Any]:
        """What the samples of a periodic orbit (one row per instant) measure, by name
        (the rotor: the film's largest eccentricity ratio, the journal's displacement)."""
        ...


def orbit_station(system: object) -> str:
    """The station whose orbit a system's periodic-orbit measures show (its
    ``orbit_station``; "orbit" for a system that names none)."""
    return str(getattr(system, "orbit_station", "orbit"))


@runtime_checkable
class ModalSystem(RotorSystem, Protocol):
    """A rotor described by a case (:func:`oilwhirl.systems.rigid.system_for`): it names
    its stations and journals, builds its static state from its journals' equilibrium
    (for the modes, :mod:`oilwhirl.analyses.modes`) and says what a transient shows."""

    @property
    def stations(self) -> tuple[tuple[str, int], ...]:
        """The rotor's stations (journals, discs, a beam's nodes): a name and a number
        (the index of its y position in the state, or a beam's node); where each is,
        :meth:`station_motion` says."""
        ...

    @property
    def journals(self) -> tuple[int, ...]:
        """The index of each journal's y position in the state, bearing by bearing."""
        ...

    def static_state(self, equilibrium: Equilibrium) -> np.ndarray:
        """The static positions (the state's first half) at ``equilibrium``
        (:func:`oilwhirl.analyses.equilibrium.find_equilibrium` of the same case)."""
        ...

    def station_motion(self, positions: np.ndarray) -> np.ndarray:
        """Each station's (y, z) from the state's first half ``positions`` (..., n):
        shape (..., stations, 2)."""
        ...

    def transient_outputs(self, t: np.ndarray, y: np.ndarray, yp: np.ndarray,
                          params: np.ndarray, phase: np.ndarray) -> dict[str, Any]:
        """A transient's histories by the names of the fields of
        :class:`~oilwhirl.results.transient.Simulation` (sample k under the parameter
        row ``params[phase[k]]``)."""
        ...
