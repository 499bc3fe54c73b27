"""The data of a determinant-method plot: Re D and Im D of the flutter determinant on a
grid. A computation (it expands the determinant through the solver's public functions),
kept apart from :mod:`.plot_data` so that the report, which imports the plot data, never
reaches a solver."""

from __future__ import annotations

import numpy as np

from aeroflutter.flutter.determinant import characteristic_coefficients
from aeroflutter.flutter.grids import KGrid
from aeroflutter.flutter.kmethod import k_method_matrices
from aeroflutter.flutter.result import FlutterResult
from aeroflutter.flutter.system import GeneralizedSystem
from aeroflutter.records.plot_data import DeterminantMap, float_tuple

__all__ = ["determinant_map"]


def determinant_map(
    system: GeneralizedSystem,
    result: FlutterResult,
    *,
    count: int = 200,
    speed_max: float | None = None,
) -> DeterminantMap:
    """Re D and Im D of the flutter determinant on a ``count`` x ``count`` (k, U) grid.

    k spans the result's reduced-frequency grid (geometric), U runs from 0 to
    ``speed_max`` (default: twice the highest flutter point, else the speed of the
    highest in-vacuo frequency at the lowest k). One batched Faddeev-LeVerrier expansion
    over the k values, then the polynomial in X at every U: no eigen-solve.
    """
    grid = result.grid
    if not isinstance(grid, KGrid):
        raise ValueError("the determinant map needs a reduced-frequency grid")
    b = system.reference_semi_chord
    kg = np.asarray(grid.reduced_frequency, dtype=float)
    k = np.geomspace(float(kg.min()), float(kg.max()), count)
    if speed_max is None:
        found = [p.speed for p in result.flutter_points]
        speed_max = (
            2.0 * max(found)
            if found
            else float(system.natural_frequencies.max()) * b / float(k.min())
        )
    u = np.linspace(speed_max / count, speed_max, count)
    coeffs = characteristic_coefficients(k_method_matrices(system, k))  # (n_k, n + 1)
    x = (b / (k[:, None] * u[None, :])) ** 2  # (n_k, n_U)
    n = coeffs.shape[1] - 1
    # D / (X + s)^n with s a scale of X: same signs, no overflow
    s = float(np.median(x))
    t = x / (x + s)
    d = np.zeros(x.shape, dtype=complex)
    for p in range(n + 1):  # Horner in t-scaled form: sum c_p X^(n-p) / (X + s)^n
        d += coeffs[:, p, None] * t ** (n - p) * (s / (x + s)) ** p / s**p
    mag = np.abs(d).max(axis=1, keepdims=True)  # one positive scale per k: signs kept
    mag = np.where(mag > 0, mag, 1.0)
    return DeterminantMap(
        speed=float_tuple(u),
        reduced_frequency=float_tuple(k),
        real=tuple(float_tuple(row) for row in d.real / mag),
        imag=tuple(float_tuple(row) for row in d.imag / mag),
        points=tuple((float(p.speed), float(p.reduced_frequency)) for p in result.flutter_points),
    )
