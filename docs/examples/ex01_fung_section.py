"""Example 1: Fung's 2-DOF typical section by the k, determinant and p-k methods.

Thesis section 2.8.1: b = 30 ft, mu = 40, r_alpha^2 = 0.6222, w_h^2 = 0.775 (rad/s)^2,
w_alpha^2 = 2.41 (rad/s)^2, a = x_alpha = 0, rho = 0.002378 slug/ft^3. Fung's book gives a
flutter speed of 162 ft/s; the divergence speed has the closed form
U_D = b w_alpha r_alpha sqrt(mu / (1 + 2a)).

Run: ``python docs/examples/ex01_fung_section.py``.
"""

from __future__ import annotations

import numpy as np

from aeroflutter.aero.section_model import typical_section_system
from aeroflutter.flutter import SOLVERS, KGrid, SpeedGrid, solve
from aeroflutter.structure.section import TypicalSection

SECTION = TypicalSection(
    semi_chord=30.0,
    elastic_axis=0.0,
    cg_offset=0.0,
    radius_of_gyration_sq=0.6222,
    mass_ratio=40.0,
    omega_plunge=np.sqrt(0.775),
    omega_pitch=np.sqrt(2.41),
)


GRIDS = {KGrid: KGrid.linspace(0.01, 2.0, 2000), SpeedGrid: SpeedGrid.linspace(50.0, 400.0, 200)}
"""The sweep of each grid type: reduced frequencies for k and determinant, speeds for p-k."""


def flutter_speeds() -> dict[str, float]:
    """Critical flutter speed (ft/s) by each registered method."""
    system = typical_section_system(SECTION, density=0.002378)
    return {
        name: solve(system, GRIDS[spec.grid_type], method=name).critical.speed
        for name, spec in SOLVERS.items()
    }


if __name__ == "__main__":
    for method, speed in flutter_speeds().items():
        print(f"{method:>12}: U_F = {speed:.3f} ft/s  (Fung: 162)")
