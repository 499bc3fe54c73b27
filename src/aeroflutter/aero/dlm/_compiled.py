"""The AIC compiled with numba: each (k, receiving box, sending box) entry in one pass.

The same formulas as the NumPy reference (:mod:`~aeroflutter.aero.dlm._kernel`, assembled
by :mod:`~aeroflutter.aero.dlm._aic`), written as scalar loops that numba compiles.
:func:`planar_aic`, for planar grids:

- the steady part, the horseshoe normalwash in the plane (Katz & Plotkin 2001,
  secs. 10.4.5, 10.4.7), as :func:`~aeroflutter.aero.dlm._kernel.horseshoe_normalwash`;
- the oscillatory increment, the planar incremental kernel (Rodden et al. 1971, eqs. 7,
  10-12, 15, A.1, A.4, A.5) at the doublet line's samples, integrated by the quartic fit
  (Rodden et al. 1998, eqs. 15-20) or the parabolic one (Rodden et al. 1971, eqs. 28-34),
  as :func:`~aeroflutter.aero.dlm._kernel.incremental_kernel` and
  :func:`~aeroflutter.aero.dlm._kernel.doublet_line_integral`.

:func:`nonplanar_aic`, for boxes in any planes parallel to the stream:

- the steady part, the 3-D horseshoe's normalwash (Katz & Plotkin 2001, secs. 10.4.5,
  10.4.7), as :func:`~aeroflutter.aero.dlm._nonplanar.horseshoe_normalwash_3d`;
- the increment, K1 with ``T1`` and K2 with ``T2*`` (Rodden et al. 1971, eqs. 5-8, 15, 16,
  21a, A.1-A.9) at the samples, integrated in the sending box's frame with the weights of
  the spanwise fit (Rodden et al. 1998, eqs. 15-34, with Nastran's thresholds), as
  :func:`~aeroflutter.aero.dlm._nonplanar.nonplanar_incremental_kernels` and
  :func:`~aeroflutter.aero.dlm._nonplanar.doublet_line_weights`. The K2 sums are skipped
  where the pair is coplanar (the weights of K2 vanish there).

The receiving boxes are shared among threads (``prange``); for one receiving box and one
sending box, everything that does not depend on k (the distances, ``R``, ``u1``, the fit's
exponentials ``a_n exp(-s_n |u1|)``, the doublet line's logarithm or weights) is computed once and
reused for every k of the call. Nothing is held but the result and a few dozen scalars
per thread, so the memory is the result's, ``16 n_k n_boxes^2`` bytes.
``tests/test_dlm_compiled.py`` checks the result against the NumPy path.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange
from numpy.typing import NDArray

__all__ = ["nonplanar_aic", "planar_aic"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
ComplexArray = NDArray[np.complex128]

# As _kernel._ON_LINE: a leg closer to the receiving point than this fraction of the bound
# leg's length induces nothing there.
_ON_LINE = 1e-10
# As _aic's side-edge test: |ybar| within this fraction of e of the line's half width.
_SIDE_EDGE = 1e-9
_MAX_SAMPLES = 5
_MAX_TERMS = 16


@njit(cache=True, fastmath=False, inline="always")
def _horseshoe(
    px: float, py: float, ax: float, ay: float, bx: float, by: float, inv_beta: float
) -> float:
    """Planar horseshoe normalwash per unit circulation (``horseshoe_normalwash``)."""
    a0, a1 = (px - ax) * inv_beta, py - ay  # r1 = P - A, x scaled
    b0, b1 = (px - bx) * inv_beta, py - by  # r2 = P - B
    r00, r01 = (bx - ax) * inv_beta, by - ay
    tiny = _ON_LINE * math.hypot(r00, r01)
    la, lb = math.hypot(a0, a1), math.hypot(b0, b1)
    cross = a0 * b1 - a1 * b0  # (r1 x r2)_z
    bound = 0.0
    if abs(cross) > tiny * max(la, lb):
        dot = r00 * (a0 / la - b0 / lb) + r01 * (a1 / la - b1 / lb)
        bound = dot / cross  # Katz & Plotkin 2001, sec. 10.4.5
    leg_out = (1.0 + b0 / lb) / b1 if abs(b1) > tiny else 0.0  # sec. 10.4.7
    leg_in = (1.0 + a0 / la) / a1 if abs(a1) > tiny else 0.0
    return (bound + leg_out - leg_in) / (4.0 * math.pi)


EXPONENTIALS_DIRECT, EXPONENTIALS_POWERS, EXPONENTIALS_SQUARES = 0, 1, 2


def exponent_steps(fit_s: FloatArray) -> int:
    """How the fit's ``exp(-s_n u)`` can follow one from another.

    Laschka's ``s_n = n c`` gives ``exp(-s_n u) = exp(-c u)^n`` (:data:`EXPONENTIALS_POWERS`,
    one product per term); Desmarais' ``s_n = 2^n b`` gives ``exp(-s_(n+1) u) = exp(-s_n
    u)^2`` (:data:`EXPONENTIALS_SQUARES`). Either turns 11 or 12 exponentials into one; the
    relative error of the n-th term grows to ``n`` (``2^n``) round-offs, at most 5e-13 on
    Desmarais' last, 0.002-weighted term. Any other table: one exponential per term.
    """
    s = np.asarray(fit_s, dtype=float)
    if np.all(s[1:] == 2.0 * s[:-1]):
        return EXPONENTIALS_SQUARES
    if np.allclose(s, s[0] * np.arange(1, s.size + 1), rtol=1e-15, atol=0.0):
        return EXPONENTIALS_POWERS
    return EXPONENTIALS_DIRECT


@njit(cache=True, fastmath=False, inline="always")
def _decay(
    fit_a: FloatArray,
    fit_s: FloatArray,
    u_abs: float,
    exponent_steps: int,
    decay: FloatArray,
    s: int,
) -> None:
    """``decay[t, s] = a_t exp(-s_t |u1|)`` for every term t of the fit (Rodden et al.
    1971, eq. A.4's exponentials), each power from the previous one as
    :func:`exponent_steps` says."""
    power = math.exp(-fit_s[0] * u_abs)
    first = power
    decay[0, s] = fit_a[0] * power
    for t in range(1, fit_a.shape[0]):
        if exponent_steps == EXPONENTIALS_SQUARES:
            power = power * power
        elif exponent_steps == EXPONENTIALS_POWERS:
            power = power * first
        else:
            power = math.exp(-fit_s[t] * u_abs)
        decay[t, s] = fit_a[t] * power


@njit(cache=True, fastmath=False, inline="always")
def _phase(angle: float) -> complex:
    """``exp(-i angle)``."""
    return complex(math.cos(angle), -math.sin(angle))


@njit(cache=True, fastmath=False, inline="always")
def _line_integral(
    samples: NDArray[np.complex128], ybar: float, e: float, f: float, log: float, quartic: bool
) -> complex:
    """The doublet-line integral of the fit of ``samples`` (``doublet_line_integral``)."""
    e2 = e * e
    if quartic:
        pm, pmh, ps, pph, pp = samples[0], samples[1], samples[2], samples[3], samples[4]
        big_a = -(pm - 16.0 * pmh + 30.0 * ps - 16.0 * pph + pp) / (6.0 * e2)  # 1998, eq. 15
        big_b = (pm - 8.0 * pmh + 8.0 * pph - pp) / (6.0 * e)  # Rodden et al. 1998, eq. 16
        big_c = ps  # Rodden et al. 1998, eq. 17
        big_d = -2.0 * (pm - 2.0 * pmh + 2.0 * pph - pp) / (3.0 * e2 * e)  # 1998, eq. 18
        big_e = 2.0 * (pm - 4.0 * pmh + 6.0 * ps - 4.0 * pph + pp) / (3.0 * e2 * e2)  # eq. 19
    else:
        pm, ps, pp = samples[0], samples[1], samples[2]
        big_a = (pm - 2.0 * ps + pp) / (2.0 * e2)  # Rodden et al. 1971, eq. 28
        big_b = (pp - pm) / (2.0 * e)  # Rodden et al. 1971, eq. 29
        big_c = ps  # Rodden et al. 1971, eq. 30
        big_d = 0.0j
        big_e = 0.0j
    y, y2 = ybar, ybar * ybar
    # Rodden et al. 1998, eq. 20 with z = 0 (1971, eq. 34 when D = E = 0)
    return (
        (y2 * big_a + y * big_b + big_c + y * y2 * big_d + y2 * y2 * big_e) * f
        + (0.5 * big_b + y * big_a + 1.5 * y2 * big_d + 2.0 * y * y2 * big_e) * log
        + 2.0 * e * (big_a + 2.0 * y * big_d + (3.0 * y2 + e2 / 3.0) * big_e)
    )


@njit(parallel=True, fastmath=False, cache=True)
def planar_aic(  # noqa: C901 - one pass over the pairs, kept in one loop nest on purpose
    receiving: FloatArray,
    line_start: FloatArray,
    line_end: FloatArray,
    chord: FloatArray,
    columns: IntArray,
    kappa: FloatArray,
    mach: float,
    fractions: FloatArray,
    fit_a: FloatArray,
    fit_s: FloatArray,
    exponent_steps: int,
    quartic: bool,
    out: ComplexArray,
) -> NDArray[np.bool_]:
    """Add the planar ``D`` of the sending boxes to ``out`` (steady part and increment).

    Parameters
    ----------
    receiving : ndarray, shape (n, 3)
        Receiving points.
    line_start, line_end : ndarray, shape (n_senders, 3)
        Ends of the sending boxes' doublet lines.
    chord : ndarray, shape (n_senders,)
        Sending boxes' chords.
    columns : ndarray of int, shape (n_senders,)
        Column of ``out`` each sending box adds to (an image box adds to its box's column).
    kappa : ndarray, shape (n_k,)
        ``omega/U`` of each k (1/length); 0 gives the steady part alone.
    mach : float
        Free-stream Mach number.
    fractions : ndarray, shape (n_samples,)
        ``sample_fractions(fit)``.
    fit_a, fit_s : ndarray
        The kernel-integral fit's ``a_n``, ``s_n``.
    exponent_steps : int
        How ``exp(-s_n u)`` follows from its predecessor (:func:`exponent_steps`).
    quartic : bool
        The quartic fit (5 samples) or the parabolic one (3).
    out : ndarray, complex, shape (n_k, n, n_columns)
        Added to in place.

    Returns
    -------
    ndarray of bool, shape (n,)
        The receiving points lying on a sending box's side edge (their rows are not
        complete; the caller raises).
    """
    n, n_senders, n_k = receiving.shape[0], line_start.shape[0], kappa.shape[0]
    n_samples, n_terms = fractions.shape[0], fit_a.shape[0]
    beta_sq = 1.0 - mach * mach
    inv_beta = 1.0 / math.sqrt(beta_sq)
    fit_s_sq = fit_s * fit_s
    on_edge = np.zeros(n, dtype=np.bool_)
    for i in prange(n):
        # per-thread scratch: the k-independent parts of each sample, then its kernel
        x0 = np.empty(_MAX_SAMPLES)
        r1s = np.empty(_MAX_SAMPLES)
        big_r = np.empty(_MAX_SAMPLES)
        u1 = np.empty(_MAX_SAMPLES)
        q0 = np.empty(_MAX_SAMPLES)
        m_term = np.empty(_MAX_SAMPLES)
        k10 = np.empty(_MAX_SAMPLES)
        line_phase = np.empty(_MAX_SAMPLES)
        decay = np.empty((_MAX_TERMS, _MAX_SAMPLES))  # a_n exp(-s_n |u1|)
        samples = np.empty(_MAX_SAMPLES, dtype=np.complex128)
        px, py = receiving[i, 0], receiving[i, 1]
        for j in range(n_senders):
            col = columns[j]
            ax, ay, bx, by = line_start[j, 0], line_start[j, 1], line_end[j, 0], line_end[j, 1]
            # Gamma = U chord Delta c_p / 2 (Kutta-Joukowski on the box)
            steady = _horseshoe(px, py, ax, ay, bx, by, inv_beta) * (0.5 * chord[j])
            for ik in range(n_k):
                out[ik, i, col] += steady
            mx, my = 0.5 * (ax + bx), 0.5 * (ay + by)
            e = 0.5 * (by - ay)  # semi-width of the doublet line
            tan_sweep = (bx - ax) / (by - ay)
            ybar, xbar = py - my, px - mx
            if abs(abs(ybar) - e) <= _SIDE_EDGE * e:
                on_edge[i] = True
                continue
            for s in range(n_samples):
                eta = fractions[s] * e
                x0[s] = xbar - eta * tan_sweep  # x - xi(eta)
                r1 = abs(ybar - eta)  # planar: r1 = |y - eta|
                r1s[s] = r1 if r1 > 0.0 else 1.0
                big_r[s] = math.sqrt(x0[s] * x0[s] + beta_sq * r1s[s] * r1s[s])  # 1971, eq. 10
                u1[s] = (mach * big_r[s] - x0[s]) / (beta_sq * r1s[s])  # 1971, eq. 11
                u_abs = abs(u1[s])
                root = math.sqrt(1.0 + u_abs * u_abs)
                q0[s] = 1.0 / (root * (root + u_abs))  # 1 - u/sqrt(1 + u^2)
                # M r1/(R sqrt(1+u1^2))
                m_term[s] = mach * beta_sq * r1s[s] ** 2 / (big_r[s] * (big_r[s] - mach * x0[s]))
                k10[s] = 1.0 + x0[s] / big_r[s]  # Rodden et al. 1971, eq. 15 (1971 sign)
                line_phase[s] = mach * (big_r[s] - mach * x0[s]) / beta_sq
                _decay(fit_a, fit_s, u_abs, exponent_steps, decay, s)
                if r1 <= 0.0:
                    r1s[s] = -1.0  # on the line: the limit below
            y2, e2 = ybar * ybar, e * e
            f = 2.0 * e / (y2 - e2)
            log = math.log((ybar - e) ** 2 / (ybar + e) ** 2)
            scale = chord[j] / (8.0 * math.pi)  # Rodden et al. 1971, eq. 34
            for ik in range(n_k):
                kap = kappa[ik]
                if kap == 0.0:
                    continue
                for s in range(n_samples):
                    if r1s[s] < 0.0:  # the limit on the line, behind it and ahead
                        samples[s] = 0.0j
                        if x0[s] > 0.0:
                            samples[s] = 2.0 * (_phase(kap * x0[s]) - 1.0)
                        continue
                    k1_sq = (kap * r1s[s]) ** 2  # Rodden et al. 1971, eq. 12
                    re_u, im_u, im_0 = 0.0, 0.0, 0.0
                    for t in range(n_terms):  # Rodden et al. 1971, eq. A.4
                        g = 1.0 / (k1_sq + fit_s_sq[t])
                        term = decay[t, s] * g
                        im_u += term
                        re_u += term * fit_s[t]
                        im_0 += g * fit_a[t]
                    q = q0[s] - k1_sq * im_u
                    sigma = 1.0
                    behind = 0.0j
                    if u1[s] < 0.0:  # Rodden et al. 1971, eq. A.5
                        sigma = -1.0
                        behind = 2.0 * (1.0 - k1_sq * im_0) * _phase(kap * x0[s])
                    # Rodden et al. 1971, eq. 7 times exp(-i w x0/U), minus eq. 15: eq. 27b
                    samples[s] = (
                        behind
                        + complex(sigma * q + m_term[s], -kap * r1s[s] * re_u)
                        * _phase(kap * line_phase[s])
                        - k10[s]
                    )
                line = _line_integral(samples, ybar, e, f, log, quartic)
                out[ik, i, col] += line * scale
    return on_edge


# --- nonplanar boxes ----------------------------------------------------------------------

# As _kernel's Nastran thresholds: coplanar within this fraction of e (planar formulas, no
# K2 part), the arctan's series for |r| <= _SERIES_RATIO, the 1/zbar^2 form of the K2
# integral for |1/r| <= _NEAR_CIRCLE.
_COPLANAR = 1e-3
_SERIES_RATIO = 0.3
_NEAR_CIRCLE = 0.1
# As _aic's side-edge test off the plane: within this fraction of e of the sending plane.
_COPLANAR_SIDE_EDGE = 1e-3
_N_MOMENTS = 5


@njit(cache=True, fastmath=False, inline="always")
def _horseshoe_3d(
    px: float,
    py: float,
    pz: float,
    ny: float,
    nz: float,
    start: FloatArray,
    end: FloatArray,
    inv_beta: float,
) -> float:
    """Horseshoe normalwash per unit circulation in 3-D (``horseshoe_normalwash_3d``)."""
    a0, a1, a2 = (px - start[0]) * inv_beta, py - start[1], pz - start[2]  # r1 = P - A
    b0, b1, b2 = (px - end[0]) * inv_beta, py - end[1], pz - end[2]  # r2 = P - B
    r00, r01, r02 = (end[0] - start[0]) * inv_beta, end[1] - start[1], end[2] - start[2]
    tiny = _ON_LINE * math.sqrt(r00 * r00 + r01 * r01 + r02 * r02)
    la = math.sqrt(a0 * a0 + a1 * a1 + a2 * a2)
    lb = math.sqrt(b0 * b0 + b1 * b1 + b2 * b2)
    c0, c1, c2 = a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0  # r1 x r2
    cross_sq = c0 * c0 + c1 * c1 + c2 * c2
    bound = 0.0
    if cross_sq > (tiny * max(la, lb)) ** 2:
        dot = r00 * (a0 / la - b0 / lb) + r01 * (a1 / la - b1 / lb) + r02 * (a2 / la - b2 / lb)
        bound = (c1 * ny + c2 * nz) * dot / cross_sq  # Katz & Plotkin 2001, sec. 10.4.5
    ha_sq, hb_sq = a1 * a1 + a2 * a2, b1 * b1 + b2 * b2  # from the trailing legs' lines
    leg_out, leg_in = 0.0, 0.0
    if hb_sq > tiny * tiny:  # Katz & Plotkin 2001, sec. 10.4.7
        leg_out = (1.0 + b0 / lb) * (b1 * nz - b2 * ny) / hb_sq
    if ha_sq > tiny * tiny:
        leg_in = (1.0 + a0 / la) * (a1 * nz - a2 * ny) / ha_sq
    return (bound + leg_out - leg_in) / (4.0 * math.pi)


@njit(cache=True, fastmath=False, inline="always")
def _f_and_epsilon(
    ybar: float, zbar: float, e: float, quartic: bool
) -> tuple[float, float, bool, bool]:
    """``(F, epsilon, coplanar, near_circle)`` of one pair (``_nonplanar._f_and_epsilon``).

    Rodden et al. 1998, eqs. 22-25 (the arctan, its series past pi/2 inside the circle for
    the quartic fit), 1971, eq. 33 (the series), the planar finite part when coplanar.
    """
    az = abs(zbar)
    e2 = e * e
    q = ybar * ybar + zbar * zbar - e2
    coplanar = az <= _COPLANAR * e
    if coplanar:
        return 2.0 * e / (ybar * ybar - e2), 0.0, True, False
    near_circle = abs(q) <= _NEAR_CIRCLE * 2.0 * e * az
    if q != 0.0 and abs(2.0 * e * az / q) <= _SERIES_RATIO:
        r = 2.0 * e * az / q
        r2 = r * r
        # Rodden et al. 1971, eq. 33 (1998, eq. 25): sum_{n=2..7} (-1)^n r^(2n-4)/(2n-1)
        series = 1.0 / 3.0 - r2 / 5.0 + r2 * r2 / 7.0 - r2**3 / 9.0 + r2**4 / 11.0 - r2**5 / 13.0
        eps = 4.0 * e2 * e2 / (q * q) * series
        f = 2.0 * e / q * (1.0 - eps * az * az / e2)
        if quartic and q < 0.0:  # the arctan past pi/2: add pi/|z| (epsilon: its share)
            f += math.pi / az
            eps -= math.pi * e * q / (2.0 * az**3)
        return f, eps, False, near_circle
    f = math.atan2(2.0 * e * az, q) / az  # Rodden et al. 1998, eqs. 22-24 (d1, d2)
    eps = e2 / (az * az) * (1.0 - f * q / (2.0 * e))
    return f, eps, False, near_circle


@njit(cache=True, fastmath=False, inline="always")
def _line_weights(
    ybar: float,
    zbar: float,
    e: float,
    quartic: bool,
    fit_matrix: FloatArray,
    m: FloatArray,
    n: FloatArray,
    w1: FloatArray,
    w2: FloatArray,
) -> bool:
    """The samples' weights ``w1``, ``w2`` of one pair (``doublet_line_weights``).

    The moments ``m_j = int eta^j / r1^2``, ``n_j = int eta^j / r1^4`` (Rodden et al. 1998,
    eqs. 20, 33, 34; 1971, eqs. 34, 40, 41) times the fit's coefficients (1998, eqs. 15-19,
    28-32). Returns whether the pair is coplanar (``w2`` is 0: no K2 part).
    """
    f, eps, coplanar, near_circle = _f_and_epsilon(ybar, zbar, e, quartic)
    y, y2, z2, e2 = ybar, ybar * ybar, zbar * zbar, e * e
    y4, z4 = y2 * y2, z2 * z2
    qa, qb = (y - e) ** 2 + z2, (y + e) ** 2 + z2
    log = math.log(qa / qb)
    # Rodden et al. 1998, eq. 20: the coefficients of C, B, A, D, E
    m[0] = f
    m[1] = y * f + 0.5 * log
    m[2] = (y2 - z2) * f + y * log + 2.0 * e
    m[3] = y * (y2 - 3.0 * z2) * f + 0.5 * (3.0 * y2 - z2) * log + 4.0 * e * y
    m[4] = (
        (y4 - 6.0 * y2 * z2 + z4) * f
        + 2.0 * y * (y2 - z2) * log
        + 2.0 * e * (3.0 * y2 - z2 + e2 / 3.0)
    )
    if coplanar:
        for j in range(_N_MOMENTS):
            n[j] = 0.0
    else:
        tail3, tail4 = 0.5 * log, 2.0 * (e + y * log)  # the log terms of D and E
        p2, p3, p4 = y2 + z2, y * (y2 + 3.0 * z2), y4 + 6.0 * y2 * z2 - 3.0 * z4  # poly
        if near_circle:  # 1998, eq. 33: (1/(2 zbar^2)) [F poly + g(+e)/qb - g(-e)/qa] + tail
            inv = 1.0 / (2.0 * z2)
            # g(s) = base + c s, the edge terms at eta = +e and -e
            base = (y, y2 + z2, (y2 + z2) * y, y4 - z4, (y4 - 2.0 * y2 * z2 - 3.0 * z4) * y)
            c = (1.0, y, y2 - z2, (y2 - 3.0 * z2) * y, y4 - 6.0 * y2 * z2 + z4)
            poly = (1.0, y, p2, p3, p4)
            for j in range(_N_MOMENTS):
                edges = (base[j] + c[j] * e) / qb - (base[j] - c[j] * e) / qa
                n[j] = (f * poly[j] + edges) * inv
            n[3] += tail3
            n[4] += tail4
        else:  # 1998, eq. 34: (e/q) [h / (qa qb) - epsilon poly / e^2] + tail
            over = e / (y2 + z2 - e2)
            qq = qa * qb
            ee = eps / e2
            h4 = 2.0 * (
                3.0 * y4 * y2
                - 7.0 * e2 * y4
                + 5.0 * y4 * z2
                + 6.0 * e2 * e2 * y2
                + 6.0 * e2 * y2 * z2
                - 3.0 * e2 * z4
                - z4 * z2
                + y2 * z4
                - 2.0 * e2 * e2 * z2
            )
            h3 = 2.0 * y * (y4 - 2.0 * e2 * y2 + 2.0 * y2 * z2 + 3.0 * e2 * e2 + 2.0 * e2 * z2 + z4)
            n[0] = over * (2.0 * (y2 + z2 + e2) / qq - ee)
            n[1] = over * (4.0 * y * e2 / qq - ee * y)
            n[2] = over * (2.0 * (y2 + z2 + e2) * e2 / qq - ee * p2)
            n[3] = over * (h3 / qq - ee * p3) + tail3
            n[4] = over * (h4 / qq - ee * p4) + tail4
    size = fit_matrix.shape[0]
    for s in range(size):
        a1, a2, power = 0.0, 0.0, 1.0
        for j in range(size):  # the fit's coefficient of eta^j is (sum_s fit P_s) / e^j
            a1 += m[j] * power * fit_matrix[j, s]
            a2 += n[j] * power * fit_matrix[j, s]
            power /= e
        w1[s] = a1
        w2[s] = a2
    return coplanar


@njit(parallel=True, fastmath=False, cache=True)
def nonplanar_aic(  # noqa: C901 - one pass over the pairs, kept in one loop nest on purpose
    receiving: FloatArray,
    receiving_normal: FloatArray,
    line_start: FloatArray,
    line_end: FloatArray,
    sending_normal: FloatArray,
    chord: FloatArray,
    columns: IntArray,
    kappa: FloatArray,
    mach: float,
    fractions: FloatArray,
    fit_matrix: FloatArray,
    fit_a: FloatArray,
    fit_s: FloatArray,
    exponent_steps: int,
    quartic: bool,
    out: ComplexArray,
) -> NDArray[np.bool_]:
    """Add the nonplanar ``D`` of the sending boxes to ``out`` (steady part and increment).

    As :func:`planar_aic` for boxes in any planes parallel to the stream: the steady part is
    the 3-D horseshoe's normalwash, the increment is the kernel ``P1 T1 / r1^2 + P2 T2* /
    r1^4`` (Rodden et al. 1971, eqs. 5-8, 21a, A.1-A.9) integrated along the doublet line
    in the sending box's frame with the weights of the spanwise fit (Rodden et al. 1998,
    eqs. 15-34). The weights, the distances and the fit's exponentials are computed once
    per pair for every k. Arguments as :func:`planar_aic`, and

    Parameters
    ----------
    receiving_normal : ndarray, shape (n, 3)
        Unit normals at the receiving points.
    sending_normal : ndarray, shape (n_senders, 3)
        Unit normals of the sending boxes.
    fit_matrix : ndarray, shape (n_samples, n_samples)
        ``_nonplanar._FIT[fit]``: the fit's coefficient of ``eta^j`` is
        ``sum_s fit_matrix[j, s] P(eta_s) / e^j``.

    Returns
    -------
    ndarray of bool, shape (n,)
        The receiving points lying on a sending box's side edge (a trailing line) in its
        plane; their rows are not complete (the caller raises).
    """
    n_recv, n_senders, n_k = receiving.shape[0], line_start.shape[0], kappa.shape[0]
    n_samples, n_terms = fractions.shape[0], fit_a.shape[0]
    beta_sq = 1.0 - mach * mach
    inv_beta = 1.0 / math.sqrt(beta_sq)
    fit_s_sq = fit_s * fit_s
    on_edge = np.zeros(n_recv, dtype=np.bool_)
    for i in prange(n_recv):
        # per-thread scratch: the weights, the k-independent parts of each sample
        m = np.empty(_N_MOMENTS)
        n = np.empty(_N_MOMENTS)
        w1 = np.empty(_MAX_SAMPLES)
        w2 = np.empty(_MAX_SAMPLES)
        x0 = np.empty(_MAX_SAMPLES)
        r1s = np.empty(_MAX_SAMPLES)
        big_r = np.empty(_MAX_SAMPLES)
        u_abs = np.empty(_MAX_SAMPLES)
        behind = np.empty(_MAX_SAMPLES, dtype=np.bool_)
        q0 = np.empty(_MAX_SAMPLES)
        cube = np.empty(_MAX_SAMPLES)
        m_term = np.empty(_MAX_SAMPLES)
        k10 = np.empty(_MAX_SAMPLES)
        k20 = np.empty(_MAX_SAMPLES)
        real_2 = np.empty(_MAX_SAMPLES)
        imag_2 = np.empty(_MAX_SAMPLES)
        line_phase = np.empty(_MAX_SAMPLES)
        decay = np.empty((_MAX_TERMS, _MAX_SAMPLES))  # a_n exp(-s_n |u1|)
        px, py, pz = receiving[i, 0], receiving[i, 1], receiving[i, 2]
        ny_r, nz_r = receiving_normal[i, 1], receiving_normal[i, 2]
        cos_r, sin_r = nz_r, -ny_r  # the receiving box's dihedral
        for j in range(n_senders):
            col = columns[j]
            start, end = line_start[j], line_end[j]
            # Gamma = U chord Delta c_p / 2 (Kutta-Joukowski on the box)
            steady = _horseshoe_3d(px, py, pz, ny_r, nz_r, start, end, inv_beta) * (0.5 * chord[j])
            for ik in range(n_k):
                out[ik, i, col] += steady
            lx, ly, lz = end[0] - start[0], end[1] - start[1], end[2] - start[2]
            e = 0.5 * math.hypot(ly, lz)  # semi-width of the doublet line
            tan_sweep = lx / (2.0 * e)
            # the sending box's dihedral: normal (0, -sin gamma, cos gamma), 1971
            cos_s, sin_s = sending_normal[j, 2], -sending_normal[j, 1]
            rx = px - 0.5 * (start[0] + end[0])
            ry = py - 0.5 * (start[1] + end[1])
            rz = pz - 0.5 * (start[2] + end[2])
            # the receiving point in the sending box's frame: along its span and its normal
            ybar = ry * cos_s + rz * sin_s
            zbar = rz * cos_s - ry * sin_s
            if abs(abs(ybar) - e) <= _SIDE_EDGE * e and abs(zbar) <= _COPLANAR_SIDE_EDGE * e:
                on_edge[i] = True
                continue
            # Rodden et al. 1971, eqs. 5, 21a: T1 = cos(gamma_r - gamma_s), T2* with sin(...)
            cos_d = cos_r * cos_s + sin_r * sin_s
            sin_d = sin_r * cos_s - cos_r * sin_s
            coplanar = _line_weights(ybar, zbar, e, quartic, fit_matrix, m, n, w1, w2)
            with_k2 = False
            for s in range(n_samples):
                eta = fractions[s] * e
                across = ybar - eta
                w1[s] *= cos_d
                w2[s] *= zbar * (zbar * cos_d - across * sin_d)  # T2*
                with_k2 = with_k2 or (w2[s] != 0.0)
                x0[s] = rx - eta * tan_sweep  # x - xi(eta)
                r1 = math.sqrt(across * across + zbar * zbar)
                r1s[s] = r1 if r1 > 0.0 else 1.0
                big_r[s] = math.sqrt(x0[s] * x0[s] + beta_sq * r1s[s] * r1s[s])  # 1971, eq. 10
                u1 = (mach * big_r[s] - x0[s]) / (beta_sq * r1s[s])  # 1971, eq. 11
                root = (big_r[s] - mach * x0[s]) / (beta_sq * r1s[s])  # sqrt(1 + u1^2)
                u_abs[s] = abs(u1)
                behind[s] = u1 < 0.0
                root_u = math.sqrt(1.0 + u_abs[s] * u_abs[s])
                q0[s] = 1.0 / (root_u * (root_u + u_abs[s]))  # 1 - u/sqrt(1 + u^2)
                cube[s] = u_abs[s] / root**3
                m_term[s] = mach * r1s[s] / (big_r[s] * root)  # M r1/(R sqrt(1+u1^2))
                k10[s] = 1.0 + x0[s] / big_r[s]  # Rodden et al. 1971, eq. 15 (1971 sign)
                ratio = beta_sq * r1s[s] * r1s[s] / (big_r[s] * big_r[s])
                # Rodden et al. 1971, eq. 8's geometric terms and eq. 16, times -1
                real_2[s] = (
                    m_term[s]
                    / root**2
                    * (ratio * root * root + 2.0 + mach * r1s[s] * u1 / big_r[s])
                )
                imag_2[s] = mach * m_term[s] * r1s[s] / big_r[s]  # times k1
                k20[s] = 2.0 + x0[s] * (2.0 + ratio) / big_r[s]
                line_phase[s] = mach * (big_r[s] - mach * x0[s]) / beta_sq
                _decay(fit_a, fit_s, u_abs[s], exponent_steps, decay, s)
                if r1 <= 0.0:
                    r1s[s] = -1.0  # on the line: the limit below
            with_k2 = with_k2 and not coplanar
            scale = chord[j] / (8.0 * math.pi)  # Rodden et al. 1971, eq. 22
            for ik in range(n_k):
                kap = kappa[ik]
                if kap == 0.0:
                    continue
                line = 0.0j
                for s in range(n_samples):
                    phase_x0 = _phase(kap * x0[s])
                    if r1s[s] < 0.0:  # the limit on the line (P2 is 0 there)
                        if x0[s] > 0.0:
                            line += w1[s] * 2.0 * (phase_x0 - 1.0)
                        continue
                    k1 = kap * r1s[s]  # Rodden et al. 1971, eq. 12
                    k1_sq = k1 * k1
                    re_u, im_u, im_0 = 0.0, 0.0, 0.0
                    ta_u, tb_u, tc_u, ta_0, tc_0 = 0.0, 0.0, 0.0, 0.0, 0.0
                    for t in range(n_terms):  # Rodden et al. 1971, eqs. A.4, A.8
                        g = 1.0 / (k1_sq + fit_s_sq[t])
                        wg = decay[t, s] * g
                        im_u += wg
                        re_u += wg * fit_s[t]
                        if with_k2:
                            wg2 = wg * g
                            tc_u += wg2
                            tb_u += wg2 * fit_s[t]
                            ta_u += wg2 * fit_s_sq[t]
                        if behind[s]:
                            im_0 += g * fit_a[t]
                            if with_k2:
                                tc_0 += g * g * fit_a[t]
                                ta_0 += g * g * fit_a[t] * fit_s_sq[t]
                    sigma = -1.0 if behind[s] else 1.0
                    phase_1 = _phase(kap * line_phase[s])  # e^{-i(k1 u1 + w x0/U)}
                    # K1: Rodden et al. 1971, eqs. 7, A.1, A.5, minus eq. 15
                    p1 = (
                        complex(sigma * (q0[s] - k1_sq * im_u) + m_term[s], -k1 * re_u) * phase_1
                        - k10[s]
                    )
                    if behind[s]:
                        p1 += 2.0 * (1.0 - k1_sq * im_0) * phase_x0
                    line += w1[s] * p1
                    if not with_k2:
                        continue
                    # K2: Rodden et al. 1971, eqs. 8, A.6-A.9 (3 I2), in the 1971 sign
                    re_2 = (
                        2.0 * q0[s]
                        - cube[s]
                        - k1_sq * im_u
                        + k1_sq * (ta_u - k1_sq * tc_u)
                        + k1_sq * u_abs[s] * re_u
                    )
                    im_2 = k1 * (
                        u_abs[s] * q0[s] - re_u - 2.0 * k1_sq * tb_u - k1_sq * u_abs[s] * im_u
                    )
                    k2 = complex(sigma * re_2 + real_2[s], im_2 + k1 * imag_2[s]) * phase_1
                    if behind[s]:
                        k2 += 2.0 * (2.0 - k1_sq * im_0 + k1_sq * (ta_0 - k1_sq * tc_0)) * phase_x0
                    line += w2[s] * (k20[s] - k2)
                out[ik, i, col] += line * scale
    return on_edge
