"""Benchmark: typical-section k sweep and p-k sweep against per-k / per-speed Python loops.

Run with ``python benchmarks/bench_sections.py``. Each vectorised solver is timed against
a straightforward loop of the same method in the same process (one eigen-solve per k, or
a per-speed, per-mode p-k iteration), and the ratio is printed; both give the same
flutter speed, which is printed too.
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Callable

import numpy as np
from scipy.optimize import linear_sum_assignment

from aeroflutter.aero.section_model import typical_section_system
from aeroflutter.flutter import KOptions, PKOptions, solve
from aeroflutter.flutter.pk_roots import pk_damping, ranked_roots, state_roots
from aeroflutter.flutter.system import GeneralizedSystem
from aeroflutter.flutter.tracking import match_cost
from aeroflutter.structure.section import FlapParameters, TypicalSection


def _best_of(fn: Callable[[], object], repeat: int = 5) -> tuple[float, object]:
    best, out = np.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def k_sweep_loop(system: GeneralizedSystem, k: np.ndarray) -> float:
    """The k-method one k at a time: eig per k, match per step, linear crossing."""
    k = np.sort(k)[::-1]
    b, rho = system.reference_semi_chord, system.density
    k_inv = np.linalg.inv(system.stiffness)
    lam_prev = vec_prev = None
    speeds, dampings = [], []
    for kk in k:
        aero = system.aero_matrices(np.array([kk]))[0]
        lam, vec = np.linalg.eig(k_inv @ (system.mass + rho * b * b / (2 * kk * kk) * aero))
        if lam_prev is not None:
            cost = match_cost(np.stack([lam_prev, lam]), np.stack([vec_prev, vec]), system.mass)[0]
            _, cols = linear_sum_assignment(cost)
            lam, vec = lam[cols], vec[:, cols]
        lam_prev, vec_prev = lam, vec
        omega = 1.0 / np.sqrt(lam.real)
        speeds.append(omega * b / kk)
        dampings.append(lam.imag / lam.real)
    u, g = np.array(speeds), np.array(dampings)
    best = np.inf
    for j in range(u.shape[1]):
        i = np.flatnonzero((g[:-1, j] < 0) & (g[1:, j] >= 0))
        if i.size:
            t = g[i[0], j] / (g[i[0], j] - g[i[0] + 1, j])
            best = min(best, u[i[0], j] + t * (u[i[0] + 1, j] - u[i[0], j]))
    return float(best)


def pk_loop(system: GeneralizedSystem, speeds: np.ndarray, tol: float = 1e-8) -> float:
    """p-k one speed and one mode at a time (the textbook double loop)."""
    n, b = system.size, system.reference_semi_chord
    scale = float(system.natural_frequencies.max())
    g_all = np.zeros((speeds.size, n))
    w_prev = system.natural_frequencies.copy()
    for i, u in enumerate(speeds):
        for j in range(n):
            w = w_prev[j]
            for _ in range(60):
                p, _ = state_roots(system, np.array([u]), np.array([w]))
                root = p[0, ranked_roots(p, scale)[0, j]]
                w_new = abs(root.imag)
                if abs(w_new - w) * b / u <= tol * max(w_new * b / u, 1e-3):
                    break
                w = w_new
            g_all[i, j] = pk_damping(np.array([root]), np.array([u]), b, scale)[0]
            w_prev[j] = w_new
    idx = np.flatnonzero(((g_all[:-1] < 0) & (g_all[1:] >= 0)).any(axis=1))
    return float(speeds[idx[0] + 1]) if idx.size else float("nan")


def main() -> None:
    warnings.simplefilter("ignore")
    fung = typical_section_system(
        TypicalSection(30.0, 0.0, 0.0, 0.6222, 40.0, np.sqrt(0.775), np.sqrt(2.41)),
        density=0.002378,
    )
    k = np.linspace(0.01, 2.0, 2000)
    t_vec, r = _best_of(lambda: solve(fung, k, method="k", options=KOptions(refine=False)))
    t_loop, u_loop = _best_of(lambda: k_sweep_loop(fung, k), repeat=3)
    print(
        f"2-DOF k sweep, 2000 k: vectorised {1e3 * t_vec:.1f} ms, per-k loop "
        f"{1e3 * t_loop:.1f} ms, ratio {t_loop / t_vec:.1f}x "
        f"(U_F {r.critical.speed:.3f} vs {u_loop:.3f} ft/s)"
    )
    t_ref, r_ref = _best_of(lambda: solve(fung, k, method="k"))
    print(
        f"  with Brent refinement of the crossing: {1e3 * t_ref:.1f} ms, "
        f"U_F {r_ref.critical.speed:.4f}"
    )

    flap = FlapParameters(0.6, 0.0125, 0.05, 0.2, 1 / 0.2108)
    three = typical_section_system(TypicalSection(1.0, -0.4, 0.2, 0.25, 40.0, 1.0, 2.0, flap=flap))
    speeds = np.linspace(1.0, 12.0, 200)
    t_vec, r = _best_of(lambda: solve(three, speeds, method="pk", options=PKOptions(refine=False)))
    t_loop, u_loop = _best_of(lambda: pk_loop(three, speeds), repeat=2)
    print(
        f"3-DOF p-k, 200 speeds: vectorised {1e3 * t_vec:.1f} ms, per-speed loop "
        f"{1e3 * t_loop:.1f} ms, ratio {t_loop / t_vec:.1f}x "
        f"(U_F/(b w_h) {r.critical.speed:.4f}; loop's first unstable grid speed {u_loop:.3f})"
    )


if __name__ == "__main__":
    main()
