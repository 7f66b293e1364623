"""Landen/Gauss transformations: the numerical core behind :mod:`.elliptic`.

Two schemes evaluate sn, cn, dn and E(u) = ∫₀ᵘ dn² on a *reduced* argument
(one quarter period each side of 0, see :mod:`.elliptic`), and optionally the
partial derivatives of sn, cn, dn with respect to the modulus at fixed argument
(forward-mode differentiation through the recursion):

* :func:`descend` for small moduli, 0 <= k < 1/√2.  Gauss's transformation
  k -> k₁ = (1 - k')/(1 + k') = k²/(1 + k')² is applied until k_N < 3e-5;
  there sn, cn, dn, E are sin, cos, 1, y plus their first-order terms in k_N², and the functions
  are rebuilt level by level with

      sn(w,k) = (1+k₁) s / (1 + k₁s²),  cn(w,k) = c d / (1 + k₁s²),
      dn(w,k) = (1 - k₁s²) / (1 + k₁s²),
      E(w,k)  = [2E(y,k₁) - (1 - k₁²) y + 2k₁ s·cn(w,k)] / (1 + k₁),

  with w = (1 + k₁) y and s, c, d = sn, cn, dn(y, k₁).  The E step is our own
  derivation (from ∫du/(1 + dn) = [u - E + cn(1 - dn)/sn]/k²); the tests
  check it against mpmath and quadrature.

* :func:`ascend` for moduli near 1, 1/√2 <= k <= √2, *on both sides of 1*.
  With p = (1 - k)/(1 + k) (negative when k > 1) and M = √(1 - p²),

      sn(u,k) = (1+p) s c/d,   cn(u,k) = (d - p/d)/(1 - p),
      dn(u,k) = (d + p/d)/(1 + p),
      E(u,k)  = [2E(v,M) + 2p v - M² s c/d] / (1 + p),

  with v = u/(1 + p) and s, c, d = sn, cn, dn(v, M).  The step is repeated
  (p_{n+1} = p_n²/(1 + M_n)²) until |p| < 2e-7, where the functions are
  tanh, sech, sech and E = tanh plus first-order terms in p².  Every map in this chain is analytic in k
  across k = 1 (p passes through 0), so values *and* k-derivatives are smooth
  there; nothing divides by k'² = 1 - k².  The identities hold for p < 0 by
  analytic continuation in p, which is how k in (1, √2] is reached directly.

Derivatives returned are ∂/∂k of sn, cn, dn at fixed argument; the caller
gets ∂E/∂k from identities (see :mod:`.elliptic`).
"""

import collections
import functools
import math

import numpy as np

#: below this modulus the Gauss chain stops (first order in k² leaves O(k⁴))
DESCEND_TOL = 3e-5
#: below this |p| the Landen chain stops (first order in p² leaves O(p²/16))
ASCEND_TOL = 2e-7
#: the two schemes meet at the self-complementary modulus
BAND_LO = math.sqrt(0.5)
BAND_HI = math.sqrt(2.0)
_ONE = np.asarray(1.0)          # a 0-d array operand costs numpy less than a float

#: A chain of moduli: ``levels`` from the bottom up, the bottom modulus
#: ``k_n`` (k_N or p_N) with its derivative ``dk_n`` in the original k, the
#: argument scale x_N/x, ``dlog`` = ∂ log(scale)/∂k, and ``e_x``: the terms
#: linear in x of every level's E step, carried down to the bottom (below).
Chain = collections.namedtuple("Chain", "descending levels k_n dk_n scale dlog e_x")


def _finish_chain(descending, levels, k_n, dk_n, scale, dlog):
    """Chain from top-down ``levels`` (coef[3] = factor of E, coef[4] = of x).

    Each E step reads e <- B·e + X·x + T (B = coef[3], X = coef[4], T the
    level's term in sn, cn).  Unrolled from the bottom (level 1) up, the x
    terms add up to (ΠB)·β·x with β = Σ_i X_i / (B_1···B_i), so the climb
    adds β·x once at the bottom instead of X·x at every level (same
    magnitudes, hence the same rounding, with two operations less a level).
    (Coefficients stay Python floats: converting them to 0-d arrays makes
    each product a little cheaper but costs more than it saves when k
    changes at every call, as in a fit.)
    """
    levels = levels[::-1]
    beta, prod = 0.0, 1.0
    for coef in levels:
        prod = prod * coef[3]
        beta = beta + coef[4] / prod
    return Chain(descending, tuple(levels), k_n, dk_n, scale, dlog, beta)


