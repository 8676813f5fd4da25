"""Stability boundaries in parameter planes: the curves of bifurcation points, traced.

In a plane of two parameters ``(x, y)`` (the speed or any case parameter, e.g.
``rotor.unbalance_eccentricity``, ``control.kp``) a bifurcation condition is one scalar
equation ``G(x, y) = 0``, whose zero set is a curve, followed by pseudo-arclength
continuation (:mod:`oilwhirl.solvers.arclength`) in ``(x, y)`` scaled to their ranges (or
their logarithms), with the gradient of ``G`` by central differences:

- ``forced``: the periodic unbalance response's stability boundary,
  ``G = ln max |mu|`` of its Floquet multipliers (:func:`oilwhirl.analyses.floquet.floquet`,
  each solve started from the last orbit); each point is typed by the multiplier on the
  unit circle there: period doubling (-1), fold (+1) or Neimark-Sacker (a complex pair);
- ``hopf``: the balanced rotor's linear threshold, ``G = max Re lambda / omega`` of the
  linearised system (eqs. 16-21);
- ``cycle_fold``: the fold of the balanced rotor's whirl cycles
  (:func:`oilwhirl.analyses.whirl.continue_whirl` from the Hopf point to its first fold), speed
  against y, one whirl branch per row of y: where the small stable whirl of a
  supercritical Hopf point ends, or below which no whirl of a subcritical one exists.
  It bounds no stable region of its own, so it is drawn but not shaded.

Curves start where they cross the bottom or top edge of the y-range (found on a grid
of x and refined by Brent's method) and end where they leave the plane. The stable
side is where ``G < 0``.

The plane's model is a case, or any periodically forced system of the protocol
(:class:`~oilwhirl.systems.protocol.RotorSystem`) that can be varied, one with a
``replace_path(path, value)`` returning the system at another value of a parameter:
the ``forced`` curve needs only floquet, so it is traced for such a system too
(``tests/test_generic_systems.py`` traces the folds of the forced Duffing oscillator).

References
----------
.. [1] Yu. A. Kuznetsov, *Elements of Applied Bifurcation Theory*, 3rd ed., Springer
   2004, Ch. 10.3 (continuation of codimension-one bifurcation curves).
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Callable
from typing import Any

import numpy as np

from oilwhirl.analyses.floquet import floquet
from oilwhirl.analyses.linear import linearize
from oilwhirl.analyses.whirl import continue_whirl
from oilwhirl.errors import ConvergenceError, InputError
from oilwhirl.interrupt import InterruptFlag, deferred_interrupt, interrupt_requested
from oilwhirl.model.case import Case, Controller, parameter
from oilwhirl.model.options import BOUNDARY_STEP
from oilwhirl.results.boundary import BoundaryCurve, StabilityBoundary
from oilwhirl.solvers.arclength import correct, tangent
from oilwhirl.solvers.continuation import FAILURES, Step, StepControl, follow
from oilwhirl.solvers.multipliers import crossing_kind
from oilwhirl.solvers.roots import brentq

__all__ = ["BOUNDARY_KINDS", "BoundaryCurve", "StabilityBoundary", "stability_boundary"]

BOUNDARY_KINDS = ("forced", "hopf", "cycle_fold")


def axis_unit(path: str) -> str:
    """The SI unit of an axis ("rad/s" for the speed)."""
    return "rad/s" if path == "speed" else parameter(path).unit


class _Plane:
    """Maps scaled unknowns u = (X, Y) to a case and a speed, and G with its gradient."""

    def __init__(self, case: Case | Any, x: str, y: str, x_range: tuple[float, float],
                 y_range: tuple[float, float], speed: float | None, kind: str,
                 log_x: bool, log_y: bool) -> None:
        self.case, self.x, self.y, self.kind, self.speed = case, x, y, kind, speed
        self.maps = [(x, x_range, log_x), (y, y_range, log_y)]
        self.initial: np.ndarray | None = None  # the last forced orbit, to start from

    def transposed(self) -> _Plane:
        """The same plane with its axes swapped."""
        (x, x_range, log_x), (y, y_range, log_y) = self.maps
        return _Plane(self.case, y, x, y_range, x_range, self.speed, self.kind, log_y, log_x)

    def to_value(self, i: int, s: float) -> float:
        _path, (lo, hi), log = self.maps[i]
        if -1e-9 < s < 0.0 or 1.0 < s < 1.0 + 1e-9:  # on the edge, up to rounding
            s = min(max(s, 0.0), 1.0)
        if log:
            return float(math.exp(math.log(lo) + s * (math.log(hi) - math.log(lo))))
        return float(lo + s * (hi - lo))

    def to_scaled(self, i: int, value: float) -> float:
        _path, (lo, hi), log = self.maps[i]
        if log:
            return (math.log(value) - math.log(lo)) / (math.log(hi) - math.log(lo))
        return (value - lo) / (hi - lo)

    def setup(self, u: np.ndarray) -> tuple[Case | Any, float]:
        case, speed = self.case, self.speed
        for i in (0, 1):
            path = self.maps[i][0]
            value = self.to_value(i, float(u[i]))
            if path == "speed":
                speed = value
            else:
                case = case.replace_path(path, value)
        assert speed is not None
        return case, speed

    def g(self, u: np.ndarray) -> tuple[float, Any]:
        try:
            case, speed = self.setup(u)
        except InputError as exc:  # the curve ran out of the parameter's domain
            raise ConvergenceError(f"the curve left the parameter's domain: {exc}") from exc
        if self.kind == "hopf":
            lam = linearize(case.balanced(), speed).eigenvalues[0]
            return float(lam.real / speed), complex(lam)
        result = floquet(case, speed, initial=self.initial)
        self.initial = result.initial_state
        return float(math.log(result.max_multiplier_modulus)), complex(result.multipliers[0])

    def evaluate(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray, Any]:
        value, critical = self.g(u)
        start = self.initial
        grad = np.empty((1, 2))
        h = 1e-4
        for i in (0, 1):
            # Central differences, one-sided at the plane's edges (a parameter such as
            # kp = 0 may have no values beyond them).
            a, b = max(u[i] - h, 0.0), min(u[i] + h, 1.0)
            lo, hi = u.copy(), u.copy()
            lo[i], hi[i] = a, b
            grad[0, i] = (self.g(hi)[0] - self.g(lo)[0]) / (b - a)
            self.initial = start
        return np.array([value]), grad, critical


def _kind_of(kind: str, z: complex) -> str:
    return "hopf" if kind == "hopf" else crossing_kind(z)


def _edge_roots(plane: _Plane, y_edge: float, points: int) -> list[float]:
    """Scaled x where G changes sign along the edge y = y_edge."""
    xs = np.linspace(0.0, 1.0, points)
    values: list[float | None] = []
    for x in xs:
        if interrupt_requested():
            return []
        try:
            values.append(plane.g(np.array([x, y_edge]))[0])
        except FAILURES:
            values.append(None)
    roots = []
    for k in range(points - 1):
        a, b = values[k], values[k + 1]
        if a is None or b is None or (a < 0) == (b < 0):
            continue
        plane.initial = None
        roots.append(float(brentq(lambda s: plane.g(np.array([s, y_edge]))[0], xs[k],
                                  xs[k + 1], xtol=1e-9)))
    return roots


def _trace(plane: _Plane, u: np.ndarray, direction: float, step: float, tol: float,
           max_points: int
           ) -> tuple[list[np.ndarray], list[complex], list[tuple[bool, bool]], str]:
    """Follow G = 0 from u into the plane (y moving in ``direction`` first)."""
    along_y = np.array([0.0, 1.0])
    u, jac, critical, _n, _res = correct(plane.evaluate, u, along_y, tol, 12)
    t = tangent(jac, None, 1.0)
    if t[1] * direction < 0:
        t = -t
    points, crit, below = [u.copy()], [critical], [(bool(jac[0, 0] > 0),
                                                    bool(jac[0, 1] > 0))]

    def land_on_edge(u_: np.ndarray, t_: np.ndarray, h: float) -> float:
        """The last step lands on the plane's edge instead of beyond it."""
        exits = [(edge - u_[i]) / t_[i] for i in (0, 1) for edge in (0.0, 1.0)
                 if t_[i] != 0 and (edge - u_[i]) / t_[i] > 1e-12]
        return min(h, min(exits, default=h))

    def on_step(taken: Step) -> str | None:
        points.append(taken.u_new.copy())
        crit.append(taken.extra_new)
        below.append((bool(taken.jac_new[0, 0] > 0), bool(taken.jac_new[0, 1] > 0)))
        u_ = taken.u_new
        if not (1e-6 < u_[0] < 1 - 1e-6 and 1e-6 < u_[1] < 1 - 1e-6):
            return "the curve reached the edge of the plane"
        return None

    ended = follow(plane.evaluate, u, t,
                   StepControl(step=step, max_step=2 * step, min_step=step / 64, tol=tol,
                               grow=1.3, shrink=0.6),
                   on_step=on_step, points=lambda: len(points), max_points=max_points,
                   describe=lambda u_: (f"({plane.to_value(0, u_[0]):.6g}, "
                                        f"{plane.to_value(1, u_[1]):.6g})"),
                   noun="curve", limit=land_on_edge)
    message = ended.message
    return points, crit, below, message


