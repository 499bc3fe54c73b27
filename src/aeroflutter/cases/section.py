"""Section case files (``kind = "section"``): schema and conversion to a TypicalSection."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from pydantic import Field, ValidationError

from aeroflutter.cases.common import (
    CaseFileBase,
    FlowTable,
    ReferenceTable,
    SolverSettings,
    StrictModel,
    solver_settings,
    validation_error_to_case_error,
)
from aeroflutter.errors import CaseError
from aeroflutter.structure.section import FlapParameters, TypicalSection, section_mass_matrix

__all__ = ["SectionCase", "parse_section_case"]

_FLAP_KEYS = (
    "hinge",
    "flap_cg_offset",
    "flap_radius_of_gyration_sq",
    "flap_mass_fraction",
    "omega_flap",
)


class SectionTable(StrictModel):
    """``[section]`` of a section case file."""

    semi_chord: float = Field(gt=0.0, description="b > 0, case length unit")
    elastic_axis: float = Field(ge=-1.0, le=1.0, description="a in [-1, 1]")
    cg_offset: float = Field(
        default=0.0, ge=-2.0, le=2.0, description="x_alpha in [-2, 2] semi-chords"
    )
    radius_of_gyration_sq: float = Field(gt=0.0, description="r_alpha^2 > cg_offset^2")
    mass_ratio: float = Field(gt=0.0, description="mu > 0")
    omega_plunge: float = Field(gt=0.0, description="> 0 rad/s")
    omega_pitch: float = Field(gt=0.0, description="> 0 rad/s")
    structural_damping: float = Field(default=0.0, ge=0.0, le=0.5, description="g in [0, 0.5]")
    hinge: float | None = Field(default=None, gt=-1.0, lt=1.0, description="c in (-1, 1)")
    flap_cg_offset: float | None = Field(
        default=None, ge=-2.0, le=2.0, description="x_beta in [-2, 2]"
    )
    flap_radius_of_gyration_sq: float | None = Field(
        default=None, gt=0.0, description="r_beta^2 > flap_cg_offset^2"
    )
    flap_mass_fraction: float | None = Field(
        default=None, gt=0.0, lt=1.0, description="m_beta/m in (0, 1)"
    )
    omega_flap: float | None = Field(default=None, gt=0.0, description="> 0 rad/s")


class SectionFile(CaseFileBase):
    """A whole section case file."""

    kind: Literal["section"]
    name: str = "section"
    section: SectionTable


@dataclass(frozen=True, slots=True, eq=False)
class SectionCase:
    """A validated section case: the section, the flow and the solver settings (grids
    built); k is referred to the section's semi-chord."""

    name: str
    section: TypicalSection
    flow: FlowTable
    solver: SolverSettings
    reference: ReferenceTable = ReferenceTable()

    @property
    def reference_semi_chord(self) -> float:
        """b_ref of k = omega b_ref / U: the section's semi-chord."""
        return self.section.semi_chord

    @property
    def density(self) -> float:
        """Air density; 1.0 when the case gives none (the flutter speed does not depend on it)."""
        return 1.0 if self.flow.density is None else self.flow.density


def parse_section_case(data: dict[str, Any]) -> SectionCase:
    """Validate a parsed TOML section case; raise CaseError naming the first bad field."""
    try:
        model = SectionFile.model_validate(data)
    except ValidationError as error:
        raise validation_error_to_case_error(error, SectionFile) from None
    s = model.section
    if s.radius_of_gyration_sq <= s.cg_offset**2:
        raise CaseError(
            "section.radius_of_gyration_sq",
            f"must exceed cg_offset^2 = {s.cg_offset**2:.6g} (else the mass matrix is not "
            f"positive definite), got {s.radius_of_gyration_sq!r}",
        )
    given = [key for key in _FLAP_KEYS if getattr(s, key) is not None]
    flap = None
    if given:
        missing = [key for key in _FLAP_KEYS if getattr(s, key) is None]
        if missing:
            raise CaseError(
                f"section.{missing[0]}",
                f"a 3-DOF section needs all of {', '.join(_FLAP_KEYS)}; "
                f"missing {', '.join(missing)}",
            )
        hinge, x_beta, r_beta_sq, mass_fraction, omega_flap = (
            float(getattr(s, key)) for key in _FLAP_KEYS
        )
        if r_beta_sq <= x_beta**2:
            raise CaseError(
                "section.flap_radius_of_gyration_sq",
                f"must exceed flap_cg_offset^2 = {x_beta**2:.6g}, got {r_beta_sq!r}",
            )
        flap = FlapParameters(hinge, x_beta, r_beta_sq, mass_fraction, omega_flap)
    section = TypicalSection(
        semi_chord=s.semi_chord,
        elastic_axis=s.elastic_axis,
        cg_offset=s.cg_offset,
        radius_of_gyration_sq=s.radius_of_gyration_sq,
        mass_ratio=s.mass_ratio,
        omega_plunge=s.omega_plunge,
        omega_pitch=s.omega_pitch,
        structural_damping=s.structural_damping
        if model.solver.structural_damping is None
        else model.solver.structural_damping,
        flap=flap,
    )
    if flap is not None:
        if np.any(np.linalg.eigvalsh(section_mass_matrix(section, 1.0)) <= 0.0):
            raise CaseError(
                "section.flap_mass_fraction",
                "the flap's mass and inertia make the section mass matrix not positive "
                "definite; reduce flap_mass_fraction or flap_cg_offset",
            )
    return SectionCase(
        model.name, section, model.flow, solver_settings(model.solver), model.reference
    )
