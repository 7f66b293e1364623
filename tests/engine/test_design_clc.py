"""With m = 100 the curvature-limited design approaches the analytic circle-line-circle path.

The analytic path is built here from the paper's own geometry of §4.1
(Fig. 11: interior tangent, centre C₁ = (R sin Ψ₀, −R cos Ψ₀), tangent
points A, B from tan α = (−bc + e√(b² + c² − e²)) / (b² − e²); Fig. 12:
exterior tangent between C₁ and C₂ = (L + R sin Ψ_N, −R cos Ψ_N)), not from
the engine.  Note: the closed-form length printed after Fig. 11 disagrees
with the printed coordinates of A and B (27.57 vs 20.51 for the Fig. 15
case); the coordinates are used.

Measured (N: symmetric Hausdorff distance, Fig. 16 case, L = 15, R = 2.5, m = 100):
16: 0.61, 32: 0.35, 64: 0.22, 128: 0.155, 256: 0.123.  The remainder is the
finite m: at the optimum the turns stay near 0.975·lK (the penalty is
traded against length), so the arcs are a little wider than R = 1/K;
m = 300 halves the distance at N = 256.
"""

import math

import numpy as np
import pytest

from freecad_elastica.engine.design import design
from freecad_elastica.engine.design.initial_guess import shortest_clc

D = math.radians
K = 0.4
R = 1.0 / K


def _arc(center, radius, a_from, a_to, n=800):
    t = np.linspace(a_from, a_to, n)
    return center + radius * np.column_stack((np.cos(t), np.sin(t)))


def fig11_path(p0, pN, L):
    """RSL with interior tangent (Ψ₀, Ψ_N ≥ 0), from the paper's formulas; (points, length)."""
    b = L - R * (math.sin(p0) + math.sin(pN))
    c = R * (math.cos(p0) + math.cos(pN))
    e = 2 * R
    al = math.atan((-b * c + e * math.sqrt(b * b + c * c - e * e)) / (b * b - e * e))
    C1 = np.array([R * math.sin(p0), -R * math.cos(p0)])
    C2 = np.array([L - R * math.sin(pN), R * math.cos(pN)])
    A = np.array([R * (math.sin(p0) + math.sin(al)), R * (-math.cos(p0) + math.cos(al))])
    B = np.array([L - R * (math.sin(pN) + math.sin(al)), R * (math.cos(pN) - math.cos(al))])
    # polar angles about the centres: P₀ sits at p0 + 90°, A at 90° − α (clockwise arc);
    # B at −90° − α, the end at pN − 90° (counter-clockwise arc)
    arc1 = _arc(C1, R, p0 + math.pi / 2, math.pi / 2 - al)
    arc2 = _arc(C2, R, -math.pi / 2 - al, pN - math.pi / 2)
    assert np.allclose(arc1[-1], A) and np.allclose(arc2[0], B)
    length = R * (p0 + pN + 2 * al) + float(np.hypot(*(B - A)))
    return np.vstack((arc1, np.linspace(A, B, 400), arc2)), length


def fig12_path(p0, pN, L):
    """RSR with exterior tangent (Ψ₀ ≥ 0 ≥ Ψ_N); the paper's length formula."""
    C1 = np.array([R * math.sin(p0), -R * math.cos(p0)])
    C2 = np.array([L + R * math.sin(pN), -R * math.cos(pN)])
    g = math.atan2(*(C2 - C1)[::-1])          # the tangent is parallel to C₁C₂
    nrm = np.array([-math.sin(g), math.cos(g)])
    A, B = C1 + R * nrm, C2 + R * nrm
    arc1 = _arc(C1, R, p0 + math.pi / 2, g + math.pi / 2)
    arc2 = _arc(C2, R, g + math.pi / 2, pN + math.pi / 2)
    length = R * (p0 - pN) + math.sqrt(L * L - 2 * R * L * (math.sin(p0) - math.sin(pN))
                                       + 2 * R * R * (1 - math.cos(p0 - pN)))
    return np.vstack((arc1, np.linspace(A, B, 400), arc2)), length


def _to_polyline(P, Q):
    """max over P of the distance to the polyline Q."""
    a, ab = Q[:-1], Q[1:] - Q[:-1]
    ab2 = np.maximum((ab * ab).sum(1), 1e-300)
    worst = 0.0
    for p in P:
        t = np.clip(((p - a) * ab).sum(1) / ab2, 0.0, 1.0)
        worst = max(worst, float(np.min(np.hypot(*(a + t[:, None] * ab - p).T))))
    return worst


def hausdorff(P, Q):
    return max(_to_polyline(P, Q), _to_polyline(Q, P))


