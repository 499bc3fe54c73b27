"""The nonplanar kernel functions of the doublet-lattice method (pure, vectorised): the
counterparts of :mod:`aeroflutter.aero.dlm._kernel`'s planar ones, for boxes in any
planes parallel to the stream.

- :func:`horseshoe_normalwash_3d`: the horseshoe by Biot-Savart in 3-D, the velocity
  taken along the receiving normal;
- :func:`nonplanar_incremental_kernels`: the increments of both kernel numerators, K1 (as
  the planar one, with the 3-D distance r1) and K2 with its integral I2
  (:func:`kernel_integral_i2`; Rodden et al. 1971, eqs. 7-8, A.6-A.9);
- :func:`line_moments` and :func:`doublet_line_weights`: the integrals of the spanwise
  fits of ``P1/r1^2`` and ``P2/r1^4`` along the doublet line at ``zbar != 0`` (Rodden et
  al. 1998, eqs. 20-34), as weights of the kernel samples that depend on geometry alone,
  with Nastran's small-z thresholds and arctan series.

Sign convention and references as :mod:`aeroflutter.aero.dlm._kernel`. The branch
handling (the |zbar| <= 0.001 e coplanar threshold, the six-term arctan series for
|r| <= 0.3, the 1/zbar^2 form for |1/r| <= 0.1) follows Nastran's as DLR's PanelAero
reproduces it; tests/test_dlm_nonplanar.py compares the AIC with PanelAero's.
"""

from __future__ import annotations

import numpy as np

from aeroflutter.aero.dlm._kernel import (
    _ON_LINE,
    BoolArray,
    ComplexArray,
    FloatArray,
    _fit,
    _kernel_geometry,
    _one_minus_u_over_root,
    sample_fractions,
)

__all__ = [
    "doublet_line_weights",
    "horseshoe_normalwash_3d",
    "kernel_integral_i2",
    "line_moments",
    "nonplanar_incremental_kernels",
]


# Nastran's thresholds (as PanelAero reproduces them, Rodden et al. 1971, 1998): a receiving
# point with |zbar| <= _COPLANAR e lies in the sending box's plane (planar formulas, no K2
# part); for |r| <= _SERIES_RATIO, r = 2 e |zbar| / (ybar^2 + zbar^2 - e^2), the arctan is
# expanded in its series; for |1/r| <= _NEAR_CIRCLE the K2 integral takes its 1/zbar^2 form.
_COPLANAR = 1e-3
_SERIES_RATIO = 0.3
_NEAR_CIRCLE = 0.1
_SERIES_TERMS = range(2, 8)  # Rodden et al. 1971, eq. 33: n = 2 .. 7

# Power coefficients of the spanwise fits in units of e: the fit's coefficient of eta^n is
# (sum_s _FIT[n, s] P(eta_s)) / e^n, n = 0 .. 4 (C, B, A, D, E of Rodden et al. 1998,
# eqs. 15-19, 28-32; C, B, A of Rodden et al. 1971, eqs. 28-30, 37-39).
_FIT = {
    "quartic": np.array(
        [
            [0.0, 0.0, 6.0, 0.0, 0.0],
            [1.0, -8.0, 0.0, 8.0, -1.0],
            [-1.0, 16.0, -30.0, 16.0, -1.0],
            [-4.0, 8.0, 0.0, -8.0, 4.0],
            [4.0, -16.0, 24.0, -16.0, 4.0],
        ]
    )
    / 6.0,
    "parabolic": np.array([[0.0, 2.0, 0.0], [-1.0, 0.0, 1.0], [1.0, -2.0, 1.0]]) / 2.0,
}


