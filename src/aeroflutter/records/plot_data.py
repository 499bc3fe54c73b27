"""What a plot needs, as plain frozen data (tuples of floats): picklable, and free of
matplotlib, so that a study can compute it and the report draw it later."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aeroflutter.flutter.grids import KGrid, SpeedGrid
from aeroflutter.flutter.result import FlutterResult
from aeroflutter.structure.modes import Modes

__all__ = ["Curve", "ModeCurve", "ModeShapes", "Onset", "VgCurves", "mode_shapes", "vg_curves"]

Floats = tuple[float, ...]


def _floats(values: object) -> Floats:
    return tuple(float(v) for v in np.asarray(values, dtype=float).ravel())


@dataclass(frozen=True, slots=True)
class Curve:
    """One branch of a V-g / V-f plot, in sweep order (frequency in Hz)."""

    label: str
    speed: Floats
    damping: Floats
    frequency_hz: Floats


@dataclass(frozen=True, slots=True)
class Onset:
    """A flutter onset: speed, frequency (Hz), whether it is a hump mode."""

    speed: float
    frequency_hz: float
    hump: bool


@dataclass(frozen=True, slots=True)
class VgCurves:
    """Everything a V-g / V-f plot draws.

    ``speed_limits`` is the speed axis: the swept range of a speed grid, the branches'
    own speed range for a reduced-frequency grid, None where there are no branches.
    """

    method: str
    branches: tuple[Curve, ...]
    onsets: tuple[Onset, ...]
    divergence_speed: float | None
    speed_limits: tuple[float, float] | None


def _speed_limits(result: FlutterResult) -> tuple[float, float] | None:
    grid = result.grid
    if isinstance(grid, SpeedGrid):
        return float(grid.speed[0]), float(grid.speed[-1])
    if isinstance(grid, KGrid) and result.branches:
        u = np.concatenate([np.asarray(br.speed, dtype=float) for br in result.branches])
        u = u[np.isfinite(u)]
        if u.size and u.max() > u.min():
            return float(u.min()), float(u.max())
    return None


def vg_curves(result: FlutterResult) -> VgCurves:
    """The plot data of a flutter result (its axis limits from ``result.grid``)."""
    return VgCurves(
        method=result.method,
        branches=tuple(
            Curve(br.label, _floats(br.speed), _floats(br.damping), _floats(br.frequency_hz))
            for br in result.branches
        ),
        onsets=tuple(Onset(float(p.speed), float(p.frequency_hz), p.hump) for p in result.onsets),
        divergence_speed=None
        if result.divergence_speed is None
        else float(result.divergence_speed),
        speed_limits=_speed_limits(result),
    )


@dataclass(frozen=True, slots=True)
class ModeCurve:
    """One mode: frequency (rad/s and Hz), type, deflection u_z(y) and twist rot_y(y)."""

    frequency: float
    frequency_hz: float
    kind: str
    deflection: Floats
    twist: Floats


@dataclass(frozen=True, slots=True)
class ModeShapes:
    """The modes of a mode-shape plot on their span stations ``y``."""

    method: str
    y: Floats
    modes: tuple[ModeCurve, ...]


def mode_shapes(modes: Modes) -> ModeShapes:
    """The plot data of a set of modes."""
    return ModeShapes(
        modes.method,
        _floats(modes.y),
        tuple(
            ModeCurve(
                float(w), float(f), str(kind), _floats(modes.deflection[i]), _floats(modes.twist[i])
            )
            for i, (w, f, kind) in enumerate(
                zip(modes.frequency, modes.frequency_hz, modes.mode_type, strict=True)
            )
        ),
    )
