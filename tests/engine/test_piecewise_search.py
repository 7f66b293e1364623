"""The piecewise search's parts, each against an independent measurement.

* §5's plain bisection accepts a piece within the full tolerance (not the
  search's margin);
* the G2 curvature homotopy turns a G1 chain with curvature jumps into a
  chain continuous in curvature to 1e-9, measured from the curves;
* Lawson's reweighting lowers the largest distance of a near miss;
* the merge pass removes a join that one elastica does not need.
Distances are measured here by dense sampling, not taken from the fit.
"""

import numpy as np

from freecad_elastica.engine.continuous.elastica import Elastica
from freecad_elastica.engine.examples import bezier_points
from freecad_elastica.engine.examples_piecewise import fig10_points
from freecad_elastica.engine.inputs import chord_arclength
from freecad_elastica.engine.piecewise import fit_piecewise, refine, segmentation
from freecad_elastica.engine.piecewise.blade import BladeLimits
from freecad_elastica.engine.piecewise.driver import _lead_fit, _working_indices
from freecad_elastica.engine.piecewise.g2_homotopy import homotopy_g2
from freecad_elastica.engine.piecewise.geometry import local_frame
from freecad_elastica.engine.piecewise.joint_fit import Ends


def two_sided(curves, pts, n=4001):
    """Largest distance input -> dense chain and dense chain -> input polyline."""
    dense = np.concatenate([np.asarray(c.points(np.linspace(0, 1, n))) for c in curves])

    def to_poly(q, poly):
        a, e = poly[:-1], np.diff(poly, axis=0)
        ee = np.maximum(np.einsum("ij,ij->i", e, e), 1e-300)
        out = []
        for p in q:
            u = np.clip(np.einsum("ij,ij->i", p - a, e) / ee, 0, 1)
            out.append(np.min(np.hypot(*(a + u[:, None] * e - p).T)))
        return np.array(out)

    return max(np.max(to_poly(pts, dense)), np.max(to_poly(dense[::7], pts)))


def normalized(pts):
    s = chord_arclength(pts)
    L = float(s[-1])
    return (pts - pts.mean(axis=0)) / L, s / L, L


def span_fitter(P, s, tol_n, continuity="G1", margin=1.0, work_points=120):
    work = _working_indices(s, False, work_points)
    before = np.array([local_frame(P, s, int(i), False, side=-1) for i in work])
    after = np.array([local_frame(P, s, int(i), False, side=1) for i in work])
    fitter = segmentation.SpanFitter(P[work], s[work], (before[:, 0], after[:, 0]), closed=False,
                                     continuity=continuity, tolerance=tol_n, margin=margin,
                                     limits=BladeLimits(), single_fit=_lead_fit)
    fitter.jumps = np.abs(after[:, 1] - before[:, 1])
    return fitter, work


def test_plain_bisection_accepts_within_the_full_tolerance():
    # one Bézier whose single held-ends fit deviates d: at a tolerance of 1.25 d a
    # search judging at margin 0.55 rejects it, §5's bisection must not
    P, s, _ = normalized(bezier_points("C-asymmetric", 200))
    probe, _ = span_fitter(P, s, 1.0)
    d = probe(0, len(probe.pts) - 1).deviation
    fitter, work = span_fitter(P, s, 1.25 * d, margin=0.55)
    assert not fitter(0, len(work) - 1).ok
    halves = segmentation.bisect(fitter, s[work], 0, len(work) - 1, max_segments=10)
    assert len(halves) == 1
    assert two_sided([halves[0].elastica], P) <= 1.25 * d


