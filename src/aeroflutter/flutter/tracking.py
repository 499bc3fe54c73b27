"""Follow eigen-solutions across a sweep by continuity, not by sorting.

Between consecutive sweep points the roots are matched by an assignment that minimises
``(1 - MAC) + |lambda_i - lambda_j| / (|lambda_i| + |lambda_j|)``, where MAC is the modal
assurance criterion of the eigenvectors in a weighted (mass) inner product. Frequencies
that cross therefore keep their branches. The pairwise matches are then composed into
one permutation per point with a parallel prefix scan (log2(n_steps) vectorised steps).
"""

from __future__ import annotations

from itertools import permutations

import numpy as np
import scipy.linalg
from numpy.typing import NDArray
from scipy.optimize import linear_sum_assignment

from aeroflutter.flutter.system import GeneralizedSystem

__all__ = [
    "branch_label",
    "branch_labels",
    "in_vacuo_modes",
    "match_cost",
    "modal_participation",
    "track_branches",
]

_BRUTE_FORCE_MAX = 6  # all n! assignments at once up to n = 6 (720 permutations)
_CHUNK_ENTRIES = 4_000_000  # entries of the gathered cost temporary per chunk (32 MB)
POOR_MATCH_COST = 0.6  # mean per-branch cost above which a match is flagged as ambiguous


def match_cost(
    values: NDArray[np.complex128],
    vectors: NDArray[np.complex128],
    weight: NDArray[np.float64] | None = None,
) -> NDArray[np.float64]:
    """Cost of matching root i at step s to root j at step s + 1, shape (n_s - 1, n, n).

    Parameters
    ----------
    values : ndarray, shape (n_s, n)
        Eigenvalues (or roots) at each sweep point.
    vectors : ndarray, shape (n_s, m, n)
        Eigenvectors as columns.
    weight : ndarray, shape (m, m), optional
        Symmetric positive-definite weight of the inner product (identity if omitted).
    """
    v = vectors
    wv = v if weight is None else np.einsum("ab,sbn->san", weight, v)
    inner = np.einsum("sai,saj->sij", v[:-1].conj(), wv[1:])
    norm = np.real(np.einsum("sai,sai->si", v.conj(), wv))
    mac = np.abs(inner) ** 2 / (norm[:-1, :, None] * norm[1:, None, :] + 1e-300)
    lam0 = values[:-1, :, None]
    lam1 = values[1:, None, :]
    dist = np.abs(lam0 - lam1) / (np.abs(lam0) + np.abs(lam1) + 1e-300)
    return (1.0 - mac) + dist


