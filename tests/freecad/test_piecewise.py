"""Fit Piecewise Elastica: the written sketch, the feature, the segment table, refusals.

Each written B-spline is measured against the elastica the engine returned
for it (support.distance_curve_elastica: dense projections both ways), the
joins on the written geometry (end points and end tangents read back from
the sketch), and the chain against the source's own edges.  The engine's
result is caught by a spy around the real engine call (it still runs).
"""

import csv
import io
import json
import math
import os
import tempfile
from unittest import mock

import numpy as np

import freecad_elastica
from freecad_elastica.app import api, piecewise_api, piecewise_fit, piecewise_input

from .support import App, Part, V, DocTestCase, distance_curve_elastica, sketch_state, tilted

JOIN_TOL = 1e-9


class Spy:
    """Wraps piecewise_fit.run_engine: the real engine runs, its results are kept."""

    def __init__(self):
        self.results = []
        self.real = piecewise_fit.run_engine

    def __call__(self, *args, **kw):
        result = self.real(*args, **kw)
        self.results.append(result)
        return result

    def patch(self):
        return mock.patch.object(piecewise_fit, "run_engine", side_effect=self)


def s_arcs_sketch(doc, placement=None):
    """Two arcs joined G1 at (40, 40), curvature +1/40 then -1/30 (an S)."""
    sk = doc.addObject("Sketcher::SketchObject", "SArcs")
    if placement is not None:
        sk.Placement = placement
    a1 = Part.ArcOfCircle(Part.Circle(V(0, 40, 0), V(0, 0, 1), 40), -math.pi / 2, 0.0)
    a2 = Part.ArcOfCircle(Part.Circle(V(70, 40, 0), V(0, 0, 1), 30), math.pi / 2, math.pi)
    sk.addGeometry([a1, a2], False)
    doc.recompute()
    return sk


def loop_sketch(doc):
    """A closed loop of three arcs of one circle (radius 30), added out of order."""
    sk = doc.addObject("Sketcher::SketchObject", "Loop")
    cuts = (0.0, 2.0, 4.2, 2 * math.pi)
    arcs = [Part.ArcOfCircle(Part.Circle(V(10, 5, 0), V(0, 0, 1), 30), a, b)
            for a, b in zip(cuts[:-1], cuts[1:])]
    sk.addGeometry([arcs[2], arcs[0], arcs[1]], False)
    doc.recompute()
    return sk


def global_edge(sketch, geo):
    edge = geo.toShape()
    edge.Placement = sketch.Placement
    return edge


def tangent_angle(curve, u):
    t = curve.tangent(u)[0]
    return math.atan2(t.y, t.x)


class PiecewiseChecks:
    def check_sketch(self, out, result, source, closed, continuity="G1"):
        """One B-spline per piece within the spline tolerance of its elastica, joins
        coincident (and tangent unless G0) on the written geometry, constraints right."""
        geos = out.Geometry
        self.assertEqual(len(geos), len(result.segments))
        self.assertTrue(all(isinstance(g, Part.BSplineCurve) for g in geos))
        tol = piecewise_fit.DEFAULTS["spline_tolerance"]
        for g, seg in zip(geos, result.segments):
            d = distance_curve_elastica(global_edge(out, g), seg, out.Placement, n=1500)
            self.assertLessEqual(d, tol)
        m = len(geos)
        joins = [(i, (i + 1) % m) for i in range(m if closed else m - 1)]
        for i, j in joins:
            a, b = geos[i], geos[j]
            gap = (a.value(a.LastParameter) - b.value(b.FirstParameter)).Length
            self.assertLessEqual(gap, JOIN_TOL, "gap at join %d" % i)
            if continuity != "G0":
                turn = math.remainder(tangent_angle(a, a.LastParameter)
                                      - tangent_angle(b, b.FirstParameter), 2 * math.pi)
                self.assertLessEqual(abs(turn), JOIN_TOL, "tangent jump at join %d" % i)
        kinds = [c.Type for c in out.Constraints]
        self.assertEqual(kinds, ["Coincident" if continuity == "G0" else "Tangent"] * len(joins))
        for c, (i, j) in zip(out.Constraints, joins):
            self.assertEqual((c.First, c.FirstPos, c.Second, c.SecondPos), (i, 2, j, 1))
        self.assertEqual(out.solve(), 0)  # the solver accepts them, nothing redundant
        # the chain stays within the fit tolerance (+ spline tolerance) of the source edges
        source_shape = Part.Compound([e for e in source.Shape.Edges])
        worst = max(source_shape.distToShape(Part.Vertex(p))[0]
                    for g in geos for p in global_edge(out, g).discretize(60))
        self.assertLessEqual(worst, result.tolerance + tol)


