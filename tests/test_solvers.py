"""Solver conformance on synthetic systems: hump modes, crossings, contract rules."""

from __future__ import annotations

import numpy as np
import pytest

from aeroflutter.flutter import GeneralizedSystem, solve
from aeroflutter.flutter.tracking import track_branches

SPEED_TOL = 1e-4  # k and p-k solve the same neutral point exactly at g = 0 (refined roots)


def hump_system() -> GeneralizedSystem:
    """One DOF whose aerodynamic damping turns negative in a band of k around 0.3.

    ``Q(k) = -i k (0.05 - 0.15 exp(-((k - 0.3)/0.05)^2))``: Q_I/k < 0 (stabilising) except in
    the band, so with rising speed (falling k) the mode goes unstable and recovers.
    """

    def aero(k, mach):
        k = np.asarray(k, dtype=float)
        bump = 0.05 - 0.15 * np.exp(-(((k - 0.3) / 0.05) ** 2))
        return (-1j * k * bump)[:, None, None]

    return GeneralizedSystem(np.eye(1), np.zeros((1, 1)), np.eye(1) * 4.0, aero, 1.0, 1.0)


def test_hump_mode_reported_by_k_and_pk():
    sys = hump_system()
    results = {
        "k": solve(sys, np.linspace(0.05, 1.0, 400), method="k"),
        "pk": solve(sys, np.linspace(1.0, 40.0, 400), method="pk"),
    }
    for r in results.values():
        onsets = r.onsets
        recoveries = [p for p in r.flutter_points if p.kind == "recovery"]
        assert len(onsets) == 1 and len(recoveries) == 1
        assert onsets[0].hump
        assert onsets[0].speed < recoveries[0].speed
    assert abs(results["k"].critical.speed - results["pk"].critical.speed) < SPEED_TOL * 10


def test_no_flutter_gives_none_and_warning():
    def aero(k, mach):
        return (-1j * np.asarray(k, dtype=float))[:, None, None]  # pure damping

    sys = GeneralizedSystem(np.eye(1), np.zeros((1, 1)), np.eye(1), aero, 1.0, 1.0)
    for method, grid in (
        ("k", np.linspace(0.1, 1, 50)),
        ("pk", np.linspace(1, 5, 20)),
        ("determinant", np.linspace(0.1, 1, 50)),
    ):
        with pytest.warns(UserWarning, match="no flutter"):
            r = solve(sys, grid, method=method)
        assert r.critical is None
        assert any("no flutter" in w for w in r.warnings)


def test_crossing_frequencies_keep_their_branches():
    """Two uncoupled roots whose frequencies cross: continuity keeps each on its branch."""
    s = np.linspace(0.0, 1.0, 50)
    values = np.stack([1.0 + s, 2.0 - s], axis=1).astype(complex)
    vectors = np.tile(np.array([[1.0, 0.1], [0.1, 1.0]], dtype=complex), (50, 1, 1))
    order, poor = track_branches(values, vectors)
    assert np.all(order == [0, 1]) and poor.size == 0


def test_tracking_undoes_shuffled_roots():
    rng = np.random.default_rng(3)
    n_s, n = 60, 4
    base = np.linspace(1.0, 4.0, n)
    values = base[None, :] + 0.01 * np.arange(n_s)[:, None] + 0j
    vectors = np.tile(np.eye(n, dtype=complex), (n_s, 1, 1))
    perm = np.array([rng.permutation(n) for _ in range(n_s)])
    shuffled_v = np.take_along_axis(values, perm, axis=1)
    shuffled_vec = np.take_along_axis(vectors, perm[:, None, :], axis=2)
    order, _ = track_branches(shuffled_v, shuffled_vec)
    tracked = np.take_along_axis(shuffled_v, order, axis=1)
    first = np.take_along_axis(values[:1], perm[:1], axis=1)
    assert np.allclose(tracked - tracked[:1], values - values[:1] + 0 * first)


def test_system_rejects_bad_matrices():
    def aero(k, mach):
        return np.zeros((np.size(k), 2, 2), dtype=complex)

    with pytest.raises(ValueError, match="symmetric"):
        GeneralizedSystem(
            np.array([[1.0, 0.5], [0.0, 1.0]]), np.zeros((2, 2)), np.eye(2), aero, 1.0, 1.0
        )
    with pytest.raises(ValueError, match="positive definite"):
        GeneralizedSystem(-np.eye(2), np.zeros((2, 2)), np.eye(2), aero, 1.0, 1.0)
    with pytest.raises(ValueError, match="aero"):
        GeneralizedSystem(
            np.eye(2), np.zeros((2, 2)), np.eye(2), lambda k, m: np.zeros((1, 3, 3)), 1.0, 1.0
        )


def test_unknown_method_lists_valid_names(fung_system):
    with pytest.raises(ValueError, match="valid"):
        solve(fung_system, np.linspace(0.1, 1, 10), method="pkn")


def test_results_are_read_only(fung_system):
    r = solve(fung_system, np.linspace(0.05, 1.0, 50))
    with pytest.raises(ValueError):
        r.branches[0].damping[0] = 1.0


def test_closed_form_2x2_eigen_matches_lapack():
    from aeroflutter.flutter.kmethod import eig_2x2

    rng = np.random.default_rng(7)
    mats = rng.normal(size=(200, 2, 2)) + 1j * rng.normal(size=(200, 2, 2))
    mats[0] = np.diag([2.0, 5.0])  # diagonal
    mats[1] = 3.0 * np.eye(2)  # multiple of the identity
    values, vectors = eig_2x2(mats)
    residual = np.einsum("nij,njk->nik", mats, vectors) - vectors * values[:, None, :]
    assert np.abs(residual).max() < 1e-12 * np.abs(mats).max()
    assert np.allclose(np.linalg.norm(vectors, axis=1), 1.0)
    ref = np.sort_complex(np.linalg.eigvals(mats))
    assert np.abs(np.sort_complex(values) - ref).max() < 1e-12 * np.abs(mats).max()
