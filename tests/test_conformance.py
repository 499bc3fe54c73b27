"""Conformance: every solver on every producer and every built-in case gives one answer.

The k-method, the p-k method and the determinant method solve the same neutral-stability
problem: at a zero-damping crossing, p-k's root is ``p = i omega`` and its equation is the
k-method's and the determinant's. So with no viscous damping their flutter speeds must
agree (tolerance 0.5 %, the issue's; they agree to about 1e-9 once refined). Where they
should not agree the test says why.

The methods are the registry's (:data:`aeroflutter.flutter.SOLVERS`), each on the grid
type it declares. The producers are the two sections and every aerodynamic model on every
modal method (:data:`aeroflutter.structure.METHODS` and modal data), so a new solver, a
new modal method or a new aerodynamic model is covered without editing this file.
"""

from __future__ import annotations

import tomllib
import warnings
from pathlib import Path
from typing import get_args, get_type_hints

import numpy as np
import pytest

from aeroflutter.cases.loader import load_case, parse_case
from aeroflutter.cases.wing import AeroOptions
from aeroflutter.errors import AeroflutterWarning
from aeroflutter.flutter import SOLVERS, GeneralizedSystem, KGrid, SpeedGrid, solve
from aeroflutter.pipeline import run_case
from aeroflutter.structure import METHODS as MODAL_METHODS
from aeroflutter.structure.solve import Method
from aeroflutter.studies.thesis_wings import beam_case_data, with_lattice

BUILTIN = Path(__file__).resolve().parents[1] / "src" / "aeroflutter" / "cases" / "builtin"
AGREEMENT = 0.005  # relative, in flutter speed
AERO_MODELS = get_args(get_type_hints(AeroOptions)["model"])  # "strip", "dlm"
STRUCTURE_METHODS = get_args(Method)  # the computed modal methods and "modal" (data files)

# Coarse producers, so that the whole matrix adds a few seconds: beam elements (FE
# elements, the thesis's 10 lumped-mass segments, analytic sampling intervals), lattice
# boxes (chordwise, spanwise) and sweep points. Agreement between the methods does not
# need converged modes, only the same system.
COARSE_ELEMENTS = 10
COARSE_BOXES = (4, 8)
COARSE_SWEEP = {"k": 150, "speed": 60}


def _runnable_builtins() -> list[str]:
    names = []
    for path in sorted(BUILTIN.glob("*.toml")):
        if "kind" in tomllib.loads(path.read_text(encoding="utf-8")):
            names.append(path.stem)
    return names


def _coarse_beam_case(aero: str, method: str):
    """A chapter-4 beam with modes by ``method`` and aerodynamics by ``aero``, coarse.

    The double-tapered beam (non-uniform properties), except for the analytic modes of
    thesis eq. (3.71), which exist for a uniform wing only: the uniform beam.
    """
    beam = "uniform" if method == "analytic" else "tapered"
    data = beam_case_data(beam, method)
    if aero != "strip":
        data = with_lattice(data, COARSE_BOXES)
    data["name"] = f"{data['name']}, {aero}"
    data["structure"]["elements"] = COARSE_ELEMENTS
    data["solver"]["reduced_frequency"]["count"] = COARSE_SWEEP["k"]
    data["solver"]["speed"]["count"] = COARSE_SWEEP["speed"]
    return parse_case(data)


CASES = {name: (lambda n=name: load_case(BUILTIN / f"{n}.toml")) for name in _runnable_builtins()}
for _aero in AERO_MODELS:
    for _method in MODAL_METHODS:
        CASES[f"{_aero}_on_{_method}"] = lambda a=_aero, m=_method: _coarse_beam_case(a, m)


def _producer(case) -> str:
    if hasattr(case, "section"):
        return "3-DOF section" if case.section.flap else "2-DOF section"
    return f"{case.aero.model} on {case.structure.method}"


def test_every_producer_is_covered():
    """2-DOF and 3-DOF sections, and every aerodynamic model on every modal method.

    Strip theory needs the ``[wing]`` beam's sections, which modal data do not have, so
    modal data (the AGARD 445.6 wing) go on the doublet lattice only.
    """
    expected = {"2-DOF section", "3-DOF section"} | {
        f"{aero} on {method}"
        for aero in AERO_MODELS
        for method in STRUCTURE_METHODS
        if (aero, method) != ("strip", "modal")
    }
    assert set(MODAL_METHODS) < set(STRUCTURE_METHODS)
    assert {_producer(make()) for make in CASES.values()} == expected


