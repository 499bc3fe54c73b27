"""Producer: a wing with doublet-lattice aerodynamics (the thesis's MSC Nastran route).

The modes reach the aerodynamic boxes through a spline (``aero/spline.py``): their
deflection ``z`` at each box's load point (quarter chord, mid span) and deflection and
streamwise slope at its receiving point (three-quarter chord). For harmonic motion the
normalwash at the receiving points is ``w/U = dz/dx + i (k / b_ref) z`` and the pressure
coefficients follow from the doublet-lattice influence matrix, ``D(k, M) dcp = w/U``.
The generalized aerodynamic force per unit dynamic pressure on mode i is
``Q_ij = sum_boxes A z_i(load point) dcp_j``, Nastran's
``Qhh = Phi_ka^T SKJ AJJ^-1 (D1JK + i k D2JK) Phi_ka``.

As in Nastran (MKAERO1), ``Qhh`` is computed at a table of reduced frequencies and
interpolated in k (cubic splines of its real and imaginary parts); the k-method and
p-k solvers then see an inexpensive ``Q(k)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.interpolate import CubicSpline

from aeroflutter.aero.dlm import PanelGrid, dlm_aic
from aeroflutter.flutter.system import GeneralizedSystem

__all__ = [
    "BoxModes",
    "DLMOptions",
    "ReducedFrequencyRangeError",
    "dlm_system",
    "generalized_aero_table",
]

# k = 0 and 24 values from 0.001 to 4, logarithmically spaced: going to 40 values moves
# the AGARD 445.6 (M = 0.901) and tapered-beam flutter speeds by less than 1e-6
DEFAULT_K_TABLE = np.concatenate([[0.0], np.geomspace(0.001, 4.0, 24)])
_AIC_BLOCK_BYTES = 64e6  # influence matrices held at once by generalized_aero_table


@dataclass(frozen=True, slots=True, eq=False)
class BoxModes:
    """Modal displacements at the boxes of a panel grid.

    Attributes
    ----------
    load_deflection : ndarray, shape (n_modes, n_boxes)
        ``z`` at the load points (up positive).
    receiving_deflection, receiving_slope : ndarray, shape (n_modes, n_boxes)
        ``z`` and ``dz/dx`` at the receiving points.
    """

    load_deflection: NDArray[np.float64]
    receiving_deflection: NDArray[np.float64]
    receiving_slope: NDArray[np.float64]


@dataclass(frozen=True, slots=True)
class DLMOptions:
    """Reduced frequencies of the Qhh table (``k = omega b_ref / U``) and the symmetry.

    ``symmetric``: the half wing's mirror image about y = 0 moves with it (a semispan
    model on a wall, or symmetric modes of a full wing).
    """

    k_table: tuple[float, ...] = tuple(DEFAULT_K_TABLE)
    symmetric: bool = True


def generalized_aero_table(
    grid: PanelGrid,
    modes: BoxModes,
    k: NDArray[np.float64],
    mach: float,
    *,
    reference_semi_chord: float,
    symmetric: bool = True,
) -> NDArray[np.complex128]:
    """``Qhh`` at the reduced frequencies ``k``, shape (n_k, n_modes, n_modes), per unit q.

    The influence matrices are formed and solved a block of k at a time, so that at most
    about ``_AIC_BLOCK_BYTES`` of them are held at once.
    """
    k = np.asarray(k, dtype=float)
    boxes = grid.area.size
    per_block = max(1, int(_AIC_BLOCK_BYTES // (16 * boxes * boxes)))
    weighted = modes.load_deflection * grid.area[None, :]
    out = np.empty((k.size, weighted.shape[0], weighted.shape[0]), dtype=complex)
    for start in range(0, k.size, per_block):  # a few blocks: memory, not speed
        kb = k[start : start + per_block]
        D = dlm_aic(grid, kb, mach, reference_semi_chord=reference_semi_chord, symmetric=symmetric)
        W = (
            modes.receiving_slope.T[None, :, :]
            + 1j
            * (kb / reference_semi_chord)[:, None, None]
            * (modes.receiving_deflection.T[None, :, :])
        )  # normalwash w/U per mode, (n_k, n_boxes, n_modes)
        dcp = np.linalg.solve(D, W)
        out[start : start + kb.size] = np.einsum("ib,kbj->kij", weighted, dcp)
    return out


class ReducedFrequencyRangeError(ValueError):
    """A solver asked for the aerodynamics above :data:`K_EXTENSION_LIMIT`."""


K_EXTENSION_LIMIT = 1000.0
"""Largest reduced frequency the Qhh table is extended to; a solver asking for more stops."""

_EXTENSION_FACTOR = 1.5  # the table is extended to this factor above the k asked for
_EXTENSION_STEP = 1.25  # geometric spacing of the table's new k values


class _QhhTable:
    """``Q(k, mach)`` of a doublet-lattice wing: Qhh at a k table, cubic in between.

    The table starts at ``DLMOptions.k_table``; a request above its top adds k values at
    the spacing ``_EXTENSION_STEP`` up to ``_EXTENSION_FACTOR`` times the k asked for,
    like adding an MKAERO1 card, and refits the splines. ``extended_to`` records how far.
    """

    def __init__(
        self,
        grid: PanelGrid,
        modes: BoxModes,
        mach: float,
        reference_semi_chord: float,
        options: DLMOptions,
    ) -> None:
        self._grid, self._modes, self._mach = grid, modes, float(mach)
        self._b, self._symmetric = reference_semi_chord, options.symmetric
        self.k = np.asarray(options.k_table, dtype=float)
        self.values = self._compute(self.k)
        self._fit()

    def _compute(self, k: NDArray[np.float64]) -> NDArray[np.complex128]:
        return generalized_aero_table(
            self._grid,
            self._modes,
            k,
            self._mach,
            reference_semi_chord=self._b,
            symmetric=self._symmetric,
        )

    def _fit(self) -> None:
        self._real = CubicSpline(self.k, self.values.real, axis=0)
        self._imag = CubicSpline(self.k, self.values.imag, axis=0)

    def _extend(self, k_needed: float) -> None:
        if not k_needed <= K_EXTENSION_LIMIT:
            raise ReducedFrequencyRangeError(
                f"the solver needs the doublet-lattice aerodynamics at k = {k_needed:.4g}, "
                f"above the limit {K_EXTENSION_LIMIT:g} of the Qhh table "
                f"(k = {self.k[0]:g} .. {self.k[-1]:.4g}); raise the lowest speed of the sweep"
            )
        top = min(_EXTENSION_FACTOR * k_needed, K_EXTENSION_LIMIT)
        count = max(2, int(np.ceil(np.log(top / self.k[-1]) / np.log(_EXTENSION_STEP))) + 1)
        new_k = np.geomspace(self.k[-1], top, count)[1:]
        self.values = np.concatenate([self.values, self._compute(new_k)])
        self.k = np.concatenate([self.k, new_k])
        self._fit()

    def __call__(self, k: NDArray[np.float64], mach: float) -> NDArray[np.complex128]:
        if mach != self._mach:
            raise ValueError(
                f"this doublet-lattice Qhh table is for Mach {self._mach:g}, asked for {mach:g}"
            )
        k = np.asarray(k, dtype=float)
        if k.size and (np.any(k < self.k[0]) or not np.all(np.isfinite(k))):
            raise ValueError(f"reduced frequencies must be finite and >= {self.k[0]:g}")
        if k.size and k.max() > self.k[-1]:
            self._extend(float(k.max()))
        return np.asarray(self._real(k) + 1j * self._imag(k), dtype=np.complex128)


def dlm_system(
    grid: PanelGrid,
    modes: BoxModes,
    *,
    mass: NDArray[np.float64],
    stiffness: NDArray[np.float64],
    density: float,
    mach: float,
    reference_semi_chord: float,
    structural_damping: float = 0.0,
    dof_labels: tuple[str, ...] = (),
    dof_types: tuple[str, ...] = (),
    options: DLMOptions = DLMOptions(),
) -> GeneralizedSystem:
    """The generalized system of a doublet-lattice wing on its modes.

    ``Q(k)`` interpolates the Qhh table in k; when a solver asks for a k above the
    table's top, the table is extended there (never clamped). The system is built for
    one Mach number, as Nastran's flutter solutions are: the operator refuses another.
    """
    table = _QhhTable(grid, modes, mach, reference_semi_chord, options)
    return GeneralizedSystem(
        mass=mass,
        damping=np.zeros_like(mass),
        stiffness=stiffness,
        aero=table,
        reference_semi_chord=reference_semi_chord,
        density=density,
        mach=mach,
        structural_damping=structural_damping,
        dof_labels=dof_labels,
        dof_types=dof_types,
    )
