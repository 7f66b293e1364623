"""Noisy, unevenly sampled input (issue 2 pitfalls): the fit stays close to the true curve.

Samples of a known elastica get Gaussian noise normal and along the curve,
and are crowded in one half.  The fitted curve must be within a few noise
levels of the truth, and crowding must not make it markedly worse than
even sampling of the same curve with the same noise.
"""

import numpy as np
import pytest
from scipy.spatial import cKDTree

from freecad_elastica.engine import Elastica, fit

TRUTHS = [dict(k=0.7, s0=0.4, ell=4.0, S=20.0, phi=0.3, x0=5.0, y0=-2.0),
          dict(k=1.3, s0=0.2, ell=1.5, S=30.0, phi=-1.0, x0=0.0, y0=0.0)]


def _distance_to_truth(curve, truth):
    dense_truth = truth.points(np.linspace(0, 1, 20001))
    return cKDTree(dense_truth).query(curve.points(np.linspace(0, 1, 2001)))[0].max()


def _noisy(truth, t, sigma, seed):
    rng = np.random.default_rng(seed)
    return truth.points(t) + rng.normal(0.0, sigma, (len(t), 2))


@pytest.mark.parametrize("params", TRUTHS, ids=["inflectional", "non-inflectional"])
def test_noise_and_crowding(params):
    truth = Elastica(**params)
    L = truth.length
    sigma = 1e-3 * L
    n = 400
    even = np.linspace(0, 1, n)
    crowded = np.sort(np.concatenate([np.linspace(0, 1, n // 4),
                                      np.random.default_rng(1).uniform(0.0, 0.5, 3 * n // 4)]))
    d_even = _distance_to_truth(fit(_noisy(truth, even, sigma, 2)).elastica, truth)
    d_crowded = _distance_to_truth(fit(_noisy(truth, crowded, sigma, 3)).elastica, truth)
    assert d_even <= 3 * sigma
    assert d_crowded <= 4 * sigma
    # crowding must not bias the fit to a markedly worse curve
    assert d_crowded <= 3 * d_even + sigma
