"""Validated case -> producer inputs -> generalized system, for every kind of case."""

from __future__ import annotations

from typing import Any

from aeroflutter.aero.section_model import typical_section_system
from aeroflutter.aero.strip import StripOptions, strip_system
from aeroflutter.cases.section import SectionCase
from aeroflutter.cases.wing import WingCase
from aeroflutter.errors import CaseError
from aeroflutter.flutter.system import GeneralizedSystem
from aeroflutter.pipeline.dlm_wing import dlm_wing_system
from aeroflutter.pipeline.modes import wing_modes
from aeroflutter.structure.modes import Modes

__all__ = ["build_system", "strip_options"]


def build_system(
    case: Any, *, memory_limit: int | None = None, modes: Modes | None = None
) -> GeneralizedSystem:
    """The generalized system of a validated case (dispatch on its type).

    ``modes`` replaces the beam modes a wing case would compute (e.g. the same shapes at
    another model's frequencies); modal-data cases read theirs from their files.
    """
    if isinstance(case, SectionCase):
        return typical_section_system(
            case.section,
            density=1.0 if case.flow.density is None else case.flow.density,
            mach=case.flow.mach,
            theodorsen=case.solver.theodorsen,
        )
    if isinstance(case, WingCase):
        if case.flow.density is None:
            raise CaseError("flow.density", "a wing case needs the air density (> 0)")
        if case.aero.model == "dlm":
            return dlm_wing_system(case, memory_limit=memory_limit, modes=modes)
        return _strip_wing_system(case, modes)
    raise TypeError(f"no producer for {type(case).__name__}")


def strip_options(case: WingCase) -> StripOptions:
    """The strip-theory options of a wing case, with its b_ref."""
    return StripOptions(
        theodorsen=case.solver.theodorsen,
        reference_semi_chord=case.reference_semi_chord,
        prandtl_glauert=case.aero.prandtl_glauert,
        lift_slope_factor=case.aero.lift_slope_factor,
    )


def _strip_wing_system(case: WingCase, modes: Modes | None) -> GeneralizedSystem:
    if case.wing is None:
        raise CaseError("wing", "strip theory needs the [wing] table (chord, elastic axis, mass)")
    assert case.flow.density is not None  # checked by build_system
    return strip_system(
        case.wing,
        wing_modes(case) if modes is None else modes,
        density=case.flow.density,
        mach=case.flow.mach,
        structural_damping=case.solver.structural_damping or 0.0,
        options=strip_options(case),
    )
