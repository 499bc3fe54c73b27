"""Thesis chapter 4, natural modes: the beams' first bending and torsion frequencies by
each of the thesis's methods beside its printed values (``thesis_chapter4_modes.toml``)
and the reconstruction's reference, with mode-shape plots and polynomial fits."""

from __future__ import annotations

import copy
from dataclasses import asdict, dataclass, replace
from typing import Any

import numpy as np

from aeroflutter.cases.wing import WingCase, parse_wing_case
from aeroflutter.pipeline.modes import modes_entries
from aeroflutter.records.json_record import modes_to_json
from aeroflutter.records.plot_data import mode_shapes
from aeroflutter.structure import compute_modes, shape_polynomials
from aeroflutter.structure.solve import Method
from aeroflutter.studies import data as study
from aeroflutter.studies.beam_mode_notes import NOTES
from aeroflutter.studies.references import builtin_path, builtin_toml
from aeroflutter.studies.solved import percent_difference

__all__ = [
    "BEAMS",
    "BeamModesStudy",
    "ModalComparisonRow",
    "compute_beam_modes",
    "load_beam_case",
    "load_thesis_modes",
    "modal_comparison_rows",
]

BEAMS = {"uniform": "uniform beam", "tapered": "double-tapered beam"}
_COMPUTED: tuple[Method, ...] = ("lumped-mass", "timoshenko", "euler-bernoulli")
_METHODS = (*_COMPUTED, "nastran")
_QUANTITIES = ("bending", "torsion")


@dataclass(frozen=True, slots=True)
class ModalComparisonRow:
    """One quantity of one beam (rad/s): the reference the reconstructed inputs
    reproduce, the thesis's value, ours (same method and discretisation; the Nastran
    rows: our Euler-Bernoulli); ``note`` is a template filled from ``values``.
    ``beam``, ``method`` and ``mode`` are the row's key."""

    case: str
    quantity: str
    reference: float
    thesis: float
    aeroflutter: float
    relative_difference: float
    thesis_relative_difference: float
    note: str
    values: tuple[tuple[str, study.Value], ...] = ()
    beam: str = ""
    method: str = ""
    mode: str = ""


@dataclass(frozen=True, slots=True)
class BeamModesStudy:
    """The beams' modal comparison; ``plot_method`` with ``plot_modes`` bending + torsion
    modes draws the shapes and gives the polynomial fits; ``tolerances``: ``same_method``
    (ours against the thesis's value by the same method), ``solid_model`` (our beam
    against the thesis's Nastran solid model)."""

    beams: tuple[str, ...] = ("uniform", "tapered")
    plot_method: Method = "timoshenko"
    plot_modes: int = 2
    tolerances: study.Tolerances = ()


def load_thesis_modes() -> dict[str, Any]:
    """The thesis's chapter-4 modal values (``thesis_chapter4_modes.toml``)."""
    return builtin_toml("thesis_chapter4_modes.toml")


def _beam_data(beam: str) -> dict[str, Any]:
    return builtin_toml(f"{beam}_beam.toml")


def load_beam_case(beam: str, data: dict[str, Any] | None = None) -> WingCase:
    """The built-in case of ``beam`` ("uniform" or "tapered"), or ``data`` in its place."""
    path = builtin_path(f"{beam}_beam.toml")
    return parse_wing_case(_beam_data(beam) if data is None else data, base_dir=path.parent)


def _frequencies(case: WingCase, method: Method, elements: int, n: int = 1) -> Any:
    assert case.wing is not None
    opts = replace(
        case.structure, method=method, elements=elements, bending_modes=n, torsion_modes=n
    )
    return compute_modes(case.wing, opts).frequency


