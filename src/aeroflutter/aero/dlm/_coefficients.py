"""Kernel approximation coefficients: the exponential fits behind the kernel integral I1.

Both tables approximate, for u >= 0,

    1 - u / sqrt(1 + u^2)  ~  sum_n a_n exp(-s_n u),

which turns the kernel integral I1 (Landahl's form of the planar kernel) into closed-form
sums (:func:`aeroflutter.aero.dlm._kernel.kernel_integral_i1`). ``tests/test_dlm.py``
checks the fits against the function (Desmarais' to 2.6e-5, Laschka's to 1.4e-3).

References
----------
.. [1] Laschka, B., "Zur Theorie der harmonisch schwingenden tragenden Flaeche bei
   Unterschallanstroemung", Z. Flugwiss. 11(7), 1963, pp. 265-292: 11 terms,
   s_n = n c with c = 0.372; the coefficients as tabulated in Rodden, Giesing & Kalman,
   AGARD-CP-80-71 (1971), appendix, and in Blair, WL-TR-92-3028 (1992), p. 89.
.. [2] Desmarais, R. N., "An accurate and efficient method for evaluating the kernel of
   the integral equation relating pressure to normalwash in unsteady potential flow",
   AIAA paper 82-0687, 1982: 12 terms, s_n = 2^(n/m) b with m = 1, b = 0.009054814793;
   used with the quartic doublet-line fit by Rodden, Taylor & McIntosh, J. Aircraft
   35(5), 1998, pp. 720-727, doi:10.2514/2.2382.
"""

from __future__ import annotations

import numpy as np

from aeroflutter.flutter.arrays import readonly_array

__all__ = ["DESMARAIS", "KERNEL_FITS", "LASCHKA"]

_LASCHKA_A = (
    0.24186198,
    -2.7918027,
    24.991079,
    -111.59196,
    271.43549,
    -305.75288,
    -41.183630,
    545.98537,
    -644.78155,
    328.72755,
    -64.279511,
)
_LASCHKA_C = 0.372

_DESMARAIS_A = (
    0.000319759140,
    -0.000055461471,
    0.002726074362,
    0.005749551566,
    0.031455895072,
    0.106031126212,
    0.406838011567,
    0.798112357155,
    -0.417749229098,
    0.077480713894,
    -0.012677284771,
    0.001787032960,
)
_DESMARAIS_B = 0.009054814793

# (a_n, s_n) per table, as read-only float arrays.
LASCHKA = (
    readonly_array(_LASCHKA_A, dtype=float),
    readonly_array(_LASCHKA_C * np.arange(1, len(_LASCHKA_A) + 1, dtype=float), dtype=float),
)
DESMARAIS = (
    readonly_array(_DESMARAIS_A, dtype=float),
    readonly_array(
        _DESMARAIS_B * 2.0 ** np.arange(1, len(_DESMARAIS_A) + 1, dtype=float), dtype=float
    ),
)

KERNEL_FITS = {"laschka": LASCHKA, "desmarais": DESMARAIS}
