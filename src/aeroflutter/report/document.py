"""Markdown and self-contained HTML reports, their comparison tables and the terminal
table of ``reproduce``.

Each section's rows go into up to three tables by their role
(:data:`aeroflutter.records.comparison.Role`): against external references, aeroflutter's
internal cross-checks (what is compared with what), and published values not computed
here. Every judged row carries its tolerance, the reason for it and its verdict; a
summary with the counts and a contents list open the report.
"""

from __future__ import annotations

import base64
import html
import re
import textwrap
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from aeroflutter.records.comparison import (
    ComparisonRow,
    Tolerance,
    count_verdicts,
    row_to_json,
)

__all__ = [
    "TERMINAL_WIDTH",
    "ComparisonRow",
    "ReportSection",
    "Tolerance",
    "comparison_json",
    "comparison_table_text",
    "summary_line",
    "write_report",
]

TERMINAL_WIDTH = 100


@dataclass(frozen=True, slots=True)
class ReportSection:
    """A report section: a heading, paragraphs of markdown-free text, rows and figures."""

    heading: str
    paragraphs: tuple[str, ...] = ()
    rows: tuple[ComparisonRow, ...] = ()
    figures: tuple[str, ...] = ()  # file names inside the output folder


_MARKDOWN_SPECIAL = "\\`*_{}[]<>()#+-.!|$~"


def markdown_escape(text: str) -> str:
    """``text`` with every Markdown (and math) metacharacter backslash-escaped, one line.

    Examples
    --------
    >>> print(markdown_escape("a*b_$x$ | [c](d)"))
    a\\*b\\_\\$x\\$ \\| \\[c\\]\\(d\\)
    """
    flat = " ".join(text.splitlines())
    return "".join("\\" + ch if ch in _MARKDOWN_SPECIAL else ch for ch in flat)


def _fmt(value: float | None, digits: int = 5) -> str:
    return "-" if value is None else f"{value:.{digits}g}"


def _pct(value: float | None) -> str:
    return "-" if value is None else f"{100.0 * value:+.3f} %"


def _tol(tolerance: Tolerance | None) -> str:
    return "-" if tolerance is None else tolerance.text


def _reason(tolerance: Tolerance | None) -> str:
    return "" if tolerance is None else tolerance.reason


# (heading, header, cells) of each table kind
_REFERENCE_HEADER = (
    "case",
    "quantity",
    "aeroflutter",
    "reference",
    "thesis",
    "rel. diff.",
    "tolerance",
    "verdict",
    "why this tolerance",
    "note",
)
_CHECK_HEADER = (
    "case",
    "quantity",
    "aeroflutter",
    "compared with",
    "its value",
    "rel. diff.",
    "tolerance",
    "verdict",
    "why this tolerance",
    "note",
)
_PUBLISHED_HEADER = ("case", "quantity", "published value", "thesis", "source")


def _reference_cells(r: ComparisonRow) -> tuple[str, ...]:
    return (
        r.case,
        r.quantity,
        _fmt(r.aeroflutter),
        _fmt(r.reference),
        _fmt(r.thesis),
        _pct(r.relative_difference),
        _tol(r.tolerance),
        r.verdict,
        _reason(r.tolerance),
        r.note,
    )


def _check_cells(r: ComparisonRow) -> tuple[str, ...]:
    return (
        r.case,
        r.quantity,
        _fmt(r.aeroflutter),
        r.against or "-",
        _fmt(r.reference),
        _pct(r.relative_difference),
        _tol(r.tolerance),
        r.verdict,
        _reason(r.tolerance),
        r.note,
    )


def _published_cells(r: ComparisonRow) -> tuple[str, ...]:
    return (r.case, r.quantity, _fmt(r.reference), _fmt(r.thesis), r.note)


_TABLES = (
    ("reference", "Against references", _REFERENCE_HEADER, _reference_cells),
    (
        "cross-check",
        "Internal cross-checks (aeroflutter against itself)",
        _CHECK_HEADER,
        _check_cells,
    ),
    ("published", "Published values (not computed here)", _PUBLISHED_HEADER, _published_cells),
)


