"""Discrete-elastica chains (model="discrete") made of continuous piecewise fits.

``discretize`` is called as ``fit_piecewise(model="discrete")`` will call it:
on the continuous chain of the same input.  Every check is computed here
from the polylines' vertices (``FitResult.points``, the N vertices, and
``DiscreteElastica.points``), from the continuous chain's own evaluation and
from the input samples, by brute force — never from the deviations, join
residuals or table numbers the code reports.
"""

import csv
import io
import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from freecad_elastica.engine.errors import ElasticaError
from freecad_elastica.engine.examples_piecewise import (
    chain_points, closed_points, three_elastica_chain)
from freecad_elastica.engine.piecewise import fit_piecewise
from freecad_elastica.engine.piecewise.discrete_chain import discretize

sys.path.insert(0, str(Path(__file__).parent))
from test_piecewise import point_to_polyline, two_arcs  # noqa: E402


def fit_both(pts, tol, continuity="G1"):
    cont = fit_piecewise(pts, tol, continuity=continuity, model="continuous")
    return cont, discretize(cont, pts, tolerance=tol, continuity=continuity)


@pytest.fixture(scope="module")
def arcs():
    pts, _ = two_arcs(60)
    return (pts, 0.05) + fit_both(pts, 0.05)


@pytest.fixture(scope="module")
def chain():
    pts = chain_points(three_elastica_chain(), 40)
    return (pts, 0.05) + fit_both(pts, 0.05)


@pytest.fixture(scope="module")
def loop():
    pts = closed_points(300)
    return (pts, 0.5) + fit_both(pts, 0.5)


def vertices(res):
    return [np.asarray(seg.points, dtype=float) for seg in res.segments]


def link_angles(g):
    """ψₙ of the links, read off the vertices (atan2), unwrapped."""
    d = np.diff(g, axis=0)
    return np.unwrap(np.arctan2(d[:, 1], d[:, 0]))


def vertex_tangents(theta0, g):
    """θ₀ … θ_{N−1} from θ₀ and the links alone, by (3.2): θₙ₊₁ = 2ψₙ − θₙ."""
    psi = link_angles(g)
    theta = [theta0 + 2 * math.pi * round((psi[0] - theta0) / (2 * math.pi))]
    for p in psi:
        theta.append(2 * p - theta[-1])
    return np.array(theta)


def vertex_curvature(g):
    """(2/h)·tan(Δψ/2) at the inner vertices: (3.3) with ψₙ − ψₙ₋₁ = (θₙ₊₁ − θₙ₋₁)/2."""
    h = np.hypot(*np.diff(g, axis=0).T).mean()
    return 2.0 / h * np.tan(0.5 * np.diff(link_angles(g)))


def brute_deviation(res, pts, closed):
    """Two-sided: input samples to the union of polylines, vertices to the input polyline."""
    polys = vertices(res)
    data = pts[:-1] if closed else pts
    poly_in = np.vstack([data, data[:1]]) if closed else data
    to_chain = np.min([point_to_polyline(data, g) for g in polys], axis=0)
    back = [point_to_polyline(g, poly_in) for g in polys]
    return float(max(to_chain.max(), max(b.max() for b in back))), to_chain, back


def check_chain(pts, tol, cont, res, closed, g1=True):
    assert res.model == "discrete"
    assert res.converged, res.message
    assert len(res.segments) == len(cont.segments)
    polys = vertices(res)
    for seg, g in zip(res.segments, polys):
        assert seg.elastica.kind == "discrete"
        # the polyline is the discrete elastica's: equal links h
        assert np.allclose(seg.elastica.points(len(g)), g, atol=1e-9, rtol=0)
        links = np.hypot(*np.diff(g, axis=0).T)
        assert np.ptp(links) <= 1e-9 * links.mean()
    worst, _, _ = brute_deviation(res, pts, closed)
    assert worst <= tol
    assert res.max_distance == pytest.approx(worst, rel=1e-6, abs=1e-9)
    # join vertices are the continuous chain's join points, shared to 1e-9
    m = len(polys)
    curves = [seg.elastica for seg in cont.segments]
    for i in range(m):
        start = np.asarray(curves[i].points(np.array([0.0])))[0]
        assert np.hypot(*(polys[i][0] - start)) <= 1e-9
    for i in range(m if closed else m - 1):
        assert np.hypot(*(polys[i][-1] - polys[(i + 1) % m][0])) <= 1e-9, "join %d" % i
    if not closed:
        end = np.asarray(curves[-1].points(np.array([1.0])))[0]
        assert np.hypot(*(polys[-1][-1] - end)) <= 1e-9
    if not g1:
        return
    # G1 convention: the vertex tangents θ₀, θ_{N−1} (3.20) equal the continuous join angles;
    # θ is carried along each polyline from θ₀ by the links alone (3.2)
    for i, (seg, g) in enumerate(zip(res.segments, polys)):
        theta = vertex_tangents(float(seg.elastica.theta(len(g))[0]), g)
        a0 = float(curves[i].tangent_angle(0.0)[0])
        a1 = float(curves[(i + 1) % m].tangent_angle(0.0)[0]) if (closed or i + 1 < m) \
            else float(curves[-1].tangent_angle(1.0)[0])
        assert abs(math.remainder(theta[0] - a0, 2 * math.pi)) <= 1e-9, "start of %d" % i
        assert abs(math.remainder(theta[-1] - a1, 2 * math.pi)) <= 1e-9, "end of %d" % i


