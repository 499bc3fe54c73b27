"""Markdown and self-contained HTML reports and the comparison table."""

from __future__ import annotations

import base64
import html
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from aeroflutter.records.comparison import ComparisonRow

__all__ = [
    "ComparisonRow",
    "ReportSection",
    "comparison_table_text",
    "write_report",
]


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


_HEADER = ("case", "quantity", "reference", "thesis", "aeroflutter", "rel. diff.")


def _number_cells(r: ComparisonRow) -> tuple[str, str, str, str]:
    """The row's reference, thesis, aeroflutter and relative-difference cells."""
    return _fmt(r.reference), _fmt(r.thesis), _fmt(r.aeroflutter), _pct(r.relative_difference)


def comparison_table_text(rows: Sequence[ComparisonRow]) -> str:
    """A fixed-width table of the rows (what ``reproduce`` prints)."""
    cells = [_HEADER] + [(r.case, r.quantity, *_number_cells(r)) for r in rows]
    widths = [max(len(c[i]) for c in cells) for i in range(len(_HEADER))]
    lines = ["  ".join(c[i].ljust(widths[i]) for i in range(len(_HEADER))) for c in cells]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines)


def _markdown_table(rows: Sequence[ComparisonRow]) -> list[str]:
    out = ["| " + " | ".join((*_HEADER, "note")) + " |", "|" + "---|" * (len(_HEADER) + 1)]
    for r in rows:
        escaped = (markdown_escape(r.case), markdown_escape(r.quantity))
        cells = (*escaped, *_number_cells(r), markdown_escape(r.note))
        out.append("| " + " | ".join(cells) + " |")
    return out


def _html_table(rows: Sequence[ComparisonRow]) -> str:
    head = "".join(f"<th>{h}</th>" for h in (*_HEADER, "note"))
    body = "".join(
        "<tr>"
        + "".join(
            f"<td>{html.escape(x)}</td>" for x in (r.case, r.quantity, *_number_cells(r), r.note)
        )
        + "</tr>"
        for r in rows
    )
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


_CSS = (
    "body{font-family:sans-serif;max-width:70em;margin:2em auto;line-height:1.4}"
    "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:3px 8px;"
    "font-size:90%}th{background:#eee}img{max-width:100%;border:1px solid #ddd}"
)


def write_report(folder: Path, title: str, sections: Sequence[ReportSection]) -> None:
    """Write ``report.md`` and a self-contained ``report.html`` (figures embedded)."""
    md = [f"# {markdown_escape(title)}", ""]
    parts = [
        f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{html.escape(title)}"
        f"</title><style>{_CSS}</style></head><body><h1>{html.escape(title)}</h1>"
    ]
    for s in sections:
        md += [f"## {markdown_escape(s.heading)}", ""]
        parts.append(f"<h2>{html.escape(s.heading)}</h2>")
        for p in s.paragraphs:
            md += [p, ""]
            parts.append(f"<p>{html.escape(p)}</p>")
        if s.rows:
            md += _markdown_table(s.rows) + [""]
            parts.append(_html_table(s.rows))
        for fig in s.figures:
            md += [f"![{fig}]({fig})", ""]
            data = base64.b64encode((folder / fig).read_bytes()).decode("ascii")
            parts.append(
                f"<p><img alt='{html.escape(fig)}' src='data:image/png;base64,{data}'></p>"
            )
    parts.append("</body></html>")
    (folder / "report.md").write_text("\n".join(md), encoding="utf-8")
    (folder / "report.html").write_text("".join(parts), encoding="utf-8")
