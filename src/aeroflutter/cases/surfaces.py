"""Lifting surfaces of a doublet-lattice wing case (``[[aero.surfaces]]``), control surfaces
with their hinge among them.

A surface is a CAERO1-like quadrilateral: two leading-edge points (x, y, z), a chord along
x at each, and its own box counts and spacing. A surface with a ``[aero.surfaces.hinge]``
table is a control surface whose rotation about its leading edge (the hinge line) is a
degree of freedom of its own, trailing edge down positive; without one, a surface is rigid
on the wing and only rides with its modes.

    [[aero.surfaces]]
    name = "aileron"
    root_leading_edge = [0.75, 2.0, 0.0]
    root_chord = 0.25
    tip_leading_edge = [0.75, 3.5, 0.0]
    tip_chord = 0.25
    chordwise_boxes = 2
    spanwise_boxes = 6
    [aero.surfaces.hinge]
    frequency = 20.0        # Hz, the hinge mode alone (actuator stiffness on hinge inertia)
    inertia = 0.012         # about the hinge line, per unit length of the hinge
    static_moment = 0.05    # about the hinge line, per unit length, > 0 when the centre
                            # of mass lies aft of the hinge
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from pydantic import Field, ValidationInfo, field_validator

from aeroflutter.cases.common import StrictModel

__all__ = [
    "ControlHinge",
    "HingeTable",
    "LiftingSurface",
    "SurfaceTable",
    "box_fractions",
    "lifting_surface",
]

Point = tuple[float, float, float]


class HingeTable(StrictModel):
    """``[aero.surfaces.hinge]``: the control's rotation about its hinge line."""

    frequency: float = Field(gt=0.0, description="uncoupled hinge frequency in Hz, > 0")
    inertia: float = Field(gt=0.0, description="moment of inertia about the hinge per length, > 0")
    static_moment: float = Field(
        default=0.0, description="mass moment about the hinge per length, + aft of the hinge"
    )


class SurfaceTable(StrictModel):
    """``[[aero.surfaces]]``: one quadrilateral lifting surface."""

    name: str = Field(min_length=1, max_length=64)
    root_leading_edge: list[float] = Field(
        min_length=3, max_length=3, description="(x, y, z) of the inboard leading edge"
    )
    root_chord: float = Field(gt=0.0)
    tip_leading_edge: list[float] = Field(
        min_length=3, max_length=3, description="(x, y, z) of the outboard leading edge"
    )
    tip_chord: float = Field(gt=0.0)
    chordwise_boxes: int = Field(default=4, ge=1, le=1000)
    spanwise_boxes: int = Field(default=8, ge=1, le=10_000)
    chordwise_spacing: Literal["uniform", "cosine"] = "uniform"
    spanwise_spacing: Literal["uniform", "cosine"] = "uniform"
    hinge: HingeTable | None = None

    @field_validator("tip_leading_edge")
    @classmethod
    def _apart_in_y_or_z(cls, tip: list[float], info: ValidationInfo) -> list[float]:
        root = info.data.get("root_leading_edge")
        if root is not None and np.hypot(tip[1] - root[1], tip[2] - root[2]) <= 0.0:
            raise ValueError(f"must differ from root_leading_edge in y or z, got {tip}")
        return tip


@dataclass(frozen=True, slots=True)
class ControlHinge:
    """A control surface's hinge degree of freedom: uncoupled frequency (Hz), inertia and
    static moment about the hinge line per unit length of the hinge (static moment
    positive when the control's centre of mass lies aft of the hinge)."""

    frequency_hz: float
    inertia: float
    static_moment: float


@dataclass(frozen=True, slots=True)
class LiftingSurface:
    """One surface of the lattice: leading-edge points (x, y, z), chords along x, the box
    edges as fractions of the local chord and of the span, and the hinge of a control
    surface (None: the surface is rigid on the wing)."""

    name: str
    root_leading_edge: Point
    root_chord: float
    tip_leading_edge: Point
    tip_chord: float
    chord_fractions: tuple[float, ...]
    span_fractions: tuple[float, ...]
    hinge: ControlHinge | None = None


def box_fractions(count: int, spacing: str, *, tip: bool) -> tuple[float, ...]:
    """Box-edge fractions of ``count`` equal or cosine-spaced boxes.

    Cosine spacing clusters the edges where the loading changes fastest: chordwise at both
    edges, ``(1 - cos(pi i / n)) / 2``; spanwise at the tip, ``sin(pi i / (2 n))``.

    >>> [round(f, 12) for f in box_fractions(4, "cosine", tip=False)]
    [0.0, 0.146446609407, 0.5, 0.853553390593, 1.0]
    """
    i = np.arange(count + 1) / count
    if spacing == "uniform":
        values = i
    elif tip:
        values = np.sin(0.5 * np.pi * i)
    else:
        values = 0.5 * (1.0 - np.cos(np.pi * i))
    values[0], values[-1] = 0.0, 1.0
    return tuple(float(v) for v in values)


def _point(values: list[float]) -> Point:
    return (float(values[0]), float(values[1]), float(values[2]))


def lifting_surface(table: SurfaceTable) -> LiftingSurface:
    """The typed surface of one validated ``[[aero.surfaces]]`` table."""
    hinge = None
    if table.hinge is not None:
        h = table.hinge
        hinge = ControlHinge(h.frequency, h.inertia, h.static_moment)
    return LiftingSurface(
        name=table.name,
        root_leading_edge=_point(table.root_leading_edge),
        root_chord=table.root_chord,
        tip_leading_edge=_point(table.tip_leading_edge),
        tip_chord=table.tip_chord,
        chord_fractions=box_fractions(table.chordwise_boxes, table.chordwise_spacing, tip=False),
        span_fractions=box_fractions(table.spanwise_boxes, table.spanwise_spacing, tip=True),
        hinge=hinge,
    )
