"""The JSON output of ``aeroflutter run --json`` and ``aeroflutter modes --json`` (the
JSON contract), from the assembly layer's plain results."""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import numpy as np

from aeroflutter.pipeline.result import Analysis, ModeEntry

__all__ = ["analysis_to_json", "finite_or_none", "modes_to_json"]


def finite_or_none(value: float | None) -> float | None:
    """JSON-safe float: None for missing or non-finite values."""
    if value is None or not np.isfinite(value):
        return None
    return float(value)


def modes_to_json(modes: Iterable[ModeEntry]) -> list[dict[str, Any]]:
    """Mode entries: ``frequency`` (rad/s), ``frequency_hz``, ``type``, and ``family`` and
    ``generalized_mass`` where the producer knows them."""
    entries = []
    for mode in modes:
        entry: dict[str, Any] = {
            "frequency": mode.frequency,
            "frequency_hz": mode.frequency / (2.0 * np.pi),
            "type": mode.type,
        }
        if mode.family is not None:
            entry["family"] = mode.family
        if mode.generalized_mass is not None:
            entry["generalized_mass"] = mode.generalized_mass
        entries.append(entry)
    return entries


def analysis_to_json(analysis: Analysis) -> dict[str, Any]:
    """The ``run --json`` object, plus ``divergence`` points and ``work``."""
    result = analysis.result
    flutter = []
    for p in result.onsets:
        pitch = plunge = None
        if analysis.speed_scales is not None:
            pitch, plunge = (p.speed / scale for scale in analysis.speed_scales)
        flutter.append(
            {
                "speed": p.speed,
                "frequency": p.frequency,
                "frequency_hz": p.frequency_hz,
                "reduced_frequency": p.reduced_frequency,
                "branch": p.branch,
                "branch_label": result.branches[p.branch].label if result.branches else None,
                "hump": p.hump,
                "speed_index_pitch": pitch,
                "speed_index_plunge": plunge,
            }
        )
    recoveries = [
        {"speed": p.speed, "frequency": p.frequency, "branch": p.branch}
        for p in result.flutter_points
        if p.kind == "recovery"
    ]
    return {
        "name": analysis.name,
        "kind": analysis.kind,
        "method": result.method,
        "modes": modes_to_json(analysis.modes),
        "flutter": flutter,
        "critical": flutter[0] if flutter else None,
        "recoveries": recoveries,
        "divergence_speed": finite_or_none(result.divergence_speed),
        "reference_semi_chord": result.reference_semi_chord,
        "warnings": list(result.warnings),
        "work": {
            "eigen_solves": result.work.eigen_solves,
            "iterations": result.work.iterations,
            "root_evaluations": result.work.root_evaluations,
        },
    }
