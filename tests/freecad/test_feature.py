"""The parametric ElasticaFit: results, recompute on source change, save and reopen."""

import math
import os
import tempfile

import freecad_elastica
from freecad_elastica.app import edges_in

from .support import (App, Part, V, DocTestCase, S_BEZIER, bezier_bspline, bezier_sketch,
                      distance_curve_elastica, engine_fit, float_properties, sketch_state, tilted)

PARAMS = ("k", "s0", "ell", "S", "phi", "x0", "y0")


def sketch_fit(sketch, samples=100, **kw):
    """The engine's own fit of the samples the feature takes (independent path)."""
    curve = edges_in.planar_curve(sketch, (), samples)
    return engine_fit(curve.points, **kw), curve.placement


class TestElasticaFit(DocTestCase):
    def check_against_engine(self, fit, sketch):
        ref, placement = sketch_fit(sketch, fit.Samples)
        el = ref.elastica
        for name in PARAMS:
            want = getattr(el, name)
            if name == "k" and math.isinf(want):
                self.assertEqual(fit.Kind, "arc")
                self.assertEqual(fit.k, -1.0)
            else:
                self.assertAlmostEqual(getattr(fit, name), want, places=9, msg=name)
        self.assertAlmostEqual(fit.Length, el.length, places=6)
        self.assertAlmostEqual(fit.R4, ref.R4, places=12)
        self.assertLessEqual(fit.Deviation, fit.Tolerance)
        self.assertLessEqual(distance_curve_elastica(fit.Shape.Edges[0], ref, placement),
                             fit.Tolerance)
        for name, value in float_properties(fit).items():
            self.assertTrue(math.isfinite(value), name)
        return ref

    def test_make_fit_results(self):
        sk = bezier_sketch(self.doc, placement=tilted())
        before = sketch_state(sk)
        fit = freecad_elastica.make_fit(sk)
        self.assertEqual(fit.TypeId, "Part::FeaturePython")
        self.assertEqual(fit.Proxy.__class__.__name__, "ElasticaFit")
        self.assertEqual(fit.Status[:2], "ok")
        self.check_against_engine(fit, sk)
        self.assertEqual(sketch_state(sk), before)
        self.assertEqual(fit.Source[0], sk)

    def test_recompute_when_source_changes(self):
        sk = bezier_sketch(self.doc)
        fit = freecad_elastica.make_fit(sk, tolerance=5e-4)
        old = {n: getattr(fit, n) for n in PARAMS}
        sk.delGeometry(0)
        sk.addGeometry(bezier_bspline(S_BEZIER), False)
        self.doc.recompute()
        self.assertNotAlmostEqual(fit.S, old["S"], places=3)
        self.check_against_engine(fit, sk)

    def test_option_change_refits(self):
        sk = bezier_sketch(self.doc)
        fit = freecad_elastica.make_fit(sk)
        fit.FixEndpoints = True
        self.doc.recompute()
        edge = fit.Shape.Edges[0]
        ends = sorted((round(v.Point.x, 6), round(v.Point.y, 6)) for v in edge.Vertexes)
        self.assertEqual(ends, [(0.0, 0.0), (100.0, 0.0)])

    def test_save_close_reopen_recompute(self):
        sk = bezier_sketch(self.doc, placement=tilted())
        fit = freecad_elastica.make_fit(sk, samples=60, tolerance=2e-4)
        values = {n: getattr(fit, n) for n in PARAMS + ("Deviation", "R4", "Samples", "Tolerance")}
        names = (fit.Name, sk.Name)
        path = os.path.join(tempfile.mkdtemp(), "fit.FCStd")
        self.doc.saveAs(path)
        App.closeDocument(self.doc.Name)
        self.doc = App.openDocument(path)
        fit, sk = (self.doc.getObject(n) for n in names)
        for n, v in values.items():  # FCStd keeps floats to 12 significant digits
            self.assertLessEqual(abs(getattr(fit, n) - v), 1e-11 * max(1.0, abs(v)), n)
        self.assertEqual(fit.Proxy.__class__.__name__, "ElasticaFit")
        fit.touch()
        self.doc.recompute()
        self.assertEqual(fit.Status[:2], "ok")
        self.check_against_engine(fit, sk)
        # it still follows its source after reopening
        sk.delGeometry(0)
        sk.addGeometry(bezier_bspline([(0, 0), (20, 50), (80, 45), (100, 20)]), False)
        self.doc.recompute()
        self.check_against_engine(fit, sk)

    def test_failed_recompute_is_clean(self):
        sk = bezier_sketch(self.doc)
        fit = freecad_elastica.make_fit(sk)
        sk.addGeometry(Part.LineSegment(V(100, 0, 0), V(0, 0, 0)), False)  # now closed
        self.doc.recompute()
        self.assertEqual(fit.Kind, "failed")
        self.assertIn("closed", fit.Status)
        self.assertTrue(fit.Shape.isNull())
        for name, value in float_properties(fit).items():
            self.assertTrue(math.isfinite(value), name)

    def test_edge_of_part_shape(self):
        feat = self.doc.addObject("Part::Feature", "Curve")
        edge = bezier_bspline(S_BEZIER).toShape()
        edge.Placement = App.Placement(V(0, 0, 5), App.Rotation(V(1, 1, 0), 40))
        feat.Shape = edge
        self.doc.recompute()
        fit = freecad_elastica.make_fit((feat, ["Edge1"]))
        self.assertEqual(fit.Status[:2], "ok")
        self.assertLessEqual(fit.Deviation, 1e-3)
        curve = edges_in.planar_curve(feat, ["Edge1"], 100)
        ref = engine_fit(curve.points)
        self.assertLessEqual(distance_curve_elastica(fit.Shape.Edges[0], ref, curve.placement), 1e-3)

    def test_exact_arc_and_line_conventions(self):
        arc = self.doc.addObject("Sketcher::SketchObject", "Arc")
        arc.addGeometry(Part.ArcOfCircle(Part.Circle(V(0, 0, 0), V(0, 0, 1), 40), 0.3, 2.2), False)
        line = self.doc.addObject("Sketcher::SketchObject", "Line")
        line.addGeometry(Part.LineSegment(V(5, 5, 0), V(65, 35, 0)), False)
        self.doc.recompute()
        fit = freecad_elastica.make_fit(arc)
        # k = inf is stored as -1 (never inf); S is the radius, |ell| the swept angle
        self.assertEqual((fit.Kind, fit.k), ("arc", -1.0))
        self.assertAlmostEqual(fit.S, 40.0, places=6)
        self.assertAlmostEqual(abs(fit.ell), 1.9, places=6)
        self.assertAlmostEqual(fit.Length, 76.0, places=6)
        fit = freecad_elastica.make_fit(line)
        self.assertEqual((fit.Kind, fit.k), ("line", 0.0))
        self.assertAlmostEqual(fit.Length, math.hypot(60, 30), places=6)
        for obj in self.doc.Objects:
            for name, value in float_properties(obj).items():
                self.assertTrue(math.isfinite(value), name)

    def test_discrete_feature(self):
        sk = bezier_sketch(self.doc)
        fit = freecad_elastica.make_fit(sk, model="discrete", samples=30)
        self.assertEqual(fit.Kind, "discrete")
        self.assertGreater(fit.h, 0)
        self.assertEqual((fit.s0, fit.ell, fit.S), (0.0, 0.0, 0.0))
        self.assertAlmostEqual(fit.Length, 29 * fit.h, places=9)
        for name, value in float_properties(fit).items():
            self.assertTrue(math.isfinite(value), name)
