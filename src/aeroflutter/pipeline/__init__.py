"""The assembly layer: validated case -> producer inputs -> generalized system -> solver
-> :class:`Analysis`. The CLI, the studies and (later) deck readers plug in here."""

from aeroflutter.pipeline.memory import solver_memory, structure_memory
from aeroflutter.pipeline.modes import case_mode_entries, system_mode_entries, wing_modes
from aeroflutter.pipeline.result import Analysis, ModeEntry, Reference
from aeroflutter.pipeline.run import default_speeds, run_case, solve_system, sweep_grid
from aeroflutter.pipeline.systems import build_system, strip_options

__all__ = [
    "Analysis",
    "ModeEntry",
    "Reference",
    "build_system",
    "case_mode_entries",
    "default_speeds",
    "run_case",
    "solve_system",
    "solver_memory",
    "strip_options",
    "structure_memory",
    "sweep_grid",
    "system_mode_entries",
    "wing_modes",
]
