"""Corners (tangent discontinuities) of a sampled curve.

Criterion: at each sample, least-squares lines are fitted to the samples
within arc length ``w`` before it and within ``w`` after it (the sample
itself in both); its *turn* θ_w is the angle between the two one-sided
directions.  The window is ``w = max(WINDOW_SAMPLES·h, WINDOW_NOISE·σ)``
with the spacing h and the normal noise σ of :mod:`..noise_level`, so that
it spans several samples and lies well above the noise scale (each line's
direction is then good to a few degrees), and it is measured in arc length,
not in samples.  A smooth curve of curvature κ turns θ_w ≈ κ·w, in
proportion to the window; a corner of angle α keeps θ_w ≈ α as w → 0.  So a
sample is a corner candidate when θ_w and θ_2w both reach ``ANGLE`` (25°),
so does the turn extrapolated to a zero window, 2·θ_w − θ_2w, and doubling
the window adds less than ``GROWTH`` − 1 (30 %) to the turn (a bend's
doubles, a corner's barely moves); of the
candidates within ``w`` of each other only the one whose two lines fit best
(the least residual) is kept, so one corner gives one index.  A smooth
bend, however tight, whose turning is spread over more than about one
window (a right-angle bend of radius r ≳ 1.1·w clean, r ≳ 2·w with noise of
0.2 spacings) is *not* a corner; a bend that turns more than 25° within
about one window (r ≲ 0.85·w) is not resolved by the samples and *is*
reported as a corner (denser or less noisy samples shrink w and resolve it).  Corners
within ``2w`` of an open curve's ends, and the second of two corners less
than ``w`` apart, are not reported: the windows must lie on the curve and on one side of the corner.
"""

import math

import numpy as np

from ..noise_level import noise_level

#: the smallest turn (radians) counted as a corner
ANGLE = math.radians(25.0)
#: θ_2w / θ_w below this: the turn does not grow with the window as a bend's would
GROWTH = 1.3
#: the window spans at least this many sample spacings ...
WINDOW_SAMPLES = 6.0
#: ... and at least this many times the normal noise σ
WINDOW_NOISE = 30.0


def window(arr):
    """The detection window w (input units) of the ordered samples ``arr``."""
    level = noise_level(arr)
    steps = np.hypot(*np.diff(arr, axis=0).T)
    h = level.spacing if level.spacing > 0 else float(np.median(steps))
    return max(WINDOW_SAMPLES * h, WINDOW_NOISE * level.sigma)


#: window samples gathered at once (bounds the memory of the line fits)
CHUNK = 1 << 21


def _lines(xy, lo, hi, origin):
    """Angles of the least-squares lines through samples lo_i..hi_i (inclusive), oriented
    lo → hi, and their residuals (sums of squared distances).  Coordinates are taken
    relative to sample ``origin_i``, so that no precision is lost to the curve's size."""
    count = hi - lo + 1
    m = int(count.max())
    angle, rest = np.empty(len(lo)), np.empty(len(lo))
    step = max(CHUNK // m, 1)
    for a in range(0, len(lo), step):
        sl = slice(a, a + step)
        idx = lo[sl, None] + np.arange(m)[None, :]
        mask = idx <= hi[sl, None]
        d = xy[np.minimum(idx, len(xy) - 1)] - xy[origin[sl], None, :]
        d = np.where(mask[:, :, None], d, 0.0)
        n = count[sl]
        mean = d.sum(axis=1) / n[:, None]
        c = np.where(mask[:, :, None], d - mean[:, None, :], 0.0)
        cxx = np.sum(c[:, :, 0] ** 2, axis=1)
        cyy = np.sum(c[:, :, 1] ** 2, axis=1)
        cxy = np.sum(c[:, :, 0] * c[:, :, 1], axis=1)
        th = 0.5 * np.arctan2(2.0 * cxy, cxx - cyy)
        chord = xy[hi[sl]] - xy[lo[sl]]
        flip = np.cos(th) * chord[:, 0] + np.sin(th) * chord[:, 1] < 0
        angle[sl] = np.where(flip, th + math.pi, th)
        rest[sl] = np.maximum(0.5 * (cxx + cyy) - np.hypot(0.5 * (cxx - cyy), cxy), 0.0)
    return angle, rest


def _turns(xy, s, centre, w):
    """θ_w at the samples ``centre`` (unsigned, radians), the two lines' residual and whether
    both windows fit."""
    lo = np.searchsorted(s, s[centre] - w, side="left")
    hi = np.searchsorted(s, s[centre] + w, side="right") - 1
    ok = (s[centre] - s[0] >= w) & (s[-1] - s[centre] >= w)
    lo = np.minimum(lo, centre - 2)     # at least three samples a side
    hi = np.maximum(hi, centre + 2)
    ok &= (lo >= 0) & (hi < len(s))
    lo, hi = np.clip(lo, 0, len(s) - 1), np.clip(hi, 0, len(s) - 1)
    before, r0 = _lines(xy, lo, centre, centre)
    after, r1 = _lines(xy, centre, hi, centre)
    d = np.angle(np.exp(1j * (after - before)))
    return np.abs(d), r0 + r1, ok


def turn_profile(arr, closed, w=None):
    """(θ_w, θ_2w, residual_w, w) at every sample of ``arr`` (NaN where a window leaves an
    open curve); residual_w: the sum of squared distances of the samples to their two lines."""
    arr = np.asarray(arr, dtype=float)
    if closed:
        body = arr[:-1] if np.all(arr[-1] == arr[0]) else arr
    else:
        body = arr
    n = len(body)
    w = window(arr) if w is None else float(w)
    if closed:
        # periodic: three laps, the middle one measured
        steps = np.hypot(*np.diff(np.vstack([body, body[:1]]), axis=0).T)
        per = float(steps.sum())
        if 4.0 * w >= per:
            return np.zeros(n), np.zeros(n), np.zeros(n), w
        xy = np.vstack([body, body, body])
        s = np.concatenate([[0.0], np.cumsum(np.tile(steps, 3))[:-1]])
        centre = np.arange(n, 2 * n)
    else:
        xy = body
        s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(body, axis=0).T))])
        centre = np.arange(n)
    t1, res, ok1 = _turns(xy, s, centre, w)
    t2, _, ok2 = _turns(xy, s, centre, 2.0 * w)
    ok = ok1 & ok2
    return np.where(ok, t1, np.nan), np.where(ok, t2, np.nan), res, w


