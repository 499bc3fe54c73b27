"""``aeroflutter sweep STUDY.toml [--out DIR] [--workers N] [--scheduler ADDRESS]``."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

from tqdm import tqdm

from aeroflutter.errors import CaseError

__all__ = ["EXIT_INTERRUPTED", "add_sweep_parser", "sweep_command"]

EXIT_INTERRUPTED = 130
"""Exit code of a study stopped by Ctrl-C (128 + SIGINT, as shells report it)."""


def add_sweep_parser(sub: Any, epilog: str) -> None:
    """The ``sweep`` subcommand's arguments."""
    sweep = sub.add_parser(
        "sweep",
        help="a parametric study over a case's fields, on Dask, into Parquet",
        description="Run a study (a base case and axes over its fields: grids, lists, "
        "random or Latin-hypercube samples, Monte Carlo) on a Dask LocalCluster or an "
        "existing scheduler. Rows go to DIR/results/*.parquet as batches finish; running "
        "again with the same --out computes only the cases not stored yet. "
        "DIR/summary.md, summary.html and sweep.png are written at the end.",
        epilog=f"{epilog} 130: stopped by Ctrl-C (the same command resumes).",
    )
    sweep.add_argument("study", type=Path, help='the study file (kind = "study")')
    sweep.add_argument(
        "--out",
        type=Path,
        default=None,
        metavar="DIR",
        help="results folder (default: ./STUDY-sweep)",
    )
    sweep.add_argument(
        "--workers",
        type=int,
        default=None,
        metavar="N",
        help="worker processes of the LocalCluster (default: the machine's cores)",
    )
    sweep.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDRESS",
        help="an existing Dask scheduler, e.g. tcp://10.0.0.5:8786 (instead of a LocalCluster)",
    )


def _progress_bar(total: int) -> tuple[tqdm, Callable[[int, int, int], None]]:
    bar = tqdm(total=total, desc="cases", unit=" cases", file=sys.stderr, disable=None, leave=False)
    shown = [0]

    def update(done: int, failed: int, _total: int) -> None:
        bar.update(done - shown[0])
        shown[0] = done
        bar.set_postfix(failed=failed, refresh=False)

    return bar, update


def sweep_command(args: argparse.Namespace) -> int:
    """Run the study; print what was stored and where."""
    from aeroflutter.sweep.cases import study_cases
    from aeroflutter.sweep.engine import run_study
    from aeroflutter.sweep.store import ResultStore
    from aeroflutter.sweep.study import load_study
    from aeroflutter.sweep.summary import write_summary

    if args.workers is not None and not 1 <= args.workers <= 1024:
        raise CaseError("--workers", f"must be 1 .. 1024, got {args.workers}")
    if args.workers is not None and args.scheduler is not None:
        raise CaseError("--workers", "a scheduler's workers are its own: give one of the two")
    study = load_study(args.study)
    out = args.out or Path(f"{args.study.stem}-sweep")
    total = sum(1 for _ in study_cases(study))
    bar, update = _progress_bar(total)
    try:
        run = run_study(study, out, workers=args.workers, scheduler=args.scheduler, progress=update)
    except KeyboardInterrupt:
        bar.close()
        print(
            f"aeroflutter: interrupted; the finished batches are in {out}/results: run the "
            "same command again to compute the rest",
            file=sys.stderr,
        )
        return EXIT_INTERRUPTED
    finally:
        bar.close()
    summary = write_summary(study, ResultStore(study, out), run)
    counts = ", ".join(f"{n} {s}" for s, n in summary.statuses.items() if n)
    print(
        f"{study.name}: {run.total} cases ({counts}); this run computed {run.computed} "
        f"({run.skipped} already stored) in {run.seconds:.1f} s"
        + (f" on {run.workers} workers, {run.rate:.1f} cases/s" if run.computed else "")
    )
    print(f"results: {out}/results/*.parquet; summary: {out}/summary.md, summary.html, sweep.png")
    return 0
