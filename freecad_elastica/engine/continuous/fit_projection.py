"""Parameter correction: match each input sample to its foot point on the curve.

§4 of Brander et al. compares γ(s(t)/L) with x(t), i.e. it pairs each sample
with the curve point at the same *fraction of arc length*.  For samples
that lie exactly on an elastica this pairing is exact only if s(t) is the
true arc length; chord length (or any estimate) is off by O(h²), and that
alone keeps the §4 optimum ~1e-5·L away from the true curve at 200 samples.
So after a first solve the fitter re-pairs every sample with its closest
point on the current curve (foot point, by Newton on (γ(t) − x)·γ'(t) = 0)
and solves again: the objective becomes the orthogonal L² distance, which
is zero exactly when the samples lie on the curve.  A decision of ours, not
the paper's; the tests show it recovers exact elastica to ~1e-10·L.

With free ends the segment is then re-cut so that t = 0 and t = 1 are the
foot points of the first and last samples (s0 ← s0 + ℓ·τ_first,
ℓ ← ℓ·(τ_last − τ_first)): the fitted piece spans exactly the input.
"""

import numpy as np


def foot_parameters(curve, points, tau, *, iterations=8):
    """Curve parameters of the foot points of ``points``, starting from ``tau``.

    Uses γ'' = i·κ·|γ'|·γ' (constant speed |γ'| = L for every curve of the
    engine), so Newton needs only points, velocity and curvature.
    """
    X = points[:, 0] + 1j * points[:, 1]
    t = np.array(tau, dtype=float)
    L = curve.length
    # a step in t is capped at 0.05 (not at half a sample spacing, which made dense samples
    # far from their feet need thousands of iterations)
    step_cap = 0.05
    last = np.inf
    for _ in range(iterations):
        g = curve.points(t)
        v = curve.velocity(t)
        G = g[:, 0] + 1j * g[:, 1]
        V = v[:, 0] + 1j * v[:, 1]
        kappa = curve.curvature(t)
        d = G - X
        f1 = np.real(d.conjugate() * V)                       # (γ − x)·γ'
        acc = 1j * kappa * L * V                              # γ''
        f2 = L * L + np.real(d.conjugate() * acc)             # |γ'|² + (γ − x)·γ''
        f2 = np.where(f2 > 0.1 * L * L, f2, L * L)            # stay a descent step
        dt = np.clip(-f1 / f2, -step_cap, step_cap)
        t = t + dt
        step = float(np.max(np.abs(dt)))
        # quadratic convergence: one step after a step below 1e-7 the error is ~1e-14
        if step < 1e-15 or last < 1e-7:
            break
        last = step
    return t


def distances(curve, points, tau):
    """|γ(τ_i) − x_i| for each sample."""
    return np.hypot(*(curve.points(tau) - points).T)


def recut(q, tau):
    """(k, s0, ℓ) and τ re-cut so that the first and last samples sit at t = 0 and 1."""
    k, s0, ell = q
    t0, t1 = tau[0], tau[-1]
    span = t1 - t0
    if not span > 0:
        return np.asarray(q, dtype=float), tau
    q_new = np.array([k, s0 + ell * t0, ell * span])
    return q_new, (tau - t0) / span
