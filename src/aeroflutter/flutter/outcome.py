"""What a flutter method hands back before the shared epilogue (see ``registry.py``)."""

from __future__ import annotations

from dataclasses import dataclass

from aeroflutter.flutter.result import Branch, FlutterPoint, WorkCounters

__all__ = ["SolverOutcome"]


@dataclass(frozen=True, slots=True, eq=False)
class SolverOutcome:
    """A method's own findings: branches (may be empty), every zero crossing sorted by
    speed, its numerical notes and its work."""

    branches: tuple[Branch, ...]
    flutter_points: tuple[FlutterPoint, ...]
    notes: tuple[str, ...] = ()
    work: WorkCounters = WorkCounters()
