"""The one loader of the built-in data files (``aeroflutter/cases/builtin``).

Every published value the studies compare with is read from these files, with the
provenance comments kept beside the numbers there, never typed into code again.
"""

from __future__ import annotations

import json
import tomllib
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np

__all__ = [
    "agard_planform",
    "agard_reference_semi_chord",
    "builtin_case",
    "builtin_csv",
    "builtin_json",
    "builtin_path",
    "builtin_text",
    "builtin_toml",
    "nastran_pk",
]

_BUILTIN = Path(__file__).resolve().parents[1] / "cases" / "builtin"


def builtin_path(name: str) -> Path:
    """Path of the built-in data file (or folder) ``name``, e.g. ``"agard445/modes.csv"``."""
    path = _BUILTIN / name
    if not path.exists():
        raise FileNotFoundError(f"no built-in data file {name!r}")
    return path


def builtin_text(name: str) -> str:
    """Text of the built-in file ``name`` (UTF-8)."""
    return builtin_path(name).read_text(encoding="utf-8")


@cache
def _toml(name: str) -> str:
    return builtin_text(name)


def builtin_toml(name: str) -> dict[str, Any]:
    """The parsed built-in TOML file ``name`` (a fresh dict on each call)."""
    return tomllib.loads(_toml(name))


def builtin_json(name: str) -> Any:
    """The parsed built-in JSON file ``name``."""
    return json.loads(builtin_text(name))


def builtin_csv(name: str) -> np.ndarray:
    """The built-in CSV file ``name`` as a structured array named by its header."""
    return np.genfromtxt(builtin_path(name), delimiter=",", names=True)


def builtin_case(name: str) -> Any:
    """The validated built-in case of file stem ``name``, e.g. ``"fung_2dof"``."""
    from aeroflutter.cases.loader import parse_case

    path = builtin_path(f"{name}.toml")
    return parse_case(builtin_toml(path.name), base_dir=path.parent)


def nastran_pk(beam: str) -> dict[str, float]:
    """The thesis's Nastran p-k flutter speed (m/s) and frequency (Hz) of a chapter-4
    beam (``"uniform"`` or ``"tapered"``), as the thesis states them."""
    t = builtin_toml("thesis_chapter4_nastran.toml")[beam]["flutter"]
    return {"speed": float(t["speed"]), "frequency_hz": float(t["frequency_hz"])}


def agard_planform() -> dict[str, float]:
    """The AGARD 445.6 planform of its modal data's grid (metres), as a case's
    ``[aero.planform]`` table."""
    grid = builtin_json("agard445/planform.json")["grid_implied"]
    return {
        "root_chord": float(grid["root_chord_m"]),
        "tip_chord": float(grid["tip_chord_m"]),
        "semi_span": float(grid["semispan_m"]),
        "root_leading_edge_x": float(grid["root_leading_edge_x_m"]),
        "tip_leading_edge_x": float(grid["tip_leading_edge_x_m"]),
    }


def agard_reference_semi_chord() -> float:
    """The AGARD 445.6 root semi-chord (m), the reference of its speed index."""
    return float(builtin_json("agard445/planform.json")["reference_semichord_for_speed_index_m"])
