"""Concentrated-mass modal analysis by influence coefficients (thesis sec. 4.1).

The beam is cut into ``segments`` equal segments; each segment's mass m, torsional inertia
I_alpha and static unbalance S_y (integrated over the segment) are lumped at its
mid-point. With the bending and torsion influence coefficients C^zz (thesis eq. (4.15),
with the shear-flexibility term when a shear stiffness is given) and C^theta-theta
(thesis eq. (4.23)) at those stations, the free vibration is the discrete integral
equation W = omega^2 C M W (thesis eqs. (4.33)-(4.36)), here for the coupled
(w, theta) set:

    q = omega^2 diag(C^zz, C^tt) [[M, -S], [-S, I]] q ,

whose off-diagonal -S is the bending-torsion mass coupling of a CG aft of the elastic
axis (theta nose-up, w up; T = 1/2 sum (M w_t^2 - 2 S w_t theta_t + I theta_t^2)).
Rotary inertia of bending is neglected, as in thesis eq. (4.29).

Influence coefficients of a non-uniform beam use the moments
F_k(s) = int_0^s lambda^k / EI dlambda (composite Gauss quadrature): for s = min(y, eta),

    C^zz(y, eta) = y eta F_0(s) - (y + eta) F_1(s) + F_2(s) + int_0^s dlambda / (k G A)
    C^az(y, eta) = eta F_0(s) - F_1(s)          (bending slope at y, unit load at eta)
    C^tt(y, eta) = int_0^s dlambda / GJ

Shapes at the segment ends (the output nodes, root to tip) follow from the same
coefficients and the inertia loads of the mode, W(y) = omega^2 sum_j C(y, eta_j) F_j
(thesis eq. (4.33) evaluated off the stations), so every DOF of the node set is defined:
u_z, rot_x (bending slope) and rot_y; the in-plane and axial DOFs are not modelled (0).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg
from numpy.typing import NDArray

from aeroflutter.structure.beam import WingProperties
from aeroflutter.structure.modes import Modes, make_modes
from aeroflutter.structure.quadrature import gauss_stations

__all__ = ["influence_coefficients", "lumped_mass_modes"]

FloatArray = NDArray[np.float64]

_SUBDIVISIONS = 4  # Gauss sub-intervals per station interval for the compliance moments


def _compliance_moments(wing: WingProperties, points: FloatArray) -> FloatArray:
    """Cumulative int_0^p of (1, l, l^2)/EI, 1/kGA, 1/GJ at sorted ``points``: (5, n_p)."""
    edges = np.concatenate([[0.0], points])
    sub = np.linspace(0.0, 1.0, _SUBDIVISIONS + 1)
    a = edges[:-1, None] + np.diff(edges)[:, None] * sub[None, :-1]  # (n_p, sub)
    h = np.diff(edges)[:, None] / _SUBDIVISIONS * np.ones_like(a)
    lam, w = gauss_stations(a, h)  # (n_p, sub, n_g)
    p = wing.evaluate(lam.ravel())
    w = w.ravel()
    inv_ei = 1.0 / p.bending_stiffness
    integrands = np.stack(
        [
            inv_ei,
            lam.ravel() * inv_ei,
            lam.ravel() ** 2 * inv_ei,
            1.0 / p.shear_stiffness,
            1.0 / p.torsional_stiffness,
        ]
    )
    per_interval = (integrands * w).reshape(5, *lam.shape).sum(axis=(2, 3))
    return np.cumsum(per_interval, axis=1)


def influence_coefficients(
    wing: WingProperties, y: FloatArray, eta: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Bending, slope and torsion influence coefficients, each shape (len(y), len(eta)).

    Parameters
    ----------
    wing : WingProperties
    y : ndarray, shape (n_y,)
        Stations where deflection, slope and twist are measured (length unit).
    eta : ndarray, shape (n_eta,)
        Stations of the unit force / torque.

    Returns
    -------
    c_zz : deflection at y per unit force at eta (length / force), thesis eq. (4.15).
    c_az : bending slope at y per unit force at eta (1 / force), thesis eq. (4.25).
    c_tt : twist at y per unit torque at eta (1 / (force length)), thesis eq. (4.23).
    """
    s = np.minimum.outer(y, eta)
    points, inverse = np.unique(s, return_inverse=True)
    f = _compliance_moments(wing, points)[:, inverse.reshape(s.shape)]  # (5, n_y, n_eta)
    yy, ee = y[:, None], eta[None, :]
    c_zz = yy * ee * f[0] - (yy + ee) * f[1] + f[2] + f[3]  # thesis eq. (4.15)
    c_az = ee * f[0] - f[1]  # d C^zz_bending / dy
    c_tt = f[4]  # thesis eq. (4.23)
    return c_zz, c_az, c_tt


