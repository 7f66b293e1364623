"""Where to cut the input into pieces: §5's recursive splitting, and a greedy search that does better.

A *span* [i, j] of the working sample is acceptable when the single-piece
fit of its points, with the end conditions of the continuity asked for
(points held for G0, points and tangents held for G1 and G2: §5's "C¹ if
end-points are fixed"), lies within ``margin · tolerance`` of the span
(two-sided distance, see ``geometry``) and meets every blade limit.  The
margin leaves room for the joint fit, which must also satisfy the join
constraints (for G2 a curvature match that the single fits ignore).

* ``bisect`` is §5's recipe: fit, measure, split in the middle (of arc
  length) until every piece is within the tolerance.  Its count is
  reported beside ours.
* ``greedy`` takes from each breakpoint the longest acceptable span, found
  by galloping and bisection on the end index, so splits go where the
  curve wants them rather than at middles; when acceptability is
  hereditary (sub-spans of acceptable spans are acceptable, as they nearly
  are) this gives the fewest pieces.
* ``merge`` then joins neighbours whenever one elastica serves both
  (heredity fails at times, and for a closed curve the pieces at the seam).

With ``max_length`` a span its samples' convex hull shows too long for any passing piece
is rejected unfitted (``SpanFitter.too_long``) and split at once by the bisection.  Spans
are index pairs on the working sample (for a closed curve modulo the distinct points: a
span may wrap over the seam).  A span too short to split further that still fails is kept
and flagged: the fit then reports which piece cannot meet the tolerance or a limit.
"""

import dataclasses
from typing import Any, Dict

import numpy as np

from . import blade
from .geometry import foot_points, least_length, polyline_distance
from .joint_fit import Ends, joint_fit
from ..continuous.fit import warm_curve
from ..continuous.initializer import initial_guess

#: evaluation budget of a span's warm single fit
WARM_EVAL = 40
#: fewest working samples on a span (the single fit needs at least four distinct points)
MIN_SPAN = 5
#: a join whose two windows deviate less than this part of the tolerance is left alone
CLEAN_JOIN = 0.01
#: cold confirmations of the rejection that ends a greedy piece, per breakpoint
CONFIRMS = 2


@dataclasses.dataclass(frozen=True)
class Search:
    """How hard a span verdict tries; ``FAST`` is the default, ``LEGACY`` the earlier search.

    * ``starts``: initializer guesses (best first) tried after the warm starts;
      ``thorough_starts`` of them when every start is tried (the balance
      windows, whose warm starts are the two pieces at the join).
    * ``warm``: re-cut fitted neighbours tried as starts; ``overlap``: ranked
      by overlap (else the earlier order, see ``SpanFitter._neighbours``).
    * ``max_iter``, ``xtol``: the Gauss–Newton refinement of one start (a
      verdict, not a polish: the joint fit polishes the chosen pieces).
    * ``fit_points``: most span samples in that refinement (None: the joint
      fit's own thinning); the verdict is still measured on all of them.
    * ``cold``: when the full multi-start fitter is called — "first" on every
      span at a breakpoint until one passes (the earlier rule), "short" only
      for spans of at most 2·MIN_SPAN samples that fail warm (a failure there
      would force a sliver piece), and always when no start gave a curve.
    * ``jump``: balance only joins near a curvature jump above this
      (times 1/length; None: every join, the earlier rule), see ``_has_jump``.
    * ``probe_last``: greedy first tries the whole rest of the curve from
      each breakpoint (earlier rule) instead of galloping up to it.
    * ``confirm``: a rejection that decides the segmentation (where a
      greedy piece ends, whether two pieces merge) is checked by the full
      fitter (``SpanFitter.confirm``).  Without it two arcs joined G1,
      sampled at 60 points, came out as 6 pieces instead of 2.
    """

    starts: int = 1
    thorough_starts: int = 1
    jump: Any = 0.2
    warm: int = 2
    overlap: bool = True
    max_iter: int = 12
    xtol: float = 1e-5
    fit_points: Any = 48
    cold: str = "short"
    probe_last: bool = False
    confirm: bool = True
    single_warm: bool = True


