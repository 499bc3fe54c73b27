"""Theodorsen's function and the section aerodynamic matrix.

References: Bisplinghoff, Ashley & Halfman, *Aeroelasticity* (1955), table 5-1 (F, G to
4 digits); Theodorsen, NACA Report 496 (1935); thesis eqs. (2.37)-(2.64), (3.61).
"""

from __future__ import annotations

import numpy as np
import pytest

from aeroflutter.aero.theodorsen import (
    flap_functions,
    section_aero_k2,
    theodorsen_exact,
    theodorsen_function,
    theodorsen_jones,
    theodorsen_one_pole,
)
from aeroflutter.studies.references import builtin_toml

TABLE_TOL = 6e-5  # the table's 4th digit (half a unit of 1e-4, plus rounding of the source)
# Jones' published coefficients (NACA 667) miss the exact C(k) by up to 2.34 % (complex
# relative error) near k = 0.56, 2.08 % in magnitude and 1.31 deg in phase on
# 0.01 <= k <= 2: issue 2's "within 2 %" is not met by the approximation itself. The test
# pins the measured error and where it peaks, so a wrong coefficient cannot pass.
JONES_PEAK_ERROR = 0.0234
JONES_PEAK_K = 0.56
JONES_MAGNITUDE_TOL = 0.021
ALGEBRA_TOL = 1e-12  # identities that hold to round-off
# The thesis's one-pole approximation, eq. (3.61): C(k) ~ 1 - A ik / (ik + B). Its
# coefficients are the equation's (no data file holds them); the limits follow from the
# formula: C(0) = 1 and C(k -> inf) = 1 - A (the thesis's 0.5456, not Theodorsen's 1/2).
ONE_POLE_A, ONE_POLE_B = 0.4544, 0.1902

_TABLE = builtin_toml("references_chapter2.toml")["theodorsen_table"]
BAH_TABLE = list(zip(_TABLE["k"], _TABLE["F"], _TABLE["G"], strict=True))  # k, F, G


@pytest.mark.parametrize(("k", "F", "G"), BAH_TABLE)
def test_exact_matches_bisplinghoff_table(k, F, G):
    c = theodorsen_exact(np.array([k]))[0]
    assert abs(c.real - F) < TABLE_TOL
    assert abs(c.imag - G) < TABLE_TOL


def test_limits():
    c = theodorsen_exact(np.array([0.0, 1e-6, 1e4]))
    assert c[0] == 1.0
    assert abs(c[1] - 1.0) < 1e-4
    assert abs(c[2] - 0.5) < 1e-4
    assert abs(theodorsen_jones(1e9) - 0.5) < 1e-6
    assert abs(theodorsen_one_pole(0.0) - 1.0) < ALGEBRA_TOL
    assert abs(theodorsen_one_pole(1e9) - (1.0 - ONE_POLE_A)) < 1e-6  # eq. (3.61), k -> inf


def test_one_pole_is_thesis_eq_3_61():
    k = np.geomspace(1e-3, 1e3, 200)
    s = 1j * k
    formula = 1.0 - ONE_POLE_A * s / (s + ONE_POLE_B)
    assert np.abs(theodorsen_one_pole(k) - formula).max() < ALGEBRA_TOL


def test_jones_error_against_exact():
    k = np.geomspace(0.01, 2.0, 2000)
    exact = theodorsen_exact(k)
    jones = theodorsen_jones(k)
    err = np.abs(jones - exact) / np.abs(exact)
    assert abs(err.max() - JONES_PEAK_ERROR) < 5e-4
    assert abs(k[err.argmax()] - JONES_PEAK_K) < 0.05
    assert (np.abs(np.abs(jones) - np.abs(exact)) / np.abs(exact)).max() < JONES_MAGNITUDE_TOL
    assert np.degrees(np.abs(np.angle(jones) - np.angle(exact))).max() < 1.4


def test_variant_lookup():
    assert theodorsen_function("one-pole") is theodorsen_one_pole
    with pytest.raises(ValueError, match="valid"):
        theodorsen_function("two-pole")


