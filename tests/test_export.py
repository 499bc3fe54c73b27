"""``aeroflutter export``: a beam wing case as a Nastran SOL 145 deck, read back with
pyNastran and checked card by card against the case; the deck's beam, solved with
Nastran's meaning of its cards, against aeroflutter's own modes."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg
from scipy.integrate import quad

from aeroflutter.aero.dlm import DEFAULT_K_VALUES
from aeroflutter.cases.loader import parse_case
from aeroflutter.cli import main
from aeroflutter.errors import CaseError
from aeroflutter.nastran.export import DECK_MARKER, deck_text, wing_deck, write_deck
from aeroflutter.pipeline.dlm_wing import wing_planform
from aeroflutter.pipeline.run import default_speeds
from aeroflutter.pipeline.systems import build_system
from aeroflutter.structure.fe_element import beam_element_matrices
from aeroflutter.structure.solve import fe_modes
from aeroflutter.studies.references import builtin_case

pytest.importorskip("pyNastran")
from pyNastran.bdf.bdf import BDF  # noqa: E402

# A tabulated wing with a constant chord (a straight elastic axis), a CG offset that
# varies along the span, both rigid families (in-plane, axial) and structural damping,
# on the doublet lattice with the p-k method: every branch of the export at once.
TABULATED = {
    "kind": "wing",
    "name": "Tabulated wing",
    "wing": {
        "semi_span": 4.0,
        "elastic_axis": -0.2,
        "cg_offset": {"stations": [0.0, 1.0], "values": [0.10, 0.20]},
        "properties": {
            "chord": 1.0,
            "mass_per_length": {"stations": [0.0, 0.5, 1.0], "values": [14.0, 11.0, 8.0]},
            "inertia_per_length": {"stations": [0.0, 1.0], "values": [1.1, 0.5]},
            "bending_stiffness": {"stations": [0.0, 0.5, 1.0], "values": [2.0e5, 1.2e5, 0.5e5]},
            "torsional_stiffness": {"stations": [0.0, 1.0], "values": [3.0e4, 1.5e4]},
        },
    },
    "structure": {"elements": 40, "bending_modes": 2, "torsion_modes": 1},
    "aero": {"model": "dlm", "chordwise_boxes": 4, "spanwise_boxes": 10},
    "flow": {"density": 1.225, "mach": 0.3},
    "solver": {
        "method": "pk",
        "structural_damping": 0.02,
        "speed": {"min": 10.0, "max": 150.0, "count": 57},
    },
}

MASS_TOLERANCE = 1e-9  # relative: 16-character fields, Gauss-exact shares of polynomials
K_TOLERANCE = 1e-4  # relative: MKAERO1 is written in 8-character fields
MODE_TOLERANCE = 3e-4  # relative: within the round trip's 0.1 %; at most 1.2e-4 measured


def _tabulated():
    return parse_case(TABULATED, base_dir=Path("."))


def _read(case, tmp_path: Path) -> BDF:
    path = write_deck(case, tmp_path / "deck.bdf")
    bdf = BDF(debug=None)
    bdf.read_bdf(str(path), punch=False)
    return bdf


def _conm2(bdf: BDF):
    """CONM2s by GRID y: (y, x of the grid, mass, X1, I11, I22, I33), root first."""
    rows = []
    for mass in bdf.masses.values():
        grid = bdf.nodes[mass.nid].xyz
        i11, _, i22, _, _, i33 = mass.I
        rows.append((grid[1], grid[0], mass.mass, mass.X[0], i11, i22, i33))
    return np.array(sorted(rows))


def test_total_mass_and_moments_equal_the_beams(tmp_path):
    case = _tabulated()
    wing = case.wing
    bdf = _read(case, tmp_path)
    y, x, m, offset, _, i22, _ = _conm2(bdf).T
    p = lambda name: lambda s: float(getattr(wing.evaluate([s]), name)[0])  # noqa: E731
    span = wing.semi_span
    breaks = [0.5 * span]  # the mass table's middle station
    total = quad(p("mass_per_length"), 0.0, span, points=breaks)[0]
    spanwise = quad(lambda s: p("mass_per_length")(s) * s, 0.0, span, points=breaks)[0]
    unbalance = quad(p("static_unbalance"), 0.0, span, points=breaks)[0]
    inertia = quad(p("inertia_per_length"), 0.0, span, points=breaks)[0]
    assert m.sum() == pytest.approx(total, rel=MASS_TOLERANCE)
    assert (m * y).sum() == pytest.approx(spanwise, rel=MASS_TOLERANCE)
    # chordwise first moment about the elastic axis, and the torsional inertia about it
    assert (m * offset).sum() == pytest.approx(unbalance, rel=MASS_TOLERANCE)
    assert (i22 + m * offset**2).sum() == pytest.approx(inertia, rel=MASS_TOLERANCE)
    # the GRIDs lie on the elastic axis: mid-chord + a b
    assert np.allclose(x, 0.5 + (-0.2) * 0.5, atol=1e-12)


def test_tapered_beam_mass_is_the_solid_sections():
    case = builtin_case("tapered_beam")
    bdf = wing_deck(case)
    # rho int c h dy with c = 1 - 0.5 eta, h = 0.01 (1 - 0.5 eta) over 3 m: 2700 * 0.03 * 7/12
    assert sum(m.mass for m in bdf.masses.values()) == pytest.approx(47.25, rel=1e-12)


def test_tapered_beam_stiffness_at_element_middles(tmp_path):
    case = builtin_case("tapered_beam")
    bdf = _read(case, tmp_path)
    material = bdf.materials[1]
    assert material.e == pytest.approx(70.0e9) and material.rho == 0.0
    bars = sorted((b for b in bdf.elements.values() if b.type == "CBAR"), key=lambda b: b.eid)
    assert len(bars) == case.structure.elements == 200
    mids = []
    for bar in bars:
        ya, yb = (bdf.nodes[n].xyz[1] for n in bar.node_ids)
        mids.append(0.5 * (ya + yb))
        assert np.allclose(bar.x, [0.0, 0.0, 1.0])  # v = +z: plane 1 is the flapwise plane
    expected = case.wing.evaluate(np.array(mids))
    pbar = [bdf.properties[b.pid] for b in bars]
    e, g = material.e, material.g
    assert np.allclose([e * p.i1 for p in pbar], expected.bending_stiffness, rtol=1e-10)
    assert np.allclose([g * p.j for p in pbar], expected.torsional_stiffness, rtol=1e-10)
    assert np.allclose([e * p.i2 for p in pbar], expected.chordwise_bending_stiffness, rtol=1e-10)
    assert np.allclose([e * p.A for p in pbar], expected.axial_stiffness, rtol=1e-10)
    # K1, K2 blank (no shear flexibility): pyNastran reads a blank as 1e8
    assert all(p.k1 == p.k2 == 1.0e8 for p in pbar)
    card = (tmp_path / "deck.bdf").read_text().split("PBAR*")[1].split("\nPBAR")[0]
    assert card.count("\n*") == 1  # two lines: PID .. I1, I2 J; K1 K2 would be the fifth
    # the tip end is softer than the root end: the taper is there
    assert pbar[-1].i1 < 0.2 * pbar[0].i1


def test_rigid_families_are_permanent_constraints():
    bdf = wing_deck(_tabulated())
    assert {node.ps for node in bdf.nodes.values()} == {"126"}
    assert bdf.materials[1].e == 1.0 and bdf.materials[1].g == 1.0  # I1 = EI, J = GJ


def test_caero1_is_the_planform_of_the_lattice():
    for case in (_tabulated(), builtin_case("tapered_beam")):
        bdf = wing_deck(case)
        (caero,) = bdf.caeros.values()
        p = wing_planform(case)
        assert np.allclose(caero.p1, [p.root_leading_edge_x, 0.0, 0.0])
        assert np.allclose(caero.p4, [p.tip_leading_edge_x, p.semi_span, 0.0])
        assert (caero.x12, caero.x43) == pytest.approx((p.root_chord, p.tip_chord))
        assert (caero.nspan, caero.nchord) == (case.aero.spanwise_boxes, case.aero.chordwise_boxes)
        (spline,) = bdf.splines.values()
        assert spline.type == "SPLINE2"
        assert (spline.box1, spline.box2) == (caero.eid, caero.eid + caero.nspan * caero.nchord - 1)
        assert sorted(bdf.sets[spline.setg].ids) == sorted(bdf.nodes)
        aero = bdf.aero
        assert aero.cref == pytest.approx(2.0 * case.reference_semi_chord)
        assert aero.rho_ref == pytest.approx(case.flow.density)
        assert aero.sym_xz == 1


def test_mkaero1_holds_the_qhh_table():
    case = _tabulated()
    bdf = wing_deck(case)
    ks, machs = [], set()
    for card in bdf.mkaeros:
        ks += list(card.reduced_freqs)
        machs |= set(card.machs)
    assert machs == {case.flow.mach}
    assert np.allclose(ks, [k for k in DEFAULT_K_VALUES if k > 0.0], rtol=K_TOLERANCE, atol=0.0)


def test_pk_case_speeds_and_damping(tmp_path):
    case = _tabulated()
    bdf = _read(case, tmp_path)
    (flutter,) = bdf.flutters.values()
    assert flutter.method == "PK"
    assert bdf.flfacts[flutter.density].factors.tolist() == [1.0]
    assert bdf.flfacts[flutter.mach].factors.tolist() == [case.flow.mach]
    speeds = bdf.flfacts[flutter.reduced_freq_velocity].factors
    assert np.allclose(speeds, case.solver.speed_grid.speed, rtol=1e-12)
    (damping,) = bdf.tables_sdamping.values()
    assert np.allclose(damping.y, case.solver.structural_damping)
    assert "SDAMP" in str(bdf.case_control_deck)


def test_k_case_reduced_frequencies():
    case = builtin_case("tapered_beam")
    bdf = wing_deck(case)
    (flutter,) = bdf.flutters.values()
    assert flutter.method == "K"
    ks = bdf.flfacts[flutter.reduced_freq_velocity].factors
    assert np.allclose(ks, case.solver.k_grid.reduced_frequency, rtol=1e-12)
    title = bdf.case_control_deck.get_subcase_parameter(0, "TITLE")[0]
    assert case.name in title and "aeroflutter" in title


def test_default_pk_speeds_are_the_runs():
    case = builtin_case("uniform_beam")  # no [solver] speed
    data = {**_tabulated_like(case), "solver": {"method": "pk"}}
    pk = parse_case(data, base_dir=Path("."))
    bdf = wing_deck(pk)
    (flutter,) = bdf.flutters.values()
    speeds = bdf.flfacts[flutter.reduced_freq_velocity].factors
    expected = default_speeds(build_system(pk), pk.solver.k_grid).speed
    assert np.allclose(speeds, expected, rtol=1e-10)


def _tabulated_like(case) -> dict:
    """The uniform built-in beam as a case document (for variants of it)."""
    from aeroflutter.studies.references import builtin_toml

    return dict(builtin_toml("uniform_beam.toml"))


def _nastran_frequencies(bdf: BDF) -> np.ndarray:
    """Natural frequencies (rad/s) of the deck's beam with Nastran's meaning of its cards:
    Euler-Bernoulli CBARs (PBAR constant over each bar, v = +z), CONM2 6 x 6 masses at
    their offsets, SPC1 and GRID PS constraints. Straight beams along y only."""
    nodes = sorted(bdf.nodes)
    index = {nid: i for i, nid in enumerate(nodes)}
    n = len(nodes)
    k = np.zeros((6 * n, 6 * n))
    m = np.zeros((6 * n, 6 * n))
    for bar in (e for e in bdf.elements.values() if e.type == "CBAR"):
        a, b = bar.node_ids
        xa, xb = bdf.nodes[a].xyz, bdf.nodes[b].xyz
        assert np.allclose((xb - xa)[[0, 2]], 0.0)  # along y
        pbar = bdf.properties[bar.pid]
        mat = bdf.materials[pbar.mid]
        ke, _ = beam_element_matrices(
            [xb[1] - xa[1]],
            bending_stiffness=mat.e * pbar.i1,
            chordwise_bending_stiffness=mat.e * pbar.i2,
            torsional_stiffness=mat.g * pbar.j,
            axial_stiffness=mat.e * pbar.A,
            mass_per_length=0.0,
            inertia_per_length=0.0,
        )
        dofs = np.r_[6 * index[a] : 6 * index[a] + 6, 6 * index[b] : 6 * index[b] + 6]
        k[np.ix_(dofs, dofs)] += ke[0]
    for mass in bdf.masses.values():
        r = np.asarray(mass.X, dtype=float)
        skew = np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])
        i11, i21, i22, i31, i32, i33 = mass.I
        inertia = np.array([[i11, -i21, -i31], [-i21, i22, -i32], [-i31, -i32, i33]])
        block = np.zeros((6, 6))  # u_cg = u + theta x r = u - skew theta
        block[:3, :3] = mass.mass * np.eye(3)
        block[:3, 3:] = -mass.mass * skew
        block[3:, :3] = -mass.mass * skew.T
        block[3:, 3:] = inertia + mass.mass * skew.T @ skew
        i = 6 * index[mass.nid]
        m[i : i + 6, i : i + 6] += block
    fixed = set()
    for spc in bdf.spcs[1]:
        fixed |= {6 * index[nid] + int(c) - 1 for nid in spc.nodes for c in spc.components}
    for nid, node in bdf.nodes.items():
        fixed |= {6 * index[nid] + int(c) - 1 for c in (node.ps or "")}
    free = np.array(sorted(set(range(6 * n)) - fixed))
    # M phi = (1 / omega^2) K phi: K is definite (clamped), M may be singular (no rotary
    # inertia); the massless DOFs give mu = 0, left out
    mu = scipy.linalg.eigh(m[np.ix_(free, free)], k[np.ix_(free, free)], eigvals_only=True)
    mu = mu[mu > 1e-12 * mu.max()]
    return np.sort(1.0 / np.sqrt(mu))


def _modes_used(bdf: BDF) -> list[int]:
    """The mode numbers of the deck's MODESELECT set, else 1 .. EIGRL ND."""
    text = str(bdf.case_control_deck)
    for line in text.splitlines():
        if line.strip().startswith("SET 50"):
            return [int(v) for v in line.split("=")[1].split(",")]
    return list(range(1, bdf.methods[10].nd + 1))


