"""Landen/Gauss transformations: the numerical core behind :mod:`.elliptic`.

Two schemes evaluate sn, cn, dn and E(u) = ∫₀ᵘ dn² on a *reduced* argument
(one quarter period each side of 0, see :mod:`.elliptic`):

* descending (Gauss) for small moduli, 0 <= k < 1/√2.  Gauss's transformation
  k -> k₁ = (1 - k')/(1 + k') = k²/(1 + k')² is applied until k_N < 3e-5;
  there sn, cn, dn, E are sin, cos, 1, y plus their first-order terms in k_N², and the functions
  are rebuilt level by level with

      sn(w,k) = (1+k₁) s / (1 + k₁s²),  cn(w,k) = c d / (1 + k₁s²),
      dn(w,k) = (1 - k₁s²) / (1 + k₁s²),
      E(w,k)  = [2E(y,k₁) - (1 - k₁²) y + 2k₁ s·cn(w,k)] / (1 + k₁),

  with w = (1 + k₁) y and s, c, d = sn, cn, dn(y, k₁).  The E step is our own
  derivation (from ∫du/(1 + dn) = [u - E + cn(1 - dn)/sn]/k²); the tests
  check it against mpmath and quadrature.

* ascending (Landen) for moduli near 1, 1/√2 <= k <= √2, *on both sides of 1*.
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

How it is computed (the cost is numpy's per-call overhead, so the point is
few array operations).  Everything that depends on k alone is formed once in
plain Python by :func:`descend_chain` / :func:`ascend_chain` (cached per k by
:mod:`.elliptic`): the moduli, and scale factors that let each level run on
*rescaled* variables.  Descending, sn = λ·s̃ and c·d = μ·P; a level is
w = 1/(q'·s̃² + ½) (= 2/(1 + k₁sn²)), s̃ <- s̃·w, P <- P·w·(w - 1) with one
scalar q' = k₁λ²/2, λ gaining (1 + k₁)/2 and μ a factor ½ per level; the
bottom values are divided by the bottom λ, μ chosen so that at the top
sn = s̃, cn = P·w and dn = w - 1 need no scaling.  Ascending, sn = σ·s̃,
cn = γ·c̃, dn = δ·d̃ and a level is s̃ <- s̃c̃/d̃, c̃, d̃ <- d̃ ∓ p̃/d̃, with σ = δ = 1
at the top.  E is linear in rows formed on the way up (one product per
level), so it is a single matrix-vector product at the end; the first-order
terms at the bottom are one small matrix product too.  The sign (-1)^j of a
period reduction flips s̃ and P at the bottom of the Gauss chain, which flips
sn and cn at the top and leaves dn and E.  The formulas are those above;
only where the scalars sit differs, so values agree with a direct evaluation
to rounding.

:func:`climb` runs on float64 rows, or on complex128 rows for a chain built
from the complex modulus k + iε: every step is analytic, so the imaginary
parts carry ε·∂/∂k at fixed argument (complex-step differentiation, exact to
first order without differencing; :mod:`.elliptic` uses it near k = 0 and 1).
"""

import cmath
import collections
import math

import numpy as np

#: below this modulus the Gauss chain stops (first order in k² leaves O(k⁴))
DESCEND_TOL = 3e-5
#: below this |p| the Landen chain stops (first order in p² leaves O(p²/16))
ASCEND_TOL = 2e-7
#: the two schemes meet at the self-complementary modulus
BAND_LO = math.sqrt(0.5)
BAND_HI = math.sqrt(2.0)
#: sech is kept above this (only k = 1 itself, which has no period reduction,
#: gets that far): c/d then stays 1 where both would underflow
SECH_MIN = 1e-200

#: A chain for :func:`climb`.  ``levels``: one scalar per level, bottom first
#: (q' descending, p̃ ascending); ``matrix``: the first-order terms at the
#: bottom, applied to five rows; ``scale`` = y/x, the bottom argument over the
#: reduced one; ``tops``: (γ,) ascending (cn = γc̃ at the top); ``coef``: E at the
#: top as a combination of rows 1 .. n_e - 1 of the work array (y, ...);
#: descending also ``coef_a`` for A = E - k'²x and ``coef_d`` for E - x, the
#: same rows with coefficients formed without cancellation; ``clamp``: sech
#: must be kept >= SECH_MIN (k = 1 exactly).  The scalars that meet arrays
#: are 0-d arrays (numpy converts a Python float at every operation).
Chain = collections.namedtuple(
    "Chain", "descending levels matrix scale tops coef coef_a coef_d n_e clamp")


