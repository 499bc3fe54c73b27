"""The one-way architecture, checked by import-linter's contracts in pyproject.toml."""

from __future__ import annotations

from pathlib import Path

from importlinter.cli import lint_imports

ROOT = Path(__file__).resolve().parents[1]


def test_import_contracts_are_kept(capsys):
    """Layers (cli > reproduce > report > studies > records > pipeline > cases > aero >
    structure > files | resources > flutter > errors), solvers and producers kept apart,
    the report on result types only, and no import cycle between siblings; the broken
    contracts are printed on failure."""
    code = lint_imports(config_filename=str(ROOT / "pyproject.toml"), no_cache=True, no_logo=True)
    report = capsys.readouterr().out
    assert code == 0, report
