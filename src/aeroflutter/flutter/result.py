"""Results of a flutter solve: branches, flutter points, divergence, warnings, work.

Every solver returns the same :class:`FlutterResult`; plots and reports read only this.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from aeroflutter.flutter.arrays import readonly_array
from aeroflutter.flutter.grids import KGrid, SpeedGrid

__all__ = ["Branch", "FlutterPoint", "FlutterResult", "WorkCounters"]


@dataclass(frozen=True, slots=True, eq=False)
class Branch:
    """One aeroelastic mode followed across the sweep.

    Attributes
    ----------
    label : str
        Name, e.g. ``"mode 1 (h)"``: the in-vacuo mode it starts from.
    speed : ndarray, shape (n,)
        Flight speed, case speed unit, in sweep order.
    damping : ndarray, shape (n,)
        k-method: required structural damping g; p-k: Nastran's ``g = 2 Re(p)/Im(p)``
        (for non-oscillatory roots ``2 Re(p) b_ref / (U ln 2)``). Negative is stable.
    frequency : ndarray, shape (n,)
        rad/s.
    reduced_frequency : ndarray, shape (n,)
        ``k = omega b_ref / U``.
    """

    label: str
    speed: NDArray[np.float64]
    damping: NDArray[np.float64]
    frequency: NDArray[np.float64]
    reduced_frequency: NDArray[np.float64]

    def __post_init__(self) -> None:
        n = np.asarray(self.speed).shape
        for name in ("speed", "damping", "frequency", "reduced_frequency"):
            a = readonly_array(getattr(self, name))
            if a.shape != n:
                raise ValueError(f"Branch.{name} has shape {a.shape}, expected {n}")
            object.__setattr__(self, name, a)

    @property
    def frequency_hz(self) -> NDArray[np.float64]:
        """Frequency in Hz."""
        return self.frequency / (2.0 * np.pi)


@dataclass(frozen=True, slots=True)
class FlutterPoint:
    """A zero crossing of damping on one branch.

    Attributes
    ----------
    speed : float
        Case speed unit.
    frequency : float
        rad/s.
    reduced_frequency : float
        ``omega b_ref / U``.
    branch : int
        Index into ``FlutterResult.branches``.
    kind : {"onset", "recovery", "divergence"}
        ``"onset"``: damping goes from negative to positive as speed increases;
        ``"recovery"``: back to negative (the end of a hump mode); ``"divergence"``: a
        non-oscillatory (zero-frequency) root goes unstable, which p-k finds at the
        static divergence speed.
    hump : bool
        True for an onset whose branch later recovers inside the sweep.
    mode : str
        The in-vacuo mode that takes the largest part in the motion at the point (e.g.
        ``"mode 2 (alpha)"``), from the null vector of the flutter matrix there, so that
        every method names the same point the same way; set by ``solve``.
    """

    speed: float
    frequency: float
    reduced_frequency: float
    branch: int
    kind: Literal["onset", "recovery", "divergence"] = "onset"
    hump: bool = False
    mode: str = ""

    @property
    def frequency_hz(self) -> float:
        return self.frequency / (2.0 * np.pi)


@dataclass(frozen=True, slots=True)
class WorkCounters:
    """Work a solver did.

    Attributes
    ----------
    eigen_solves : int
        Matrices whose eigenvalues were computed (a batch of n matrices counts n; the
        determinant method's companion matrices and the 2x2 closed form count too).
    iterations : int
        p-k fixed-point iterations (batched over every speed and mode).
    root_evaluations : int
        Evaluations of a damping or residual function by the root finder.
    """

    eigen_solves: int = 0
    iterations: int = 0
    root_evaluations: int = 0

    def __add__(self, other: WorkCounters) -> WorkCounters:
        return WorkCounters(
            self.eigen_solves + other.eigen_solves,
            self.iterations + other.iterations,
            self.root_evaluations + other.root_evaluations,
        )


@dataclass(frozen=True, slots=True, eq=False)
class FlutterResult:
    """Outcome of one solver run.

    Attributes
    ----------
    method : str
        ``"k"``, ``"pk"`` or ``"determinant"`` (or a user solver's name).
    branches : tuple of Branch
        One per aeroelastic mode (empty for the determinant method).
    flutter_points : tuple of FlutterPoint
        Every zero crossing, onsets and recoveries, sorted by speed.
    divergence_speed : float or None
        Static divergence speed, case speed unit; None when there is none.
    reference_semi_chord : float
        ``b_ref`` used for ``k``.
    warnings : tuple of str
        Numerical trouble and "no flutter in range".
    work : WorkCounters
    grid : KGrid or SpeedGrid or None
        The sweep the solver ran over (None only for results built by hand).
    """

    method: str
    branches: tuple[Branch, ...]
    flutter_points: tuple[FlutterPoint, ...]
    divergence_speed: float | None
    reference_semi_chord: float
    warnings: tuple[str, ...] = ()
    work: WorkCounters = field(default_factory=WorkCounters)
    grid: KGrid | SpeedGrid | None = None

    @property
    def onsets(self) -> tuple[FlutterPoint, ...]:
        """Flutter onsets (damping negative to positive), sorted by speed."""
        return tuple(p for p in self.flutter_points if p.kind == "onset")

    @property
    def critical(self) -> FlutterPoint | None:
        """The lowest-speed flutter onset, or None when there is none in range."""
        onsets = self.onsets
        return onsets[0] if onsets else None
