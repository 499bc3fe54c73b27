"""Reading modal data given at points of the planform (ground vibration test or another
FE code): an input format, so its errors name the case fields.

The case-file layout (``[structure] method = "modal"``): ``modes_file`` with
columns ``mode, frequency_hz, generalized_mass`` (``generalized_mass_kg`` is accepted) and
``shapes_file`` with columns ``point, x_m, y_m, phi_1 .. phi_n``: the out-of-plane
deflection of each mode (per unit generalized coordinate) at points (x aft, y outboard).
The AGARD 445.6 data shipped in ``cases/builtin/agard445/`` have this layout.
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from aeroflutter.errors import MAGNITUDE_LIMIT, CaseError
from aeroflutter.files import read_text_file
from aeroflutter.flutter.arrays import readonly_array

__all__ = [
    "DATA_FILE_LIMIT",
    "MODES_LIMIT",
    "ModalData",
    "check_spline_points",
    "read_modal_data",
]

_MASS_COLUMNS = ("generalized_mass", "generalized_mass_kg")


@dataclass(frozen=True, slots=True, eq=False)
class ModalData:
    """Modes known as deflections at scattered planform points.

    Attributes
    ----------
    frequency : ndarray, shape (n_modes,)
        Natural frequencies, rad/s.
    generalized_mass : ndarray, shape (n_modes,)
        Generalized masses of the shapes as given (case mass unit).
    points : ndarray, shape (n_points, 2)
        (x, y) of the points, case length unit.
    deflection : ndarray, shape (n_modes, n_points)
        Out-of-plane deflection per unit generalized coordinate (up positive).
    mode_type : tuple of str
        "bending", "torsion" or "coupled": from the modes file's optional
        ``description`` column (e.g. "first bending"), "coupled" when it says neither.
    """

    frequency: NDArray[np.float64]
    generalized_mass: NDArray[np.float64]
    points: NDArray[np.float64]
    deflection: NDArray[np.float64]
    mode_type: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        for name in ("frequency", "generalized_mass", "points", "deflection"):
            object.__setattr__(self, name, readonly_array(getattr(self, name)))
        n, p = self.deflection.shape
        if self.frequency.shape != (n,) or self.generalized_mass.shape != (n,):
            raise ValueError("ModalData: one frequency and generalized mass per mode")
        if self.points.shape != (p, 2):
            raise ValueError("ModalData: points must be (n_points, 2)")
        if not self.mode_type:
            object.__setattr__(self, "mode_type", ("coupled",) * n)

    @property
    def frequency_hz(self) -> NDArray[np.float64]:
        return self.frequency / (2.0 * np.pi)


DATA_FILE_LIMIT = 16 << 20
"""Largest modal data file read, in bytes."""
MODES_LIMIT = 500
"""Most modes a modes file may list."""


def _rows(path: Path, field: str) -> list[dict[str, str]]:
    text = read_text_file(path, field, what="data file", limit=DATA_FILE_LIMIT)
    try:
        return list(csv.DictReader(io.StringIO(text, newline="")))
    except csv.Error as error:
        raise CaseError(field, f"{path.name} is not a valid CSV file: {error}") from None


def check_spline_points(points: NDArray[np.float64], field: str) -> None:
    """Points an infinite-plate spline can pass through: >= 3, distinct, not collinear.

    Raises
    ------
    CaseError
        Naming ``field``, with the offending point(s).
    """
    if points.shape[0] < 3:
        raise CaseError(field, f"a plate spline needs at least 3 points, got {points.shape[0]}")
    _, first, counts = np.unique(points, axis=0, return_index=True, return_counts=True)
    if np.any(counts > 1):
        dup = points[first[counts > 1][0]]
        raise CaseError(field, f"point (x, y) = ({dup[0]:g}, {dup[1]:g}) is given more than once")
    centred = points - points.mean(axis=0)
    extent = float(np.abs(centred).max())
    singular = np.linalg.svd(centred / extent, compute_uv=False)
    if singular[-1] <= 1e-9 * singular[0]:
        raise CaseError(
            field, "the points lie on one line; a plate spline needs points spread over an area"
        )


def _number(row: dict[str, str], key: str, field: str, path: Path) -> float:
    try:
        value = float(row[key])
    except (KeyError, TypeError, ValueError):
        raise CaseError(field, f"{path.name}: column {key!r} missing or not a number") from None
    if not np.isfinite(value) or (
        value != 0.0 and not 1.0 / MAGNITUDE_LIMIT <= abs(value) <= MAGNITUDE_LIMIT
    ):
        raise CaseError(
            field,
            f"{path.name}: column {key!r} must be finite, 0 or of magnitude between "
            f"{1.0 / MAGNITUDE_LIMIT:g} and {MAGNITUDE_LIMIT:g}, got {value}",
        )
    return value


def read_modal_data(modes_file: Path, shapes_file: Path, *, modes: int | None = None) -> ModalData:
    """Read the two CSV files; ``modes`` keeps only the first so many modes.

    Raises
    ------
    CaseError
        A file is missing, a column is absent or not a number, frequencies or masses are
        not positive, or the shapes file lacks a mode listed in the modes file.
    """
    mode_rows = _rows(modes_file, "structure.modes_file")
    if not mode_rows:
        raise CaseError("structure.modes_file", f"{modes_file.name} has no modes")
    mass_key = next((k for k in _MASS_COLUMNS if k in mode_rows[0]), _MASS_COLUMNS[0])
    freq_hz = np.array(
        [_number(r, "frequency_hz", "structure.modes_file", modes_file) for r in mode_rows]
    )
    mass = np.array([_number(r, mass_key, "structure.modes_file", modes_file) for r in mode_rows])
    if np.any(freq_hz <= 0.0) or np.any(mass <= 0.0):
        raise CaseError("structure.modes_file", "frequencies and generalized masses must be > 0")
    if len(mode_rows) > MODES_LIMIT:
        raise CaseError(
            "structure.modes_file",
            f"{modes_file.name} lists {len(mode_rows)} modes; at most {MODES_LIMIT} are taken "
            "(a flutter model needs the lowest few dozen)",
        )
    count = len(mode_rows) if modes is None else modes
    if not 1 <= count <= len(mode_rows):
        raise CaseError(
            "structure.bending_modes",
            f"the modal data hold {len(mode_rows)} modes, asked for {count}",
        )
    shape_rows = _rows(shapes_file, "structure.shapes_file")
    if not shape_rows:
        raise CaseError("structure.shapes_file", f"{shapes_file.name} has no points")
    field = "structure.shapes_file"
    points = np.array(
        [
            [_number(r, "x_m", field, shapes_file), _number(r, "y_m", field, shapes_file)]
            for r in shape_rows
        ]
    )
    deflection = np.array(
        [[_number(r, f"phi_{i + 1}", field, shapes_file) for r in shape_rows] for i in range(count)]
    )
    check_spline_points(points, field)
    types = tuple(_mode_type(r.get("description") or "") for r in mode_rows[:count])
    return ModalData(2.0 * np.pi * freq_hz[:count], mass[:count], points, deflection, types)


def _mode_type(description: str) -> str:
    words = description.lower()
    if "bending" in words and "torsion" not in words:
        return "bending"
    if "torsion" in words and "bending" not in words:
        return "torsion"
    return "coupled"
