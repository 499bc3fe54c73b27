"""The AIC matrix assembly: doublet-lattice influence coefficients of lifting surfaces.

This module holds :func:`dlm_aic` (oscillatory), :func:`vlm_aic` (its steady part, the
vortex lattice), their :class:`AICOptions`, and :func:`steady_lift_slope`.

:func:`dlm_aic` returns Nastran's ``D_jj`` convention: the normalwash at the receiving
points per unit pressure-coefficient jump on the boxes,

    w_i / U = sum_j D_ij(k, M) Delta c_p,j ,

- ``w`` positive along the receiving box's normal (+z, up, for a box in z = 0); for a
  surface moving as ``h(x, y) e^{i w t}`` along its normal the boundary condition is
  ``w/U = dh/dx + i (omega/U) h`` (a plate at angle of attack alpha, nose up, has
  ``w/U = -alpha n_z``);
- ``Delta c_p = (p_lower - p_upper)/q``, lower and upper with respect to the box normal:
  positive lifts (box force ``q A_j Delta c_p,j`` along the normal, at the load point);
- ``k = omega b_ref / U`` with the given reference semi-chord ``b_ref``; the
  kernel uses ``omega/U = k / b_ref`` per unit length (PanelAero's "k" is this omega/U;
  Nastran's KFREQ is our k with its REFC/2 as b_ref).

``D = D_VLM + D_increment``: the steady part is the vortex lattice (horseshoes on the
quarter-chord lines, Prandtl-Glauert compressible, :func:`vlm_aic`), the oscillatory
increment is Albano & Rodden's doublet lattice with the incremental kernel integrated
along each doublet line by Rodden, Taylor & McIntosh's quartic fit (or the 1971 parabolic
one) and the kernel integrals from Desmarais' (or Laschka's) fit. The pressure is then
``Delta c_p = D^{-1} (w/U)``, Nastran's ``Q_jj = D^{-1}``.

Two paths, chosen per grid: a :attr:`~aeroflutter.aero.dlm.PanelGrid.planar` grid (all
boxes in one plane z = const, normals +z, images included) takes the planar kernel (K1
alone, in the plane, integrated by
:func:`~aeroflutter.aero.dlm._kernel.doublet_line_integral`); any other grid takes the
nonplanar one of Rodden, Giesing & Kalman (1971): K1 times ``cos(gamma_r - gamma_s)``
and K2 times ``T2*``, integrated in each sending box's frame with the weights of
:func:`~aeroflutter.aero.dlm._nonplanar.doublet_line_weights`, and 3-D horseshoes for the
steady part. The two agree on planar grids to round-off (``tests/test_dlm_nonplanar.py``);
the planar path is kept for its speed and its bit-for-bit history.

Two backends (:attr:`AICOptions.backend`): with ``"numba"``, the default, the whole ``D``
(steady and oscillatory, every k of the call) comes from the compiled kernels of
:mod:`~aeroflutter.aero.dlm._compiled`, planar or nonplanar as the grid is; ``"numpy"``
keeps the vectorised, chunked reference below for every grid.

References
----------
.. [1] Albano, E., Rodden, W. P., AIAA J. 7(2), 1969, pp. 279-285, doi:10.2514/3.5086.
.. [2] Rodden, W. P., Giesing, J. P., Kalman, T. P., AGARD-CP-80-71, 1971.
.. [3] Rodden, W. P., Taylor, P. F., McIntosh, S. C., J. Aircraft 35(5), 1998,
   pp. 720-727, doi:10.2514/2.2382.
.. [4] Katz, J., Plotkin, A., Low-Speed Aerodynamics, 2nd ed., 2001, sec. 10.4.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from aeroflutter.aero.dlm._errors import DLMInputError
from aeroflutter.aero.dlm._grid import PanelGrid, join_grids
from aeroflutter.aero.dlm._kernel import (
    _fit,
    doublet_line_integral,
    horseshoe_normalwash,
    incremental_kernel,
    sample_fractions,
)
from aeroflutter.aero.dlm._nonplanar import (
    _FIT,
    doublet_line_weights,
    horseshoe_normalwash_3d,
    nonplanar_incremental_kernels,
)

try:  # the compiled kernels; without numba, the NumPy path serves every grid
    from aeroflutter.aero.dlm import _compiled
except ImportError:  # pragma: no cover - numba is a dependency
    _compiled = None  # type: ignore[assignment]

__all__ = ["DEFAULT_BACKEND", "AICOptions", "dlm_aic", "steady_lift_slope", "vlm_aic"]

Backend = Literal["numba", "numpy"]
ImageZ = Literal[-1, 0, 1]
"""The image about z = 0, Nastran's SYMXY: -1 a ground image (the flow mirrored about
z = 0, no normalwash through it), +1 the image's pressures opposite, 0 none."""
DEFAULT_BACKEND: Backend = "numpy" if _compiled is None else "numba"
"""``"numba"`` where numba imports (the compiled kernels), else ``"numpy"``."""

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]

