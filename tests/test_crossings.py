"""Crossing classification on the sweep parameter, and zero damping within noise."""

from __future__ import annotations

import numpy as np

from aeroflutter.flutter.crossings import DAMPING_NOISE, find_crossings
from aeroflutter.flutter.result import Branch


def _branch(speed, damping, k=None):
    speed = np.asarray(speed, dtype=float)
    k = np.linspace(1.0, 0.5, speed.size) if k is None else np.asarray(k, dtype=float)
    return Branch("mode 1", speed, np.asarray(damping, dtype=float), speed * k, k)


def test_onset_read_along_the_sweep_even_where_speed_folds_back():
    """A k-method branch whose speed falls while 1/k grows: g rising is still an onset."""
    crossings = find_crossings([_branch([10.0, 9.8, 9.6, 9.4], [-0.2, -0.1, 0.1, 0.2])])
    (point,) = crossings.points
    assert point.kind == "onset"
    assert np.isclose(point.speed, 9.7)


def test_recovery_and_hump_follow_sweep_order():
    crossings = find_crossings([_branch([1, 2, 3, 4, 5], [-0.1, 0.1, 0.2, 0.1, -0.1])])
    kinds = [(p.kind, p.hump) for p in crossings.points]
    assert kinds == [("onset", True), ("recovery", False)]


def test_damping_at_noise_level_gives_no_crossing():
    """Negligible aerodynamics: g flickers around zero at round-off, no flutter is read."""
    g = 1e-3 * DAMPING_NOISE * np.array([1.0, -1.0, 1.0, -1.0, 0.0, 1.0])
    assert find_crossings([_branch(np.arange(1.0, 7.0), g)]).points == ()


def test_crossing_through_an_exact_zero_sample_is_kept_and_noted():
    crossings = find_crossings([_branch([1, 2, 3, 4], [-0.1, 0.0, 0.1, 0.2])])
    (point,) = crossings.points
    assert point.kind == "onset" and point.speed == 2.0
    assert any("zero within" in note for note in crossings.notes)


def test_unstable_from_the_start_is_noted():
    crossings = find_crossings([_branch([1, 2, 3], [0.1, 0.2, 0.3])])
    assert crossings.points == ()
    assert any("from the start of the sweep" in note for note in crossings.notes)


def test_zero_damping_at_the_end_of_the_sweep_is_noted_not_a_crossing():
    crossings = find_crossings([_branch([1, 2, 3, 4], [-0.2, -0.1, 0.0, 0.0])])
    assert crossings.points == ()
    assert any("end of the sweep" in note for note in crossings.notes)
