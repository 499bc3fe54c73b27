"""The doublet-lattice method: lifting surfaces, their AICs and Qhh.

What each module holds:

- ``_grid``: the geometry, :class:`Planform` (a trapezoidal half wing), :class:`PanelGrid`
  (the boxes, in any planes parallel to the stream), :func:`quadrilateral_grid` (a
  CAERO1-like panel from 3-D points), :func:`trapezoidal_grid` (Nastran CAERO1 layout in
  z = 0), :func:`join_grids`;
- ``_coefficients``: the kernel approximation coefficients (Laschka's and Desmarais'
  exponential fits of ``1 - u/sqrt(1 + u^2)``);
- ``_kernel``: the planar kernel functions (horseshoe normalwash, the kernel integral
  I1, the incremental kernel, the doublet-line integral), pure and vectorised;
- ``_nonplanar``: their nonplanar counterparts (the horseshoe in 3-D, the integral I2,
  the K1 and K2 increments, the doublet-line moments and weights);
- ``_compiled``: the planar and the nonplanar AIC compiled with numba (steady part and
  increment, each (k, box pair) in one pass, parallel over receiving boxes), the default;
- ``_aic``: the AIC matrix assembly, :func:`dlm_aic`, :func:`vlm_aic`,
  :func:`steady_lift_slope`, :class:`AICOptions`;
- ``_errors``: :class:`DLMInputError` and :class:`ReducedFrequencyRangeError`, both
  ``ValueError`` subclasses (this package never raises ``CaseError``);
- :mod:`~aeroflutter.aero.dlm.system`: the generalized system of a wing on its modes,
  :func:`dlm_system`, with the Qhh table (:class:`ReducedFrequencyTable`, the k values
  as Nastran's MKAERO1 gives them, and :class:`QhhTable`, the lazily extended ``Q(k)``).

The method is Albano & Rodden's (1969) with Rodden, Giesing & Kalman's (1971) planar and
nonplanar kernel and Rodden, Taylor & McIntosh's (1998) quartic fit; each module cites the
sources it uses.
"""

from __future__ import annotations

from aeroflutter.aero.dlm._aic import AICOptions, dlm_aic, steady_lift_slope, vlm_aic
from aeroflutter.aero.dlm._errors import DLMInputError, ReducedFrequencyRangeError
from aeroflutter.aero.dlm._grid import (
    PanelGrid,
    Planform,
    join_grids,
    quadrilateral_grid,
    trapezoidal_grid,
)
from aeroflutter.aero.dlm.system import (
    ADAPTIVE_K_VALUES,
    DEFAULT_K_VALUES,
    K_EXTENSION_LIMIT,
    BoxModes,
    DLMOptions,
    QhhTable,
    ReducedFrequencyTable,
    dlm_system,
    generalized_aero_table,
)

__all__ = [
    "ADAPTIVE_K_VALUES",
    "DEFAULT_K_VALUES",
    "K_EXTENSION_LIMIT",
    "AICOptions",
    "BoxModes",
    "DLMInputError",
    "DLMOptions",
    "PanelGrid",
    "Planform",
    "QhhTable",
    "ReducedFrequencyRangeError",
    "ReducedFrequencyTable",
    "dlm_aic",
    "dlm_system",
    "generalized_aero_table",
    "join_grids",
    "quadrilateral_grid",
    "steady_lift_slope",
    "trapezoidal_grid",
    "vlm_aic",
]
