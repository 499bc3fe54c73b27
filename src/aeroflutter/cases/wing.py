"""Wing case files (``kind = "wing"``): the checks across fields, and the typed case.

:func:`parse_wing_case` validates a TOML document (already loaded into a dict) once and
returns a frozen :class:`WingCase`; every bad input raises one
:class:`~aeroflutter.errors.CaseError` naming the field and the accepted range.

The tables themselves are in :mod:`aeroflutter.cases.wing_schema`. Spanwise properties
given as tables are interpolated linearly between their stations.

The structure is either solid rectangular sections of one material (``[wing.material]``,
``[wing.root]``, ``[wing.tip]``; chord and thickness linear in between, thesis eqs.
(3.67)-(3.68), ``section_model`` "beam" or "plate" for the form of EI) or explicit
properties per unit span (``[wing.properties]``): chord, mass_per_length,
inertia_per_length (torsional, about the elastic axis), bending_stiffness (flapwise EI),
torsional_stiffness (GJ), and optionally chordwise_bending_stiffness, axial_stiffness,
shear_stiffness and chordwise_shear_stiffness (k G A; used by "timoshenko" and by the
lumped-mass shear term), flapwise_rotary_inertia and chordwise_rotary_inertia (rho I of the
bending planes). Left-out stiffnesses are rigid (those DOFs are not modelled).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
from pydantic import ValidationError

from aeroflutter.aero.dlm import Planform
from aeroflutter.cases.common import (
    FlowTable,
    ReferenceTable,
    SolverSettings,
    solver_settings,
    validation_error_to_case_error,
)
from aeroflutter.cases.surfaces import LiftingSurface, box_fractions, lifting_surface
from aeroflutter.cases.wing_schema import (
    AeroTable,
    PropertiesTable,
    PropertyTable,
    SectionTable,
    StructureTable,
    WingCaseFile,
    WingTable,
)
from aeroflutter.errors import CaseError
from aeroflutter.structure.beam import (
    REFERENCE_STATION,
    Material,
    RectangularSections,
    SpanwiseDistribution,
    TabulatedProperties,
    WingProperties,
)
from aeroflutter.structure.solve import StructureOptions

__all__ = [
    "REFERENCE_STATION",
    "AeroOptions",
    "WingCase",
    "parse_wing_case",
    "reference_semi_chord",
]


@dataclass(frozen=True, slots=True)
class AeroOptions:
    """``[aero]``: model "strip" or "dlm", box counts, planform, reference semi-chord, and
    the strip-theory corrections (Prandtl-Glauert, lift-curve-slope factor; both off by
    default so that the thesis's numbers come out). ``chordwise_fractions`` and
    ``spanwise_fractions`` are the box edges as fractions of the local chord (0 at the
    leading edge) and of the span (0 at the root): equal, cosine-spaced, or the case's own
    divisions (``chordwise_boxes`` and ``spanwise_boxes`` are their counts). ``k_table``:
    ``"fixed"`` (Qhh at the default table, extended on demand) or ``"adaptive"`` (a short
    starting table refined at the flutter points until they no longer move). ``surfaces``:
    the ``[[aero.surfaces]]`` that replace the planform (empty: the planform's boxes)."""

    model: Literal["strip", "dlm"]
    chordwise_boxes: int
    spanwise_boxes: int
    planform: Planform | None
    reference_semi_chord: float | None
    prandtl_glauert: bool = False
    lift_slope_factor: float = 1.0
    chordwise_fractions: tuple[float, ...] = ()
    spanwise_fractions: tuple[float, ...] = ()
    k_table: Literal["fixed", "adaptive"] = "fixed"
    surfaces: tuple[LiftingSurface, ...] = ()

    def box_fractions(self) -> tuple[tuple[float, ...], tuple[float, ...]]:
        """(chordwise, spanwise) fractions of the box edges, from 0 to 1."""
        return self.chordwise_fractions, self.spanwise_fractions


@dataclass(frozen=True, slots=True, eq=False)
class WingCase:
    """A validated wing case.

    Attributes
    ----------
    name : str
    wing : WingProperties or None
        None only for ``method = "modal"`` cases without a ``[wing]`` table.
    structure : StructureOptions
        With ``elements`` resolved (default 200, or 10 segments for "lumped-mass") and
        the modal files resolved against the case's directory.
    aero : AeroOptions
    flow : FlowTable
    solver : SolverSettings
        With its grids built.
    reference : ReferenceTable
    reference_semi_chord : float
        b_ref of every k of the case, whatever the aerodynamic model
        (:data:`REFERENCE_STATION`).
    """

    name: str
    wing: WingProperties | None
    structure: StructureOptions
    aero: AeroOptions
    flow: FlowTable
    solver: SolverSettings
    reference: ReferenceTable
    reference_semi_chord: float


def reference_semi_chord(aero: AeroOptions, wing: WingProperties | None) -> float:
    """b_ref: ``[aero] reference_semi_chord``, else the semi-chord at 75 % of the semi-span
    of the wing or, for modal data without one, of the planform."""
    if aero.reference_semi_chord is not None:
        return aero.reference_semi_chord
    if wing is not None:
        return wing.reference_semi_chord()
    if aero.planform is not None:
        p = aero.planform
        return 0.5 * (p.root_chord + REFERENCE_STATION * (p.tip_chord - p.root_chord))
    if aero.surfaces:  # the first surface's, as for a planform
        f = aero.surfaces[0]
        return 0.5 * (f.root_chord + REFERENCE_STATION * (f.tip_chord - f.root_chord))
    if aero.model == "dlm":
        raise CaseError("aero.planform", "a doublet-lattice wing on modal data needs its planform")
    raise CaseError("wing", "strip theory needs the [wing] table (chord, elastic axis, mass)")


ISOTROPY_TOLERANCE = 0.02
"""Relative mismatch allowed between a given G and E / (2 (1 + nu)) (rounded handbook data)."""

_PROPERTY_MIN = {"flapwise_rotary_inertia": 0.0, "chordwise_rotary_inertia": 0.0}


def _distribution(
    table: PropertyTable,
    field: str,
    *,
    minimum: float | None = 0.0,
    inclusive: bool = False,
    maximum: float | None = None,
) -> SpanwiseDistribution:
    """Check the range of a number / table and make it a SpanwiseDistribution."""
    values = np.asarray(table.values, dtype=float)
    constant = table.stations == [0.0, 1.0] and values[0] == values[1]
    where = field if constant else f"{field}.values"
    if minimum is not None:
        bad = values < minimum if inclusive else values <= minimum
        if np.any(bad):
            rel = ">=" if inclusive else ">"
            raise CaseError(where, f"must be {rel} {minimum:g}, got {float(values[bad][0])!r}")
    if maximum is not None and np.any(values > maximum):
        worst = float(values[values > maximum][0])
        raise CaseError(where, f"must be <= {maximum:g}, got {worst!r}")
    return SpanwiseDistribution(np.asarray(table.stations, dtype=float), values)


def _section(table: SectionTable | None, which: str) -> SectionTable:
    if table is None:
        raise CaseError(
            f"wing.{which}",
            "required key is missing (solid sections need "
            "[wing.material], [wing.root] and [wing.tip])",
        )
    if table.thickness > table.chord:
        raise CaseError(
            f"wing.{which}.thickness",
            f"must not exceed the {which} chord ({table.chord!r}), got {table.thickness!r}",
        )
    return table


def _sections(w: WingTable) -> RectangularSections | TabulatedProperties:
    if w.properties is not None:
        for key in ("material", "root", "tip", "section_model", "shear_factor"):
            if getattr(w, key) is not None:
                raise CaseError(
                    f"wing.{key}",
                    "give either [wing.properties] or "
                    "[wing.material] with [wing.root] and [wing.tip], not both",
                )
        p = w.properties
        dists = {}
        for name in PropertiesTable.model_fields:
            table = getattr(p, name)
            if table is not None:
                dists[name] = _distribution(
                    table,
                    f"wing.properties.{name}",
                    minimum=_PROPERTY_MIN.get(name, 0.0),
                    inclusive=name in _PROPERTY_MIN,
                )
        return TabulatedProperties(**dists)
    if w.material is None:
        raise CaseError(
            "wing.material",
            "required key is missing: give [wing.material] "
            "with [wing.root] and [wing.tip], or [wing.properties]",
        )
    mat = w.material
    if mat.poisson_ratio is not None and mat.shear_modulus is not None:
        isotropic_g = mat.youngs_modulus / (2.0 * (1.0 + mat.poisson_ratio))
        if abs(mat.shear_modulus - isotropic_g) > ISOTROPY_TOLERANCE * isotropic_g:
            raise CaseError(
                "wing.material.shear_modulus",
                f"must match E / (2 (1 + nu)) = {isotropic_g:.6g} within "
                f"{100 * ISOTROPY_TOLERANCE:g} % for an isotropic material, got "
                f"{mat.shear_modulus!r}; give only one of poisson_ratio and shear_modulus",
            )
    if mat.poisson_ratio is None and mat.shear_modulus is None:
        raise CaseError(
            "wing.material.poisson_ratio",
            "give poisson_ratio (-1 < nu < 0.5) or shear_modulus (> 0)",
        )
    material = Material.isotropic(
        mat.youngs_modulus,
        mat.density,
        poisson_ratio=mat.poisson_ratio,
        shear_modulus=mat.shear_modulus,
    )
    if not -1.0 < material.poisson_ratio < 0.5:
        raise CaseError(
            "wing.material.shear_modulus",
            f"implies nu = E / (2 G) - 1 = {material.poisson_ratio:.4g}, outside -1 < nu < 0.5",
        )
    root, tip = _section(w.root, "root"), _section(w.tip, "tip")
    return RectangularSections(
        material,
        root.chord,
        root.thickness,
        tip.chord,
        tip.thickness,
        w.section_model or "beam",
        w.shear_factor,
    )


def _wing_properties(w: WingTable) -> WingProperties:
    zero = PropertyTable(stations=[0.0, 1.0], values=[0.0, 0.0])
    a = _distribution(
        w.elastic_axis or zero, "wing.elastic_axis", minimum=-1.0, inclusive=True, maximum=1.0
    )
    x_alpha = _distribution(w.cg_offset or zero, "wing.cg_offset", minimum=None)
    wing = WingProperties(w.semi_span, _sections(w), a, x_alpha)
    stations = np.unique(
        np.concatenate([[0.0, 1.0], a.stations, x_alpha.stations, *_table_stations(w)])
    )
    p = wing.evaluate(stations * w.semi_span)
    cg = p.elastic_axis + p.cg_offset
    if np.any(np.abs(cg) > 1.0):
        raise CaseError(
            "wing.cg_offset",
            f"must keep the CG on the chord, -1 <= elastic_axis "
            f"+ cg_offset <= 1, got {cg[np.abs(cg) > 1.0][0]:.4g}",
        )
    about_cg = p.inertia_per_length - p.mass_per_length * (p.cg_offset * p.semi_chord) ** 2
    if np.any(about_cg <= 0.0):
        field = (
            "wing.properties.inertia_per_length" if w.properties is not None else "wing.cg_offset"
        )
        raise CaseError(
            field,
            "inertia_per_length (about the elastic axis) must exceed "
            "m (x_alpha b)^2, i.e. the inertia about the CG must be > 0",
        )
    return wing


def _table_stations(w: WingTable) -> list[list[float]]:
    if w.properties is None:
        return []
    tables = (getattr(w.properties, n) for n in PropertiesTable.model_fields)
    return [t.stations for t in tables if t is not None]


def _structure(s: StructureTable, base_dir: Path) -> StructureOptions:
    if s.bending_modes + s.torsion_modes < 1:
        raise CaseError(
            "structure.bending_modes", "bending_modes + torsion_modes must be >= 1, got 0"
        )
    files: dict[str, Path | None] = {"modes_file": None, "shapes_file": None}
    for key in files:
        value = getattr(s, key)
        if s.method != "modal":
            if value is not None:
                raise CaseError(f"structure.{key}", 'only with method = "modal"')
            continue
        if value is None:
            raise CaseError(f"structure.{key}", 'required key is missing (method = "modal")')
        path = (base_dir / value).resolve()
        if not path.is_file():
            raise CaseError(f"structure.{key}", f"file not found: {path}")
        files[key] = path
    default = 10 if s.method == "lumped-mass" else 200
    return StructureOptions(
        method=s.method,
        elements=s.elements or default,
        bending_modes=s.bending_modes,
        torsion_modes=s.torsion_modes,
        solver=s.solver,
        **files,
    )


def _fractions(count: int, spacing: str, divisions: list[float] | None, *, tip: bool) -> Any:
    """Box-edge fractions: the divisions given, else ``count`` equal or cosine-spaced boxes
    (:func:`~aeroflutter.cases.surfaces.box_fractions`)."""
    if divisions is not None:
        return tuple(float(v) for v in divisions)
    return box_fractions(count, spacing, tip=tip)


def _aero(a: AeroTable) -> AeroOptions:
    planform = None
    if a.planform is not None:
        planform = Planform(**a.planform.model_dump())
    chord = _fractions(a.chordwise_boxes, a.chordwise_spacing, a.chordwise_divisions, tip=False)
    span = _fractions(a.spanwise_boxes, a.spanwise_spacing, a.spanwise_divisions, tip=True)
    return AeroOptions(
        a.model,
        len(chord) - 1,
        len(span) - 1,
        planform,
        a.reference_semi_chord,
        a.prandtl_glauert,
        a.lift_slope_factor,
        chord,
        span,
        a.k_table,
        tuple(lifting_surface(t) for t in a.surfaces or ()),
    )


PLANFORM_SPAN_TOLERANCE = 1e-6
"""Relative mismatch allowed between ``[aero.planform] semi_span`` and ``[wing] semi_span``."""


def _check_planform(aero: AeroOptions, wing: WingProperties | None) -> None:
    """A planform given beside a beam wing must span the same semi-span: the beam's modes
    are splined onto it and exist only over the beam."""
    if aero.surfaces and aero.planform is not None:
        raise CaseError(
            "aero.surfaces", "give either [aero.planform] or [[aero.surfaces]], not both"
        )
    if aero.surfaces and aero.model != "dlm":
        raise CaseError(
            "aero.surfaces", 'only the doublet lattice uses surfaces: set [aero] model = "dlm"'
        )
    p = aero.planform
    if p is None or wing is None:
        return
    if abs(p.semi_span - wing.semi_span) > PLANFORM_SPAN_TOLERANCE * wing.semi_span:
        raise CaseError(
            "aero.planform.semi_span",
            f"must equal [wing] semi_span = {wing.semi_span!r} (the beam's modes exist only "
            f"over the beam), got {p.semi_span!r}",
        )


def parse_wing_case(data: dict[str, Any], *, base_dir: Path) -> WingCase:
    """Validate a wing case document and build the typed :class:`WingCase`.

    Parameters
    ----------
    data : dict
        The TOML document (``tomllib.load``).
    base_dir : Path
        Directory of the case file; modal data paths are relative to it.

    Raises
    ------
    CaseError
        For every invalid input, naming the field and the accepted range.

    Examples
    --------
    >>> case = parse_wing_case({"kind": "wing", "name": "w", "wing": {"semi_span": 4.0,
    ...     "properties": {"chord": 1.0, "mass_per_length": 12.0, "inertia_per_length": 0.9,
    ...     "bending_stiffness": 2e5, "torsional_stiffness": 3e4}}}, base_dir=Path("."))
    >>> case.structure.method, case.structure.elements
    ('euler-bernoulli', 200)
    """
    try:
        doc = WingCaseFile.model_validate(data)
    except ValidationError as err:
        raise validation_error_to_case_error(err, WingCaseFile) from None
    structure = _structure(doc.structure, base_dir)
    if doc.wing is None and structure.method != "modal":
        raise CaseError(
            "wing", 'required key is missing (every method but "modal" computes modes from [wing])'
        )
    wing = None if doc.wing is None else _wing_properties(doc.wing)
    aero = _aero(doc.aero)
    _check_planform(aero, wing)
    return WingCase(
        name=doc.name,
        wing=wing,
        structure=structure,
        aero=aero,
        flow=doc.flow,
        solver=solver_settings(doc.solver),
        reference=doc.reference,
        reference_semi_chord=reference_semi_chord(aero, wing),
    )
