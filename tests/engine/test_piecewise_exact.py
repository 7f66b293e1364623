"""A known chain of elastica comes back as exactly its pieces (issue 15, deliverable 1).

Three elastica joined G1 (``three_elastica_chain``), 400 exact samples a
piece, free ends.  The fitted chain is compared with the true one by an
independent measure: every point of a dense sampling of the truth is
projected onto the fitted pieces by bounded scalar minimization (SciPy),
and back; the joins are compared with the true join points.  Before the
joint fit paired free end samples with the chain's ends and went on with
Levenberg–Marquardt where its Gauss–Newton stalled, the same run came
back 6e-4·L off at tolerance 1e-3·L (the last piece ran past the last
sample) and 1e-9·L off at 1e-4·L.
"""

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from freecad_elastica.engine.examples_piecewise import chain_points, three_elastica_chain
from freecad_elastica.engine.piecewise import fit_piecewise


def _distance_to(piece, p, dense=2001):
    """Distance of point p to the curve piece(t), t in [0, 1]: nearest dense sample, then
    a bounded scalar minimization of |γ(t) − p|² around it."""
    t = np.linspace(0.0, 1.0, dense)
    d2 = np.sum((piece.points(t) - p) ** 2, axis=1)
    i = int(np.argmin(d2))
    lo, hi = t[max(i - 1, 0)], t[min(i + 1, dense - 1)]
    f = lambda s: float(np.sum((piece.points(np.array([s]))[0] - p) ** 2))
    out = minimize_scalar(f, bounds=(lo, hi), method="bounded", options={"xatol": 1e-15})
    return float(np.sqrt(min(out.fun, d2[i])))


def _chain_distance(pieces, pts):
    return max(min(_distance_to(c, p) for c in pieces) for p in pts)


@pytest.fixture(scope="module")
def chain_and_samples():
    chain = three_elastica_chain()
    pts = chain_points(chain, 400)
    return chain, pts, float(np.hypot(*np.diff(pts, axis=0).T).sum())


@pytest.mark.parametrize("rel_tol", [1e-3, 1e-4])
def test_known_chain_recovered_exactly(chain_and_samples, rel_tol):
    chain, pts, L = chain_and_samples
    res = fit_piecewise(pts, rel_tol * L, continuity="G1", hold_ends=False)
    assert res.converged, res.message
    fitted = [s.elastica for s in res.segments]
    assert len(fitted) == 3
    # the true chain densely, onto the fitted one, and back
    truth = np.vstack([c.points(np.linspace(0.0, 1.0, 61)) for c in chain])
    got = np.vstack([c.points(np.linspace(0.0, 1.0, 61)) for c in fitted])
    assert _chain_distance(fitted, truth) <= 1e-9 * L
    assert _chain_distance(chain, got) <= 1e-9 * L
    # the joins are the true ones, and the free ends the end samples
    for i in range(2):
        true_join = chain[i].points(np.array([1.0]))[0]
        assert np.hypot(*(fitted[i].points(np.array([1.0]))[0] - true_join)) <= 1e-8 * L
    assert np.hypot(*(fitted[0].points(np.array([0.0]))[0] - pts[0])) <= 1e-9 * L
    assert np.hypot(*(fitted[-1].points(np.array([1.0]))[0] - pts[-1])) <= 1e-9 * L
