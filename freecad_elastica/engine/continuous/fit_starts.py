"""Extra starting points for the non-convex fit (Brander et al. Fig. 1).

The affine initializer (§3–4) gives one geometrically plausible start (and
a few alternative branches).  It can still miss the basin of the best
elastica — e.g. C-shapes whose best fit has k slightly above 1 while the
initializer reads k < 1, or S-curves whose best fit has two extra
inflections near the ends (NOTES.md).  So we also scan the *shape space*:

The tangent angle of γ(t) = a·ζ_k(s0 + ℓt) + b is arg(a) + θ_ζ(s0 + ℓt)
(+ π for ℓ < 0), so the turning θ(t) − θ(0) = θ_ζ(s0 + ℓt) − θ_ζ(s0) depends
on (k, s0, ℓ) alone — it is invariant under the similarity (a, b).  We
compare it with the input's turning at a few fractions of arc length, on a
grid of k (dense around k = 1), s0 (a period) and ℓ (both signs), and keep
the best-matching, mutually distinct grid points.  The table of turning
profiles over the grid does not depend on the input: it is built once per
process (a few hundred thousand elliptic-function evaluations, ~40 ms) and
each call only compares against it: |θ − target|² = |θ|² − 2θ·target + |target|²
with |θ|² stored beside the table, so a call costs one matrix-vector product.
"""

import functools

import numpy as np

from .elastica import Elastica
from .elliptic import quarter_period

K_GRID = (0.15, 0.35, 0.55, 0.7, 0.8, 0.88, 0.93, 0.97, 0.99, 0.999,
          1.0, 1.001, 1.01, 1.04, 1.1, 1.2, 1.4, 1.7, 2.2, 3.0, 4.5)
N_TAU = 25
N_S0 = 24
N_ELL = 28


def _period(k):
    """A window of s covering every shape of ζ_k (one period; k = 1: a wide window)."""
    K = float(quarter_period(k))
    return 12.0 if not np.isfinite(K) or K > 3.0 else 4.0 * K


@functools.lru_cache(maxsize=1)
def _table():
    """Turning profiles θ_ζ(s0 + ℓτ) − θ_ζ(s0) on the grid: (shapes, (n_k, n_s0·n_ell, N_TAU))."""
    tt = np.linspace(0.0, 1.0, N_TAU)
    shapes, turns = [], []
    for k in K_GRID:
        P = _period(k)
        s0 = np.linspace(0.0, P, N_S0, endpoint=False)
        if P == 12.0:
            # k = 1 (or near): the loop is around s = 0, and the long straight tails on
            # either side matter too — a piece that runs from a straight into an arc is
            # best followed by a stretch of tail and loop (stadium spans: R4 0.0017 with
            # s0 in ±6, 0.0002 with ±10)
            s0 = np.linspace(-10.0, 10.0, N_S0)
        # |ℓ| from a sliver to two periods; the turning rate bounds it from below
        ell_mag = np.geomspace(0.02, 2.0 * P, N_ELL // 2)
        ell = np.concatenate([-ell_mag[::-1], ell_mag])
        basic = Elastica(k=k, s0=0.0, ell=1.0, S=1.0, phi=0.0, x0=0.0, y0=0.0)
        S = s0[:, None, None] + ell[None, :, None] * tt[None, None, :]
        theta = basic.tangent_angle(S.ravel()).reshape(S.shape)
        turns.append((theta - theta[:, :, :1]).reshape(-1, N_TAU))
        grid = np.empty((len(s0), len(ell), 3))
        grid[:, :, 0] = k
        grid[:, :, 1] = s0[:, None]
        grid[:, :, 2] = ell[None, :]
        shapes.append(grid.reshape(-1, 3))
    turns, shapes = np.array(turns), np.array(shapes)
    norms = np.einsum("kij,kij->ki", turns, turns)
    for a in (turns, shapes, norms):
        a.setflags(write=False)
    return shapes, turns, norms


def shape_scan(tau, turning_profile, *, keep=6):
    """Grid points (k, s0, ℓ) whose turning best matches ``turning_profile``.

    ``turning_profile`` is θ_in(τ) − θ_in(0) at the parameters ``tau`` (arc
    length fractions in [0, 1]).  Returns a list of q arrays, best first:
    the three best grid points of each k, then the mutually distinct best.
    """
    shapes, turns, norms = _table()
    tt = np.linspace(0.0, 1.0, N_TAU)
    target = np.interp(tt, tau, turning_profile)
    total = abs(target[-1]) + np.sqrt(np.mean(target ** 2))
    sq = norms - 2.0 * (turns @ target) + float(target @ target)
    err = np.sqrt(np.maximum(sq, 0.0) / N_TAU) / max(total, 1e-3)
    best3 = np.argpartition(err, 3, axis=1)[:, :3]
    found = []
    for ik in range(len(K_GRID)):
        for j in best3[ik]:
            found.append((float(err[ik, j]), shapes[ik, j].copy()))
    found.sort(key=lambda item: item[0])
    picked = []
    for err_q, q in found:
        if all(not _same_shape(q, p) for p in picked):
            picked.append(q)
        if len(picked) >= keep:
            break
    return picked


def _same_shape(q, p):
    return (abs(q[0] - p[0]) < 0.02 and np.sign(q[2]) == np.sign(p[2])
            and abs(q[2] - p[2]) < 0.1 * abs(p[2]) and abs(q[1] - p[1]) < 0.2)
