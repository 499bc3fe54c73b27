"""Eigen-solution of the clamped beam model, accurate at any element count.

A cantilever is statically determinate, so its stiffness factors exactly as

    K = B^T blockdiag(K_tip,e) B ,    d_e = (B q)_e = q_(e+1) - T(L_e) q_e ,

with d_e the deformation of element e (its outboard node's motion relative to the rigid
motion T of its inboard node, u_x -= rot_z dy, u_z += rot_x dy) and K_tip,e the
element's stiffness clamped at its inboard node. B is unit lower block-bidiagonal, so

    K^-1 = B^-1 F B^-T ,   F = blockdiag(K_tip,e^-1)  (element flexibilities),

where B^-T turns nodal loads into element-end internal forces (sums from the tip) and
B^-1 integrates element deformations into nodal displacements (sums from the root):
the influence-coefficient idea of thesis sec. 4.1 applied to the 12-DOF elements. Both
are cumulative sums over the span (vectorised, no loop over elements), whose rounding
errors grow like n eps, whereas a sparse LU of K loses eps cond(K) ~ eps n^4 (the
first bending frequency is wrong by 1 % at 5,000 elements and negative at 20,000 that
way). The shift-invert Lanczos solve (ARPACK ``eigsh``) uses this K^-1 as its operator.

Strain-energy shares are computed from the element deformations as well,
1/2 sum_e d_e^T K_tip,e d_e per DOF family, which avoids the cancellation in K phi.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
import scipy.linalg
from numpy.typing import NDArray
from scipy.sparse.linalg import LinearOperator, eigsh

from aeroflutter.structure.fe_assembly import BeamModel
from aeroflutter.structure.modes import DOF_FAMILY, MODE_FAMILIES

__all__ = ["DENSE_LIMIT", "deformation_energy_shares", "flexibility_operator", "solve_cantilever"]

FloatArray = NDArray[np.float64]

# Free DOFs up to which dense LAPACK eigh is used: sparse shift-invert Lanczos is already
# faster at 300 DOFs (about 7 ms against 11 ms for 8 modes on 2 cores).
DENSE_LIMIT = 150
_START_SEED = 0  # of the Lanczos start vector: the same modes, to the bit, on every run


def _to_nodes(model: BeamModel, vectors: FloatArray) -> FloatArray:
    """Free-DOF vectors (n_free, k) -> (n_el, 6, k) at nodes 1..n, rigid DOFs 0."""
    n_el = model.y.size - 1
    out = np.zeros((n_el, 6, vectors.shape[1]))
    out[:, model.node_dofs, :] = vectors.reshape(n_el, model.node_dofs.size, -1)
    return out


def _from_nodes(model: BeamModel, nodal: FloatArray) -> FloatArray:
    return nodal[:, model.node_dofs, :].reshape(-1, nodal.shape[2])


def _rigid_offset(rot: FloatArray, y: FloatArray, cumulative: FloatArray) -> FloatArray:
    """sum_(e<=i) (y_i - y_e) rot_e = y_i cumsum(rot) - cumsum(y rot)."""
    return y[:, None] * cumulative - np.cumsum(y[:, None] * rot, axis=0)


def deformations(model: BeamModel, vectors: FloatArray) -> FloatArray:
    """Element deformations d = B q, shape (n_el, 6, k), from free-DOF vectors (n_free, k)."""
    q = _to_nodes(model, vectors)
    prev = np.concatenate([np.zeros_like(q[:1]), q[:-1]])  # inboard node, root clamped
    dy = np.diff(model.y)[:, None]
    d = q - prev
    d[:, 0] += prev[:, 5] * dy  # u_x - (-rot_z dy)
    d[:, 2] -= prev[:, 3] * dy  # u_z - rot_x dy
    return d


def _integrate_deformations(y: FloatArray, d: FloatArray) -> FloatArray:
    """q = B^-1 d: q_i = sum_(e<=i) T(y_i - y_e) d_e (y at element outboard ends)."""
    q = np.cumsum(d, axis=0)
    q[:, 0] -= _rigid_offset(d[:, 5], y, q[:, 5])  # u_x = ... - rot_z dy
    q[:, 2] += _rigid_offset(d[:, 3], y, q[:, 3])  # u_z = ... + rot_x dy
    return q


def _internal_forces(y: FloatArray, v: FloatArray) -> FloatArray:
    """f = B^-T v: f_e = sum_(i>=e) T(y_i - y_e)^T v_i, loads summed from the tip."""

    def tail(a: FloatArray) -> FloatArray:
        return np.cumsum(a[::-1], axis=0)[::-1]

    f = tail(v)
    arm_uz = tail(y[:, None] * v[:, 2]) - y[:, None] * f[:, 2]  # sum (y_i - y_e) F_z,i
    arm_ux = tail(y[:, None] * v[:, 0]) - y[:, None] * f[:, 0]
    f[:, 3] += arm_uz  # moment about x
    f[:, 5] -= arm_ux  # moment about z
    return f


def flexibility_operator(model: BeamModel) -> LinearOperator:
    """K^-1 of the clamped model as a LinearOperator on the free DOFs (module docstring)."""
    kept = model.node_dofs
    flex = np.zeros_like(model.tip_stiffness)
    flex[:, kept[:, None], kept[None, :]] = np.linalg.inv(
        model.tip_stiffness[:, kept[:, None], kept[None, :]]
    )
    y = model.y[1:]
    n = model.free_dofs.size

    def apply(v: FloatArray) -> FloatArray:
        v2 = np.asarray(v, dtype=float).reshape(n, -1)
        forces = _internal_forces(y, _to_nodes(model, v2))
        d = np.einsum("eij,ejk->eik", flex, forces)
        return _from_nodes(model, _integrate_deformations(y, d)).reshape(np.shape(v))

    return LinearOperator((n, n), matvec=apply, matmat=apply, dtype=float)


def deformation_energy_shares(model: BeamModel, vectors: FloatArray) -> FloatArray:
    """Strain-energy share of each family, from element deformations: (k, 4)."""
    d = deformations(model, vectors)
    per_dof = d * np.einsum("eij,ejk->eik", model.tip_stiffness, d)  # (n_el, 6, k)
    per_node = per_dof.sum(axis=0)  # (6, k)
    per = np.stack(
        [per_node[DOF_FAMILY == f].sum(axis=0) for f in range(len(MODE_FAMILIES))], axis=1
    )
    per = np.clip(per, 0.0, None)
    return per / per.sum(axis=1, keepdims=True)


def solve_cantilever(
    model: BeamModel,
    n_modes: int,
    *,
    solver: Literal["auto", "dense", "sparse"] = "auto",
) -> tuple[FloatArray, FloatArray]:
    """Lowest ``n_modes`` eigenpairs of K phi = omega^2 M phi of a clamped beam model.

    Dense LAPACK ``scipy.linalg.eigh`` of (M, K) up to :data:`DENSE_LIMIT` free DOFs,
    ARPACK ``eigsh`` in shift-invert mode about 0 with the exact flexibility operator
    above, unless ``solver`` forces one.

    Returns
    -------
    omega_sq : ndarray, shape (k,)
        Ascending omega^2 ((rad/s)^2), k = min(n_modes, n_free).
    vectors : ndarray, shape (n_free, k)
        Mass-normalised eigenvectors (phi^T M phi = 1).
    """
    n = model.free_dofs.size
    k = int(min(n_modes, n))
    if solver == "dense" or (solver == "auto" and n <= DENSE_LIMIT) or k >= n - 1:
        # M v = mu K v for the k largest mu = 1 / omega^2: with Cholesky of K the wanted
        # (lowest) modes are the dominant ones and keep their relative accuracy.
        mu, v = scipy.linalg.eigh(
            model.mass.toarray(), model.stiffness.toarray(), subset_by_index=[n - k, n - 1]
        )
        mu, v = mu[::-1], v[:, ::-1]
        return 1.0 / mu, v / np.sqrt(mu)  # v^T M v = 1
    # A fixed start vector: ARPACK's default is drawn from OS entropy, which makes the
    # modes (and everything downstream) differ between runs in the last bits.
    start = np.random.default_rng(_START_SEED).standard_normal(n)
    w, v = eigsh(
        model.stiffness,
        k=k,
        M=model.mass,
        sigma=0.0,
        which="LM",
        v0=start,
        OPinv=flexibility_operator(model),
    )
    order = np.argsort(w)
    return np.asarray(w[order], dtype=float), np.asarray(v[:, order], dtype=float)