class TestPiecewiseSketch(DocTestCase, PiecewiseChecks):
    def test_open_chain_and_segment_table(self):
        sk = s_arcs_sketch(self.doc, tilted())
        before = sketch_state(sk)
        spy = Spy()
        with spy.patch():
            out = freecad_elastica.fit_sketch_piecewise(sk, tolerance=0.05, samples=60)
        result, = spy.results
        self.assertGreaterEqual(len(result.segments), 2)
        self.assertFalse(result.closed)
        np.testing.assert_allclose(out.Placement.toMatrix().A, sk.Placement.toMatrix().A,
                                   atol=1e-12)
        self.check_sketch(out, result, sk, closed=False)
        self.assertEqual(sketch_state(sk), before)
        # held ends: the chain starts at (0, 0) heading +x, ends at (70, 70) heading -x
        first, last = out.Geometry[0], out.Geometry[-1]
        self.assertLess((first.value(first.FirstParameter) - V(0, 0, 0)).Length, 1e-6)
        self.assertLess((last.value(last.LastParameter) - V(70, 70, 0)).Length, 1e-6)
        # the segment table as CSV and JSON, checked against the written geometry
        folder = tempfile.mkdtemp()
        csv_path = api.export_segment_table(result, os.path.join(folder, "pieces.csv"))
        json_path = api.export_segment_table(result, os.path.join(folder, "pieces.json"))
        with open(csv_path) as f:
            rows = list(csv.DictReader(io.StringIO(f.read())))
        with open(json_path) as f:
            data = json.load(f)
        self.assertEqual(len(rows), len(out.Geometry))
        self.assertEqual(len(data["rows"]), len(out.Geometry))
        for row, g in zip(rows, out.Geometry):
            p0, p1 = g.value(g.FirstParameter), g.value(g.LastParameter)
            self.assertLess(math.hypot(float(row["start_x"]) - p0.x, float(row["start_y"]) - p0.y),
                            1e-9)
            self.assertLess(math.hypot(float(row["end_x"]) - p1.x, float(row["end_y"]) - p1.y),
                            1e-9)
            self.assertAlmostEqual(float(row["length"]), g.length(), delta=2e-3)

    def test_closed_loop(self):
        sk = loop_sketch(self.doc)
        before = sketch_state(sk)
        spy = Spy()
        with spy.patch():
            out = freecad_elastica.fit_sketch_piecewise(sk, tolerance=0.1, samples=60)
        result, = spy.results
        self.assertTrue(result.closed)
        self.assertGreaterEqual(len(result.segments), 2)
        self.check_sketch(out, result, sk, closed=True)
        self.assertEqual(sketch_state(sk), before)


def legacy_piecewise(sketch, **options):
    """An ElasticaPiecewise, the piecewise feature older documents hold (new ones
    are ElasticaFit in piecewise mode), made as those documents made it."""
    from freecad_elastica.app import piecewise_feature
    obj = sketch.Document.addObject("Part::FeaturePython", "ElasticaPiecewise")
    piecewise_feature.ElasticaPiecewise(obj)
    obj.Source = (sketch, [])
    piecewise_feature.set_options(obj, piecewise_fit.options(**options))
    sketch.Document.recompute()
    return obj


class TestElasticaPiecewiseFeature(DocTestCase, PiecewiseChecks):
    def shape_checks(self, feat, result):
        edges = feat.Shape.Edges
        self.assertEqual(len(edges), len(result.segments))
        for edge, seg in zip(edges, result.segments):
            self.assertLessEqual(distance_curve_elastica(edge, seg, feat.Placement, n=1500),
                                 feat.SplineTolerance)

    def test_feature_refits_and_survives_reopen(self):
        sk = s_arcs_sketch(self.doc)
        spy = Spy()
        with spy.patch():
            feat = legacy_piecewise(sk, tolerance=0.05, samples=60)
        self.assertEqual(len(spy.results), 1)
        result = spy.results[0]
        self.assertEqual(feat.Proxy.__class__.__name__, "ElasticaPiecewise")
        self.assertEqual((feat.Tolerance, feat.SplineTolerance), (0.05, 1e-3))  # its own names
        self.assertNotIn("Mode", feat.PropertiesList)
        self.assertTrue(feat.Status.startswith("ok"), feat.Status)
        self.assertEqual(feat.Pieces, len(result.segments))
        self.shape_checks(feat, result)
        table = json.loads(feat.SegmentTable)
        self.assertEqual(len(table["rows"]), feat.Pieces)
        # save, reopen: the stored pieces rebuild the shape without fitting again
        path = os.path.join(tempfile.mkdtemp(), "pieces.FCStd")
        name = feat.Name
        self.doc.saveAs(path)
        App.closeDocument(self.doc.Name)
        self.doc = App.openDocument(path)
        feat, sk = self.doc.getObject(name), self.doc.getObject("SArcs")
        self.assertEqual(feat.Proxy.__class__.__name__, "ElasticaPiecewise")
        spy = Spy()
        with spy.patch():
            feat.touch()
            self.doc.recompute()
        self.assertEqual(spy.results, [])
        self.assertTrue(feat.Status.startswith("ok"), feat.Status)
        self.shape_checks(feat, result)
        # the source changes: it fits again and follows
        with spy.patch():
            sk.delGeometry(1)  # the second arc, now radius 35 (still tangent at (40, 40))
            sk.addGeometry(Part.ArcOfCircle(Part.Circle(V(75, 40, 0), V(0, 0, 1), 35),
                                            math.pi / 2, math.pi), False)
            self.doc.recompute()
        self.assertEqual(len(spy.results), 1)
        self.assertTrue(feat.Status.startswith("ok"), feat.Status)
        self.shape_checks(feat, spy.results[0])
        end = feat.Shape.Edges[-1]
        self.assertLess((end.valueAt(end.LastParameter) - V(75, 75, 0)).Length, 1e-6)
        csv_path = api.export_segment_table(feat, os.path.join(tempfile.mkdtemp(), "t.csv"))
        with open(csv_path) as f:
            self.assertEqual(len(list(csv.DictReader(f))), feat.Pieces)


