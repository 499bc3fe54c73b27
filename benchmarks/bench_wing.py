"""Benchmark: a 200-element, 6-mode strip-theory wing, end to end.

Run with ``python benchmarks/bench_wing.py``. Case -> Euler-Bernoulli modes (200
elements, 3 bending + 3 torsion) -> strip-theory system -> k sweep over 500 reduced
frequencies and p-k over 100 speeds. Each solver is also timed as a straightforward
per-k / per-speed Python loop of the same method on the same system, in the same run, and
the ratio is printed (issue 4 aims at under 1 s end to end).
"""

from __future__ import annotations

import sys
import time
import warnings
from pathlib import Path

import numpy as np

from aeroflutter.cases.loader import parse_case
from aeroflutter.flutter import KOptions, PKOptions, solve
from aeroflutter.pipeline import build_system
from aeroflutter.studies.thesis_wings import beam_case_data

sys.path.insert(0, str(Path(__file__).parent))
from bench_sections import k_sweep_loop, pk_loop  # noqa: E402


def main() -> None:
    warnings.simplefilter("ignore")
    data = beam_case_data("tapered", "euler-bernoulli", bending=3, torsion=3)
    k = np.linspace(0.01, 3.0, 500)
    speeds = np.linspace(2.0, 100.0, 100)
    t0 = time.perf_counter()
    case = parse_case(data)
    system = build_system(case)
    t_modes = time.perf_counter() - t0
    t1 = time.perf_counter()
    r_k = solve(system, k, method="k", options=KOptions())
    t_k = time.perf_counter() - t1
    t2 = time.perf_counter()
    r_pk = solve(system, speeds, method="pk", options=PKOptions())
    t_pk = time.perf_counter() - t2
    total = time.perf_counter() - t0
    print(
        f"6-mode tapered wing, 200 elements: modes + system {t_modes:.3f} s, "
        f"k sweep (500 k) {t_k:.3f} s, p-k (100 speeds) {t_pk:.3f} s, "
        f"end to end {total:.3f} s"
    )
    print(f"  U_F: k {r_k.critical.speed:.4f}, p-k {r_pk.critical.speed:.4f} m/s")
    t3 = time.perf_counter()
    u_loop = k_sweep_loop(system, k)
    t_k_loop = time.perf_counter() - t3
    t4 = time.perf_counter()
    u_pk_loop = pk_loop(system, speeds)
    t_pk_loop = time.perf_counter() - t4
    t5 = time.perf_counter()
    solve(system, k, method="k", options=KOptions(refine=False))
    t_k_plain = time.perf_counter() - t5
    t6 = time.perf_counter()
    solve(system, speeds, method="pk", options=PKOptions(refine=False))
    t_pk_plain = time.perf_counter() - t6
    print(
        f"  k sweep without root refinement {t_k_plain:.3f} s vs per-k loop {t_k_loop:.3f} s: "
        f"ratio {t_k_loop / t_k_plain:.1f}x (loop U_F {u_loop:.4f})"
    )
    print(
        f"  p-k without root refinement {t_pk_plain:.3f} s vs per-speed loop "
        f"{t_pk_loop:.3f} s: ratio {t_pk_loop / t_pk_plain:.1f}x "
        f"(loop's first unstable grid speed {u_pk_loop:.2f})"
    )


if __name__ == "__main__":
    main()
