"""Assembly of the clamped cantilever FE model from the 12-DOF beam elements.

:func:`assemble_beam` cuts a :class:`~aeroflutter.structure.beam.WingProperties` into equal
elements, evaluates every per-length property at the 5 Gauss points of each element (the
element matrices integrate them there, :mod:`aeroflutter.structure.fe_element`), assembles
the global stiffness and mass (the element matrices in the wing axes summed over the shared
nodes), clamps the root and drops the DOF families a wing leaves rigid. The result,
:class:`BeamModel`, is what :mod:`aeroflutter.structure.cantilever` solves.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from aeroflutter.structure.beam import SpanwiseProperties, WingProperties
from aeroflutter.structure.fe_element import beam_element_matrices
from aeroflutter.structure.quadrature import GAUSS_XI, gauss_stations

__all__ = ["BeamModel", "Theory", "assemble_beam"]

FloatArray = NDArray[np.float64]
Theory = Literal["euler-bernoulli", "timoshenko"]


@dataclass(frozen=True, slots=True, eq=False)
class BeamModel:
    """Assembled cantilever FE model, root clamped, rigid DOF families removed.

    Attributes
    ----------
    y : ndarray, shape (n_nodes,)
        Node stations (length unit), root first.
    stiffness, mass : scipy.sparse.csr_matrix, shape (n_free, n_free)
        Over the free DOFs.
    free_dofs : ndarray of int, shape (n_free,)
        Indices into the 6 n_nodes node DOFs (node-major, wing DOF order): every node but
        the root, each with the DOFs of :attr:`node_dofs`.
    node_dofs : ndarray of int, shape (n_kept,)
        Node DOFs (0..5, wing order) that are modelled (rigid families left out).
    tip_stiffness : ndarray, shape (n_el, 6, 6)
        Element stiffness block of the outboard node (the element clamped at its inboard
        node), wing DOF order: the element's strain energy is 1/2 d^T K_tip d with d its
        deformation (see :mod:`aeroflutter.structure.cantilever`).
    theory : str
        "euler-bernoulli" or "timoshenko".
    """

    y: FloatArray
    stiffness: sp.csr_matrix
    mass: sp.csr_matrix
    free_dofs: NDArray[np.int64]
    node_dofs: NDArray[np.int64]
    tip_stiffness: FloatArray
    theory: str


_WING_FAMILY_DOFS = {"inplane": (0, 5), "axial": (1,)}


def _element_properties(wing: WingProperties, y: FloatArray) -> SpanwiseProperties:
    """Properties at the 5 Gauss points of every element, flattened (n_el * 5,)."""
    yg, _ = gauss_stations(y[:-1], np.diff(y))
    return wing.evaluate(yg.ravel())


def assemble_beam(
    wing: WingProperties, *, elements: int, theory: Theory = "euler-bernoulli"
) -> BeamModel:
    """Assemble the clamped FE model of a wing on ``elements`` equal elements.

    Assembly is COO over all elements at once (no loop over elements), then CSR; the 6
    root DOFs are clamped, and the in-plane or axial DOFs are dropped where that family
    is rigid (``inf`` stiffness, e.g. left out of a tabulated wing).

    Parameters
    ----------
    wing : WingProperties
    elements : int
        Number of equal elements, >= 1.
    theory : {"euler-bernoulli", "timoshenko"}
        Timoshenko uses the wing's shear stiffnesses (rigid in shear where ``inf``).

    Returns
    -------
    BeamModel
    """
    if elements < 1:
        raise ValueError(f"elements must be >= 1, got {elements}")
    y = np.linspace(0.0, wing.semi_span, elements + 1)
    p = _element_properties(wing, y)
    shape = (elements, GAUSS_XI.size)
    rigid = {
        "inplane": bool(np.all(np.isinf(p.chordwise_bending_stiffness))),
        "axial": bool(np.all(np.isinf(p.axial_stiffness))),
    }

    def at(values: FloatArray, family: str | None = None) -> FloatArray:
        v = values.reshape(shape)
        return np.zeros(shape) if family is not None and rigid[family] else v

    timo = theory == "timoshenko"
    k_el, m_el = beam_element_matrices(
        np.diff(y),
        bending_stiffness=at(p.bending_stiffness),
        chordwise_bending_stiffness=at(p.chordwise_bending_stiffness, "inplane"),
        torsional_stiffness=at(p.torsional_stiffness),
        axial_stiffness=at(p.axial_stiffness, "axial"),
        mass_per_length=at(p.mass_per_length),
        inertia_per_length=at(p.inertia_per_length),
        flapwise_rotary_inertia=at(p.flapwise_rotary_inertia),
        chordwise_rotary_inertia=at(p.chordwise_rotary_inertia),
        static_unbalance=at(p.static_unbalance),
        shear_stiffness=at(p.shear_stiffness) if timo else np.inf,
        chordwise_shear_stiffness=at(p.chordwise_shear_stiffness) if timo else np.inf,
    )
    n_dof = 6 * (elements + 1)
    dofs = 6 * np.arange(elements)[:, None] + np.arange(12)[None, :]  # (n_el, 12)
    rows = np.broadcast_to(dofs[:, :, None], k_el.shape).ravel()
    cols = np.broadcast_to(dofs[:, None, :], k_el.shape).ravel()
    k = sp.coo_matrix((k_el.ravel(), (rows, cols)), shape=(n_dof, n_dof)).tocsr()
    m = sp.coo_matrix((m_el.ravel(), (rows, cols)), shape=(n_dof, n_dof)).tocsr()
    keep = np.ones(n_dof, dtype=bool)
    keep[:6] = False  # clamped root, 6 DOFs
    for family, local in _WING_FAMILY_DOFS.items():
        if rigid[family]:
            for d in local:
                keep[d::6] = False
    free = np.flatnonzero(keep)
    return BeamModel(
        y=y,
        stiffness=k[free][:, free].tocsr(),
        mass=m[free][:, free].tocsr(),
        free_dofs=free,
        node_dofs=np.flatnonzero(keep[6:12]),
        tip_stiffness=k_el[:, 6:, 6:],
        theory=theory,
    )
