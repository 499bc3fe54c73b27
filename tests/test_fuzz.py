"""Property-based fuzzing of the command line over both case kinds (hypothesis).

Each example is a case file drawn near a valid one and then mutated (a value replaced by
an extreme, non-finite, wrong-typed or huge one; a key dropped; an unknown key added), with
modal-data files of any quality, odd case files (a FIFO, non-UTF-8 bytes, deep nesting, an
oversized file) and every kind of ``--out`` (new, nested, an existing file, a folder with a
user's ``report.md/`` in it, an earlier run's output). Every run must:

- end with exit code 0 or 2, never a traceback;
- print strict JSON (no NaN or Infinity) when it succeeds with ``--json``;
- leave the file system exactly as it was when it fails, and never delete or change a
  file it did not write.

The suite runs ``AEROFLUTTER_FUZZ_EXAMPLES`` examples (default 300). Run as a script for
the long local campaign, each example in a forked child whose time and peak memory are
measured::

    python tests/test_fuzz.py --examples 2000 --jobs 2
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import sys
import tempfile
import warnings
from pathlib import Path
from typing import Any

import tomli_w
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from aeroflutter.cli import main
from aeroflutter.flutter import SOLVERS
from aeroflutter.studies.references import agard_planform

EXAMPLES = int(os.environ.get("AEROFLUTTER_FUZZ_EXAMPLES", "300"))
FUZZ_MEMORY_LIMIT = "1G"  # cases estimated above this are refused (exit 2) in milliseconds
BUILTIN = Path(__file__).resolve().parents[1] / "src" / "aeroflutter" / "cases" / "builtin"
AGARD = BUILTIN / "agard445"

ODD_NUMBERS = st.sampled_from(
    [
        float("inf"),
        float("-inf"),
        float("nan"),
        1e308,
        -1e308,
        1e-308,
        1e30,
        -1e30,
        1e-30,
        0.0,
        -0.0,
        -1.0,
        2.5,
        1e6,
        1e12,  # within the schema's bounds, but far from the other numbers of the case
        1e-12,
        1e19,
        -1e19,
        1e-19,
    ]
)
ODD_VALUES = st.one_of(
    ODD_NUMBERS,
    st.sampled_from(
        [
            "x",
            "$\\frac{1}{0}$ *a* | b",
            True,
            [1.0, 2.0],
            {"min": 1.0},
            0,
            -3,
            10**6,
            10**9,
            100000,
        ]
    ),
)


def _positive(lo: float, hi: float) -> st.SearchStrategy[float]:
    """A plain number in [lo, hi]: 6 significant digits, and below 1e-6 of the range 0
    (hypothesis otherwise favours subnormals, which the schema rightly refuses)."""
    scale = max(abs(lo), abs(hi))
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False).map(
        lambda x: min(max(0.0 if abs(x) < 1e-6 * scale else float(f"{x:.6g}"), lo), hi)
    )


def _grid(lo: float, hi: float, count_hi: int) -> st.SearchStrategy[dict[str, Any]]:
    return st.tuples(_positive(lo, hi), _positive(1.05, 8.0), st.integers(2, count_hi)).map(
        lambda t: {"min": t[0], "max": t[0] * t[1], "count": t[2]}
    )


def _solver(speed_scale: float) -> st.SearchStrategy[dict[str, Any]]:
    return st.fixed_dictionaries(
        {"method": st.sampled_from(sorted(SOLVERS))},
        optional={
            "theodorsen": st.sampled_from(["exact", "jones", "one-pole"]),
            "reduced_frequency": _grid(0.005, 0.5, 120),
            "speed": _grid(0.2 * speed_scale, 2.0 * speed_scale, 60),
            "structural_damping": _positive(0.0, 0.1),
            "tolerance": _positive(1e-10, 1e-4),
            "max_iterations": st.integers(5, 80),
        },
    )


_REFERENCE = st.fixed_dictionaries(
    {},
    optional={
        "source": st.text(max_size=20),
        "flutter_speed": _positive(1.0, 500.0),
        "flutter_frequency_hz": _positive(0.1, 50.0),
        "divergence_speed": _positive(1.0, 500.0),
    },
)


def _section_case() -> st.SearchStrategy[dict[str, Any]]:
    section = st.fixed_dictionaries(
        {
            "semi_chord": _positive(0.1, 40.0),
            "elastic_axis": _positive(-0.6, 0.6),
            "cg_offset": _positive(-0.3, 0.5),
            "radius_of_gyration_sq": _positive(0.3, 1.0),
            "mass_ratio": _positive(2.0, 200.0),
            "omega_plunge": _positive(0.2, 3.0),
            "omega_pitch": _positive(0.3, 3.0),
        },
        optional={"structural_damping": _positive(0.0, 0.1)},
    )
    flap = st.fixed_dictionaries(
        {
            "hinge": _positive(0.3, 0.8),
            "flap_cg_offset": _positive(0.0, 0.05),
            "flap_radius_of_gyration_sq": _positive(0.01, 0.08),
            "flap_mass_fraction": _positive(0.05, 0.3),
            "omega_flap": _positive(1.0, 6.0),
        }
    )
    return st.fixed_dictionaries(
        {
            "kind": st.just("section"),
            "name": st.text(min_size=1, max_size=30),
            "section": st.tuples(section, st.one_of(st.just({}), flap)).map(
                lambda t: {**t[0], **t[1]}
            ),
            "solver": _solver(10.0),
        },
        optional={
            "flow": st.fixed_dictionaries(
                {},
                optional={
                    "density": _positive(1e-3, 2.0),
                    "mach": _positive(0.0, 0.9),
                    "speed_of_sound": _positive(200.0, 400.0),
                },
            ),
            "reference": _REFERENCE,
        },
    )


def _spanwise(lo: float, hi: float) -> st.SearchStrategy[Any]:
    table = st.lists(_positive(lo, hi), min_size=2, max_size=4).map(
        lambda v: {"stations": [i / (len(v) - 1) for i in range(len(v))], "values": v}
    )
    return st.one_of(_positive(lo, hi), table)


def _surface() -> st.SearchStrategy[dict[str, Any]]:
    """A ``[[aero.surfaces]]`` table near a 1 m chord, 3 m span wing, sometimes a control."""
    point = st.tuples(_positive(-0.5, 1.5), _positive(0.0, 4.0), _positive(-0.5, 0.5)).map(list)
    hinge = st.fixed_dictionaries(
        {"frequency": _positive(0.1, 50.0), "inertia": _positive(1e-4, 0.1)},
        optional={"static_moment": _positive(-0.5, 0.5)},
    )
    return st.fixed_dictionaries(
        {
            "name": st.text(min_size=1, max_size=10),
            "root_leading_edge": point,
            "root_chord": _positive(0.05, 1.0),
            "tip_leading_edge": point,
            "tip_chord": _positive(0.05, 1.0),
        },
        optional={
            "chordwise_boxes": st.integers(1, 4),
            "spanwise_boxes": st.integers(1, 6),
            "chordwise_spacing": st.sampled_from(["uniform", "cosine"]),
            "hinge": hinge,
        },
    )


def _wing_case() -> st.SearchStrategy[dict[str, Any]]:
    solid = st.fixed_dictionaries(
        {
            "semi_span": _positive(1.0, 6.0),
            "material": st.fixed_dictionaries(
                {"youngs_modulus": _positive(5e10, 2e11), "density": _positive(1500.0, 8000.0)},
                optional={"poisson_ratio": _positive(0.2, 0.4)},
            ).map(
                lambda m: (
                    m
                    if "poisson_ratio" in m
                    else {**m, "shear_modulus": m["youngs_modulus"] / 2.66}
                )
            ),
            "root": st.fixed_dictionaries(
                {"chord": _positive(0.5, 1.5), "thickness": _positive(0.005, 0.03)}
            ),
            "tip": st.fixed_dictionaries(
                {"chord": _positive(0.3, 1.0), "thickness": _positive(0.003, 0.02)}
            ),
        },
        optional={
            "elastic_axis": _spanwise(-0.3, 0.3),
            "cg_offset": _spanwise(-0.1, 0.2),
            "section_model": st.sampled_from(["beam", "plate"]),
            "shear_factor": _positive(0.5, 1.0),
        },
    )
    tabulated = st.fixed_dictionaries(
        {
            "semi_span": _positive(1.0, 6.0),
            "properties": st.fixed_dictionaries(
                {
                    "chord": _spanwise(0.5, 1.5),
                    "mass_per_length": _spanwise(5.0, 30.0),
                    "inertia_per_length": _spanwise(0.5, 3.0),
                    "bending_stiffness": _spanwise(1e5, 1e6),
                    "torsional_stiffness": _spanwise(1e4, 1e5),
                },
                optional={
                    "chordwise_bending_stiffness": _spanwise(1e6, 1e7),
                    "axial_stiffness": _spanwise(1e8, 1e9),
                    "shear_stiffness": _spanwise(1e7, 1e8),
                    "chordwise_shear_stiffness": _spanwise(1e7, 1e8),
                    "flapwise_rotary_inertia": _spanwise(0.0, 0.01),
                    "chordwise_rotary_inertia": _spanwise(0.0, 0.1),
                },
            ),
        },
        optional={"elastic_axis": _spanwise(-0.3, 0.3), "cg_offset": _spanwise(-0.05, 0.1)},
    )
    structure = st.fixed_dictionaries(
        {
            "method": st.sampled_from(["euler-bernoulli", "timoshenko", "lumped-mass", "analytic"]),
            "elements": st.integers(1, 40),
            "bending_modes": st.integers(0, 2),
            "torsion_modes": st.integers(1, 2),
        },
        optional={"solver": st.sampled_from(["auto", "dense", "sparse"])},
    )
    aero = st.fixed_dictionaries(
        {"model": st.sampled_from(["strip", "dlm"])},
        optional={
            "chordwise_boxes": st.integers(1, 5),
            "spanwise_boxes": st.integers(1, 8),
            "reference_semi_chord": _positive(0.1, 1.0),
            "prandtl_glauert": st.booleans(),
            "lift_slope_factor": _positive(0.5, 1.5),
            "surfaces": st.lists(_surface(), min_size=1, max_size=2),
        },
    )
    beam_wing = st.fixed_dictionaries(
        {
            "kind": st.just("wing"),
            "name": st.text(min_size=1, max_size=30),
            "wing": st.one_of(solid, tabulated),
            "structure": structure,
            "aero": aero,
            "flow": st.fixed_dictionaries(
                {"density": _positive(0.1, 1.5)}, optional={"mach": _positive(0.0, 0.8)}
            ),
            "solver": _solver(60.0),
        },
        optional={"reference": _REFERENCE},
    )
    modal_wing = st.fixed_dictionaries(
        {
            "kind": st.just("wing"),
            "name": st.text(min_size=1, max_size=30),
            "structure": st.fixed_dictionaries(
                {
                    "method": st.just("modal"),
                    "modes_file": st.just("modes.csv"),
                    "shapes_file": st.just("shapes.csv"),
                }
            ),
            "aero": st.fixed_dictionaries(
                {
                    "model": st.just("dlm"),
                    "chordwise_boxes": st.integers(1, 6),
                    "spanwise_boxes": st.integers(1, 8),
                    "planform": st.just(agard_planform()),  # of the AGARD shapes' grid
                },
                optional={"reference_semi_chord": _positive(0.1, 0.5)},
            ),
            "flow": st.fixed_dictionaries(
                {"density": _positive(0.05, 1.2)}, optional={"mach": _positive(0.0, 0.95)}
            ),
            "solver": _solver(300.0),
        },
        optional={"reference": _REFERENCE},
    )
    return st.one_of(beam_wing, modal_wing)


def _paths(doc: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    """Every key path of a nested dict (list items included by index)."""
    out: list[tuple[Any, ...]] = []
    if isinstance(doc, dict):
        for key, value in doc.items():
            out.append((*prefix, key))
            out.extend(_paths(value, (*prefix, key)))
    elif isinstance(doc, list):
        for i, value in enumerate(doc):
            out.append((*prefix, i))
            out.extend(_paths(value, (*prefix, i)))
    return out


@st.composite
def _mutated(draw: st.DrawFn, base: st.SearchStrategy[dict[str, Any]]) -> dict[str, Any]:
    doc = json.loads(json.dumps(draw(base)))  # a deep copy
    for _ in range(draw(st.integers(0, 2))):
        paths = _paths(doc)
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        parent = doc
        for part in path[:-1]:
            parent = parent[part]
        action = draw(st.sampled_from(["replace", "replace", "drop", "unknown"]))
        if action == "replace":
            parent[path[-1]] = draw(ODD_VALUES)
        elif action == "drop" and isinstance(parent, dict):
            del parent[path[-1]]
        elif isinstance(parent, dict):
            parent["colour"] = "red"
    return doc


def _modes_csv(draw: st.DrawFn) -> bytes:
    count = draw(st.sampled_from([0, 1, 2, 3, 4, 4, 4]))
    rows = ["mode,description,frequency_hz,generalized_mass"]
    for i in range(count):
        freq = draw(st.one_of(_positive(1.0, 100.0), ODD_NUMBERS))
        mass = draw(st.one_of(_positive(1.0, 300.0), ODD_NUMBERS))
        kind = draw(st.sampled_from(["first bending", "first torsion", "", "coupled"]))
        rows.append(f"{i + 1},{kind},{freq},{mass}")
    return ("\n".join(rows) + "\n").encode()


def _shapes_csv(draw: st.DrawFn) -> bytes:
    agard = (AGARD / "mode_shapes.csv").read_text().splitlines()
    kind = draw(st.sampled_from(["agard", "agard", "subset", "duplicate", "collinear", "few"]))
    if kind == "agard":
        lines = agard
    elif kind == "subset":
        lines = [agard[0], *draw(st.lists(st.sampled_from(agard[1:]), min_size=0, max_size=40))]
    elif kind == "duplicate":
        lines = [*agard, agard[draw(st.integers(1, len(agard) - 1))]]
    elif kind == "collinear":
        lines = [agard[0]] + [f"{i},{0.1 * i},0.0,1,2,3,4" for i in range(1, 8)]
    else:
        lines = agard[: draw(st.integers(1, 4))]
    text = "\n".join(lines) + "\n"
    if draw(st.booleans()) and draw(st.booleans()):
        text = text.replace(",0.0,", ",nan,", 1)
    return text.encode()


@st.composite
def fuzz_inputs(draw: st.DrawFn) -> dict[str, Any]:
    """One CLI invocation: case text, data files, arguments and the --out situation."""
    doc = draw(_mutated(st.one_of(_section_case(), _wing_case())))
    special = draw(st.sampled_from(["toml"] * 25 + ["binary", "nested", "fifo", "huge", "dir"]))
    files: dict[str, bytes] = {"modes.csv": _modes_csv(draw), "shapes.csv": _shapes_csv(draw)}
    if draw(st.booleans()):  # the real AGARD files, so that modal cases also compute
        files["modes.csv"] = (AGARD / "modes.csv").read_bytes()
    if draw(st.integers(0, 9)) == 0:
        files["shapes.csv"] = b"point,x_m,y_m,phi_1\n1,\xff\xfe,0,1\n"
    wing = doc.get("kind") == "wing" if isinstance(doc, dict) else False
    command = "modes" if wing and draw(st.integers(0, 4)) == 0 else "run"
    args: list[str] = []
    if command == "run":
        method = draw(st.sampled_from([None, None, *sorted(SOLVERS)]))
        if method:
            args += ["--method", method]
    if draw(st.booleans()):
        args.append("--json")
    out = draw(st.sampled_from(["none"] * 4 + ["new", "nested", "file", "user-dir", "earlier"]))
    return {
        "doc": doc,
        "special": special,
        "files": files,
        "command": command,
        "args": args,
        "out": out,
    }


def _case_bytes(example: dict[str, Any]) -> bytes:
    special = example["special"]
    if special == "binary":
        return b'kind = "section"\n\xff\xfe\x00garbage'
    if special == "nested":
        return ("x = " + "[" * 5000 + "]" * 5000 + "\n").encode()
    if special == "huge":
        return b"# padding\n" * 200_000
    return tomli_w.dumps(example["doc"]).encode()


def _snapshot(root: Path) -> dict[str, tuple[str, bytes | None]]:
    """Every path under ``root`` with its type and (for files) its contents."""
    state: dict[str, tuple[str, bytes | None]] = {}
    for path in sorted(root.rglob("*")):
        rel = str(path.relative_to(root))
        if path.is_symlink() or not (path.is_file() or path.is_dir()):
            state[rel] = ("other", None)
        elif path.is_dir():
            state[rel] = ("dir", None)
        else:
            state[rel] = ("file", path.read_bytes())
    return state


def _prepare(example: dict[str, Any], workdir: Path) -> list[str]:
    """Write the example's files into ``workdir``; return the CLI arguments."""
    case = workdir / "case.toml"
    if example["special"] == "fifo":
        os.mkfifo(case)
    elif example["special"] == "dir":
        case.mkdir()
    else:
        case.write_bytes(_case_bytes(example))
    for name, data in example["files"].items():
        (workdir / name).write_bytes(data)
    out = workdir / "out"
    if example["out"] == "file":
        out = workdir / "taken"
        out.write_text("a user's file\n")
    elif example["out"] == "nested":
        out = workdir / "a" / "b" / "out"
    elif example["out"] == "user-dir":
        (out / "report.md").mkdir(parents=True)
        (out / "report.md" / "notes.txt").write_text("keep me\n")
    elif example["out"] == "earlier":
        earlier = ["run", str(BUILTIN / "fung_2dof.toml"), "--out", str(out), "--method", "k"]
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
            main(earlier)
    argv = [example["command"], str(case), *example["args"], "--memory-limit", FUZZ_MEMORY_LIMIT]
    return argv if example["out"] == "none" else [*argv, "--out", str(out)]


