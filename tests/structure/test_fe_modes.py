"""Finite-element modes of uniform cantilevers against exact solutions, and convergence.

References: Euler-Bernoulli cantilever roots of cos(g) cosh(g) = -1 (1.87510, 4.69409,
7.85476; thesis eq. (3.71)); St-Venant torsion (2n - 1) pi / (2L) sqrt(GJ / I_A); the
Timoshenko clamped-free frequency equation, solved here from the general solution of
Timoshenko's equations (the 4 x 4 boundary determinant, brentq on its sign changes).
Units: SI.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq
from tests.structure.conftest import EI, GJ, I_A, L, M, contract_wing

from aeroflutter.structure import WingProperties, fe_modes
from aeroflutter.structure.analytic import cantilever_bending_roots
from aeroflutter.structure.beam import Material, RectangularSections, rectangle_shear_factor

# Acceptance: 200 EB elements within 0.05 % of the closed forms (issue 3).
FE_200_RTOL = 5e-4
# Acceptance: Timoshenko within 0.01 % of EB for L/h = 300 (shear effect ~ (h/L)^2).
SLENDER_RTOL = 1e-4
# Acceptance: Timoshenko within 0.5 % of the exact Timoshenko solution for a stocky beam.
STOCKY_RTOL = 5e-3
# Fitted log-log slopes within +-0.2 of theory (cubic Hermite h^4, linear torsion h^2).
RATE_TOL = 0.2
# Dense and sparse eigen-solvers agree to solver accuracy.
SOLVER_RTOL = 1e-8


uniform_wing = contract_wing


def family(modes, name):
    return modes.frequency[np.array(modes.family) == name]


def test_uniform_cantilever_200_elements_three_bending_three_torsion():
    modes = fe_modes(
        uniform_wing(chordwise_bending_stiffness=400 * EI),
        elements=200,
        bending_modes=3,
        torsion_modes=3,
    )
    bending = cantilever_bending_roots(3) ** 2 * np.sqrt(EI / (M * L**4))
    torsion = (2 * np.arange(1, 4) - 1) * np.pi / (2 * L) * np.sqrt(GJ / I_A)
    np.testing.assert_allclose(family(modes, "bending")[:3], bending, rtol=FE_200_RTOL)
    np.testing.assert_allclose(family(modes, "torsion")[:3], torsion, rtol=FE_200_RTOL)
    assert np.all(np.isin(modes.mode_type, ("bending", "torsion", "inplane")))


def test_convergence_rates_bending_h4_torsion_h2():
    n = np.array([4, 8, 16, 32])
    exact_b = cantilever_bending_roots(1)[0] ** 2 * np.sqrt(EI / (M * L**4))
    exact_t = np.pi / (2 * L) * np.sqrt(GJ / I_A)
    err_b, err_t = [], []
    for elements in n:
        modes = fe_modes(uniform_wing(), elements=int(elements))
        err_b.append(family(modes, "bending")[0] / exact_b - 1.0)
        err_t.append(family(modes, "torsion")[0] / exact_t - 1.0)
    assert np.all(np.array(err_b) > 0) and np.all(np.array(err_t) > 0)  # Rayleigh-Ritz bound
    rate_b = np.polyfit(np.log(L / n), np.log(err_b), 1)[0]
    rate_t = np.polyfit(np.log(L / n), np.log(err_t), 1)[0]
    assert abs(rate_b - 4.0) < RATE_TOL, rate_b
    assert abs(rate_t - 2.0) < RATE_TOL, rate_t


def test_dense_and_sparse_solvers_agree():
    wing = uniform_wing(chordwise_bending_stiffness=400 * EI, axial_stiffness=1e9)
    dense = fe_modes(wing, elements=60, bending_modes=3, torsion_modes=2, solver="dense")
    sparse = fe_modes(wing, elements=60, bending_modes=3, torsion_modes=2, solver="sparse")
    n = min(dense.frequency.size, sparse.frequency.size)
    np.testing.assert_allclose(dense.frequency[:n], sparse.frequency[:n], rtol=SOLVER_RTOL)


def test_sparse_solver_is_reproducible_to_the_bit():
    """The Lanczos start vector is fixed: the same model gives the same modes every time."""
    wing = uniform_wing()
    first, again = (fe_modes(wing, elements=80, solver="sparse") for _ in range(2))
    np.testing.assert_array_equal(first.frequency, again.frequency)
    np.testing.assert_array_equal(first.shapes, again.shapes)


def thesis_uniform_wing(thickness=0.01, chord=0.9, span=3.0):
    mat = Material.isotropic(70e9, 2700.0, poisson_ratio=0.35)
    return WingProperties(span, RectangularSections(mat, chord, thickness, chord, thickness))


def test_timoshenko_equals_euler_bernoulli_for_slender_beam():
    """The thesis's uniform beam, L/h = 300."""
    wing = thesis_uniform_wing()
    eb = fe_modes(wing, elements=200, bending_modes=2, torsion_modes=1)
    ti = fe_modes(wing, elements=200, theory="timoshenko", bending_modes=2, torsion_modes=1)
    np.testing.assert_allclose(
        family(ti, "bending")[:2], family(eb, "bending")[:2], rtol=SLENDER_RTOL
    )
    assert np.all(family(ti, "bending")[:2] <= family(eb, "bending")[:2])  # shear softens


