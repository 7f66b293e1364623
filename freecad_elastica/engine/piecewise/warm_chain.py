"""A chain refitted from an earlier result after a small edit of its input (issue 15, 6).

The previous chain's joins are carried to the nearest working samples of
the new input, its pieces (moved into the new normalized frame) start the
joint fit against the new samples, and the answer is accepted as it comes
when it is continuous and within the tolerance: no segmentation search,
no bisection.  Otherwise the caller runs the full search.  One joint fit
instead of the search's hundreds of span fits: what a designer dragging a
pole needs.  Where the edit moved where two pieces should meet (a G2 chain
after a bump near a join), a second joint fit lets the joins slide.  The piece count is the previous one; fewer pieces may now
do, which only the full search would find.
"""

import numpy as np

from ..errors import ElasticaError
from ..continuous.elastica import Elastica
from .joint_fit import joint_fit
from .refine import Found, _deviations, _owner
from .segmentation import MIN_SPAN, Candidate

#: rounds of the joint fit (re-thinned samples, re-projected feet between them): the start
#: pieces are close, one round is enough (fig. 10-like, 1 mm: 0.4 s against 0.5 s for two)
WARM_ROUNDS = 1
#: ... and with sliding joins, where samples change pieces between rounds
SLIDING_ROUNDS = 3


def start_pieces(start):
    """The pieces of ``start`` (a PiecewiseResult, or a sequence of Elastica), checked."""
    pieces = getattr(start, "elastica", start)
    try:
        pieces = list(pieces)
    except TypeError:
        pieces = None
    if not pieces or not all(isinstance(p, Elastica) for p in pieces):
        raise ElasticaError("start must be an earlier fit_piecewise result (or a list of its "
                            "Elastica pieces), got %r" % (type(start).__name__,))
    return pieces


def _normalized(piece, centre, scale):
    d = piece.to_dict()
    d["S"] = d["S"] / scale
    d["x0"] = (d["x0"] - centre[0]) / scale
    d["y0"] = (d["y0"] - centre[1]) / scale
    return type(piece).from_dict(d)


def _breaks(pieces, work_pts, closed):
    """Working-sample index of every join (open: both ends too), increasing, or None."""
    n = len(work_pts) - 1 if closed else len(work_pts)
    starts = [p.points(np.array([0.0]))[0] for p in pieces]
    if closed:
        idx = [int(np.argmin(np.hypot(*(work_pts[:n] - q).T))) for q in starts]
        # unwrap: the chain runs once round the loop from the first piece's start
        out = [idx[0]]
        for i in idx[1:]:
            while i <= out[-1]:
                i += n
            out.append(i)
        out.append(idx[0] + n)
        if out[-1] <= out[-2]:
            return None
    else:
        inner = [int(np.argmin(np.hypot(*(work_pts - q).T))) for q in starts[1:]]
        out = [0] + inner + [n - 1]
    if np.any(np.diff(out) < MIN_SPAN):
        return None      # two joins on (nearly) the same samples: the edit was not small
    return out


def warm_chain(start, task, work_pts, centre, scale):
    """The joint fit of ``start``'s pieces to the new input: a :class:`.refine.Found`,
    or None when the previous joins cannot be carried over."""
    pieces = [_normalized(p, centre, scale) for p in start_pieces(start)]
    breaks = _breaks(pieces, work_pts, task.closed)
    if breaks is None:
        return None
    cands = [Candidate(i, j, p, 0.0, {}, True) for i, j, p in zip(breaks, breaks[1:], pieces)]
    common = dict(closed=task.closed, continuity=task.continuity, ends=task.ends,
                  limits=task.limits, scale=task.tol)
    split = _owner(cands, task.work, len(task.data_pts), task.closed)
    found = None
    # the old joins first; then, if the edit moved where the pieces should meet (G2 above
    # all: a bump near a join), with the samples re-assigned between rounds (joins slide)
    for owner, rounds in ((split, WARM_ROUNDS), (None, SLIDING_ROUNDS)):
        outcome = joint_fit(pieces, task.data_pts, owner=owner, rounds=rounds, **common)
        dev, own, dist = _deviations(outcome.pieces, task.data_pts, task.closed)
        trial = Found(outcome, cands, own, dist, dev, search_count=len(cands), stalled=False,
                      tol=task.tol)
        if found is None or trial.better_than(found):
            found = trial
        if found.converged:
            break
    return found
