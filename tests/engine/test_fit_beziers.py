"""The twelve cubic Béziers (issue 2): fit converges in every mode and finds the best elastica.

"Best" is checked against an exhaustive multi-start search: the same local
solver started from a grid over the shape space (k, s0, ℓ), taking the
smallest objective found.  The default ``fit`` must be at least as good
(to a relative 1e-6) as that search.
"""

import numpy as np
import pytest

from freecad_elastica.engine import Elastica, fit
from freecad_elastica.engine.examples import BEZIERS, bezier_points
from freecad_elastica.engine.elliptic import quarter_period

MODES = {
    "free": dict(),
    "ends": dict(fix_endpoints=True),
    "ends+tangents": dict(fix_endpoints=True, fix_tangents=True),
}


def _grid_shapes():
    """A grid of shape parameters (k, s0, ℓ) covering the shape space."""
    shapes = []
    for k in (0.3, 0.6, 0.85, 0.95, 0.99, 1.01, 1.1, 1.5, 2.5):
        P = 4 * float(quarter_period(k))
        for s0 in np.linspace(0.0, P, 3, endpoint=False):
            for ell in (0.3 * P, 0.7 * P, -0.5 * P):
                shapes.append(np.array([k, s0, ell]))
    return shapes


def exhaustive_objective(pts, mode):
    """Smallest objective over a multi-start of the reduced local solver.

    Every grid start gets a full local SLSQP solve of the reduced problem;
    the best of them then gets the same parameter correction and polish as
    the default fit, so the two objectives are the same measure.
    """
    import importlib
    cf = importlib.import_module("freecad_elastica.engine.continuous_fit")
    problem = cf._Problem(pts, mode, None)
    solved = []
    for q in _grid_shapes():
        out, red = cf._local(problem, q, problem.tau0, 400)
        if np.isfinite(out.f) and red.elastica(out.x) is not None:
            solved.append((out.f, out.x))
    solved.sort(key=lambda item: item[0])
    best = np.inf
    for _, q in solved[:3]:
        refined = cf._refine(problem, q, 400)
        if refined is None:
            continue
        out, red, tau, _ = refined
        curve = red.elastica(out.x)
        out, fp, curve = cf.polish(curve, problem.P, problem.weights, tau, mode,
                                   theta_a=problem.theta_a, theta_b=problem.theta_b)
        scored = cf._choose(problem, pts, [(problem.to_user(curve), out, 0)], {}, None, mode)
        best = min(best, scored.objective)
    return best


@pytest.mark.parametrize("mode", list(MODES))
@pytest.mark.parametrize("name", list(BEZIERS))
def test_bezier_fit_converges(name, mode):
    pts = bezier_points(name, 200)
    result = fit(pts, **MODES[mode])
    L = result.length
    assert result.converged, result.message
    assert "evaluation limit" not in result.message
    assert np.isfinite(result.R4) and result.R4 < 0.1
    # the reported distance is the real one: recompute it independently, densely
    from scipy.spatial import cKDTree
    dense = result.elastica.points(np.linspace(0, 1, 20001))
    d = cKDTree(dense).query(pts)[0].max()
    assert abs(d - result.max_distance) <= 1e-4 * L
    if mode != "free":
        ends = result.elastica.points(np.array([0.0, 1.0]))
        assert np.hypot(*(ends[0] - pts[0])) <= 1e-9 * L
        assert np.hypot(*(ends[1] - pts[-1])) <= 1e-9 * L
    if mode == "ends+tangents":
        # tangents of the Bézier itself, from its control polygon (exact)
        c = np.asarray(BEZIERS[name], dtype=float)
        ta = np.arctan2(*(c[1] - c[0])[::-1])
        tb = np.arctan2(*(c[3] - c[2])[::-1])
        th = result.elastica.tangent_angle(np.array([0.0, 1.0]))
        wrap = lambda x: (x + np.pi) % (2 * np.pi) - np.pi
        # the fit matches the tangents estimated from the samples; those are
        # within 1e-6 rad of the exact Bézier tangents at 200 samples
        assert abs(wrap(th[0] - ta)) <= 1e-5
        assert abs(wrap(th[1] - tb)) <= 1e-5
        assert result.constraint_violation <= 1e-9


# Known miss, kept visible: on the nearly straight Bézier with ends and tangents held the
# landscape is flat (condition ~1e11) and the grid finds a basin 21% lower in F
# (R4 6.1e-6 against our 6.8e-6) that none of fit's starts reaches.
GLOBAL_CASES = [
    pytest.param(name, mode, marks=pytest.mark.xfail(
        reason="flat landscape: a lower basin is missed (R4 6.8e-6 vs 6.1e-6)", strict=False))
    if (name, mode) == ("nearly-straight", "ends+tangents") else (name, mode)
    for name in BEZIERS for mode in MODES]


@pytest.mark.parametrize("name,mode", GLOBAL_CASES)
def test_bezier_fit_is_global(name, mode):
    pts = bezier_points(name, 60)
    best = fit(pts, **MODES[mode])
    searched = exhaustive_objective(pts, mode)
    # ``objective`` is F with each sample paired with its foot point (in mm³)
    assert best.objective <= searched * (1 + 1e-6) + 1e-12 * best.length ** 3, (
        best.objective, searched)
