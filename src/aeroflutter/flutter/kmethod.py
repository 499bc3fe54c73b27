"""The k-method (V-g method) with artificial structural damping (thesis sections 2.4, 2.7).

For each reduced frequency k the harmonic equation is divided by ``-omega^2``::

    [ M + rho b_ref^2 Q(k) / (2 k^2) ] q = lambda (1 + i g_s) K q,
    lambda = (1 + i g) / omega^2,

so ``omega = 1/sqrt(Re lambda)``, ``g = Im lambda / Re lambda`` (thesis eqs. 2.76, 2.85)
and ``U = omega b_ref / k`` (eq. 2.86). All k are solved in one batched eigen-solve of
the stacked ``(n_k, n, n)`` matrices ``K^-1 [M + A(k)]``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from aeroflutter.flutter.crossings import find_crossings, refine_root
from aeroflutter.flutter.grids import KGrid
from aeroflutter.flutter.outcome import SolverOutcome
from aeroflutter.flutter.result import Branch, WorkCounters
from aeroflutter.flutter.system import GeneralizedSystem
from aeroflutter.flutter.tracking import branch_labels, match_cost, track_branches

__all__ = ["KOptions", "eig_2x2", "k_method", "k_method_eigen", "k_method_matrices"]


@dataclass(frozen=True, slots=True)
class KOptions:
    """Options of the k-method.

    Attributes
    ----------
    refine : bool
        Locate each g = 0 crossing by Brent's method on k (True) rather than by linear
        interpolation between sweep points.
    xtol : float
        Absolute tolerance in k of the refinement.
    """

    refine: bool = True
    xtol: float = 1e-10


def k_method_matrices(system: GeneralizedSystem, k: NDArray[np.float64]) -> NDArray[np.complex128]:
    """``[(1 + i g_s) K]^-1 [M + rho b_ref^2 Q(k) / (2 k^2)]``, shape (n_k, n, n).

    Its eigenvalues are ``(1 + i g)/omega^2`` (thesis eq. 2.84); the determinant method
    expands its characteristic polynomial.
    """
    if np.any(system.damping != 0.0):
        raise ValueError(
            "the k-method and the determinant method assume no viscous damping (B = 0); "
            "use the p-k method"
        )
    k = np.asarray(k, dtype=float)
    rho, b = system.density, system.reference_semi_chord
    aero_mass = rho * b * b / (2.0 * k[:, None, None] ** 2) * system.aero_matrices(k)
    stiffness = (1.0 + 1j * system.structural_damping) * system.stiffness
    return np.asarray(np.linalg.solve(stiffness, system.mass + aero_mass), dtype=np.complex128)


def k_method_eigen(
    system: GeneralizedSystem, k: NDArray[np.float64]
) -> tuple[NDArray[np.complex128], NDArray[np.complex128]]:
    """Eigenvalues ``lambda = (1 + i g)/omega^2`` (n_k, n) and eigenvectors (n_k, n, n)."""
    matrices = k_method_matrices(system, k)
    if matrices.shape[1] == 2:  # the 2-DOF section: closed form, no per-matrix LAPACK call
        return eig_2x2(matrices)
    values, vectors = np.linalg.eig(matrices)
    return values, vectors


def eig_2x2(
    matrices: NDArray[np.complex128],
) -> tuple[NDArray[np.complex128], NDArray[np.complex128]]:
    """Eigenvalues (n, 2) and unit eigenvectors (n, 2, 2) of stacked 2 x 2 matrices.

    ``lambda = tr/2 +- sqrt(tr^2/4 - det)``; each vector is the better conditioned of
    ``[b, lambda - a]`` and ``[lambda - d, c]``.

    Examples
    --------
    >>> values, _ = eig_2x2(np.array([[[2.0, 1.0], [1.0, 2.0]]], dtype=complex))
    >>> sorted(values[0].real.round(12).tolist())
    [1.0, 3.0]
    """
    a, b = matrices[:, 0, 0], matrices[:, 0, 1]
    c, d = matrices[:, 1, 0], matrices[:, 1, 1]
    half_trace = 0.5 * (a + d)
    root = np.sqrt(half_trace**2 - (a * d - b * c))
    values = np.stack([half_trace + root, half_trace - root], axis=1)
    first = np.stack([np.broadcast_to(b[:, None], values.shape), values - a[:, None]], axis=1)
    second = np.stack([values - d[:, None], np.broadcast_to(c[:, None], values.shape)], axis=1)
    n1 = np.linalg.norm(first, axis=1, keepdims=True)
    n2 = np.linalg.norm(second, axis=1, keepdims=True)
    vectors = np.where(
        n1 >= n2, first / np.where(n1 > 0, n1, 1.0), second / np.where(n2 > 0, n2, 1.0)
    )
    degenerate = (np.maximum(n1, n2) == 0.0)[:, 0, :]  # a multiple of the identity
    vectors = np.where(degenerate[:, None, :], np.eye(2)[None, :, :], vectors)
    return values, vectors


def _branch_arrays(
    lam: NDArray[np.complex128], k: NDArray[np.float64], b: float
) -> tuple[NDArray[np.float64], ...]:
    with np.errstate(divide="ignore", invalid="ignore"):
        omega = 1.0 / np.sqrt(lam.real)
        g = lam.imag / lam.real
        speed = omega * b / k[:, None]
    return speed, g, omega


def k_method(system: GeneralizedSystem, grid: KGrid, options: KOptions) -> SolverOutcome:
    """k-method flutter solution over a grid of reduced frequencies (registry entry "k").

    Parameters
    ----------
    system : GeneralizedSystem
    grid : KGrid
        Reduced frequencies ``k = omega b_ref / U``; swept from high to low k, so speed
        increases along each branch.
    options : KOptions

    Returns
    -------
    SolverOutcome
        Branches U-g and U-omega per mode and every g = 0 crossing.
    """
    k = grid.reduced_frequency[::-1]
    b = system.reference_semi_chord
    lam, vec = k_method_eigen(system, k)
    order, poor = track_branches(lam, vec, system.mass)
    lam = np.take_along_axis(lam, order, axis=1)
    vec = np.take_along_axis(vec, order[:, None, :], axis=2)
    speed, g, omega = _branch_arrays(lam, k, b)
    notes: list[str] = []
    if poor.size:
        notes.append(
            f"k-method: ambiguous branch match at {poor.size} step(s) near k = "
            f"{k[poor[0]]:.4g}; refine the reduced-frequency grid"
        )
    branches: list[Branch] = []
    valid = np.isfinite(speed) & np.isfinite(g) & (lam.real > 0.0)
    order0 = np.argsort(1.0 / np.sqrt(np.where(lam[0].real > 0, lam[0].real, np.inf)))
    keep = [j for j in order0 if valid[:, j].sum() >= 2]  # by frequency at the highest k
    starts = (
        np.stack([vec[int(np.flatnonzero(valid[:, j])[0]), :, j] for j in keep], axis=1)
        if keep
        else np.zeros((system.size, 0), dtype=complex)
    )
    labels = branch_labels(starts, system.mass, system.stiffness, system.dof_labels)
    for j, label in zip(keep, labels, strict=True):
        ok = valid[:, j]
        branches.append(Branch(label, speed[ok, j], g[ok, j], omega[ok, j], k[ok]))
    evaluations = [0]

    def refine(jb: int, i: int) -> tuple[float, float, float] | None:
        j = keep[jb]
        ok = np.flatnonzero(valid[:, j])
        i0, i1 = ok[i], ok[i + 1]
        ref_val, ref_vec = lam[i0, j], vec[i0, :, j]

        def pick(kk: float) -> complex:
            evaluations[0] += 1
            values, vectors = k_method_eigen(system, np.array([kk]))
            both_v = np.stack([np.tile(ref_vec[:, None], (1, values.shape[1])), vectors[0]])
            both_l = np.stack([np.full(values.shape[1], ref_val), values[0]])
            cost = match_cost(both_l, both_v, system.mass)[0, 0]
            return complex(values[0, int(np.argmin(cost))])

        def damping(kk: float) -> float:
            value = pick(kk)
            return float(value.imag / value.real)

        root = refine_root(damping, float(k[i1]), float(k[i0]), xtol=options.xtol)
        if root is None:
            return None
        value = pick(root)
        w = 1.0 / np.sqrt(value.real)
        return float(w * b / root), float(w), float(root)

    crossings = find_crossings(branches, refine=refine if options.refine else None)
    notes.extend(crossings.notes)
    return SolverOutcome(
        tuple(branches),
        crossings.points,
        tuple(notes),
        WorkCounters(eigen_solves=k.size + evaluations[0], root_evaluations=evaluations[0]),
    )
