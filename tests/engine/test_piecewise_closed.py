"""Closed loops of straights and circular arcs fitted piecewise, and strict JSON of their tables.

The stadium (two straights, two half circles, unevenly sampled) once left
its line-to-arc joins open (the straight pieces, k = 0, sat on the bound
k ≥ 0 of the joint fit) or crashed it.  Here every check is made on the
returned curves themselves: the deviation is measured both ways between
densely sampled pieces and the input polygon (the closing side included),
the joins from the pieces' own end points, tangent angles and curvatures.
"""

import json
import math

import numpy as np
import pytest

from freecad_elastica.engine.continuous.circular_arc import CircularArc
from freecad_elastica.engine.continuous.elastica import Elastica
from freecad_elastica.engine.examples_piecewise import (circle_points, rounded_box_points,
                                                         stadium_points)
from freecad_elastica.engine.piecewise import fit_piecewise
from freecad_elastica.engine.piecewise.table import SegmentTable, segment_row

TOL = 0.1
T = np.linspace(0.0, 1.0, 1501)


def point_polyline(p, poly):
    """Distance of each point of ``p`` to the polygon ``poly`` (its segments)."""
    a, b = poly[:-1], poly[1:]
    d = b - a
    dd = np.maximum(np.einsum("ij,ij->i", d, d), 1e-300)  # pieces meet: zero-length segments
    t = np.clip(np.einsum("pij,ij->pi", p[:, None, :] - a[None], d) / dd, 0.0, 1.0)
    foot = a[None] + t[..., None] * d[None]
    return np.min(np.hypot(*(p[:, None, :] - foot).transpose(2, 0, 1)), axis=1)


def two_sided_deviation(res, pts):
    poly_in = np.vstack([pts, pts[:1]])
    chain = np.vstack([np.asarray(s.elastica.points(T)) for s in res.segments])
    return max(float(np.max(point_polyline(pts, chain))),
               float(np.max(point_polyline(chain, poly_in))))


def join_errors(res):
    """Largest point gap, tangent angle jump (wrapped) and curvature jump over all joins, seam too."""
    gaps, angles, curv = [], [], []
    pieces = [s.elastica for s in res.segments]
    for a, b in zip(pieces, pieces[1:] + pieces[:1]):
        pa, pb = np.asarray(a.points(np.array([1.0])))[0], np.asarray(b.points(np.array([0.0])))[0]
        gaps.append(float(np.hypot(*(pa - pb))))
        angles.append(abs(math.remainder(float(a.tangent_angle(1.0)[0]) - float(b.tangent_angle(0.0)[0]),
                                         2.0 * math.pi)))
        curv.append(abs(float(a.curvature(1.0)[0]) - float(b.curvature(0.0)[0])))
    return max(gaps), max(angles), max(curv)


def check_chain(res, pts, continuity):
    assert res.closed and res.converged, res.message
    assert two_sided_deviation(res, pts[:-1]) <= TOL * (1 + 1e-9)
    gap, angle, curv = join_errors(res)
    assert gap <= 1e-9
    if continuity != "G0":
        assert angle <= 1e-9
    if continuity == "G2":
        assert curv <= 1e-9 * max(abs(float(s.elastica.curvature(0.5)[0])) for s in res.segments)
    # strict JSON, both the table and the whole result
    json.loads(res.table.to_json())
    json.loads(json.dumps(res.to_dict(), allow_nan=False))


@pytest.fixture(scope="module")
def stadium():
    return stadium_points(400)


@pytest.fixture(scope="module")
def stadium_g1(stadium):
    return fit_piecewise(stadium, TOL, continuity="G1")


def test_stadium_g1_within_tolerance_and_continuous(stadium, stadium_g1):
    check_chain(stadium_g1, stadium, "G1")
    # two straights and two half circles: at least four pieces, no more than a few
    assert 4 <= len(stadium_g1.segments) <= 8


def test_stadium_g2_with_transitions(stadium):
    # G2 cannot follow the curvature jumps 0 -> 1/R: short transition pieces carry them,
    # so there are more pieces than the four of G1, curvature continuous at every join
    res = fit_piecewise(stadium, TOL, continuity="G2")
    check_chain(res, stadium, "G2")
    assert len(res.segments) >= 8


def test_stadium_g0(stadium):
    res = fit_piecewise(stadium, TOL, continuity="G0")
    check_chain(res, stadium, "G0")


@pytest.mark.parametrize("continuity", ["G1", "G2"])
def test_circle_is_fitted_by_arcs_of_its_radius(continuity):
    pts = circle_points(300, radius=40.0)
    res = fit_piecewise(pts, TOL, continuity=continuity)
    check_chain(res, pts, continuity)
    for seg in res.segments:
        kap = np.asarray(seg.elastica.curvature(T))
        assert np.allclose(kap, 1.0 / 40.0, rtol=1e-3)


def test_rounded_box_with_straight_edges():
    pts = rounded_box_points(300)
    res = fit_piecewise(pts, TOL, continuity="G1")
    check_chain(res, pts, "G1")


