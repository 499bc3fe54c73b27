"""Nastran decks in: the reference decks' modes and flutter against MSC Nastran's F06, and
the refusal of what aeroflutter cannot read (exit 2, card and line named, nothing written)."""

from __future__ import annotations

import shutil
import warnings
from pathlib import Path

import numpy as np
import pytest

from aeroflutter.cases.library import builtin_case_path
from aeroflutter.cli import main
from aeroflutter.errors import AeroflutterWarning, CaseError
from aeroflutter.nastran.cards import scan_cards, unsupported_cards
from aeroflutter.nastran.deck import read_deck
from aeroflutter.pipeline.deck import deck_modes, run_deck
from aeroflutter.structure.frame import frame_modes

PT145 = builtin_case_path("pt145")
BAH = builtin_case_path("bah_plane")
BAH_BOTH = builtin_case_path("bah_plane_both_subcases")

# MSC Nastran's F06 values (the REAL EIGENVALUES tables of pt145.f06 and bah_plane.f06)
PT145_HZ = (39.96, 236.4, 250.4)
BAH_ELASTIC_RAD_S = (15.41904, 23.58705, 54.68008, 56.56219, 91.14849, 139.2300)
# pt145.f06, FLUTTER SUMMARY point 2: damping -1.7231e-2 at 5831.76 in/s (149.42 Hz) and
# +1.0862e-2 at 6112.91 in/s (134.25 Hz); linear interpolation puts the zero at:
PT145_CROSSING_SPEED = 6004.2
PT145_CROSSING_HZ = 140.1


def _solve(path: Path | None) -> list:
    assert path is not None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AeroflutterWarning)
        return run_deck(read_deck(path))


def test_every_card_of_the_reference_decks_is_read() -> None:
    for deck in (PT145, BAH):
        assert deck is not None
        assert unsupported_cards(deck) == []
    names = [c.name for c in scan_cards(BAH)]  # INCLUDE files followed
    assert names.count("GRID") == 20 and names.count("CAERO1") == 2 and "INCLUDE" in names


def test_pt145_modes_within_1_percent_of_the_f06() -> None:
    hz = deck_modes(read_deck(PT145)).frequency / (2 * np.pi)
    np.testing.assert_allclose(hz, PT145_HZ, rtol=0.01)


def test_bah_modes_elastic_within_1_percent_and_rigid_near_zero() -> None:
    rad_s = deck_modes(read_deck(BAH)).frequency
    assert np.all(np.abs(rad_s[:2]) < 1e-5 * rad_s[2])  # plunge and pitch: free
    np.testing.assert_allclose(rad_s[2:8], BAH_ELASTIC_RAD_S, rtol=0.01)


def test_pt145_ke_crossing_within_3_percent_of_the_f06() -> None:
    (analysis,) = _solve(PT145)
    onset = analysis.result.critical
    assert analysis.result.method == "k"
    assert onset.speed == pytest.approx(PT145_CROSSING_SPEED, rel=0.03)
    assert onset.frequency_hz == pytest.approx(PT145_CROSSING_HZ, rel=0.03)


def _copy_with(tmp_path: Path, deck: Path, extra: str) -> Path:
    for f in deck.parent.iterdir():
        shutil.copyfile(f, tmp_path / f.name)
    target = tmp_path / deck.name
    text = target.read_text().replace("ENDDATA", extra + "ENDDATA", 1)
    target.write_text(text)
    return target


