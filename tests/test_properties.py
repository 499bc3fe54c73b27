"""Property tests over random typical sections that flutter (hypothesis)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from aeroflutter.aero.section_model import typical_section_system
from aeroflutter.cases.common import FlowTable, GridTable, SolverTable, solver_settings
from aeroflutter.cases.section import SectionCase
from aeroflutter.flutter import SOLVERS, solve
from aeroflutter.pipeline import run_case
from aeroflutter.records.json_record import analysis_to_json
from aeroflutter.structure.section import TypicalSection

# Random sections meet every numerical note a solver can give (an ambiguous branch match,
# no onset in range); the properties hold regardless, so the notes are not the subject.
pytestmark = pytest.mark.filterwarnings("ignore::aeroflutter.errors.AeroflutterWarning")

SCALING_TOL = 1e-6  # a change of units is exact up to the root finder's tolerance
K_PK_TOL = 0.01  # issue 2: k and p-k within 1 % at g = 0
K_GRID = np.geomspace(0.02, 3.0, 600)

SETTINGS = settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@st.composite
def sections(draw):
    a = draw(st.floats(-0.4, 0.2))
    x_alpha = draw(st.floats(0.05, 0.3))
    r2 = draw(st.floats(x_alpha**2 + 0.1, 0.8))
    mu = draw(st.floats(5.0, 100.0))
    ratio = draw(st.floats(0.2, 0.8))  # w_h / w_alpha
    b = draw(st.floats(0.2, 5.0))
    w_alpha = draw(st.floats(1.0, 100.0))
    return TypicalSection(b, a, x_alpha, r2, mu, ratio * w_alpha, w_alpha)


def _critical(section, **kw):
    r = solve(typical_section_system(section, **kw), K_GRID, method="k")
    return r.critical


@SETTINGS
@given(sections(), st.floats(0.1, 10.0), st.floats(0.1, 10.0))
def test_flutter_speed_scales_with_units(section, length, time):
    """b -> L b and w -> w / T scale the flutter speed by L / T exactly (nothing else changes)."""
    crit = _critical(section)
    assume(crit is not None)
    scaled = TypicalSection(
        section.semi_chord * length,
        section.elastic_axis,
        section.cg_offset,
        section.radius_of_gyration_sq,
        section.mass_ratio,
        section.omega_plunge / time,
        section.omega_pitch / time,
    )
    crit2 = _critical(scaled, density=7.3)
    assert crit2 is not None
    assert abs(crit2.speed - crit.speed * length / time) <= SCALING_TOL * crit2.speed
    assert abs(crit2.frequency - crit.frequency / time) <= SCALING_TOL * crit2.frequency


@SETTINGS
@given(sections())
def test_k_and_pk_agree(section):
    system = typical_section_system(section)
    crit = solve(system, K_GRID, method="k").critical
    assume(crit is not None)
    pk = solve(system, np.linspace(0.3 * crit.speed, 1.3 * crit.speed, 80), method="pk").critical
    assert pk is not None
    assert abs(pk.speed - crit.speed) <= K_PK_TOL * crit.speed


@SETTINGS
@given(sections(), st.sampled_from(sorted(SOLVERS)))
def test_output_is_finite_json(section, method):
    solver = SolverTable(method=method, reduced_frequency=GridTable(min=0.02, max=3.0, count=300))
    case = SectionCase("random", section, FlowTable(), solver_settings(solver))
    data = analysis_to_json(run_case(case))
    json.dumps(data, allow_nan=False)  # raises on NaN or infinity