def lumped_mass_modes(wing: WingProperties, *, segments: int = 10) -> Modes:
    """All 2 ``segments`` modes of the concentrated-mass model (thesis eq. (4.36)).

    Parameters
    ----------
    wing : WingProperties
    segments : int
        Number of equal segments, >= 1 (the thesis uses 10).

    Returns
    -------
    Modes
        Method "lumped-mass", nodes at the segment ends (segments + 1, root first),
        ascending frequency.

    Examples
    --------
    >>> wing = WingProperties.uniform(semi_span=4.0, chord=1.0, mass_per_length=12.0,
    ...     inertia_per_length=0.9, bending_stiffness=2e5, torsional_stiffness=3e4)
    >>> modes = lumped_mass_modes(wing, segments=10)
    >>> modes.mode_type[:2], round(float(modes.frequency[0]), 2)
    (('bending', 'torsion'), 28.43)
    """
    if segments < 1:
        raise ValueError(f"segments must be >= 1, got {segments}")
    n = segments
    nodes = np.linspace(0.0, wing.semi_span, n + 1)
    length = np.diff(nodes)
    stations = 0.5 * (nodes[:-1] + nodes[1:])
    yg, wl = gauss_stations(nodes[:-1], length)
    p = wing.evaluate(yg.ravel())
    wl = wl.ravel()

    def lump(values: FloatArray) -> FloatArray:
        return (values * wl).reshape(n, -1).sum(axis=1)

    m, s, i_a = (lump(p.mass_per_length), lump(p.static_unbalance), lump(p.inertia_per_length))
    mass = np.block([[np.diag(m), -np.diag(s)], [-np.diag(s), np.diag(i_a)]])
    c_zz, _, c_tt = influence_coefficients(wing, stations, stations)
    l_zz = scipy.linalg.cholesky(c_zz, lower=True)
    l_tt = scipy.linalg.cholesky(c_tt, lower=True)
    chol = scipy.linalg.block_diag(l_zz, l_tt)  # C = L L^T, block diagonal
    # q = omega^2 C M q  <=>  (L^T M L) z = mu z, q = L z, mu = 1 / omega^2 (eq. (4.36))
    mu, z = scipy.linalg.eigh(chol.T @ mass @ chol)
    mu, z = mu[::-1], z[:, ::-1]
    q = chol @ z / np.sqrt(mu)  # q^T M q = 1
    omega_sq = 1.0 / mu
    energy = np.stack([np.sum(z[:n] ** 2, axis=0), np.sum(z[n:] ** 2, axis=0)], axis=1)
    share = np.concatenate(
        [energy / energy.sum(axis=1, keepdims=True), np.zeros((2 * n, 2))], axis=1
    )  # z_f^T z_f = q_f^T C_f^-1 q_f
    loads = omega_sq * (mass @ q)  # inertia force, torque (2n, k)
    n_zz, n_az, n_tt = influence_coefficients(wing, nodes, stations)
    shapes = np.zeros((2 * n, n + 1, 6))
    shapes[:, :, 2] = (n_zz @ loads[:n]).T  # thesis eq. (4.33), u_z
    shapes[:, :, 3] = (n_az @ loads[:n]).T  # bending slope rot_x
    shapes[:, :, 4] = (n_tt @ loads[n:]).T  # twist rot_y
    return make_modes("lumped-mass", nodes, omega_sq, shapes, None, share, mass_coupled=True)