def _trace_rows(plane: _Plane, x0: float, y_edge: float, direction: float, step: float
                ) -> tuple[list[np.ndarray], list[complex], list[tuple[bool, bool]], str]:
    """Natural-parameter continuation in y with Brent's method in x: where G is not
    smooth enough for Newton (two multipliers meeting on the unit circle and splitting
    into a complex pair, as under a PD law), but still changes sign across the curve,
    which must then be a graph x(y)."""
    points: list[np.ndarray] = []
    crit: list[complex] = []
    below: list[tuple[bool, bool]] = []
    x = x0
    y = y_edge
    message = "the curve reached the edge of the plane"
    while 0.0 <= y <= 1.0:
        def g_at(s: float, y_: float = y) -> float:
            return plane.g(np.array([s, y_]))[0]

        try:
            width = 0.5 * step
            lo, hi = max(0.0, x - width), min(1.0, x + width)
            g_lo, g_hi = g_at(lo), g_at(hi)
            while (g_lo < 0) == (g_hi < 0) and (lo > 0.0 or hi < 1.0):
                width *= 2
                lo, hi = max(0.0, x - width), min(1.0, x + width)
                g_lo, g_hi = g_at(lo), g_at(hi)
            if (g_lo < 0) == (g_hi < 0):
                message = f"the curve ends near y = {plane.to_value(1, y):.6g}"
                if points:  # it left through a side: find where on that edge
                    edge = 1.0 if x > 0.5 else 0.0
                    y_prev = float(points[-1][1])

                    def g_edge(t: float, e: float = edge) -> float:
                        return plane.g(np.array([e, t]))[0]

                    if (g_edge(y_prev) < 0) != (g_edge(y) < 0):
                        y_out = float(brentq(g_edge, min(y_prev, y), max(y_prev, y),
                                             xtol=1e-9))
                        points.append(np.array([edge, y_out]))
                        crit.append(plane.g(np.array([edge, y_out]))[1])
                        below.append(below[-1])
                        message = "the curve reached the edge of the plane"
                break
            x = float(brentq(g_at, lo, hi, xtol=1e-9))
            _value, critical = plane.g(np.array([x, y]))
        except FAILURES as exc:
            message = f"the curve stops at y = {plane.to_value(1, y):.6g}: {exc}"
            break
        points.append(np.array([x, y]))
        crit.append(critical)
        # Rows give the side in x; in y the side follows from G one step further on.
        ahead = min(1.0, max(0.0, y + direction * 1e-3))
        g_ahead = plane.g(np.array([x, ahead]))[0] if ahead != y else 0.0
        below.append((bool(g_hi > 0), bool((g_ahead > 0) == (ahead > y))))
        if y in (0.0, 1.0) and len(points) > 1:
            break
        y = min(1.0, max(0.0, y + direction * step))
    return points, crit, below, message


