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
   where those forms cancel, by differentiating the chain (a complex step,
   :mod:`.elliptic_landen`) at fixed reduced argument, plus the reduction's
   ∂u_r/∂k = -j·∂period/∂k from the derivatives of K and E; at k = 1 itself
   from the first-order terms in 1 - k² of Abramowitz & Stegun 16.15.
For one float k (every evaluation in a fit) the chain of moduli, its scale
factors, K, E(k) and the periods are formed once and cached (:func:`_plan`);
an array k is evaluated one distinct modulus at a time.

Accuracy (tests/engine/test_elliptic.py and ``bench/elliptic_bench.py
--accuracy``, against mpmath at 25 digits): within one period a few 1e-15
absolute for every k tried, including k = 1 ± 1e-12 and 1 ± 1e-8; out to 50
periods the error grows to a few 1e-13, the rounding of u itself (one ulp of
u = 3000 is 4.5e-13).  ∂ζ/∂k near k = 1: about 1e-15 relative; ∂/∂k of sn,
cn, dn for |u| < 10 (relative to max(1, |∂/∂k|)): below 2.5e-15 for
k <= 0.7 (A carried up the Gauss chain), at most 2.1e-14 elsewhere (at
k = 1.3, as before; 1.3e-14 at k = 5).
E(u, k) for k > √2 is formed as u + k·(E - x)(ku, 1/k), E - x carried up the
Gauss chain without cancellation; the textbook kE(ku, 1/k) + u(1 - k²) loses
about log10(2k²) digits (2e-14 at k = 5, 1.5e-12 at k = 50), this form stays
below 1e-15 relative (7e-15 at k = 1000).

