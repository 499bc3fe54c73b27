"""What ``aeroflutter run`` prints: a summary of the run's JSON object
(:func:`aeroflutter.records.json_record.analysis_to_json`), at most :data:`WIDTH`
columns wide. Runs no solver."""

from __future__ import annotations

import textwrap
from typing import Any

__all__ = ["WIDTH", "run_summary"]

WIDTH = 100


def _num(value: float | None, digits: int = 6) -> str:
    return "-" if value is None else f"{value:.{digits}g}"


def _branch(data: dict[str, Any], branch: int) -> str:
    for point in data["flutter"]:
        if point["branch"] == branch and point.get("branch_label"):
            return f"on {point['branch_label']}"
    return f"on branch {branch + 1}"


def _wrap(text: str, first: str, rest: str) -> list[str]:
    return textwrap.wrap(
        text, WIDTH, initial_indent=first, subsequent_indent=rest, break_on_hyphens=False
    ) or [first.rstrip()]


def _onsets(data: dict[str, Any]) -> list[str]:
    flutter = data["flutter"]
    if not flutter:
        return ["no flutter in range"]
    lines = [f"flutter onsets in range: {len(flutter)}"]
    recoveries = list(data.get("recoveries", []))
    for i, p in enumerate(flutter):
        what = "critical" if i == 0 else "onset"
        if p["hump"]:
            what += ", hump mode"
        text = (
            f"{what}: U = {_num(p['speed'])} at {_num(p['frequency_hz'], 5)} Hz "
            f"({_num(p['frequency'], 5)} rad/s), k = {_num(p['reduced_frequency'], 4)}"
        )
        label = p.get("branch_label")
        if p.get("mode") and label and label != p["mode"]:
            text += f", motion mostly {p['mode']}, on the branch of {label}"
        elif p.get("mode"):
            text += f", motion mostly {p['mode']}"
        elif p.get("branch_label") or data.get("method") != "determinant":
            text += f", {_branch(data, p['branch'])}"
        after = [r for r in recoveries if r["branch"] == p["branch"] and r["speed"] > p["speed"]]
        if after:
            back = min(after, key=lambda r: r["speed"])
            recoveries.remove(back)
            text += f"; recovers at U = {_num(back['speed'])}"
        lines += _wrap(text, "  ", "      ")
    for r in recoveries:  # a recovery whose onset lies below the range
        lines += _wrap(
            f"recovery at U = {_num(r['speed'])}, {_branch(data, r['branch'])}", "  ", "    "
        )
    return lines


def _divergence(data: dict[str, Any]) -> list[str]:
    divergence = data["divergence_speed"]
    if divergence is None:
        return ["no divergence"]
    line = f"divergence speed {_num(divergence)}"
    crit = data["critical"]
    if crit is not None and crit["speed"] > 0:
        ratio = divergence / crit["speed"]
        side = "above" if ratio >= 1 else "below"
        line += f" = {ratio:.3f} x the flutter speed ({100 * abs(ratio - 1):.1f} % {side} it" + (
            ", below flutter: divergence comes first)" if ratio < 1 else ")"
        )
    return _wrap(line, "", "  ")


_CHECK_HEADER = ("quantity", "aeroflutter", "reference", "rel. diff.", "tolerance", "verdict")


def _checks(data: dict[str, Any]) -> list[str]:
    reference = data.get("reference")
    if reference is None:
        return ["no [reference] in the case to compare with"]
    lines = _wrap(f"against [reference]: {reference['source'] or '(no source given)'}", "", "  ")
    rows = reference["checks"]
    if not rows:
        return [*lines, "  (no values given)"]
    cells = [_CHECK_HEADER]
    for r in rows:
        rel = r["relative_difference"]
        tol = r["tolerance"]
        cells.append(
            (
                r["quantity"],
                _num(r["aeroflutter"]),
                _num(r["reference"]),
                "-" if rel is None else f"{100 * rel:+.2f} %",
                "-" if tol is None else f"{100 * tol['limit']:g} %",
                {"within": "ok (within)", "outside": "OUTSIDE"}.get(r["verdict"], r["verdict"]),
            )
        )
    widths = [max(len(c[i]) for c in cells) for i in range(len(_CHECK_HEADER))]
    lines += [
        "  " + "  ".join(c[i].ljust(widths[i]) for i in range(len(c))).rstrip() for c in cells
    ]
    reasons = sorted({r["tolerance"]["reason"] for r in rows if r["tolerance"]})
    lines += [line for reason in reasons for line in _wrap(reason, "  tolerance ", "    ")]
    return lines


def run_summary(data: dict[str, Any]) -> str:
    """The terminal summary of a run: every flutter onset (hump modes and recoveries) with
    its branch, divergence and how close it is, the checks against the case's
    ``[reference]`` with their verdicts, and each warning; lines of at most
    :data:`WIDTH` columns."""
    lines = _wrap(f"{data['name']} ({data['method']} method)", "", "  ")
    lines += _onsets(data)
    lines += _divergence(data)
    lines += _checks(data)
    warnings = data["warnings"]
    lines.append(f"warnings: {len(warnings)}" if warnings else "no warnings")
    for w in warnings:
        lines += _wrap(w, "  - ", "    ")
    return "\n".join(lines)
