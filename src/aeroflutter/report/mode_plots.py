"""Plot of mode shapes: deflection w(y) and twist theta(y) of each mode, labelled.

Drawn on a bare :class:`matplotlib.figure.Figure`, so that no pyplot state or global
backend setting is touched.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from aeroflutter.records.plot_data import ModeShapes, mode_shapes
from aeroflutter.structure.modes import Modes

__all__ = ["plot_mode_shapes"]


def plot_mode_shapes(
    modes: Modes | ModeShapes, path: str | Path, *, title: str | None = None
) -> Path:
    """Draw u_z(y) (left) and rot_y(y) (right) of every mode in ``modes`` into ``path``.

    Parameters
    ----------
    modes : Modes or ModeShapes
        Typically the selected modes of a case (:func:`~aeroflutter.structure.compute_modes`).
    path : str or Path
        Output image; the format follows the suffix (``.png``, ``.svg``, ``.pdf``).
    title : str, optional
        Figure title (default: the method).

    Returns
    -------
    Path
        The file written.
    """
    path = Path(path)
    data = modes if isinstance(modes, ModeShapes) else mode_shapes(modes)
    fig = Figure(figsize=(10.0, 4.8))
    ax_w, ax_t = fig.subplots(1, 2, sharex=True)
    for i, m in enumerate(data.modes):
        label = f"mode {i + 1}: {m.kind}, {m.frequency:.4g} rad/s ({m.frequency_hz:.4g} Hz)"
        w, t = np.asarray(m.deflection), np.asarray(m.twist)
        dominant = t if "torsion" in m.kind else w
        peak = dominant[int(np.argmax(np.abs(dominant)))] if dominant.size else 1.0
        scale = 1.0 / peak if peak != 0.0 else 1.0
        ax_w.plot(data.y, w * scale, label=label)
        ax_t.plot(data.y, t * scale, label=label)
    unit = data.length_unit
    ax_w.set_title("out-of-plane deflection $u_z$")
    ax_t.set_title(r"twist $\theta = rot_y$ (nose-up)")
    for ax in (ax_w, ax_t):
        ax.set_xlabel(f"span station y [{unit}]")
        ax.axhline(0.0, color="0.6", linewidth=0.8)
        ax.grid(True, alpha=0.3)
    ax_w.set_ylabel(f"$u_z$ [{unit}] per unit modal amplitude")
    ax_t.set_ylabel(r"$\theta$ [rad] per unit modal amplitude")
    handles, labels = ax_w.get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=2, fontsize="small")
    fig.suptitle(
        (title or f"Mode shapes ({data.method})")
        + "\neach mode scaled so that its dominant component (u_z or theta) peaks at +1",
        parse_math=False,
    )
    rows = (len(labels) + 1) // 2
    fig.tight_layout(rect=(0.0, 0.05 + 0.045 * rows, 1.0, 1.0))
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    return path
