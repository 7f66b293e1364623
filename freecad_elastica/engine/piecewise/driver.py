"""``fit_piecewise``: the fewest elastica pieces, joined smoothly, within a tolerance (§5, Fig. 10).

Pipeline:

1. Validate; decide open or closed; move and scale the input to unit
   length (every distance below is relative, tolerances included).
   Input the search cannot meet is refused here (``bounds``): samples
   that scatter more than the tolerance (``scatter``), a ``max_length``
   shorter than any piece can be; steps 3-6 share a fit budget
   proportional to ``max_segments`` (``bounds.Budget``).
2. Input tangent angles at every sample (local cubic fits, periodic for a
   closed curve); a working sample of at most ``WORK_POINTS`` points, even
   in arc length, for the segmentation search.
3. Segmentation (``segmentation``): greedy longest acceptable pieces, then
   merges; §5's plain bisection (pieces within the full tolerance) is run
   on the same fitter for comparison.
   Single pieces are fitted by ``engine.continuous.fit.fit`` with their ends held at
   the input's points and (G1, G2) tangent angles, the same angle on both
   sides of a breakpoint, so the segmentation is already a G1 chain.
4. Joint fit (``joint_fit``) of the whole chain against (a thinning of)
   all input points, continuity and held ends as equality constraints,
   blade limits as inequalities.
5. Deviation against *all* input points (two-sided).  If the joint fit
   came out worse than its start, the start chain made exactly continuous
   (Newton projection onto the join constraints) is kept instead; for G2
   also the joint fit with samples re-assigned between rounds (joins
   slide), if it does better.  While
   the deviation exceeds the tolerance, the worst piece is split in the
   middle and step 4 is repeated, up to ``max_segments``.  Then, likewise,
   a piece longer than ``max_length`` is split in the middle and a piece
   with an inflection inside (``no_inflection``) at its inflection point
   (any sub-arc of an elastica is one, so these limits can always be met;
   the joint fit keeps them as inequalities so that it does not undo the
   split).  ``max_curvature`` is not mended by splitting; a piece that
   misses it is reported.  When ``STALL_ROUNDS`` splits in a row do not
   lower the largest deviation, the loop stops with the best chain seen
   and a message naming the pieces that miss the tolerance.
6. Several segmentations go through steps 4–5, and the best chain (within
   the tolerance, then fewest pieces, then smallest deviation) is kept.
   First §5's plain bisection, merged and balanced (the issue's "start from
   §5's recursive splitting, then do better"); then the greedy search on
   the margin ladder (``MARGINS``): single pieces judged within a *margin*
   of the tolerance, room the joins need (G2's curvature match above all).
   Each is capped at the pieces of the best chain so far; the
   ladder goes down to the next margin only while a chain missed the
   tolerance (the span fits are carried over).  A chain that misses is
   not split at once: its split loop is deferred until the ladder ends and
   then run (in ladder order) only if it starts with fewer pieces than the
   best chain within the tolerance — splitting only adds pieces, so it
   could not beat that one (the G2 stadium: the merged bisection's 9
   pieces miss, the greedy 8 fit at once, and the 6 splits of the 9 that
   took 60 % of the search are not made).  Splitting in the
   middle keeps the breakpoints the larger margin chose, and for G2 those
   decide the local minimum of the joint fit: on the Fig. 10-like curve at
   2 mm the first margin ends at 7 pieces after splits, the next searches
   3 pieces that fit at once (0.6 mm).

Decisions: G2 needs equal curvature where the single fits know nothing of
it, so its segmentation margins are smaller.  ``hold_ends`` does
not apply to a closed curve (it has no ends; every join, the seam too,
gets the same continuity).  ``closed=True`` on input whose end is not at
its start closes it with a straight return to the first point, sampled at
the input's median step (at most as many samples as the input has), so
that the pieces along it hold samples; ``closed=False`` on closed input
fits it as an open chain whose two ends happen to meet.
"""

import math

import numpy as np

from ..errors import ElasticaError
from ..guard import public
from ..inputs import (chord_arclength, clean_points, flag, is_closed, one_of, optional_callable,
                      optional_flag, optional_positive, positive, whole_in)
from . import blade, bounds, corner_chain, refine, scatter, segmentation, transitions
from .geometry import local_frame
from .joint_fit import Ends
from .result import assemble
from .warm_chain import start_pieces, warm_chain

