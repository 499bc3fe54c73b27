"""The ``[[aero.surfaces]]`` of a doublet-lattice wing case: their boxes, and the hinge
degrees of freedom of its control surfaces.

A control surface turns about its leading edge, the hinge line, by ``delta`` (trailing
edge down positive). A point at ``x`` on the surface moves along the box normal by

    z_delta = -(x - x_h) delta,        dz_delta/dx = -delta,

with ``x_h`` the hinge line's x at the point's span fraction. The hinge is one more
generalized coordinate beside the wing's modes. With the control's inertia ``I_h`` and
static moment ``S_h`` about the hinge per unit length of the hinge (``S_h > 0`` aft), and a
wing mode's motion along the normal ``z_i`` and its streamwise slope at the hinge line,
``z_i(x) ~ z_i(x_h) + (x - x_h) dz_i/dx``, the kinetic-energy coupling is

    M_i,delta = integral of -(S_h z_i(x_h) + I_h dz_i/dx(x_h)) dl,
    M_delta,delta = integral of I_h dl,       K_delta,delta = M_delta,delta (2 pi f_h)^2,

along the hinge (Bisplinghoff, Ashley & Halfman, *Aeroelasticity*, 1955, sec. 6-5, for the
typical section's aileron). The hinge spring acts between control and wing, so it does not
couple the stiffness. The wing's own masses are taken to include the control's.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from aeroflutter.aero.dlm import DLMInputError, PanelGrid, quadrilateral_grid
from aeroflutter.cases.surfaces import LiftingSurface
from aeroflutter.errors import CaseError

__all__ = [
    "HINGE_POINTS",
    "check_no_overlap",
    "hinge_box_motion",
    "hinge_line",
    "surface_grids",
]

FloatArray = NDArray[np.float64]

HINGE_POINTS = 32
"""Gauss-Legendre points of the integrals along a hinge line."""


def surface_grids(surfaces: tuple[LiftingSurface, ...]) -> list[PanelGrid]:
    """The boxes of each surface, in its own plane."""
    grids = []
    for i, s in enumerate(surfaces):
        try:
            grids.append(
                quadrilateral_grid(
                    leading_edge_1=s.root_leading_edge,
                    chord_1=s.root_chord,
                    leading_edge_4=s.tip_leading_edge,
                    chord_4=s.tip_chord,
                    span_fractions=s.span_fractions,
                    chord_fractions=s.chord_fractions,
                )
            )
        except DLMInputError as error:
            raise CaseError(f"aero.surfaces[{i}]", f"{s.name}: {error}") from None
    check_no_overlap(surfaces, grids)
    return grids


def _span_fraction(surface: LiftingSurface, points: FloatArray) -> FloatArray:
    """The span fraction (0 at the root edge, 1 at the tip edge) of points on the surface."""
    root, tip = np.asarray(surface.root_leading_edge), np.asarray(surface.tip_leading_edge)
    span = (tip - root)[1:]
    fraction: FloatArray = ((points[:, 1:] - root[1:]) @ span) / float(span @ span)
    return fraction


def _inside(surface: LiftingSurface, points: FloatArray) -> NDArray[np.bool_]:
    """Which points (lying in the surface's plane) fall strictly inside it."""
    root, tip = np.asarray(surface.root_leading_edge), np.asarray(surface.tip_leading_edge)
    eta = _span_fraction(surface, points)
    leading_x = root[0] + eta * (tip[0] - root[0])
    chord = surface.root_chord + eta * (surface.tip_chord - surface.root_chord)
    xi = (points[:, 0] - leading_x) / chord
    inside: NDArray[np.bool_] = (eta > 0.0) & (eta < 1.0) & (xi > 0.0) & (xi < 1.0)
    return inside


def check_no_overlap(surfaces: tuple[LiftingSurface, ...], grids: list[PanelGrid]) -> None:
    """Refuse two surfaces in one plane that share area: their boxes would lie on top of
    each other and the lattice would be singular or meaningless."""
    for i, grid in enumerate(grids):
        for j in range(len(grids)):
            if i == j:
                continue
            other = np.asarray(surfaces[j].root_leading_edge)
            normal = grids[j].normal[0]
            size = max(surfaces[j].root_chord, surfaces[j].tip_chord)
            in_plane = np.abs((grid.receiving_points - other) @ normal) <= 1e-9 * size
            if np.any(_inside(surfaces[j], grid.receiving_points[in_plane])):
                raise CaseError(
                    f"aero.surfaces[{i}]",
                    f"surfaces {surfaces[i].name!r} and {surfaces[j].name!r} overlap: "
                    "surfaces may touch along their edges but not share area",
                )


def hinge_box_motion(
    surface: LiftingSurface, grid: PanelGrid
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """The hinge rotation's motion along the box normal at the load points and the
    receiving points, and its streamwise slope at the receiving points (per unit delta)."""
    root, tip = np.asarray(surface.root_leading_edge), np.asarray(surface.tip_leading_edge)
    motion = []
    for points in (grid.load_points, grid.receiving_points):
        hinge_x = root[0] + _span_fraction(surface, points) * (tip[0] - root[0])
        motion.append(-(points[:, 0] - hinge_x))
    return motion[0], motion[1], -np.ones(grid.n_boxes)


def hinge_line(surface: LiftingSurface) -> tuple[FloatArray, FloatArray]:
    """Gauss points (n, 3) along the hinge line and their weights (lengths, summing to the
    hinge's length in the y-z plane)."""
    root, tip = np.asarray(surface.root_leading_edge), np.asarray(surface.tip_leading_edge)
    nodes, weights = np.polynomial.legendre.leggauss(HINGE_POINTS)
    fraction = 0.5 * (nodes + 1.0)
    length = float(np.hypot(tip[1] - root[1], tip[2] - root[2]))
    points = root[None, :] + fraction[:, None] * (tip - root)[None, :]
    return points, 0.5 * length * weights