def track_branches(
    values: NDArray[np.complex128],
    vectors: NDArray[np.complex128],
    weight: NDArray[np.float64] | None = None,
) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """Order the roots at every sweep point so that column j follows one branch.

    Parameters
    ----------
    values : ndarray, shape (n_s, n)
    vectors : ndarray, shape (n_s, m, n)
    weight : ndarray, shape (m, m), optional

    Returns
    -------
    order : ndarray of int, shape (n_s, n)
        ``values[s, order[s, j]]`` is branch j at point s; branch j starts at root j.
    poor_steps : ndarray of int
        Steps s (between points s and s + 1) whose best match was poor: the sweep may be
        too coarse there.

    Examples
    --------
    Two roots that cross in value but keep their eigenvectors stay on their branches:

    >>> lam = np.array([[1.0, 2.0], [1.4, 1.6], [1.6, 1.4], [2.0, 1.0]], dtype=complex)
    >>> vec = np.tile(np.eye(2, dtype=complex), (4, 1, 1))
    >>> track_branches(lam, vec)[0].tolist()
    [[0, 1], [0, 1], [0, 1], [0, 1]]
    """
    n_s, n = values.shape
    if n_s == 1:
        return np.arange(n)[None, :], np.zeros(0, dtype=np.intp)
    cost = match_cost(values, vectors, weight)
    step = np.empty((n_s - 1, n), dtype=np.intp)  # step[s, i] = j: root i at s -> j at s+1
    if n <= _BRUTE_FORCE_MAX:
        perms = np.array(list(permutations(range(n))), dtype=np.intp)  # (n!, n)
        best_cost = np.empty(n_s - 1)
        chunk = max(1, _CHUNK_ENTRIES // (perms.size))  # bound the (steps, n!, n) temporary
        for start in range(0, n_s - 1, chunk):  # one pass for n <= 5, a few for n = 6
            c = cost[start : start + chunk]
            totals = c[:, np.arange(n)[None, :], perms].sum(axis=2)  # (steps, n!)
            best = np.argmin(totals, axis=1)
            step[start : start + chunk] = perms[best]
            best_cost[start : start + chunk] = totals[np.arange(c.shape[0]), best] / n
    else:
        best_cost = np.empty(n_s - 1)
        for s in range(n_s - 1):  # fallback for large n: one LAPACK-free C call per step
            rows, cols = linear_sum_assignment(cost[s])
            step[s, rows] = cols
            best_cost[s] = cost[s, rows, cols].mean()
    order = _compose(step, n)
    return order, np.flatnonzero(best_cost > POOR_MATCH_COST)


def _compose(step: NDArray[np.intp], n: int) -> NDArray[np.intp]:
    """Cumulative composition of the step permutations by a Hillis-Steele scan."""
    n_steps = step.shape[0]
    # prefix[s] maps a root index at point 0 to its index at point s + 1
    prefix = step.copy()
    shift = 1
    while shift < n_steps:
        earlier = prefix[:-shift]  # maps point 0 -> point s - shift + 1
        later = prefix[shift:]  # currently maps point (s - shift + 1) -> point s + 1 (partial)
        prefix[shift:] = np.take_along_axis(later, earlier, axis=1)
        shift *= 2
    return np.vstack([np.arange(n)[None, :], prefix])


def in_vacuo_modes(
    mass: NDArray[np.float64], stiffness: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """In-vacuo eigenvalues omega^2 (ascending) and mass-normalised mode shapes (columns)."""
    return scipy.linalg.eigh(stiffness, mass)  # type: ignore[no-any-return]


def modal_participation(
    vectors: NDArray[np.complex128], mass: NDArray[np.float64], stiffness: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Share of each in-vacuo mode i in each vector j, shape (n_modes, n_vectors).

    ``|phi_i^T M v_j|^2 / (v_j^H M v_j)`` with mass-normalised ``phi_i`` in ascending
    frequency order; each column sums to 1.
    """
    v = np.asarray(vectors, dtype=complex).reshape(mass.shape[0], -1)
    _, phi = in_vacuo_modes(mass, stiffness)
    projection = phi.T @ mass @ v
    norm = np.real(np.einsum("ai,ab,bi->i", v.conj(), mass, v))
    return np.asarray(np.abs(projection) ** 2 / np.where(norm > 0, norm, 1.0), dtype=float)


def _mode_name(
    number: int, phi: NDArray[np.float64], mass: NDArray[np.float64], dofs: tuple[str, ...]
) -> str:
    share = phi**2 * np.diag(mass)
    return f"mode {number} ({dofs[int(np.argmax(share))]})"


def branch_labels(
    vectors: NDArray[np.complex128],
    mass: NDArray[np.float64],
    stiffness: NDArray[np.float64],
    dof_labels: tuple[str, ...],
) -> tuple[str, ...]:
    """``"mode 2 (alpha)"`` for each branch: the in-vacuo mode it starts from.

    ``vectors`` (dof, n_branches) are the branches' eigenvectors where they start (the
    lowest speed of the sweep). Each branch is given the in-vacuo mode with the largest
    modal participation (:func:`modal_participation`), one mode per branch where there
    are no more branches than modes (the assignment of largest total participation).
    Modes are numbered by in-vacuo frequency, the parenthesis names the generalized
    coordinate with the largest share ``phi_i^2 M_ii`` of that in-vacuo mode, so that
    every method names a physical mode the same way.
    """
    share = modal_participation(vectors, mass, stiffness)
    n_modes, n_branches = share.shape
    _, phi = in_vacuo_modes(mass, stiffness)
    if n_branches <= n_modes:
        rows, cols = linear_sum_assignment(-share)
        mode = np.empty(n_branches, dtype=int)
        mode[cols] = rows
    else:
        mode = np.argmax(share, axis=0)
    return tuple(_mode_name(int(i) + 1, phi[:, i], mass, dof_labels) for i in mode)


def branch_label(
    vector: NDArray[np.complex128],
    mass: NDArray[np.float64],
    stiffness: NDArray[np.float64],
    dof_labels: tuple[str, ...],
) -> str:
    """The :func:`branch_labels` name of one branch alone (its largest participation)."""
    share = modal_participation(vector, mass, stiffness)[:, 0]
    _, phi = in_vacuo_modes(mass, stiffness)
    i = int(np.argmax(share))
    return _mode_name(i + 1, phi[:, i], mass, dof_labels)


def point_mode(
    system: GeneralizedSystem, speed: float, frequency: float, reduced_frequency: float
) -> str:
    """The in-vacuo mode with the largest participation in the motion at a neutral point.

    At zero damping the motion is the null vector of the flutter matrix
    ``-omega^2 M + i omega B + (1 + i g) K - q_inf Q(k)`` (the system's equation); it is
    taken as the right singular vector of its smallest singular value, and named as
    :func:`branch_label` names a branch.
    """
    w, k = float(frequency), float(reduced_frequency)
    q_aero = system.dynamic_pressure(speed) * system.aero_matrices(np.array([k]))[0]
    matrix = (
        -(w**2) * system.mass
        + 1j * w * system.damping
        + (1.0 + 1j * system.structural_damping) * system.stiffness
        - q_aero
    )
    if not np.all(np.isfinite(matrix)):
        return ""
    _, _, vh = np.linalg.svd(matrix)
    vector = vh[-1].conj()[:, None]
    return branch_label(vector, system.mass, system.stiffness, system.dof_labels)