#: points of the working sample used by the segmentation search
WORK_POINTS = 300
#: parts of the tolerance a single piece may use in the segmentation, tried in turn
#: (the margin ladder): a rung is tried only when the one before needed splits
MARGINS = {"G0": (0.8, 0.5), "G1": (0.8, 0.5), "G2": (0.55, 0.3, 0.15)}
CONTINUITIES = ("G0", "G1", "G2")
#: the most pieces a chain may have (each costs joint-fit work that grows with the count)
MAX_SEGMENTS = 200
#: the smallest tolerance, relative to the curve's length: the single and joint fits end at
#: ~1e-12 relative, and a tolerance near that only splits until max_segments
MIN_RELATIVE_TOLERANCE = 1e-9


def _positive(name, value):
    if value is None:
        return None
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ElasticaError("%s must be a positive number; got %r" % (name, value)) from None
    if not (math.isfinite(v) and v > 0):
        raise ElasticaError("%s must be a positive finite number; got %r" % (name, value))
    return v


def _lead_fit(pts, *, fix_endpoints, fix_tangents, tangents):
    from ..continuous.fit import fit
    return fit(pts, fix_endpoints=fix_endpoints, fix_tangents=fix_tangents,
               tangents=tangents if fix_tangents else None)


def _straight_return(arr):
    """Samples on the straight return from the last point to the first (that one included),
    spaced as the input's median step: pieces along the return then hold samples."""
    steps = np.hypot(*np.diff(arr, axis=0).T)
    gap = float(np.hypot(*(arr[0] - arr[-1])))
    step = float(np.median(steps[steps > 0])) if np.any(steps > 0) else gap
    count = int(min(max(math.ceil(gap / step), 1), len(arr)))
    t = np.arange(1, count + 1)[:, None] / count
    return arr[-1] + t * (arr[0] - arr[-1])


def _working_indices(s, closed, count):
    """Indices of about ``count`` samples even in arc length (ends included)."""
    n = len(s)
    if n <= count:
        return np.arange(n)
    targets = np.linspace(0.0, s[-1], count)
    idx = np.unique(np.clip(np.searchsorted(s, targets), 0, n - 1))
    idx[0], idx[-1] = 0, n - 1
    return np.unique(idx)


@public("fit_piecewise", tolerance=positive, continuity=one_of(*CONTINUITIES),
        model=one_of("continuous", "discrete"), max_segments=whole_in(1, MAX_SEGMENTS),
        closed=optional_flag, hold_ends=flag, no_inflection=flag,
        max_curvature=optional_positive, max_length=optional_positive,
        compare_bisection=flag, single_fit=optional_callable, stable_only=flag,
        corners=corner_chain.argument)
