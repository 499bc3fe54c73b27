"""Report sections of the thesis's strip-theory chapters (3 and 4) for ``reproduce``."""

from __future__ import annotations

import tomllib
from collections.abc import Callable
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from aeroflutter.aero.strip import StripOptions, strip_system
from aeroflutter.cases.loader import parse_case
from aeroflutter.pipeline import Analysis, run_case, solve_system, wing_modes
from aeroflutter.report.document import ComparisonRow, ReportSection
from aeroflutter.report.json_output import analysis_to_json
from aeroflutter.report.plots import plot_study_map, plot_vg_vf
from aeroflutter.structure.modes import Modes
from aeroflutter.structure.polyfit import polynomial_modes
from aeroflutter.studies.thesis_wings import (
    ASPECT_RATIOS,
    NASTRAN_PK,
    THICKNESS_RATIOS,
    agard_case_data,
    beam_case_data,
    nine_wing_case_data,
)

__all__ = [
    "chapter3_sections",
    "chapter4_sections",
    "dlm_sections",
    "nastran_zero_damping",
    "thesis_polynomial_modes",
]

Progress = Callable[[str], None]
MODE_COUNTS = (1, 2, 3)  # 1+1, 2+2, 3+3 bending + torsion modes
_THESIS_ROUTE_NOTE = "its printed frequencies and f_w, f_theta; strip-integrated mass"
_THESIS_ROUTE_NOTES = {
    ("uniform", "timoshenko"): _THESIS_ROUTE_NOTE + "; its f_theta is a 2nd bending shape "
    "(its 35.984 rad/s is our 2nd bending frequency, see the modal table)",
    ("uniform", "lumped-mass"): _THESIS_ROUTE_NOTE + "; its torsion 32.24 rad/s is 10 % below "
    "the converged 35.93, which lowers the speed",
}


def _speed(analysis: Analysis) -> float | None:
    crit = analysis.result.critical
    return None if crit is None else crit.speed


def _frequency_hz(analysis: Analysis) -> float | None:
    crit = analysis.result.critical
    return None if crit is None else crit.frequency_hz


def chapter3_sections(out: Path, progress: Progress) -> tuple[list[ReportSection], dict[str, Any]]:
    """The nine AR x TR wings: k and p-k, mode counts, plots and the flutter-speed map."""
    rows: list[ComparisonRow] = []
    count_rows: list[ComparisonRow] = []
    figures: list[str] = []
    results: dict[str, Any] = {}
    speed_map = np.full((len(ASPECT_RATIOS), len(THICKNESS_RATIOS)), np.nan)
    for i, ar in enumerate(ASPECT_RATIOS):
        for j, tr in enumerate(THICKNESS_RATIOS):
            case = parse_case(nine_wing_case_data(ar, tr))
            progress(f"  {case.name}: k and p-k")
            k_run = run_case(case, method="k")
            pk_run = run_case(case, method="pk")
            tag = f"ar{ar:g}_tr{tr:g}".replace(".", "p")
            results[f"chapter3/{tag}/k"] = analysis_to_json(k_run)
            results[f"chapter3/{tag}/pk"] = analysis_to_json(pk_run)
            u_k, u_pk = _speed(k_run), _speed(pk_run)
            speed_map[i, j] = np.nan if u_pk is None else u_pk
            rows.append(
                ComparisonRow(
                    case.name,
                    "flutter speed [m/s]: p-k vs k",
                    u_k,
                    None,
                    u_pk,
                    f"k-method {u_k and round(u_k, 2)} m/s",
                )
            )
            rows.append(
                ComparisonRow(
                    case.name,
                    "flutter frequency [Hz]: p-k vs k",
                    _frequency_hz(k_run),
                    None,
                    _frequency_hz(pk_run),
                )
            )
            fig = f"chapter3_{tag}_pk.png"
            plot_vg_vf(
                pk_run.result,
                out / fig,
                title=f"{case.name}: p-k, strip theory",
                speed_label="U [m/s]",
            )
            figures.append(fig)
            for n in MODE_COUNTS[1:]:
                more = run_case(
                    parse_case(nine_wing_case_data(ar, tr, bending=n, torsion=n)), method="k"
                )
                count_rows.append(
                    ComparisonRow(
                        case.name, f"k-method speed, {n}+{n} vs 1+1 modes", u_k, None, _speed(more)
                    )
                )
    plot_study_map(
        speed_map,
        ASPECT_RATIOS,
        THICKNESS_RATIOS,
        out / "chapter3_map.png",
        title="p-k flutter speed [m/s], strip theory",
    )
    text = (
        "Nine rectangular aluminium wings of 1 m chord (thesis section 3.5, after Berci & "
        "Cavallaro 2018): analytic cantilever modes (eq. 3.71, plate bending stiffness eq. "
        "3.67), strip theory with the exact Theodorsen function, sea-level air (1.225 "
        "kg/m^3; the source's density is not in the thesis). The thesis prints no flutter "
        "speeds for these wings (its figures 3.4-3.23 are not in the text), so the table "
        "compares the two solvers: reference = k-method, aeroflutter = p-k.",
    )
    counts = ("Effect of more assumed modes: reference = 1 bending + 1 torsion mode.",)
    return [
        ReportSection(
            "Chapter 3: nine strip-theory wings (k vs p-k)",
            text,
            tuple(rows),
            ("chapter3_map.png", *figures),
        ),
        ReportSection("Chapter 3: number of modes", counts, tuple(count_rows)),
    ], results


