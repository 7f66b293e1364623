"""fit_discrete: exact recovery of discrete elastica, the shared FitResult, constraints, Béziers."""

import json
import math

import numpy as np
import pytest

from freecad_elastica.engine import DiscreteElastica, fit_discrete
from freecad_elastica.engine.discrete import resample_equal_chords
from freecad_elastica.engine.errors import ElasticaError
from freecad_elastica.engine.examples import bezier_points, example_names
from freecad_elastica.engine.results import FitResult

SHAPES = {
    "lemniscate-like": dict(phi=0.6, z=1.3, q=0.4, k=0.6),
    "looping": dict(phi=-1.1, z=1.1, q=-0.3, k=0.95),
    "non-inflectional": dict(phi=2.0, z=0.9, q=0.2, k=1.4),
}


def exact(name, n, length=5.0):
    return DiscreteElastica(x0=1.0, y0=-0.5, h=length / (n - 1), **SHAPES[name])


@pytest.mark.parametrize("name", sorted(SHAPES))
@pytest.mark.parametrize("n", [20, 50, 200])
def test_exact_recovery(name, n):
    e = exact(name, n)
    pts = e.points(n)
    r = fit_discrete(pts)
    L = (n - 1) * e.h
    assert r.converged
    assert len(r.points) == n  # default N of an equal-link polyline: its own point count
    assert np.max(np.hypot(*(r.points - pts).T)) < 1e-8 * L
    # the fitted parameters regenerate the curve (compare curves, not parameter sets)
    assert np.max(np.hypot(*(r.elastica.points(n) - pts).T)) < 1e-8 * L
    assert r.elastica.h == pytest.approx(e.h, rel=1e-8)
    assert r.R4 < 1e-9
    assert r.gradient_norm < 1e-9  # ‖∇F‖ over the seven parameters at an exact fit


def test_exact_recovery_with_fixed_endpoints():
    e = exact("non-inflectional", 40)
    r = fit_discrete(e.points(40), fix_endpoints=True)
    assert np.max(np.hypot(*(r.points - e.points(40)).T)) < 1e-8 * 5.0
    assert r.constraint_residuals["start_point"] < 1e-12  # relative to the length
    assert r.constraint_residuals["end_point"] < 1e-12


def test_result_is_the_shared_fit_result():
    src = bezier_points("C-asymmetric", 80)
    r = fit_discrete(src, 41)
    assert isinstance(r, FitResult) and r.model == "discrete"
    assert isinstance(r.elastica, DiscreteElastica) and isinstance(r.start, DiscreteElastica)
    assert r.points.shape == (41, 2)
    links = np.hypot(*np.diff(r.points, axis=0).T)
    assert np.ptp(links) < 1e-12 * links.mean()  # a polyline of equal links
    assert set(r.residuals) == {"R1", "R2", "R3", "R4"}
    target, h_in = resample_equal_chords(src, 41)
    L = 40 * h_in  # Brander's L: the (resampled) input's length
    assert r.length == pytest.approx(L, rel=1e-12)
    assert np.max(np.abs(r.points - r.elastica.points(41))) < 1e-12  # the fitted polyline
    # F = h·Σ½|ζₙ − γₙ|² (4.1) and R4 = √(2F/L³), recomputed from the polylines
    F = h_in * 0.5 * np.sum(np.hypot(*(r.points - target).T) ** 2)
    assert r.objective == pytest.approx(F, rel=1e-12)
    assert r.R4 == pytest.approx(math.sqrt(2 * F / L ** 3), rel=1e-12)
    assert r.max_distance >= r.rms_distance > 0
    # distances: each input sample to its foot point on the fitted polyline (brute force)
    seg_a, seg_b = r.points[:-1], r.points[1:]
    foot = []
    for p in src:
        best = math.inf
        for a, b in zip(seg_a, seg_b):
            t = min(max(np.dot(p - a, b - a) / np.dot(b - a, b - a), 0.0), 1.0)
            best = min(best, math.hypot(*(a + t * (b - a) - p)))
        foot.append(best)
    assert r.max_distance == pytest.approx(max(foot), rel=1e-9, abs=1e-12)
    assert r.rms_distance == pytest.approx(math.sqrt(np.mean(np.square(foot))), rel=1e-9)
    json.dumps(r.to_dict())  # serializable
    assert r.constraint_violation == 0.0 and r.constraint_residuals == {}


def test_default_N_is_the_number_of_input_points():
    assert len(fit_discrete(bezier_points("S-steep", 37)).points) == 37


