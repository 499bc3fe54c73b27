"""The ``--out`` folder: checked before computing, written atomically, never destroying.

- :func:`check_output_folder` runs before any computing: the folder must not be a file,
  and it (or, if it does not exist yet, its nearest existing parent) must be writable.
- :func:`staged_output` hands out a staging folder beside the output; only when the block
  succeeds are its files moved into place. A failure leaves the file system as it was:
  the staging folder is removed and no parent folder has been created.
- aeroflutter knows its own outputs by a manifest (:data:`MANIFEST`) listing each file it
  wrote with its size and modification time. An existing entry is replaced, and a stale
  one of an earlier run removed, only when the manifest lists it and it is unchanged
  since; anything else in the way (a user's ``report.md/`` folder, a file edited since)
  stops the run with a message, before anything is moved.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from aeroflutter.errors import CaseError

__all__ = ["MANIFEST", "check_output_folder", "staged_output"]

MANIFEST = ".aeroflutter-manifest.json"
_FIELD = "--out"


def _existing_ancestor(path: Path) -> Path:
    for candidate in (path, *path.parents):
        if candidate.exists() or candidate.is_symlink():
            return candidate
    return Path(path.anchor or ".")


def check_output_folder(out: Path) -> None:
    """Refuse an ``--out`` that is a file or cannot be written, before any computing.

    Raises
    ------
    CaseError
        For ``--out``, saying what is wrong with it.
    """
    out = Path(out).absolute()
    base = _existing_ancestor(out)
    if base == out and not out.is_dir():
        raise CaseError(_FIELD, f"{out} exists and is not a folder")
    if not base.is_dir():
        raise CaseError(_FIELD, f"{base} is not a folder, so {out} cannot be created in it")
    if not os.access(base, os.W_OK | os.X_OK):
        raise CaseError(_FIELD, f"{base} is not writable")


def _read_manifest(out: Path) -> dict[str, dict[str, int]]:
    """The files an earlier run wrote into ``out``: name -> {"size", "mtime_ns"}."""
    try:
        data = json.loads((out / MANIFEST).read_text(encoding="utf-8"))
        files = data["files"]
        return {
            str(name): {"size": int(entry["size"]), "mtime_ns": int(entry["mtime_ns"])}
            for name, entry in files.items()
            if _plain_name(str(name))
        }
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        return {}


def _plain_name(name: str) -> bool:
    return name not in ("", ".", "..", MANIFEST) and "/" not in name and "\\" not in name


def _unchanged(target: Path, entry: dict[str, int]) -> bool:
    """True when ``target`` is the regular file the manifest entry describes."""
    try:
        info = target.lstat()
    except OSError:
        return False
    return (
        target.is_file()
        and not target.is_symlink()
        and info.st_size == entry["size"]
        and info.st_mtime_ns == entry["mtime_ns"]
    )


def _commit(stage: Path, out: Path) -> None:
    previous = _read_manifest(out) if out.is_dir() else {}
    names = sorted(p.name for p in stage.iterdir())
    for name in names:  # check everything before moving anything
        target = out / name
        if not (target.exists() or target.is_symlink()):
            continue
        if name not in previous or not _unchanged(target, previous[name]):
            raise CaseError(
                _FIELD,
                f"{target} is in the way: it was not written by aeroflutter (or was changed "
                f"since); move it, or choose another output folder",
            )
    out.mkdir(parents=True, exist_ok=True)
    written: dict[str, Any] = {}
    for name in names:
        target = out / name
        (stage / name).replace(target)
        info = target.stat()
        written[name] = {"size": info.st_size, "mtime_ns": info.st_mtime_ns}
    for name, entry in previous.items():  # stale outputs of an earlier run
        target = out / name
        if name not in written and _unchanged(target, entry):
            target.unlink()
    manifest = {"written_by": "aeroflutter", "files": written}
    (out / MANIFEST).write_text(json.dumps(manifest, indent=1), encoding="utf-8")


@contextmanager
def staged_output(out_dir: Path) -> Iterator[Path]:
    """Write into a staging folder; move its files into ``out_dir`` only on success.

    The staging folder is made in the nearest existing folder at or above ``out_dir``
    (same file system, so the moves are renames), and removed in every case.

    Raises
    ------
    CaseError
        ``out_dir`` is not usable (see :func:`check_output_folder`), or an entry not
        written by aeroflutter is in the way.
    """
    out_dir = Path(out_dir).absolute()
    check_output_folder(out_dir)
    stage = Path(tempfile.mkdtemp(prefix=".aeroflutter-stage-", dir=_existing_ancestor(out_dir)))
    try:
        yield stage
        _commit(stage, out_dir)
    finally:
        shutil.rmtree(stage, ignore_errors=True)
