"""Timings and convergence figures for design() (Bruckstein, Holt & Netravali 2001).

    /usr/bin/python3 bench/design_bench.py

1. wall time per design for each kind (the paper's Ψ_N sweeps, N = 32) and for
   the classical kind as N grows;
2. distance of the m = 100 curvature-limited design to the circle-line-circle
   path (R = 1/K) against N, and for m = 300;
3. distance of the classical design to the continuous elastica with the same
   ends (solve_bvp on the continuum limit of (2)) against N, and the
   max_distance of the engine's continuous ``fit`` to the design's vertices
   when that function is importable.
"""

import math
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from freecad_elastica.engine.design import KINDS, design  # noqa: E402
from freecad_elastica.engine.design.initial_guess import shortest_clc  # noqa: E402

D = math.radians


def to_polyline(P, Q):
    a, ab = Q[:-1], Q[1:] - Q[:-1]
    worst = 0.0
    for p in P:
        t = np.clip(((p - a) * ab).sum(1) / (ab * ab).sum(1), 0.0, 1.0)
        worst = max(worst, float(np.min(np.hypot(*(a + t[:, None] * ab - p).T))))
    return worst


def hausdorff(P, Q):
    return max(to_polyline(P, Q), to_polyline(Q, P))


def timings():
    print("1. wall time per design (Ψ₀ = 135°, Ψ_N = −180° … 180° step 45°, N = 32)")
    extra = {"classical": dict(beta=1.0), "turn_limited": dict(K=0.4, beta=1.0),
             "min_variation": dict(beta=1.0)}
    for kind in KINDS:
        L = 21.0 if kind == "turn_limited" else 10.0
        t0, ok = time.perf_counter(), 0
        for t in range(-180, 181, 45):
            ok += design((0, 0), D(135), (L, 0), D(t), 32, kind=kind, **extra.get(kind, {})).converged
        dt = (time.perf_counter() - t0) / 9
        print("   %-26s %7.1f ms   converged %d/9" % (kind, 1e3 * dt, ok))
    print("   classical, Fig. 5 ends, growing N:")
    for N in (32, 128, 512, 1024):
        t0 = time.perf_counter()
        r = design((0, 0), D(45), (6, 0), D(-135), N, beta=1.0)
        print("     N = %4d  %8.1f ms  residual %.1e" % (N, 1e3 * (time.perf_counter() - t0),
                                                      r.residual_norm))


def clc_distance():
    print("2. m = 100 turn-limited design vs circle-line-circle path (K = 0.4, R = 2.5)")
    for name, (p0, pN, L) in {"Fig. 15 (90°, 135°, L = 12)": (D(90), D(135), 12.0),
                              "Fig. 16 (45°, −90°, L = 15)": (D(45), D(-90), 15.0)}.items():
        path = shortest_clc(p0, pN, L, 2.5)
        ref = path.points(4001)
        row = []
        for N in (16, 32, 64, 128, 256, 512):
            r = design((0, 0), p0, (L, 0), pN, N, kind="turn_limited", K=0.4, m=100, beta=1.0)
            row.append("%d: %.3g%s" % (N, hausdorff(r.points, ref), "" if r.converged else "*"))
        r = design((0, 0), p0, (L, 0), pN, 256, kind="turn_limited", K=0.4, m=300, beta=1.0)
        print("   %s %s path; length %.4f" % (name, path.word, path.length))
        print("     N: distance  " + ", ".join(row))
        print("     m = 300, N = 256: %.3g%s" % (hausdorff(r.points, ref),
                                                 "" if r.converged else " (not converged)"))


def continuous_distance():
    from scipy.integrate import solve_bvp
    print("3. classical design vs continuous elastica (Fig. 5 ends: 45°, −135°, L = 6, α = β = 1)")
    p0, pN, L = D(45), D(-135), 6.0
    g = design((0, 0), p0, (L, 0), pN, 64, beta=1.0)

    def f(t, y, p):
        l1, l2, S = p
        return np.vstack((S * np.cos(y[2]), S * np.sin(y[2]), S * y[3],
                          S * (l2 * np.cos(y[2]) - l1 * np.sin(y[2])) / 2, S * y[3] ** 2))

    def bc(ya, yb, p):
        return np.array([ya[0], ya[1], ya[2] - p0, ya[4], yb[0] - L, yb[1], yb[2] - pN,
                         -yb[4] + p[2] + p[0] * L])

    t = np.linspace(0, 1, 66)
    psi = np.concatenate((g.paper_angles, [pN]))
    k = np.gradient(psi, t) / g.length
    y0 = np.vstack((g.points.T, psi, k, np.cumsum(k * k) * g.length / 65))
    sol = solve_bvp(f, bc, t, y0, p=[g.multipliers["lambda1"], g.multipliers["lambda2"],
                                     g.length], tol=1e-10, max_nodes=200000)
    ref = sol.sol(np.linspace(0, 1, 20001))[:2].T
    print("   continuous: λ₁ = %.6f, λ₂ = %.6f, length %.6f" % tuple(sol.p))
    try:
        from freecad_elastica.engine import fit
    except ImportError as exc:
        fit = None
        print("   (engine fit not importable: %s)" % exc)
    for N in (8, 16, 32, 64, 128, 256, 512):
        r = design((0, 0), p0, (L, 0), pN, N, beta=1.0)
        line = "   N = %3d  distance %.4g   λ₁ − λ₁c = %.2e   N·l − S = %.4g" % (
            N, hausdorff(r.points, ref), r.multipliers["lambda1"] - sol.p[0],
            N * r.link_length - sol.p[2])
        if fit is not None and N <= 128:
            fr = fit(r.points, fix_endpoints=True, fix_tangents=True, tangents=(p0, pN))
            line += "   fit.max_distance %.4g" % fr.max_distance
        print(line)


if __name__ == "__main__":
    timings()
    clc_distance()
    continuous_distance()
