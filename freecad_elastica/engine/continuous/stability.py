"""Is one elastica a stable equilibrium with its ends clamped? (Brander et al. 2017, §6.)

§6 asks, for hot-blade cutting, that "small perturbations of the length,
endpoints and tangents should correspond to small changes in the solution
shape".  The constraint set used here is the blade's: both end points, both
end tangent angles and the length are held.  Write the piece as its tangent
angle θ(σ), σ ∈ [0, L] (arc length).  It minimizes the bending energy ∫κ² dσ
= ∫θ'² dσ among curves of length L with θ(0), θ(L) held and the end-point
constraints ∫cos θ = Δx, ∫sin θ = Δy; the equilibrium is θ'' + λ1 sin θ −
λ2 cos θ = 0, which is (2.2), θ'' = −sin θ, for the basic elastica ζ_k of
§2.2 mapped by γ = S·R_φ·ζ_k(s0 + ℓt) + (x0, y0): σ = S|ℓ|t, so
(λ1, λ2) = sign(ℓ)(cos φ, sin φ)/S² and λ1 cos θ + λ2 sin θ = cos θ_b / S²,
with θ_b the basic angle, cos θ_b = 2dn² − 1 = 1 − 2k²sn² and sin θ_b =
2k sn dn (ζ' of Appendix B; curvature (2.4) κ = (2k/S)·cn).  The piece is a
stable equilibrium when the second variation

    Q[v] = ∫ (v'² − (λ1 cos θ + λ2 sin θ) v²) dσ

is positive definite on the variations that keep the constraints: v(0) =
v(L) = 0 and the linearized position constraints ∫ sin θ v = ∫ cos θ v = 0,
i.e. there is no conjugate point inside the piece.  The test is spectral:
Q and the L² mass are discretized by Legendre–Galerkin (Shen's basis
(P_j − P_{j+2})/√(4j + 6), which holds v = 0 at both ends and makes ∫v'²
the identity), restricted to the null space of the two constraint rows, and
the smallest generalized eigenvalue μ of Q v = μ v is taken.  ``margin`` is
μ·L²/π², dimensionless (1 for ∫v'² alone with v = 0 at both ends: no
load, no position constraint); stable means margin > ``STABLE_MARGIN``.  In the basic parameter
s = s0 + ℓt everything is S-free: margin = μ_b ℓ²/π² with μ_b the eigenvalue
of ∫(v_s² − cos θ_b v²) ds, so only k and the interval [s0, s0 + ℓ] matter
(orientation and scale do not).  Two exact facts the tests use: κ = θ' is
a Jacobi field (it moves the piece along its own curve), so a piece without
an inflection is always stable (a Jacobi field without zeros: Picone's
identity), and one full period 4K from an inflection to the next-but-one is
exactly a conjugate point (sliding by v = κ keeps the chord, the length and,
κ being 0 at both ends, the end tangents).

Decisions: a circular arc (k = ∞) has λ = 0 (θ'' = 0 everywhere), so Q =
∫v'² > 0 and every arc is stable.  A straight line (k = 0) is the only curve
of its length between its held ends (the chord equals the length), a strict
minimum; its multipliers are not determined, so its margin is computed with
λ = 0 (the one non-degenerate constraint is ∫v = 0: margin 4).  The basis
grows with the oscillations of θ in the piece (``_basis_size``), up to
``MAX_BASIS``; the smallest eigenvalue converges spectrally (the test file
checks it against an independent finite-difference Hessian).
"""

import functools
import math

import numpy as np
from numpy.polynomial import legendre
from scipy.linalg import eigh, null_space

from .elliptic import evaluate, quarter_period

__all__ = ["margin", "is_stable", "STABLE_MARGIN"]

#: smallest margin counted as stable: below it the discretization cannot tell
#: a positive eigenvalue from a conjugate point at the end of the piece
STABLE_MARGIN = 1e-6
#: basis functions at least / per oscillation of θ / at most
MIN_BASIS, PER_PERIOD, MAX_BASIS = 24, 24, 600


def _basis_size(k, span):
    """Legendre basis size for a piece spanning ``span`` of the basic parameter."""
    if math.isinf(k) or k == 0.0:
        period = 2.0 * math.pi
    elif k == 1.0:
        period = 2.0 * math.pi  # the soliton: θ varies over s ~ 1, no period
    else:
        period = min(2.0 * math.pi, 4.0 * float(quarter_period(k)))
    m = MIN_BASIS + math.ceil(PER_PERIOD * span / period)
    return int(min(MAX_BASIS, 8 * math.ceil(m / 8)))    # multiples of 8: the cache below hits


@functools.lru_cache(maxsize=32)
def _shen_basis(m):
    """Gauss nodes x, weights w, and φ_j = (P_j − P_{j+2})/√(4j + 6), φ_j' (j < m) at x."""
    x, w = legendre.leggauss(2 * m + 16)  # q·φ_iφ_j with q resolved by m: 2m + 16 suffice
    V = legendre.legvander(x, m + 1)                     # P_0 ... P_{m+1}
    j = np.arange(m)
    # (P_j − P_{j+2})' = −(2j + 3) P_{j+1}: the derivatives need no differentiation
    out = (x, w, (V[:, :m] - V[:, 2:]) / np.sqrt(4.0 * j + 6.0), -np.sqrt(j + 1.5) * V[:, 1:m + 1])
    for a in out:
        a.setflags(write=False)
    return out


def _basic_fields(piece, s):
    """(cos θ_b, sin θ_b, λ-potential) of the basic curve at basic parameters ``s``."""
    k = float(piece.k)
    if math.isinf(k):
        return np.cos(s), np.sin(s), np.zeros_like(s)
    if k == 0.0:
        return np.ones_like(s), np.zeros_like(s), np.zeros_like(s)
    ev = evaluate(s, k)
    c = 2.0 * ev.dn * ev.dn - 1.0
    return c, 2.0 * k * ev.sn * ev.dn, c


def margin(piece, basis=None):
    """μ·L²/π²: the smallest eigenvalue of the clamped second variation, dimensionless.

    ``piece``: an :class:`Elastica` (or ``CircularArc``, line).  Positive means a
    stable equilibrium under held ends, end tangents and length (module docstring).
    ``basis`` overrides the Legendre basis size (a convergence check).
    """
    k, ell = float(piece.k), float(piece.ell)
    lo, hi = sorted((float(piece.s0), float(piece.s0) + ell))
    half = 0.5 * (hi - lo)
    m = int(basis) if basis else _basis_size(k, hi - lo)
    x, w, phi, dphi = _shen_basis(m)
    cos_b, sin_b, pot = _basic_fields(piece, lo + half * (x + 1.0))
    # in s: ∫v_s² = (1/half)∫φ'², ∫ q v² ds = half ∫ q φ², both on Gauss nodes
    stiff = (dphi.T * w) @ dphi / half - half * (phi.T * (w * pot)) @ phi
    mass = half * (phi.T * w) @ phi
    rows = half * np.vstack([(w * cos_b) @ phi, (w * sin_b) @ phi])
    Z = null_space(rows, rcond=1e-10)  # a line's zero sin θ row drops out
    mu = eigh(Z.T @ stiff @ Z, Z.T @ mass @ Z, eigvals_only=True)[0]
    return float(mu * (hi - lo) ** 2 / math.pi ** 2)


def is_stable(piece):
    """True when ``piece`` is a stable equilibrium with clamped ends, tangents and length."""
    return margin(piece) > STABLE_MARGIN
