"""Closed-form modes of a uniform cantilever (thesis eq. (3.71)), sampled onto nodes.

Euler-Bernoulli bending (out-of-plane and in-plane), St-Venant torsion and axial modes,
uncoupled, without rotary inertia or shear deformation:

    phi_i(y) = cosh(g y*) - cos(g y*) - sigma_i (sinh(g y*) - sin(g y*)),
    sigma_i = (cosh g + cos g) / (sinh g + sin g),  omega_i = g^2 sqrt(EI / (m l^4)),
    theta_i(y) = sin((i - 1/2) pi y*),              omega_i = (i - 1/2) pi / l sqrt(GJ / I),

with y* = y / l and g = gamma_i the roots of cos g cosh g = -1 (the thesis's
gamma_1 = 0.597 pi and gamma_i ~ (i - 1/2) pi are approximations of them; here they are
solved to machine precision). Axial modes are the torsion form with EA / m.
"""

from __future__ import annotations

import warnings

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import brentq

from aeroflutter.errors import AeroflutterWarning
from aeroflutter.structure.beam import WingProperties
from aeroflutter.structure.modes import Modes, make_modes

__all__ = ["cantilever_bending_roots", "cantilever_bending_shape", "uniform_cantilever_modes"]

FloatArray = NDArray[np.float64]


def cantilever_bending_roots(count: int) -> FloatArray:
    """First ``count`` roots gamma_i of cos(g) cosh(g) = -1 (one in each ((i-1) pi, i pi)).

    Examples
    --------
    >>> [round(float(g), 5) for g in cantilever_bending_roots(3)]
    [1.8751, 4.69409, 7.85476]
    """

    def f(g: float) -> float:
        return float(np.cos(g) + 1.0 / np.cosh(g))  # cos g cosh g + 1, divided by cosh g

    return np.array(
        [brentq(f, (i - 1) * np.pi + 1e-9, i * np.pi, xtol=1e-14) for i in range(1, count + 1)]
    )


def cantilever_bending_shape(
    gamma: FloatArray, y_star: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """phi_i(y*) of thesis eq. (3.71) and d phi_i / d y*, shapes (n_modes, n_points).

    Written with exponentials so that it stays accurate for large gamma
    (cosh - sigma sinh cancels otherwise).
    """
    g = gamma[:, None]
    x = g * y_star[None, :]
    denom = np.sinh(g) + np.sin(g)
    one_minus = (np.sin(g) - np.cos(g) - np.exp(-g)) / denom  # 1 - sigma
    one_plus = 2.0 - one_minus  # 1 + sigma
    sigma = 1.0 - one_minus
    growing = one_minus * np.exp(x) / 2.0  # (1 - sigma) e^x / 2
    decaying = one_plus * np.exp(-x) / 2.0
    phi = growing + decaying - np.cos(x) + sigma * np.sin(x)  # thesis eq. (3.71)
    dphi = g * (growing - decaying + np.sin(x) + sigma * np.cos(x))
    return phi, dphi


def uniform_cantilever_modes(
    wing: WingProperties, *, nodes: int = 201, modes_per_family: int = 4
) -> Modes:
    """Analytic modes of a uniform clamped-free wing, on ``nodes`` equally spaced nodes.

    Parameters
    ----------
    wing : WingProperties
        Must be uniform (:attr:`WingProperties.is_uniform`); a CG offset is ignored, with
        an :class:`~aeroflutter.errors.AeroflutterWarning` (eq. (3.71) is uncoupled).
    nodes : int
        Number of sample nodes from root to tip, >= 2.
    modes_per_family : int
        Modes of each family (bending, torsion, and in-plane / axial where not rigid).

    Returns
    -------
    Modes
        Method "analytic", ascending frequency, ``mass_coupled`` False (the static
        unbalance is not in the shapes nor in the generalized masses).

    Examples
    --------
    >>> wing = WingProperties.uniform(semi_span=4.0, chord=1.0, mass_per_length=12.0,
    ...     inertia_per_length=0.9, bending_stiffness=2e5, torsional_stiffness=3e4)
    >>> round(float(uniform_cantilever_modes(wing).frequency[0]), 4)
    28.3697
    """
    if not wing.is_uniform:
        raise ValueError("analytic modes need a uniform wing")
    if np.any(wing.cg_offset.values != 0.0):
        warnings.warn(
            "analytic modes (thesis eq. 3.71) ignore the CG offset: bending and "
            "torsion stay uncoupled",
            AeroflutterWarning,
            stacklevel=2,
        )
    length = wing.semi_span
    p = wing.evaluate(np.array([0.0]))
    y = np.linspace(0.0, length, nodes)
    ys = y / length
    k = modes_per_family
    order = np.arange(1, k + 1)
    gamma = cantilever_bending_roots(k)
    phi, dphi = cantilever_bending_shape(gamma, ys)
    sine = np.sin((order[:, None] - 0.5) * np.pi * ys[None, :])
    m, inertia = p.mass_per_length[0], p.inertia_per_length[0]
    omega, shapes, mass, family = [], [], [], []

    def add(w: FloatArray, comps: dict[int, FloatArray], gm: float, fam: int) -> None:
        s = np.zeros((k, nodes, 6))
        for dof, values in comps.items():
            s[:, :, dof] = values
        omega.append(w)
        shapes.append(s)
        mass.append(np.full(k, gm))
        family.append(np.full(k, fam))

    torsion_wave = (order - 0.5) * np.pi / length
    add(
        gamma**2 * np.sqrt(p.bending_stiffness[0] / (m * length**4)),  # thesis eq. (3.71)
        {2: phi, 3: dphi / length},
        m * length,
        0,
    )  # int phi^2 dy* = 1
    add(
        torsion_wave * np.sqrt(p.torsional_stiffness[0] / inertia),  # thesis eq. (3.71)
        {4: sine},
        inertia * length / 2.0,
        1,
    )
    if np.isfinite(p.chordwise_bending_stiffness[0]):
        add(
            gamma**2 * np.sqrt(p.chordwise_bending_stiffness[0] / (m * length**4)),
            {0: phi, 5: -dphi / length},
            m * length,
            2,
        )  # rot_z = -du_x/dy
    if np.isfinite(p.axial_stiffness[0]):
        add(torsion_wave * np.sqrt(p.axial_stiffness[0] / m), {1: sine}, m * length / 2.0, 3)
    w_all = np.concatenate(omega)
    idx = np.argsort(w_all, kind="stable")
    fam = np.concatenate(family)[idx]
    share = np.zeros((idx.size, 4))
    share[np.arange(idx.size), fam] = 1.0
    return make_modes(
        "analytic",
        y,
        w_all[idx] ** 2,
        np.concatenate(shapes)[idx],
        np.concatenate(mass)[idx],
        share,
        mass_coupled=False,  # eq. (3.71) leaves out S_y: consumers add the coupling
    )