def detect(arr, closed, w=None):
    """Sorted sample indices of the corners of ``arr`` (see the module docstring).

    ``arr``: cleaned (n, 2) samples; a closed curve may repeat its first point last
    (index n − 1 is then never reported: it is the corner at 0).
    """
    arr = np.asarray(arr, dtype=float)
    t1, t2, res, w = turn_profile(arr, closed, w)
    n = len(t1)
    if n < 7:
        return []
    with np.errstate(invalid="ignore"):
        cand = (t1 >= ANGLE) & (t2 >= ANGLE) & (2.0 * t1 - t2 >= ANGLE) & (t2 <= GROWTH * t1)
    if not cand.any():
        return []
    body = arr[:n]
    steps = np.hypot(*np.diff(np.vstack([body, body[:1]]) if closed else body, axis=0).T)
    s = np.concatenate([[0.0], np.cumsum(steps)])
    per = float(s[-1]) if closed else math.inf
    # a corner's sample is where both one-sided lines fit best: a window straddling the
    # corner bends, and near an acute corner the turn of such windows exceeds the corner's
    kept = []
    for i in np.flatnonzero(cand)[np.argsort(res[cand], kind="stable")]:
        gap = [min(abs(s[i] - s[j]), per - abs(s[i] - s[j])) for j in kept]
        if all(g > w for g in gap):
            kept.append(int(i))
    return sorted(kept)


#: samples on each side of a corner whose line gives its vertex
VERTEX_SAMPLES = 4


def vertex(arr, i, closed):
    """(point, side) of the corner at sample ``i``: where the lines through the
    ``VERTEX_SAMPLES`` samples before and after it meet, and the side (−1 before, +1
    after) whose line sample i lies nearer.  Equal arc-length samples rarely fall on a
    corner: the vertex is the corner itself, so that neither span has to turn round
    the bit of the other edge that its end sample would hold.  None when the lines
    do not meet within a sample step of sample i (noise, a curved side): keep the sample.
    """
    body = arr[:-1] if closed else arr
    n, k = len(body), VERTEX_SAMPLES
    if not closed and (i - k < 0 or i + k >= n):
        return None
    take = lambda idx: body[np.asarray(idx) % n]  # noqa: E731 - a periodic gather
    before, after = take(range(i - k, i)), take(range(i + 1, i + k + 1))
    p = body[i]
    lines = []
    for pts in (before, after):
        c = pts.mean(axis=0)
        _, _, vt = np.linalg.svd(pts - c)
        lines.append((c, vt[0]))
    (c0, d0), (c1, d1) = lines
    det = d0[0] * (-d1[1]) - d0[1] * (-d1[0])
    if abs(det) < math.sin(ANGLE / 2):
        return None
    rhs = c1 - c0
    u = (rhs[0] * (-d1[1]) - rhs[1] * (-d1[0])) / det
    v_pt = c0 + u * d0
    step = max(float(np.hypot(*(p - take(i - 1)))), float(np.hypot(*(take(i + 1) - p))))
    if not float(np.hypot(*(v_pt - p))) <= step:
        return None
    off = [abs(float((p - c)[0] * d[1] - (p - c)[1] * d[0])) for c, d in lines]
    return v_pt, (-1 if off[0] <= off[1] else 1)

