"""The closed-form discrete elastica (3.18)–(3.21): recurrence, conserved quantity, affine
relation, an independent forward iteration of (3.4), and the exact Jacobian."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from freecad_elastica.engine.discrete import DiscreteElastica
from freecad_elastica.engine.continuous import elliptic
from freecad_elastica.engine.discrete.potential import theta_partials, theta_potential
from freecad_elastica.engine.errors import ElasticaError

# one elastica per regime of Fig. 1: k < 0.9089…, 0.9089… < k < 1, k > 1; and z < 0
REGIMES = {
    "lemniscate-like": dict(x0=1.0, y0=-2.0, h=0.07, phi=0.6, z=1.3, q=0.4, k=0.6),
    "looping": dict(x0=0.0, y0=0.5, h=0.05, phi=-1.1, z=2.0, q=-0.3, k=0.95),
    "non-inflectional": dict(x0=3.0, y0=1.0, h=0.1, phi=2.0, z=0.9, q=0.2, k=1.4),
    "non-inflectional-cw": dict(x0=3.0, y0=1.0, h=0.1, phi=2.0, z=-0.9, q=0.2, k=1.4),
}
N = 120


def _eps(e):
    return e.h ** 2 * e.mu() / 4.0


@pytest.mark.parametrize("name", sorted(REGIMES))
def test_recurrence_3_5_and_conserved_quantity_3_10(name):
    e = DiscreteElastica(**REGIMES[name])
    t = e.theta(N) - e.phi  # (3.5) and (3.10) are written for φ = 0
    eps = _eps(e)
    r = (np.sin((t[2:] - 2 * t[1:-1] + t[:-2]) / 4)
         + eps * np.sin((t[2:] + 2 * t[1:-1] + t[:-2]) / 4))
    assert np.max(np.abs(r)) < 1e-12
    A = np.cos((t[1:] - t[:-1]) / 2) + eps * np.cos((t[1:] + t[:-1]) / 2)
    assert np.ptp(A) < 1e-12
    assert np.allclose(e.conserved_quantity(N), A, atol=1e-15, rtol=0)
    assert abs(e.A() - A[0]) < 1e-15


def test_regimes_are_what_they_claim():
    # k > 1 turns without bound (continuous branch), k < 1 keeps |θ − φ| <= 2 arcsin k
    t = DiscreteElastica(**REGIMES["non-inflectional"]).theta(400)
    assert np.all(np.diff(t) > 0) and t[-1] - t[0] > 4 * math.pi
    assert np.max(np.abs(np.diff(t))) < 0.5  # no 2π jumps: the branch is continuous
    tc = DiscreteElastica(**REGIMES["non-inflectional-cw"]).theta(400)
    assert np.all(np.diff(tc) < 0)
    for name in ("lemniscate-like", "looping"):
        e = DiscreteElastica(**REGIMES[name])
        assert np.max(np.abs(e.theta(400) - e.phi)) <= 2 * math.asin(e.k) + 1e-12


@pytest.mark.parametrize("name", sorted(REGIMES))
def test_affine_relation_5_13(name):
    """κₙ − (μ/A)·uₙ is constant, κₙ at vertex γₙ paired with uₙ at the same vertex."""
    e = DiscreteElastica(**REGIMES[name])
    g = e.points(N)
    u = math.sin(e.phi) * g[:, 0] - math.cos(e.phi) * g[:, 1]  # (4.9)
    alpha = e.curvature(N) - e.mu() / e.A() * u[1:-1]
    assert np.ptp(alpha) < 1e-10
    # the shifted pairing (κₙ with uₙ₊₁) is not constant: the alignment matters
    assert np.ptp(e.curvature(N) - e.mu() / e.A() * u[2:]) > 1e-3


def _forward_iteration(theta0, theta1, eps, count):
    """θₙ₊₁ from (3.4), no elliptic functions: tan((θₙ₊₁ + θₙ₋₁)/4) = ρ·tan(θₙ/2)."""
    rho = (1 - eps) / (1 + eps)
    th = [theta0, theta1]
    for _ in range(count - 2):
        a, b = th[-2], th[-1]
        base = 4 * math.atan2(rho * math.sin(b / 2), math.cos(b / 2)) - a
        guess = 2 * b - a  # continuity picks the branch: (3.4) fixes θₙ₊₁ mod 4π
        th.append(base + 4 * math.pi * round((guess - base) / (4 * math.pi)))
    return np.array(th)


@pytest.mark.parametrize("name", sorted(REGIMES))
def test_independent_forward_iteration_agrees_with_closed_form(name):
    e = DiscreteElastica(**REGIMES[name])
    t = e.theta(N) - e.phi
    it = _forward_iteration(t[0], t[1], _eps(e), N)
    assert np.max(np.abs(it - t)) < 1e-9
    # and the points rebuilt from the iterated θ by γₙ = γₙ₋₁ + h·Tₙ₋₁
    psi = 0.5 * (it[1:] + it[:-1]) + e.phi
    g = np.vstack([[e.x0, e.y0], [e.x0, e.y0] + e.h * np.cumsum(
        np.column_stack([np.cos(psi), np.sin(psi)]), axis=0)])
    assert np.max(np.abs(g - e.points(N))) < 1e-9


def test_links_have_length_h_and_start_at_gamma0():
    e = DiscreteElastica(**REGIMES["looping"])
    g = e.points(50)
    assert np.allclose(g[0], [e.x0, e.y0], atol=0)
    assert np.max(np.abs(np.hypot(*np.diff(g, axis=0).T) - e.h)) < 1e-15
    assert e.length(50) == pytest.approx(49 * e.h)


def _pendulum_sensitivity(u, k):
    """∂θ/∂k of θ'' = −sin θ, θ(0) = 0, θ'(0) = 2k, integrated independently (LSODA)."""
    def rhs(_, y):
        return [y[1], -math.sin(y[0]), y[3], -math.cos(y[0]) * y[2]]
    sol = solve_ivp(rhs, (0, u), [0, 2 * k, 0, 2], method="LSODA", rtol=1e-12, atol=1e-14)
    return sol.y[0, -1] / 2, sol.y[2, -1] / 2