# A receiving point within this fraction of e of a sending box's plane, on the extension of
# its side edge, lies on a trailing line (the kernel's coplanar threshold, Nastran's).
_COPLANAR_SIDE_EDGE = 1e-3

# Peak bytes per (k, receiving box, sending box, doublet-line sample) element of a chunk:
# about a dozen float64/complex128 temporaries of the kernel (benchmarks/bench_dlm.py).
_BYTES_PER_SAMPLE = 160
# The same for the nonplanar kernels, K1 and K2 with eight series sums (tracemalloc: a
# 100 MB chunk peaks 96 MB above the result, 400-box dihedral wing, 10 k).
_BYTES_PER_SAMPLE_NONPLANAR = 240


@dataclass(frozen=True, slots=True)
class AICOptions:
    """Numerical options of :func:`dlm_aic`.

    Attributes
    ----------
    spanwise_fit : {"quartic", "parabolic"}
        Fit of the incremental kernel along the doublet line: 5 points (Rodden et al.
        1998) or 3 points (Rodden et al. 1971).
    kernel_integrals : {"desmarais", "laschka"}
        Exponential fit behind the kernel integral I1
        (:mod:`~aeroflutter.aero.dlm._coefficients`).
    max_chunk_bytes : int
        Bound on the kernel's temporaries: rows of receiving boxes (and blocks of k) are
        processed in chunks of about this size (bytes). The default, 16 MB, keeps them in
        cache (3.5x faster than 500 MB chunks, benchmarks/bench_dlm.py); the result itself,
        ``16 n_k n_boxes^2`` bytes, comes on top. The compiled path holds no
        temporaries and ignores it.
    backend : {"numba", "numpy"}
        ``"numba"`` (the default where numba imports): the compiled kernels of
        :mod:`~aeroflutter.aero.dlm._compiled` (planar grids the planar one, any other
        grid the nonplanar one), each (k, box pair) in one pass, the k-independent
        geometry once for all k.
        ``"numpy"``: the vectorised NumPy reference for every grid. The two agree to
        round-off (``tests/test_dlm_compiled.py``).
    """

    spanwise_fit: Literal["quartic", "parabolic"] = "quartic"
    kernel_integrals: Literal["desmarais", "laschka"] = "desmarais"
    max_chunk_bytes: int = 16_000_000
    backend: Backend = DEFAULT_BACKEND

    def __post_init__(self) -> None:
        if self.backend not in ("numba", "numpy"):
            raise DLMInputError("backend", f"must be 'numba' or 'numpy', got {self.backend!r}")
        if self.backend == "numba" and _compiled is None:
            raise DLMInputError("backend", "'numba' needs numba installed (pip install numba)")


def _check_mach(mach: float) -> float:
    if not (np.isfinite(mach) and 0.0 <= mach < 1.0):
        raise DLMInputError("mach", f"must be in [0, 1) (subsonic), got {mach!r}")
    return float(mach)


def _check_image_z(image_z: int) -> int:
    if isinstance(image_z, bool) or image_z not in (-1, 0, 1):
        raise DLMInputError("image_z", f"must be -1 (ground), 0 or +1, got {image_z!r}")
    return int(image_z)