def test_an_unsupported_card_is_named_with_its_line_exit_2_nothing_written(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    deck = _copy_with(tmp_path, PT145, "CQUAD8  99      1       1       2       3       4\n")
    line = next(i for i, t in enumerate(deck.read_text().splitlines(), 1) if t.startswith("CQUAD8"))
    out = tmp_path / "out"
    assert main(["run", str(deck), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "CQUAD8" in err and f"line {line}" in err and err.count("\n") == 1
    assert not out.exists()


def test_an_unsupported_card_in_an_include_file_is_named_with_that_file(tmp_path: Path) -> None:
    deck = _copy_with(tmp_path, BAH, "")
    inc = tmp_path / "aero_bah.inc"
    inc.write_text(inc.read_text() + "CAERO2  1000    1\n")
    with pytest.raises(CaseError, match=r"CAERO2 \(aero_bah.inc line \d+\)"):
        read_deck(deck)


def test_a_missing_include_and_an_unknown_param_exit_2(tmp_path: Path) -> None:
    deck = _copy_with(tmp_path, BAH, "")
    (tmp_path / "aero_bah.inc").unlink()
    assert main(["run", str(deck)]) == 2
    deck = _copy_with(tmp_path, PT145, "PARAM   KDAMP   -1\n")
    with pytest.raises(CaseError, match="PARAM KDAMP"):
        read_deck(deck)


# bah_plane.f06, subcase 2 (Mach 0.2), point 4: damping -1.5007e-3 at 392.069 m/s and
# +9.4938e-3 at 406.552 m/s; the zero by linear interpolation:
BAH_M02_CROSSING_SPEED = 394.042
BAH_M02_CROSSING_HZ = 3.1784


def _bah_comparisons() -> list:
    from aeroflutter.nastran.f06 import read_f06
    from aeroflutter.records.f06_comparison import compare_with_f06
    from aeroflutter.records.f06_selection import results_object, select_analyses
    from aeroflutter.records.json_record import deck_to_json

    data = deck_to_json(_solve(BAH_BOTH))
    f06 = read_f06(BAH.with_suffix(".f06"))
    return [
        compare_with_f06(results_object(item, "bah"), f06, subcase=s, mach=m)
        for item, s, m in select_analyses(data, f06, None, None, "bah")
    ]


def test_bah_pk_against_the_f06_along_both_sweeps() -> None:
    mach_0, mach_02 = _bah_comparisons()
    assert mach_0.condition[1] == 0.0 and mach_02.condition[1] == 0.2
    (onset,) = [x for x in mach_02.crossings if x.f06_point == 4]
    assert onset.matched_by == "branch"
    assert onset.aeroflutter_speed == pytest.approx(BAH_M02_CROSSING_SPEED, rel=0.03)
    assert onset.aeroflutter_frequency_hz == pytest.approx(BAH_M02_CROSSING_HZ, rel=0.03)
    roots = {r.f06_point: r for r in mach_02.roots}
    for point in range(3, 9):  # the elastic roots, every velocity paired
        r = roots[point]
        assert r.paired == r.rows == 30
        assert abs(r.frequency_difference) < 0.03 and abs(r.damping_difference) < 0.02
    # Mach 0 (dynamic pressure 14 MPa): the roots depend on modes 9 and 10, Nastran's
    # residual vectors. With them every oscillatory root matches (observed: dg 2.3e-3,
    # df 0.093 % at most; with the next normal modes instead it was 0.13 and 22 %)
    roots = {r.f06_point: r for r in mach_0.roots}
    for point in range(4, 11):
        r = roots[point]
        assert r.paired == 20 and r.rows == 21
        assert abs(r.frequency_difference) < 0.005 and abs(r.damping_difference) < 0.005


def test_pt145_rolled_into_dihedral_gives_the_same_flutter(tmp_path: Path) -> None:
    """PT145 has no mirror image (SYMXZ = 0): the lone wing's physics do not change when
    the whole model (grids, beam axis, panel, spline frame: all in CORD2R 1) is rolled
    about the stream. The boxes then lie at 20 degrees of dihedral, the splines carry the
    displacement along the tilted box normal, and the nonplanar lattice works off z = 0."""
    gamma = np.radians(20.0)
    text = PT145.read_text()
    old = "CORD2R  1               .0      .0      .0      .0      .0      1.      +C1\n"
    old += "+C1     .96593  -.25882 .0\n"
    assert old in text
    b = (0.0, -np.sin(gamma), np.cos(gamma))
    c = (0.96593, -0.25882 * np.cos(gamma), -0.25882 * np.sin(gamma))
    new = "CORD2R,1,,0.,0.,0.," + ",".join(f"{v:.10f}" for v in b) + ",+C1\n"
    new += "+C1," + ",".join(f"{v:.10f}" for v in c) + "\n"
    rolled = tmp_path / "pt145_rolled.bdf"
    rolled.write_text(text.replace(old, new))
    (flat,) = _solve(PT145)
    (tilted,) = _solve(rolled)
    np.testing.assert_allclose(
        [m.frequency for m in tilted.modes], [m.frequency for m in flat.modes], rtol=1e-9
    )
    grid = tilted.system.aero  # the Qhh table of the tilted boxes
    assert grid.k.size >= 2
    assert tilted.result.critical.speed == pytest.approx(flat.result.critical.speed, rel=1e-6)


# bah_plane.f06 and pt145.f06, REAL EIGENVALUES "AFTER AUGMENTATION OF RESIDUAL VECTORS":
# the frequencies past the ND eigenvectors (rad/s)
BAH_RESIDUAL_RAD_S = (259.0494, 355.3603, 757.6224, 1132.954)
PT145_RESIDUAL_RAD_S = (8761.651, 10755.70, 19554.89)
# printed to 7 digits; reproduced to 2.4e-7
RESIDUAL_RTOL = 1e-6


def test_residual_vectors_are_the_f06s() -> None:
    for deck, nd, printed in ((BAH, 8, BAH_RESIDUAL_RAD_S), (PT145, 6, PT145_RESIDUAL_RAD_S)):
        assert deck is not None
        modes = frame_modes(read_deck(deck).frame, nd, residual_vectors=True)
        assert modes.residual_count == len(printed)
        np.testing.assert_allclose(modes.frequency[nd:], printed, rtol=RESIDUAL_RTOL)
    bah = deck_modes(read_deck(BAH))  # LMODES = 10 > ND = 8: the first two residual vectors
    np.testing.assert_allclose(bah.frequency[8:], BAH_RESIDUAL_RAD_S[:2], rtol=RESIDUAL_RTOL)
    assert any("4 residual vectors" in note for note in bah.notes)
    pt145 = deck_modes(read_deck(PT145))  # LMODES = 3 < ND = 6: none computed
    assert pt145.frequency.size == 3 and not any("residual" in n for n in pt145.notes)


def test_bahs_neutral_rigid_roots_are_not_read_as_unstable() -> None:
    """The free aircraft's rigid-body displacement root is exactly zero; the eigensolver
    returns it at 4.7e-7 of the spectrum's radius (MSC Nastran's F06: g = 5e-5 for it).
    Its damping is 0, and the run does not call it unstable; the real, unstable roots of
    the elastic modes are still reported."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AeroflutterWarning)
        (analysis,) = run_deck(read_deck(BAH))
    rigid = [b for b in analysis.result.branches if "rigid" in b.label]
    assert rigid and any(np.all(b.damping == 0.0) for b in rigid)
    notes = analysis.result.warnings
    assert not any("rigid) is unstable" in n for n in notes)
    assert any("mode 7 (14.51 Hz) is unstable" in n for n in notes)  # as in the F06: g > 0
