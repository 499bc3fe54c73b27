"""Example 2: the thesis's double-tapered beam as a strip-theory wing, three modal methods.

Thesis section 4.4.2 with the dimensions reconstructed in docs/thesis-inputs.md: a 3 m aluminium
cantilever, chord 1.0 -> 0.5 m, thickness 10 -> 5 mm, sea-level air. The thesis's MSC
Nastran doublet-lattice p-k analysis gives 53.7 m/s; strip theory, with no tip loss,
comes out lower (the thesis's conclusion), and Euler-Bernoulli, Timoshenko and
concentrated-mass modes agree closely for this slender beam.

Run: ``python docs/examples/ex02_tapered_wing.py``.
"""

from __future__ import annotations

from aeroflutter.cases.loader import parse_case
from aeroflutter.pipeline import run_case
from aeroflutter.studies.thesis_wings import beam_case_data


def flutter_speeds() -> dict[str, float]:
    """p-k flutter speed (m/s) with modes from each method."""
    speeds = {}
    for method in ("euler-bernoulli", "timoshenko", "lumped-mass"):
        case = parse_case(beam_case_data("tapered", method))
        speeds[method] = run_case(case, method="pk").result.critical.speed
    return speeds


if __name__ == "__main__":
    for method, speed in flutter_speeds().items():
        print(f"{method:>16}: U_F = {speed:.2f} m/s  (thesis's Nastran DLM: 53.7)")
