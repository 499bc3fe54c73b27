"""Plot data and plots a reviewer accepts: split aperiodic stretches, axis limits inside
the data, units in labels, one name per physical mode, the determinant's zero contours."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import RegularGridInterpolator

from aeroflutter.pipeline import run_case
from aeroflutter.records.plot_data import speed_unit, vg_curves
from aeroflutter.report.mode_plots import plot_mode_shapes
from aeroflutter.report.plots import plot_vg_vf
from aeroflutter.studies.references import builtin_case, builtin_toml
from aeroflutter.studies.solved import nastran_points, vg_plot


@pytest.fixture(scope="module")
def solved() -> dict:
    out = {}
    for name in ("fung_2dof", "flap_3dof"):
        case = builtin_case(name)
        for method in ("k", "determinant", "pk"):
            out[(name, method)] = run_case(case, method=method)
    return out


def test_aperiodic_stretch_is_split() -> None:
    from aeroflutter.flutter.grids import SpeedGrid
    from aeroflutter.flutter.result import Branch, FlutterResult

    u = np.linspace(1.0, 10.0, 10)
    f = np.array([5, 5, 4, 3, 0, 0, 0, 2, 2, 2], dtype=float)
    branch = Branch("mode 1 (h)", u, -0.1 * np.ones(10), 2 * np.pi * f, f / u)
    result = FlutterResult("pk", (branch,), (), None, 1.0, grid=SpeedGrid(u))
    curve = vg_curves(result).branches[0]
    assert [(s.start, s.stop, s.aperiodic) for s in curve.stretches] == [
        (0, 4, False),
        (4, 7, True),
        (7, 10, False),
    ]


def test_axis_limits_within_data(solved: dict) -> None:
    data = vg_plot(solved[("flap_3dof", "k")], "x.png", "t", "U / (b omega_h)").curves
    lo, hi = data.speed_limits
    assert hi <= 2.5 * max(p.speed for p in data.onsets) * 2.2  # not the k-method's 270
    f = np.concatenate([np.asarray(c.frequency_hz) for c in data.branches])
    u = np.concatenate([np.asarray(c.speed) for c in data.branches])
    inside = f[(u >= lo) & (u <= hi)]
    f_lo, f_hi = data.frequency_limits
    assert f_lo <= inside.min() + 1e-9 and np.percentile(inside, 99) <= f_hi
    assert f_hi < 1.2 * inside.max() + 0.1  # the branches fill the axis


def test_labels_carry_units(solved: dict, tmp_path) -> None:
    assert speed_unit("U [m/s]") == "m/s"
    assert speed_unit("U / (b omega_h)") == "b omega_h"
    data = vg_plot(solved[("fung_2dof", "pk")], "x.png", "t", "U [ft/s]").curves
    assert data.speed_text(161.8) == "U = 161.8 ft/s"
    assert plot_vg_vf(data, tmp_path / "vg.png", speed_label="U [ft/s]").stat().st_size > 0


def test_mode_plot_axes_have_units(tmp_path) -> None:
    from matplotlib.figure import Figure

    seen: list[str] = []
    original = Figure.savefig

    def spy(fig, *args, **kwargs):
        seen.extend(ax.get_xlabel() + "|" + ax.get_ylabel() for ax in fig.axes)
        return original(fig, *args, **kwargs)

    from aeroflutter.records.plot_data import ModeCurve, ModeShapes

    shapes = ModeShapes(
        "fe", (0.0, 0.5, 1.0), (ModeCurve(1.0, 0.16, "bending", (0, 0.3, 1), (0, 0, 0)),)
    )
    Figure.savefig = spy  # type: ignore[method-assign]
    try:
        plot_mode_shapes(shapes, tmp_path / "m.png")
    finally:
        Figure.savefig = original  # type: ignore[method-assign]
    assert all("[m]" in s and "[" in s.split("|")[1] for s in seen)


@pytest.mark.parametrize("name", ["fung_2dof", "flap_3dof"])
def test_same_labels_across_methods(solved: dict, name: str) -> None:
    k = [b.label for b in solved[(name, "k")].result.branches]
    pk = [b.label for b in solved[(name, "pk")].result.branches]
    assert sorted(k) == sorted(pk)
    assert len(set(k)) == len(k)  # one branch per in-vacuo mode
    assert k[0].startswith("mode 1 (h)")


@pytest.mark.parametrize("name", ["fung_2dof", "flap_3dof"])
def test_determinant_map_flutter_point_on_both_zero_contours(solved: dict, name: str) -> None:
    analysis = solved[(name, "determinant")]
    dm = vg_plot(analysis, "x.png", "t", "U").curves.determinant
    assert dm is not None and dm.points
    u, k = np.asarray(dm.speed), np.asarray(dm.reduced_frequency)
    re, im = np.asarray(dm.real), np.asarray(dm.imag)
    assert re.shape == im.shape == (k.size, u.size)
    assert (re > 0).any() and (re < 0).any() and (im > 0).any() and (im < 0).any()
    for us, ks in dm.points:  # both parts change sign in the cells around the point
        i = int(np.searchsorted(k, ks))
        j = int(np.searchsorted(u, us))
        for field in (re, im):
            cell = field[max(i - 2, 0) : i + 2, max(j - 2, 0) : j + 2]
            assert cell.min() < 0.0 < cell.max()
            interp = RegularGridInterpolator((np.log(k), u), field)
            assert abs(float(interp([[np.log(ks), us]])[0])) < 0.05 * np.abs(field).max()


def test_nastran_overlay_points() -> None:
    (points,) = nastran_points(builtin_toml("thesis_chapter4_nastran.toml")["uniform"])
    assert points.label == "thesis's Nastran p-k"
    assert len(points.speed) == len(points.damping) == len(points.frequency_hz) == 18
