"""Nonplanar doublet lattice: boxes off z = 0, dihedral, fins; against PanelAero and physics.

Units: lengths in wing root chords, k = omega b_ref / U with b_ref = 1 (so PanelAero's
"k", omega/U, is our k), C_L_alpha per rad.

The PanelAero comparisons (DLR-AE/PanelAero, ``pip install PanelAero``, in the ``test``
extra) build PanelAero's aerogrid from our grids and compare the whole AIC, the steady
vortex lattice (``VLM.calc_Ajj``) plus the oscillatory increment (``DLM.calc_Ajj``):
quartic fit with Desmarais' I1 and I2 against its "quartic", the parabolic fit with
Laschka's against its "parabolic". PanelAero takes no symmetry here (its mirror changes
the sign of the image normals); the full configuration goes in with ``symmetric=False``,
and the symmetric option is checked against the full configuration separately.
"""

from __future__ import annotations

import copy
import warnings

import numpy as np
import pytest
from scipy.integrate import IntegrationWarning, quad

from aeroflutter.aero.dlm import (
    AICOptions,
    DLMInputError,
    PanelGrid,
    dlm_aic,
    join_grids,
    quadrilateral_grid,
    steady_lift_slope,
    trapezoidal_grid,
    vlm_aic,
)
from aeroflutter.aero.dlm._aic import _increment_rows, _line_geometry, _nonplanar_increment
from aeroflutter.aero.dlm._kernel import sample_fractions
from aeroflutter.aero.dlm._nonplanar import (
    doublet_line_weights,
    kernel_integral_i2,
    line_moments,
    nonplanar_incremental_kernels,
)

# PanelAero vs ours: the same formulas in another arrangement; measured at most 9.4e-15
# (norm of the difference over the norm of PanelAero's AIC, the steady part, the whole AIC
# and the increment alone), asked to 1e-10.
PANELAERO_TOL = 1e-10
# The planar grids' AIC as the code before the nonplanar kernel gave it (commit 0aab5da):
# the planar path is kept, so only round-off-free identity is expected; asked to 1e-14.
PLANAR_REGRESSION_TOL = 1e-14
# Nonplanar path on a rolled or planar grid vs the planar path: round-off (measured 7e-16).
ROLL_TOL = 1e-12
# Closed-form moments vs adaptive quadrature, outside the arctan series region (measured
# 1.1e-12 relative).
MOMENT_TOL = 1e-9
# I2 from the fits vs quadrature, per unit k1 (the fit error enters as k1 times its L1
# norm, as for I1 in test_dlm.py): measured 4.3e-4 (Desmarais), 1.2e-2 (Laschka).
I2_FIT = {"desmarais": 1e-3, "laschka": 2e-2}
# Dihedral 10 deg: C_L_alpha ratio to the flat wing over cos^2(10 deg), minus 1: measured
# +0.34 % (M = 0) and +0.38 % (M = 0.5); at 5 deg +0.085 %, +0.094 %: the departure from
# cos^2 is itself of second order in Gamma (ratio 4.0 between 10 and 5 deg).
DIHEDRAL_BAND = (0.0, 0.006)
DIHEDRAL_ORDER_BAND = (3.5, 4.5)


def _panel(
    p1: tuple[float, float, float], c1: float, p4: tuple[float, float, float], c4: float
) -> PanelGrid:
    return quadrilateral_grid(
        leading_edge_1=p1,
        chord_1=c1,
        leading_edge_4=p4,
        chord_4=c4,
        span_fractions=np.linspace(0.0, 1.0, 7),
        chord_fractions=np.linspace(0.0, 1.0, 4),
    )


def _small_panel(
    p1: tuple[float, float, float], c1: float, p4: tuple[float, float, float], c4: float, ns: int
) -> PanelGrid:
    return quadrilateral_grid(
        leading_edge_1=p1,
        chord_1=c1,
        leading_edge_4=p4,
        chord_4=c4,
        span_fractions=np.linspace(0.0, 1.0, ns + 1),
        chord_fractions=np.linspace(0.0, 1.0, 3),
    )


