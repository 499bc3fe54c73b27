"""Flutter solvers. They see only a :class:`GeneralizedSystem` (see ``system.py`` rules);
each method is one entry of :data:`SOLVERS` (``registry.py``)."""

from aeroflutter.flutter.arrays import readonly_array
from aeroflutter.flutter.determinant import DeterminantOptions
from aeroflutter.flutter.divergence import divergence_speed
from aeroflutter.flutter.grids import KGrid, SpeedGrid, SweepGrid
from aeroflutter.flutter.kmethod import KOptions
from aeroflutter.flutter.outcome import SolverOutcome
from aeroflutter.flutter.pk import PKOptions
from aeroflutter.flutter.registry import (
    METHOD_ALIASES,
    SOLVERS,
    SolverSpec,
    canonical_method,
    method_names,
    solve,
)
from aeroflutter.flutter.result import Branch, FlutterPoint, FlutterResult, WorkCounters
from aeroflutter.flutter.system import GeneralizedSystem

__all__ = [
    "METHOD_ALIASES",
    "SOLVERS",
    "Branch",
    "DeterminantOptions",
    "FlutterPoint",
    "FlutterResult",
    "GeneralizedSystem",
    "KGrid",
    "KOptions",
    "PKOptions",
    "SolverOutcome",
    "SolverSpec",
    "SpeedGrid",
    "SweepGrid",
    "WorkCounters",
    "canonical_method",
    "divergence_speed",
    "method_names",
    "readonly_array",
    "solve",
]