def _problems(
    example: dict[str, Any],
    code: int,
    stdout: str,
    stderr: str,
    before: dict[str, tuple[str, bytes | None]],
    after: dict[str, tuple[str, bytes | None]],
) -> list[str]:
    problems = []
    if code not in (0, 2):
        problems.append(f"exit code {code}")
    if "Traceback" in stderr:
        problems.append("traceback")
    if code == 0 and "--json" in example["args"]:
        try:
            json.loads(stdout, parse_constant=_reject_constant)
        except ValueError as error:
            problems.append(f"invalid JSON: {error}")
    if code != 0 and before != after:
        problems.append("files changed by a failed run")
    for rel, entry in before.items():  # what the program did not write survives
        users = example["out"] == "user-dir" and rel.startswith("out/report.md")
        if rel.startswith(("out", "a")) and not users:
            continue
        if after.get(rel) != entry:
            problems.append(f"{rel} was changed or removed")
    return problems


def run_example(example: dict[str, Any], workdir: Path) -> dict[str, Any]:
    """Run one example in ``workdir``; return its exit code, output and the checks' verdict."""
    argv = _prepare(example, workdir)
    before = _snapshot(workdir)
    stdout, stderr = io.StringIO(), io.StringIO()
    with (
        contextlib.redirect_stdout(stdout),
        contextlib.redirect_stderr(stderr),
        warnings.catch_warnings(record=True) as leaked,
    ):
        warnings.simplefilter("always")
        code = main(argv)
    after = _snapshot(workdir)
    problems = [f"warning on the terminal: {w.message}" for w in leaked]
    problems += _problems(example, code, stdout.getvalue(), stderr.getvalue(), before, after)
    return {"code": code, "stderr": stderr.getvalue()[-2000:], "problems": problems}


