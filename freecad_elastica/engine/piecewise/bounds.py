"""Bounded work for ``fit_piecewise``: what the samples allow, and a budget on the fits.

Decision (issue 12): input the search cannot meet is refused before it
starts where a cheap test shows it — samples that scatter more than the
tolerance (``scatter``), a ``max_length`` shorter than any piece the
working sample allows (``check_max_length``) — and everything else is
bounded by a :class:`Budget` proportional to ``max_segments`` (at least
``LEAST_SEGMENTS``): per allowed piece ``SPAN_FITS`` single-piece
verdicts, ``COLD_FITS`` of them by the full multi-start fitter, and
``CHAIN_FITS`` pieces refitted in chain fits (the joint fit with its
fall-backs; one of m pieces counts m).  The valid test curves stay well
inside the smallest budget (160, 48, 48; measured at most 115 verdicts, 21
multi-start fits and 9 chain fits of 4 pieces).  When a kind is spent the
search stops (:class:`OutOfWork`): ``fit_piecewise`` returns the best
chain it had fitted, saying so (a chain within the tolerance is a correct
result, perhaps with more pieces than the whole search would give), or,
with none yet, raises an ``ElasticaError`` saying the tolerance could not
be met within ``max_segments`` pieces.
"""

import numpy as np

from ..errors import ElasticaError
from .segmentation import MIN_SPAN

#: single-piece verdicts per allowed piece (``max_segments``)
SPAN_FITS = 20
#: of them, by the full multi-start fitter (each costs up to seconds)
COLD_FITS = 6
#: pieces refitted in chain fits, per allowed piece: a chain fit (the joint fit of the
#: whole chain and its fall-backs) of m pieces counts m, as its cost grows with them
CHAIN_FITS = 6
#: the budget is never smaller than that of this many allowed pieces
LEAST_SEGMENTS = 8


class OutOfWork(Exception):
    """The fit budget is spent: the search stops where it is.

    Not an ``ElasticaError``: the search catches those from a failed fit and
    goes on, and this must reach the driver (which turns it into one).
    """


class Budget:
    """Counts the search's fits and stops it (``OutOfWork``) when one kind is spent."""

    def __init__(self, max_segments):
        self.max_segments = int(max_segments)
        m = max(self.max_segments, LEAST_SEGMENTS)
        self.limit = {"span": SPAN_FITS * m, "cold": COLD_FITS * m, "chain": CHAIN_FITS * m}
        self.used = dict.fromkeys(self.limit, 0)

    def spend(self, kind, amount=1):
        if self.used[kind] + amount > self.limit[kind]:
            raise OutOfWork(self.describe(kind))
        self.used[kind] += amount

    def describe(self, kind):
        names = {"span": "single-piece fits", "cold": "multi-start single fits",
                 "chain": "pieces refitted in chain fits"}
        return ("the search stopped after %d %s, its budget for max_segments = %d"
                % (self.used[kind], names[kind], self.max_segments))


def shortest_pieces(pts, tol, closed):
    """Per interval of the working sample ``pts``: the least length of a piece covering it.

    A piece of the search spans at least ``MIN_SPAN`` intervals and has its
    ends within ``tol`` of samples (held, or moved by the joint fit within
    the tolerance), so a piece over samples i..j is at least
    |P_j − P_i| − 2·tol long; an interval is covered by one of the spans of
    ``MIN_SPAN`` intervals that contain it, and the shortest of those is
    the least length any piece there can have.
    """
    pts = np.asarray(pts, dtype=float)
    n = len(pts) - 1 if closed else len(pts)     # distinct samples
    m = n if closed else n - 1                    # intervals
    if m < MIN_SPAN:
        return np.zeros(max(m, 0))
    starts = np.arange(m) if closed else np.arange(m - MIN_SPAN + 1)
    chord = np.hypot(*(pts[(starts + MIN_SPAN) % n] - pts[starts % n]).T) - 2.0 * tol
    least = np.full(m, np.inf)
    for k in range(MIN_SPAN):               # span from s covers intervals s .. s + MIN_SPAN - 1
        np.minimum.at(least, (starts + k) % m, chord)
    return np.maximum(least, 0.0)


def check_max_length(pts, tol, closed, max_length, *, scale=1.0, index=None):
    """Refuse a ``max_length`` that no chain on the working sample ``pts`` can meet.

    ``pts``, ``tol`` and ``max_length`` in the driver's units; ``scale``
    turns lengths into input units for the message, ``index`` working
    indices into input ones.
    """
    if max_length is None:
        return
    least = shortest_pieces(pts, tol, closed)
    if not len(least) or float(np.max(least)) <= max_length:
        return
    where = int(np.argmax(least))
    where = int(index[where]) if index is not None else where
    need = float(np.max(least)) * scale
    raise ElasticaError(
        "max_length %.6g is shorter than the pieces can be here: every piece covers at least %d "
        "consecutive samples of the working sample, so at input sample %d a piece is at least "
        "%.6g long; max_length must be at least that on this input"
        % (max_length * scale, MIN_SPAN + 1, where, need))
