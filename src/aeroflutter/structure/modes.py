"""Natural modes of a cantilever wing: the one result every modal producer returns.

:class:`Modes` holds frequencies, nodal shapes of all six DOFs at the nodes, generalized
masses and the strain-energy share of each DOF family, from which each mode is classified
as out-of-plane ``"bending"``, ``"torsion"``, ``"inplane"`` bending, ``"axial"`` or
``"coupled"``. :func:`select_modes` picks the first n bending and m torsion modes (the
thesis's omega_w, omega_theta, f_w, f_theta; bending first, then torsion), and
:func:`shape_polynomials` reproduces the thesis's 4th-order polynomial fits in y* = y/l
(chapter 4, sec. 4.4). The nodal shapes stay the primary representation.

DOF order per node (axes in docs/thesis-inputs.md): (u_x, u_y, u_z, rot_x, rot_y, rot_z).
Out-of-plane bending is u_z with rot_x = du_z/dy, twist is rot_y (nose-up positive, x aft), in-plane
bending u_x with rot_z = -du_x/dy, axial u_y.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import IntEnum

import numpy as np
from numpy.typing import ArrayLike, NDArray

from aeroflutter.errors import NumericalRangeError
from aeroflutter.flutter.arrays import readonly_array

__all__ = [
    "DOF_LABELS",
    "MODE_FAMILIES",
    "PURE_SHARE",
    "ModeFamily",
    "Modes",
    "make_modes",
    "select_modes",
    "shape_polynomials",
]

FloatArray = NDArray[np.float64]

DOF_LABELS = ("u_x", "u_y", "u_z", "rot_x", "rot_y", "rot_z")


class ModeFamily(IntEnum):
    """DOF family of a mode: the column of :attr:`Modes.energy_share` it owns."""

    BENDING = 0  # out-of-plane: u_z, rot_x
    TORSION = 1  # rot_y
    INPLANE = 2  # u_x, rot_z
    AXIAL = 3  # u_y


MODE_FAMILIES = tuple(f.name.lower() for f in ModeFamily)  # bending, torsion, inplane, axial
# Family of each node DOF, in DOF_LABELS order.
_F = ModeFamily
DOF_FAMILY = np.array([_F.INPLANE, _F.AXIAL, _F.BENDING, _F.BENDING, _F.TORSION, _F.INPLANE], int)
# The displacement that represents each family's shape (u_z, rot_y, u_x, u_y).
_FAMILY_COMPONENT = np.array([2, 4, 0, 1])
# A mode is named after a family holding at least this share of its strain energy, else it
# is "coupled" (x_alpha = 0 beams give shares of 1 to round-off).
PURE_SHARE = 0.9


def _dominant_displacement(shapes: FloatArray, energy_share: FloatArray) -> FloatArray:
    """Each mode's dominant displacement (its family's :data:`_FAMILY_COMPONENT`), (k, nodes)."""
    family = np.argmax(energy_share, axis=1)
    return shapes[np.arange(shapes.shape[0]), :, _FAMILY_COMPONENT[family]]


@dataclass(frozen=True, slots=True, eq=False)
class Modes:
    """Natural modes of a clamped beam wing.

    Attributes
    ----------
    method : str
        Producer: "euler-bernoulli", "timoshenko", "lumped-mass" or "analytic".
    y : ndarray, shape (n_nodes,)
        Node stations (length unit), root (y = 0) first, tip last.
    frequency : ndarray, shape (n_modes,)
        Natural frequencies omega (rad/s).
    shapes : ndarray, shape (n_modes, n_nodes, 6)
        Nodal shapes, DOFs in :data:`DOF_LABELS` order (rotations in rad per unit).
        Each is scaled so that its dominant displacement (u_z for bending, rot_y for
        torsion, u_x in-plane, u_y axial) peaks at 1 in magnitude, positive at the tip.
    generalized_mass : ndarray, shape (n_modes,)
        phi^T M phi of the scaled shapes (mass, or mass length^2 for torsion).
    energy_share : ndarray, shape (n_modes, 4)
        Strain-energy share of each of :data:`MODE_FAMILIES`; rows sum to 1.
    mass_coupled : bool
        True when the shapes are modes of the full mass, the bending-torsion coupling of
        the static unbalance S_y included (the FE and lumped-mass producers):
        ``diag(generalized_mass)`` is then the whole modal mass matrix. False when they
        ignore it (the uncoupled analytic modes of thesis eq. (3.71), their polynomial
        fits): a consumer adds ``-int S_y (w_i theta_j + theta_i w_j) dy`` itself (thesis
        eqs. (3.36)-(3.38)), as the strip wing does.
    """

    method: str
    y: FloatArray
    frequency: FloatArray
    shapes: FloatArray
    generalized_mass: FloatArray
    energy_share: FloatArray
    mass_coupled: bool = field(default=True, kw_only=True)

    def __post_init__(self) -> None:
        for name in ("y", "frequency", "shapes", "generalized_mass", "energy_share"):
            object.__setattr__(self, name, readonly_array(getattr(self, name)))
        n, nodes = self.frequency.size, self.y.size
        if (
            self.shapes.shape != (n, nodes, 6)
            or self.generalized_mass.shape != (n,)
            or self.energy_share.shape != (n, 4)
        ):
            raise ValueError(
                "Modes: inconsistent shapes of frequency, shapes, generalized_mass and energy_share"
            )
        if not (np.all(np.isfinite(self.frequency)) and np.all(self.frequency > 0)):
            raise NumericalRangeError("Modes: frequencies must be finite and positive")

    @property
    def frequency_hz(self) -> FloatArray:
        """Natural frequencies f = omega / (2 pi) (Hz), shape (n_modes,)."""
        return self.frequency / (2.0 * np.pi)

    @property
    def semi_span(self) -> float:
        """Length of the beam (length unit)."""
        return float(self.y[-1])

    @property
    def family_index(self) -> NDArray[np.intp]:
        """Dominant :class:`ModeFamily` of each mode (largest strain-energy share), (n_modes,)."""
        return np.argmax(self.energy_share, axis=1)

    @property
    def family(self) -> tuple[str, ...]:
        """Name of the dominant DOF family of each mode (:data:`MODE_FAMILIES`)."""
        return tuple(MODE_FAMILIES[i] for i in self.family_index)

    @property
    def mode_type(self) -> tuple[str, ...]:
        """The family when it holds >= :data:`PURE_SHARE` of the strain energy, else "coupled"."""
        pure = np.max(self.energy_share, axis=1) >= PURE_SHARE
        return tuple(f if p else "coupled" for f, p in zip(self.family, pure, strict=True))

    @property
    def deflection(self) -> FloatArray:
        """Out-of-plane deflection u_z of each mode, shape (n_modes, n_nodes)."""
        return self.shapes[:, :, 2]

    @property
    def twist(self) -> FloatArray:
        """Twist rot_y (nose-up) of each mode, shape (n_modes, n_nodes)."""
        return self.shapes[:, :, 4]

    def take(self, indices: ArrayLike) -> Modes:
        """The modes at ``indices`` (in that order)."""
        i = np.asarray(indices, dtype=int)
        return Modes(
            self.method,
            self.y,
            self.frequency[i],
            self.shapes[i],
            self.generalized_mass[i],
            self.energy_share[i],
            mass_coupled=self.mass_coupled,
        )


def make_modes(
    method: str,
    y: FloatArray,
    omega_sq: FloatArray,
    shapes: FloatArray,
    mass_normalised_scale: FloatArray | None,
    energy_share: FloatArray,
    *,
    mass_coupled: bool = True,
) -> Modes:
    """Scale raw shapes (dominant displacement peak 1, positive at the tip) into :class:`Modes`.

    Parameters
    ----------
    shapes : ndarray, shape (n_modes, n_nodes, 6)
        Raw shapes; when ``mass_normalised_scale`` is None they must be mass-normalised
        (phi^T M phi = 1); otherwise that array (n_modes,) holds phi^T M phi of the raw shapes.
    mass_coupled : bool
        :attr:`Modes.mass_coupled`: False for shapes that leave out the static unbalance.
    """
    comp = _dominant_displacement(shapes, energy_share)  # (k, nodes)
    peak = comp[np.arange(comp.shape[0]), np.argmax(np.abs(comp), axis=1)]
    tip = comp[:, -1]
    sign = np.where(np.abs(tip) > 1e-3 * np.abs(peak), np.sign(tip), np.sign(peak))
    scale = sign / np.abs(peak)
    gm = np.ones(shapes.shape[0]) if mass_normalised_scale is None else mass_normalised_scale
    return Modes(
        method,
        y,
        np.sqrt(omega_sq),
        shapes * scale[:, None, None],
        gm * scale**2,
        energy_share,
        mass_coupled=mass_coupled,
    )


def select_modes(modes: Modes, bending_modes: int, torsion_modes: int) -> Modes:
    """The first ``bending_modes`` bending and ``torsion_modes`` torsion modes.

    Modes are picked by their dominant family (so a coupled mode that is mostly bending
    counts as bending), each family in ascending frequency; the result lists the bending
    modes first, then the torsion modes (the thesis's q = (w, theta) order).

    Raises
    ------
    ValueError
        When ``modes`` holds fewer modes of a family than asked.
    """
    fam = modes.family_index
    order = np.argsort(modes.frequency, kind="stable")
    bend = [i for i in order if fam[i] == ModeFamily.BENDING][:bending_modes]
    tors = [i for i in order if fam[i] == ModeFamily.TORSION][:torsion_modes]
    if len(bend) < bending_modes or len(tors) < torsion_modes:
        raise ValueError(
            f"found {len(bend)} bending and {len(tors)} torsion modes, "
            f"asked for {bending_modes} and {torsion_modes}"
        )
    return modes.take(bend + tors)


def shape_polynomials(modes: Modes, degree: int = 4) -> FloatArray:
    """Least-squares polynomial fits of the shapes in y* = y / l, as in the thesis sec. 4.4.

    Each mode's dominant displacement (u_z for bending, rot_y for torsion) is normalised
    to 1 at the tip and fitted with a full polynomial (constant term included, as the
    thesis's f_w, f_theta are).

    Returns
    -------
    ndarray, shape (n_modes, degree + 1)
        Coefficients, highest power first (``numpy.polyval`` order and the thesis's).
    """
    y_star = modes.y / modes.semi_span
    comp = _dominant_displacement(modes.shapes, modes.energy_share)
    comp = comp / comp[:, -1:]
    return np.polyfit(y_star, comp.T, degree).T
