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
    "PKOptions",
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
