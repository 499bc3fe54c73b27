"""Built-in cases by name (``aeroflutter cases``, ``run NAME``, ``modes NAME``,
``cases --copy``), the CLI basics (``--version``, help on every argument, the ``p-k``
alias), the progress bars, and the wheel carrying the built-in data."""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tomllib
import venv
from pathlib import Path

import pytest

import aeroflutter
from aeroflutter.cases.library import (
    BUILTIN_FOLDER,
    REFERENCE_FOLDER,
    builtin_case,
    builtin_case_names,
    builtin_case_path,
    builtin_cases,
    builtin_deck_f06,
    builtin_path,
    copy_builtin_case,
    is_reference_table,
)
from aeroflutter.cases.loader import load_case, parse_case
from aeroflutter.cli import _parser, main
from aeroflutter.errors import CaseError
from aeroflutter.flutter import canonical_method, method_names

CASE_FILES = (
    "agard445_m0901",
    "flap_3dof",
    "fung_2dof",
    "tapered_beam",
    "uniform_beam",
    "uniform_beam_aileron",
)
DECKS = ("bah_plane", "bah_plane_both_subcases", "pt145")  # nastran/decks.toml
RUNNABLE = tuple(sorted(CASE_FILES + DECKS))
TABLES = (
    "recorded_results.toml",
    "references_chapter2.toml",
    "reproduce_plan.toml",
    "thesis_chapter4_modes.toml",
    "thesis_chapter4_nastran.toml",
)
REPO = Path(__file__).resolve().parents[1]


def test_layout_keeps_reference_tables_apart():
    assert builtin_case_names() == RUNNABLE
    assert tuple(sorted(p.name for p in REFERENCE_FOLDER.glob("*.toml"))) == TABLES
    for name in CASE_FILES:  # every runnable case is a case, with a one-line description
        data = tomllib.loads((BUILTIN_FOLDER / f"{name}.toml").read_text(encoding="utf-8"))
        assert data["kind"] in ("section", "wing") and data["description"]
        assert "\n" not in data["description"]
    for name in DECKS:  # every deck is there with the F06 Nastran wrote for it
        assert builtin_case_path(name).suffix == ".bdf" and builtin_deck_f06(name).is_file()
    for name in TABLES:  # no reference table is
        data = tomllib.loads((REFERENCE_FOLDER / name).read_text(encoding="utf-8"))
        assert "kind" not in data
        assert is_reference_table(REFERENCE_FOLDER / name)
        assert builtin_path(name) == REFERENCE_FOLDER / name  # the bare name still resolves
    assert not is_reference_table(BUILTIN_FOLDER / "fung_2dof.toml")


def test_studies_references_reexports_the_loader():
    from aeroflutter.studies import references

    assert references.builtin_case is builtin_case
    assert references.builtin_toml("references_chapter2.toml") == references.builtin_toml(
        "references/references_chapter2.toml"
    )


def test_description_is_optional_and_one_schema_key():
    case = builtin_case("fung_2dof")
    data = tomllib.loads((BUILTIN_FOLDER / "fung_2dof.toml").read_text(encoding="utf-8"))
    del data["description"]
    assert parse_case(data).name == case.name
    data["description"] = 3
    with pytest.raises(CaseError, match="description"):
        parse_case(data)


def test_cases_lists_every_runnable_case_in_100_columns(capsys):
    assert main(["cases"]) == 0
    out, err = capsys.readouterr()
    assert err == ""
    assert all(len(line) <= 100 for line in out.splitlines())
    firsts = [line.split()[0] for line in out.splitlines() if line and not line[0].isspace()]
    assert firsts[: len(RUNNABLE)] == list(RUNNABLE)
    for case in builtin_cases():
        assert case.description in out
        speed = case.reference.get("flutter_speed")
        assert speed is None or f"flutter speed {speed:g}" in out
    for name in TABLES:
        assert Path(name).stem not in out


def _same_json(a: object, b: object) -> bool:
    """Equal JSON values, numbers to 1e-12 relative: a run's curves can differ in their
    last digit between two runs in one process (source not found yet; docs/notes/issue-10.md)."""
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_same_json(a[k], b[k]) for k in a)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_same_json(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, float) and isinstance(b, float):
        return abs(a - b) <= 1e-12 * max(abs(a), abs(b)) + 1e-300
    return a == b


