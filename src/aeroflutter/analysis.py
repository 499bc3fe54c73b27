"""Case -> producer -> generalized system -> solver -> result, for every kind of case."""

from __future__ import annotations

import warnings
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from aeroflutter.aero.dlm import ReducedFrequencyRangeError
from aeroflutter.aero.dlm_case import dlm_wing_system, wing_planform
from aeroflutter.aero.section_model import typical_section_system
from aeroflutter.aero.strip import StripOptions, strip_system
from aeroflutter.cases.common import KGrid, SolverTable, SpeedGrid
from aeroflutter.cases.section import SectionCase
from aeroflutter.cases.wing import WingCase
from aeroflutter.errors import AeroflutterWarning, CaseError
from aeroflutter.flutter import METHODS, DeterminantOptions, KOptions, PKOptions, solve
from aeroflutter.flutter.result import FlutterResult
from aeroflutter.flutter.system import GeneralizedSystem
from aeroflutter.resources import MemoryNeed, check_memory
from aeroflutter.structure import compute_modes

__all__ = ["Analysis", "build_system", "run_case", "solve_system", "solver_grid", "wing_modes"]

DEFAULT_K_GRID = (0.01, 2.0, 500)  # reduced frequencies of a k sweep when a case gives none
DEFAULT_SPEED_COUNT = 200  # p-k speeds when a case gives none, geometrically spaced


@dataclass(frozen=True, slots=True, eq=False)
class Analysis:
    """A solved case: the case, its generalized system and the solver's result."""

    case: Any
    system: GeneralizedSystem
    result: FlutterResult


def build_system(case: Any, *, memory_limit: int | None = None) -> GeneralizedSystem:
    """The generalized system of a validated case (dispatch on its type)."""
    if isinstance(case, SectionCase):
        return typical_section_system(
            case.section,
            density=case.density,
            mach=case.flow.mach,
            theodorsen=case.solver.theodorsen,
        )
    if isinstance(case, WingCase):
        return _wing_system(case, memory_limit)
    raise TypeError(f"no producer for {type(case).__name__}")


def _wing_system(case: WingCase, memory_limit: int | None) -> GeneralizedSystem:
    """The system of a validated wing case: doublet lattice or strip theory."""
    if case.aero.model == "dlm":
        return dlm_wing_system(case, memory_limit=memory_limit)
    if case.wing is None:
        raise CaseError("wing", "strip theory needs the [wing] table (chord, elastic axis, mass)")
    if case.flow.density is None:
        raise CaseError("flow.density", "a wing case needs the air density (> 0)")
    options = StripOptions(
        theodorsen=case.solver.theodorsen,
        reference_semi_chord=case.aero.reference_semi_chord,
        prandtl_glauert=case.aero.prandtl_glauert,
        lift_slope_factor=case.aero.lift_slope_factor,
    )
    return strip_system(
        case.wing,
        compute_modes(case),
        density=case.flow.density,
        mach=case.flow.mach,
        structural_damping=case.solver.structural_damping or 0.0,
        options=options,
    )


def solver_grid(solver: SolverTable, system: GeneralizedSystem, method: str) -> KGrid | SpeedGrid:
    """The case's k grid (k, determinant) or speed grid (p-k), or a default one."""
    if method == "pk":
        if solver.speed is not None:
            return SpeedGrid.linspace(solver.speed.min, solver.speed.max, solver.speed.count)
        return SpeedGrid(default_speeds(system))
    if solver.reduced_frequency is not None:
        g = solver.reduced_frequency
        return KGrid.linspace(g.min, g.max, g.count)
    return KGrid.linspace(*DEFAULT_K_GRID)


def default_speeds(system: GeneralizedSystem) -> NDArray[np.float64]:
    """The p-k speeds that cover what the default k sweep covers.

    ``U = omega b_ref / k`` over the in-vacuo frequencies and the default k range, from
    ``b_ref omega_min / k_max`` to ``b_ref omega_max / k_min``, geometrically spaced, so
    that the k-method and p-k search the same speeds when a case gives no grid.
    """
    k_min, k_max, _ = DEFAULT_K_GRID
    omega = system.natural_frequencies[system.natural_frequencies > 0.0]
    b = system.reference_semi_chord
    lo, hi = b * float(omega.min()) / k_max, b * float(omega.max()) / k_min
    return np.geomspace(lo, hi, DEFAULT_SPEED_COUNT)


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


