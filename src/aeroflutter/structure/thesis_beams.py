"""The thesis's chapter-4 beams: our modal results beside the thesis's, per method.

:func:`modal_comparison_rows` computes the first bending and first torsion frequencies of
the built-in uniform and double-tapered beams (``cases/builtin/*_beam.toml``, the
inputs reconstructed in docs/thesis-inputs.md) with each method the thesis used, beside
the thesis's printed values (``cases/builtin/thesis_chapter4_modes.toml``) and the
reconstruction's reference, with one sentence on each difference.
"""

from __future__ import annotations

import tomllib
from collections.abc import Callable
from dataclasses import asdict, dataclass, replace
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING, Any

from aeroflutter.cases.wing import WingCase, parse_wing_case
from aeroflutter.structure.modes import modes_to_json, shape_polynomials
from aeroflutter.structure.solve import Method, compute_modes

if TYPE_CHECKING:
    from aeroflutter.report.document import ReportSection

__all__ = [
    "BEAMS",
    "ModalComparisonRow",
    "load_beam_case",
    "load_thesis_modes",
    "modal_comparison_rows",
    "modal_report_sections",
]

BEAMS = {"uniform": "uniform beam", "tapered": "double-tapered beam"}
_COMPUTED: tuple[Method, ...] = ("lumped-mass", "timoshenko", "euler-bernoulli")
_METHODS = (*_COMPUTED, "nastran")
_BUILTIN = "aeroflutter.cases.builtin"

# One sentence per (beam, method, quantity) on the thesis value versus ours.
NOTES: dict[tuple[str, str, str], str] = {
    (
        "uniform",
        "lumped-mass",
        "bending",
    ): "The thesis does not say where it lumps the segment masses; ours sit at segment "
    "mid-points (0.23 % above exact at 10 segments), the thesis's value is 0.93 % above.",
    (
        "uniform",
        "lumped-mass",
        "torsion",
    ): "The thesis's 32.24 rad/s is 10 % below exact and not reproducible from the stated "
    "inputs (a 1.0 m chord would give 32.32), while the same mid-point lumping "
    "reproduces its tapered-beam lumped torsion to 0.004 %.",
    (
        "uniform",
        "timoshenko",
        "bending",
    ): "Agrees; its f_w polynomial agrees with our fit to all printed digits.",
    (
        "uniform",
        "timoshenko",
        "torsion",
    ): "The thesis's 35.9840 rad/s is our Timoshenko second *bending* frequency (35.9840): "
    "first torsion and second bending are 0.14 % apart on this beam and the thesis "
    "reported the wrong mode of the pair.",
    (
        "uniform",
        "euler-bernoulli",
        "bending",
    ): "The thesis's 5.8219 is 1.4 % above the exact eq. (3.71) value and its own "
    "Timoshenko result, though shear changes this L/h = 300 beam by < 1e-5; our "
    "Euler-Bernoulli model is 2e-6 from exact at 200 elements (rotary inertia), so we "
    "read it as an error in the thesis's Euler-Bernoulli code.",
    (
        "uniform",
        "euler-bernoulli",
        "torsion",
    ): "0.17 % below ours and the exact value; 200 linear torsion elements are within "
    "3e-6 of exact, so the gap lies in the thesis's inputs or code (not stated).",
    (
        "uniform",
        "nastran",
        "bending",
    ): "A TET10 solid model of a 90:1 plate: the clamped root and partial anticlastic "
    "restraint stiffen it toward the plate form E/(1 - nu^2) (6.13 rad/s), which a "
    "beam model leaves out.",
    (
        "uniform",
        "nastran",
        "torsion",
    ): "3-D solid versus St-Venant beam torsion with the approximate J of eq. (3.67); a "
    "0.8 % gap is within the mesh and section-model differences.",
    (
        "tapered",
        "lumped-mass",
        "bending",
    ): "The lumping rule is not stated; ours (mid-point) is 0.05 % above the FE value, "
    "the thesis's 1.6 % above.",
    (
        "tapered",
        "lumped-mass",
        "torsion",
    ): "Agrees: 10 segments lumped at their mid-points reproduce the thesis's value to 0.004 %.",
    (
        "tapered",
        "timoshenko",
        "bending",
    ): "Agrees; its f_w polynomial agrees with our fit to 4 digits.",
    (
        "tapered",
        "timoshenko",
        "torsion",
    ): "Agrees within 0.02 %; its f_theta polynomial agrees with our fit to 4 digits.",
    (
        "tapered",
        "euler-bernoulli",
        "bending",
    ): "The thesis's 7.5159 is 0.5 % below its own Timoshenko 7.5535, which cannot be "
    "(shear flexibility only lowers frequencies); ours has Euler-Bernoulli above "
    "Timoshenko by 7e-6.",
    ("tapered", "euler-bernoulli", "torsion"): "Agrees within 0.02 %.",
    (
        "tapered",
        "nastran",
        "bending",
    ): "1.6 % stiffer 3-D solid (clamped wide root, plate action), as for the uniform beam.",
    (
        "tapered",
        "nastran",
        "torsion",
    ): "7.3 % above beam torsion, while the uniform beam's solid model was 0.8 % below: "
    "beam theory does not explain it (warping restraint at the 1 m root is one "
    "candidate); reported as is.",
}


