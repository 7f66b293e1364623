"""Extra starting shapes for the non-convex discrete fit: a scan of the turning profile.

The link angles of ζ = a·P(ω, q, k) + b are arg(a) + ψ̃ₙ(ω, q, k), so the *turning*
ψ̃ₙ − ψ̃₀ is invariant under the similarity (a, b) and depends on the shape alone.  It is
compared, at a couple of dozen links, with the turning of the equal-link input on a grid of
k (dense about k = 1, both sides), q (one period of the shape) and ℓ = (N−1)·ω (both
signs, a sliver to two periods).  The best, mutually distinct grid points are returned.

Why: the §4.2 initializer gives one plausible start, but the L² landscape has several
basins — e.g. a deep C whose best fit has its *least* curvature mid-span (q half a period
from the initializer's), or the drift towards the circle (k → ∞), a worse local infimum.
"""

import math

import numpy as np

from ..continuous import elliptic
from .potential import theta_potential

K_GRID = (0.15, 0.35, 0.55, 0.7, 0.8, 0.88, 0.93, 0.97, 0.99, 0.999,
          1.001, 1.01, 1.04, 1.1, 1.2, 1.4, 1.7, 2.2, 3.0, 4.5, 8.0)
N_LINKS = 25
N_Q = 24
N_ELL = 28


def _period(k):
    """Period in u of the shape's turning rate: 4K for k < 1, 4K = 2K(1/k)/k for k > 1."""
    K = float(elliptic.quarter_period(k))
    return 12.0 if not math.isfinite(K) or K > 3.0 else 4.0 * K


def turning_scan(psi, keep=6):
    """Shapes (ω, q, k) whose link turning best matches the unwrapped link angles ``psi``."""
    psi = np.asarray(psi, dtype=float)
    links = len(psi)
    idx = np.unique(np.round(np.linspace(0, links - 1, N_LINKS)).astype(int))
    target = psi[idx] - psi[0]
    scale = max(abs(target[-1]) + math.sqrt(float(np.mean(target ** 2))), 1e-3)
    found = []
    for k in K_GRID:
        P = _period(k)
        q = (np.linspace(-6.0, 6.0, N_Q) if P == 12.0
             else np.linspace(0.0, P, N_Q, endpoint=False))
        mag = np.geomspace(0.02, 2.0 * P, N_ELL // 2)
        ell = np.concatenate([-mag[::-1], mag])
        omega = ell / links  # N − 1 = links
        n = np.concatenate([idx, idx + 1]).astype(float)
        u = q[:, None, None] + omega[None, :, None] * n[None, None, :]
        th = 2.0 * theta_potential(u.ravel(), k).reshape(u.shape)
        m = len(idx)
        psi_tilde = 0.5 * (th[:, :, :m] + th[:, :, m:])  # (3.2) at the sampled links
        turn = psi_tilde - psi_tilde[:, :, :1]
        err = np.sqrt(np.mean((turn - target) ** 2, axis=2)) / scale
        best = np.argsort(err, axis=None)[:3]
        for flat in best:
            i, j = np.unravel_index(flat, err.shape)
            found.append((float(err[i, j]), (float(omega[j]), float(q[i]), float(k))))
    found.sort(key=lambda t: t[0])
    chosen = []
    for _, shape in found:
        if all(not _similar(shape, other) for other in chosen):
            chosen.append(shape)
        if len(chosen) >= keep:
            break
    return chosen


def _similar(a, b):
    """Same k and nearly the same (ω, q): a duplicate start."""
    return (a[2] == b[2] and abs(a[0] - b[0]) <= 0.1 * max(abs(a[0]), abs(b[0]))
            and abs(a[1] - b[1]) <= 0.3)
