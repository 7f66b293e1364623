"""Where to cut the input into pieces: §5's recursive splitting, and a greedy search that does better.

A *span* [i, j] of the working sample is acceptable when the single-piece
fit of its points, with the end conditions of the continuity asked for
(points held for G0, points and tangents held for G1 and G2: §5's "C¹ if
end-points are fixed"), lies within ``margin · tolerance`` of the span
(two-sided distance, see ``geometry``) and meets every blade limit.  The
margin leaves room for the joint fit, which must also satisfy the join
constraints (for G2 a curvature match that the single fits ignore).

* ``bisect`` is §5's recipe: fit, measure, split in the middle (of arc
  length) until every piece passes.  Its count is reported beside ours.
* ``greedy`` takes from each breakpoint the longest acceptable span, found
  by galloping and bisection on the end index, so splits go where the
  curve wants them rather than at middles; when acceptability is
  hereditary (sub-spans of acceptable spans are acceptable, as they nearly
  are) this gives the fewest pieces.
* ``merge`` then joins neighbours whenever one elastica serves both
  (heredity fails at times, and for a closed curve the pieces at the seam).

Spans are index pairs on the working sample; for a closed curve indices run
modulo the number of distinct points, so a span may wrap over the seam.
A span too short to split further that still fails is kept and flagged:
the fit then reports which piece cannot meet the tolerance or a limit.
"""

import dataclasses
from typing import Any, Dict

import numpy as np

from . import blade
from .geometry import foot_points, polyline_distance

#: fewest working samples on a span (the single fit needs at least four distinct points)
MIN_SPAN = 5


@dataclasses.dataclass
class Candidate:
    i: int
    j: int
    elastica: Any
    deviation: float
    blade: Dict[str, bool]
    ok: bool
    result: Any = None


class SpanFitter:
    """Fits spans of the working sample once each (cached) and judges them."""

    def __init__(self, pts, angles, *, closed, continuity, tolerance, margin, limits, single_fit):
        self.pts = np.asarray(pts, dtype=float)
        self.angles = np.asarray(angles, dtype=float)  # input tangent angle at each sample
        self.closed = closed
        # closed input repeats its first point at the end; cycle over the distinct ones
        self.n = len(self.pts) - 1 if closed else len(self.pts)
        self.fix_tangents = continuity != "G0"
        self.tolerance = tolerance
        self.margin = margin
        self.limits = limits
        self.single_fit = single_fit
        self.cache = {}
        self.fits = 0

    def span_points(self, i, j):
        idx = np.arange(i, j + 1)
        return self.pts[idx % self.n] if self.closed else self.pts[idx]

    def __call__(self, i, j):
        key = (i % self.n, j - i) if self.closed else (i, j)
        if key not in self.cache:
            self.cache[key] = self._fit(i, j)
        return self.cache[key]

    def _fit(self, i, j):
        pts = self.span_points(i, j)
        self.fits += 1
        try:
            ends = (self.angles[i % self.n], self.angles[j % self.n])
            result = self.single_fit(pts, fix_endpoints=True, fix_tangents=self.fix_tangents,
                                     tangents=ends)
        except (ValueError, ArithmeticError, np.linalg.LinAlgError):
            return Candidate(i, j, None, np.inf, {}, False)
        curve = result.elastica
        _, d_in = foot_points(curve, pts)
        d_out = polyline_distance(curve.points(np.linspace(0.0, 1.0, 2 * len(pts) + 65)), pts)
        dev = float(max(np.max(d_in), np.max(d_out)))
        if not np.isfinite(dev):
            return Candidate(i, j, None, np.inf, {}, False)
        checks = blade.check(curve, self.limits)
        ok = dev <= self.margin * self.tolerance and all(checks.values())
        return Candidate(i, j, curve, dev, checks, ok, result)


def _split_index(s, i, j, n, closed, L):
    """Index nearest to the arc-length middle of span [i, j]."""
    idx = np.arange(i, j + 1)
    sv = s[idx % n] + (idx // n) * L if closed else s[idx]
    mid = 0.5 * (sv[0] + sv[-1])
    k = i + int(np.argmin(np.abs(sv - mid)))
    return min(max(k, i + MIN_SPAN), j - MIN_SPAN)


def bisect(fitter, s, first, last, *, max_segments):
    """§5's recursive splitting at the middle: the list of candidates, in order."""
    L = float(s[-1])
    out = []

    def rec(i, j):
        c = fitter(i, j)
        if c.ok or j - i < 2 * MIN_SPAN or len(out) + 1 >= max_segments * 4:
            out.append(c)
            return
        k = _split_index(s, i, j, fitter.n, fitter.closed, L)
        rec(i, k)
        rec(k, j)

    if fitter.closed:  # a closed curve is never one piece: start from its two halves
        k = _split_index(s, first, last, fitter.n, True, L)
        rec(first, k)
        rec(k, last)
    else:
        rec(first, last)
    return out


def greedy(fitter, first, last, *, max_segments, min_pieces=1):
    """Longest acceptable span from each breakpoint; the list of candidates, in order."""
    out = []
    i, guess = first, MIN_SPAN
    while i < last:
        if len(out) + 1 >= max_segments or last - i < 2 * MIN_SPAN:
            out.append(fitter(i, last))
            break
        # leave room for the pieces still required (a closed curve needs two)
        hi = last - max(min_pieces - len(out) - 1, 0) * MIN_SPAN
        if hi == last and fitter(i, last).ok:
            out.append(fitter(i, last))
            break
        bad = hi if hi == last else hi + 1
        a, best = i + MIN_SPAN, fitter(i, i + MIN_SPAN)
        if best.ok:
            # gallop from the last piece's length, then bisect: a passes, bad fails
            step = guess
            while a + step < bad:
                c = fitter(i, a + step)
                if not c.ok:
                    bad = a + step
                    break
                a, best, step = a + step, c, 2 * step
            while bad - a > 1:
                mid = (a + bad) // 2
                c = fitter(i, mid)
                if c.ok:
                    a, best = mid, c
                else:
                    bad = mid
        if 0 < last - a < MIN_SPAN:  # no sliver at the end: shorten this piece instead
            a = last - MIN_SPAN
            best = fitter(i, a)
        out.append(best)
        guess = max(a - i, MIN_SPAN)
        i = a
    return out


def merge(fitter, cands, *, closed):
    """Join neighbours (cyclically for a closed chain) while one elastica serves both.

    For a closed chain a merged piece over the seam starts at the last
    piece's start and ends past index n; the chain then runs from the old
    second piece round to it.
    """
    cands = list(cands)
    changed = True
    while changed and len(cands) > (2 if closed else 1):
        changed = False
        for a in range(len(cands) - 1):
            c = fitter(cands[a].i, cands[a + 1].j)
            if c.ok:
                cands[a:a + 2] = [c]
                changed = True
                break
        if not changed and closed and len(cands) > 2:
            c = fitter(cands[-1].i, cands[0].j + fitter.n)
            if c.ok:
                cands = cands[1:-1] + [c]
                changed = True
    return cands
