"""Corners: detection (piecewise/corners.py) and corners as G0 joins (piecewise/corner_chain.py).

Detection is checked against corners known by construction (legs of lines and
arcs meeting at given angles; glyph outlines, whose corners are read off the
Bézier control polygons) at several sampling densities and with noise, and on
smooth curves, tight bends included, where it must find none.  The fits are
checked on their geometry: distances of the input to the pieces and back,
point gaps and tangent jumps at the joins.
"""

import math

import numpy as np
import pytest

from freecad_elastica.engine.errors import ElasticaError
from freecad_elastica.engine.examples_piecewise import (circle_points, closed_points, fig10_points,
                                                        rounded_box_points, stadium_points)
from freecad_elastica.engine.piecewise import corners, fit_piecewise
from tests.engine.glyph_cases import arcs_polygon, glyph, near, two_sided

pytest.importorskip("matplotlib")

# a "D": a straight of 100 and a half circle of radius 50, two right-angle corners
D_LEGS = [(100.0, 0.0, math.pi / 2), (math.pi * 50.0, 1 / 50.0, math.pi / 2)]
# a box of 100 × 60 with two corners rounded (radius 25, not corners) and two sharp
BOX_LEGS = [(75.0, 0.0, 0.0), (12.5 * math.pi, 1 / 25.0, 0.0), (35.0, 0.0, math.pi / 2),
            (75.0, 0.0, 0.0), (12.5 * math.pi, 1 / 25.0, 0.0), (35.0, 0.0, math.pi / 2)]
# an open curve: two arcs of opposite bending meeting at 90°, then at 40°
ARCS_LEGS = [(60.0, 1 / 40.0, math.pi / 2), (60.0, -1 / 30.0, math.radians(40.0)),
             (50.0, 1 / 60.0, 0.0)]


# ----------------------------------------------------------------------------- detection

@pytest.mark.parametrize("legs,closed", [(D_LEGS, True), (BOX_LEGS, True), (ARCS_LEGS, False)])
@pytest.mark.parametrize("n", [150, 400, 1200])
def test_detection_finds_the_known_corners(legs, closed, n):
    # a corner between two samples may go to either: within one sample
    pts, truth = arcs_polygon(legs, n, closed=closed)
    found = corners.detect(pts, closed)
    assert near(found, truth, n - 1 if closed else 10 ** 9, slack=1), (found, truth)


@pytest.mark.parametrize("legs,closed", [(D_LEGS, True), (BOX_LEGS, True), (ARCS_LEGS, False)])
@pytest.mark.parametrize("n,noise", [(200, 0.2), (400, 0.3), (800, 0.4), (800, 0.1)])
def test_detection_with_noise(legs, closed, n, noise):
    # noise given in sample spacings: σ = 0.4 h is visible noise on the samples
    h = sum(L for L, _, _ in legs) / (n - 1)
    pts, truth = arcs_polygon(legs, n, noise=noise * h, seed=n, closed=closed)
    found = corners.detect(pts, closed)
    assert near(found, truth, n - 1 if closed else 10 ** 9, slack=2), (found, truth)


@pytest.mark.parametrize("density", [300 / 355, 600 / 355, 1200 / 355])
@pytest.mark.parametrize("char", ["S", "A", "R", "B", "8"])
def test_detection_on_glyph_contours(char, density):
    for pts, truth in glyph(char, density):
        found = corners.detect(pts, True)
        assert near(found, truth, len(pts) - 1, slack=1), (char, found, truth)


def test_detection_far_from_the_origin_with_many_samples():
    # the line fits work in coordinates relative to each sample: no precision lost to size
    pts, truth = arcs_polygon(D_LEGS, 200_000)
    assert corners.detect(pts + 1e6, True) == truth


@pytest.mark.parametrize("make,closed", [(fig10_points, False), (closed_points, True),
                                         (stadium_points, True), (rounded_box_points, True),
                                         (circle_points, True)])
@pytest.mark.parametrize("n", [200, 400, 1600])
def test_no_corner_on_smooth_curves(make, closed, n):
    assert corners.detect(make(n), closed) == []


@pytest.mark.parametrize("n", [200, 800])
def test_no_corner_on_smooth_curves_with_noise(n):
    pts = closed_points(n)
    h = float(np.median(np.hypot(*np.diff(pts, axis=0).T)))
    noisy = pts + np.random.default_rng(n).normal(0.0, 0.4 * h, pts.shape)
    noisy[-1] = noisy[0]
    assert corners.detect(noisy, True) == []


