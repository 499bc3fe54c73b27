"""Benchmark: a 10,000-case typical-section study on Dask, 1 and 2 local workers, against a
plain loop in one process.

Run with ``python benchmarks/bench_sweep.py [--cases N] [--method determinant]``. The
study is Fung's 2-DOF section (built-in ``fung_2dof``) over a grid of mass ratio x plunge
frequency (100 x 100 for 10,000 cases), solved by one method. Printed, in one run:

- the plain loop: the same cases solved one after the other in this process
  (:func:`aeroflutter.sweep.worker.solve_case` on each case document, one BLAS thread as
  in a worker), cases per second;
- the study on a LocalCluster of 1 and of 2 workers (cluster start included, and
  reported apart), cases per second, and the 2-worker speed-up over 1;
- the overhead per case: (study time x workers - loop time) / cases, against the loop;
  and the engine's own share, (study time - the cases' time on the workers / workers) /
  cases, what the scheduler, batching, validation and Parquet add beyond the solves;
- the client's peak memory (RSS, sampled every 0.1 s by a thread) at the start, after the
  first tenth and at the end of each study run: flat means the client holds no more than
  its window of batches.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import threading
import time
import warnings
from contextlib import ExitStack
from pathlib import Path

import psutil


def _study(cases: int, method: str, folder: Path):
    from aeroflutter.sweep.study import parse_study

    side = int(round(cases**0.5))
    data = {
        "kind": "study",
        "name": "benchmark",
        "base": "fung_2dof",
        "methods": [method],
        "axes": [
            {"field": "section.mass_ratio", "range": {"min": 10.0, "max": 80.0, "count": side}},
            {"field": "section.omega_plunge", "range": {"min": 0.4, "max": 1.3, "count": side}},
        ],
    }
    return parse_study(data, study_dir=folder)


class _MemorySampler:
    """The process's RSS every 0.1 s: its trace, to read at fractions of the run."""

    def __init__(self) -> None:
        self.trace: list[tuple[float, int]] = []
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def _run(self) -> None:
        process = psutil.Process()
        while not self._stop.is_set():
            self.trace.append((time.perf_counter(), process.memory_info().rss))
            time.sleep(0.1)

    def __enter__(self) -> _MemorySampler:
        self._thread.start()
        return self

    def __exit__(self, *_: object) -> None:
        self._stop.set()
        self._thread.join()

    def at(self, fraction: float) -> float:
        """Peak RSS (MB) in the window up to ``fraction`` of the run's duration."""
        t0, t1 = self.trace[0][0], self.trace[-1][0]
        cut = t0 + fraction * (t1 - t0)
        return max(r for t, r in self.trace if t <= cut) / 2**20


def main() -> None:
    for name in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS", "NUMBA_NUM_THREADS"):
        os.environ.setdefault(name, "1")  # the loop runs as a worker does: set before numpy
    from aeroflutter.sweep.cases import case_document, study_cases
    from aeroflutter.sweep.engine import run_study, study_client
    from aeroflutter.sweep.worker import solve_case

    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--cases", type=int, default=10_000)
    parser.add_argument("--method", default="determinant")
    args = parser.parse_args()
    folder = Path(tempfile.mkdtemp(prefix="bench-sweep-"))
    study = _study(args.cases, args.method, folder)
    cases = list(study_cases(study))
    n = len(cases)
    print(f"{n} cases of Fung's 2-DOF section, method {args.method}")

    start = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for case in cases:
            solve_case(case_document(study, case), case.method, folder)
    loop = time.perf_counter() - start
    print(f"plain loop, one process: {loop:.1f} s, {n / loop:.1f} cases/s")

    rates = {}
    for workers in (1, 2):
        with ExitStack() as stack:
            t0 = time.perf_counter()
            client = study_client(stack, workers=workers, scheduler=None, retries=3)
            client.run(
                lambda: __import__("aeroflutter.pipeline")
            )  # imports, as a study's first batch
            started = time.perf_counter() - t0
            with _MemorySampler() as memory:
                run = run_study(study, folder / f"out-{workers}", client=client)
            rates[workers] = run.computed / run.seconds
            overhead = (run.seconds * workers - loop) / n
            import pyarrow.parquet as pq

            on_workers = sum(
                pq.read_table(folder / f"out-{workers}" / "results").column("seconds").to_pylist()
            )
            engine = (run.seconds - on_workers / workers) / n
            print(
                f"{workers} worker(s): cluster start {started:.1f} s; study {run.seconds:.1f} s, "
                f"{rates[workers]:.1f} cases/s ({run.statuses}); overhead per case "
                f"{overhead * 1e3:+.2f} ms against the loop's {loop / n * 1e3:.2f} ms (a case "
                f"takes {on_workers / n * 1e3:.2f} ms on a worker; the engine's own share "
                f"{engine * 1e3:+.3f} ms); client "
                f"RSS peak {memory.at(0.1):.0f} MB at 10 %, {memory.at(0.5):.0f} MB at 50 %, "
                f"{memory.at(1.0):.0f} MB at the end"
            )
    print(f"2 workers over 1: {rates[2] / rates[1]:.2f}x")


if __name__ == "__main__":
    main()
