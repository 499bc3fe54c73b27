"""V-g / V-f plots (V-g on top, V-f below) and study maps, drawn on a bare
:class:`matplotlib.figure.Figure` (no pyplot, no global backend setting)."""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from matplotlib import colormaps
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from aeroflutter.flutter.result import FlutterResult
from aeroflutter.records.plot_data import Stretch, VgCurves, vg_curves

__all__ = ["plot_determinant", "plot_study_map", "plot_vg_vf", "save_figure"]


def plot_vg_vf(
    result: FlutterResult | VgCurves,
    path: str | Path,
    *,
    title: str = "",
    speed_label: str = "speed U",
    damping_limits: tuple[float, float] | None = None,
) -> Path:
    """Write the V-g and V-f plot of ``result`` to ``path`` (PNG) and return the path.

    One colour and legend entry per branch (solid where it oscillates, dotted where it is
    aperiodic, with no line between the two), the zero-damping line, each flutter onset
    marked and labelled in free space with its speed (and unit) and frequency, published
    reference points as black markers. The axes hold the branches inside the swept
    window (:func:`~aeroflutter.records.plot_data.vg_curves`). A determinant-method result
    with its map (``VgCurves.determinant``) is drawn as the zero contours of Re D and
    Im D over (U, k) instead (:func:`plot_determinant`).
    """
    path = Path(path)
    data = result if isinstance(result, VgCurves) else vg_curves(result)
    if data.determinant is not None:
        return plot_determinant(data, path, title=title, speed_label=speed_label)
    fig = Figure(figsize=(7.5, 7.5))
    ax_g, ax_f = fig.subplots(2, 1, sharex=True)
    colours = colormaps["tab10"]
    aperiodic_drawn = False
    for j, br in enumerate(data.branches):
        c = colours(j % 10)
        u, g, f = (np.asarray(v, dtype=float) for v in (br.speed, br.damping, br.frequency_hz))
        stretches = br.stretches or (Stretch(0, u.size, False),)
        labelled = False
        for st in stretches:
            sl = slice(st.start, st.stop)
            style = {"ls": ":", "lw": 1.8} if st.aperiodic else {"ls": "-", "lw": 1.5}
            label = None if labelled or st.aperiodic else br.label
            labelled = labelled or label is not None
            ax_g.plot(u[sl], g[sl], color=c, label=label, **style)
            ax_f.plot(u[sl], f[sl], color=c, **style)
            aperiodic_drawn = aperiodic_drawn or st.aperiodic
        if not labelled:
            ax_g.plot([], [], color=c, label=br.label)
    if aperiodic_drawn:
        ax_g.plot([], [], color="0.3", ls=":", lw=1.8, label="aperiodic (real root)")
    for ref in data.reference:
        ax_g.plot(ref.speed, ref.damping, "kx", ms=6, mew=1.3, label=ref.label, zorder=4)
        ax_f.plot(ref.speed, ref.frequency_hz, "kx", ms=6, mew=1.3, zorder=4)
    ax_g.axhline(0.0, color="k", lw=0.8, ls="--")
    if data.speed_limits is not None:
        ax_f.set_xlim(*data.speed_limits)
    if damping_limits is not None:
        ax_g.set_ylim(*damping_limits)
    elif data.damping_limits is not None:
        ax_g.set_ylim(*_with_references(data.damping_limits, data, "damping"))
    if data.frequency_limits is not None:
        ax_f.set_ylim(*_with_references(data.frequency_limits, data, "frequency_hz"))
    for n, p in enumerate(data.onsets):
        ax_g.plot(p.speed, 0.0, "o", color="crimson", ms=7, zorder=5)
        ax_f.plot(p.speed, p.frequency_hz, "o", color="crimson", ms=7, zorder=5)
        tag = (
            f"flutter{' (hump)' if p.hump else ''}: "
            f"{data.speed_text(p.speed)}, f = {p.frequency_hz:.4g} Hz"
        )
        _annotate_free(ax_g, tag, (p.speed, 0.0), n, "crimson")
    if data.divergence_speed is not None:
        ax_g.axvline(data.divergence_speed, color="grey", lw=0.8, ls=":")
        ax_f.axvline(data.divergence_speed, color="grey", lw=0.8, ls=":")
        ax_f.annotate(
            f"divergence {data.speed_text(data.divergence_speed)}",
            (data.divergence_speed, 1.0),
            xycoords=("data", "axes fraction"),
            textcoords="offset points",
            xytext=(3, -10),
            fontsize=8,
            color="grey",
            va="top",
        )
    ax_g.set_ylabel("damping g")
    ax_f.set_ylabel("frequency f [Hz]")
    ax_f.set_xlabel(speed_label)
    ax_g.set_title(title or f"{data.method} method", parse_math=False)  # user text, verbatim
    for ax in (ax_g, ax_f):
        ax.grid(True, alpha=0.3)
    if data.branches:
        fig.legend(
            *ax_g.get_legend_handles_labels(),
            loc="lower center",
            ncol=3,
            fontsize=8,
            frameon=False,
        )
    rows = (len(ax_g.get_legend_handles_labels()[1]) + 2) // 3
    save_figure(fig, path, rect=(0.0, 0.035 * rows + 0.01, 1.0, 1.0))
    return path


