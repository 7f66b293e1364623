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
the best-matching, mutually distinct grid points.  The scan costs a few
hundred thousand elliptic-function evaluations, independent of the number
of input samples.
"""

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


def shape_scan(tau, turning_profile, *, keep=6):
    """Grid points (k, s0, ℓ) whose turning best matches ``turning_profile``.

    ``turning_profile`` is θ_in(τ) − θ_in(0) at the parameters ``tau`` (arc
    length fractions in [0, 1]).  Returns a list of q arrays, best first.
    """
    tt = np.linspace(0.0, 1.0, N_TAU)
    target = np.interp(tt, tau, turning_profile)
    total = abs(target[-1]) + np.sqrt(np.mean(target ** 2))
    found = []
    for k in K_GRID:
        P = _period(k)
        s0 = np.linspace(0.0, P, N_S0, endpoint=False)
        if P == 12.0:  # k = 1 (or near): the interesting part is around s = 0
            s0 = np.linspace(-6.0, 6.0, N_S0)
        # |ℓ| from a sliver to two periods; the turning rate bounds it from below
        ell_mag = np.geomspace(0.02, 2.0 * P, N_ELL // 2)
        ell = np.concatenate([-ell_mag[::-1], ell_mag])
        basic = Elastica(k=k, s0=0.0, ell=1.0, S=1.0, phi=0.0, x0=0.0, y0=0.0)
        S = s0[:, None, None] + ell[None, :, None] * tt[None, None, :]
        theta = basic.tangent_angle(S.ravel()).reshape(S.shape)
        turn = theta - theta[:, :, :1]
        err = np.sqrt(np.mean((turn - target) ** 2, axis=2)) / max(total, 1e-3)
        i, j = np.unravel_index(np.argsort(err, axis=None)[:3], err.shape)
        for a, b in zip(i, j):
            found.append((float(err[a, b]), np.array([k, s0[a], ell[b]])))
    found.sort(key=lambda item: item[0])
    picked = []
    for err, q in found:
        if all(not _same_shape(q, p) for p in picked):
            picked.append(q)
        if len(picked) >= keep:
            break
    return picked


def _same_shape(q, p):
    return (abs(q[0] - p[0]) < 0.02 and np.sign(q[2]) == np.sign(p[2])
            and abs(q[2] - p[2]) < 0.1 * abs(p[2]) and abs(q[1] - p[1]) < 0.2)
