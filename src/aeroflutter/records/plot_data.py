"""What a plot needs, as plain frozen data (tuples of floats): picklable, and free of
matplotlib, so that a study can compute it and the report draw it later."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aeroflutter.flutter.grids import KGrid, SpeedGrid
from aeroflutter.flutter.result import FlutterResult
from aeroflutter.structure.modes import Modes

__all__ = [
    "Curve",
    "DeterminantMap",
    "ModeCurve",
    "ModeShapes",
    "Onset",
    "ReferencePoints",
    "Stretch",
    "VgCurves",
    "mode_shapes",
    "speed_unit",
    "vg_curves",
]

APERIODIC_FREQUENCY = 1e-6  # f / (largest branch frequency) below which a root is real
SPEED_SPAN = 2.5  # a k-method speed axis ends at this multiple of the highest onset

Floats = tuple[float, ...]


def float_tuple(values: object) -> Floats:
    return tuple(float(v) for v in np.asarray(values, dtype=float).ravel())


@dataclass(frozen=True, slots=True)
class Stretch:
    """Samples ``start:stop`` of a curve, all oscillatory or all aperiodic (real roots,
    drawn dotted)."""

    start: int
    stop: int
    aperiodic: bool


@dataclass(frozen=True, slots=True)
class Curve:
    """One branch of a V-g / V-f plot, in sweep order (frequency in Hz).

    ``stretches`` split it where it changes between oscillatory and aperiodic (frequency
    0: a real root), so that no line joins the two.
    """

    label: str
    speed: Floats
    damping: Floats
    frequency_hz: Floats
    stretches: tuple[Stretch, ...] = ()


@dataclass(frozen=True, slots=True)
class Onset:
    """A flutter onset: speed, frequency (Hz), whether it is a hump mode."""

    speed: float
    frequency_hz: float
    hump: bool


@dataclass(frozen=True, slots=True)
class ReferencePoints:
    """Published points drawn over the curves (e.g. the thesis's Nastran p-k table)."""

    label: str
    speed: Floats
    damping: Floats
    frequency_hz: Floats


@dataclass(frozen=True, slots=True)
class DeterminantMap:
    """The flutter determinant D(X, k), X = 1/omega^2 = (b_ref / (k U))^2, on a (k, U) grid.

    ``real`` and ``imag`` (n_k, n_U) are Re D and Im D divided by (X + s)^n and by their
    largest modulus at each k (positive scales: their zero contours are those of D);
    ``points`` the flutter points (U, k) found.
    """

    speed: Floats
    reduced_frequency: Floats
    real: tuple[Floats, ...]
    imag: tuple[Floats, ...]
    points: tuple[tuple[float, float], ...]


@dataclass(frozen=True, slots=True)
class VgCurves:
    """Everything a V-g / V-f plot draws.

    ``speed_limits`` is the speed axis: the swept range of a speed grid; for a
    reduced-frequency grid the branches' own range, cut at ``SPEED_SPAN`` times the
    highest onset (k-method branches at low k run to huge speeds); None where there are
    no branches. ``damping_limits`` and ``frequency_limits`` hold the branches inside
    that window (robust: the 1 % tails left out). ``speed_unit`` is the speed's unit
    ("m/s"; "" where the label is dimensionless), ``reference`` published points to
    overlay, ``determinant`` the map of a determinant-method solution.
    """

    method: str
    branches: tuple[Curve, ...]
    onsets: tuple[Onset, ...]
    divergence_speed: float | None
    speed_limits: tuple[float, float] | None
    damping_limits: tuple[float, float] | None = None
    frequency_limits: tuple[float, float] | None = None
    speed_unit: str = ""
    reference: tuple[ReferencePoints, ...] = ()
    determinant: DeterminantMap | None = None

    def speed_text(self, value: float, name: str = "U") -> str:
        """``"U = 161.8 ft/s"``."""
        return f"{name} = {value:.4g}{' ' + self.speed_unit if self.speed_unit else ''}"


def speed_unit(label: str) -> str:
    """The unit in a speed label: ``"U [m/s]"`` -> ``"m/s"``; ``"U / (b omega_h)"`` ->
    ``"b omega_h"`` (the speed is a multiple of it)."""
    if "[" in label and "]" in label:
        return label[label.index("[") + 1 : label.rindex("]")].strip()
    if "/" in label:
        return label.split("/", 1)[1].strip().strip("()").strip()
    return ""


def _stretches(frequency: np.ndarray, scale: float) -> tuple[Stretch, ...]:
    if frequency.size == 0:
        return ()
    real = frequency <= APERIODIC_FREQUENCY * scale
    cuts = np.flatnonzero(real[1:] != real[:-1]) + 1
    edges = [0, *cuts.tolist(), frequency.size]
    return tuple(Stretch(a, b, bool(real[a])) for a, b in zip(edges[:-1], edges[1:], strict=True))


def _speed_limits(result: FlutterResult) -> tuple[float, float] | None:
    grid = result.grid
    if isinstance(grid, SpeedGrid):
        return float(grid.speed[0]), float(grid.speed[-1])
    if isinstance(grid, KGrid) and result.branches:
        u = np.concatenate([np.asarray(br.speed, dtype=float) for br in result.branches])
        u = u[np.isfinite(u)]
        if u.size and u.max() > u.min():
            hi = float(u.max())
            marks = [p.speed for p in result.onsets]
            if result.divergence_speed is not None:
                marks.append(float(result.divergence_speed))
            if marks:
                hi = min(hi, SPEED_SPAN * max(marks))
            return float(u.min()), hi
    return None


def _robust_limits(
    values: np.ndarray, floor: tuple[float, float], include: tuple[float, ...] = ()
) -> tuple[float, float] | None:
    v = values[np.isfinite(values)]
    if v.size == 0:
        return None
    lo, hi = np.percentile(v, [1, 99])
    lo, hi = min(lo, floor[0], *include), max(hi, floor[1], *include)
    pad = 0.08 * max(hi - lo, 1e-3)
    return float(lo - pad), float(hi + pad)


def vg_curves(
    result: FlutterResult,
    *,
    unit: str = "",
    reference: tuple[ReferencePoints, ...] = (),
    determinant: DeterminantMap | None = None,
) -> VgCurves:
    """The plot data of a flutter result (its axis limits from ``result.grid`` and the
    branches inside it)."""
    scale = max(
        (float(np.nanmax(br.frequency_hz)) for br in result.branches if len(br.frequency_hz)),
        default=1.0,
    )
    branches = tuple(
        Curve(
            br.label,
            float_tuple(br.speed),
            float_tuple(br.damping),
            float_tuple(br.frequency_hz),
            _stretches(np.asarray(br.frequency_hz, dtype=float), scale),
        )
        for br in result.branches
    )
    limits = _speed_limits(result)
    axes: dict[str, tuple[float, float] | None] = {"damping_limits": None, "frequency_limits": None}
    if branches:
        u = np.concatenate([np.asarray(c.speed) for c in branches])
        g = np.concatenate([np.asarray(c.damping) for c in branches])
        f = np.concatenate([np.asarray(c.frequency_hz) for c in branches])
        inside = np.ones(u.shape, bool) if limits is None else (u >= limits[0]) & (u <= limits[1])
        onset_f = tuple(float(p.frequency_hz) for p in result.onsets)
        axes["damping_limits"] = _robust_limits(g[inside], (-0.05, 0.05))
        axes["frequency_limits"] = _robust_limits(f[inside], (0.0, 0.0), onset_f)
    divergence = result.divergence_speed
    return VgCurves(
        method=result.method,
        branches=branches,
        onsets=tuple(Onset(float(p.speed), float(p.frequency_hz), p.hump) for p in result.onsets),
        divergence_speed=None if divergence is None else float(divergence),
        speed_limits=limits,
        speed_unit=unit,
        reference=reference,
        determinant=determinant,
        **axes,
    )


@dataclass(frozen=True, slots=True)
class ModeCurve:
    """One mode: frequency (rad/s and Hz), type, deflection u_z(y) and twist rot_y(y)."""

    frequency: float
    frequency_hz: float
    kind: str
    deflection: Floats
    twist: Floats


@dataclass(frozen=True, slots=True)
class ModeShapes:
    """The modes of a mode-shape plot on their span stations ``y`` (``length_unit``)."""

    method: str
    y: Floats
    modes: tuple[ModeCurve, ...]
    length_unit: str = "m"


def mode_shapes(modes: Modes) -> ModeShapes:
    """The plot data of a set of modes."""
    return ModeShapes(
        modes.method,
        float_tuple(modes.y),
        tuple(
            ModeCurve(
                float(w),
                float(f),
                str(kind),
                float_tuple(modes.deflection[i]),
                float_tuple(modes.twist[i]),
            )
            for i, (w, f, kind) in enumerate(
                zip(modes.frequency, modes.frequency_hz, modes.mode_type, strict=True)
            )
        ),
    )
