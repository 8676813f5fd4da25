"""The decorator of oilwhirl's compiled film and statics kernels: numba's ``njit`` with
the options every kernel uses, or the plain Python function in a process that computes
one static point.

One equilibrium or one linearisation of a closed-form film is a few microseconds of
arithmetic, but loading numba and its cached machine code takes 0.7-1 s: most of what
``oilwhirl equilibrium`` used to take. Such a command calls :func:`interpret` before it
imports any kernel module; every function decorated with :func:`kernel` is then its
own Python function, the same source computing the same floating-point operations
(``tests/test_kernels.py`` compares the two on the rotor corpus), and numba is never
imported. A module that needs numba itself (the integrators, the systems' equations of
motion) cannot be imported in such a process: the import fails at once with a message
naming this module, instead of a typing error deep in a compilation.

Kernels of the integrators and systems, with explicit signatures and first-class
function types, use ``numba.njit`` directly: they only ever run compiled. Those that
allocate no array add :data:`UNCOUNTED` to its options.
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Sequence
from importlib.machinery import ModuleSpec
from types import ModuleType
from typing import Any, TypeVar, cast, overload

__all__ = ["UNCOUNTED", "interpret", "interpreted", "kernel"]

F = TypeVar("F", bound=Callable[..., Any])

_STATE = {"interpreted": False, "defined": False}

UNCOUNTED: dict[str, Any] = {"_nrt": False}
"""``numba.njit`` options of a compiled function that allocates no array: numba's
reference counting (its NRT) off. Such a function only reads and writes the arrays it
is given; with the counting on, every call raised and lowered each array argument's
count by an atomic instruction that numba's pruning did not remove where the function
branches (contact, film model), and in the integrators' helpers alike: 58 % of the
time of the paper's 40 s transient (perf, 2026-12-18). Compiling such a function with
it fails at once if it does allocate."""


@overload
def kernel(function: F, /) -> F: ...
@overload
def kernel(*, inline: bool = False) -> Callable[[F], F]: ...
def kernel(function: F | None = None, /, *, inline: bool = False) -> F | Callable[[F], F]:
    """``@kernel`` or ``@kernel(inline=True)``: ``numba.njit(cache=True,
    error_model="numpy")`` (``inline="always"`` if asked), or ``function`` itself after
    :func:`interpret`.

    ``error_model="numpy"`` makes a division by zero give inf or nan instead of raising;
    the kernels that run interpreted divide only inside the clearance, where the two
    agree."""

    def decorate(fn: F) -> F:
        _STATE["defined"] = True
        if _STATE["interpreted"]:
            return fn
        from numba import njit  # noqa: PLC0415 - only where a kernel is compiled

        return cast(F, njit(cache=True, error_model="numpy",
                            inline="always" if inline else "never")(fn))

    return decorate if function is None else decorate(function)


def interpret() -> bool:
    """Run every :func:`kernel` of this process as Python and refuse to import numba;
    whether the process now does.

    Only a process that has imported no kernel module yet can (the command line's, for
    one static point of a closed-form film): where one was imported, its kernels are
    compiled and would call the interpreted ones, so the process stays compiled and
    this returns False."""
    if not _STATE["interpreted"]:
        if _STATE["defined"] or "numba" in sys.modules:
            return False
        _STATE["interpreted"] = True
        sys.meta_path.insert(0, _NoNumba())
    return True


def interpreted() -> bool:
    """Whether this process runs its kernels as Python (:func:`interpret`)."""
    return _STATE["interpreted"]


class _NoNumba:
    """An import finder that refuses numba, with the reason."""

    def find_spec(self, name: str, path: Sequence[str] | None = None,
                  target: ModuleType | None = None) -> ModuleSpec | None:
        if name == "numba" or name.startswith("numba."):
            raise ImportError(
                f"{name} imported in a process that runs its kernels as Python "
                "(oilwhirl.kernels.interpret): this computation needs the compiled "
                "kernels; start it in a process of its own")
        return None