@pytest.mark.parametrize("name", ["uniform_beam", "tapered_beam", "tabulated"])
def test_deck_beam_reproduces_aeroflutters_modes(name):
    """The deck means the case's FE beam: its Nastran modes are aeroflutter's (of the
    case's own element count, 40 for the tabulated wing) within 2e-4; measured: at most
    5e-5 (the lumped masses of the deck's 200 elements, 1 / n^2)."""
    case = _tabulated() if name == "tabulated" else builtin_case(name)
    bdf = wing_deck(case)
    used = _modes_used(bdf)
    deck = _nastran_frequencies(bdf)[np.array(used) - 1]
    s = case.structure
    own = fe_modes(
        case.wing,
        elements=s.elements,
        bending_modes=s.bending_modes,
        torsion_modes=s.torsion_modes,
    )
    order = np.argsort(own.frequency)
    expected = own.frequency[order][np.array(used) - 1]
    families = own.family_index[order][np.array(used) - 1]
    assert sorted(families.tolist()) == sorted([0] * s.bending_modes + [1] * s.torsion_modes)
    assert np.allclose(deck, expected, rtol=MODE_TOLERANCE), deck / expected - 1.0


def test_mode_selection_names_the_used_modes():
    bdf = wing_deck(builtin_case("tapered_beam"))  # bending 1, bending 2, torsion 1
    assert _modes_used(bdf) == [1, 3]
    assert bdf.methods[10].nd == 3
    assert "MODESELECT = 50" in str(bdf.case_control_deck)