def _any_above(values, tol):
    if isinstance(values, float):            # the common scalar-k case, cheaply
        return abs(values) > tol
    return bool(np.any(np.abs(values) > tol))


def _sqrt(x):
    return math.sqrt(x) if isinstance(x, float) else np.sqrt(x)


def _near_zero(y, k, dk, dlog, want_dk):
    """Bottom of the Gauss chain: first order in k², error O(k⁴).

    sn = sin y - (k²/4)(y - sin y cos y) cos y, cn = cos y + (k²/4)(...) sin y,
    dn = 1 - (k²/2) sin²y, E = y - (k²/2)(y - sin y cos y).  ``dk`` is
    ∂k/∂k₀ of the original modulus and ``dlog`` = ∂ log(y/x)/∂k₀.
    """
    if isinstance(y, float):          # one argument (see climb)
        yy = np.array([y])            # numpy's own sin and cos, as on a 1-element array
        sy, cy, one = float(np.sin(yy)[0]), float(np.cos(yy)[0]), 1.0
    else:
        sy, cy, one = np.sin(y), np.cos(y), _ONE
    h = 0.25 * k * k
    w = y - sy * cy
    hw = h * w
    s = sy - hw * cy
    c = cy + hw * sy
    d = one - (2.0 * h) * (sy * sy)
    e = y - (hw + hw)
    if not want_dk:
        return s, c, d, e, None, None, None
    dy = y * dlog
    g = 0.5 * k * dk * w            # ∂/∂k of the k² terms, times dk
    ds = c * d * dy - g * cy
    dc = -s * d * dy + g * sy
    dd = -k * k * s * c * dy - k * dk * sy * sy
    return s, c, d, e, ds, dc, dd


def _near_one(y, p, dp, dlog, want_dk):
    """Top of the Landen chain, modulus √(1 - p²): first order in m₁ = p².

    Abramowitz & Stegun 16.15 with A = sinh y cosh y:
    sn = tanh y + (m₁/4)(A - y) sech²y, cn = sech y - (m₁/4)(A - y) tanh y sech y,
    dn = sech y + (m₁/4)(A + y) tanh y sech y, and (integrating dn²)
    E = tanh y + (m₁/4)(y(1 + tanh²y) - tanh y).  On the reduced range
    e^{2|y|} <= 4/|p|, so the neglected terms are O(p²) relative.
    """
    if isinstance(y, float):          # one argument (see climb)
        t = float(np.tanh(np.array([y]))[0])     # numpy's, as on a 1-element array
        z = float(np.exp(np.array([-abs(y)]))[0])
        h = max(2.0 * z / (1.0 + z * z), 1e-200)
    else:
        t, z = np.tanh(y), np.exp(-np.abs(y))
        # sech without overflow; kept above 1e-200 so that c/d stays 1 where it
        # would underflow (only at k = 1 itself, which has no period reduction)
        h = np.maximum(2.0 * z / (1.0 + z * z), 1e-200)
    q = 0.25 * p * p
    # (A -/+ y)·tanh·sech = tanh²/sech -/+ y tanh sech; tiny where sech underflows
    big = t * t / h
    yth = y * t * h
    s = t + q * (t - y * h * h)
    c = h - q * (big - yth)
    d = h + q * (big + yth)
    e = t + q * (y * (1.0 + t * t) - t)
    if not want_dk:
        return s, c, d, e, None, None, None
    dy = y * dlog
    dq = 0.5 * p * dp
    ds = c * d * dy + dq * (t - y * h * h)
    dc = -s * d * dy - dq * (big - yth)
    dd = -(1.0 - p * p) * s * c * dy + dq * (big + yth)
    return s, c, d, e, ds, dc, dd


