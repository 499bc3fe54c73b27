"""How much memory a case will need, estimated before anything is allocated.

The estimates follow the largest arrays each stage holds at once (the FE or lumped-mass
eigenproblem, the doublet-lattice influence matrix of one reduced frequency, the plate
spline, the stacked matrices of a k sweep or of the p-k iteration), with a factor for the
temporaries LAPACK and NumPy make. A case above the limit is refused with a message that
names what drives it, so a typo of 100000 elements or boxes fails in milliseconds.

The limit defaults to half the memory of the machine (or of its container); the
environment variable ``AEROFLUTTER_MEMORY_LIMIT`` or the CLI flag ``--memory-limit``
sets it, in bytes or with a suffix K, M, G (powers of 1024), e.g. ``4G``.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass
from pathlib import Path

from aeroflutter.errors import CaseError

__all__ = [
    "MEMORY_LIMIT_VARIABLE",
    "MemoryNeed",
    "check_memory",
    "memory_limit",
    "parse_size",
    "aero_table_memory",
    "spline_memory",
]

MEMORY_LIMIT_VARIABLE = "AEROFLUTTER_MEMORY_LIMIT"
DEFAULT_SHARE = 0.5  # of the machine's memory
_UNITS = {"": 1, "K": 1 << 10, "M": 1 << 20, "G": 1 << 30, "T": 1 << 40}


def parse_size(text: str, field: str) -> int:
    """Bytes from ``"4G"``, ``"512M"`` or ``"1000000"``; CaseError naming ``field`` otherwise."""
    match = re.fullmatch(r"\s*(\d+(?:\.\d+)?)\s*([KMGT]?)i?B?\s*", text, flags=re.IGNORECASE)
    if match is None or float(match.group(1)) <= 0.0:
        raise CaseError(
            field, f"must be a positive size in bytes or with K, M, G or T, e.g. 4G, got {text!r}"
        )
    return int(float(match.group(1)) * _UNITS[match.group(2).upper()])


def _machine_memory() -> int:
    total = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    for cgroup in ("/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"):
        try:
            text = Path(cgroup).read_text().strip()
        except OSError:
            continue
        if text.isdigit():
            total = min(total, int(text))
    return int(total)


def memory_limit(flag: str | None = None) -> int:
    """The memory a run may plan to use, in bytes: the flag, the variable or the default."""
    if flag is not None:
        return parse_size(flag, "--memory-limit")
    value = os.environ.get(MEMORY_LIMIT_VARIABLE)
    if value is not None:
        return parse_size(value, MEMORY_LIMIT_VARIABLE)
    return int(DEFAULT_SHARE * _machine_memory())


@dataclass(frozen=True, slots=True)
class MemoryNeed:
    """One stage's estimated peak memory and the case field that sets its size."""

    stage: str
    field: str
    bytes: float


def _gib(n: float) -> str:
    return f"{n / (1 << 30):.3g} GiB"


def check_memory(needs: list[MemoryNeed], limit: int) -> None:
    """Refuse the run when the largest stage needs more than ``limit`` bytes.

    Raises
    ------
    CaseError
        Naming the field that drives the largest stage, its estimate and the limit.
    """
    worst = max(needs, key=lambda need: need.bytes, default=None)
    if worst is not None and worst.bytes > limit:
        raise CaseError(
            worst.field,
            f"the {worst.stage} would need about {_gib(worst.bytes)}, more than the memory "
            f"limit of {_gib(limit)}; make it smaller, or raise the limit with "
            f"--memory-limit or {MEMORY_LIMIT_VARIABLE}",
        )


def spline_memory(points: int, boxes: int) -> MemoryNeed:
    """The infinite-plate spline: its (points + 3)^2 system and the box matrices."""
    size = 8.0 * ((points + 3.0) ** 2 * 3.0 + 8.0 * points * boxes)
    return MemoryNeed("plate spline", "structure.shapes_file", size)


def aero_table_memory(modes: int, boxes: int, table_size: int = 60) -> MemoryNeed:
    """The doublet lattice's Qhh table on ``modes`` modes (with its splines and the
    per-block normalwash and pressure arrays) before it is built."""
    size = 16.0 * (10.0 * table_size * modes * modes + 12.0 * boxes * modes)
    return MemoryNeed("doublet-lattice Qhh table", "structure.modes_file", size)
