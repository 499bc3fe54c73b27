"""Warnings about a case that no solver can see: inputs a model ignores, a lattice too
coarse for its flutter onset."""

from __future__ import annotations

from typing import Any

import numpy as np

from aeroflutter.cases.section import SectionCase
from aeroflutter.cases.wing import WingCase
from aeroflutter.flutter.result import FlutterResult
from aeroflutter.pipeline.dlm_wing import wing_planform

__all__ = ["LATTICE_RESOLUTION", "lattice_resolution_notes", "unused_input_notes"]

LATTICE_RESOLUTION = 0.5
"""Largest ``k dx / b_ref`` (box chord dx) at which a doublet lattice resolves the wave
(Rodden's guideline dx < 0.08 U / f, i.e. k dx / b < 2 pi 0.08)."""


def _widest_box_chord(case: WingCase) -> float:
    """The longest box chord of the lattice (the surfaces', else the planform's)."""
    if case.aero.surfaces:
        return max(
            max(s.root_chord, s.tip_chord) * float(max(np.diff(s.chord_fractions)))
            for s in case.aero.surfaces
        )
    planform = wing_planform(case)
    chord, _ = case.aero.box_fractions()
    uniform = len(chord) - 1 != case.aero.chordwise_boxes
    widest = 1.0 / case.aero.chordwise_boxes if uniform else max(np.diff(chord))
    return max(planform.root_chord, planform.tip_chord) * float(widest)


def lattice_resolution_notes(case: Any, result: FlutterResult) -> list[str]:
    """A warning when a flutter onset lies at a k the doublet lattice cannot resolve."""
    if not isinstance(case, WingCase) or case.aero.model != "dlm" or result.critical is None:
        return []
    box = _widest_box_chord(case)
    k_limit = LATTICE_RESOLUTION * result.reference_semi_chord / box
    k = result.critical.reduced_frequency
    if k <= k_limit:
        return []
    return [
        f"the flutter onset is at k = {k:.4g}, above what chordwise boxes {box:.3g} long "
        f"resolve (k dx / b_ref <= {LATTICE_RESOLUTION:g}, k <= {k_limit:.3g}): "
        "use more chordwise boxes"
    ]


def unused_input_notes(case: Any) -> list[str]:
    """Warnings for inputs the chosen models cannot use (a Mach number without a
    compressibility correction)."""
    mach = case.flow.mach
    if mach <= 0.0:
        return []
    if isinstance(case, SectionCase):
        return [
            f"mach = {mach:g} is not used: Theodorsen's typical-section aerodynamics are "
            "incompressible"
        ]
    if isinstance(case, WingCase) and case.aero.model == "strip" and not case.aero.prandtl_glauert:
        return [
            f"mach = {mach:g} is not used: strip theory is incompressible unless "
            "[aero] prandtl_glauert = true"
        ]
    return []
