"""``fit_piecewise(..., start=earlier)``: a chain refitted after a small edit (issue 15, 6).

A smooth normal bump of 0.5 % of the length (what moving one pole does;
0.2 % for G2) is applied to a Fig. 10-like curve and to a closed curve; the refit from
the earlier chain keeps its piece count, meets the tolerance (measured
here two-sided against the input polygon) and the asked continuity, and
makes no span fit at all (``single_fits`` 0: no segmentation search).  An
edit the old joins cannot follow falls back to the full search.
"""

import numpy as np
import pytest

from freecad_elastica.engine import Elastica, ElasticaError
from freecad_elastica.engine.examples_piecewise import bumped, closed_points, fig10_points
from freecad_elastica.engine.piecewise import fit_piecewise

from .test_piecewise import assert_joins, assert_within, length_of


# (curve, tolerance in mm, continuity, bump height / L); G2 holds curvature at the joins
# too, so the same joins follow a smaller edit (a 0.5 % bump there ends 2 % over the
# tolerance on these joins, and the full search runs: the last test's case)
CASES = {
    "fig10 G1": (lambda: fig10_points(600), 1.0, "G1", 0.005),
    "fig10 G2": (lambda: fig10_points(600), 1.0, "G2", 0.002),
    "closed G1": (lambda: closed_points(600), 0.5, "G1", 0.005),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_small_edit_refits_from_the_earlier_chain(name):
    make, tol, continuity, height = CASES[name]
    pts = make()
    earlier = fit_piecewise(pts, tol, continuity=continuity)
    moved = bumped(pts, 0.4, height)
    closed = earlier.closed
    if closed:
        moved[-1] = moved[0]
    res = fit_piecewise(moved, tol, continuity=continuity, start=earlier)
    assert res.converged, res.message
    assert res.single_fits == 0 and res.message.startswith("refitted from the start chain")
    assert len(res.segments) == len(earlier.segments)
    curves = [s.elastica for s in res.segments]
    assert_within(curves, moved, tol)
    assert_joins(curves, closed, length_of(moved), g2=continuity == "G2")


def test_an_edit_the_old_joins_cannot_follow_runs_the_search():
    pts = fig10_points(400)
    earlier = fit_piecewise(pts, 1.0, continuity="G1")
    moved = bumped(pts, 0.5, 0.08, width=0.03)      # a sharp 8 % bump between the old joins
    res = fit_piecewise(moved, 1.0, continuity="G1", start=earlier)
    assert res.converged, res.message
    assert res.single_fits > 0 and not res.message.startswith("refitted")
    assert_within([s.elastica for s in res.segments], moved, 1.0)


@pytest.mark.parametrize("start", [42, [], ["not a curve"]])
def test_a_bad_start_is_refused(start):
    with pytest.raises(ElasticaError, match="start must be"):
        fit_piecewise(fig10_points(200), 1.0, start=start)


def test_a_refit_from_the_start_chain_computes_no_search_inputs(monkeypatch):
    # the per-sample frames (600 local cubic fits) and the budget's piece estimate feed
    # only the search: a chain refitted from its start asks for the two end frames alone
    # (its held end tangents) and never for the estimate; a cold run asks for both
    from freecad_elastica.engine.piecewise import bounds, driver

    e = Elastica(0.7, 0.3, 1.1, 40.0, 0.2, 0.0, 0.0)
    pts = e.points(np.linspace(0.0, 1.0, 300))
    tol = 1e-3 * e.length
    frames, estimates = [], []
    real_frame, real_estimate = driver.local_frame, bounds.expected_pieces
    monkeypatch.setattr(driver, "local_frame",
                        lambda *a, **k: frames.append(a[2]) or real_frame(*a, **k))
    monkeypatch.setattr(bounds, "expected_pieces",
                        lambda *a, **k: estimates.append(1) or real_estimate(*a, **k))
    earlier = fit_piecewise(pts, tol, continuity="G1")
    assert len(frames) >= 2 * len(pts) - 2 and len(estimates) == 1
    frames.clear(), estimates.clear()
    moved = bumped(pts, 0.5, 2e-4)
    res = fit_piecewise(moved, tol, continuity="G1", start=earlier)
    assert res.single_fits == 0 and res.message.startswith("refitted from the start chain")
    assert frames == [0, len(pts) - 1] and estimates == []
    assert_within([s.elastica for s in res.segments], moved, tol)
