"""Benchmark: beam modal analysis at 200 and 20,000 elements against a dense baseline.

Run with ``python benchmarks/bench_modes.py``. The model is the thesis's uniform beam
(3 m, 0.9 m x 10 mm aluminium, all six DOF families, Euler-Bernoulli elements). For each
size it prints the wall time (best of a few runs) and the tracemalloc peak of
``fe_modes`` (COO assembly, vectorised over elements, plus shift-invert Lanczos with the
exact cantilever flexibility operator), the first bending frequency's error against
thesis eq. (3.71) (our elements include rotary inertia, which alone lowers it by 2.15e-6),
and the same for the baseline: dense assembly (``np.add.at`` into full matrices) and dense
``scipy.linalg.eigh(K, M, subset_by_index=...)``.

The dense baseline cannot run at 20,000 elements (120,000 DOFs: 115 GB per matrix); it is
timed at the largest size it does in reasonable time (``DENSE_MAX`` elements) and its time
is extrapolated to 20,000 elements with its O(n^3) cost; the printout says which numbers
are measured and which are extrapolated.
"""

from __future__ import annotations

import time
import tracemalloc
from collections.abc import Callable

import numpy as np
import scipy.linalg

from aeroflutter.structure import RectangularSections, WingProperties, fe_modes
from aeroflutter.structure.analytic import cantilever_bending_roots
from aeroflutter.structure.beam import Material
from aeroflutter.structure.fe_element import beam_element_matrices
from aeroflutter.structure.quadrature import GAUSS_XI

SIZES = (200, 20_000)
DENSE_MAX = 500
MODES = dict(bending_modes=2, torsion_modes=2)

WING = WingProperties(
    3.0,
    RectangularSections(Material.isotropic(70e9, 2700.0, poisson_ratio=0.35), 0.9, 0.01, 0.9, 0.01),
)
_P = WING.evaluate(np.array([0.0]))
EXACT_BENDING = float(
    cantilever_bending_roots(1)[0] ** 2
    * np.sqrt(_P.bending_stiffness[0] / (_P.mass_per_length[0] * WING.semi_span**4))
)


def dense_baseline(elements: int) -> float:
    """Dense assembly + dense generalized eigh; returns the first bending frequency."""
    y = np.linspace(0.0, WING.semi_span, elements + 1)
    length = np.diff(y)
    p = WING.evaluate((y[:-1, None] + GAUSS_XI * length[:, None]).ravel())
    shape = (elements, GAUSS_XI.size)
    k_el, m_el = beam_element_matrices(
        length,
        **{
            name: getattr(p, name).reshape(shape)
            for name in (
                "bending_stiffness",
                "chordwise_bending_stiffness",
                "torsional_stiffness",
                "axial_stiffness",
                "mass_per_length",
                "inertia_per_length",
                "flapwise_rotary_inertia",
                "chordwise_rotary_inertia",
                "static_unbalance",
            )
        },
    )
    n = 6 * (elements + 1)
    dofs = 6 * np.arange(elements)[:, None] + np.arange(12)
    k, m = np.zeros((n, n)), np.zeros((n, n))
    np.add.at(k, (dofs[:, :, None], dofs[:, None, :]), k_el)
    np.add.at(m, (dofs[:, :, None], dofs[:, None, :]), m_el)
    w = scipy.linalg.eigh(k[6:, 6:], m[6:, 6:], eigvals_only=True, subset_by_index=[0, 7])
    return float(np.sqrt(w[0]))


def ours(elements: int) -> float:
    modes = fe_modes(WING, elements=elements, **MODES)
    return float(modes.frequency[np.array(modes.family) == "bending"][0])


def measure(fn: Callable[[int], float], elements: int, repeat: int) -> tuple[float, float, float]:
    """(best time s, tracemalloc peak MiB, relative error of the first bending frequency)."""
    best, value = np.inf, np.nan
    for _ in range(repeat):
        t0 = time.perf_counter()
        value = fn(elements)
        best = min(best, time.perf_counter() - t0)
    tracemalloc.start()
    fn(elements)
    peak = tracemalloc.get_traced_memory()[1] / 2**20
    tracemalloc.stop()
    return best, peak, value / EXACT_BENDING - 1.0


def main() -> None:
    print(f"first bending, eq. (3.71): {EXACT_BENDING:.7f} rad/s")
    print(f"{'method':<34}{'elements':>9}{'time s':>11}{'peak MiB':>10}{'bending error':>15}")
    rows = {}
    for n in SIZES:
        rows[("ours", n)] = measure(ours, n, repeat=5 if n <= 1000 else 2)
    for n in sorted({SIZES[0], DENSE_MAX}):
        rows[("dense", n)] = measure(dense_baseline, n, repeat=3 if n <= 200 else 1)
    for (kind, n), (t, peak, err) in sorted(rows.items(), key=lambda r: (r[0][1], r[0][0])):
        label = "sparse COO + flexibility Lanczos" if kind == "ours" else "dense + scipy eigh"
        print(f"{label:<34}{n:>9}{t:>11.4f}{peak:>10.1f}{err:>15.2e}")
    t200 = rows[("dense", SIZES[0])][0] / rows[("ours", SIZES[0])][0]
    print(f"\nratio dense / ours at {SIZES[0]} elements (measured, same run): {t200:.1f}x")
    t_dense_big = rows[("dense", DENSE_MAX)][0] * (SIZES[1] / DENSE_MAX) ** 3
    mem_dense_big = 2 * (6 * SIZES[1]) ** 2 * 8 / 2**30
    print(
        f"dense at {SIZES[1]} elements: extrapolated from {DENSE_MAX} elements as n^3: "
        f"{t_dense_big:.3g} s and {mem_dense_big:.0f} GiB for K and M (not run)"
    )
    print(
        f"ratio dense (extrapolated) / ours (measured) at {SIZES[1]} elements: "
        f"{t_dense_big / rows[('ours', SIZES[1])][0]:.3g}x"
    )


if __name__ == "__main__":
    main()
