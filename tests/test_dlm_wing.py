"""Doublet-lattice wings end to end: modal data or beam modes, splines, DLM, p-k.

The comparisons with the wind tunnel and with Nastran are in
``tests/validation/test_dlm_references.py``. SI units.
"""

from __future__ import annotations

from dataclasses import FrozenInstanceError, replace
from importlib import resources

import numpy as np
import pytest

from aeroflutter.aero.dlm import (
    DEFAULT_K_VALUES,
    DLMInputError,
    QhhTable,
    ReducedFrequencyTable,
)
from aeroflutter.cases.loader import parse_case
from aeroflutter.errors import CaseError
from aeroflutter.flutter import solve
from aeroflutter.pipeline import build_system, run_case
from aeroflutter.studies.thesis_wings import agard_case_data, beam_case_data, with_lattice

AGARD = str(resources.files("aeroflutter.cases").joinpath("builtin", "agard445"))
K_PK_TOL = 1e-6  # k and p-k solve the same neutral point


def test_agard_k_and_pk_agree():
    case = parse_case(agard_case_data(0.499, 0.42776, base=AGARD))
    system = build_system(case)
    u_pk = solve(system, np.linspace(100.0, 250.0, 31), method="pk").critical.speed
    u_k = solve(system, np.linspace(0.05, 1.0, 200), method="k").critical.speed
    assert abs(u_k - u_pk) <= K_PK_TOL * u_pk


@pytest.mark.parametrize("beam", ["uniform", "tapered"])
def test_doublet_lattice_above_strip_theory(beam, lattice_beam):
    """The thesis's conclusion: strip theory (no tip loss) is the conservative one."""
    strip = run_case(parse_case(beam_case_data(beam, "euler-bernoulli")), method="pk")
    assert lattice_beam(beam, (8, 24)).speed > strip.result.critical.speed


def test_lattice_refinement_changes_little(lattice_beam):
    coarse = lattice_beam("tapered", (6, 16)).speed
    fine = lattice_beam("tapered", (8, 24)).speed
    assert abs(fine - coarse) <= 0.02 * fine


def test_modal_case_without_planform_is_an_input_error():
    data = agard_case_data(0.499, 0.42776, base=AGARD)
    del data["aero"]["planform"]
    with pytest.raises(CaseError, match="planform"):
        build_system(parse_case(data))


def _small_dlm_beam():
    data = with_lattice(beam_case_data("uniform", "euler-bernoulli"), (2, 4))
    return parse_case(data)


def _with_aero(case, **changes):
    return replace(case, aero=replace(case.aero, **changes))


@pytest.mark.parametrize(
    ("field", "change"),
    [
        ("aero.chordwise_boxes", lambda case: _with_aero(case, chordwise_boxes=0)),
        ("aero.spanwise_boxes", lambda case: _with_aero(case, spanwise_boxes=-2)),
        ("flow.mach", lambda case: replace(case, flow=case.flow.model_copy(update={"mach": 1.2}))),
        (
            "aero.reference_semi_chord",
            lambda case: replace(case, reference_semi_chord=float("inf")),
        ),
    ],
)
def test_case_path_names_the_case_field(field, change):
    """The doublet lattice's ValueError becomes a CaseError naming the dotted case field.

    The case files' schema refuses these values first; the cases are altered after it so
    that the lattice itself meets them.
    """
    with pytest.raises(CaseError) as info:
        build_system(change(_small_dlm_beam()))
    assert info.value.field == field
    assert isinstance(info.value.__context__, DLMInputError)


def test_case_path_names_the_planform_field():
    case = parse_case(agard_case_data(0.499, 0.42776, base=AGARD))
    bad = _with_aero(case, planform=replace(case.aero.planform, tip_chord=-0.1))
    with pytest.raises(CaseError, match="must be a finite number > 0") as info:
        build_system(bad)
    assert info.value.field == "aero.planform.tip_chord"


def test_the_system_exposes_its_reduced_frequency_table():
    """Qhh is computed at the MKAERO1-like table's k (and at the extension's, on demand)."""
    system = build_system(_small_dlm_beam())
    aero = system.aero
    assert isinstance(aero, QhhTable)
    assert aero.table == ReducedFrequencyTable()
    assert aero.table.k == DEFAULT_K_VALUES and len(aero.table.k) == 25
    assert aero.table.k[0] == 0.0 and aero.table.k[-1] == pytest.approx(4.0, rel=1e-15)
    with pytest.raises(FrozenInstanceError):
        aero.table.k = (0.0, 1.0)  # type: ignore[misc]
    with pytest.raises(ValueError):
        aero.k[0] = 1.0
    # on the table's k, Q(k) is the computed Qhh itself
    np.testing.assert_allclose(system.aero_matrices(aero.k), aero.values, rtol=1e-12, atol=0)
    before = aero.table
    system.aero_matrices(np.array([6.0]))
    assert aero.table == before.extended_to(6.0)
    assert aero.table.k[: len(before.k)] == before.k
    assert aero.table.k[-1] == pytest.approx(before.extension_factor * 6.0, rel=1e-12)
    assert np.all(np.diff(np.log(aero.table.k[len(before.k) - 1 :])) <= np.log(1.25) + 1e-12)
    assert aero.values.shape == (len(aero.table.k), system.size, system.size)