_G10 = np.radians(10.0)
_WING = _panel((0.0, 0.0, 0.0), 1.0, (0.4, 2.0, 0.0), 0.6)  # swept, tapered right wing
_TAIL = _small_panel((3.0, 0.0, -0.5), 0.6, (3.3, 0.8, -0.5), 0.4, 3)  # 0.5 chord below
_DIHEDRAL = _panel((0.0, 0.0, 0.0), 1.0, (0.4, 2.0 * np.cos(_G10), 2.0 * np.sin(_G10)), 0.6)
_FIN = _small_panel((2.6, 0.0, 0.0), 0.8, (3.0, 0.0, 1.0), 0.5, 3)  # on the centre line
_WINGLET = quadrilateral_grid(  # at the tip, its lowest receiving points near the tip edge
    leading_edge_1=(0.8, 2.0, 0.0),
    chord_1=0.6,
    leading_edge_4=(1.0, 2.0, 0.4),
    chord_4=0.4,
    span_fractions=np.linspace(0.0, 1.0, 9),
    chord_fractions=np.linspace(0.0, 1.0, 3),
)


def _full(*right: PanelGrid) -> PanelGrid:
    half = join_grids(*right)
    return join_grids(half.mirrored(), half)


CONFIGURATIONS = {
    # (a) two parallel horizontal surfaces 0.5 chord apart
    "wing_and_tail": _full(_WING, _TAIL),
    # (b) 10 degrees of dihedral
    "dihedral": _full(_DIHEDRAL),
    # (c) a vertical fin on the centre line (no image of its own)
    "wing_and_fin": join_grids(_WING.mirrored(), _WING, _FIN),
    # a winglet: receiving points near a side edge's circle (the 1/z^2 form of the K2 integral)
    "winglet": _full(_WING, _WINGLET),
    # a surface 0.04 chord below a wider one: the arctan series inside the doublet line's
    # circle, where the quartic (1998) and parabolic (1971) handling differ
    "close_surfaces": join_grids(
        _small_panel((0.0, -1.0, 0.0), 1.0, (0.0, 1.0, 0.0), 1.0, 2),
        _small_panel((2.0, -0.6, -0.04), 1.0, (2.0, 0.6, -0.04), 1.0, 2),
    ),
}
POINTS = [(0.0, 0.1), (0.5, 0.5), (0.8, 1.5)]  # (Mach, k)
PAIRINGS = [("quartic", "desmarais", "quartic"), ("parabolic", "laschka", "parabolic")]


@pytest.fixture(scope="module")
def panelaero():  # type: ignore[no-untyped-def]
    """PanelAero's VLM and DLM modules, without the global np.seterr its import sets."""
    state = np.geterr()
    try:
        pytest.importorskip("panelaero", reason="PanelAero (the test extra) is not installed")
        from panelaero import DLM, VLM
    finally:
        np.seterr(**state)
    return VLM, DLM


def _aerogrid(grid: PanelGrid) -> dict[str, object]:
    """PanelAero's aerogrid of our boxes (its P1, P3: our doublet line's ends 0, 1)."""
    return {
        "offset_j": grid.receiving_points.copy(),
        "offset_l": grid.load_points.copy(),
        "offset_k": grid.load_points.copy(),
        "offset_P1": grid.doublet_line[:, 0].copy(),
        "offset_P3": grid.doublet_line[:, 1].copy(),
        "N": grid.normal.copy(),
        "A": grid.area.copy(),
        "l": grid.chord.copy(),
        "n": grid.n_boxes,
    }


def _relative(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.linalg.norm(a - b) / np.linalg.norm(b))


# --- geometry -------------------------------------------------------------------------------


