"""The user's reference in ``docs/`` against the code: every case-file key documented,
every documented key real, every example case valid and runnable, the JSON reference
against a real run, and the Python API page executed."""

from __future__ import annotations

import contextlib
import io
import json
import re
import tomllib
import types
import typing
from pathlib import Path

import pytest
from pydantic import BaseModel

from aeroflutter.cases.common import FlowTable
from aeroflutter.cases.loader import parse_case
from aeroflutter.cases.section import SectionCase, SectionFile
from aeroflutter.cases.wing import WingCase
from aeroflutter.cases.wing_schema import PropertyTable, WingCaseFile
from aeroflutter.cli import main

DOCS = Path(__file__).resolve().parents[1] / "docs"
CASE_FILES = DOCS / "case-files.md"
SPANWISE = "<spanwise>"
"""How the reference names the keys of a spanwise table (``PropertyTable``)."""


# --- the schema/reference check ----------------------------------------------------------


def _models_of(annotation: object) -> list[type[BaseModel]]:
    """The pydantic models inside an annotation (``X | None``, ``Annotated[X, ...]``,
    ``list[X]``)."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    origin = typing.get_origin(annotation)
    if origin is typing.Annotated:
        return _models_of(typing.get_args(annotation)[0])
    if origin is list:  # an array of tables, [[aero.surfaces]]
        return _models_of(typing.get_args(annotation)[0])
    if origin in (typing.Union, types.UnionType):
        return [m for arg in typing.get_args(annotation) for m in _models_of(arg)]
    return []


def schema_keys(model: type[BaseModel], prefix: str = "") -> set[str]:
    """Every dotted key of a case-file model: each field, and the fields of nested tables.

    A spanwise value (a number or a ``PropertyTable``) is one key; the table's own keys are
    named once, as ``<spanwise>.stations`` and ``<spanwise>.values``.
    """
    keys: set[str] = set()
    for name, info in model.model_fields.items():
        key = f"{prefix}{name}"
        keys.add(key)
        for nested in _models_of(info.annotation):
            if issubclass(nested, PropertyTable):
                keys |= schema_keys(nested, f"{SPANWISE}.")
            else:
                keys |= schema_keys(nested, f"{key}.")
    return keys


_ROW_KEY = re.compile(r"^\|\s*`([^`]+)`\s*\|", re.MULTILINE)


def documented_keys(text: str) -> set[str]:
    """The keys a reference documents: the first cell of each of its table rows."""
    return set(_ROW_KEY.findall(text))


def reference_problems(models: typing.Iterable[type[BaseModel]], text: str) -> list[str]:
    """What is out of step between the schema of ``models`` and the reference ``text``."""
    schema: dict[str, list[str]] = {}
    for model in models:
        for key in schema_keys(model):
            schema.setdefault(key, []).append(model.__name__)
    documented = documented_keys(text)
    problems = [
        f"{key}: in the schema ({', '.join(schema[key])}) but not documented in docs/case-files.md"
        for key in sorted(schema.keys() - documented)
    ]
    problems += [
        f"{key}: documented in docs/case-files.md but not in the schema"
        for key in sorted(documented - schema.keys())
    ]
    return problems


def test_every_schema_key_is_documented_and_every_documented_key_exists() -> None:
    problems = reference_problems((SectionFile, WingCaseFile), CASE_FILES.read_text())
    assert not problems, "\n".join(problems)


def test_the_check_fails_for_a_field_added_to_the_schema_only() -> None:
    class FlowWithTurbulence(FlowTable):
        turbulence_intensity: float = 0.0

    class SectionFileWithTurbulence(SectionFile):
        flow: FlowWithTurbulence = FlowWithTurbulence()

    text = CASE_FILES.read_text()
    assert reference_problems([SectionFileWithTurbulence, WingCaseFile], text) == [
        "flow.turbulence_intensity: in the schema (SectionFileWithTurbulence) but not "
        "documented in docs/case-files.md"
    ]
    stale = text + "\n| `flow.temperature` | gone | K | - | - |\n"
    assert reference_problems([SectionFile, WingCaseFile], stale) == [
        "flow.temperature: documented in docs/case-files.md but not in the schema"
    ]


def test_the_walk_reaches_nested_tables() -> None:
    keys = schema_keys(WingCaseFile)
    for key in (
        "solver.speed.count",
        "wing.material.youngs_modulus",
        "wing.properties.chord",
        "aero.planform.tip_leading_edge_x",
        f"{SPANWISE}.stations",
    ):
        assert key in keys
    assert "wing.properties.chord.stations" not in keys


# --- the examples ------------------------------------------------------------------------

_FENCE = re.compile(r"^```(\w+)([^\n]*)\n(.*?)^```", re.MULTILINE | re.DOTALL)


def _blocks(path: Path, language: str) -> list[tuple[str, str]]:
    """(info after the language, body) of every fenced block of ``language``."""
    return [
        (info.strip(), body)
        for lang, info, body in _FENCE.findall(path.read_text())
        if lang == language
    ]


def _example_cases() -> list[str]:
    return [body for _, body in _blocks(CASE_FILES, "toml") if body.lstrip().startswith("kind")]


EXAMPLES = _example_cases()
EXPECTED_KINDS = [
    ("section", False),  # 2-DOF
    ("section", True),  # flap
    ("wing", "properties"),
    ("wing", "material"),
    ("wing", "modal"),
    ("wing", "dlm"),
]


def _write_example(tmp_path: Path, body: str) -> Path:
    for name, csv_body in _blocks(CASE_FILES, "csv"):
        (tmp_path / name).write_text(csv_body)
    case_file = tmp_path / "case.toml"
    case_file.write_text(body)
    return case_file


def _example_kind(data: dict[str, typing.Any], case: object) -> tuple[str, object]:
    if isinstance(case, SectionCase):
        return ("section", case.section.flap is not None)
    assert isinstance(case, WingCase)
    if case.structure.method == "modal":
        return ("wing", "modal")
    if case.aero.model == "dlm":
        return ("wing", "dlm")
    return ("wing", "properties" if "properties" in data["wing"] else "material")


def test_there_is_an_example_of_every_kind_of_case(tmp_path: Path) -> None:
    kinds = []
    for body in EXAMPLES:
        data = tomllib.loads(body)
        case = parse_case(data, base_dir=_write_example(tmp_path, body).parent)
        kinds.append(_example_kind(data, case))
    assert kinds == EXPECTED_KINDS
    shown = "\n".join(EXAMPLES)
    for key in ("prandtl_glauert", "lift_slope_factor", "structural_damping"):
        assert key in shown
    assert "reference_semi_chord" in shown


@pytest.mark.parametrize("index", range(len(EXAMPLES)))
def test_each_example_runs(index: int, tmp_path: Path) -> None:
    case_file = _write_example(tmp_path, EXAMPLES[index])
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main(["run", str(case_file), "--json"]) == 0
    data = json.loads(out.getvalue())
    assert data["critical"] is not None, data["warnings"]


def test_the_printed_results_in_the_reference_are_those_of_a_run(tmp_path: Path) -> None:
    text = CASE_FILES.read_text()
    printed = re.findall(r"It prints `(critical: U = [^`]+)`", text)
    assert len(printed) == 2
    outputs = []
    for body in EXAMPLES[:1] + EXAMPLES[2:3]:
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            assert main(["run", str(_write_example(tmp_path, body))]) == 0
        outputs.append(out.getvalue())
    for line, output in zip(printed, outputs, strict=True):
        assert line in output
    assert "`divergence speed 93.2036`" in text and "divergence speed 93.2036" in outputs[1]


def test_the_material_example_has_the_stated_frequencies(tmp_path: Path) -> None:
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main(["modes", str(_write_example(tmp_path, EXAMPLES[3])), "--json"]) == 0
    frequencies = [m["frequency"] for m in json.loads(out.getvalue())["modes"]]
    assert [round(w, 2) for w in frequencies] == [7.55, 52.03]


# --- the JSON reference ------------------------------------------------------------------

JSON_DOC = DOCS / "json.md"


def _json_keys(value: object, prefix: str = "") -> set[str]:
    """Dotted keys of a JSON value; list items as ``key[].sub``."""
    keys: set[str] = set()
    if isinstance(value, dict):
        for key, item in value.items():
            path = f"{prefix}{key}"
            keys.add(path)
            if key != "critical":  # the first flutter entry, documented there
                keys |= _json_keys(item, f"{path}.")
    elif isinstance(value, list):
        for item in value:
            keys |= _json_keys(item, f"{prefix.removesuffix('.')}[].")
    return keys


def _cli_json(argv: list[str]) -> dict[str, typing.Any]:
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main(argv) == 0
    return typing.cast(dict[str, typing.Any], json.loads(out.getvalue()))


def test_the_json_reference_matches_real_runs(tmp_path: Path) -> None:
    material_wing = _write_example(tmp_path, EXAMPLES[3])  # a hump mode with a recovery
    run = _cli_json(["run", str(material_wing), "--method", "pk", "--json"])
    assert run["recoveries"] and run["critical"] == run["flutter"][0]
    modes = _cli_json(["modes", str(material_wing), "--json"])
    text = JSON_DOC.read_text()
    run_part, rest = text.split("## `modes --json`")
    modes_part, deck_part = rest.split("## `run DECK.bdf --json`")
    run_keys = _json_keys(run) | {f"modes[].{k}" for k in ("family", "generalized_mass")}
    assert documented_keys(run_part) == run_keys
    assert documented_keys(modes_part) == set(modes)
    deck = _cli_json(["run", "pt145", "--json"])
    assert deck["kind"] == "deck"
    assert documented_keys(deck_part) == _json_keys(deck) - run_keys
    assert _json_keys(modes) <= run_keys | {"name", "modes"}
    example = json.loads(_blocks(JSON_DOC, "json")[0][1])
    section_run = _cli_json(["run", str(_write_example(tmp_path, EXAMPLES[0])), "--json"])
    assert _json_keys(example) == _json_keys(section_run)


# --- the Python API page -----------------------------------------------------------------

PYTHON_API = DOCS / "python-api.md"


def test_the_python_api_page_runs_and_prints_what_it_says() -> None:
    namespace: dict[str, typing.Any] = {}
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        for _, block in _blocks(PYTHON_API, "python"):
            exec(compile(block, str(PYTHON_API), "exec"), namespace)  # noqa: S102
    printed = out.getvalue().splitlines()
    assert printed == [
        "['determinant', 'k', 'pk']",
        "k 161.8",
        "pk 161.8",
        "determinant 161.8",
        "the pk method sweeps a SpeedGrid, got a KGrid",
        "161.76 1.2525 rad/s k = 0.2323",
        "mode 2 (alpha) True",
        "divergence 232.34 30.0",
        "0.5",
        "pk 71.2 ['bending', 'torsion']",
    ]
    text = PYTHON_API.read_text()
    for line in ("k 161.8", "pk 161.8", "determinant 161.8", "pk 71.2 ['bending', 'torsion']"):
        assert f"`{line}`" in text
    assert "`the pk method sweeps a\nSpeedGrid, got a KGrid`" in text
