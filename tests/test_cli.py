"""The command line: its JSON and exit-code contracts and its clear errors on bad input."""

from __future__ import annotations

import json
import tomllib
from dataclasses import replace
from pathlib import Path

import pytest

from aeroflutter.cli import main
from aeroflutter.flutter import SOLVERS
from aeroflutter.structure import compute_modes
from aeroflutter.studies.references import builtin_case, builtin_toml, nastran_pk

# Fung's 2-DOF example (thesis section 2.8.1) on coarse grids, with rounded frequencies:
# the CLI's input, edited by the tests below. Its reference flutter speed is the data file's.
FUNG_REFERENCE = builtin_toml("references_chapter2.toml")["fung_2dof"]["reference"]  # ft/s
FUNG = """kind = "section"
name = "Fung"
[section]
semi_chord = 30.0
elastic_axis = 0.0
cg_offset = 0.0
radius_of_gyration_sq = 0.6222
mass_ratio = 40.0
omega_plunge = 0.880341
omega_pitch = 1.552417
[flow]
density = 0.002378
[solver]
method = "k"
reduced_frequency = { min = 0.01, max = 2.0, count = 400 }
speed = { min = 50.0, max = 400.0, count = 100 }
"""


def _run(tmp_path: Path, text: str, *args: str, capsys) -> tuple[int, str, str]:
    case = tmp_path / "case.toml"
    case.write_text(text)
    code = main(["run", str(case), *args])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("method", sorted(SOLVERS))
def test_run_json_contract(tmp_path, capsys, method):
    code, out, _ = _run(tmp_path, FUNG, "--json", "--method", method, capsys=capsys)
    assert code == 0
    data = json.loads(out)
    assert {
        "name",
        "kind",
        "method",
        "modes",
        "flutter",
        "critical",
        "divergence_speed",
        "warnings",
    } <= set(data)
    assert data["method"] == method
    crit = data["critical"]
    assert abs(crit["speed"] - FUNG_REFERENCE) < 0.01 * FUNG_REFERENCE
    section = tomllib.loads(FUNG)["section"]
    b_omega = section["semi_chord"] * section["omega_pitch"]
    assert abs(crit["speed_index_pitch"] - crit["speed"] / b_omega) < 1e-9
    assert [m["type"] for m in data["modes"]] == ["bending", "torsion"]


def test_run_out_writes_everything(tmp_path, capsys):
    out = tmp_path / "out"
    code, _, _ = _run(tmp_path, FUNG, "--out", str(out), capsys=capsys)
    assert code == 0
    assert {"vg_vf.png", "results.json", "report.md", "report.html"} <= {
        p.name for p in out.iterdir()
    }
    assert "data:image/png;base64," in (out / "report.html").read_text()


BAD_INPUTS = [
    ("elastic_axis = 0.0", "elastic_axis = 1.5", "section.elastic_axis", "[-1, 1]"),
    ("mass_ratio = 40.0", "mass_ratio = 0.0", "section.mass_ratio", "> 0"),
    ("omega_pitch = 1.552417", "omega_pitch = -1.0", "section.omega_pitch", "> 0"),
    ("semi_chord = 30.0", "semi_chord = 0.0", "section.semi_chord", "> 0"),
    ("cg_offset = 0.0", "cg_offset = 0.8", "section.radius_of_gyration_sq", "cg_offset^2"),
    ("semi_chord = 30.0", 'semi_chord = "thirty"', "section.semi_chord", "number"),
    ('name = "Fung"', 'name = "Fung"\ncolour = "red"', "colour", "unknown key"),
    ("[flow]", "[flows]\nx = 1\n[flow]", "flows", "unknown key"),
    ('method = "k"', 'method = "pkk"', "solver.method", "'k', 'pk' or 'determinant'"),
    ('kind = "section"', 'kind = "aircraft"', "kind", "section"),
    ("count = 400", "count = 1", "solver.reduced_frequency.count", ">= 2"),
    (
        "omega_pitch = 1.552417",
        "omega_pitch = 1.552417\nhinge = 0.5",
        "section.flap_cg_offset",
        "needs all",
    ),
]


@pytest.mark.parametrize(("old", "new", "field", "accepted"), BAD_INPUTS)
def test_bad_input_exits_2_with_one_clear_message(tmp_path, capsys, old, new, field, accepted):
    assert old in FUNG
    out = tmp_path / "out"
    code, stdout, err = _run(
        tmp_path, FUNG.replace(old, new, 1), "--json", "--out", str(out), capsys=capsys
    )
    assert code == 2
    assert field in err and accepted in err
    assert "Traceback" not in err and err.count("\n") == 1
    assert stdout == ""
    assert not out.exists()


