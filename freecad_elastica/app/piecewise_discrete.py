"""Discrete pieces of a piecewise fit (``model="discrete"``) written as B-splines.

The engine (``engine.piecewise.discrete_chain``) returns one discrete
elastica of Graiff Zurita & Kajiwara per piece: ``seg.points`` are its N
vertices γ₀ … γ_{N−1}, ``seg.elastica`` the seven parameters (3.21), and
neighbouring pieces share their join vertex (to rounding).  The exact form
of a piece is that polyline; as in the single mode
(``geometry_out.fitted_bspline``) it is written as the cubic B-spline
interpolating its vertices, chord-length parameters on [0, 1], and the
deviation reported is the B-spline's largest distance from the polyline
(the spline tolerance option does not apply: the interpolant is not refined).

Decisions:

* **Join vertex.**  Both neighbours use the later piece's first vertex, so
  the two B-splines meet exactly (the engine's gap is ~1e-14 mm).
* **Join tangent (G1).**  The engine holds the *vertex* tangent θ of
  (3.20) at every piece end (``fit_discrete(fix_tangents=True)``), not the
  end link's direction ψ₀ = (θ₀ + θ₁)/2 (3.2).  ``seg.elastica.theta(N)``
  gives these θ exactly as the fit held them, so nothing is recomputed:
  at a join both B-splines get the unit mean of θ_{N−1}(left) and
  θ₀(right) (they agree to ~1e-10 rad, the engine's ``angle_difference``),
  and the open chain's ends get their own θ.  θ at an inner vertex is the
  potential between the two links there, the tangent a smooth curve through
  the vertices has; imposing it at the ends keeps the pieces alike.
  G0 imposes no tangent (free cubic interpolation, as the single mode).
* **Tangent length.**  With chord-length parameters on [0, 1] the
  interpolant's speed is about the polyline length, so the imposed
  derivative is direction × length (Scale off: the tangents are taken as
  given, and the end directions are exact).
* **Deviation** (mm): an upper bound of the B-spline's largest distance
  from the polyline, at most ``DEVIATION_SLACK`` above it.  The distance
  f(u) to the polyline (exact foot points on every link) is 1-Lipschitz in
  arc length, so on [a, b] it stays below (f(a) + f(b) + s(a, b))/2, s the
  arc length between (OpenCascade's).  Starting from ``SAMPLES_PER_LINK``
  samples per link, intervals whose bound exceeds the best sample by more
  than the slack are halved until none is left; the largest bound found is
  reported (branch and bound), never a bare sampled maximum.
"""

import math

import numpy as np
import FreeCAD as App
import Part

from . import geometry_out

#: B-spline samples per link to start the deviation bound from, and its slack (mm)
SAMPLES_PER_LINK = 32
DEVIATION_SLACK = 1e-6
#: halvings of the deviation's intervals at most (32 samples per link, 1 m long links: 2^-40 m)
MAX_HALVINGS = 40


def is_discrete(result):
    """True for the engine's chain of discrete elastica."""
    return getattr(result, "model", "continuous") == "discrete"


def vertices(segment):
    """The N vertices (N, 2) of a discrete piece."""
    return np.asarray(segment.points, dtype=float)


def vertex_tangents(segment):
    """(θ₀, θ_{N−1}) of (3.20): the vertex tangents the engine held at the piece's ends."""
    theta = np.asarray(segment.elastica.theta(len(segment.points)), dtype=float)
    return float(theta[0]), float(theta[-1])


def polyline_length(points):
    return float(np.hypot(*np.diff(points, axis=0).T).sum())


def _unit(angle):
    return np.array([math.cos(angle), math.sin(angle)])


def _mean_direction(a, b):
    d = _unit(a) + _unit(b)
    n = float(np.hypot(*d))
    return d / n if n > 1e-12 else _unit(b)


