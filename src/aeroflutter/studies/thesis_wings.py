"""The thesis's strip-theory wings as case data: chapter 3's nine rectangular wings and
chapter 4's uniform and double-tapered beams.

Chapter 3 (section 3.5, after Berci & Cavallaro, Aerospace 5(3) 76, 2018): chord 1 m,
aspect ratio AR = 2 l / c in {4, 6, 8}, thickness ratio TR = h / c in {0.006, 0.008,
0.010}, aluminium (E = 70 GPa, nu = 0.35, rho = 2700 kg/m^3), plate bending stiffness
(eq. 3.67), mass and torsional inertia eq. (3.68), analytic modes eq. (3.71), elastic
axis and CG at mid-chord. The source's air density is not in the thesis: sea level,
1.225 kg/m^3.

Chapter 4 (section 4.4): 3 m aluminium beams, uniform 0.9 m x 10 mm, double tapered
1.0 -> 0.5 m x 10 -> 5 mm (the dimensions reconstructed in docs/thesis-inputs.md), beam bending
stiffness, modes by concentrated masses (10 segments), Euler-Bernoulli and Timoshenko
elements (200), and analytic modes for the uniform beam.
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from typing import Any

from aeroflutter.studies.references import (
    agard_planform,
    agard_reference_semi_chord,
    builtin_toml,
)

__all__ = [
    "ASPECT_RATIOS",
    "CHAPTER4_BEAMS",
    "THICKNESS_RATIOS",
    "agard_case_data",
    "beam_case_data",
    "nine_wing_case_data",
    "nine_wing_study_data",
    "with_lattice",
]

ASPECT_RATIOS = (4.0, 6.0, 8.0)
THICKNESS_RATIOS = (0.006, 0.008, 0.010)
SEA_LEVEL_DENSITY = 1.225  # kg/m^3, ISA

ALUMINIUM = {"youngs_modulus": 70e9, "poisson_ratio": 0.35, "density": 2700.0}  # eq. (3.69)

CHAPTER4_BEAMS = {  # reconstructed dimensions (m), docs/thesis-inputs.md
    "uniform": {"root": (0.9, 0.010), "tip": (0.9, 0.010)},
    "tapered": {"root": (1.0, 0.010), "tip": (0.5, 0.005)},
}

"""The thesis's Nastran p-k flutter points (``thesis_chapter4_nastran.toml``)."""

_SOLVER = {
    "reduced_frequency": {"min": 0.005, "max": 3.0, "count": 600},
    "speed": {"min": 2.0, "max": 200.0, "count": 199},
}


def _wing(
    name: str,
    semi_span: float,
    root: tuple[float, float],
    tip: tuple[float, float],
    section_model: str,
    method: str,
    elements: int,
    bending: int,
    torsion: int,
    theodorsen: str,
) -> dict[str, Any]:
    return {
        "kind": "wing",
        "name": name,
        "wing": {
            "semi_span": semi_span,
            "elastic_axis": 0.0,
            "cg_offset": 0.0,
            "section_model": section_model,
            "material": dict(ALUMINIUM),
            "root": {"chord": root[0], "thickness": root[1]},
            "tip": {"chord": tip[0], "thickness": tip[1]},
        },
        "structure": {
            "method": method,
            "elements": elements,
            "bending_modes": bending,
            "torsion_modes": torsion,
        },
        "aero": {"model": "strip"},
        "flow": {"density": SEA_LEVEL_DENSITY},
        "solver": {"method": "k", "theodorsen": theodorsen, **copy.deepcopy(_SOLVER)},
    }