def test_arc_rows_are_strict_json_with_kind():
    # a table of a line, an elastica and an arc, written without any fit
    arc = CircularArc.through((1.0, 0.0), 0.0, 0.05, 10.0)
    pieces = [Elastica.line((-5.0, 0.0), (1.0, 0.0)), Elastica(0.6, 0.2, 1.0, 5.0, 0.3, 1.0, 2.0),
              arc]
    rows = [segment_row(i, p, 0.05, False, 0.0, {}) for i, p in enumerate(pieces)]
    table = SegmentTable(rows)
    data = json.loads(table.to_json())  # allow_nan=False inside: raises on inf
    assert [r["kind"] for r in data["rows"]] == ["line", "elastica", "arc"]
    assert data["rows"][2]["k"] is None and data["rows"][0]["k"] == 0.0
    # the arc is read back from its row by kind (k null) and is the same curve
    back = Elastica.from_dict(data["rows"][2])
    assert isinstance(back, CircularArc)
    assert np.allclose(back.points(T), arc.points(T), atol=1e-12)
    assert "arc" in table.to_csv().splitlines()[3]


def test_stadium_table_rows_match_the_pieces(stadium_g1):
    data = json.loads(stadium_g1.table.to_json())
    whole = json.loads(json.dumps(stadium_g1.to_dict(), allow_nan=False))
    for row, seg, d in zip(data["rows"], stadium_g1.segments, whole["segments"]):
        e = seg.elastica
        assert row["kind"] == e.kind == d["elastica"]["kind"]
        back = Elastica.from_dict(d["elastica"])
        assert np.allclose(back.points(T), e.points(T), atol=1e-9)
        assert row["k"] is None if e.kind == "arc" else row["k"] == pytest.approx(e.k)
    assert any(r["kind"] == "arc" for r in data["rows"])


def test_split_loop_stops_when_splitting_does_not_help(monkeypatch):
    # a joint fit that always returns its start chain moved by 0.01 (relative to the
    # length, 25x the tolerance): no split can lower the deviation, so each split loop
    # (one per segmentation tried) must stop after STALL_ROUNDS fruitless splits and
    # the fit name the pieces, not go on to max_segments
    import freecad_elastica.engine.piecewise.refine as refine
    from freecad_elastica.engine.piecewise import pieces as pc
    from freecad_elastica.engine.piecewise.joint_fit import JointOutcome

    calls = []

    def shifted(templates, pts, **kw):
        calls.append(len(templates))
        moved = []
        for t in templates:
            p = pc.params_of(t)
            p[5] += 0.01
            moved.append(pc.rebuild(t, p))
        return JointOutcome(moved, 0.0, True, "stub", 0, 0.0)

    monkeypatch.setattr(refine, "joint_fit", shifted)
    pts = circle_points(120, radius=40.0)
    res = fit_piecewise(pts, TOL, continuity="G1", compare_bisection=False, max_segments=40)
    # the chain grows by one piece per round within a loop; a new loop starts smaller
    runs, run = [], [calls[0]]
    for n in calls[1:]:
        if n < run[-1]:
            runs.append(run)
            run = []
        run.append(n)
    runs.append(run)
    assert 1 <= len(runs) <= 1 + len(refine_margins())
    for run in runs:
        assert max(run) - min(run) == refine.STALL_ROUNDS
    assert max(calls) < 40
    # the chain reported is the best (first) one of a loop
    assert len(res.segments) in [min(run) for run in runs]
    assert not res.converged
    assert "splitting stopped" in res.message and "piece 0 misses tolerance" in res.message
    # the reported deviation is the shift itself, 0.01 of the circumference
    assert res.max_distance == pytest.approx(0.01 * 2 * math.pi * 40.0, rel=0.05)


def refine_margins():
    from freecad_elastica.engine.piecewise.driver import MARGINS
    return MARGINS["G1"]


def test_track_samples_lie_on_its_arcs_and_outer_tangents():
    # the two-radii track of bench/g2_jump_bench.py, checked against its construction:
    # every sample on one of the circles or on one of the two lines touching both
    from freecad_elastica.engine.examples_piecewise import track_points

    for seed in (0, 3):
        pts = track_points(800, distance=100.0, radii=(30.0, 18.0), seed=seed)
        assert np.array_equal(pts[0], pts[-1])
        c1, c2 = np.array([-50.0, 0.0]), np.array([50.0, 0.0])
        on_arc = np.minimum(np.abs(np.hypot(*(pts - c1).T) - 30.0),
                            np.abs(np.hypot(*(pts - c2).T) - 18.0))
        beta = np.arcsin(12.0 / 100.0)
        on_line = np.full(len(pts), np.inf)
        for sign in (1.0, -1.0):       # line n·x = r with n = (sin β, ±cos β) from each centre
            n = np.array([np.sin(beta), sign * np.cos(beta)])
            assert abs((c1 @ n + 30.0) - (c2 @ n + 18.0)) < 1e-12      # it touches both
            on_line = np.minimum(on_line, np.abs(pts @ n - (c1 @ n + 30.0)))
        assert np.all(np.minimum(on_arc, on_line) < 1e-9)
        assert np.sum(on_arc < 1e-9) > 0.4 * len(pts) and np.sum(on_line < 1e-9) > 0.3 * len(pts)
        # G1 and once round, counter-clockwise: chord directions turn by small steps to 2π
        d = np.diff(pts, axis=0)
        turn = np.diff(np.unwrap(np.arctan2(d[:, 1], d[:, 0])))
        assert np.all(np.abs(turn) < 0.05) and abs(turn.sum() - 2 * np.pi) < 0.05