def _sqrt(x):
    return cmath.sqrt(x) if isinstance(x, complex) else math.sqrt(x)


def descend_chain(k, s_factor=1.0, with_a=None):
    """Gauss's chain for :func:`climb`, for one modulus 0 <= k < 1/√2 (float or complex).

    Rows of the work array: [j, y, T_1 .. T_L, w0, then five bottom rows]
    (w0 = y - sin y cos y, T_i = s̃·cn of level i).  With w = 2/(1 + q sn²)
    a level is s̃ <- s̃·w, P <- P·w·(w - 1), where sn = λs̃ and c·d = μP with
    λ gaining (1 + q)/2 and μ a factor 1/2 per level; the bottom values are
    scaled so that the top s̃ and P·w are ``s_factor``·sn and cn themselves.
    ``with_a``: also ``coef_a`` (True) or ``coef_d`` (False), else neither.
    """
    moduli = []
    kn = k
    while abs(kn.real) > DESCEND_TOL:
        kp = _sqrt((1.0 - kn) * (1.0 + kn))
        kn = (kn / (1.0 + kp)) ** 2
        moduli.append(kn)
    moduli.reverse()                            # bottom first
    h = 0.25 * kn * kn                          # first-order term at the bottom
    scale = grow = 1.0
    for q in moduli:
        scale = scale / (1.0 + q)
        grow = grow * 0.5 * (1.0 + q)
    # λ, μ at the bottom; arg: the lower argument of a level over y
    lam0, mu0 = 1.0 / (s_factor * grow), 2.0 ** len(moduli)
    lam, mu, arg = lam0, mu0, 1.0
    # E = y - 2h·w0, A = E - k'²y = 4h·y - 2h·w0, E - y = -2h·w0 at the bottom
    e_y, a_y, d_y, c_w, c_t, levels = 1.0, 4.0 * h, 0.0, -2.0 * h, [], []
    for q in moduli:
        b = 2.0 / (1.0 + q)
        v = b * q * arg                         # the level's lower argument, times b·q
        # E <- b(E - (1 - q)(1 + q)/2·v + q·s·cn); A <- b(A + q(1 - q)v + q·s·cn);
        # E - v <- b(E - v - q·v + q·s·cn), with s·cn = (λμ/2)·T
        e_y = b * e_y - (1.0 - q) * arg
        a_y = b * a_y + (1.0 - q) * v
        d_y = b * d_y - v
        c_w = b * c_w
        c_t = [b * c for c in c_t] + [b * q * 0.5 * lam * mu]
        levels.append(0.5 * q * lam * lam)      # 1/w = (1 + q λ²s̃²)/2
        lam = 0.5 * (1.0 + q) * lam
        mu = 0.5 * mu
        arg = arg * (1.0 + q)
    if moduli:      # s̃ = (sy - h·w0·cy)/λ, P = (cy + h·sy·w0 - 2h·sy·sc)/μ  (c·d to first order)
        matrix = [[1.0 / lam0, -h / lam0, 0.0, 0.0, 0.0],
                  [0.0, 0.0, 1.0 / mu0, h / mu0, -2.0 * h / mu0]]
    else:           # no level: sn, cn and dn - 1 = -2h sy² directly
        matrix = [[s_factor, -h * s_factor, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, h, 0.0],
                  [0.0, 0.0, 0.0, 0.0, -2.0 * h]]
    rows = [e_y] + c_t + [c_w]
    extra = None if with_a is None else [a_y if with_a else d_y] + c_t + [c_w]
    return Chain(True, _scalars(levels), _array(matrix, k), scale, None, rows,
                 extra if with_a else None, extra if with_a is False else None,
                 3 + len(moduli), False)