def fit_piecewise(points, tolerance, *, continuity="G1", model="continuous", max_segments=50,
                  closed=None, hold_ends=True, no_inflection=False, max_curvature=None,
                  max_length=None, compare_bisection=True, single_fit=None, start=None,
                  stable_only=False, corners=None, _span_ends=None, _budget=None,
                  _warm_only=False):
    """Fit a chain of elastica to ``points`` within ``tolerance`` (input units).

    ``continuity``: "G0" shared points, "G1" shared points and tangents,
    "G2" curvature continuous too.  ``closed``: None detects it.
    ``hold_ends``: the first and last point and (G1, G2) tangent of an open
    input are held; G0 holds the points only.  Bounds: ``max_segments`` at most
    ``MAX_SEGMENTS`` (200); a ``max_length`` needing more pieces than ``max_segments``,
    and a tolerance below ``MIN_RELATIVE_TOLERANCE`` (1e-9) of the length, are refused
    at once; so are samples that scatter more than the tolerance and a ``max_length``
    shorter than any piece of the working sample can be (``bounds``).  The search
    makes at most a budget of fits proportional to ``max_segments``; when it is spent
    the best chain so far is returned (its message says so), or, with none, an
    ``ElasticaError`` says the tolerance could not be met within ``max_segments``.
    Blade limits (each optional, reported per piece):
    ``no_inflection``, ``max_curvature`` (1 / minimum bend radius),
    ``max_length``.  ``compare_bisection`` reports the piece count of §5's
    plain bisection as ``bisection_segments``: split at arc-length middles
    until every piece's single elastica (held points, and tangents for G1
    and G2) is within the tolerance — a G0/G1 chain as it stands; for G2
    the splitting at middles goes on until the G2 joint fit of the pieces
    is within it (§5: "C² continuity if end-points are allowed to move").
    ``single_fit`` replaces the single-piece fitter (default
    ``engine.continuous.fit.fit``).  ``start``: an earlier (continuous) result for
    this curve before a small edit: its joins and pieces are refitted to the new
    input at once (:mod:`.warm_chain`), and the full search runs only if that chain
    misses the tolerance.  ``stable_only``: every piece must also be a stable
    equilibrium with its ends, end tangents and length held (§6,
    ``engine.continuous.stability``; ``result.stable`` reports it per piece
    whatever this option): the search prefers stable spans and an unstable piece
    is split in its middle, as one longer than ``max_length`` is, until all are
    stable or ``max_segments`` is reached (the message then names the pieces).
    ``corners``: None detects the input's corners (tangent
    discontinuities, :mod:`.corners`), a sequence of sample indices gives them, False
    fits without; the curve is cut at the corners and each span fitted on its own, so
    that a corner is a G0 join (:mod:`.corner_chain`; ``start`` is then not used).
    The discrete model takes no corners (None means none there).
    ``_span_ends`` and ``_budget`` are internal (a span's end kinds, and the work budget
    the spans of one input share, from ``corner_chain``); so is ``_warm_only``: with
    ``start``, None instead of the full search when the start chain misses
    (``surface.sections`` tries another start first).
    Returns a :class:`PiecewiseResult`.
    """
    if continuity not in CONTINUITIES:
        raise ElasticaError("continuity must be one of %s; got %r" % (", ".join(CONTINUITIES),
                                                                       continuity))
    if model == "discrete":
        # the continuous chain first, then each piece as a discrete elastica (``discrete_chain``)
        from .discrete_chain import check_continuity, discretize
        check_continuity(continuity)  # G2 is refused before any fit runs
        if corners not in (None, False):
            raise ElasticaError("corners apply to the continuous model only; got corners=%r "
                                "with model='discrete'" % (corners,))
        cont = fit_piecewise(points, tolerance, continuity=continuity, model="continuous",
                             max_segments=max_segments, closed=closed, hold_ends=hold_ends,
                             no_inflection=no_inflection, max_curvature=max_curvature,
                             max_length=max_length, compare_bisection=compare_bisection,
                             single_fit=single_fit, start=start, stable_only=stable_only,
                             corners=False)
        return discretize(cont, points, tolerance=tolerance, continuity=continuity)
    if model != "continuous":
        raise ElasticaError("the piecewise model must be 'continuous' or 'discrete'; got %r"
                            % (model,))
    tol = _positive("tolerance", tolerance)
    if tol is None:
        raise ElasticaError("tolerance must be a positive number; got None")
    try:
        max_segments = int(max_segments)
    except (TypeError, ValueError):
        raise ElasticaError("max_segments must be an integer; got %r" % (max_segments,)) from None
    if max_segments < 1:
        raise ElasticaError("max_segments must be at least 1; got %d" % max_segments)
    limits = blade.BladeLimits(bool(no_inflection), _positive("max_curvature", max_curvature),
                               _positive("max_length", max_length), bool(stable_only))
    if start is not None:
        start_pieces(start)       # a bad start is refused before any work
    arr = clean_points(points, allow_closed=True)
    closed = is_closed(arr) if closed is None else bool(closed)
    if closed and not is_closed(arr):
        arr = np.vstack([arr, _straight_return(arr)])
    if closed:
        arr[-1] = arr[0]
        max_segments = max(max_segments, 2)
    single_fit = single_fit or _lead_fit

    s_full = chord_arclength(arr)
    L = float(s_full[-1])
    if tol < MIN_RELATIVE_TOLERANCE * L:
        raise ElasticaError(
            "tolerance %g is below what the fits can resolve on a curve of length %.6g: at "
            "least %.3g (%g of the length) is needed" % (tol, L, MIN_RELATIVE_TOLERANCE * L,
                                                        MIN_RELATIVE_TOLERANCE))
    if limits.max_length is not None and L / limits.max_length > max_segments:
        # each piece is at most max_length long: fewer than L / max_length pieces cannot do
        raise ElasticaError(
            "max_length %g needs at least %d pieces on this curve of length %.6g, more than "
            "max_segments = %d" % (limits.max_length, math.ceil(L / limits.max_length), L,
                                   max_segments))
    centre = arr[:-1].mean(axis=0) if closed else arr.mean(axis=0)
    P = (arr - centre) / L
    s = s_full / L
    tol_n = tol / L
    limits_n = limits.scaled(L)

    work = _working_indices(s, closed, WORK_POINTS)
    # what the samples cannot support is refused before any fit (``bounds``, ``scatter``)
    scatter.check(arr, tol, closed)
    bounds.check_max_length(P[work], tol_n, closed, limits_n.max_length, scale=L, index=work)
    # one budget for the whole input: the spans between corners share it
    budget = _budget or bounds.Budget(
        max_segments, lambda: bounds.expected_pieces(P[work], tol_n, closed, limits_n),
        continuity)
    if corners is not False and _span_ends is None:
        # after the whole input's refusals: each span is then fitted on its own
        rows = corner_chain.find(points, arr, closed, corners)
        if rows:
            def fit_span(pts, ends, span_segments):
                return fit_piecewise(
                    pts, tol, continuity=continuity, max_segments=span_segments, closed=False,
                    hold_ends=hold_ends, no_inflection=no_inflection,
                    max_curvature=max_curvature, max_length=max_length,
                    compare_bisection=compare_bisection, single_fit=single_fit,
                    stable_only=stable_only, corners=False, _span_ends=ends,
                    _budget=budget)
            return corner_chain.fit(points, arr, rows, closed=closed, fit_span=fit_span,
                                    continuity=continuity, hold_ends=hold_ends,
                                    max_segments=max_segments, tolerance=tol)
    last = len(work) - 1

    ends = Ends()
    kinds = _span_ends or ("end", "end")
    if (hold_ends or _span_ends) and not closed:
        # G0 holds the end points only: its span verdicts hold no tangents either,
        # and held end tangents there cost a piece (Fig. 10-like: 4 against 3);
        # a span's end at a corner holds its point only (a G0 join, ``corner_chain``)
        point = [kind == "corner" or hold_ends for kind in kinds]
        angle = [kind == "end" and hold_ends and continuity != "G0" for kind in kinds]
        # the first sample's frame after it, the last one's before it (as the search's)
        ends = Ends(P[0].copy() if point[0] else None,
                    float(local_frame(P, s, int(work[0]), closed, side=1)[0])
                    if angle[0] else None,
                    P[-1].copy() if point[1] else None,
                    float(local_frame(P, s, int(work[-1]), closed, side=-1)[0])
                    if angle[1] else None)
    task = refine.Task(data_pts=P[:-1] if closed else P, work=work, closed=closed,
                       continuity=continuity, ends=ends, limits=limits_n, tol=tol_n,
                       budget=budget)

    def result(found, bisection_count, fits):
        return assemble(found.outcome, found.cands, task.data_pts, found.owner, found.dist,
                        found.dev, closed=closed, continuity=continuity, limits=limits,
                        tolerance=tol, centre=centre, scale=L, greedy_count=found.search_count,
                        bisection_count=bisection_count, fits=fits,
                        hold_ends=hold_ends and not closed)

    if start is not None:
        found = warm_chain(start, task, P[work], centre, L)
        if found is not None and found.converged and found.pieces <= max_segments:
            res = result(found, None, 0)
            if res.converged:
                res.message = "refitted from the start chain: " + res.message
                return res
        if _warm_only:
            return None

    # the tangents and curvatures of every working sample, only for the search (~60 ms at
    # 300 samples: a chain refitted from its start needs none)
    before = np.array([local_frame(P, s, int(i), closed, side=-1) for i in work])
    after = np.array([local_frame(P, s, int(i), closed, side=1) for i in work])
    angles = (before[:, 0], after[:, 0])
    fitter = segmentation.SpanFitter(P[work], s[work], angles, closed=closed, continuity=continuity,
                                     tolerance=tol_n, margin=1.0,
                                     limits=limits_n, single_fit=single_fit)
    fitter.jumps = np.abs(after[:, 1] - before[:, 1])
    fitter.budget = budget
    try:
        progress = _search(task, fitter, s[work], last, max_segments=max_segments,
                           compare_bisection=compare_bisection)
    except bounds.OutOfWork as exc:
        progress = exc.args[1]
        if progress.best is None:
            raise ElasticaError(
                "tolerance %g could not be met within max_segments = %d pieces: %s before any "
                "chain was fitted (circles and cubics alone need about %d pieces here); raise "
                "tolerance or max_segments, or smooth the input"
                % (tol, max_segments, exc.args[0],
                   scatter.piece_estimate(P[work], tol_n, closed))) from None
        progress.stopped = exc.args[0]
    best = progress.best
    res = result(best, progress.bisection_count, progress.span_fits)
    if progress.stopped:
        res.message = "%s; the best chain so far is kept: %s" % (progress.stopped, res.message)
    elif best.stalled and not res.converged:
        res.message = ("splitting stopped: %d splits in a row did not lower the largest "
                       "deviation (%.3g); %s" % (refine.STALL_ROUNDS, float(np.max(best.dev) * L),
                                                 res.message))
    if stable_only and not all(res.stable):
        res.message = ("%d of %d pieces are not stable (max_segments = %d): %s"
                       % (res.stable.count(False), len(res), max_segments, res.message))
    return res