@dataclass(frozen=True, slots=True)
class ModalComparisonRow:
    """One quantity of one beam: reference, thesis and aeroflutter values (rad/s).

    Attributes
    ----------
    case : str
        "uniform beam" or "double-tapered beam".
    quantity : str
        E.g. "first bending frequency (rad/s), euler-bernoulli 200 elements".
    reference : float
        value the reconstructed inputs reproduce (docs/thesis-inputs.md).
    thesis : float
        The thesis's value for this method.
    aeroflutter : float
        Ours, same method and discretisation (the Nastran rows: our Euler-Bernoulli).
    relative_difference : float
        (aeroflutter - reference) / reference.
    thesis_relative_difference : float
        (thesis - aeroflutter) / aeroflutter.
    note : str
        One sentence on the thesis-versus-ours difference.
    """

    case: str
    quantity: str
    reference: float
    thesis: float
    aeroflutter: float
    relative_difference: float
    thesis_relative_difference: float
    note: str


def load_thesis_modes() -> dict[str, Any]:
    """The thesis's chapter-4 modal values (``thesis_chapter4_modes.toml``)."""
    text = resources.files(_BUILTIN).joinpath("thesis_chapter4_modes.toml").read_text()
    return tomllib.loads(text)


def load_beam_case(beam: str) -> WingCase:
    """The built-in case of ``beam`` ("uniform" or "tapered")."""
    res = resources.files(_BUILTIN).joinpath(f"{beam}_beam.toml")
    return parse_wing_case(tomllib.loads(res.read_text()), base_dir=Path(str(res)).parent)


def modal_comparison_rows() -> list[ModalComparisonRow]:
    """Rows for both beams, each of the thesis's methods, first bending and first torsion.

    Returns
    -------
    list of ModalComparisonRow
        16 rows: 2 beams x 4 methods (lumped-mass, timoshenko, euler-bernoulli, nastran)
        x 2 quantities.
    """
    data = load_thesis_modes()
    rows: list[ModalComparisonRow] = []
    for beam, label in BEAMS.items():
        case = load_beam_case(beam)
        ref = data[beam]["reference"]
        ours: dict[str, dict[str, float]] = {}
        for method in _COMPUTED:
            elements = int(data[beam][method]["elements"])
            opts = replace(
                case.structure, method=method, elements=elements, bending_modes=1, torsion_modes=1
            )
            assert case.wing is not None
            modes = compute_modes(case.wing, opts)
            ours[method] = {
                "bending": float(modes.frequency[0]),
                "torsion": float(modes.frequency[1]),
            }
        ours["nastran"] = ours["euler-bernoulli"]
        for label_method in _METHODS:
            thesis = data[beam][label_method]
            unit = "segments" if label_method == "lumped-mass" else "elements"
            how = (
                f"{label_method}, {thesis['elements']} {unit}"
                if "elements" in thesis
                else "MSC Nastran solid (ours: euler-bernoulli, 200 elements)"
            )
            for quantity in ("bending", "torsion"):
                value = ours[label_method][quantity]
                rows.append(
                    ModalComparisonRow(
                        case=label,
                        quantity=f"first {quantity} frequency (rad/s), {how}",
                        reference=float(ref[quantity]),
                        thesis=float(thesis[quantity]),
                        aeroflutter=value,
                        relative_difference=(value - ref[quantity]) / ref[quantity],
                        thesis_relative_difference=(thesis[quantity] - value) / value,
                        note=NOTES[(beam, label_method, quantity)],
                    )
                )
    return rows


