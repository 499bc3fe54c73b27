"""The thesis's chapter-4 beams (sec. 4.4.1 uniform, sec. 4.4.2 double tapered), rad/s.

Inputs: as reconstructed in docs/thesis-inputs.md (the thesis gives them only in figures).
"""

from __future__ import annotations

import numpy as np
import pytest

from aeroflutter.studies.beam_modes import (
    load_beam_case,
    load_thesis_modes,
    modal_comparison_rows,
)
from aeroflutter.studies.data import fill

# Acceptance (issue 3): beam-element frequencies within 0.3 % of docs/thesis-inputs.md.
THESIS_RTOL = 3e-3
# Our 10-segment lumped torsion of the tapered beam reproduces the thesis's 51.7801.
LUMPED_TAPERED_TORSION_RTOL = 1e-4
# Thesis polynomial coefficients are printed to 4-5 significant digits.
POLY_RTOL = 1e-3


@pytest.fixture(scope="module")
def rows():
    return modal_comparison_rows()


def test_sixteen_rows_with_notes(rows):
    assert len(rows) == 16
    assert all(fill(r.note, r.values).endswith(".") for r in rows)
    # every value a note quotes was computed
    assert all(v is not None for r in rows for k, v in r.values if "{" + k in r.note)
    assert {r.case for r in rows} == {"uniform beam", "double-tapered beam"}


@pytest.mark.parametrize("beam", ["uniform beam", "double-tapered beam"])
def test_thesis_sec_4_4_beam_element_frequencies(rows, beam):
    for r in rows:
        if r.case == beam and (
            "euler-bernoulli" in r.quantity.split(",")[1] or "timoshenko" in r.quantity
        ):
            assert abs(r.relative_difference) < THESIS_RTOL, r


def test_thesis_sec_4_4_2_lumped_torsion_reproduced(rows):
    (row,) = [
        r
        for r in rows
        if r.case == "double-tapered beam"
        and r.quantity.startswith("first torsion")
        and "lumped-mass" in r.quantity
    ]
    assert abs(row.thesis_relative_difference) < LUMPED_TAPERED_TORSION_RTOL


def test_thesis_sec_4_4_timoshenko_polynomials_reproduced():
    from dataclasses import replace

    from aeroflutter.structure import compute_modes, shape_polynomials

    data = load_thesis_modes()
    for beam in ("uniform", "tapered"):
        case = load_beam_case(beam)
        modes = compute_modes(case.wing, replace(case.structure, method="timoshenko"))
        ours = shape_polynomials(modes)
        np.testing.assert_allclose(
            ours[0], data[beam]["timoshenko"]["f_w"], rtol=POLY_RTOL, atol=2e-6
        )
    # tapered f_theta (the uniform one is the thesis's mislabelled second bending mode)
    np.testing.assert_allclose(
        np.abs(ours[1]), np.abs(data["tapered"]["timoshenko"]["f_theta"]), rtol=POLY_RTOL
    )
