"""Piecewise fit (issue 5): known chain recovered, tolerance met, joins continuous, closed curves.

Every check here is computed from the fitted curves' own evaluation
(``Elastica.points``/``tangent_angle``/``curvature``) and from the input
samples, by dense sampling and brute-force nearest points, never from the
distances or residuals the piecewise code reports.
"""

import math

import numpy as np
import pytest

from freecad_elastica.engine.examples_piecewise import (
    chain_points, closed_points, fig10_points, three_elastica_chain)
from freecad_elastica.engine.piecewise import fit_piecewise

DENSE = 4000


def dense_polyline(curves, n=DENSE):
    return np.concatenate([np.asarray(c.points(np.linspace(0.0, 1.0, n))) for c in curves])


def point_to_polyline(query, poly):
    """Exact distance of each query point to the polyline, by brute force over segments."""
    a, b = poly[:-1], poly[1:]
    e = b - a
    ee = np.einsum("ij,ij->i", e, e)
    out = np.empty(len(query))
    for k, q in enumerate(query):
        u = np.clip(np.einsum("ij,ij->i", q - a, e) / np.maximum(ee, 1e-300), 0.0, 1.0)
        out[k] = np.min(np.hypot(*(a + u[:, None] * e - q).T))
    return out


def length_of(pts):
    return float(np.hypot(*np.diff(pts, axis=0).T).sum())


def assert_joins(curves, closed, L, g2=False):
    m = len(curves)
    for i in range(m if closed else m - 1):
        a, b = curves[i], curves[(i + 1) % m]
        pa = np.asarray(a.points(np.array([1.0])))[0]
        pb = np.asarray(b.points(np.array([0.0])))[0]
        assert np.hypot(*(pa - pb)) <= 1e-9 * L, "point gap at join %d" % i
        d = float(a.tangent_angle(1.0)[0]) - float(b.tangent_angle(0.0)[0])
        assert abs(math.remainder(d, 2 * math.pi)) <= 1e-9, "tangent jump at join %d" % i
        if g2:
            ka, kb = float(a.curvature(1.0)[0]), float(b.curvature(0.0)[0])
            assert abs(ka - kb) * L <= 1e-9 * max(1.0, abs(ka) * L), "curvature jump at %d" % i


