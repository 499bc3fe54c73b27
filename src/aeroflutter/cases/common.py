"""Case-file tables shared by every kind of case: ``[flow]``, ``[solver]`` and the grids.

The pydantic models here only validate; :func:`validation_error_to_case_error` turns a
pydantic ``ValidationError`` into one :class:`~aeroflutter.errors.CaseError` naming the
field and the accepted range, which the CLI reports with exit code 2.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    ValidationError,
    field_validator,
    model_validator,
)

from aeroflutter.errors import MAGNITUDE_LIMIT, CaseError
from aeroflutter.flutter import KGrid, SpeedGrid, canonical_method, method_names

__all__ = [
    "DEFAULT_K_GRID",
    "CaseFileBase",
    "FlowTable",
    "GridTable",
    "ReferenceTable",
    "SolverSettings",
    "SolverTable",
    "StrictModel",
    "solver_settings",
    "validation_error_to_case_error",
]


def _check_magnitude(value: Any) -> Any:
    if isinstance(value, float):
        if value != 0.0 and not 1.0 / MAGNITUDE_LIMIT <= abs(value) <= MAGNITUDE_LIMIT:
            raise ValueError(
                f"must be 0 or of magnitude between {1.0 / MAGNITUDE_LIMIT:g} and "
                f"{MAGNITUDE_LIMIT:g} (in any consistent unit set), got {value!r}"
            )
    elif isinstance(value, list):
        for item in value:
            _check_magnitude(item)
    return value


class StrictModel(BaseModel):
    """Base of every case table: unknown keys are errors, values are not coerced, every
    number is finite and of a sensible magnitude (:data:`MAGNITUDE_LIMIT`)."""

    model_config = ConfigDict(extra="forbid", strict=True, frozen=True, allow_inf_nan=False)

    @field_validator("*", mode="after")
    @classmethod
    def _sensible_magnitude(cls, value: Any) -> Any:
        return _check_magnitude(value)


class GridTable(StrictModel):
    """``{ min = .., max = .., count = .. }``: an evenly spaced grid."""

    min: float = Field(gt=0.0, description="smallest value, > 0")
    max: float = Field(gt=0.0, description="largest value, > min")
    count: int = Field(ge=2, le=100_000, description="number of points, 2 .. 100000")

    @model_validator(mode="after")
    def _ordered(self) -> GridTable:
        if not self.max > self.min:
            raise ValueError(f"max must be greater than min ({self.min}), got {self.max}")
        return self


class ReferenceTable(StrictModel):
    """``[reference]``: published values to compare with (optional, any subset)."""

    source: str = ""
    flutter_speed: float | None = Field(default=None, gt=0.0, description="> 0, case speed unit")
    flutter_frequency_hz: float | None = Field(default=None, gt=0.0, description="> 0 Hz")
    divergence_speed: float | None = Field(default=None, gt=0.0, description="> 0")


class FlowTable(StrictModel):
    """``[flow]``: free-stream density (case mass / length^3) and Mach number."""

    density: float | None = Field(default=None, gt=0.0, description="> 0")
    mach: float = Field(default=0.0, ge=0.0, lt=1.0, description="subsonic, 0 <= mach < 1")
    speed_of_sound: float | None = Field(default=None, gt=0.0, description="> 0")


K_RANGE = (1e-4, 100.0)
"""Reduced frequencies a k grid may span."""


class SolverTable(StrictModel):
    """``[solver]``: method, Theodorsen variant and the k / speed grids."""

    method: str = Field(
        default="k", description='a method of the solver registry ("p-k" is read as "pk")'
    )
    theodorsen: Literal["exact", "jones", "one-pole"] = "exact"
    reduced_frequency: GridTable | None = None
    speed: GridTable | None = None
    structural_damping: float | None = Field(
        default=None, ge=0.0, le=0.5, description="g in [0, 0.5]"
    )
    tolerance: float = Field(default=1e-8, ge=1e-14, lt=1e-2, description="[1e-14, 1e-2)")
    max_iterations: int = Field(default=60, ge=1, le=10_000)

    @field_validator("method", mode="after")
    @classmethod
    def _registered_method(cls, name: str) -> str:
        names = method_names()
        name = canonical_method(name)  # "p-k" -> "pk"
        if name not in names:
            choices = ", ".join(repr(n) for n in names[:-1]) + f" or {names[-1]!r}"
            raise ValueError(f"must be one of {choices}, got {name!r}")
        return name

    @field_validator("reduced_frequency", mode="after")
    @classmethod
    def _reduced_frequency_range(cls, grid: GridTable | None) -> GridTable | None:
        if grid is not None and not (K_RANGE[0] <= grid.min and grid.max <= K_RANGE[1]):
            raise ValueError(
                f"k = omega b_ref / U must lie in [{K_RANGE[0]:g}, {K_RANGE[1]:g}], "
                f"got {grid.min!r} .. {grid.max!r}"
            )
        return grid


class CaseFileBase(StrictModel):
    """What every case file has: its kind, name and one-line description, ``[flow]``,
    ``[solver]`` and ``[reference]``; each kind adds its own tables."""

    kind: str
    name: str = Field(min_length=1)
    description: str = Field(
        default="", max_length=200, description="one line on the case, shown by `aeroflutter cases`"
    )
    flow: FlowTable = FlowTable()
    solver: SolverTable = SolverTable()
    reference: ReferenceTable = ReferenceTable()


DEFAULT_K_GRID = (0.01, 2.0, 500)
"""min, max, count of the k sweep when a case gives none."""


@dataclass(frozen=True, slots=True, eq=False)
class SolverSettings:
    """The validated ``[solver]`` table, with its grids built.

    Attributes
    ----------
    method : str
        A name of :data:`aeroflutter.flutter.SOLVERS`.
    theodorsen : {"exact", "jones", "one-pole"}
    k_grid : KGrid
        The case's ``reduced_frequency`` grid, or :data:`DEFAULT_K_GRID`.
    speed_grid : SpeedGrid or None
        The case's ``speed`` grid; None: the assembly layer covers the k grid's speeds.
    structural_damping : float or None
    tolerance, max_iterations : float, int
        Iteration settings; a method whose options type has fields of these names gets
        them (the p-k method's :class:`~aeroflutter.flutter.PKOptions`).
    """

    method: str
    theodorsen: Literal["exact", "jones", "one-pole"]
    k_grid: KGrid
    speed_grid: SpeedGrid | None
    structural_damping: float | None
    tolerance: float
    max_iterations: int


def solver_settings(table: SolverTable) -> SolverSettings:
    """Build the grids of a validated ``[solver]`` table."""
    k = table.reduced_frequency
    k_grid = KGrid.linspace(*DEFAULT_K_GRID) if k is None else KGrid.linspace(k.min, k.max, k.count)
    u = table.speed
    speed_grid = None if u is None else SpeedGrid.linspace(u.min, u.max, u.count)
    return SolverSettings(
        method=table.method,
        theodorsen=table.theodorsen,
        k_grid=k_grid,
        speed_grid=speed_grid,
        structural_damping=table.structural_damping,
        tolerance=table.tolerance,
        max_iterations=table.max_iterations,
    )


def _field_description(model: type[BaseModel] | None, loc: tuple[Any, ...]) -> str | None:
    """The ``description`` of the model field at ``loc`` (the accepted range), if any."""
    info = None
    for part in loc:
        if model is None or not isinstance(part, str) or part not in model.model_fields:
            return None
        info = model.model_fields[part]
        annotation = info.annotation
        candidates = getattr(annotation, "__args__", (annotation,))
        model = next(
            (c for c in candidates if isinstance(c, type) and issubclass(c, BaseModel)), None
        )
    return None if info is None else info.description


def validation_error_to_case_error(
    error: ValidationError, model: type[BaseModel] | None = None
) -> CaseError:
    """The first problem of a pydantic ``ValidationError`` as one ``CaseError``.

    With ``model`` (the validated class) the field's description, which states the
    accepted range, is added to the message.
    """
    first = error.errors(include_url=False)[0]
    field = ".".join(str(p) for p in first["loc"])
    kind = first["type"]
    ctx = first.get("ctx") or {}
    received = first.get("input")
    if kind == "extra_forbidden":
        message = "unknown key (not part of the case-file schema)"
    elif kind == "missing":
        message = "required key is missing"
    elif kind in ("greater_than", "greater_than_equal", "less_than", "less_than_equal"):
        bound = {
            "greater_than": "> {gt}",
            "greater_than_equal": ">= {ge}",
            "less_than": "< {lt}",
            "less_than_equal": "<= {le}",
        }[kind].format(**ctx)
        message = f"must be {bound}, got {received!r}"
    elif kind == "literal_error":
        message = f"must be one of {ctx.get('expected')}, got {received!r}"
    elif kind == "finite_number":
        message = f"must be a finite number, got {received!r}"
    elif kind.endswith("_type") or kind.endswith("_parsing"):
        message = f"wrong type: {first['msg'].lower()}, got {received!r}"
    else:
        message = first["msg"].removeprefix("Value error, ")
    accepted = _field_description(model, tuple(first["loc"]))
    if accepted and kind not in ("extra_forbidden", "missing"):
        message = f"{message} (accepted: {accepted})"
    return CaseError(field, message)
