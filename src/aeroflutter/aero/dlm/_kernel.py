"""The kernel functions of the vortex- and doublet-lattice methods (pure, vectorised).

Three planar pieces, each a pure function over broadcast arrays of box pairs (and k):

- :func:`horseshoe_normalwash`: the steady normalwash of a horseshoe vortex (bound leg on
  the doublet line, trailing legs to x = +infinity), Prandtl-Glauert compressible.
- :func:`incremental_kernel`: the oscillatory increment ``P = K exp(-i w x0/U) - K0``
  of the planar subsonic kernel (Landahl's form) times ``r1^2``, with the kernel
  integral I1 from Laschka's or Desmarais' exponential fit (:func:`kernel_integral_i1`).
- :func:`doublet_line_integral`: the finite-part integral of a polynomial fit of ``P``
  over the doublet line, divided by ``(ybar - eta)^2``, in closed form (quartic, Rodden
  et al. 1998; or parabolic, Rodden et al. 1971).

Their nonplanar counterparts, for boxes in any planes parallel to the stream, are in
:mod:`aeroflutter.aero.dlm._nonplanar`.

Sign convention: Rodden's 1971 one (``K0 = 1 + x0/R``), for which
``(chord / (8 pi)) * integral`` is the normalwash w/U (along the normal, +z) per unit
pressure coefficient jump Delta c_p = (p_lower - p_upper)/q on the sending box.

References
----------
.. [1] Rodden, W. P., Giesing, J. P., Kalman, T. P., "New developments and applications
   of the subsonic doublet-lattice method for nonplanar configurations", AGARD-CP-80-71,
   1971 (cited "Rodden et al. 1971": kernel, eqs. 7-16, parabolic fit, eqs. 28-34,
   kernel integrals, appendix eqs. A.1-A.5).
.. [2] Rodden, W. P., Taylor, P. F., McIntosh, S. C., "Further refinement of the subsonic
   doublet-lattice method", J. Aircraft 35(5), 1998, pp. 720-727, doi:10.2514/2.2382
   (cited "Rodden et al. 1998": quartic fit, eqs. 15-20).
.. [3] Katz, J., Plotkin, A., Low-Speed Aerodynamics, 2nd ed., Cambridge, 2001,
   sec. 10.4.5 (straight vortex segment, Biot-Savart) and sec. 10.4.7 (horseshoe).

"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from aeroflutter.aero.dlm._coefficients import KERNEL_FITS

__all__ = [
    "doublet_line_integral",
    "horseshoe_normalwash",
    "incremental_kernel",
    "kernel_integral_i1",
    "sample_fractions",
]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]
BoolArray = NDArray[np.bool_]

# A leg or segment whose distance to the receiving point is below this fraction of the
# box span induces nothing there (the point lies on the vortex line or its extension).
_ON_LINE = 1e-10


def sample_fractions(fit: str) -> FloatArray:
    """Stations along the doublet line where the kernel is sampled, as fractions of ``e``.

    ``"quartic"``: -1, -1/2, 0, 1/2, 1 (Rodden et al. 1998); ``"parabolic"``: -1, 0, 1
    (Rodden et al. 1971).
    """
    if fit == "quartic":
        return np.array([-1.0, -0.5, 0.0, 0.5, 1.0])
    if fit == "parabolic":
        return np.array([-1.0, 0.0, 1.0])
    raise ValueError(f"spanwise_fit must be one of 'quartic', 'parabolic', got {fit!r}")


def horseshoe_normalwash(
    points: FloatArray, start: FloatArray, end: FloatArray, beta: float
) -> FloatArray:
    """Normalwash w (along +z) of unit-circulation horseshoe vortices, all in z = 0.

    Parameters
    ----------
    points : ndarray, shape (..., 3)
        Receiving points (length).
    start, end : ndarray, shape (..., 3), broadcastable with ``points``
        Ends of the bound leg; the circulation runs from ``start`` to ``end`` (along +y
        for lift up), the trailing legs from x = +infinity to ``start`` and from ``end``
        to x = +infinity.
    beta : float
        ``sqrt(1 - M^2)``; x is divided by it (Prandtl-Glauert).

    Returns
    -------
    ndarray, shape of the broadcast
        w per unit circulation (1/length); multiply by Gamma.
    """
    scale = np.array([1.0 / beta, 1.0])
    a = (points[..., :2] - start[..., :2]) * scale  # r1 = P - A, x scaled
    b = (points[..., :2] - end[..., :2]) * scale  # r2 = P - B
    r0 = (end[..., :2] - start[..., :2]) * scale
    tiny = _ON_LINE * np.hypot(r0[..., 0], r0[..., 1])
    la, lb = np.hypot(a[..., 0], a[..., 1]), np.hypot(b[..., 0], b[..., 1])
    cross = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]  # (r1 x r2)_z
    with np.errstate(divide="ignore", invalid="ignore"):
        dot = r0[..., 0] * (a[..., 0] / la - b[..., 0] / lb) + r0[..., 1] * (
            a[..., 1] / la - b[..., 1] / lb
        )
        bound = np.where(np.abs(cross) > tiny * np.maximum(la, lb), dot / cross, 0.0)
        # Katz & Plotkin 2001, sec. 10.4.5 (segment), planar: w = Gamma/(4 pi) r0.(..)/cross
        leg_out = np.where(np.abs(b[..., 1]) > tiny, (1.0 + b[..., 0] / lb) / b[..., 1], 0.0)
        leg_in = np.where(np.abs(a[..., 1]) > tiny, (1.0 + a[..., 0] / la) / a[..., 1], 0.0)
    # Katz & Plotkin 2001, sec. 10.4.7: semi-infinite legs, the segment's limit
    return (bound + leg_out - leg_in) / (4.0 * np.pi)


def _one_minus_u_over_root(u: FloatArray) -> FloatArray:
    """``1 - u/sqrt(1 + u^2)`` for u >= 0, without cancellation at large u."""
    root = np.sqrt(1.0 + u * u)
    return 1.0 / (root * (root + u))


def kernel_integral_i1(
    u1: FloatArray, k1: FloatArray, *, approximation: str = "desmarais"
) -> ComplexArray:
    """``I1(u1, k1) = int_{u1}^inf exp(-i k1 u) (1 + u^2)^(-3/2) du`` (approximated).

    Parameters
    ----------
    u1 : ndarray
        Lower limit (any sign), broadcastable with ``k1``.
    k1 : ndarray
        ``omega r1 / U`` (>= 0).
    approximation : {"desmarais", "laschka"}
        Exponential fit of ``1 - u/sqrt(1 + u^2)`` used
        (:mod:`~aeroflutter.aero.dlm._coefficients`).

    Returns
    -------
    ndarray, complex, the broadcast shape

    Notes
    -----
    Integrating by parts and using the fit, for u1 >= 0 (Rodden et al. 1971, eq. A.1)

    .. math:: I_1 = \\Big[1 - \\frac{u_1}{\\sqrt{1+u_1^2}} - i k_1 \\sum_n
       \\frac{a_n e^{-s_n u_1}}{s_n + i k_1}\\Big] e^{-i k_1 u_1},

    and for u1 < 0, ``I1(u1) = 2 Re I1(0) - conj(I1(-u1))`` (Rodden et al. 1971, eq. A.5).
    """
    a, s = _fit(approximation)
    u1, k1 = np.asarray(u1, dtype=float), np.asarray(k1, dtype=float)
    re_u, im_u, im_0 = _series(np.abs(u1), k1 * k1, a, s)
    q = _one_minus_u_over_root(np.abs(u1)) - k1 * k1 * im_u
    sigma = np.where(u1 >= 0.0, 1.0, -1.0)
    head = np.where(u1 >= 0.0, 0.0, 2.0 * (1.0 - k1 * k1 * im_0))
    # Rodden et al. 1971, eqs. A.1 and A.5 combined (sigma = sign of u1)
    return head + (sigma * q - 1j * k1 * re_u) * np.exp(-1j * k1 * u1)


def _fit(approximation: str) -> tuple[FloatArray, FloatArray]:
    try:
        return KERNEL_FITS[approximation]
    except KeyError:
        raise ValueError(
            f"kernel_integrals must be one of {sorted(KERNEL_FITS)}, got {approximation!r}"
        ) from None


def _series(
    u_abs: FloatArray, k1_sq: FloatArray, a: FloatArray, s: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Real sums of the fit: sum a s e^{-s u} g, sum a e^{-s u} g, sum a g, g = 1/(s^2+k1^2).

    ``-i k1 * sum a e^{-su}/(s + i k1) = -i k1 re - k1^2 im`` (Rodden et al. 1971, eq. A.4).
    """
    shape = np.broadcast_shapes(u_abs.shape, k1_sq.shape)
    re_u, im_u, im_0 = np.zeros(shape), np.zeros(shape), np.zeros(shape)
    g, term = np.empty(shape), np.empty(shape)
    for a_n, s_n in zip(a, s, strict=True):  # loop over the series terms only
        np.add(k1_sq, s_n * s_n, out=g)
        np.reciprocal(g, out=g)
        np.multiply(a_n * np.exp(-s_n * u_abs), g, out=term)
        im_u += term
        term *= s_n
        re_u += term
        g *= a_n
        im_0 += g
    return re_u, im_u, im_0


