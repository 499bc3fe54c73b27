"""Issue 7: bad input, output safety and the doublet lattice's k table."""

from __future__ import annotations

import json
import tomllib
from pathlib import Path

import numpy as np
import pytest

from aeroflutter.cli import main
from aeroflutter.report.output_folder import MANIFEST

BUILTIN = Path(__file__).resolve().parents[1] / "src" / "aeroflutter" / "cases" / "builtin"
FUNG = (BUILTIN / "fung_2dof.toml").read_text(encoding="utf-8")


def _case(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "case.toml"
    path.write_text(text, encoding="utf-8")
    return path


def _tree(root: Path) -> dict[str, bytes | None]:
    return {
        str(p.relative_to(root)): (p.read_bytes() if p.is_file() else None)
        for p in sorted(root.rglob("*"))
    }


def test_user_folder_named_like_an_output_is_kept(tmp_path, capsys):
    """A user's report.md/ folder in --out: the run stops (exit 2), the file inside stays,
    and nothing else is written."""
    out = tmp_path / "out"
    (out / "report.md").mkdir(parents=True)
    (out / "report.md" / "mine.txt").write_text("my notes\n")
    case = _case(tmp_path, FUNG)
    before = _tree(tmp_path)
    assert main(["run", str(case), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "report.md is in the way" in err
    assert _tree(tmp_path) == before
    assert (out / "report.md" / "mine.txt").read_text() == "my notes\n"


def test_failed_run_leaves_the_file_system_as_it_was(tmp_path, capsys):
    case = _case(tmp_path, FUNG.replace("mass_ratio = 40.0", "mass_ratio = -40.0"))
    before = _tree(tmp_path)
    assert main(["run", str(case), "--out", str(tmp_path / "a" / "b" / "out")]) == 2
    assert _tree(tmp_path) == before  # not even the parent folders


def test_rerun_replaces_only_its_own_outputs_and_removes_its_stale_ones(tmp_path, capsys):
    out = tmp_path / "out"
    case = _case(tmp_path, FUNG)
    assert main(["run", str(case), "--out", str(out)]) == 0
    (out / "user.txt").write_text("keep\n")
    manifest = json.loads((out / MANIFEST).read_text())
    assert set(manifest["files"]) == {"vg_vf.png", "results.json", "report.md", "report.html"}
    # an earlier run's output that this run does not write is removed (it is listed)
    (out / "old_plot.png").write_bytes(b"png")
    info = (out / "old_plot.png").stat()
    manifest["files"]["old_plot.png"] = {"size": info.st_size, "mtime_ns": info.st_mtime_ns}
    (out / MANIFEST).write_text(json.dumps(manifest))
    assert main(["run", str(case), "--out", str(out), "--method", "pk"]) == 0
    assert not (out / "old_plot.png").exists()
    assert (out / "user.txt").read_text() == "keep\n"
    assert json.loads((out / "results.json").read_text())["method"] == "pk"
    # a file of ours that the user edited since is theirs now: the run stops
    (out / "report.md").write_text("edited by hand\n")
    assert main(["run", str(case), "--out", str(out)]) == 2
    assert (out / "report.md").read_text() == "edited by hand\n"


def test_out_is_checked_before_computing(tmp_path, capsys):
    taken = tmp_path / "taken"
    taken.write_text("a file\n")
    assert main(["reproduce", "--out", str(taken)]) == 2  # at once, not after 30 s
    assert "exists and is not a folder" in capsys.readouterr().err
    assert taken.read_text() == "a file\n"


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ("mass_ratio = 40.0", "mass_ratio = inf", "finite"),
        ("mass_ratio = 40.0", "mass_ratio = nan", "finite"),
        ("semi_chord = 30.0", "semi_chord = 1e308", "magnitude between 1e-20 and 1e+20"),
        ("semi_chord = 30.0", "semi_chord = 1e-300", "magnitude between 1e-20 and 1e+20"),
        ("[section]", "[section]\nstructural_damping = -0.03", "[0, 0.5]"),
    ],
)
def test_non_finite_and_absurd_numbers_are_refused(tmp_path, capsys, old, new, message):
    assert old in FUNG
    assert main(["run", str(_case(tmp_path, FUNG.replace(old, new, 1)))]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err and err.count("\n") == 1


def test_odd_case_files_exit_2(tmp_path, capsys):
    fifo = tmp_path / "fifo.toml"
    import os

    os.mkfifo(fifo)
    nested = _case(tmp_path, "x = " + "[" * 5000 + "]" * 5000 + "\n")
    binary = tmp_path / "binary.toml"
    binary.write_bytes(b"kind = \xff\xfe")
    big = tmp_path / "big.toml"
    big.write_bytes(b"#" * (2 << 20))
    for path, words in (
        (fifo, "not a regular file"),
        (nested, "nested too deeply"),
        (binary, "not UTF-8"),
        (big, "more than the limit"),
        (Path("/dev/zero"), "not a regular file"),
    ):
        assert main(["run", str(path)]) == 2
        assert words in capsys.readouterr().err


def test_memory_is_estimated_before_allocating(tmp_path, capsys):
    text = (
        (BUILTIN / "uniform_beam.toml")
        .read_text()
        .replace("[structure]", "[structure]\nelements = 100000", 1)
    )
    text = text.replace('method = "euler-bernoulli"', 'method = "lumped-mass"', 1)
    text = text.replace("elements = 200\n", "", 1)
    case = _case(tmp_path, text)
    assert tomllib.loads(text)["structure"]["elements"] == 100000
    assert main(["run", str(case), "--memory-limit", "2G"]) == 2
    err = capsys.readouterr().err
    assert "structure.elements" in err and "more than the memory limit of 2 GiB" in err


def test_modal_data_spline_points_are_checked(tmp_path, capsys):
    agard = BUILTIN / "agard445"
    case_text = (BUILTIN / "agard445_m0901.toml").read_text()
    shapes = (agard / "mode_shapes.csv").read_text().splitlines()
    for name, lines, words in (
        ("dup.csv", [*shapes, shapes[5]], "more than once"),
        ("few.csv", shapes[:3], "at least 3 points"),
        ("line.csv", [shapes[0]] + [f"{i},{0.1 * i},0,1,2,3,4" for i in range(1, 9)], "one line"),
    ):
        (tmp_path / name).write_text("\n".join(lines) + "\n")
        text = case_text.replace('"agard445/mode_shapes.csv"', f'"{name}"').replace(
            '"agard445/modes.csv"', f'"{agard / "modes.csv"}"'
        )
        assert main(["run", str(_case(tmp_path, text))]) == 2
        assert words in capsys.readouterr().err


def test_unused_mach_is_a_warning(tmp_path, capsys):
    text = FUNG.replace("[flow]", "[flow]\nmach = 0.5", 1)
    assert main(["run", str(_case(tmp_path, text)), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert any("mach = 0.5 is not used" in w for w in data["warnings"])


def test_negligible_air_gives_no_flutter_and_says_why(tmp_path, capsys):
    """Density 1e-18 on AGARD 445.6: no crossing at a grid point, a warning instead."""
    text = (
        (BUILTIN / "agard445_m0901.toml")
        .read_text()
        .replace("density = 0.099468", "density = 1e-18")
    )
    text = text.replace('"agard445/', f'"{BUILTIN / "agard445"}/')
    assert main(["run", str(_case(tmp_path, text)), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["critical"] is None
    assert any("aerodynamic forces are negligible" in w for w in data["warnings"])


def test_doublet_lattice_table_is_extended_not_clamped():
    """Q(k) above the table's top is computed there (it equals a direct evaluation)."""
    from aeroflutter.aero.dlm import (
        BoxModes,
        DLMOptions,
        dlm_system,
        generalized_aero_table,
        trapezoidal_grid,
    )

    grid = trapezoidal_grid(
        root_chord=1.0,
        tip_chord=1.0,
        semi_span=2.0,
        root_leading_edge_x=0.0,
        tip_leading_edge_x=0.0,
        chordwise_boxes=4,
        spanwise_boxes=4,
    )
    y = grid.receiving_points[:, 1]
    modes = BoxModes(
        np.stack([grid.load_points[:, 1] ** 2, grid.load_points[:, 1]]),
        np.stack([y**2, y]),
        np.stack([np.zeros_like(y), -np.ones_like(y)]),
    )
    options = DLMOptions(k_table=(0.0, 0.1, 0.3, 1.0))
    system = dlm_system(
        grid,
        modes,
        mass=np.eye(2),
        stiffness=np.diag([1.0, 4.0]),
        density=1.0,
        mach=0.3,
        reference_semi_chord=0.5,
        options=options,
    )
    direct = generalized_aero_table(grid, modes, np.array([6.0]), 0.3, reference_semi_chord=0.5)
    interpolated = system.aero_matrices(np.array([6.0]))
    assert np.allclose(interpolated, direct, rtol=0.0, atol=2e-3 * np.abs(direct).max())
    assert not np.allclose(interpolated, system.aero_matrices(np.array([1.0])))
    with pytest.raises(ValueError, match="for Mach 0.3"):
        system.aero(np.array([0.5]), 0.5)
    with pytest.raises(ValueError, match="above the limit"):
        system.aero_matrices(np.array([5000.0]))


def test_a_closed_pipe_ends_quietly():
    """``aeroflutter run CASE --json | head -c 0``: no BrokenPipeError traceback, exit 0."""
    import subprocess
    import sys

    command = [sys.executable, "-m", "aeroflutter.cli", "run", str(BUILTIN / "fung_2dof.toml")]
    child = subprocess.Popen([*command, "--json"], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    assert child.stdout is not None and child.stderr is not None
    child.stdout.close()  # the reader is gone before the program writes
    err = child.stderr.read().decode()
    assert child.wait(timeout=120) == 0
    assert "Traceback" not in err and "BrokenPipe" not in err


def test_manifest_name_taken_by_a_link_or_a_folder_is_never_written_through(tmp_path, capsys):
    victim = tmp_path / "victim.txt"
    victim.write_text("precious\n")
    linked, folder = tmp_path / "linked", tmp_path / "folder"
    linked.mkdir()
    (linked / MANIFEST).symlink_to(victim)
    (folder / MANIFEST).mkdir(parents=True)
    case = _case(tmp_path, FUNG)
    for out in (linked, folder):
        before = _tree(tmp_path)
        assert main(["run", str(case), "--out", str(out)]) == 2
        assert "is not aeroflutter's manifest" in capsys.readouterr().err
        assert _tree(tmp_path) == before
    assert victim.read_text() == "precious\n"


def test_numbers_within_bounds_but_too_far_apart_exit_2(tmp_path, capsys):
    """Each number is in [1e-20, 1e20], together they overflow: exit 2, not a traceback."""
    text = FUNG.replace("mass_ratio = 40.0", "mass_ratio = 1e-20", 1)
    assert main(["run", str(_case(tmp_path, text)), "--method", "pk"]) == 2
    err = capsys.readouterr().err
    assert "cannot be solved in floating point" in err and "Traceback" not in err


def test_lattice_k_beyond_its_limit_names_the_speed_grid(tmp_path, capsys):
    text = (BUILTIN / "agard445_m0901.toml").read_text()
    text = text.replace("min = 100.0, max = 450.0", "min = 0.05, max = 450.0")
    text = text.replace('"agard445/', f'"{BUILTIN / "agard445"}/')
    assert main(["run", str(_case(tmp_path, text))]) == 2
    err = capsys.readouterr().err
    assert err.startswith("aeroflutter: error: solver.speed:") and "above the limit" in err


def test_determinant_method_on_many_modes_does_not_crash(tmp_path, capsys):
    """A degree-11 determinant polynomial: Brent's method meets NaN and falls back."""
    text = (BUILTIN / "tapered_beam.toml").read_text()
    text = text.replace("bending_modes = 1", "bending_modes = 8").replace(
        "torsion_modes = 1", "torsion_modes = 4"
    )
    assert main(["run", str(_case(tmp_path, text)), "--method", "determinant", "--json"]) == 0
    json.loads(capsys.readouterr().out, parse_constant=lambda name: pytest.fail(name))
