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
be met within ``max_segments`` pieces.  ``least_pieces`` is the fewest
pieces a ``max_length`` allows any chain within the tolerance (the merge
pass does not try fewer).

The fits differ in cost by 10x and more (a verdict on a rough span runs
its local solves to their limits), so the budget also bounds the *work*,
in :mod:`..work_meter` units (about one model evaluation each), counted
from the start of the search: ``WORK_PER_PIECE`` per piece the search is
expected to need.  That expectation is the count of circles and cubics
covering the working sample within the tolerance
(``scatter.piece_estimate``: 9, 4, 3, 5 on the rounded box, stadium,
Fig. 10-like and closed test curves, whose chains have 8, 4, 3, 4 pieces),
at least ``LEAST_PIECES`` and at most ``max_segments``; with a blade limit
(or ``stable_only``),
which can force any number of pieces and makes each verdict dearer, it is
``max_segments``.  G2 gets ``G2_WORK`` times as much (transition pieces,
and chain fits that also match curvatures).  Measured on the piecewise
tests (each search's work at its last check): at most 35,000 units per
expected piece for G0 and G1, 45,000 × 3 for G2 (the stadium with its
transitions), 136,000 per allowed piece with ``max_length`` on the closed
curve; ``WORK_PER_PIECE`` and ``G2_WORK`` leave 1.7x over the first two.
(Those were measured before the searches got cheaper: the whole search of
the closed curve with ``max_length`` = 45 mm now takes 88,600 units, was
1,252,000; the G2 stadium 313,000, was 636,000.)
A 300-step random walk at tolerance 2 (9 pieces expected) stops at
540,000 units, about two minutes on one core, where it ran for more than
ten.  The check is made before each fit, so a search ends at most one fit
past its budget.
"""

import numpy as np

from .. import work_meter
from ..errors import ElasticaError
from .geometry import least_length
from .scatter import piece_estimate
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
#: ``work_meter`` units per expected piece, and the fewest pieces expected
WORK_PER_PIECE = 60000.0
LEAST_PIECES = 4
#: the work budget of a G2 search, relative to G0 and G1
G2_WORK = 4.0


class OutOfWork(Exception):
    """The fit budget is spent: the search stops where it is.

    Not an ``ElasticaError``: the search catches those from a failed fit and
    goes on, and this must reach the driver (which turns it into one).
    """


class Budget:
    """Counts the search's fits and stops it (``OutOfWork``) when one kind is spent."""

    def __init__(self, max_segments, expected_pieces=None, continuity="G1"):
        """``expected_pieces``: a count, None, or a callable giving either, asked at the
        first fit that spends (a chain refitted from its start never spends, and the
        estimate costs ~14 ms at 300 samples)."""
        self.max_segments = int(max_segments)
        m = max(self.max_segments, LEAST_SEGMENTS)
        self.limit = {"span": SPAN_FITS * m, "cold": COLD_FITS * m, "chain": CHAIN_FITS * m}
        self.used = dict.fromkeys(self.limit, 0)
        self._expected, self._continuity, self._work_limit = expected_pieces, continuity, None
        self.work_start = work_meter.done()

    @property
    def work_limit(self):
        """``work_meter`` units the search may spend: ``WORK_PER_PIECE`` per expected piece."""
        if self._work_limit is None:
            expected = self._expected() if callable(self._expected) else self._expected
            pieces = self.max_segments if expected is None else \
                min(self.max_segments, max(int(expected), LEAST_PIECES))
            self._work_limit = WORK_PER_PIECE * pieces * (G2_WORK if self._continuity == "G2"
                                                          else 1.0)
        return self._work_limit

    @property
    def work(self):
        """``work_meter`` units spent since the search began."""
        return work_meter.done() - self.work_start

    def spend(self, kind, amount=1):
        if self.used[kind] + amount > self.limit[kind]:
            raise OutOfWork(self.describe(kind))
        if self.work > self.work_limit:
            raise OutOfWork("the search stopped after %.0f units of work (model evaluations), "
                            "its budget of %.0f for this input" % (self.work, self.work_limit))
        self.used[kind] += amount

    def describe(self, kind):
        names = {"span": "single-piece fits", "cold": "multi-start single fits",
                 "chain": "pieces refitted in chain fits"}
        return ("the search stopped after %d %s, its budget for max_segments = %d"
                % (self.used[kind], names[kind], self.max_segments))


def expected_pieces(pts, tol, closed, limits):
    """Pieces the work budget is sized for (see the module docstring); None: ``max_segments``.

    ``pts``, ``tol`` and ``limits`` in the driver's units (unit length).
    """
    if limits.active or limits.stable_only:
        return None
    return piece_estimate(pts, tol, closed)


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


def least_pieces(pts, tol, closed, max_length, *, held_ends=None):
    """The fewest pieces of ``max_length`` any chain within ``tol`` of every sample needs.

    The chain is at least ``geometry.least_length`` long (the samples' convex
    hull against the chain's, with the held end points' distance
    ``held_ends`` when both are held), so pieces of at most ``max_length``
    (with ``blade.check``'s 1e-9) number at least that over ``max_length``.
    1 without a ``max_length``.  Units: the driver's.
    """
    if max_length is None:
        return 1
    gap = None
    if held_ends is not None:
        gap = float(np.hypot(*(np.asarray(held_ends[1]) - np.asarray(held_ends[0]))))
    need = least_length(pts, tol, closed=closed, gap=gap) / (max_length * (1.0 + 1e-9)) - 1e-9
    return max(1, int(np.ceil(need)))