def horseshoe_normalwash_3d(
    points: FloatArray, normals: FloatArray, start: FloatArray, end: FloatArray, beta: float
) -> FloatArray:
    """Normalwash of unit-circulation horseshoe vortices anywhere in space (Biot-Savart).

    Parameters
    ----------
    points, normals : ndarray, shape (..., 3)
        Receiving points (length) and the unit normals there; the normalwash is the
        induced velocity's component along the normal (its y and z components: the boxes
        are parallel to the stream).
    start, end : ndarray, shape (..., 3), broadcastable with ``points``
        Ends of the bound leg; the circulation runs from ``start`` to ``end``, the trailing
        legs from x = +infinity to ``start`` and from ``end`` to x = +infinity.
    beta : float
        ``sqrt(1 - M^2)``; x is divided by it (Prandtl-Glauert).

    Returns
    -------
    ndarray, shape of the broadcast
        w per unit circulation (1/length); in the plane z = 0 with normals +z it is
        :func:`horseshoe_normalwash`.
    """
    scale = np.array([1.0 / beta, 1.0, 1.0])
    a = (points - start) * scale  # r1 = P - A, x scaled
    b = (points - end) * scale  # r2 = P - B
    r0 = (end - start) * scale
    ny, nz = normals[..., 1], normals[..., 2]
    tiny = _ON_LINE * np.linalg.norm(r0, axis=-1)
    la, lb = np.linalg.norm(a, axis=-1), np.linalg.norm(b, axis=-1)
    cross = np.cross(a, b)  # r1 x r2
    cross_sq = np.einsum("...i,...i->...", cross, cross)
    ha_sq = a[..., 1] ** 2 + a[..., 2] ** 2  # distance^2 of P from the trailing legs' lines
    hb_sq = b[..., 1] ** 2 + b[..., 2] ** 2
    with np.errstate(divide="ignore", invalid="ignore"):
        dot = np.einsum("...i,...i->...", r0, a / la[..., None] - b / lb[..., None])
        # Katz & Plotkin 2001, sec. 10.4.5: V = Gamma/(4 pi) (r1 x r2)/|r1 x r2|^2 r0.(..)
        bound = np.where(
            cross_sq > (tiny * np.maximum(la, lb)) ** 2,
            (cross[..., 1] * ny + cross[..., 2] * nz) * dot / cross_sq,
            0.0,
        )
        # Katz & Plotkin 2001, sec. 10.4.7: a semi-infinite leg along +x from B induces
        # (1 + cos) (0, -r_z, r_y) / h^2 (the segment's limit); the inner leg runs inward
        leg_out = np.where(
            hb_sq > tiny * tiny,
            (1.0 + b[..., 0] / lb) * (b[..., 1] * nz - b[..., 2] * ny) / hb_sq,
            0,
        )
        leg_in = np.where(
            ha_sq > tiny * tiny,
            (1.0 + a[..., 0] / la) * (a[..., 1] * nz - a[..., 2] * ny) / ha_sq,
            0,
        )
    return np.asarray((bound + leg_out - leg_in) / (4.0 * np.pi), dtype=float)


def _series_i2(
    u_abs: FloatArray, k1_sq: FloatArray, a: FloatArray, s: FloatArray
) -> tuple[FloatArray, ...]:
    """The sums of :func:`_series` and those of J0 (Rodden et al. 1971, eq. A.8).

    With ``w = a e^{-s u}``, ``g = 1/(s^2 + k1^2)``: ``sum w s g``, ``sum w g``,
    ``sum a g``, and ``sum w s^2 g^2``, ``sum w s g^2``, ``sum w g^2``, ``sum a s^2 g^2``,
    ``sum a g^2``; ``sum w/(s + i k1)^2 = sum w (s^2 - k1^2 - 2 i s k1) g^2``.
    """
    shape = np.broadcast_shapes(u_abs.shape, k1_sq.shape)
    sums = [np.zeros(shape) for _ in range(8)]
    re_u, im_u, im_0, ta_u, tb_u, tc_u, ta_0, tc_0 = sums
    g, g2, w, term = (np.empty(shape) for _ in range(4))
    for a_n, s_n in zip(a, s, strict=True):  # loop over the series terms only
        np.add(k1_sq, s_n * s_n, out=g)
        np.reciprocal(g, out=g)
        np.multiply(g, g, out=g2)
        np.multiply(a_n * np.exp(-s_n * u_abs), g, out=w)  # w g
        im_u += w
        np.multiply(w, s_n, out=term)
        re_u += term
        np.multiply(w, g, out=w)  # w g^2
        tc_u += w
        w *= s_n
        tb_u += w
        w *= s_n
        ta_u += w
        np.multiply(g, a_n, out=term)
        im_0 += term
        np.multiply(g2, a_n, out=term)
        tc_0 += term
        term *= s_n * s_n
        ta_0 += term
    return re_u, im_u, im_0, ta_u, tb_u, tc_u, ta_0, tc_0


