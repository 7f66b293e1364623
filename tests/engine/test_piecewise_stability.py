"""Stability of clamped pieces (§6): the spectral criterion against an independent Hessian.

The reference here shares nothing with ``engine.continuous.stability`` but
the curve: θ is sampled from the piece's own ``tangent_angle`` on N + 1
nodes in arc length, the multipliers come from a least-squares fit of the
discrete gradients, and the Hessian of the discrete Lagrangian Σ(Δθ/h)²h −
λ·(trapezoid ∫cos θ, ∫sin θ) is built column by column by central finite
differences of its gradient, then restricted to the null space of the
discrete constraint rows (interior nodes only: the end angles are held).
"""

import math

import numpy as np
import pytest
from scipy.linalg import eigh, null_space

from freecad_elastica.engine.continuous.circular_arc import CircularArc
from freecad_elastica.engine.continuous.elastica import Elastica
from freecad_elastica.engine.continuous.elliptic import quarter_period
from freecad_elastica.engine.continuous.stability import is_stable, margin
from freecad_elastica.engine.errors import ElasticaError
from freecad_elastica.engine.examples_piecewise import closed_points, fig10_points
from freecad_elastica.engine.piecewise import fit_piecewise

#: nodes of the reference discretization; its margins are within ~1e-4 of the converged value
NODES = 600


def fd_margin(piece, n=NODES):
    """μ·L²/π² of the discrete clamped energy Hessian on its constraint null space."""
    L = float(piece.length)
    h = L / n
    th = np.unwrap(np.asarray(piece.tangent_angle(np.linspace(0.0, 1.0, n + 1)), dtype=float))
    w = np.full(n + 1, h)
    w[0] = w[-1] = 0.5 * h

    def grads(x):
        t = th.copy()
        t[1:-1] = x
        d = np.diff(t) / h
        return 2.0 * (d[:-1] - d[1:]), -(w * np.sin(t))[1:-1], (w * np.cos(t))[1:-1]

    x0 = th[1:-1]
    g_energy, g_cos, g_sin = grads(x0)
    rows = np.vstack([g_cos, g_sin]).T
    lam = np.linalg.lstsq(rows, g_energy, rcond=None)[0]

    def lagrangian_gradient(x):
        ge, gc, gs = grads(x)
        return ge - lam[0] * gc - lam[1] * gs

    eps = 1e-6
    H = np.empty((n - 1, n - 1))
    for i in range(n - 1):
        e = np.zeros(n - 1)
        e[i] = eps
        H[:, i] = (lagrangian_gradient(x0 + e) - lagrangian_gradient(x0 - e)) / (2.0 * eps)
    Z = null_space(rows.T)
    mu = eigh(Z.T @ (0.5 * (H + H.T)) @ Z, eigvals_only=True)[0]
    # Σ(Δθ/h)²h is ∫θ'² with no ½ (Hessian 2Q), and the node vector's norm is ∫v²/h
    return mu / (2.0 * h) * L * L / math.pi ** 2


def K(k):
    return float(quarter_period(k))


def piece(k, start, periods, S=3.0, phi=0.4, sign=1.0):
    """An elastica starting ``start`` quarter periods after a vertex, ``periods`` periods long."""
    return Elastica(k, start * K(k), sign * periods * 4.0 * K(k), S, phi, 2.0, -1.0)


#: (k, start in quarter periods, length in periods, orientation): short and long,
#: inflectional (k < 1) and not, both orientations, general S and φ
CASES = [
    (0.05, 0.0, 0.5, 1), (0.05, 0.0, 1.5, 1), (0.05, 1.0, 1.2, -1), (0.05, 0.5, 2.5, 1),
    (0.3, 0.0, 1.0, 1), (0.3, 0.0, 1.2, -1), (0.3, 1.0, 0.8, 1), (0.3, 1.0, 1.2, 1),
    (0.3, 0.4, 3.0, -1), (0.5, 0.3, 1.6, 1), (0.5, 0.3, 0.6, 1), (0.7, 0.0, 0.5, -1),
    (0.7, 1.0, 1.2, 1), (0.7, 2.0, 1.5, 1), (0.7, 0.2, 0.25, 1), (0.95, 0.0, 1.0, 1),
    (0.95, 0.0, 0.5, -1), (0.95, 1.0, 0.7, 1), (0.99, 0.5, 2.0, 1), (1.5, 0.0, 3.0, 1),
    (1.5, 0.7, 1.5, -1), (3.0, 0.0, 2.0, 1), (8.0, 0.3, 0.8, 1), (0.2, 0.0, 4.0, 1),
]


@pytest.mark.parametrize("k, start, periods, sign", CASES)
def test_margin_agrees_with_the_finite_difference_hessian(k, start, periods, sign):
    e = piece(k, start, periods, sign=sign)
    ref = fd_margin(e)
    assert abs(ref) > 0.05, "an ambiguous case: choose another"
    assert is_stable(e) == (ref > 0)
    assert margin(e) == pytest.approx(ref, rel=1e-3, abs=1e-3)


