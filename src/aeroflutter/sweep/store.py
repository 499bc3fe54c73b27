"""The results folder of a study: a manifest and Parquet parts, appended as batches finish.

    OUT/study.json                  what the folder holds (written first; names the study)
    OUT/results/part-000000.parquet one part per finished batch (written whole, then renamed)
    OUT/summary.md, summary.html, sweep.png   written at the end

A part is written to a temporary name and renamed, so a killed client leaves whole parts
only. A rerun reads the ``case_id`` column of every part and skips those cases.
The folder is refused when it holds anything aeroflutter did not write for this study.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq

from aeroflutter import __version__
from aeroflutter.errors import CaseError
from aeroflutter.sweep.study import Study

__all__ = [
    "MANIFEST",
    "ResultStore",
    "check_folder",
    "result_schema",
]

MANIFEST = "study.json"
_PARTS = "results"
_OUTPUTS = ("summary.md", "summary.html", "sweep.png")


def result_schema(study: Study) -> pa.Schema:
    """The columns: the case's id and number, each axis, the method, the result."""
    return pa.schema(
        [
            ("case_id", pa.string()),
            ("case_index", pa.int64()),
            *[(axis.name, pa.float64()) for axis in study.axes],
            ("method", pa.string()),
            ("status", pa.string()),
            ("flutter_speed", pa.float64()),
            ("flutter_frequency_hz", pa.float64()),
            ("reduced_frequency", pa.float64()),
            ("divergence_speed", pa.float64()),
            ("error", pa.string()),
            ("seconds", pa.float64()),
            ("worker", pa.string()),
        ]
    )


def _manifest(study: Study) -> dict[str, Any]:
    return {
        "written_by": f"aeroflutter {__version__} sweep",
        "study": study.name,
        "key": study.key,
        "base": study.base,
        "axes": [a.name for a in study.axes],
        "methods": list(study.methods),
    }


class ResultStore:
    """The results folder of one study (created, or reopened to resume)."""

    def __init__(self, study: Study, out: str | Path) -> None:
        self.study, self.out = study, Path(out)
        self.schema = result_schema(study)
        self._parts = self.out / _PARTS
        if not check_folder(study, self.out):
            self._parts.mkdir(parents=True, exist_ok=True)
            _write_atomic(self.out / MANIFEST, json.dumps(_manifest(study), indent=2).encode())
        numbers = [int(p.stem.removeprefix("part-")) for p in self._part_files()]
        self._next = max(numbers, default=-1) + 1  # after the highest: never over a part

    def _part_files(self) -> list[Path]:
        return sorted(self._parts.glob("part-*.parquet"))

    def stored_ids(self) -> set[str]:
        """The ids of the cases already stored."""
        ids: set[str] = set()
        for part in self._part_files():
            ids.update(pq.read_table(part, columns=["case_id"]).column(0).to_pylist())
        return ids

    def append(self, rows: list[dict[str, Any]]) -> None:
        """Write the rows as one new part."""
        if not rows:
            return
        table = pa.Table.from_pylist(rows, schema=self.schema)
        path = self._parts / f"part-{self._next:06d}.parquet"
        self._next += 1
        temporary = path.with_suffix(".parquet.partial")
        pq.write_table(table, temporary)
        os.replace(temporary, path)

    def table(self) -> pa.Table:
        """Every stored row, by case number."""
        parts = self._part_files()
        if not parts:
            return self.schema.empty_table()
        table = pa.concat_tables([pq.read_table(p, schema=self.schema) for p in parts])
        return table.sort_by("case_index")

    def output(self, name: str) -> Path:
        """The path of one of the study's own outputs (:data:`_OUTPUTS`)."""
        assert name in _OUTPUTS
        return self.out / name


def check_folder(study: Study, out: Path) -> bool:
    """True when ``out`` holds this study's results (a rerun), False when it is new or
    empty; refuses a file, another study's results, or a folder aeroflutter did not write."""
    manifest = out / MANIFEST
    for parent in out.parents:
        if parent.exists() and not parent.is_dir():
            raise CaseError("--out", f"{parent} is a file: {out} cannot be a folder")
    if out.exists() and not out.is_dir():
        raise CaseError("--out", f"{out} is a file, not a folder")
    if manifest.is_file():
        try:
            stored = json.loads(manifest.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            stored = {}
        if stored.get("key") != study.key:
            raise CaseError(
                "--out",
                f"{out} holds the results of another study "
                f"({stored.get('study')!r}): choose another folder",
            )
        return True
    if out.is_dir() and any(out.iterdir()):
        raise CaseError("--out", f"{out} is not empty and was not written by aeroflutter sweep")
    return False


def _write_atomic(path: Path, data: bytes) -> None:
    temporary = path.with_name(path.name + ".partial")
    temporary.write_bytes(data)
    os.replace(temporary, path)
