"""The assembly layer: validated case -> producer inputs -> generalized system -> solver."""

from aeroflutter.analysis import Analysis, build_system, run_case, solve_system, wing_modes

__all__ = ["Analysis", "build_system", "run_case", "solve_system", "wing_modes"]