def _builtin_toml(name: str) -> dict[str, Any]:
    text = resources.files("aeroflutter.cases").joinpath("builtin", name).read_text("utf-8")
    return tomllib.loads(text)


def nastran_zero_damping(beam: str) -> tuple[float, float]:
    """Speed (m/s) and frequency (Hz) where the thesis's Nastran p-k damping crosses zero.

    Linear interpolation in its printed table (figure 4.35 or 4.51).
    """
    t = _builtin_toml("thesis_chapter4_nastran.toml")[beam]
    u, g, f = (np.array(t[key]) for key in ("velocity", "damping", "frequency_hz"))
    i = int(np.flatnonzero((g[:-1] < 0) & (g[1:] >= 0))[0])
    w = g[i] / (g[i] - g[i + 1])
    return float(u[i] + w * (u[i + 1] - u[i])), float(f[i] + w * (f[i + 1] - f[i]))


def thesis_polynomial_modes(beam: str, method: str, *, nodes: int = 201) -> Modes:
    """The thesis's own modal input: its printed frequencies and 4th-order shape fits.

    ``beam`` is "uniform" or "tapered", ``method`` one of "lumped-mass",
    "euler-bernoulli", "timoshenko" (thesis sections 4.4.1.1-4.4.2.3).
    """
    key = "uniform" if beam == "uniform" else "tapered"
    data = _builtin_toml("thesis_chapter4_modes.toml")[key][method]
    length = 3.0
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


def _thesis_route_speed(beam: str, method: str) -> float | None:
    """Flutter speed of the thesis's route on its own printed modal data (p-k)."""
    case = parse_case(beam_case_data(beam, "euler-bernoulli"))
    modes = thesis_polynomial_modes(beam, method)
    system = strip_system(
        case.wing, modes, density=case.flow.density, options=StripOptions(structural_mass="strips")
    )
    result = solve_system(case, system, "pk")
    return None if result.critical is None else result.critical.speed


def _poly_route_speed(case: Any) -> float | None:
    """The thesis's route: 4th-order polynomial shapes, strip-integrated mass (eq. 3.66)."""
    modes = polynomial_modes(wing_modes(case))
    system = strip_system(
        case.wing, modes, density=case.flow.density, options=StripOptions(structural_mass="strips")
    )
    result = solve_system(case, system, "pk")
    return None if result.critical is None else result.critical.speed


