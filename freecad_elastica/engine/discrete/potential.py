"""The potential Θ(u, k) of the closed-form discrete elastica (3.18)–(3.20) and its derivatives.

With uₙ = q + z·h·n, (3.20) reads sin((θₙ − φ)/2) = k·sn(uₙ, k), i.e.
θₙ = φ + 2·Θ(uₙ, k) with sin Θ = k·sn(u, k).

Branch (decision, the paper leaves it open for k > 1):

* k ≤ 1: Θ = atan2(k·sn, dn) ∈ [−arcsin k, arcsin k] — the principal arcsin,
  since cos Θ = dn > 0 there.
* k > 1: with the reciprocal-modulus identity k·sn(u, k) = sn(ku, 1/k)
  (Brander et al. App. A), Θ = am(k·u, 1/k), the *continuous, unbounded*
  amplitude.  θₙ then increases (z > 0) or decreases (z < 0) without bound:
  the non-inflectional elastica whose tangent keeps turning.

Both branches are the real-analytic solution of the pendulum θ'' = −sin θ,
θ(0) = 0, θ'(0) = 2k (θ = 2Θ), so Θ is continuous and smooth in (u, k) across
k = 1, where both give the Gudermannian gd(u).  In every case
(k·sn, dn) = (sin Θ, cos Θ) (extended functions for k > 1), whence

* Θ_u = k·cn(u, k)  (extended cn = dn(ku, 1/k) for k > 1);
* Θ_k = dn·(sn + k·∂sn/∂k) − k·sn·∂dn/∂k  (the derivative of atan2, with
  sin²Θ + cos²Θ = 1), from the analytic k-derivatives of :mod:`..elliptic`,
  which are smooth across k = 1.  (The textbook closed form
  [sn·dn + cn·(k'²u − E)]/k'² is 0/0 there and is not used.)

The unbounded branch for k > 1 is built from the period count j of the reduction
u = u_r + 4K·j that :func:`..elliptic.evaluate` reports: Θ = π·j + Θ_r with
Θ_r = atan2((−1)^j·k·sn, (−1)^j·dn) ∈ [−π/2, π/2].
"""

import numpy as np

from ..continuous import elliptic


def _theta(ev, k):
    if k <= 1.0:
        return np.arctan2(k * ev.sn, ev.dn)
    sign = np.where(np.asarray(ev.turns) % 2 == 0, 1.0, -1.0)
    return np.pi * ev.turns + np.arctan2(sign * k * ev.sn, sign * ev.dn)


def theta_potential(u, k):
    """Θ(u, k) with sin Θ = k·sn(u, k), on the branch described in the module docstring."""
    k = float(k)
    return _theta(elliptic.evaluate(np.asarray(u, dtype=float), k), k)


def theta_partials(u, k):
    """(Θ, Θ_u, Θ_k) at the arguments ``u`` for modulus ``k`` (see the module docstring)."""
    k = float(k)
    ev = elliptic.evaluate(np.asarray(u, dtype=float), k, want_dk=True)
    theta_k = ev.dn * (ev.sn + k * ev.sn_k) - k * ev.sn * ev.dn_k
    return _theta(ev, k), k * ev.cn, theta_k