@pytest.mark.parametrize("radius,n", [(8.0, 300), (5.0, 600), (3.0, 1200)])
def test_tight_bends_resolved_by_the_samples_are_not_corners(radius, n):
    # right-angle bends of radius ≳ the window w (6 spacings here)
    pts = rounded_box_points(n, radius=radius)
    assert radius >= corners.window(pts)
    assert corners.detect(pts, True) == []


def test_a_hairpin_is_not_a_corner():
    # an open U-turn of radius 4 between two straights: 180° of smooth turning
    pts, truth = arcs_polygon([(60.0, 0.0, 0.0), (4.0 * math.pi, 0.25, 0.0), (60.0, 0.0, 0.0)],
                              600, closed=False)
    assert truth == [] and corners.detect(pts, False) == []


def test_a_bend_far_below_the_window_is_a_corner():
    # the documented limit: a radius-1 fillet seen through a 7 mm window is a corner
    pts = rounded_box_points(300, radius=1.0)
    assert corners.window(pts) > 5.0
    assert len(corners.detect(pts, True)) == 4


# ----------------------------------------------------------------------------- fits

def end_gaps(res):
    """(point gap, |tangent jump| in degrees, kind, |curvature jump|) at every join, from the
    pieces' ends."""
    out, m = [], len(res.elastica)
    for i in range(m if res.closed else m - 1):
        a, b = res.elastica[i], res.elastica[(i + 1) % m]
        gap = float(np.hypot(*(np.asarray(a.points([1.0]))[0] - np.asarray(b.points([0.0]))[0])))
        jump = math.remainder(float(a.tangent_angle(1.0)[0]) - float(b.tangent_angle(0.0)[0]),
                              2 * math.pi)
        dk = abs(float(a.curvature(1.0)[0]) - float(b.curvature(0.0)[0]))
        out.append((gap, abs(math.degrees(jump)), res.table.rows[i]["end_join"], dk))
    return out


def check_chain(res, pts, truth, continuity="G1", slack=1, free=()):
    """Converged within the tolerance (measured here), corners at ``truth``, a point-continuous
    join at each, the asked continuity elsewhere; the tangent jumps at corners (except at the
    given corners ``free``, where the curve is smooth)."""
    n = len(pts) - 1 if res.closed else 10 ** 9
    assert res.converged, res.message
    assert near(res.corners, truth, n, slack), (res.corners, truth)
    assert two_sided(res, pts) <= res.tolerance * 1.001
    joins = end_gaps(res)
    ends = [res.table.rows[i]["end_join"] for i in range(len(res))]
    assert ends.count("corner") == len(truth)
    at = [int(np.argmin(np.hypot(*(pts - np.asarray(res.elastica[i].points([1.0]))[0]).T)))
          for i in range(len(joins))]
    for (gap, jump, kind, dk), where in zip(joins, at):
        assert gap < 1e-6, joins
        if kind == "corner":
            assert where in free or jump > 20.0, joins   # the tangent is free: the corner is kept
        elif continuity != "G0":
            assert jump < 1e-4, joins          # G1 / G2 inside a span
            assert continuity != "G2" or dk < 1e-6, joins
    # each corner join sits at its corner: the sample, or the vertex within a step of it
    step = float(np.max(np.hypot(*np.diff(pts, axis=0).T)))
    for i, kind in enumerate(ends):
        if kind == "corner":
            end = np.asarray(res.elastica[i].points([1.0]))[0]
            assert float(np.min(np.hypot(*(pts[res.corners] - end).T))) <= step
    if not res.closed:
        assert ends[-1] == "end"


def test_two_arcs_at_a_right_angle():
    pts, truth = arcs_polygon([(60.0, 1 / 40.0, math.pi / 2), (60.0, -1 / 30.0, 0.0)], 200,
                              closed=False)
    res = fit_piecewise(pts, 0.5, continuity="G1")
    check_chain(res, pts, truth)
    # the corner lies between samples 99 and 100: the join is the true corner, not a sample
    corner = np.array([40.0 * math.sin(1.5), 40.0 - 40.0 * math.cos(1.5)])
    assert float(np.hypot(*(np.asarray(res.elastica[0].points([1.0]))[0] - corner))) < 0.05
    assert len(res) == 2            # one arc a side
    # the held ends of the open curve are the input's ends
    assert np.allclose(np.asarray(res.elastica[0].points([0.0]))[0], pts[0], atol=1e-9)
    assert np.allclose(np.asarray(res.elastica[-1].points([1.0]))[0], pts[-1], atol=1e-9)


