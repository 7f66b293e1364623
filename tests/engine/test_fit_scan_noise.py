"""Robust on real scans (issue 12, deliverable 4): noisy samples of known elastica, with and
without gross outliers, fit as well as the true curve does.

The measure is the RMS distance of the samples to a curve (nearest point on a dense
sampling, :mod:`.scan_cases`, independent of the engine): the fit's must be within
``RATIO`` of the true curve's, over the inliers when 1 % of the samples are outliers
0.2–1·L away, and every planted outlier must be reported in ``FitResult.outliers``.
The full table, with CPU times: ``bench/noise_bench.py``.
"""

import numpy as np
import pytest

from freecad_elastica.engine import Elastica, fit, robust
from freecad_elastica.engine.examples import BEZIERS, bezier, bezier_points, example_names
from freecad_elastica.engine.noise_level import noise_level
from freecad_elastica.engine.noisy_geometry import SWITCH
from freecad_elastica.engine.results import FitResult
from freecad_elastica.engine.noisy_geometry import binned_geometry
from freecad_elastica.engine.sampled_geometry import SampledGeometry, _local_geometry, estimate_geometry

from .scan_cases import SIGMAS, TRUTHS, distances, judge, scan

RATIO = 1.05

GRID = [(name, n, sigma, outliers, seed) for name in TRUTHS for n in (200, 1000)
        for sigma in SIGMAS for outliers in (False, True) for seed in (0, 1)]
# 10,000 samples: the noisiest case with outliers, and 1 % noise without
DENSE = [("near 1, k=0.98", 10000, 2e-2, True, 0), ("inflectional k=0.7", 10000, 1e-2, False, 0)]


def _id(case):
    name, n, sigma, outliers, seed = case
    return "%s-%d-%g%s-seed%d" % (name.replace(" ", ""), n, sigma,
                                  "-outliers" if outliers else "", seed)


@pytest.mark.parametrize("case", GRID + DENSE, ids=_id)
def test_fit_is_as_close_to_the_samples_as_the_truth(case):
    name, n, sigma, outliers, seed = case
    truth, pts, planted = scan(name, n, sigma, outliers=outliers, seed=seed)
    result = fit(pts)
    j = judge(result, truth, pts, planted)
    assert j["ratio"] <= RATIO, j
    assert j["missed"] == 0, j
    assert j["false"] <= n // 1000, j
    assert len(result.points) == n
    if outliers:
        # distances are those of the samples kept
        kept = np.setdiff1d(np.arange(n), result.outliers)
        d = np.hypot(*(result.points[kept] - pts[kept]).T)
        assert result.max_distance == pytest.approx(d.max(), rel=1e-6)


def test_known_failure_length_estimate():
    """1,000 samples at σ = 1 % L (noise ~10 samples' spacing): the geometry comes from bin
    means and measures the length, not the 17·L of the polyline."""
    truth, pts, _ = scan("non-inflectional k=1.3", 1000, 1e-2)
    assert noise_level(pts).ratio > 5 * SWITCH
    geo = estimate_geometry(pts)
    assert geo.length == pytest.approx(truth.length, rel=0.03)
    turning = float(np.diff(truth.tangent_angle(np.array([0.0, 1.0])))[0])
    assert geo.theta[-1] - geo.theta[0] == pytest.approx(turning, abs=0.3)


def _clean_samples():
    for name in example_names():
        for n in (20, 200):
            yield bezier_points(name, n)
        for n in (30, 100):
            for t in (np.linspace(0.0, 1.0, n) ** 2, np.linspace(0.0, 1.0, n) ** 0.5):
                yield bezier(BEZIERS[name], t)    # spacing 10-20x sparser at one end
    rng = np.random.default_rng(5)
    for k in (0.3, 0.99, 1.01, 3.0):
        el = Elastica(k, float(rng.uniform(-1, 1)), float(rng.uniform(0.5, 3)), 10.0, 0.3)
        for n in (20, 1000):
            t = np.sort(rng.uniform(0.0, 1.0, n))      # uneven: gaps of several spacings
            t[0], t[-1] = 0.0, 1.0
            yield el.points(t)


