"""How far the samples scatter about any smooth curve: a cheap check made before the search.

Decision: every piece the segmentation makes covers at least
``MIN_SPAN + 1`` consecutive samples (``segmentation.MIN_SPAN``), so each
sample lies in some window of ``WINDOW`` consecutive samples that one
smooth piece must pass within the tolerance of.  A window's *scatter* is
the rms distance of its samples from a least-squares circle (Pratt's fit,
a line when the window is straight) or cubic y(x) in its principal frame
(which follows an inflection), whichever is closer; a sample's is the
least over the windows that hold it, and the input's the median over
samples.  On a smooth curve, or a polyline whose edges hold a window each
(a G0 zigzag sampled at its corners), that is the local model's error, far
below any tolerance; on noise of deviation σ it is a part of σ (0.1-0.3 σ
measured).  Samples within the tolerance of a smooth curve that such a
model follows over a window leave an rms below the tolerance, so a median
above it means the samples are that far off any smooth piece: the search
is refused before it starts (``check``).  Sparse samples of a smooth curve
can still be far from a window's circle and cubic, so the refusal also
needs the second signature of noise: the polyline's turn changes sign at
more than ``NOISY_TURNS`` of its samples (a smooth curve only at its
inflections).  ``piece_estimate`` counts pieces the same models would need
(a report, not a refusal: an elastica follows longer spans than they do).
"""

import numpy as np

from ..errors import ElasticaError
from .segmentation import MIN_SPAN

#: samples per window: the fewest any piece of the segmentation covers
WINDOW = MIN_SPAN + 1
#: part of the interior samples at which the turn must change sign to count as noise
NOISY_TURNS = 1.0 / 3.0


def _windows(pts, closed):
    """(windows, index): the (m, WINDOW, 2) windows of consecutive samples and their indices."""
    n = len(pts)
    starts = np.arange(n) if closed else np.arange(n - WINDOW + 1)
    index = (starts[:, None] + np.arange(WINDOW)[None, :]) % n
    return pts[index], index


def _circle_residuals(win):
    """Distances of each window's samples from its Pratt circle (or line)."""
    c = win - win.mean(axis=1, keepdims=True)
    scale = np.maximum(np.sqrt(np.mean(np.sum(c * c, axis=2), axis=1)), 1e-300)
    c = c / scale[:, None, None]
    x, y = c[..., 0], c[..., 1]
    z = np.stack([x * x + y * y, x, y, np.ones_like(x)], axis=2)
    M = np.einsum("wki,wkj->wij", z, z)
    # Pratt: minimize a·Ma subject to a·Ba = D² + E² − 4AF = 1
    B_inv = np.linalg.inv(np.array([[0, 0, 0, -2], [0, 1, 0, 0], [0, 0, 1, 0], [-2, 0, 0, 0]],
                                   dtype=float))
    vals, vecs = np.linalg.eig(B_inv @ M)
    vals, vecs = vals.real, vecs.real
    norm = np.einsum("wiv,ij,wjv->wv", vecs, np.linalg.inv(B_inv), vecs)
    # the smallest non-negative eigenvalue whose vector can be normalized (a·Ba > 0)
    ok = norm > 0
    pick = np.argmin(np.where(ok & (vals > -1e-9), vals, np.inf), axis=1)
    a = vecs[np.arange(len(win)), :, pick] / np.sqrt(np.maximum(
        norm[np.arange(len(win)), pick], 1e-300))[:, None]
    A, D, E, F = (a[:, k, None] for k in range(4))
    f = A * (x * x + y * y) + D * x + E * y + F
    # geometric distance from the algebraic value, for circles and lines alike (Chernov)
    d = 2.0 * np.abs(f) / (1.0 + np.sqrt(np.maximum(1.0 + 4.0 * A * f, 0.0)))
    return d * scale[:, None]


