"""Fitting each kind of input and writing the output sketch.

Every written B-spline is checked against the engine's own elastica for the
same samples (independent distance, see support.py), and the source against
its state before the fit.
"""

import math
import unittest

import numpy as np

import freecad_elastica
from freecad_elastica.app import edges_in

from .support import (App, Part, V, DocTestCase, S_BEZIER, bezier_bspline, bezier_sketch,
                      chain_sketch, distance_curve_elastica, engine_fit, engine_fit_discrete,
                      sketch_state, tilted)


def reference(source, subnames=(), samples=100, **kw):
    """The engine's continuous fit of the same samples, called directly."""
    curve = edges_in.planar_curve(source, subnames, samples)
    return engine_fit(curve.points, **kw), curve.placement


class TestFitSketch(DocTestCase):
    def check_sketch_output(self, source, subnames=(), tol=1e-3, **kw):
        before = sketch_state(source)
        out = freecad_elastica.fit_sketch(source, edges=list(subnames), tolerance=tol, **kw)
        self.assertEqual(out.TypeId, "Sketcher::SketchObject")
        self.assertIsNot(out, source)
        ref, placement = reference(source, subnames, **{k: v for k, v in kw.items()
                                                       if k.startswith("fix_")})
        np.testing.assert_allclose(out.Placement.toMatrix().A, placement.toMatrix().A, atol=1e-12)
        splines = [g for g in out.Geometry if isinstance(g, Part.BSplineCurve)]
        self.assertEqual(len(splines), 1)
        edge = splines[0].toShape()
        edge.Placement = out.Placement
        self.assertLessEqual(distance_curve_elastica(edge, ref, out.Placement), tol)
        self.assertEqual(sketch_state(source), before)
        return out, ref

    def test_bezier_sketch(self):
        sk = bezier_sketch(self.doc, placement=tilted())
        self.check_sketch_output(sk)

    def test_s_bezier_with_tighter_tolerance(self):
        sk = bezier_sketch(self.doc, S_BEZIER)
        self.check_sketch_output(sk, tol=1e-4)

    def test_bspline_sketch(self):
        sk = self.doc.addObject("Sketcher::SketchObject", "Spline")
        bs = Part.BSplineCurve()
        bs.interpolate([V(0, 0, 0), V(20, 15, 0), V(50, 22, 0), V(80, 12, 0), V(100, -5, 0)])
        sk.addGeometry(bs, False)
        self.doc.recompute()
        self.check_sketch_output(sk)

    def test_line_is_fitted_straight(self):
        sk = self.doc.addObject("Sketcher::SketchObject", "Line")
        sk.addGeometry(Part.LineSegment(V(5, 5, 0), V(65, 35, 0)), False)
        self.doc.recompute()
        out, ref = self.check_sketch_output(sk)
        curve = [g for g in out.Geometry if isinstance(g, Part.BSplineCurve)][0]
        for t in np.linspace(curve.FirstParameter, curve.LastParameter, 50):
            p = curve.value(t)
            # distance from the line y = 5 + (x - 5) / 2
            self.assertLess(abs(p.y - 5 - (p.x - 5) / 2) / math.hypot(1, 0.5), 1e-3)

    def test_arc(self):
        sk = self.doc.addObject("Sketcher::SketchObject", "Arc")
        sk.addGeometry(Part.ArcOfCircle(Part.Circle(V(0, 0, 0), V(0, 0, 1), 40), 0.3, 2.2), False)
        self.doc.recompute()
        out, _ = self.check_sketch_output(sk)
        curve = [g for g in out.Geometry if isinstance(g, Part.BSplineCurve)][0]
        radii = [curve.value(t).Length for t in np.linspace(curve.FirstParameter,
                                                           curve.LastParameter, 40)]
        self.assertLess(max(abs(r - 40) for r in radii), 2e-3)

    def test_chain_of_edges(self):
        sk = chain_sketch(self.doc, tilted())
        self.check_sketch_output(sk)

    def test_sketch_inside_a_part_container(self):
        part = self.doc.addObject("App::Part", "Part")
        part.Placement = App.Placement(V(0, 0, 50), App.Rotation(V(1, 0, 0), 90))
        sk = bezier_sketch(self.doc, placement=App.Placement(V(5, 0, 0), App.Rotation()))
        part.addObject(sk)
        self.doc.recompute()
        out, ref = self.check_sketch_output(sk, fix_endpoints=True)
        # the output sits on the source in global space: ends mapped by hand
        world = part.Placement.multiply(sk.Placement)
        spline = [g for g in out.Geometry if isinstance(g, Part.BSplineCurve)][0]
        got = sorted(tuple(round(c, 6) for c in out.Placement.multVec(p))
                     for p in (spline.StartPoint, spline.EndPoint))
        want = sorted(tuple(round(c, 6) for c in world.multVec(V(x, 0, 0))) for x in (0, 100))
        self.assertEqual(got, want)

    def test_constraints_and_forms(self):
        sk = bezier_sketch(self.doc)
        out, ref = self.check_sketch_output(sk, fix_endpoints=True, output="both",
                                            construction=True)
        lines = [g for g in out.Geometry if isinstance(g, Part.LineSegment)]
        self.assertEqual(len(lines), len(ref.points) - 1)
        np.testing.assert_allclose([(l.StartPoint.x, l.StartPoint.y) for l in lines],
                                   ref.points[:-1], atol=1e-9)
        self.assertTrue(all(out.getConstruction(i) for i in range(out.GeometryCount)))
        # the end points are kept
        spline = [g for g in out.Geometry if isinstance(g, Part.BSplineCurve)][0]
        ends = sorted([(round(p.x, 6), round(p.y, 6)) for p in (spline.StartPoint, spline.EndPoint)])
        self.assertEqual(ends, [(0.0, 0.0), (100.0, 0.0)])