def ascend_chain(k):
    """Landen's ascending chain for :func:`climb`, one modulus 1/√2 <= k <= √2.

    Rows of the work array: [j, y, y·t², R_1 .. R_L, t, then four bottom rows];
    E = (1 - q)t + q·y + q·y·t² carried up, plus one term R_i = s̃c̃/d̃ per level.
    sn = σs̃, cn = γc̃, dn = δd̃ with the bottom values scaled so that σ = δ = 1
    at the top (γ remains: ``tops`` = (γ,)).
    """
    p = (1.0 - k) / (1.0 + k)
    ps = [p]
    while abs(p.real) > ASCEND_TOL:       # at least one level, so that ∂/∂k is right at k = 1
        m = _sqrt((1.0 - p) * (1.0 + p))
        p = p * p / (1.0 + m) ** 2        # p_{n+1} = (1 - M)/(1 + M)
        ps.append(p)
    ps.reverse()                           # bottom first
    q = 0.25 * p * p
    scale = 1.0
    for p in ps:
        scale = scale / (1.0 + p)
    d0 = 1.0 / scale                       # δ (and γ) at the bottom: δ = 1 at the top
    sg, cg, dg, arg = 1.0, d0, d0, 1.0     # σ, γ, δ and the lower argument / y
    c_y, c_2, c_t, c_r, levels = q, q, 1.0 - q, [], []
    for p in ps:
        b = 2.0 / (1.0 + p)
        rc = sg * cg / dg                  # s·c/d = rc·R
        c_y = b * c_y + 2.0 * p * arg / (1.0 + p)
        c_2, c_t = b * c_2, b * c_t
        c_r = [b * c for c in c_r] + [-(1.0 - p) * rc]
        levels.append(p / (dg * dg))
        sg, cg, dg = (1.0 + p) * rc, dg / (1.0 - p), dg / (1.0 + p)
        arg = arg * (1.0 + p)
    # σ is linear in its bottom value: take that as 1/σ_top (R_L is then sn)
    c_r = [c / sg for c in c_r]
    # rows t, h, y·h², t²/h, y·t·h:  s = (1+q)t - q·yh²,  c, d = h ∓ q·t²/h + q·yth
    matrix = [[(1.0 + q) * sg, 0.0, -q * sg, 0.0, 0.0], [0.0, scale, 0.0, -q * scale, q * scale],
              [0.0, scale, 0.0, q * scale, q * scale]]
    return Chain(False, _scalars(levels), _array(matrix, k), scale, _scalars((cg,)),
                 [c_y, c_2] + c_r + [c_t], None, None, 4 + len(ps), k == 1.0)


def _array(rows, k):
    return np.array(rows, dtype=complex if isinstance(k, complex) else float)


def _scalars(values):
    return tuple(np.asarray(v) for v in values)


_ONE = np.asarray(1.0)
_HALF = np.asarray(0.5)


def _sincos(y, s_out, c_out):
    """sin y, cos y into the given rows; complex y = Y + iδ to first order in δ."""
    if y.dtype.kind != "c":
        np.sin(y, out=s_out)
        np.cos(y, out=c_out)
        return
    dy = y.imag
    sr, cr = s_out.real, c_out.real
    np.sin(y.real, out=sr)
    np.cos(y.real, out=cr)
    np.multiply(dy, cr, out=s_out.imag)
    np.multiply(dy, sr, out=c_out.imag)
    np.negative(c_out.imag, out=c_out.imag)


def _tanh_sech(y, t_out, h_out, clamp):
    """tanh y and sech y into the rows (sech kept >= SECH_MIN when ``clamp``).

    Returns cosh y (None for complex y = Y + iδ, done to first order in δ).
    """
    real = y.dtype.kind != "c"
    yr, tr, hr = (y, t_out, h_out) if real else (y.real, t_out.real, h_out.real)
    np.tanh(yr, out=tr)
    if clamp:
        cosh = np.abs(yr)
        np.minimum(cosh, 700.0, out=cosh)      # cosh(700) is still finite
        np.cosh(cosh, out=cosh)
        np.reciprocal(cosh, out=hr)
        np.maximum(hr, SECH_MIN, out=hr)
    else:                                      # a reduced argument: |y| < 20
        cosh = np.cosh(yr)
        np.reciprocal(cosh, out=hr)
    if real:
        return cosh
    dy = y.imag
    np.multiply(hr, hr, out=t_out.imag)        # d tanh = sech² dy
    t_out.imag *= dy
    np.multiply(hr, tr, out=h_out.imag)        # d sech = -sech tanh dy
    h_out.imag *= dy
    np.negative(h_out.imag, out=h_out.imag)
    return None


