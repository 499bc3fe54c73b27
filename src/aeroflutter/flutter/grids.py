"""The sweep grids the solvers take: reduced frequencies (k, determinant) or speeds (p-k).

A grid is built once, when a case is validated or by the caller, and travels with the
result (``FlutterResult.grid``) so that plots and reports take their axes from it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from aeroflutter.flutter.arrays import readonly_array

__all__ = ["KGrid", "SpeedGrid", "SweepGrid"]


def _increasing(values: ArrayLike, name: str) -> NDArray[np.float64]:
    a = readonly_array(values)
    if a.ndim != 1 or a.size < 2 or not np.all(np.diff(a) > 0) or not a[0] > 0:
        raise ValueError(f"{name} must be a positive increasing 1-D array of 2 or more values")
    return a


@dataclass(frozen=True, slots=True, eq=False)
class KGrid:
    """Reduced frequencies ``k = omega b_ref / U`` of a k sweep, shape (n_k,), increasing."""

    reduced_frequency: NDArray[np.float64]

    def __post_init__(self) -> None:
        values = _increasing(self.reduced_frequency, "reduced_frequency")
        object.__setattr__(self, "reduced_frequency", values)

    @classmethod
    def linspace(cls, k_min: float, k_max: float, count: int) -> KGrid:
        return cls(np.linspace(k_min, k_max, count))

    @property
    def size(self) -> int:
        return int(self.reduced_frequency.size)

    def describe(self) -> str:
        """``"k = 0.01 .. 2"``: the swept range, for messages."""
        k = self.reduced_frequency
        return f"k = {k[0]:.4g} .. {k[-1]:.4g}"


@dataclass(frozen=True, slots=True, eq=False)
class SpeedGrid:
    """Flight speeds of a p-k sweep (case speed unit), shape (n_u,), increasing."""

    speed: NDArray[np.float64]

    def __post_init__(self) -> None:
        object.__setattr__(self, "speed", _increasing(self.speed, "speed"))

    @classmethod
    def linspace(cls, u_min: float, u_max: float, count: int) -> SpeedGrid:
        return cls(np.linspace(u_min, u_max, count))

    @property
    def size(self) -> int:
        return int(self.speed.size)

    def describe(self) -> str:
        """``"U = 50 .. 450"``: the swept range, for messages."""
        return f"U = {self.speed[0]:.4g} .. {self.speed[-1]:.4g}"


SweepGrid = KGrid | SpeedGrid
