"""Jacobi elliptic functions and integrals for every modulus k >= 0.

Conventions (Brander, Gravesen & Nørbjerg 2017, Appendix A): the modulus is k
(SciPy and mpmath take m = k²); E(u, k) = ∫₀ᵘ dn²(v, k) dv is the integral of
the second kind *in the argument u* (the paper's E(φ, k) notation), not
Legendre's E(φ, k) in the amplitude.

Domains
* 0 <= k < 1: the classical functions.  k = 0 gives sin, cos, 1 and E = u.
* k = 1: sn = tanh, cn = dn = sech, E = tanh, K = inf (exact).
* k > 1: the extension of Appendix A, sn(u,k) = sn(ku,1/k)/k,
  cn(u,k) = dn(ku,1/k), dn(u,k) = cn(ku,1/k), E(u,k) = kE(ku,1/k) + u(1-k²),
  and the paper's quarter period K(k) = K(1/k)/(2k), so that cn, dn² and ζ
  repeat every 4K while sn and dn only repeat every 8K.

Method (no SciPy elliptic routine is used; see NOTES.md for their defects)
1. Period reduction with exact bookkeeping: for k < 1, u = u_r + 2Kj with
   |u_r| <= K, sn and cn change sign with j, E(u) = E(u_r) + 2jE(k); for k > 1,
   u = u_r + 4Kj with |u_r| <= 2K, sn and dn change sign,
   E(u) = E(u_r) + jE(4K).  K and E(k) come from the AGM of (1, k') with
   k' = √((1-k)(1+k)) formed without cancellation.
2. The reduced argument goes through Gauss's descending transformation for
   k < 1/√2 and through the ascending Landen transformation for
   1/√2 <= k <= √2, the latter analytic in k across k = 1 (both in
   :mod:`.elliptic_landen`).  For k > √2 Appendix A maps to 1/k < 1/√2.

Accuracy (tests/engine/test_elliptic.py and ``bench/elliptic_bench.py
--accuracy``, against mpmath at 25 digits): within one period a few 1e-15
absolute for every k tried, including k = 1 ± 1e-12 and 1 ± 1e-8; out to 50
periods the error grows to a few 1e-13, the rounding of u itself (one ulp of
u = 3000 is 4.5e-13).  ∂ζ/∂k near k = 1: about 1e-15 relative.  For large k
the E formula of Appendix A cancels: its two terms are about k²u while E is
about u, so E (and ζ_x) lose about log10(2k²) digits — measured relative
errors 2e-14 at k = 5, 4e-13 at k = 20, 1.5e-12 at k = 50.

The amplitude for k > 1 follows the contract's convention
am(u, k) := am(ku, 1/k), the continuous angle φ with k·sn(u,k) = sin φ and
dn(u,k) = cos φ; it grows by π every 4K.  (The analytic continuation of am,
with sin = sn and cos = cn, would be bounded for k > 1.)  It is half the
tangent angle of the basic elastica, θ = 2 am(ks, 1/k).
"""

import collections
import math

import numpy as np
import scipy.special as sps

from .elliptic_landen import BAND_HI, BAND_LO, ascend, complete, descend
from .errors import ElasticaError

__all__ = ["jacobi", "amplitude", "ellip_e", "quarter_period", "ellip_f",
           "complete_e"]

#: Values at one argument: sn, cn, dn, E, the period count ``turns`` (j
#: above), and — when asked — the partial derivatives in k at fixed u.
Evaluation = collections.namedtuple(
    "Evaluation", "sn cn dn e turns sn_k cn_k dn_k e_k")


def _check_modulus(k):
    k = np.asarray(k, dtype=float)
    if not np.all(np.isfinite(k)):
        raise ElasticaError("elliptic modulus k must be finite, got %r" % (k,))
    if np.any(k < 0.0):
        raise ElasticaError("elliptic modulus k must be >= 0, got %r" % (k,))
    return k


def _parity(j):
    """(-1)**j for integer-valued floats."""
    return 1.0 - 2.0 * np.mod(j, 2.0)


