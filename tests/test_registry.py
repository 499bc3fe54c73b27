"""The solver registry: typed dispatch, one line per method, honest work counters."""

from __future__ import annotations

import numpy as np
import pytest

from aeroflutter.cases.loader import parse_case
from aeroflutter.cli import main
from aeroflutter.errors import AeroflutterWarning
from aeroflutter.flutter import (
    SOLVERS,
    KGrid,
    KOptions,
    PKOptions,
    SolverOutcome,
    SolverSpec,
    SpeedGrid,
    WorkCounters,
    kmethod,
    solve,
)
from aeroflutter.flutter.result import FlutterPoint
from aeroflutter.pipeline import run_case

FUNG = {
    "kind": "section",
    "name": "Fung",
    "section": {
        "semi_chord": 3.0,
        "elastic_axis": -0.1,
        "cg_offset": 0.1,
        "radius_of_gyration_sq": 0.25,
        "mass_ratio": 20.0,
        "omega_plunge": 10.0,
        "omega_pitch": 25.0,
    },
    "flow": {"density": 0.002378},
}


def test_wrong_options_type_names_the_expected_one(fung_system):
    """PKOptions given to the k-method were once read as KOptions (161.89 for 161.76)."""
    grid = KGrid.linspace(0.05, 1.0, 50)
    with pytest.raises(TypeError, match="takes KOptions, got PKOptions"):
        solve(fung_system, grid, method="k", options=PKOptions(xtol=0.5))


def test_wrong_grid_type_names_the_expected_one(fung_system):
    with pytest.raises(TypeError, match="sweeps a SpeedGrid, got a KGrid"):
        solve(fung_system, KGrid.linspace(0.05, 1.0, 50), method="pk")
    with pytest.raises(TypeError, match="sweeps a KGrid, got a SpeedGrid"):
        solve(fung_system, SpeedGrid.linspace(50.0, 400.0, 50), method="determinant")


def test_result_carries_its_grid(fung_system):
    grid = SpeedGrid.linspace(50.0, 400.0, 36)
    assert solve(fung_system, grid, method="pk").grid is grid


def _toy_method(system, grid: KGrid, options: KOptions) -> SolverOutcome:
    """A throwaway method: one crossing at the in-vacuo pitch frequency and the top k."""
    k = float(grid.reduced_frequency[-1])
    omega = float(system.natural_frequencies[-1])
    point = FlutterPoint(omega * system.reference_semi_chord / k, omega, k, 0)
    return SolverOutcome((), (point,), ("toy",), WorkCounters(iterations=1))


def test_a_new_method_is_one_function_and_one_registry_line(monkeypatch, fung_system, capsys):
    monkeypatch.setitem(SOLVERS, "toy", SolverSpec("toy", _toy_method, KGrid, KOptions, "toy"))
    grid = KGrid.linspace(0.1, 2.0, 20)
    expected = float(fung_system.natural_frequencies[-1]) * fung_system.reference_semi_chord / 2.0
    # the dispatch, with the shared epilogue (divergence, warnings, grid)
    with pytest.warns(AeroflutterWarning, match="toy"):
        result = solve(fung_system, grid, method="toy")
    assert result.method == "toy" and result.grid is grid
    assert result.critical.speed == pytest.approx(expected, rel=1e-12)
    assert result.divergence_speed == solve(fung_system, grid, method="k").divergence_speed
    # the case schema
    case = parse_case(
        {
            **FUNG,
            "solver": {"method": "toy", "reduced_frequency": {"min": 0.1, "max": 2.0, "count": 20}},
        }
    )
    with pytest.warns(AeroflutterWarning, match="toy"):
        run = run_case(case)
    top = float(run.system.natural_frequencies[-1]) * run.system.reference_semi_chord / 2.0
    assert run.result.method == "toy"
    assert run.result.critical.speed == pytest.approx(top, rel=1e-12)
    # the CLI choices (read when the parser is built)
    with pytest.raises(SystemExit) as stop:
        main(["run", "--help"])
    assert stop.value.code == 0 and "toy" in capsys.readouterr().out


def _unsorted_method(system, grid: KGrid, options: KOptions) -> SolverOutcome:
    points = tuple(FlutterPoint(u, 1.0, 0.1, 0) for u in (300.0, 100.0, 200.0))
    return SolverOutcome((), points)


