"""Progress bars on long work (the doublet-lattice Qhh table, ``reproduce``'s studies).

A :func:`progress_bar` is a tqdm bar on stderr that appears only once the work has run
for :data:`PROGRESS_DELAY` seconds, and never when stderr is not a terminal (tqdm's
``disable=None``), so pipes, logs and tests see nothing of it. The solvers and producers
never write: they take a plain callback, which the bar supplies.
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager
from typing import TypeVar

from tqdm import tqdm

__all__ = ["PROGRESS_DELAY", "progress_bar", "progress_items", "progress_write"]

PROGRESS_DELAY = 2.0
"""Seconds of work after which a bar appears."""

T = TypeVar("T")


def _bar(total: int | None, desc: str, unit: str, delay: float) -> tqdm:
    return tqdm(
        total=total,
        desc=desc,
        unit=unit,
        file=sys.stderr,
        disable=None,  # off when stderr is not a terminal
        delay=delay,
        leave=False,
        dynamic_ncols=True,
    )


@contextmanager
def progress_bar(
    total: int, desc: str, *, unit: str = "it", delay: float = PROGRESS_DELAY
) -> Iterator[Callable[[int], None]]:
    """A bar of ``total`` steps for the ``with`` block; yields ``update(n)``, which
    advances it by n steps (the callback a producer takes)."""
    bar = _bar(total, desc, unit, delay)
    try:
        yield bar.update
    finally:
        bar.close()


def progress_items(
    items: Iterable[T], desc: str, *, total: int | None = None, unit: str = "it"
) -> Iterator[T]:
    """``items``, one by one, with a bar that advances on each (shown at once on a
    terminal: for loops whose steps are each long, such as ``reproduce``'s studies)."""
    bar = _bar(total, desc, unit, 0.0)
    try:
        for item in items:
            yield item
            bar.update(1)
    finally:
        bar.close()


def progress_write(message: str) -> None:
    """Print ``message`` on stderr as a line of its own, above any bar in progress."""
    tqdm.write(message, file=sys.stderr)
