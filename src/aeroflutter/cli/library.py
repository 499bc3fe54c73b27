"""``aeroflutter cases`` and ``aeroflutter reproduce``: the built-in cases and the thesis."""

from __future__ import annotations

import argparse
import textwrap
from pathlib import Path
from typing import Any

from aeroflutter.cli.output import EXIT_OK, emit
from aeroflutter.report.output_folder import staged_output

__all__ = ["cases_command", "reproduce_command"]


def cases_command(args: argparse.Namespace) -> int:
    from aeroflutter.cases.library import builtin_cases, copy_builtin_case

    if args.copy is not None:
        name, folder = args.copy
        written = copy_builtin_case(name, Path(folder))
        emit("\n".join(f"wrote {path}" for path in written))
        return EXIT_OK
    lines = []
    indent = " " * 16
    for case in builtin_cases():
        lines.append(f"{case.name:<15} {case.description or case.title}")
        text = f"reference: {_reference_text(case.reference)}"
        lines += textwrap.wrap(text, 100, initial_indent=indent, subsequent_indent=indent + "  ")
    lines.append("")
    lines.append("run one: aeroflutter run NAME; copy one out: aeroflutter cases --copy NAME DIR")
    emit("\n".join(lines))
    return EXIT_OK


def _reference_text(reference: dict[str, Any]) -> str:
    """A case's ``[reference]`` values on one line, e.g. "flutter speed 162 (Fung (1955)...)"."""
    labels = {
        "flutter_speed": "flutter speed {:g}",
        "flutter_frequency_hz": "{:g} Hz",
        "divergence_speed": "divergence speed {:g}",
    }
    values = [labels[k].format(reference[k]) for k in labels if reference.get(k) is not None]
    text = ", ".join(values)
    source = reference.get("source")
    if not text:
        return source or "none"
    return f"{text} ({source})" if source else text


def reproduce_command(args: argparse.Namespace) -> int:
    from aeroflutter.pipeline.progress import progress_write
    from aeroflutter.report.document import comparison_table_text
    from aeroflutter.reproduce import reproduce

    with staged_output(args.out) as stage:  # checks --out before computing
        rows = reproduce(stage, progress=progress_write)  # lines on stderr, above the bar
    emit(
        comparison_table_text(rows)
        + f"\n\nreport written to {args.out}/report.html (and report.md, results.json, plots)"
    )
    return EXIT_OK
