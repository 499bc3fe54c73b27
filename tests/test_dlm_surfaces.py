"""``[[aero.surfaces]]``: several lifting surfaces in a wing case, control surfaces with a
hinge degree of freedom.

References:

- a planform split into a wing and a rigid trailing-edge surface along box edges is the
  same lattice (the boxes in another order): Qhh and flutter speed equal to round-off;
- a hinge made stiff freezes the control: the flutter speed tends to the rigid control's
  at second order in 1 / f_hinge (the hinge mode's static deflection under the
  aerodynamic hinge moment scales with 1 / K);
- a full-span plain flap of 25 % chord on a wing of aspect ratio 40: the lift per flap
  angle over the lift per angle of attack tends to thin-airfoil theory's
  ``1 - (theta_h - sin theta_h) / pi`` with ``cos theta_h = 1 - 2 x_h / c``
  (Glauert, *The Elements of Aerofoil and Airscrew Theory*, 1926, ch. VIII), 0.6090;
- mass balance (Bisplinghoff, Ashley & Halfman, *Aeroelasticity*, 1955, sec. 6-5): a
  control whose centre of mass lies aft of its hinge flutters at a lower speed than a
  balanced one, and one balanced forward of it at a higher speed.
"""

from __future__ import annotations

import copy
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

from aeroflutter.aero.dlm import join_grids, vlm_aic
from aeroflutter.cases.library import builtin_toml
from aeroflutter.cases.surfaces import LiftingSurface, box_fractions
from aeroflutter.cases.wing import parse_wing_case
from aeroflutter.errors import CaseError
from aeroflutter.pipeline import build_system, run_case
from aeroflutter.pipeline.dlm_surfaces import hinge_box_motion, surface_grids

ROUND_OFF = 1e-10
HINGE = {"frequency": 1.0, "inertia": 0.02, "static_moment": 0.05}


def _planform_case() -> dict:
    doc = builtin_toml("uniform_beam.toml")
    doc["aero"] = {"model": "dlm", "chordwise_boxes": 8, "spanwise_boxes": 12}
    doc["aero"]["reference_semi_chord"] = 0.5
    doc["solver"] = {"method": "pk", "speed": {"min": 30.0, "max": 80.0, "count": 51}}
    return doc


def _surface(name: str, x: float, chord: float, boxes: int, **extra: object) -> dict:
    return {
        "name": name,
        "root_leading_edge": [x, 0.0, 0.0],
        "root_chord": chord,
        "tip_leading_edge": [x, 3.0, 0.0],
        "tip_chord": chord,
        "chordwise_boxes": boxes,
        "spanwise_boxes": 12,
        **extra,
    }


def _split_case(hinge: dict | None = None) -> dict:
    """The planform case as a wing (0 to 75 % chord) and an aileron behind it."""
    doc = _planform_case()
    aileron = _surface("aileron", 0.675, 0.225, 2)
    if hinge is not None:
        aileron["hinge"] = hinge
    doc["aero"] = {
        "model": "dlm",
        "reference_semi_chord": 0.5,
        "surfaces": [_surface("wing", 0.0, 0.675, 6), aileron],
    }
    return doc


def _parse(doc: dict):
    return parse_wing_case(doc, base_dir=Path("."))


def _flutter_speed(doc: dict) -> float:
    critical = run_case(_parse(doc)).result.critical
    assert critical is not None
    return critical.speed


def test_a_planform_split_along_box_edges_is_the_same_lattice():
    whole, split = build_system(_parse(_planform_case())), build_system(_parse(_split_case()))
    for k in (0.0, 0.3, 1.1):
        q_whole, q_split = whole.aero(k, 0.0), split.aero(k, 0.0)
        assert np.max(np.abs(q_split - q_whole)) <= ROUND_OFF * np.max(np.abs(q_whole))
    u_whole, u_split = _flutter_speed(_planform_case()), _flutter_speed(_split_case())
    assert abs(u_split - u_whole) <= ROUND_OFF * u_whole


def test_a_stiff_hinge_tends_to_the_rigid_control_at_second_order():
    rigid = _flutter_speed(_split_case())
    errors = [
        abs(_flutter_speed(_split_case({**HINGE, "frequency": f})) - rigid) / rigid
        for f in (40.0, 80.0, 160.0)
    ]
    rates = [a / b for a, b in zip(errors, errors[1:], strict=False)]
    assert all(3.5 <= r <= 4.5 for r in rates), rates  # 2^2 per doubling of f_hinge
    assert errors[-1] < 1e-4


