"""Equal-chord resampling: an ordered sample → N points with |γₙ₊₁ − γₙ| = h exactly.

The input is read as the polyline through its samples.  From γₙ the next point γₙ₊₁ is
where the polyline, followed forward, first leaves the disc of radius h about γₙ (a circle
/ segment intersection, solved in closed form).  The chord h is the root of
"after N − 1 chords we stand exactly on the curve's end", found by Brent's method on a
gap function that is continuous through the root (see ``_march``); the last point is then the
input's end point itself, and every chord equals h to rounding.

Default N (decision): the input's own number of points, so a polyline that already has
equal links is returned unchanged (to rounding), and any other sample keeps its density.
A noisy sample can double back within one chord, and then no chord puts the last point on
the end; with the default N the resampling is retried with N halved (down to
``MIN_DEFAULT_N``), an N the caller chose is refused with :class:`ElasticaError`.
"""

import math

import numpy as np
from scipy.optimize import brentq

from ..errors import ElasticaError
from ..inputs import chord_arclength, clean_points

#: relative spread of link lengths under which an input counts as equal-link already
EQUAL_LINK_RTOL = 1e-9
#: the default N is not halved below this
MIN_DEFAULT_N = 8
#: chords must equal h to this relative accuracy (the contract of this module)
CHORD_RTOL = 1e-12


def has_equal_links(points, rtol=EQUAL_LINK_RTOL):
    """True when consecutive distances of ``points`` agree to ``rtol`` relative."""
    d = np.hypot(*np.diff(np.asarray(points, dtype=float), axis=0).T)
    return bool(len(d) > 0 and d.max() - d.min() <= rtol * d.mean())


def _exit_vertex(pts, start, p, h2):
    """First index j >= start with |pts[j] − p|² >= h2, or len(pts) if none (chunked search)."""
    n = len(pts)
    width = 32
    j = start
    while j < n:
        stop = min(n, j + width)
        d = pts[j:stop] - p
        hit = np.flatnonzero(np.einsum("ij,ij->i", d, d) >= h2)
        if hit.size:
            return j + int(hit[0])
        j, width = stop, 2 * width
    return n


def _march(pts, s, h, count):
    """Up to ``count`` chord steps of length h from pts[0].

    Returns (points, gap): gap < 0 is how far (in arc length) the last point stops short
    of the end; gap > 0, when the polyline ran out first, is the chord length left over,
    (steps missing)·h − |end − last point|.  gap is continuous through 0, the sought h.
    """
    out = [pts[0]]
    seg, p, pos = 0, pts[0], 0.0
    n_seg = len(pts) - 1
    h2 = h * h
    for done in range(count):
        # the polyline leaves the disc about p on the segment ending at the first far vertex
        j = _exit_vertex(pts, seg + 1, p, h2) - 1
        if j == n_seg:
            return np.array(out), (count - done) * h - float(np.hypot(*(pts[-1] - p)))
        a, d = pts[j], pts[j + 1] - pts[j]
        w = a - p
        dd, wd, ww = np.dot(d, d), np.dot(w, d), np.dot(w, w) - h2
        # larger root of dd t² + 2 wd t + ww = 0 (ww <= 0: a is inside the disc)
        root = math.sqrt(max(wd * wd - dd * ww, 0.0))
        t = (-wd + root) / dd if wd <= 0.0 else -ww / (wd + root)
        t = min(max(t, 0.0), 1.0)
        p = a + t * d
        seg = j
        pos = s[j] + t * (s[j + 1] - s[j])
        out.append(p)
    return np.array(out), pos - s[-1]


def resample_equal_chords(points, N=None):
    """N points on the polyline through ``points`` with equal chords, first and last on its ends.

    Returns ``(resampled (N, 2), h)``.  Raises :class:`ElasticaError` for bad input or when
    no chord length puts the last point on the end (a curve folding back within a chord).
    """
    pts = clean_points(points)
    if N is not None:
        return _resample(pts, N)
    n = len(pts)
    while True:
        try:
            return _resample(pts, n)
        except ElasticaError:
            if n // 2 < MIN_DEFAULT_N:
                raise
            n //= 2


def _resample(pts, N):
    if isinstance(N, bool) or not isinstance(N, (int, np.integer)) or N < 3:
        raise ElasticaError("the number of links' points N must be an integer >= 3, got %r" % (N,))
    N = int(N)
    s = chord_arclength(pts)
    L = float(s[-1])
    if N == len(pts) and has_equal_links(pts):
        return pts.copy(), L / (N - 1)
    steps = N - 1

    def gap(h):
        return _march(pts, s, h, steps)[1]

    hi = L / steps  # every chord advances at least h in arc length: gap(hi) >= 0
    lo = hi
    for _ in range(200):
        lo *= 0.5
        if gap(lo) < 0.0:
            break
    else:
        raise ElasticaError("could not place %d equal chords on the curve" % N)
    # gap(hi) >= 0 in exact arithmetic; a straight sample may give -1e-16 by rounding, and then
    # hi is the root to rounding
    h = hi if gap(hi) <= 0.0 else brentq(gap, lo, hi, xtol=1e-300, rtol=4 * np.finfo(float).eps,
                                        maxiter=200)
    got, _ = _march(pts, s, h, steps)
    got = got[:N].copy()
    if len(got) < N:
        got = np.vstack([got, pts[-1]])
    last_chord = np.hypot(*(pts[-1] - got[-2]))
    if abs(last_chord - h) > 1e3 * CHORD_RTOL * h:
        raise ElasticaError(
            "equal-chord resampling failed: the curve folds back within one chord "
            "(last chord %.6g vs h = %.6g); use more points N" % (last_chord, h))
    got[-1] = pts[-1]
    return got, float(h)
