"""Distances between an elastica chain and the input polyline, and input tangents.

Decisions (the paper measures L² distances only; a blade maker needs a
worst-case bound):

* The distance of a point to a piece is the distance to its nearest point
  γ(t), t ∈ [0, 1] (foot point found by dense sampling and Gauss–Newton
  steps, clamped to the segment).
* The *deviation* of a chain from the input is two-sided: the larger of the
  worst input point → chain distance and the worst chain point → input
  polyline distance (a Hausdorff distance on samples).  Measuring only the
  first would miss a piece that bulges away between input points.
* Input tangent angles and curvatures at a sample are taken from a local
  cubic least-squares fit in arc length over a window of neighbours
  (periodic for closed input), which is exact for cubics and accurate to
  O(h³) on smooth curves.
* A lower bound on the length of any curve within a distance of every
  sample (``least_length``, from the samples' convex hull): how
  ``max_length`` bounds pieces and spans before any fit (``bounds``,
  ``segmentation``).
"""

import numpy as np
from scipy.spatial import cKDTree

#: dense samples per piece used to start the foot-point search
DENSE = 257


def foot_points(piece, pts, iterations=4, t=None, extend=0.0):
    """Parameters t ∈ [0, 1] of the nearest points of ``piece`` to ``pts`` and the distances.

    Without a start ``t`` the search starts from the nearest of ``DENSE``
    samples of the piece.  ``extend`` > 0 lets t run over
    [−extend, 1 + extend]: the same elastica continued past its ends.
    """
    pts = np.asarray(pts, dtype=float)
    if t is None:
        grid = np.linspace(0.0, 1.0, DENSE)
        _, idx = cKDTree(piece.points(grid)).query(pts)
        t = grid[idx]
    t = np.asarray(t, dtype=float).copy()
    for _ in range(iterations):
        # Gauss-Newton on |γ(t) - x|²: t += (x - γ)·γ' / |γ'|²
        g = piece.points(t)
        v = piece.velocity(t)
        step = np.einsum("ij,ij->i", pts - g, v) / np.maximum(np.einsum("ij,ij->i", v, v), 1e-300)
        t = np.clip(t + step, -extend, 1.0 + extend)
    d = np.hypot(*(piece.points(t) - pts).T)
    return t, d


def assign_to_chain(pieces, pts, closed=False, extend=0.0):
    """For each point, the nearest piece, its foot parameter and distance.

    Candidates are the piece whose dense sample is nearest and its two
    neighbours (cyclically when ``closed``), so points near a join go to the
    piece that really is nearest.  With ``extend`` > 0 the pieces are
    compared as continued past their ends (see ``foot_points``): a sample
    near a join goes to the piece whose *elastica* passes nearest, so that
    a join sitting in the wrong place is pulled to where the data change
    from one elastica to the next.  The returned t is then clamped to
    [0, 1] and the distance is to the continued curve.
    """
    m = len(pieces)
    grid = np.linspace(0.0, 1.0, DENSE)
    dense = np.concatenate([p.points(grid) for p in pieces])
    owner = np.repeat(np.arange(m), DENSE)
    _, idx = cKDTree(dense).query(pts)
    first = owner[idx]
    best_piece = first.copy()
    best_t = np.zeros(len(pts))
    best_d = np.full(len(pts), np.inf)
    for shift in (0, -1, 1):
        cand = first + shift
        if closed:
            cand %= m
        for i in range(m):
            sel = np.flatnonzero(cand == i)
            if not len(sel):
                continue
            t, d = foot_points(pieces[i], pts[sel], extend=extend)
            t = np.clip(t, 0.0, 1.0)
            better = d < best_d[sel]
            best_d[sel[better]] = d[better]
            best_t[sel[better]] = t[better]
            best_piece[sel[better]] = i
    return best_piece, best_t, best_d


