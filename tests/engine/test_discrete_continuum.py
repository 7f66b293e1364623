"""Continuum limit: discrete elastica converge at second order to a continuous elastica.

The continuous elastica is generated here independently of the engine, by integrating
ψ'' = −μ·sin(ψ − φ) (2.1) with γ' = (cos ψ, sin ψ) to 1e-12 (SciPy's DOP853)."""

import math

import numpy as np
from scipy.integrate import solve_ivp

from freecad_elastica.engine import DiscreteElastica, fit_discrete

MU, PHI, PSI0, KAPPA0, LENGTH = 1.0 / 900.0, 0.3, 0.9, 0.06, 84.0


def continuous(samples):
    def rhs(_, y):
        return [math.cos(y[2]), math.sin(y[2]), y[3], -MU * math.sin(y[2] - PHI)]
    s = np.linspace(0.0, LENGTH, samples)
    sol = solve_ivp(rhs, (0.0, LENGTH), [0.0, 0.0, PSI0, KAPPA0], method="DOP853",
                    t_eval=s, rtol=1e-12, atol=1e-12)
    return sol.y[:2].T, sol.y[2]


def distance_to_polyline(points, poly):
    a, d = poly[:-1], np.diff(poly, axis=0)
    dd = np.einsum("ij,ij->i", d, d)
    out = []
    for p in points:
        t = np.clip(np.einsum("ij,ij->i", p - a, d) / dd, 0.0, 1.0)
        out.append(np.min(np.hypot(*(a + t[:, None] * d - p).T)))
    return max(out)


def test_fitted_discrete_elastica_converge_at_second_order():
    fine, _ = continuous(8001)
    dist = []
    for n in (11, 21, 41, 81):
        r = fit_discrete(fine, n)
        assert r.converged
        dist.append(distance_to_polyline(r.points, fine) / LENGTH)
    orders = [math.log(dist[i] / dist[i + 1]) / math.log(2.0) for i in range(3)]
    assert dist[-1] < 1e-5
    assert all(o > 1.5 for o in orders), orders
    assert 1.7 < orders[-1] < 2.3, orders  # 1.82, 1.91, 1.95 at N = 81, 161, 321


def test_vertex_angles_sample_the_continuous_tangent():
    """θₙ of the fitted discrete elastica approximates ψ(nh), the continuous tangent angle at
    the vertex (the decision behind the fixed-tangent condition θ₀ = τ₀)."""
    errs = []
    for n in (21, 41, 81):
        pts, psi = continuous(n)
        theta = fit_discrete(pts, n).elastica.theta(n)
        gap = theta - psi
        errs.append(np.max(np.abs(gap - 2 * math.pi * np.round(gap / (2 * math.pi)))))
    assert errs[2] < errs[1] < errs[0] < 1e-2
    assert math.log(errs[1] / errs[2]) / math.log(2.0) > 1.5, errs
