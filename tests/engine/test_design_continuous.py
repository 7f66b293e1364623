"""As N grows the classical design converges to the continuous elastica with the same ends.

Two references:

1. The continuous free-length problem min ∫(ακ² + β) ds with the same end
   points and tangents, solved here by scipy's solve_bvp from a cubic
   Hermite start (nothing from the engine): the continuum limit of (2),
   ψ'' = (λ₂ cos ψ − λ₁ sin ψ)/(2α), with the integral condition
   −α∫κ² ds + βS + λ₁L = 0 from the l-equation.
   Measured (Fig. 5 case, L = 6): distance 0.254, 0.125, 0.062, 0.031,
   0.0154, 0.0077 for N = 16 … 512 — first order in 1/N.  A likely
   reason: the given angles fix whole straight end links of length l, and
   (1) sums β·l over the N joints while the polyline has N + 1 links.
   The multipliers converge as well: second order in the Fig. 5 case (λ₁ − λ₁^cont: 2.4e-4, 5.9e-5,
   1.5e-5 for N = 64, 128, 256), first order in the second case.
2. The engine's continuous ``fit`` (lead's module) with fixed end points and
   tangents (the given angles), fitted to the design's vertices.  Measured
   max_distance (Fig. 5 case): 0.408, 0.176, 0.083, 0.040, 0.020 for
   N = 8 … 128; (Ψ₀ = 135°, Ψ_N = −90°, L = 10): 0.885, 0.300, 0.143,
   0.068, 0.033.
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_bvp

from freecad_elastica.engine.design import design

D = math.radians
CASES = [(D(45), D(-135), 6.0), (D(135), D(-90), 10.0)]


def continuous_elastica(p0, pN, L, alpha=1.0, beta=1.0):
    def f(t, y, p):
        _, _, psi, k, _ = y
        l1, l2, S = p
        return np.vstack((S * np.cos(psi), S * np.sin(psi), S * k,
                          S * (l2 * np.cos(psi) - l1 * np.sin(psi)) / (2 * alpha), S * k * k))

    def bc(ya, yb, p):
        l1, _, S = p
        return np.array([ya[0], ya[1], ya[2] - p0, ya[4], yb[0] - L, yb[1], yb[2] - pN,
                         -alpha * yb[4] + beta * S + l1 * L])

    t = np.linspace(0, 1, 101)
    T = 1.5 * L
    h = np.column_stack((2 * t ** 3 - 3 * t ** 2 + 1, t ** 3 - 2 * t ** 2 + t,
                         -2 * t ** 3 + 3 * t ** 2, t ** 3 - t ** 2))
    P = (np.outer(h[:, 1], T * np.array([math.cos(p0), math.sin(p0)]))
         + np.outer(h[:, 2], [L, 0.0]) + np.outer(h[:, 3], T * np.array([math.cos(pN), math.sin(pN)])))
    dP = np.gradient(P, t, axis=0)
    S = np.trapz(np.hypot(*dP.T), t)
    psi = np.unwrap(np.arctan2(dP[:, 1], dP[:, 0]))
    psi += p0 - psi[0]
    y0 = np.vstack((P[:, 0], P[:, 1], psi, np.gradient(psi, t) / S, np.zeros_like(t)))
    sol = solve_bvp(f, bc, t, y0, p=[-beta, 0.0, S], tol=1e-10, max_nodes=200000)
    assert sol.status == 0, sol.message
    return sol


def _to_polyline(P, Q):
    a, ab = Q[:-1], Q[1:] - Q[:-1]
    worst = 0.0
    for p in P:
        t = np.clip(((p - a) * ab).sum(1) / (ab * ab).sum(1), 0.0, 1.0)
        worst = max(worst, float(np.min(np.hypot(*(a + t[:, None] * ab - p).T))))
    return worst


@pytest.mark.parametrize("p0,pN,L", CASES)
def test_classical_design_converges_to_continuous_elastica(p0, pN, L):
    sol = continuous_elastica(p0, pN, L)
    ref = sol.sol(np.linspace(0, 1, 8001))[:2].T
    lam1, lam2, S = sol.p
    dist, dlam, dlen = [], [], []
    for N in (16, 32, 64, 128):
        r = design((0, 0), p0, (L, 0), pN, N, beta=1.0)
        assert r.converged
        dist.append(max(_to_polyline(r.points, ref), _to_polyline(ref[::8], r.points)))
        dlam.append(abs(r.multipliers["lambda1"] - lam1) + abs(r.multipliers["lambda2"] - lam2))
        dlen.append(N * r.link_length - S)
    ratios = np.array(dist[:-1]) / np.array(dist[1:])
    assert np.all((ratios > 1.8) & (ratios < 2.2)), dist          # first order
    assert dist[-1] < 0.01 * L
    lam_ratios = np.array(dlam[:-1]) / np.array(dlam[1:])
    assert np.all(lam_ratios > 1.8), dlam                         # at least first order
    len_ratios = np.abs(dlen[:-1]) / np.abs(dlen[1:])
    assert np.all(len_ratios > 1.8) and abs(dlen[-1]) < 0.005 * S, dlen


def _lead_fit():
    try:
        from freecad_elastica.engine import fit
    except ImportError as exc:
        pytest.skip("freecad_elastica.engine.fit (the lead's continuous fit) is not importable "
                    "yet: %s" % exc)
    if not callable(fit):           # the submodule engine/fit.py, before __init__ exports fit()
        fit = fit.fit
    return fit


@pytest.mark.parametrize("p0,pN,L", CASES[:1])
def test_continuous_fit_to_design_shrinks_with_N(p0, pN, L):
    fit = _lead_fit()
    dist = []
    for N in (16, 64):              # the fit takes seconds; two sizes show the trend
        r = design((0, 0), p0, (L, 0), pN, N, beta=1.0)
        fr = fit(r.points, fix_endpoints=True, fix_tangents=True, tangents=(p0, pN))
        assert fr.converged, fr.message
        dist.append(fr.max_distance)
    assert dist[-1] < dist[0] / 3.0, dist       # first order: 0.176 → 0.040 measured
    assert dist[-1] < 0.01 * L, dist
