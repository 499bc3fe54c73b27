"""The published values the studies compare with, read from the built-in reference tables.

The loader of the built-in data files is :mod:`aeroflutter.cases.library`; its functions
are re-exported here for the studies.
"""

from __future__ import annotations

from aeroflutter.cases.library import (
    builtin_case,
    builtin_csv,
    builtin_json,
    builtin_path,
    builtin_text,
    builtin_toml,
)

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
