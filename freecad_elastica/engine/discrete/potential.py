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
k = 1, where both give the Gudermannian gd(u).  This is what makes the
derivatives below well defined for every k ≥ 0:

* Θ_u = k·cn(u, k)  (extended cn = dn(ku, 1/k) for k > 1);
* Θ_k = [sn·dn + cn·(k'²·u − E(u, k))] / k'², k'² = 1 − k², with the extended
  sn, cn, dn, E for k > 1 (the same formula by analytic continuation).

The closed form of Θ_k is 0/0 at k = 1 (the limit is (u·sech u + sinh u)/2).
Inside the band |1 − k²| < ``K_BAND`` it is replaced by the exact sensitivity
of the pendulum: v = ∂θ/∂k solves the variational equation v'' = −cos θ · v,
v(0) = 0, v'(0) = 2, integrated together with θ to 1e-13 (forward-mode
differentiation of the ODE — no finite differences anywhere).
"""

import numpy as np
from scipy.integrate import solve_ivp

from .. import elliptic

#: |1 − k²| below which Θ_k comes from the variational ODE instead of the 0/0 closed form
K_BAND = 2e-5


def theta_potential(u, k):
    """Θ(u, k) with sin Θ = k·sn(u, k), on the branch described in the module docstring."""
    u = np.asarray(u, dtype=float)
    k = float(k)
    if k <= 1.0:
        sn, _, dn = elliptic.jacobi(u, k)
        return np.arctan2(k * sn, dn)
    return np.asarray(elliptic.amplitude(k * u, 1.0 / k), dtype=float)


def theta_partials(u, k):
    """(Θ, Θ_u, Θ_k) at the arguments ``u`` for modulus ``k`` (see the module docstring)."""
    u = np.asarray(u, dtype=float)
    k = float(k)
    sn, cn, dn = (np.asarray(a, dtype=float) for a in elliptic.jacobi(u, k))
    if k <= 1.0:
        theta = np.arctan2(k * sn, dn)
    else:
        theta = np.asarray(elliptic.amplitude(k * u, 1.0 / k), dtype=float)
    theta_u = k * cn
    kp2 = 1.0 - k * k
    if abs(kp2) >= K_BAND:
        e = np.asarray(elliptic.ellip_e(u, k), dtype=float)
        theta_k = (sn * dn + cn * (kp2 * u - e)) / kp2
    else:
        theta_k = _theta_k_ode(u, k)
    return theta, theta_u, theta_k


def _pendulum_rhs(_, y):
    # y = (θ, θ', v, v') with v = ∂θ/∂k: θ'' = −sin θ, v'' = −cos θ · v
    return [y[1], -np.sin(y[0]), y[3], -np.cos(y[0]) * y[2]]


def _theta_k_ode(u, k):
    """Θ_k = v/2 from the pendulum's variational equation; Θ is odd in u, so is Θ_k."""
    a = np.abs(u).ravel()
    out = np.zeros_like(a)
    pos = a > 0.0
    if pos.any():
        ts, inverse = np.unique(a[pos], return_inverse=True)
        sol = solve_ivp(_pendulum_rhs, (0.0, float(ts[-1])), [0.0, 2.0 * k, 0.0, 2.0],
                        method="DOP853", t_eval=ts, rtol=1e-13, atol=1e-15)
        out[pos] = 0.5 * sol.y[2][inverse]
    return (np.sign(u).ravel() * out).reshape(np.shape(u))
