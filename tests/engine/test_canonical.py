"""Canonical parameters (issue 13): one curve, traversed from t = 0 to 1, ↔ one parameter set.

The identities of :mod:`freecad_elastica.engine.continuous.canonical` are checked on the
basic curve, ``canonical`` on random parameter sets in every regime, and the fits: the
same curve sampled 100 and 1,000 times gives the same canonical parameters to the fits'
own accuracy, and canonicalizing changes no result as a curve.
"""

import math

import numpy as np
import pytest

from freecad_elastica.engine import CircularArc, Elastica, fit, fit_piecewise
from freecad_elastica.engine.continuous.canonical import canonical, fundamental_period
from freecad_elastica.engine.continuous.elastica import basic_zeta
from freecad_elastica.engine.continuous.elliptic import ellip_e, quarter_period
from freecad_elastica.engine.continuous.fit_projection import foot_parameters
from freecad_elastica.engine.examples import bezier_points, example_names

K_BELOW = (1e-6, 0.1, 0.5, 0.9, 0.99, 1 - 1e-6, 1 - 1e-12)
K_ABOVE = (1 + 1e-12, 1 + 1e-6, 1.01, 1.5, 3.0, 10.0, 30.0)
S_GRID = np.linspace(-7.0, 7.0, 301)


def _wrapped(a):
    return (np.asarray(a) + math.pi) % (2.0 * math.pi) - math.pi


# ------------------------------------------------------------------------ identities
@pytest.mark.parametrize("k", K_BELOW + K_ABOVE)
def test_period_is_a_translation(k):
    P = fundamental_period(k)
    shift = np.array([2.0 * float(ellip_e(P, k)) - P, 0.0])
    for j in (1, -3):
        d = basic_zeta(S_GRID + j * P, k) - basic_zeta(S_GRID, k) - j * shift
        assert np.abs(d).max() <= 1e-12 * (1.0 + abs(j) * P) * max(1.0, k) ** 2


@pytest.mark.parametrize("k", K_BELOW + (1.0,) + K_ABOVE)
def test_negative_argument_is_a_reflection(k):
    z, zm = basic_zeta(S_GRID, k), basic_zeta(-S_GRID, k)
    assert np.abs(zm[:, 0] + z[:, 0]).max() <= 1e-14 * max(1.0, k) ** 2 * 10
    assert np.abs(zm[:, 1] - z[:, 1]).max() <= 1e-14 * max(1.0, k)


@pytest.mark.parametrize("k", K_BELOW)
def test_point_symmetry_about_the_inflection(k):
    """ζ(2K - s) = 2ζ(K) - ζ(s), ζ(K) = (2E(k) - K, 2k): a rotation by π, for k < 1."""
    K = float(quarter_period(k))
    zk = basic_zeta(K, k)[0]
    assert np.allclose(zk, [2.0 * float(ellip_e(K, k)) - K, 2.0 * k], rtol=0, atol=1e-14)
    d = basic_zeta(2.0 * K - S_GRID, k) - (2.0 * zk - basic_zeta(S_GRID, k))
    assert np.abs(d).max() <= 1e-13 * (1.0 + K)


@pytest.mark.parametrize("k", K_ABOVE)
def test_only_a_mirror_symmetry_above_one(k):
    """For k > 1 the vertex s = 2K is a mirror (x -> 2ζx(2K) - x), not a point symmetry."""
    K = float(quarter_period(k))
    zv = basic_zeta(2.0 * K, k)[0]
    z, zr = basic_zeta(S_GRID, k), basic_zeta(4.0 * K - S_GRID, k)
    assert np.abs(zr[:, 0] - (2.0 * zv[0] - z[:, 0])).max() <= 1e-12 * max(1.0, k) ** 2 * (1 + K)
    assert np.abs(zr[:, 1] - z[:, 1]).max() <= 1e-12 * max(1.0, k)


# ------------------------------------------------------------------------ canonical
def _random_curves(k, count, rng):
    P = fundamental_period(k) or 8.0
    for _ in range(count):
        ell = rng.uniform(0.1, 2.0) * P * rng.choice([-1.0, 1.0])
        s0 = rng.uniform(-20.0, 20.0) * P
        yield Elastica(k, s0, ell, rng.uniform(0.1, 50.0), rng.uniform(-20.0, 20.0),
                       rng.uniform(-100.0, 100.0), rng.uniform(-100.0, 100.0))


@pytest.mark.parametrize("k", (0.0,) + K_BELOW + (1.0,) + K_ABOVE)
def test_canonical_is_the_same_curve(k):
    rng = np.random.default_rng(int(k * 1e6) % 2 ** 32)
    t = np.linspace(0.0, 1.0, 401)
    for el in _random_curves(k, 30, rng):
        c = canonical(el)
        # the input's own evaluation far from s = 0 rounds to about eps·(2k² + 1)|s|·S
        s_max = max(abs(el.s0), abs(el.s0 + el.ell))
        tol = 1e-12 * el.length + 1e-15 * el.S * (2.0 * k * k + 1.0) * s_max
        assert np.abs(c.points(t) - el.points(t)).max() <= tol, (el, c)
        angle_tol = 1e-14 * (1.0 + s_max * max(1.0, k))
        assert np.abs(_wrapped(c.tangent_angle(t) - el.tangent_angle(t))).max() <= angle_tol
        assert np.abs(c.curvature(t) - el.curvature(t)).max() * el.S <= angle_tol
        assert c.length == pytest.approx(el.length, rel=1e-15)
        # the convention
        assert c.k == el.k and -math.pi <= c.phi < math.pi
        if k < 1.0:
            assert c.ell > 0.0
        else:
            assert c.ell == el.ell           # no flip exists (the curvature has ℓ's sign)
            assert np.all(np.sign(c.curvature(t)) == math.copysign(1.0, el.ell))
        if k == 0.0:
            assert (c.s0, c.ell, c.S) == (0.0, 1.0, el.length)
        elif k != 1.0:
            P = fundamental_period(k)
            assert -0.5 * P <= c.s0 < 0.5 * P
        else:
            assert c.s0 == el.s0
        # idempotent exactly, and the method delegates
        assert canonical(c) == c and canonical(c) is c
        assert el.canonical() == c


