"""Thesis chapter 2 (section 2.8): the Fung 2-DOF case and the 3-DOF airfoil-flap case.

Units: ft, slug, s for Fung (Y. C. Fung, *An Introduction to the Theory of
Aeroelasticity*, 1955); the 3-DOF case is dimensionless (U / (b w_h), thesis ref. [16]).
The published and the thesis's own values are read from the built-in data file
``references_chapter2.toml``, where their sources are given.
"""

from __future__ import annotations

import numpy as np
import pytest
from tests.conftest import FUNG_DENSITY, flap_section, fung_section

from aeroflutter.aero.section_model import typical_section_system
from aeroflutter.flutter import SOLVERS, KGrid, solve
from aeroflutter.flutter.divergence import divergence_speed
from aeroflutter.structure.section import TypicalSection
from aeroflutter.studies.references import builtin_toml

REFERENCES = builtin_toml("references_chapter2.toml")
FUNG, FLAP = REFERENCES["fung_2dof"], REFERENCES["flap_3dof"]

REFERENCE_TOL = 0.01  # issue 2: each method within 1 % of the published value
AGREEMENT_TOL = 0.005  # issue 2: the three methods within 0.5 % of each other
DIVERGENCE_TOL = 0.005  # issue 2: divergence within 0.5 % of the closed form
THESIS_TOL = 0.002  # the thesis's own values, read from plots / a k grid (see report)

K_GRID = np.linspace(0.01, 2.0, 2000)


def _grid(method, speeds):
    """The method's grid by the type it sweeps (:attr:`SolverSpec.grid_type`)."""
    spec = SOLVERS[method]
    return spec.grid_type(K_GRID if spec.grid_type is KGrid else speeds)


@pytest.mark.parametrize("method", sorted(SOLVERS))
def test_fung_flutter_speed(fung_system, method):
    r = solve(fung_system, _grid(method, np.linspace(50.0, 400.0, 200)), method=method)
    assert r.critical is not None
    published, thesis = FUNG["reference"], FUNG["thesis_determinant"]
    assert abs(r.critical.speed - published) <= REFERENCE_TOL * published
    assert abs(r.critical.speed - thesis) <= THESIS_TOL * thesis


def test_fung_methods_agree(fung_system):
    speeds = [
        solve(fung_system, _grid(m, np.linspace(50.0, 400.0, 200)), method=m).critical.speed
        for m in SOLVERS
    ]
    assert (max(speeds) - min(speeds)) / min(speeds) < AGREEMENT_TOL


@pytest.mark.parametrize("method", sorted(SOLVERS))
def test_three_dof_speed_index(flap_system, method):
    r = solve(flap_system, _grid(method, np.linspace(1.0, 12.0, 200)), method=method)
    section = flap_section()
    index = r.critical.speed / (section.semi_chord * section.omega_plunge)  # U / (b w_h)
    published, thesis = FLAP["reference"], FLAP["thesis_k"]
    assert abs(index - published) <= REFERENCE_TOL * published
    assert abs(index - thesis) <= THESIS_TOL * thesis


@pytest.mark.parametrize("a", [-0.45, -0.2, 0.0, 0.3])
@pytest.mark.parametrize("r2", [0.25, 0.6222])
def test_divergence_closed_form(a, r2):
    s = TypicalSection(2.0, a, 0.1, r2, 25.0, 1.0, 3.0)
    closed = s.semi_chord * s.omega_pitch * np.sqrt(r2) * np.sqrt(s.mass_ratio / (1 + 2 * a))
    u_d = divergence_speed(typical_section_system(s))
    assert abs(u_d - closed) <= DIVERGENCE_TOL * closed


def test_no_divergence_when_axis_ahead_of_quarter_chord():
    s = TypicalSection(1.0, -0.6, 0.0, 0.25, 20.0, 1.0, 2.0)
    assert divergence_speed(typical_section_system(s)) is None


@pytest.mark.parametrize("variant", ["jones", "one-pole"])
def test_approximate_theodorsen_close_to_exact(variant):
    """Jones' C(k) stays within 1 % of the exact flutter speed; the one-pole form within 3 %."""
    exact = solve(typical_section_system(fung_section(), density=FUNG_DENSITY), K_GRID).critical
    approx = solve(
        typical_section_system(fung_section(), density=FUNG_DENSITY, theodorsen=variant), K_GRID
    ).critical
    tol = 0.01 if variant == "jones" else 0.03
    assert abs(approx.speed - exact.speed) <= tol * exact.speed


def test_structural_damping_same_neutral_point_in_every_method():
    """With g = 0.03 all methods solve (-w^2 M + (1 + ig) K - q Q) q = 0 at p = i w."""
    from dataclasses import replace

    damped = replace(fung_section(), structural_damping=0.03)
    system = typical_section_system(damped, density=FUNG_DENSITY)
    speeds = [
        solve(system, _grid(m, np.linspace(50.0, 400.0, 200)), method=m).critical.speed
        for m in SOLVERS
    ]
    assert (max(speeds) - min(speeds)) / min(speeds) < 1e-6
    undamped = solve(typical_section_system(fung_section(), density=FUNG_DENSITY), K_GRID)
    assert min(speeds) > undamped.critical.speed  # structural damping delays flutter