def test_quadrilateral_grid_in_three_dimensions() -> None:
    g = _DIHEDRAL
    assert g.n_boxes == 18
    np.testing.assert_allclose(g.normal, np.tile([0.0, -np.sin(_G10), np.cos(_G10)], (18, 1)))
    # in-plane area: mean chord times the panel's width (2)
    assert g.area.sum() == pytest.approx(0.5 * (1.0 + 0.6) * 2.0, rel=1e-12)
    np.testing.assert_allclose(g.span, 2.0 / 6.0, rtol=1e-12)
    # every point in the panel's plane through the origin, chordwise numbering first
    for points in (g.corners, g.doublet_line, g.receiving_points[:, None], g.load_points[:, None]):
        assert np.max(np.abs(points @ g.normal[0])) < 1e-14
    assert np.all(np.diff(g.receiving_points[:3, 0]) > 0)
    np.testing.assert_allclose(g.receiving_points[3, 1:], g.receiving_points[4, 1:])
    assert not g.planar and not _FIN.planar
    # a fin whose point 4 lies above point 1 faces -y; the planar grid is trapezoidal_grid's
    np.testing.assert_array_equal(_FIN.normal, np.tile([0.0, -1.0, 0.0], (_FIN.n_boxes, 1)))
    flat = quadrilateral_grid(
        leading_edge_1=(0.0, 0.0),
        chord_1=1.0,
        leading_edge_4=(0.5, 1.2),
        chord_4=0.6,
        span_fractions=np.linspace(0.0, 1.0, 4),
        chord_fractions=np.linspace(0.0, 1.0, 3),
    )
    ref = trapezoidal_grid(
        root_chord=1.0,
        tip_chord=0.6,
        semi_span=1.2,
        tip_leading_edge_x=0.5,
        chordwise_boxes=2,
        spanwise_boxes=3,
    )
    for name in PanelGrid.__slots__:
        np.testing.assert_array_equal(getattr(flat, name), getattr(ref, name))
    assert flat.planar


def test_mirrored_reflects_normals_and_keeps_the_orientation() -> None:
    m = _DIHEDRAL.mirrored()
    np.testing.assert_allclose(m.normal, _DIHEDRAL.normal * [1.0, -1.0, 1.0])
    assert np.all(m.doublet_line[:, 1, 1] > m.doublet_line[:, 0, 1])
    fin = _FIN.mirrored()  # a fin's image faces the other way, its line runs down
    np.testing.assert_array_equal(fin.normal[:, 1], 1.0)
    assert np.all(fin.doublet_line[:, 1, 2] < fin.doublet_line[:, 0, 2])


@pytest.mark.parametrize(
    ("parameter", "kwargs"),
    [
        ("leading_edge_4", {"leading_edge_4": (1.0, 0.0, 0.0)}),  # no width in y-z
        ("leading_edge_1", {"leading_edge_1": (0.0, 0.0, 0.0, 0.0)}),
        ("span_fractions", {"span_fractions": [0.0, 0.6, 0.5, 1.0]}),
        ("chord_4", {"chord_4": 0.0}),
    ],
)
def test_quadrilateral_grid_rejects_bad_input(parameter: str, kwargs: dict[str, object]) -> None:
    base: dict[str, object] = {
        "leading_edge_1": (0.0, 0.0, 0.0),
        "chord_1": 1.0,
        "leading_edge_4": (0.0, 1.0, 0.5),
        "chord_4": 1.0,
        "span_fractions": [0.0, 1.0],
        "chord_fractions": [0.0, 1.0],
    }
    with pytest.raises(DLMInputError, match=f"^{parameter}: "):
        quadrilateral_grid(**(base | kwargs))  # type: ignore[arg-type]


def _with(grid: PanelGrid, **changes: np.ndarray) -> PanelGrid:
    return PanelGrid(**({name: getattr(grid, name) for name in PanelGrid.__slots__} | changes))


def test_panel_grid_checks_the_box_planes() -> None:
    g = _DIHEDRAL
    with pytest.raises(ValueError, match="normal of the corners' plane"):
        _with(g, normal=np.tile([0.0, 0.0, 1.0], (g.n_boxes, 1)))
    with pytest.raises(ValueError, match="without x component"):
        _with(g, normal=np.tile([0.6, 0.0, 0.8], (g.n_boxes, 1)))
    with pytest.raises(ValueError, match="lie in the plane"):
        _with(g, receiving_points=g.receiving_points + 0.01 * g.normal)
    with pytest.raises(ValueError, match="end 1 must lie to the right"):
        _with(g, doublet_line=g.doublet_line[:, ::-1])