def _near_traced(u: np.ndarray, traced: list[np.ndarray], gap: float) -> bool:
    return any(np.min(np.hypot(*(pts - u).T)) < gap for pts in traced)


def stability_boundary(case: Case | Any, x: str, y: str, x_range: tuple[float, float],
                       y_range: tuple[float, float], *, control: Controller | None = None,
                       kinds: tuple[str, ...] = (
                           "forced", "hopf"), speed: float | None = None,
                       log_x: bool = False, log_y: bool = False, step: float = BOUNDARY_STEP,
                       edge_points: int = 24, tol: float = 1e-9, max_points: int = 200,
                       progress: Callable[[float, float], None] | None = None
                       ) -> StabilityBoundary:
    """Trace the bifurcation curves of ``kinds`` in the plane (``x``, ``y``).

    Parameters
    ----------
    case : Case, or a forced system with ``replace_path``
        The model (module docstring: a system other than a case has the ``forced``
        curve only).
    control : Controller, optional
        The shell law instead of the case's own.
    x, y : str
        ``"speed"`` or a dotted case path (``"rotor.unbalance_eccentricity"``,
        ``"control.kp"``, ...), or a path the system's ``replace_path`` knows; not the
        same twice.
    x_range, y_range : (float, float)
        SI units, increasing.
    kinds : tuple of {"forced", "hopf"}
    speed : float, optional
        rad/s, needed when neither axis is the speed.
    log_x, log_y : bool
        Continue in the logarithm of the axis (positive ranges).
    step : float
        Arclength step as a fraction of the plane's (scaled) side.
    edge_points : int
        Grid along the bottom and top edges where the curves are looked for.
    tol : float
        Residual of G at every point.
    """
    if not isinstance(case, Case):
        _check_system(case, x, y, x_range, y_range, kinds, control)
    elif control is not None:
        case = case.with_control(control)
    _check_plane(case, x, y, x_range, y_range, kinds, speed, log_x, log_y)
    curves: list[BoundaryCurve] = []
    messages: list[str] = []
    missed: list[str] = []
    status, stopped = "ok", ""
    with deferred_interrupt() as sigint:
        for kind in kinds:
            if kind == "cycle_fold":
                found, why = _cycle_folds(case, x, y, x_range, y_range, log_y, step)
                curves.extend(found)
                messages.append(f"cycle_fold: {why}")
            else:
                plane = _Plane(case, x, y, x_range, y_range, speed, kind, log_x, log_y)
                missed += _trace_kind(plane, kind, step, tol, edge_points, max_points,
                                      curves, messages, sigint)
            if progress is not None:
                progress(kinds.index(kind) + 1, len(kinds))
            if sigint.requested:
                status = "interrupted"
                stopped = (f"interrupted while tracing the {kind} curves; the curves "
                           "finished before are kept")
                break
    if status == "ok" and missed:
        status = "incomplete"
        stopped = (f"{len(missed)} boundary crossing(s) not traced, so the stable region "
                   f"is not known: {missed[0]}")
        messages.extend(missed)
    return StabilityBoundary(case=case, x=x, y=y,
                             x_range=(float(x_range[0]), float(x_range[1])),
                             y_range=(float(y_range[0]), float(y_range[1])), speed=speed,
                             curves=tuple(curves), messages=tuple(messages),
                             log_x=log_x, log_y=log_y, status=status,
                             message=stopped or "every curve found was traced")