def test_line_is_what_line_makes():
    el = Elastica(0.0, 3.5, -2.0, 4.0, 0.3, 1.0, 2.0)
    a, b = el.points(np.array([0.0, 1.0]))
    line = Elastica.line(a, b)
    c = canonical(el)
    assert np.allclose(c.params, line.params, rtol=1e-15, atol=1e-14)


def test_arc_is_untouched():
    arc = CircularArc(s0=5.0, ell=-2.0, S=3.0, phi=9.0, x0=1.0, y0=2.0)
    assert canonical(arc) is arc and arc.canonical() is arc


def test_issue_example_two_ways_one_set():
    """An S-curve written with ℓ < 0 and with ℓ > 0 (reversed, another period) → one set."""
    a = Elastica(0.9, 5.13, -4.66, 20.0, 0.4, 3.0, -2.0)
    K = float(quarter_period(0.9))
    start = a.points(np.array([0.0]))[0]
    b0 = Elastica(0.9, 2.0 * K - 5.13 + 8.0 * K, 4.66, 20.0, 0.4 + math.pi + 6 * math.pi)
    b = Elastica(0.9, b0.s0, b0.ell, b0.S, b0.phi, *(start - b0.points(np.array([0.0]))[0]))
    t = np.linspace(0.0, 1.0, 201)
    assert np.abs(a.points(t) - b.points(t)).max() <= 1e-12 * a.length
    ca, cb = canonical(a), canonical(b)
    assert np.allclose(ca.params, cb.params, rtol=0, atol=1e-12 * a.length)
    assert ca.ell == 4.66 and -2.0 * K <= ca.s0 < 2.0 * K


# ------------------------------------------------------------------------ fits
TRUTH = Elastica(0.9, 5.13, -4.66, 20.0, 0.4, 3.0, -2.0)


def _normalized_difference(a, b):
    """|Δ| per parameter: k/max(k, 1), s0 per period, ℓ, S relative, φ in rad, p per length."""
    L = b.length
    P = fundamental_period(b.k) or 1.0
    return np.array([abs(a.k - b.k) / max(b.k, 1.0), abs(a.s0 - b.s0) / P,
                     abs(a.ell - b.ell) / abs(b.ell), abs(a.S - b.S) / b.S,
                     abs(a.phi - b.phi), abs(a.x0 - b.x0) / L, abs(a.y0 - b.y0) / L])


def test_exact_elastica_with_negative_ell_recovers_the_canonical_set():
    want = canonical(TRUTH)
    for n in (100, 1000):
        got = fit(TRUTH.points(np.linspace(0.0, 1.0, n))).elastica
        assert got == canonical(got)
        assert _normalized_difference(got, want).max() <= 1e-9, (n, got, want)


@pytest.mark.parametrize("name", example_names())
def test_beziers_at_100_and_1000_samples_agree(name):
    """Measured (normalized as above): at most 6.9e-3 (C-deep), mostly ~1e-3, while the
    fits' R4 differ by 0.3-2.4 %; before canonicalization S-asymmetric and two-inflections
    differed by 2 in ℓ/|ℓ| and π in φ.  The bound 2e-3 + 2|ΔR4|/R4 is above every case by
    1.4x or more and far below the jumps of another period or a reversal."""
    few, many = fit(bezier_points(name, 100)), fit(bezier_points(name, 1000))
    a, b = few.elastica, many.elastica
    assert a == canonical(a) and b == canonical(b)
    assert a.kind == b.kind
    if b.kind != "elastica":
        return
    tol = 2e-3 + 2.0 * abs(few.R4 - many.R4) / many.R4
    diff = _normalized_difference(a, b)
    assert diff.max() <= tol, dict(zip(("k", "s0", "ell", "S", "phi", "x0", "y0"), diff))


@pytest.mark.parametrize("name", ["S-asymmetric", "two-inflections", "C-deep"])
def test_fit_results_are_unchanged_as_curves(name, monkeypatch):
    pts = bezier_points(name, 300)
    result = fit(pts)
    monkeypatch.setattr(Elastica, "canonical", lambda self: self)
    raw = fit(pts)
    assert np.array_equal(result.points, raw.points) and result.R4 == raw.R4
    t = np.linspace(0.0, 1.0, 501)
    L = raw.elastica.length
    assert np.abs(result.elastica.points(t) - raw.elastica.points(t)).max() <= 1e-12 * L
    # the reported points lie on the reported (canonical) curve
    tau = foot_parameters(result.elastica, result.points, np.linspace(0.0, 1.0, len(pts)),
                          iterations=30)
    assert np.abs(result.elastica.points(tau) - result.points).max() <= 1e-10 * L


def test_piecewise_segments_are_canonical():
    res = fit_piecewise(bezier_points("two-inflections", 200), tolerance=0.05)
    assert res.converged
    for seg in res.segments:
        assert seg.elastica == canonical(seg.elastica)
    for join in res.joins:
        assert join["point_gap"] <= 1e-6 and abs(join["angle_difference"]) <= 1e-6