@pytest.mark.parametrize("k", [0.0, 0.3, 0.97, 1.0 - 1e-7, 1.0, 1.0 + 1e-7, 1.0 + 1e-4, 1.6, 7.0])
def test_theta_k_matches_the_pendulum_sensitivity(k):
    for u in (0.4, 1.7, 3.1):
        theta, theta_u, theta_k = theta_partials(np.array([u]), k)
        ref_theta, ref_k = _pendulum_sensitivity(u, k)
        assert theta[0] == pytest.approx(ref_theta, abs=1e-9)
        assert theta_k[0] == pytest.approx(ref_k, rel=1e-8, abs=1e-9)
    if k == 1.0:  # exact limit of the 0/0 closed form
        uu = np.linspace(-4, 4, 9)
        assert np.allclose(theta_partials(uu, 1.0)[2],
                           (uu / np.cosh(uu) + np.sinh(uu)) / 2, atol=1e-10)


def test_branch_for_k_above_one_is_the_continuous_amplitude():
    u = np.linspace(-30, 30, 601)
    for k in (1.0001, 1.3, 4.0):
        th = theta_potential(u, k)
        assert np.max(np.abs(th - elliptic.amplitude(k * u, 1.0 / k))) < 1e-12
        assert np.all(np.diff(th) > 0)
        assert np.max(np.abs(np.sin(th) - k * elliptic.jacobi(u, k)[0])) < 1e-12  # (3.20)


def test_theta_is_continuous_across_k_equal_one():
    u = np.linspace(-3, 3, 13)
    below = theta_partials(u, 1 - 1e-9)
    above = theta_partials(u, 1 + 1e-9)
    for a, b in zip(below, above):
        assert np.max(np.abs(a - b)) < 1e-7


@pytest.mark.parametrize("params", list(REGIMES.values()) + [
    dict(x0=0.2, y0=0.1, h=0.08, phi=0.3, z=1.1, q=0.5, k=1.0 + 1e-6)])
def test_jacobian_matches_richardson_differences(params):
    e = DiscreteElastica(**params)
    n = 40
    J = e.jacobian(n)
    p = e.params

    def central(j, d):
        pp, pm = p.copy(), p.copy()
        pp[j] += d
        pm[j] -= d
        return (DiscreteElastica(*pp).points(n) - DiscreteElastica(*pm).points(n)) / (2 * d)

    for j in range(7):
        d = 1e-4 * max(1.0, abs(p[j]))
        ref = (4 * central(j, d / 2) - central(j, d)) / 3  # O(d⁴)
        scale = max(1.0, np.max(np.abs(ref)))
        assert np.max(np.abs(J[:, :, j] - ref)) < 1e-7 * scale, j


def test_straight_line_is_k_zero():
    e = DiscreteElastica(x0=0, y0=0, h=0.5, phi=0.25, z=1.0, q=0.3, k=0.0)
    g = e.points(10)
    assert np.allclose(g[:, 1], math.tan(0.25) * g[:, 0], atol=1e-14)
    assert np.all(e.curvature(10) == 0.0)


def test_bad_parameters_raise():
    base = REGIMES["looping"]
    for key, bad in (("h", 0.0), ("h", -1.0), ("k", -0.1), ("q", math.nan), ("z", "x")):
        with pytest.raises(ElasticaError, match=key):
            DiscreteElastica(**{**base, key: bad})
    e = DiscreteElastica(**base)
    for n in (1, 2.5, True):
        with pytest.raises(ElasticaError, match="N"):
            e.points(n)


def test_dict_round_trip_and_positional_order():
    e = DiscreteElastica(**REGIMES["looping"])
    d = e.to_dict()
    assert DiscreteElastica.from_dict(d).params.tolist() == e.params.tolist()
    f = DiscreteElastica(*[REGIMES["looping"][k] for k in ("x0", "y0", "h", "phi", "z", "q", "k")])
    assert np.array_equal(f.points(7), e.points(7))
