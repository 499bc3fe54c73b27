"""A wing case with doublet-lattice aerodynamics: grid, modes on the boxes, system.

The glue between a case and :mod:`aeroflutter.aero.dlm`: the subpackage raises
``ValueError`` (:class:`~aeroflutter.aero.dlm.DLMInputError`, naming its parameter);
here each becomes a :class:`~aeroflutter.errors.CaseError` naming the case field.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import fields

import numpy as np
from numpy.typing import NDArray

from aeroflutter.aero.dlm import (
    ADAPTIVE_K_VALUES,
    BoxModes,
    DLMInputError,
    DLMOptions,
    PanelGrid,
    Planform,
    ReducedFrequencyTable,
    dlm_system,
    join_grids,
    quadrilateral_grid,
)
from aeroflutter.aero.spline import beam_surface, plate_spline
from aeroflutter.aero.strip import interpolate_beam_shapes, numbered_mode_labels
from aeroflutter.cases.modal_data import ModalData
from aeroflutter.cases.wing import WingCase
from aeroflutter.errors import CaseError
from aeroflutter.flutter.system import GeneralizedSystem
from aeroflutter.pipeline.dlm_surfaces import hinge_box_motion, hinge_line, surface_grids
from aeroflutter.pipeline.modes import modal_data, wing_modes
from aeroflutter.pipeline.progress import progress_bar
from aeroflutter.resources import aero_table_memory, check_memory, spline_memory
from aeroflutter.structure.modes import Modes

__all__ = ["dlm_wing_system", "wing_planform"]

FloatArray = NDArray[np.float64]


def wing_planform(case: WingCase) -> Planform:
    """``[aero] planform``, or the trapezoid of a beam wing with a straight mid-chord line."""
    if case.aero.planform is not None:
        return case.aero.planform
    if case.wing is None:
        raise CaseError("aero.planform", "a doublet-lattice wing on modal data needs its planform")
    ends = case.wing.evaluate(np.array([0.0, case.wing.semi_span]))
    root, tip = float(ends.chord[0]), float(ends.chord[1])
    return Planform(root, tip, case.wing.semi_span, 0.0, 0.5 * (root - tip))


def _grid(case: WingCase, planform: Planform) -> PanelGrid:
    chord, span = case.aero.box_fractions()
    counts = (case.aero.chordwise_boxes, case.aero.spanwise_boxes)
    if (len(chord) - 1, len(span) - 1) != counts:  # counts set in code: equal boxes
        return planform.grid(
            chordwise_boxes=case.aero.chordwise_boxes, spanwise_boxes=case.aero.spanwise_boxes
        )
    planform.grid(chordwise_boxes=1, spanwise_boxes=1)  # checks the planform's fields
    return quadrilateral_grid(
        leading_edge_1=(planform.root_leading_edge_x, 0.0),
        chord_1=planform.root_chord,
        leading_edge_4=(planform.tip_leading_edge_x, planform.semi_span),
        chord_4=planform.tip_chord,
        span_fractions=np.array(span),
        chord_fractions=np.array(chord),
    )


# Case field of each parameter of the doublet-lattice functions a wing case sets.
_CASE_FIELDS = {
    "mach": "flow.mach",
    "chordwise_boxes": "aero.chordwise_boxes",
    "spanwise_boxes": "aero.spanwise_boxes",
    "reference_semi_chord": "aero.reference_semi_chord",
}
_PLANFORM_FIELDS = frozenset(f.name for f in fields(Planform))


def _case_error(case: WingCase, error: DLMInputError) -> CaseError:
    """``error`` as a CaseError naming the case field behind its parameter."""
    if error.parameter in _PLANFORM_FIELDS:
        if case.aero.planform is None:  # the trapezoid of the [wing] beam
            return CaseError("wing", str(error))
        return CaseError(f"aero.planform.{error.parameter}", error.message)
    field = _CASE_FIELDS.get(error.parameter)
    return CaseError("aero", str(error)) if field is None else CaseError(field, error.message)


def dlm_wing_system(
    case: WingCase, *, memory_limit: int | None = None, modes: Modes | None = None
) -> GeneralizedSystem:
    """The doublet-lattice system of a wing case: modal data (plate spline) or beam modes.

    Raises
    ------
    CaseError
        For bad input, naming the case field (``"aero.chordwise_boxes"``, ``"flow.mach"``,
        ``"aero.planform.root_chord"``, ...), also where the doublet-lattice functions
        found it.
    """
    try:
        return _dlm_wing_system(case, memory_limit, modes)
    except DLMInputError as error:
        raise _case_error(case, error) from None


ModeField = Callable[[FloatArray], tuple[FloatArray, FloatArray]]
"""Points (n, 3) to each mode's vertical deflection and its streamwise slope, (n_modes, n)."""