def _extras(thesis: dict[str, Any], ours: dict[str, dict[str, dict[str, float]]]) -> dict:
    """Study-wide values the notes quote beside each row's own."""
    uniform = _beam_data("uniform")
    wide = copy.deepcopy(uniform)
    for end in ("root", "tip"):
        wide["wing"][end]["chord"] = 1.0
    lumped = int(thesis["uniform"]["lumped-mass"]["elements"])
    timo = _frequencies(load_beam_case("uniform"), "timoshenko", 200, n=2)
    case = load_beam_case("uniform")
    exact = _frequencies(case, "analytic", 200)
    nu = float(uniform["wing"]["material"]["poisson_ratio"])
    eb_u, eb_t = ours["uniform"]["euler-bernoulli"], ours["tapered"]["euler-bernoulli"]
    return {
        "uniform_exact_bending": float(exact[0]),
        "uniform_exact_torsion": float(exact[1]),
        "uniform_lumped_torsion_chord_1m": float(
            _frequencies(load_beam_case("uniform", wide), "lumped-mass", lumped)[1]
        ),
        "uniform_timoshenko_bending_2": float(timo[1]),
        "uniform_timoshenko_torsion_vs_bending_2_pct": percent_difference(
            float(timo[2]), float(timo[1])
        ),
        "uniform_slenderness": uniform["wing"]["semi_span"] / uniform["wing"]["root"]["thickness"],
        "uniform_shear_effect": abs(ours["uniform"]["timoshenko"]["bending"] - eb_u["bending"])
        / eb_u["bending"],
        "uniform_eb_vs_exact_bending": abs(eb_u["bending"] - exact[0]) / exact[0],
        "uniform_eb_vs_exact_torsion": abs(eb_u["torsion"] - exact[1]) / exact[1],
        "uniform_plate_bending": eb_u["bending"] / np.sqrt(1.0 - nu**2),
        "tapered_eb_vs_timoshenko": (eb_t["bending"] - ours["tapered"]["timoshenko"]["bending"])
        / ours["tapered"]["timoshenko"]["bending"],
        "tapered_thesis_eb_vs_timoshenko_pct": percent_difference(
            thesis["tapered"]["euler-bernoulli"]["bending"],
            thesis["tapered"]["timoshenko"]["bending"],
        ),
        "tapered_thesis_timoshenko_bending": float(thesis["tapered"]["timoshenko"]["bending"]),
        "tapered_lumped_vs_fe_pct": percent_difference(
            ours["tapered"]["lumped-mass"]["bending"], eb_t["bending"]
        ),
        "tapered_thesis_lumped_vs_fe_pct": percent_difference(
            thesis["tapered"]["lumped-mass"]["bending"], eb_t["bending"]
        ),
        **{
            f"{beam}_{method.replace('-', '_')}_{q}_thesis_vs_ours_pct": percent_difference(
                thesis[beam][method][q], ours[beam][method][q]
            )
            for beam in ours
            for method in _METHODS
            for q in _QUANTITIES
        },
    }


def modal_comparison_rows(beams: tuple[str, ...] = tuple(BEAMS)) -> list[ModalComparisonRow]:
    """Rows for the beams, each of the thesis's methods, first bending and first torsion:
    16 rows for both beams (4 methods x 2 quantities each)."""
    data = load_thesis_modes()
    ours: dict[str, dict[str, dict[str, float]]] = {}
    for beam in beams:
        case = load_beam_case(beam)
        ours[beam] = {}
        for method in _COMPUTED:
            w = _frequencies(case, method, int(data[beam][method]["elements"]))
            ours[beam][method] = {"bending": float(w[0]), "torsion": float(w[1])}
        ours[beam]["nastran"] = ours[beam]["euler-bernoulli"]
    extras = _extras(data, ours) if set(beams) == set(BEAMS) else {}
    rows: list[ModalComparisonRow] = []
    for beam in beams:
        ref = data[beam]["reference"]
        for label_method in _METHODS:
            thesis = data[beam][label_method]
            unit = "segments" if label_method == "lumped-mass" else "elements"
            how = (
                f"{label_method}, {thesis['elements']} {unit}"
                if "elements" in thesis
                else "MSC Nastran solid (ours: euler-bernoulli, 200 elements)"
            )
            for q in _QUANTITIES:
                value, t, r = ours[beam][label_method][q], float(thesis[q]), float(ref[q])
                exact = extras.get(f"uniform_exact_{q}") if beam == "uniform" else None
                own: dict[str, study.Value] = {
                    "ours": value,
                    "thesis": t,
                    "reference": r,
                    "thesis_vs_ours_pct": percent_difference(t, value),
                    "ours_vs_exact_pct": percent_difference(value, exact),
                    "thesis_vs_exact_pct": percent_difference(t, exact),
                }
                rows.append(
                    ModalComparisonRow(
                        case=BEAMS[beam],
                        quantity=f"first {q} frequency (rad/s), {how}",
                        reference=r,
                        thesis=t,
                        aeroflutter=value,
                        relative_difference=(value - r) / r,
                        thesis_relative_difference=(t - value) / value,
                        note=NOTES[(beam, label_method, q)],
                        values=tuple({**extras, **own}.items()),
                        beam=beam,
                        method=label_method,
                        mode=q,
                    )
                )
    return rows


