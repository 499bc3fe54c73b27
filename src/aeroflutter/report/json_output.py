"""The JSON output of ``aeroflutter run --json`` (the JSON contract)."""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.linalg

from aeroflutter.analysis import Analysis, finite_or_none, speed_indices
from aeroflutter.flutter.system import GeneralizedSystem

__all__ = ["analysis_to_json", "mode_entries"]

_DOMINANT_SHARE = 0.8  # kinetic-energy share above which a mode takes its dominant DOF's type
_TYPE_OF_LABEL = {"h": "bending", "alpha": "torsion", "beta": "flap"}


def _dof_type(label: str) -> str:
    if label in _TYPE_OF_LABEL:
        return _TYPE_OF_LABEL[label]
    head = label.split()[0] if label else ""
    return head if head in ("bending", "torsion", "inplane", "axial", "coupled") else "coupled"


def mode_entries(system: GeneralizedSystem) -> list[dict[str, Any]]:
    """In-vacuo modes of the system: frequency (rad/s), frequency_hz, type.

    The type is the dominant generalized coordinate's (plunge -> bending, pitch ->
    torsion, flap -> flap) when it holds more than 80 % of the modal kinetic energy,
    else ``"coupled"``.
    """
    lam, vectors = scipy.linalg.eigh(system.stiffness, system.mass)
    omega = np.sqrt(np.clip(lam, 0.0, None))
    share = vectors * (system.mass @ vectors)  # (dof, mode): phi_i (M phi)_i
    share = share / share.sum(axis=0, keepdims=True)
    entries = []
    for j in range(omega.size):
        dominant = int(np.argmax(share[:, j]))
        kind = (
            _dof_type(system.dof_labels[dominant])
            if share[dominant, j] > _DOMINANT_SHARE
            else "coupled"
        )
        entries.append(
            {
                "frequency": float(omega[j]),
                "frequency_hz": float(omega[j] / (2 * np.pi)),
                "type": kind,
            }
        )
    return entries


def analysis_to_json(analysis: Analysis) -> dict[str, Any]:
    """The ``run --json`` object, plus ``divergence`` points and ``work``."""
    result, case = analysis.result, analysis.case
    flutter = []
    for p in result.onsets:
        pitch, plunge = speed_indices(case, p.speed)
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
        "name": case.name,
        "kind": "section" if type(case).__name__ == "SectionCase" else "wing",
        "method": result.method,
        "modes": mode_entries(analysis.system),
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