def _i2_parts(
    u_abs: FloatArray, root: FloatArray, k1: FloatArray, sums: tuple[FloatArray, ...]
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """``3 I2(u1) = head + (sign(u1) re + i im) e^{-i k1 u1}``: (head, re, im).

    ``root = sqrt(1 + u1^2)``. Rodden et al. 1971, eq. A.6 with eqs. A.4 and A.8 at
    ``|u1|``, and eq. A.9 for u1 < 0 (``head`` is ``2 Re 3 I2(0)`` there, else 0; the
    caller masks it).
    """
    re_u, im_u, im_0, ta_u, tb_u, tc_u, ta_0, tc_0 = sums
    k1_sq = k1 * k1
    q = _one_minus_u_over_root(u_abs)
    re = (
        2.0 * q
        - u_abs / root**3
        - k1_sq * im_u
        + k1_sq * (ta_u - k1_sq * tc_u)
        + k1_sq * u_abs * re_u
    )
    im = k1 * (u_abs * q - re_u - 2.0 * k1_sq * tb_u - k1_sq * u_abs * im_u)
    head = 2.0 * (2.0 - k1_sq * im_0 + k1_sq * (ta_0 - k1_sq * tc_0))
    return head, re, im


def kernel_integral_i2(
    u1: FloatArray, k1: FloatArray, *, approximation: str = "desmarais"
) -> ComplexArray:
    """``I2(u1, k1) = int_{u1}^inf exp(-i k1 u) (1 + u^2)^(-5/2) du`` (approximated).

    The second kernel integral of the nonplanar kernel K2, from the same exponential fit as
    :func:`kernel_integral_i1` (Rodden et al. 1971, eqs. A.6-A.9).
    """
    a, s = _fit(approximation)
    u1, k1 = np.asarray(u1, dtype=float), np.asarray(k1, dtype=float)
    u_abs = np.abs(u1)
    sums = _series_i2(u_abs, k1 * k1, a, s)
    head, re, im = _i2_parts(u_abs, np.sqrt(1.0 + u_abs * u_abs), k1, sums)
    sigma = np.where(u1 >= 0.0, 1.0, -1.0)
    return (np.where(u1 >= 0.0, 0.0, head) + (sigma * re + 1j * im) * np.exp(-1j * k1 * u1)) / 3.0


def nonplanar_incremental_kernels(
    x0: FloatArray,
    r1: FloatArray,
    omega_over_u: FloatArray,
    mach: float,
    *,
    approximation: str = "desmarais",
) -> tuple[ComplexArray, ComplexArray]:
    """Incremental kernels ``P1 = K1 e^{-i w x0/U} - K10``, ``P2 = K2 e^{-i w x0/U} - K20``.

    Parameters
    ----------
    x0, r1 : ndarray, shape (...)
        Streamwise distance and distance in the y-z plane from a point of the doublet
        line to the receiving point (length): ``x0 = x - xi``,
        ``r1 = sqrt((ybar - eta)^2 + zbar^2)``.
    omega_over_u : ndarray, shape (n_k,)
        ``omega / U`` (1/length).
    mach : float
        Free-stream Mach number, 0 <= M < 1.
    approximation : {"desmarais", "laschka"}
        Fit used for the kernel integrals I1 and I2.

    Returns
    -------
    p1, p2 : ndarray, complex, shape (n_k, ...)
        Without the direction factors: the kernel of the normalwash is
        ``(P1 T1 / r1^2 + P2 T2* / r1^4)``, ``T1 = cos(gamma_r - gamma_s)``,
        ``T2* = (z0 cos gamma_r - y0 sin gamma_r)(z0 cos gamma_s - y0 sin gamma_s)``
        (Rodden et al. 1971, eqs. 5, 6, 21a), Rodden's 1971 sign. ``p1`` is
        :func:`incremental_kernel`.

    Notes
    -----
    ``K1 = I1 + M r1 e^{-i k1 u1}/(R sqrt(1+u1^2))`` and
    ``-K2 = 3 I2 + i k1 M^2 r1^2 e^{-i k1 u1}/(R^2 sqrt(1+u1^2))
    + M r1 (beta^2 r1^2 (1+u1^2)/R^2 + 2 + M r1 u1/R) e^{-i k1 u1}/(R (1+u1^2)^(3/2))``,
    with ``K10 = 1 + x0/R`` and ``-K20 = 2 + x0 (2 + beta^2 r1^2/R^2)/R`` (Rodden et al.
    1971, eqs. 7, 8, 15, 16 in the 1971 sign). At ``r1 = 0`` P1 takes its limit
    ``2 (e^{-i w x0/U} - 1)`` behind the line (0 ahead) and P2 is 0 (T2* vanishes there).
    """
    a, s = _fit(approximation)
    beta_sq, kappa, on_line, r1s, big_r, u1 = _kernel_geometry(x0, r1, omega_over_u, mach)
    root = (big_r - mach * x0) / (beta_sq * r1s)  # sqrt(1 + u1^2)
    u_abs = np.abs(u1)
    k1 = kappa * r1s  # Rodden et al. 1971, eq. 12
    sums = _series_i2(u_abs, k1 * k1, a, s)
    re_u, im_u, im_0 = sums[:3]
    behind = u1 < 0.0
    sigma = np.where(behind, -1.0, 1.0)
    phase_x0 = np.exp(-1j * kappa * x0)
    phase_1 = np.exp(-1j * kappa * (mach * (big_r - mach * x0) / beta_sq))  # e^{-i(k1 u1 + w x0/U)}
    # K1: Rodden et al. 1971, eqs. 7, A.1, A.5 (as incremental_kernel)
    head_1 = np.where(behind, 2.0 * (1.0 - k1 * k1 * im_0), 0.0)
    m_term = mach * r1s / (big_r * root)
    p1 = (
        head_1 * phase_x0
        + (sigma * (_one_minus_u_over_root(u_abs) - k1 * k1 * im_u) - 1j * k1 * re_u + m_term)
        * phase_1
        - (1.0 + x0 / big_r)  # Rodden et al. 1971, eq. 15
    )
    # K2: Rodden et al. 1971, eqs. 8, A.6-A.9, in the 1971 sign
    head_2, re_2, im_2 = _i2_parts(u_abs, root, k1, sums)
    ratio = beta_sq * r1s * r1s / (big_r * big_r)
    real_2 = m_term / root**2 * (ratio * root * root + 2.0 + mach * r1s * u1 / big_r)
    imag_2 = k1 * mach * m_term * r1s / big_r  # k1 M^2 r1^2/(R^2 sqrt(1+u1^2))
    k20 = 2.0 + x0 * (2.0 + ratio) / big_r  # Rodden et al. 1971, eq. 16, times -1
    p2 = k20 - (
        np.where(behind, head_2, 0.0) * phase_x0
        + (sigma * re_2 + real_2 + 1j * (im_2 + imag_2)) * phase_1
    )
    limit = np.where(x0 > 0.0, 2.0 * (phase_x0 - 1.0), 0.0)
    return np.where(on_line, limit, p1), np.where(on_line, 0.0, p2)


def _f_and_epsilon(
    ybar: FloatArray, zbar: FloatArray, e: FloatArray, fit: str
) -> tuple[FloatArray, FloatArray, BoolArray, BoolArray]:
    """``F = int_{-e}^{e} d eta / ((ybar - eta)^2 + zbar^2)`` and its ``epsilon``.

    Returns ``(F, epsilon, coplanar, near_circle)``: ``F = 2e/(ybar^2 + zbar^2 - e^2)
    (1 - epsilon zbar^2/e^2)`` (Rodden et al. 1998, eq. 22), the planar finite part
    ``2e/(ybar^2 - e^2)`` where ``coplanar`` (|zbar| <= 0.001 e), the series of the arctan
    (Rodden et al. 1971, eq. 33; 1998, eq. 25) where ``|r| <= 0.3`` and the arctan
    (1998, eq. 24) elsewhere, with the branch of the arctan taken past pi/2 inside the
    circle ``ybar^2 + zbar^2 < e^2`` (the ``d1, d2`` of 1998, eq. 23). Only there do the
    fits differ, as Nastran's and PanelAero's do: the parabolic (1971) series keeps the
    principal branch. ``near_circle``: ``|1/r| <= 0.1``.
    """
    az = np.abs(zbar)
    e2 = e * e
    q = ybar * ybar + zbar * zbar - e2
    coplanar = az <= _COPLANAR * e
    azs = np.where(coplanar, 1.0, az)
    with np.errstate(divide="ignore", invalid="ignore"):
        r = 2.0 * e * azs / q
        series_region = (np.abs(r) <= _SERIES_RATIO) & ~coplanar
        rs = np.where(series_region, r, 0.0)
        series = sum((-1.0) ** n / (2.0 * n - 1.0) * rs ** (2 * n - 4) for n in _SERIES_TERMS)
        eps_series = 4.0 * e2 * e2 / np.where(series_region, q, 1.0) ** 2 * series
        f_arctan = np.arctan2(2.0 * e * azs, q) / azs  # 1998, eqs. 22-24 (d1, d2: the branch)
        eps_arctan = e2 / (azs * azs) * (1.0 - f_arctan * q / (2.0 * e))
        wrap = series_region & (q < 0.0) if fit == "quartic" else np.zeros_like(coplanar)
        # the series is the principal branch; past pi/2, add pi/|z| (epsilon: its share)
        f_series = 2.0 * e / q * (1.0 - eps_series * azs * azs / e2) + np.where(
            wrap, np.pi / azs, 0.0
        )
        eps_series = eps_series - np.where(wrap, np.pi * e * q / (2.0 * azs**3), 0.0)
        f = np.where(
            coplanar,
            2.0 * e / (ybar * ybar - e2),
            np.where(series_region, f_series, f_arctan),
        )
        eps = np.where(series_region, eps_series, eps_arctan)
        near_circle = (np.abs(q) <= _NEAR_CIRCLE * 2.0 * e * azs) & ~coplanar
    return np.asarray(f, dtype=float), np.where(coplanar, 0.0, eps), coplanar, near_circle


def line_moments(
    ybar: FloatArray, zbar: FloatArray, e: FloatArray, fit: str
) -> tuple[FloatArray, FloatArray]:
    """Moments ``int eta^n / r1^2`` and ``int eta^n / r1^4`` over the doublet line, n = 0..4.

    Parameters
    ----------
    ybar, zbar : ndarray, shape (...)
        The receiving point in the sending box's frame, relative to its doublet line's
        midpoint: along the line (in the y-z plane) and along the box normal (length).
    e : ndarray, shape (...)
        Half width of the doublet line (length).
    fit : {"quartic", "parabolic"}
        Selects the branch handling of F (:func:`_f_and_epsilon`).

    Returns
    -------
    m, n : ndarray, shape (..., 5)
        ``m[..., j] = int_{-e}^{e} eta^j / ((ybar - eta)^2 + zbar^2) d eta`` (a finite part
        when coplanar), the coefficients of Rodden et al. 1998, eq. 20 (1971, eq. 34), and
        ``n[..., j] = int eta^j / ((ybar - eta)^2 + zbar^2)^2 d eta``, 1998, eq. 33 near the
        circle ``ybar^2 + zbar^2 = e^2`` (|1/r| <= 0.1), eq. 34 elsewhere (1971, eqs. 40,
        41), 0 when coplanar (the K2 part vanishes there).
    """
    shape = np.broadcast_shapes(np.shape(ybar), np.shape(zbar), np.shape(e))
    ybar, zbar, e = (np.broadcast_to(np.asarray(v, dtype=float), shape) for v in (ybar, zbar, e))
    f, eps, coplanar, near_circle = _f_and_epsilon(ybar, zbar, e, fit)
    y, y2, z2, e2 = ybar, ybar * ybar, zbar * zbar, e * e
    y4, z4 = y2 * y2, z2 * z2
    qa, qb = (y - e) ** 2 + z2, (y + e) ** 2 + z2
    log = np.log(qa / qb)
    # Rodden et al. 1998, eq. 20: the coefficients of C, B, A, D, E
    m = np.stack(
        [
            f,
            y * f + 0.5 * log,
            (y2 - z2) * f + y * log + 2.0 * e,
            y * (y2 - 3.0 * z2) * f + 0.5 * (3.0 * y2 - z2) * log + 4.0 * e * y,
            (y4 - 6.0 * y2 * z2 + z4) * f
            + 2.0 * y * (y2 - z2) * log
            + 2.0 * e * (3.0 * y2 - z2 + e2 / 3.0),
        ],
        axis=-1,
    )
    # the polynomial that multiplies F (1998, eq. 33) and epsilon (eq. 34)
    poly = np.stack(
        [np.ones_like(y), y, y2 + z2, y * (y2 + 3.0 * z2), y4 + 6.0 * y2 * z2 - 3.0 * z4], axis=-1
    )
    tail = np.stack(  # the log terms of D and E, both forms
        [np.zeros_like(y), np.zeros_like(y), np.zeros_like(y), 0.5 * log, 2.0 * (e + y * log)],
        axis=-1,
    )
    with np.errstate(divide="ignore", invalid="ignore"):
        # 1998, eq. 33: (1/(2 zbar^2)) [F poly + g(+e)/qb - g(-e)/qa] + tail
        def edge(s: FloatArray) -> FloatArray:
            return np.stack(
                [
                    y + s,
                    y2 + z2 + y * s,
                    (y2 + z2) * y + (y2 - z2) * s,
                    y4 - z4 + (y2 - 3.0 * z2) * y * s,
                    (y4 - 2.0 * y2 * z2 - 3.0 * z4) * y + (y4 - 6.0 * y2 * z2 + z4) * s,
                ],
                axis=-1,
            )

        z2s = np.where(near_circle, z2, 1.0)[..., None]
        near = (f[..., None] * poly + edge(e) / qb[..., None] - edge(-e) / qa[..., None]) / (
            2.0 * z2s
        ) + tail
        # 1998, eq. 34: (e/q) [h / (qa qb) - epsilon poly / e^2] + tail
        h = np.stack(
            [
                2.0 * (y2 + z2 + e2),
                4.0 * y * e2,
                2.0 * (y2 + z2 + e2) * e2,
                2.0 * y * (y4 - 2.0 * e2 * y2 + 2.0 * y2 * z2 + 3.0 * e2 * e2 + 2.0 * e2 * z2 + z4),
                2.0
                * (
                    3.0 * y4 * y2
                    - 7.0 * e2 * y4
                    + 5.0 * y4 * z2
                    + 6.0 * e2 * e2 * y2
                    + 6.0 * e2 * y2 * z2
                    - 3.0 * e2 * z4
                    - z4 * z2
                    + y2 * z4
                    - 2.0 * e2 * e2 * z2
                ),
            ],
            axis=-1,
        )
        q = np.where(near_circle | coplanar, 1.0, y2 + z2 - e2)[..., None]
        far = (e[..., None] / q) * (h / (qa * qb)[..., None] - (eps / e2)[..., None] * poly) + tail
        n = np.where(near_circle[..., None], near, far)
    return m, np.where(coplanar[..., None], 0.0, n)


def doublet_line_weights(
    ybar: FloatArray, zbar: FloatArray, e: FloatArray, fit: str
) -> tuple[FloatArray, FloatArray]:
    """Weights of the kernel samples in the doublet-line integrals of the spanwise fit.

    ``int P1 / r1^2 d eta = sum_s w1[..., s] P1(eta_s)`` and
    ``int P2 / r1^4 d eta = sum_s w2[..., s] P2(eta_s)``, ``eta_s = sample_fractions(fit)
    * e``, for P1, P2 replaced by their quartic (parabolic) fits: the moments of
    :func:`line_moments` times the fit's coefficients (Rodden et al. 1998, eqs. 15-19,
    28-32; 1971, eqs. 28-30, 37-39). Geometry only: one set of weights serves every k.
    """
    sample_fractions(fit)  # raises with the valid names
    fit_matrix = _FIT[fit]
    m, n = line_moments(ybar, zbar, e, fit)
    size = fit_matrix.shape[0]
    powers = np.asarray(e, dtype=float)[..., None] ** -np.arange(size)  # 1/e^j
    w1 = np.einsum("...j,js->...s", m[..., :size] * powers, fit_matrix)
    w2 = np.einsum("...j,js->...s", n[..., :size] * powers, fit_matrix)
    return w1, w2