def run_case(case: Any, *, method: str | None = None, memory_limit: int | None = None) -> Analysis:
    """Build the system of ``case`` and solve it with ``method`` (default: the case's).

    With ``memory_limit`` (bytes) the estimated memory of every stage is checked before
    the stage allocates anything (:mod:`aeroflutter.resources`).
    """
    solver: SolverTable = case.solver
    name = method or solver.method
    if name not in METHODS:
        raise CaseError("--method", f"must be one of {sorted(METHODS)}, got {name!r}")
    if memory_limit is not None:
        check_memory(structure_memory(case), memory_limit)
    system = build_system(case, memory_limit=memory_limit)
    grid = solver_grid(solver, system, name)
    if memory_limit is not None:
        check_memory([solver_memory(system, name, grid)], memory_limit)
    options: Any
    if name == "pk":
        options = PKOptions(tolerance=solver.tolerance, max_iterations=solver.max_iterations)
    elif name == "k":
        options = KOptions()
    else:
        options = DeterminantOptions()
    try:
        result = solve(system, grid, method=name, options=options)
    except ReducedFrequencyRangeError as error:
        field = "solver.speed" if name == "pk" else "solver.reduced_frequency"
        raise CaseError(field, str(error)) from None
    notes = unused_input_notes(case) + lattice_resolution_notes(case, result)
    for note in notes:
        warnings.warn(note, AeroflutterWarning, stacklevel=2)
    if notes:
        result = replace(result, warnings=(*notes, *result.warnings))
    return Analysis(case, system, result)


LATTICE_RESOLUTION = 0.5
"""Largest ``k dx / b_ref`` (box chord dx) at which a doublet lattice resolves the wave
(Rodden's guideline dx < 0.08 U / f, i.e. k dx / b < 2 pi 0.08)."""


def lattice_resolution_notes(case: Any, result: FlutterResult) -> list[str]:
    """A warning when a flutter onset lies at a k the doublet lattice cannot resolve."""
    if not isinstance(case, WingCase) or case.aero.model != "dlm" or result.critical is None:
        return []
    planform = wing_planform(case)
    box = max(planform.root_chord, planform.tip_chord) / case.aero.chordwise_boxes
    k_limit = LATTICE_RESOLUTION * result.reference_semi_chord / box
    k = result.critical.reduced_frequency
    if k <= k_limit:
        return []
    return [
        f"the flutter onset is at k = {k:.4g}, above what {case.aero.chordwise_boxes} "
        f"chordwise boxes resolve (k dx / b_ref <= {LATTICE_RESOLUTION:g}, k <= {k_limit:.3g}): "
        "use more chordwise boxes"
    ]


def unused_input_notes(case: Any) -> list[str]:
    """Warnings for inputs the chosen models cannot use (a Mach number without a
    compressibility correction)."""
    mach = case.flow.mach
    if mach <= 0.0:
        return []
    if isinstance(case, SectionCase):
        return [
            f"mach = {mach:g} is not used: Theodorsen's typical-section aerodynamics are "
            "incompressible"
        ]
    if isinstance(case, WingCase) and case.aero.model == "strip" and not case.aero.prandtl_glauert:
        return [
            f"mach = {mach:g} is not used: strip theory is incompressible unless "
            "[aero] prandtl_glauert = true"
        ]
    return []


def speed_indices(case: Any, speed: float) -> tuple[float | None, float | None]:
    """``U/(b w_alpha)`` and ``U/(b w_h)`` for a section case; (None, None) otherwise."""
    if isinstance(case, SectionCase):
        s = case.section
        return speed / (s.semi_chord * s.omega_pitch), speed / (s.semi_chord * s.omega_plunge)
    return None, None


def finite_or_none(value: float | None) -> float | None:
    """JSON-safe float: None for missing or non-finite values."""
    if value is None or not np.isfinite(value):
        return None
    return float(value)


def wing_modes(case: Any) -> Any:
    """The modes a wing case uses (its ``[structure]`` selection)."""
    return compute_modes(case)


def solve_system(case: Any, system: GeneralizedSystem, method: str | None = None) -> FlutterResult:
    """Solve ``system`` with the case's grid and options for ``method`` (default: the case's)."""
    name = method or case.solver.method
    grid = solver_grid(case.solver, system, name)
    options: Any
    if name == "pk":
        options = PKOptions(tolerance=case.solver.tolerance, max_iterations=case.solver.max_iterations)
    elif name == "k":
        options = KOptions()
    else:
        options = DeterminantOptions()
    return solve(system, grid, method=name, options=options)
