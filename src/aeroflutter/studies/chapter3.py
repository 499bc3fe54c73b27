"""Thesis chapter 3: the nine rectangular strip-theory wings (k vs p-k, mode counts)."""

from __future__ import annotations

import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from aeroflutter.cases.loader import parse_case
from aeroflutter.pipeline import run_case
from aeroflutter.records.json_record import analysis_to_json
from aeroflutter.studies import data as study
from aeroflutter.studies.solved import critical_frequency_hz, critical_speed, flutter_rows, vg_plot
from aeroflutter.studies.thesis_wings import (
    SEA_LEVEL_DENSITY,
    nine_wing_case_data,
    nine_wing_study_data,
)

__all__ = ["NineWingStudy", "compute_nine_wings"]


@dataclass(frozen=True, slots=True)
class NineWingStudy:
    """The AR x TR wings; ``mode_counts`` n give n bending + n torsion modes (the first
    is the reference of the mode-count table); ``tolerances``: ``methods`` (p-k against k),
    ``mode_count`` (more modes against the first count)."""

    aspect_ratios: tuple[float, ...]
    thickness_ratios: tuple[float, ...]
    mode_counts: tuple[int, ...] = (1, 2, 3)
    tolerances: study.Tolerances = ()


_TEXT = (
    "Nine rectangular aluminium wings of 1 m chord (thesis section 3.5, after Berci & "
    "Cavallaro 2018): analytic cantilever modes (eq. 3.71, plate bending stiffness eq. "
    "3.67), strip theory with the exact Theodorsen function, sea-level air ({density:g} "
    "kg/m^3; the source's density is not in the thesis). The thesis prints no flutter "
    "speeds for these wings (its figures 3.4-3.23 are not in the text), so the table "
    "checks the two solvers against each other: p-k against the k-method."
)
_COUNTS = "Effect of more assumed modes: each against {n} bending + {n} torsion mode."
_STUDY = (
    "The same wings run again as a parametric study (aeroflutter sweep) on a Dask "
    "LocalCluster of {workers} worker processes: the axes are the aspect ratio "
    "(semi-span = AR x chord / 2) and the thickness ratio (root and tip thickness), k and "
    "p-k on each. The rows are read back from the study's Parquet file and checked "
    "against the serial runs above; the speed map is drawn from the Parquet file."
)
STUDY_WORKERS = 2
"""Worker processes of the chapter's study."""


def _nine_wing_study(spec: NineWingStudy, base: int) -> Any:
    """Run the nine wings as a study on a LocalCluster; its Parquet rows as a table."""
    from aeroflutter.sweep.engine import run_study
    from aeroflutter.sweep.store import ResultStore
    from aeroflutter.sweep.study import parse_study

    data = nine_wing_study_data(spec.aspect_ratios, spec.thickness_ratios)
    document = nine_wing_case_data(1.0, 0.01, bending=base, torsion=base)
    with tempfile.TemporaryDirectory(prefix="aeroflutter-chapter3-") as folder:
        sweep = parse_study(data, study_dir=Path(folder), base_document=document)
        run_study(sweep, Path(folder) / "study", workers=STUDY_WORKERS)
        return ResultStore(sweep, Path(folder) / "study").table().to_pylist()


def _study_rows(
    spec: NineWingStudy, base: int, serial: dict[tuple[float, float, str], float | None]
) -> tuple[list[study.Row], np.ndarray]:
    """The study's flutter speeds against the serial ones, and its p-k speed map."""
    rows, speed_map = [], np.full((len(spec.aspect_ratios), len(spec.thickness_ratios)), np.nan)
    for row in _nine_wing_study(spec, base):
        ar, tr, method = row["aspect ratio"], row["thickness ratio"], row["method"]
        speed = row["flutter_speed"]
        if method == "pk" and speed is not None:
            i, j = spec.aspect_ratios.index(ar), spec.thickness_ratios.index(tr)
            speed_map[i, j] = speed
        rows.append(
            study.Row(
                f"AR {ar:g}, TR {tr:g}",
                f"{'p-k' if method == 'pk' else 'k-method'} flutter speed [m/s], Dask study",
                serial[(ar, tr, method)],
                None,
                speed,
                role="cross-check",
                against="serial run",
                tolerance=study.tolerance(spec.tolerances, "study"),
            )
        )
    return rows, speed_map


def compute_nine_wings(
    spec: NineWingStudy, progress: study.Progress = study.quiet
) -> study.StudyResult:
    """k and p-k on each wing, the mode-count rows, the V-g plots and the speed map."""
    rows: list[study.Row] = []
    count_rows: list[study.Row] = []
    plots = []
    results = []
    serial_speeds: dict[tuple[float, float, str], float | None] = {}
    base, *more_counts = spec.mode_counts
    for ar in spec.aspect_ratios:
        for tr in spec.thickness_ratios:
            case = parse_case(nine_wing_case_data(ar, tr, bending=base, torsion=base))
            progress(f"  {case.name}: k and p-k")
            k_run = run_case(case, method="k")
            pk_run = run_case(case, method="pk")
            tag = f"ar{ar:g}_tr{tr:g}".replace(".", "p")
            results.append((f"chapter3/{tag}/k", analysis_to_json(k_run)))
            results.append((f"chapter3/{tag}/pk", analysis_to_json(pk_run)))
            u_k, u_pk = critical_speed(k_run), critical_speed(pk_run)
            serial_speeds[(ar, tr, "k")], serial_speeds[(ar, tr, "pk")] = u_k, u_pk
            methods = study.tolerance(spec.tolerances, "methods")
            rows += flutter_rows(
                case.name,
                pk_run,
                ", p-k",
                (u_k, critical_frequency_hz(k_run)),
                note="p-k against the k-method ({u_k} m/s)",
                values=(("u_k", None if u_k is None else round(u_k, 2)),),
                tolerances=(methods, methods),
                role="cross-check",
                against="k-method",
            )
            plots.append(
                vg_plot(
                    pk_run, f"chapter3_{tag}_pk.png", f"{case.name}: p-k, strip theory", "U [m/s]"
                )
            )
            for n in more_counts:
                more = run_case(
                    parse_case(nine_wing_case_data(ar, tr, bending=n, torsion=n)), method="k"
                )
                count_rows.append(
                    study.Row(
                        case.name,
                        f"k-method flutter speed [m/s], {n}+{n} modes",
                        u_k,
                        None,
                        critical_speed(more),
                        role="cross-check",
                        against=f"{base}+{base} modes",
                        tolerance=study.tolerance(spec.tolerances, "mode_count"),
                    )
                )
    study_rows, speed_map = _study_rows(spec, base, serial_speeds)
    speed_plot = study.MapPlot(
        "chapter3_map.png",
        "p-k flutter speed [m/s], strip theory (from the Dask study's Parquet file)",
        tuple(tuple(float(v) for v in row) for row in speed_map),
        tuple(spec.aspect_ratios),
        tuple(spec.thickness_ratios),
        "aspect ratio",
        "thickness ratio",
    )
    return study.StudyResult(
        (
            study.Section(
                "Chapter 3: nine strip-theory wings (k vs p-k)",
                (_TEXT,),
                (("density", SEA_LEVEL_DENSITY),),
                tuple(rows),
                (speed_plot, *plots),
            ),
            study.Section(
                "Chapter 3: number of modes", (_COUNTS,), (("n", base),), tuple(count_rows)
            ),
            study.Section(
                "Chapter 3: the nine wings as a Dask study",
                (_STUDY,),
                (("workers", STUDY_WORKERS),),
                tuple(study_rows),
            ),
        ),
        tuple(results),
    )