def _senders(grid: PanelGrid, symmetric: bool, image_z: int = 0) -> PanelGrid:
    """The grid and its images: about y = 0 when ``symmetric``, then about z = 0 (of the
    grid and of its y image, in that order) when ``image_z``."""
    copies = [grid]
    scale = float(np.max(np.abs(grid.corners)))
    if symmetric:
        # a box in the plane of symmetry (a centre-line fin) coincides with its image, whose
        # normal is reversed: their columns cancel and D is singular
        if np.any(
            (np.abs(grid.normal[:, 1]) > 1.0 - 1e-9)
            & (np.max(np.abs(grid.corners[..., 1]), axis=1) <= 1e-9 * scale)
        ):
            raise ValueError(
                "dlm_aic: a box lies in the plane of symmetry y = 0 (a centre-line fin); its "
                "symmetric image cancels it: model the full span with symmetric=False"
            )
        copies.append(grid.mirrored())
    if image_z:
        # a box in z = 0 (or across it) coincides with (or cuts) its image about z = 0
        z = grid.corners[..., 2]
        if np.any(
            (np.max(z, axis=1) > 1e-9 * scale) & (np.min(z, axis=1) < -1e-9 * scale)
        ) or np.any(
            (np.abs(grid.normal[:, 2]) > 1.0 - 1e-9) & (np.max(np.abs(z), axis=1) <= 1e-9 * scale)
        ):
            raise ValueError(
                "dlm_aic: a box lies in (or crosses) the plane z = 0 of the image_z image; "
                "the surfaces must lie off z = 0 (above the ground)"
            )
        copies += [c.mirrored_z() for c in copies]
    return copies[0] if len(copies) == 1 else join_grids(*copies)


def _copy_signs(symmetric: bool, antisymmetric: bool, image_z: int = 0) -> list[float]:
    """The factor of each copy's Delta c_p in the order of :func:`_senders`: +1 for the
    grid, -1 for its y image when it moves antisymmetrically; the z images take their
    copy's sign, times -1 for ``image_z = +1`` (the ground image, -1, equal pressures
    on the reflected box: the flow mirrored about z = 0)."""
    signs = [1.0]
    if symmetric:
        signs.append(-1.0 if antisymmetric else 1.0)
    if image_z:
        signs += [s if image_z < 0 else -s for s in signs]
    return signs


def _fold(d: NDArray[Any], n: int, signs: list[float]) -> NDArray[Any]:
    """Add each image box's column to its box's, times its copy's sign (equal Delta c_p,
    or opposite for the antisymmetric images)."""
    out = d[..., :n]
    for c, sign in enumerate(signs[1:], start=1):
        block = d[..., c * n : (c + 1) * n]
        out = out + block if sign > 0 else out - block
    return out


def _image_signs(n: int, senders: PanelGrid, signs: list[float]) -> FloatArray:
    """The copy's sign of each sending box (the factor of its chord in the kernels)."""
    return np.repeat(np.asarray(signs, dtype=float), n)[: senders.n_boxes]


def _steady_rows(
    grid: PanelGrid, senders: PanelGrid, rows: slice, beta: float, planar: bool
) -> FloatArray:
    if planar:
        w = horseshoe_normalwash(
            grid.receiving_points[rows, None, :],
            senders.doublet_line[None, :, 0, :],
            senders.doublet_line[None, :, 1, :],
            beta,
        )
    else:
        w = horseshoe_normalwash_3d(
            grid.receiving_points[rows, None, :],
            grid.normal[rows, None, :],
            senders.doublet_line[None, :, 0, :],
            senders.doublet_line[None, :, 1, :],
            beta,
        )
    # Gamma = U chord Delta c_p / 2 (Kutta-Joukowski on the box: rho U Gamma = Delta p chord)
    return w * (0.5 * senders.chord)[None, :]