class TestPartEdgeToSketch(DocTestCase):
    def test_bezier_edge_of_a_part_shape(self):
        """What the command writes for edges of a Part shape: a sketch in the edge's plane."""
        from freecad_elastica.app import api, fitting
        bz = Part.BezierCurve()
        bz.setPoles([V(0, 0, 0), V(30, 40, 0), V(70, 40, 0), V(100, 0, 0)])
        edge = bz.toShape()
        edge.Placement = App.Placement(V(0, 5, 0), App.Rotation(V(1, 0, 0), 60))
        feat = self.doc.addObject("Part::Feature", "Bezier")
        feat.Shape = edge
        self.doc.recompute()
        poles = feat.Shape.Edges[0].Curve.getPoles()
        fit = api.fit_planar_selection(feat, ["Edge1"], fitting.options())
        out = api.write_fit_sketch(self.doc, fit)
        ref = engine_fit(edges_in.planar_curve(feat, ["Edge1"], 100).points)
        spline = [g for g in out.Geometry if isinstance(g, Part.BSplineCurve)][0].toShape()
        spline.Placement = out.Placement
        self.assertLessEqual(distance_curve_elastica(spline, ref, out.Placement), 1e-3)
        # the sketch plane is the edge's plane
        normal = out.Placement.Rotation.multVec(V(0, 0, 1))
        self.assertAlmostEqual(abs(normal.dot(edge.Placement.Rotation.multVec(V(0, 0, 1)))), 1, 9)
        self.assertEqual(feat.Shape.Edges[0].Curve.getPoles(), poles)  # the source is untouched


class TestFitEdge(DocTestCase):
    def test_part_edge_no_document_change(self):
        edge = bezier_bspline(S_BEZIER).toShape()
        edge.Placement = App.Placement(V(0, 0, 20), App.Rotation(V(0, 1, 0), 50))
        names = [o.Name for o in self.doc.Objects]
        fit = freecad_elastica.fit_edge(edge, samples=80)
        result, curve = fit
        self.assertEqual([o.Name for o in self.doc.Objects], names)
        self.assertLessEqual(fit.deviation, 1e-3)
        self.assertLessEqual(distance_curve_elastica(curve.toShape(), result, fit.placement), 1e-3)
        # the fit lies in the edge's plane
        normal = fit.placement.Rotation.multVec(V(0, 0, 1))
        for p in curve.toShape().discretize(30):
            self.assertLess(abs((p - edge.Vertexes[0].Point).dot(normal)), 1e-6)


class TestDiscrete(DocTestCase):
    def test_discrete_polyline_is_the_engine_polyline(self):
        sk = bezier_sketch(self.doc, placement=tilted())
        before = sketch_state(sk)
        out = freecad_elastica.fit_sketch(sk, model="discrete", samples=40, output="both")
        curve = edges_in.planar_curve(sk, (), 40)
        ref = engine_fit_discrete(curve.points)
        lines = [g for g in out.Geometry if isinstance(g, Part.LineSegment)]
        verts = np.array([(l.StartPoint.x, l.StartPoint.y) for l in lines]
                         + [(lines[-1].EndPoint.x, lines[-1].EndPoint.y)])
        np.testing.assert_allclose(verts, ref.points, atol=1e-7)
        links = np.hypot(*np.diff(verts, axis=0).T)
        np.testing.assert_allclose(links, ref.elastica.h, rtol=1e-9)  # equal links
        spline = [g for g in out.Geometry if isinstance(g, Part.BSplineCurve)][0]
        for p in verts:  # the smooth form passes through every vertex
            q = V(p[0], p[1], 0)
            self.assertLess(spline.value(spline.parameter(q)).distanceToPoint(q), 1e-7)
        self.assertEqual(sketch_state(sk), before)


class StraightToRoundOffTest(unittest.TestCase):
    """A fit that ends a hair off the exact line (k = 3.9e-16, seen under FreeCAD 1.0)
    is reported as the line it is; a gently curved elastica stays an elastica."""

    class _Result:
        def __init__(self, el):
            self.elastica, self.points, self.max_distance = el, el.points(np.linspace(0, 1, 5)), 0.0

    def values(self, k):
        from freecad_elastica.app import fitting
        from freecad_elastica.engine import Elastica
        el = Elastica(k=k, s0=0.3, ell=0.5, S=40.0, phi=0.4, x0=5.0, y0=5.0)
        return fitting.result_values(self._Result(el), 0.0)

    def test_round_off_k_is_the_line(self):
        v = self.values(3.9e-16)
        self.assertEqual((v["Kind"], v["k"]), ("line", 0.0))

    def test_small_but_real_curvature_stays(self):
        v = self.values(1e-4)  # turns by about 1e-4 * 0.5: far above round-off
        self.assertEqual(v["Kind"], "elastica")
        self.assertEqual(v["k"], 1e-4)