def test_not_toml(tmp_path, capsys):
    code, _, err = _run(tmp_path, "kind = section = 3\n[[", capsys=capsys)
    assert code == 2 and "not valid TOML" in err and "Traceback" not in err


def test_missing_file(tmp_path, capsys):
    assert main(["run", str(tmp_path / "nope.toml")]) == 2
    assert "not found" in capsys.readouterr().err


def test_bad_arguments_exit_2(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["run"])
    assert exc.value.code == 2
    with pytest.raises(SystemExit) as exc:
        main(["run", "x.toml", "--method", "kkk"])
    assert exc.value.code == 2


def test_no_flutter_is_success_with_warning(tmp_path, capsys):
    text = FUNG.replace("count = 400", "count = 50").replace(
        "min = 0.01, max = 2.0", "min = 1.0, max = 2.0"
    )
    code, out, _ = _run(tmp_path, text, "--json", capsys=capsys)
    assert code == 0
    data = json.loads(out)
    assert data["critical"] is None and any("no flutter" in w for w in data["warnings"])


@pytest.mark.slow
def test_reproduce_prints_table_and_writes_report(tmp_path, capsys):
    out = tmp_path / "rep"
    assert main(["reproduce", "--out", str(out)]) == 0
    stdout = capsys.readouterr().out
    assert "Fung 2-DOF example" in stdout and "rel. diff." in stdout
    names = {p.name for p in out.iterdir()}
    assert {"report.md", "report.html", "results.json", "fung_2dof_k.png"} <= names
    results = json.loads((out / "results.json").read_text())
    reference = builtin_case("fung_2dof").reference.flutter_speed
    assert abs(results["fung_2dof/pk"]["critical"]["speed"] - reference) < 0.01 * reference


def test_wing_case_runs_and_modes(tmp_path, capsys):
    from importlib import resources

    text = resources.files("aeroflutter.cases").joinpath("builtin", "uniform_beam.toml").read_text()
    case = tmp_path / "wing.toml"
    case.write_text(text)
    assert main(["modes", str(case), "--json"]) == 0
    modes = json.loads(capsys.readouterr().out)["modes"]
    assert [m["type"] for m in modes] == ["bending", "torsion"]
    # the beam elements' frequencies are the uniform cantilever's of thesis eq. (3.71) ...
    wing = builtin_case("uniform_beam")
    analytic = compute_modes(wing.wing, replace(wing.structure, method="analytic"))
    for printed, exact in zip(modes, analytic.frequency, strict=True):
        assert abs(printed["frequency"] - exact) < 1e-5 * exact
    # ... and the thesis's, which the reconstructed inputs reproduce (docs/thesis-inputs.md)
    thesis = builtin_toml("thesis_chapter4_modes.toml")["uniform"]["reference"]
    assert abs(modes[0]["frequency"] - thesis["bending"]) < 0.003 * thesis["bending"]
    assert abs(modes[1]["frequency"] - thesis["torsion"]) < 0.003 * thesis["torsion"]
    out = tmp_path / "out"
    assert main(["run", str(case), "--json", "--method", "pk", "--out", str(out)]) == 0
    data = json.loads(capsys.readouterr().out)
    below = nastran_pk("uniform")["speed"]  # strip theory comes out below Nastran's DLM
    assert data["kind"] == "wing" and data["critical"]["speed"] < below
    assert data["critical"]["speed_index_pitch"] is None
    assert (out / "vg_vf.png").exists()


def test_wing_bad_input(tmp_path, capsys):
    from importlib import resources

    text = resources.files("aeroflutter.cases").joinpath("builtin", "uniform_beam.toml").read_text()
    case = tmp_path / "wing.toml"
    case.write_text(text.replace("[aero]", "[aero]\nlift_slope_factor = -1.0", 1))
    assert main(["run", str(case)]) == 2
    err = capsys.readouterr().err
    assert "aero.lift_slope_factor" in err and "(0, 2]" in err and "Traceback" not in err


def test_reference_table_goes_into_the_report(tmp_path, capsys):
    text = FUNG + f'\n[reference]\nsource = "Fung 1955"\nflutter_speed = {FUNG_REFERENCE!r}\n'
    out = tmp_path / "out"
    code, _, _ = _run(tmp_path, text, "--out", str(out), capsys=capsys)
    assert code == 0
    report = (out / "report.md").read_text()
    speed = json.loads((out / "results.json").read_text())["critical"]["speed"]
    difference = 100.0 * (speed - FUNG_REFERENCE) / FUNG_REFERENCE
    assert f"| {FUNG_REFERENCE:g} |" in report and "Fung 1955" in report
    assert f"| {difference:+.3f} % |" in report