def vlm_aic(
    grid: PanelGrid,
    mach: float,
    *,
    symmetric: bool = True,
    antisymmetric: bool = False,
    image_z: ImageZ = 0,
    backend: Backend = DEFAULT_BACKEND,
) -> FloatArray:
    """Steady vortex-lattice ``D_jj``: w/U at the receiving points per unit Delta c_p.

    Parameters
    ----------
    grid : PanelGrid
        The boxes (a right half wing when ``symmetric``).
    mach : float
        0 <= M < 1; x is scaled by ``1/sqrt(1 - M^2)`` (Prandtl-Glauert).
    symmetric : bool
        Add the mirror image about y = 0 with equal pressures (symmetric motion).
    antisymmetric : bool
        With ``symmetric``: the image's pressures are opposite (antisymmetric motion,
        Nastran's SYMXZ = -1).
    image_z : {0, -1, 1}
        Add the mirror image about z = 0 (of the grid and of its y image), Nastran's
        SYMXY: -1 a ground image (the flow mirrored about z = 0: no normalwash through
        it, ground effect), +1 with opposite pressures. The boxes must lie off z = 0.
    backend : {"numba", "numpy"}
        As :attr:`AICOptions.backend` (the compiled kernels).

    Returns
    -------
    ndarray, shape (n_boxes, n_boxes), 1/(unit Delta c_p)
        The k = 0 limit of :func:`dlm_aic` (with the same backend, equal to it exactly).

    Examples
    --------
    >>> from aeroflutter.aero.dlm import trapezoidal_grid
    >>> g = trapezoidal_grid(root_chord=1.0, tip_chord=1.0, semi_span=1.0,
    ...                      chordwise_boxes=1, spanwise_boxes=1)
    >>> bool(vlm_aic(g, 0.0)[0, 0] < 0)  # lift induces downwash on its own box
    True
    """
    mach = _check_mach(mach)
    AICOptions(backend=backend)  # checks the backend
    beta = np.sqrt(1.0 - mach**2)
    _check_image_z(image_z)
    senders = _senders(grid, symmetric, image_z)
    signs = _copy_signs(symmetric, bool(symmetric and antisymmetric), image_z)
    if backend == "numba":
        d0 = _compiled_aic(grid, senders, np.zeros(1), mach, AICOptions(), signs)[0]
        return np.ascontiguousarray(d0.real)
    d = _steady_rows(grid, senders, slice(None), beta, senders.planar)
    return np.asarray(_fold(d, grid.n_boxes, signs), dtype=float)


def _check_frequencies(reduced_frequency: ArrayLike, reference_semi_chord: float) -> FloatArray:
    k = np.atleast_1d(np.asarray(reduced_frequency, dtype=float))
    if k.ndim != 1 or k.size == 0 or not np.all(np.isfinite(k)) or np.any(k < 0):
        raise DLMInputError("reduced_frequency", "must be finite numbers >= 0 (a 1-D array)")
    if not (np.isfinite(reference_semi_chord) and reference_semi_chord > 0):
        raise DLMInputError("reference_semi_chord", f"must be > 0, got {reference_semi_chord!r}")
    return k


def _chunks(n_items: int, per_chunk: int) -> list[slice]:
    per_chunk = max(1, min(n_items, per_chunk))
    return [slice(i, min(i + per_chunk, n_items)) for i in range(0, n_items, per_chunk)]


def _increment_rows(
    grid: PanelGrid,
    senders: PanelGrid,
    rows: slice,
    kappa: FloatArray,
    mach: float,
    options: AICOptions,
) -> ComplexArray:
    """Oscillatory increment for receiving ``rows``, shape (n_k, n_rows, n_senders), planar."""
    start, end = senders.doublet_line[:, 0, :], senders.doublet_line[:, 1, :]
    mid = 0.5 * (start + end)
    e = 0.5 * (end[:, 1] - start[:, 1])  # semi-width of the doublet line
    tan_sweep = (end[:, 0] - start[:, 0]) / (end[:, 1] - start[:, 1])
    eta = sample_fractions(options.spanwise_fit)[None, :] * e[:, None]  # (ns, n_samples)
    recv = grid.receiving_points[rows]
    ybar = recv[:, None, 1] - mid[None, :, 1]  # (rows, ns)
    xbar = recv[:, None, 0] - mid[None, :, 0]
    if np.any(np.isclose(np.abs(ybar), e[None, :], rtol=1e-9, atol=0.0)):
        raise ValueError("dlm_aic: a receiving point lies on a box's side edge (trailing line)")
    x0 = xbar[:, :, None] - eta[None, :, :] * tan_sweep[None, :, None]  # x - xi(eta)
    r1 = np.abs(ybar[:, :, None] - eta[None, :, :])  # planar: r1 = |y - eta|
    samples = incremental_kernel(x0, r1, kappa, mach, approximation=options.kernel_integrals)
    line = doublet_line_integral(samples, ybar[None], e[None, None, :], options.spanwise_fit)
    # Albano & Rodden 1969 / Rodden et al. 1971, eq. 34: D = chord/(8 pi) * integral
    return line * (senders.chord / (8.0 * np.pi))[None, None, :]


