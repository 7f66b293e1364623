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
3. ∂/∂k at fixed u: for 0.1 <= k <= 0.9 and k >= 1.1 from closed forms in
   the values (:func:`_closed_dk`: DLMF 19.4.2 and Appendix B); near 0 and 1,
   where those forms cancel, by forward differentiation of the chain.
For one float k (every evaluation in a fit) the chain of moduli, K, E(k)
and the periods are formed once and cached (:func:`_plan`).

Accuracy (tests/engine/test_elliptic.py and ``bench/elliptic_bench.py
--accuracy``, against mpmath at 25 digits): within one period a few 1e-15
absolute for every k tried, including k = 1 ± 1e-12 and 1 ± 1e-8; out to 50
periods the error grows to a few 1e-13, the rounding of u itself (one ulp of
u = 3000 is 4.5e-13).  ∂ζ/∂k near k = 1: about 1e-15 relative; the
closed-form ∂/∂k of sn, cn, dn (|u| < 10, k = 0.1 ... 5): at most 8e-15
relative (1.2e-14 at k = 5, as before).  For large k the E formula of
Appendix A cancels: its two terms are about k²u while E is
about u, so E (and ζ_x) lose about log10(2k²) digits — measured relative
errors 2e-14 at k = 5, 4e-13 at k = 20, 1.5e-12 at k = 50.