def test_two_arcs_discrete_g1(arcs):
    pts, tol, cont, res = arcs
    check_chain(pts, tol, cont, res, closed=False)
    # two circular arcs: the pieces bend with the radii 40 and 30 (to the tolerance's order)
    for g, radius in zip(vertices(res), (40.0, 30.0)):
        kap = np.abs(vertex_curvature(g))
        assert np.max(np.abs(kap * radius - 1.0)) < 0.1


def test_three_elastica_chain_discrete_g1(chain):
    pts, tol, cont, res = chain
    assert len(res.segments) == 3
    check_chain(pts, tol, cont, res, closed=False)


def test_closed_curve_discrete_seam_shared(loop):
    pts, tol, cont, res = loop
    assert res.closed
    check_chain(pts, tol, cont, res, closed=True)
    polys = vertices(res)
    assert np.hypot(*(polys[-1][-1] - polys[0][0])) <= 1e-9  # the seam


def test_g0_shares_points_only(arcs):
    pts, tol, cont, _ = arcs
    res = discretize(cont, pts, tolerance=tol, continuity="G0")
    check_chain(pts, tol, cont, res, closed=False, g1=False)
    assert all(not seg.fix_tangents for seg in res.segments)


@pytest.mark.parametrize("name", ["arcs", "chain", "loop"])
def test_table_agrees_with_the_polylines(name, request):
    pts, tol, cont, res = request.getfixturevalue(name)
    rows = list(csv.DictReader(io.StringIO(res.table.to_csv())))
    data = json.loads(res.table.to_json())
    whole = json.loads(json.dumps(res.to_dict(), allow_nan=False))
    assert whole["model"] == "discrete" and whole["count"] == len(res.segments)
    assert len(rows) == len(data["rows"]) == len(res.segments)
    _, to_chain, back = brute_deviation(res, pts, res.closed)
    for i, (row, jrow, g) in enumerate(zip(rows, data["rows"], vertices(res))):
        el = res.segments[i].elastica
        assert int(row["index"]) == jrow["index"] == i
        assert row["kind"] == jrow["kind"] == "discrete"
        assert int(row["N"]) == len(g)
        for col, value in (("start_x", g[0, 0]), ("start_y", g[0, 1]),
                           ("end_x", g[-1, 0]), ("end_y", g[-1, 1])):
            assert float(row[col]) == pytest.approx(value, abs=1e-9)
            assert jrow[col] == pytest.approx(value, abs=1e-9)
        assert float(row["length"]) == pytest.approx(np.hypot(*np.diff(g, axis=0).T).sum(),
                                                     rel=1e-9)
        for name_ in ("x0", "y0", "h", "phi", "z", "q", "k"):
            assert float(row[name_]) == pytest.approx(getattr(el, name_), rel=1e-12, abs=1e-12)
        theta = vertex_tangents(float(row["start_angle"]), g)
        assert float(row["end_angle"]) == pytest.approx(theta[-1], abs=1e-9)
        assert float(row["start_angle_deg"]) == pytest.approx(math.degrees(theta[0]), abs=1e-7)
        kap = vertex_curvature(g)
        assert float(row["max_curvature"]) == pytest.approx(np.max(np.abs(kap)), rel=1e-6)
        assert float(row["min_bend_radius"]) == pytest.approx(1 / np.max(np.abs(kap)), rel=1e-6)
        sig = kap[np.abs(kap) * float(row["length"]) > 1e-9]
        assert row["inflection"] == ("yes" if np.any(sig[1:] * sig[:-1] < 0) else "no")
        # the row's deviation is at least its vertices' distance to the input, and within tol
        assert back[i].max() <= float(row["max_deviation"]) + 1e-12
        assert float(row["max_deviation"]) <= tol


def test_tolerance_misses_are_reported_by_piece(arcs):
    pts, _, cont, _ = arcs
    tight = 0.01  # below what the continuous joins allow the discrete pieces
    res = discretize(cont, pts, tolerance=tight, continuity="G1")
    _, to_chain, back = brute_deviation(res, pts, False)
    near = np.argmin([point_to_polyline(pts, g) for g in vertices(res)], axis=0)
    missing = [i for i in range(len(res.segments))
               if max(to_chain[near == i].max(initial=0.0), back[i].max()) > tight]
    assert missing, "the test needs a tolerance some piece misses"
    assert not res.converged
    assert res.failed_pieces == missing
    for i in missing:
        assert "piece %d misses tolerance" % i in res.message


def test_g2_and_bad_arguments_are_refused(arcs):
    pts, tol, cont, _ = arcs
    with pytest.raises(ElasticaError, match="G2.*curvature"):
        discretize(cont, pts, tolerance=tol, continuity="G2")
    for bad in (0.0, -1.0, float("nan"), "x"):
        with pytest.raises(ElasticaError, match="tolerance"):
            discretize(cont, pts, tolerance=bad, continuity="G1")
    with pytest.raises(ElasticaError, match="continuity"):
        discretize(cont, pts, tolerance=tol, continuity="G3")
    with pytest.raises(ElasticaError):
        discretize(cont, [[0.0, 0.0], [float("nan"), 1.0]], tolerance=tol, continuity="G1")


def test_fit_piecewise_model_discrete_is_the_discretized_chain(arcs):
    # the public entry point: fit_piecewise(model="discrete") runs the continuous chain
    # and discretizes it; the same input gives the same pieces as the two-step call
    pts, tol, cont, _ = arcs
    res = fit_piecewise(pts, tol, continuity="G1", model="discrete")
    assert res.model == "discrete"
    assert len(res.segments) == len(cont.segments)
    check_chain(pts, tol, cont, res, closed=False)
    with pytest.raises(ElasticaError, match="G2"):
        fit_piecewise(pts, tol, continuity="G2", model="discrete")