def join_frames(segments, closed, continuity):
    """Per piece [start vertex, start direction, end vertex, end direction].

    Directions are None for G0.  At a join both pieces get the later
    piece's first vertex and (G1) the mean of the two vertex tangents.
    """
    m = len(segments)
    frames = []
    for seg in segments:
        g = vertices(seg)
        t0, t1 = vertex_tangents(seg)
        tangent = continuity != "G0"
        frames.append([g[0], _unit(t0) if tangent else None,
                       g[-1], _unit(t1) if tangent else None])
    for i in range(m if closed else m - 1):
        j = (i + 1) % m
        frames[i][2] = frames[j][0]
        if continuity != "G0":
            d = _mean_direction(vertex_tangents(segments[i])[1], vertex_tangents(segments[j])[0])
            frames[i][3] = d
            frames[j][1] = d
    return frames


def _vec(p):
    return App.Vector(float(p[0]), float(p[1]), 0.0)


def piece_bspline(points, frame):
    """(cubic B-spline on [0, 1] through ``points``, its deviation from their polyline).

    The ends are the frame's vertices; the end directions the frame's (if any).
    """
    p0, d0, p1, d1 = frame
    pts = np.array(points, dtype=float)
    pts[0], pts[-1] = p0, p1
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(pts, axis=0).T))])
    length = float(s[-1])
    curve = Part.BSplineCurve()
    kw = {}
    if d0 is not None:
        kw = dict(InitialTangent=_vec(d0 * length), FinalTangent=_vec(d1 * length), Scale=False)
    curve.interpolate(Points=[_vec(p) for p in pts], Parameters=[float(u) for u in s / length],
                      **kw)
    return curve, polyline_deviation(curve, pts, s / length)


def _distances(curve, u, points):
    vals = np.array([tuple(curve.value(float(x)))[:2] for x in u]).reshape(-1, 2)
    return geometry_out.points_to_polyline(vals, points)


def polyline_deviation(curve, points, knots):
    """Upper bound (within DEVIATION_SLACK) of the distance of ``curve`` from the
    polyline ``points``; ``knots`` are the curve parameters of the vertices."""
    n = SAMPLES_PER_LINK
    u = np.concatenate([np.linspace(a, b, n, endpoint=False) for a, b in
                        zip(knots[:-1], knots[1:])] + [knots[-1:]])
    f = _distances(curve, u, points)
    lo, hi, flo, fhi = u[:-1], u[1:], f[:-1], f[1:]
    best, bound = float(f.max()), float(f.max())
    for _ in range(MAX_HALVINGS):
        arc = np.array([curve.length(float(a), float(b)) for a, b in zip(lo, hi)])
        top = 0.5 * (flo + fhi + arc)
        open_ = top > best + DEVIATION_SLACK
        if (~open_).any():
            bound = max(bound, float(top[~open_].max()))
        if not open_.any():
            return max(bound, best)
        lo, hi, flo, fhi = lo[open_], hi[open_], flo[open_], fhi[open_]
        mid = 0.5 * (lo + hi)
        fm = _distances(curve, mid, points)
        best = max(best, float(fm.max()))
        lo, hi = np.concatenate([lo, mid]), np.concatenate([mid, hi])
        flo, fhi = np.concatenate([flo, fm]), np.concatenate([fm, fhi])
    # not settled (cannot happen for a smooth curve): the bound still holds
    arc = np.array([curve.length(float(a), float(b)) for a, b in zip(lo, hi)])
    return max(bound, best, float((0.5 * (flo + fhi + arc)).max()))


def piece_data(segment):
    """A discrete piece as JSON-ready data: its parameters, N and its vertices."""
    d = segment.elastica.to_dict()
    d["N"] = len(segment.points)
    d["vertices"] = vertices(segment).tolist()
    return d


class StoredDiscreteSegment:
    """A discrete piece rebuilt from :func:`piece_data` (a reopened document)."""

    def __init__(self, data):
        from ..engine.discrete import DiscreteElastica
        self.elastica = DiscreteElastica.from_dict(data)
        self.points = np.asarray(data["vertices"], dtype=float).reshape(-1, 2)
        if len(self.points) != int(data["N"]):
            raise ValueError("stored discrete piece: %d vertices for N = %d"
                             % (len(self.points), int(data["N"])))
