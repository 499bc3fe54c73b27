"""A wing case on the doublet lattice: planform, grid, modes on the boxes, system."""

from __future__ import annotations

import numpy as np

from aeroflutter.aero.dlm import PanelGrid, trapezoidal_grid
from aeroflutter.aero.dlm_model import BoxModes, dlm_system
from aeroflutter.aero.spline import beam_surface, plate_spline
from aeroflutter.aero.strip import interpolate_beam_shapes, numbered_mode_labels
from aeroflutter.cases.wing import Planform, WingCase
from aeroflutter.errors import CaseError
from aeroflutter.flutter.system import GeneralizedSystem
from aeroflutter.pipeline.modes import modal_data, wing_modes
from aeroflutter.resources import aero_table_memory, check_memory, spline_memory

__all__ = ["dlm_wing_system", "wing_planform"]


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
    return trapezoidal_grid(
        root_chord=planform.root_chord,
        tip_chord=planform.tip_chord,
        semi_span=planform.semi_span,
        root_leading_edge_x=planform.root_leading_edge_x,
        tip_leading_edge_x=planform.tip_leading_edge_x,
        chordwise_boxes=case.aero.chordwise_boxes,
        spanwise_boxes=case.aero.spanwise_boxes,
    )


def dlm_wing_system(case: WingCase, *, memory_limit: int | None = None) -> GeneralizedSystem:
    """The doublet-lattice system of a wing case: modal data (plate spline) or beam modes."""
    if case.flow.density is None:
        raise CaseError("flow.density", "a wing case needs the air density (> 0)")
    planform = wing_planform(case)
    grid = _grid(case, planform)
    load, receiving = grid.load_points[:, :2], grid.receiving_points[:, :2]
    if case.structure.method == "modal":
        data = modal_data(case)
        if memory_limit is not None:
            boxes = grid.area.size
            check_memory(
                [
                    spline_memory(data.points.shape[0], boxes),
                    aero_table_memory(data.frequency.size, boxes),
                ],
                memory_limit,
            )
        g_load, _ = plate_spline(data.points, load)
        g_recv, gx_recv = plate_spline(data.points, receiving)
        modes = BoxModes(
            data.deflection @ g_load.T, data.deflection @ g_recv.T, data.deflection @ gx_recv.T
        )
        gm, omega = data.generalized_mass, data.frequency
        labels, types = numbered_mode_labels(data.mode_type), data.mode_type
    elif case.wing is None:
        raise CaseError("wing", "beam modes need the [wing] table")
    else:
        beam = wing_modes(case)
        props_load = case.wing.evaluate(load[:, 1])
        props_recv = case.wing.evaluate(receiving[:, 1])
        mid = 0.5 * planform.root_chord + planform.root_leading_edge_x  # straight mid-chord
        w_l, t_l = interpolate_beam_shapes(beam, load[:, 1])
        w_r, t_r = interpolate_beam_shapes(beam, receiving[:, 1])
        z_l, _ = beam_surface(
            w_l, t_l, mid + props_load.elastic_axis * props_load.semi_chord, load[:, 0]
        )
        z_r, s_r = beam_surface(
            w_r, t_r, mid + props_recv.elastic_axis * props_recv.semi_chord, receiving[:, 0]
        )
        modes = BoxModes(z_l, z_r, s_r)
        gm, omega = beam.generalized_mass, beam.frequency
        labels, types = numbered_mode_labels(beam.mode_type), beam.mode_type
    return dlm_system(
        grid,
        modes,
        mass=np.diag(gm),
        stiffness=np.diag(gm * omega**2),
        density=case.flow.density,
        mach=case.flow.mach,
        reference_semi_chord=case.reference_semi_chord,
        structural_damping=case.solver.structural_damping or 0.0,
        dof_labels=labels,
        dof_types=types,
    )