class _Progress:
    """The search so far: kept when the fit budget stops it (``bounds.OutOfWork``)."""

    def __init__(self, fitter):
        self.best, self.bisection_count, self.judges, self.stopped = None, None, [fitter], None
        self.fits = None

    @property
    def span_fits(self):
        return self.fits if self.fits is not None else sum(j.fits for j in self.judges)


def _search(task, fitter, s_work, last, *, max_segments, compare_bisection):
    """Steps 3-6 of the pipeline: the segmentations, their split loops, the merge pass."""
    progress = _Progress(fitter)
    try:
        _segmentations(task, fitter, s_work, last, progress, max_segments, compare_bisection)
        progress.fits = sum(j.fits for j in progress.judges)  # the merge pass's not counted
        progress.best = refine.merge_pass(task, fitter, progress.best)
    except bounds.OutOfWork as exc:
        raise bounds.OutOfWork(str(exc), progress) from None
    return progress


def _segmentations(task, fitter, s_work, last, progress, max_segments, compare_bisection):
    closed, continuity, tol_n, judges = task.closed, task.continuity, task.tol, progress.judges
    # §5's plain bisection (pieces within the full tolerance) is the first
    # segmentation tried, merged and balanced: the search starts from it
    halves = segmentation.bisect(fitter, s_work, 0, last, max_segments=max_segments)
    if compare_bisection:
        progress.bisection_count = len(halves)
        if continuity == "G2":
            # held ends make the halves a G1 chain: for G2 the bisection goes on
            # splitting at middles until the G2 joint fit of its pieces is within
            found = refine.split_loop(task, fitter, halves, max_segments, split_all=True)
            progress.bisection_count = found.pieces
            progress.best = found if found.pieces <= max_segments else None

    def segmentations():
        yield fitter, halves
        current = fitter
        for margin in MARGINS[continuity]:
            current = current.with_margin(margin)
            judges.append(current)
            yield current, segmentation.greedy(current, 0, last, max_segments=max_segments,
                                               min_pieces=2 if closed else 1)

    deferred = []   # (judge, its first chain) of rungs that missed: split after the ladder
    for rung, (judge, cands) in enumerate(segmentations()):
        best = progress.best
        cands = segmentation.merge(judge, cands, closed=closed)
        cap = max_segments
        if best is not None and best.converged:
            # a later segmentation must need no more pieces (then the smaller deviation wins:
            # the true joins of a chain of elastica against a bisection's that merely pass)
            cap = min(cap, best.pieces)
            if len(cands) > cap:
                break  # a smaller margin would only search more pieces
        cands = segmentation.balance(judge, cands)
        if continuity == "G2":
            cands = transitions.insert(cands, judge, tol_n, closed)
        if len(cands) > cap:
            if best is None:
                continue  # the bisection's pieces exceed max_segments: not a start
            break
        found = refine.split_loop(task, judge, cands, cap, defer=True)
        if best is None or found.better_than(best):
            progress.best = found
        if found.deferred:
            deferred.append((judge, found))
            continue
        if rung and found.converged and not found.tol_splits:
            break  # met without a split for the tolerance: a smaller margin gives no fewer
    for judge, first in deferred:
        # the rungs whose chain missed, split now (in ladder order): only while they
        # start with fewer pieces than the best chain within the tolerance
        best = progress.best
        cap = max_segments
        if best is not None and best.converged:
            cap = min(cap, best.pieces)
        if first.pieces >= cap:
            continue  # splitting only adds pieces: it cannot beat the best, or max_segments
        # its first chain is fitted again (deterministic, the same): a split loop is
        # then one run of joint fits, growing by a piece a round, as before
        found = refine.split_loop(task, judge, first.cands, cap)
        if found.better_than(progress.best) or (progress.best is first
                                                 and not first.better_than(found)):
            progress.best = found  # (its own split loop's answer replaces a deferred chain)
