"""The local-minimum check against a finite-difference Hessian of an independently written Lagrangian."""

import math

import numpy as np
import pytest
from scipy.linalg import null_space

from freecad_elastica.engine.design import design
from freecad_elastica.engine.design import solve as S
from freecad_elastica.engine.design.api import _parameters
from freecad_elastica.engine.design.second_order import reduced_hessian_eigenvalues

D = math.radians


def _mv_energy(psi, l, a, b):
    e = np.concatenate(([psi[0]], psi, [psi[-1]]))          # θ₀ = θ_{N+1} = 0
    Dd = e[2:] - 2 * e[1:-1] + e[:-2]
    return np.sum(a * (Dd / l ** 2) ** 2 + b) * l


def _hess(f, y, h=1e-4):
    n = len(y)
    H = np.empty((n, n))
    for i in range(n):
        for j in range(n):
            ei, ej = np.eye(n)[i] * h, np.eye(n)[j] * h
            H[i, j] = (f(y + ei + ej) - f(y + ei - ej) - f(y - ei + ej) + f(y - ei - ej)) / (4 * h * h)
    return H


def _jac(f, y, h=1e-6):
    return np.column_stack([(f(y + e) - f(y - e)) / (2 * h) for e in np.eye(len(y)) * h])


def fd_reduced_eigenvalues(kind, psi0, psiN, L, a, b, psi_inner, lam, l):
    """Reduced Hessian from the energies (1), (3), (9), written here, by finite differences."""
    full = lambda y: np.concatenate(([psi0], y, [psiN]))
    if kind in ("classical", "min_variation"):
        def energy(y):
            psi, ll = full(y[:-1]), y[-1]
            if kind == "classical":
                return np.sum(a * (np.diff(psi) / ll) ** 2 + b) * ll
            return _mv_energy(psi, ll, a, b)

        def cons(y):
            psi, ll = full(y[:-1]), y[-1]
            return np.array([ll * np.cos(psi).sum() - L, ll * np.sin(psi).sum()])

        y = np.append(psi_inner, l)
        G = lambda y: energy(y) + lam[0] * cons(y)[0] + lam[1] * cons(y)[1]
    else:
        cons = lambda y: np.array([np.sin(full(y)).sum()])
        G = lambda y: (a * np.sum(np.diff(full(y)) ** 2) + b / np.cos(full(y)).sum()
                       + lam[0] * np.sin(full(y)).sum())
        y = np.asarray(psi_inner, float)
    Z = null_space(_jac(cons, y))
    H = _hess(G, y)
    return np.linalg.eigvalsh(Z.T @ (0.5 * (H + H.T)) @ Z)


@pytest.mark.parametrize("kind,beta,psiN", [("classical", 1.0, -90), ("min_variation", 1.0, 45),
                                            ("similarity", 0.0, -45)])
def test_engine_reduced_hessian_matches_finite_differences(kind, beta, psiN):
    r = design((0, 0), D(135), (10, 0), D(psiN), 12, kind=kind, beta=beta)
    assert r.converged and r.local_minimum
    lam = [r.multipliers[k] for k in sorted(r.multipliers)]
    ev_fd = fd_reduced_eigenvalues(kind, D(135), D(psiN), 10.0, 1.0, beta,
                                   r.paper_angles[1:-1], lam, r.paper_link_length)
    attempt, _ = S.solve(kind, _parameters(kind, 12, 1.0, beta, None, None, (0, 0), 10.0,
                                           D(135), D(psiN)))
    ev = reduced_hessian_eigenvalues(attempt.system, attempt.x)
    assert np.allclose(np.sort(ev), np.sort(ev_fd), rtol=1e-3, atol=1e-4 * np.max(np.abs(ev)))
    assert ev_fd.min() > 0


def test_saddle_found_from_the_paper_start_is_recognised_and_not_returned():
    """Fig. 23, Ψ_N = −135°: Newton from the §6.1.1 start lands on a saddle of twice the energy."""
    p = _parameters("min_variation", 32, 1.0, 1.0, None, None, (0, 0), 10.0, D(135), D(-135))
    first = next(S._min_variation_attempts(p))
    assert first.ok
    psi, mu, l = first.system.unpack(first.x)
    ev_fd = fd_reduced_eigenvalues("min_variation", D(135), D(-135), 10.0, 1.0, 1.0, psi[1:-1],
                                   [mu["lambda1"], mu["lambda2"]], l)
    assert ev_fd.min() < 0 and not first.local_minimum
    r = design((0, 0), D(135), (10, 0), D(-135), 32, kind="min_variation", beta=1.0)
    assert r.local_minimum and r.energy < 0.5 * first.system.energy(first.x)
