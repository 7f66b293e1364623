"""Exact line and circular-arc fits, and the λ ≈ 0 path of the initializer (``degenerate``)."""

import math

import numpy as np
import pytest

from freecad_elastica.engine import ElasticaError, initial_guess
from freecad_elastica.engine.continuous.degenerate import detect_degenerate, fit_circle_arc, fit_line
from freecad_elastica.engine.objective import Sample


def chord_tau_weights(pts):
    """Chord parameters and trapezoid weights, written out independently of the engine."""
    d = np.hypot(*np.diff(pts, axis=0).T)
    s = np.concatenate([[0.0], np.cumsum(d)])
    w = np.zeros(len(pts))
    w[:-1] += d / 2
    w[1:] += d / 2
    return s / s[-1], w


def F(curve_pts, pts, w):
    return 0.5 * float(np.dot(w, ((curve_pts - pts) ** 2).sum(axis=1)))


def arc_points(c, r, psi0, omega, tau):
    ang = psi0 + omega * np.asarray(tau)
    return c + r * np.stack([np.cos(ang), np.sin(ang)], axis=1)


def test_exact_line_nonuniform():
    u = np.linspace(0, 1, 57) ** 2.5
    a, b = np.array([3.0, -1.0]), np.array([-7.0, 12.0])
    pts = a + u[:, None] * (b - a)
    line = fit_line(pts)
    tau, _ = chord_tau_weights(pts)
    assert line.k == 0
    assert np.allclose(line.points(tau), pts, atol=1e-12 * 20)
    assert line.length == pytest.approx(np.hypot(*(b - a)))


def test_noisy_line_is_the_weighted_regression():
    rng = np.random.default_rng(4)
    u = np.sort(rng.uniform(0, 1, 200))
    pts = np.stack([10 * u, 2 * u], axis=1) + 0.05 * rng.standard_normal((200, 2))
    tau, w = chord_tau_weights(pts)
    line = fit_line(pts)
    # minimize Σ w |p + τ d − x|²: polyfit weights multiply the residuals, hence √w
    cx = np.polyfit(tau, pts[:, 0], 1, w=np.sqrt(w))
    cy = np.polyfit(tau, pts[:, 1], 1, w=np.sqrt(w))
    ref = np.stack([np.polyval(cx, tau), np.polyval(cy, tau)], axis=1)
    assert np.allclose(line.points(tau), ref, atol=1e-10)


@pytest.mark.parametrize("omega", [2.2, -2.2, 0.3, -5.5])
def test_exact_arc_nonuniform(omega):
    c, r, psi0 = np.array([2.0, -4.0]), 3.5, 0.4
    tau_gen = np.linspace(0, 1, 150) ** 1.7
    pts = arc_points(c, r, psi0, omega, tau_gen)
    arc = fit_circle_arc(pts)
    dense = arc.points(np.linspace(0, 1, 2001))
    assert np.allclose(np.hypot(*(dense - c).T), r, atol=1e-9)
    assert np.allclose(dense[[0, -1]], pts[[0, -1]], atol=1e-7)
    assert arc.length == pytest.approx(r * abs(omega), rel=1e-8)
    assert math.copysign(1, arc.ell) == math.copysign(1, omega)


def test_arc_circle_is_a_least_squares_minimum():
    """Noisy arc: every small perturbation of (c, r) raises ½ Σ w (|x − c| − r)²."""
    rng = np.random.default_rng(9)
    pts = arc_points(np.zeros(2), 5.0, 0.0, 1.8, np.linspace(0, 1, 300))
    pts += 0.02 * rng.standard_normal(pts.shape)
    _, w = chord_tau_weights(pts)
    arc = fit_circle_arc(pts)
    dense = arc.points(np.linspace(0, 1, 301))
    # the centre of the fitted arc, from three of its points
    p1, p2, p3 = dense[0], dense[150], dense[-1]
    A = 2 * np.array([p2 - p1, p3 - p1])
    c = np.linalg.solve(A, np.array([p2 @ p2 - p1 @ p1, p3 @ p3 - p1 @ p1]))
    r = np.hypot(*(p1 - c))

    def radial(c, r):
        rho = np.hypot(*(pts - c).T) - r
        return 0.5 * float(np.dot(w, rho * rho))

    F0 = radial(c, r)
    for _ in range(40):
        d = rng.normal(0, 1e-3, 3)
        assert radial(c + d[:2], r + d[2]) > F0
    # the arc spans the sample: its ends are the feet of the end samples
    for end, p in ((dense[0], pts[0]), (dense[-1], pts[-1])):
        foot = c + r * (p - c) / np.hypot(*(p - c))
        assert np.allclose(end, foot, atol=1e-9)


def test_collinear_has_no_arc():
    pts = np.stack([np.linspace(0, 1, 20), np.zeros(20)], axis=1)
    with pytest.raises(ElasticaError, match="collinear"):
        fit_circle_arc(pts)


def _all_finite(g):
    for name in ("lambda1", "lambda2", "alpha", "beta", "u_min", "u_max", "S", "phi"):
        assert np.isfinite(getattr(g, name)), name
    assert all(np.isfinite(v) for v in g.residuals.values())


def test_initial_guess_exact_line():
    pts = np.stack([np.linspace(0, 5, 80) ** 1.3, 0.5 * np.linspace(0, 5, 80) ** 1.3], axis=1)
    g = initial_guess(pts)
    tau, _ = chord_tau_weights(pts)
    assert g.elastica.k == 0 and g.k == 0
    assert np.allclose(g.elastica.points(tau), pts, atol=1e-9)
    _all_finite(g)


@pytest.mark.parametrize("omega", [1.5, -1.5])
def test_initial_guess_exact_arc(omega):
    pts = arc_points(np.array([1.0, 1.0]), 2.0, -0.3, omega, np.linspace(0, 1, 120) ** 1.5)
    g = initial_guess(pts)
    assert g.elastica.kind == "arc" and math.isinf(g.k)
    assert g.alpha == pytest.approx(math.copysign(0.5, omega))
    dense = g.elastica.points(np.linspace(0, 1, 500))
    assert np.allclose(np.hypot(*(dense - 1.0).T), 2.0, atol=1e-9)
    assert np.allclose(dense[0], pts[0], atol=1e-9)
    _all_finite(g)


@pytest.mark.parametrize("radius", [1e3, 1e6])
def test_nearly_straight_arc_no_nan(radius):
    """λ ≈ 0 and a nearly straight input: no division by zero, a good start."""
    L = 10.0
    pts = arc_points(np.array([0.0, radius]), radius, -math.pi / 2, L / radius,
                     np.linspace(0, 1, 200))
    g = initial_guess(pts)
    _all_finite(g)
    tau, w = chord_tau_weights(pts)
    R4 = math.sqrt(2 * F(g.elastica.points(tau), pts, w) / L ** 3)
    assert R4 < 1e-6


def test_detector_leaves_elastica_alone():
    t = np.linspace(0, 3, 200)
    pts = np.stack([t, 0.3 * np.sin(t)], axis=1)
    assert detect_degenerate(Sample.from_points(pts)) is None