def chapter4_sections(out: Path, progress: Progress) -> tuple[list[ReportSection], dict[str, Any]]:
    """The two beams: strip theory on each modal method, against the thesis's Nastran p-k."""
    sections: list[ReportSection] = []
    results: dict[str, Any] = {}
    for beam, methods in (
        ("uniform", ("lumped-mass", "euler-bernoulli", "timoshenko", "analytic")),
        ("tapered", ("lumped-mass", "euler-bernoulli", "timoshenko")),
    ):
        nastran = NASTRAN_PK[beam]
        rows: list[ComparisonRow] = []
        figures: list[str] = []
        for method in methods:
            case = parse_case(beam_case_data(beam, method))
            for solver in ("k", "pk"):
                progress(f"  {beam} beam, {method} modes: {solver}")
                run = run_case(case, method=solver)
                results[f"chapter4/{beam}/{method}/{solver}"] = analysis_to_json(run)
                rows.append(
                    ComparisonRow(
                        f"{beam} beam",
                        f"flutter speed [m/s], {method}, {solver}",
                        nastran["speed"],
                        None,
                        _speed(run),
                        "reference: thesis's Nastran DLM p-k",
                    )
                )
                if solver == "pk":
                    rows.append(
                        ComparisonRow(
                            f"{beam} beam",
                            f"flutter frequency [Hz], {method}",
                            nastran["frequency_hz"],
                            None,
                            _frequency_hz(run),
                            "reference: thesis's Nastran DLM p-k",
                        )
                    )
                    if method == "euler-bernoulli":
                        fig = f"chapter4_{beam}_{method}_pk.png"
                        plot_vg_vf(
                            run.result,
                            out / fig,
                            title=f"{beam} beam: EB modes, p-k",
                            speed_label="U [m/s]",
                        )
                        figures.append(fig)
        u_table, f_table = nastran_zero_damping(beam)
        rows.insert(
            0,
            ComparisonRow(
                f"{beam} beam",
                "Nastran p-k flutter speed [m/s]",
                nastran["speed"],
                u_table,
                None,
                "thesis column: zero crossing of its printed table",
            ),
        )
        rows.insert(
            1,
            ComparisonRow(
                f"{beam} beam",
                "Nastran p-k flutter frequency [Hz]",
                nastran["frequency_hz"],
                f_table,
                None,
                "",
            ),
        )
        for method in ("lumped-mass", "euler-bernoulli", "timoshenko"):
            progress(f"  {beam} beam: the thesis's own {method} polynomials")
            rows.append(
                ComparisonRow(
                    f"{beam} beam",
                    f"p-k speed on the thesis's {method} polynomials",
                    nastran["speed"],
                    None,
                    _thesis_route_speed(beam, method),
                    _THESIS_ROUTE_NOTES.get((beam, method), _THESIS_ROUTE_NOTE),
                )
            )
        eb = parse_case(beam_case_data(beam, "euler-bernoulli"))
        eb_speed = _speed(run_case(eb, method="pk"))
        rows.append(
            ComparisonRow(
                f"{beam} beam",
                "p-k speed, polynomial-fit route vs nodal shapes",
                eb_speed,
                None,
                _poly_route_speed(eb),
                "the thesis's 4th-order fits, strip-integrated mass",
            )
        )
        for n in MODE_COUNTS[1:]:
            more = parse_case(beam_case_data(beam, "euler-bernoulli", bending=n, torsion=n))
            rows.append(
                ComparisonRow(
                    f"{beam} beam",
                    f"p-k speed, {n}+{n} vs 1+1 modes",
                    eb_speed,
                    None,
                    _speed(run_case(more, method="pk")),
                )
            )
        text = (
            f"The {beam} beam of thesis section 4.4 with the dimensions reconstructed in "
            "docs/thesis-inputs.md, strip theory (exact Theodorsen function, b_ref at 75 % span), "
            f"sea-level air. Reference: the thesis's MSC Nastran doublet-lattice p-k result, "
            f"{nastran['speed']} m/s at about {nastran['frequency_hz']} Hz, interpolated at "
            "zero damping from its tables (figures 4.35 and 4.51). Strip theory, without "
            "the tip loss of a finite wing, comes out below it, as the thesis concludes.",
        )
        sections.append(
            ReportSection(
                f"Chapter 4: {beam} beam, strip theory vs Nastran",
                text,
                tuple(rows),
                tuple(figures),
            )
        )
    sections.append(_agard_section())
    return sections, results


def _agard_section() -> ReportSection:
    """Tables 4.3 and 4.4 (AGARD 445.6): listed; the doublet lattice is not built yet."""
    t = _builtin_toml("thesis_chapter4_nastran.toml")["agard445_6"]
    rows = [
        ComparisonRow(
            "AGARD 445.6",
            f"mode {i + 1} frequency [Hz]",
            exp,
            nas,
            None,
            "reference: experiment; thesis: Nastran",
        )
        for i, (nas, exp) in enumerate(
            zip(t["mode_hz_nastran"], t["mode_hz_experiment"], strict=True)
        )
    ]
    rows.append(
        ComparisonRow(
            "AGARD 445.6",
            "flutter speed [m/s]",
            t["flutter_speed_experiment"],
            t["flutter_speed_nastran"],
            None,
            "reference: experiment",
        )
    )
    rows.append(
        ComparisonRow(
            "AGARD 445.6",
            "flutter frequency [Hz]",
            t["flutter_frequency_hz_experiment"],
            t["flutter_frequency_hz_nastran"],
            None,
            "reference: experiment",
        )
    )
    text = (
        "The thesis's tables 4.3 and 4.4: MSC Nastran (doublet lattice) against the wind "
        "tunnel for the weakened AGARD 445.6 wing. aeroflutter takes the wing's modes as "
        "given (Yates' calculated modes, cases/builtin/agard445), so the frequency rows "
        "have no aeroflutter value; its doublet-lattice flutter results at every subsonic "
        "test point, M = 0.901 included, are in the AGARD 445.6 section below.",
    )
    return ReportSection("Chapter 4: AGARD 445.6 (thesis tables 4.3, 4.4)", text, tuple(rows))


_DLM_GRIDS = ((8, 24), (12, 36))  # chordwise x spanwise boxes of the beams' lattices


