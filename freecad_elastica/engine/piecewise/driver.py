"""``fit_piecewise``: the fewest elastica pieces, joined smoothly, within a tolerance (§5, Fig. 10).

Pipeline:

1. Validate; decide open or closed; move and scale the input to unit
   length (every distance below is relative, tolerances included).
2. Input tangent angles at every sample (local cubic fits, periodic for a
   closed curve); a working sample of at most ``WORK_POINTS`` points, even
   in arc length, for the segmentation search.
3. Segmentation (``segmentation``): greedy longest acceptable pieces, then
   merges; §5's plain bisection is run on the same fitter for comparison.
   Single pieces are fitted by ``engine.continuous_fit.fit`` with their ends held at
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

Decisions: G2 needs equal curvature where the single fits know nothing of
it, so its segmentation margin is smaller (``MARGIN``).  ``hold_ends`` does
not apply to a closed curve (it has no ends; every join, the seam too,
gets the same continuity).  ``closed=True`` on input whose end is not at
its start closes it with a straight return to the first point appended as
a sample; ``closed=False`` on closed input fits it as an open chain whose
two ends happen to meet.
"""

import math

import numpy as np

from ..errors import ElasticaError
from ..inputs import chord_arclength, clean_points, is_closed
from . import blade, segmentation, sequential, transitions
from .geometry import assign_to_chain, local_frame, polyline_distance
from .joint_fit import Ends, joint_fit
from .result import assemble

#: points of the working sample used by the segmentation search
WORK_POINTS = 300
#: part of the tolerance a single piece may use in the segmentation
MARGIN = {"G0": 0.8, "G1": 0.8, "G2": 0.55}
CONTINUITIES = ("G0", "G1", "G2")
#: join residual (normalized units) below which a chain counts as continuous
JOIN_TOL = 1e-9
#: splits in a row that may fail to lower the largest deviation by ``STALL_GAIN``
#: (relative) before the split loop gives up and reports the failing pieces: a
#: G2 stadium (seed 1) once went on to 36 pieces and 13 minutes without getting better
STALL_ROUNDS = 3
STALL_GAIN = 0.02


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
    from ..continuous_fit import fit
    return fit(pts, fix_endpoints=fix_endpoints, fix_tangents=fix_tangents,
               tangents=tangents if fix_tangents else None)


def _working_indices(s, closed, count):
    """Indices of about ``count`` samples even in arc length (ends included)."""
    n = len(s)
    if n <= count:
        return np.arange(n)
    targets = np.linspace(0.0, s[-1], count)
    idx = np.unique(np.clip(np.searchsorted(s, targets), 0, n - 1))
    idx[0], idx[-1] = 0, n - 1
    return np.unique(idx)


def _deviations(pieces, pts, closed):
    """Two-sided deviation per piece against all ``pts``, and the owner of each point."""
    owner, _, dist = assign_to_chain(pieces, pts, closed)
    poly = np.vstack([pts, pts[:1]]) if closed else pts  # the closing segment counts too
    dev = np.zeros(len(pieces))
    for i, piece in enumerate(pieces):
        mine = dist[owner == i]
        back = polyline_distance(piece.points(np.linspace(0.0, 1.0, 513)), poly)
        dev[i] = max(float(np.max(mine)) if len(mine) else 0.0, float(np.max(back)))
    return dev, owner, dist