def _check_system(system: Any, x: str, y: str, x_range: tuple[float, float],
                  y_range: tuple[float, float], kinds: tuple[str, ...],
                  control: Controller | None) -> None:
    """InputError for a system other than a case that this plane cannot vary."""
    if not callable(getattr(system, "replace_path", None)):
        raise InputError(f"a boundary varies its model's parameters: the {system!r} "
                         "system has no replace_path(path, value)")
    if control is not None:
        raise InputError("control= is a case's shell law; this system has none")
    if set(kinds) - {"forced"}:
        raise InputError("a system other than a case has the forced curve only (the Hopf "
                         "and cycle-fold curves linearise a rotor's equilibrium)")
    for path, (lo, hi) in ((x, x_range), (y, y_range)):
        if path != "speed":
            for value in (lo, hi):
                system.replace_path(path, value)  # its own InputError for a bad path


def _check_plane(case: Case | Any, x: str, y: str, x_range: tuple[float, float],
                 y_range: tuple[float, float], kinds: tuple[str, ...], speed: float | None,
                 log_x: bool, log_y: bool) -> None:
    """InputError for a plane that cannot be traced, before anything is."""
    for path in (x, y):
        if path != "speed" and isinstance(case, Case):
            spec = parameter(path)
            if spec.kind == "choice":
                raise InputError(f"{path} is a choice, not a number to draw a boundary in")
    if x == y:
        raise InputError(f"the two axes must differ (both are {x!r})")
    if "speed" not in (x, y) and not (speed is not None and speed > 0):
        raise InputError("a plane without the speed needs a fixed speed (--speed)")
    if "speed" in (x, y) and speed is not None:
        raise InputError("speed is an axis of this plane: a fixed speed would be ignored")
    for name, (lo, hi), log in (("x", x_range, log_x), ("y", y_range, log_y)):
        if not (math.isfinite(lo) and math.isfinite(hi) and hi > lo):
            raise InputError(f"the {name} range must be increasing, got {lo:g}:{hi:g}")
        if log and lo <= 0:
            raise InputError(f"a logarithmic {name} axis needs a positive range, got "
                             f"{lo:g}:{hi:g}")
    for kind in kinds:
        if kind not in BOUNDARY_KINDS:
            raise InputError(f"unknown boundary {kind!r}; expected one of "
                             f"{', '.join(BOUNDARY_KINDS)}")
    if "cycle_fold" in kinds and x != "speed":
        raise InputError("the cycle_fold curve needs the speed as the x axis (--x speed)")
    # Validate the corners: a value out of a parameter's domain is an input error here,
    # before anything is traced.
    probe = _Plane(case, x, y, x_range, y_range, speed, "hopf", log_x, log_y)
    for corner in ((0.0, 0.0), (1.0, 1.0)):
        probe.setup(np.array(corner))


