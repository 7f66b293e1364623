"""One segmentation made a chain: joint fits, §5's split loop, and a merge pass.

``split_loop`` fits a chain of candidate spans jointly (``fit_chain``:
the joint fit and the fall-backs for its local minima), measures it
against all input samples (two-sided) and, while it misses the
tolerance, splits the worst piece in the middle (§5), then the pieces
that miss a blade limit that splitting mends (or, deferred, returns the
first chain that misses, for the driver to split later if it still can
beat the best).  ``merge_pass`` then tries
to remove joins from a chain within the tolerance: two neighbours become
one span and the whole chain is fitted again; kept when it stays within,
never below the pieces ``max_length`` needs (``bounds.least_pieces``: the
samples' convex hull bounds the chain's length from below).
Everything is in the driver's normalized units (curve length 1).
"""

import dataclasses

import numpy as np

from ..continuous import stability
from ..errors import ElasticaError
from . import blade, bounds, segmentation, sequential
from .g2_homotopy import homotopy_g2
from .geometry import assign_to_chain, polyline_distance
from .joint_fit import Ends, joint_fit

#: join residual (normalized units) below which a chain counts as continuous
JOIN_TOL = 1e-9
#: splits in a row that may fail to lower the largest deviation by ``STALL_GAIN``
#: (relative) before the split loop gives up and reports the failing pieces: a
#: G2 stadium (seed 1) once went on to 36 pieces and 13 minutes without getting better
STALL_ROUNDS = 3
STALL_GAIN = 0.02
#: Lawson reweighting (``_minimax``) is tried on chains within this many tolerances
MINIMAX_REACH = 1.5
LAWSON_ROUNDS = 4
LAWSON_FLOOR = 0.05
#: a merge is fitted jointly only when the merged span's single fit (held ends) is
#: within this many tolerances: the joint fit frees the join points and tangents,
#: so it can do better than the single fit, but not by much
MERGE_SLACK = 2.0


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


@dataclasses.dataclass
class Task:
    """What every segmentation is fitted against (normalized units)."""

    data_pts: np.ndarray
    work: np.ndarray
    closed: bool
    continuity: str
    ends: Ends
    limits: blade.BladeLimits
    tol: float
    budget: object = None   # a ``bounds.Budget``: each ``fit_chain`` spends its pieces


@dataclasses.dataclass
class Found:
    """A fitted chain: the joint fit's outcome, its spans, and its deviations."""

    outcome: object
    cands: list
    owner: np.ndarray
    dist: np.ndarray
    dev: np.ndarray
    search_count: int
    stalled: bool
    tol: float
    tol_splits: int = 0
    deferred: bool = False   # missed the tolerance, not split yet (``split_loop(defer=True)``)

    @property
    def pieces(self):
        return len(self.cands)

    @property
    def converged(self):
        return bool(np.max(self.dev) <= self.tol and self.outcome.violation < JOIN_TOL)

    def _rank(self):
        continuous = self.outcome.violation < JOIN_TOL
        return (not self.converged, not continuous, self.pieces if self.converged else 0,
                float(np.max(self.dev)))

    def better_than(self, other):
        """Within the tolerance (and continuous) first, then continuous, then fewer pieces,
        then the smaller deviation: a chain with open joins is never preferred."""
        return self._rank() < other._rank()