def test_homotopy_makes_a_g1_chain_curvature_continuous():
    pts = fig10_points(400)
    res = fit_piecewise(pts, 4.0, continuity="G1", compare_bisection=False)
    assert len(res.segments) == 2
    P, _, L = normalized(pts)
    centre = pts.mean(axis=0)
    chain = []
    for seg in res.segments:
        d = seg.elastica.to_dict()
        d.update(S=d["S"] / L, x0=(d["x0"] - centre[0]) / L, y0=(d["y0"] - centre[1]) / L)
        chain.append(Elastica.from_dict(d))
    jump = abs(float(chain[0].curvature(1.0)[0]) - float(chain[1].curvature(0.0)[0]))
    assert jump > 1.0  # the G1 chain's curvature jumps (normalized units)
    a0, a1 = float(chain[0].tangent_angle(0.0)[0]), float(chain[1].tangent_angle(1.0)[0])
    ends = Ends(P[0].copy(), a0, P[-1].copy(), a1)
    out = homotopy_g2(chain, P, closed=False, ends=ends, limits=BladeLimits(), scale=4.0 / L)
    a, b = out.pieces
    pa, pb = np.asarray(a.points(np.array([1.0])))[0], np.asarray(b.points(np.array([0.0])))[0]
    assert np.hypot(*(pa - pb)) <= 1e-9
    assert abs(float(a.tangent_angle(1.0)[0]) - float(b.tangent_angle(0.0)[0])) <= 1e-9
    assert abs(float(a.curvature(1.0)[0]) - float(b.curvature(0.0)[0])) <= 1e-9
    # held ends stay held
    assert np.hypot(*(np.asarray(a.points(np.array([0.0])))[0] - P[0])) <= 1e-9
    assert abs(float(b.tangent_angle(1.0)[0]) - a1) <= 1e-9
    # and the chain still follows the curve: 4.6 mm measured (the G1 chain: 2.7 mm)
    assert two_sided(out.pieces, P) * L < 6.0


def test_lawson_reweighting_lowers_the_largest_distance(monkeypatch):
    # one piece with held end points and tangents (as inside a chain); the
    # reweighting is a fall-back kept only when it does better, so measure that it does
    P, s, _ = normalized(bezier_points("C-asymmetric", 200))
    fitter, work = span_fitter(P, s, 1.0)
    cands = [fitter(0, len(work) - 1)]
    ends = Ends(P[0].copy(), float(fitter.start_angles[0]), P[-1].copy(),
                float(fitter.end_angles[-1]))
    task = refine.Task(data_pts=P, work=work, closed=False, continuity="G1", ends=ends,
                       limits=BladeLimits(), tol=1e-12)
    monkeypatch.setattr(refine, "MINIMAX_REACH", 0.0)  # least squares only
    plain = refine.fit_chain(task, fitter, cands)[0]
    d_plain = two_sided(plain.pieces, P)
    monkeypatch.setattr(refine, "MINIMAX_REACH", 1.5)
    task.tol = 0.9 * d_plain  # a near miss for least squares
    weighted = refine.fit_chain(task, fitter, cands)[0]
    d_weighted = two_sided(weighted.pieces, P)
    assert d_weighted < 0.9 * d_plain  # 0.0028 -> 0.0020 (relative to the length) measured
    # the held ends are still held
    e = weighted.pieces[0]
    assert np.hypot(*(np.asarray(e.points(np.array([0.0])))[0] - P[0])) <= 1e-9
    assert abs(float(e.tangent_angle(1.0)[0]) - ends.end_angle) <= 1e-9


def test_merge_pass_removes_an_unneeded_join():
    # an exact elastica cut into two spans: the merged chain is one piece on the curve
    e = Elastica(0.8, 0.2, 1.4, 1.0, 0.3, 0.0, 0.0)
    pts = np.asarray(e.points(np.linspace(0, 1, 300)))
    P, s, _ = normalized(pts)
    tol_n = 1e-4
    fitter, work = span_fitter(P, s, tol_n)
    mid = len(work) // 2
    cands = [fitter(0, mid), fitter(mid, len(work) - 1)]
    P0, P1 = P[0].copy(), P[-1].copy()
    ends = Ends(P0, float(fitter.start_angles[0]), P1, float(fitter.end_angles[-1]))
    task = refine.Task(data_pts=P, work=work, closed=False, continuity="G1", ends=ends,
                       limits=BladeLimits(), tol=tol_n)
    found = refine.split_loop(task, fitter, cands, 10)
    assert found.converged and found.pieces == 2
    merged = refine.merge_pass(task, fitter, found)
    assert merged.pieces == 1
    assert two_sided(merged.outcome.pieces, P) <= tol_n
    assert np.hypot(*(np.asarray(merged.outcome.pieces[0].points(np.array([0.0])))[0] - P0)) \
        <= 1e-9
