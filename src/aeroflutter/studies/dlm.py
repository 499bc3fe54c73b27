"""aeroflutter's doublet lattice on the thesis's cases: the chapter-4 beams against its
Nastran p-k, and AGARD 445.6 against the wind tunnel (with the thesis's tables 4.3-4.4)."""

from __future__ import annotations

from dataclasses import dataclass

from aeroflutter.cases.loader import parse_case
from aeroflutter.pipeline import run_case
from aeroflutter.records.json_record import analysis_to_json
from aeroflutter.studies.data import Progress, Row, Section, StudyResult, quiet
from aeroflutter.studies.references import builtin_csv, builtin_path, builtin_toml, nastran_pk
from aeroflutter.studies.solved import flutter_rows, vg_plot
from aeroflutter.studies.thesis_wings import agard_case_data, beam_case_data

__all__ = ["AgardStudy", "BeamDlmStudy", "compute_agard", "compute_beam_dlm"]


@dataclass(frozen=True, slots=True)
class BeamDlmStudy:
    """The beams on Euler-Bernoulli modes with the doublet lattice, p-k, on each of
    ``boxes`` (chordwise, spanwise); the V-g plot of the last grid."""

    beams: tuple[str, ...] = ("uniform", "tapered")
    boxes: tuple[tuple[int, int], ...] = ((8, 24), (12, 36))


_BEAMS_TEXT = (
    "The thesis's Nastran comparison run inside aeroflutter: Euler-Bernoulli modes "
    "(200 elements, 1 bending + 1 torsion), beam spline (rigid chords), doublet "
    "lattice on the beam's planform, p-k. Nastran's own modes came from a TET10 "
    "solid model with {nastran_bending_pct:.0f} % higher bending frequency on the uniform "
    "beam ({nastran_bending:.5g} against our {ours_bending:.4g} rad/s), which accounts for "
    "part of the remaining difference."
)


def compute_beam_dlm(spec: BeamDlmStudy, progress: Progress = quiet) -> StudyResult:
    """Rows, plots and results.json entries of the beams' doublet-lattice runs."""
    rows: list[Row] = []
    plots = []
    results = []
    ours_bending: dict[str, float] = {}
    for beam in spec.beams:
        nastran = nastran_pk(beam)
        for nc, ns in spec.boxes:
            progress(f"  {beam} beam, doublet lattice {nc} x {ns} boxes: p-k")
            data = beam_case_data(beam, "euler-bernoulli")
            data["aero"] = {"model": "dlm", "chordwise_boxes": nc, "spanwise_boxes": ns}
            run = run_case(parse_case(data), method="pk")
            ours_bending[beam] = run.modes[0].frequency
            results.append((f"dlm/{beam}/{nc}x{ns}", analysis_to_json(run)))
            rows += flutter_rows(
                f"{beam} beam",
                run,
                f", EB modes, DLM {nc} x {ns}",
                (nastran["speed"], nastran["frequency_hz"]),
                note="reference: thesis's Nastran DLM p-k",
            )
        title = f"{beam} beam: EB modes, DLM, p-k"
        plots.append(vg_plot(run, f"dlm_{beam}_pk.png", title, "U [m/s]"))
    nastran_bending = float(
        builtin_toml("thesis_chapter4_modes.toml")["uniform"]["nastran"]["bending"]
    )
    ours = ours_bending.get("uniform")
    values = (
        ("nastran_bending", nastran_bending),
        ("ours_bending", ours),
        ("nastran_bending_pct", None if ours is None else 100 * (nastran_bending - ours) / ours),
    )
    section = Section(
        "Chapter 4: the beams with aeroflutter's doublet lattice",
        (_BEAMS_TEXT,),
        values,
        tuple(rows),
        tuple(plots),
    )
    return StudyResult((section,), tuple(results))


@dataclass(frozen=True, slots=True)
class AgardStudy:
    """AGARD 445.6 at each experimental test point up to ``max_mach``, p-k; the V-g plot
    and the thesis's Nastran column at ``thesis_mach`` (its tables 4.3-4.4)."""

    max_mach: float = 0.91
    thesis_mach: float = 0.901
    boxes: tuple[int, int] = (8, 16)


_AGARD_TEXT = (
    "Yates' four calculated modes (modal data at 121 points, infinite-plate spline), "
    "doublet lattice {nc} x {ns} boxes on the semispan with its wall image, p-k at each "
    "test point's Mach number and density. The thesis's tables 4.3 and 4.4 compare MSC "
    "Nastran (doublet lattice) with the wind tunnel at M = {thesis_mach:g} (its column "
    "'thesis'); aeroflutter takes the wing's modes as given (cases/builtin/agard445), so "
    "the frequency rows and the tables' own flutter rows have no aeroflutter value: its "
    "results are in the rows by Mach number. Points at M > {max_mach:g} are in the "
    "transonic dip, where linear potential flow does not hold."
)


def _table_rows() -> list[Row]:
    """The thesis's tables 4.3 (mode frequencies) and 4.4 (flutter): Nastran vs experiment."""
    t = builtin_toml("thesis_chapter4_nastran.toml")["agard445_6"]
    rows = [
        Row(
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
    for quantity, key in (
        ("flutter speed [m/s]", "flutter_speed"),
        ("flutter frequency [Hz]", "flutter_frequency_hz"),
    ):
        rows.append(
            Row(
                "AGARD 445.6",
                quantity,
                t[f"{key}_experiment"],
                t[f"{key}_nastran"],
                None,
                "reference: experiment",
            )
        )
    return rows


def compute_agard(spec: AgardStudy, progress: Progress = quiet) -> StudyResult:
    """AGARD 445.6 by the doublet lattice at the subsonic test points."""
    base = str(builtin_path("agard445"))
    table = builtin_csv("agard445/flutter_experiment.csv")
    thesis = builtin_toml("thesis_chapter4_nastran.toml")["agard445_6"]
    rows = _table_rows()
    plots = []
    results = []
    nc, ns = spec.boxes
    for point in table:
        mach, rho = float(point["mach"]), float(point["density_kg_m3"])
        if mach > spec.max_mach:
            continue
        progress(f"  AGARD 445.6, M = {mach:g}: doublet lattice, p-k")
        case = parse_case(
            agard_case_data(mach, rho, base=base, chordwise_boxes=nc, spanwise_boxes=ns)
        )
        run = run_case(case, method="pk")
        results.append((f"agard445/{mach:g}", analysis_to_json(run)))
        at_thesis = abs(mach - spec.thesis_mach) < 1e-9
        nastran = (thesis["flutter_speed_nastran"], thesis["flutter_frequency_hz_nastran"])
        rows += flutter_rows(
            "AGARD 445.6",
            run,
            f", M = {mach:g}",
            (float(point["flutter_speed_m_s"]), float(point["flutter_frequency_hz"])),
            nastran if at_thesis else (None, None),
            note="reference: experiment; thesis: Nastran",
        )
        if at_thesis:
            file = f"dlm_agard445_m{mach:g}_pk.png".replace(".", "", 1)
            title = f"AGARD 445.6, M = {mach:g}: DLM, p-k"
            plots.append(vg_plot(run, file, title, "U [m/s]"))
    section = Section(
        "AGARD 445.6 weakened wing: aeroflutter's doublet lattice against the wind tunnel",
        (_AGARD_TEXT,),
        (("nc", nc), ("ns", ns), ("thesis_mach", spec.thesis_mach), ("max_mach", spec.max_mach)),
        tuple(rows),
        tuple(plots),
    )
    return StudyResult((section,), tuple(results))
