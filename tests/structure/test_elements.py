"""12-DOF beam element matrices: closed forms, symmetry, rigid-body modes, mass coupling.

The closed forms below are written out independently of ``fe_element.py`` (which integrates the
shape functions numerically):

* Euler-Bernoulli 12 x 12 stiffness: Przemieniecki, *Theory of Matrix Structural
  Analysis* (1968), ch. 5; Cook et al., *Concepts and Applications of FEA* (2002), ch. 2.
  This is the thesis's eq. (4.116) with its misplaced columns put back.
* Timoshenko bending plane: stiffness of thesis eq. (4.74) (printed correctly), and the
  consistent translational + rotary mass of Przemieniecki ch. 11, which equal the
  thesis's eqs. (4.77)-(4.80) once the typos of eq. (4.78) (``b12 b12`` for ``a12 b12``,
  a misplaced bracket in a_5) are corrected.
"""

from __future__ import annotations

import numpy as np
import pytest

from aeroflutter.structure.fe_element import LOCAL_TO_WING, beam_element_matrices

# Element matrices are sums of a few products: agreement to round-off.
MATRIX_RTOL = 1e-12
# Null-space residual of a rigid motion, relative to the largest stiffness entry.
RIGID_TOL = 1e-10

L = 0.7
PROPS = dict(
    bending_stiffness=3.0e4,
    chordwise_bending_stiffness=7.0e5,
    torsional_stiffness=2.0e4,
    axial_stiffness=9.0e7,
    mass_per_length=11.0,
    inertia_per_length=0.8,
    flapwise_rotary_inertia=0.002,
    chordwise_rotary_inertia=0.4,
)


def eb_stiffness_local(length, ea, gj, ei2, ei3):
    """Przemieniecki's 12 x 12 Euler-Bernoulli stiffness, local DOFs u1 u2 u3 t1 t2 t3."""
    k = np.zeros((12, 12))
    a, t = ea / length, gj / length
    b3 = np.array([12, 6 * length, 4 * length**2, 2 * length**2]) * ei3 / length**3
    b2 = np.array([12, 6 * length, 4 * length**2, 2 * length**2]) * ei2 / length**3
    entries = {
        (0, 0): a,
        (0, 6): -a,
        (6, 6): a,
        (3, 3): t,
        (3, 9): -t,
        (9, 9): t,
        (1, 1): b3[0],
        (1, 5): b3[1],
        (1, 7): -b3[0],
        (1, 11): b3[1],
        (5, 5): b3[2],
        (5, 7): -b3[1],
        (5, 11): b3[3],
        (7, 7): b3[0],
        (7, 11): -b3[1],
        (11, 11): b3[2],
        (2, 2): b2[0],
        (2, 4): -b2[1],
        (2, 8): -b2[0],
        (2, 10): -b2[1],
        (4, 4): b2[2],
        (4, 8): b2[1],
        (4, 10): b2[3],
        (8, 8): b2[0],
        (8, 10): b2[1],
        (10, 10): b2[2],
    }
    for (i, j), v in entries.items():
        k[i, j] = k[j, i] = v
    return k


def timoshenko_plane(length, ei, phi, rho_a, rho_i):
    """Thesis eq. (4.74) stiffness and Przemieniecki's mass, DOFs (w1, psi1, w2, psi2)."""
    L_, p = length, phi
    k = (
        ei
        / (L_**3 * (1 + p))
        * np.array(
            [
                [12, 6 * L_, -12, 6 * L_],
                [6 * L_, (4 + p) * L_**2, -6 * L_, (2 - p) * L_**2],
                [-12, -6 * L_, 12, -6 * L_],
                [6 * L_, (2 - p) * L_**2, -6 * L_, (4 + p) * L_**2],
            ]
        )
    )
    m11 = 13 / 35 + 7 * p / 10 + p**2 / 3
    m12 = (11 / 210 + 11 * p / 120 + p**2 / 24) * L_
    m13 = 9 / 70 + 3 * p / 10 + p**2 / 6
    m14 = -(13 / 420 + 3 * p / 40 + p**2 / 24) * L_
    m22 = (1 / 105 + p / 60 + p**2 / 120) * L_**2
    m24 = -(1 / 140 + p / 60 + p**2 / 120) * L_**2
    mt = (
        rho_a
        * L_
        / (1 + p) ** 2
        * np.array(
            [
                [m11, m12, m13, m14],
                [m12, m22, -m14, m24],
                [m13, -m14, m11, -m12],
                [m14, m24, -m12, m22],
            ]
        )
    )
    r12 = (1 / 10 - p / 2) * L_
    r22 = (2 / 15 + p / 6 + p**2 / 3) * L_**2
    r24 = (-1 / 30 - p / 6 + p**2 / 6) * L_**2
    mr = (
        rho_i
        / (L_ * (1 + p) ** 2)
        * np.array(
            [
                [6 / 5, r12, -6 / 5, r12],
                [r12, r22, -r12, r24],
                [-6 / 5, -r12, 6 / 5, -r12],
                [r12, r24, -r12, r22],
            ]
        )
    )
    return k, mt + mr