def fit_chain(task, fitter, cands):
    """(outcome, dev, owner, dist): the best continuous chain on spans ``cands``.

    The joint fit with the spans' samples; when it misses the tolerance,
    the fall-backs for its local minima, each kept only if it does better
    and is continuous: the start chain projected onto the joins; for G2 the
    joint fit with sliding joins and the curvature homotopy
    (``g2_homotopy``); for G0/G1 the chain refitted piece after piece
    (``sequential``).
    """
    data_pts, work, closed, continuity = task.data_pts, task.work, task.closed, task.continuity
    tol_n = task.tol
    if task.budget is not None:
        task.budget.spend("chain", len(cands))
    templates = [_template(c, fitter) for c in cands]
    split_owner = _owner(cands, work, len(data_pts), closed)
    common = dict(closed=closed, continuity=continuity, ends=task.ends, limits=task.limits,
                  scale=tol_n)
    outcome = joint_fit(templates, data_pts, owner=split_owner, **common)
    best = [outcome] + list(_deviations(outcome.pieces, data_pts, closed))

    def offer(trial, strict):
        """Keep ``trial`` if it deviates less (and is continuous, or no worse at the joins)."""
        if trial is None:
            return
        dev, owner, dist = _deviations(trial.pieces, data_pts, closed)
        continuous = trial.violation < JOIN_TOL or (not strict
                                                     and trial.violation <= best[0].violation)
        if np.max(dev) < np.max(best[1]) and continuous:
            best[:] = [trial, dev, owner, dist]

    def missing():
        return np.max(best[1]) > tol_n

    if missing():
        # the joint fit may end in a worse local minimum than the pieces it
        # started from: then keep those pieces, only made exactly continuous
        offer(joint_fit(templates, data_pts, rounds=0, owner=split_owner, **common), False)
    if missing() and continuity == "G2":
        # G2 transitions (``transitions``) need their joins to slide: the
        # samples are then re-assigned to the nearest piece between rounds
        offer(joint_fit(templates, data_pts, **common), False)
    if missing() and continuity == "G2":
        # started from pieces whose curvatures jump, the G2 fit can stop with
        # its joins open: bend the G1 chain to equal curvature gradually instead
        try:
            offer(homotopy_g2(templates, data_pts, closed=closed, ends=task.ends,
                              limits=task.limits, scale=tol_n), True)
        except ElasticaError:
            pass
    if missing() and np.max(best[1]) <= MINIMAX_REACH * tol_n:
        # a near miss: the joint fit minimizes the sum of squared distances, the
        # tolerance bounds the largest; Lawson's reweighting moves the first towards the second
        _minimax(task, best, offer, missing, common)
    if missing() and continuity != "G2":
        # the pieces refitted one after another meet by construction (``sequential``):
        # projected onto the joins, then (if still outside) fitted jointly from there
        try:
            seq = sequential.sequential_chain(cands, fitter, closed=closed, continuity=continuity)
        except ElasticaError:
            seq = None
        for seq_rounds in (0, 4) if seq is not None else ():
            try:
                offer(joint_fit(seq, data_pts, rounds=seq_rounds, owner=split_owner, **common),
                      True)
            except ElasticaError:
                break
            if not missing():
                break
    return tuple(best)


def _minimax(task, best, offer, missing, common):
    """Lawson's iteration: sample weights times (distance / mean distance), refit, repeat.

    Each round refits the chain from the last one with the samples'
    weights u ← u·max(d/mean d, ``LAWSON_FLOOR``) (d the distance of each
    input sample to its piece), normalized to mean 1: the weight gathers
    where the curve is furthest out, which lowers the largest distance at
    the cost of the sum of squares.  The owners of the samples stay as
    they are; a round is kept (``offer``) only if it is continuous and
    deviates less.
    """
    u = np.ones(len(task.data_pts))
    dist, start = best[3], best[0]
    for _ in range(LAWSON_ROUNDS):
        u = u * np.maximum(dist / max(float(np.mean(dist)), 1e-300), LAWSON_FLOOR)
        u /= float(np.mean(u))
        try:
            trial = joint_fit(start.pieces, task.data_pts, owner=best[2], weights=u, rounds=2,
                              **common)
        except ElasticaError:
            return
        offer(trial, True)
        if not missing():
            return
        start = trial
        dist = assign_to_chain(trial.pieces, task.data_pts, task.closed)[2]