#: np.dot without the __array_function__ dispatch (a visible cost at n ~ 200)
_dot = getattr(np.dot, "_implementation", np.dot)


def climb(chain, work, s_out, c_out, d_out, sig=None, flip_d=False):
    """sn, cn, dn at the bottom argument y = work[1] into the three rows.

    ``work`` is an (8 + L, n) array, L = len(chain.levels), float64 or
    complex128 like the chain; row 1 holds y on entry, and on return rows
    1 .. chain.n_e - 1 hold the rows that ``chain.coef`` combines into E
    (row 0 is the caller's).  ``sig`` (±1 per argument, or None) flips sn and
    cn, or sn and dn when ``flip_d`` (the signs of a period reduction).
    """
    L = len(chain.levels)
    y = work[1]
    bottom = work[3 + L:8 + L]
    if chain.descending:
        w0 = work[2 + L]
        sy, w0cy, cy, r3, r4 = bottom
        _sincos(y, sy, cy)
        sc = sy * cy
        np.subtract(y, sc, out=w0)               # y - sin y cos y
        np.multiply(w0, cy, out=w0cy)
        if L == 0:
            np.multiply(w0, sy, out=r3)
            np.multiply(sy, sy, out=r4)
            sn, cn, dn = _dot(chain.matrix, bottom)
            dn += _ONE
            if sig is not None:
                sn *= sig
                cn *= sig
            s_out[...] = sn
            c_out[...] = cn
            d_out[...] = dn
            return
        np.multiply(sy, w0, out=r3)
        np.multiply(sy, sc, out=r4)
        sp = _dot(chain.matrix, bottom)          # s̃, P at the bottom
        if sig is not None:                      # flips sn and cn at the top, not E, dn
            sp *= sig
        s, cd = sp
        last = L - 1
        for i, qh in enumerate(chain.levels):
            w = s * s
            w *= qh
            w += _HALF
            np.reciprocal(w, out=w)              # w = 2/(1 + q sn²)
            if i == last:                        # the top: sn, cn, dn themselves
                np.multiply(cd, w, out=c_out)
                np.multiply(s, c_out, out=work[2 + i])
                np.multiply(s, w, out=s_out)
                np.subtract(w, _ONE, out=d_out)
                return
            cd *= w                              # ∝ cn of this level
            np.multiply(s, cd, out=work[2 + i])  # T_i for E
            s *= w
            w -= _ONE                            # dn = w - 1
            cd *= w
    t, h, yhh, ttc, yth = bottom
    cosh = _tanh_sech(y, t, h, chain.clamp)
    yh = y * h
    np.multiply(yh, h, out=yhh)
    if cosh is None:
        np.divide(t * t, h, out=ttc)
    else:
        np.multiply(t, t * cosh, out=ttc)        # t²/h (without the clamp of h)
    yt = y * t
    np.multiply(yt, h, out=yth)
    np.multiply(yt, t, out=work[2])              # y·t² for E
    s, c, d = _dot(chain.matrix, bottom)
    last = L - 1
    for i, pt in enumerate(chain.levels):
        rho = np.reciprocal(d)
        r = work[3 + i]
        np.multiply(s, c, out=r)
        r *= rho                                 # R_i = s̃c̃/d̃, the next s̃
        rho *= pt
        if i == last:
            break
        np.subtract(d, rho, out=c)
        d += rho
        s = r
    # the top: sn = R_L, cn = γ(d̃ - p̃/d̃), dn = d̃ + p̃/d̃
    gamma = chain.tops[0]
    if sig is None:
        s_out[...] = r
        np.subtract(d, rho, out=c_out)
        c_out *= gamma
        np.add(d, rho, out=d_out)
        return
    np.multiply(r, sig, out=s_out)
    np.subtract(d, rho, out=c_out)
    np.add(d, rho, out=d_out)
    if flip_d:                                   # sn and dn flip (1 < k <= √2)
        c_out *= gamma
        d_out *= sig
    else:                                        # sn and cn flip
        c_out *= sig * gamma


