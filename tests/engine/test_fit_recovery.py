"""Exact recovery (issue 2): elastica generated from known parameters are fitted back.

The samples are taken at non-uniform parameters (so the sample is neither
arc-length parameterized nor uniform) and the recovered curve is compared
with the true one as a curve: the largest distance between the two,
measured both ways on dense samples.
"""

import numpy as np
import pytest

from freecad_elastica.engine import Elastica, fit, initial_guess
from freecad_elastica.engine.continuous.elliptic import quarter_period

K_VALUES = (0.2, 0.5, 0.7071, 0.9089, 0.99, 1.0, 1.01, 1.5, 3.0)


def _period_s(k):
    K = float(quarter_period(k))
    return 4.0 * K if np.isfinite(K) else 8.0


def cases():
    rng = np.random.default_rng(20261214)
    out = []
    for k in K_VALUES:
        P = _period_s(k)
        for frac in (0.3, 1.0, 2.0):  # a fraction of a period up to two periods
            s0 = rng.uniform(0.0, P)
            ell = frac * P * (1 if rng.uniform() < 0.7 else -1)
            if k == 1.0:
                s0, ell = rng.uniform(-3, 0), frac * 3.0
            params = dict(k=k, s0=s0, ell=ell, S=float(rng.uniform(0.2, 40.0)),
                          phi=float(rng.uniform(-np.pi, np.pi)),
                          x0=float(rng.uniform(-100, 100)), y0=float(rng.uniform(-100, 100)))
            out.append(params)
    return out


def curve_distance(a, b, n=4000):
    """Symmetric largest distance between two curves, from dense polylines."""
    from scipy.spatial import cKDTree
    pa, pb = a.points(np.linspace(0, 1, n)), b.points(np.linspace(0, 1, n))
    return max(cKDTree(pb).query(pa)[0].max(), cKDTree(pa).query(pb)[0].max())


def samples(curve, n, seed=0):
    """n samples at non-uniform parameters covering [0, 1]."""
    rng = np.random.default_rng(seed)
    t = np.sort(np.concatenate([[0.0, 1.0], rng.uniform(0, 1, n - 2)]))
    t = 0.5 * (t + np.linspace(0.0, 1.0, n))  # uneven but with no huge gaps
    return curve.points(t)


CASES = cases()


@pytest.mark.parametrize("params", CASES, ids=lambda p: "k%.4g-ell%.3g" % (p["k"], p["ell"]))
def test_initializer_lands_close(params):
    truth = Elastica(**params)
    pts = samples(truth, 1000)
    guess = initial_guess(pts)
    d = curve_distance(guess.elastica, truth)
    assert d <= 1e-3 * truth.length, d / truth.length


@pytest.mark.parametrize("n", [200, 1000])
@pytest.mark.parametrize("params", CASES, ids=lambda p: "k%.4g-ell%.3g" % (p["k"], p["ell"]))
def test_fit_recovers_exactly(params, n):
    truth = Elastica(**params)
    pts = samples(truth, n, seed=n)
    result = fit(pts)
    d = curve_distance(result.elastica, truth)
    # dense-polyline distance has a floor of (chord sag) ~ L (κL)²/(8 n²); use the
    # foot-point distance of the true curve's samples as the precise measure
    assert result.max_distance <= 1e-8 * truth.length
    assert d <= 1e-6 * truth.length
    tt = np.linspace(0, 1, 2001)
    err = np.hypot(*(result.elastica.points(tt) - truth.points(tt)).T).max()
    assert err <= 1e-8 * truth.length, err / truth.length
    assert result.converged
