"""The classical flutter-determinant method (thesis section 2.3.1).

At the flutter boundary the motion is neutrally stable and harmonic, so the flutter
determinant

    D(X, k) = det( M + rho b_ref^2 Q(k)/(2 k^2) - X (1 + i g_s) K ),   X = 1/omega^2,

must vanish with a *real* X: its real and imaginary parts are two real equations in the
two unknowns X and k (thesis eq. 2.21 and steps 1-7 of section 2.3.1). Here D is expanded
as the characteristic polynomial of ``K^-1 [M + A(k)]`` (Faddeev-LeVerrier recursion, no
eigen-solve), the real roots X(k) of Im D = 0 are found at every k of the grid at once
(companion matrices), and each sign change of Re D(X(k), k) along a root is located by
Brent's method in k. The flutter speed is ``U = b_ref / (k sqrt(X))``.

The method finds neutral-stability points only; it gives no damping and cannot tell a
flutter onset from a recovery (thesis section 2.3), so every point is reported as an
onset and the lowest is the critical one.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import partial

import numpy as np
from numpy.typing import NDArray

from aeroflutter.flutter.crossings import refine_root
from aeroflutter.flutter.grids import KGrid
from aeroflutter.flutter.kmethod import k_method_matrices
from aeroflutter.flutter.outcome import SolverOutcome
from aeroflutter.flutter.result import FlutterPoint, WorkCounters
from aeroflutter.flutter.system import GeneralizedSystem

__all__ = ["DeterminantOptions", "characteristic_coefficients", "determinant_method"]

_REAL_ROOT_TOL = 1e-7  # |Im X| / |X| below which a root of Im D = 0 counts as real
_SAME_ROOT = 0.25  # relative change in X between grid points that still follows one root


@dataclass(frozen=True, slots=True)
class DeterminantOptions:
    """Options of the determinant method: ``xtol`` is Brent's absolute tolerance in k."""

    xtol: float = 1e-12


def characteristic_coefficients(matrices: NDArray[np.complex128]) -> NDArray[np.complex128]:
    """Coefficients of ``det(X I - A)`` for stacked matrices, shape (n_k, n + 1), highest first.

    Faddeev-LeVerrier: ``M_1 = I``, ``c_{n-m} = -tr(A M_m)/m``, ``M_{m+1} = A M_m + c_{n-m} I``.

    Examples
    --------
    >>> a = np.array([[[2.0, 0.0], [0.0, 3.0]]], dtype=complex)
    >>> characteristic_coefficients(a).real.tolist()
    [[1.0, -5.0, 6.0]]
    """
    n_k, n, _ = matrices.shape
    eye = np.eye(n, dtype=complex)
    coeffs = np.zeros((n_k, n + 1), dtype=complex)
    coeffs[:, 0] = 1.0
    current = np.broadcast_to(eye, matrices.shape).copy()
    for m in range(1, n + 1):  # n steps of batched matmuls
        product = matrices @ current
        coeffs[:, m] = -np.trace(product, axis1=1, axis2=2) / m
        current = product + coeffs[:, m, None, None] * eye
    return np.asarray(coeffs, dtype=np.complex128)


def _real_roots_of_imaginary_part(coeffs: NDArray[np.complex128]) -> NDArray[np.float64]:
    """Real positive roots X of Im D(X) = 0 at every k, NaN-padded, shape (n_k, n - 1)."""
    im = coeffs.imag[:, 1:]  # the leading coefficient is real (1): degree n - 1 in X
    n_k, deg = im.shape[0], im.shape[1] - 1
    roots = np.full((n_k, max(deg, 0)), np.nan)
    if deg < 1:
        return roots
    lead = im[:, 0]
    ok = np.abs(lead) > 1e-300
    companion = np.zeros((n_k, deg, deg))
    companion[:, 0, :] = -im[:, 1:] / np.where(ok, lead, 1.0)[:, None]
    companion[:, np.arange(1, deg), np.arange(deg - 1)] = 1.0
    values = np.linalg.eigvals(companion)
    real = (
        (np.abs(values.imag) <= _REAL_ROOT_TOL * np.abs(values)) & (values.real > 0.0) & ok[:, None]
    )
    roots[:, :] = np.where(real, values.real, np.nan)
    return np.sort(roots, axis=1)  # NaN last


def _first(
    func: Callable[[float, float], tuple[float, float]], kk: float, *, x_guess: float
) -> float:
    return func(kk, x_guess)[0]


def determinant_method(
    system: GeneralizedSystem, grid: KGrid, options: DeterminantOptions
) -> SolverOutcome:
    """Flutter points where Re D and Im D vanish together (registry entry "determinant").

    Parameters
    ----------
    system : GeneralizedSystem
    grid : KGrid
        Reduced frequencies that bracket the flutter points.
    options : DeterminantOptions
    """
    k = grid.reduced_frequency
    b = system.reference_semi_chord
    coeffs = characteristic_coefficients(k_method_matrices(system, k))
    roots = _real_roots_of_imaginary_part(coeffs)
    powers = np.arange(coeffs.shape[1] - 1, -1, -1)
    with np.errstate(invalid="ignore"):
        residual = np.einsum("kp,krp->kr", coeffs.real, roots[:, :, None] ** powers)
    evaluations = [0]

    def residual_at(kk: float, x_guess: float) -> tuple[float, float]:
        evaluations[0] += 1
        c = characteristic_coefficients(k_method_matrices(system, np.array([kk])))
        r = _real_roots_of_imaginary_part(c)[0]
        r = r[np.isfinite(r)]
        if r.size == 0:
            return np.nan, np.nan
        x = float(r[np.argmin(np.abs(r - x_guess))])
        return float(np.polyval(c[0].real, x)), x

    points: list[FlutterPoint] = []
    for col in range(roots.shape[1]):  # at most n - 1 roots of Im D
        x, f = roots[:, col], residual[:, col]
        same = np.abs(np.diff(x)) <= _SAME_ROOT * np.abs(x[:-1])
        change = same & (np.sign(f[:-1]) * np.sign(f[1:]) < 0.0)
        for i in np.flatnonzero(change):
            guess = 0.5 * (x[i] + x[i + 1])
            kf = refine_root(
                partial(_first, residual_at, x_guess=guess), k[i], k[i + 1], xtol=options.xtol
            )
            if kf is None:
                continue
            xf = residual_at(kf, guess)[1]
            omega = 1.0 / np.sqrt(xf)
            points.append(FlutterPoint(float(omega * b / kf), float(omega), float(kf), col))
    points.sort(key=lambda p: p.speed)
    # One companion eigen-solve per grid k and per residual evaluation (none for 1 DOF).
    companions = (k.size + evaluations[0]) if system.size > 1 else 0
    work = WorkCounters(eigen_solves=companions, root_evaluations=evaluations[0])
    return SolverOutcome((), tuple(points), (), work)
