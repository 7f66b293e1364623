"""Elastica Between Ends: ends and directions on the written geometry, the feature, refusals.

Expected end points and directions come from the test's own geometry (the
lines and arcs it draws, in known sketch coordinates), never from the
product's pick code; the polyline is also compared with a direct engine call
made with those end conditions.
"""

import math
import os
import tempfile

import numpy as np

import freecad_elastica
from freecad_elastica.engine import design

from .support import App, Part, V, DocTestCase, sketch_state, tilted

TOL = 1e-9


def two_edge_sketch(doc, placement=None):
    """A line ending at (0, 0) heading +x, and an arc starting at (80, 30) heading
    +y (centre (100, 30), radius 20, counter-clockwise from angle pi): the
    designed curve leaves (0, 0) along +x and enters the arc at (80, 30) going
    along -y... into the arc's start, whose tangent there is -y."""
    sk = doc.addObject("Sketcher::SketchObject", "Ends")
    if placement is not None:
        sk.Placement = placement
    line = Part.LineSegment(V(-40, 0, 0), V(0, 0, 0))
    arc = Part.ArcOfCircle(Part.Circle(V(100, 30, 0), V(0, 0, 1), 20), math.pi, 1.5 * math.pi)
    sk.addGeometry([line, arc], False)
    doc.recompute()
    return sk


def local(sketch, vec):
    p = sketch.Placement.inverse().multVec(vec)
    return np.array([p.x, p.y, p.z])


def written(sketch):
    """(polyline vertices (n, 2), B-spline) read back from the written sketch."""
    segs = [g for g in sketch.Geometry if isinstance(g, Part.LineSegment)]
    splines = [g for g in sketch.Geometry if isinstance(g, Part.BSplineCurve)]
    pts = [(s.StartPoint.x, s.StartPoint.y) for s in segs] + [(segs[-1].EndPoint.x,
                                                               segs[-1].EndPoint.y)]
    return np.array(pts), (splines[0] if splines else None)


def direction(v):
    return math.atan2(v.y, v.x)


def angle_gap(a, b):
    return abs(math.remainder(a - b, 2 * math.pi))