# --- kernel pieces ----------------------------------------------------------------------------


def _quad_moment(power: int, order: int, ybar: float, zbar: float, e: float) -> float:
    """Adaptive quadrature, asked for more than double precision gives (hence no warning)."""
    f = lambda t: t**power / ((ybar - t) ** 2 + zbar * zbar) ** order  # noqa: E731
    points = [ybar] if -e < ybar < e else None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", IntegrationWarning)
        return quad(f, -e, e, points=points, epsabs=0.0, epsrel=1e-13, limit=500)[0]


@pytest.mark.parametrize("fit", ["quartic", "parabolic"])
def test_line_moments_against_quadrature(fit: str) -> None:
    """Both forms of the K2 integral (1998, eqs. 33 and 34) and F off the series region."""
    rng = np.random.default_rng(5)
    e = 0.4
    cases = [(rng.uniform(-3, 3) * e, rng.uniform(-3, 3) * e) for _ in range(40)]
    # near the circle ybar^2 + zbar^2 = e^2 (eq. 33) and far from the box
    cases += [(0.9 * e, np.sqrt(0.19) * e + 1e-3 * e), (e, 0.03 * e), (5.0 * e, 2.0 * e)]
    checked = 0
    for ybar, zbar in cases:
        r = 2 * e * abs(zbar) / (ybar**2 + zbar**2 - e**2)
        if abs(zbar) <= 1e-3 * e or abs(r) <= 0.3:
            continue  # coplanar (finite part) or the series (test below)
        m, n = line_moments(np.array(ybar), np.array(zbar), np.array(e), fit)
        for power in range(5):
            assert m[power] == pytest.approx(_quad_moment(power, 1, ybar, zbar, e), rel=MOMENT_TOL)
            assert n[power] == pytest.approx(_quad_moment(power, 2, ybar, zbar, e), rel=MOMENT_TOL)
        checked += 1
    assert checked >= 20


def test_series_region_and_the_branch_of_the_arctan() -> None:
    """|r| <= 0.3: the six-term series; inside the circle the quartic handling adds pi/|z|
    (the arctan past pi/2, as the true integral has it), the parabolic one does not."""
    e, zbar = 0.5, 0.02
    outside = line_moments(np.array(1.3 * e), np.array(zbar), np.array(e), "quartic")[0][0]
    assert outside == pytest.approx(_quad_moment(0, 1, 1.3 * e, zbar, e), rel=1e-7)
    inside = {
        fit: line_moments(np.array(0.2 * e), np.array(zbar), np.array(e), fit)[0][0]
        for fit in ("quartic", "parabolic")
    }
    assert inside["quartic"] == pytest.approx(_quad_moment(0, 1, 0.2 * e, zbar, e), rel=1e-7)
    assert inside["quartic"] - inside["parabolic"] == pytest.approx(np.pi / zbar, rel=1e-12)


@pytest.mark.parametrize("fit", ["quartic", "parabolic"])
def test_doublet_line_weights_integrate_polynomials(fit: str) -> None:
    rng = np.random.default_rng(2)
    degree = 4 if fit == "quartic" else 2
    c = rng.normal(size=degree + 1)
    e, ybar, zbar = 0.5, 0.8, 0.7
    eta = sample_fractions(fit) * e
    w1, w2 = doublet_line_weights(np.array(ybar), np.array(zbar), np.array(e), fit)
    for weights, order in ((w1, 1), (w2, 2)):
        ref = quad(
            lambda t: np.polyval(c, t) / ((ybar - t) ** 2 + zbar**2) ** order,  # noqa: B023
            -e,
            e,
            epsabs=0.0,
            epsrel=1e-13,
        )[0]
        assert weights @ np.polyval(c, eta) == pytest.approx(ref, rel=MOMENT_TOL)


