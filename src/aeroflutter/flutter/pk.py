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

from typing import Literal

import numpy as np
from numpy.typing import NDArray

from aeroflutter.flutter.crossings import Refiner, find_crossings, refine_root
from aeroflutter.flutter.grids import SpeedGrid
from aeroflutter.flutter.outcome import SolverOutcome
from aeroflutter.flutter.pk_families import missed_families
from aeroflutter.flutter.pk_roots import (
    OSCILLATORY,
    PKOptions,
    branch_damping,
    follow_root,
    pk_damping,
    ranked_roots,
    state_roots,
)
from aeroflutter.flutter.result import Branch, WorkCounters
from aeroflutter.flutter.system import GeneralizedSystem
from aeroflutter.flutter.tracking import branch_labels, track_branches

__all__ = ["PKOptions", "pk_damping", "pk_method"]

_STATIC_AFTER = 8  # iterations after which pairs cycling through a real root settle on it
_FAMILY_JUMP = 0.3  # relative frequency jump between speeds that marks a change of family
_ZERO_DAMPING = 1e-6  # |g| at a refined crossing above which it was a jump, not a zero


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
    p, vec = state_roots(system, u_pairs[active], np.zeros(active.size))
    rows = np.arange(active.size)
    chosen = ranked_roots(p, scale)[rows, mode[active]]
    static = np.abs(p[rows, chosen].imag) <= OSCILLATORY * scale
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
        p, vec = state_roots(system, u_pairs[active], omega[active])
        eigen_solves += active.size
        iterations += 1
        rows = np.arange(active.size)
        chosen = ranked_roots(p, scale)[rows, mode[active]]
        roots[active] = p[rows, chosen]
        vectors[active] = vec[rows, :, chosen]
        new_omega = np.abs(roots[active].imag)
        static_now = new_omega <= OSCILLATORY * scale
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
        if options.progress is not None:
            options.progress(int(done.sum()))
        if it == _STATIC_AFTER or it == options.max_iterations - 1:
            cycling = active[went_static[active]] if it < options.max_iterations - 1 else active
            still, solves = _settle_static(system, u_pairs, mode, cycling, roots, vectors, scale)
            active = np.setdiff1d(active, np.setdiff1d(cycling, still))
            eigen_solves += solves
        if active.size == 0:
            break
    return roots, vectors, u_pairs[active], iterations, eigen_solves


def _refiner(
    system: GeneralizedSystem,
    branches: tuple[Branch, ...],
    branch_roots: list[NDArray[np.complex128]],
    options: PKOptions,
    scale: float,
    counter: list[int],
) -> Refiner:
    """Brent's method on U for the zero of damping between samples i and i+1 of branch j,
    each evaluation seeded by the roots interpolated between the two samples."""
    b = system.reference_semi_chord

    def refine(j: int, i: int) -> tuple[float, float, float] | None | Literal[False]:
        speed = branches[j].speed
        u0, u1 = speed[i], speed[i + 1]
        p0, p1 = branch_roots[j][i], branch_roots[j][i + 1]

        def root(u: float) -> complex:
            t = (u - u0) / (u1 - u0)
            return follow_root(system, u, complex(p0 + t * (p1 - p0)), options, scale, counter)

        def damping(u: float) -> float:
            return float(pk_damping(np.array([root(u)]), np.array([u]), b, scale)[0])

        u_f = refine_root(damping, float(u0), float(u1), xtol=options.xtol * float(u1))
        if u_f is None:
            return None
        p = root(u_f)
        if abs(float(pk_damping(np.array([p]), np.array([u_f]), b, scale)[0])) > _ZERO_DAMPING:
            return False  # Brent closed in on a jump between root families, not a zero
        w = abs(p.imag)
        return u_f, w, w * b / u_f

    return refine


def _changes_family(branch: Branch, below: float) -> bool:
    """True when the branch's frequency jumps between samples (to or from a real root too)
    at a speed below ``below``: its root family ended there or another took its place."""
    f0, f1 = branch.frequency[:-1], branch.frequency[1:]
    jump = np.abs(f1 - f0) > _FAMILY_JUMP * np.maximum(f0, f1)
    return bool(np.any(jump & (branch.speed[:-1] < below)))


def pk_method(system: GeneralizedSystem, grid: SpeedGrid, options: PKOptions) -> SolverOutcome:
    """p-k flutter solution over a grid of speeds (registry entry "pk").

    Parameters
    ----------
    system : GeneralizedSystem
    grid : SpeedGrid
        Speeds (case unit), > 0.
    options : PKOptions
    """
    speed = grid.speed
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
    g = branch_damping(roots, speed[:, None], b, scale, system.natural_frequencies)
    freq = np.abs(roots.imag)
    labels = branch_labels(vectors[0], system.mass, system.stiffness, system.dof_labels)
    branches = tuple(
        Branch(
            labels[j],
            speed,
            g[:, j],
            freq[:, j],
            freq[:, j] * b / speed,
        )
        for j in range(n)
    )
    counter = [0]
    branch_roots = [roots[:, j] for j in range(n)]
    crossings = find_crossings(
        branches,
        refine=_refiner(system, branches, branch_roots, options, scale, counter)
        if options.refine
        else None,
    )
    extra_work = WorkCounters()
    onsets = [p.speed for p in crossings.points if p.kind == "onset"]
    critical = min(onsets, default=float(speed[-1]))
    if any(_changes_family(br, critical) for br in branches):  # a family may go unfollowed
        extra, extra_roots, extra_work = missed_families(
            system, speed, crossings.points, n + 1, options, scale, counter
        )
        if extra:
            notes.append(
                f"p-k: {len(extra)} root famil{'y' if len(extra) == 1 else 'ies'} that no "
                "mode's branch follows (the p-k equation has more solutions than modes here) "
                "added from the neutral points of the same equation, followed over U = "
                + ", ".join(f"{br.speed[0]:.4g} .. {br.speed[-1]:.4g}" for br in extra)
            )
            branches = (*branches, *extra)
            branch_roots += extra_roots
            crossings = find_crossings(
                branches,
                refine=_refiner(system, branches, branch_roots, options, scale, counter)
                if options.refine
                else None,
            )
    notes.extend(crossings.notes)
    work = extra_work + WorkCounters(
        eigen_solves=eigen_solves + counter[0],
        iterations=iterations,
        root_evaluations=counter[0],
    )
    return SolverOutcome(branches, crossings.points, tuple(notes), work)