def rigid_body_modes(length):
    """Six rigid motions of a 2-node element along y (wing DOFs), shape (12, 6)."""
    r = np.zeros((12, 6))
    for node, y in enumerate((0.0, length)):
        o = 6 * node
        r[o + 0, 0] = r[o + 1, 1] = r[o + 2, 2] = 1.0  # translations x, y, z
        r[o + 2, 3], r[o + 3, 3] = y, 1.0  # rotation about x: u_z = y
        r[o + 4, 4] = 1.0  # rotation about y
        r[o + 0, 5], r[o + 5, 5] = -y, 1.0  # rotation about z: u_x = -y
    return r


def test_euler_bernoulli_stiffness_is_przemieniecki():
    k, _ = beam_element_matrices([L], frame="local", **PROPS)
    ref = eb_stiffness_local(
        L,
        PROPS["axial_stiffness"],
        PROPS["torsional_stiffness"],
        PROPS["bending_stiffness"],
        PROPS["chordwise_bending_stiffness"],
    )
    np.testing.assert_allclose(k[0], ref, rtol=MATRIX_RTOL, atol=MATRIX_RTOL * np.abs(ref).max())


def test_euler_bernoulli_mass_is_table_4_2():
    """Thesis table 4.2 (x1-x2 plane, DOFs 2, 6, 8, 12) with gamma_m = rho A L / 420."""
    _, m = beam_element_matrices([L], frame="local", **PROPS)
    mu = PROPS["mass_per_length"] * L / 420.0
    th = PROPS["chordwise_rotary_inertia"] / (30.0 * L)
    idx = np.array([1, 5, 7, 11])
    ref = mu * np.array(
        [
            [156, 22 * L, 54, -13 * L],
            [22 * L, 4 * L**2, 13 * L, -3 * L**2],
            [54, 13 * L, 156, -22 * L],
            [-13 * L, -3 * L**2, -22 * L, 4 * L**2],
        ]
    )
    ref += th * np.array(
        [
            [36, 3 * L, -36, 3 * L],
            [3 * L, 4 * L**2, -3 * L, -(L**2)],
            [-36, -3 * L, 36, -3 * L],
            [3 * L, -(L**2), -3 * L, 4 * L**2],
        ]
    )
    np.testing.assert_allclose(m[0][np.ix_(idx, idx)], ref, rtol=MATRIX_RTOL)
    axial = PROPS["mass_per_length"] * L * np.array([[1 / 3, 1 / 6], [1 / 6, 1 / 3]])
    np.testing.assert_allclose(m[0][np.ix_([0, 6], [0, 6])], axial, rtol=MATRIX_RTOL)


@pytest.mark.parametrize("phi", [0.0, 0.3, 2.5])
def test_timoshenko_plane_is_closed_form(phi):
    ei3 = PROPS["chordwise_bending_stiffness"]
    kga = 12.0 * ei3 / (phi * L**2) if phi > 0 else np.inf
    k, m = beam_element_matrices([L], frame="local", chordwise_shear_stiffness=kga, **PROPS)
    k_ref, m_ref = timoshenko_plane(
        L, ei3, phi, PROPS["mass_per_length"], PROPS["chordwise_rotary_inertia"]
    )
    idx = np.ix_([1, 5, 7, 11], [1, 5, 7, 11])
    np.testing.assert_allclose(
        k[0][idx], k_ref, rtol=MATRIX_RTOL, atol=MATRIX_RTOL * np.abs(k_ref).max()
    )
    np.testing.assert_allclose(
        m[0][idx], m_ref, rtol=MATRIX_RTOL, atol=MATRIX_RTOL * np.abs(m_ref).max()
    )