def _with_references(
    limits: tuple[float, float], data: VgCurves, field: str
) -> tuple[float, float]:
    """Widen ``limits`` to the reference points inside the speed window."""
    lo, hi = limits
    for ref in data.reference:
        u = np.asarray(ref.speed)
        v = np.asarray(getattr(ref, field))
        if data.speed_limits is not None:
            v = v[(u >= data.speed_limits[0]) & (u <= data.speed_limits[1])]
        if v.size:
            pad = 0.05 * (hi - lo)
            lo, hi = min(lo, float(v.min()) - pad), max(hi, float(v.max()) + pad)
    return lo, hi


def _annotate_free(ax: Axes, text: str, xy: tuple[float, float], n: int, colour: str) -> None:
    """Label ``xy`` with an arrow from the emptier upper corner of ``ax`` (n-th label
    one line lower), so that the text does not sit on a curve."""
    x0, x1 = ax.get_xlim()
    left = (xy[0] - x0) > 0.5 * (x1 - x0)  # the point is right of centre: text on the left
    ax.annotate(
        text,
        xy,
        xytext=(0.02 if left else 0.98, 0.96 - 0.09 * n),
        textcoords="axes fraction",
        ha="left" if left else "right",
        va="top",
        fontsize=8,
        color=colour,
        bbox={"boxstyle": "round,pad=0.25", "fc": "white", "ec": colour, "alpha": 0.9},
        arrowprops={"arrowstyle": "->", "color": colour, "lw": 0.8},
        zorder=6,
    )


def plot_determinant(
    data: VgCurves, path: str | Path, *, title: str = "", speed_label: str = "speed U"
) -> Path:
    """The zero contours of Re D and Im D of the flutter determinant over (U, k), and the
    flutter points where they cross (``data.determinant``)."""
    path = Path(path)
    dm = data.determinant
    if dm is None:
        raise ValueError("no determinant map in the plot data")
    fig = Figure(figsize=(7.5, 5.5))
    ax = fig.subplots()
    u, k = np.asarray(dm.speed), np.asarray(dm.reduced_frequency)
    ax.contour(u, k, np.asarray(dm.real), levels=[0.0], colors="tab:blue", linewidths=1.6)
    ax.contour(
        u,
        k,
        np.asarray(dm.imag),
        levels=[0.0],
        colors="tab:orange",
        linewidths=1.6,
        linestyles="--",
    )
    ax.plot([], [], color="tab:blue", lw=1.6, label="Re D = 0")
    ax.plot([], [], color="tab:orange", lw=1.6, ls="--", label="Im D = 0")
    ax.set_yscale("log")
    ax.set_xlim(0.0, float(u.max()))
    ax.set_ylim(float(k.min()), float(k.max()))
    for n, (us, ks) in enumerate(dm.points):
        ax.plot(
            us,
            ks,
            "o",
            color="crimson",
            ms=7,
            zorder=5,
            label="flutter (both zero)" if n == 0 else None,
        )
        _annotate_free(ax, f"flutter: {data.speed_text(us)}, k = {ks:.4g}", (us, ks), n, "crimson")
    ax.set_xlabel(speed_label)
    ax.set_ylabel("reduced frequency k = omega b / U")
    ax.set_title(
        (title or "determinant method") + "\nzero contours of the flutter determinant D",
        parse_math=False,
    )
    ax.grid(True, alpha=0.3, which="both")
    ax.legend(fontsize=8, loc="lower right", framealpha=0.9)
    save_figure(fig, path)
    return path


def save_figure(
    fig: Figure,
    path: Path,
    *,
    dpi: int = 110,
    rect: tuple[float, float, float, float] = (0.0, 0.0, 1.0, 1.0),
) -> None:
    """Lay out ``fig`` inside ``rect`` (figure fraction) and save it (the format follows
    the suffix); user text in a script the font lacks is drawn as boxes without a warning
    on the terminal."""
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="Glyph .* missing from", category=UserWarning)
        fig.tight_layout(rect=rect)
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
