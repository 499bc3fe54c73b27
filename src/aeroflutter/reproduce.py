"""``aeroflutter reproduce``: every thesis case, against its references, into one report.

The studies of the built-in plan (:mod:`aeroflutter.studies.plan`) compute; the report
(:mod:`aeroflutter.report.studies`) renders their results.
"""

from __future__ import annotations

from pathlib import Path

from aeroflutter.pipeline.progress import progress_items
from aeroflutter.report.document import ComparisonRow, comparison_json, write_report
from aeroflutter.report.json_text import strict_json
from aeroflutter.report.studies import render_sections
from aeroflutter.studies.data import Progress
from aeroflutter.studies.plan import load_plan, run_study

__all__ = ["reproduce"]


def reproduce(out: Path, *, progress: Progress = print) -> list[ComparisonRow]:
    """Run every study of the built-in plan into ``out`` (report.md, report.html,
    results.json with the report's ``comparison``, plots); return the comparison rows."""
    plan = load_plan()
    specs = progress_items(plan.studies, "reproduce", total=len(plan.studies), unit="study")
    studies = [run_study(spec, progress) for spec in specs]
    sections = render_sections(studies, out)
    write_report(out, plan.title, sections)
    results = {key: value for study in studies for key, value in study.results}
    results["comparison"] = comparison_json(sections)
    (out / "results.json").write_text(strict_json(results), encoding="utf-8")
    return [row for s in sections for row in s.rows]