def summary_line(rows: Sequence[ComparisonRow]) -> str:
    """``N checks: W within tolerance, O outside`` (and those without a verdict)."""
    n = count_verdicts(rows)
    text = f"{n['checks']} checks: {n['within']} within tolerance, {n['outside']} outside"
    if n["other"]:
        text += f", {n['other']} without a verdict"
    return text


def comparison_table_text(rows: Sequence[ComparisonRow], width: int = TERMINAL_WIDTH) -> str:
    """What ``reproduce`` prints: the summary and one line per judged row (case,
    quantity, ours, what it is compared with, relative difference, tolerance, verdict),
    wrapped to ``width`` columns; notes and reasons are in the report files."""
    header = ("case", "quantity", "ours", "against", "rel. diff.", "tol.", "verdict")
    cells = [header]
    for r in rows:
        if not r.judged:
            continue
        against = _fmt(r.reference) if r.role == "reference" else f"{r.against}"
        verdict = "OUTSIDE" if r.verdict == "outside" else r.verdict
        diff = "-" if r.relative_difference is None else f"{100 * r.relative_difference:+.2f} %"
        cells.append(
            (r.case, r.quantity, _fmt(r.aeroflutter), against, diff, _tol(r.tolerance), verdict)
        )
    fixed = [max(len(c[i]) for c in cells) for i in range(len(header))]
    case_w, against_w = min(fixed[0], 18), min(fixed[3], 14)
    others = sum(fixed[i] for i in (2, 4, 5, 6)) + 2 * (len(header) - 1)
    quantity_w = max(12, width - others - case_w - against_w)
    widths = [case_w, quantity_w, fixed[2], against_w, fixed[4], fixed[5], fixed[6]]
    lines = [summary_line(rows), ""]
    for k, c in enumerate(cells):
        columns = [
            textwrap.wrap(c[i], widths[i], break_on_hyphens=False) or [""] for i in range(len(c))
        ]
        for j in range(max(len(col) for col in columns)):
            parts = [
                (col[j] if j < len(col) else "").ljust(widths[i]) for i, col in enumerate(columns)
            ]
            lines.append("  ".join(parts).rstrip())
        if k == 0:
            lines.append("  ".join("-" * w for w in widths))
    outside = [r for r in rows if r.verdict == "outside"]
    if outside:
        lines.append("")
        lines.append(f"outside tolerance ({len(outside)}): see the report's summary for why")
    return "\n".join(lines)


def _anchor(index: int, heading: str) -> str:
    slug = re.sub(r"[^a-z0-9]+", "-", heading.lower()).strip("-")
    return f"s{index + 1}-{slug}"[:60]


_NUMBER = re.compile(r"[-+±]?[0-9.e+-]*( %)?")


def _markdown_cell(text: str) -> str:
    """A table cell: a number (or "-") as printed, other text escaped."""
    if not text:
        return " "
    return text if _NUMBER.fullmatch(text) else markdown_escape(text)


def _markdown_table(header: tuple[str, ...], cells: list[tuple[str, ...]]) -> list[str]:
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(_markdown_cell(x) for x in c) + " |" for c in cells]
    return out


def _html_table(header: tuple[str, ...], cells: list[tuple[str, ...]]) -> str:
    verdict = header.index("verdict") if "verdict" in header else -1
    head = "".join(f"<th>{html.escape(h)}</th>" for h in header)
    body = []
    for c in cells:
        tds = []
        for i, x in enumerate(c):
            cls = f" class='verdict {x.replace(' ', '-')}'" if i == verdict else ""
            tds.append(f"<td{cls}>{html.escape(x)}</td>")
        body.append("<tr>" + "".join(tds) + "</tr>")
    return f"<table><thead><tr>{head}</tr></thead><tbody>{''.join(body)}</tbody></table>"


_CSS = (
    "body{font-family:sans-serif;max-width:80em;margin:2em auto;line-height:1.4}"
    "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:3px 8px;"
    "font-size:90%;vertical-align:top}th{background:#eee}img{max-width:100%;"
    "border:1px solid #ddd}td.within{background:#e3f4e3}td.outside{background:#fbe0e0;"
    "font-weight:bold}p.summary{font-size:110%;font-weight:bold}"
)


