"""Read a TOML case file and validate it into a typed case (section or wing)."""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

from aeroflutter.cases.section import SectionCase, parse_section_case
from aeroflutter.errors import CaseError
from aeroflutter.files import read_text_file

__all__ = ["CASE_FILE_LIMIT", "load_case", "parse_case", "read_toml"]

_KINDS = ("section", "wing")
CASE_FILE_LIMIT = 1 << 20
"""Largest case file read, in bytes (a case is a page of TOML)."""


def parse_case(data: dict[str, Any], *, base_dir: Path | None = None) -> Any:
    """Validate parsed TOML by its ``kind``: a SectionCase or a WingCase."""
    kind = data.get("kind")
    if kind == "section":
        return parse_section_case(data)
    if kind == "wing":
        from aeroflutter.cases.wing import parse_wing_case

        return parse_wing_case(data, base_dir=base_dir or Path.cwd())
    if kind is None:
        raise CaseError("kind", f"required key is missing; must be one of {list(_KINDS)}")
    raise CaseError("kind", f"must be one of {list(_KINDS)}, got {kind!r}")


def read_toml(path: Path, field: str, *, what: str) -> dict[str, Any]:
    """The parsed TOML of a case or study file (a regular UTF-8 file under
    :data:`CASE_FILE_LIMIT` bytes); CaseError naming ``field`` when it is not one."""
    text = read_text_file(path, field, what=what, limit=CASE_FILE_LIMIT)
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise CaseError(field, f"{path} is not valid TOML: {error}") from None
    except RecursionError:
        raise CaseError(field, f"{path}: tables or arrays nested too deeply") from None


def load_case(path: str | Path) -> SectionCase | Any:
    """Read and validate the case file at ``path``.

    Raises
    ------
    CaseError
        The file is missing, not a regular UTF-8 file under :data:`CASE_FILE_LIMIT`
        bytes, not TOML, nested too deeply, or fails validation (the message names the
        field).
    """
    path = Path(path)
    data = read_toml(path, "", what="case file")
    try:
        return parse_case(data, base_dir=path.parent)
    except RecursionError:
        raise CaseError("", f"{path}: tables or arrays nested too deeply") from None
