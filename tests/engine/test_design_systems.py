"""At every returned design the paper's optimality system holds to 1e-9 and the ends are exact.

The systems (2), (4), (6), (8), (10), (12) are re-typed here from the paper
as plain loops over j, independently of the engine's vectorised code, and
evaluated on what design() returns (angles, multipliers, link length).
"""

import math

import numpy as np
import pytest

from freecad_elastica.engine.design import design

D = math.radians


def sys2_6(psi, lam1, lam2, l, L, alpha, beta, K=1.0, m=1):
    """System (6); (2) when K = m = 1."""
    N = len(psi) - 1
    out = []
    for j in range(1, N):
        out.append(2 * m * alpha * ((psi[j] - psi[j - 1]) ** (2 * m - 1)
                                    - (psi[j + 1] - psi[j]) ** (2 * m - 1)) / (l * K) ** (2 * m)
                   - lam1 * math.sin(psi[j]) + lam2 * math.cos(psi[j]))
    C = sum(math.cos(p) for p in psi)
    S = sum(math.sin(p) for p in psi)
    out.append(l * C - L)
    out.append(S)
    out.append(-(2 * m - 1) * alpha * sum(((psi[i] - psi[i - 1]) / (l * K)) ** (2 * m)
                                          for i in range(1, N + 1))
               + N * beta + lam1 * C + lam2 * S)
    return np.array(out)


def sys4_8(psi, lam, alpha=1.0, beta=0.0, K=1.0, m=1):
    """System (8); (4) when K = m = α = 1, β = 0."""
    N = len(psi) - 1
    C = sum(math.cos(p) for p in psi)
    out = []
    for j in range(1, N):
        out.append(2 * m * alpha * ((psi[j] - psi[j - 1]) ** (2 * m - 1)
                                    - (psi[j + 1] - psi[j]) ** (2 * m - 1)) / K ** (2 * m)
                   + beta * math.sin(psi[j]) / C ** 2 + lam * math.cos(psi[j]))
    out.append(sum(math.sin(p) for p in psi))
    return np.array(out)


def _ext(psi, turns):
    """dict index -> Ψ for −1 … N + 1."""
    N = len(psi) - 1
    e = {i: psi[i] for i in range(N + 1)}
    e[-1] = psi[0] - turns[0]
    e[N + 1] = psi[N] + turns[1]
    return e


def sys10(psi, lam1, lam2, l, L, alpha, beta, turns=(0.0, 0.0)):
    N = len(psi) - 1
    e = _ext(psi, turns)
    out = []
    for j in range(1, N):
        fourth = e[j + 2] - 4 * e[j + 1] + 6 * e[j] - 4 * e[j - 1] + e[j - 2]
        out.append(2 * alpha * fourth / l ** 4 - lam1 * math.sin(e[j]) + lam2 * math.cos(e[j]))
    C = sum(math.cos(p) for p in psi)
    S = sum(math.sin(p) for p in psi)
    out.append(l * C - L)
    out.append(S)
    out.append(-3 * alpha * sum(((e[i + 1] - 2 * e[i] + e[i - 1]) / l ** 2) ** 2
                                for i in range(0, N + 1))
               + (N + 1) * beta + lam1 * C + lam2 * S)
    return np.array(out)


def sys12(psi, lam, alpha, beta, turns=(0.0, 0.0)):
    N = len(psi) - 1
    e = _ext(psi, turns)
    C = sum(math.cos(p) for p in psi)
    out = []
    for j in range(1, N):
        fourth = e[j + 2] - 4 * e[j + 1] + 6 * e[j] - 4 * e[j - 1] + e[j - 2]
        out.append(2 * alpha * fourth + beta * math.sin(e[j]) / C ** 2 + lam * math.cos(e[j]))
    out.append(sum(math.sin(p) for p in psi))
    return np.array(out)


