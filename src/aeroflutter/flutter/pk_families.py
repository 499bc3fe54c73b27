"""Root families of the p-k equation that no mode's branch follows.

The p-k equation is nonlinear in the frequency (the aerodynamics depend on k), so at one
speed it can have more solutions than there are modes: near divergence, for instance, the
aerodynamic lag turns a complex pair into two real roots while an oscillatory solution
lives on. Nastran's semantics follow n roots (mode j takes the j-th root by frequency), so
a family can go unfollowed, and a flutter onset on it unseen, although the k-method and
the determinant method find it: at zero damping the p-k root is ``p = i omega`` and the
equation is theirs.

When a branch changes family (its frequency jumps, or drops to a real root) below the
first p-k onset, the neutral points of the equation in the swept speed range are found by
the k-method's eigen-solve,
and from each one that no p-k crossing matches a new branch is followed by continuity
across the speed grid, so that the p-k crossings themselves are found on it.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from aeroflutter.flutter.grids import KGrid
from aeroflutter.flutter.kmethod import KOptions, k_method
from aeroflutter.flutter.pk_roots import PKOptions, follow_root, pk_damping, state_roots
from aeroflutter.flutter.result import Branch, FlutterPoint, WorkCounters
from aeroflutter.flutter.system import GeneralizedSystem
from aeroflutter.flutter.tracking import branch_label

__all__ = ["missed_families"]

_SAME_POINT = 1e-4  # relative speed within which a neutral point is a known p-k crossing
_CONTINUITY = 0.3  # relative change of a root between speeds that ends a followed family
_K_SAMPLES = 400


def _neutral_points(
    system: GeneralizedSystem, speed: NDArray[np.float64], frequencies: NDArray[np.float64]
) -> tuple[tuple[FlutterPoint, ...], WorkCounters]:
    """Zero crossings of the k-method's damping whose speed lies in the sweep, and the
    k-method's work."""
    b = system.reference_semi_chord
    omega = frequencies[frequencies > 0.0]
    k_lo = max(1e-4, 0.5 * float(omega.min()) * b / float(speed[-1]))
    k_hi = min(100.0, 2.0 * float(omega.max()) * b / float(speed[0]))
    if not k_hi > k_lo:
        return (), WorkCounters()
    outcome = k_method(system, KGrid(np.geomspace(k_lo, k_hi, _K_SAMPLES)), KOptions())
    inside = tuple(p for p in outcome.flutter_points if speed[0] <= p.speed <= speed[-1])
    return inside, outcome.work


def _follow_family(
    system: GeneralizedSystem,
    speed: NDArray[np.float64],
    start: FlutterPoint,
    options: PKOptions,
    scale: float,
    counter: list[int],
) -> tuple[slice, NDArray[np.complex128]]:
    """The family through the neutral point ``start``, followed up and down the grid."""
    first = int(np.searchsorted(speed, start.speed))
    roots: dict[int, complex] = {}
    for indices in (range(first, speed.size), range(first - 1, -1, -1)):
        seed = complex(0.0, start.frequency)
        for i in indices:
            p = follow_root(system, float(speed[i]), seed, options, scale, counter)
            if abs(p - seed) > _CONTINUITY * max(abs(seed), 1e-12 * scale):
                break
            roots[i] = seed = p
    lo, hi = min(roots, default=first), max(roots, default=first - 1) + 1
    return slice(lo, hi), np.array([roots[i] for i in range(lo, hi)], dtype=complex)


def _passes_through(branch: Branch, point: FlutterPoint) -> bool:
    """True when ``branch`` is at the point's frequency (within 2 %) at its speed."""
    if not branch.speed[0] <= point.speed <= branch.speed[-1]:
        return False
    frequency = float(np.interp(point.speed, branch.speed, branch.frequency))
    return abs(frequency - point.frequency) <= 0.02 * point.frequency


def missed_families(
    system: GeneralizedSystem,
    speed: NDArray[np.float64],
    found: Sequence[FlutterPoint],
    first_number: int,
    options: PKOptions,
    scale: float,
    counter: list[int],
) -> tuple[tuple[Branch, ...], list[NDArray[np.complex128]], WorkCounters]:
    """Branches of the root families through neutral points that ``found`` lacks.

    Returns the new branches (numbered from ``first_number``), their roots and the work
    of the k sweep and of labelling the branches (``follow_root`` counts in ``counter``). Systems
    with viscous damping are left as they are (the k-method's equation does not hold).
    """
    if np.any(system.damping != 0.0):
        return (), [], WorkCounters()
    b = system.reference_semi_chord
    frequencies = np.concatenate([system.natural_frequencies, [p.frequency for p in found]])
    branches: list[Branch] = []
    roots_of: list[NDArray[np.complex128]] = []
    points, work = _neutral_points(system, speed, frequencies)
    for point in points:
        known = any(abs(p.speed - point.speed) <= _SAME_POINT * point.speed for p in found)
        if known or any(_passes_through(br, point) for br in branches):
            continue  # a p-k crossing already, or on a family just added
        span, roots = _follow_family(system, speed, point, options, scale, counter)
        if roots.size < 2:
            continue
        u = speed[span]
        p_at, vectors = state_roots(system, np.array([point.speed]), np.array([point.frequency]))
        work = work + WorkCounters(eigen_solves=1)
        nearest = int(np.argmin(np.abs(p_at[0] - 1j * point.frequency)))
        mode = branch_label(
            vectors[0, :, nearest], system.mass, system.stiffness, system.dof_labels
        )
        label = f"family {first_number + len(branches)} {mode.split(' ', 2)[2]}"
        freq = np.abs(roots.imag)
        branches.append(Branch(label, u, pk_damping(roots, u, b, scale), freq, freq * b / u))
        roots_of.append(roots)
    return tuple(branches), roots_of, work
