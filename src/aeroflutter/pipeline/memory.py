"""Estimated peak memory of each stage of a case, checked before the stage allocates."""

from __future__ import annotations

from typing import Any

from aeroflutter.cases.wing import WingCase
from aeroflutter.flutter.grids import KGrid, SpeedGrid
from aeroflutter.flutter.system import GeneralizedSystem
from aeroflutter.resources import MemoryNeed

__all__ = ["solver_memory", "structure_memory"]

_BYTES = 8.0  # a float64
_LAPACK_FACTOR = 3.0  # workspace and copies beside a dense matrix


def structure_memory(case: Any) -> list[MemoryNeed]:
    """Estimated peak memory of the modal analysis and the doublet lattice of a case."""
    if not isinstance(case, WingCase):
        return []
    needs: list[MemoryNeed] = []
    opts = case.structure
    wanted = opts.bending_modes + opts.torsion_modes
    if opts.method in ("euler-bernoulli", "timoshenko"):
        dofs = 6.0 * opts.elements
        modes = 2 * wanted + 6
        needs.append(
            MemoryNeed("beam eigenproblem", "structure.elements", _BYTES * dofs * (400 + 4 * modes))
        )
    elif opts.method == "lumped-mass":
        n = 2.0 * opts.elements
        needs.append(
            MemoryNeed(
                "concentrated-mass eigenproblem", "structure.elements", _BYTES * 24.0 * n * n
            )
        )
    elif opts.method == "analytic":
        nodes = opts.elements + 1.0
        needs.append(
            MemoryNeed(
                "analytic mode sampling", "structure.elements", _BYTES * 48.0 * nodes * wanted
            )
        )
    if case.aero.model == "dlm":
        boxes = float(case.aero.chordwise_boxes * case.aero.spanwise_boxes)
        per_k = 16.0 * boxes * boxes * 2.0 * _LAPACK_FACTOR + 128e6
        needs.append(MemoryNeed("doublet-lattice influence matrix", "aero.spanwise_boxes", per_k))
    return needs


def solver_memory(system: GeneralizedSystem, method: str, grid: KGrid | SpeedGrid) -> MemoryNeed:
    """The stacked matrices of a k sweep, a determinant sweep or the p-k iteration."""
    n = float(system.size)
    if isinstance(grid, SpeedGrid):
        pairs = grid.speed.size * n
        return MemoryNeed("p-k iteration", "solver.speed", 80.0 * pairs * (2.0 * n) ** 2)
    count = float(grid.reduced_frequency.size)
    return MemoryNeed(f"{method} sweep", "solver.reduced_frequency", 16.0 * 10.0 * count * n * n)