def paper_residual(r):
    """The kind's system evaluated independently on the result, in the paper's frame."""
    p, psi, mu, l = r.parameters, list(r.paper_angles), r.multipliers, r.paper_link_length
    a, b = p["alpha"], p["beta"]
    if r.kind == "classical":
        return sys2_6(psi, mu["lambda1"], mu["lambda2"], l, p["L"], a, b)
    if r.kind == "turn_limited":
        return sys2_6(psi, mu["lambda1"], mu["lambda2"], l, p["L"], a, b, p["K"], p["m"])
    if r.kind == "similarity":
        return sys4_8(psi, mu["lambda"], a, b)
    if r.kind == "similarity_turn_limited":
        return sys4_8(psi, mu["lambda"], a, b, p["K"], p["m"])
    if r.kind == "min_variation":
        return sys10(psi, mu["lambda1"], mu["lambda2"], l, p["L"], a, b, p["turns"])
    return sys12(psi, mu["lambda"], a, b, p["turns"])


CASES = [
    # (kind, start, start_angle, end, end_angle, N, keywords)
    ("classical", (0, 0), D(135), (10, 0), D(-90), 32, dict(beta=1.0)),
    ("classical", (3, -2), D(10), (-4, 5), D(200), 20, dict(alpha=2.0, beta=0.3)),
    ("classical", (0, 0), D(180), (10, 0), D(180), 32, dict(beta=0.1)),
    ("similarity", (0, 0), D(135), (1, 0), D(45), 32, {}),
    ("similarity", (1, 1), D(45), (2, 3), D(-100), 16, dict(beta=0.5)),
    ("turn_limited", (0, 0), D(135), (21, 0), D(90), 32, dict(K=0.4, m=100, beta=1.0)),
    ("turn_limited", (5, 5), D(-30), (-7, 12), D(-200), 24, dict(K=0.5, m=10)),
    ("turn_limited", (0, 0), D(90), (1, 0), D(-135), 24, dict(K=6, m=10, beta=10.0)),
    ("similarity_turn_limited", (0, 0), D(135), (5, 0), D(-45), 32,
     dict(K=0.4, m=100, beta=1.0)),
    ("similarity_turn_limited", (0, 0), D(180), (5, 1), D(60), 24, dict(K=0.7, m=30)),
    ("min_variation", (0, 0), D(135), (10, 0), D(-45), 32, dict(beta=1.0)),
    ("min_variation", (2, 1), D(60), (8, -3), D(-120), 24,
     dict(beta=0.5, end_turns=(0.05, -0.1))),
    ("similarity_min_variation", (0, 0), D(135), (1, 0), D(0), 32, dict(beta=1.0)),
    ("similarity_min_variation", (0, 0), D(45), (2, 2), D(-90), 16,
     dict(beta=0.1, end_turns=(0.02, 0.03))),
]


@pytest.fixture(scope="module")
def results():
    return [(c, design(c[1], c[2], c[3], c[4], c[5], kind=c[0], **c[6])) for c in CASES]


def test_optimality_system_holds_to_1e_9(results):
    for case, r in results:
        assert r.converged, (case, r.message)
        res = paper_residual(r)
        assert len(res) == (r.N + 2 if r.kind in ("classical", "turn_limited",
                                                    "min_variation") else r.N)
        assert np.max(np.abs(res)) <= 1e-9, (case, np.max(np.abs(res)))
        assert r.residual_norm <= 1e-9


def test_end_conditions_exact_and_links_equal(results):
    for case, r in results:
        kind, start, a0, end, a1, N, _ = case
        assert r.points.shape == (N + 2, 2) and r.angles.shape == (N + 1,)
        assert tuple(r.points[0]) == tuple(map(float, start))
        assert tuple(r.points[-1]) == tuple(map(float, end))
        assert r.angles[0] == a0 and r.angles[-1] == a1
        steps = np.diff(r.points, axis=0)
        lengths = np.hypot(steps[:, 0], steps[:, 1])
        assert np.allclose(lengths, r.link_length, rtol=1e-9, atol=0), case
        # each link points along its Ψ_i (angles compared on the circle)
        dirs = np.arctan2(steps[:, 1], steps[:, 0])
        assert np.allclose(np.angle(np.exp(1j * (dirs - r.angles))), 0, atol=1e-8), case


