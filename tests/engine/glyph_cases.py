"""Glyph outlines and curves with known corners, for the corner tests and bench/glyph_bench.py.

A glyph's contours come from matplotlib's ``TextPath`` (DejaVu Sans): each
contour's line and Bézier segments are sampled densely, then resampled at
equal arc length; the corners are where two segments meet with a tangent
jump above ``JUMP`` (25°, measured on the Bézier control polygons, not on samples).
"""

import math

import numpy as np
from scipy.spatial import cKDTree

#: a tangent jump (radians) between two Bézier segments above this is a true corner: the
#: detector's threshold (the "1" of DejaVu Sans has an 11° jump under its flag, which a G1
#: chain bends round and the detector does not report)
JUMP = math.radians(25.0)


def _bezier(ctrl, t):
    """Points of the Bézier curve with control points ``ctrl`` at parameters ``t``."""
    n = len(ctrl) - 1
    out = np.zeros((len(t), 2))
    for k, p in enumerate(ctrl):
        out += math.comb(n, k) * (t ** k * (1 - t) ** (n - k))[:, None] * p
    return out


def glyph_contours(char, size=100.0, family="DejaVu Sans"):
    """Each closed contour of ``char`` as a list of Bézier control-point arrays."""
    from matplotlib.font_manager import FontProperties
    from matplotlib.path import Path
    from matplotlib.textpath import TextPath
    path = TextPath((0, 0), char, size=size, prop=FontProperties(family=family))
    contours, current, pen, start = [], [], None, None
    verts, codes = path.vertices, path.codes
    i = 0
    while i < len(codes):
        code = codes[i]
        if code == Path.MOVETO:
            if current:
                contours.append(current)
            current, pen, start = [], verts[i], verts[i]
            i += 1
            continue
        if code == Path.CLOSEPOLY:
            if np.hypot(*(pen - start)) > 1e-9:
                current.append(np.array([pen, start]))
            pen = start
            i += 1
            continue
        k = {Path.LINETO: 1, Path.CURVE3: 2, Path.CURVE4: 3}[code]
        ctrl = np.vstack([pen, verts[i:i + k]])
        if np.hypot(*(ctrl[-1] - ctrl[0])) > 1e-9 or k > 1:
            current.append(ctrl)
        pen = verts[i + k - 1]
        i += k
    if current:
        contours.append(current)
    return contours


def _direction(v):
    return math.atan2(v[1], v[0])


def _end_tangents(ctrl):
    """Tangent angles at the start and end of a Bézier (first / last distinct control legs)."""
    legs = np.diff(ctrl, axis=0)
    legs = legs[np.hypot(*legs.T) > 1e-12]
    return _direction(legs[0]), _direction(legs[-1])


def sample_contour(segments, n, dense=200):
    """(points, corner indices): ``n`` samples at equal arc length, closed (last = first)."""
    pts, joins = [], []
    for seg in segments:
        t = np.linspace(0.0, 1.0, dense if len(seg) > 2 else 2)[:-1]
        joins.append(sum(len(p) for p in pts))
        pts.append(_bezier(seg, t))
    poly = np.vstack(pts + [segments[0][:1]])
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(poly, axis=0).T))])
    per = s[-1]
    u = np.linspace(0.0, per, n)
    out = np.column_stack([np.interp(u, s, poly[:, 0]), np.interp(u, s, poly[:, 1])])
    out[-1] = out[0]
    corners = []
    for j, seg in enumerate(segments):
        before = _end_tangents(segments[j - 1])[1]
        after = _end_tangents(seg)[0]
        if abs(math.remainder(after - before, 2 * math.pi)) > JUMP:
            # the sample nearest to the join, in arc length
            k = int(round(s[joins[j]] / per * (n - 1))) % (n - 1)
            corners.append(k)
    return out, sorted(corners)


def glyph(char, n_per_mm=600 / 355.0, size=100.0):
    """[(points, corners)] for each contour of ``char``, about ``n_per_mm`` samples per unit."""
    out = []
    for segs in glyph_contours(char, size):
        poly_len = sum(float(np.hypot(*np.diff(_bezier(s, np.linspace(0, 1, 50)), axis=0).T).sum())
                       for s in segs)
        out.append(sample_contour(segs, max(int(round(poly_len * n_per_mm)), 40)))
    return out


def arcs_polygon(legs, n, noise=0.0, seed=0, closed=True):
    """Samples of a curve of straight / circular legs (length, curvature) turning ``turn``
    radians at its start: ``legs`` = [(length, curvature, corner_angle_after), ...].

    Returns (points, corner indices): ``n`` samples at equal arc length; a closed curve
    repeats its first point last.  The corner after the last leg of a closed curve is
    at index 0.  ``noise``: Gaussian σ normal-ish (isotropic) added to every sample.
    """
    per = sum(L for L, _, _ in legs)
    s = np.linspace(0.0, per, n)
    pts = np.zeros((n, 2))
    p, th, s0 = np.zeros(2), 0.0, 0.0
    corner_s = []
    for L, k, turn in legs:
        sel = (s >= s0 - 1e-12) & (s <= s0 + L + 1e-12)
        u = s[sel] - s0
        if abs(k) < 1e-12:
            pts[sel] = p + u[:, None] * np.array([math.cos(th), math.sin(th)])
            p = p + L * np.array([math.cos(th), math.sin(th)])
        else:
            c = p + np.array([-math.sin(th), math.cos(th)]) / k
            a = th - math.pi / 2 + k * u
            pts[sel] = c + np.column_stack([np.cos(a), np.sin(a)]) / k
            th_end = th + k * L
            p = c + np.array([math.cos(th_end - math.pi / 2), math.sin(th_end - math.pi / 2)]) / k
        th += k * L
        s0 += L
        if turn:
            corner_s.append(s0)
        th += turn
    h = per / (n - 1)
    corners = sorted({int(round(c / h)) % (n - 1 if closed else n) for c in corner_s
                      if closed or c < per - 1e-9})
    if noise:
        pts = pts + np.random.default_rng(seed).normal(0.0, noise, pts.shape)
    if closed:
        pts[-1] = pts[0]
    return pts, corners


def near(found, truth, n, slack):
    """Every true corner has one found within ``slack`` samples (cyclically over n), and
    nothing else is found."""
    if len(found) != len(truth):
        return False
    def gap(f, t):
        return min(abs(f - t), n - abs(f - t))
    return all(min(gap(f, t) for f in found) <= slack for t in truth) and \
        all(min(gap(f, t) for t in truth) <= slack for f in found)


def two_sided(res, pts):
    """Largest input → chain and chain → input-polyline distance, measured here."""
    from freecad_elastica.engine.discrete.fit import polyline_distances
    dense = np.vstack([np.asarray(p.points(np.linspace(0.0, 1.0, 2000))) for p in res.elastica])
    there = float(cKDTree(dense).query(pts)[0].max())
    back = float(polyline_distances(dense, pts).max())
    return max(there, back)