def dlm_sections(out: Path, progress: Progress) -> tuple[list[ReportSection], dict[str, Any]]:
    """The doublet-lattice runs: the chapter-4 beams and AGARD 445.6 against the thesis's
    Nastran results and the wind tunnel."""
    results: dict[str, Any] = {}
    rows: list[ComparisonRow] = []
    figures: list[str] = []
    for beam in ("uniform", "tapered"):
        nastran = NASTRAN_PK[beam]
        for nc, ns in _DLM_GRIDS:
            progress(f"  {beam} beam, doublet lattice {nc} x {ns} boxes: p-k")
            data = beam_case_data(beam, "euler-bernoulli")
            data["aero"] = {"model": "dlm", "chordwise_boxes": nc, "spanwise_boxes": ns}
            run = run_case(parse_case(data), method="pk")
            results[f"dlm/{beam}/{nc}x{ns}"] = analysis_to_json(run)
            grid = f"EB modes, DLM {nc} x {ns}"
            rows.append(
                ComparisonRow(
                    f"{beam} beam",
                    f"flutter speed [m/s], {grid}",
                    nastran["speed"],
                    None,
                    _speed(run),
                    "reference: thesis's Nastran DLM p-k",
                )
            )
            rows.append(
                ComparisonRow(
                    f"{beam} beam",
                    f"flutter frequency [Hz], {grid}",
                    nastran["frequency_hz"],
                    None,
                    _frequency_hz(run),
                )
            )
            if (nc, ns) == _DLM_GRIDS[-1]:
                fig = f"dlm_{beam}_pk.png"
                plot_vg_vf(
                    run.result,
                    out / fig,
                    title=f"{beam} beam: EB modes, DLM, p-k",
                    speed_label="U [m/s]",
                )
                figures.append(fig)
    beams = ReportSection(
        "Chapter 4: the beams with aeroflutter's doublet lattice",
        (
            "The thesis's Nastran comparison run inside aeroflutter: Euler-Bernoulli modes "
            "(200 elements, 1 bending + 1 torsion), beam spline (rigid chords), doublet "
            "lattice on the beam's planform, p-k. Nastran's own modes came from a TET10 "
            "solid model with 3 % higher bending frequency on the uniform beam (5.9135 "
            "against 5.742 rad/s), which accounts for part of the remaining difference.",
        ),
        tuple(rows),
        tuple(figures),
    )
    return [beams, _agard_dlm_section(out, progress, results)], results


def _agard_dlm_section(out: Path, progress: Progress, results: dict[str, Any]) -> ReportSection:
    base = resources.files("aeroflutter.cases").joinpath("builtin", "agard445")
    table = np.genfromtxt(str(base.joinpath("flutter_experiment.csv")), delimiter=",", names=True)
    thesis = _builtin_toml("thesis_chapter4_nastran.toml")["agard445_6"]
    rows: list[ComparisonRow] = []
    figures: list[str] = []
    for point in table:
        mach, rho = float(point["mach"]), float(point["density_kg_m3"])
        if mach > 0.91:  # transonic dip: linear potential flow does not apply
            continue
        progress(f"  AGARD 445.6, M = {mach:g}: doublet lattice, p-k")
        case = parse_case(agard_case_data(mach, rho, base=str(base)))
        run = run_case(case, method="pk")
        results[f"agard445/{mach:g}"] = analysis_to_json(run)
        at_0901 = abs(mach - 0.901) < 1e-9
        rows.append(
            ComparisonRow(
                "AGARD 445.6",
                f"flutter speed [m/s], M = {mach:g}",
                float(point["flutter_speed_m_s"]),
                thesis["flutter_speed_nastran"] if at_0901 else None,
                _speed(run),
                "reference: experiment; thesis: Nastran",
            )
        )
        rows.append(
            ComparisonRow(
                "AGARD 445.6",
                f"flutter frequency [Hz], M = {mach:g}",
                float(point["flutter_frequency_hz"]),
                thesis["flutter_frequency_hz_nastran"] if at_0901 else None,
                _frequency_hz(run),
            )
        )
        if at_0901:
            fig = "dlm_agard445_m0901_pk.png"
            plot_vg_vf(
                run.result,
                out / fig,
                title="AGARD 445.6, M = 0.901: DLM, p-k",
                speed_label="U [m/s]",
            )
            figures.append(fig)
    return ReportSection(
        "AGARD 445.6 weakened wing: aeroflutter's doublet lattice against the wind tunnel",
        (
            "Yates' four calculated modes (modal data at 121 points, infinite-plate spline), "
            "doublet lattice 8 x 16 boxes on the semispan with its wall image, p-k at each "
            "test point's Mach number and density. The thesis's tables 4.3-4.4 compare "
            "MSC Nastran with the experiment at M = 0.901 (its column 'thesis'). Points at "
            "M > 0.91 are in the transonic dip, where linear potential flow does not hold.",
        ),
        tuple(rows),
        tuple(figures),
    )