def test_run_by_name_is_the_file(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["run", "fung_2dof", "--json"]) == 0
    by_name = json.loads(capsys.readouterr().out)
    assert main(["run", str(BUILTIN_FOLDER / "fung_2dof.toml"), "--json"]) == 0
    assert _same_json(json.loads(capsys.readouterr().out), by_name)
    assert by_name["name"] == "Fung 2-DOF example"
    assert main(["run", "fung_2dof.toml", "--json"]) == 0  # the file name works too
    assert _same_json(json.loads(capsys.readouterr().out), by_name)


def test_existing_path_wins_over_builtin_name(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    text = (BUILTIN_FOLDER / "fung_2dof.toml").read_text(encoding="utf-8")
    Path("fung_2dof").write_text(text.replace('"Fung 2-DOF example"', '"mine"'))
    assert main(["run", "fung_2dof", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["name"] == "mine"


def test_unknown_name_lists_builtin_cases(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    for command in ("run", "modes"):
        assert main([command, "no_such_case"]) == 2
        err = capsys.readouterr().err
        assert "case file not found: no_such_case" in err
        assert "built-in cases: " + ", ".join(RUNNABLE) in err
        assert "Traceback" not in err


def test_reference_table_is_not_a_case(capsys):
    assert main(["run", "references_chapter2"]) == 2  # not listed by name
    assert "case file not found" in capsys.readouterr().err
    assert main(["run", str(REFERENCE_FOLDER / "references_chapter2.toml")]) == 2
    err = capsys.readouterr().err
    assert "is a built-in reference table" in err and "not a case file" in err


def test_modes_by_name(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["modes", "uniform_beam", "--json"]) == 0
    modes = json.loads(capsys.readouterr().out)["modes"]
    assert [m["type"] for m in modes][:2] == ["bending", "torsion"]
    assert main(["modes", "agard445_m0901", "--json"]) == 0  # modal data beside the case
    assert len(json.loads(capsys.readouterr().out)["modes"]) == 4


def test_modal_data_case_runs_by_name_from_elsewhere(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["run", "agard445_m0901", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    reference = builtin_case("agard445_m0901").reference.flutter_speed
    assert abs(data["critical"]["speed"] / reference - 1.0) < 0.02


def test_copy_writes_the_case_and_its_data_and_never_overwrites(capsys, tmp_path):
    folder = tmp_path / "start"
    assert main(["cases", "--copy", "agard445_m0901", str(folder)]) == 0
    out = capsys.readouterr().out
    written = sorted(p.relative_to(folder).as_posix() for p in folder.rglob("*") if p.is_file())
    assert written == [
        "agard445/README.md",
        "agard445/mode_shapes.csv",
        "agard445/modes.csv",
        "agard445_m0901.toml",
    ]
    for name in written:
        assert f"wrote {folder / name}" in out
        assert (folder / name).read_bytes() == (BUILTIN_FOLDER / name).read_bytes()
    copied = load_case(folder / "agard445_m0901.toml")  # runs from the copy
    assert copied.name == builtin_case("agard445_m0901").name
    (folder / "agard445_m0901.toml").write_text("# mine\n")
    assert main(["cases", "--copy", "agard445_m0901", str(folder)]) == 2
    err = capsys.readouterr().err
    assert "agard445_m0901.toml exists already" in err
    assert (folder / "agard445_m0901.toml").read_text() == "# mine\n"


def test_copy_refuses_partly_existing_data_and_unknown_names(capsys, tmp_path):
    (tmp_path / "agard445").mkdir()
    (tmp_path / "agard445" / "modes.csv").write_text("mine")
    with pytest.raises(CaseError, match="modes.csv exists already"):
        copy_builtin_case("agard445_m0901", tmp_path)
    assert not (tmp_path / "agard445_m0901.toml").exists()  # nothing written
    assert main(["cases", "--copy", "nope", str(tmp_path)]) == 2
    assert "no built-in case 'nope'; built-in cases: agard445_m0901" in capsys.readouterr().err
    assert main(["cases", "--copy", "fung_2dof", str(tmp_path)]) == 0
    assert (tmp_path / "fung_2dof.toml").is_file()
    assert capsys.readouterr().out.strip() == f"wrote {tmp_path / 'fung_2dof.toml'}"


def test_version(capsys):
    assert isinstance(aeroflutter.__version__, str) and aeroflutter.__version__
    pyproject = tomllib.loads((REPO / "pyproject.toml").read_text(encoding="utf-8"))
    assert aeroflutter.__version__ == pyproject["project"]["version"]
    with pytest.raises(SystemExit) as stop:
        main(["--version"])
    assert stop.value.code == 0
    assert capsys.readouterr().out.strip() == f"aeroflutter {aeroflutter.__version__}"


def _subparsers(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return dict(action.choices)
    return {}


def test_every_argument_of_every_command_has_help(capsys):
    parser = _parser()
    commands = _subparsers(parser)
    assert set(commands) == {"run", "modes", "compare", "export", "cases", "sweep", "reproduce"}
    for name, command in {"": parser, **commands}.items():
        for action in command._actions:
            assert action.help and action.help.strip(), (name, action.dest)
    with pytest.raises(SystemExit):
        main(["modes", "--help"])
    text = capsys.readouterr().out
    assert "built-in case" in text and "mode_shapes.png" in text and "Exit codes" in text


def test_p_k_alias(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert canonical_method("p-k") == "pk" and "p-k" not in method_names()
    assert main(["run", "fung_2dof", "--json", "--method", "p-k"]) == 0
    alias = json.loads(capsys.readouterr().out)
    assert alias["method"] == "pk"
    assert main(["run", "fung_2dof", "--json", "--method", "pk"]) == 0
    assert json.loads(capsys.readouterr().out) == alias
    text = (BUILTIN_FOLDER / "fung_2dof.toml").read_text(encoding="utf-8")
    Path("case.toml").write_text(text.replace('method = "k"', 'method = "p-k"'))
    assert load_case("case.toml").solver.method == "pk"  # in case files too
    with pytest.raises(SystemExit) as stop:
        main(["run", "fung_2dof", "--method", "p_k"])
    assert stop.value.code == 2
    assert "invalid choice" in capsys.readouterr().err


def test_license_file():
    text = (REPO / "LICENSE").read_text(encoding="utf-8")
    assert text.startswith("BSD 3-Clause License")
    assert "Copyright (c) 2026, the aeroflutter developers" in text
    pyproject = tomllib.loads((REPO / "pyproject.toml").read_text(encoding="utf-8"))
    assert pyproject["project"]["license"] == {"text": "BSD-3-Clause"}


def test_progress_bar_is_off_when_stderr_is_not_a_terminal(capsys):
    from aeroflutter.pipeline.progress import progress_bar, progress_items, progress_write

    with progress_bar(3, "work", delay=0.0) as update:
        for _ in range(3):
            update(1)
    assert list(progress_items([1, 2], "items")) == [1, 2]
    progress_write("a line")
    out, err = capsys.readouterr()
    assert out == "" and err == "a line\n"  # the lines stay; no bar


def test_qhh_table_progress_counts_every_k():
    import numpy as np

    from aeroflutter.aero.dlm import DLMOptions, generalized_aero_table
    from aeroflutter.pipeline import build_system

    case = builtin_case("agard445_m0901")
    system = build_system(case)
    table = system.aero
    counted: list[int] = []
    k = np.asarray(DLMOptions().k_table.k)
    values = generalized_aero_table(
        table._grid,
        table._modes,
        k,
        table.mach,
        reference_semi_chord=table.reference_semi_chord,
        progress=counted.append,
    )
    assert sum(counted) == k.size
    np.testing.assert_array_equal(values, table.values[: k.size])  # the same numbers


@pytest.mark.slow
@pytest.mark.skipif(
    os.environ.get("AEROFLUTTER_WHEEL_TEST") != "1",
    reason="builds and installs the wheel in a fresh venv (needs the network for the "
    "dependencies); set AEROFLUTTER_WHEEL_TEST=1 to run it",
)
def test_wheel_install_runs_builtin_cases_by_name(tmp_path):
    env_dir = tmp_path / "venv"
    venv.create(env_dir, with_pip=True)
    bindir = env_dir / ("Scripts" if sys.platform == "win32" else "bin")
    pip = [str(bindir / "python"), "-m", "pip", "install", "-q", str(REPO)]
    subprocess.run(pip, check=True, timeout=900)
    outside = tmp_path / "elsewhere"
    outside.mkdir()
    exe = shutil.which("aeroflutter", path=str(bindir))
    assert exe is not None
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    listed = subprocess.run(
        [exe, "cases"], cwd=outside, env=env, capture_output=True, text=True, check=True
    )
    assert all(name in listed.stdout for name in RUNNABLE)
    run = subprocess.run(
        [exe, "run", "fung_2dof"], cwd=outside, env=env, capture_output=True, text=True
    )
    assert run.returncode == 0, run.stderr
    assert "critical: U = 161.7" in run.stdout
    version = subprocess.run([exe, "--version"], env=env, capture_output=True, text=True)
    assert version.stdout.strip() == f"aeroflutter {aeroflutter.__version__}"
