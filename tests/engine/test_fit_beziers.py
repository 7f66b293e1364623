"""The twelve cubic Béziers (issue 2): fit converges in every mode and finds the best elastica.

"Best" is checked against an exhaustive multi-start search: the same local
solver started from every point of a grid over the shape space (k, s0, ℓ),
taking the smallest objective found.  The default ``fit`` must be at least
as good (to a relative 1e-6 in F) as that search.  A subset of cases runs
here (GLOBAL_CASES); ``bench/global_check.py`` prints all 36.
"""

import numpy as np
import pytest

from freecad_elastica.engine import Elastica, fit
from freecad_elastica.engine.examples import BEZIERS, bezier_points
from freecad_elastica.engine.continuous.elliptic import quarter_period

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


def as_good(f_fit, f_search, length):
    """fit's F within a relative 1e-6 of the search's (an absolute floor of R4 ~ 1e-10).

    The floor 1e-20·L³ is far below the smallest F of the twelve Béziers
    (~4e-16·L³, nearly-straight-arc), so it never decides a case.  The
    relative 1e-6 is close to what rounding allows on nearly straight input:
    there the distances are ~1e-6·L, so curves that agree to 1e-11·L (e.g.
    one shape reached as (k, s0, ℓ) and as (k, 2K − s0, −ℓ)) already differ
    by ~1e-6 in F (nearly-straight, ends: +9e-7 in bench/global_check.py).
    """
    return f_fit <= f_search * (1 + 1e-6) + 1e-20 * length ** 3


#: how many of the best grid solutions get the geometric stage
N_FINISHED = 5


def exhaustive_objective(pts, mode):
    """Smallest objective over a multi-start of the local solver from every grid shape.

    Every one of the 81 grid starts gets a full local solve (400
    evaluations) of the reduced problem; the best ``N_FINISHED`` of them then
    get the same geometric stage as the default fit
    (``continuous.fit.finish_start``), and each is scored by the same
    measure as fit's result (``_choose``: F with every sample paired with
    its foot point, the §4 arc-length weights, in the input's units), so the
    two objectives — and R4 = sqrt(2F/L³) — are the same definition.
    """
    import importlib
    cf = importlib.import_module("freecad_elastica.engine.continuous.fit")
    from freecad_elastica.engine.guard import entered
    # the engine's internals, run as fit runs them: inside the engine, where a wild trial
    # shape is the objective's to judge (a user's Elastica(...) would refuse s0 = 6e17)
    with entered():
        return _exhaustive(cf, pts, mode)


def _exhaustive(cf, pts, mode):
    problem, _ = cf.make_problem(pts, mode)
    red = problem.reduced()
    solved = []
    for q in _grid_shapes():
        out, _ = cf.reduced_solve(problem, q, max_eval=400, red=red)
        if np.isfinite(out.f) and red.elastica(out.x) is not None and out.violation <= 1e-8:
            solved.append((out.f, out.x))
    solved.sort(key=lambda item: item[0])
    best = np.inf
    for _, q in solved[:N_FINISHED]:
        finished = cf.finish_start(problem, red, q, 400)
        if finished is None:
            continue
        out, fp, curve, _ = finished
        scored = cf._choose(problem, pts, [(problem.to_user(curve), out, 0, fp.tau)], {}, None,
                            mode)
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


# The 81-start search takes 5–40 s a case, too slow for all 36 here: the tests keep a
# subset that covers each mode and the hard shapes (the nearly straight curve with ends
# and tangents held, a flat valley of condition ~1e11 in the seven parameters, which the
# intrinsic-chart polish of fit_chart resolves; the nearly straight free fit; C-asymmetric,
# whose three screened basins lie within 35% in F; the nearly circular arc).
# bench/global_check.py runs the same comparison on all twelve Béziers × three modes.
GLOBAL_CASES = [
    ("nearly-straight", "ends+tangents"),
    ("nearly-straight", "free"),
    ("C-asymmetric", "free"),
    ("C-deep", "ends"),
    ("S-asymmetric", "free"),
    ("two-inflections", "ends+tangents"),
    ("loop-free-hook", "ends"),
    ("nearly-circular", "ends"),
    ("spiral-like", "ends+tangents"),
]


@pytest.mark.parametrize("name,mode", GLOBAL_CASES)
def test_bezier_fit_is_global(name, mode):
    pts = bezier_points(name, 60)
    best = fit(pts, **MODES[mode])
    searched = exhaustive_objective(pts, mode)
    # ``objective`` is F with each sample paired with its foot point (in mm³)
    assert as_good(best.objective, searched, best.length), (best.objective, searched)