def _core(x, k, want_dk):
    """Reduced-argument values and ∂/∂k for one branch of k (k <= √2)."""
    if np.all(k < BAND_LO):
        s, c, d, e, ds, dc, dd = descend(x, k, want_dk)
        de = None
        if want_dk:
            # Appendix B's x-component of ∂ζ/∂k, well conditioned for k < 1/√2
            m1 = (1.0 - k) * (1.0 + k)
            de = k / m1 * (s * c * d - e * c * c - x * m1 * s * s)
        return s, c, d, e, ds, dc, dd, de
    s, c, d, e, ds, dc, dd = ascend(x, k, want_dk)
    de = None
    if want_dk:
        # ∂E/∂k = (E - u)/k + dn·∂am/∂k with ∂am/∂k = cn ∂sn/∂k - sn ∂cn/∂k
        de = (e - x) / k + d * (c * ds - s * dc)
    return s, c, d, e, ds, dc, dd, de


def _split(k, func, u, want_dk):
    """Apply ``func`` to groups of equal scheme when k varies along u."""
    groups = [k < BAND_LO, (k >= BAND_LO) & (k <= BAND_HI)]
    if np.all(groups[0]) or np.all(groups[1]):
        return func(u, k, want_dk)
    out = None
    for mask in groups:
        if not np.any(mask):
            continue
        part = func(u[mask], k[mask], want_dk)
        if out is None:
            out = [None if p is None else np.empty(u.shape) for p in part]
        for o, p in zip(out, part):
            if o is not None:
                o[mask] = p
    return tuple(out)


def _below_one(u, k, want_dk):
    """0 <= k <= 1: reduce by 2K, evaluate, undo the reduction."""
    if isinstance(k, float):
        if k < 1.0:
            big_k, big_e, dk_big, de_big = complete(k)
            period, e_period, dperiod, de_period = 2 * big_k, 2 * big_e, 2 * dk_big, 2 * de_big
        else:                                       # k = 1: no period at all
            period = e_period = dperiod = de_period = 0.0
    else:
        finite = k < 1.0
        big_k, big_e, dk_big, de_big = complete(np.where(finite, k, 0.5))
        period = np.where(finite, 2.0 * big_k, 0.0)
        e_period = np.where(finite, 2.0 * big_e, 0.0)
        dperiod = np.where(finite, 2.0 * dk_big, 0.0)
        de_period = np.where(finite, 2.0 * de_big, 0.0)
    return _reduced(u, k, want_dk, period, e_period, dperiod, de_period, False)