def _trace_kind(plane: _Plane, kind: str, step: float, tol: float, edge_points: int,
                max_points: int, curves: list[BoundaryCurve], messages: list[str],
                sigint: InterruptFlag) -> list[str]:
    """Every curve of ``kind`` that crosses an edge of the plane, into ``curves``; the
    sign changes of G that no traced curve accounts for, as sentences.

    The left and right edges are searched as the bottom and top of the transposed
    plane, so that swapping the axes gives the same curves."""
    traced: list[np.ndarray] = []  # scaled points of the traced curves, in plane's axes
    missed: list[str] = []
    for view, swap in ((plane, False), (plane.transposed(), True)):
        starts = [(s, 0.0, 1.0) for s in _edge_roots(view, 0.0, edge_points)]
        starts += [(s, 1.0, -1.0) for s in _edge_roots(view, 1.0, edge_points)]
        for s, y_edge, direction in starts:
            if sigint.requested:
                return missed
            u0 = np.array([s, y_edge])
            if _near_traced(u0[::-1] if swap else u0, traced, 0.5 * step):
                continue
            pts, crit, below, message = _trace_from(view, u0, direction, step, tol,
                                                    max_points, sigint)
            where = (f"({view.to_value(0, s):.6g}, {view.to_value(1, y_edge):.6g})"
                     if not swap else
                     f"({view.to_value(1, y_edge):.6g}, {view.to_value(0, s):.6g})")
            if len(pts) < 2:
                messages.append(f"{kind}: no curve from {where}: {message}")
                missed.append(f"G of {kind} changes sign at {where} on the edge, but no "
                              f"curve could be traced from there ({message})")
                continue
            arr = np.array(pts)
            traced.append(arr[:, ::-1] if swap else arr)
            messages.append(f"{kind}: {message}")
            found = _split_by_type(view, kind, arr, crit, below)
            curves.extend(c.transposed() if swap else c for c in found)
    if not sigint.requested:
        inside, signs = _untraced_inside(plane, kind, traced)
        missed += inside
        if not traced and not missed and signs:
            side = "stable" if signs == {True} else "unstable"
            messages.append(f"{kind}: no curve in the plane: {side} at every point sampled "
                            f"({_INSIDE_GRID} x {_INSIDE_GRID} and the edges)")
    return missed


def _trace_from(view: _Plane, u0: np.ndarray, direction: float, step: float, tol: float,
                max_points: int, sigint: InterruptFlag
                ) -> tuple[list[np.ndarray], list[complex], list[tuple[bool, bool]], str]:
    """Pseudo-arclength from an edge root; row by row where G is not smooth enough."""
    view.initial = None
    try:
        pts, crit, below, message = _trace(view, u0, direction, step, tol, max_points)
    except FAILURES as exc:
        pts, crit, below, message = [], [], [], str(exc)
    if not sigint.requested and (len(pts) < 3 or not message.startswith("the curve reached")):
        # Newton on G failed early: G is not smooth here; fall back on rows.
        why = message
        rows = _trace_rows(view, float(u0[0]), float(u0[1]), direction, step)
        if len(rows[0]) > len(pts):
            pts, crit, below, message = rows
            message += f" (traced row by row in y: arclength failed: {why})"
    return pts, crit, below, message