def assert_within(curves, pts, tol):
    """Two-sided: input points to the chain and chain samples to the input polyline."""
    poly = dense_polyline(curves)
    sub = pts[:: max(1, len(pts) // 400)]
    sag = 1e-6 * tol
    assert np.max(point_to_polyline(sub, poly)) <= tol * (1 + 1e-6) + sag
    back = poly[:: max(1, len(poly) // 600)]
    assert np.max(point_to_polyline(back, pts)) <= tol * (1 + 1e-6) + sag


@pytest.fixture(scope="module")
def known_chain_fit():
    # free ends: held end tangents would be estimates from the samples (~1e-4 rad
    # here), which alone keeps the fit ~1e-6·L off; the joins are what is tested
    chain = three_elastica_chain()
    pts = chain_points(chain, 100)
    L = length_of(pts)
    return chain, pts, L, fit_piecewise(pts, 1e-3 * L, continuity="G1", hold_ends=False)


def test_known_g1_chain_gives_exactly_three_pieces(known_chain_fit):
    chain, pts, L, res = known_chain_fit
    assert len(res.segments) == 3
    assert res.converged, res.message


def test_known_g1_chain_recovered_to_1e_6_L(known_chain_fit):
    chain, pts, L, res = known_chain_fit
    fitted = [seg.elastica for seg in res.segments]
    truth = dense_polyline(chain, 3000)
    got = dense_polyline(fitted, 3000)
    # every point of the true chain is near the fitted chain and back
    assert np.max(point_to_polyline(truth[::25], got)) <= 1e-6 * L
    assert np.max(point_to_polyline(got[::25], truth)) <= 1e-6 * L
    # the joins found are the true ones
    for i in range(2):
        true_join = np.asarray(chain[i].points(np.array([1.0])))[0]
        found = np.asarray(fitted[i].points(np.array([1.0])))[0]
        assert np.hypot(*(true_join - found)) <= 1e-6 * L


@pytest.mark.parametrize("tol", [3.0, 0.5])
def test_fig10_sweep_tolerance_joins_and_count(tol):
    pts = fig10_points(400)
    L = length_of(pts)
    res = fit_piecewise(pts, tol, continuity="G1")
    curves = [seg.elastica for seg in res.segments]
    assert res.converged, res.message
    assert_within(curves, pts, tol)
    assert_joins(curves, False, L)
    assert res.bisection_segments is not None
    assert len(curves) <= res.bisection_segments
    # held ends: the input's first and last points
    assert np.hypot(*(np.asarray(curves[0].points(np.array([0.0])))[0] - pts[0])) <= 1e-9 * L
    assert np.hypot(*(np.asarray(curves[-1].points(np.array([1.0])))[0] - pts[-1])) <= 1e-9 * L


@pytest.mark.parametrize("tol", [2.0, 1.0])
def test_fig10_g2_curvature_continuous(tol):
    # at 2 mm the G2 joint fit from the first segmentation once stopped in a poor
    # local minimum and splitting went on to 7 pieces (bisection: 4)
    pts = fig10_points(400)
    L = length_of(pts)
    res = fit_piecewise(pts, tol, continuity="G2")
    curves = [seg.elastica for seg in res.segments]
    assert res.converged, res.message
    assert_within(curves, pts, tol)
    assert_joins(curves, False, L, g2=True)
    assert len(curves) <= res.bisection_segments


def test_fig10_g0_points_shared():
    pts = fig10_points(300)
    L = length_of(pts)
    res = fit_piecewise(pts, 1.0, continuity="G0")
    curves = [seg.elastica for seg in res.segments]
    assert res.converged, res.message
    assert_within(curves, pts, 1.0)
    assert len(curves) <= res.bisection_segments  # (held end tangents once cost a piece here)
    for end, t in ((pts[0], 0.0), (pts[-1], 1.0)):  # end points held, to 1e-9
        p = np.asarray(curves[0 if t == 0.0 else -1].points(np.array([t])))[0]
        assert np.hypot(*(p - end)) <= 1e-9 * L
    for a, b in zip(curves, curves[1:]):
        gap = np.asarray(a.points(np.array([1.0])))[0] - np.asarray(b.points(np.array([0.0])))[0]
        assert np.hypot(*gap) <= 1e-9 * L


@pytest.mark.parametrize("continuity", ["G1", "G2"])
def test_closed_curve_last_join_as_smooth(continuity):
    pts = closed_points(400)
    L = length_of(pts)
    res = fit_piecewise(pts, 0.5, continuity=continuity)
    curves = [seg.elastica for seg in res.segments]
    assert res.closed
    assert res.converged, res.message
    assert len(curves) >= 2
    assert_within(curves, pts, 0.5)
    assert_joins(curves, True, L, g2=continuity == "G2")
    assert len(curves) <= res.bisection_segments


def test_free_ends_still_within_tolerance():
    pts = fig10_points(300)
    res = fit_piecewise(pts, 1.0, hold_ends=False)
    curves = [seg.elastica for seg in res.segments]
    assert res.converged, res.message
    assert_within(curves, pts, 1.0)


def test_chart_inverse_matches_a_general_inverse():
    # the block inverse of the midpoint chart's derivative against numpy's LU inverse,
    # on the known chain's pieces and a circular arc (k fixed: a masked parameter)
    from freecad_elastica.engine import CircularArc
    from freecad_elastica.engine.piecewise import chart, pieces

    curves = list(three_elastica_chain())
    curves.append(CircularArc.through((1.0, -2.0), 0.3, 1.0 / 30.0, 40.0))
    for curve in curves:
        _, D = chart.to_chart(curve, pieces.free_mask(curve))
        inv = chart.inverse(D)
        assert np.allclose(inv, np.linalg.inv(D), rtol=1e-10, atol=1e-12)
        assert np.allclose(inv @ D, np.eye(7), atol=1e-12)


def test_chart_round_trip_evaluates_once_and_keeps_every_bit(monkeypatch):
    # from_chart's three pieces (base, turned, placed) and to_chart's Jacobians share one
    # Jacobi evaluation at t = 1/2; the numbers equal those of fresh, unshared pieces
    from freecad_elastica.engine.continuous import elastica as elastica_module
    from freecad_elastica.engine.piecewise import chart, pieces

    calls = []
    real = elastica_module.evaluate
    monkeypatch.setattr(elastica_module, "evaluate",
                        lambda *a, **k: calls.append(1) or real(*a, **k))
    for curve in three_elastica_chain():
        mask = pieces.free_mask(curve)
        y, _ = chart.to_chart(curve, mask)
        calls.clear()
        piece = chart.from_chart(curve, y)
        y2, D2 = chart.to_chart(piece, mask)
        assert len(calls) == 1
        fresh = pieces.rebuild(curve, pieces.params_of(piece))   # nothing cached
        y3, D3 = chart.to_chart(fresh, mask)
        assert np.array_equal(y2, y3) and np.array_equal(D2, D3)
        assert np.allclose(y2, y, rtol=0, atol=1e-12)


def two_arcs(n):
    """n samples, even in arc length, of an arc of radius 40 (ccw) then one of radius 30 (cw),
    joined G1 at (40, 40) after arc length 20π."""
    l1, l2 = 40 * math.pi / 2, 30 * math.pi / 2
    s = np.linspace(0.0, l1 + l2, n)
    a1 = -math.pi / 2 + s / 40
    a2 = math.pi - (s - l1) / 30
    first = s <= l1
    x = np.where(first, 40 * np.cos(a1), 70 + 30 * np.cos(a2))
    y = np.where(first, 40 + 40 * np.sin(a1), 40 + 30 * np.sin(a2))
    return np.column_stack([x, y]), l1 + l2


@pytest.mark.parametrize("n", [60, 120])
def test_two_arcs_sparsely_sampled_give_two_pieces(n):
    # the cheap span verdict alone once rejected the second arc here and the chain
    # came out as 6 pieces that missed the tolerance: rejections are now confirmed
    pts, L = two_arcs(n)
    res = fit_piecewise(pts, 0.05)
    curves = [seg.elastica for seg in res.segments]
    assert len(curves) == 2
    assert res.converged, res.message
    assert_within(curves, pts, 0.05)
    assert_joins(curves, False, L)
    join = np.asarray(curves[0].points(np.array([1.0])))[0]
    assert np.hypot(*(join - (40.0, 40.0))) <= L / (n - 1)  # within one sample of the true join
    for c, radius in zip(curves, (40.0, 30.0)):
        kap = np.abs(np.asarray(c.curvature(np.linspace(0.0, 1.0, 201))))
        assert np.max(np.abs(kap * radius - 1.0)) < 0.05
