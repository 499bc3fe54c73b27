"""The thesis's route to mode shapes: 4th-order polynomials in y* = y/l (section 4.4).

The thesis fits ``f_w(y*)`` and ``f_theta(y*)`` of each computed mode with a polynomial
and feeds the polynomials to its strip-theory flutter equations. :func:`polynomial_modes`
rebuilds :class:`Modes` from such fits (deflection and slope from the bending fit, twist
from the torsion fit), so that route can be run beside the nodal shapes.
"""

from __future__ import annotations

import numpy as np

from aeroflutter.structure.modes import ModeFamily, Modes, shape_polynomials

__all__ = ["polynomial_modes"]


def polynomial_modes(modes: Modes, *, degree: int = 4) -> Modes:
    """``modes`` with every shape replaced by its least-squares polynomial fit.

    Bending-family modes keep only ``u_z = f_w(y*)`` and ``rot_x = f_w'(y*)/l``,
    torsion-family modes only ``rot_y = f_theta(y*)``: the thesis's uncoupled assumed
    modes. Generalized masses are set to 1 and must be recomputed from the new shapes
    (``StripOptions(structural_mass="strips")``).

    Examples
    --------
    >>> from aeroflutter.structure import WingProperties, uniform_cantilever_modes
    >>> wing = WingProperties.uniform(semi_span=3.0, chord=1.0, mass_per_length=24.3,
    ...     inertia_per_length=2.0, bending_stiffness=5.8e3, torsional_stiffness=2.3e3)
    >>> fit = polynomial_modes(uniform_cantilever_modes(wing).take([0]))
    >>> round(float(fit.deflection[0, -1]), 3)  # fitted to the shape scaled to 1 at the tip
    1.0
    """
    coeffs = shape_polynomials(modes, degree=degree)  # (n_modes, degree + 1)
    y_star = modes.y / modes.semi_span
    values = np.stack([np.polyval(c, y_star) for c in coeffs])  # a few modes
    slopes = np.stack([np.polyval(np.polyder(c), y_star) for c in coeffs]) / modes.semi_span
    shapes = np.zeros_like(modes.shapes)
    bending = modes.family_index == ModeFamily.BENDING
    shapes[bending, :, 2] = values[bending]
    shapes[bending, :, 3] = slopes[bending]
    shapes[~bending, :, 4] = values[~bending]
    return Modes(
        f"{modes.method} (polynomial fit)",
        modes.y,
        modes.frequency,
        shapes,
        np.ones(modes.frequency.size),
        modes.energy_share,
        mass_coupled=False,  # one family per fitted shape: the thesis's uncoupled modes
    )
