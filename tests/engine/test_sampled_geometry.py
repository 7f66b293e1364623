"""Arc length, tangent angle and curvature from samples (``sampled_geometry``).

The reference values are exact: a cubic Bézier's derivatives are polynomials,
so its tangent angle and curvature are closed-form in the Bézier parameter
and its arc length is an adaptive quadrature of |B'(t)|.  Samples are taken
nonuniformly in that parameter (itself nonuniform in arc length).
"""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from freecad_elastica.engine import ElasticaError
from freecad_elastica.engine.sampled_geometry import estimate_geometry

CONTROL = np.array([(0, 0), (50, 70), (60, -20), (100, 10)], dtype=float)   # an S


def bezier(t, der=0):
    t = np.asarray(t, dtype=float)[:, None]
    p = CONTROL
    if der == 0:
        return ((1 - t) ** 3 * p[0] + 3 * (1 - t) ** 2 * t * p[1]
                + 3 * (1 - t) * t ** 2 * p[2] + t ** 3 * p[3])
    q = 3 * np.diff(p, axis=0)
    if der == 1:
        return (1 - t) ** 2 * q[0] + 2 * (1 - t) * t * q[1] + t ** 2 * q[2]
    r = 2 * np.diff(q, axis=0)
    return (1 - t) * r[0] + t * r[1]


def truth(t, with_s=True):
    d1, d2 = bezier(t, 1), bezier(t, 2)
    speed = np.hypot(*d1.T)
    kappa = (d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]) / speed ** 3
    theta = np.unwrap(np.arctan2(d1[:, 1], d1[:, 0]))
    if not with_s:
        return None, theta, kappa
    steps = [quad(lambda v: float(np.hypot(*bezier([v], 1)[0])), a, b,
                  epsabs=1e-13, epsrel=1e-13)[0] for a, b in zip(t[:-1], t[1:])]
    return np.concatenate([[0.0], np.cumsum(steps)]), theta, kappa


def nonuniform(n):
    u = np.linspace(0, 1, n)
    return 0.5 * (1 - np.cos(math.pi * u)) ** 1.0 * 0.7 + 0.3 * u ** 2


def errors(n):
    t = nonuniform(n)
    s, theta, kappa = truth(t)
    g = estimate_geometry(bezier(t))
    kmax = np.max(np.abs(kappa))
    return (np.max(np.abs(g.s - s)) / s[-1], np.max(np.abs(g.theta - theta)),
            np.max(np.abs(g.curvature - kappa)) / kmax, g)


def test_accuracy_at_200_nonuniform_samples():
    es, et, ek, g = errors(200)
    assert es < 1e-8          # arc length, relative to L
    assert et < 1e-5          # tangent angle, radians
    assert ek < 1e-3          # curvature, relative to max |κ|
    assert g.weights.sum() == pytest.approx(g.length)
    assert np.allclose(np.hypot(*g.tangent.T), 1.0)


def test_order_of_convergence():
    """Halving the spacing cuts every error by at least 4 (O(h²) or better)."""
    e1, e2 = errors(100)[:3], errors(200)[:3]
    for a, b in zip(e1, e2):
        assert b < a / 4, (a, b)


def test_arc_length_not_inflated_by_noise():
    """Position noise lengthens the polyline by ≈ nσ²/h; the fitted arc length does not."""
    rng = np.random.default_rng(11)
    t = np.linspace(0, 1, 1000)
    s, _, _ = truth(np.array([0.0, 1.0]))
    L = s[-1]
    noisy = bezier(t) + 3e-4 * L * rng.standard_normal((1000, 2))
    chord = np.hypot(*np.diff(noisy, axis=0).T).sum()
    g = estimate_geometry(noisy)
    assert chord / L - 1 > 0.02
    assert abs(g.length / L - 1) < 2e-3


@pytest.mark.parametrize("sigma", [1e-5, 1e-4, 1e-3])
def test_noise_estimate(sigma):
    rng = np.random.default_rng(5)
    pts = bezier(nonuniform(800)) + sigma * 100 * rng.standard_normal((800, 2))
    g = estimate_geometry(pts)
    assert g.noise == pytest.approx(sigma * 100, rel=0.3)


def test_noisy_curvature_is_smoothed():
    """σ = 1e-4·L: curvature rms error a few % of max |κ| (raw second differences: ≫ 100 %)."""
    rng = np.random.default_rng(2)
    t = nonuniform(1000)
    _, _, kappa = truth(t, with_s=False)
    pts = bezier(t) + 1e-2 * rng.standard_normal((1000, 2))
    g = estimate_geometry(pts)
    err = np.sqrt(np.mean((g.curvature - kappa) ** 2)) / np.max(np.abs(kappa))
    assert err < 0.05
    assert g.half_window > 3


def test_circle_randomly_spaced():
    """Random (not just graded) spacing on a circle: κ, L and θ stay accurate."""
    t = np.sort(np.random.default_rng(1).uniform(0, 2.5, 300))
    t[0], t[-1] = 0.0, 2.5
    R = 7.0
    g = estimate_geometry(np.stack([R * np.cos(t), R * np.sin(t)], axis=1))
    assert np.allclose(g.curvature, 1 / R, rtol=1e-3)
    assert np.median(np.abs(g.curvature * R - 1)) < 1e-5
    assert g.length == pytest.approx(2.5 * R, rel=1e-7)
    assert np.allclose(g.theta - math.pi / 2, t, atol=1e-5)


def test_reversed_and_transformed():
    g = estimate_geometry(bezier(nonuniform(150)))
    r = g.reversed()
    assert np.allclose(r.curvature, -g.curvature[::-1])
    assert np.allclose(r.s, g.length - g.s[::-1])
    assert np.allclose(np.cos(r.theta), -np.cos(g.theta[::-1]))
    h = g.transformed(np.array([10.0, -3.0]), 4.0)
    assert np.allclose(h.curvature, 4.0 * g.curvature)
    assert h.length == pytest.approx(g.length / 4.0)


def test_too_few_points_rejected():
    with pytest.raises(ElasticaError, match="at least 3"):
        estimate_geometry([[0.0, 0.0], [1.0, 1.0]])
