"""The p-k method with MSC Nastran PK semantics.

At each speed U and for each mode j, the root ``p = omega (gamma + i)`` of

    [ M p^2 + (B + g_s K / omega - q_inf Q_I(k) / omega) p + (K - q_inf Q_R(k)) ] u = 0,
    k = omega b_ref / U,

is iterated until the k at which ``Q(k) = Q_R + i Q_I`` is evaluated equals the k of
the root: M and K stay real, the in-phase part of Q acts as aerodynamic stiffness and the
quadrature part as aerodynamic damping (``Q_I/omega = (Q_I/k)(b_ref/U)``, finite at
k = 0). As in Nastran, mode j takes the j-th root by frequency of the state matrix at
its own k, the damping is ``g = 2 gamma = 2 Re p / Im p``, and a non-oscillatory root
reports ``g = 2 Re(p) b_ref / (U ln 2)`` (the decay per half chord travelled).

All (speed, mode) pairs iterate together: each iteration is one batched eigen-solve of
the stacked ``(n_U n, 2n, 2n)`` state matrices, the fixed point ``omega = Im p(omega)`` is
approached by a secant step safeguarded by the plain step, converged pairs drop out, and
pairs that cycle through a non-oscillatory root settle on it (their k = 0 solution). Branches
are then followed across speed by eigenvector continuity, so roots whose frequencies
cross do not swap branches (Nastran's frequency ordering would).

References
----------
.. [1] MSC Nastran Aeroelastic Analysis User's Guide, "PK method of flutter solution".
.. [2] Hassig, H. J., "An approximate true damping solution of the flutter equation by
   determinant iteration", J. Aircraft 8(11), 1971.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from aeroflutter.errors import AeroflutterWarning
from aeroflutter.flutter.checks import aero_to_structure_ratio, negligible_aero_note
from aeroflutter.flutter.crossings import find_crossings, refine_root
from aeroflutter.flutter.divergence import divergence_speed
from aeroflutter.flutter.result import Branch, FlutterResult, WorkCounters
from aeroflutter.flutter.system import GeneralizedSystem
from aeroflutter.flutter.tracking import branch_label, track_branches

__all__ = ["PKOptions", "pk_damping", "solve_pk"]

_OSCILLATORY = 1e-9  # |Im p| / scale below which a root is non-oscillatory
_K_FLOOR = 1e-8  # Q_I/k is evaluated at k >= this (its k -> 0 limit is finite)
_STATIC_AFTER = 8  # iterations after which pairs cycling through a real root settle on it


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
    """

    tolerance: float = 1e-8
    max_iterations: int = 60
    refine: bool = True
    xtol: float = 1e-10