def test_free_ends_keep_the_corner_held():
    # hold_ends=False frees the open curve's ends, never a corner's point
    pts, truth = arcs_polygon([(40.0, 1 / 40.0, math.pi / 2), (40.0, -1 / 30.0, 0.0)], 120,
                              closed=False)
    res = fit_piecewise(pts, 0.5, continuity="G1", hold_ends=False, corners=np.array(truth))
    check_chain(res, pts, truth, slack=0)
    assert not res.hold_ends


@pytest.mark.parametrize("continuity", ["G1", "G2"])
def test_closed_d_shape(continuity):
    pts, truth = arcs_polygon(D_LEGS, 200)
    res = fit_piecewise(pts, 0.5, continuity=continuity)
    assert res.closed
    check_chain(res, pts, truth, continuity)
    assert res.to_dict()["corners"] == res.corners
    assert "end_join" in res.table.to_csv().splitlines()[0]


def test_teardrop_one_corner_one_span():
    # two tangents from an apex to a circle of radius 20: the loop's only corner (120° turn)
    # is the seam, and the one span runs from it round to it
    r = 20.0
    legs = [(r * math.sqrt(3), 0.0, 0.0), (r * 4 * math.pi / 3, 1 / r, 0.0),
            (r * math.sqrt(3), 0.0, 2 * math.pi / 3)]
    pts, truth = arcs_polygon(legs, 200)
    res = fit_piecewise(pts, 0.3, continuity="G1")
    check_chain(res, pts, truth, slack=0)
    assert res.corners == [0] and res.joins[-1]["kind"] == "corner"


def test_glyph_s_outer_contour():
    (pts, truth), = [c for c in glyph("S", 300 / 355)]
    res = fit_piecewise(pts, 1.0, continuity="G1")
    check_chain(res, pts, truth)
    assert res.corners == truth


def test_given_corners_are_used():
    # the D's two corners and one on its smooth arc: a G0 join there, on that sample
    pts, truth = arcs_polygon(D_LEGS, 200)
    given = [truth[1], 150, 0]
    res = fit_piecewise(pts, 0.5, continuity="G1", corners=given)
    assert res.corners == sorted(given)
    check_chain(res, pts, sorted(given), free=(150,), slack=0)
    # where the curve is smooth the lines before and after do not meet: the sample is the join
    assert any(np.allclose(np.asarray(p.points([1.0]))[0], pts[150], atol=1e-9)
               for p in res.elastica)


def test_corner_indices_are_the_callers_with_repeated_points():
    pts, truth = arcs_polygon(D_LEGS, 120)
    doubled = np.insert(pts, 10, pts[10], axis=0)     # a repeated sample before the corner
    res = fit_piecewise(doubled, 1.0, continuity="G0")
    assert res.corners == [0, truth[1] + 1]
    assert np.allclose(doubled[res.corners[1]], pts[truth[1]])


def test_corners_false_fits_without_corners():
    # G0 can pass a corner without being told: the chain has no corner joins and no column
    pts, _ = arcs_polygon(D_LEGS, 120)
    res = fit_piecewise(pts, 1.0, continuity="G0", corners=False)
    assert res.corners == [] and "end_join" not in res.table.columns
    assert all("kind" not in j for j in res.joins)
    assert two_sided(res, pts) <= 1.001
    assert fit_piecewise(pts, 1.0, continuity="G0", corners=[]).corners == []


def test_smooth_inputs_take_the_old_path():
    # nothing detected: fit_piecewise runs exactly as with corners=False
    assert corners.detect(fig10_points(), False) == []
    assert corners.detect(closed_points(), True) == []


@pytest.mark.parametrize("bad", [True, "3", 1.5, [1.5], ["a"], [[1, 2]], [True], [10 ** 6],
                                 [-500], 3])
def test_bad_corners_are_refused(bad):
    pts, _ = arcs_polygon(D_LEGS, 120)
    with pytest.raises(ElasticaError, match="corners"):
        fit_piecewise(pts, 1.0, corners=bad)


def test_discrete_model_takes_no_corners():
    pts, _ = arcs_polygon(D_LEGS, 120)
    with pytest.raises(ElasticaError, match="corners"):
        fit_piecewise(pts, 1.0, model="discrete", corners=[3])
