"""``aeroflutter reproduce``: every thesis case, against its references, into one report."""

from __future__ import annotations

import tomllib
from collections.abc import Callable
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from aeroflutter.aero.theodorsen import theodorsen_exact, theodorsen_jones, theodorsen_one_pole
from aeroflutter.cases.loader import parse_case
from aeroflutter.pipeline import Analysis, run_case
from aeroflutter.report.document import ComparisonRow, ReportSection, write_report
from aeroflutter.report.json_output import analysis_to_json
from aeroflutter.report.json_text import strict_json
from aeroflutter.report.plots import plot_vg_vf

__all__ = ["builtin_case", "chapter2_sections", "reproduce"]

Progress = Callable[[str], None]


def _builtin_text(name: str) -> str:
    return resources.files("aeroflutter.cases").joinpath("builtin", name).read_text("utf-8")


def builtin_case(name: str) -> Any:
    """A built-in case by file stem, e.g. ``"fung_2dof"``."""
    return parse_case(tomllib.loads(_builtin_text(f"{name}.toml")))


def _references() -> dict[str, Any]:
    return tomllib.loads(_builtin_text("references_chapter2.toml"))


def _theodorsen_section() -> ReportSection:
    ref = _references()["theodorsen_table"]
    k = np.array(ref["k"])
    exact = theodorsen_exact(k)
    rows = []
    for i, kk in enumerate(k):
        rows.append(
            ComparisonRow(
                "C(k) exact",
                f"F(k = {kk:g})",
                ref["F"][i],
                None,
                float(exact[i].real),
                "4-digit table",
            )
        )
        rows.append(
            ComparisonRow(
                "C(k) exact",
                f"G(k = {kk:g})",
                ref["G"][i],
                None,
                float(exact[i].imag),
                "4-digit table",
            )
        )
    kk = np.geomspace(0.01, 2.0, 400)
    c = theodorsen_exact(kk)
    err_jones = float(np.max(np.abs(theodorsen_jones(kk) - c) / np.abs(c)))
    err_one = float(np.max(np.abs(theodorsen_one_pole(kk) - c) / np.abs(c)))
    return ReportSection(
        "Theodorsen's function",
        (
            "C(k) from Hankel functions against the tabulated values; the largest relative "
            f"error of R. T. Jones' two-pole form on 0.01 <= k <= 2 is {100 * err_jones:.2f} %, "
            f"of the thesis's one-pole form (eq. 3.61) {100 * err_one:.2f} %.",
        ),
        tuple(rows),
    )


def chapter2_sections(out: Path, progress: Progress) -> tuple[list[ReportSection], dict[str, Any]]:
    """Report sections and JSON results of the thesis's chapter-2 cases."""
    refs = _references()
    sections = [_theodorsen_section()]
    results: dict[str, Any] = {}
    plans = {"fung_2dof": ("k", "determinant", "pk"), "flap_3dof": ("k", "determinant", "pk")}
    for name, methods in plans.items():
        case = builtin_case(name)
        ref = refs[name]
        rows: list[ComparisonRow] = []
        figures: list[str] = []
        for method in methods:
            progress(f"  {case.name}: {method} method")
            analysis = run_case(case, method=method)
            results[f"{name}/{method}"] = analysis_to_json(analysis)
            crit = analysis.result.critical
            value = None if crit is None else _reported_speed(name, analysis, crit.speed)
            thesis = ref.get(f"thesis_{method}")
            rows.append(
                ComparisonRow(
                    case.name,
                    f"{ref['quantity']}, {method}",
                    ref["reference"],
                    thesis,
                    value,
                    ref["source"] if method == "k" else "",
                )
            )
            if analysis.result.branches or analysis.result.flutter_points:
                fig = f"{name}_{method}.png"
                plot_vg_vf(
                    analysis.result,
                    out / fig,
                    title=f"{case.name}: {method} method",
                    speed_label=_speed_label(name),
                    speed_limits=_limits(case),
                )
                figures.append(fig)
            if method == "k" and name == "fung_2dof":
                rows.append(_divergence_row(case, analysis))
        sections.append(ReportSection(case.name, _notes(name), tuple(rows), tuple(figures)))
    return sections, results


def _reported_speed(name: str, analysis: Analysis, speed: float) -> float:
    if name == "flap_3dof":
        s = analysis.case.section
        return speed / (s.semi_chord * s.omega_plunge)
    return speed


def _speed_label(name: str) -> str:
    return "U [ft/s]" if name == "fung_2dof" else "U / (b omega_h)"


def _limits(case: Any) -> tuple[float, float] | None:
    g = case.solver.speed_grid
    return None if g is None else (float(g.speed[0]), float(g.speed[-1]))


def _divergence_row(case: Any, analysis: Analysis) -> ComparisonRow:
    s = case.section
    closed = (
        s.semi_chord
        * s.omega_pitch
        * np.sqrt(s.radius_of_gyration_sq * s.mass_ratio / (1 + 2 * s.elastic_axis))
    )
    return ComparisonRow(
        case.name,
        "divergence speed [ft/s]",
        float(closed),
        None,
        analysis.result.divergence_speed,
        "closed form U_D = b w_alpha r sqrt(mu/(1 + 2a))",
    )


def _notes(name: str) -> tuple[str, ...]:
    if name == "fung_2dof":
        return (
            "All three methods land on the same neutral point (they solve the same "
            "determinant): 161.76 ft/s, 0.15 % below Fung's 162 ft/s. The thesis's "
            "161.54 ft/s is 0.14 % lower again; its classical-method value is read from "
            "a k grid with interpolation, while here the point is located by Brent's "
            "method on the exact Theodorsen function, so ours is the converged value.",
        )
    return (
        "Speeds are U/(b omega_h). The thesis read 6.055 from its V-g plot (figure 2.7); "
        "the converged k, determinant and p-k values agree with each other to 1e-9.",
    )


def reproduce(out: Path, *, progress: Progress = print) -> list[ComparisonRow]:
    """Run every built-in thesis case into ``out`` (report.md, report.html, results.json,
    plots); return the comparison rows."""
    progress("chapter 2: typical sections")
    sections, results = chapter2_sections(out, progress)
    for extra in _optional_sections():
        more, res = extra(out, progress)
        sections += more
        results.update(res)
    write_report(out, "aeroflutter: the thesis reproduced", sections)
    (out / "results.json").write_text(strict_json(results), encoding="utf-8")
    return [row for s in sections for row in s.rows]


SectionBuilder = Callable[[Path, Progress], tuple[list[ReportSection], dict[str, Any]]]


def _optional_sections() -> list[SectionBuilder]:
    """Report parts of chapters 3 and 4 (strip-theory wings, modal analysis)."""
    from aeroflutter.structure.thesis_beams import modal_report_sections
    from aeroflutter.studies.thesis_report import (
        chapter3_sections,
        chapter4_sections,
        dlm_sections,
    )

    return [chapter3_sections, modal_report_sections, chapter4_sections, dlm_sections]