def descend_chain(k):
    """Gauss's chain of moduli for :func:`climb` (float or array k).

    Depends on k only, so callers with a fixed k compute it once (see
    :func:`.elliptic.evaluate`).  Each level stores its modulus k_{n+1} = q,
    ∂q/∂k₀ and the scalar factors of the climb formulas of the module
    docstring.
    """
    levels = []
    kn, dkn = k, 1.0
    scale, dlog = 1.0, 0.0           # x_n = scale·x, dlog = ∂ log(scale)/∂k
    while _any_above(kn, DESCEND_TOL):
        kp = _sqrt((1.0 - kn) * (1.0 + kn))
        k1 = (kn / (1.0 + kp)) ** 2
        # dk1/dk_n = 2k/((1+k')² k'), finite for k < 1/√2
        dk1 = dkn * 2.0 * kn / ((1.0 + kp) ** 2 * kp)
        scale = scale / (1.0 + k1)
        dlog = dlog - dk1 / (1.0 + k1)
        i_plus = 1.0 / (1.0 + k1)
        # (q, dq, 1 + q, E factor, x factor, sn·cn factor, 2q)
        levels.append((k1, dk1, 1.0 + k1, 2.0 * i_plus, -(1.0 - k1) * scale,
                       2.0 * k1 * i_plus, 2.0 * k1))
        kn, dkn = k1, dk1
    return _finish_chain(True, levels, kn, dkn, scale, dlog)


def ascend_chain(k):
    """Landen's ascending chain for :func:`climb` (float or array k)."""
    p = (1.0 - k) / (1.0 + k)
    dp = -2.0 / (1.0 + k) ** 2
    levels = []
    scale, dlog = 1.0, 0.0
    while True:              # at least one level, so that ∂/∂k is right at k = 1
        scale = scale / (1.0 + p)
        dlog = dlog - dp / (1.0 + p)
        i_plus, i_minus = 1.0 / (1.0 + p), 1.0 / (1.0 - p)
        # (p, dp, 1 + p, E factor, x factor, r factor, 1/(1+p), 1/(1-p))
        levels.append((p, dp, 1.0 + p, 2.0 * i_plus, 2.0 * p * scale * i_plus, 1.0 - p,
                       i_plus, i_minus))
        if not _any_above(p, ASCEND_TOL):
            break
        m = _sqrt((1.0 - p) * (1.0 + p))
        # p_{n+1} = (1 - M)/(1 + M) = p²/(1 + M)², dp_{n+1}/dp_n = 2p/((1+M)² M)
        p, dp = p * p / (1.0 + m) ** 2, dp * 2.0 * p / ((1.0 + m) ** 2 * m)
    return _finish_chain(False, levels, p, dp, scale, dlog)


def _float_reciprocal(v):
    return 1.0 / v


def climb(x, chain, want_dk=False):
    """sn, cn, dn, E (and ∂/∂k of the first three) at x through ``chain``.

    The descending or ascending formulas of the module docstring, applied
    from the bottom of the chain up; the scalar factors of each level were
    formed once by :func:`descend_chain` / :func:`ascend_chain`.  ``x`` is an
    array, or one Python float: a single argument costs ~5x less in floats than
    as a one-element array (numpy's fixed cost per operation dominates).  The
    float path takes its sin, cos, tanh and exp from numpy on one-element arrays
    (not libm's, whose last bits differ, nor numpy's on 0-d inputs, which may take
    another loop), and the rest is correctly rounded arithmetic: its values are bit
    for bit those of a one-element array.
    """
    if isinstance(x, float):
        one, recip = 1.0, _float_reciprocal
    else:
        one, recip = _ONE, np.reciprocal       # 2x cheaper than 1.0 / array
    y = chain.scale * x
    if chain.descending:
        s, c, d, e, ds, dc, dd = _near_zero(y, chain.k_n, chain.dk_n, chain.dlog, want_dk)
        e = e + chain.e_x * x
        for q, dq, one_q, two_ip, _, e_fac, two_q in chain.levels:
            s2 = s * s
            w = recip(q * s2 + one)
            sw = s * w
            cd = c * d
            cn = cd * w
            e = two_ip * e + e_fac * (s * cn)
            if want_dk:
                # mdw = -∂w/∂k₀
                mdw = (w * w) * (dq * s2 + two_q * (s * ds))
                ds = dq * sw + one_q * (ds * w - s * mdw)
                dc = (dc * d + c * dd) * w - cd * mdw
                dd = -2.0 * mdw
            s, c, d = one_q * sw, cn, (w + w) - one
        return s, c, d, e, ds, dc, dd
    s, c, d, e, ds, dc, dd = _near_one(y, chain.k_n, chain.dk_n, chain.dlog, want_dk)
    e = e + chain.e_x * x
    for q, dq, one_q, two_ip, _, e_fac, i_plus, i_minus in chain.levels:
        inv_d = recip(d)                     # one division per level
        r = s * c * inv_d
        g = q * inv_d
        cn = (d - g) * i_minus
        dn = (d + g) * i_plus
        e = two_ip * e - e_fac * r
        if want_dk:
            dr = (ds * c + s * dc - r * dd) * inv_d
            dg = (dq - g * dd) * inv_d
            ds = dq * r + one_q * dr
            dc = (dd - dg + dq * cn) * i_minus
            dd = (dd + dg - dq * dn) * i_plus
        s, c, d = one_q * r, cn, dn
    return s, c, d, e, ds, dc, dd