def _modal_field(data: ModalData, memory_limit: int | None, boxes: int) -> ModeField:
    """The modal data's deflections carried anywhere by the infinite-plate spline in x-y."""
    if memory_limit is not None:
        check_memory(
            [
                spline_memory(data.points.shape[0], boxes),
                aero_table_memory(data.frequency.size, boxes),
            ],
            memory_limit,
        )

    def field(points: FloatArray) -> tuple[FloatArray, FloatArray]:
        g, gx = plate_spline(data.points, points[:, :2])
        return data.deflection @ g.T, data.deflection @ gx.T

    return field


def _beam_field(case: WingCase, beam: Modes) -> ModeField:
    """The beam's modes carried to points by rigid chords about its elastic axis (the
    axis at ``elastic_axis`` semi-chords aft of the straight mid-chord line of
    :func:`wing_planform`)."""
    wing = case.wing
    assert wing is not None
    planform = wing_planform(case)
    mid = 0.5 * planform.root_chord + planform.root_leading_edge_x

    def field(points: FloatArray) -> tuple[FloatArray, FloatArray]:
        y = points[:, 1]
        outside = (y < -SPAN_TOLERANCE * wing.semi_span) | (
            y > (1.0 + SPAN_TOLERANCE) * wing.semi_span
        )
        if np.any(outside):
            raise CaseError(
                "aero.surfaces",
                f"a box lies at y = {float(y[outside][0]):.6g}, off the beam (y from 0 to "
                f"[wing] semi_span = {wing.semi_span:g}): the beam's modes exist only over it",
            )
        props = wing.evaluate(y)
        w, theta = interpolate_beam_shapes(beam, y)
        return beam_surface(w, theta, mid + props.elastic_axis * props.semi_chord, points[:, 0])

    return field


SPAN_TOLERANCE = 1e-9
"""Relative distance beyond the beam's ends at which a box still takes the end's motion."""


def _hinge_columns(
    case: WingCase, grids: list[PanelGrid], field: ModeField, n_modes: int
) -> tuple[list[FloatArray], FloatArray, FloatArray, list[str]]:
    """The box motions of each control surface's hinge (load, receiving, slope: each
    (n_hinges, n_boxes)), the mass and stiffness coupling of wing modes and hinges
    ((n_modes + n_hinges) square), and the hinge labels (:mod:`.dlm_surfaces`)."""
    surfaces = case.aero.surfaces
    hinged = [i for i, s in enumerate(surfaces) if s.hinge is not None]
    n_boxes = sum(g.n_boxes for g in grids)
    offsets = np.cumsum([0] + [g.n_boxes for g in grids])
    motion = [np.zeros((len(hinged), n_boxes)) for _ in range(3)]
    size = n_modes + len(hinged)
    mass, stiffness = np.zeros((size, size)), np.zeros((size, size))
    for row, i in enumerate(hinged):
        surface, hinge = surfaces[i], surfaces[i].hinge
        assert hinge is not None
        boxes = slice(offsets[i], offsets[i + 1])
        for target, values in zip(motion, hinge_box_motion(surface, grids[i]), strict=True):
            target[row, boxes] = values
        points, length = hinge_line(surface)
        z, slope = field(points)
        normal_z = float(grids[i].normal[0, 2])
        j = n_modes + row
        coupling = -normal_z * (hinge.static_moment * z + hinge.inertia * slope) @ length
        mass[:n_modes, j] = mass[j, :n_modes] = coupling
        mass[j, j] = hinge.inertia * float(length.sum())
        stiffness[j, j] = mass[j, j] * (2.0 * np.pi * hinge.frequency_hz) ** 2
    labels = [f"{surfaces[i].name} hinge" for i in hinged]
    return motion, mass, stiffness, labels