@pytest.mark.parametrize("name", sorted(CASES))
def test_every_solver_agrees(name):
    case = CASES[name]()
    speeds = {}
    for method, spec in SOLVERS.items():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", AeroflutterWarning)
            result = run_case(case, method=method).result
        assert result.method == method and isinstance(result.grid, spec.grid_type)
        assert result.critical is not None, f"{name}: {method} found no flutter"
        speeds[method] = result.critical.speed
    assert max(speeds.values()) - min(speeds.values()) <= AGREEMENT * min(speeds.values()), (
        name,
        speeds,
    )


def _grid(spec, k: tuple[float, float, int], speed: tuple[float, float, int]):
    """The method's own grid type over the k range or the speed range."""
    return spec.grid_type.linspace(*(k if spec.grid_type is KGrid else speed))


def test_viscous_damping_only_where_the_motion_is_not_harmonic(fung_system):
    """The methods that sweep the reduced frequency (k and determinant) divide out the
    harmonic motion with artificial structural damping; a viscous B term has no place
    there, so they refuse it, while those that sweep the speed (p-k) solve it, and B > 0
    raises the flutter speed."""
    damped = GeneralizedSystem(
        mass=fung_system.mass,
        damping=0.02 * np.sqrt(fung_system.mass * fung_system.stiffness),
        stiffness=fung_system.stiffness,
        aero=fung_system.aero,
        reference_semi_chord=fung_system.reference_semi_chord,
        density=fung_system.density,
        dof_labels=fung_system.dof_labels,
    )
    assert {spec.grid_type for spec in SOLVERS.values()} == {KGrid, SpeedGrid}
    for spec in SOLVERS.values():
        grid = _grid(spec, (0.05, 1.0, 100), (50.0, 400.0, 141))
        if spec.grid_type is KGrid:
            with pytest.raises(ValueError, match="viscous damping"):
                solve(damped, grid, method=spec)
            continue
        free = solve(fung_system, grid, method=spec).critical
        viscous = solve(damped, grid, method=spec).critical
        assert free is not None and viscous is not None, spec.name
        assert viscous.speed > free.speed, spec.name


def test_negative_structural_damping_is_refused(fung_system):
    """g < 0 makes the structure unstable without air: no method can give a flutter speed."""
    with pytest.raises(ValueError, match=r"structural_damping must be in \[0, 1\]"):
        GeneralizedSystem(
            mass=fung_system.mass,
            damping=fung_system.damping,
            stiffness=fung_system.stiffness,
            aero=fung_system.aero,
            reference_semi_chord=fung_system.reference_semi_chord,
            density=fung_system.density,
            structural_damping=-0.03,
        )


# Sections near divergence where the p-k equation has a third root family: the bending
# branch turns into a real root, while an oscillatory family born beside it flutters.
# Nastran's semantics (mode j = j-th root by frequency) follow only two families; the
# onsets on the third (k-method and determinant: 7.181986 and 4.733233) were missed by
# p-k, which reported 7.314 and 5.322, until the missed families were added.
THIRD_FAMILY = [
    ((0.355473, 0.428522, 0.287872, 132.4816, 0.349203, 1.871910), 7.181986),
    ((0.438005, 0.414289, 0.227811, 96.43028, 0.540415, 1.729434), 4.733233),
]


@pytest.mark.parametrize(("parameters", "speed"), THIRD_FAMILY)
def test_pk_finds_onsets_on_a_family_no_mode_follows(parameters, speed):
    from aeroflutter.aero.section_model import typical_section_system
    from aeroflutter.structure.section import TypicalSection

    system = typical_section_system(TypicalSection(1.0, *parameters))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AeroflutterWarning)
        k = solve(system, np.geomspace(0.01, 2.0, 500), method="k").critical
        det = solve(system, np.geomspace(0.01, 2.0, 500), method="determinant").critical
        for grid in (np.linspace(1.0, 12.0, 100), np.linspace(2.0, 9.0, 30)):
            pk = solve(system, grid, method="pk")
            assert pk.critical is not None
            assert abs(pk.critical.speed - k.speed) <= 1e-6 * k.speed
            assert any("root family" in w for w in pk.warnings)
    assert abs(k.speed - speed) <= 1e-5 * speed and abs(det.speed - speed) <= 1e-5 * speed
