"""Raimondi and Boyd's full (360 degree) journal bearing, as published.

A. A. Raimondi and J. Boyd, A solution for the finite journal bearing and its
application to analysis and design, Parts I-III, ASLE Transactions 1 (1958) 159-209: the
Reynolds equation solved by relaxation for a plain bearing fed at the line of maximum
film thickness (p = 0 there), with the Reynolds (Swift-Stieber) condition at the end of
the film. Transcribed from their design table as reprinted in J. E. Shigley and
C. R. Mischke, *Mechanical Engineering Design* (chapter "Lubrication and Journal
Bearings", table of dimensionless performance parameters for full journal bearings with
side flow), three significant figures.

Columns: eccentricity ratio, Sommerfeld number S = (r/c)^2 eta N / P (N in rev/s,
P = W / (L D)), attitude angle (deg), friction variable (r/c) f, flow variable
Q / (r c N L) (the flow into the film) and side-flow ratio Q_s / Q.

Data only: the chart of ``oilwhirl bearing --chart`` draws it beside the solution, and
the tests check the finite film against it.
"""

from __future__ import annotations

__all__ = ["FULL_BEARING", "LONG_BEARING"]

FULL_BEARING: dict[float, tuple[tuple[float, float, float, float, float, float], ...]] = {
    1.0: (
        (0.1, 1.33, 79.5, 26.4, 3.37, 0.150),
        (0.2, 0.631, 74.02, 12.8, 3.59, 0.280),
        (0.4, 0.264, 63.10, 5.79, 3.99, 0.497),
        (0.6, 0.121, 50.58, 3.22, 4.33, 0.680),
        (0.8, 0.0446, 36.24, 1.70, 4.62, 0.842),
        (0.9, 0.0188, 26.45, 1.05, 4.74, 0.919),
        (0.97, 0.00474, 15.47, 0.514, 4.82, 0.973),
    ),
    0.5: (
        (0.1, 4.31, 81.62, 85.6, 3.43, 0.173),
        (0.2, 2.03, 74.94, 40.9, 3.72, 0.318),
        (0.4, 0.779, 61.45, 17.0, 4.29, 0.552),
        (0.6, 0.319, 48.14, 8.10, 4.85, 0.730),
        (0.8, 0.0923, 33.31, 3.26, 5.41, 0.874),
        (0.9, 0.0313, 23.66, 1.60, 5.69, 0.939),
        (0.97, 0.00609, 13.75, 0.61, 5.88, 0.980),
    ),
    0.25: (
        (0.1, 16.2, 82.31, 322.0, 3.45, 0.180),
        (0.2, 7.57, 75.18, 153.0, 3.76, 0.330),
        (0.4, 2.83, 60.86, 61.1, 4.37, 0.567),
        (0.6, 1.07, 46.72, 26.7, 4.99, 0.746),
        (0.8, 0.261, 31.04, 8.80, 5.60, 0.884),
        (0.9, 0.0736, 21.85, 3.50, 5.91, 0.945),
        (0.97, 0.0101, 12.22, 0.922, 6.12, 0.984),
    ),
}
"""L/D -> rows (eps, S, attitude deg, (r/c) f, Q/(r c N L), Q_s/Q)."""

LONG_BEARING: tuple[tuple[float, float, float], ...] = (
    (0.1, 0.240, 69.10),
    (0.2, 0.123, 67.26),
    (0.4, 0.0626, 61.94),
    (0.6, 0.0389, 54.31),
    (0.8, 0.021, 42.22),
    (0.9, 0.0115, 31.62),
    (0.97, 0.00400, 19.99),
)
"""The same table's infinitely long bearing (L/D = infinity): rows (eps, S, attitude
deg), under the Reynolds condition, which is not the long pi-film of
:mod:`oilwhirl.films.long`."""
