"""Every docs/examples script runs and gives its key number (as scikit-fem's test_examples)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

from aeroflutter.flutter import SOLVERS
from aeroflutter.studies.references import builtin_toml, nastran_pk

EXAMPLES = Path(__file__).resolve().parents[1] / "docs" / "examples"
SPEED_TOL = 0.01  # the examples' published references, 1 %


def _load(name: str):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_ex01_fung_section():
    speeds = _load("ex01_fung_section").flutter_speeds()
    assert set(speeds) == set(SOLVERS)  # every registered method
    fung = builtin_toml("references_chapter2.toml")["fung_2dof"]["reference"]  # 162 ft/s
    assert all(abs(u - fung) <= SPEED_TOL * fung for u in speeds.values())


def test_ex02_tapered_wing():
    speeds = _load("ex02_tapered_wing").flutter_speeds()
    eb = speeds["euler-bernoulli"]
    # aeroflutter's own converged value, recorded with its source in recorded_results.toml
    recorded = builtin_toml("recorded_results.toml")["ex02_tapered_wing"]
    ours = recorded["euler_bernoulli_pk_speed"]
    assert eb < nastran_pk("tapered")["speed"] and abs(eb - ours) <= SPEED_TOL * ours
    assert abs(speeds["lumped-mass"] - eb) <= 0.03 * eb