def modal_report_sections(
    out: Path, progress: Callable[[str], None]
) -> tuple[list[ReportSection], dict[str, Any]]:
    """The chapter-4 modal section of ``aeroflutter reproduce``, with mode-shape plots.

    Writes ``modes_uniform_beam.png`` and ``modes_tapered_beam.png`` into ``out``.

    Returns
    -------
    sections : list of ReportSection
    results : dict
        ``{"chapter4_modes": {"rows": [...], "<beam>": {"modes": [...], "f_w": [...],
        "f_theta": [...]}}}`` for results.json.
    """
    from aeroflutter.report.document import ComparisonRow, ReportSection
    from aeroflutter.report.mode_plots import plot_mode_shapes

    progress("chapter 4: natural modes of the uniform and double-tapered beams")
    rows = modal_comparison_rows()
    data = load_thesis_modes()
    results: dict[str, Any] = {"rows": [asdict(r) for r in rows]}
    figures, fits = [], []
    for beam, label in BEAMS.items():
        case = load_beam_case(beam)
        assert case.wing is not None
        modes = compute_modes(
            case.wing,
            replace(case.structure, method="timoshenko", bending_modes=2, torsion_modes=2),
        )
        name = f"modes_{beam}_beam.png"
        plot_mode_shapes(modes, out / name, title=f"{label}: Timoshenko, 200 elements")
        figures.append(name)
        poly = shape_polynomials(modes.take([0, 2]))
        results[beam] = {
            "modes": modes_to_json(modes),
            "f_w": poly[0].tolist(),
            "f_theta": poly[1].tolist(),
        }
        thesis = data[beam]["timoshenko"]
        fits.append(
            f"{label}, Timoshenko: f_w = {_poly(poly[0])} (thesis "
            f"{_poly(thesis['f_w'])}); f_theta = {_poly(poly[1])} (thesis "
            f"{_poly(thesis['f_theta'])})."
        )
    section = ReportSection(
        "Chapter 4: natural modes of the beams",
        (
            "Inputs: the beams as reconstructed in docs/thesis-inputs.md (the thesis gave "
            "their dimensions only in figures): 3.0 m span, uniform 0.9 m x 10 mm, double tapered "
            "1.0 m x 10 mm to 0.5 m x 5 mm, aluminium E = 70 GPa, nu = 0.35, rho = 2700 kg/m^3, "
            "EI = E c h^3 / 12. Reference = the frequencies these inputs reproduce; "
            "thesis = its value for the same method; aeroflutter = ours with the same method "
            "and discretisation (Nastran rows: ours by Euler-Bernoulli).",
            "Polynomial fits of the normalised shapes in y* = y/l, highest power first:",
            *fits,
        ),
        tuple(
            ComparisonRow(r.case, r.quantity, r.reference, r.thesis, r.aeroflutter, r.note)
            for r in rows
        ),
        tuple(figures),
    )
    return [section], {"chapter4_modes": results}


def _poly(coefficients: Any) -> str:
    return "[" + ", ".join(f"{c:.6g}" for c in coefficients) + "]"
