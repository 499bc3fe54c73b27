"""The cases of a study: the axis values of each, its id, its case document.

The values come from the study's sampling (:mod:`aeroflutter.sweep.study`): every
combination of the axes' lists in order (the last axis fastest), the lists side by side,
or draws (NumPy's ``default_rng(seed)`` for ``"random"``, SciPy's scrambled
``LatinHypercube(seed)`` for ``"latin-hypercube"``, a normal by its inverse CDF). Each set
of values is solved by each of the study's methods: one case per (values, method).

A case's id hashes what defines it, the base case (document and attached files), the
method and the value set on each field, so a rerun recognises the cases it has stored
whatever the study file around them.
"""

from __future__ import annotations

import copy
import hashlib
import json
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import scipy.stats
from numpy.typing import NDArray

from aeroflutter.cases.loader import parse_case
from aeroflutter.errors import CaseError
from aeroflutter.sweep.study import MAX_CASES, Study

__all__ = [
    "StudyCase",
    "axis_values",
    "base_key",
    "case_document",
    "check_fields",
    "study_cases",
    "validate_case",
]


@dataclass(frozen=True, slots=True)
class StudyCase:
    """One case: its number in the study, id, method and the value of each axis."""

    index: int
    case_id: str
    method: str
    values: tuple[float, ...]


def axis_values(study: Study) -> NDArray[np.float64]:
    """The value sets, (n_sets, n_axes), in the study's order."""
    axes = study.axes
    if study.sampling == "grid":
        count = int(np.prod([len(a.values) for a in axes], dtype=float))
        if count * len(study.methods) > MAX_CASES:
            raise CaseError("axes", f"the grid has {count} combinations, above {MAX_CASES}")
        mesh = np.meshgrid(*[np.array(a.values) for a in axes], indexing="ij")
        return np.stack([m.ravel() for m in mesh], axis=1)
    if study.sampling == "zip":
        return np.column_stack([np.array(a.values) for a in axes])
    n = study.samples or 0
    if study.sampling == "random":
        rng = np.random.default_rng(study.seed)
        columns = [
            rng.uniform(a.low, a.high, n) if a.source == "uniform" else rng.normal(a.low, a.high, n)
            for a in axes
        ]
        return np.column_stack(columns)
    unit = scipy.stats.qmc.LatinHypercube(d=len(axes), seed=study.seed).random(n)
    columns = [
        a.low + unit[:, i] * (a.high - a.low)
        if a.source == "uniform"
        else scipy.stats.norm.ppf(unit[:, i], loc=a.low, scale=a.high)
        for i, a in enumerate(axes)
    ]
    return np.column_stack(columns)


def base_key(study: Study) -> str:
    """Hash of the base case: its document and the contents of its files."""
    files = {n: hashlib.sha256(b).hexdigest() for n, b in sorted(study.files.items())}
    text = json.dumps({"base": study.base_document, "files": files}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()


def _settings(study: Study, values: NDArray[np.float64]) -> list[tuple[str, Any]]:
    """(dotted path, value) of each field a value set sets."""
    settings: list[tuple[str, Any]] = []
    for axis, value in zip(study.axes, values, strict=True):
        for path, factor in axis.fields:
            v = float(factor * value)
            settings.append((path, int(round(v)) if axis.integer and v.is_integer() else v))
    return settings


def study_cases(study: Study) -> Iterator[StudyCase]:
    """Every case of the study, in order."""
    key = base_key(study)
    for i, values in enumerate(axis_values(study)):
        settings = _settings(study, values)
        for m, method in enumerate(study.methods):
            text = json.dumps([key, method, [[p, repr(v)] for p, v in settings]])
            case_id = hashlib.sha256(text.encode()).hexdigest()[:20]
            yield StudyCase(
                i * len(study.methods) + m, case_id, method, tuple(float(v) for v in values)
            )


def _set(document: dict[str, Any], path: str, value: Any) -> None:
    """Set the dotted ``path`` of a TOML document (tables made as needed; an integer part
    indexes an array of tables, ``aero.surfaces.1.hinge.frequency``)."""
    parts = path.split(".")
    target: Any = document
    for part in parts[:-1]:
        if isinstance(target, list) and part.isdigit() and int(part) < len(target):
            target = target[int(part)]
        elif isinstance(target, dict):
            target = target.setdefault(part, {})
        else:
            raise CaseError(path, f"{part!r} is not a table of the base case")
        if not isinstance(target, dict | list):
            raise CaseError(path, f"{part!r} is a value, not a table, in the base case")
    last = parts[-1]
    if isinstance(target, list):
        raise CaseError(path, "an array of tables needs an index")
    target[last] = value


def case_document(study: Study, case: StudyCase) -> dict[str, Any]:
    """The case file (parsed-TOML form) of one study case; for a deck, ``{"deck": file,
    "changes": [[card path, value], ...], "name": ...}``."""
    settings = _settings(study, np.array(case.values))
    name = ", ".join(f"{a.name} = {v:.6g}" for a, v in zip(study.axes, case.values, strict=True))
    if "deck" in study.base_document:
        changes = [[path, value] for path, value in settings]
        return {"deck": study.base_document["deck"], "changes": changes, "name": name}
    document = copy.deepcopy(study.base_document)
    for path, value in settings:
        _set(document, path, value)
    document["name"] = f"{study.name}: {name}"[:200]
    return document


def validate_case(document: dict[str, Any], base_dir: Path) -> Any:
    """The validated case of a case document (a section or wing case, or a deck read with
    its changes). Raises CaseError."""
    if "deck" in document:
        from aeroflutter.nastran.deck import read_deck

        changes = [(str(path), value) for path, value in document.get("changes", [])]
        return read_deck(base_dir / document["deck"], changes)
    return parse_case(document, base_dir=base_dir)


def check_fields(study: Study) -> None:
    """Every axis names a field of the base case's schema (a deck: a card field a study
    can change). Each field is set alone on the base case, to the first case's value, and
    validated: an unknown key on its path fails the study at once, not each case; a value
    out of range there only makes such cases invalid."""
    first = next(study_cases(study))
    if study.sampling == "zip":
        seen: dict[str, int] = {}
        for case in study_cases(study):
            if case.case_id in seen:
                raise CaseError(
                    "axes", f"case {case.index} repeats case {seen[case.case_id]}: the same values"
                )
            seen[case.case_id] = case.index
    for i, (axis, value) in enumerate(zip(study.axes, first.values, strict=True)):
        for path, factor in axis.fields:
            setting = factor * value
            if axis.integer and float(setting).is_integer():
                setting = int(round(setting))
            if "deck" in study.base_document:
                document = {**study.base_document, "changes": [[path, setting]]}
            else:
                document = copy.deepcopy(study.base_document)
                try:
                    _set(document, path, setting)
                except CaseError as error:
                    raise CaseError(f"axes.{i}", f"{path!r}: {error.message}") from None
            try:
                validate_case(document, Path(study.base_dir))
            except CaseError as error:
                if "deck" in document and error.field == path:  # no such card or field
                    raise CaseError(f"axes.{i}", f"{path!r}: {error.message}") from None
                on_path = error.field.startswith(path) or path.startswith(error.field)
                if on_path and "unknown key" in error.message:
                    raise CaseError(
                        f"axes.{i}", f"{path!r} is not a field of the base case: {error.message}"
                    ) from None
