"""Reading edges: each kind of input, chains, planes, and the refusals."""

import math

import numpy as np

from freecad_elastica.app import edges_in
from freecad_elastica.app.errors import FitInputError

from .support import (App, Part, V, DocTestCase, bezier_bspline, bezier_sketch, chain_sketch,
                      tilted)


def steps(points):
    return np.hypot(*np.diff(points, axis=0).T)


class TestSampling(DocTestCase):
    def check_on_source(self, curve, shape):
        """Samples lie on the source and are equally spaced by arc length."""
        for p in curve.points:
            g = curve.placement.multVec(V(p[0], p[1], 0.0))
            self.assertLess(shape.distToShape(Part.Vertex(g))[0], 1e-7)
        st = steps(curve.points)
        # chords of equal arcs: equal up to the (tiny) curvature effect
        self.assertLess((st.max() - st.min()) / st.mean(), 2e-3)
        self.assertAlmostEqual(st.sum(), curve.length, delta=1e-3 * curve.length)

    def test_bezier_sketch_in_own_coordinates(self):
        sk = bezier_sketch(self.doc, placement=tilted())
        curve = edges_in.planar_curve(sk, (), 50)
        self.assertEqual(curve.points.shape, (50, 2))
        # sketch coordinates: the Bézier's own end points, not global ones
        np.testing.assert_allclose(curve.points[0], [0, 0], atol=1e-9)
        np.testing.assert_allclose(curve.points[-1], [100, 0], atol=1e-9)
        np.testing.assert_allclose(curve.placement.toMatrix().A, sk.Placement.toMatrix().A, atol=1e-12)
        self.check_on_source(curve, sk.Shape)

    def test_line_and_arc_edges(self):
        sk = self.doc.addObject("Sketcher::SketchObject", "S")
        sk.addGeometry(Part.LineSegment(V(0, 0, 0), V(50, 0, 0)), False)
        sk.addGeometry(Part.ArcOfCircle(Part.Circle(V(0, 0, 0), V(0, 0, 1), 20), 0.2, 2.0), False)
        self.doc.recompute()
        line = edges_in.planar_curve(sk, ["Edge1"], 20)
        np.testing.assert_allclose(line.points[:, 1], 0, atol=1e-12)
        np.testing.assert_allclose(line.points[:, 0], np.linspace(0, 50, 20), atol=1e-9)
        arc = edges_in.planar_curve(sk, ["Edge2"], 30)
        np.testing.assert_allclose(np.hypot(*arc.points.T), 20, atol=1e-9)
        ang = np.unwrap(np.arctan2(arc.points[:, 1], arc.points[:, 0]))
        np.testing.assert_allclose(np.diff(ang), 1.8 / 29, atol=1e-9)

    def test_chain_is_ordered_and_oriented(self):
        sk = chain_sketch(self.doc, tilted())
        curve = edges_in.planar_curve(sk, (), 200)
        ends = {tuple(np.round(curve.points[0], 9)), tuple(np.round(curve.points[-1], 9))}
        self.assertEqual(ends, {(0.0, 0.0), (130.0, 70.0)})
        self.check_on_source(curve, sk.Shape)
        # monotone progress: no sample jumps back
        self.assertLess(steps(curve.points).max(), 1.01 * curve.length / 199)

    def test_selected_subset_of_edges(self):
        sk = chain_sketch(self.doc)
        kinds = {}
        for i, e in enumerate(sk.Shape.Edges):  # the first line (at the origin) and the arc
            kinds.setdefault(type(e.Curve).__name__, "Edge%d" % (i + 1))
        # the arc first: click order does not matter
        curve = edges_in.planar_curve(sk, [kinds["Circle"], kinds["Line"]], 40)
        self.assertAlmostEqual(curve.length, 40 + 15 * math.pi, places=6)

    def test_part_edge_in_its_plane(self):
        rot = App.Rotation(V(1, 0, 0), 70)
        edge = bezier_bspline([(0, 0), (30, 40), (70, 40), (100, 0)]).toShape()
        edge.Placement = App.Placement(V(3, 4, 5), rot)
        feat = self.doc.addObject("Part::Feature", "Curve")
        feat.Shape = edge
        self.doc.recompute()
        curve = edges_in.planar_curve(feat, ["Edge1"], 60)
        self.check_on_source(curve, feat.Shape)
        # distances are kept: the plane map is a rigid motion
        chord = np.hypot(*(curve.points[-1] - curve.points[0]))
        self.assertAlmostEqual(chord, 100.0, places=6)

    def test_part_bezier_edge(self):
        bz = Part.BezierCurve()
        bz.setPoles([V(0, 0, 1), V(30, 40, 1), V(70, 40, 1), V(100, 0, 1)])
        feat = self.doc.addObject("Part::Feature", "Bez")
        feat.Shape = bz.toShape()
        self.doc.recompute()
        curve = edges_in.planar_curve(feat, ["Edge1"], 40)
        self.check_on_source(curve, feat.Shape)