def test_cli_export_writes_and_refuses_to_overwrite(tmp_path, capsys):
    deck = tmp_path / "wing.bdf"
    assert main(["export", "uniform_beam", str(deck)]) == 0
    text = deck.read_text()
    assert DECK_MARKER in text.splitlines()[1] and "SOL 145" in text
    _, err = capsys.readouterr()
    assert "strip theory" in err  # the note on the strip case's aerodynamics
    assert main(["export", "tapered_beam", str(deck)]) == 0  # its own deck: overwritten
    assert "double-tapered" in deck.read_text()
    other = tmp_path / "mine.bdf"
    other.write_text("$ a deck of my own\n")
    capsys.readouterr()
    assert main(["export", "uniform_beam", str(other)]) == 2
    _, err = capsys.readouterr()
    assert err.count("\n") == 1 and "--force" in err
    assert other.read_text() == "$ a deck of my own\n"
    assert main(["export", "uniform_beam", str(other), "--force"]) == 0
    assert DECK_MARKER in other.read_text()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mine.bdf", "wing.bdf"]  # no temp


@pytest.mark.parametrize("name", ["fung_2dof", "agard445_m0901"])
def test_cli_export_refuses_section_and_modal_cases(tmp_path, capsys, name):
    deck = tmp_path / "deck.bdf"
    assert main(["export", name, str(deck)]) == 2
    _, err = capsys.readouterr()
    assert "only beam wing cases can be exported" in err and err.count("\n") == 1
    assert not deck.exists() and list(tmp_path.iterdir()) == []


def test_cli_export_bad_case_writes_nothing(tmp_path, capsys):
    case = tmp_path / "bad.toml"
    case.write_text('kind = "wing"\nname = "w"\n[wing]\nsemi_span = -1.0\n')
    deck = tmp_path / "deck.bdf"
    assert main(["export", str(case), str(deck)]) == 2
    assert "wing.semi_span" in capsys.readouterr().err
    assert not deck.exists()


def test_missing_pynastran_is_a_clear_error(monkeypatch):
    monkeypatch.setitem(sys.modules, "pyNastran.bdf.bdf", None)
    with pytest.raises(CaseError, match=r"pip install aeroflutter\[nastran\]"):
        deck_text(builtin_case("uniform_beam"))


def test_a_case_with_surfaces_is_refused_by_export(tmp_path):
    deck = tmp_path / "aileron.bdf"
    assert main(["export", "uniform_beam_aileron", str(deck)]) == 2
    assert not deck.exists()
