"""The reproduce plan, the built-in references loader and the studies' plain results."""

from __future__ import annotations

import pickle
from dataclasses import fields

import pytest

from aeroflutter.flutter.registry import method_names
from aeroflutter.studies.chapter2 import SectionStudy
from aeroflutter.studies.data import StudyResult, fill
from aeroflutter.studies.dlm import AgardStudy
from aeroflutter.studies.plan import STUDIES, load_plan, run_study
from aeroflutter.studies.references import (
    agard_planform,
    builtin_csv,
    builtin_path,
    builtin_toml,
    nastran_pk,
)
from aeroflutter.studies.thesis_wings import CHAPTER4_BEAMS, NASTRAN_PK


def test_plan_loads_and_names_only_existing_cases():
    plan = load_plan()
    assert plan.title and len(plan.studies) == 9
    assert {type(s) for s in plan.studies} == {cls for cls, _ in STUDIES.values()}
    solvers = set(method_names())
    for spec in plan.studies:
        if isinstance(spec, SectionStudy):
            assert builtin_path(f"{spec.case}.toml").is_file()
            assert spec.case in builtin_toml("references_chapter2.toml")
            assert set(spec.methods) <= solvers and set(spec.plots) <= set(spec.methods)
        for beam in (getattr(spec, "beam", None), *getattr(spec, "beams", ())):
            assert beam is None or beam in CHAPTER4_BEAMS
        if hasattr(spec, "solvers"):
            assert set(spec.solvers) <= solvers


def test_plan_rejects_unknown_keys(monkeypatch):
    from aeroflutter.studies import plan

    monkeypatch.setattr(
        plan, "builtin_toml", lambda name: {"title": "t", "study": [{"study": "agard", "x": 1}]}
    )
    with pytest.raises(ValueError, match="unknown keys"):
        plan.load_plan()


def test_references_come_from_the_data_files():
    nastran = builtin_toml("thesis_chapter4_nastran.toml")
    for beam in CHAPTER4_BEAMS:
        assert nastran_pk(beam) == nastran[beam]["flutter"] == NASTRAN_PK[beam]
    assert nastran_pk("tapered") == {"speed": 53.7, "frequency_hz": 6.0}
    planform = agard_planform()
    assert planform["semi_span"] == 0.762 and planform["tip_leading_edge_x"] == 0.809396
    assert builtin_csv("agard445/flutter_experiment.csv")["mach"][0] == 0.499
    with pytest.raises(FileNotFoundError):
        builtin_path("no_such_file.toml")


def test_fill_formats_missing_values_and_magnitudes():
    assert fill("{a:.2f} / {b:.2f} / {c!m:.1f}", {"a": 1.0, "b": None, "c": -2.5}) == (
        "1.00 / - / 2.5"
    )


def _equal(a, b):
    """Field-wise equality that takes NaN equal to NaN (pickled floats are new objects)."""
    return pickle.dumps(a) == pickle.dumps(b)


@pytest.mark.parametrize("name", ["theodorsen", "section"])
def test_study_compute_returns_picklable_frozen_data(name):
    spec = next(s for s in load_plan().studies if type(s) is STUDIES[name][0])
    result = run_study(spec)
    assert isinstance(result, StudyResult)
    copy = pickle.loads(pickle.dumps(result))
    assert _equal(copy, result)
    for f in fields(result.sections[0]):
        assert _equal(getattr(copy.sections[0], f.name), getattr(result.sections[0], f.name))
    with pytest.raises(AttributeError):
        result.sections[0].heading = "x"  # frozen
    for section in result.sections:
        for p in section.paragraphs:
            assert "{" not in fill(p, section.values)


def test_studies_import_no_matplotlib():
    import subprocess
    import sys

    code = "import sys, aeroflutter.studies.plan; sys.exit('matplotlib' in sys.modules)"
    assert subprocess.run([sys.executable, "-c", code], check=False).returncode == 0


def test_agard_spec_defaults_match_the_plan():
    (agard,) = [s for s in load_plan().studies if isinstance(s, AgardStudy)]
    assert agard == AgardStudy()
