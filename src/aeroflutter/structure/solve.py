"""Front end of the modal producers: options, the METHODS table and :func:`compute_modes`.

Each method maps a :class:`~aeroflutter.structure.beam.WingProperties` and
:class:`StructureOptions` to the *full* computed spectrum (a :class:`Modes` in ascending
frequency); :func:`compute_modes` then selects the case's ``bending_modes`` and
``torsion_modes`` (bending first, then torsion), which is what the strip-theory and
doublet-lattice wings and ``aeroflutter modes`` use.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np

from aeroflutter.structure.analytic import uniform_cantilever_modes
from aeroflutter.structure.beam import WingProperties
from aeroflutter.structure.cantilever import deformation_energy_shares, solve_cantilever
from aeroflutter.structure.fe_assembly import assemble_beam
from aeroflutter.structure.lumped import lumped_mass_modes
from aeroflutter.structure.modes import Modes, make_modes, select_modes

__all__ = [
    "METHODS",
    "Method",
    "ModeSelectionError",
    "StructureOptions",
    "compute_modes",
    "fe_modes",
    "solve_modes",
]

Method = Literal["euler-bernoulli", "timoshenko", "lumped-mass", "analytic", "modal"]


@dataclass(frozen=True, slots=True)
class StructureOptions:
    """``[structure]`` of a wing case.

    Attributes
    ----------
    method : {"euler-bernoulli", "timoshenko", "lumped-mass", "analytic", "modal"}
    elements : int
        FE elements, lumped-mass segments, or analytic sampling intervals (nodes - 1).
    bending_modes, torsion_modes : int
        How many of each family the flutter model uses (>= 0, not both 0).
    solver : {"auto", "dense", "sparse"}
        Eigen-solver of the FE methods (see
        :func:`~aeroflutter.structure.cantilever.solve_cantilever`).
    modes_file, shapes_file : Path or None
        Modal data of method "modal" (resolved paths).
    """

    method: Method = "euler-bernoulli"
    elements: int = 200
    bending_modes: int = 1
    torsion_modes: int = 1
    solver: Literal["auto", "dense", "sparse"] = "auto"
    modes_file: Path | None = None
    shapes_file: Path | None = None


def fe_modes(
    wing: WingProperties,
    *,
    elements: int = 200,
    theory: Literal["euler-bernoulli", "timoshenko"] = "euler-bernoulli",
    bending_modes: int = 1,
    torsion_modes: int = 1,
    solver: Literal["auto", "dense", "sparse"] = "auto",
) -> Modes:
    """Lowest modes of the 12-DOF beam model, enough to hold the requested families.

    Starts with 2 (bending_modes + torsion_modes) + 6 modes and doubles the count until
    the wanted numbers of bending and torsion modes are among them (or every DOF is).

    Returns
    -------
    Modes
        Method ``theory``, nodes = element ends, ascending frequency.

    Examples
    --------
    >>> wing = WingProperties.uniform(semi_span=4.0, chord=1.0, mass_per_length=12.0,
    ...     inertia_per_length=0.9, bending_stiffness=2e5, torsional_stiffness=3e4)
    >>> modes = fe_modes(wing, elements=50)
    >>> modes.mode_type[:3], round(float(modes.frequency[0]), 4)
    (('bending', 'torsion', 'bending'), 28.3697)
    """
    model = assemble_beam(wing, elements=elements, theory=theory)
    n = model.stiffness.shape[0]
    k = min(n, 2 * (bending_modes + torsion_modes) + 6)
    while True:
        omega_sq, vectors = solve_cantilever(model, k, solver=solver)
        share = deformation_energy_shares(model, vectors)
        dominant = np.argmax(share, axis=1)
        if (
            np.sum(dominant == 0) >= bending_modes and np.sum(dominant == 1) >= torsion_modes
        ) or k == n:
            break
        k = min(n, 2 * k)
    full = np.zeros((k, 6 * model.y.size))
    full[:, model.free_dofs] = vectors.T
    return make_modes(theory, model.y, omega_sq, full.reshape(k, model.y.size, 6), None, share)


def _beam_elements(
    theory: Literal["euler-bernoulli", "timoshenko"],
) -> Callable[[WingProperties, StructureOptions], Modes]:
    """The FE producer of one beam theory, with the case's options."""

    def produce(wing: WingProperties, options: StructureOptions) -> Modes:
        return fe_modes(
            wing,
            elements=options.elements,
            theory=theory,
            bending_modes=options.bending_modes,
            torsion_modes=options.torsion_modes,
            solver=options.solver,
        )

    return produce


def _lumped(wing: WingProperties, options: StructureOptions) -> Modes:
    return lumped_mass_modes(wing, segments=options.elements)


def _analytic(wing: WingProperties, options: StructureOptions) -> Modes:
    if not wing.is_uniform:
        raise ValueError(
            "'analytic' (thesis eq. 3.71) needs a uniform "
            "wing (constant properties, equal root and tip sections); use "
            "'euler-bernoulli', 'timoshenko' or 'lumped-mass'",
        )
    per_family = max(options.bending_modes, options.torsion_modes) + 2
    return uniform_cantilever_modes(wing, nodes=options.elements + 1, modes_per_family=per_family)


METHODS: dict[str, Callable[[WingProperties, StructureOptions], Modes]] = {
    "euler-bernoulli": _beam_elements("euler-bernoulli"),
    "timoshenko": _beam_elements("timoshenko"),
    "lumped-mass": _lumped,
    "analytic": _analytic,
}


def solve_modes(wing: WingProperties, options: StructureOptions) -> Modes:
    """Every mode the chosen method computes, ascending frequency (no selection).

    Raises
    ------
    ValueError
        For method "modal" (modes read from files, not computed) and for the analytic
        method on a non-uniform wing.
    """
    if options.method not in METHODS:
        raise ValueError(
            f"modes cannot be computed for method {options.method!r}: 'modal' data are "
            f"read from modes_file / shapes_file; computed methods are {sorted(METHODS)}"
        )
    return METHODS[options.method](wing, options)


def compute_modes(wing: WingProperties, options: StructureOptions) -> Modes:
    """The modes a wing uses: first ``bending_modes`` bending, then ``torsion_modes`` torsion.

    Returns
    -------
    Modes
        The selected modes, bending first (ascending), then torsion (ascending).

    Raises
    ------
    ModeSelectionError
        When the model has fewer modes of a family than asked (e.g. more than
        ``elements`` bending modes of the lumped-mass model).
    ValueError
        When the method cannot be computed for this wing (:func:`solve_modes`).
    """
    modes = solve_modes(wing, options)
    try:
        return select_modes(modes, options.bending_modes, options.torsion_modes)
    except ValueError as err:
        raise ModeSelectionError(
            f"{err} from the {options.method} model with elements = "
            f"{options.elements}; ask for fewer modes or more elements"
        ) from None


class ModeSelectionError(ValueError):
    """The computed spectrum holds fewer modes of a family than the case asks for."""