_TEXT = (
    "Inputs: the beams as reconstructed in docs/thesis-inputs.md (the thesis gave "
    "their dimensions only in figures): 3.0 m span, uniform 0.9 m x 10 mm, double tapered "
    "1.0 m x 10 mm to 0.5 m x 5 mm, aluminium E = 70 GPa, nu = 0.35, rho = 2700 kg/m^3, "
    "EI = E c h^3 / 12. Reference = the thesis's value for the same method; "
    "aeroflutter = ours with the same method and discretisation (Nastran rows: ours by "
    "Euler-Bernoulli); each note starts with the converged frequency the reconstructed "
    "inputs reproduce (docs/thesis-inputs.md).",
    "Polynomial fits of the normalised shapes in y* = y/l, highest power first:",
)


def _poly(coefficients: Any) -> str:
    return "[" + ", ".join(f"{c:.6g}" for c in coefficients) + "]"


def compute_beam_modes(
    spec: BeamModesStudy, progress: study.Progress = study.quiet
) -> study.StudyResult:
    """The modal section: comparison rows, the plotted modes and their polynomial fits.

    Its results.json entry ``chapter4_modes`` holds ``{"rows": [...], "<beam>":
    {"modes": [...], "f_w": [...], "f_theta": [...]}}``.
    """
    progress("chapter 4: natural modes of the uniform and double-tapered beams")
    rows = modal_comparison_rows(spec.beams)
    data = load_thesis_modes()
    results: dict[str, Any] = {
        "rows": [
            {k: v for k, v in asdict(r).items() if k != "values"} | {"note": _plain_note(r)}
            for r in rows
        ]
    }
    plots, fits = [], []
    n = spec.plot_modes
    method = spec.plot_method
    for beam in spec.beams:
        label = BEAMS[beam]
        case = load_beam_case(beam)
        assert case.wing is not None
        opts = replace(case.structure, method=method, bending_modes=n, torsion_modes=n)
        modes = compute_modes(case.wing, opts)
        title = f"{label}: {method.capitalize()}, {opts.elements} elements"
        plots.append(study.ModePlot(f"modes_{beam}_beam.png", title, mode_shapes(modes)))
        poly = shape_polynomials(modes.take([0, n]))
        results[beam] = {
            "modes": modes_to_json(modes_entries(modes)),
            "f_w": poly[0].tolist(),
            "f_theta": poly[1].tolist(),
        }
        thesis = data[beam][method]
        fits.append(
            f"{label}, {method.capitalize()}: f_w = {_poly(poly[0])} (thesis "
            f"{_poly(thesis['f_w'])}); f_theta = {_poly(poly[1])} (thesis "
            f"{_poly(thesis['f_theta'])})."
        )
    section = study.Section(
        "Chapter 4: natural modes of the beams",
        (*_TEXT, *(f.replace("{", "{{").replace("}", "}}") for f in fits)),
        (),
        tuple(_report_row(r, spec) for r in rows),
        tuple(plots),
    )
    return study.StudyResult((section,), (("chapter4_modes", results),))


_TARGET = "Inputs' converged target {reference:.4g} rad/s. "


def _report_row(row: ModalComparisonRow, spec: BeamModesStudy) -> study.Row:
    """The report's row: ours against the thesis's printed value by the same method."""
    name = "solid_model" if row.method == "nastran" else "same_method"
    return study.Row(
        row.case,
        row.quantity,
        row.thesis,
        None,
        row.aeroflutter,
        _TARGET + row.note,
        tolerance=study.tolerance(spec.tolerances, name),
        values=row.values,
    )


def _plain_note(row: ModalComparisonRow) -> str:
    return study.fill(row.note, row.values)