def fit_piecewise(points, tolerance, *, continuity="G1", model="continuous", max_segments=50,
                  closed=None, hold_ends=True, no_inflection=False, max_curvature=None,
                  max_length=None, compare_bisection=True, single_fit=None):
    """Fit a chain of elastica to ``points`` within ``tolerance`` (input units).

    ``continuity``: "G0" shared points, "G1" shared points and tangents,
    "G2" curvature continuous too.  ``closed``: None detects it.
    ``hold_ends``: the first and last point and (G1, G2) tangent of an open
    input are held; G0 holds the points only.  Blade limits (each optional, reported per piece):
    ``no_inflection``, ``max_curvature`` (1 / minimum bend radius),
    ``max_length``.  ``compare_bisection`` also runs §5's plain bisection
    and reports its piece count as ``bisection_segments``.
    ``single_fit`` replaces the single-piece fitter (default
    ``engine.continuous_fit.fit``).  Returns a :class:`PiecewiseResult`.
    """
    if continuity not in CONTINUITIES:
        raise ElasticaError("continuity must be one of %s; got %r" % (", ".join(CONTINUITIES),
                                                                       continuity))
    if model == "discrete":
        # the continuous chain first, then each piece as a discrete elastica (``discrete_chain``)
        from .discrete_chain import check_continuity, discretize
        check_continuity(continuity)  # G2 is refused before any fit runs
        cont = fit_piecewise(points, tolerance, continuity=continuity, model="continuous",
                             max_segments=max_segments, closed=closed, hold_ends=hold_ends,
                             no_inflection=no_inflection, max_curvature=max_curvature,
                             max_length=max_length, compare_bisection=compare_bisection,
                             single_fit=single_fit)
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
                               _positive("max_length", max_length))
    arr = clean_points(points, allow_closed=True)
    closed = is_closed(arr) if closed is None else bool(closed)
    if closed and not is_closed(arr):
        arr = np.vstack([arr, arr[:1]])
    if closed:
        arr[-1] = arr[0]
        max_segments = max(max_segments, 2)
    single_fit = single_fit or _lead_fit

    s_full = chord_arclength(arr)
    L = float(s_full[-1])
    centre = arr[:-1].mean(axis=0) if closed else arr.mean(axis=0)
    P = (arr - centre) / L
    s = s_full / L
    tol_n = tol / L
    limits_n = limits.scaled(L)

    work = _working_indices(s, closed, WORK_POINTS)
    before = np.array([local_frame(P, s, int(i), closed, side=-1) for i in work])
    after = np.array([local_frame(P, s, int(i), closed, side=1) for i in work])
    angles = (before[:, 0], after[:, 0])
    fitter = segmentation.SpanFitter(P[work], s[work], angles, closed=closed, continuity=continuity,
                                     tolerance=tol_n, margin=MARGIN[continuity],
                                     limits=limits_n, single_fit=single_fit)
    fitter.jumps = np.abs(after[:, 1] - before[:, 1])
    last = len(work) - 1
    cands = segmentation.greedy(fitter, 0, last, max_segments=max_segments,
                                min_pieces=2 if closed else 1)
    cands = segmentation.merge(fitter, cands, closed=closed)
    cands = segmentation.balance(fitter, cands)
    if continuity == "G2":
        cands = transitions.insert(cands, fitter, tol_n, closed)
    greedy_count = len(cands)
    bisection_count = None
    if compare_bisection:
        bisection_count = len(segmentation.bisect(fitter, s[work], 0, last,
                                                  max_segments=max_segments))

    ends = Ends()
    if hold_ends and not closed:
        # G0 holds the end points only: its span verdicts hold no tangents either,
        # and held end tangents there cost a piece (Fig. 10-like: 4 against 3)
        hold_angles = continuity != "G0"
        ends = Ends(P[0].copy(), float(angles[1][0]) if hold_angles else None,
                    P[-1].copy(), float(angles[0][-1]) if hold_angles else None)
    data_pts = P[:-1] if closed else P

    best, stalled = None, 0
    while True:
        templates = [_template(c, fitter) for c in cands]
        outcome = joint_fit(templates, data_pts, closed=closed, continuity=continuity,
                            ends=ends, limits=limits_n, scale=tol_n,
                            owner=_owner(cands, work, len(data_pts), closed))
        dev, owner, dist = _deviations(outcome.pieces, data_pts, closed)
        if np.max(dev) > tol_n:
            # the joint fit may end in a worse local minimum than the pieces it
            # started from: then keep those pieces, only made exactly continuous
            plain = joint_fit(templates, data_pts, closed=closed, continuity=continuity,
                              ends=ends, limits=limits_n, scale=tol_n, rounds=0,
                              owner=_owner(cands, work, len(data_pts), closed))
            dev2, owner2, dist2 = _deviations(plain.pieces, data_pts, closed)
            # ... but only a chain that is continuous (the projection can fail for G2)
            if np.max(dev2) < np.max(dev) and (plain.violation < JOIN_TOL
                                                 or plain.violation <= outcome.violation):
                outcome, dev, owner, dist = plain, dev2, owner2, dist2
        if np.max(dev) > tol_n and continuity == "G2":
            # G2 transitions (``transitions``) need their joins to slide: the
            # samples are then re-assigned to the nearest piece between rounds
            free = joint_fit(templates, data_pts, closed=closed, continuity=continuity,
                             ends=ends, limits=limits_n, scale=tol_n)
            dev3, owner3, dist3 = _deviations(free.pieces, data_pts, closed)
            if np.max(dev3) < np.max(dev) and (free.violation < JOIN_TOL
                                                or free.violation <= outcome.violation):
                outcome, dev, owner, dist = free, dev3, owner3, dist3
        if np.max(dev) > tol_n and continuity != "G2":
            # the pieces refitted one after another meet by construction (``sequential``):
            # projected onto the joins, then (if still outside) fitted jointly from there
            try:
                seq = sequential.sequential_chain(cands, fitter, closed=closed,
                                                  continuity=continuity)
            except ElasticaError:
                seq = None
            split_owner = _owner(cands, work, len(data_pts), closed)
            for seq_rounds in (0, 4) if seq is not None else ():
                try:
                    built = joint_fit(seq, data_pts, closed=closed, continuity=continuity,
                                      ends=ends, limits=limits_n, scale=tol_n, rounds=seq_rounds,
                                      owner=split_owner)
                except ElasticaError:
                    break
                dev4, owner4, dist4 = _deviations(built.pieces, data_pts, closed)
                if np.max(dev4) < np.max(dev) and built.violation < JOIN_TOL:
                    outcome, dev, owner, dist = built, dev4, owner4, dist4
                if np.max(dev) <= tol_n:
                    break
        # only splits for the tolerance can stall (those for the blade limits come
        # within it); a chain whose joins are open counts as worse than any continuous one
        score = float(np.max(dev)) if outcome.violation < 1e-8 else np.inf
        if best is None or score <= tol_n or score < (1.0 - STALL_GAIN) * best[0]:
            best, stalled = (score, outcome, list(cands), owner, dist, dev), 0
        else:
            stalled += 1
        split = _next_split(outcome.pieces, cands, dev, tol_n, limits_n, fitter)
        if split is None or len(cands) >= max_segments or stalled >= STALL_ROUNDS:
            break
        worst, k = split
        c = cands[worst]
        cands[worst:worst + 1] = [fitter(c.i, k), fitter(k, c.j)]

    if stalled >= STALL_ROUNDS:
        # the last splits made nothing better: report the best chain seen, not the last
        _, outcome, cands, owner, dist, dev = best
    res = assemble(outcome, cands, data_pts, owner, dist, dev, closed=closed,
                   continuity=continuity, limits=limits, tolerance=tol, centre=centre,
                   scale=L, greedy_count=greedy_count, bisection_count=bisection_count,
                   fits=fitter.fits, hold_ends=hold_ends and not closed)
    if stalled >= STALL_ROUNDS and not res.converged:
        res.message = ("splitting stopped: %d splits in a row did not lower the largest "
                       "deviation (%.3g); %s" % (STALL_ROUNDS, float(np.max(dev) * L),
                                                 res.message))
    return res