def split_loop(task, fitter, cands, cap, *, split_all=False, defer=False):
    """Joint fit, measure, split the worst piece (§5) until within tolerance (or ``cap`` pieces).

    ``split_all``: §5's plain bisection, every piece outside the tolerance
    split in its middle in the same round (the blade limits still one by one).
    ``defer``: when the first chain misses the tolerance, return it at once
    (``Found.deferred``) instead of splitting.
    """
    tol_n = task.tol
    search_count = len(cands)
    cands = list(cands)
    best, stalled, tol_splits = None, 0, 0
    while True:
        outcome, dev, owner, dist = fit_chain(task, fitter, cands)
        if defer and best is None and not (np.max(dev) <= tol_n and outcome.violation < JOIN_TOL):
            return Found(outcome, list(cands), owner, dist, dev, search_count, False, tol_n,
                         0, True)
        # only splits for the tolerance can stall (those for the blade limits come
        # within it); a chain whose joins are open counts as worse than any continuous one
        score = float(np.max(dev)) if outcome.violation < 1e-8 else np.inf
        if best is None or score <= tol_n or score < (1.0 - STALL_GAIN) * best[0]:
            best, stalled = (score, outcome, list(cands), owner, dist, dev), 0
        else:
            stalled += 1
        split = _next_split(outcome.pieces, cands, dev, tol_n, task.limits, fitter)
        if split is None or len(cands) >= cap or stalled >= STALL_ROUNDS:
            break
        worst, k = split
        tol_splits += int(np.max(dev) > tol_n)
        cuts = {worst: k}
        if split_all and np.max(dev) > tol_n:
            for i in np.flatnonzero(dev > tol_n):
                c = cands[i]
                if c.j - c.i >= 2 * segmentation.MIN_SPAN and len(cands) + len(cuts) < cap:
                    cuts.setdefault(int(i), (c.i + c.j) // 2)
        for i in sorted(cuts, reverse=True):
            c = cands[i]
            cands[i:i + 1] = [fitter(c.i, cuts[i]), fitter(cuts[i], c.j)]

    if stalled >= STALL_ROUNDS:
        # the last splits made nothing better: report the best chain seen, not the last
        _, outcome, cands, owner, dist, dev = best
    return Found(outcome, list(cands), owner, dist, dev, search_count,
                 stalled >= STALL_ROUNDS, tol_n, tol_splits)


def _limits_hold(task, pieces):
    if not task.limits.checked:
        return True
    return all(all(blade.check(p, task.limits).values()) for p in pieces)


def _loop_end(i, j, n):
    """j moved on by whole loops of a closed curve (n samples) until it lies after i.

    A closed chain may wrap at the sample index n anywhere, not only at its
    first piece: (259, 299) followed by (0, 20) merge into (259, 320).  On an
    open curve j > i already holds.
    """
    while j <= i:
        j += n
    return j


def merge_pass(task, fitter, found):
    """``found`` with joins removed while the chain, fitted again, stays within everything.

    Neighbours whose spans together are the shortest are tried first (the
    likeliest to be one elastica); for a closed chain the two pieces at the
    seam too, each only when the merged span's single fit is within
    ``MERGE_SLACK`` tolerances.  A merged chain is kept when it is within the tolerance,
    continuous, and meets every blade limit; then the pass starts again.
    Segmentation judges single pieces with held ends, so it cannot see that
    two neighbours whose joint fit slides their join would serve as one.
    """
    if not found.converged:
        return found
    fewest = max(2 if task.closed else 1, _least_pieces(task))
    changed = True
    while changed and found.pieces > fewest:
        changed = False
        cands = found.cands
        m = len(cands)
        pairs = list(range(m - 1)) + ([m - 1] if task.closed and m > 2 else [])
        pairs.sort(key=lambda a: (cands[(a + 1) % m].j - cands[a].i) % (10 * fitter.n))
        for a in pairs:
            if a == m - 1:  # over the seam: the chain then runs from the old second piece
                merged = fitter(cands[-1].i, _loop_end(cands[-1].i, cands[0].j, fitter.n))
                trial_cands = cands[1:-1] + [merged]
            else:
                merged = fitter(cands[a].i, _loop_end(cands[a].i, cands[a + 1].j, fitter.n))
                trial_cands = cands[:a] + [merged] + cands[a + 2:]
            if merged.elastica is None or merged.deviation > MERGE_SLACK * task.tol:
                continue  # far outside even with held ends: not worth a joint fit
            try:
                outcome, dev, owner, dist = fit_chain(task, fitter, trial_cands)
            except ElasticaError:
                continue
            trial = Found(outcome, trial_cands, owner, dist, dev, found.search_count, False,
                          found.tol, found.tol_splits)
            if trial.converged and _limits_hold(task, outcome.pieces):
                found, changed = trial, True
                break
    return found


def _least_pieces(task):
    """The fewest pieces ``max_length`` allows a chain within the tolerance (``bounds``)."""
    ends = task.ends
    held = None
    if ends.start_point is not None and ends.end_point is not None:
        held = (ends.start_point, ends.end_point)
    return bounds.least_pieces(task.data_pts, task.tol, task.closed, task.limits.max_length,
                               held_ends=held)


def _next_split(pieces, cands, dev, tol_n, limits_n, fitter):
    """(piece, working index) of the next split, or None when nothing splitting can mend.

    First the piece furthest outside the tolerance, split in the middle
    (§5).  Then the blade limits that splitting always mends, because every
    sub-arc of an elastica is an elastica: a piece longer than
    ``max_length`` is cut in the middle, and so is one that is not stable
    (``stable_only``: a short enough sub-arc is), a piece with an inflection inside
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
        if limits_n.stable_only and not stability.is_stable(piece):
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
