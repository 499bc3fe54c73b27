"""The file a command's CASE argument names: a path, or a built-in case or deck."""

from __future__ import annotations

from pathlib import Path

from aeroflutter.errors import CaseError
from aeroflutter.nastran.cards import DECK_SUFFIXES

__all__ = ["case_path", "is_deck"]


def case_path(name: str) -> Path:
    """The case file ``name`` names: an existing path always, else a built-in case."""
    from aeroflutter.cases.library import builtin_case_names, builtin_case_path, is_reference_table

    path = Path(name)
    if path.exists():
        if is_reference_table(path):
            raise CaseError(
                "",
                f"{path} is a built-in reference table (published values the studies compare "
                "with), not a case file; `aeroflutter cases` lists the runnable cases",
            )
        return path
    builtin = builtin_case_path(name)
    if builtin is not None:
        return builtin
    raise CaseError(
        "", f"case file not found: {name}; built-in cases: {', '.join(builtin_case_names())}"
    )


def is_deck(path: Path) -> bool:
    return path.suffix.lower() in DECK_SUFFIXES
