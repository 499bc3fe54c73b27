"""A comparison row: one computed value beside its reference and the thesis's value."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["ComparisonRow"]


@dataclass(frozen=True, slots=True)
class ComparisonRow:
    """One line of a comparison table.

    ``relative_difference`` is ``(aeroflutter - reference) / reference``; ``thesis`` is
    the thesis's own value where it printed one.
    """

    case: str
    quantity: str
    reference: float | None
    thesis: float | None
    aeroflutter: float | None
    note: str = ""

    @property
    def relative_difference(self) -> float | None:
        if self.reference in (None, 0.0) or self.aeroflutter is None:
            return None
        return (self.aeroflutter - self.reference) / self.reference