def timoshenko_exact(length, ei, kga, m, rho_i, count):
    """First ``count`` clamped-free Timoshenko frequencies (rad/s).

    Harmonic Timoshenko equations kGA (W'' - Psi') + w^2 m W = 0,
    EI Psi'' + kGA (W' - Psi) + w^2 rho_i Psi = 0; W = exp(l y) gives
    EI kGA mu^2 + w^2 (m EI + rho_i kGA) mu + w^2 m (w^2 rho_i - kGA) = 0 (mu = l^2), one
    root alpha^2 > 0 and one -beta^2 < 0 below the cut-off, and Psi = r W' with
    r = (kGA mu + w^2 m) / (kGA mu). Boundary conditions W = Psi = 0 at the root, EI Psi' = 0
    and kGA (W' - Psi) = 0 at the tip.
    """

    def det(w):
        roots = np.roots([ei * kga, w**2 * (m * ei + rho_i * kga), w**2 * m * (w**2 * rho_i - kga)])
        mu1, mu2 = max(roots.real), min(roots.real)
        a, b = np.sqrt(mu1), np.sqrt(-mu2)
        r1, r2 = (kga * mu1 + w**2 * m) / (kga * mu1), (kga * mu2 + w**2 * m) / (kga * mu2)
        ch, sh = np.cosh(a * length), np.sinh(a * length)
        c, s = np.cos(b * length), np.sin(b * length)
        mat = np.array(
            [
                [1.0, 0.0, 1.0, 0.0],
                [0.0, r1 * a, 0.0, r2 * b],
                [r1 * a**2 * ch, r1 * a**2 * sh, -r2 * b**2 * c, -r2 * b**2 * s],
                [(1 - r1) * a * sh, (1 - r1) * a * ch, -(1 - r2) * b * s, (1 - r2) * b * c],
            ]
        )
        mat[:, :2] /= ch
        return np.linalg.det(mat)

    cutoff = np.sqrt(kga / rho_i)
    grid = np.linspace(1e-3, 0.999, 4000) * cutoff
    values = np.array([det(w) for w in grid])
    sign_change = np.flatnonzero(np.sign(values[:-1]) != np.sign(values[1:]))
    roots = [brentq(det, grid[i], grid[i + 1], xtol=1e-12) for i in sign_change]
    return np.array(roots[:count])


def test_timoshenko_stocky_cantilever_against_exact():
    """L/h = 5 solid rectangle, nu = 0.3, k of thesis eq. (4.56)."""
    e, nu, rho, length, c, h = 70e9, 0.3, 2700.0, 1.0, 0.3, 0.2
    g = e / (2 * (1 + nu))
    k = rectangle_shear_factor(nu)
    area = c * h
    ei, kga, m, rho_i = e * c * h**3 / 12, k * g * area, rho * area, rho * c * h**3 / 12
    wing = WingProperties.uniform(
        semi_span=length,
        chord=c,
        mass_per_length=m,
        inertia_per_length=m * (c**2 + h**2) / 12,
        bending_stiffness=ei,
        torsional_stiffness=1e9,
        shear_stiffness=kga,
        flapwise_rotary_inertia=rho_i,
    )
    modes = fe_modes(wing, elements=200, theory="timoshenko", bending_modes=3, torsion_modes=0)
    exact = timoshenko_exact(length, ei, kga, m, rho_i, 3)
    np.testing.assert_allclose(family(modes, "bending")[:3], exact, rtol=STOCKY_RTOL)
    # the shear effect is real here: EB is several percent higher
    eb = cantilever_bending_roots(1)[0] ** 2 * np.sqrt(ei / (m * length**4))
    assert eb / exact[0] - 1.0 > 0.02


@pytest.mark.parametrize("theory", ["euler-bernoulli", "timoshenko"])
def test_tapered_beam_converges(theory):
    """Gauss-integrated tapered properties: successive refinements converge (>= h^2).

    Euler-Bernoulli keeps its h^4 rate; Timoshenko takes Phi from element means, which
    costs it an h^2 term on a tapered beam (still < 1e-5 at 100 elements).
    """
    mat = Material.isotropic(70e9, 2700.0, poisson_ratio=0.35)
    wing = WingProperties(3.0, RectangularSections(mat, 1.0, 0.01, 0.5, 0.005))
    f = np.array([fe_modes(wing, elements=n, theory=theory).frequency[:2] for n in (25, 50, 100)])
    d1, d2 = np.abs(f[1] - f[0]), np.abs(f[2] - f[1])
    assert np.all(d2 < d1 / 3.5)
    assert np.all(d2 / f[2] < 1e-5)
