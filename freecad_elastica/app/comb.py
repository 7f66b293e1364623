"""Curvature combs: teeth of length proportional to curvature, normal to the curve.

As in other FreeCAD curve tools, the teeth stand on the convex side (away from
the centre of curvature) and their tips are joined by the comb's outline.
Everything is in plane coordinates (mm); the caller maps it by the fit's
placement.  Headless: the view provider only draws what this module computes.
"""

import numpy as np
import FreeCAD as App
import Part

#: longest tooth, as a fraction of the curve's length, when the scale is automatic
AUTO_TOOTH = 0.2


class Comb:
    """Teeth from ``bases`` to ``tips`` ((n, 2) arrays) with the curvatures used."""

    def __init__(self, bases, tips, curvature, scale):
        self.bases = bases
        self.tips = tips
        self.curvature = curvature
        self.scale = scale

    def polylines(self):
        """Polylines to draw: each tooth, then the outline through the tips."""
        teeth = [np.array([b, t]) for b, t in zip(self.bases, self.tips)]
        return teeth + [self.tips]

    def shape(self, placement=None):
        """A Part compound of the teeth and outline (global if ``placement``)."""
        edges = []
        for line in self.polylines():
            vs = [App.Vector(float(x), float(y), 0.0) for x, y in line]
            edges.extend(Part.LineSegment(a, b).toShape()
                         for a, b in zip(vs[:-1], vs[1:]) if (b - a).Length > 1e-12)
        shape = Part.Compound(edges)
        if placement is not None:
            shape.Placement = placement
        return shape


def auto_scale(curvature, length):
    """Scale (mm per 1/mm) that makes the longest tooth AUTO_TOOTH * length."""
    peak = float(np.max(np.abs(curvature))) if len(curvature) else 0.0
    return AUTO_TOOTH * length / peak if peak > 1e-12 else 0.0


def build(points, tangent_angle, curvature, length, scale=0.0):
    """Comb of a curve given at samples: points (n, 2), angles and curvatures (n,)."""
    points = np.asarray(points, dtype=float)
    theta = np.asarray(tangent_angle, dtype=float)
    kappa = np.asarray(curvature, dtype=float)
    scale = float(scale) or auto_scale(kappa, length)
    left = np.c_[-np.sin(theta), np.cos(theta)]  # the normal towards positive curvature
    tips = points - (scale * kappa)[:, None] * left
    return Comb(points, tips, kappa, scale)


def elastica_comb(elastica, teeth=64, scale=0.0):
    """Comb of the engine's continuous elastica (exact curvature)."""
    t = np.linspace(0.0, 1.0, int(teeth))
    return build(elastica.points(t), elastica.tangent_angle(t), elastica.curvature(t),
                 float(elastica.length), scale)


def edges_comb(chain, placement, teeth=64, scale=0.0):
    """Comb of oriented global edges (``[(edge, reversed), ...]``) in the plane of
    ``placement``: the source's comb, to compare with the fit's."""
    inv = placement.inverse()
    rot = inv.Rotation
    lengths = np.array([e.Length for e, _ in chain])
    total = float(lengths.sum())
    pts, ang, kap = [], [], []
    for (edge, rev), length in zip(chain, lengths):
        n = max(2, int(round(teeth * length / total)))
        ss = np.linspace(0.0, length, n)
        for s in (ss[::-1] if rev else ss):
            u = edge.getParameterByLength(float(s))
            p = inv.multVec(edge.valueAt(u))
            d = rot.multVec(edge.tangentAt(u))
            if rev:
                d = -d
            k = _signed_curvature(edge, u, d, rot)
            pts.append((p.x, p.y))
            ang.append(np.arctan2(d.y, d.x))
            kap.append(k)
    return build(np.array(pts), np.array(ang), np.array(kap), total, scale)


def _signed_curvature(edge, u, direction, rot):
    """Curvature of ``edge`` at ``u``, positive when it turns left in the plane."""
    try:
        k = edge.curvatureAt(u)
    except Part.OCCError:  # straight edges have no normal
        return 0.0
    if k <= 1e-12:
        return 0.0
    towards = rot.multVec(edge.centerOfCurvatureAt(u) - edge.valueAt(u))
    turn = direction.x * towards.y - direction.y * towards.x
    return float(k if turn > 0 else -k)


def shape_comb(shape, teeth=64, scale=0.0):
    """Comb of the first edge of a Part ``shape`` in its own placement's plane."""
    edge = shape.Edges[0]
    return edges_comb([(edge, False)], shape.Placement, teeth, scale)


def pieces_comb(pieces, teeth=64, scale=0.0):
    """One comb along a chain of continuous elastica, teeth shared by length."""
    total = float(sum(el.length for el in pieces))
    pts, ang, kap = [], [], []
    for el in pieces:
        t = np.linspace(0.0, 1.0, max(2, int(round(teeth * el.length / total))))
        pts.append(np.asarray(el.points(t), float))
        ang.append(np.asarray(el.tangent_angle(t), float).reshape(-1))
        kap.append(np.asarray(el.curvature(t), float).reshape(-1))
    return build(np.vstack(pts), np.concatenate(ang), np.concatenate(kap), total, scale)


def fit_comb(fit, teeth=64, scale=0.0):
    """Comb of a PlanarFit (or PlanarPiecewise) in its plane: the engine's exact
    curvature for continuous elastica, the B-spline's for anything else."""
    if getattr(fit, "discrete", False):  # discrete pieces: their written B-splines
        return edges_comb([(c.toShape(), False) for c in fit.bsplines], App.Placement(),
                          teeth, scale)
    if hasattr(fit, "pieces"):
        return pieces_comb(fit.pieces, teeth, scale)
    el = fit.result.elastica
    if getattr(el, "kind", "") != "discrete" and callable(getattr(el, "curvature", None)) \
            and callable(getattr(el, "tangent_angle", None)):
        return elastica_comb(el, teeth, scale)
    edge = fit.bspline.toShape()
    return edges_comb([(edge, False)], App.Placement(), teeth, scale)
