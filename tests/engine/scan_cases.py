"""Noisy scans of known elastica, and the distances that judge a fit of them.

Shared by tests/engine/test_fit_scan_noise.py and bench/noise_bench.py.  The
distances are measured independently of the engine's foot-point code: each
curve is sampled densely (``DENSE`` points on t in [0, 1]) and every sample
is paired with its nearest dense point (scipy's cKDTree).  At 200,001 points
the dense spacing is 5e-6·L, which errs by < 1e-8·L at the distances measured.
"""

import numpy as np
from scipy.spatial import cKDTree

from freecad_elastica.engine import Elastica

#: the true curves: every regime of k
TRUTHS = {
    "inflectional k=0.7": dict(k=0.7, s0=0.4, ell=4.0, S=20.0, phi=0.3, x0=5.0, y0=-2.0),
    "near 1, k=0.98": dict(k=0.98, s0=-0.5, ell=3.0, S=10.0, phi=0.0, x0=0.0, y0=0.0),
    "near 1, k=1.02": dict(k=1.02, s0=0.3, ell=2.0, S=15.0, phi=1.0, x0=-3.0, y0=4.0),
    "non-inflectional k=1.3": dict(k=1.3, s0=0.2, ell=1.5, S=30.0, phi=-1.0, x0=0.0, y0=0.0),
}
#: noise std as a fraction of the length L
SIGMAS = (1e-3, 1e-2, 2e-2)
#: fraction of the samples replaced by gross outliers, and their distance from the curve (× L)
OUTLIER_FRACTION = 0.01
OUTLIER_RANGE = (0.2, 1.0)
DENSE = 200001


def distances(curve, pts):
    """Distance of every sample to the segment t in [0, 1] of ``curve`` (dense nearest point)."""
    return cKDTree(curve.points(np.linspace(0.0, 1.0, DENSE))).query(pts)[0]


def rms(d):
    return float(np.sqrt(np.mean(np.square(d))))


def scan(name, n, sigma, *, outliers=False, seed=0):
    """(truth, samples, planted outlier indices) of one case.

    Samples are even in the curve parameter with isotropic Gaussian noise of
    ``sigma``·L.  With ``outliers``, 1 % of them (at least one) are moved to a
    random direction and distance in OUTLIER_RANGE·L, redrawn until they lie at
    least OUTLIER_RANGE[0]·L from the true curve (so that every planted one is
    far off, not just displaced along the curve).
    """
    truth = Elastica(**TRUTHS[name])
    L = truth.length
    rng = np.random.default_rng([seed, n, int(round(sigma * 1e4))])
    pts = truth.points(np.linspace(0.0, 1.0, n)) + rng.normal(0.0, sigma * L, (n, 2))
    planted = np.zeros(0, dtype=int)
    if outliers:
        planted = np.sort(rng.choice(n, max(1, int(round(OUTLIER_FRACTION * n))), replace=False))
        tree = cKDTree(truth.points(np.linspace(0.0, 1.0, 20001)))
        for i in planted:
            for _ in range(1000):
                r = rng.uniform(*OUTLIER_RANGE) * L
                a = rng.uniform(0.0, 2.0 * np.pi)
                p = pts[i] + r * np.array([np.cos(a), np.sin(a)])
                if tree.query(p)[0] >= OUTLIER_RANGE[0] * L:
                    pts[i] = p
                    break
    return truth, pts, planted


def judge(result, truth, pts, planted):
    """Ratios and counts of one fit: RMS of the fit / RMS of the truth over the inliers
    (all samples but the planted outliers), and the outliers found against the planted."""
    inl = np.ones(len(pts), dtype=bool)
    inl[planted] = False
    ratio = rms(distances(result.elastica, pts[inl])) / rms(distances(truth, pts[inl]))
    found = set(int(i) for i in result.outliers)
    planted = set(int(i) for i in planted)
    return dict(ratio=ratio, found=len(found), planted=len(planted),
                missed=len(planted - found), false=len(found - planted))
