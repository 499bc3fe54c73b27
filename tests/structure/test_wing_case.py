"""Wing case files: parsing, defaults, tables, and the clear-error treatment of bad input."""

from __future__ import annotations

import copy
import tomllib
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

from aeroflutter.cases.wing import parse_wing_case
from aeroflutter.errors import CaseError
from aeroflutter.pipeline import wing_modes

BASE = {
    "kind": "wing",
    "name": "test wing",
    "wing": {
        "semi_span": 4.0,
        "elastic_axis": 0.0,
        "cg_offset": 0.0,
        "properties": {
            "chord": 1.0,
            "mass_per_length": 12.0,
            "inertia_per_length": 0.9,
            "bending_stiffness": 2.0e5,
            "torsional_stiffness": 3.0e4,
        },
    },
    "structure": {
        "method": "euler-bernoulli",
        "elements": 50,
        "bending_modes": 2,
        "torsion_modes": 1,
    },
}
MATERIAL = {
    "kind": "wing",
    "name": "plate",
    "wing": {
        "semi_span": 3.0,
        "material": {"youngs_modulus": 70e9, "poisson_ratio": 0.35, "density": 2700.0},
        "root": {"chord": 1.0, "thickness": 0.01},
        "tip": {"chord": 0.5, "thickness": 0.005},
    },
}


def parse(doc):
    return parse_wing_case(doc, base_dir=Path("."))


def edit(doc, path, value):
    out = copy.deepcopy(doc)
    *head, last = path.split(".")
    node = out
    for key in head:
        node = node.setdefault(key, {})
    if value is None:
        node.pop(last, None)
    else:
        node[last] = value
    return out


def test_builtin_beams_parse_and_solve():
    for name in ("uniform_beam.toml", "tapered_beam.toml"):
        res = resources.files("aeroflutter.cases").joinpath("builtin", name)
        case = parse_wing_case(tomllib.loads(res.read_text()), base_dir=Path("."))
        assert case.structure.method == "euler-bernoulli" and case.structure.elements == 200
        assert case.flow.density == 1.225 and case.aero.model == "strip"
        modes = wing_modes(case)
        assert modes.family == ("bending", "torsion")


def test_defaults_and_integer_numbers():
    doc = edit(BASE, "structure", None)
    doc = edit(doc, "wing.semi_span", 4)  # TOML integer accepted
    case = parse(doc)
    assert case.structure.method == "euler-bernoulli" and case.structure.elements == 200
    assert (case.structure.bending_modes, case.structure.torsion_modes) == (1, 1)
    lumped = parse(edit(BASE, "structure", {"method": "lumped-mass"}))
    assert lumped.structure.elements == 10


def test_tables_interpolate_linearly():
    doc = edit(
        BASE,
        "wing.properties.bending_stiffness",
        {"stations": [0.0, 0.5, 1.0], "values": [3.0e5, 2.0e5, 1.0e5]},
    )
    case = parse(doc)
    p = case.wing.evaluate(np.array([0.0, 1.0, 3.0, 4.0]))
    np.testing.assert_allclose(p.bending_stiffness, [3.0e5, 2.5e5, 1.5e5, 1.0e5])
    assert not case.wing.is_uniform


def test_material_sections_follow_eq_3_67_3_68():
    case = parse(MATERIAL)
    p = case.wing.evaluate(np.array([0.0]))
    e, nu, c, h = 70e9, 0.35, 1.0, 0.01
    np.testing.assert_allclose(p.bending_stiffness, e * c * h**3 / 12)  # beam form
    np.testing.assert_allclose(
        p.torsional_stiffness, e / (2 * (1 + nu)) * c * h**3 / 3 * (1 - 0.6 * h / c)
    )
    np.testing.assert_allclose(p.inertia_per_length, 2700 * c * h * (c**2 + h**2) / 12)
    plate = parse(edit(MATERIAL, "wing.section_model", "plate"))
    np.testing.assert_allclose(
        plate.wing.evaluate(np.array([0.0])).bending_stiffness, e * c * h**3 / (12 * (1 - nu**2))
    )  # thesis eq. (3.67)


