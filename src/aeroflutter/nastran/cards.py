"""The bulk-data cards aeroflutter reads, and a scan naming every other card with its line.

pyNastran reads the cards; this scan only looks at each bulk-data line's first field, so
that a deck holding a card aeroflutter cannot model is refused with every such card and
the file and line it is on, before anything is computed or written. Continuation lines
(a first field starting with ``+`` or ``*``, or empty), comments (``$``) and the executive
and case-control sections are skipped; INCLUDE files are followed, relative to the file
that includes them. A free-field line with data past its tenth field is refused too
(:class:`~aeroflutter.errors.CaseError` naming the card and line): pyNastran would drop
those fields without a word.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from aeroflutter.errors import CaseError
from aeroflutter.files import read_text_file

__all__ = [
    "DECK_SIZE_LIMIT",
    "DECK_SUFFIXES",
    "SUPPORTED_CARDS",
    "CardLine",
    "deck_files",
    "include_names",
    "scan_cards",
    "unsupported_cards",
]

DECK_SUFFIXES = (".bdf", ".dat", ".nas", ".blk", ".bulk")
"""File suffixes read as Nastran decks (anything else is a TOML case file)."""

SUPPORTED_CARDS: frozenset[str] = frozenset(
    {
        # structure
        "GRID", "CORD2R", "CBAR", "PBAR", "CBEAM", "PBEAM", "CROD", "PROD", "MAT1",
        "CONM2", "CMASS2", "CELAS2", "RBE2", "RBAR", "SPC", "SPC1", "SUPORT",
        # modes and damping
        "EIGR", "EIGRL", "PARAM", "TABDMP1",
        # aerodynamics, splines and flutter
        "AERO", "AEROS", "CAERO1", "PAERO1", "AEFACT", "SPLINE1", "SPLINE2", "SET1",
        "SET2", "MKAERO1", "MKAERO2", "FLFACT", "FLUTTER",
        # deck structure
        "INCLUDE", "ENDDATA",
    }
)  # fmt: skip
"""Bulk-data cards :func:`aeroflutter.nastran.deck.read_deck` reads (docs/nastran.md)."""

_BEGIN_BULK = re.compile(r"^\s*BEGIN\s+(BULK|SUPER)", re.IGNORECASE)
_INCLUDE = re.compile(r"^\s*INCLUDE\s*[,\s]?\s*'?([^']+)'?", re.IGNORECASE)
_MAX_INCLUDE_DEPTH = 16
DECK_SIZE_LIMIT = 64 * 2**20
"""Largest deck or INCLUDE file read, bytes."""


def _read(path: Path, field: str) -> str:
    return read_text_file(path, field, what="Nastran deck file", limit=DECK_SIZE_LIMIT)


@dataclass(frozen=True, slots=True)
class CardLine:
    """A bulk-data card's name and where it starts (file, 1-based line)."""

    name: str
    file: Path
    line: int


def _card_name(line: str) -> str:
    """The card name on a bulk-data line ('' for comments and continuations)."""
    text = line.split("$", 1)[0].rstrip()
    if not text.strip() or text[0] in "+* ":
        return ""
    first = re.split(r"[,\s]", text, maxsplit=1)[0] if "," in text[:8] else text[:8]
    return first.strip().rstrip("*").upper()


def _fields_lost(line: str) -> int:
    """How many fields past the tenth a free-field (comma) line holds, the last one not
    empty: pyNastran drops them without a word (a small-field line holds the card name or
    continuation mark, 8 data fields and a continuation mark)."""
    text = line.split("$", 1)[0]
    if "," not in text or "*" in text:
        return 0
    extra = [f.strip() for f in text.split(",")[10:]]
    while extra and not extra[-1]:
        extra.pop()
    return len(extra)


def _scan(path: Path, in_bulk: bool, depth: int) -> list[CardLine]:
    if depth > _MAX_INCLUDE_DEPTH:
        raise CaseError("INCLUDE", f"{path}: files nested more than {_MAX_INCLUDE_DEPTH} deep")
    cards: list[CardLine] = []
    lines = _read(path, "INCLUDE" if depth else "deck").splitlines()
    for number, line in enumerate(lines, start=1):
        if not in_bulk:
            if _BEGIN_BULK.match(line):
                in_bulk = True
            include = _INCLUDE.match(line)
            if include and not in_bulk:  # executive/case control INCLUDE: scan for bulk too
                cards += _scan(path.parent / include.group(1).strip(), False, depth + 1)
            continue
        name = _card_name(line)
        lost = _fields_lost(line)
        if lost:
            card = name or (cards[-1].name if cards else "deck")
            raise CaseError(
                card,
                f"{path.name}, line {number}: {lost} field(s) past the tenth on one free-field "
                "line would be lost (a line holds 8 data fields between the card name or "
                "continuation mark and the next continuation mark): continue the card on "
                "another line",
            )
        if name == "INCLUDE":
            include = _INCLUDE.match(line)
            if include is None:
                raise CaseError("INCLUDE", f"{path}, line {number}: no file name")
            cards.append(CardLine(name, path, number))
            cards += _scan(path.parent / include.group(1).strip(), True, depth + 1)
        elif name == "ENDDATA":
            cards.append(CardLine(name, path, number))
            break
        elif name:
            cards.append(CardLine(name, path, number))
    return cards


def scan_cards(path: Path) -> list[CardLine]:
    """Every bulk-data card of the deck at ``path`` (with its INCLUDE files), in order.

    A deck without ``BEGIN BULK`` is read as bulk data from its first line (an INCLUDE
    file on its own).
    """
    text = _read(path, "deck")
    has_bulk = any(_BEGIN_BULK.match(line) for line in text.splitlines())
    return _scan(path, in_bulk=not has_bulk, depth=0)


def unsupported_cards(path: Path) -> list[CardLine]:
    """The cards of the deck that aeroflutter does not read, with where they are."""
    return [card for card in scan_cards(path) if card.name not in SUPPORTED_CARDS]


def include_names(path: Path) -> list[str]:
    """The file names the INCLUDE statements of one file give, as written, in any section."""
    names = []
    for line in _read(path, "INCLUDE").splitlines():
        include = _INCLUDE.match(line)
        if include:
            names.append(include.group(1).strip())
    return names


def deck_files(path: Path) -> list[Path]:
    """The deck at ``path`` and every file its INCLUDE statements name, at any depth and in
    any section, in the order met (each once)."""
    files: list[Path] = []

    def visit(file: Path, depth: int) -> None:
        if depth > _MAX_INCLUDE_DEPTH:
            raise CaseError("INCLUDE", f"{file}: files nested more than {_MAX_INCLUDE_DEPTH} deep")
        if file in files:
            return
        files.append(file)
        for name in include_names(file):
            visit(file.parent / name, depth + 1)

    visit(path, 0)
    return files
