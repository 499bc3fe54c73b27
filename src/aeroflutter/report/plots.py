"""V-g / V-f plots (V-g on top, V-f below) and study maps, drawn on a bare
:class:`matplotlib.figure.Figure` (no pyplot, no global backend setting)."""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from matplotlib import colormaps
from matplotlib.figure import Figure

from aeroflutter.flutter.result import FlutterResult
from aeroflutter.records.plot_data import VgCurves, vg_curves

__all__ = ["plot_study_map", "plot_vg_vf", "save_figure"]


def plot_vg_vf(
    result: FlutterResult | VgCurves,
    path: str | Path,
    *,
    title: str = "",
    speed_label: str = "speed U",
    damping_limits: tuple[float, float] | None = None,
) -> Path:
    """Write the V-g and V-f plot of ``result`` to ``path`` (PNG) and return the path.

    One colour and legend entry per branch, the zero-damping line, each flutter onset
    marked and labelled with its speed and frequency. The determinant method has no
    branches; its flutter points are marked alone. The speed axis spans the result's
    grid (:func:`~aeroflutter.records.plot_data.vg_curves`).
    """
    path = Path(path)
    data = result if isinstance(result, VgCurves) else vg_curves(result)
    fig = Figure(figsize=(7.0, 7.0))
    ax_g, ax_f = fig.subplots(2, 1, sharex=True)
    colours = colormaps["tab10"]
    for j, br in enumerate(data.branches):
        c = colours(j % 10)
        ax_g.plot(br.speed, br.damping, color=c, label=br.label, lw=1.5)
        ax_f.plot(br.speed, br.frequency_hz, color=c, label=br.label, lw=1.5)
    ax_g.axhline(0.0, color="k", lw=0.8, ls="--")
    for p in data.onsets:
        ax_g.plot(p.speed, 0.0, "o", color="crimson", ms=7, zorder=5)
        ax_f.plot(p.speed, p.frequency_hz, "o", color="crimson", ms=7, zorder=5)
        tag = (
            f"flutter{' (hump)' if p.hump else ''}\nU = {p.speed:.4g}, f = {p.frequency_hz:.4g} Hz"
        )
        ax_g.annotate(
            tag,
            (p.speed, 0.0),
            textcoords="offset points",
            xytext=(8, 12),
            fontsize=8,
            color="crimson",
        )
    if data.divergence_speed is not None:
        ax_g.axvline(data.divergence_speed, color="grey", lw=0.8, ls=":")
        ax_g.annotate(
            f"divergence U = {data.divergence_speed:.4g}",
            (data.divergence_speed, 0.0),
            textcoords="offset points",
            xytext=(4, -24),
            fontsize=8,
            color="grey",
        )
    if data.speed_limits is not None:
        ax_f.set_xlim(*data.speed_limits)
    if damping_limits is not None:
        ax_g.set_ylim(*damping_limits)
    elif data.branches:
        g = np.concatenate([br.damping for br in data.branches])
        lo, hi = np.nanpercentile(g, [2, 98])
        pad = 0.1 * max(hi - lo, 1e-3)
        ax_g.set_ylim(min(lo, -0.05) - pad, max(hi, 0.05) + pad)
    ax_g.set_ylabel("damping g")
    ax_f.set_ylabel("frequency f [Hz]")
    ax_f.set_xlabel(speed_label)
    ax_g.set_title(title or f"{data.method} method", parse_math=False)  # user text, verbatim
    for ax in (ax_g, ax_f):
        ax.grid(True, alpha=0.3)
    if data.branches:
        ax_g.legend(fontsize=8, loc="best")
    save_figure(fig, path)
    return path


def save_figure(fig: Figure, path: Path, *, dpi: int = 110) -> None:
    """Lay out and save ``fig`` (the format follows the suffix); user text in a script
    the font lacks is drawn as boxes without a warning on the terminal."""
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="Glyph .* missing from", category=UserWarning)
        fig.tight_layout()
        fig.savefig(path, dpi=dpi)


def plot_study_map(
    values: np.ndarray | Sequence[Sequence[float]],
    rows: Sequence[float],
    columns: Sequence[float],
    path: str | Path,
    *,
    title: str = "",
    row_label: str = "aspect ratio",
    column_label: str = "thickness ratio",
) -> Path:
    """A labelled colour map of a (rows x columns) study, each cell annotated with its value."""
    path = Path(path)
    cells = np.asarray(values, dtype=float)
    fig = Figure(figsize=(6.0, 4.5))
    ax = fig.subplots()
    image = ax.imshow(cells, origin="lower", cmap="viridis", aspect="auto")
    ax.set_xticks(range(len(columns)), [f"{c:g}" for c in columns])
    ax.set_yticks(range(len(rows)), [f"{r:g}" for r in rows])
    ax.set_xlabel(column_label)
    ax.set_ylabel(row_label)
    for i in range(cells.shape[0]):
        for j in range(cells.shape[1]):
            text = "none" if not np.isfinite(cells[i, j]) else f"{cells[i, j]:.1f}"
            ax.text(j, i, text, ha="center", va="center", color="w", fontsize=10)
    fig.colorbar(image, ax=ax)
    ax.set_title(title, parse_math=False)
    save_figure(fig, path)
    return path