CASES = {"fig15": (D(90), D(135), 12.0, fig11_path), "fig16": (D(45), D(-90), 15.0, fig12_path)}


@pytest.mark.parametrize("name", sorted(CASES))
def test_engine_clc_matches_paper_geometry(name):
    p0, pN, L, build = CASES[name]
    ref, length = build(p0, pN, L)
    path = shortest_clc(p0, pN, L, R)
    assert path.length == pytest.approx(length, rel=1e-12)
    assert path.length == pytest.approx(np.sum(np.hypot(*np.diff(ref, axis=0).T)), rel=1e-4)
    assert hausdorff(path.points(600), ref) < 0.03


@pytest.mark.parametrize("name", sorted(CASES))
def test_m100_design_approaches_clc_as_N_grows(name):
    p0, pN, L, build = CASES[name]
    ref, length = build(p0, pN, L)
    dist = []
    for N in (16, 32, 64, 128, 256):
        r = design((0, 0), p0, (L, 0), pN, N, kind="turn_limited", K=K, m=100, beta=1.0)
        assert r.converged, r.message
        dist.append(hausdorff(r.points, ref))
        # turns respect the limit lK up to the few per cent that m = 100 allows
        assert np.max(np.abs(r.turns)) <= 1.03 * r.link_length * K
    assert all(b < a for a, b in zip(dist, dist[1:])), dist
    assert dist[-1] < 0.07 * R, dist         # 0.15 (Fig. 15), 0.12 (Fig. 16)
    assert r.length == pytest.approx(length, rel=0.03)
    # what is left at N = 256 is the finite m: a larger m gets closer
    r300 = design((0, 0), p0, (L, 0), pN, 256, kind="turn_limited", K=K, m=300, beta=1.0)
    assert r300.converged, r300.message
    assert hausdorff(r300.points, ref) < 0.7 * dist[-1]


def test_printed_fig11_length_formula_is_a_misprint():
    """The decision above: the closed form after Fig. 11 is not the length of the drawn path."""
    p0, pN, L = D(90), D(135), 12.0
    ref, length = fig11_path(p0, pN, L)
    b = L - R * (math.sin(p0) + math.sin(pN))
    c = R * (math.cos(p0) + math.cos(pN))
    e = 2 * R
    al = math.atan((-b * c + e * math.sqrt(b * b + c * c - e * e)) / (b * b - e * e))
    printed = R * (p0 + pN + 2 * al) + math.sqrt(
        L * L - 2 * L * R + 2 * R * R * (3 + math.cos(p0 - pN) - 2 * math.cos(p0 + al)
                                         - 2 * math.cos(pN + al)))
    drawn = float(np.sum(np.hypot(*np.diff(ref, axis=0).T)))
    assert length == pytest.approx(drawn, rel=1e-4)
    assert abs(printed - drawn) > 1.0


@pytest.mark.parametrize("name", sorted(CASES))
@pytest.mark.parametrize("m", [10, 100])
def test_turns_follow_the_continuum_first_integral(name, m):
    """Why the m = 100 design keeps inside the limit: the continuous problem
    min ∫[α(κ/K)^{2m} + β] ds with free length has the first integral
    (2m − 1)α(κ/K)^{2m} = β(1 − cos(ψ − γ)), γ the direction of the line,
    where (λ₁, λ₂) = −β(cos γ, sin γ).  Hence |κ| <= K·(2β/((2m − 1)α))^{1/(2m)}
    (0.977K for m = 100, α = β = 1).  Derived here, not taken from the engine;
    the discrete design meets it to O(1/N)."""
    p0, pN, L, _ = CASES[name]
    H, lam = [], []
    for N in (32, 128):
        r = design((0, 0), p0, (L, 0), pN, N, kind="turn_limited", K=K, m=m, beta=1.0)
        assert r.converged
        l1, l2 = r.multipliers["lambda1"], r.multipliers["lambda2"]
        g = math.atan2(-l2, -l1)
        u = np.diff(r.paper_angles) / (r.paper_link_length * K)
        mid = 0.5 * (r.paper_angles[1:] + r.paper_angles[:-1])
        H.append(np.max(np.abs((2 * m - 1) * u ** (2 * m) - (1 - np.cos(mid - g)))))
        lam.append(abs(math.hypot(l1, l2) - 1.0))
        bound = (2.0 / (2 * m - 1)) ** (1.0 / (2 * m))
        assert np.max(np.abs(u)) <= bound * (1 + 0.01)
    assert H[1] < H[0] / 2.5 and H[1] < 0.02, H
    assert lam[1] < lam[0] / 2.5 and lam[1] < 0.01, lam