@dataclass(frozen=True, slots=True)
class _LineGeometry:
    """What the nonplanar increment needs of receiving rows and sending boxes, k aside.

    ``x0``, ``r1``: shape (n_rows, n_senders, n_samples), the kernel's distances from the
    sample points of the doublet lines; ``w1``, ``w2``: the samples' weights in the
    integrals of P1 T1 / r1^2 and P2 T2* / r1^4, the direction factors included.
    """

    x0: FloatArray
    r1: FloatArray
    w1: FloatArray
    w2: FloatArray


def _line_geometry(
    grid: PanelGrid, senders: PanelGrid, rows: slice, options: AICOptions
) -> _LineGeometry:
    start, end = senders.doublet_line[:, 0, :], senders.doublet_line[:, 1, :]
    mid = 0.5 * (start + end)
    line = end - start
    e = 0.5 * np.hypot(line[:, 1], line[:, 2])  # semi-width of the doublet line
    tan_sweep = line[:, 0] / (2.0 * e)
    # the sending box's dihedral: normal (0, -sin gamma, cos gamma), Rodden et al. 1971
    cos_s, sin_s = senders.normal[:, 2], -senders.normal[:, 1]
    cos_r, sin_r = grid.normal[rows, 2], -grid.normal[rows, 1]
    rel = grid.receiving_points[rows, None, :] - mid[None, :, :]  # (rows, ns, 3)
    # the receiving point in the sending box's frame: along its span and its normal
    ybar = rel[..., 1] * cos_s + rel[..., 2] * sin_s
    zbar = rel[..., 2] * cos_s - rel[..., 1] * sin_s
    if np.any(
        np.isclose(np.abs(ybar), e[None, :], rtol=1e-9, atol=0.0)
        & (np.abs(zbar) <= _COPLANAR_SIDE_EDGE * e[None, :])
    ):
        raise ValueError("dlm_aic: a receiving point lies on a box's side edge (trailing line)")
    # Rodden et al. 1971, eqs. 5, 21a: T1 = cos(gamma_r - gamma_s), T2* with sin(...)
    cos_d = cos_r[:, None] * cos_s[None, :] + sin_r[:, None] * sin_s[None, :]
    sin_d = sin_r[:, None] * cos_s[None, :] - cos_r[:, None] * sin_s[None, :]
    eta = sample_fractions(options.spanwise_fit)[None, :] * e[:, None]  # (ns, n_samples)
    across = ybar[:, :, None] - eta[None, :, :]  # ybar - eta
    w1, w2 = doublet_line_weights(ybar, zbar, e[None, :], options.spanwise_fit)
    t2 = zbar[:, :, None] * (zbar[:, :, None] * cos_d[:, :, None] - across * sin_d[:, :, None])
    return _LineGeometry(
        x0=rel[..., 0, None] - eta[None, :, :] * tan_sweep[None, :, None],
        r1=np.sqrt(across * across + zbar[:, :, None] ** 2),
        w1=w1 * cos_d[:, :, None],
        w2=w2 * t2,
    )


def _nonplanar_increment(
    geometry: _LineGeometry,
    senders: PanelGrid,
    kappa: FloatArray,
    mach: float,
    options: AICOptions,
) -> ComplexArray:
    """Oscillatory increment of a row chunk, shape (n_k, n_rows, n_senders), nonplanar."""
    p1, p2 = nonplanar_incremental_kernels(
        geometry.x0, geometry.r1, kappa, mach, approximation=options.kernel_integrals
    )
    # Rodden et al. 1971, eq. 22 (1998, eqs. 20, 33, 34): D = chord/(8 pi) (D1 + D2)
    line = np.einsum("krsj,rsj->krs", p1, geometry.w1) + np.einsum("krsj,rsj->krs", p2, geometry.w2)
    return line * (senders.chord / (8.0 * np.pi))[None, None, :]