def _check_hinge_inertia(case: WingCase, mass: FloatArray, generalized_mass: FloatArray) -> None:
    """Each hinge's inertia must exceed what its static moment couples into the wing's
    modes (``M_dd - sum_i M_id^2 / m_i > 0``), or no mass can carry that static moment."""
    n = generalized_mass.size
    hinged = [i for i, s in enumerate(case.aero.surfaces) if s.hinge is not None]
    for row, i in enumerate(hinged):
        j = n + row
        coupling = mass[:n, j]
        if mass[j, j] - float(coupling**2 @ (1.0 / generalized_mass)) <= 0.0:
            raise CaseError(
                f"aero.surfaces[{i}].hinge.static_moment",
                f"{case.aero.surfaces[i].name}: too large for its inertia (the mass matrix is "
                "not positive definite): a control of mass m per length has "
                "static_moment^2 <= m inertia",
            )


def _dlm_wing_system(
    case: WingCase, memory_limit: int | None, given: Modes | None
) -> GeneralizedSystem:
    if case.flow.density is None:
        raise CaseError("flow.density", "a wing case needs the air density (> 0)")
    if case.aero.surfaces:
        grids = surface_grids(case.aero.surfaces)
    else:
        grids = [_grid(case, wing_planform(case))]
    grid = join_grids(*grids) if len(grids) > 1 else grids[0]
    if case.structure.method == "modal":
        data = modal_data(case)
        field = _modal_field(data, memory_limit, grid.n_boxes)
        gm, omega, kinds = data.generalized_mass, data.frequency, data.mode_type
    elif case.wing is None:
        raise CaseError("wing", "beam modes need the [wing] table")
    else:
        beam = wing_modes(case) if given is None else given
        field = _beam_field(case, beam)
        gm, omega, kinds = beam.generalized_mass, beam.frequency, beam.mode_type
    normal_z = grid.normal[:, 2]
    z_load, _ = field(grid.load_points)
    z_recv, slope_recv = field(grid.receiving_points)
    motion = [normal_z * z_load, normal_z * z_recv, normal_z * slope_recv]
    hinge_motion, mass, stiffness, hinge_labels = _hinge_columns(case, grids, field, gm.size)
    modes = BoxModes(*(np.vstack([m, h]) for m, h in zip(motion, hinge_motion, strict=True)))
    mass[: gm.size, : gm.size] += np.diag(gm)
    stiffness[: gm.size, : gm.size] += np.diag(gm * omega**2)
    _check_hinge_inertia(case, mass, gm)
    labels = (*numbered_mode_labels(kinds), *hinge_labels)
    types = (*kinds, *("flap",) * len(hinge_labels))
    options = DLMOptions()
    if case.aero.k_table == "adaptive":
        options = DLMOptions(k_table=ReducedFrequencyTable(ADAPTIVE_K_VALUES))
    total = len(options.k_table.k)
    with progress_bar(total, f"Qhh table ({grid.area.size} boxes)", unit=" k") as update:
        return dlm_system(
            grid,
            modes,
            mass=mass,
            stiffness=stiffness,
            density=case.flow.density,
            mach=case.flow.mach,
            reference_semi_chord=case.reference_semi_chord,
            structural_damping=case.solver.structural_damping or 0.0,
            dof_labels=labels,
            dof_types=types,
            options=options,
            progress=update,
        )