def test_the_epilogue_sorts_the_crossings_by_speed(monkeypatch, fung_system):
    """``critical`` is the lowest onset whatever order a method hands its crossings in."""
    spec = SolverSpec("unsorted", _unsorted_method, KGrid, KOptions, "test")
    result = solve(fung_system, KGrid.linspace(0.1, 1.0, 10), method=spec)
    assert [p.speed for p in result.flutter_points] == [100.0, 200.0, 300.0]
    assert result.critical.speed == 100.0


def test_unregistered_method_is_refused_by_the_schema():
    from aeroflutter.errors import CaseError

    with pytest.raises(CaseError, match="solver.method: must be one of 'k', 'pk' or 'determinant'"):
        parse_case({**FUNG, "solver": {"method": "toy"}})


class _EigenCount:
    """Counts the matrices every eigen-solver call receives (a batch of n counts n)."""

    def __init__(self, monkeypatch):
        self.matrices = 0
        for module, name in (
            (np.linalg, "eig"),
            (np.linalg, "eigvals"),
            (kmethod, "eig_2x2"),
        ):
            monkeypatch.setattr(module, name, self._wrap(getattr(module, name)))
        import scipy.linalg

        monkeypatch.setattr(scipy.linalg, "eigvals", self._wrap(scipy.linalg.eigvals))

    def _wrap(self, function):
        def counted(a, *args, **kwargs):
            a = np.asarray(a)
            self.matrices += int(np.prod(a.shape[:-2])) if a.ndim > 2 else 1
            return function(a, *args, **kwargs)

        return counted


@pytest.mark.parametrize(
    ("method", "grid"),
    [
        ("k", KGrid.linspace(0.05, 1.0, 300)),
        ("determinant", KGrid.linspace(0.05, 1.0, 300)),
        ("pk", SpeedGrid.linspace(50.0, 400.0, 71)),
    ],
)
@pytest.mark.parametrize("system_name", ["fung_system", "flap_system"])
def test_eigen_solves_are_counted_honestly(monkeypatch, request, method, grid, system_name):
    """The reported eigen-solves equal the matrices handed to the eigen-solvers, and stay
    below a budget: the grid, plus 60 per refined crossing (Brent) for k and determinant;
    for p-k, max_iterations batched solves over every (speed, mode) pair. The in-vacuo
    eigenproblem (``scipy.linalg.eigh``) is the system's, solved when the producer builds
    it, before any method runs, so it is not wrapped here."""
    system = request.getfixturevalue(system_name)
    if system_name == "flap_system" and method == "pk":
        grid = SpeedGrid.linspace(1.0, 12.0, 71)
    if system_name == "flap_system" and method != "pk":
        grid = KGrid.linspace(0.01, 2.0, 300)
    count = _EigenCount(monkeypatch)
    result = solve(system, grid, method=method)
    assert result.work.eigen_solves == count.matrices
    crossings = len(result.flutter_points)
    if method == "pk":
        budget = PKOptions().max_iterations * grid.size * system.size + 60 * 4 * crossings
    else:
        budget = grid.size + 1 + 60 * crossings
    assert 0 < result.work.eigen_solves <= budget
    assert result.work.root_evaluations <= 60 * 4 * max(crossings, 1)


@pytest.mark.parametrize("system_name", ["fung_system", "flap_system"])
def test_every_method_names_the_flutter_point_by_the_same_mode(request, system_name):
    """The crossing is named by its own motion (the flutter matrix's null vector), so the
    three methods, which find the same point, give it one name, although their branches
    are labelled by where they start (on the 3-DOF section k flutters on the branch that
    starts as alpha, p-k on the one that starts as h)."""
    system = request.getfixturevalue(system_name)
    speeds = (50.0, 400.0) if system_name == "fung_system" else (1.0, 12.0)
    grids = {KGrid: KGrid.linspace(0.01, 2.0, 2000), SpeedGrid: SpeedGrid.linspace(*speeds, 200)}
    modes = {
        name: solve(system, grids[spec.grid_type], method=name).critical.mode
        for name, spec in SOLVERS.items()
    }
    assert len(set(modes.values())) == 1 and next(iter(modes.values())).startswith("mode "), modes