def test_the_cases_hold_stable_and_unstable_pieces():
    verdicts = [is_stable(piece(k, a, p, sign=s)) for k, a, p, s in CASES]
    assert sum(verdicts) >= 8 and len(verdicts) - sum(verdicts) >= 8


def test_scale_orientation_and_position_do_not_matter():
    a = piece(0.6, 0.3, 1.3)
    lo, span = 0.3 * K(0.6), 5.2 * K(0.6)            # 1.3 periods = 5.2 quarter periods
    for s0, ell, S, phi in ((lo, span, 0.01, -2.0), (lo + span, -span, 500.0, 3.0)):
        b = Elastica(0.6, s0, ell, S, phi, -70.0, 5.0)  # ell < 0: traversed backwards
        assert margin(b) == pytest.approx(margin(a), rel=1e-9)


@pytest.mark.parametrize("k", [0.2, 0.6, 0.9])
def test_a_period_between_inflections_is_the_conjugate_point(k):
    # sliding along the curve, v = κ, keeps the chord, the length and (κ = 0 at both
    # inflections) the end tangents: Q has a null direction exactly at one period
    at = piece(k, 1.0, 1.0)
    assert abs(margin(at)) < 1e-8 and not is_stable(at)
    assert is_stable(piece(k, 1.0, 0.97)) and not is_stable(piece(k, 1.0, 1.03))
    assert fd_margin(piece(k, 1.0, 0.97), 300) > 0 > fd_margin(piece(k, 1.0, 1.03), 300)


def test_pieces_without_inflection_are_stable():
    # κ is a Jacobi field; without a zero on the piece Q > 0 (Jacobi / Picone)
    for k, periods in ((1.01, 4.0), (2.0, 6.0), (20.0, 3.0)):
        e = piece(k, 0.1, periods)
        assert margin(e) > 0.1 and margin(e) == pytest.approx(fd_margin(e), rel=1e-3)
    arc = CircularArc(math.inf, 0.0, 11.0, 2.0, 0.3)        # nearly two turns
    assert margin(arc) == pytest.approx(fd_margin(arc), rel=1e-3)
    assert margin(Elastica.line((0.0, 0.0), (3.0, 1.0))) == pytest.approx(4.0)


def _chain_distance(res, pts):
    """Largest distance of ``pts`` to dense polylines of the result's pieces (independent)."""
    dense = np.vstack([np.asarray(p.points(np.linspace(0.0, 1.0, 2001))) for p in res.elastica])
    d = np.hypot(pts[:, None, 0] - dense[None, :, 0], pts[:, None, 1] - dense[None, :, 1])
    return float(d.min(axis=1).max())


def _assert_stable_chain(res, pts, tol):
    assert res.converged, res.message
    assert all(res.stable) and len(res.stable) == len(res)
    assert [r["stable"] for r in res.table.rows] == res.stable
    for p in res.elastica:
        assert fd_margin(p, 300) > 0
    assert _chain_distance(res, pts) <= tol * (1 + 1e-6)


@pytest.fixture(scope="module")
def long_elastica():
    # one elastica of 1.6 periods: a single piece fits it exactly, and is unstable
    e = Elastica(0.5, 0.3 * K(0.5), 1.6 * 4 * K(0.5), 20.0, 0.2)
    return np.asarray(e.points(np.linspace(0.0, 1.0, 150)))


def test_an_unstable_piece_is_reported_and_split(long_elastica):
    plain = fit_piecewise(long_elastica, 0.5)
    assert len(plain) == 1 and plain.stable == [False]
    assert fd_margin(plain.elastica[0], 300) < -1.0
    assert plain.table.rows[0]["stable"] is False and "stable" in plain.table.columns
    assert plain.to_dict()["stable"] == [False]
    res = fit_piecewise(long_elastica, 0.5, stable_only=True)
    assert len(res) >= 2
    _assert_stable_chain(res, long_elastica, 0.5)
    for j in res.joins:
        assert j["point_gap"] < 1e-6 and abs(j["angle_difference"]) < 1e-6


def test_max_segments_reached_says_so(long_elastica):
    res = fit_piecewise(long_elastica, 0.5, stable_only=True, max_segments=1)
    assert len(res) == 1 and res.stable == [False] and not res.converged
    assert "not stable" in res.message and "max_segments = 1" in res.message


@pytest.mark.parametrize("make, tol", [(fig10_points, 1.0), (closed_points, 0.5)])
def test_stable_only_on_the_bench_curves(make, tol):
    pts = make(100 if make is fig10_points else 60)
    _assert_stable_chain(fit_piecewise(pts, tol, stable_only=True), pts, tol)


@pytest.mark.parametrize("bad", ["yes", 2, None, 0.5])
def test_a_bad_stable_only_is_refused(bad):
    with pytest.raises(ElasticaError, match="stable_only"):
        fit_piecewise(fig10_points(50), 1.0, stable_only=bad)


def test_discrete_rows_have_no_verdict(long_elastica):
    res = fit_piecewise(long_elastica, 0.5, model="discrete")
    assert res.stable == [None] * len(res) and len(res) >= 1
    assert all(r["stable"] is None for r in res.table.rows)
    assert "stable" in res.table.columns
