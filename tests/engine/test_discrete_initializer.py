"""The discrete initializer of §4.2 / §5 on exact discrete elastica and on degenerate input."""

import math

import numpy as np
import pytest

from freecad_elastica.engine.discrete import DiscreteElastica, discrete_initial_guess
from freecad_elastica.engine.errors import ElasticaError

# the three regimes of Fig. 1, each as a curve of length ≈ 5 whatever N is (h = 5/(N−1))
SHAPES = {
    "lemniscate-like": dict(phi=0.6, z=1.3, q=0.4, k=0.6),
    "looping": dict(phi=-1.1, z=1.1, q=-0.3, k=0.95),
    "non-inflectional": dict(phi=2.0, z=0.9, q=0.2, k=1.4),
}


def exact(name, n, length=5.0):
    return DiscreteElastica(x0=1.0, y0=-0.5, h=length / (n - 1), **SHAPES[name])


@pytest.mark.parametrize("name", sorted(SHAPES))
@pytest.mark.parametrize("n", [20, 50, 200])
def test_affine_step_is_exact_on_discrete_elastica(name, n):
    e = exact(name, n)
    st = discrete_initial_guess(e.points(n))
    assert st.residuals["R1"] < 1e-9  # (5.13) holds exactly, so its least squares is exact
    assert abs(math.remainder(st.phi - e.phi, 2 * math.pi)) < 1e-9
    assert st.mu_over_A == pytest.approx(e.mu() / e.A(), rel=1e-9)
    g = e.points(n)
    u = math.sin(e.phi) * g[1:-1, 0] - math.cos(e.phi) * g[1:-1, 1]
    assert np.allclose(st.alpha, e.curvature(n) - e.mu() / e.A() * u, rtol=0, atol=1e-8)
    assert set(st.residuals) == {"R1", "R2", "R3", "R4"}
    assert all(math.isfinite(v) and v >= 0 for v in st.residuals.values())


@pytest.mark.parametrize("name", sorted(SHAPES))
def test_start_approaches_the_curve_as_h_shrinks(name):
    """(4.12) and z ≈ √(μ/A) are first-order steps, so the start is O(h²) away."""
    dist = []
    for n in (20, 50, 200):
        e = exact(name, n)
        st = discrete_initial_guess(e.points(n))
        assert st.elastica.points(n).shape == (n, 2)
        assert st.k == pytest.approx(e.k, rel=0.1)
        dist.append(np.max(np.hypot(*(st.elastica.points(n) - e.points(n)).T)) / 5.0)
    assert dist[0] < 0.02
    assert dist[2] < dist[1] < dist[0]
    assert dist[0] / dist[2] > 30  # second order would give 110


def test_inflectional_and_not_are_told_apart():
    for name, inflectional in (("lemniscate-like", True), ("non-inflectional", False)):
        st = discrete_initial_guess(exact(name, 80).points(80))
        assert (st.k < 1) == inflectional


def test_straight_polyline_starts_as_a_line():
    pts = np.column_stack([np.linspace(0, 3, 12), 0.5 * np.linspace(0, 3, 12)])
    st = discrete_initial_guess(pts)
    assert st.k == 0.0
    assert np.max(np.abs(st.elastica.points(12) - pts)) < 1e-12


def test_polyline_on_a_circle_starts_near_it():
    a = np.linspace(0, 1.5, 40)
    pts = np.column_stack([np.cos(a), np.sin(a)])
    st = discrete_initial_guess(pts)
    assert st.residuals["R4"] < 1e-3
    assert np.max(np.abs(np.hypot(*st.elastica.points(40).T) - 1)) < 1e-2


def test_folded_polyline_is_refused():
    with pytest.raises(ElasticaError, match="turns back"):
        discrete_initial_guess([[0, 0], [1, 0], [0, 0.0], [0, 1], [0, 2]])