def polyline_distance(query, poly):
    """Distance of each ``query`` point to the polyline through ``poly``."""
    poly = np.asarray(poly, dtype=float)
    k = min(4, len(poly))
    _, near = cKDTree(poly).query(query, k=k)
    near = np.atleast_2d(near.T).T if k > 1 else near[:, None]
    best = np.full(len(query), np.inf)
    for col in range(near.shape[1]):
        v = near[:, col]
        for a in (v - 1, v):
            ok = (a >= 0) & (a + 1 < len(poly))
            a = np.clip(a, 0, len(poly) - 2)
            p, q = poly[a], poly[a + 1]
            e = q - p
            u = np.clip(np.einsum("ij,ij->i", query - p, e)
                        / np.maximum(np.einsum("ij,ij->i", e, e), 1e-300), 0.0, 1.0)
            d = np.hypot(*(p + u[:, None] * e - query).T)
            best = np.where(ok & (d < best), d, best)
    return best


def piece_to_input(piece, poly, samples=None):
    """Worst distance of ``piece`` (densely sampled) to the input polyline ``poly``."""
    n = samples or max(DENSE, 2 * len(poly))
    return float(np.max(polyline_distance(piece.points(np.linspace(0, 1, n)), poly)))


def local_frame(pts, s, i, closed=False, half=4, side=0):
    """Tangent angle and curvature of the sampled curve at sample ``i`` (local cubic fit).

    ``side`` = 0 centres the window on i; −1 / +1 use only samples before /
    after i (one-sided), which is what a piece ending / starting at i needs
    when the curvature jumps there (a G1 join of two elastica): a centred
    fit across the jump biases the tangent by O(h·Δκ).
    """
    n = len(pts)
    width = 2 * half
    offs = {0: np.arange(-half, half + 1), -1: np.arange(-width, 1), 1: np.arange(0, width + 1)}[side]
    if closed:
        # pts[-1] repeats pts[0]; work on the n-1 distinct points cyclically
        m = n - 1
        L = s[-1]
        j = (i + offs) % m
        sj = s[j] - s[i % m]
        sj = np.where(offs > 0, np.where(sj < 0, sj + L, sj), np.where(sj > 0, sj - L, sj))
        P = pts[j]
    else:
        idx = i + offs
        if idx[0] < 0:
            idx = idx - idx[0]
        if idx[-1] > n - 1:
            idx = idx - (idx[-1] - (n - 1))
        idx = idx[(idx >= 0) & (idx < n)]
        sj = s[idx] - s[i]
        P = pts[idx]
    deg = min(3, len(sj) - 1)
    scale = max(np.max(np.abs(sj)), 1e-300)
    V = np.vander(sj / scale, deg + 1, increasing=True)
    coef, *_ = np.linalg.lstsq(V, P, rcond=None)
    d1 = coef[1] / scale
    d2 = 2.0 * coef[2] / scale ** 2 if deg >= 2 else np.zeros(2)
    angle = float(np.arctan2(d1[1], d1[0]))
    kappa = float((d1[0] * d2[1] - d1[1] * d2[0]) / max(np.hypot(*d1) ** 3, 1e-300))
    return angle, kappa


def wrap_angle(a):
    """``a`` reduced to (-π, π]; used for tangent-angle differences."""
    return np.pi - np.mod(np.pi - a, 2.0 * np.pi)


def least_length(pts, dist, *, closed, gap=None):
    """A lower bound on the length of any curve that passes within ``dist`` of every point.

    The points' convex hull lies in the curve's hull widened by ``dist``, whose
    perimeter is the curve's hull's plus 2π·``dist``; a closed curve is at least
    as long as its hull's perimeter, an open one with ends a, b that minus
    |a − b| (closed by its chord it is).  ``gap`` bounds |a − b| (None: the
    points' diameter plus 2·``dist``).  0 for a degenerate hull.
    """
    pts = np.asarray(pts, dtype=float)
    try:
        from scipy.spatial import ConvexHull
        ring = pts[ConvexHull(pts).vertices]
    except Exception:  # noqa: BLE001 - collinear or too few points: no bound
        return 0.0
    bound = float(np.sum(np.hypot(*(np.roll(ring, -1, axis=0) - ring).T))) - 2.0 * np.pi * dist
    if not closed:
        if gap is None:
            gap = max(float(np.max(np.hypot(*(ring - p).T))) for p in ring) + 2.0 * dist
        bound -= gap
    return max(bound, 0.0)