def test_flap_functions_thin_airfoil_limits():
    """Steady flap lift 2 T10 and quarter-chord moment -(T4 + T10)/2 equal thin-airfoil theory.

    With the hinge at x = c b and theta_h = arccos(-c): c_l_beta = 2(pi - theta_h + sin theta_h),
    c_m_c/4 = -sin(theta_h)(1 - cos(theta_h))/2 (Abbott & von Doenhoff, section 8.7).
    """
    for c in (-0.3, 0.2, 0.6, 0.9):
        t = flap_functions(c, 0.0)
        th = np.arccos(-c)
        assert abs(2 * t.T10 - 2 * (np.pi - th + np.sin(th))) < ALGEBRA_TOL
        assert abs(-(t.T4 + t.T10) / 2 + np.sin(th) * (1 - np.cos(th)) / 2) < ALGEBRA_TOL


def test_no_flap_when_hinge_at_trailing_edge():
    a = -0.3
    t = flap_functions(1.0, a)
    k = np.array([0.2, 1.0])
    A = section_aero_k2(k, a, theodorsen_exact(k), t)
    assert np.abs(A[:, 2, :]).max() < ALGEBRA_TOL and np.abs(A[:, :, 2]).max() < ALGEBRA_TOL


def test_apparent_mass_is_symmetric():
    """The non-circulatory k^2 terms are the fluid's kinetic energy: a symmetric matrix."""
    a, c = -0.4, 0.6
    k = np.array([1e4])
    A = section_aero_k2(k, a, np.array([0.5 + 0j]), flap_functions(c, a))[0] / k[0] ** 2
    assert np.abs(A.real - A.real.T).max() < 1e-6


def test_two_dof_block_of_three_dof():
    k = np.linspace(0.05, 2.0, 7)
    C = theodorsen_exact(k)
    two = section_aero_k2(k, -0.2, C)
    three = section_aero_k2(k, -0.2, C, flap_functions(0.5, -0.2))
    assert np.abs(three[:, :2, :2] - two).max() < ALGEBRA_TOL


def _theodorsen_loads(k, a, c, C, q):
    """Theodorsen's loads for q = [h, alpha, beta] e^{iwt}, b = 1, w = 1, rho = 1.

    Written out term by term from NACA Report 496 (thesis eqs. 2.37-2.39 with the
    hinge-moment terms T4 T11 and T3, as in its eq. 2.42), independently of the matrix.
    Returns (P, M_alpha, M_beta) with P = -L the downward force.
    """
    t = flap_functions(c, a)
    U = 1.0 / k
    h, al, be = q
    hd, ald, bed = 1j * h, 1j * al, 1j * be
    hdd, aldd, bedd = -h, -al, -be
    Q = U * al + hd + (0.5 - a) * ald + t.T10 * U * be / np.pi + t.T11 * bed / (2 * np.pi)
    L = (
        np.pi * hdd
        + np.pi * U * ald
        - np.pi * a * aldd
        - U * t.T4 * bed
        - t.T1 * bedd
        + 2 * np.pi * U * C * Q
    )
    M = (
        np.pi * a * hdd
        - np.pi * U * (0.5 - a) * ald
        - np.pi * (0.125 + a * a) * aldd
        - (t.T4 + t.T10) * U**2 * be
        - (t.T1 - t.T8 - (c - a) * t.T4 + 0.5 * t.T11) * U * bed
        + (t.T7 + (c - a) * t.T1) * bedd
        + 2 * np.pi * U * (a + 0.5) * C * Q
    )
    H = (
        t.T1 * hdd
        - (-2 * t.T9 - t.T1 + t.T4 * (a - 0.5)) * U * ald
        - 2 * t.T13 * aldd
        - U**2 * (t.T5 - t.T4 * t.T10) * be / np.pi
        + U * t.T4 * t.T11 * bed / (2 * np.pi)
        + t.T3 * bedd / np.pi
        - U * t.T12 * C * Q
    )
    return np.array([-L, M, H])


@pytest.mark.parametrize("k", [0.05, 0.3, 1.7])
def test_matrix_equals_theodorsen_loads(k):
    """k^2 A reproduces NACA 496's loads; this is what shows thesis eq. (2.60) mistyped."""
    a, c = -0.4, 0.6
    C = complex(theodorsen_exact(np.array([k]))[0])
    A = section_aero_k2(np.array([k]), a, np.array([C]), flap_functions(c, a))[0] / k**2
    for q in np.eye(3):
        loads = _theodorsen_loads(k, a, c, C, q)
        assert np.abs(np.pi * A @ q - loads).max() < 1e-10 * np.abs(loads).max()
