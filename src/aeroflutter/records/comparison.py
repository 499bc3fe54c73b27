"""Comparison rows: one computed value beside what it is compared with, a tolerance and
its verdict; and the checks of a case's ``[reference]``."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Literal

__all__ = [
    "RUN_TOLERANCES",
    "ComparisonRow",
    "Role",
    "Tolerance",
    "count_verdicts",
    "reference_checks",
    "row_to_json",
]

Role = Literal["reference", "cross-check", "published"]
"""``reference``: against an external (published, experimental) value; ``cross-check``:
aeroflutter against aeroflutter by another route (``against`` names it); ``published``:
values printed elsewhere, not computed here (no verdict)."""

WITHIN, OUTSIDE, NO_VALUE, NOT_JUDGED = "within", "outside", "no value", "no tolerance"


@dataclass(frozen=True, slots=True)
class Tolerance:
    """How far a value may be from what it is compared with: ``limit`` on the relative
    difference, or on the absolute one when ``absolute``; ``reason`` says why."""

    limit: float
    absolute: bool = False
    reason: str = ""

    def __post_init__(self) -> None:
        if not self.limit >= 0.0:
            raise ValueError(f"a tolerance must be >= 0, not {self.limit!r}")

    @property
    def text(self) -> str:
        """``1 %`` (relative) or ``±0.5`` (absolute)."""
        if self.absolute:
            return f"±{self.limit:g}"
        return f"{100.0 * self.limit:g} %"


@dataclass(frozen=True, slots=True)
class ComparisonRow:
    """One line of a comparison table.

    ``relative_difference`` is ``(aeroflutter - reference) / reference``; ``thesis`` is
    the thesis's own value where it printed one; ``role`` says what ``reference`` is
    (:data:`Role`), ``against`` names it for a cross-check; ``verdict`` is "within" or
    "outside" ``tolerance``, "no value" without both values, "no tolerance" without one.
    """

    case: str
    quantity: str
    reference: float | None
    thesis: float | None
    aeroflutter: float | None
    note: str = ""
    role: Role = "reference"
    against: str = ""
    tolerance: Tolerance | None = None

    @property
    def relative_difference(self) -> float | None:
        if self.reference in (None, 0.0) or self.aeroflutter is None:
            return None
        return (self.aeroflutter - self.reference) / self.reference

    @property
    def verdict(self) -> str:
        if self.reference is None or self.aeroflutter is None:
            return NO_VALUE
        if self.tolerance is None:
            return NOT_JUDGED
        if self.tolerance.absolute:
            difference: float | None = abs(self.aeroflutter - self.reference)
        else:
            rel = self.relative_difference
            difference = None if rel is None else abs(rel)
        if difference is None:
            return NO_VALUE
        return WITHIN if difference <= self.tolerance.limit else OUTSIDE

    @property
    def judged(self) -> bool:
        """True for a row that has (or should have) a verdict: not a published value."""
        return self.role != "published"


def count_verdicts(rows: Sequence[ComparisonRow]) -> dict[str, int]:
    """``{"checks", "within", "outside", "other"}`` over the judged rows."""
    judged = [r for r in rows if r.judged]
    within = sum(r.verdict == WITHIN for r in judged)
    outside = sum(r.verdict == OUTSIDE for r in judged)
    return {
        "checks": len(judged),
        "within": within,
        "outside": outside,
        "other": len(judged) - within - outside,
    }


def row_to_json(row: ComparisonRow, **extra: Any) -> dict[str, Any]:
    """The JSON object of a row (``extra`` first, e.g. the section)."""
    tol = row.tolerance
    return {
        **extra,
        "role": row.role,
        "case": row.case,
        "quantity": row.quantity,
        "aeroflutter": row.aeroflutter,
        "reference": row.reference,
        "against": row.against or None,
        "thesis": row.thesis,
        "relative_difference": row.relative_difference,
        "tolerance": None
        if tol is None
        else {"limit": tol.limit, "absolute": tol.absolute, "reason": tol.reason},
        "verdict": row.verdict if row.judged else None,
        "note": row.note,
    }


RUN_TOLERANCES: dict[str, Tolerance] = {
    "flutter_speed": Tolerance(
        0.02, reason="2 %: aeroflutter's default for a flutter speed against [reference]"
    ),
    "flutter_frequency_hz": Tolerance(
        0.05, reason="5 %: aeroflutter's default for a flutter frequency against [reference]"
    ),
    "divergence_speed": Tolerance(
        0.02, reason="2 %: aeroflutter's default for a divergence speed against [reference]"
    ),
}
"""The tolerances of ``aeroflutter run``'s checks against a case's ``[reference]`` (the
case schema has no tolerance key): 2 % on speeds, 5 % on the flutter frequency."""

_RUN_QUANTITIES = (
    ("flutter_speed", "flutter speed", "speed"),
    ("flutter_frequency_hz", "flutter frequency [Hz]", "frequency_hz"),
    ("divergence_speed", "divergence speed", None),
)


def reference_checks(
    name: str,
    reference: dict[str, Any],
    critical: dict[str, Any] | None,
    divergence_speed: float | None,
) -> list[ComparisonRow]:
    """Rows of a run against its case's ``[reference]`` (``reference``: the keys
    ``source``, ``flutter_speed``, ``flutter_frequency_hz``, ``divergence_speed``), one
    per value given, with :data:`RUN_TOLERANCES`."""
    rows = []
    for key, quantity, field in _RUN_QUANTITIES:
        value = reference.get(key)
        if value is None:
            continue
        ours = divergence_speed if field is None else (critical or {}).get(field)
        rows.append(
            ComparisonRow(
                name,
                quantity,
                float(value),
                None,
                ours,
                str(reference.get("source", "")),
                tolerance=RUN_TOLERANCES[key],
            )
        )
    return rows