@pytest.mark.parametrize(
    ("path", "value", "field", "words"),
    [
        ("wing.properties.bending_stiffness", -2.0e5, "wing.properties.bending_stiffness", "> 0"),
        ("wing.properties.torsional_stiffness", 0.0, "wing.properties.torsional_stiffness", "> 0"),
        ("wing.properties.mass_per_length", -1.0, "wing.properties.mass_per_length", "> 0"),
        (
            "wing.properties.chord",
            {"stations": [0.0, 0.7, 0.5, 1.0], "values": [1, 1, 1, 1.0]},
            "wing.properties.chord",
            "increase strictly",
        ),
        (
            "wing.properties.chord",
            {"stations": [0.0, 0.5], "values": [1, 1.0]},
            "wing.properties.chord",
            "0.0 (root) to 1.0 (tip)",
        ),
        (
            "wing.properties.chord",
            {"stations": [0.0, 1.0], "values": [1.0]},
            "wing.properties.chord",
            "one value per station",
        ),
        (
            "wing.properties.bending_stiffness",
            {"stations": [0.0, 1.0], "values": [1.0, -1.0]},
            "wing.properties.bending_stiffness.values",
            "> 0",
        ),
        ("structure.elements", 0, "structure.elements", ">= 1"),
        ("structure.method", "fem", "structure.method", "euler-bernoulli"),
        ("structure.bending_modes", 0, None, None),
        ("wing.elastic_axis", 1.5, "wing.elastic_axis", "<= 1"),
        ("wing.cg_offset", 1.2, "wing.cg_offset", "CG on the chord"),
        ("wing.semi_span", 0.0, "wing.semi_span", "> 0"),
        ("wing.properties.stiffness", 1.0, "wing.properties.stiffness", "unknown key"),
        ("structure.modes_file", "modes.csv", "structure.modes_file", "modal"),
    ],
)
def test_bad_input_names_field_and_range(path, value, field, words):
    doc = edit(BASE, path, value)
    if field is None:  # 0 bending + 0 torsion
        doc = edit(doc, "structure.torsion_modes", 0)
        field, words = "structure.bending_modes", ">= 1"
    with pytest.raises(CaseError) as err:
        parse(doc)
    assert err.value.field == field
    assert words in err.value.message


@pytest.mark.parametrize(
    ("path", "value", "field", "words"),
    [
        ("wing.tip.thickness", 0.6, "wing.tip.thickness", "must not exceed the tip chord"),
        ("wing.root.thickness", 2.0, "wing.root.thickness", "must not exceed the root chord"),
        ("wing.material.youngs_modulus", -70e9, "wing.material.youngs_modulus", "> 0"),
        ("wing.material.density", 0.0, "wing.material.density", "> 0"),
        ("wing.material.poisson_ratio", None, "wing.material.poisson_ratio", "shear_modulus"),
        ("wing.tip", None, "wing.tip", "required key is missing"),
        ("wing.properties", BASE["wing"]["properties"], "wing.", "either"),
    ],
)
def test_bad_material_input(path, value, field, words):
    with pytest.raises(CaseError) as err:
        parse(edit(MATERIAL, path, value))
    assert err.value.field.startswith(field)
    assert words in str(err.value)


def test_inertia_about_cg_must_be_positive():
    doc = edit(BASE, "wing.cg_offset", 0.6)
    doc = edit(doc, "wing.properties.inertia_per_length", 0.2)  # < m (x_a b)^2 = 1.08
    with pytest.raises(CaseError, match="inertia about the CG"):
        parse(doc)


def test_modal_method_validates_files(tmp_path):
    doc = {
        "kind": "wing",
        "name": "modal",
        "structure": {"method": "modal", "modes_file": "modes.csv", "shapes_file": "shapes.csv"},
        "aero": {
            "model": "dlm",
            "planform": {
                "root_chord": 0.5578,
                "tip_chord": 0.3682,
                "semi_span": 0.762,
                "tip_leading_edge_x": 0.8094,
            },
        },
    }
    with pytest.raises(CaseError, match="file not found") as err:
        parse_wing_case(doc, base_dir=tmp_path)
    assert err.value.field == "structure.modes_file"
    (tmp_path / "modes.csv").write_text("mode,frequency_hz,generalized_mass\n")
    (tmp_path / "shapes.csv").write_text("point,x_m,y_m,phi_1\n")
    case = parse_wing_case(doc, base_dir=tmp_path)
    assert case.wing is None and case.structure.modes_file == tmp_path / "modes.csv"
    assert case.aero.planform.tip_chord == 0.3682
    with pytest.raises(CaseError) as err:
        wing_modes(case)
    assert err.value.field == "wing"


def test_too_many_modes_for_lumped_model():
    doc = edit(BASE, "structure", {"method": "lumped-mass", "elements": 3, "bending_modes": 5})
    with pytest.raises(CaseError) as err:
        wing_modes(parse(doc))
    assert err.value.field == "structure.bending_modes"


def test_analytic_needs_uniform_wing():
    doc = edit(BASE, "structure.method", "analytic")
    doc = edit(doc, "wing.properties.chord", {"stations": [0.0, 1.0], "values": [1.0, 0.5]})
    with pytest.raises(CaseError) as err:
        wing_modes(parse(doc))
    assert err.value.field == "structure.method"