def _kernel_geometry(
    x0: FloatArray, r1: FloatArray, omega_over_u: FloatArray, mach: float
) -> tuple[float, FloatArray, NDArray[np.bool_], FloatArray, FloatArray, FloatArray]:
    """``beta^2``, ``omega/U`` shaped for broadcasting over the pairs, the on-line mask,
    ``r1`` (1 on the line), ``R`` and ``u1`` (Rodden et al. 1971, eqs. 10-11)."""
    beta_sq = 1.0 - mach * mach
    kappa = np.asarray(omega_over_u, dtype=float).reshape((-1,) + (1,) * np.ndim(x0))
    on_line = r1 <= 0.0
    r1s = np.where(on_line, 1.0, r1)
    big_r = np.sqrt(x0 * x0 + beta_sq * r1s * r1s)  # Rodden et al. 1971, eq. 10
    u1 = (mach * big_r - x0) / (beta_sq * r1s)  # Rodden et al. 1971, eq. 11
    return beta_sq, kappa, on_line, r1s, big_r, u1


def incremental_kernel(
    x0: FloatArray,
    r1: FloatArray,
    omega_over_u: FloatArray,
    mach: float,
    *,
    approximation: str = "desmarais",
) -> ComplexArray:
    """Planar incremental kernel ``P = r1^2 (K e^{-i w x0/U} - K0)``, Rodden's 1971 sign.

    Parameters
    ----------
    x0, r1 : ndarray, shape (...)
        Streamwise and spanwise distance from a point of the doublet line to the receiving
        point (length): ``x0 = x - xi``, ``r1 = |y - eta|`` (planar, ``z = 0``).
    omega_over_u : ndarray, shape (n_k,)
        ``omega / U`` (1/length); the kernel's reduced frequency per unit length.
    mach : float
        Free-stream Mach number, 0 <= M < 1.
    approximation : {"desmarais", "laschka"}
        Fit used for the kernel integral I1.

    Returns
    -------
    ndarray, complex, shape (n_k, ...)
        ``P``: ``(chord/(8 pi)) int P/(ybar - eta)^2 d eta`` is the oscillatory increment of
        the normalwash w/U per unit Delta c_p.

    Notes
    -----
    With ``beta^2 = 1 - M^2``, ``R = sqrt(x0^2 + beta^2 r1^2)``,
    ``u1 = (M R - x0)/(beta^2 r1)`` and ``k1 = (omega/U) r1`` (Rodden et al. 1971, eqs.
    9-12), the planar kernel numerator is ``K1 = I1 + M r1 e^{-i k1 u1}/(R sqrt(1+u1^2))``
    (eq. 7, with the 1971 sign) and its steady value ``K10 = 1 + x0/R`` (eq. 15). Since
    ``k1 u1 + omega x0/U = (omega/U) M (R - M x0)/beta^2`` and
    ``sqrt(1 + u1^2) = (R - M x0)/(beta^2 r1)``, everything but I1 is real geometry times
    one phase. At ``r1 = 0`` the limit is ``2 (e^{-i w x0/U} - 1)`` behind the line and 0
    ahead of it.
    """
    a, s = _fit(approximation)
    beta_sq, kappa, on_line, r1s, big_r, u1 = _kernel_geometry(x0, r1, omega_over_u, mach)
    k1_sq = (kappa * r1s) ** 2  # Rodden et al. 1971, eq. 12, k1 = omega r1 / U
    re_u, im_u, im_0 = _series(np.abs(u1), k1_sq, a, s)
    q = _one_minus_u_over_root(np.abs(u1)) - k1_sq * im_u
    behind = u1 < 0.0
    head = np.where(behind, 2.0 * (1.0 - k1_sq * im_0), 0.0)  # Rodden et al. 1971, eq. A.5
    sigma = np.where(behind, -1.0, 1.0)
    m_term = mach * beta_sq * r1s**2 / (big_r * (big_r - mach * x0))  # M r1/(R sqrt(1+u1^2))
    phase_x0 = np.exp(-1j * kappa * x0)
    phase_1 = np.exp(-1j * kappa * (mach * (big_r - mach * x0) / beta_sq))
    k10 = 1.0 + x0 / big_r  # Rodden et al. 1971, eq. 15 (1971 sign)
    # Rodden et al. 1971, eq. 7 (1971 sign) times exp(-i w x0/U), minus eq. 15: eq. 27b
    p = head * phase_x0 + (sigma * q - 1j * kappa * r1s * re_u + m_term) * phase_1 - k10
    limit = np.where(x0 > 0.0, 2.0 * (phase_x0 - 1.0), 0.0)
    return np.where(on_line, limit, p)