The amplitude for k > 1 follows the contract's convention
am(u, k) := am(ku, 1/k), the continuous angle φ with k·sn(u,k) = sin φ and
dn(u,k) = cos φ; it grows by π every 4K.  (The analytic continuation of am,
with sin = sn and cos = cn, would be bounded for k > 1.)  It is half the
tangent angle of the basic elastica, θ = 2 am(ks, 1/k).
"""

import collections
import functools
import math
import threading

import numpy as np
import scipy.special as sps

from .elliptic_landen import (BAND_HI, BAND_LO, STEP, _dot, ascend_chain, climb, complete,
                              complete_scalar, descend_chain)
from ..errors import ElasticaError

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
    odd = j - 2.0 * np.floor(0.5 * j)          # 0 or 1
    return 1.0 - (odd + odd)


#: ∂/∂k by the closed forms of :func:`_closed_dk` on these k; the chain's
#: (complex-step) derivatives elsewhere (near 0 the closed forms divide by k,
#: near 1 by k'², and cancel there)
CLOSED_LO, CLOSED_MID, CLOSED_HI = 0.1, 0.9, 1.1

#: Everything about one modulus that does not depend on u (:func:`_plan`):
#: the chain; ``reduce``: j = rint(arg·u/period) (false at k = 1: no period);
#: the bottom argument y = scale·(arg·u - j·period) (``ys`` = scale·arg; 0-d
#: arrays); ``coef`` combines the chain's rows and j into E; ``closed``: None,
#: or where the closed forms give ∂/∂k the like combination (a list) for
#: A = E - k'²u, for a dual plan what :func:`fill_rows` needs for ∂x/∂k;
#: ``swap``: the chain's cn is dn (k > √2); ``flip_d``: the reduction flips
#: sn, dn instead of sn, cn (1 < k <= √2).
Plan = collections.namedtuple(
    "Plan", "chain reduce arg period scale ys coef closed swap flip_d")


def _periods(k):
    """Period data of the reduction for one float k: (P, E(P), ∂P/∂k, ∂E(P)/∂k, A_P, D_P).

    k < 1: P = 2K, E(P) = 2E(k), A_P = 2(E - k'²K); k > √2: P = 2K(1/k),
    E(P) = 2E(1/k) of the argument ku, D_P = 2(E - K); 1 < k <= √2: the
    paper's 4K = 2K(1/k)/k and E(4K); k = 1: no period.  A_P and D_P are
    formed without cancellation (:func:`.elliptic_landen.complete_scalar`),
    the derivatives from those of K and E (a complex step through the AGM
    would cancel next to k = 1).
    """
    if k == 1.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    if k < 1.0 or k > BAND_HI:
        kk = k if k < 1.0 else 1.0 / k
        big_k, big_e, dk_big, de_big, e_kp, e_k = complete_scalar(
            kk, math.sqrt((1.0 - kk) * (1.0 + kk)))
        return 2.0 * big_k, 2.0 * big_e, 2.0 * dk_big, 2.0 * de_big, 2.0 * e_kp, 2.0 * e_k
    kappa = 1.0 / k
    # complementary modulus of 1/k, √(1 - 1/k²), without the cancellation
    big_k, big_e, dk_big, de_big, _, _ = complete_scalar(
        kappa, math.sqrt((k - 1.0) * (k + 1.0)) / k)
    period = 2.0 * big_k / k                           # 4K(k) = 2K(1/k)/k
    e_period = 2.0 * k * big_e + 2.0 * big_k * (1.0 - k * k) / k
    dkappa = -kappa * kappa
    dperiod = 2.0 * dk_big * dkappa / k - period / k
    de_period = (2.0 * big_e + 2.0 * k * de_big * dkappa
                 + 2.0 * dk_big * dkappa * (1.0 - k * k) / k
                 + 2.0 * big_k * (-1.0 / (k * k) - 1.0))
    return period, e_period, dperiod, de_period, None, None


@functools.lru_cache(maxsize=256)
def _plan(k, dual=False):
    """:class:`Plan` of one float modulus k > 0; ``dual``: built from k + iε.

    Fits evaluate the same k for points, Jacobian and constraints, so this
    is cached.  Period reduction: for k <= 1 by 2K (none at k = 1); for
    1 < k <= √2 by 4K (paper's K); for k > √2 Appendix A at the modulus 1/k
    and the argument ku, reduced by 2K(1/k), with sn/k folded into the
    chain and E(u) = kE(ku, 1/k) + u(1 - k²) = u + k(E - x)(ku, 1/k) into
    ``coef`` (the second form, from E - x carried up the chain, does not
    cancel; the first loses log10(2k²) digits).
    """
    kc = complex(k, STEP) if dual else k
    period, e_period, dperiod, de_period, a_period, d_period = _periods(k)
    if dual:
        period, e_period = complex(period, STEP * dperiod), complex(e_period, STEP * de_period)
    arg, swap, flip_d = 1.0, False, False
    if k <= 1.0:
        with_a = True if CLOSED_LO <= k and not dual else None     # A for the closed forms
        chain = descend_chain(kc, 1.0, with_a) if k < BAND_LO else ascend_chain(kc)
    elif k <= BAND_HI:
        flip_d = True
        chain = ascend_chain(kc)
    else:
        arg, swap = kc, True
        chain = descend_chain(1.0 / kc, 1.0 / kc, False)   # sn(u, k) = sn(ku, 1/k)/k
    scale = chain.scale
    coef = [e_period] + chain.coef                  # rows j, y, ...: E
    closed = CLOSED_LO <= k <= CLOSED_MID or k >= CLOSED_HI
    coef_a = None                                   # A = E - k'²u, for the closed forms
    if swap:
        # E = u + k(E - x)(ku, 1/k) with u = (j·P + y/scale)/k;  A = kE(ku, 1/k)
        coef_a = [kc * c for c in coef]
        coef = [kc * c for c in [d_period] + chain.coef_d]
        coef[0] += period / kc
        coef[1] += 1.0 / (scale * kc)
    elif closed and chain.coef_a is not None:
        coef_a = [a_period] + chain.coef_a
    elif closed:
        m1 = (1.0 - k) * (1.0 + k)
        coef_a = list(coef)
        coef_a[0] -= m1 * period
        coef_a[1] -= m1 / scale
    if dual:
        # ∂x/∂k = -j·∂period/∂k and the rows cn dn, sn cn, sn dn, dn² of
        # :func:`fill_rows` become ∂/∂x of sn, dn, cn, E with these factors
        closed = (np.asarray(-dperiod), np.array(((1.0,), (-k * k,), (-1.0,), (1.0,))))
    else:
        closed = coef_a                             # arrays only when asked (:func:`_closed`)
    return Plan(chain, k != 1.0, np.asarray(k if swap else 1.0), np.asarray(period.real),
                np.asarray(scale), np.asarray(scale * arg),
                np.array(coef, complex if dual else float), closed, swap, flip_d)


@functools.lru_cache(maxsize=256)
def _closed(k):
    """What :func:`_closed_dk` needs for one k of the closed range: the
    combination for A as an array, k, k/k'² and 1/(k k'²)."""
    m1 = (1.0 - k) * (1.0 + k)
    return np.array(_plan(k).closed), k, k / m1, 1.0 / (k * m1)


#: work arrays of at least this many bytes are kept per thread and reused:
#: freed and allocated anew at every call, glibc hands such blocks back to the
#: system and the next call pays a page fault per 4 KB (more than the
#: arithmetic at n ~ 10^4); none is kept above the upper bound
_KEEP_MIN, _KEEP_MAX = 1 << 18, 1 << 26
_kept = threading.local()


def _scratch(role, shape, dtype=float):
    """An array for use inside one call only (never returned to a caller)."""
    dtype = np.dtype(dtype)
    size = dtype.itemsize * shape[0] * shape[1]
    if not _KEEP_MIN <= size <= _KEEP_MAX:
        return np.empty(shape, dtype)
    kept = _kept.__dict__
    key = (role, dtype.char, shape)
    a = kept.get(key)
    if a is None:
        if len(kept) >= 8:                  # a few shapes at a time (slices, n of a fit)
            kept.clear()
        a = kept[key] = np.empty(shape, dtype)
    return a


def _run(plan, u, out, work=None):
    """Rows out = (sn, dn, cn, E) at u through ``plan``; returns (turns, shifted).

    ``work`` (8 + L, n), if given, keeps the chain's rows for the caller.

    With a dual plan the argument of the chain stays real: the imaginary
    parts are ∂/∂k at fixed reduced argument x = arg·u - j·period (the
    caller adds ∂x/∂k; carried through the chain, its -j·∂period/∂k, huge
    next to k = 1, would cancel between c and d).
    """
    chain, reduce, arg, period, scale, ys, coef, _, swap, flip_d = plan
    n = u.shape[0]
    dual = out.dtype.kind == "c"
    if work is None:
        work = _scratch("work", (8 + len(chain.levels), n), out.dtype)
    y = work[1]
    sig = None
    shifted = False
    if reduce:
        x = u
        if swap:                            # the argument ku of Appendix A
            x = np.multiply(u, arg, out=np.empty(n) if dual else y)
        j = np.empty(n) if dual else work[0]
        np.divide(x, period, out=j)
        np.rint(j, out=j)
        shifted = bool(_dot(j, j))          # j is integral: any j != 0 (or nan)
    else:
        j = work[0]
        j.fill(0.0)
    if not shifted:
        np.multiply(u, ys, out=y)
    else:
        # x - j·period first (exact for |j| = 1), then scaled: as accurate as u
        x = np.subtract(x, j * period, out=np.empty(n) if dual else y)
        np.multiply(x, scale, out=y)
        # (-1)^j: cos(πj) is exactly ±1 for |j| < 2^26 (checked), and within
        # (1e-16·j)² of it beyond, far below the error of x itself there
        sig = np.multiply(j, _PI)
        np.cos(sig, out=sig)
    if dual:
        work[0] = j
    if swap:
        climb(chain, work, out[0], out[1], out[2], sig, flip_d)
    else:
        climb(chain, work, out[0], out[2], out[1], sig, flip_d)
    _dot(coef, work[:chain.n_e], out[3])
    if not dual and _KEEP_MIN <= work.nbytes <= _KEEP_MAX:
        j = j.copy()                        # the kept work array is not handed out
    return j, shifted


_PI = np.asarray(math.pi)


def _closed_dk(u, closed, work, vals, out):
    """∂/∂k of sn, dn, cn, E at fixed u from the values, for k away from 0 and 1.

    With the amplitude φ (sn = sin φ), u = F(φ, k) and DLMF 19.4.2 for
    ∂F/∂k give ∂φ/∂k = P/(k k'²), P = k² sn cn - dn·A, A = E - k'²u
    (= k²∫cn²); then ∂sn/∂k = cn ∂φ/∂k, ∂cn/∂k = -sn ∂φ/∂k and, from
    dn² = 1 - k²sn², ∂dn/∂k = -(k/k'²) sn (sn dn - cn A).  ∂E/∂k is
    Appendix B's k/k'² (sn cn dn - E cn² - k'²u sn²) = k/k'² (sn cn dn - A cn²) - ku.
    The identities continue analytically to k > 1 (k'² < 0).  ``vals`` are
    the rows (sn, dn, cn, E); A comes from the chain's rows in ``work``
    (for k > √2 as k·E(ku, 1/k), elsewhere carried up without cancellation
    where E - k'²u would cancel); ``closed`` is :func:`_closed`'s; the
    derivatives go into the rows of ``out`` in the same order.
    """
    coef_a, k, f, g = closed
    a = _dot(coef_a, work[:coef_a.shape[0]])
    sn, dn, cn, _ = vals
    # the arithmetic of the formulas above, operation for operation
    sc = sn * cn
    p = sc * (k * k)
    t = dn * a
    p -= t
    p *= g                                          # ∂φ/∂k
    ca = cn * a
    np.multiply(cn, p, out=out[0])
    np.negative(p, out=p)
    np.multiply(sn, p, out=out[2])
    np.multiply(sn, dn, out=t)
    t -= ca
    t *= sn
    np.multiply(t, -f, out=out[1])
    np.multiply(sc, dn, out=t)
    ca *= cn
    t -= ca
    t *= f
    np.multiply(u, k, out=ca)
    np.subtract(t, ca, out=out[3])


def _dk_at_one(u, vals, out):
    """∂/∂k at k = 1 exactly: the first-order terms in m₁ = 1 - k² of
    :func:`.elliptic_landen` (Abramowitz & Stegun 16.15) times dm₁/dk = -2,
    from sn = tanh, cn = dn = sech (kept >= 1e-200) and u."""
    sn, _, cn, _ = vals
    usc = u * sn * cn                      # u tanh sech
    big = sn * sn / cn                     # tanh²/sech
    np.multiply(u * cn, cn, out=out[0])
    out[0] -= sn
    out[0] *= 0.5                          # -(tanh - u sech²)/2
    np.subtract(big, usc, out=out[2])
    out[2] *= 0.5
    np.add(big, usc, out=out[1])
    out[1] *= -0.5
    np.multiply(u, sn * sn, out=out[3])
    out[3] += u
    np.subtract(sn, out[3], out=out[3])
    out[3] *= 0.5                          # -(u(1 + tanh²) - tanh)/2


#: arguments per pass through the chain (longer arrays go in slices), fewer
#: for the complex step, whose rows take twice the room
_CHUNK, _CHUNK_DUAL = 4096, 2048


def fill_rows(u, k, vals, derivs=None):
    """sn, dn, cn, E(u, k) into the rows of ``vals`` (4, n) for one float k >= 0.

    With ``derivs`` (4, n), also their ∂/∂k at fixed u, same order: closed
    forms on the closed range, at k = 1 those of :func:`_dk_at_one`, else the
    complex step through the chain (values then from the same complex pass).
    Returns the period count.  Internal interface shared with :mod:`.elastica`.
    """
    n = u.shape[0]
    chunk = _CHUNK if derivs is None or k == 1.0 or _plan(k).closed is not None else _CHUNK_DUAL
    if n > chunk and k != 0.0:
        # long arrays in slices: the work rows of one slice stay in cache
        turns = np.empty(n)
        for a in range(0, n, chunk):
            b = a + chunk
            turns[a:b] = fill_rows(u[a:b], k, vals[:, a:b],
                                   None if derivs is None else derivs[:, a:b])
        return turns
    if k == 0.0:
        np.sin(u, out=vals[0])
        vals[1].fill(1.0)
        np.cos(u, out=vals[2])
        vals[3] = u
        if derivs is not None:
            derivs.fill(0.0)
        return np.rint(u / math.pi)
    plan = _plan(k)
    if derivs is None:
        return _run(plan, u, vals)[0]
    if k == 1.0 or plan.closed is not None:
        work = _scratch("work", (8 + len(plan.chain.levels), u.shape[0]))
        j = _run(plan, u, vals, work)[0]
        if k == 1.0:
            _dk_at_one(u, vals, derivs)
        else:
            _closed_dk(u, _closed(k), work, vals, derivs)
        return j
    dual = _plan(k, True)
    z = _scratch("dual", (4, u.shape[0]), complex)
    j, shifted = _run(dual, u, z)
    vals[...] = z.real
    np.multiply(z.imag, 1.0 / STEP, out=derivs)
    if shifted:         # the reduced argument moves with k: ∂x/∂k = -j·∂period/∂k
        sn, dn, cn, _ = vals
        minus_dperiod, factors = dual.closed
        rows = _scratch("dx", (4, u.shape[0]))
        np.multiply(cn, dn, out=rows[0])       # ∂sn/∂x = cn dn
        np.multiply(sn, cn, out=rows[1])       # ∂dn/∂x = -k² sn cn
        np.multiply(sn, dn, out=rows[2])       # ∂cn/∂x = -sn dn
        np.multiply(dn, dn, out=rows[3])       # ∂E/∂x = dn²
        rows *= factors
        rows *= j * minus_dperiod
        derivs += rows
    return j


def _evaluate_scalar(u, k, want_dk):
    """:func:`evaluate` fields for one float k > 0 and a 1-D array u."""
    vals = np.empty((4, u.shape[0]))
    if not want_dk:
        j = fill_rows(u, k, vals)
        return vals[0], vals[2], vals[1], vals[3], j, None, None, None, None
    derivs = np.empty((4, u.shape[0]))
    j = fill_rows(u, k, vals, derivs)
    return vals[0], vals[2], vals[1], vals[3], j, derivs[0], derivs[2], derivs[1], derivs[3]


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
    An array k is evaluated one distinct modulus at a time.
    """
    u = np.asarray(u, dtype=float)
    if np.ndim(k) == 0 and u.ndim <= 1:
        # the fit's case: one modulus, a vector of arguments
        try:
            kf = float(k)
        except (TypeError, ValueError):
            kf = math.nan
        if not (math.isfinite(kf) and kf >= 0.0):
            _check_modulus(k)              # raises with the right message
        uu = u.reshape(1) if u.ndim == 0 else u
        parts = _at_zero(uu, want_dk) if kf == 0.0 else _evaluate_scalar(uu, kf, want_dk)
        if u.ndim == 0:
            parts = [None if p is None else p.reshape(()) for p in parts]
        return Evaluation(*parts)
    k = _check_modulus(k)
    uu, kb = np.broadcast_arrays(u, k)
    shape = uu.shape
    uu = uu.reshape(-1)
    kb = kb.reshape(-1)
    moduli, which = np.unique(kb, return_inverse=True)
    if moduli.size == 1:
        k0 = float(moduli[0])
        parts = _at_zero(uu, want_dk) if k0 == 0.0 else _evaluate_scalar(uu, k0, want_dk)
    else:
        parts = [None if (i >= 5 and not want_dk) else np.empty(uu.shape)
                 for i in range(9)]
        for i, km in enumerate(moduli):
            mask = which == i
            km = float(km)
            sub = uu[mask]
            got = _at_zero(sub, want_dk) if km == 0.0 else _evaluate_scalar(sub, km, want_dk)
            for o, p in zip(parts, got):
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
