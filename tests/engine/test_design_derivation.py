"""The engine's systems are the gradients of the paper's Lagrangians; its Jacobians are right.

The Lagrangians G (§2, §4, §6.1) and F (§3, §5, §6.2) are written here from
the energies (1), (3), (5), (7), (9), (11) and differentiated by central
differences.  This checks the printed systems (and our reading of the
misprints in (10)–(12), see min_variation.py) independently of their
derivation.  Finally, for small N, an independent SLSQP minimisation of the
energy under the closing constraints lands on design()'s answer.
"""

import math

import numpy as np
import pytest
from scipy.optimize import minimize

from freecad_elastica.engine.design import design
from freecad_elastica.engine.design.euclidean import EuclideanSystem
from freecad_elastica.engine.design.min_variation import (MinVariationSystem,
                                                          SimilarityMinVariationSystem)
from freecad_elastica.engine.design.similarity import SimilaritySystem

RNG = np.random.default_rng(7)
N, PSI0, PSIN, L = 7, 0.9, -0.6, 5.0


def _energy_euclid(psi, l, alpha, beta, K, m):
    th = np.diff(psi)
    return np.sum(alpha * (th / (l * K)) ** (2 * m) + beta) * l


def _energy_mv(psi, l, alpha, beta, turns):
    e = np.concatenate(([psi[0] - turns[0]], psi, [psi[-1] + turns[1]]))
    D = e[2:] - 2 * e[1:-1] + e[:-2]
    return np.sum(alpha * (D / l ** 2) ** 2 + beta) * l


def _full(inner):
    return np.concatenate(([PSI0], inner, [PSIN]))


def _grad(f, x, h=1e-6):
    g = np.empty_like(x)
    for i in range(len(x)):
        e = np.zeros_like(x)
        e[i] = h
        g[i] = (f(x + e) - f(x - e)) / (2 * h)
    return g


def _sample_x(n_mult, free_length, l=0.8):
    inner = np.linspace(PSI0, PSIN, N + 1)[1:-1] + 0.1 * RNG.standard_normal(N - 1)
    mult = RNG.standard_normal(n_mult)
    return np.concatenate((inner, mult, [l] if free_length else []))


EUCLID = [
    ("(2)", lambda: EuclideanSystem(N, PSI0, PSIN, L, 1.3, 0.7), dict(K=1.0, m=1)),
    ("(6)", lambda: EuclideanSystem(N, PSI0, PSIN, L, 1.3, 0.7, K=0.6, m=3), dict(K=0.6, m=3)),
]


@pytest.mark.parametrize("name,make,km", EUCLID)
def test_euclidean_system_is_lagrangian_gradient(name, make, km):
    system = make()
    x = _sample_x(2, True)

    def G(y):
        psi, l = _full(y[:N - 1]), y[-1]
        return (_energy_euclid(psi, l, 1.3, 0.7, km["K"], km["m"])
                + y[-3] * (l * np.cos(psi).sum() - L) + y[-2] * l * np.sin(psi).sum())

    g = _grad(G, x)
    r = system.residual(x)
    l = x[-1]
    assert np.allclose(g[:N - 1] / l, r[:N - 1], rtol=1e-6, atol=1e-7), name
    assert g[N - 1] == pytest.approx(r[N - 1], abs=1e-7)
    assert g[N] == pytest.approx(l * r[N], abs=1e-7)          # ∂G/∂λ₂ = l Σ sin
    assert g[N + 1] == pytest.approx(r[N + 1], rel=1e-6, abs=1e-7)


def test_min_variation_system_is_lagrangian_gradient():
    turns = (0.1, -0.05)
    system = MinVariationSystem(N, PSI0, PSIN, L, 1.3, 0.7, turns)
    x = _sample_x(2, True)

    def G(y):
        psi, l = _full(y[:N - 1]), y[-1]
        return (_energy_mv(psi, l, 1.3, 0.7, turns)
                + y[-3] * (l * np.cos(psi).sum() - L) + y[-2] * l * np.sin(psi).sum())

    g = _grad(G, x)
    r = system.residual(x)
    l = x[-1]
    assert np.allclose(g[:N - 1] / l, r[:N - 1], rtol=1e-6, atol=1e-6)
    assert g[N + 1] == pytest.approx(r[N + 1], rel=1e-6, abs=1e-6)  # uses (N + 1)β


