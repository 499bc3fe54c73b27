"""Strip-theory wings (thesis chapters 3 and 4).

Closed forms: for the uniform cantilever the assumed-mode integrals have closed values
(``int f_w^2 dy = l/4`` for a bending shape scaled to 1 at the tip, ``int sin^2 = l/2``)
or are integrated here independently with ``scipy.integrate.quad``.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from scipy.integrate import quad

from aeroflutter.aero.section_model import typical_section_system
from aeroflutter.aero.strip import StripOptions, strip_system
from aeroflutter.aero.theodorsen import section_aero_k2, theodorsen_exact
from aeroflutter.cases.loader import parse_case
from aeroflutter.errors import AeroflutterWarning
from aeroflutter.flutter import solve
from aeroflutter.pipeline import run_case
from aeroflutter.structure import (
    WingProperties,
    fe_modes,
    lumped_mass_modes,
    select_modes,
    uniform_cantilever_modes,
)
from aeroflutter.structure.analytic import cantilever_bending_roots, cantilever_bending_shape
from aeroflutter.structure.modes import Modes
from aeroflutter.structure.section import TypicalSection
from aeroflutter.studies.references import nastran_pk
from aeroflutter.studies.thesis_wings import (
    ASPECT_RATIOS,
    THICKNESS_RATIOS,
    beam_case_data,
    nine_wing_case_data,
)

# Twist is interpolated linearly between nodes (exact for the linear torsion element);
# for the analytic sine on 200 intervals its error is at most h^2/8 max|theta''| relative:
NODES = 201
LINEAR_TWIST_TOL = (SPAN_H := 3.0 / (NODES - 1)) ** 2 / 8 * (np.pi / (2 * 3.0)) ** 2
SAME_SYSTEM_TOL = 1e-8  # identical equations solved by the same solver
K_PK_TOL = 0.01  # issue 4: k and p-k within 1 % for each wing
EB_TIMOSHENKO_TOL = 0.005  # issue 4: for these slender beams
LUMPED_TOL = 0.03  # issue 4: concentrated masses (10 segments) within 3 %

SPAN, CHORD, MASS, INERTIA = 3.0, 0.9, 24.3, 1.64
RHO = 1.225


def uniform_wing(**kw):
    return WingProperties.uniform(
        semi_span=SPAN,
        chord=CHORD,
        mass_per_length=MASS,
        inertia_per_length=INERTIA,
        bending_stiffness=5.25e3,
        torsional_stiffness=2.2e3,
        **kw,
    )


def test_generalized_aero_equals_closed_form_integrals():
    wing = uniform_wing(elastic_axis=-0.2)
    modes = select_modes(uniform_cantilever_modes(wing, nodes=NODES), 1, 1)
    system = strip_system(wing, modes, density=RHO, options=StripOptions(reference_semi_chord=0.45))
    k = np.array([0.05, 0.4, 1.2])
    Q = system.aero_matrices(k)
    gamma = cantilever_bending_roots(1)

    def f_w(y):
        phi = cantilever_bending_shape(gamma, np.atleast_1d(y / SPAN))[0][0]
        tip = cantilever_bending_shape(gamma, np.array([1.0]))[0][0, 0]
        return phi / tip

    def f_t(y):
        return np.sin(0.5 * np.pi * y / SPAN)

    ww = quad(lambda y: f_w(y)[0] ** 2, 0, SPAN, epsabs=1e-12)[0]
    wt = quad(lambda y: f_w(y)[0] * f_t(y), 0, SPAN, epsabs=1e-12)[0]
    tt = quad(lambda y: f_t(y) ** 2, 0, SPAN, epsabs=1e-12)[0]
    assert abs(ww - SPAN / 4) < 1e-9 and abs(tt - SPAN / 2) < 1e-9
    b = CHORD / 2
    A = section_aero_k2(k, -0.2, theodorsen_exact(k))  # b = b_ref: k(y) = k
    expected = (
        2
        * np.pi
        * np.stack(
            [
                np.stack([A[:, 0, 0] * ww, -b * A[:, 0, 1] * wt], axis=1),
                np.stack([-b * A[:, 1, 0] * wt, b * b * A[:, 1, 1] * tt], axis=1),
            ],
            axis=1,
        )
    )
    assert np.abs(Q - expected).max() < LINEAR_TWIST_TOL * np.abs(expected).max()
    bending_only = np.abs(Q[:, 0, 0] - expected[:, 0, 0]).max()  # cubic Hermite: much better
    assert bending_only < 1e-9 * np.abs(expected[:, 0, 0]).max()
    assert abs(system.mass[0, 0] - MASS * SPAN / 4) < 1e-6 * MASS * SPAN
    assert abs(system.mass[1, 1] - INERTIA * SPAN / 2) < 1e-6 * INERTIA * SPAN


def test_rigid_strip_wing_is_the_typical_section():
    """A wing whose modes are a rigid plunge and a rigid pitch is l typical sections."""
    x_alpha, a = 0.15, -0.3
    wing = uniform_wing(elastic_axis=a, cg_offset=x_alpha)
    y = np.linspace(0.0, SPAN, 11)
    shapes = np.zeros((2, y.size, 6))
    shapes[0, :, 2] = 1.0  # plunge up
    shapes[1, :, 4] = 1.0  # pitch nose up
    w_h, w_a = 6.0, 30.0
    modes = Modes("rigid", y, np.array([w_h, w_a]), shapes, np.ones(2), np.eye(2, 4))
    wing_sys = strip_system(
        wing,
        modes,
        density=RHO,
        options=StripOptions(reference_semi_chord=CHORD / 2, structural_mass="strips"),
    )
    b = CHORD / 2
    section = TypicalSection(
        b, a, x_alpha, INERTIA / (MASS * b * b), MASS / (np.pi * RHO * b * b), w_h, w_a
    )
    k = np.linspace(0.02, 2.0, 400)
    u_wing = solve(wing_sys, k).critical.speed
    u_section = solve(typical_section_system(section, density=RHO), k).critical.speed
    assert abs(u_wing - u_section) < SAME_SYSTEM_TOL * u_section


def test_flutter_speed_converges_with_elements():
    """Successive differences fall as h^2: the linear torsion element sets the rate."""
    counts = np.array([8, 16, 32, 64])
    speeds = []
    for n in counts:
        data = beam_case_data("tapered", "euler-bernoulli")
        data["structure"]["elements"] = int(n)
        speeds.append(run_case(parse_case(data), method="k").result.critical.speed)
    diffs = np.abs(np.diff(speeds))
    rate = -np.polyfit(np.log(counts[1:]), np.log(diffs), 1)[0]
    assert abs(rate - 2.0) < 0.2
    assert diffs[-1] < 2e-4 * speeds[-1]


@pytest.mark.parametrize("ar", ASPECT_RATIOS)
@pytest.mark.parametrize("tr", THICKNESS_RATIOS)
def test_nine_wings_k_and_pk_agree(ar, tr):
    case = parse_case(nine_wing_case_data(ar, tr))
    u_k = run_case(case, method="k").result.critical.speed
    u_pk = run_case(case, method="pk").result.critical.speed
    assert abs(u_pk - u_k) <= K_PK_TOL * u_k


@pytest.mark.parametrize("beam", ["uniform", "tapered"])
def test_chapter4_strip_below_nastran_and_methods_agree(beam):
    speeds = {
        m: run_case(parse_case(beam_case_data(beam, m)), method="pk").result.critical.speed
        for m in ("euler-bernoulli", "timoshenko", "lumped-mass")
    }
    eb = speeds["euler-bernoulli"]
    assert eb < nastran_pk(beam)["speed"]  # the thesis's conclusion: strip is conservative
    assert abs(speeds["timoshenko"] - eb) <= EB_TIMOSHENKO_TOL * eb
    assert abs(speeds["lumped-mass"] - eb) <= LUMPED_TOL * eb


def test_corrections_scale_only_the_circulatory_terms():
    """Q is affine in the lift-slope factor, and Prandtl-Glauert is the factor 1/beta."""
    wing = uniform_wing(elastic_axis=-0.1)
    modes = select_modes(uniform_cantilever_modes(wing, nodes=41), 1, 1)
    k = np.array([0.1, 0.6])

    def q(**options):
        return strip_system(
            wing, modes, density=RHO, mach=0.6, options=StripOptions(**options)
        ).aero_matrices(k)

    q05, q1, q15 = (q(lift_slope_factor=f) for f in (0.5, 1.0, 1.5))
    assert np.abs((q15 - q1) - (q1 - q05)).max() < 1e-12 * np.abs(q1).max()
    assert np.abs(q05 - q1).max() > 0.1 * np.abs(q1).max()
    beta = np.sqrt(1 - 0.6**2)
    assert np.abs(q(prandtl_glauert=True) - q(lift_slope_factor=1 / beta)).max() < 1e-12


def test_mass_coupling_added_by_strips_only_for_uncoupled_shapes():
    """Analytic modes leave S_y out (``mass_coupled`` False): the strip wing adds it.

    Its off-diagonal mass is then the thesis's strip integral (eq. 3.37), the one the
    "strips" route builds; FE and lumped-mass modes carry the coupling in their shapes.
    """
    wing = uniform_wing(elastic_axis=-0.2, cg_offset=0.2)
    with pytest.warns(AeroflutterWarning, match="CG offset"):
        analytic = select_modes(uniform_cantilever_modes(wing, nodes=41), 1, 1)
    assert not analytic.mass_coupled and not analytic.take([0]).mass_coupled
    assert fe_modes(wing, elements=10).mass_coupled
    assert lumped_mass_modes(wing, segments=5).mass_coupled

    def mass(modes, route="modes"):
        opts = StripOptions(structural_mass=route)
        return strip_system(wing, modes, density=RHO, options=opts).mass

    coupled = mass(analytic)
    assert coupled[0, 1] != 0.0 and coupled[0, 1] == coupled[1, 0]
    assert coupled[0, 1] == pytest.approx(mass(analytic, "strips")[0, 1], rel=1e-14)
    np.testing.assert_array_equal(np.diag(coupled), analytic.generalized_mass)
    as_coupled = mass(replace(analytic, mass_coupled=True))
    np.testing.assert_array_equal(as_coupled, np.diag(analytic.generalized_mass))
