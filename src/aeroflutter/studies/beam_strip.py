"""Thesis chapter 4, strip theory: each beam on each modal method, against the thesis's
Nastran doublet-lattice p-k; the thesis's own printed modal data; more modes."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from aeroflutter.aero.strip import StripOptions, strip_system
from aeroflutter.cases.loader import parse_case
from aeroflutter.pipeline import run_case, solve_system, wing_modes
from aeroflutter.records.json_record import analysis_to_json
from aeroflutter.structure.modes import Modes
from aeroflutter.structure.polyfit import polynomial_modes
from aeroflutter.studies import data as study
from aeroflutter.studies.references import builtin_toml, nastran_pk
from aeroflutter.studies.solved import (
    critical_frequency_hz,
    critical_speed,
    nastran_points,
    vg_plot,
)
from aeroflutter.studies.thesis_wings import beam_case_data

__all__ = [
    "BeamStripStudy",
    "compute_beam_strip",
    "nastran_zero_damping",
    "thesis_polynomial_modes",
]

_NASTRAN_NOTE = "reference: thesis's Nastran DLM p-k"
_THESIS_ROUTE_NOTE = "its printed frequencies and f_w, f_theta; strip-integrated mass"


@dataclass(frozen=True, slots=True)
class BeamStripStudy:
    """One chapter-4 beam by strip theory: ``methods`` x ``solvers``; the V-g plot of
    ``plot_method`` (p-k); p-k on the thesis's printed ``thesis_polynomials``; the
    ``mode_counts`` on Euler-Bernoulli modes (the first is the reference); ``route_notes``
    the extra words on a thesis-polynomial row, by method; ``tolerances``:
    ``nastran_speed``, ``nastran_frequency`` (against the thesis's Nastran), ``methods``
    (k against p-k), ``modal_methods`` (each modal method against ``plot_method``),
    ``polynomial_route``, ``mode_count``."""

    beam: str
    methods: tuple[str, ...]
    solvers: tuple[str, ...] = ("k", "pk")
    plot_method: str = "euler-bernoulli"
    thesis_polynomials: tuple[str, ...] = ("lumped-mass", "euler-bernoulli", "timoshenko")
    mode_counts: tuple[int, ...] = (1, 2, 3)
    route_notes: tuple[tuple[str, str], ...] = ()
    tolerances: study.Tolerances = ()


def nastran_zero_damping(beam: str) -> tuple[float, float]:
    """Speed (m/s) and frequency (Hz) where the thesis's Nastran p-k damping crosses zero.

    Linear interpolation in its printed table (figure 4.35 or 4.51).
    """
    t = builtin_toml("thesis_chapter4_nastran.toml")[beam]
    u, g, f = (np.array(t[key]) for key in ("velocity", "damping", "frequency_hz"))
    i = int(np.flatnonzero((g[:-1] < 0) & (g[1:] >= 0))[0])
    w = g[i] / (g[i] - g[i + 1])
    return float(u[i] + w * (u[i + 1] - u[i])), float(f[i] + w * (f[i + 1] - f[i]))


def thesis_polynomial_modes(beam: str, method: str, *, nodes: int = 201) -> Modes:
    """The thesis's own modal input: its printed frequencies and 4th-order shape fits.

    ``beam`` is "uniform" or "tapered", ``method`` one of "lumped-mass",
    "euler-bernoulli", "timoshenko" (thesis sections 4.4.1.1-4.4.2.3).
    """
    data = builtin_toml("thesis_chapter4_modes.toml")[beam][method]
    length = float(builtin_toml(f"{beam}_beam.toml")["wing"]["semi_span"])
    y = np.linspace(0.0, length, nodes)
    ys = y / length
    shapes = np.zeros((2, nodes, 6))
    shapes[0, :, 2] = np.polyval(data["f_w"], ys)
    shapes[0, :, 3] = np.polyval(np.polyder(data["f_w"]), ys) / length
    shapes[1, :, 4] = np.polyval(data["f_theta"], ys)
    share = np.zeros((2, 4))
    share[0, 0] = share[1, 1] = 1.0
    frequency = np.array([data["bending"], data["torsion"]])
    return Modes(f"thesis {method} polynomials", y, frequency, shapes, np.ones(2), share)


def _strip_speed(case: Any, modes: Modes) -> float | None:
    """p-k flutter speed on ``modes``, strip-integrated mass (the thesis's eq. 3.66)."""
    system = strip_system(
        case.wing, modes, density=case.flow.density, options=StripOptions(structural_mass="strips")
    )
    result = solve_system(case, system, "pk")
    return None if result.critical is None else result.critical.speed


def _printed_values(printed: dict[str, Any], method: str) -> tuple[tuple[str, float], ...]:
    """The thesis's frequencies of ``method`` and the reference, for a route note."""
    values: dict[str, float] = {}
    for q in ("bending", "torsion"):
        t, r = float(printed[method][q]), float(printed["reference"][q])
        values |= {
            f"thesis_{q}": t,
            f"reference_{q}": r,
            f"thesis_{q}_vs_reference_pct": 100 * (t - r) / r,
        }
    return tuple(values.items())


_TEXT = (
    "The {beam} beam of thesis section 4.4 with the dimensions reconstructed in "
    "docs/thesis-inputs.md, strip theory (exact Theodorsen function, b_ref at 75 % span), "
    "sea-level air. Reference: the thesis's MSC Nastran doublet-lattice p-k result, "
    "{speed} m/s at about {frequency_hz} Hz, interpolated at zero damping from its tables "
    "(figures 4.35 and 4.51). Strip theory, without the tip loss of a finite wing, comes "
    "out below it, as the thesis concludes."
)


def compute_beam_strip(
    spec: BeamStripStudy, progress: study.Progress = study.quiet
) -> study.StudyResult:
    """The beam's strip-theory section and its results.json entries."""
    beam = spec.beam
    label = f"{beam} beam"
    nastran = nastran_pk(beam)
    u_table, f_table = nastran_zero_damping(beam)
    tol = {name: study.tolerance(spec.tolerances, name) for name, _ in spec.tolerances}
    published = [
        study.Row(
            label,
            "Nastran p-k flutter speed [m/s]",
            nastran["speed"],
            u_table,
            None,
            "thesis's Nastran DLM p-k as stated; thesis column: zero crossing of its printed table",
            role="published",
        ),
        study.Row(
            label,
            "Nastran p-k flutter frequency [Hz]",
            nastran["frequency_hz"],
            f_table,
            None,
            role="published",
        ),
    ]
    rows: list[study.Row] = []
    checks: list[study.Row] = []
    plots = []
    results = []
    pk_speeds: dict[str, float | None] = {}
    for method in spec.methods:
        case = parse_case(beam_case_data(beam, method))
        speeds: dict[str, float | None] = {}
        for solver in spec.solvers:
            progress(f"  {beam} beam, {method} modes: {solver}")
            run = run_case(case, method=solver)
            results.append((f"chapter4/{beam}/{method}/{solver}", analysis_to_json(run)))
            speeds[solver] = critical_speed(run)
            if solver == "pk":
                pk_speeds[method] = speeds[solver]
                rows.append(
                    study.Row(
                        label,
                        f"flutter speed [m/s], {method}, pk",
                        nastran["speed"],
                        None,
                        speeds[solver],
                        _NASTRAN_NOTE,
                        tolerance=tol["nastran_speed"],
                    )
                )
                rows.append(
                    study.Row(
                        label,
                        f"flutter frequency [Hz], {method}, pk",
                        nastran["frequency_hz"],
                        None,
                        critical_frequency_hz(run),
                        _NASTRAN_NOTE,
                        tolerance=tol["nastran_frequency"],
                    )
                )
                if method == spec.plot_method:
                    file = f"chapter4_{beam}_{method}_pk.png"
                    table = builtin_toml("thesis_chapter4_nastran.toml")[beam]
                    title = f"{beam} beam: EB modes, p-k"
                    plots.append(
                        vg_plot(run, file, title, "U [m/s]", reference=nastran_points(table))
                    )
        for solver in spec.solvers:
            if solver != "pk" and "pk" in speeds:
                checks.append(
                    study.Row(
                        label,
                        f"flutter speed [m/s], {method}, {solver}",
                        speeds["pk"],
                        None,
                        speeds[solver],
                        f"the {solver} method against p-k, {method} modes",
                        role="cross-check",
                        against="p-k",
                        tolerance=tol["methods"],
                    )
                )
    for method, speed in pk_speeds.items():
        if method != spec.plot_method and spec.plot_method in pk_speeds:
            checks.append(
                study.Row(
                    label,
                    f"p-k flutter speed [m/s], {method} modes",
                    pk_speeds[spec.plot_method],
                    None,
                    speed,
                    f"modal methods against each other: {method} against {spec.plot_method}",
                    role="cross-check",
                    against=f"{spec.plot_method} modes",
                    tolerance=tol["modal_methods"],
                )
            )
    eb = parse_case(beam_case_data(beam, "euler-bernoulli"))
    route_notes = dict(spec.route_notes)
    printed = builtin_toml("thesis_chapter4_modes.toml")[beam]
    for method in spec.thesis_polynomials:
        progress(f"  {beam} beam: the thesis's own {method} polynomials")
        extra = route_notes.get(method)
        rows.append(
            study.Row(
                label,
                f"p-k speed on the thesis's {method} polynomials",
                nastran["speed"],
                None,
                _strip_speed(eb, thesis_polynomial_modes(beam, method)),
                _THESIS_ROUTE_NOTE + (f"; {extra}" if extra else ""),
                tolerance=tol["nastran_speed"],
                values=_printed_values(printed, method),
            )
        )
    eb_speed = critical_speed(run_case(eb, method="pk"))
    checks.append(
        study.Row(
            label,
            "p-k flutter speed [m/s], polynomial-fit route",
            eb_speed,
            None,
            _strip_speed(eb, polynomial_modes(wing_modes(eb))),
            "the thesis's route: 4th-order fits of our shapes, strip-integrated mass",
            role="cross-check",
            against="nodal shapes",
            tolerance=tol["polynomial_route"],
        )
    )
    base, *more_counts = spec.mode_counts
    for n in more_counts:
        more = parse_case(beam_case_data(beam, "euler-bernoulli", bending=n, torsion=n))
        checks.append(
            study.Row(
                label,
                f"p-k flutter speed [m/s], {n}+{n} modes",
                eb_speed,
                None,
                critical_speed(run_case(more, method="pk")),
                role="cross-check",
                against=f"{base}+{base} modes",
                tolerance=tol["mode_count"],
            )
        )
    section = study.Section(
        f"Chapter 4: {beam} beam, strip theory vs Nastran",
        (_TEXT,),
        (("beam", beam), ("speed", nastran["speed"]), ("frequency_hz", nastran["frequency_hz"])),
        (*published, *rows, *checks),
        tuple(plots),
    )
    return study.StudyResult((section,), tuple(results))
