"""The wing case-file schema (``kind = "wing"``): the pydantic tables, which only validate.

Spanwise properties (``[wing.properties]``, ``elastic_axis``, ``cg_offset``) are either a
number (constant along the span) or a table at fractions of the semi-span,

    bending_stiffness = { stations = [0.0, 0.5, 1.0], values = [2.0e5, 1.2e5, 0.5e5] }

with ``stations`` strictly increasing from 0.0 (root) to 1.0 (tip), at least two, one value
per station. :mod:`aeroflutter.cases.wing` checks what spans several fields and builds the
typed case.
"""

from __future__ import annotations

from typing import Annotated, Literal

import numpy as np
from pydantic import BeforeValidator, Field, field_validator, model_validator

from aeroflutter.cases.common import CaseFileBase, StrictModel
from aeroflutter.cases.surfaces import SurfaceTable

__all__ = [
    "AeroTable",
    "MaterialTable",
    "PlanformTable",
    "PropertiesTable",
    "PropertyTable",
    "SectionTable",
    "StructureTable",
    "WingCaseFile",
    "WingTable",
]


class PropertyTable(StrictModel):
    """``{ stations = [...], values = [...] }`` at fractions 0..1 of the semi-span."""

    stations: list[float]
    values: list[float]

    @model_validator(mode="after")
    def _stations(self) -> PropertyTable:
        s = np.asarray(self.stations)
        if s.size < 2:
            raise ValueError(f"a table needs at least two stations, got {s.size}")
        if len(self.values) != s.size:
            raise ValueError(
                f"needs one value per station: {s.size} stations, {len(self.values)} values"
            )
        if s[0] != 0.0 or s[-1] != 1.0 or not np.all(np.diff(s) > 0.0):
            raise ValueError(
                f"stations must increase strictly from 0.0 (root) to 1.0 (tip), got {self.stations}"
            )
        return self


def _number_to_table(value: object) -> object:
    """A number is a constant: the table [0, 1] -> [value, value]."""
    if isinstance(value, int | float) and not isinstance(value, bool):
        return {"stations": [0.0, 1.0], "values": [float(value), float(value)]}
    return value


Spanwise = Annotated[PropertyTable, BeforeValidator(_number_to_table)]


class MaterialTable(StrictModel):
    """``[wing.material]``: isotropic material (give poisson_ratio, shear_modulus or both)."""

    youngs_modulus: float = Field(gt=0.0)
    poisson_ratio: float | None = Field(default=None, gt=-1.0, lt=0.5)
    shear_modulus: float | None = Field(default=None, gt=0.0)
    density: float = Field(gt=0.0)


class SectionTable(StrictModel):
    """``[wing.root]`` / ``[wing.tip]``: solid rectangle, thickness <= chord."""

    chord: float = Field(gt=0.0)
    thickness: float = Field(gt=0.0)


class PropertiesTable(StrictModel):
    """``[wing.properties]``: explicit properties per unit span (module docstring)."""

    chord: Spanwise
    mass_per_length: Spanwise
    inertia_per_length: Spanwise
    bending_stiffness: Spanwise
    torsional_stiffness: Spanwise
    chordwise_bending_stiffness: Spanwise | None = None
    axial_stiffness: Spanwise | None = None
    shear_stiffness: Spanwise | None = None
    chordwise_shear_stiffness: Spanwise | None = None
    flapwise_rotary_inertia: Spanwise | None = None
    chordwise_rotary_inertia: Spanwise | None = None


class WingTable(StrictModel):
    """``[wing]``."""

    semi_span: float = Field(gt=0.0)
    elastic_axis: Spanwise | None = None
    cg_offset: Spanwise | None = None
    section_model: Literal["beam", "plate"] | None = None
    shear_factor: float | None = Field(default=None, gt=0.0, le=1.0)
    material: MaterialTable | None = None
    root: SectionTable | None = None
    tip: SectionTable | None = None
    properties: PropertiesTable | None = None


class StructureTable(StrictModel):
    """``[structure]``."""

    method: Literal["euler-bernoulli", "timoshenko", "lumped-mass", "analytic", "modal"] = (
        "euler-bernoulli"
    )
    elements: int | None = Field(default=None, ge=1, le=1_000_000)
    bending_modes: int = Field(default=1, ge=0, le=100)
    torsion_modes: int = Field(default=1, ge=0, le=100)
    solver: Literal["auto", "dense", "sparse"] = "auto"
    modes_file: str | None = None
    shapes_file: str | None = None


class PlanformTable(StrictModel):
    """``[aero] planform``: trapezoidal lifting surface."""

    root_chord: float = Field(gt=0.0)
    tip_chord: float = Field(gt=0.0)
    semi_span: float = Field(gt=0.0)
    root_leading_edge_x: float = 0.0
    tip_leading_edge_x: float = 0.0


class AeroTable(StrictModel):
    """``[aero]``."""

    model: Literal["strip", "dlm"] = "strip"
    chordwise_boxes: int = Field(default=8, ge=1, le=1000)
    spanwise_boxes: int = Field(default=24, ge=1, le=10_000)
    k_table: Literal["fixed", "adaptive"] = "fixed"
    chordwise_spacing: Literal["uniform", "cosine"] = "uniform"
    spanwise_spacing: Literal["uniform", "cosine"] = "uniform"
    chordwise_divisions: list[float] | None = Field(
        default=None, min_length=2, max_length=1001, description="fractions from 0 to 1"
    )
    spanwise_divisions: list[float] | None = Field(
        default=None, min_length=2, max_length=10_001, description="fractions from 0 to 1"
    )
    planform: PlanformTable | None = None
    surfaces: list[SurfaceTable] | None = Field(default=None, min_length=1, max_length=100)
    reference_semi_chord: float | None = Field(default=None, gt=0.0, description="b_ref > 0")
    prandtl_glauert: bool = False
    lift_slope_factor: float = Field(
        default=1.0, gt=0.0, le=2.0, description="a_0 / (2 pi) in (0, 2]"
    )

    @field_validator("chordwise_divisions", "spanwise_divisions")
    @classmethod
    def _divisions_increase_from_0_to_1(cls, values: list[float] | None) -> list[float] | None:
        if values is not None and (
            values[0] != 0.0
            or values[-1] != 1.0
            or any(b <= a for a, b in zip(values, values[1:], strict=False))
        ):
            raise ValueError(f"must increase strictly from 0 to 1, got {values}")
        return values

    @field_validator("surfaces")
    @classmethod
    def _names_differ(cls, surfaces: list[SurfaceTable] | None) -> list[SurfaceTable] | None:
        names = [s.name for s in surfaces or []]
        repeated = sorted({n for n in names if names.count(n) > 1})
        if repeated:
            raise ValueError(f"every surface needs its own name, {repeated} repeat")
        return surfaces


class WingCaseFile(CaseFileBase):
    """A whole wing case file."""

    kind: Literal["wing"]
    wing: WingTable | None = None
    structure: StructureTable = StructureTable()
    aero: AeroTable = AeroTable()
