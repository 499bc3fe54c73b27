"""Thesis chapter 2: Theodorsen's function and the typical sections (Fung's 2-DOF
example, the 3-DOF airfoil with flap)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aeroflutter.aero.theodorsen import theodorsen_exact, theodorsen_jones, theodorsen_one_pole
from aeroflutter.pipeline import Analysis, run_case
from aeroflutter.records.json_record import analysis_to_json
from aeroflutter.studies import data as study
from aeroflutter.studies.references import builtin_case, builtin_toml
from aeroflutter.studies.solved import critical_speed, vg_plot

__all__ = ["SectionStudy", "TheodorsenStudy", "compute_section", "compute_theodorsen"]

REFERENCES = "references_chapter2.toml"


@dataclass(frozen=True, slots=True)
class TheodorsenStudy:
    """C(k) against a printed table, and the largest errors of the approximations on
    ``error_range`` = (k_min, k_max, count), geometric."""

    table: str = "theodorsen_table"
    error_range: tuple[float, float, int] = (0.01, 2.0, 400)
    tolerances: study.Tolerances = ()


_THEODORSEN_TEXT = (
    "C(k) from Hankel functions against the tabulated values; the largest relative "
    "error of R. T. Jones' two-pole form on {k_min:g} <= k <= {k_max:g} is "
    "{jones_error_pct:.2f} %, of the thesis's one-pole form (eq. 3.61) {one_pole_error_pct:.2f} %."
)


def compute_theodorsen(
    spec: TheodorsenStudy, progress: study.Progress = study.quiet
) -> study.StudyResult:
    """The Theodorsen-function section: table rows and the approximations' errors."""
    ref = builtin_toml(REFERENCES)[spec.table]
    k = np.array(ref["k"])
    exact = theodorsen_exact(k)
    rows = []
    table_tolerance = study.tolerance(spec.tolerances, "table")
    for i, kk in enumerate(k):
        for part, value in (("F", float(exact[i].real)), ("G", float(exact[i].imag))):
            rows.append(
                study.Row(
                    "C(k) exact",
                    f"{part}(k = {kk:g})",
                    ref[part][i],
                    None,
                    value,
                    ref["source"],
                    tolerance=table_tolerance,
                )
            )
    k_min, k_max, count = spec.error_range
    kk = np.geomspace(k_min, k_max, int(count))
    c = theodorsen_exact(kk)
    values: tuple[tuple[str, study.Value], ...] = (
        ("k_min", float(k_min)),
        ("k_max", float(k_max)),
        ("jones_error_pct", 100 * float(np.max(np.abs(theodorsen_jones(kk) - c) / np.abs(c)))),
        (
            "one_pole_error_pct",
            100 * float(np.max(np.abs(theodorsen_one_pole(kk) - c) / np.abs(c))),
        ),
    )
    section = study.Section("Theodorsen's function", (_THEODORSEN_TEXT,), values, tuple(rows))
    return study.StudyResult((section,))


@dataclass(frozen=True, slots=True)
class SectionStudy:
    """One typical section (a built-in case) by several methods.

    ``case`` names the built-in case file and its table in references_chapter2.toml;
    ``speed_divisor`` "b_omega_h" reports speeds as U/(b omega_h); ``divergence_after``
    names the method whose row the closed-form divergence row follows; ``plots`` the
    methods whose V-g / V-f plot is drawn; ``notes`` the section's paragraph templates;
    ``tolerances``: ``speed`` (against the reference), ``methods`` (each method against
    the first), ``divergence`` (against the closed form).
    Their fields: ``speed_<method>``, ``reference``, ``thesis_<method>`` (where the
    thesis printed one), ``spread`` (largest relative difference between the methods),
    ``below_reference_pct`` (of the last method's speed), ``thesis_<method>_below_pct``
    (the thesis's value below the last method's).
    """

    case: str
    methods: tuple[str, ...]
    speed_label: str
    speed_divisor: str = ""
    divergence_after: str = ""
    plots: tuple[str, ...] = ()
    notes: tuple[str, ...] = ()
    tolerances: study.Tolerances = ()