class TestDesignWritten(DocTestCase):
    def check_curve(self, pts, spline, p0, a0, p1, a1):
        """Ends and end directions of the written polyline and B-spline (plane coordinates)."""
        self.assertLessEqual(np.hypot(*(pts[0] - p0)), TOL)
        self.assertLessEqual(np.hypot(*(pts[-1] - p1)), TOL)
        self.assertLessEqual(angle_gap(math.atan2(*(pts[1] - pts[0])[::-1]), a0), TOL)
        self.assertLessEqual(angle_gap(math.atan2(*(pts[-1] - pts[-2])[::-1]), a1), TOL)
        links = np.hypot(*np.diff(pts, axis=0).T)
        self.assertLess(np.ptp(links), 1e-7 * links.mean())  # equal links
        if spline is not None:
            u0, u1 = spline.FirstParameter, spline.LastParameter
            self.assertLessEqual((spline.value(u0) - V(p0[0], p0[1], 0)).Length, TOL)
            self.assertLessEqual((spline.value(u1) - V(p1[0], p1[1], 0)).Length, TOL)
            self.assertLessEqual(angle_gap(direction(spline.tangent(u0)[0]), a0), TOL)
            self.assertLessEqual(angle_gap(direction(spline.tangent(u1)[0]), a1), TOL)
            for p in pts:  # it passes through every vertex
                q = V(p[0], p[1], 0)
                self.assertLess(spline.value(spline.parameter(q)).distanceToPoint(q), 1e-7)

    def test_between_two_edges_of_a_tilted_sketch(self):
        sk = two_edge_sketch(self.doc, tilted())
        before = sketch_state(sk)
        out = freecad_elastica.design_between_edges((sk, "Edge1"), (sk, "Edge2"), N=20)
        self.assertEqual(out.TypeId, "Sketcher::SketchObject")
        np.testing.assert_allclose(out.Placement.toMatrix().A, sk.Placement.toMatrix().A,
                                   atol=1e-12)
        pts, spline = written(out)
        self.assertEqual(len(pts), 22)  # N + 2 vertices
        # free ends: (0, 0) of the line, heading +x; (80, 30) of the arc, entering along -y
        self.check_curve(pts, spline, (0, 0), 0.0, (80, 30), -math.pi / 2)
        ref = design((0.0, 0.0), 0.0, (80.0, 30.0), -math.pi / 2, 20)
        np.testing.assert_allclose(pts, ref.points, atol=1e-9)
        self.assertEqual(sketch_state(sk), before)
        self.assertEqual(out.ConstraintCount, 20)  # 21 links joined by coincidences

    def test_between_two_vertices_with_given_directions(self):
        sk = two_edge_sketch(self.doc)
        out = freecad_elastica.design_between_edges(
            (sk, "Vertex1"), (sk, "Vertex4"), start_angle=30.0, end_angle=-120.0,
            kind="similarity", N=16)
        pts, spline = written(out)
        start = np.array([-40.0, 0.0])           # the line's far end
        end = np.array([100.0, 10.0])            # the arc's far end
        self.check_curve(pts, spline, start, math.radians(30), end, math.radians(-120))

    def test_vertex_continues_its_edge(self):
        sk = two_edge_sketch(self.doc)
        out = freecad_elastica.design_between_edges((sk, "Vertex2"), (sk, "Vertex3"),
                                                    output="polyline")
        pts, spline = written(out)
        self.assertIsNone(spline)
        self.check_curve(pts, None, (0, 0), 0.0, (80, 30), -math.pi / 2)

    def test_vertex_where_edges_meet_needs_a_direction(self):
        sk = self.doc.addObject("Sketcher::SketchObject", "Corner")
        sk.addGeometry([Part.LineSegment(V(0, 0, 0), V(20, 0, 0)),
                        Part.LineSegment(V(20, 0, 0), V(20, 20, 0)),
                        Part.LineSegment(V(60, 40, 0), V(60, 60, 0))], False)
        self.doc.recompute()
        corner = [i + 1 for i, v in enumerate(sk.Shape.Vertexes)
                  if (v.Point - V(20, 0, 0)).Length < 1e-9][0]
        with self.assertRaises(ValueError) as ctx:
            freecad_elastica.design_between_edges((sk, "Vertex%d" % corner), (sk, "Edge3"))
        self.assertIn("2 edges end at the picked vertex", str(ctx.exception))
        out = freecad_elastica.design_between_edges((sk, "Vertex%d" % corner), (sk, "Edge3"),
                                                    start_angle=-45.0, N=10)
        pts, spline = written(out)
        # the end continues Edge3 tangentially: its free end (60, 40), entering it along +y
        self.check_curve(pts, spline, (20, 0), -math.pi / 4, (60, 40), math.pi / 2)

    def test_each_kind_meets_its_ends(self):
        sk = two_edge_sketch(self.doc)
        for kind in ("turn_limited", "min_variation", "similarity_min_variation"):
            out = freecad_elastica.design_between_edges((sk, "Edge1"), (sk, "Edge2"), kind=kind,
                                                        N=12, output="bspline")
            self.assertEqual(len(out.Geometry), 1)
            spline = out.Geometry[0]
            pts = np.array([tuple(spline.value(u))[:2] for u in
                            np.linspace(spline.FirstParameter, spline.LastParameter, 2)])
            self.assertLessEqual(np.hypot(*(pts[0])), TOL, kind)
            self.assertLessEqual(np.hypot(*(pts[1] - (80, 30))), TOL, kind)


