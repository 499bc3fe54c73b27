"""The p-k method's building blocks: options, the state-matrix roots, Nastran's damping,
and a root followed by continuity (see :mod:`aeroflutter.flutter.pk`)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from aeroflutter.flutter.system import GeneralizedSystem

__all__ = [
    "OSCILLATORY",
    "RIGID_MODE",
    "ZERO_ROOT",
    "PKOptions",
    "branch_damping",
    "follow_root",
    "pk_damping",
    "ranked_roots",
    "state_roots",
]

OSCILLATORY = 1e-9  # |Im p| / scale below which a root is non-oscillatory
_K_FLOOR = 1e-8  # Q_I/k is evaluated at k >= this (its k -> 0 limit is finite)


@dataclass(frozen=True, slots=True)
class PKOptions:
    """Options of the p-k method.

    Attributes
    ----------
    tolerance : float
        Convergence on the reduced frequency, ``|k_new - k_old| <= tolerance * max(k, 1e-3)``.
    max_iterations : int
        Iterations per (speed, mode) pair before it is reported as not converged.
    refine : bool
        Locate each g = 0 crossing by Brent's method on U.
    xtol : float
        Relative tolerance in speed of the refinement.
    progress : callable or None
        Called with the number of (speed, mode) pairs that converged in each iteration
        (the caller's progress bar; the solver itself never writes).
    """

    tolerance: float = 1e-8
    max_iterations: int = 60
    refine: bool = True
    xtol: float = 1e-10
    progress: Callable[[int], None] | None = field(default=None, compare=False)


def state_roots(
    system: GeneralizedSystem,
    speed: NDArray[np.float64],
    omega: NDArray[np.float64],
) -> tuple[NDArray[np.complex128], NDArray[np.complex128]]:
    """Roots p (N, 2n) and displacement eigenvectors (N, n, 2n) of the state matrices."""
    n = system.size
    b = system.reference_semi_chord
    k = omega * b / speed
    q_inf = system.dynamic_pressure(speed)[:, None, None]
    k_eval = np.maximum(k, _K_FLOOR)
    Q = system.aero_matrices(k_eval)
    aero_damping = Q.imag / k_eval[:, None, None] * (b / speed)[:, None, None]  # Q_I/omega
    omega_floor = 1e-6 * max(float(system.natural_frequencies.max()), 1e-12)
    structural = (
        system.structural_damping * system.stiffness / np.maximum(omega, omega_floor)[:, None, None]
    )
    stiffness = system.stiffness - q_inf * Q.real
    damping = system.damping + structural - q_inf * aero_damping
    m_inv = np.linalg.inv(system.mass)
    state = np.zeros((speed.size, 2 * n, 2 * n))
    state[:, :n, n:] = np.eye(n)
    state[:, n:, :n] = -m_inv @ stiffness
    state[:, n:, n:] = -m_inv @ damping
    p, vectors = np.linalg.eig(state)
    return p, vectors[:, :n, :]


def ranked_roots(p: NDArray[np.complex128], scale: float) -> NDArray[np.intp]:
    """Per row, the indices of the n candidate roots ordered by frequency.

    Candidates are the oscillatory roots with Im p > 0 and the least damped half of the
    real roots (two real roots replace one complex pair); real roots rank first.
    """
    n = p.shape[1] // 2
    real = np.abs(p.imag) <= OSCILLATORY * scale
    # real roots: key in (-2.5, -1.5), most unstable first; conjugates excluded
    key = np.where(real, -2.0 - np.arctan(p.real) / np.pi, np.where(p.imag > 0, p.imag, np.inf))
    order = np.argsort(key, axis=1)
    n_real = real.sum(axis=1)
    rank_in_real = np.cumsum(np.take_along_axis(real, order, axis=1), axis=1)
    drop = np.take_along_axis(real, order, axis=1) & (rank_in_real > n_real[:, None] // 2)
    sortable = np.where(drop, np.inf, np.take_along_axis(key, order, axis=1))
    return np.take_along_axis(order, np.argsort(sortable, axis=1, kind="stable"), axis=1)[:, :n]


def pk_damping(
    p: NDArray[np.complex128], speed: NDArray[np.float64], b: float, scale: float
) -> NDArray[np.float64]:
    """Nastran's damping: ``2 Re p / Im p``, or ``2 Re(p) b / (U ln 2)`` for real roots."""
    oscillatory = np.abs(p.imag) > OSCILLATORY * scale
    with np.errstate(divide="ignore", invalid="ignore"):
        g = np.where(oscillatory, 2.0 * p.real / p.imag, 2.0 * p.real * b / (speed * np.log(2.0)))
    return g


ZERO_ROOT = 1e-5
"""|p| over the largest |p| at the same speed below which a non-oscillatory root is zero.
A free aircraft's rigid-body displacement roots are exactly zero, but the eigensolver
returns them off zero by a small fraction of the spectrum's radius (BAH at Mach 0:
3.8e-4 rad/s against 812 rad/s, 4.7e-7 of it; MSC Nastran's F06 has the same root at
0.041, 5e-5 of its radius). A real root that small doubles in more than 1e4 periods of
the fastest root: no instability a flutter analysis reports."""


RIGID_MODE = 1e-4
"""In-vacuo frequency / the highest below which a mode is a rigid-body mode."""


def branch_damping(
    p: NDArray[np.complex128],
    speed: NDArray[np.float64],
    b: float,
    scale: float,
    natural_frequencies: NDArray[np.float64],
) -> NDArray[np.float64]:
    """:func:`pk_damping` for the roots at each speed, ``p`` (n_speeds, n_roots). When the
    system has rigid-body modes, a non-oscillatory root within :data:`ZERO_ROOT` of zero
    is 0: no sign is read from eigensolver noise, so a free aircraft's neutral rigid-body
    roots are not unstable. (Without rigid-body modes a real root near zero is a
    divergence root passing through zero, and keeps its sign.)"""
    g = pk_damping(p, speed, b, scale)
    if not np.any(np.abs(natural_frequencies) <= RIGID_MODE * scale):
        return g
    radius = np.max(np.abs(p), axis=-1, keepdims=True)
    zero = (np.abs(p.imag) <= OSCILLATORY * scale) & (np.abs(p) <= ZERO_ROOT * radius)
    return np.where(zero, 0.0, g)


def follow_root(
    system: GeneralizedSystem,
    u: float,
    seed: complex,
    options: PKOptions,
    scale: float,
    counter: list[int],
) -> complex:
    """Converged root nearest to ``seed`` at speed ``u`` (continuity, not rank).

    The fixed point omega = Im p(omega) is found by the secant method on
    ``Im p(omega) - omega`` (plain iteration converges only linearly). ``counter[0]``
    counts the eigen-solves.
    """
    b = system.reference_semi_chord
    w = abs(seed.imag)
    p_best = seed
    w_prev = h_prev = None
    for _ in range(options.max_iterations):
        counter[0] += 1
        p, _ = state_roots(system, np.array([u]), np.array([w]))
        p_best = complex(p[0, int(np.argmin(np.abs(p[0] - seed)))])
        w_new = abs(p_best.imag)
        if abs(w_new - w) * b / u <= options.tolerance * max(w_new * b / u, 1e-3):
            break
        if w_new <= OSCILLATORY * scale and w > 0.0:  # a real root: settle at k = 0
            w, w_prev = 0.0, None
            continue
        h = w_new - w
        step = h
        if w_prev is not None and h_prev is not None and h != h_prev:
            secant = -h * (w - w_prev) / (h - h_prev)
            if abs(secant) <= 4.0 * abs(h):  # safeguard: stay near the plain step
                step = secant
        w_prev, h_prev = w, h
        w = max(w + step, 0.0)
    return p_best