#: step of the complex-step derivative k + iε.  Products of two imaginary
#: parts put ε²·(∂a/∂k)(∂b/∂k) into the real parts; next to k = 1 the chain
#: has p ~ 1e-16 with ∂p/∂k = -1/2 and ∂/∂k of e^{2|y|} ~ 1e16, so ε must be
#: far below 1e-40 for the values to stay exact, yet ε·∂/∂k must not underflow
STEP = 1e-100


def _reduced(chain_of, x, k, want_dk):
    x = np.atleast_1d(np.asarray(x, dtype=float)).reshape(-1)
    k = float(k)
    chain = chain_of(complex(k, STEP) if want_dk else k)
    work = np.empty((8 + len(chain.levels), x.size), complex if want_dk else float)
    np.multiply(x, chain.scale, out=work[1])
    out = np.empty((4, x.size), work.dtype)
    climb(chain, work, out[0], out[1], out[2])
    _dot(np.asarray(chain.coef, work.dtype), work[1:chain.n_e], out[3])
    if not want_dk:
        return tuple(out) + (None, None, None)
    return tuple(out.real.copy()) + tuple(out.imag[:3] / STEP)


def descend(x, k, want_dk=False):
    """sn, cn, dn, E at (x, k) for one float 0 <= k < 1/√2 and |x| <= K(k).

    Returns ``(s, c, d, e, ds, dc, dd)``; the last three (∂/∂k at fixed x)
    are None unless ``want_dk``.
    """
    return _reduced(descend_chain, x, k, want_dk)


def ascend(x, k, want_dk=False):
    """sn, cn, dn, E at (x, k) for one float 1/√2 <= k <= √2 on the reduced argument.

    For k <= 1 the reduced range is |x| <= K(k); for k > 1 it is
    |x| <= 2K(k) with the paper's K(k) = K(1/k)/(2k) (one period of cn).
    Returns ``(s, c, d, e, ds, dc, dd)`` like :func:`descend`.
    """
    return _reduced(ascend_chain, x, k, want_dk)


def complete_scalar(k, kp):
    """K, E and their k-derivatives for one float 0 <= k < 1 and its k'.

    Also returns E - k'²K = K(k²/2 - Σₙ₌₁ 2^(n-1) c_n²) and E - K = -K·Σ
    without cancellation (sums of the AGM; the derivatives are formed from
    them, so they need no series near k = 0 except where k² underflows).
    """
    a, b = 1.0, kp
    tail, power = 0.0, 0.5
    for _ in range(40):
        c = 0.5 * (a - b)
        a, b = 0.5 * (a + b), math.sqrt(a * b)
        power *= 2.0
        tail += power * c * c
        if not abs(c) > 1e-17 * a:
            break
    big_k = 0.5 * math.pi / a
    half = 0.5 * k * k
    e_kp = big_k * (half - tail)           # E - k'²K
    e_k = -big_k * (half + tail)           # E - K
    big_e = big_k + e_k
    if k < 1e-150:
        return big_k, big_e, 0.25 * math.pi * k, -0.25 * math.pi * k, e_kp, e_k
    return big_k, big_e, e_kp / (k * kp * kp), e_k / k, e_kp, e_k


def complete(k, kp=None):
    """K(k), E(k) and their k-derivatives for 0 <= k < 1 (floats or arrays).

    Arithmetic-geometric mean of (1, k'), with k' = √((1-k)(1+k)) formed
    without cancellation unless the caller passes an accurate ``kp`` (needed
    for k = 1/k₀ with k₀ just above 1, where 1 - 1/k₀ would lose digits); E = K·(1 - Σ 2^(n-1) c_n²).  The derivatives are
    dK/dk = (E - k'²K)/(k k'²) and dE/dk = (E - K)/k, replaced by their
    Maclaurin series below k = 1e-3 where those quotients cancel.
    """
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
