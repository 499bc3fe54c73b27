"""Shared fixtures: the thesis's chapter-2 sections, and the chapter-4 beams on the
doublet lattice (solved once per session, read by several tests)."""

from __future__ import annotations

import numpy as np
import pytest

from aeroflutter.aero.section_model import typical_section_system
from aeroflutter.structure.section import FlapParameters, TypicalSection

FUNG_DENSITY = 0.002378  # slug/ft^3, thesis section 2.8.1


def fung_section() -> TypicalSection:
    """Thesis section 2.8.1 (Fung): b = 30 ft, mu = 40, r^2 = 0.6222, w_h^2 = 0.775, w_a^2 = 2.41.

    Units ft, slug, s.
    """
    return TypicalSection(30.0, 0.0, 0.0, 0.6222, 40.0, np.sqrt(0.775), np.sqrt(2.41))


def flap_section() -> TypicalSection:
    """Thesis section 2.8.2: a = -0.4, x_a = 0.2, c = 0.6, mu = 40, ... w_h/w_b = 0.2108."""
    flap = FlapParameters(
        hinge=0.6,
        flap_cg_offset=0.0125,
        flap_radius_of_gyration_sq=0.05,
        flap_mass_fraction=0.2,
        omega_flap=1.0 / 0.2108,
    )
    return TypicalSection(1.0, -0.4, 0.2, 0.25, 40.0, 1.0, 2.0, flap=flap)


@pytest.fixture
def fung_system():
    return typical_section_system(fung_section(), density=FUNG_DENSITY)


@pytest.fixture
def flap_system():
    return typical_section_system(flap_section())


def beam_on_lattice(beam: str, boxes: tuple[int, int]):
    """The p-k flutter onset of a chapter-4 beam (Euler-Bernoulli modes) on the doublet
    lattice of ``boxes`` (chordwise, spanwise)."""
    from aeroflutter.cases.loader import parse_case
    from aeroflutter.pipeline import run_case
    from aeroflutter.studies.thesis_wings import beam_case_data

    data = beam_case_data(beam, "euler-bernoulli")
    data["aero"] = {"model": "dlm", "chordwise_boxes": boxes[0], "spanwise_boxes": boxes[1]}
    return run_case(parse_case(data), method="pk").result.critical


@pytest.fixture(scope="session")
def lattice_beam():
    """:func:`beam_on_lattice`, each (beam, boxes) solved once per test session."""
    from functools import cache

    return cache(beam_on_lattice)