def _cubic_residuals(win):
    """Distances (along the normal) of each window's samples from a cubic in its principal frame."""
    c = win - win.mean(axis=1, keepdims=True)
    _, _, vt = np.linalg.svd(c, full_matrices=False)
    u = np.einsum("wki,wi->wk", c, vt[:, 0, :])
    v = np.einsum("wki,wi->wk", c, vt[:, 1, :])
    span = np.maximum(np.max(np.abs(u), axis=1, keepdims=True), 1e-300)
    t = u / span
    V = np.stack([np.ones_like(t), t, t * t, t ** 3], axis=2)
    G = np.einsum("wki,wkj->wij", V, V) + 1e-12 * np.eye(4)
    rhs = np.einsum("wki,wk->wi", V, v)
    coef = np.linalg.solve(G, rhs[..., None])[..., 0]
    return np.abs(v - np.einsum("wki,wi->wk", V, coef))


def estimate(pts, closed):
    """The scatter of the samples (input units), see the module docstring; 0 for too few."""
    pts = np.asarray(pts, dtype=float)
    if closed and len(pts) > 1 and np.allclose(pts[0], pts[-1]):
        pts = pts[:-1]
    n = len(pts)
    if n < WINDOW + 1:
        return 0.0
    win, index = _windows(pts, closed)
    with np.errstate(all="ignore"):
        rms = np.minimum(np.sqrt(np.mean(_circle_residuals(win) ** 2, axis=1)),
                         np.sqrt(np.mean(_cubic_residuals(win) ** 2, axis=1)))
    rms = np.where(np.isfinite(rms), rms, 0.0)
    best = np.full(n, np.inf)
    np.minimum.at(best, index.ravel(), np.repeat(rms, WINDOW))
    return float(np.median(best))


def turn_changes(pts, closed):
    """Part of the interior samples at which the polyline's turn changes sign."""
    pts = np.asarray(pts, dtype=float)
    if closed and len(pts) > 1 and np.allclose(pts[0], pts[-1]):
        pts = np.vstack([pts[-2:-1], pts])
    d = np.diff(pts, axis=0)
    cross = d[:-1, 0] * d[1:, 1] - d[:-1, 1] * d[1:, 0]
    sign = np.sign(cross[np.abs(cross) > 1e-12 * np.max(np.abs(cross), initial=0.0)])
    if len(sign) < 3:
        return 0.0
    return float(np.count_nonzero(sign[1:] != sign[:-1])) / (len(sign) - 1)


def check(pts, tolerance, closed):
    """Refuse (ElasticaError) input whose samples scatter more than ``tolerance``."""
    spread = estimate(pts, closed)
    if spread <= tolerance:
        return spread
    changes = turn_changes(pts, closed)
    if changes <= NOISY_TURNS:
        return spread
    raise ElasticaError(
        "tolerance %g is below the scatter of the samples (about %.3g: the median over samples "
        "of the least rms distance of %d consecutive samples holding one from a circle or cubic "
        "through them; the turn changes sign at %.0f %% of the samples): they are further than "
        "the tolerance from any smooth piece of %d samples, the fewest a piece covers; raise "
        "tolerance or smooth the input" % (tolerance, spread, WINDOW, 100 * changes, WINDOW))


def _passes(pts, tol):
    """Whether a circle or a cubic (principal frame) passes within ``tol`` of every sample."""
    win = pts[None]
    with np.errstate(all="ignore"):
        worst = min(float(np.max(_circle_residuals(win))), float(np.max(_cubic_residuals(win))))
    return not (worst > tol)


def piece_estimate(pts, tol, closed):
    """Pieces of a greedy cover of ``pts`` by spans a circle or a cubic follows within ``tol``.

    Each span covers at least ``WINDOW`` samples, as a piece does; a span
    that no local model follows at that size counts as one piece.  (A
    closed curve is covered from its first sample as if open.)
    """
    pts = np.asarray(pts, dtype=float)
    last = len(pts) - 1
    count, i = 0, 0
    while i < last:
        lo = min(i + WINDOW - 1, last)
        if lo == last or not _passes(pts[i:lo + 1], tol):
            count, i = count + 1, lo
            continue
        a, step, bad = lo, WINDOW, last + 1
        while a + 1 < bad:               # gallop, then bisect, on the end index
            b = min(a + step, bad - 1)
            if not _passes(pts[i:b + 1], tol):
                bad = b
                break
            a, step = b, 2 * step
        while bad - a > 1:
            mid = (a + bad) // 2
            if _passes(pts[i:mid + 1], tol):
                a = mid
            else:
                bad = mid
        count, i = count + 1, a
    return count