def test_flapwise_plane_sign_convention():
    """theta2 = -du3/dx1 (thesis eqs. (4.87)-(4.98)): K13 = S K12 S with S = diag(1,-1,1,-1)."""
    props = dict(
        PROPS,
        bending_stiffness=PROPS["chordwise_bending_stiffness"],
        flapwise_rotary_inertia=PROPS["chordwise_rotary_inertia"],
    )
    k, m = beam_element_matrices([L], frame="local", **props)
    s = np.diag([1.0, -1.0, 1.0, -1.0])
    p12, p13 = np.ix_([1, 5, 7, 11], [1, 5, 7, 11]), np.ix_([2, 4, 8, 10], [2, 4, 8, 10])
    np.testing.assert_allclose(k[0][p13], s @ k[0][p12] @ s, rtol=MATRIX_RTOL)
    np.testing.assert_allclose(m[0][p13], s @ m[0][p12] @ s, rtol=MATRIX_RTOL)


@pytest.mark.parametrize("shear", [np.inf, 4.0e5])
def test_symmetry_and_six_rigid_body_modes(shear):
    k, m = beam_element_matrices(
        [L, 2 * L],
        shear_stiffness=shear,
        chordwise_shear_stiffness=shear,
        static_unbalance=0.3,
        **PROPS,
    )
    for ke, me, le in zip(k, m, [L, 2 * L], strict=True):
        np.testing.assert_allclose(ke, ke.T, atol=MATRIX_RTOL * np.abs(ke).max())
        np.testing.assert_allclose(me, me.T, atol=MATRIX_RTOL * np.abs(me).max())
        assert np.linalg.eigvalsh(me).min() > 0.0
        r = rigid_body_modes(le)
        assert np.abs(ke @ r).max() <= RIGID_TOL * np.abs(ke).max()
        eig = np.linalg.eigvalsh(ke)
        assert np.sum(np.abs(eig) <= RIGID_TOL * eig.max()) == 6
        assert np.linalg.matrix_rank(ke, tol=RIGID_TOL * eig.max()) == 6


def test_rigid_body_mass_and_coupling_sign():
    """R^T M R: total mass m L, torsional inertia I L, and -S L between u_z and rot_y.

    T = 1/2 int (m w_t^2 - 2 S w_t theta_t + I theta_t^2) for theta nose-up, w up and the
    CG aft of the elastic axis (S > 0): a nose-up twist lowers the aft CG.
    """
    s = 0.3
    _, m = beam_element_matrices([L], static_unbalance=s, **PROPS)
    r = rigid_body_modes(L)
    rmr = r.T @ m[0] @ r
    mass = PROPS["mass_per_length"] * L
    np.testing.assert_allclose(np.diag(rmr)[:3], mass, rtol=MATRIX_RTOL)
    np.testing.assert_allclose(rmr[4, 4], PROPS["inertia_per_length"] * L, rtol=MATRIX_RTOL)
    np.testing.assert_allclose(rmr[2, 4], -s * L, rtol=MATRIX_RTOL)


def test_local_to_wing_rotation_is_orthogonal():
    np.testing.assert_allclose(LOCAL_TO_WING @ LOCAL_TO_WING.T, np.eye(12), atol=0.0)
    assert np.isclose(np.linalg.det(LOCAL_TO_WING[:3, :3]), 1.0)


def test_tapered_element_flexibility_is_exact():
    """Tip flexibility of a tapered element = int (L-x)^p / EI(x) dx (+ int dx / kGA)."""
    from scipy.integrate import quad

    from aeroflutter.structure.quadrature import GAUSS_XI

    def ei(x):
        return 1.0e4 * (1.0 + 0.5 * x / L) ** 3

    kga = 3.0e5
    k, _ = beam_element_matrices(
        [L],
        **dict(PROPS, chordwise_bending_stiffness=ei(GAUSS_XI * L)[None, :]),
        chordwise_shear_stiffness=kga,
        frame="local",
    )
    tip = np.ix_([7, 11], [7, 11])  # u2, theta3 at node 2
    flex = np.linalg.inv(k[0][tip])
    f11 = quad(lambda x: (L - x) ** 2 / ei(x), 0, L)[0] + L / kga
    f12 = quad(lambda x: (L - x) / ei(x), 0, L)[0]
    f22 = quad(lambda x: 1.0 / ei(x), 0, L)[0]
    # 5-point Gauss of a rational integrand with EI varying 3.4x across this one element:
    # 1.3e-7 quadrature error (elements of a real mesh vary by a few % and do far better)
    np.testing.assert_allclose(flex, [[f11, f12], [f12, f22]], rtol=1e-6)