@pytest.mark.parametrize("name", ["desmarais", "laschka"])
def test_kernel_integral_i2_against_quadrature(name: str) -> None:
    def reference(u1: float, k1: float) -> complex:
        f = lambda u: (1.0 + u * u) ** -2.5  # noqa: E731
        re = quad(lambda u: f(u) * np.cos(k1 * u), u1, 80.0, limit=400, epsabs=1e-13)[0]
        im = quad(lambda u: f(u) * np.sin(k1 * u), u1, 80.0, limit=400, epsabs=1e-13)[0]
        return complex(re, -im)

    for u1 in (-8.0, -2.0, -0.3, 0.0, 0.4, 1.5, 6.0):
        for k1 in (0.02, 0.3, 1.0, 3.0):
            got = complex(kernel_integral_i2(np.array(u1), np.array(k1), approximation=name))
            assert abs(got - reference(u1, k1)) <= I2_FIT[name] * k1


def test_incremental_k2_vanishes_in_steady_flow() -> None:
    """P2 = K2 e^{-i w x0/U} - K20 is 0 at k = 0 (Rodden et al. 1971, eq. 16 is K2's limit)."""
    rng = np.random.default_rng(4)
    x0, r1 = rng.uniform(-3.0, 3.0, 300), rng.uniform(0.01, 2.0, 300)
    for mach in (0.0, 0.5, 0.85):
        p1, p2 = nonplanar_incremental_kernels(x0, r1, np.array([0.0, 0.7]), mach)
        assert np.max(np.abs(p1[0])) < 1e-14 and np.max(np.abs(p2[0])) < 1e-13
        assert np.max(np.abs(p2[1])) > 1e-2


# --- the planar path ------------------------------------------------------------------------

# dlm_aic(trapezoidal_grid(root 1, tip 0.6, semi-span 1.2, tip LE x 0.5, 2 x 3 boxes),
# k = (0, 0.5, 1.5), M = 0.5, b_ref = 2), symmetric, quartic/Desmarais, and the parabolic
# fit at k = 1.5, as commit 0aab5da (before the nonplanar kernel) computed them.
_PLANAR_REFERENCE = {
    "norms": (1.0319306028563195, 1.0349135954493764, 1.053403073703011, 1.04767658442861),
    "entries": {
        (0, 0, 0): -0.3160739195737956 + 0j,
        (1, 0, 5): 0.006173703066422556 - 0.0018050146739356592j,
        (2, 5, 0): 0.018750408966759106 - 0.01831953795282085j,
        (2, 3, 2): -0.29867792960483447 + 0.136057506920991j,
        (3, 3, 2): -0.29670598378703794 + 0.13514939794803477j,
    },
}


def test_planar_grids_give_the_old_result() -> None:
    g = trapezoidal_grid(
        root_chord=1.0,
        tip_chord=0.6,
        semi_span=1.2,
        tip_leading_edge_x=0.5,
        chordwise_boxes=2,
        spanwise_boxes=3,
    )
    d = np.concatenate(
        [
            dlm_aic(g, [0.0, 0.5, 1.5], 0.5, reference_semi_chord=2.0),
            dlm_aic(
                g,
                [1.5],
                0.5,
                reference_semi_chord=2.0,
                options=AICOptions(spanwise_fit="parabolic"),
            ),
        ]
    )
    norms = np.linalg.norm(d, axis=(1, 2))
    np.testing.assert_allclose(norms, _PLANAR_REFERENCE["norms"], rtol=PLANAR_REGRESSION_TOL)
    for index, value in _PLANAR_REFERENCE["entries"].items():
        assert abs(d[index] - value) <= PLANAR_REGRESSION_TOL * abs(value)