class TestElasticaDesignFeature(DocTestCase):
    def ends_of(self, feat):
        """Polyline vertices of the feature's shape in the sketch plane."""
        wire = [s for s in feat.Shape.SubShapes if s.ShapeType == "Wire"][0]
        inv = feat.Placement.inverse()
        return np.array([tuple(inv.multVec(v.Point))[:2] for v in wire.OrderedVertexes])

    def test_feature_follows_its_edges_and_survives_reopen(self):
        sk = two_edge_sketch(self.doc, tilted())
        feat = freecad_elastica.make_design((sk, "Edge1"), (sk, "Edge2"), N=18)
        self.assertEqual(feat.Proxy.__class__.__name__, "ElasticaDesign")
        self.assertTrue(feat.Status.startswith("ok"), feat.Status)
        self.assertTrue(feat.Converged)
        pts = self.ends_of(feat)
        self.assertLessEqual(np.hypot(*pts[0]), TOL)
        self.assertLessEqual(np.hypot(*(pts[-1] - (80, 30))), TOL)
        ref = design((0.0, 0.0), 0.0, (80.0, 30.0), -math.pi / 2, 18)
        self.assertAlmostEqual(feat.Energy, ref.energy, places=9)
        self.assertAlmostEqual(feat.LinkLength, ref.link_length, places=9)
        # drag the line's free end to (10, 5): it now heads along (50, 5)
        sk.movePoint(0, 2, V(10, 5, 0))
        self.doc.recompute()
        heading = math.atan2(5, 50)
        pts = self.ends_of(feat)
        self.assertLessEqual(np.hypot(*(pts[0] - (10, 5))), TOL)
        self.assertLessEqual(angle_gap(math.atan2(*(pts[1] - pts[0])[::-1]), heading), TOL)
        self.assertLessEqual(np.hypot(*(pts[-1] - (80, 30))), TOL)
        moved = design((10.0, 5.0), heading, (80.0, 30.0), -math.pi / 2, 18)
        self.assertAlmostEqual(feat.Energy, moved.energy, places=9)
        # save, reopen, recompute: same design
        path = os.path.join(tempfile.mkdtemp(), "design.FCStd")
        name = feat.Name
        self.doc.saveAs(path)
        App.closeDocument(self.doc.Name)
        self.doc = App.openDocument(path)
        feat = self.doc.getObject(name)
        self.assertEqual(feat.Proxy.__class__.__name__, "ElasticaDesign")
        self.assertLessEqual(abs(feat.Energy - moved.energy), 1e-10 * max(1, moved.energy))
        feat.touch()
        self.doc.recompute()
        self.assertTrue(feat.Status.startswith("ok"), feat.Status)
        self.assertAlmostEqual(feat.Energy, moved.energy, places=9)
        self.assertLessEqual(np.hypot(*(self.ends_of(feat)[0] - (10, 5))), TOL)

    def test_given_angles_on_the_feature(self):
        sk = two_edge_sketch(self.doc)
        feat = freecad_elastica.make_design((sk, "Vertex1"), (sk, "Vertex4"),
                                            start_angle=90.0, end_angle=0.0, N=10)
        self.assertTrue(feat.GivenAngles)
        pts = self.ends_of(feat)
        self.assertLessEqual(angle_gap(math.atan2(*(pts[1] - pts[0])[::-1]), math.pi / 2), TOL)
        self.assertLessEqual(angle_gap(math.atan2(*(pts[-1] - pts[-2])[::-1]), 0.0), TOL)
        feat.EndAngle = 45.0
        self.doc.recompute()
        pts = self.ends_of(feat)
        self.assertLessEqual(angle_gap(math.atan2(*(pts[-1] - pts[-2])[::-1]), math.pi / 4), TOL)


class TestDesignRefusals(DocTestCase):
    def setUp(self):
        super().setUp()
        self.doc.UndoMode = 1
        self.sketch = two_edge_sketch(self.doc)
        self.doc.openTransaction("user work")
        self.box = self.doc.addObject("Part::Box", "Box")
        self.skew = self.doc.addObject("Part::Feature", "Skew")
        self.skew.Shape = Part.LineSegment(V(200, 0, 10), V(200, 10, 10)).toShape()
        self.circle = self.doc.addObject("Sketcher::SketchObject", "Circle")
        self.circle.addGeometry(Part.Circle(V(0, 0, 0), V(0, 0, 1), 10), False)
        self.doc.commitTransaction()
        self.doc.recompute()

    def snapshot(self):
        return ([o.Name for o in self.doc.Objects], self.doc.UndoCount, self.doc.RedoCount,
                self.doc.UndoNames, sketch_state(self.sketch))

    def refused(self, text, func, *args, **kw):
        before = self.snapshot()
        with self.assertRaises(ValueError) as ctx:
            func(*args, **kw)
        self.assertIn(text, str(ctx.exception))
        self.assertEqual(self.snapshot(), before)

    def test_bad_picks_leave_the_document_as_it_was(self):
        sk = self.sketch
        for make in (freecad_elastica.design_between_edges, freecad_elastica.make_design):
            self.refused("edge or a vertex", make, (self.box, "Face1"), (sk, "Edge1"))
            self.refused("same point", make, (sk, "Edge1"), (sk, "Edge1"))
            self.refused("closed", make, (self.circle, "Edge1"), (sk, "Edge1"))
            self.refused("pair", make, sk, (sk, "Edge1"))
            self.refused("unknown option", make, (sk, "Edge1"), (sk, "Edge2"), smoothing=1)
            self.refused("kind", make, (sk, "Edge1"), (sk, "Edge2"), kind="cubic")
            self.refused("N must be", make, (sk, "Edge1"), (sk, "Edge2"), N=1)
            self.refused("one plane", make, (sk, "Edge1"), (self.skew, "Edge1"))

    def test_one_undo_step(self):
        undo = self.doc.UndoCount
        for make in (freecad_elastica.design_between_edges, freecad_elastica.make_design):
            name = make((self.sketch, "Edge1"), (self.sketch, "Edge2")).Name
            self.assertEqual(self.doc.UndoCount, undo + 1)
            self.doc.undo()
            self.assertIsNone(self.doc.getObject(name))
