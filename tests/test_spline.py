"""Splines (infinite-plate, beam) and the modal-data reader."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from aeroflutter.aero.spline import beam_surface, plate_spline
from aeroflutter.cases.modal_data import read_modal_data
from aeroflutter.errors import CaseError

AGARD = (
    Path(__file__).resolve().parents[1] / "src" / "aeroflutter" / "cases" / "builtin" / "agard445"
)
EXACT = 1e-9  # linear reproduction and interpolation are exact up to round-off


def test_plate_spline_interpolates_and_reproduces_planes():
    rng = np.random.default_rng(0)
    s = rng.uniform(0.0, 2.0, size=(30, 2))
    g, gx = plate_spline(s, s)
    assert np.abs(g - np.eye(30)).max() < EXACT
    a = rng.uniform(0.0, 2.0, size=(10, 2))
    z = 0.3 - 1.2 * s[:, 0] + 0.7 * s[:, 1]
    g, gx = plate_spline(s, a)
    assert np.abs(g @ z - (0.3 - 1.2 * a[:, 0] + 0.7 * a[:, 1])).max() < EXACT
    assert np.abs(gx @ z + 1.2).max() < EXACT


def test_plate_spline_slope_matches_finite_difference():
    rng = np.random.default_rng(1)
    s = rng.uniform(0.0, 1.0, size=(25, 2))
    z = np.sin(3 * s[:, 0]) * np.cos(2 * s[:, 1])
    p = np.array([[0.4, 0.5], [0.7, 0.2]])
    h = 1e-6
    g_plus, _ = plate_spline(s, p + [h, 0.0])
    g_minus, _ = plate_spline(s, p - [h, 0.0])
    _, gx = plate_spline(s, p)
    assert np.abs(gx @ z - (g_plus - g_minus) @ z / (2 * h)).max() < 1e-6


def test_beam_surface_rigid_chords():
    w = np.array([[0.0, 0.1]])
    theta = np.array([[0.02, 0.02]])
    z, slope = beam_surface(w, theta, np.array([0.5, 0.5]), np.array([1.0, 0.0]))
    assert np.allclose(z, [[-0.01, 0.11]]) and np.allclose(slope, -0.02)


def test_agard_modal_data():
    data = read_modal_data(AGARD / "modes.csv", AGARD / "mode_shapes.csv")
    assert data.deflection.shape == (4, 121) and data.points.shape == (121, 2)
    assert np.allclose(data.frequency_hz, [9.5592, 38.165, 48.3482, 91.5448])
    assert np.allclose(data.generalized_mass, 175.1268)
    two = read_modal_data(AGARD / "modes.csv", AGARD / "mode_shapes.csv", modes=2)
    assert two.deflection.shape == (2, 121)


def test_modal_data_errors(tmp_path):
    bad = tmp_path / "modes.csv"
    bad.write_text("mode,frequency_hz\n1,9.5\n")
    with pytest.raises(CaseError, match="generalized_mass"):
        read_modal_data(bad, AGARD / "mode_shapes.csv")
    with pytest.raises(CaseError, match="not found"):
        read_modal_data(tmp_path / "none.csv", AGARD / "mode_shapes.csv")
    with pytest.raises(CaseError, match="asked for 9"):
        read_modal_data(AGARD / "modes.csv", AGARD / "mode_shapes.csv", modes=9)