def descend(x, k, want_dk=False):
    """sn, cn, dn, E at (x, k) for 0 <= k < 1/√2 and |x| <= K(k).

    ``k`` is a float or an array broadcasting with ``x``.  Returns
    ``(s, c, d, e, ds, dc, dd)``; the last three are None unless ``want_dk``.
    """
    return climb(x, descend_chain(k), want_dk)


def ascend(x, k, want_dk=False):
    """sn, cn, dn, E at (x, k) for 1/√2 <= k <= √2 on the reduced argument.

    For k <= 1 the reduced range is |x| <= K(k); for k > 1 it is
    |x| <= 2K(k) with the paper's K(k) = K(1/k)/(2k) (one period of cn).
    Returns ``(s, c, d, e, ds, dc, dd)`` like :func:`descend`.
    """
    return climb(x, ascend_chain(k), want_dk)


@functools.lru_cache(maxsize=256)
def _complete_scalar(k, kp):
    """:func:`complete` for one float modulus, cached: fits reuse a few k often."""
    a, b = 1.0, kp
    csum, power = 0.5 * k * k, 0.5
    for _ in range(40):
        c = 0.5 * (a - b)
        a, b = 0.5 * (a + b), math.sqrt(a * b)
        power *= 2.0
        csum += power * c * c
        if not abs(c) > 1e-17 * a:
            break
    big_k = 0.5 * math.pi / a
    big_e = big_k * (1.0 - csum)
    if k < 1e-3:
        return (big_k, big_e, 0.5 * math.pi * (0.5 * k + 0.5625 * k ** 3),
                -0.5 * math.pi * (0.5 * k + 0.1875 * k ** 3))
    kp2 = kp * kp
    return big_k, big_e, (big_e - kp2 * big_k) / (k * kp2), (big_e - big_k) / k


def complete(k, kp=None):
    """K(k), E(k) and their k-derivatives for 0 <= k < 1 (floats or arrays).

    Arithmetic-geometric mean of (1, k'), with k' = √((1-k)(1+k)) formed
    without cancellation unless the caller passes an accurate ``kp`` (needed
    for k = 1/k₀ with k₀ just above 1, where 1 - 1/k₀ would lose digits); E = K·(1 - Σ 2^(n-1) c_n²).  The derivatives are
    dK/dk = (E - k'²K)/(k k'²) and dE/dk = (E - K)/k, replaced by their
    Maclaurin series below k = 1e-3 where those quotients cancel.
    """
    if isinstance(k, float) and (kp is None or isinstance(kp, float)):
        if kp is None:
            kp = math.sqrt((1.0 - k) * (1.0 + k))
        return _complete_scalar(k, kp)
    k = np.asarray(k, dtype=float)
    if kp is None:
        kp = np.sqrt((1.0 - k) * (1.0 + k))
    a, b = np.ones_like(k), kp
    csum = 0.5 * k * k
    power = 0.5
    for _ in range(40):
        c = 0.5 * (a - b)
        a, b = 0.5 * (a + b), np.sqrt(a * b)
        power *= 2.0
        csum = csum + power * c * c
        if not np.any(np.abs(c) > 1e-17 * a):
            break
    big_k = 0.5 * math.pi / a
    big_e = big_k * (1.0 - csum)
    small = k < 1e-3
    safe_k = np.where(small, 1.0, k)
    kp2 = kp * kp
    dk_big = np.where(small, 0.5 * math.pi * (0.5 * k + 0.5625 * k ** 3),
                      (big_e - kp2 * big_k) / (safe_k * np.where(small, 1.0, kp2)))
    de_big = np.where(small, -0.5 * math.pi * (0.5 * k + 0.1875 * k ** 3),
                      (big_e - big_k) / safe_k)
    return big_k, big_e, dk_big, de_big