_INSIDE_GRID = 7
"""Nodes per side of the interior grid on which G is sampled to find curves that no edge
search reached (a closed curve inside the plane)."""


def _untraced_inside(plane: _Plane, kind: str, traced: list[np.ndarray]
                     ) -> tuple[list[str], set[bool]]:
    """Sign changes of G between neighbours of a coarse interior grid with no traced
    curve passing between them (a curve that exists and was not drawn), and the sides
    (G < 0: True) met on the grid."""
    nodes = np.linspace(0.0, 1.0, _INSIDE_GRID)
    values = np.full((_INSIDE_GRID, _INSIDE_GRID), np.nan)
    for i, x in enumerate(nodes):
        for j, y in enumerate(nodes):
            plane.initial = None
            with contextlib.suppress(*FAILURES):
                values[i, j] = plane.g(np.array([x, y]))[0]
    gap = 1.0 / (_INSIDE_GRID - 1)
    missed = []
    for i in range(_INSIDE_GRID):
        for j in range(_INSIDE_GRID):
            for di, dj in ((1, 0), (0, 1)):
                if i + di >= _INSIDE_GRID or j + dj >= _INSIDE_GRID:
                    continue
                a, b = values[i, j], values[i + di, j + dj]
                if not (np.isfinite(a) and np.isfinite(b)) or (a < 0) == (b < 0):
                    continue
                mid = np.array([nodes[i] + di * gap / 2, nodes[j] + dj * gap / 2])
                if not _near_traced(mid, traced, gap):
                    missed.append(
                        f"G of {kind} changes sign between ({plane.to_value(0, nodes[i]):.6g}, "
                        f"{plane.to_value(1, nodes[j]):.6g}) and "
                        f"({plane.to_value(0, nodes[i + di]):.6g}, "
                        f"{plane.to_value(1, nodes[j + dj]):.6g}), where no curve was traced")
    return missed, {bool(v < 0) for v in values.ravel() if np.isfinite(v)}


def _cycle_folds(case: Case, x: str, y: str, x_range: tuple[float, float],
                 y_range: tuple[float, float], log_y: bool, step: float
                 ) -> tuple[list[BoundaryCurve], str]:
    """The first fold of the whirl cycles on rows of y, runs of rows with a fold in the
    speed range joined into curves."""
    plane = _Plane(case, x, y, x_range, y_range, None, "hopf", False, log_y)
    rows = np.linspace(0.0, 1.0, max(3, round(1.0 / step) + 1))
    runs: list[list[tuple[float, float]]] = [[]]
    missing = 0
    for s in rows:
        value = plane.to_value(1, float(s))
        row = case.replace_path(y, value)
        try:
            branch = continue_whirl(row, speed_min=x_range[0], speed_max=x_range[1],
                                    stop_at_fold=True, max_eccentricity_ratio=0.95)
            fold = branch.fold_speed
        except FAILURES:
            fold = None
        if fold is None or not x_range[0] <= fold <= x_range[1]:
            missing += 1
            if runs[-1]:
                runs.append([])
            continue
        runs[-1].append((fold, value))
    curves = [BoundaryCurve("cycle_fold", np.array(run), np.zeros(len(run), dtype=bool),
                            np.zeros(len(run), dtype=bool)) for run in runs if len(run) > 1]
    return curves, (f"{rows.size - missing} of {rows.size} rows of y have a fold of cycles "
                    f"in {x_range[0]:g}-{x_range[1]:g} rad/s")


def _split_by_type(plane: _Plane, kind: str, arr: np.ndarray, crit: list[complex],
                   below: list[tuple[bool, bool]]) -> list[BoundaryCurve]:
    """One BoundaryCurve per run of points of the same bifurcation type (a curve may
    change from period doubling to Neimark-Sacker where the critical multiplier does)."""
    types = [_kind_of(kind, z) for z in crit]
    values = np.array([[plane.to_value(0, a), plane.to_value(1, b)] for a, b in arr])
    out, start = [], 0
    for k in range(1, len(types) + 1):
        if k < len(types) and types[k] == types[start]:
            continue
        stop = min(k + 1, len(types))
        sides = np.array(below[start:stop], dtype=bool).reshape(-1, 2)
        out.append(BoundaryCurve(types[start], values[start:stop], sides[:, 0], sides[:, 1]))
        start = k
    return out
