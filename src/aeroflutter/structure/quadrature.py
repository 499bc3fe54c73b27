"""Gauss-Legendre quadrature over beam elements and spans.

The 5-point rule on [0, 1] (:data:`GAUSS_XI`, :data:`GAUSS_WEIGHT`) is the one every
structural producer integrates with: the FE element matrices (per-length properties
evaluated at the Gauss points of each element, thesis eqs. (4.76), (4.99), (4.105)-(4.113)),
the flexibility integrals of the elements and of the influence coefficients (thesis eqs.
(4.12), (4.15), (4.23)) and the lumped masses of the concentrated-mass model.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "GAUSS_WEIGHT",
    "GAUSS_XI",
    "at_gauss_points",
    "flexibility_integral",
    "gauss_stations",
    "integrate_products",
    "unit_gauss_rule",
]

FloatArray = NDArray[np.float64]


def unit_gauss_rule(points: int) -> tuple[FloatArray, FloatArray]:
    """The ``points``-point Gauss-Legendre rule on [0, 1]: abscissae and weights (sum 1)."""
    x, w = np.polynomial.legendre.leggauss(points)
    return 0.5 * (x + 1.0), 0.5 * w


GAUSS_XI, GAUSS_WEIGHT = unit_gauss_rule(5)
"""The 5-point rule on [0, 1]: Gauss points and weights (sum 1)."""
GAUSS_XI.setflags(write=False)
GAUSS_WEIGHT.setflags(write=False)


def gauss_stations(
    start: FloatArray,
    length: FloatArray,
    xi: FloatArray = GAUSS_XI,
    weight: FloatArray = GAUSS_WEIGHT,
) -> tuple[FloatArray, FloatArray]:
    """Stations and weights of a rule on the intervals [start, start + length].

    ``start`` and ``length`` have one shape (any); the results have that shape with one
    more axis, the rule's points (default the 5-point :data:`GAUSS_XI`, :data:`GAUSS_WEIGHT`).
    """
    return start[..., None] + length[..., None] * xi, length[..., None] * weight


def at_gauss_points(values: ArrayLike, n_el: int) -> FloatArray:
    """Property as (n_el, n_g): per element (n_el,) broadcast, or already at Gauss points."""
    v = np.asarray(values, dtype=float)
    if v.ndim == 0:
        v = np.full(n_el, float(v))
    if v.ndim == 1:
        v = np.repeat(v[:, None], GAUSS_XI.size, axis=1)
    if v.shape != (n_el, GAUSS_XI.size):
        raise ValueError(f"property shape {v.shape}: expected ({n_el},) or ({n_el}, 5)")
    return v


def integrate_products(
    weight: FloatArray, a: FloatArray, b: FloatArray, length: FloatArray
) -> FloatArray:
    """int_0^L weight a^T b dx over the Gauss points: (n_el, n_g) x (n_el, n_g, i) x j."""
    return np.einsum("eg,egi,egj->eij", weight * GAUSS_WEIGHT * length[:, None], a, b)


def flexibility_integral(inverse: FloatArray, power: int, length: FloatArray) -> FloatArray:
    """int_0^L (L - x)^power / P(x) dx by Gauss quadrature; ``inverse`` = 1 / P at the points."""
    arm = (1.0 - GAUSS_XI)[None, :] * length[:, None]
    return (inverse * arm**power * GAUSS_WEIGHT).sum(axis=1) * length
