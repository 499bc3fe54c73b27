"""Zero crossings of damping on followed branches: flutter onsets, recoveries, humps.

A crossing is classified along the solver's own sweep parameter, the order in which a
branch's samples are stored: speed for the p-k method, ``1/k`` for the k-method (the V-g
convention: an onset is where the required damping g rises through zero as ``1/k``
increases, whatever the speed does; near a crossing a k-method branch's speed can fold
back, so speed is not a valid parameter there).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import brentq

from aeroflutter.flutter.result import Branch, FlutterPoint

__all__ = ["DAMPING_NOISE", "Crossings", "Refiner", "find_crossings", "refine_root"]

DAMPING_NOISE = 1e-9
"""|g| at or below which a sample counts as zero damping: no sign is read from it."""

Refiner = Callable[[int, int], tuple[float, float, float] | None | Literal[False]]
"""``refine(branch, i)`` -> (speed, frequency, k) of the zero between samples i and i+1;
None when it cannot tell (the crossing is then interpolated), False when the damping jumps
across zero there without passing through it (the branch changed root family)."""


@dataclass(frozen=True, slots=True)
class Crossings:
    """The crossings found on a set of branches and what looked suspicious about them."""

    points: tuple[FlutterPoint, ...]
    notes: tuple[str, ...] = ()


def _signed_samples(g: NDArray[np.float64]) -> NDArray[np.float64]:
    """Sign of each finite sample, 0 within :data:`DAMPING_NOISE` of zero, NaN if not finite."""
    sign = np.sign(g)
    sign[np.abs(g) <= DAMPING_NOISE] = 0.0
    return sign


def find_crossings(
    branches: Sequence[Branch],
    *,
    refine: Refiner | None = None,
) -> Crossings:
    """Every sign change of damping on every branch, sorted by speed.

    A sign change is read between consecutive samples whose damping is clearly nonzero
    (``|g| > DAMPING_NOISE``); samples at zero within that noise carry no sign, so a
    branch that only touches zero (e.g. with negligible aerodynamics) has no crossing.
    Going from negative to positive damping along the sweep (increasing sample index) is
    an ``"onset"`` (``"divergence"`` for a non-oscillatory root), the reverse a
    ``"recovery"``. An onset followed later in the sweep by a recovery on the same branch
    is flagged ``hump``. Without ``refine`` the crossing is interpolated linearly in
    damping between the two samples; a crossing bracketed across samples at zero damping
    is placed at the first of them and noted.

    Parameters
    ----------
    branches : sequence of Branch
        Samples in sweep order.
    refine : callable, optional
        Locates the zero between adjacent samples (see :data:`Refiner`).
    """
    points: list[FlutterPoint] = []
    notes: list[str] = []
    for j, br in enumerate(branches):
        g = br.damping
        sign = _signed_samples(g)
        nonzero = np.flatnonzero(np.isfinite(sign) & (sign != 0.0))
        if nonzero.size and sign[nonzero[0]] > 0.0:
            first = int(nonzero[0])
            notes.append(
                f"{br.label} is unstable (g = {g[first]:.3g}) from the start of the sweep "
                f"(U = {br.speed[0]:.4g}); flutter may lie below the swept range"
            )
        tail = sign[int(nonzero[-1]) + 1 :] if nonzero.size else sign[:0]
        if tail.size and np.all(tail == 0.0) and sign[nonzero[-1]] < 0.0:
            notes.append(
                f"{br.label}: damping reaches zero within {DAMPING_NOISE:g} at the end of the "
                f"sweep (U = {br.speed[int(nonzero[-1]) + 1]:.4g}) without changing sign; "
                "flutter may lie just beyond the swept range"
            )
        change = nonzero[:-1][sign[nonzero[:-1]] != sign[nonzero[1:]]]
        after = nonzero[1:][sign[nonzero[:-1]] != sign[nonzero[1:]]]
        found: list[FlutterPoint] = []  # in sweep order
        for i, m in zip(change, after, strict=True):  # a handful of crossings per branch
            i, m = int(i), int(m)
            rising = sign[m] > 0.0
            if m == i + 1:
                located = refine(j, i) if refine is not None else None
                if located is False:
                    notes.append(
                        f"{br.label}: the damping jumps across zero between U = "
                        f"{br.speed[i]:.4g} and {br.speed[i + 1]:.4g} without passing through "
                        "it (the branch changes root family there): no crossing"
                    )
                    continue
                if located is None:
                    located = _interpolate(br, i)
            else:  # bracketed across samples at zero damping within noise
                located = (
                    float(br.speed[i + 1]),
                    float(br.frequency[i + 1]),
                    float(br.reduced_frequency[i + 1]),
                )
                notes.append(
                    f"{br.label}: damping is zero within {DAMPING_NOISE:g} at "
                    f"{m - i - 1} sample(s) from U = {br.speed[i + 1]:.4g}; the crossing "
                    f"is placed at that grid point"
                )
            speed, omega, k = located
            static = omega == 0.0 or (br.frequency[i] == 0.0 and br.frequency[m] == 0.0)
            kind: Literal["onset", "recovery", "divergence"] = (
                "recovery" if not rising else "divergence" if static else "onset"
            )
            found.append(FlutterPoint(speed, omega, k, j, kind))
        for n, p in enumerate(found):
            if p.kind == "onset" and any(q.kind == "recovery" for q in found[n + 1 :]):
                found[n] = FlutterPoint(p.speed, p.frequency, p.reduced_frequency, j, "onset", True)
        points.extend(found)
    points.sort(key=lambda p: p.speed)
    return Crossings(tuple(points), tuple(notes))


def _interpolate(br: Branch, i: int) -> tuple[float, float, float]:
    g0, g1 = br.damping[i], br.damping[i + 1]
    t = g0 / (g0 - g1) if g1 != g0 else 0.5

    def lerp(a: NDArray[np.float64]) -> float:
        return float(a[i] + t * (a[i + 1] - a[i]))

    return lerp(br.speed), lerp(br.frequency), lerp(br.reduced_frequency)


def refine_root(
    func: Callable[[float], float], lo: float, hi: float, *, xtol: float
) -> float | None:
    """A root of ``func`` in [lo, hi] by Brent's method, or None without a sign change or
    when ``func`` turns non-finite inside the bracket (the caller falls back)."""
    f_lo, f_hi = func(lo), func(hi)
    if not (np.isfinite(f_lo) and np.isfinite(f_hi)) or f_lo * f_hi > 0.0:
        return None
    if f_lo == 0.0:
        return lo
    if f_hi == 0.0:
        return hi

    def finite(x: float) -> float:
        value = func(x)
        if not np.isfinite(value):
            raise _NonFinite
        return value

    try:
        return float(brentq(finite, lo, hi, xtol=xtol, rtol=1e-12, maxiter=100))
    except (_NonFinite, RuntimeError):  # RuntimeError: no convergence in maxiter
        return None


class _NonFinite(Exception):
    """Raised inside :func:`refine_root` to stop Brent's method at a non-finite value."""