def _reject_constant(name: str) -> None:
    raise ValueError(f"non-finite number {name} in JSON")


@settings(
    max_examples=EXAMPLES,
    deadline=None,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
@given(fuzz_inputs())
def test_cli_never_crashes_and_never_destroys(example):
    with tempfile.TemporaryDirectory() as tmp:
        verdict = run_example(example, Path(tmp))
    assert not verdict["problems"], (verdict, example)
    if os.environ.get("AEROFLUTTER_FUZZ_LOG"):
        with open(os.environ["AEROFLUTTER_FUZZ_LOG"], "a", encoding="utf-8") as log:
            log.write(json.dumps({"code": verdict["code"], "stderr": verdict["stderr"]}) + "\n")


def _campaign(examples: int, jobs: int, seed: int) -> int:
    """The long local fuzz run: each example in a forked child, time and memory measured."""
    import resource
    import signal
    import time

    from hypothesis import seed as hypothesis_seed

    results: list[dict[str, Any]] = []
    per_job = -(-examples // jobs)

    def child(example: dict[str, Any], report: Path) -> None:
        with tempfile.TemporaryDirectory() as tmp:
            try:
                verdict = run_example(example, Path(tmp))
            except BaseException as error:  # noqa: BLE001 - a crash of the harness itself
                verdict = {"code": -1, "stderr": repr(error), "problems": ["harness crash"]}
        report.write_text(json.dumps(verdict))

    def run_all(job: int) -> None:
        @hypothesis_seed(seed + job)
        @settings(
            max_examples=per_job,
            deadline=None,
            database=None,
            suppress_health_check=list(HealthCheck),
        )
        @given(fuzz_inputs())
        def each(example: dict[str, Any]) -> None:
            report = Path(tempfile.mktemp(suffix=".json"))
            start = time.monotonic()
            pid = os.fork()
            if pid == 0:
                signal.alarm(60)
                child(example, report)
                os._exit(0)
            _, status, usage = os.wait4(pid, 0)
            elapsed = time.monotonic() - start
            verdict = (
                json.loads(report.read_text())
                if report.exists()
                else {"code": -status, "stderr": "killed", "problems": ["no report (killed?)"]}
            )
            report.unlink(missing_ok=True)
            verdict.update(
                seconds=elapsed,
                peak_mb=usage.ru_maxrss / 1024.0,
                command=example["command"],
                kind=example["doc"].get("kind"),
                special=example["special"],
                out=example["out"],
            )
            if elapsed > 60.0 or usage.ru_maxrss > 4 * 1024 * 1024:
                verdict["problems"].append("over 60 s or 4 GB")
            results.append(verdict)

        each()
        path = Path(f"fuzz-results-{job}.json")
        path.write_text(json.dumps(results))

    del resource
    children = []
    for job in range(jobs):
        pid = os.fork()
        if pid == 0:
            run_all(job)
            os._exit(0)
        children.append(pid)
    for pid in children:
        os.waitpid(pid, 0)
    merged: list[dict[str, Any]] = []
    for job in range(jobs):
        path = Path(f"fuzz-results-{job}.json")
        merged.extend(json.loads(path.read_text()))
        path.unlink()
    bad = [r for r in merged if r["problems"]]
    codes = {c: sum(r["code"] == c for r in merged) for c in sorted({r["code"] for r in merged})}
    summary = {
        "examples": len(merged),
        "exit_codes": codes,
        "with_problems": len(bad),
        "tracebacks": sum("traceback" in r["problems"] for r in merged),
        "slowest_s": max((r["seconds"] for r in merged), default=0.0),
        "peak_memory_mb": max((r["peak_mb"] for r in merged), default=0.0),
        "by_kind": {k: sum(r["kind"] == k for r in merged) for k in ("section", "wing")},
        "by_out": {
            o: sum(r["out"] == o for r in merged)
            for o in ("none", "new", "nested", "file", "user-dir", "earlier")
        },
    }
    print(json.dumps(summary, indent=1))
    for r in bad[:20]:
        print(json.dumps(r)[:1500])
    return 1 if bad else 0


if __name__ == "__main__":
    import argparse

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--examples", type=int, default=2000)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--seed", type=int, default=20261214)
    arguments = parser.parse_args()
    sys.exit(_campaign(arguments.examples, arguments.jobs, arguments.seed))
