"""Blade constraints of hot-blade cutting (Brander et al. §5): no inflection, bend radius, length.

§5 names "no inflection points" and "an upper bound on the curvature" as
constraints for stable blades; a blade also has a length.  Each is
optional.  They enter in two ways: as acceptance criteria when the
segmentation chooses pieces, and as inequality constraints c ≤ 0 of the
joint fit.  The final report per piece uses exact checks:

* *Inflection inside a piece*: the curvature (2.4) κ = (2k/S)·cn(s) changes
  sign strictly inside the parameter interval, i.e. for 0 < k < 1 an odd
  multiple of K(k) lies strictly between s0 and s0 + ℓ (relative margin
  1e-9 of the interval, so a zero exactly at an end is not inside).  Lines
  (κ ≡ 0), arcs and k ≥ 1 elastica have none.
* *Maximum curvature*: max |κ| over the piece, from the ends, the interior
  extrema of |cn| (where sn = 0) and a dense sample.
* *Length*: S·|ℓ|.
* *Stable* (``stable_only``, §6): the piece with its ends, end tangents and
  length held is a stable equilibrium (``engine.continuous.stability``).  It
  is no inequality of the joint fit; splitting mends it (a short enough
  sub-arc is stable), so the split loop cuts an unstable piece in the middle.
"""

import dataclasses
import math
from typing import Optional

import numpy as np
from scipy.special import ellipk

from ..continuous import stability
from . import pieces as pc

#: curvature samples per piece used as inequality constraints in the joint fit, denser
#: near the ends (Chebyshev points): a sign change just inside an end is caught too
GRID = 0.5 * (1.0 - np.cos(np.linspace(0.0, math.pi, 25)))


@dataclasses.dataclass
class BladeLimits:
    no_inflection: bool = False
    max_curvature: Optional[float] = None
    max_length: Optional[float] = None
    stable_only: bool = False

    @property
    def active(self):
        """True when a limit enters the joint fit as an inequality (``stable_only`` does not)."""
        return bool(self.no_inflection or self.max_curvature is not None
                    or self.max_length is not None)

    @property
    def checked(self):
        """True when any limit is checked per piece."""
        return self.active or bool(self.stable_only)

    def scaled(self, length):
        """The same limits for the curve scaled by 1/``length``."""
        return BladeLimits(
            no_inflection=self.no_inflection,
            max_curvature=None if self.max_curvature is None else self.max_curvature * length,
            max_length=None if self.max_length is None else self.max_length / length,
            stable_only=self.stable_only)


def _interval(piece):
    s_lo = min(piece.s0, piece.s0 + piece.ell)
    return s_lo, max(piece.s0, piece.s0 + piece.ell)


def has_inflection(piece):
    """True when the curvature of ``piece`` changes sign strictly inside it."""
    k = float(piece.k)
    if not (0.0 < k < 1.0) or not math.isfinite(k):
        return False
    lo, hi = _interval(piece)
    eps = 1e-9 * (hi - lo)
    K = float(ellipk(k * k))
    # odd multiples (2j+1)K inside (lo + eps, hi - eps)
    j = math.floor(((lo + eps) / K - 1.0) / 2.0) + 1
    return (2 * j + 1) * K < hi - eps


def inflection_parameter(piece):
    """t in (0, 1) of the first sign change of the curvature inside ``piece``, or None.

    κ = (2k/S)·cn(s) (2.4) is zero at the odd multiples of K(k) (0 < k < 1).
    """
    if not has_inflection(piece):
        return None
    lo, hi = _interval(piece)
    eps = 1e-9 * (hi - lo)
    K = float(ellipk(float(piece.k) ** 2))
    j = math.floor(((lo + eps) / K - 1.0) / 2.0) + 1
    s = (2 * j + 1) * K
    return float((s - piece.s0) / piece.ell)


def max_abs_curvature(piece):
    """max |κ(t)| over t ∈ [0, 1]."""
    k = float(piece.k)
    t = [np.linspace(0.0, 1.0, 257)]
    if math.isfinite(k) and k > 0.0 and piece.ell != 0.0:
        lo, hi = _interval(piece)
        period = 2.0 * float(ellipk(k * k)) if k < 1.0 else 2.0 * float(ellipk(1.0 / k ** 2)) / k
        if math.isfinite(period) and period > 0 and (hi - lo) / period < 1e5:
            s = period * np.arange(math.ceil(lo / period), math.floor(hi / period) + 1)
            t.append((s - piece.s0) / piece.ell)
    t = np.clip(np.concatenate(t), 0.0, 1.0)
    return float(np.max(np.abs(piece.curvature(t))))


def check(piece, limits, *, rtol=1e-9):
    """Per piece: {"no_inflection": ok, "max_curvature": ok, "max_length": ok, "stable": ok}
    for the limits that are set."""
    out = {}
    if limits.no_inflection:
        out["no_inflection"] = not has_inflection(piece)
    if limits.max_curvature is not None:
        out["max_curvature"] = max_abs_curvature(piece) <= limits.max_curvature * (1 + rtol)
    if limits.max_length is not None:
        out["max_length"] = pc.length_and_grad(piece)[0] <= limits.max_length * (1 + rtol)
    if limits.stable_only:
        out["stable"] = stability.is_stable(piece)
    return out


def inequalities(piece, mask, limits, sign):
    """Blade limits as c ≤ 0 rows (values, (n, 7) Jacobian) for the joint fit.

    ``sign`` is the sign the curvature of the piece keeps (no inflection).
    Curvature limits are imposed on ``GRID``; the exact checks above decide
    the report.
    """
    values, jac = [], []
    if limits.no_inflection or limits.max_curvature is not None:
        kap, g = pc.curvature_and_jac(piece, GRID, mask)
        if limits.max_curvature is not None:
            km2 = limits.max_curvature ** 2
            values.append((kap ** 2 - km2) / km2)
            jac.append(2.0 * kap[:, None] * g / km2)
        if limits.no_inflection:
            ks = limits.max_curvature or 1.0
            values.append(-sign * kap / ks)
            jac.append(-sign * g / ks)
    if limits.max_length is not None:
        length, g = pc.length_and_grad(piece)
        values.append(np.array([(length - limits.max_length) / limits.max_length]))
        jac.append((g / limits.max_length)[None, :])
    if not values:
        return np.zeros(0), np.zeros((0, 7))
    return np.concatenate(values), np.concatenate(jac)