def test_clean_input_never_switches_the_noisy_paths():
    """Clean samples: ρ far below the switch and no outlier suspects, so both new paths stay
    off and the answer is the one of before (the recovery and Bézier tests check it)."""
    for pts in _clean_samples():
        assert noise_level(pts).ratio < 0.2 * SWITCH
        assert not robust.suspects(pts).any()


def test_clean_fit_reports_no_outliers():
    result = fit(bezier_points("S-steep", 200))
    assert result.outliers == ()
    assert result.to_dict()["outliers"] == []
    assert FitResult.__dataclass_fields__["outliers"].default == ()


def test_held_ends_are_never_outliers():
    truth, pts, _ = scan("inflectional k=0.7", 200, 1e-3)
    pts = pts.copy()
    pts[0] += 0.5 * truth.length          # a gross first sample, held as asked
    result = fit(pts, fix_endpoints=True)
    assert 0 not in result.outliers
    assert np.allclose(result.elastica.points(np.array([0.0]))[0], pts[0], atol=1e-9 * truth.length)


@pytest.mark.parametrize("name", ["near 1, k=1.02", "non-inflectional k=1.3"])
def test_held_tangents_of_a_noisy_scan_come_from_a_free_fit(name):
    """Estimated from the bin-mean geometry the end tangents are off by up to 0.4 rad at
    σ = 1 % L (1,000 samples, k = 1.02: RMS 1.52× the truth's); from a free fit the held-
    tangent fit is as close to the samples as the truth."""
    truth, pts, planted = scan(name, 1000, 1e-2, outliers=True)
    j = judge(fit(pts, fix_tangents=True), truth, pts, planted)
    assert j["ratio"] <= RATIO, j
    assert j["missed"] == 0, j


@pytest.mark.parametrize("name", ["inflectional k=0.7", "non-inflectional k=1.3"])
def test_a_burst_of_outliers(name):
    """Eight consecutive samples 0.3·L off (a glint on a scan).  On the inflectional curve
    the burst lands near another lobe: two of its samples are not far from the curve, but
    taking them back breaks the order of the sample, and that round is undone."""
    truth, pts, _ = scan(name, 1000, 1e-2)
    burst = np.arange(500, 508)
    pts[burst] += 0.3 * truth.length * np.array([0.6, 0.8])
    result = fit(pts)
    j = judge(result, truth, pts, burst)
    assert j["ratio"] <= RATIO, j
    assert j["false"] == 0, j
    far = burst[distances(truth, pts[burst]) > 0.1 * truth.length]
    assert set(far) <= set(result.outliers)


def test_sparse_clean_bends_are_not_taken_for_noise():
    """A clean k = 5 elastica at 48 samples turns ~0.4 rad per sample: its three-point
    residuals look like noise above the spacing (ρ > 1), but binning would not average them
    out, and it is refused."""
    pts = Elastica(5.0, -2.24, 3.19, 0.9, -0.03).points(np.linspace(0.0, 1.0, 48))
    assert noise_level(pts).ratio > SWITCH
    assert binned_geometry(pts, _local_geometry, SampledGeometry) is None


def test_row_medians_are_numpys_nanmedian():
    """The pre-screen's fast median equals np.nanmedian bit for bit, on the pairs' NaN
    pattern (trailing NaNs) and on any other."""
    import warnings
    from freecad_elastica.engine.robust import _row_medians
    rng = np.random.default_rng(5)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)      # all-NaN rows
        for shape in ((60, 7, 2), (60, 7), (3, 4)):
            for _ in range(50):
                a = rng.normal(size=shape)
                counts = rng.integers(0, shape[1] + 1, shape[0])
                a[np.arange(shape[1])[None, :] >= counts[:, None]] = np.nan
                assert np.array_equal(_row_medians(a), np.nanmedian(a, axis=1), equal_nan=True)
                b = rng.normal(size=shape)
                b[rng.random(shape[:2]) < 0.2] = np.nan
                assert np.array_equal(_row_medians(b), np.nanmedian(b, axis=1), equal_nan=True)