def test_reported_energy_matches_the_points(results):
    """Energy recomputed from the vertices alone (turns by atan2 of the links)."""
    for case, r in results:
        p = r.parameters
        steps = np.diff(r.points, axis=0)
        turn = np.angle(np.exp(1j * np.diff(np.arctan2(steps[:, 1], steps[:, 0]))))
        assert np.allclose(turn, np.diff(r.angles), atol=1e-8)   # no turn beyond ±π here
        scale = r.link_length / r.paper_link_length
        l = np.hypot(*steps[0]) / scale
        a, b = p["alpha"], p["beta"]
        C = np.sum(steps[:, 0] * math.cos(r.frame.rotation)
                   + steps[:, 1] * math.sin(r.frame.rotation)) / (l * scale)
        if r.kind == "classical":
            E = np.sum(a * (turn / l) ** 2 + b) * l
        elif r.kind == "turn_limited":
            E = np.sum(a * (turn / (l * p["K"])) ** (2 * p["m"]) + b) * l
        elif r.kind == "similarity":
            E = a * np.sum(turn ** 2) + b / C
        elif r.kind == "similarity_turn_limited":
            E = a * np.sum((turn / p["K"]) ** (2 * p["m"])) + b / C
        else:
            t0, t1 = p["turns"]
            full = np.concatenate(([t0], turn, [t1]))
            D2 = np.diff(full)                     # D_i = θ_{i+1} − θ_i, i = 0 … N
            if r.kind == "min_variation":
                E = np.sum(a * (D2 / l ** 2) ** 2 + b) * l
            else:
                E = a * np.sum(D2 ** 2) + b / C
        assert r.energy == pytest.approx(E, rel=1e-8), case


def test_random_end_conditions_every_converged_answer_satisfies_its_system():
    """Random ends, every kind: converged means the independent system holds to 1e-9."""
    from freecad_elastica.engine import ElasticaError

    rng = np.random.default_rng(11)
    kinds = ["classical", "similarity", "turn_limited", "similarity_turn_limited",
             "min_variation", "similarity_min_variation"]
    converged = dict.fromkeys(kinds, 0)
    for _ in range(8):
        a0, a1 = rng.uniform(-math.pi, math.pi, 2)
        start, end = rng.uniform(-10, 10, 2), rng.uniform(-10, 10, 2)
        for kind in kinds:
            try:
                r = design(start, a0, end, a1, 16, kind=kind)
            except ElasticaError:
                continue
            if r.converged:
                converged[kind] += 1
                assert np.max(np.abs(paper_residual(r))) <= 1e-9, (kind, a0, a1)
                assert tuple(r.points[-1]) == tuple(end) and r.angles[-1] == a1
            else:
                assert r.message.startswith("no solution found")
    # the Euclidean kinds always find their answer here
    assert converged["classical"] == converged["turn_limited"] == 8
    assert converged["min_variation"] == 8


def test_many_links_min_variation_meets_10_to_round_off():
    """N = 100: the Ψ-equations of (10) divide a fourth difference by l⁴ ≈ 1e-4, so an
    absolute 1e-9 is below round-off; each equation then holds to 1e-12 of its terms."""
    r = design((0, 0), D(135), (10, 0), D(-45), 100, kind="min_variation", beta=1.0)
    assert r.converged, r.message
    psi, mu, l = list(r.paper_angles), r.multipliers, r.paper_link_length
    res = sys10(psi, mu["lambda1"], mu["lambda2"], l, 10.0, 1.0, 1.0)
    e = _ext(psi, (0.0, 0.0))
    worst = 0.0
    for j in range(1, r.N):                  # size of the terms balanced in equation j
        terms = 2 * sum(abs(w * e[j + k]) for k, w in ((2, 1), (1, -4), (0, 6), (-1, -4), (-2, 1)))
        size = terms / l ** 4 + abs(mu["lambda1"]) + abs(mu["lambda2"])
        worst = max(worst, abs(res[j - 1]) / size)
    assert worst < 1e-12
    assert np.max(np.abs(res[r.N - 1:])) < 1e-9            # closing and l-equations: absolute