class TestPiecewiseRefusals(DocTestCase):
    def setUp(self):
        super().setUp()
        self.doc.UndoMode = 1
        self.sketch = s_arcs_sketch(self.doc)
        self.doc.openTransaction("user work")
        self.box = self.doc.addObject("Part::Box", "Box")
        self.branch = self.doc.addObject("Sketcher::SketchObject", "Branch")
        self.branch.addGeometry([Part.LineSegment(V(0, 0, 0), V(10, 0, 0)),
                                 Part.LineSegment(V(10, 0, 0), V(20, 5, 0)),
                                 Part.LineSegment(V(10, 0, 0), V(20, -5, 0))], False)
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

    def test_bad_selections_leave_the_document_as_it_was(self):
        fs, mk = freecad_elastica.fit_sketch_piecewise, freecad_elastica.make_piecewise_fit
        self.refused("needs a Sketcher sketch", fs, self.box)
        self.refused("select one or more edges", mk, self.box)
        self.refused("branch", fs, self.branch)
        self.refused("branch", mk, self.branch)
        self.refused("unknown option", fs, self.sketch, smoothing=1)
        self.refused("continuity", mk, self.sketch, continuity="G3")
        self.refused("tolerance", fs, self.sketch, tolerance=-1)
        self.refused("csv or json", api.export_segment_table, self.sketch, "/tmp/t.xlsx")

    def known_fit(self):
        """The two arcs the sketch is made of, as a finished fit (no engine run)."""
        from freecad_elastica.app.piecewise_feature import _StoredResult
        from freecad_elastica.engine.continuous.circular_arc import CircularArc
        arcs = [CircularArc.through((0.0, 0.0), 0.0, 1 / 40, 20 * math.pi),
                CircularArc.through((40.0, 40.0), math.pi / 2, -1 / 30, 15 * math.pi)]
        data = {"pieces": [a.to_dict() for a in arcs], "closed": False, "continuity": "G1",
                "max_distance": 0.0, "converged": True, "message": ""}
        curve = piecewise_input.planar_curve(self.sketch, (), 60)
        return piecewise_fit.PlanarPiecewise(curve, _StoredResult(data), piecewise_fit.options())

    def test_failure_while_writing_rolls_back(self):
        real = piecewise_fit.write_sketch
        fit = self.known_fit()
        # the written B-splines follow the sketch's own arcs
        for g, (centre, radius) in zip(fit.bsplines, ((V(0, 40, 0), 40), (V(70, 40, 0), 30))):
            radii = [(g.value(u) - centre).Length for u in np.linspace(0, 1, 200)]
            self.assertLess(max(abs(r - radius) for r in radii), 1e-3)

        def half_written(*args, **kw):
            real(*args, **kw)
            raise ValueError("disk full")
        before = self.snapshot()
        with mock.patch.object(piecewise_fit, "write_sketch", side_effect=half_written):
            with self.assertRaises(ValueError):
                piecewise_api.write_piecewise_sketch(self.doc, fit)
        self.assertEqual(self.snapshot(), before)
        undo = self.doc.UndoCount
        name = piecewise_api.write_piecewise_sketch(self.doc, fit).Name
        self.assertEqual(self.doc.UndoCount, undo + 1)
        self.doc.undo()
        self.assertIsNone(self.doc.getObject(name))