@pytest.mark.parametrize("name", example_names())
def test_twelve_beziers_free_and_fixed_endpoints(name):
    src = bezier_points(name, 60)
    L = np.hypot(*np.diff(src, axis=0).T).sum()
    free = fit_discrete(src)
    ends = fit_discrete(src, fix_endpoints=True)
    for r in (free, ends):
        assert r.converged, (name, r.message)
        assert np.all(np.isfinite(r.points)) and r.R4 < 0.05
    assert ends.constraint_residuals["start_point"] < 1e-12
    assert ends.constraint_residuals["end_point"] < 1e-12
    assert np.hypot(*(ends.points[-1] - src[-1])) < 1e-12 * L
    # a constraint can only cost: the free fit must not have stopped at a worse optimum
    assert free.R4 <= ends.R4 * (1 + 1e-6)
    # the free fit beats its own start (the initializer) by the L² measure
    assert free.R4 <= free.residuals["R4"] * (1 + 1e-9)


@pytest.mark.parametrize("name", ["C-deep", "S-symmetric", "nearly-straight", "nearly-circular"])
def test_beziers_with_fixed_endpoints_and_tangents(name):
    src = bezier_points(name, 60)
    L = np.hypot(*np.diff(src, axis=0).T).sum()
    ends = fit_discrete(src, fix_endpoints=True)
    both = fit_discrete(src, fix_endpoints=True, fix_tangents=True)
    assert both.converged, (name, both.message)
    assert both.constraint_residuals["start_point"] < 1e-12
    assert both.constraint_residuals["end_point"] < 1e-12
    assert np.hypot(*(both.points[0] - src[0])) < 1e-12 * L
    assert both.constraint_residuals["start_tangent"] < 1e-8
    assert both.constraint_residuals["end_tangent"] < 1e-8
    assert ends.R4 <= both.R4 * (1 + 1e-6)
    # the tangent at an end vertex is θ₀ (resp. θ_{N−1}), checked from the polyline too:
    # the end link turns away from it by half the first turn, (θ₁ − θ₀)/2
    th = both.elastica.theta(len(both.points))
    d = np.diff(both.points[:2], axis=0)[0]
    assert math.atan2(d[1], d[0]) == pytest.approx(
        math.remainder(0.5 * (th[0] + th[1]), 2 * math.pi), abs=1e-9)


def test_fixed_tangents_alone():
    src = bezier_points("spiral-like", 60)
    r = fit_discrete(src, fix_tangents=True)
    assert r.converged
    assert r.constraint_residuals["start_tangent"] < 1e-7
    assert r.constraint_residuals["end_tangent"] < 1e-7
    assert "start_point" not in r.constraint_residuals
    # given tangents are met instead of the estimated ones
    th = r.elastica.theta(len(r.points))
    g = fit_discrete(src, fix_tangents=True, tangents=(th[0] + 0.05, th[-1] - 0.05))
    th2 = g.elastica.theta(len(g.points))
    assert abs(th2[0] - th[0] - 0.05) < 1e-7 and abs(th2[-1] - th[-1] + 0.05) < 1e-7


def test_bad_input_raises():
    with pytest.raises(ElasticaError):
        fit_discrete([[0, 0], [1, 1], [2, 2]])
    for bad in (2, 3, 10.0, True):
        with pytest.raises(ElasticaError, match="N"):
            fit_discrete(bezier_points("C-deep", 30), N=bad)
    with pytest.raises(ElasticaError, match="closed"):
        a = np.linspace(0, 2 * math.pi, 50)
        fit_discrete(np.column_stack([np.cos(a), np.sin(a)]))


@pytest.mark.parametrize("kw", [{}, {"fix_endpoints": True},
                                {"fix_endpoints": True, "fix_tangents": True}])
def test_straight_line_is_fitted_exactly(kw):
    pts = np.column_stack([np.linspace(0, 10, 30), np.linspace(0, 5, 30)])
    r = fit_discrete(pts, **kw)
    assert r.converged and np.max(np.hypot(*(r.points - pts).T)) < 1e-10


def test_circular_arc_is_approached_by_large_k():
    a = np.linspace(0, 2, 40)
    pts = np.column_stack([3 * np.cos(a), 3 * np.sin(a)])  # equal links on a circle
    r = fit_discrete(pts)
    assert r.converged and r.elastica.k > 10 and r.R4 < 1e-7


def test_similarity_invariance():
    src = bezier_points("C-asymmetric", 50)
    c, s = math.cos(0.7), math.sin(0.7)
    moved = 250.0 * src @ np.array([[c, s], [-s, c]]) + np.array([1e4, -3e3])
    a, b = fit_discrete(src), fit_discrete(moved)
    assert b.R4 == pytest.approx(a.R4, rel=1e-6)
    assert b.elastica.k == pytest.approx(a.elastica.k, rel=1e-6)
    assert b.elastica.h == pytest.approx(250.0 * a.elastica.h, rel=1e-6)


def test_noisy_input_with_default_N_still_fits():
    rng = np.random.default_rng(0)
    src = bezier_points("S-asymmetric", 200) + rng.normal(scale=0.3, size=(200, 2))
    r = fit_discrete(src)  # 200 links would fold back on the noise: N is halved
    assert r.converged and len(r.points) < 200 and r.R4 < 0.01
    assert np.all(np.isfinite(r.points))