def _outside_list(sections: Sequence[ReportSection]) -> list[tuple[str, ComparisonRow]]:
    return [(s.heading, r) for s in sections for r in s.rows if r.judged and r.verdict == "outside"]


def _outside_text(heading: str, r: ComparisonRow) -> str:
    against = f"the reference {_fmt(r.reference)}" if r.role == "reference" else r.against
    return (
        f"{heading}: {r.case}, {r.quantity}: {_fmt(r.aeroflutter)} against {against} "
        f"({_pct(r.relative_difference)}, tolerance {_tol(r.tolerance)})"
    )


def write_report(folder: Path, title: str, sections: Sequence[ReportSection]) -> None:
    """Write ``report.md`` and a self-contained ``report.html`` (figures embedded): the
    summary of the verdicts, the contents, then each section with its tables."""
    rows = [r for s in sections for r in s.rows]
    summary = summary_line(rows)
    outside = _outside_list(sections)
    anchors = [_anchor(i, s.heading) for i, s in enumerate(sections)]
    md = [
        f"# {markdown_escape(title)}",
        "",
        "## Summary",
        "",
        f"**{markdown_escape(summary)}**",
        "",
    ]
    parts = [
        f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>"
        f"{html.escape(title)}</title><style>{_CSS}</style></head><body>"
        f"<h1>{html.escape(title)}</h1><h2 id='summary'>Summary</h2>"
        f"<p class='summary'>{html.escape(summary)}</p>"
    ]
    if outside:
        md += ["Outside tolerance:", ""]
        md += [f"- {markdown_escape(_outside_text(h, r))}" for h, r in outside]
        md.append("")
        items = "".join(f"<li>{html.escape(_outside_text(h, r))}</li>" for h, r in outside)
        parts.append(f"<p>Outside tolerance:</p><ul>{items}</ul>")
    md += ["## Contents", ""]
    md += [
        f"- [{markdown_escape(s.heading)}](#{a})" for s, a in zip(sections, anchors, strict=True)
    ]
    md.append("")
    links = "".join(
        f"<li><a href='#{a}'>{html.escape(s.heading)}</a></li>"
        for s, a in zip(sections, anchors, strict=True)
    )
    parts.append(f"<h2 id='contents'>Contents</h2><ul>{links}</ul>")
    for s, a in zip(sections, anchors, strict=True):
        md += [f'<a id="{a}"></a>', "", f"## {markdown_escape(s.heading)}", ""]
        parts.append(f"<h2 id='{a}'>{html.escape(s.heading)}</h2>")
        for p in s.paragraphs:
            md += [p, ""]
            parts.append(f"<p>{html.escape(p)}</p>")
        for role, heading, header, cells_of in _TABLES:
            chosen = [r for r in s.rows if r.role == role]
            if not chosen:
                continue
            cells = [cells_of(r) for r in chosen]
            md += [f"### {markdown_escape(heading)}", ""] + _markdown_table(header, cells) + [""]
            parts.append(f"<h3>{html.escape(heading)}</h3>" + _html_table(header, cells))
        for fig in s.figures:
            md += [f"![{fig}]({fig})", ""]
            data = base64.b64encode((folder / fig).read_bytes()).decode("ascii")
            parts.append(
                f"<p><img alt='{html.escape(fig)}' src='data:image/png;base64,{data}'></p>"
            )
    parts.append("</body></html>")
    (folder / "report.md").write_text("\n".join(md), encoding="utf-8")
    (folder / "report.html").write_text("".join(parts), encoding="utf-8")


def comparison_json(sections: Sequence[ReportSection]) -> dict[str, Any]:
    """The report's comparison for results.json: ``summary`` (the counts and the rows
    outside tolerance) and ``rows`` (each with its section, role, values, tolerance,
    reason and verdict)."""
    rows = [r for s in sections for r in s.rows]
    return {
        "summary": {
            **count_verdicts(rows),
            "published": sum(not r.judged for r in rows),
            "outside_tolerance": [_outside_text(h, r) for h, r in _outside_list(sections)],
        },
        "rows": [row_to_json(r, section=s.heading) for s in sections for r in s.rows],
    }
