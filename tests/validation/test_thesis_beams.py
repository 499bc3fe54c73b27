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

# Acceptance (issue 3): beam-element frequencies within 0.3 % of docs/thesis-inputs.md.
THESIS_RTOL = 3e-3
# Our 10-segment lumped torsion of the tapered beam reproduces the thesis's 51.7801.
LUMPED_TAPERED_TORSION_RTOL = 1e-4
# Thesis polynomial coefficients are printed to 4-5 significant digits.
POLY_RTOL = 1e-3
MODES = ("bending", "torsion")


@pytest.fixture(scope="module")
def rows():
    return modal_comparison_rows()


def _row(rows, beam, method, mode):
    (row,) = [r for r in rows if (r.beam, r.method, r.mode) == (beam, method, mode)]
    return row


def test_one_row_per_beam_method_and_mode(rows):
    keys = [(r.beam, r.method, r.mode) for r in rows]
    methods = ("lumped-mass", "timoshenko", "euler-bernoulli", "nastran")
    expected = {(b, m, q) for b in ("uniform", "tapered") for m in methods for q in MODES}
    assert len(keys) == len(set(keys)) and set(keys) == expected
    # every value a note quotes was computed
    assert all(v is not None for r in rows for k, v in r.values if "{" + k in r.note)


@pytest.mark.parametrize("beam", ["uniform", "tapered"])
@pytest.mark.parametrize("method", ["euler-bernoulli", "timoshenko"])
@pytest.mark.parametrize("mode", MODES)
def test_thesis_sec_4_4_beam_element_frequencies(rows, beam, method, mode):
    assert abs(_row(rows, beam, method, mode).relative_difference) < THESIS_RTOL


def test_thesis_sec_4_4_2_lumped_torsion_reproduced(rows):
    row = _row(rows, "tapered", "lumped-mass", "torsion")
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