def doublet_line_integral(
    samples: ComplexArray, ybar: FloatArray, e: FloatArray, fit: str
) -> ComplexArray:
    """``int_{-e}^{e} P(eta) / (ybar - eta)^2 d eta`` (finite part) of a polynomial fit of P.

    Parameters
    ----------
    samples : ndarray, complex, shape (..., n_samples)
        ``P`` at ``eta = sample_fractions(fit) * e`` (5 for quartic, 3 for parabolic).
    ybar : ndarray, shape (...)
        Receiving point's y relative to the doublet line's midpoint (length).
    e : ndarray, shape (...)
        Half width of the doublet line in y (length).
    fit : {"quartic", "parabolic"}

    Returns
    -------
    ndarray, complex, shape (...)

    Notes
    -----
    With ``P ~ A eta^2 + B eta + C + D eta^3 + E eta^4`` (D = E = 0 for the parabola), and
    ``F = 2e/(ybar^2 - e^2)``, ``L = ln((ybar - e)^2/(ybar + e)^2)`` (planar, z = 0):

    .. math:: \\int = (\\bar y^2 A + \\bar y B + C + \\bar y^3 D + \\bar y^4 E) F
       + (B/2 + \\bar y A + 3\\bar y^2 D/2 + 2 \\bar y^3 E) L
       + 2e (A + 2 \\bar y D + (3 \\bar y^2 + e^2/3) E),

    Rodden et al. 1998, eq. 20 at z = 0 (Rodden et al. 1971, eq. 34 for the parabola); the
    finite part (Mangler) holds for ``|ybar| < e`` as well.
    """
    e2 = e * e
    if fit == "quartic":
        pm, pmh, ps, pph, pp = (samples[..., i] for i in range(5))
        big_a = -(pm - 16.0 * pmh + 30.0 * ps - 16.0 * pph + pp) / (6.0 * e2)  # 1998, eq. 15
        big_b = (pm - 8.0 * pmh + 8.0 * pph - pp) / (6.0 * e)  # Rodden et al. 1998, eq. 16
        big_c = ps  # Rodden et al. 1998, eq. 17
        big_d = -2.0 * (pm - 2.0 * pmh + 2.0 * pph - pp) / (3.0 * e2 * e)  # 1998, eq. 18
        big_e = 2.0 * (pm - 4.0 * pmh + 6.0 * ps - 4.0 * pph + pp) / (3.0 * e2 * e2)  # eq. 19
    elif fit == "parabolic":
        pm, ps, pp = (samples[..., i] for i in range(3))
        big_a = (pm - 2.0 * ps + pp) / (2.0 * e2)  # Rodden et al. 1971, eq. 28
        big_b = (pp - pm) / (2.0 * e)  # Rodden et al. 1971, eq. 29
        big_c = ps  # Rodden et al. 1971, eq. 30
        big_d = big_e = np.zeros_like(ps)
    else:
        sample_fractions(fit)  # raises with the valid names
        raise AssertionError  # pragma: no cover
    y, y2 = ybar, ybar * ybar
    f = 2.0 * e / (y2 - e2)
    log = np.log((y - e) ** 2 / (y + e) ** 2)
    # Rodden et al. 1998, eq. 20 with z = 0 (1971, eq. 34 when D = E = 0)
    return (
        (y2 * big_a + y * big_b + big_c + y * y2 * big_d + y2 * y2 * big_e) * f
        + (0.5 * big_b + y * big_a + 1.5 * y2 * big_d + 2.0 * y * y2 * big_e) * log
        + 2.0 * e * (big_a + 2.0 * y * big_d + (3.0 * y2 + e2 / 3.0) * big_e)
    )


# --- nonplanar boxes ----------------------------------------------------------------------