class TestRefusals(DocTestCase):
    def assertRefused(self, text, *args, **kw):
        with self.assertRaises(FitInputError) as ctx:
            edges_in.planar_curve(*args, **kw)
        self.assertIn(text, str(ctx.exception))

    def test_non_planar_edge(self):
        helix = Part.makeHelix(10, 25, 8)
        feat = self.doc.addObject("Part::Feature", "Helix")
        feat.Shape = helix
        self.doc.recompute()
        self.assertRefused("not planar", feat, ["Edge1"], 50)

    def test_non_planar_chain_of_planar_edges(self):
        w = Part.makePolygon([V(0, 0, 0), V(10, 0, 0), V(10, 10, 0), V(10, 10, 10)])
        feat = self.doc.addObject("Part::Feature", "Poly")
        feat.Shape = w
        self.doc.recompute()
        self.assertRefused("not planar", feat, ["Edge1", "Edge2", "Edge3"], 50)

    def test_closed_curves(self):
        sk = self.doc.addObject("Sketcher::SketchObject", "Circle")
        sk.addGeometry(Part.Circle(V(0, 0, 0), V(0, 0, 1), 10), False)
        self.doc.recompute()
        self.assertRefused("closed", sk, (), 50)
        sq = self.doc.addObject("Part::Feature", "Square")
        sq.Shape = Part.makePolygon([V(0, 0, 0), V(9, 0, 0), V(9, 9, 0), V(0, 9, 0), V(0, 0, 0)])
        self.doc.recompute()
        self.assertRefused("closed", sq, ["Edge1", "Edge2", "Edge3", "Edge4"], 50)

    def test_gap_and_branch(self):
        sk = self.doc.addObject("Sketcher::SketchObject", "Gap")
        sk.addGeometry([Part.LineSegment(V(0, 0, 0), V(10, 0, 0)),
                        Part.LineSegment(V(11, 0, 0), V(20, 5, 0))], False)
        self.doc.recompute()
        self.assertRefused("not connected", sk, (), 50)
        br = self.doc.addObject("Sketcher::SketchObject", "Branch")
        br.addGeometry([Part.LineSegment(V(0, 0, 0), V(10, 0, 0)),
                        Part.LineSegment(V(10, 0, 0), V(20, 5, 0)),
                        Part.LineSegment(V(10, 0, 0), V(20, -5, 0))], False)
        self.doc.recompute()
        self.assertRefused("branch", br, (), 50)

    def test_unusable_selections(self):
        box = self.doc.addObject("Part::Box", "Box")
        self.doc.recompute()
        self.assertRefused("select one or more edges", box, (), 50)
        self.assertRefused("not an edge", box, ["Face1"], 50)
        self.assertRefused("has no Edge99", box, ["Edge99"], 50)
        self.assertRefused("nothing is selected", None, (), 50)
        empty = self.doc.addObject("Sketcher::SketchObject", "Empty")
        self.doc.recompute()
        self.assertRefused("no edges", empty, (), 50)
        sk = bezier_sketch(self.doc)
        self.assertRefused("sample count", sk, (), 3)