FAST = Search()
LEGACY = Search(starts=2, thorough_starts=1, jump=None, warm=1, overlap=False, max_iter=20,
                xtol=1e-7, fit_points=None, cold="first", probe_last=True, confirm=False,
                single_warm=False)
#: the settings new ``SpanFitter``s take (the benchmark switches to ``LEGACY`` for its ratio)
SEARCH = FAST


@dataclasses.dataclass
class Candidate:
    i: int
    j: int
    elastica: Any
    deviation: float
    blade: Dict[str, bool]
    ok: bool


class SpanFitter:
    """Fits spans of the working sample once each (cached) and judges them.

    A cold single fit (``single_fit``, by default ``engine.continuous.fit.fit`` with its
    multi-start search) costs seconds; the search makes dozens of fits of
    overlapping spans.  So a span is first fitted *warm*: fitted spans that
    overlap it most (or the piece that ends where it starts) are re-cut to
    the new span by arc length (s0 and ℓ moved along the same elastica,
    continued past its ends if need be) and refined by the constrained
    Gauss-Newton fit of ``joint_fit`` with one piece; then the initializer's
    guesses.  A cold fit is made only as ``Search.cold`` says.
    """

    def __init__(self, pts, s, angles, *, closed, continuity, tolerance, margin, limits,
                 single_fit, search=None):
        """``angles`` = (angle as a piece's end, angle as a piece's start) per sample."""
        self.pts = np.asarray(pts, dtype=float)
        self.s = np.asarray(s, dtype=float)            # arc length of the working sample
        # one-sided input tangent angles per sample: (ending here, starting here)
        self.end_angles, self.start_angles = (np.asarray(a, dtype=float) for a in angles)
        self.closed = closed
        # closed input repeats its first point at the end; cycle over the distinct ones
        self.n = len(self.pts) - 1 if closed else len(self.pts)
        self.fix_tangents = continuity != "G0"
        self.tolerance = tolerance
        self.margin = margin
        self.limits = limits
        self.single_fit = single_fit
        self.search = search or SEARCH
        self.jumps = None  # |κ after − κ before| per sample, when the caller provides it
        self.cache = {}
        self.thorough = set()
        self.confirmed = set()  # spans the full fitter has judged
        self.fits = 0
        self.cold_fits = 0
        self.budget = None  # a ``bounds.Budget`` shared by every judge of one search

    def span_points(self, i, j):
        idx = np.arange(i, j + 1)
        return self.pts[idx % self.n] if self.closed else self.pts[idx]

    def arclength(self, i):
        """Arc length at (possibly wrapped) index ``i``."""
        if self.closed:
            return float(self.s[i % self.n] + (i // self.n) * self.s[-1])
        return float(self.s[i])

    def __call__(self, i, j, thorough=False):
        """The judged fit of span [i, j]; ``thorough`` tries every start, not the first good one."""
        key = self._key(i, j)
        if key not in self.cache or (thorough and key not in self.thorough):
            self.cache[key] = self._fit(i, j, thorough)
            if thorough:
                self.thorough.add(key)
        return self.cache[key]

    def _key(self, i, j):
        return (i % self.n, j - i) if self.closed else (i, j)

    def _ends(self, i, j):
        pts = self.span_points(i, j)
        ang = (float(self.start_angles[i % self.n]), float(self.end_angles[j % self.n]))
        if self.fix_tangents:
            return Ends(pts[0].copy(), ang[0], pts[-1].copy(), ang[1]), ang
        return Ends(pts[0].copy(), None, pts[-1].copy(), None), ang

    def _neighbours(self, i, j):
        """Fitted spans to start [i, j] from, best first.

        By overlap (intersection over union of the index intervals), then
        the piece ending at i; or (``Search.overlap`` false) the earlier
        order: same start, nearest end; ending at i; the shortest span
        containing [i, j].
        """
        ranked = []
        for c in self.cache.values():
            if c.elastica is None or c.j <= c.i:
                continue
            if not self.search.overlap:
                if c.i == i:
                    r = (0, abs(c.j - j))
                elif c.j == i:
                    r = (1, 0)
                elif c.i <= i and c.j >= j:
                    r = (2, c.j - c.i)
                else:
                    continue
            else:
                inter = min(c.j, j) - max(c.i, i)
                if inter > 0:
                    r = (0, -inter / (max(c.j, j) - min(c.i, i)))
                elif c.j == i:
                    r = (1, 0.0)
                else:
                    continue
            ranked.append((r, c))
        ranked.sort(key=lambda item: item[0])
        return [c for _, c in ranked[:self.search.warm]]

    def _recut(self, c, i, j):
        """The elastica of fitted span ``c`` re-cut (by arc length) to span [i, j], or None."""
        a0, a1 = self.arclength(c.i), self.arclength(c.j)
        ta = (self.arclength(i) - a0) / (a1 - a0)
        tb = (self.arclength(j) - a0) / (a1 - a0)
        e = c.elastica
        d = e.to_dict()
        d["s0"] = float(e.s0 + e.ell * ta)
        d["ell"] = float(e.ell * (tb - ta))
        try:
            return type(e).from_dict(d)
        except ValueError:
            return None

    def _starts(self, i, j, pts, thorough=False):
        """Start curves: the warm re-cut neighbours, then the §3–4 initial guesses."""
        for c in self._neighbours(i, j):
            warm = self._recut(c, i, j)
            if warm is not None:
                yield warm
        seen, limit = 0, self.search.thorough_starts if thorough else self.search.starts
        if limit <= 0:
            return
        try:
            guess = initial_guess(pts)
        except (ValueError, ArithmeticError, np.linalg.LinAlgError):
            return
        for curve in [guess.elastica] + list(getattr(guess, "candidates", []) or []):
            if curve is None or seen >= limit:
                continue
            seen += 1
            yield curve

    def _fit(self, i, j, thorough=False):
        pts = self.span_points(i, j)
        self.fits += 1
        if self.budget is not None:
            self.budget.spend("span")
        ends, ang = self._ends(i, j)
        opt = self.search
        extra = {} if opt.fit_points is None else {"per_piece": opt.fit_points}
        best = None
        for start in self._starts(i, j, pts, thorough):
            try:
                curve = self._warm_single(pts, start, ang) if opt.single_warm else None
                if curve is None:
                    out = joint_fit([start], pts, closed=False, continuity="G0", ends=ends,
                                    limits=blade.BladeLimits(), scale=self.tolerance, rounds=1,
                                    max_iter=opt.max_iter, xtol=opt.xtol, **extra)
                    curve = out.pieces[0]
                cand = self._judge(i, j, curve, pts)
            except (ValueError, ArithmeticError, np.linalg.LinAlgError):
                continue
            if best is None or cand.deviation < best.deviation:
                best = cand
            if best.ok and not thorough:
                return best
        if opt.cold == "first":
            cold = best is None or not any(c.i == i and c.ok for c in self.cache.values())
        else:
            # a sliver is the one failure the search cannot repair later
            cold = best is None or (not best.ok and not thorough and j - i <= 2 * MIN_SPAN)
        if cold:
            cold = self._cold(i, j, pts, ang)
            if best is None or cold.deviation < best.deviation:
                best = cold
        return best

    def _warm_single(self, pts, start, ang):
        """The engine's warm refit of the span from ``start`` with the span's end conditions
        (its local solve alone), or None when that does not converge on them."""
        if start.kind == "arc":
            return None
        mode = "ends+tangents" if self.fix_tangents else "ends"
        return warm_curve(np.asarray(pts, dtype=float), mode, ang if self.fix_tangents else None,
                          start, WARM_EVAL)

    def _cold(self, i, j, pts, ang):
        """The verdict of the full multi-start fitter on span [i, j]."""
        self.cold_fits += 1
        if self.budget is not None:
            self.budget.spend("cold")
        self.confirmed.add(self._key(i, j))
        try:
            result = self.single_fit(pts, fix_endpoints=True, fix_tangents=self.fix_tangents,
                                     tangents=ang)
            return self._judge(i, j, result.elastica, pts)
        except Exception:  # noqa: BLE001 - any failure of the helper fit means "no candidate"
            return Candidate(i, j, None, np.inf, {}, False)

    def too_long(self, i, j):
        """Whether every piece through span [i, j]'s ends within the tolerance is too long."""
        if self.limits.max_length is None:
            return False
        pts = self.span_points(i, j)
        least = least_length(pts, max(self.margin, 1.0) * self.tolerance, closed=False,
                             gap=float(np.hypot(*(pts[-1] - pts[0]))))
        return least > self.limits.max_length * (1.0 + 2e-9)

    def confirm(self, i, j):
        """The verdict on [i, j], a rejection checked once by the full fitter.

        The cheap warm verdict can reject a span that an elastica does
        follow (it is a few Gauss-Newton steps from borrowed starts).  Where
        a rejection decides the segmentation — the end of a greedy piece, a
        merge — it is confirmed by a cold fit before it is believed.
        """
        key = self._key(i, j)
        if key not in self.cache and self.too_long(i, j):
            return Candidate(i, j, None, np.inf, {"max_length": False}, False)
        c = self(i, j)
        if c.ok or key in self.confirmed or not self.search.confirm:
            return c
        cold = self._cold(i, j, self.span_points(i, j), self._ends(i, j)[1])
        if cold.deviation < c.deviation:
            self.cache[key] = cold
            return cold
        return c

    def with_margin(self, margin):
        """A fitter like this one judging at ``margin``, its cache carried over where still valid.

        A span kept: one whose verdict cannot change (within the new margin
        and the limits, or rejected at the old, larger margin).  A span that
        passed at the old margin but not at the new one is fitted again:
        its warm fit stopped at the first start that passed then.
        """
        new = SpanFitter(self.pts, self.s, (self.end_angles, self.start_angles),
                         closed=self.closed, continuity="G0" if not self.fix_tangents else "G1",
                         tolerance=self.tolerance, margin=margin, limits=self.limits,
                         single_fit=self.single_fit, search=self.search)
        new.jumps = self.jumps
        new.budget = self.budget
        for key, c in self.cache.items():
            limits_ok = all(c.blade.values())
            if c.elastica is not None and c.deviation <= margin * self.tolerance and limits_ok:
                new.cache[key] = dataclasses.replace(c, ok=True)
            elif not c.ok:
                new.cache[key] = c
            else:
                continue
            if key in self.thorough:
                new.thorough.add(key)
            if key in self.confirmed:
                new.confirmed.add(key)
        return new

    def _judge(self, i, j, curve, pts):
        _, d_in = foot_points(curve, pts)
        d_out = polyline_distance(curve.points(np.linspace(0.0, 1.0, 2 * len(pts) + 65)), pts)
        dev = float(max(np.max(d_in), np.max(d_out)))
        if not np.isfinite(dev):
            return Candidate(i, j, None, np.inf, {}, False)
        checks = blade.check(curve, self.limits)
        ok = dev <= self.margin * self.tolerance and all(checks.values())
        return Candidate(i, j, curve, dev, checks, ok)


def _split_index(s, i, j, n, closed, L):
    """Index nearest to the arc-length middle of span [i, j]."""
    idx = np.arange(i, j + 1)
    sv = s[idx % n] + (idx // n) * L if closed else s[idx]
    mid = 0.5 * (sv[0] + sv[-1])
    k = i + int(np.argmin(np.abs(sv - mid)))
    return min(max(k, i + MIN_SPAN), j - MIN_SPAN)


def bisect(fitter, s, first, last, *, max_segments):
    """§5's recursive splitting at the middle: the list of candidates, in order.

    Plain, as in §5: a piece is accepted when its single elastica (held
    points, and tangents for G1/G2) is within the *full* tolerance and the
    blade limits — not within the search's margin — and a rejection is the
    full fitter's (``SpanFitter.confirm``), so the count it gives is not
    inflated by a cheap verdict.  Once it has ``max_segments`` pieces it
    neither confirms nor splits any more (it cannot be a start then): a
    count above ``max_segments`` means only "more than max_segments".
    """
    L = float(s[-1])
    out = []

    def plain(c):
        return c.elastica is not None and c.deviation <= fitter.tolerance \
            and all(c.blade.values())

    def rec(i, j):
        full = len(out) >= max_segments
        if not full and j - i >= 2 * MIN_SPAN and fitter.too_long(i, j):
            k = _split_index(s, i, j, fitter.n, fitter.closed, L)
            rec(i, k)   # no fit needed: too long for max_length whatever it is
            rec(k, j)
            return
        c = fitter(i, j)
        if not plain(c) and not full:
            c = fitter.confirm(i, j)
        if plain(c) or j - i < 2 * MIN_SPAN or full:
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


def _longest(fitter, i, a, best, bad, step):
    """Gallop from passing end ``a`` (steps doubling from ``step``), then bisect.

    Returns (a, its candidate, bad): span [i, a] passes, [i, bad] fails
    (``bad`` one past the allowed range when nothing failed).
    """
    while a < bad - 1:
        b = a + step
        if b >= bad:
            if fitter.search.probe_last:
                break  # the earlier gallop bisected from here
            b = bad - 1
        c = None if fitter.too_long(i, b) else fitter(i, b)
        if c is None or not c.ok:
            bad = b
            break
        a, best, step = b, c, 2 * step
    while bad - a > 1:
        mid = (a + bad) // 2
        c = None if fitter.too_long(i, mid) else fitter(i, mid)
        if c is not None and c.ok:
            a, best = mid, c
        else:
            bad = mid
    return a, best, bad


def greedy(fitter, first, last, *, max_segments, min_pieces=1):
    """Longest acceptable span from each breakpoint; the list of candidates, in order.

    From breakpoint i: the shortest span [i, i + MIN_SPAN] first, then a
    gallop (steps doubling from the last piece's length) up to the end of
    the curve, then bisection between the longest passing and the shortest
    failing end.  (``Search.probe_last`` tries the whole rest first.)
    """
    out = []
    i, guess = first, MIN_SPAN
    while i < last:
        if len(out) + 1 >= max_segments or last - i < 2 * MIN_SPAN:
            out.append(fitter(i, last))
            break
        # leave room for the pieces still required (a closed curve needs two)
        hi = last - max(min_pieces - len(out) - 1, 0) * MIN_SPAN
        if fitter.search.probe_last and hi == last and fitter(i, last).ok:
            out.append(fitter(i, last))
            break
        bad = hi + 1  # one past the last end allowed: "fails" by definition
        if fitter.search.probe_last and hi == last:
            bad = last  # tried above and failed
        a, best = i + MIN_SPAN, fitter(i, i + MIN_SPAN)
        if best.ok:
            a, best, bad = _longest(fitter, i, a, best, bad, guess)
            # the first rejection past ``a`` ends this piece once the full fitter agrees
            for _ in range(CONFIRMS):
                if bad > hi:
                    break
                c = fitter.confirm(i, bad)
                if not c.ok:
                    break
                a, best, bad = _longest(fitter, i, bad, c, hi + 1, max(bad - i, MIN_SPAN))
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
            c = fitter.confirm(cands[a].i, cands[a + 1].j)
            if c.ok:
                cands[a:a + 2] = [c]
                changed = True
                break
        if not changed and closed and len(cands) > 2:
            c = fitter.confirm(cands[-1].i, cands[0].j + fitter.n)
            if c.ok:
                cands = cands[1:-1] + [c]
                changed = True
    return cands


def _has_jump(fitter, lo, hi):
    """Whether samples lo..hi show a curvature jump (a join of two elastica) worth balancing.

    ``fitter.jumps`` is |κ after − κ before| from one-sided local fits, in
    units of 1/(curve length).  On smooth input it is only the estimates'
    error, O(h²)·κ'' (measured ≤ 0.07 on 300 samples of the Fig. 10-like
    and closed curves, 1e-5 at 10,000), and there is no place where one
    elastica gives way to another for the balance to find; at a G1 join of
    two elastica it is the jump itself (8.5 on the known chain).  Noisy
    input, whose estimates jump everywhere, is balanced as before.
    """
    if fitter.search.jump is None or fitter.jumps is None:
        return True
    idx = np.arange(lo, hi + 1) % fitter.n
    return float(np.max(fitter.jumps[idx])) > fitter.search.jump


def balance(fitter, cands, *, passes=1):
    """Move each interior breakpoint to where the curve changes from one elastica to the next.

    Greedy pieces are packed to the left: each ends where the tolerance is
    used up, past the place where the curve changes from one elastica to
    the next.  For each join b a coarse scan and an integer ternary search minimize
    dev(b − w, b) + dev(b, b + w) over b0 ± w/2: two *windows* of w samples
    on either side, w half the shorter neighbour, so that the cost sees only
    this join and not the neighbours' other ends.  Joins are taken from the
    last to the first.  On a chain of exact
    elastica it is least at the true join.  A move is kept when both whole
    pieces stay within the full tolerance and the blade limits (the margin
    may be used up for a while: a piece whose other end is still misplaced
    gets its share back when that join moves on the next step).  Joins
    whose windows already deviate less than ``CLEAN_JOIN`` of the tolerance
    are not searched (on smooth input that is most of them; the search is
    the costly part of the segmentation), nor, with ``Search.jump`` set,
    joins with no curvature jump nearby (see ``_has_jump``).
    """
    cands = list(cands)
    for _ in range(passes):
        moved = False
        # last join first: greedy pieces overrun to the right, so the last piece's far end
        # (the curve's end) is right, and each join handled fixes the one before it
        for k in range(len(cands) - 1, 0, -1):
            a, b0, c = cands[k - 1].i, cands[k].i, cands[k].j
            w = min(b0 - a, c - b0) // 2
            if w < MIN_SPAN + 2:
                continue
            lo, hi = b0 - w // 2, b0 + w // 2

            def cost(b, w=w):
                return (fitter(b - w, b, thorough=True).deviation
                        + fitter(b, b + w, thorough=True).deviation)

            if not _has_jump(fitter, lo, hi):
                continue  # smooth here: no place where one elastica gives way to another
            if cost(b0) < CLEAN_JOIN * fitter.tolerance:
                continue  # both sides already look like one elastica each: nothing to gain

            # a coarse scan first (fits straddling a join have local minima,
            # so the cost is not unimodal far from the join), then refine
            step = max(1, (hi - lo) // 4)
            grid = list(range(lo, hi + 1, step))
            if fitter.jumps is not None:
                # where the one-sided curvatures differ most: a G1 join's basin
                # is only a few samples wide and a coarse grid can miss it
                idx = np.arange(lo, hi + 1)
                jump = int(idx[np.argmax(fitter.jumps[idx % fitter.n])])
                grid += [jump - 1, jump, jump + 1]
            centre = min(grid, key=cost)
            lo, hi = max(lo, centre - step), min(hi, centre + step)
            while hi - lo > 2:
                m1 = lo + (hi - lo) // 3
                m2 = hi - (hi - lo) // 3
                if cost(m1) <= cost(m2):
                    hi = m2
                else:
                    lo = m1
            best = min(range(lo, hi + 1), key=cost)
            if best == b0 or not cost(best) < cost(b0):
                continue
            left, right = fitter(a, best, thorough=True), fitter(best, c, thorough=True)
            within = max(left.deviation, right.deviation) <= fitter.tolerance
            if within and all(left.blade.values()) and all(right.blade.values()):
                cands[k - 1], cands[k] = left, right
                moved = True
        if not moved:
            break
    return cands
