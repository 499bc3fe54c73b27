"""Producer: a cantilever wing by assumed modes and strip theory (thesis chapter 3).

Each spanwise strip carries Theodorsen's 2-DOF section aerodynamics about its own
elastic axis, at its own reduced frequency ``k(y) = k_ref b(y)/b_ref``. With the wing's
modes as generalized coordinates (out-of-plane deflection ``w = u_z``, up, and twist
``theta = rot_y``, nose up), the generalized aerodynamic matrix per unit dynamic
pressure is

    Q_ij(k_ref) = int_0^l 2 pi T_i(y)^T S(y) [k^2 A(k(y), a(y))] S(y) T_j(y) dy,
    T_j = [-w_j, theta_j]  (Theodorsen's plunge is positive down),  S = diag(1, b(y)),

the thesis's eqs. (3.52)-(3.56) generalized to any number of bending, torsion and
coupled modes and to spanwise-varying b, a and x_alpha. The integrals use Gauss-Legendre
strips over the span (or Gauss points inside every element), with the deflection
interpolated by cubic Hermite polynomials from the nodal deflections and slopes and the
twist linearly, as the beam elements interpolate them: no polynomial fit of the shapes
(the thesis's route, :func:`aeroflutter.structure.shape_polynomials`, stays available).

Structure: the generalized mass and stiffness are the modes' own, ``diag(M_i)`` and
``diag(M_i omega_i^2)`` (thesis eq. 3.40). Modes whose shapes leave out the bending-torsion
mass coupling (``Modes.mass_coupled`` False: the analytic ones, eq. 3.71) get it added by
strip integration, ``-int S_y (w_i theta_j + theta_i w_j) dy`` (eqs. 3.36-3.38).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from aeroflutter.aero.theodorsen import section_aero_k2, theodorsen_function
from aeroflutter.flutter.system import GeneralizedSystem
from aeroflutter.structure.beam import SpanwiseProperties, WingProperties
from aeroflutter.structure.modes import Modes
from aeroflutter.structure.quadrature import gauss_stations, unit_gauss_rule

__all__ = [
    "StripOptions",
    "StripStations",
    "interpolate_beam_shapes",
    "numbered_mode_labels",
    "strip_stations",
    "strip_system",
]

_GAUSS_POINTS = 3  # per element: exact for the cubic Hermite shapes squared up to degree 5
DEFAULT_STRIPS = 64  # Gauss-Legendre strips over the span: the integrands are smooth


@dataclass(frozen=True, slots=True)
class StripOptions:
    """Options of the strip-theory producer.

    Attributes
    ----------
    theodorsen : {"exact", "jones", "one-pole"} or callable
        C(k) variant (the thesis's chapter 3 uses its one-pole eq. 3.61).
    reference_semi_chord : float or None
        ``b_R`` of thesis eq. (3.55); None takes the semi-chord at 75 % span.
    prandtl_glauert : bool
        Scale the circulatory terms by ``1/sqrt(1 - M^2)`` (off by default).
    lift_slope_factor : float
        Multiplies the circulatory terms: ``a_0 / (2 pi)`` for a finite-span or measured
        lift-curve slope (1.0 by default, the thesis's numbers).
    strips : int or None
        Number of aerodynamic strips: Gauss-Legendre stations over the whole span (the
        shapes are interpolated there), default 64; None puts ``gauss_points`` stations in
        every element instead (element-exact, slower for fine meshes).
    gauss_points : int
        Gauss points per element when ``strips`` is None.
    structural_mass : {"modes", "strips"}
        ``"modes"``: the modes' own generalized masses, ``diag(M_i)`` and
        ``diag(M_i omega_i^2)``; ``"strips"``: the thesis's route (eqs. 3.38-3.40),
        ``M_ij = int (m w_i w_j - S_y (w_i theta_j + theta_i w_j) + I theta_i theta_j) dy``
        and ``K = diag(omega_i^2 M_ii)``, as needed for shapes that are not the model's
        (polynomial fits).
    """

    theodorsen: str | Callable[[ArrayLike], NDArray[np.complex128]] = "exact"
    reference_semi_chord: float | None = None
    prandtl_glauert: bool = False
    lift_slope_factor: float = 1.0
    strips: int | None = DEFAULT_STRIPS
    gauss_points: int = _GAUSS_POINTS
    structural_mass: Literal["modes", "strips"] = "modes"


@dataclass(frozen=True, slots=True, eq=False)
class StripStations:
    """Integration stations of the strips and the modal displacements there.

    Attributes
    ----------
    y, weight : ndarray, shape (n_g,)
        Gauss stations (length) and weights (length).
    deflection, twist : ndarray, shape (n_modes, n_g)
        ``w`` (up, length per unit modal coordinate) and ``theta`` (nose up, rad).
    properties : SpanwiseProperties
        The wing's properties at ``y``.
    """

    y: NDArray[np.float64]
    weight: NDArray[np.float64]
    deflection: NDArray[np.float64]
    twist: NDArray[np.float64]
    properties: SpanwiseProperties


def strip_stations(
    wing: WingProperties,
    modes: Modes,
    *,
    strips: int | None = DEFAULT_STRIPS,
    gauss_points: int = _GAUSS_POINTS,
) -> StripStations:
    """Integration stations of the strips and the modal shapes interpolated there.

    ``strips`` Gauss-Legendre stations over the whole span, or, with ``strips=None``,
    ``gauss_points`` Gauss stations inside every element (element-exact for the shapes).
    """
    nodes = modes.y
    if strips is None:
        y2, w2 = gauss_stations(nodes[:-1], np.diff(nodes), *unit_gauss_rule(gauss_points))
        y, weight = y2.ravel(), w2.ravel()
    else:
        xi, wi = unit_gauss_rule(strips)
        y = xi * modes.semi_span
        weight = wi * modes.semi_span
    deflection, twist = interpolate_beam_shapes(modes, y)
    return StripStations(y, weight, deflection, twist, wing.evaluate(y))


def interpolate_beam_shapes(
    modes: Modes, y: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Deflection by cubic Hermite from nodal u_z and slope rot_x, twist linearly."""
    nodes = modes.y
    e = np.clip(np.searchsorted(nodes, y, side="right") - 1, 0, nodes.size - 2)
    h = nodes[e + 1] - nodes[e]
    s = (y - nodes[e]) / h
    # cubic Hermite basis on [0, 1]: w = H1 w0 + H2 h w0' + H3 w1 + H4 h w1'
    h1 = 1 - 3 * s**2 + 2 * s**3
    h2 = (s - 2 * s**2 + s**3) * h
    h3 = 3 * s**2 - 2 * s**3
    h4 = (-(s**2) + s**3) * h
    w, slope, t = modes.deflection, modes.shapes[:, :, 3], modes.twist  # rot_x = du_z/dy
    deflection = h1 * w[:, e] + h2 * slope[:, e] + h3 * w[:, e + 1] + h4 * slope[:, e + 1]
    twist = (1 - s) * t[:, e] + s * t[:, e + 1]
    return deflection, twist


def _structural_matrices(
    modes: Modes, st: StripStations, route: str
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Generalized mass and stiffness (see ``StripOptions.structural_mass``)."""
    p, w, t = st.properties, st.deflection, st.twist
    su = p.static_unbalance * st.weight
    coupling = -np.einsum("g,ig,jg->ij", su, w, t)  # thesis eq. (3.37): -int S_y w theta
    if route == "strips":
        mass = np.einsum("g,ig,jg->ij", p.mass_per_length * st.weight, w, w)
        mass += np.einsum("g,ig,jg->ij", p.inertia_per_length * st.weight, t, t)
        mass += coupling + coupling.T
        return mass, np.diag(np.diag(mass) * modes.frequency**2)  # eq. (3.40)
    mass = np.diag(modes.generalized_mass).astype(float)
    if not modes.mass_coupled:  # e.g. eq. (3.71) modes: add S_y by strips
        mass = mass + coupling + coupling.T
    return mass, np.diag(modes.generalized_mass * modes.frequency**2)


def numbered_mode_labels(types: tuple[str, ...]) -> tuple[str, ...]:
    """``("bending 1", "torsion 1", "bending 2", ...)``: numbered within each type."""
    seen: dict[str, int] = {}
    labels = []
    for t in types:
        seen[t] = seen.get(t, 0) + 1
        labels.append(f"{t} {seen[t]}")
    return tuple(labels)


def _reference_semi_chord(wing: WingProperties, options: StripOptions) -> float:
    if options.reference_semi_chord is not None:
        return float(options.reference_semi_chord)
    return wing.reference_semi_chord()


def strip_system(
    wing: WingProperties,
    modes: Modes,
    *,
    density: float,
    mach: float = 0.0,
    structural_damping: float = 0.0,
    options: StripOptions = StripOptions(),
) -> GeneralizedSystem:
    """The generalized system of a strip-theory wing on ``modes``.

    Parameters
    ----------
    wing : WingProperties
        Chord, elastic axis, CG offset and mass properties along the span.
    modes : Modes
        The modes kept as generalized coordinates (e.g. from ``select_modes``).
    density : float
        Air density (case mass / length^3).
    mach : float, optional
        Used by the Prandtl-Glauert option only.
    structural_damping : float, optional
        ``g`` of ``(1 + i g) K``.
    options : StripOptions, optional

    Returns
    -------
    GeneralizedSystem
        Coordinates: the modal amplitudes; ``dof_labels`` are the mode types.
    """
    st = strip_stations(wing, modes, strips=options.strips, gauss_points=options.gauss_points)
    props = st.properties
    b_ref = _reference_semi_chord(wing, options)
    b, a = props.semi_chord, props.elastic_axis
    c_of_k = theodorsen_function(options.theodorsen)
    # T(y): (n_g, 2, n_modes), rows [h (down) = -w, alpha = theta]
    T = np.stack([-st.deflection.T, st.twist.T], axis=1)
    scale = np.stack([np.ones_like(b), b], axis=1)  # S = diag(1, b)
    ST = scale[:, :, None] * T
    n_modes = modes.frequency.size
    # projection of every strip's 2 x 2 matrix on the modes, (n_g * 4, n_modes^2):
    # Q_ij = sum_g,p,q A_gpq [2 pi w_g (S T)_gpi (S T)_gqj]
    projection = 2.0 * np.pi * np.einsum("g,gpi,gqj->gpqij", st.weight, ST, ST)
    projection = projection.reshape(-1, n_modes * n_modes)

    def aero(k: NDArray[np.float64], mach: float) -> NDArray[np.complex128]:
        k = np.asarray(k, dtype=float)
        k_local = (k[:, None] * (b / b_ref)[None, :]).ravel()  # k(y) = k_ref b(y)/b_ref
        a_local = np.broadcast_to(a, (k.size, a.size)).ravel()
        # every circulatory term is proportional to C(k): scaling C scales them alone;
        # C is evaluated once per distinct local k (one per k for a constant chord)
        factor = options.lift_slope_factor
        if options.prandtl_glauert:
            factor /= np.sqrt(1.0 - mach**2)  # Prandtl-Glauert on the circulatory lift
        unique_k, inverse = np.unique(k_local, return_inverse=True)
        c_local = c_of_k(unique_k)[inverse]
        A = section_aero_k2(k_local, a_local, factor * c_local)
        Q = A.reshape(k.size, -1) @ projection  # one matrix product for all k
        return Q.reshape(k.size, n_modes, n_modes)

    mass, stiffness = _structural_matrices(modes, st, options.structural_mass)
    return GeneralizedSystem(
        mass=mass,
        damping=np.zeros_like(mass),
        stiffness=stiffness,
        aero=aero,
        reference_semi_chord=b_ref,
        density=density,
        mach=mach,
        structural_damping=structural_damping,
        dof_labels=numbered_mode_labels(modes.mode_type),
        dof_types=modes.mode_type,
    )
