"""Conformance: every solver on every producer and every built-in case gives one answer.

The k-method, the p-k method and the determinant method solve the same neutral-stability
problem: at a zero-damping crossing, p-k's root is ``p = i omega`` and its equation is the
k-method's and the determinant's. So with no viscous damping their flutter speeds must
agree (tolerance 0.5 %, the issue's; they agree to about 1e-9 once refined). Where they
should not agree the test says why.
"""

from __future__ import annotations

import tomllib
import warnings
from pathlib import Path

import numpy as np
import pytest
from aeroflutter.analysis import run_case

from aeroflutter.cases.loader import load_case, parse_case
from aeroflutter.errors import AeroflutterWarning
from aeroflutter.flutter import GeneralizedSystem, solve

BUILTIN = Path(__file__).resolve().parents[1] / "src" / "aeroflutter" / "cases" / "builtin"
AGREEMENT = 0.005  # relative, in flutter speed
METHODS = ("k", "pk", "determinant")


def _runnable_builtins() -> list[str]:
    names = []
    for path in sorted(BUILTIN.glob("*.toml")):
        if "kind" in tomllib.loads(path.read_text(encoding="utf-8")):
            names.append(path.stem)
    return names


def _dlm_beam_case():
    """The thesis's tapered beam (beam modes) on the doublet lattice instead of strips."""
    path = BUILTIN / "tapered_beam.toml"
    data = tomllib.loads(path.read_text(encoding="utf-8"))
    data["aero"] = {"model": "dlm", "chordwise_boxes": 6, "spanwise_boxes": 12}
    data["name"] = "tapered beam, doublet lattice"
    return parse_case(data, base_dir=path.parent)


CASES = {name: (lambda n=name: load_case(BUILTIN / f"{n}.toml")) for name in _runnable_builtins()}
CASES["dlm_beam_wing"] = _dlm_beam_case


def test_every_producer_is_covered():
    """2-DOF and 3-DOF sections, strip, doublet-lattice beam and modal-data wings."""
    kinds = set()
    for make in CASES.values():
        case = make()
        if hasattr(case, "section"):
            kinds.add("3-DOF section" if case.section.flap else "2-DOF section")
        elif case.structure.method == "modal":
            kinds.add("modal-data wing")
        else:
            kinds.add(f"{case.aero.model} beam wing")
    assert kinds == {
        "2-DOF section",
        "3-DOF section",
        "strip beam wing",
        "dlm beam wing",
        "modal-data wing",
    }


@pytest.mark.parametrize("name", sorted(CASES))
def test_three_solvers_agree(name):
    case = CASES[name]()
    speeds = {}
    for method in METHODS:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", AeroflutterWarning)
            result = run_case(case, method=method).result
        assert result.critical is not None, f"{name}: {method} found no flutter"
        speeds[method] = result.critical.speed
    reference = speeds["pk"]
    for speed in speeds.values():
        assert abs(speed - reference) <= AGREEMENT * reference, (name, speeds)


def test_viscous_damping_is_for_pk_only(fung_system):
    """The k and determinant methods divide out the harmonic motion with artificial
    structural damping; a viscous B term has no place there, so they refuse it, while
    p-k solves it (and B > 0 raises the flutter speed)."""
    damped = GeneralizedSystem(
        mass=fung_system.mass,
        damping=0.02 * np.sqrt(fung_system.mass * fung_system.stiffness),
        stiffness=fung_system.stiffness,
        aero=fung_system.aero,
        reference_semi_chord=fung_system.reference_semi_chord,
        density=fung_system.density,
        dof_labels=fung_system.dof_labels,
    )
    for method in ("k", "determinant"):
        with pytest.raises(ValueError, match="viscous damping"):
            solve(damped, np.linspace(0.05, 1.0, 100), method=method)
    speeds = np.linspace(50.0, 400.0, 141)
    free = solve(fung_system, speeds, method="pk").critical
    viscous = solve(damped, speeds, method="pk").critical
    assert free is not None and viscous is not None
    assert viscous.speed > free.speed


def test_negative_structural_damping_is_refused(fung_system):
    """g < 0 makes the structure unstable without air: no method can give a flutter speed."""
    with pytest.raises(ValueError, match=r"structural_damping must be in \[0, 1\]"):
        GeneralizedSystem(
            mass=fung_system.mass,
            damping=fung_system.damping,
            stiffness=fung_system.stiffness,
            aero=fung_system.aero,
            reference_semi_chord=fung_system.reference_semi_chord,
            density=fung_system.density,
            structural_damping=-0.03,
        )


# Sections near divergence where the p-k equation has a third root family: the bending
# branch turns into a real root, while an oscillatory family born beside it flutters.
# Nastran's semantics (mode j = j-th root by frequency) follow only two families; the
# onsets on the third (k-method and determinant: 7.181986 and 4.733233) were missed by
# p-k, which reported 7.314 and 5.322, until the missed families were added.
THIRD_FAMILY = [
    ((0.355473, 0.428522, 0.287872, 132.4816, 0.349203, 1.871910), 7.181986),
    ((0.438005, 0.414289, 0.227811, 96.43028, 0.540415, 1.729434), 4.733233),
]


@pytest.mark.parametrize(("parameters", "speed"), THIRD_FAMILY)
def test_pk_finds_onsets_on_a_family_no_mode_follows(parameters, speed):
    from aeroflutter.aero.section_model import typical_section_system
    from aeroflutter.structure.section import TypicalSection

    system = typical_section_system(TypicalSection(1.0, *parameters))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AeroflutterWarning)
        k = solve(system, np.geomspace(0.01, 2.0, 500), method="k").critical
        det = solve(system, np.geomspace(0.01, 2.0, 500), method="determinant").critical
        for grid in (np.linspace(1.0, 12.0, 100), np.linspace(2.0, 9.0, 30)):
            pk = solve(system, grid, method="pk")
            assert pk.critical is not None
            assert abs(pk.critical.speed - k.speed) <= 1e-6 * k.speed
            assert any("root family" in w for w in pk.warnings)
    assert abs(k.speed - speed) <= 1e-5 * speed and abs(det.speed - speed) <= 1e-5 * speed