def _next_split(pieces, cands, dev, tol_n, limits_n, fitter):
    """(piece, working index) of the next split, or None when nothing splitting can mend.

    First the piece furthest outside the tolerance, split in the middle
    (§5).  Then the blade limits that splitting always mends, because every
    sub-arc of an elastica is an elastica: a piece longer than
    ``max_length`` is cut in the middle, a piece with an inflection inside
    at its (first) inflection point, which then becomes a join with
    curvature 0 on both sides.  (A too large curvature is not mended by
    cutting; it is reported.)  Pieces shorter than two ``MIN_SPAN`` are
    not cut; for the tolerance their longer neighbour is cut instead.
    """
    def cut(i, t):
        c = cands[i]
        lo, hi = c.i + segmentation.MIN_SPAN, c.j - segmentation.MIN_SPAN
        if hi < lo:
            return None
        if t is None:
            return i, (c.i + c.j) // 2
        p = np.asarray(pieces[i].points(np.array([t])))[0]
        span = fitter.span_points(c.i, c.j)
        k = c.i + int(np.argmin(np.hypot(*(span - p).T)))
        return i, min(max(k, lo), hi)

    m = len(cands)
    for i in np.argsort(-dev):
        if dev[i] <= tol_n:
            break
        # a piece too short to cut is often the victim of a long neighbour that
        # reaches past a change of the curve: then that neighbour is cut
        near = [j % m for j in (i - 1, i + 1) if fitter.closed or 0 <= j < m]
        near.sort(key=lambda j: cands[j].i - cands[j].j)
        for j in [int(i)] + near:
            found = cut(j, None)
            if found:
                return found
    for i, piece in enumerate(pieces):
        if limits_n.max_length is not None and \
                float(piece.length) > limits_n.max_length * (1 + 1e-9):
            found = cut(i, None)
            if found:
                return found
        if limits_n.no_inflection:
            t = blade.inflection_parameter(piece)
            if t is not None:
                found = cut(i, t)
                if found:
                    return found
    return None


def _owner(cands, work, n_data, closed):
    """Piece index of every input sample from the breakpoints (working indices → input)."""
    owner = np.zeros(n_data, dtype=int)
    n_work = len(work) - 1 if closed else len(work)
    for p, c in enumerate(cands):
        lo = work[c.i % n_work] + (c.i // n_work) * n_data if closed else work[c.i]
        hi = work[c.j % n_work] + (c.j // n_work) * n_data if closed else work[c.j]
        idx = np.arange(lo, hi + 1)
        owner[idx % n_data if closed else idx] = p
    return owner


def _template(cand, fitter):
    """The start curve of a piece for the joint fit (a free fit if the held one failed)."""
    if cand.elastica is not None:
        return cand.elastica
    pts = fitter.span_points(cand.i, cand.j)
    try:
        return fitter.single_fit(pts, fix_endpoints=False, fix_tangents=False,
                                 tangents=None).elastica
    except (ValueError, ArithmeticError) as exc:
        raise ElasticaError("no elastica could be fitted to piece %d..%d of the working sample: %s"
                            % (cand.i, cand.j, exc)) from None
