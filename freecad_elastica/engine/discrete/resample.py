"""Equal-chord resampling: an ordered sample → N points with |γₙ₊₁ − γₙ| = h exactly.

The input is read as the polyline through its samples.  From γₙ the next point γₙ₊₁ is
where the polyline, followed forward, first leaves the disc of radius h about γₙ (a circle
/ segment intersection, solved in closed form).  The chord h is the root of
"after N − 1 chords we stand exactly on the curve's end", found by bracketing and
bisection on the arc-length position of the last point; the last point is then the
input's end point itself, and every chord equals h to rounding.

Default N (decision): the input's own number of points, so a polyline that already has
equal links is returned unchanged (to rounding), and any other sample keeps its density.
"""

import numpy as np

from ..errors import ElasticaError
from ..inputs import chord_arclength, clean_points

#: relative spread of link lengths under which an input counts as equal-link already
EQUAL_LINK_RTOL = 1e-9
#: chords must equal h to this relative accuracy (the contract of this module)
CHORD_RTOL = 1e-12


def has_equal_links(points, rtol=EQUAL_LINK_RTOL):
    """True when consecutive distances of ``points`` agree to ``rtol`` relative."""
    d = np.hypot(*np.diff(np.asarray(points, dtype=float), axis=0).T)
    return bool(len(d) > 0 and d.max() - d.min() <= rtol * d.mean())


def _march(pts, s, h, count):
    """Up to ``count`` chord steps of length h; returns the points and the arc position of the last.

    The position is +inf-like (past the end) if the polyline ends inside a disc.
    """
    out = [pts[0]]
    seg, p, pos = 0, pts[0], 0.0
    n_seg = len(pts) - 1
    h2 = h * h
    for _ in range(count):
        j = seg
        # first vertex after p that is at least h away: the exit segment ends there
        while j < n_seg and np.dot(pts[j + 1] - p, pts[j + 1] - p) < h2:
            j += 1
        if j == n_seg:
            return np.array(out), s[-1] + h * (count - len(out) + 2)
        a, d = pts[j], pts[j + 1] - pts[j]
        w = a - p
        dd, wd, ww = np.dot(d, d), np.dot(w, d), np.dot(w, w) - h2
        # larger root of dd t² + 2 wd t + ww = 0 (ww <= 0 when a is inside the disc)
        disc = max(wd * wd - dd * ww, 0.0)
        root = np.sqrt(disc)
        t = (-wd + root) / dd if wd <= 0.0 else -ww / (wd + root)
        t = min(max(t, 0.0), 1.0)
        p = a + t * d
        seg = j
        pos = s[j] + t * (s[j + 1] - s[j])
        out.append(p)
    return np.array(out), pos


def resample_equal_chords(points, N=None):
    """N points on the polyline through ``points`` with equal chords, first and last on its ends.

    Returns ``(resampled (N, 2), h)``.  Raises :class:`ElasticaError` for bad input or when
    no chord length puts the last point on the end (a curve folding back within a chord).
    """
    pts = clean_points(points)
    if N is None:
        N = len(pts)
    if isinstance(N, bool) or not isinstance(N, (int, np.integer)) or N < 3:
        raise ElasticaError("the number of links' points N must be an integer >= 3, got %r" % (N,))
    N = int(N)
    s = chord_arclength(pts)
    L = float(s[-1])
    if N == len(pts) and has_equal_links(pts):
        return pts.copy(), L / (N - 1)
    steps = N - 1

    def gap(h):
        got, pos = _march(pts, s, h, steps)
        return pos - L, got

    hi = L / steps  # every chord advances at least h in arc length: gap >= 0
    lo = hi
    g_lo, _ = gap(lo)
    for _ in range(200):
        lo *= 0.5
        g_lo, _ = gap(lo)
        if g_lo < 0.0:
            break
    else:
        raise ElasticaError("could not place %d equal chords on the curve" % N)
    g_hi, _ = gap(hi)
    if g_hi == 0.0:
        h = hi
    else:
        # bisect down to adjacent floats, keeping gap(lo) < 0 <= gap(hi)
        while True:
            mid = 0.5 * (lo + hi)
            if mid <= lo or mid >= hi:
                break
            if gap(mid)[0] < 0.0:
                lo = mid
            else:
                hi = mid
        h = lo
    _, got = gap(h)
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
