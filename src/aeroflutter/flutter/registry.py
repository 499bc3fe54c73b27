"""The solver registry: each flutter method is one entry (function, grid type, options type).

A method's function takes ``(system, grid, options)`` and returns a :class:`SolverOutcome`
(its branches, crossings, notes and work); :func:`solve` checks the grid and options
types, runs it, and finishes every method the same way (the shared epilogue): the
negligible-aerodynamics check, the "no flutter in range" note, the warnings, the static
divergence speed and the grid, into one :class:`~aeroflutter.flutter.result.FlutterResult`.

The case schema's ``[solver] method`` choices, the CLI's ``--method`` choices and the
dispatch all read :data:`SOLVERS`, so a new method is one module and one line here.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from aeroflutter.errors import AeroflutterWarning
from aeroflutter.flutter.checks import aero_to_structure_ratio, negligible_aero_note
from aeroflutter.flutter.determinant import DeterminantOptions, determinant_method
from aeroflutter.flutter.divergence import divergence_speed
from aeroflutter.flutter.grids import KGrid, SpeedGrid
from aeroflutter.flutter.kmethod import KOptions, k_method
from aeroflutter.flutter.outcome import SolverOutcome
from aeroflutter.flutter.pk import PKOptions, pk_method
from aeroflutter.flutter.result import FlutterResult, WorkCounters
from aeroflutter.flutter.system import GeneralizedSystem
from aeroflutter.flutter.tracking import point_mode

__all__ = ["METHOD_ALIASES", "SOLVERS", "SolverSpec", "canonical_method", "method_names", "solve"]


@dataclass(frozen=True, slots=True)
class SolverSpec:
    """One flutter method: its function, the grid type it sweeps and its options type."""

    name: str
    function: Callable[[GeneralizedSystem, Any, Any], SolverOutcome]
    grid_type: type[KGrid] | type[SpeedGrid]
    options_type: type
    summary: str


SOLVERS: dict[str, SolverSpec] = {
    spec.name: spec
    for spec in (
        SolverSpec("k", k_method, KGrid, KOptions, "V-g method with artificial damping"),
        SolverSpec("pk", pk_method, SpeedGrid, PKOptions, "p-k method (Nastran PK)"),
        SolverSpec(
            "determinant", determinant_method, KGrid, DeterminantOptions, "classical determinant"
        ),
    )
}
"""Every flutter method by name."""


def method_names() -> tuple[str, ...]:
    """The registered method names, in registry order."""
    return tuple(SOLVERS)


METHOD_ALIASES: dict[str, str] = {"p-k": "pk"}
"""Other spellings of registered method names (the report writes "p-k"); accepted by
:func:`solve`, the case schema and the CLI, which store the registered name."""


def canonical_method(name: str) -> str:
    """The registered name of method ``name`` (an alias resolved; other names unchanged)."""
    return METHOD_ALIASES.get(name, name)


def _spec(method: str | SolverSpec) -> SolverSpec:
    if isinstance(method, SolverSpec):
        return method
    try:
        return SOLVERS[canonical_method(method)]
    except KeyError:
        raise ValueError(f"unknown method {method!r}; valid: {list(SOLVERS)}") from None


def _grid(spec: SolverSpec, grid: Any) -> KGrid | SpeedGrid:
    if isinstance(grid, spec.grid_type):
        return grid
    if isinstance(grid, KGrid | SpeedGrid):
        raise TypeError(
            f"the {spec.name} method sweeps a {spec.grid_type.__name__}, "
            f"got a {type(grid).__name__}"
        )
    if isinstance(grid, np.ndarray | list | tuple):  # plain values: the method's own grid
        return spec.grid_type(np.sort(np.asarray(grid, dtype=float)))
    raise TypeError(
        f"grid must be a {spec.grid_type.__name__} or an array, got {type(grid).__name__}"
    )


def solve(
    system: GeneralizedSystem,
    grid: KGrid | SpeedGrid | Any,
    *,
    method: str | SolverSpec = "k",
    options: Any = None,
) -> FlutterResult:
    """Run one flutter method on ``system`` over ``grid``.

    Parameters
    ----------
    system : GeneralizedSystem
    grid : KGrid, SpeedGrid or array_like
        The sweep, of the method's grid type (:attr:`SolverSpec.grid_type`):

        - ``"k"`` and ``"determinant"``: a :class:`KGrid` of reduced frequencies
          ``k = omega b_ref / U`` (``b_ref`` is ``system.reference_semi_chord``);
        - ``"pk"``: a :class:`SpeedGrid` of flight speeds (the system's speed unit).

        Plain values (array, list, tuple) are sorted and taken as that type: k values for
        ``"k"`` and ``"determinant"``, speeds for ``"pk"``.
    method : str or SolverSpec
        A name in :data:`SOLVERS`, or a spec not registered there.
    options : the method's options type, optional
        ``"k"``: :class:`KOptions` (``refine``, ``xtol`` in k); ``"determinant"``:
        :class:`DeterminantOptions` (``xtol`` in k); ``"pk"``: :class:`PKOptions`
        (``tolerance`` on k, ``max_iterations``, ``refine``, ``xtol`` in speed). None:
        the options type's defaults.

    Raises
    ------
    TypeError
        When ``grid`` or ``options`` is of another method's type; the message names the
        expected type.

    Examples
    --------
    >>> from aeroflutter.structure.section import TypicalSection
    >>> from aeroflutter.aero.section_model import typical_section_system
    >>> s = TypicalSection(30.0, 0.0, 0.0, 0.6222, 40.0, 0.880341, 1.552417)
    >>> system = typical_section_system(s, density=0.002378)
    >>> k, u = KGrid.linspace(0.05, 1.0, 400), SpeedGrid.linspace(50.0, 400.0, 71)
    >>> [round(solve(system, g, method=m).critical.speed, 1) for m, g in
    ...  (("k", k), ("pk", u), ("determinant", k))]
    [161.8, 161.8, 161.8]
    >>> solve(system, KGrid.linspace(0.05, 1.0, 40), method="k", options=PKOptions())
    Traceback (most recent call last):
    TypeError: the k method takes KOptions, got PKOptions
    """
    spec = _spec(method)
    typed_grid = _grid(spec, grid)
    if options is None:
        options = spec.options_type()
    elif not isinstance(options, spec.options_type):
        raise TypeError(
            f"the {spec.name} method takes {spec.options_type.__name__}, "
            f"got {type(options).__name__}"
        )
    outcome = spec.function(system, typed_grid, options)
    return _finish(system, typed_grid, spec.name, outcome)


def _finish(
    system: GeneralizedSystem, grid: KGrid | SpeedGrid, method: str, outcome: SolverOutcome
) -> FlutterResult:
    """The epilogue every method shares; each crossing is named by its own motion
    (:func:`~aeroflutter.flutter.tracking.point_mode`: one SVD of an n x n matrix, not
    counted as an eigen-solve)."""
    if isinstance(grid, KGrid):
        ratio = aero_to_structure_ratio(system, reduced_frequency=grid.reduced_frequency)
    else:
        ratio = aero_to_structure_ratio(system, speed=grid.speed)
    notes = [*outcome.notes, *negligible_aero_note(ratio)]
    points = tuple(
        replace(p, mode=point_mode(system, p.speed, p.frequency, p.reduced_frequency))
        for p in sorted(outcome.flutter_points, key=lambda p: p.speed)
    )
    if not any(p.kind == "onset" for p in points):
        notes.append(f"no flutter onset in the swept range {grid.describe()}")
    for note in notes:
        warnings.warn(note, AeroflutterWarning, stacklevel=3)
    return FlutterResult(
        method=method,
        branches=outcome.branches,
        flutter_points=points,
        divergence_speed=divergence_speed(system),
        reference_semi_chord=system.reference_semi_chord,
        warnings=tuple(notes),
        work=outcome.work + WorkCounters(eigen_solves=1),  # the divergence eigenproblem
        grid=grid,
    )
