"""What a study reads off a solved case (:class:`~aeroflutter.pipeline.result.Analysis`):
its flutter onset, the comparison rows of it and its V-g plot, as :mod:`.data` types."""

from __future__ import annotations

from aeroflutter.pipeline.result import Analysis
from aeroflutter.records.comparison import Role, Tolerance
from aeroflutter.records.determinant_map import determinant_map
from aeroflutter.records.plot_data import ReferencePoints, speed_unit, vg_curves
from aeroflutter.studies.data import Row, Values, VgPlot

__all__ = [
    "critical_frequency_hz",
    "critical_speed",
    "flutter_rows",
    "nastran_points",
    "percent_difference",
    "vg_plot",
]


def percent_difference(value: float | None, reference: float | None) -> float | None:
    """``100 (value - reference) / reference``; None when either is missing."""
    return None if value is None or reference is None else 100.0 * (value - reference) / reference


def critical_speed(analysis: Analysis) -> float | None:
    """Speed of the lowest flutter onset, None without one."""
    crit = analysis.result.critical
    return None if crit is None else crit.speed


def critical_frequency_hz(analysis: Analysis) -> float | None:
    """Frequency (Hz) of the lowest flutter onset, None without one."""
    crit = analysis.result.critical
    return None if crit is None else crit.frequency_hz


def flutter_rows(
    case: str,
    analysis: Analysis,
    condition: str,
    reference: tuple[float | None, float | None],
    thesis: tuple[float | None, float | None] = (None, None),
    note: str = "",
    values: Values = (),
    tolerances: tuple[Tolerance | None, Tolerance | None] = (None, None),
    role: Role = "reference",
    against: str = "",
) -> tuple[Row, Row]:
    """The flutter speed [m/s] and frequency [Hz] rows of a solved case.

    ``condition`` follows each quantity (``", M = 0.5"``); ``reference`` and ``thesis``
    are the (speed, frequency) it is compared with; ``note``, filled from ``values``,
    goes on the speed row; ``tolerances`` are the (speed, frequency) rows', ``role`` and
    ``against`` say what the reference is (:class:`~aeroflutter.records.comparison.ComparisonRow`).
    """
    speed_reference, frequency_reference = reference
    speed_thesis, frequency_thesis = thesis
    return (
        Row(
            case,
            f"flutter speed [m/s]{condition}",
            speed_reference,
            speed_thesis,
            critical_speed(analysis),
            note,
            role=role,
            against=against,
            tolerance=tolerances[0],
            values=values,
        ),
        Row(
            case,
            f"flutter frequency [Hz]{condition}",
            frequency_reference,
            frequency_thesis,
            critical_frequency_hz(analysis),
            role=role,
            against=against,
            tolerance=tolerances[1],
        ),
    )


def vg_plot(
    analysis: Analysis,
    file: str,
    title: str,
    speed_label: str,
    *,
    unit: str | None = None,
    reference: tuple[ReferencePoints, ...] = (),
) -> VgPlot:
    """The V-g / V-f plot of a solved case; ``unit`` (default: from ``speed_label``) goes
    into the annotations, ``reference`` is drawn over the curves. A determinant-method
    result carries the map of Re D and Im D it solved instead of branches."""
    result = analysis.result
    determinant = (
        determinant_map(analysis.system, result) if result.method == "determinant" else None
    )
    curves = vg_curves(
        result,
        unit=speed_unit(speed_label) if unit is None else unit,
        reference=reference,
        determinant=determinant,
    )
    return VgPlot(file, title, speed_label, curves)


def nastran_points(table: dict) -> tuple[ReferencePoints, ...]:
    """The thesis's Nastran p-k table (velocity, damping, frequency_hz) as plot points."""
    return (
        ReferencePoints(
            "thesis's Nastran p-k",
            tuple(float(v) for v in table["velocity"]),
            tuple(float(v) for v in table["damping"]),
            tuple(float(v) for v in table["frequency_hz"]),
        ),
    )