def nine_wing_case_data(
    aspect_ratio: float,
    thickness_ratio: float,
    *,
    bending: int = 1,
    torsion: int = 1,
    theodorsen: str = "exact",
) -> dict[str, Any]:
    """Case data (parsed-TOML form) of one of chapter 3's wings (chord 1 m)."""
    chord = 1.0
    h = thickness_ratio * chord
    return _wing(
        f"AR {aspect_ratio:g}, TR {thickness_ratio:g}",
        aspect_ratio * chord / 2.0,  # AR = 2 l / c, thesis eq. (3.70)
        (chord, h),
        (chord, h),
        "plate",
        "analytic",
        200,
        bending,
        torsion,
        theodorsen,
    )


def nine_wing_study_data(
    aspect_ratios: Sequence[float], thickness_ratios: Sequence[float]
) -> dict[str, Any]:
    """The nine wings as a study (parsed-TOML form) over :func:`nine_wing_case_data`'s
    case: the aspect ratio sets the semi-span (chord 1 m: l = AR c / 2), the thickness
    ratio the root and tip thickness; k and p-k on each."""
    return {
        "kind": "study",
        "name": "Chapter 3: nine strip-theory wings",
        "base": "nine_wing_case_data",
        "methods": ["k", "pk"],
        "axes": [
            {
                "name": "aspect ratio",
                "fields": {"wing.semi_span": 0.5},
                "values": list(aspect_ratios),
            },
            {
                "name": "thickness ratio",
                "fields": {"wing.root.thickness": 1.0, "wing.tip.thickness": 1.0},
                "values": list(thickness_ratios),
            },
        ],
    }


def beam_case_data(
    beam: str, method: str, *, bending: int = 1, torsion: int = 1, theodorsen: str = "exact"
) -> dict[str, Any]:
    """Case data of chapter 4's ``"uniform"`` or ``"tapered"`` beam with modes by ``method``,
    strip theory (:func:`with_lattice` puts it on the doublet lattice).

    b_ref is the thesis's Nastran reference semi-chord (its KFREQ columns), as in the
    built-in ``uniform_beam.toml`` and ``tapered_beam.toml``.
    """
    dims = CHAPTER4_BEAMS[beam]
    elements = 10 if method == "lumped-mass" else 200  # the thesis's discretisations
    data = _wing(
        f"{beam} beam, {method}",
        3.0,
        dims["root"],
        dims["tip"],
        "beam",
        method,
        elements,
        bending,
        torsion,
        theodorsen,
    )
    b_ref = builtin_toml(f"{beam}_beam.toml")["aero"]["reference_semi_chord"]
    data["aero"] = {"model": "strip", "reference_semi_chord": b_ref}
    return data


def with_lattice(data: dict[str, Any], boxes: tuple[int, int]) -> dict[str, Any]:
    """``data`` (a beam wing) on the doublet lattice of ``boxes`` = (chordwise, spanwise)
    on the beam's planform, its b_ref kept."""
    aero = {**data["aero"], "model": "dlm", "chordwise_boxes": boxes[0], "spanwise_boxes": boxes[1]}
    return {**data, "aero": aero}


def agard_case_data(
    mach: float, density: float, *, base: str, chordwise_boxes: int = 8, spanwise_boxes: int = 16
) -> dict[str, Any]:
    """Case data of the AGARD 445.6 weakened wing at one test point (modal data, DLM, p-k).

    ``base`` is the folder of ``modes.csv`` and ``mode_shapes.csv`` (the built-in copy).
    """
    return {
        "kind": "wing",
        "name": f"AGARD 445.6 weakened, M = {mach:g}",
        "structure": {
            "method": "modal",
            "modes_file": f"{base}/modes.csv",
            "shapes_file": f"{base}/mode_shapes.csv",
        },
        "aero": {
            "model": "dlm",
            "planform": agard_planform(),
            "chordwise_boxes": chordwise_boxes,
            "spanwise_boxes": spanwise_boxes,
            "reference_semi_chord": agard_reference_semi_chord(),
        },
        "flow": {"density": density, "mach": mach},
        "solver": {"method": "pk", "speed": {"min": 50.0, "max": 450.0, "count": 81}},
    }
