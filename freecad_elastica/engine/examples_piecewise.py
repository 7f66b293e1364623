"""Test curves for the piecewise fit: a known G1 chain, a Fig. 10-like curve, a closed curve.

* ``three_elastica_chain()`` — three elastica with different k and scale
  joined with shared points and tangents (G1) but jumps in curvature, so
  no single elastica covers two of them: a fit must find exactly three
  pieces and the joins.
* ``fig10_points()`` — a long wavy open curve with varying curvature and
  two inflections, like Brander et al.'s Fig. 10 (which prints no formula).
* ``closed_points()`` — a smooth closed, non-symmetric, non-convex loop.
* ``stadium_points()``, ``rounded_box_points()`` — closed loops of straights
  and circular arcs (G1, curvature jumps), the stadium unevenly sampled;
  ``track_points()`` — a stadium whose two arcs have different radii;
  ``circle_points()`` — a circle.  Their exact answers are lines and arcs
  (the k = 0 and k = ∞ members of the family).

Lengths are in mm; samples are uniform in the curve's own parameter, not
in arc length.
"""

import math

import numpy as np

#: (k, s0, ℓ, S) of the three pieces; φ and (x0, y0) follow from G1 joining
CHAIN_SHAPES = ((0.7, 0.3, 1.6, 40.0), (1.3, 0.2, 0.9, 60.0), (0.5, -0.5, 1.5, 50.0))


def three_elastica_chain(shapes=CHAIN_SHAPES, elastica_class=None):
    """The list of three Elastica joined G1, the first starting at the origin along +x."""
    if elastica_class is None:
        from .continuous.elastica import Elastica as elastica_class
    chain = []
    end, angle = np.zeros(2), 0.0
    for k, s0, ell, S in shapes:
        base = elastica_class(k, s0, ell, S, 0.0, 0.0, 0.0)
        phi = angle - float(base.tangent_angle(0.0)[0])
        turned = elastica_class(k, s0, ell, S, phi, 0.0, 0.0)
        x0, y0 = end - np.asarray(turned.points(np.array([0.0])))[0]
        piece = elastica_class(k, s0, ell, S, phi, x0, y0)
        chain.append(piece)
        end = np.asarray(piece.points(np.array([1.0])))[0]
        angle = float(piece.tangent_angle(1.0)[0])
    return chain


def chain_points(chain, n_per_piece=200):
    """Samples of a chain, joins not repeated, uniform in each piece's t."""
    parts = []
    for i, piece in enumerate(chain):
        t = np.linspace(0.0, 1.0, n_per_piece)
        parts.append(np.asarray(piece.points(t if i == 0 else t[1:])))
    return np.concatenate(parts)


def bumped(pts, where, height, width=0.06):
    """``pts`` moved along their normals by a Gaussian bump of ``height``·L centred at
    arc-length fraction ``where`` (what dragging one pole of a spline does, roughly)."""
    pts = np.asarray(pts, dtype=float)
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(pts, axis=0).T))])
    d = np.gradient(pts, axis=0)
    normal = np.column_stack([-d[:, 1], d[:, 0]]) / np.hypot(*d.T)[:, None]
    w = np.exp(-0.5 * ((s / s[-1] - where) / width) ** 2)
    return pts + height * s[-1] * w[:, None] * normal


def fig10_points(n=400):
    """A wavy open curve of length ≈ 330 mm with two inflections (Fig. 10-like)."""
    u = np.linspace(0.0, 1.0, int(n))
    x = 200.0 * u + 18.0 * np.sin(2.0 * math.pi * u)
    y = 45.0 * np.sin(1.7 * math.pi * u) * (1.0 - 0.35 * u) + 12.0 * u ** 2
    return np.column_stack([x, y])


def closed_points(n=400):
    """A closed loop r(θ) = 50(1 + 0.22 cos 2θ + 0.07 cos 3θ + 0.05 sin θ); last point = first."""
    th = np.linspace(0.0, 2.0 * math.pi, int(n))
    r = 50.0 * (1.0 + 0.22 * np.cos(2 * th) + 0.07 * np.cos(3 * th) + 0.05 * np.sin(th))
    pts = np.column_stack([r * np.cos(th), r * np.sin(th)])
    pts[-1] = pts[0]
    return pts


def stadium_points(n=400, straight=100.0, radius=30.0, seed=5):
    """A closed stadium: two straights of ``straight`` mm joined by semicircles of ``radius``.

    Uneven sampling: the perimeter parameter is jittered (fixed ``seed``) so
    the samples are not evenly spaced.  Last point = first.  Exact answer:
    two lines and two half circles (curvature 0 and 1/radius), G1 but not G2.
    """
    n = int(n)
    per = 2.0 * straight + 2.0 * math.pi * radius
    rng = np.random.default_rng(seed)
    u = np.linspace(0.0, 1.0, n)
    u[1:-1] += rng.uniform(-0.4, 0.4, n - 2) / (n - 1)
    s = per * u
    pts = np.empty((n, 2))
    half = straight / 2.0
    arc = math.pi * radius
    for i, si in enumerate(s % per):
        if si < straight:                       # bottom straight, left to right
            pts[i] = (-half + si, -radius)
        elif si < straight + arc:               # right semicircle, counter-clockwise
            a = (si - straight) / radius - 0.5 * math.pi
            pts[i] = (half + radius * math.cos(a), radius * math.sin(a))
        elif si < 2 * straight + arc:           # top straight, right to left
            pts[i] = (half - (si - straight - arc), radius)
        else:                                   # left semicircle
            a = (si - 2 * straight - arc) / radius + 0.5 * math.pi
            pts[i] = (-half + radius * math.cos(a), radius * math.sin(a))
    pts[-1] = pts[0]
    return pts