def _reduced(u, k, want_dk, period, e_period, dperiod, de_period, above):
    """Evaluate on u = x + j·period and undo the reduction (period 0: none).

    Below 1, sn and cn change sign with j; above 1 (period 4K), sn and dn do.
    ∂/∂k at fixed u also moves the reduced argument: ∂x/∂k = -j·∂period/∂k.
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        j = np.rint(u / period)
    j = np.where(np.isfinite(j), j, 0.0)
    shifted = bool(np.any(j))
    x = u - j * period if shifted else u
    s, c, d, e, ds, dc, dd, de = _split(k, _core, x, want_dk) if not above else \
        _core(x, k, want_dk)
    if not shifted:
        return s, c, d, e, j, ds, dc, dd, de
    sig = _parity(j)
    e_total = e + j * e_period
    sn = sig * s
    cn, dn = (c, sig * d) if above else (sig * c, d)
    if not want_dk:
        return sn, cn, dn, e_total, j, None, None, None, None
    dx = -j * dperiod
    ds = sig * (ds + dx * c * d)
    dc = dc - dx * s * d
    dd = dd - dx * k * k * s * c
    if above:
        dd = sig * dd
    else:
        dc = sig * dc
    de = de + dx * d * d + j * de_period
    return sn, cn, dn, e_total, j, ds, dc, dd, de


def _just_above_one(u, k, want_dk):
    """1 < k <= √2: reduce by 4K (paper's K), evaluate by the ascending chain."""
    kappa = 1.0 / k
    # complementary modulus of 1/k, √(1 - 1/k²), without the cancellation
    kp = (math.sqrt if isinstance(k, float) else np.sqrt)((k - 1.0) * (k + 1.0)) / k
    big_k, big_e, dk_big, de_big = complete(kappa, kp)
    period = 2.0 * big_k / k                           # 4K(k) = 2K(1/k)/k
    e_period = 2.0 * k * big_e + 2.0 * big_k * (1.0 - k * k) / k
    dkappa = -kappa * kappa
    dperiod = 2.0 * dk_big * dkappa / k - period / k
    de_period = (2.0 * big_e + 2.0 * k * de_big * dkappa
                 + 2.0 * dk_big * dkappa * (1.0 - k * k) / k
                 + 2.0 * big_k * (-1.0 / (k * k) - 1.0))
    return _reduced(u, k, want_dk, period, e_period, dperiod, de_period, True)


def _far_above_one(u, k, want_dk):
    """k > √2: Appendix A with the modulus 1/k < 1/√2."""
    kappa = 1.0 / k
    x = k * u
    s, c, d, e, j, ds, dc, dd, de = _below_one(x, kappa, want_dk)
    sn, cn, dn = s / k, d, c
    big_e = k * e + u * (1.0 - k * k)
    if not want_dk:
        return sn, cn, dn, big_e, j, None, None, None, None
    # d/dk at fixed u = u·∂/∂x - ∂/∂κ / k², with x = ku and κ = 1/k
    w = kappa * kappa
    sn_k = (u * c * d - ds * w) / k - s * w
    cn_k = -u * w * s * c - dd * w
    dn_k = -u * s * d - dc * w
    e_k = e + k * u * d * d - de * kappa - 2.0 * k * u
    return sn, cn, dn, big_e, j, sn_k, cn_k, dn_k, e_k


def evaluate(u, k, want_dk=False):
    """sn, cn, dn, E(u, k) and the period count; with ∂/∂k when asked.

    Internal interface shared with :mod:`.elastica`: broadcasting arrays in,
    an :class:`Evaluation` of arrays (shape of the broadcast) out.  ``turns``
    is j of the period reduction (2K for k < 1, 4K for k > 1, 0 at k = 1).
    """
    u = np.asarray(u, dtype=float)
    k = _check_modulus(k)
    if k.ndim == 0 and u.ndim <= 1:
        ku = float(k)
        uu = u.reshape(-1)
        shape = u.shape
    else:
        uu, kb = np.broadcast_arrays(u, k)
        shape = uu.shape
        uu = uu.reshape(-1)
        kb = kb.reshape(-1)
        ku = kb[0] if kb.size and np.all(kb == kb[0]) else kb
    ku_arr = np.asarray(ku)
    branches = [(ku_arr <= 1.0, _below_one),
                ((ku_arr > 1.0) & (ku_arr <= BAND_HI), _just_above_one),
                (ku_arr > BAND_HI, _far_above_one)]
    if ku_arr.ndim == 0 and ku == 0.0:
        # k = 0 exactly: sin, cos, 1, u; every k-derivative vanishes there
        zero = np.zeros(uu.shape) if want_dk else None
        parts = [np.sin(uu), np.cos(uu), np.ones(uu.shape), uu.copy(),
                 np.rint(uu / math.pi), zero, zero, zero, zero]
    elif ku_arr.ndim == 0:
        func = next(f for m, f in branches if m)
        parts = func(uu, float(ku_arr), want_dk)
    else:
        parts = [None if (i >= 5 and not want_dk) else np.empty(uu.shape)
                 for i in range(9)]
        for mask, func in branches:
            if np.any(mask):
                for o, p in zip(parts, func(uu[mask], ku_arr[mask], want_dk)):
                    if o is not None:
                        o[mask] = p
    parts = [None if p is None else np.reshape(p, shape) for p in parts]
    return Evaluation(*parts)


def jacobi(u, k):
    """(sn, cn, dn)(u, k) for every real u and every k >= 0 (broadcasting)."""
    ev = evaluate(u, k)
    return ev.sn, ev.cn, ev.dn


def ellip_e(u, k):
    """E(u, k) = ∫₀ᵘ dn²(v, k) dv for every real u and k >= 0."""
    return evaluate(u, k).e


def amplitude(u, k):
    """Continuous amplitude am(u, k).

    k < 1: am(u + 2K) = am(u) + π, sn = sin am, cn = cos am.  k = 1: the
    Gudermannian, bounded by ±π/2.  k > 1: am(ku, 1/k) (module docstring).
    """
    ev = evaluate(u, k)
    kb = np.broadcast_to(np.asarray(k, dtype=float), ev.sn.shape)
    sig = _parity(ev.turns)
    above = kb > 1.0
    # undo the sign flips so that atan2 sees the reduced values
    y = np.where(above, kb * ev.sn, ev.sn) * sig
    x = np.where(above, ev.dn, ev.cn) * sig
    return np.arctan2(y, x) + math.pi * ev.turns


def quarter_period(k):
    """K(k): K(k) for k < 1, inf at k = 1, the paper's K(1/k)/(2k) for k > 1."""
    k = _check_modulus(k)
    above = k > 1.0
    safe = np.where(k < 1.0, k, np.where(above, 1.0 / np.maximum(k, 1.0), 0.0))
    # complementary modulus of 1/k as √((k-1)(k+1))/k, accurate just above 1
    kp = np.where(above, np.sqrt(np.maximum(k - 1.0, 0.0) * (k + 1.0)) / np.maximum(k, 1.0),
                  np.sqrt(np.maximum((1.0 - safe) * (1.0 + safe), 0.0)))
    big_k = complete(safe, kp)[0]
    out = np.where(k < 1.0, big_k, np.where(above, big_k / (2.0 * np.maximum(k, 1.0)), np.inf))
    return out[()] if out.ndim == 0 else out


def complete_e(k):
    """Complete integral E(k) = E(K(k), k) for 0 <= k <= 1 (E(1) = 1)."""
    k = _check_modulus(k)
    if np.any(k > 1.0):
        raise ElasticaError("complete_e needs k <= 1, got %r" % (k,))
    out = np.where(k < 1.0, complete(np.where(k < 1.0, k, 0.0))[1], 1.0)
    return out[()] if out.ndim == 0 else out


def ellip_f(phi, k):
    """F(φ, k) = ∫₀^φ dθ/√(1 - k² sin²θ) for 0 <= k <= 1 and every real φ.

    Carlson's form F = sin φ · R_F(cos²φ, 1 - k² sin²φ, 1) on |φ| <= π/2 and
    F(φ + π) = F(φ) + 2K beyond.  At k = 1, F = artanh(sin φ) for |φ| < π/2
    and ±inf from |φ| = π/2 on (the integral diverges there).
    """
    phi = np.asarray(phi, dtype=float)
    k = _check_modulus(k)
    if np.any(k > 1.0):
        raise ElasticaError("ellip_f needs k <= 1 (real F), got %r" % (k,))
    phi, k = np.broadcast_arrays(phi, k)
    j = np.rint(phi / math.pi)
    r = phi - j * math.pi
    sr = np.sin(r)
    ks = k * sr
    with np.errstate(divide="ignore", invalid="ignore"):
        base = sr * sps.elliprf(np.cos(r) ** 2, (1.0 - ks) * (1.0 + ks), 1.0)
        big_k = np.where(k < 1.0, complete(np.where(k < 1.0, k, 0.0))[0], np.inf)
        out = np.where(j == 0.0, base, base + 2.0 * j * big_k)
        at_one = k >= 1.0
        out = np.where(at_one & (np.abs(phi) < 0.5 * math.pi), np.arctanh(np.sin(phi)),
                       np.where(at_one, np.copysign(np.inf, phi), out))
    return out[()] if out.ndim == 0 else out
