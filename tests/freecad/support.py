"""Shared helpers: a fresh document per test, input builders, independent distances.

The distance checks here do not reuse the product's own deviation code: they
project dense points of the engine's elastica onto the written curve with
OpenCascade, and dense points of the written curve onto a fine polyline of
the elastica.
"""

import math
import os
import sys
import tempfile
import unittest

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
for _p in (ROOT, os.environ.get("FREECAD_LIB", "/usr/lib/freecad-python3/lib")):
    if _p not in sys.path:
        sys.path.append(_p)

import FreeCAD as App  # noqa: E402
import Part  # noqa: E402
import Sketcher  # noqa: E402,F401

V = App.Vector
BEZIER = [(0, 0), (30, 40), (70, 40), (100, 0)]
S_BEZIER = [(0, 0), (50, 70), (60, -20), (100, 10)]


class DocTestCase(unittest.TestCase):
    """One fresh document per test, closed afterwards."""

    def setUp(self):
        self.doc = App.newDocument("ElasticaTest")

    def tearDown(self):
        App.closeDocument(self.doc.Name)

    def reopen(self, obj, filename="reopened.FCStd"):
        """Save the document, close it, open it again; return ``obj`` as reopened."""
        path = os.path.join(tempfile.mkdtemp(), filename)
        name = obj.Name
        self.doc.saveAs(path)
        App.closeDocument(self.doc.Name)
        self.doc = App.openDocument(path)
        return self.doc.getObject(name)


def bezier_bspline(poles2, z=0.0):
    """The cubic Bézier as a B-spline (the form a sketch stores)."""
    bz = Part.BezierCurve()
    bz.setPoles([V(x, y, z) for x, y in poles2])
    return bz.toBSpline(bz.FirstParameter, bz.LastParameter)


def bezier_sketch(doc, poles2=BEZIER, placement=None, name="Source"):
    sk = doc.addObject("Sketcher::SketchObject", name)
    if placement is not None:
        sk.Placement = placement
    sk.addGeometry(bezier_bspline(poles2), False)
    doc.recompute()
    return sk


def tilted():
    return App.Placement(V(10, -5, 7), App.Rotation(V(1, 2, 0.5), 35))


def chain_sketch(doc, placement=None):
    """Line, arc, B-spline joined end to end, added out of order, one reversed."""
    sk = doc.addObject("Sketcher::SketchObject", "Chain")
    if placement is not None:
        sk.Placement = placement
    line = Part.LineSegment(V(0, 0, 0), V(40, 0, 0))
    arc = Part.ArcOfCircle(Part.Circle(V(40, 30, 0), V(0, 0, 1), 30), -math.pi / 2, 0.0)
    spline = bezier_bspline([(70, 30), (70, 50), (90, 70), (110, 70)])
    rev_line = Part.LineSegment(V(130, 70, 0), V(110, 70, 0))  # drawn backwards
    sk.addGeometry([arc, rev_line, line, spline], False)
    doc.recompute()
    return sk


def sketch_state(sk):
    """Everything a fit must not change in its source sketch."""
    geo = []
    for g in sk.Geometry:
        shape = g.toShape()
        geo.append((g.TypeId, tuple(round(c, 12) for v in shape.discretize(9) for c in v)))
    return (geo, tuple(sk.Placement.toMatrix().A), sk.ConstraintCount, sk.Label)


def engine_fit(points, **kw):
    """The real engine's continuous fit (engine.fit)."""
    from freecad_elastica.app.fitting import _engine_function
    return _engine_function("fit", "..engine.fit")(points, **kw)


def engine_fit_discrete(points, N=None, **kw):
    """The real engine's discrete fit (engine.fit_discrete)."""
    from freecad_elastica.app.fitting import _engine_function
    return _engine_function("fit_discrete", "..engine.discrete.fit")(points, N, **kw)


def elastica_points(result, n=4001):
    """Dense points (n, 2) of the engine's fitted curve in plane coordinates."""
    el = result.elastica
    if getattr(el, "kind", "") == "discrete":
        return np.asarray(result.points, float)
    return np.asarray(el.points(np.linspace(0.0, 1.0, n)), float)


def to_global(points2, placement):
    return [placement.multVec(V(float(x), float(y), 0.0)) for x, y in points2]


def distance_curve_elastica(edge, result, placement, n=4001):
    """Hausdorff-type distance between a global ``edge`` and the engine's curve."""
    ela = elastica_points(result, n)
    far = max(edge.Curve.value(edge.Curve.parameter(p)).distanceToPoint(p)
              for p in to_global(ela, placement))
    inv = placement.inverse()
    pts = np.array([tuple(inv.multVec(p))[:2] for p in edge.discretize(n)])
    back = points_to_polyline(pts, ela)
    return max(far, float(back.max()))


def points_to_polyline(points, vertices):
    a, b = vertices[:-1], vertices[1:]
    ab = b - a
    out = np.empty(len(points))
    for i, p in enumerate(points):
        u = np.clip(((p - a) * ab).sum(axis=1) / np.maximum((ab * ab).sum(axis=1), 1e-300), 0, 1)
        out[i] = np.hypot(*(a + u[:, None] * ab - p).T).min()
    return out


def float_properties(obj):
    return {n: getattr(obj, n) for n in obj.PropertiesList
            if obj.getTypeIdOfProperty(n) == "App::PropertyFloat"}