@pytest.mark.parametrize("mv", [False, True])
def test_similarity_systems_are_lagrangian_gradients(mv):
    turns = (0.03, 0.02)
    if mv:
        system = SimilarityMinVariationSystem(N, PSI0, PSIN, 1.3, 0.7, turns)
    else:
        system = SimilaritySystem(N, PSI0, PSIN, 1.3, 0.7, K=0.5, m=2)
    x = _sample_x(1, False)

    def F(y):
        psi = _full(y[:N - 1])
        if mv:
            e = np.concatenate(([psi[0] - turns[0]], psi, [psi[-1] + turns[1]]))
            bend = 1.3 * np.sum((e[2:] - 2 * e[1:-1] + e[:-2]) ** 2)
        else:
            bend = 1.3 * np.sum((np.diff(psi) / 0.5) ** 4)
        return bend + 0.7 / np.cos(psi).sum() + y[-1] * np.sin(psi).sum()

    assert np.allclose(_grad(F, x), system.residual(x), rtol=1e-6, atol=1e-7)


@pytest.mark.parametrize("system,free", [
    (EuclideanSystem(N, PSI0, PSIN, L, 1.3, 0.7), True),
    (EuclideanSystem(N, PSI0, PSIN, L, 1.3, 0.7, K=0.6, m=5), True),
    (SimilaritySystem(N, PSI0, PSIN, 1.3, 0.7, K=0.5, m=3), False),
    (MinVariationSystem(N, PSI0, PSIN, L, 1.3, 0.7, (0.1, 0.2)), True),
    (SimilarityMinVariationSystem(N, PSI0, PSIN, 1.3, 0.7, (0.1, 0.2)), False),
])
def test_jacobians_match_finite_differences(system, free):
    x = _sample_x(system.n_multipliers, free)
    J = system.jacobian(x)
    h = 1e-6
    for i in range(len(x)):
        e = np.zeros_like(x)
        e[i] = h
        col = (system.residual(x + e) - system.residual(x - e)) / (2 * h)
        assert np.allclose(J[:, i], col, rtol=1e-5, atol=1e-6), i


def _slsqp(kind, psi0, psiN, Lx, n, alpha, beta, start):
    """Minimise the energy directly (no optimality system) from a perturbed start."""
    if kind in ("classical", "min_variation"):
        def parts(y):
            return _full2(y[:-1], psi0, psiN), y[-1]
        if kind == "classical":
            energy = lambda y: _energy_euclid(parts(y)[0], parts(y)[1], alpha, beta, 1.0, 1)
        else:
            energy = lambda y: _energy_mv(parts(y)[0], parts(y)[1], alpha, beta, (0.0, 0.0))
        cons = [{"type": "eq", "fun": lambda y: parts(y)[1] * np.cos(parts(y)[0]).sum() - Lx},
                {"type": "eq", "fun": lambda y: np.sin(parts(y)[0]).sum()}]
    else:
        def energy(y):
            psi = _full2(y, psi0, psiN)
            return alpha * np.sum(np.diff(psi) ** 2) + beta / np.cos(psi).sum()
        cons = [{"type": "eq", "fun": lambda y: np.sin(_full2(y, psi0, psiN)).sum()}]
    res = minimize(energy, start, method="SLSQP", constraints=cons,
                   options={"ftol": 1e-12, "maxiter": 1000})
    return res


def _full2(inner, a, b):
    return np.concatenate(([a], inner, [b]))


@pytest.mark.parametrize("kind,psi0,psiN,Lx,n,beta", [
    ("classical", math.radians(135), math.radians(-90), 10.0, 12, 1.0),
    ("min_variation", math.radians(60), math.radians(-60), 10.0, 10, 1.0),
    ("similarity", math.radians(135), math.radians(45), 1.0, 12, 0.0),
])
def test_independent_minimisation_agrees(kind, psi0, psiN, Lx, n, beta):
    r = design((0, 0), psi0, (Lx, 0), psiN, n, kind=kind, beta=beta)
    assert r.converged
    rng = np.random.default_rng(3)
    y0 = r.paper_angles[1:-1] + 0.05 * rng.standard_normal(n - 1)
    if kind != "similarity":
        y0 = np.concatenate((y0, [r.paper_link_length * 1.02]))
    res = _slsqp(kind, psi0, psiN, Lx, n, 1.0, beta, y0)
    assert res.success, res.message
    assert res.fun >= r.energy - 1e-7
    assert res.fun == pytest.approx(r.energy, rel=1e-6)
    assert np.allclose(res.x[:n - 1], r.paper_angles[1:-1], atol=1e-4)
