"""Canonical parameters: one curve (traversed from t = 0 to t = 1) ↔ one parameter set.

γ(t) = S·R_φ·ζ_k(s0 + ℓt) + p with p = (x0, y0) (§2.2) writes the same curve in many
ways; fits at different sample counts land on different ones (issue 13: s0 5.13,
ℓ -4.66 and s0 0.537, ℓ 4.68 for one S-curve).  ``canonical`` maps every way to one.

Convention (K = ``quarter_period(k)``, the paper's K(1/k)/(2k) for k > 1; P = 4K the
period of the curvature 2k·cn for every k ≠ 1):
* 0 < k < 1: ℓ > 0, s0 ∈ [-P/2, P/2), φ ∈ [-π, π).
* k = 1 and k > 1: the sign of ℓ is kept (no flip exists, see below); s0 ∈ [-P/2, P/2)
  (k = 1 has no period: s0 is kept); φ ∈ [-π, π).
* k = 0 (a line): s0 = 0, ℓ = 1, S = the length, φ ∈ [-π, π) the direction and p the
  start point, as :meth:`Elastica.line` makes it.
* ``CircularArc`` (k = ∞): returned as it is.
k and S (apart from the line) never change; p is recomputed so that γ(0) stays put.
``fit`` reports its curve so (``FitResult.elastica``), ``fit_piecewise`` its pieces
(``piecewise.result.assemble``, at output only).

Identities (E(·) is the integral in the argument, E odd, cn even, sn odd):
1. Period.  cn, dn² and sn·dn repeat every P, so ζ'(s) = (2dn² - 1, 2k sn dn) does and
   ζ(s + P) = ζ(s) + ζ(P) - ζ(0) = ζ(s) + (2E(P) - P, 0): a translation.  Hence
   (s0, p) -> (s0 - jP, p + j·S·R_φ(2E(P) - P, 0)) gives the same γ(t) for integer j.
   For k < 1 the tangent angle θ (bounded branch) is unchanged; for k > 1 θ gains 2π
   per period, so ``tangent_angle`` moves by 2πj: the same direction.
2. Reversal, 0 <= k < 1.  ζ(-s) = -conj ζ(s) (E odd, cn even) is the reflection in
   the y-axis.  The half period gives sn(s + 2K) = -sn, cn(s + 2K) = -cn,
   dn(s + 2K) = dn, E(s + 2K) = E(s) + 2E(k), so ζ(s + 2K) = (ζx(s) + 4E(k) - 2K,
   4k - ζy(s)): a glide reflection in y = 2k.  Composed, the two reflections are a
   rotation by π: ζ(2K - s) = 2ζ(K) - ζ(s), the point symmetry about the inflection
   point ζ(K) = (2E(k) - K, 2k).  With s' = 2K - s = (2K - s0) + (-ℓ)t:
       γ(t) = S·R_φ(2ζ(K) - ζ(s')) + p = S·R_{φ+π}·ζ(s') + (p + 2S·R_φ·ζ(K)),
   i.e. (s0, ℓ, φ, p) -> (2K - s0, -ℓ, φ + π, p + 2S·R_φ·ζ(K)), the same points in the
   same order.  sn(2K - s) = sn(s), dn(2K - s) = dn(s), so θ(s') = θ(s) and the
   tangent angle φ + π + θ(s') equals the old φ + θ(s) + π exactly; the signed
   curvature sign(ℓ)(2k/S)cn(s) is unchanged since cn(2K - s) = -cn(s).
3. No reversal for k >= 1.  There cn(s, k) = dn(ks, 1/k) > 0 (sech at k = 1), so the
   signed curvature sign(ℓ)(2k/S)cn has the sign of ℓ on the whole segment; rotations
   and translations keep the signed curvature and the family has no reflection, so no
   ℓ > 0 parameter set traces a curve with ℓ < 0.  (At the vertex s = 2K the curve
   is only mirror symmetric: ζ(4K - s) is ζ(s) reflected in the vertical line
   through ζ(2K), which composed with ζ(-s) = -conj ζ(s) is identity 1 again.)
   Consequence: the canonical form jumps at k = 1 (ℓ < 0 just above, ℓ > 0 just
   below); curves fitted with k within rounding of 1 may come out on either side.
4. Line (k = 0): ζ_0(s) = (s, 0), so γ(t) = γ(0) + ℓS·t·(cos φ, sin φ): the segment
   from γ(0) of length |ℓ|S in the direction φ (+π when ℓ < 0).

The implementation reduces s0 with the exact IEEE remainder and sets p = γ(0) -
S·R_φ'·ζ(s0') (identities 1-2 in closed form give the same p; anchoring at γ(0)
keeps the start point where the input put it, to one rounding, and needs no
bookkeeping of j).  A set already canonical is returned as it is, so canonical is idempotent
exactly.  φ is reduced mod 2π, so ``tangent_angle`` of the result may differ from the
input's by a multiple of 2π (identity 1 for k > 1 does that too).
"""

import math

import numpy as np

from .elliptic import quarter_period

__all__ = ["canonical", "fundamental_period"]

TWO_PI = 2.0 * math.pi


def fundamental_period(k):
    """P = 4K, the period of the curvature 2k·cn(s, k); None at k = 1 and k = ∞."""
    if not (math.isfinite(k) and k != 1.0):
        return None
    return 4.0 * float(quarter_period(k))


def _in_window(x, width):
    """x reduced into [-width/2, width/2) by an exact remainder (x itself when already in)."""
    half = 0.5 * width
    if -half <= x < half:
        return x
    r = math.remainder(x, width)      # exact, in [-half, half]
    return -half if r >= half else r


def _line(el):
    start = np.asarray(el.points(np.array([0.0])))[0]
    phi = el.phi + (math.pi if el.ell < 0.0 else 0.0)
    return type(el)(0.0, 0.0, 1.0, el.length, _in_window(phi, TWO_PI),
                    float(start[0]), float(start[1]))


def canonical(el):
    """The canonical parameter set of ``el`` (module docstring); the same γ(t) to rounding."""
    from .circular_arc import CircularArc
    if isinstance(el, CircularArc):
        return el
    k = el.k
    if k == 0.0:
        if el.s0 == 0.0 and el.ell == 1.0 and -math.pi <= el.phi < math.pi:
            return el
        return _line(el)
    s0, ell, phi = el.s0, el.ell, el.phi
    period = fundamental_period(k)
    if ell < 0.0 and k < 1.0:
        # identity 2: the point symmetry about the inflection point ζ(K)
        s0, ell, phi = 0.5 * period - s0, -ell, phi + math.pi
    if period is not None:
        s0 = _in_window(s0, period)
    phi = _in_window(phi, TWO_PI)
    if (s0, ell) == (el.s0, el.ell):
        if phi == el.phi:
            return el
        # a rotation by a multiple of 2π only: p stays exactly
        return type(el)(k, s0, ell, el.S, phi, el.x0, el.y0)
    start = np.asarray(el.points(np.array([0.0])))[0]
    moved = type(el)(k, s0, ell, el.S, phi, 0.0, 0.0)
    offset = start - np.asarray(moved.points(np.array([0.0])))[0]
    return type(el)(k, s0, ell, el.S, phi, float(offset[0]), float(offset[1]))