def track_points(n=400, distance=100.0, radii=(30.0, 18.0), seed=5):
    """A closed track: arcs of two radii round centres ``distance`` apart, on their outer tangents.

    Centres (∓distance/2, 0); the straights touch both circles, tilted by β with
    sin β = (r₁ − r₂)/distance.  Counter-clockwise from the bottom straight's start:
    bottom straight, the r₂ arc (turning π − 2β), top straight, the r₁ arc (π + 2β).
    Sampled with a jittered perimeter parameter (``seed``) as ``stadium_points``;
    last point = first.  Curvature jumps 0 ↔ 1/r₂ and 0 ↔ 1/r₁ at four points.
    """
    r1, r2 = (float(r) for r in radii)
    a = 0.5 * float(distance)
    beta = math.asin((r1 - r2) / (2.0 * a))
    c1, c2 = np.array([-a, 0.0]), np.array([a, 0.0])
    straight = math.sqrt((2.0 * a) ** 2 - (r1 - r2) ** 2)
    a_bottom = -(0.5 * math.pi - beta)           # touching angle of the bottom straight
    legs = (straight, r2 * (math.pi - 2.0 * beta), straight, r1 * (math.pi + 2.0 * beta))
    per = sum(legs)
    start = c1 + r1 * np.array([math.cos(a_bottom), math.sin(a_bottom)])
    top2 = c2 + r2 * np.array([math.cos(-a_bottom), math.sin(-a_bottom)])
    along = np.array([math.cos(beta), math.sin(beta)])   # bottom straight's direction
    n = int(n)
    rng = np.random.default_rng(seed)
    u = np.linspace(0.0, 1.0, n)
    u[1:-1] += rng.uniform(-0.4, 0.4, n - 2) / (n - 1)
    pts = np.empty((n, 2))
    for i, si in enumerate((per * u) % per):
        if si < legs[0]:
            pts[i] = start + si * along
        elif si < legs[0] + legs[1]:
            ang = a_bottom + (si - legs[0]) / r2
            pts[i] = c2 + r2 * np.array([math.cos(ang), math.sin(ang)])
        elif si < legs[0] + legs[1] + legs[2]:
            pts[i] = top2 - (si - legs[0] - legs[1]) * np.array([along[0], -along[1]])
        else:
            ang = -a_bottom + (si - legs[0] - legs[1] - legs[2]) / r1
            pts[i] = c1 + r1 * np.array([math.cos(ang), math.sin(ang)])
    pts[-1] = pts[0]
    return pts


def circle_points(n=300, radius=40.0):
    """A closed circle of ``radius`` (exact answer: circular arcs); last point = first."""
    th = np.linspace(0.0, 2.0 * math.pi, int(n))
    pts = np.column_stack([radius * np.cos(th), radius * np.sin(th)])
    pts[-1] = pts[0]
    return pts



def rounded_box_points(n=300, width=120.0, height=60.0, radius=15.0):
    """A closed rounded rectangle (four straights, four quarter circles of ``radius``).

    G1 everywhere, curvature jumps between 0 and 1/radius at eight points;
    samples even in arc length, starting in the middle of the bottom edge;
    last point = first.
    """
    a, b = width / 2.0 - radius, height / 2.0 - radius
    per = 4.0 * (a + b) + 2.0 * math.pi * radius
    s = np.linspace(0.0, per, int(n)) + a  # start mid-bottom
    pts = np.array([_box_point(si, a, b, radius) for si in s % per])
    pts[-1] = pts[0]
    return pts


def _box_point(s, a, b, r):
    """Point at arc length ``s`` on the rounded box, from (−a, −b − r) counter-clockwise."""
    q = 0.5 * math.pi * r
    legs = ((2 * a, (-a, -b - r), (1.0, 0.0)), (q, (a, -b), -0.5 * math.pi),
            (2 * b, (a + r, -b), (0.0, 1.0)), (q, (a, b), 0.0),
            (2 * a, (a, b + r), (-1.0, 0.0)), (q, (-a, b), 0.5 * math.pi),
            (2 * b, (-a - r, b), (0.0, -1.0)), (q, (-a, -b), math.pi))
    for length, p, d in legs:
        if s <= length:
            if isinstance(d, tuple):  # straight from p along d
                return (p[0] + s * d[0], p[1] + s * d[1])
            ang = d + s / r  # quarter circle about centre p from angle d
            return (p[0] + r * math.cos(ang), p[1] + r * math.sin(ang))
        s -= length
    return (-a, -b - r)