def test_flap_effectiveness_tends_to_thin_airfoil_theory():
    theta = np.arccos(1.0 - 2.0 * 0.75)
    thin_airfoil = 1.0 - (theta - np.sin(theta)) / np.pi  # 0.6090
    ratios = []
    for boxes in (6, 12, 24):
        span = box_fractions(40, "cosine", tip=True)
        chord = box_fractions(boxes, "uniform", tip=False)
        wing = LiftingSurface("wing", (0, 0, 0), 0.75, (0, 20, 0), 0.75, chord, span)
        flap = LiftingSurface(
            "flap", (0.75, 0, 0), 0.25, (0.75, 20, 0), 0.25,
            box_fractions(boxes // 3, "uniform", tip=False), span,
        )  # fmt: skip
        wing_grid, flap_grid = surface_grids((wing, flap))
        grid = join_grids(wing_grid, flap_grid)
        d0 = vlm_aic(grid, 0.0)
        per_alpha = np.linalg.solve(d0, -np.ones(grid.n_boxes)) @ grid.area
        flap_slope = hinge_box_motion(flap, flap_grid)[2]
        normalwash = np.concatenate([np.zeros(wing_grid.n_boxes), flap_slope])
        ratios.append(np.linalg.solve(d0, normalwash) @ grid.area / per_alpha)
    errors = [thin_airfoil - r for r in ratios]
    assert all(e > 0.0 for e in errors)  # the lattice under-predicts, converging from below
    assert 1.7 <= errors[0] / errors[1] <= 2.6 and 1.7 <= errors[1] / errors[2] <= 2.6
    extrapolated = 2.0 * ratios[-1] - ratios[-2]  # first-order Richardson
    assert abs(extrapolated - thin_airfoil) <= 0.005 * thin_airfoil


def test_mass_balance_raises_the_control_surface_flutter_speed():
    speeds = [
        _flutter_speed(
            _split_case({**HINGE, "static_moment": s})
            | {"solver": {"method": "pk", "speed": {"min": 5.0, "max": 80.0, "count": 76}}}
        )
        for s in (-0.05, 0.0, 0.05)
    ]
    assert speeds[0] > speeds[1] > speeds[2]
    assert speeds[2] < 0.5 * _flutter_speed(_split_case())  # torsion-aileron, well below


def test_the_hinge_is_a_flap_degree_of_freedom_of_the_system():
    system = build_system(_parse(_split_case(HINGE)))
    assert system.dof_labels[-1] == "aileron hinge" and system.dof_types[-1] == "flap"
    m_hinge = HINGE["inertia"] * 3.0
    assert system.mass[-1, -1] == pytest.approx(m_hinge, rel=1e-12)
    assert system.stiffness[-1, -1] == pytest.approx(m_hinge * (2 * np.pi) ** 2, rel=1e-12)
    assert np.all(system.stiffness[-1, :-1] == 0.0)
    assert np.all(system.mass[-1, :-1] != 0.0)  # the static moment couples it


def test_the_builtin_aileron_case_flutters_with_torsion_below_the_clean_wing():
    doc = builtin_toml("uniform_beam_aileron.toml")
    analysis = run_case(_parse(doc))
    critical = analysis.result.critical
    assert critical is not None
    assert 5.0 < critical.frequency / (2 * np.pi) < 5.8  # beside torsion 1 (5.72 Hz)
    assert critical.speed < 0.5 * _flutter_speed(_split_case())


def _with(doc: dict, path: tuple, value: object) -> dict:
    doc = copy.deepcopy(doc)
    target = doc
    for key in path[:-1]:
        target = target[key]
    target[path[-1]] = value
    return doc


@pytest.mark.parametrize(
    ("change", "field", "message"),
    [
        (("aero", "planform"), "aero.surfaces", "not both"),
        (("aero", "model"), "aero.surfaces", 'model = "dlm"'),
        (("aero", "surfaces", 1, "name"), "aero.surfaces", "own name"),
        (("aero", "surfaces", 1, "tip_leading_edge"), "aero.surfaces.1.tip_leading_edge", "y or z"),
        (("aero", "surfaces", 1, "tip_leading_edge", 1), "aero.surfaces", "off the beam"),
        (("aero", "surfaces", 1, "hinge", "static_moment"), "static_moment", "too large"),
        (("aero", "surfaces", 1, "hinge", "frequency"), "aero.surfaces.1.hinge.frequency", "> 0"),
        (("aero", "surfaces", 1, "root_leading_edge"), "aero.surfaces", "overlap"),
    ],
)
def test_bad_surfaces_name_their_field(change, field, message):
    values = {
        "planform": {"root_chord": 0.9, "tip_chord": 0.9, "semi_span": 3.0},
        "model": "strip",
        "name": "wing",
        "tip_leading_edge": [0.675, 0.0, 0.0],
        1: 3.5,
        "static_moment": 5.0,
        "frequency": -1.0,
        "root_leading_edge": [0.3, 0.0, 0.0],
    }
    doc = _with(_split_case(HINGE), change, values[change[-1]])
    with pytest.raises(CaseError) as error:
        run_case(_parse(doc))
    assert field in error.value.field and message in str(error.value)


def test_modal_data_reach_a_surface_as_they_reach_the_planform():
    doc = builtin_toml("agard445_m0901.toml")
    base = Path(str(resources.files("aeroflutter.cases").joinpath("builtin")))
    p = doc["aero"].pop("planform")
    doc_surface = copy.deepcopy(doc)
    doc_surface["aero"]["surfaces"] = [
        {
            "name": "wing",
            "root_leading_edge": [p["root_leading_edge_x"], 0.0, 0.0],
            "root_chord": p["root_chord"],
            "tip_leading_edge": [p["tip_leading_edge_x"], p["semi_span"], 0.0],
            "tip_chord": p["tip_chord"],
            "chordwise_boxes": doc["aero"]["chordwise_boxes"],
            "spanwise_boxes": doc["aero"]["spanwise_boxes"],
        }
    ]
    doc["aero"]["planform"] = p
    whole = build_system(parse_wing_case(doc, base_dir=base))
    surface = build_system(parse_wing_case(doc_surface, base_dir=base))
    q_whole, q_surface = whole.aero(0.4, whole.mach), surface.aero(0.4, surface.mach)
    assert np.max(np.abs(q_surface - q_whole)) <= ROUND_OFF * np.max(np.abs(q_whole))