def _reported_speed(spec: SectionStudy, analysis: Analysis) -> float | None:
    speed = critical_speed(analysis)
    if speed is None or not spec.speed_divisor:
        return speed
    if spec.speed_divisor != "b_omega_h":
        raise ValueError(f"unknown speed_divisor {spec.speed_divisor!r}")
    s = analysis.case.section
    return speed / (s.semi_chord * s.omega_plunge)


def _divergence_row(analysis: Analysis, spec: SectionStudy) -> study.Row:
    s = analysis.case.section
    closed = (
        s.semi_chord
        * s.omega_pitch
        * np.sqrt(s.radius_of_gyration_sq * s.mass_ratio / (1 + 2 * s.elastic_axis))
    )
    return study.Row(
        analysis.name,
        "divergence speed [ft/s]",
        float(closed),
        None,
        analysis.result.divergence_speed,
        "divergence eigenproblem against the closed form U_D = b w_alpha r sqrt(mu/(1 + 2a))",
        role="cross-check",
        against="closed form",
        tolerance=study.tolerance(spec.tolerances, "divergence"),
    )


def compute_section(
    spec: SectionStudy, progress: study.Progress = study.quiet
) -> study.StudyResult:
    """Rows, V-g plots and results.json entries of one typical section."""
    case = builtin_case(spec.case)
    ref = builtin_toml(REFERENCES)[spec.case]
    rows: list[study.Row] = []
    checks: list[study.Row] = []
    plots = []
    results = []
    speeds: dict[str, float | None] = {}
    first = spec.methods[0]
    for method in spec.methods:
        progress(f"  {case.name}: {method} method")
        analysis = run_case(case, method=method)
        results.append((f"{spec.case}/{method}", analysis_to_json(analysis)))
        speeds[method] = value = _reported_speed(spec, analysis)
        rows.append(
            study.Row(
                case.name,
                f"{ref['quantity']}, {method}",
                ref["reference"],
                ref.get(f"thesis_{method}"),
                value,
                ref["source"] if method == first else "",
                tolerance=study.tolerance(spec.tolerances, "speed"),
            )
        )
        if method != first:
            checks.append(
                study.Row(
                    case.name,
                    f"{ref['quantity']}, {method}",
                    speeds[first],
                    None,
                    value,
                    f"the {method} method against the {first} method",
                    role="cross-check",
                    against=f"{first} method",
                    tolerance=study.tolerance(spec.tolerances, "methods"),
                )
            )
        if method in spec.plots and (analysis.result.branches or analysis.result.flutter_points):
            title = f"{case.name}: {method} method"
            plots.append(vg_plot(analysis, f"{spec.case}_{method}.png", title, spec.speed_label))
        if method == spec.divergence_after:
            checks.append(_divergence_row(analysis, spec))
    section = study.Section(
        case.name, spec.notes, _note_values(ref, speeds), (*rows, *checks), tuple(plots)
    )
    return study.StudyResult((section,), tuple(results))


def _note_values(ref: dict, speeds: dict[str, float | None]) -> tuple[tuple[str, study.Value], ...]:
    values: dict[str, study.Value] = {"reference": float(ref["reference"])}
    values.update({f"speed_{m}": u for m, u in speeds.items()})
    found = [u for u in speeds.values() if u is not None]
    last = list(speeds.values())[-1]
    values["spread"] = (max(found) - min(found)) / abs(min(found)) if found else None
    values["below_reference_pct"] = (
        None if last is None else 100 * (ref["reference"] - last) / ref["reference"]
    )
    for key, thesis in ref.items():
        if key.startswith("thesis_"):
            values[key] = float(thesis)
            values[f"{key}_below_pct"] = None if last is None else 100 * (last - thesis) / last
    return tuple(values.items())
