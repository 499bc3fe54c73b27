"""Checks that flag a suspicious solution: aerodynamics too weak to matter.

A system whose aerodynamic forces are negligible against its structural ones has
damping at round-off level on every branch; any zero crossing found there is noise.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from aeroflutter.flutter.system import GeneralizedSystem

__all__ = ["NEGLIGIBLE_AERO", "aero_to_structure_ratio", "negligible_aero_note"]

NEGLIGIBLE_AERO = 1e-6
"""Ratio of aerodynamic to structural matrix norms below which the air is negligible."""


def aero_to_structure_ratio(
    system: GeneralizedSystem,
    *,
    reduced_frequency: NDArray[np.float64] | None = None,
    speed: NDArray[np.float64] | None = None,
) -> float:
    """The largest ratio of the aerodynamic to the structural terms over a sweep.

    k sweep: ``|rho b^2 Q(k) / (2 k^2)| / |M|`` at its ends and middle (the k-method's
    aerodynamic mass against the structural mass); speed sweep: ``|q_inf Q(k)| / |K|``
    at the highest speed, at the k of every natural frequency (Frobenius norms).
    """
    b, rho = system.reference_semi_chord, system.density
    if reduced_frequency is not None:
        k = np.asarray(reduced_frequency, dtype=float)
        k = np.unique(k[[0, k.size // 2, -1]])
        aero = rho * b * b / (2.0 * k[:, None, None] ** 2) * system.aero_matrices(k)
        structure = float(np.linalg.norm(system.mass))
    else:
        u_max = float(np.max(np.asarray(speed, dtype=float)))
        k = system.natural_frequencies * b / u_max
        aero = system.dynamic_pressure(u_max) * system.aero_matrices(k)
        structure = float(np.linalg.norm(system.stiffness))
    ratio = float(np.max(np.linalg.norm(aero, axis=(1, 2)))) / max(structure, 1e-300)
    return ratio if np.isfinite(ratio) else np.inf


def negligible_aero_note(ratio: float) -> list[str]:
    """A warning when the aerodynamic forces are negligible (ratio < NEGLIGIBLE_AERO)."""
    if ratio >= NEGLIGIBLE_AERO:
        return []
    return [
        f"the aerodynamic forces are negligible, {ratio:.2g} of the structural ones over the "
        "sweep (check the air density and the speed range): no crossing found here is "
        "physical"
    ]