def dlm_aic(
    grid: PanelGrid,
    reduced_frequency: ArrayLike,
    mach: float,
    *,
    reference_semi_chord: float,
    symmetric: bool = True,
    antisymmetric: bool = False,
    image_z: ImageZ = 0,
    options: AICOptions | None = None,
) -> ComplexArray:
    """Doublet-lattice ``D_jj(k)``: w/U at receiving point i per unit Delta c_p on box j.

    Parameters
    ----------
    grid : PanelGrid
        The boxes, in any planes parallel to the stream (a right half configuration, its
        mirror image about y = 0 added, when ``symmetric``).
    reduced_frequency : array_like, shape (n_k,)
        ``k = omega b_ref / U`` (>= 0); k = 0 gives :func:`vlm_aic` exactly.
    mach : float
        Free-stream Mach number, 0 <= M < 1.
    reference_semi_chord : float
        ``b_ref`` of k (length, the grid's unit); the kernel's ``omega/U = k/b_ref``.
    symmetric : bool
        Add the mirror image about y = 0 moving symmetrically (a half-span model on a
        wall, or the symmetric modes of a full wing).
    antisymmetric : bool
        With ``symmetric``: the image moves antisymmetrically, its pressures opposite (the
        antisymmetric modes of a full wing; Nastran's SYMXZ = -1).
    image_z : {0, -1, 1}
        Add the mirror image about z = 0 (of the grid and of its y image, four copies
        with both), Nastran's SYMXY: -1 a ground image (the flow mirrored about z = 0, no
        normalwash through it: ground effect), +1 with opposite pressures, 0 none. The
        images make the grid nonplanar (the nonplanar kernel); the boxes must lie off
        z = 0.
    options : AICOptions, optional
        Spanwise fit, kernel-integral fit and chunk size; defaults to quartic/Desmarais.

    Returns
    -------
    ndarray, complex, shape (n_k, n_boxes, n_boxes)
        ``D``; w/U positive along the receiving normal, Delta c_p = (p_lower - p_upper)/q
        with respect to the sending normal.

    Examples
    --------
    >>> from aeroflutter.aero.dlm import trapezoidal_grid
    >>> g = trapezoidal_grid(root_chord=1.0, tip_chord=1.0, semi_span=2.0,
    ...                      chordwise_boxes=2, spanwise_boxes=4)
    >>> d = dlm_aic(g, [0.0, 0.5], 0.3, reference_semi_chord=0.5)
    >>> d.shape, bool(np.allclose(d[0], vlm_aic(g, 0.3)))
    ((2, 8, 8), True)
    """
    options = AICOptions() if options is None else options
    mach = _check_mach(mach)
    k = _check_frequencies(reduced_frequency, reference_semi_chord)
    _check_image_z(image_z)
    senders = _senders(grid, symmetric, image_z)
    planar = senders.planar
    signs = _copy_signs(symmetric, bool(symmetric and antisymmetric), image_z)
    if options.backend == "numba":
        return _compiled_aic(grid, senders, k / reference_semi_chord, mach, options, signs)
    n, ns = grid.n_boxes, senders.n_boxes
    beta = np.sqrt(1.0 - mach * mach)
    n_samples = sample_fractions(options.spanwise_fit).size
    moving = np.flatnonzero(k > 0.0)  # k = 0 exactly: no increment
    per_sample = _BYTES_PER_SAMPLE if planar else _BYTES_PER_SAMPLE_NONPLANAR
    per_row = per_sample * ns * n_samples  # bytes per (k, receiving row)
    k_block = max(1, min(moving.size, options.max_chunk_bytes // per_row))
    row_block = max(1, options.max_chunk_bytes // (per_row * k_block))
    d = np.empty((k.size, n, n), dtype=complex)
    for rows in _chunks(n, row_block):
        steady = _steady_rows(grid, senders, rows, beta, planar)
        d[:, rows, :] = _fold(steady, n, signs)[None]
        if not moving.size:
            continue
        geometry = None if planar else _line_geometry(grid, senders, rows, options)
        for kb in _chunks(moving.size, k_block):
            ik = moving[kb]
            kappa = k[ik] / reference_semi_chord
            if geometry is None:
                inc = _increment_rows(grid, senders, rows, kappa, mach, options)
            else:
                inc = _nonplanar_increment(geometry, senders, kappa, mach, options)
            d[ik, rows, :] += _fold(inc, n, signs)
    return d


def _compiled_aic(
    grid: PanelGrid,
    senders: PanelGrid,
    kappa: FloatArray,
    mach: float,
    options: AICOptions,
    signs: list[float],
) -> ComplexArray:
    """``D`` of the grid, all k at once, by the compiled kernels (steady part included):
    the planar kernel when every sender lies in z = 0, the nonplanar one otherwise.

    The image boxes of ``senders`` (beyond the grid's own) add to their boxes' columns,
    times their copy's sign in ``signs`` (:func:`_copy_signs`; -1 passed as a negative
    chord: the chord enters the kernels only as the factor of the box's pressure).
    """
    n = grid.n_boxes
    fit_a, fit_s = (np.ascontiguousarray(v, dtype=float) for v in _fit(options.kernel_integrals))
    d = np.zeros((kappa.size, n, n), dtype=complex)
    receiving = np.ascontiguousarray(grid.receiving_points)
    start = np.ascontiguousarray(senders.doublet_line[:, 0, :])
    end = np.ascontiguousarray(senders.doublet_line[:, 1, :])
    chord = np.ascontiguousarray(senders.chord * _image_signs(n, senders, signs))
    columns = np.arange(senders.n_boxes, dtype=np.int64) % n
    kappa = np.ascontiguousarray(kappa, dtype=float)
    fractions = sample_fractions(options.spanwise_fit)
    steps, quartic = _compiled.exponent_steps(fit_s), options.spanwise_fit == "quartic"
    if senders.planar:
        on_edge = _compiled.planar_aic(
            receiving, start, end, chord, columns, kappa, float(mach), fractions,
            fit_a, fit_s, steps, quartic, d,
        )  # fmt: skip
    else:
        on_edge = _compiled.nonplanar_aic(
            receiving, np.ascontiguousarray(grid.normal), start, end,
            np.ascontiguousarray(senders.normal), chord, columns, kappa, float(mach),
            fractions, np.ascontiguousarray(_FIT[options.spanwise_fit]),
            fit_a, fit_s, steps, quartic, d,
        )  # fmt: skip
    if np.any(on_edge):
        raise ValueError("dlm_aic: a receiving point lies on a box's side edge (trailing line)")
    return d


def steady_lift_slope(
    grid: PanelGrid, mach: float, *, symmetric: bool = True, image_z: ImageZ = 0
) -> float:
    """Lift-curve slope C_L_alpha (per rad) of the grid at uniform angle of attack.

    Solves ``D0 Delta c_p = -alpha n_z`` (a plate nose up by alpha has w/U = -alpha along
    +z) with :func:`vlm_aic` and returns ``sum(Delta c_p A n_z) / (alpha sum(A))``: the lift
    along the global z on the boxes' own area (the half wing's, which is the full-span
    coefficient when ``symmetric``); ``image_z = -1`` adds a ground image about z = 0
    (:func:`vlm_aic`).

    Examples
    --------
    >>> from aeroflutter.aero.dlm import trapezoidal_grid
    >>> g = trapezoidal_grid(root_chord=1.0, tip_chord=1.0, semi_span=1.0,
    ...                      chordwise_boxes=4, spanwise_boxes=8)
    >>> round(steady_lift_slope(g, 0.0), 2)  # rectangular, aspect ratio 2 (converged 2.47)
    2.6
    """
    d0 = vlm_aic(grid, mach, symmetric=symmetric, image_z=image_z)
    n_z = grid.normal[:, 2]
    dcp = np.linalg.solve(d0, -n_z)  # alpha = 1 rad
    return float(dcp @ (grid.area * n_z) / grid.area.sum())