The amplitude for k > 1 follows the contract's convention
am(u, k) := am(ku, 1/k), the continuous angle φ with k·sn(u,k) = sin φ and
dn(u,k) = cos φ; it grows by π every 4K.  (The analytic continuation of am,
with sin = sn and cos = cn, would be bounded for k > 1.)  It is half the
tangent angle of the basic elastica, θ = 2 am(ks, 1/k).
"""

import collections
import functools
import math

import numpy as np
import scipy.special as sps

from .elliptic_landen import (BAND_HI, BAND_LO, ascend_chain, climb, complete,
                              descend_chain)
from ..errors import ElasticaError
from .. import work_meter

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
    """(-1)**j for integer-valued floats (exact; cheaper than np.mod)."""
    if isinstance(j, float):
        odd = j - 2.0 * math.floor(0.5 * j) if math.isfinite(j) else math.nan
    else:
        odd = j - 2.0 * np.floor(0.5 * j)      # 0 or 1
    return 1.0 - (odd + odd)


def _core(x, k, want_dk, chain=None):
    """Reduced-argument values and ∂/∂k for one branch of k (k <= √2).

    ``chain`` is the modulus chain of :mod:`.elliptic_landen` when the caller
    has it (one scalar k); otherwise it is formed here.
    """
    if chain is None:
        chain = descend_chain(k) if np.all(k < BAND_LO) else ascend_chain(k)
    s, c, d, e, ds, dc, dd = climb(x, chain, want_dk)
    if not want_dk:
        return s, c, d, e, None, None, None, None
    if chain.descending:
        # Appendix B's x-component of ∂ζ/∂k, well conditioned for k < 1/√2:
        # ∂E/∂k = k/k'² (sn cn dn - E cn² - k'² u sn²)
        m1 = (1.0 - k) * (1.0 + k)
        de = (k / m1) * (c * (s * d - e * c) - (m1 * x) * (s * s))
    else:
        # ∂E/∂k = (E - u)/k + dn·∂am/∂k with ∂am/∂k = cn ∂sn/∂k - sn ∂cn/∂k
        de = (e - x) * (1.0 / k) + d * (c * ds - s * dc)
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


def _periods_below(k):
    """Period 2K of sn, cn for 0 <= k <= 1, 2E(k), and their k-derivatives.

    (0, 0, 0, 0) at k = 1, which has no period.  Float or array k.
    """
    if isinstance(k, float):
        if k < 1.0:
            big_k, big_e, dk_big, de_big = complete(k)
            return 2.0 * big_k, 2.0 * big_e, 2.0 * dk_big, 2.0 * de_big
        return 0.0, 0.0, 0.0, 0.0
    finite = k < 1.0
    return tuple(np.where(finite, 2.0 * v, 0.0)
                 for v in complete(np.where(finite, k, 0.5)))


def _periods_above(k):
    """Period 4K (paper's K) for 1 < k <= √2, E(4K), and their k-derivatives."""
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
    return period, e_period, dperiod, de_period


def _below_one(u, k, want_dk):
    """0 <= k <= 1: reduce by 2K, evaluate, undo the reduction."""
    return _reduced(u, k, want_dk, _periods_below(k), False)


def _just_above_one(u, k, want_dk):
    """1 < k <= √2: reduce by 4K (paper's K), evaluate by the ascending chain."""
    return _reduced(u, k, want_dk, _periods_above(k), True)


def _reduced(u, k, want_dk, periods, above, chain=None):
    """Evaluate on u = x + j·period and undo the reduction (period 0: none).

    ``periods`` = (period, E over it, their k-derivatives).  Below 1, sn and
    cn change sign with j; above 1 (period 4K), sn and dn do.  ∂/∂k at fixed
    u also moves the reduced argument: ∂x/∂k = -j·∂period/∂k.
    """
    period, e_period, dperiod, de_period = periods
    if isinstance(u, float):              # one argument (see :func:`_evaluate_one`)
        ratio = u / period if period > 0.0 else 0.0
        # np.rint's value, signed zero included: round() is also half to even
        j = math.copysign(float(round(ratio)), ratio) if math.isfinite(ratio) else ratio
        shifted = j != 0.0
    elif isinstance(period, float):       # one k: no division by a zero period
        j = np.rint(u / period) if period > 0.0 else None
        shifted = j is not None and j.any()
    else:
        with np.errstate(divide="ignore", invalid="ignore"):
            j = np.rint(u / period)
        j = np.where(np.isfinite(j), j, 0.0)
        shifted = bool(np.any(j))
    x = u - j * period if shifted else u
    if chain is not None or above:
        s, c, d, e, ds, dc, dd, de = _core(x, k, want_dk, chain)
    else:
        s, c, d, e, ds, dc, dd, de = _split(k, _core, x, want_dk)
    if not shifted:
        turns = j if j is not None else np.zeros(u.shape)
        return s, c, d, e, turns, ds, dc, dd, de
    sig = _parity(j)
    e_total = e + j * e_period
    sn = sig * s
    cn, dn = (c, sig * d) if above else (sig * c, d)
    if not want_dk:
        return sn, cn, dn, e_total, j, None, None, None, None
    dx = j * (-dperiod)
    dxd = dx * d
    ds = sig * (ds + dxd * c)
    dc = dc - dxd * s
    dd = dd - (dx * (k * k)) * (s * c)
    if above:
        dd = sig * dd
    else:
        dc = sig * dc
    de = de + dxd * d + j * de_period
    return sn, cn, dn, e_total, j, ds, dc, dd, de


def _far_above(u, k, parts, want_dk):
    """Appendix A for k > √2 from the values ``parts`` at (ku, 1/k)."""
    s, c, d, e, j, ds, dc, dd, de = parts
    kappa = 1.0 / k
    sn, cn, dn = s * kappa, d, c
    big_e = k * e + u * (1.0 - k * k)
    if not want_dk:
        return sn, cn, dn, big_e, j, None, None, None, None
    # d/dk at fixed u = u·∂/∂x - ∂/∂κ / k², with x = ku and κ = 1/k
    w = kappa * kappa
    uw = u * w
    sn_k = (u * c * d - ds * w) * kappa - s * w
    cn_k = -(uw * (s * c) + dd * w)
    dn_k = -(u * (s * d) + dc * w)
    e_k = e + (k * u) * (d * d) - de * kappa - (2.0 * k) * u
    return sn, cn, dn, big_e, j, sn_k, cn_k, dn_k, e_k


def _far_above_one(u, k, want_dk):
    """k > √2: Appendix A with the modulus 1/k < 1/√2."""
    return _far_above(u, k, _below_one(k * u, 1.0 / k, want_dk), want_dk)


#: ∂/∂k by the closed forms of :func:`_closed_dk` on these k; the chain's
#: forward derivatives elsewhere (near 0 the closed forms divide by k, near 1
#: by k'², and cancel there)
CLOSED_LO, CLOSED_MID, CLOSED_HI = 0.1, 0.9, 1.1


@functools.lru_cache(maxsize=128)
def _plan(k):
    """Everything about one float modulus k > 0 that does not depend on u.

    (kind, chain, periods, closed): kind 0 for k <= 1, 1 for 1 < k <= √2
    (reduction by 4K), 2 for k > √2 (Appendix A at 1/k); ``closed`` when the
    k-derivatives come from :func:`_closed_dk`.  Fits evaluate the same k for
    points, Jacobian and constraints, so this is cached.
    """
    closed = CLOSED_LO <= k <= CLOSED_MID or k >= CLOSED_HI
    if k <= 1.0:
        chain = descend_chain(k) if k < BAND_LO else ascend_chain(k)
        return 0, chain, _periods_below(k), closed
    if k <= BAND_HI:
        return 1, ascend_chain(k), _periods_above(k), closed
    kappa = 1.0 / k
    return 2, descend_chain(kappa), _periods_below(kappa), closed


def _closed_dk(u, k, sn, cn, dn, e, a):
    """∂/∂k of sn, cn, dn at fixed u from the values, for k away from 0 and 1.

    With the amplitude φ (sn = sin φ), u = F(φ, k) and DLMF 19.4.2 for
    ∂F/∂k give ∂φ/∂k = P/(k k'²), P = k² sn cn - dn·A, A = E - k'²u
    (= k²∫cn²); then ∂sn/∂k = cn ∂φ/∂k, ∂cn/∂k = -sn ∂φ/∂k and, from
    dn² = 1 - k²sn², ∂dn/∂k = -(k/k'²) sn (sn dn - cn A).  ∂E/∂k is
    Appendix B's k/k'² (sn cn dn - E cn² - k'²u sn²) = k/k'² (sn cn dn - A cn²) - ku.
    The identities continue analytically to k > 1 (k'² < 0).  ``a`` is A
    when the caller has it without cancellation (k > √2), else None.
    Returns (∂sn, ∂cn, ∂dn, ∂E).
    """
    m1 = (1.0 - k) * (1.0 + k)
    if a is None:
        a = e - m1 * u
    sc = sn * cn
    p = (k * k) * sc - dn * a
    p *= 1.0 / (k * m1)
    ca = cn * a
    f = k / m1
    return (cn * p, -(sn * p), (-f) * (sn * (sn * dn - ca)),
            f * (sc * dn - ca * cn) - k * u)


def _evaluate_scalar(u, k, want_dk):
    """:func:`evaluate` for one float k > 0 and a 1-D array u."""
    kind, chain, periods, closed = _plan(k)
    chain_dk = want_dk and not closed
    if kind < 2:
        parts = _reduced(u, k, chain_dk, periods, kind == 1, chain)
        if chain_dk or not want_dk:
            return parts
        return parts[:5] + _closed_dk(u, k, *parts[:4], None)
    inner = _reduced(k * u, 1.0 / k, chain_dk, periods, False, chain)
    parts = _far_above(u, k, inner, chain_dk)
    if chain_dk or not want_dk:
        return parts
    # A = E - k'²u = k·E(ku, 1/k) exactly (Appendix A), no cancellation
    ds, dc, dd, de = _closed_dk(u, k, *parts[:4], k * inner[3])
    return parts[:5] + (ds, dc, dd, de)


def _evaluate_one(x, k, want_dk):
    """:func:`_evaluate_scalar` of one argument ``x`` as Python floats; 1-element arrays out.

    A fit's end points, tangents and midpoint charts are one argument at a time, where
    numpy's fixed cost per operation makes a one-element array ~5x dearer than floats;
    the values are bit for bit the array path's (see ``elliptic_landen.climb``).
    """
    return [None if v is None else np.array([v]) for v in _evaluate_scalar(x, k, want_dk)]


def _at_zero(uu, want_dk):
    """k = 0 exactly: sin, cos, 1, u; every k-derivative vanishes there."""
    zero = np.zeros(uu.shape) if want_dk else None
    return [np.sin(uu), np.cos(uu), np.ones(uu.shape), uu.copy(),
            np.rint(uu / math.pi), zero, zero, zero, zero]


def evaluate(u, k, want_dk=False):
    """sn, cn, dn, E(u, k) and the period count; with ∂/∂k when asked.

    Internal interface shared with :mod:`.elastica`: broadcasting arrays in,
    an :class:`Evaluation` of arrays (shape of the broadcast) out.  ``turns``
    is j of the period reduction (2K for k < 1, 4K for k > 1, 0 at k = 1).
    """
    u = np.asarray(u, dtype=float)
    work_meter.add(u.size)
    if np.ndim(k) == 0 and u.ndim <= 1:
        # the fit's case: one modulus, a vector of arguments
        try:
            kf = float(k)
        except (TypeError, ValueError):
            kf = math.nan
        if not (math.isfinite(kf) and kf >= 0.0):
            _check_modulus(k)              # raises with the right message
        uu = u.reshape(1) if u.ndim == 0 else u
        if kf == 0.0:
            parts = _at_zero(uu, want_dk)
        elif uu.size == 1:
            parts = _evaluate_one(float(uu[0]), kf, want_dk)
        else:
            parts = _evaluate_scalar(uu, kf, want_dk)
        if u.ndim == 0:
            parts = [None if p is None else p.reshape(()) for p in parts]
        return Evaluation(*parts)
    k = _check_modulus(k)
    uu, kb = np.broadcast_arrays(u, k)
    shape = uu.shape
    uu = uu.reshape(-1)
    kb = kb.reshape(-1)
    if kb.size and np.all(kb == kb[0]):
        parts = _at_zero(uu, want_dk) if kb[0] == 0.0 else \
            _evaluate_scalar(uu, float(kb[0]), want_dk)
    else:
        branches = [(kb <= 1.0, _below_one),
                    ((kb > 1.0) & (kb <= BAND_HI), _just_above_one),
                    (kb > BAND_HI, _far_above_one)]
        parts = [None if (i >= 5 and not want_dk) else np.empty(uu.shape)
                 for i in range(9)]
        for mask, func in branches:
            if np.any(mask):
                for o, p in zip(parts, func(uu[mask], kb[mask], want_dk)):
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
    if isinstance(k, float) and math.isfinite(k) and k >= 0.0:
        return _quarter_period_scalar(k)
    k = _check_modulus(k)
    above = k > 1.0
    safe = np.where(k < 1.0, k, np.where(above, 1.0 / np.maximum(k, 1.0), 0.0))
    # complementary modulus of 1/k as √((k-1)(k+1))/k, accurate just above 1
    kp = np.where(above, np.sqrt(np.maximum(k - 1.0, 0.0) * (k + 1.0)) / np.maximum(k, 1.0),
                  np.sqrt(np.maximum((1.0 - safe) * (1.0 + safe), 0.0)))
    big_k = complete(safe, kp)[0]
    out = np.where(k < 1.0, big_k, np.where(above, big_k / (2.0 * np.maximum(k, 1.0)), np.inf))
    return out[()] if out.ndim == 0 else out


def _quarter_period_scalar(k):
    """:func:`quarter_period` of one float: the same formulas in ``math`` and the cached
    scalar AGM (the array path's numpy calls cost a fit's result ~1 ms)."""
    if k == 1.0:
        return math.inf
    if k > 1.0:
        kp = math.sqrt((k - 1.0) * (k + 1.0)) / k
        return complete(1.0 / k, kp)[0] / (2.0 * k)
    return complete(k, math.sqrt(max((1.0 - k) * (1.0 + k), 0.0)))[0]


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
