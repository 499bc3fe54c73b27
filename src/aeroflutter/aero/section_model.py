"""Producer: a typical section with Theodorsen aerodynamics as a generalized system."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from aeroflutter.aero.theodorsen import flap_functions, section_aero_k2, theodorsen_function
from aeroflutter.flutter.system import GeneralizedSystem
from aeroflutter.structure.section import (
    TypicalSection,
    section_mass_matrix,
    section_stiffness_matrix,
)

__all__ = ["typical_section_system"]


def typical_section_system(
    section: TypicalSection,
    *,
    density: float = 1.0,
    mach: float = 0.0,
    theodorsen: str | Callable[[ArrayLike], NDArray[np.complex128]] = "exact",
) -> GeneralizedSystem:
    """The generalized system of a 2-DOF or 3-DOF typical section (thesis chapter 2).

    Parameters
    ----------
    section : TypicalSection
    density : float, optional
        Air density; with the section mass given through ``mu`` the flutter speed does
        not depend on it (1.0 when a case gives none).
    mach : float, optional
        Kept in the system; Theodorsen's theory is incompressible.
    theodorsen : {"exact", "jones", "one-pole"} or callable, optional
        The C(k) variant.

    Returns
    -------
    GeneralizedSystem
        ``q = [h, alpha(, beta)]`` with ``Q(k) = 2 pi S (k^2 A(k)) S``, ``S = diag(1, b, b)``,
        from ``F = pi rho b^2 omega^2 S A S q`` and ``q_inf = rho U^2/2`` (thesis
        eqs. 2.16, 2.52-2.54).

    Examples
    --------
    >>> from aeroflutter.structure.section import TypicalSection
    >>> s = TypicalSection(30.0, 0.0, 0.0, 0.6222, 40.0, 0.88034, 1.55242)
    >>> typical_section_system(s).natural_frequencies.round(4).tolist()
    [0.8803, 1.5524]
    """
    c_of_k = theodorsen_function(theodorsen)
    a = section.elastic_axis
    flap = None if section.flap is None else flap_functions(section.flap.hinge, a)
    b = section.semi_chord
    scale = np.array([1.0, b, b][: 2 if flap is None else 3])
    outer = np.outer(scale, scale)

    def aero(k: NDArray[np.float64], mach: float) -> NDArray[np.complex128]:
        k = np.asarray(k, dtype=float)
        return 2.0 * np.pi * section_aero_k2(k, a, c_of_k(k), flap) * outer

    mass = section_mass_matrix(section, density)
    return GeneralizedSystem(
        mass=mass,
        damping=np.zeros_like(mass),
        stiffness=section_stiffness_matrix(section, density),
        aero=aero,
        reference_semi_chord=b,
        density=density,
        mach=mach,
        structural_damping=section.structural_damping,
        dof_labels=section.dof_labels,
        dof_types=("bending", "torsion", "flap")[: 2 if flap is None else 3],
    )
