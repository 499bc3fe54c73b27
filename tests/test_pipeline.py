"""The assembly layer: case settings reach the method's options, given modes replace the
computed ones, a planform beside a beam must span it."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from aeroflutter.cases.loader import parse_case
from aeroflutter.errors import CaseError
from aeroflutter.flutter import SOLVERS, DeterminantOptions, KOptions, PKOptions
from aeroflutter.pipeline import build_system, solve_system, wing_modes
from aeroflutter.pipeline.run import solver_options
from aeroflutter.studies.references import builtin_case, builtin_toml
from aeroflutter.studies.thesis_wings import beam_case_data, with_lattice


def test_case_iteration_settings_reach_the_options_that_have_them():
    data = builtin_toml("fung_2dof.toml")
    data["solver"] = {**data["solver"], "tolerance": 1e-6, "max_iterations": 17}
    settings = parse_case(data).solver
    assert solver_options(SOLVERS["pk"], settings) == PKOptions(tolerance=1e-6, max_iterations=17)
    assert solver_options(SOLVERS["k"], settings) == KOptions()  # no such fields
    assert solver_options(SOLVERS["determinant"], settings) == DeterminantOptions()


def test_given_modes_replace_the_computed_ones():
    """The same shapes at other frequencies give another system; the computed modes, the
    case's own system."""
    case = builtin_case("uniform_beam")
    modes = wing_modes(case)
    own = build_system(case)
    stiffer = build_system(case, modes=dataclasses.replace(modes, frequency=2.0 * modes.frequency))
    np.testing.assert_allclose(stiffer.natural_frequencies, 2.0 * own.natural_frequencies)
    np.testing.assert_allclose(build_system(case, modes=modes).stiffness, own.stiffness)
    speed = solve_system(case, own, "pk").critical.speed
    assert solve_system(case, stiffer, "pk").critical.speed > speed


def test_a_planform_beside_a_beam_must_span_it():
    data = with_lattice(beam_case_data("tapered", "euler-bernoulli"), (4, 8))
    data["aero"]["planform"] = {"root_chord": 1.0, "tip_chord": 0.5, "semi_span": 6.0}
    with pytest.raises(CaseError) as info:
        parse_case(data)
    assert info.value.field == "aero.planform.semi_span"
    assert "3.0" in str(info.value)


def test_one_b_ref_whatever_the_aerodynamic_model():
    """Strip theory and the doublet lattice refer k to the same b_ref: the semi-chord at
    75 % of the semi-span when a case gives none (0.3125 m on the tapered beam)."""
    strip = beam_case_data("tapered", "euler-bernoulli")
    lattice = with_lattice(beam_case_data("tapered", "euler-bernoulli"), (4, 8))
    for data in (strip, lattice):
        del data["aero"]["reference_semi_chord"]
    b_strip = parse_case(strip).reference_semi_chord
    b_lattice = parse_case(lattice).reference_semi_chord
    root, tip = 1.0, 0.5  # the tapered beam's chords
    assert b_strip == b_lattice == pytest.approx(0.5 * (root + 0.75 * (tip - root)))


def test_pk_reports_its_converged_pairs_to_a_progress_callback(fung_system):
    """The p-k sweep calls ``PKOptions.progress`` with the pairs that converge in each
    iteration (a progress bar's update; the solver writes nothing), and the callback
    does not change the answer."""
    from aeroflutter.flutter import SpeedGrid, solve

    grid = SpeedGrid.linspace(50.0, 400.0, 71)
    seen: list[int] = []
    with_bar = solve(fung_system, grid, method="pk", options=PKOptions(progress=seen.append))
    plain = solve(fung_system, grid, method="pk")
    assert sum(seen) == grid.size * fung_system.size
    assert with_bar.critical.speed == plain.critical.speed
    assert PKOptions(progress=seen.append) == PKOptions()