def _rolled(grid: PanelGrid, angle: float) -> PanelGrid:
    """The grid rotated about the x axis by ``angle`` (rad)."""
    c, s = np.cos(angle), np.sin(angle)
    rot = np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
    return PanelGrid(
        corners=grid.corners @ rot.T,
        doublet_line=grid.doublet_line @ rot.T,
        receiving_points=grid.receiving_points @ rot.T,
        load_points=grid.load_points @ rot.T,
        area=grid.area,
        chord=grid.chord,
        span=grid.span,
        normal=grid.normal @ rot.T,
    )


@pytest.mark.parametrize("fit", ["quartic", "parabolic"])
def test_rolled_wing_has_the_planar_aic(fit: str) -> None:
    """A full-span planar wing rolled about x (nonplanar path) keeps its AIC (planar path)."""
    flat = _full(_WING)
    options = AICOptions(spanwise_fit=fit)
    ref = dlm_aic(
        flat, [0.0, 0.4, 1.5], 0.6, reference_semi_chord=1.0, symmetric=False, options=options
    )
    for angle in (np.radians(30.0), np.pi / 2, np.pi):
        rolled = _rolled(flat, angle)
        assert not rolled.planar
        got = dlm_aic(
            rolled, [0.0, 0.4, 1.5], 0.6, reference_semi_chord=1.0, symmetric=False, options=options
        )
        assert _relative(got, ref) < ROLL_TOL


def test_nonplanar_path_on_a_planar_grid() -> None:
    g = _WING
    senders = join_grids(g, g.mirrored())
    kappa = np.array([0.3, 1.7])
    options = AICOptions()
    planar = _increment_rows(g, senders, slice(None), kappa, 0.7, options)
    general = _nonplanar_increment(
        _line_geometry(g, senders, slice(None), options), senders, kappa, 0.7, options
    )
    assert _relative(general, planar) < ROLL_TOL


# --- against PanelAero ------------------------------------------------------------------------


@pytest.mark.parametrize("name", sorted(CONFIGURATIONS))
@pytest.mark.parametrize(("mach", "k"), POINTS)
@pytest.mark.parametrize(("fit", "integrals", "method"), PAIRINGS)
def test_aic_matches_panelaero(  # type: ignore[no-untyped-def]
    panelaero, name: str, mach: float, k: float, fit: str, integrals: str, method: str
) -> None:
    vlm, dlm = panelaero
    grid = CONFIGURATIONS[name]
    aerogrid = _aerogrid(grid)
    with np.errstate(all="ignore"):  # PanelAero divides by zero and masks afterwards
        steady, _ = vlm.calc_Ajj(aerogrid=copy.deepcopy(aerogrid), Ma=mach)
        increment = dlm.calc_Ajj(aerogrid=copy.deepcopy(aerogrid), Ma=mach, k=k, method=method)
    ours = dlm_aic(
        grid,
        [0.0, k],
        mach,
        reference_semi_chord=1.0,
        symmetric=False,
        options=AICOptions(spanwise_fit=fit, kernel_integrals=integrals),  # type: ignore[arg-type]
    )
    assert _relative(ours[0], steady) < PANELAERO_TOL
    assert _relative(ours[1], steady + increment) < PANELAERO_TOL
    assert _relative(ours[1] - ours[0], increment) < PANELAERO_TOL


# --- symmetry, chunks, errors -------------------------------------------------------------------


@pytest.mark.parametrize("right", [(_WING, _TAIL), (_DIHEDRAL,), (_WING, _WINGLET)])
def test_symmetric_option_folds_the_full_configuration(right: tuple[PanelGrid, ...]) -> None:
    half = join_grids(*right)
    full = join_grids(half.mirrored(), half)
    n = half.n_boxes
    ks = [0.0, 0.3, 1.2]
    d_half = dlm_aic(half, ks, 0.4, reference_semi_chord=1.0, symmetric=True)
    d_full = dlm_aic(full, ks, 0.4, reference_semi_chord=1.0, symmetric=False)
    np.testing.assert_allclose(d_half, d_full[:, n:, n:] + d_full[:, n:, :n], rtol=0, atol=1e-14)
    np.testing.assert_allclose(vlm_aic(half, 0.4), d_half[0].real, rtol=0, atol=0)


