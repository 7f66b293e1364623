"""Degenerate but valid input gets its exact answer (issue 2, item 5).

A straight segment and a circular arc are elastica with λ = 0; the fit must
return them exactly (no division by zero, no NaN), in every end-condition
mode, also with repeated samples and uneven spacing.
"""

import numpy as np
import pytest

from freecad_elastica.engine import fit

MODES = [dict(), dict(fix_endpoints=True), dict(fix_tangents=True),
         dict(fix_endpoints=True, fix_tangents=True)]
IDS = ["free", "ends", "tangents", "ends+tangents"]


def _uneven(n, seed=3):
    t = np.sort(np.random.default_rng(seed).uniform(0, 1, n))
    return np.concatenate([[0.0], 0.5 * (t + np.linspace(0, 1, n)), [1.0]])


def segment_points(n=80):
    t = _uneven(n)
    a, b = np.array([3.0, -2.0]), np.array([53.0, 17.0])
    return a + t[:, None] * (b - a)


def arc_points(n=80, radius=40.0, start=0.3, sweep=2.1):
    t = _uneven(n)
    ang = start + sweep * t
    return np.column_stack([10 + radius * np.cos(ang), -5 + radius * np.sin(ang)])


def _exact_distance_to_line(pts, curve):
    """Distance of dense curve points to the segment's line (independent geometry)."""
    a, b = np.array([3.0, -2.0]), np.array([53.0, 17.0])
    d = (b - a) / np.hypot(*(b - a))
    c = curve.points(np.linspace(0, 1, 501)) - a
    return np.abs(c[:, 0] * d[1] - c[:, 1] * d[0]).max()


@pytest.mark.parametrize("mode", MODES, ids=IDS)
def test_straight_segment_is_exact(mode):
    pts = segment_points()
    r = fit(pts, **mode)
    L = r.length
    assert np.isfinite(r.elastica.params[:3]).all() or r.elastica.kind == "line"
    assert r.max_distance <= 1e-9 * L
    assert _exact_distance_to_line(pts, r.elastica) <= 1e-9 * L
    assert abs(r.elastica.length - np.hypot(50.0, 19.0)) <= 1e-8 * L
    assert np.abs(r.elastica.curvature(np.linspace(0, 1, 50))).max() <= 1e-8 / L
    assert r.converged


@pytest.mark.parametrize("mode", MODES, ids=IDS)
def test_circular_arc_is_exact(mode):
    pts = arc_points()
    r = fit(pts, **mode)
    L = r.length
    dense = r.elastica.points(np.linspace(0, 1, 501))
    radial = np.hypot(dense[:, 0] - 10, dense[:, 1] + 5) - 40.0
    assert np.abs(radial).max() <= 1e-8 * L
    assert r.max_distance <= 1e-8 * L
    assert abs(r.elastica.length - 40.0 * 2.1) <= 1e-7 * L
    kappa = r.elastica.curvature(np.linspace(0, 1, 50))
    assert np.abs(kappa - 1 / 40.0).max() <= 1e-6 / 40.0
    assert r.converged


def test_repeated_points_do_not_change_the_answer():
    pts = arc_points(60)  # 62 samples with the two ends
    doubled = np.repeat(pts, [1, 2, 1, 3] * 15 + [1, 1], axis=0)
    a, b = fit(pts), fit(doubled)
    tt = np.linspace(0, 1, 200)
    assert np.hypot(*(a.elastica.points(tt) - b.elastica.points(tt)).T).max() <= 1e-8 * a.length