def _state_roots(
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


def _ranked(p: NDArray[np.complex128], scale: float) -> NDArray[np.intp]:
    """Per row, the indices of the n candidate roots ordered by frequency.

    Candidates are the oscillatory roots with Im p > 0 and the least damped half of the
    real roots (two real roots replace one complex pair); real roots rank first.
    """
    n = p.shape[1] // 2
    real = np.abs(p.imag) <= _OSCILLATORY * scale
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
    oscillatory = np.abs(p.imag) > _OSCILLATORY * scale
    with np.errstate(divide="ignore", invalid="ignore"):
        g = np.where(oscillatory, 2.0 * p.real / p.imag, 2.0 * p.real * b / (speed * np.log(2.0)))
    return g


def _settle_static(
    system: GeneralizedSystem,
    u_pairs: NDArray[np.float64],
    mode: NDArray[np.intp],
    active: NDArray[np.intp],
    roots: NDArray[np.complex128],
    vectors: NDArray[np.complex128],
    scale: float,
) -> tuple[NDArray[np.intp], int]:
    """Accept the non-oscillatory root (k = 0) of pairs that cycle between a real root and
    a complex one at their real/complex transition; return the pairs still active."""
    if active.size == 0:
        return active, 0
    p, vec = _state_roots(system, u_pairs[active], np.zeros(active.size))
    rows = np.arange(active.size)
    chosen = _ranked(p, scale)[rows, mode[active]]
    static = np.abs(p[rows, chosen].imag) <= _OSCILLATORY * scale
    roots[active[static]] = p[rows, chosen][static]
    vectors[active[static]] = vec[rows, :, chosen][static]
    return active[~static], active.size


def _converge_roots(
    system: GeneralizedSystem, speed: NDArray[np.float64], options: PKOptions, scale: float
) -> tuple[NDArray[np.complex128], NDArray[np.complex128], NDArray[np.float64], int, int]:
    """Iterate every (speed, mode) pair at once until its k is consistent.

    Returns the roots (n_U * n,), their displacement vectors (n_U * n, n), the speeds of
    pairs that did not converge, the iterations and the matrices eigen-solved.
    """
    n, n_u = system.size, speed.size
    b = system.reference_semi_chord
    mode = np.tile(np.arange(n), n_u)
    u_pairs = np.repeat(speed, n)
    omega = np.tile(np.maximum(system.natural_frequencies, 1e-6 * scale), n_u)
    roots = np.zeros(n_u * n, dtype=complex)
    vectors = np.zeros((n_u * n, n), dtype=complex)
    active = np.arange(n_u * n)
    went_static = np.zeros(n_u * n, dtype=bool)  # pairs that met a non-oscillatory root
    omega_prev = np.full(n_u * n, np.nan)
    h_prev = np.full(n_u * n, np.nan)
    iterations = eigen_solves = 0
    for it in range(options.max_iterations):
        p, vec = _state_roots(system, u_pairs[active], omega[active])
        eigen_solves += active.size
        iterations += 1
        rows = np.arange(active.size)
        chosen = _ranked(p, scale)[rows, mode[active]]
        roots[active] = p[rows, chosen]
        vectors[active] = vec[rows, :, chosen]
        new_omega = np.abs(roots[active].imag)
        static_now = new_omega <= _OSCILLATORY * scale
        went_static[active] |= static_now
        k_old = omega[active] * b / u_pairs[active]
        k_new = new_omega * b / u_pairs[active]
        done = np.abs(k_new - k_old) <= options.tolerance * np.maximum(k_new, 1e-3)
        # secant step on h(omega) = Im p(omega) - omega, safeguarded by the plain step
        h = new_omega - omega[active]
        dh = h - h_prev[active]
        with np.errstate(divide="ignore", invalid="ignore"):
            secant = -h * (omega[active] - omega_prev[active]) / dh
        use = np.isfinite(secant) & (np.abs(secant) <= 4.0 * np.abs(h)) & ~static_now
        use &= np.isfinite(h_prev[active])
        step = np.where(use, secant, h)
        omega_prev[active], h_prev[active] = omega[active], h
        omega[active] = np.where(done, new_omega, np.maximum(omega[active] + step, 0.0))
        active = active[~done]
        if it == _STATIC_AFTER or it == options.max_iterations - 1:
            cycling = active[went_static[active]] if it < options.max_iterations - 1 else active
            still, solves = _settle_static(system, u_pairs, mode, cycling, roots, vectors, scale)
            active = np.setdiff1d(active, np.setdiff1d(cycling, still))
            eigen_solves += solves
        if active.size == 0:
            break
    return roots, vectors, u_pairs[active], iterations, eigen_solves


def solve_pk(
    system: GeneralizedSystem,
    grid: NDArray[np.float64] | object,
    *,
    options: PKOptions = PKOptions(),
) -> FlutterResult:
    """p-k flutter solution over a grid of speeds.

    Parameters
    ----------
    system : GeneralizedSystem
    grid : SpeedGrid or array_like, shape (n_U,)
        Speeds (case unit), > 0.
    options : PKOptions, optional

    Examples
    --------
    >>> from aeroflutter.structure.section import TypicalSection
    >>> from aeroflutter.aero.section_model import typical_section_system
    >>> s = TypicalSection(30.0, 0.0, 0.0, 0.6222, 40.0, 0.880341, 1.552417)
    >>> r = solve_pk(typical_section_system(s, density=0.002378), np.linspace(50, 400, 71))
    >>> round(r.critical.speed, 1)
    161.8
    """
    speed = np.sort(np.asarray(getattr(grid, "speed", grid), dtype=float))
    n, n_u = system.size, speed.size
    b = system.reference_semi_chord
    scale = float(max(system.natural_frequencies.max(), 1e-12))
    roots, vectors, unconverged, iterations, eigen_solves = _converge_roots(
        system, speed, options, scale
    )
    notes: list[str] = []
    if unconverged.size:
        notes.append(
            f"p-k: {unconverged.size} (speed, mode) point(s) did not converge in "
            f"{options.max_iterations} iterations (first at U = {unconverged[0]:.4g})"
        )
    roots = roots.reshape(n_u, n)
    vectors = vectors.reshape(n_u, n, n).transpose(0, 2, 1)  # (n_U, dof, root)
    order, poor = track_branches(roots, vectors, system.mass)
    roots = np.take_along_axis(roots, order, axis=1)
    vectors = np.take_along_axis(vectors, order[:, None, :], axis=2)
    if poor.size:
        notes.append(
            f"p-k: ambiguous branch match at {poor.size} step(s) near U = "
            f"{speed[poor[0]]:.4g}; refine the speed grid"
        )
    g = pk_damping(roots, speed[:, None], b, scale)
    freq = np.abs(roots.imag)
    branches = tuple(
        Branch(
            branch_label(j + 1, vectors[0, :, j], system.mass, system.dof_labels),
            speed,
            g[:, j],
            freq[:, j],
            freq[:, j] * b / speed,
        )
        for j in range(n)
    )
    evaluations = [0]

    def follow(u: float, seed: complex) -> complex:
        """Converged root nearest to ``seed`` at speed ``u`` (continuity, not rank).

        The fixed point omega = Im p(omega) is found by the secant method on
        ``Im p(omega) - omega`` (plain iteration converges only linearly).
        """
        w = abs(seed.imag)
        p_best = seed
        w_prev = h_prev = None
        for _ in range(options.max_iterations):
            evaluations[0] += 1
            p, _ = _state_roots(system, np.array([u]), np.array([w]))
            p_best = complex(p[0, int(np.argmin(np.abs(p[0] - seed)))])
            w_new = abs(p_best.imag)
            if abs(w_new - w) * b / u <= options.tolerance * max(w_new * b / u, 1e-3):
                break
            if w_new <= _OSCILLATORY * scale and w > 0.0:  # a real root: settle at k = 0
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

    def refine(j: int, i: int) -> tuple[float, float, float] | None:
        u0, u1 = speed[i], speed[i + 1]
        p0, p1 = roots[i, j], roots[i + 1, j]

        def seed(u: float) -> complex:
            t = (u - u0) / (u1 - u0)
            return complex(p0 + t * (p1 - p0))

        def damping(u: float) -> float:
            p = follow(u, seed(u))
            return float(pk_damping(np.array([p]), np.array([u]), b, scale)[0])

        u_f = refine_root(damping, float(u0), float(u1), xtol=options.xtol * float(u1))
        if u_f is None:
            return None
        p = follow(u_f, seed(u_f))
        w = abs(p.imag)
        return u_f, w, w * b / u_f

    crossings = find_crossings(branches, refine=refine if options.refine else None)
    points = crossings.points
    notes.extend(crossings.notes)
    notes.extend(negligible_aero_note(aero_to_structure_ratio(system, speed=speed)))
    if not any(pt.kind == "onset" for pt in points):
        notes.append(f"no flutter onset in the swept range U = {speed[0]:.4g} .. {speed[-1]:.4g}")
    for note in notes:
        warnings.warn(note, AeroflutterWarning, stacklevel=2)
    return FlutterResult(
        method="pk",
        branches=branches,
        flutter_points=points,
        divergence_speed=divergence_speed(system),
        reference_semi_chord=b,
        warnings=tuple(notes),
        work=WorkCounters(
            eigen_solves=eigen_solves + evaluations[0],
            iterations=iterations,
            root_evaluations=evaluations[0],
        ),
    )