def test_chunking_does_not_change_the_nonplanar_result() -> None:
    g = join_grids(_WING, _TAIL)
    ks = np.linspace(0.0, 2.0, 5)
    big = dlm_aic(g, ks, 0.3, reference_semi_chord=1.0)
    small = dlm_aic(g, ks, 0.3, reference_semi_chord=1.0, options=AICOptions(max_chunk_bytes=1))
    np.testing.assert_array_equal(big, small)


@pytest.mark.parametrize("backend", ["numba", "numpy"])
def test_receiving_point_on_a_trailing_line_is_refused(backend: str) -> None:
    """A coplanar receiving point on the extension of a box's side edge (off z = 0)."""
    wing = _small_panel((0.0, 0.0, 0.3), 1.0, (0.0, 1.0, 0.3), 1.0, 2)
    tail = _small_panel((3.0, 0.3, 0.3), 0.5, (3.0, 1.0, 0.3), 0.5, 1)  # centre at y = 0.65
    fin = _FIN  # makes the grid nonplanar
    bad = _small_panel((3.0, -0.125, 0.3), 0.5, (3.0, 1.125, 0.3), 0.5, 1)  # centre y = 0.5
    options = AICOptions(backend=backend)  # type: ignore[arg-type]
    kw = {"reference_semi_chord": 1.0, "symmetric": False, "options": options}
    dlm_aic(join_grids(wing, tail, fin), [0.5], 0.3, **kw)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="side edge"):
        dlm_aic(join_grids(wing, bad, fin), [0.5], 0.3, **kw)  # type: ignore[arg-type]


def test_centre_line_fin_needs_the_full_span() -> None:
    half = join_grids(_WING, _FIN)
    with pytest.raises(ValueError, match="plane of symmetry"):
        dlm_aic(half, [0.5], 0.3, reference_semi_chord=1.0, symmetric=True)
    with pytest.raises(ValueError, match="plane of symmetry"):
        vlm_aic(half, 0.3)
    assert np.all(np.isfinite(dlm_aic(half, [0.5], 0.3, reference_semi_chord=1.0, symmetric=False)))


# --- physics: dihedral --------------------------------------------------------------------------


def test_dihedral_reduces_the_lift_slope_by_cos_squared() -> None:
    """C_L_alpha (lift along global z, on the same in-plane area) of a wing rotated to 10 deg
    dihedral vs the flat wing: cos^2(10 deg) = 0.9698 in the first-order vee-tail rule
    (each panel sees alpha cos(Gamma) and its normal force has the vertical share
    cos(Gamma); Purser & Campbell, NACA Report 823, 1945). Rectangular AR 6 wing, 8 x 24
    boxes per half, M = 0 and 0.5. What the rule leaves out, the halves' mutual
    interference changing with Gamma, comes out small, positive and of order Gamma^2
    (DIHEDRAL_BAND, DIHEDRAL_ORDER_BAND).
    """
    flat = quadrilateral_grid(
        leading_edge_1=(0.0, 0.0, 0.0),
        chord_1=1.0,
        leading_edge_4=(0.0, 3.0, 0.0),
        chord_4=1.0,
        span_fractions=np.linspace(0.0, 1.0, 25),
        chord_fractions=np.linspace(0.0, 1.0, 9),
    )
    for mach in (0.0, 0.5):
        reference = steady_lift_slope(flat, mach)
        gaps = []
        for gamma in (_G10, 0.5 * _G10):
            tilted = _rolled(flat, gamma)  # the root stays at y = z = 0
            gaps.append(steady_lift_slope(tilted, mach) / reference / np.cos(gamma) ** 2 - 1.0)
        assert DIHEDRAL_BAND[0] < gaps[0] < DIHEDRAL_BAND[1], (mach, gaps)
        assert DIHEDRAL_ORDER_BAND[0] < gaps[0] / gaps[1] < DIHEDRAL_ORDER_BAND[1], (mach, gaps)
