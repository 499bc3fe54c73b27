"""The doublet lattice against measured and published flutter points.

References, read from the built-in data files with their sources:

- AGARD 445.6 weakened wing, wind-tunnel flutter points (Yates, AGARD R-765, 1988;
  ``agard445/flutter_experiment.csv``), on Yates' calculated modes;
- the thesis's MSC Nastran doublet-lattice p-k results for its chapter-4 beams
  (``thesis_chapter4_nastran.toml``, its figures 4.35 and 4.51), and the Nastran modal
  frequencies of the uniform beam (``thesis_chapter4_modes.toml``).

Any solver or lattice warning fails these runs (the test configuration turns
``AeroflutterWarning`` into an error), so no reference comparison hides one.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from aeroflutter.cases.loader import parse_case
from aeroflutter.pipeline import build_system, run_case, solve_system, wing_modes
from aeroflutter.studies.references import builtin_csv, builtin_path, builtin_toml, nastran_pk
from aeroflutter.studies.thesis_wings import agard_case_data, beam_case_data, with_lattice

# Linear potential flow on Yates' calculated modes: a few per cent is the accuracy that
# doublet-lattice analyses of this wing reach below the transonic dip.
AGARD_SPEED_TOL = 0.03
NASTRAN_TAPERED_TOL = 0.02  # the same method (DLM + p-k) on a similar structural model
# The uniform beam on 8 x 24 boxes gives -6.78 % against Nastran (measured; -5.94 % on
# 12 x 36, in the report); the band keeps the comparison honest both ways: a change that
# moves it by 0.5 % fails.
NASTRAN_UNIFORM_BAND = (-0.073, -0.063)
AGARD_EXPERIMENT = builtin_csv("agard445/flutter_experiment.csv")


def _agard_point(mach: float) -> np.void:
    (row,) = AGARD_EXPERIMENT[np.isclose(AGARD_EXPERIMENT["mach"], mach)]
    return row


@pytest.mark.parametrize("mach", [0.499, 0.901])
def test_agard_flutter_speed_against_wind_tunnel(mach):
    point = _agard_point(mach)
    data = agard_case_data(mach, float(point["density_kg_m3"]), base=str(builtin_path("agard445")))
    result = run_case(parse_case(data), method="pk").result
    measured = float(point["flutter_speed_m_s"])
    assert result.critical is not None
    assert abs(result.critical.speed - measured) <= AGARD_SPEED_TOL * measured


def test_tapered_beam_matches_the_thesis_nastran_result(lattice_beam):
    nastran = nastran_pk("tapered")["speed"]
    crit = lattice_beam("tapered", (8, 24))
    assert abs(crit.speed - nastran) <= NASTRAN_TAPERED_TOL * nastran


@pytest.fixture(scope="module")
def uniform_speed(lattice_beam) -> float:
    return lattice_beam("uniform", (8, 24)).speed


def test_uniform_beam_against_the_thesis_nastran_result(uniform_speed):
    """The uniform beam comes out 6 to 7 % below Nastran's 60.2 m/s (the tapered one within
    0.1 % on 12 x 36 boxes); the band pins the measured difference."""
    nastran = nastran_pk("uniform")["speed"]
    low, high = NASTRAN_UNIFORM_BAND
    assert low <= (uniform_speed - nastran) / nastran <= high


def test_nastran_modal_frequencies_do_not_explain_the_uniform_gap(uniform_speed):
    """Nastran's TET10 modes of the uniform beam are 3 % stiffer in bending and 0.8 %
    softer in torsion than our beam elements. Given those frequencies (our shapes and
    generalized masses), the flutter speed moves further from Nastran's, not closer: the
    gap lies in what the thesis does not print (mode shapes, spline, aerodynamic grid)."""
    nastran = nastran_pk("uniform")["speed"]
    modes = builtin_toml("thesis_chapter4_modes.toml")["uniform"]["nastran"]
    data = with_lattice(beam_case_data("uniform", "euler-bernoulli"), (8, 24))
    case = parse_case(data)
    frequency = np.array([modes["bending"], modes["torsion"]])
    system = build_system(case, modes=dataclasses.replace(wing_modes(case), frequency=frequency))
    with_nastran_modes = solve_system(case, system, "pk").critical.speed
    assert abs(with_nastran_modes - nastran) > abs(uniform_speed - nastran)
