"""ElasticaFit's piecewise mode: recompute, pieces, the written sketch, migration, refusals.

The engine's result is caught by the spy of test_piecewise (the real engine
runs).  The sketch checks (one B-spline per piece within the spline
tolerance of its elastica, joins and their constraints read back from the
sketch, chain vs the source's own edges) are test_piecewise's; here the
source-to-chain direction is measured too, with OpenCascade's distToShape.
Fits are kept few and small (two or three arcs, 60 samples).
"""

import json
import math

import freecad_elastica
from freecad_elastica.app import piecewise_api

from .support import (Part, DocTestCase, bezier_sketch, distance_curve_elastica,
                      float_properties, sketch_state, tilted)
from .test_piecewise import PiecewiseChecks, Spy, loop_sketch, s_arcs_sketch

#: the properties the piecewise mode added to ElasticaFit
NEW_INPUTS = ("Mode", "FitTolerance", "Continuity", "HoldEnds", "NoInflection", "MaxCurvature",
              "MaxLength", "MaxSegments")
NEW_RESULTS = ("Pieces", "Closed", "MaxDistance", "SegmentTable", "PiecesData", "InputsKey")


def strict_json(text):
    """json.loads that refuses NaN and Infinity (not JSON, though Python writes them)."""
    def refuse(name):
        raise ValueError("non-standard JSON constant %s" % name)
    return json.loads(text, parse_constant=refuse)


class ModeChecks(PiecewiseChecks):
    def check_feature(self, feat, result, closed):
        self.assertEqual(feat.Proxy.__class__.__name__, "ElasticaFit")
        self.assertEqual((feat.Mode, feat.Kind), ("piecewise", "piecewise"))
        self.assertTrue(feat.Status.startswith("ok"), feat.Status)
        self.assertEqual(feat.Pieces, len(result.segments))
        self.assertEqual(feat.Closed, closed)
        self.assertAlmostEqual(feat.MaxDistance, result.max_distance, places=12)
        self.assertLessEqual(feat.MaxDistance, feat.FitTolerance)
        edges = feat.Shape.Edges
        self.assertEqual(len(edges), feat.Pieces)
        for edge, seg in zip(edges, result.segments):
            self.assertLessEqual(distance_curve_elastica(edge, seg, feat.Placement, n=1000),
                                 feat.Tolerance)
        table = strict_json(feat.SegmentTable)
        self.assertEqual([r["index"] for r in table["rows"]], list(range(feat.Pieces)))
        for name, value in float_properties(feat).items():
            self.assertTrue(math.isfinite(value), name)

    def check_source_covered(self, out, source, tolerance):
        """Every point of the source lies within ``tolerance`` of the written chain."""
        chain = Part.Compound([g.toShape() for g in out.Geometry])
        chain.Placement = out.Placement
        worst = max(chain.distToShape(Part.Vertex(p))[0]
                    for e in source.Shape.Edges for p in e.discretize(80))
        self.assertLessEqual(worst, tolerance)

    def written_sketch(self, feat, result, source, closed, continuity):
        out = piecewise_api.write_piecewise_sketch(self.doc, feat.Proxy.fit)
        self.check_sketch(out, result, source, closed, continuity)
        self.check_source_covered(out, source, feat.FitTolerance + feat.Tolerance)
        return out


class TestPiecewiseMode(DocTestCase, ModeChecks):
    def test_open_chain_modes_and_reopen(self):
        self.doc.UndoMode = 1
        sk = s_arcs_sketch(self.doc, tilted())
        before = sketch_state(sk)
        undo = self.doc.UndoCount
        spy = Spy()
        with spy.patch():
            feat = freecad_elastica.make_fit(sk, mode="piecewise", tolerance=0.05, samples=60)
        result, = spy.results
        self.assertEqual(self.doc.UndoCount, undo + 1)  # one undo step
        self.assertEqual(self.doc.UndoNames[0], "Fit Piecewise Elastica")
        self.assertGreaterEqual(len(result.segments), 2)
        self.assertEqual((feat.FitTolerance, feat.Samples, feat.Continuity), (0.05, 60, "G1"))
        self.check_feature(feat, result, closed=False)
        self.written_sketch(feat, result, sk, closed=False, continuity="G1")
        self.assertEqual(sketch_state(sk), before)
        # single mode: one elastica, the piecewise results cleared; back: no second engine run
        feat.Mode = "single"
        self.doc.recompute()
        self.assertTrue(feat.Status.startswith("ok"), feat.Status)
        self.assertNotEqual(feat.Kind, "piecewise")
        self.assertEqual((feat.Pieces, feat.SegmentTable, len(feat.Shape.Edges)), (0, "", 1))
        with spy.patch():
            feat.Mode = "piecewise"
            self.doc.recompute()
        self.assertEqual(len(spy.results), 1)
        self.check_feature(feat, result, closed=False)
        # save, reopen: the stored pieces rebuild the shape without fitting again
        feat = self.reopen(feat)
        with spy.patch():
            feat.touch()
            self.doc.recompute()
        self.assertEqual(len(spy.results), 1)
        self.check_feature(feat, result, closed=False)

    def test_closed_loop_g0_seam_and_undo(self):
        self.doc.UndoMode = 1
        sk = loop_sketch(self.doc)
        names = [o.Name for o in self.doc.Objects]
        spy = Spy()
        with spy.patch():
            feat = freecad_elastica.make_fit(sk, mode="piecewise", continuity="G0",
                                             tolerance=0.1, samples=60)
        result, = spy.results
        self.assertTrue(result.closed)
        self.check_feature(feat, result, closed=True)
        # one coincident constraint per join, the seam (last piece -> first) included
        out = self.written_sketch(feat, result, sk, closed=True, continuity="G0")
        self.assertEqual(out.ConstraintCount, feat.Pieces)
        self.assertEqual((out.Constraints[-1].First, out.Constraints[-1].Second),
                         (feat.Pieces - 1, 0))
        # a closed curve in single mode: a clear failure on the feature, no exception
        feat.Mode = "single"
        self.doc.recompute()
        self.assertEqual(feat.Kind, "failed")
        self.assertIn("closed", feat.Status)
        self.assertTrue(feat.Shape.isNull())
        feat.Mode = "piecewise"
        self.doc.recompute()
        self.assertTrue(feat.Status.startswith("ok"), feat.Status)
        # undo the sketch, then the feature: the document is as it was
        self.doc.undo()
        self.doc.undo()
        self.assertEqual([o.Name for o in self.doc.Objects], names)


class TestModeMigrationAndRefusals(DocTestCase):
    def test_old_document_gains_the_mode(self):
        sk = bezier_sketch(self.doc)
        feat = freecad_elastica.make_fit(sk, samples=60)
        for name in NEW_INPUTS + NEW_RESULTS:
            feat.removeProperty(name)  # as an ElasticaFit saved before the piecewise mode
        self.assertNotIn("Mode", feat.PropertiesList)
        feat = self.reopen(feat)
        for prop in NEW_INPUTS + NEW_RESULTS:
            self.assertIn(prop, feat.PropertiesList)
        # the documented defaults; the old inputs keep their values
        self.assertEqual((feat.Mode, feat.Continuity, feat.FitTolerance, feat.MaxSegments),
                         ("single", "G1", 0.05, 50))
        self.assertEqual(feat.getEnumerationsOfProperty("Mode"), ["single", "piecewise"])
        self.assertEqual((feat.Samples, feat.Tolerance), (60, 1e-3))
        feat.touch()
        self.doc.recompute()
        self.assertTrue(feat.Status.startswith("ok"), feat.Status)
        self.assertEqual(len(feat.Shape.Edges), 1)

    def test_refusals(self):
        self.doc.UndoMode = 1
        sk = bezier_sketch(self.doc)
        box = self.doc.addObject("Part::Box", "Box")
        helix = self.doc.addObject("Part::Feature", "Helix")
        helix.Shape = Part.makeHelix(10, 25, 8)
        self.doc.recompute()

        def refused(text, *args, **kw):
            before = ([o.Name for o in self.doc.Objects], self.doc.UndoCount)
            with self.assertRaises(ValueError) as ctx:
                freecad_elastica.make_fit(*args, **kw)
            self.assertIn(text, str(ctx.exception))
            self.assertEqual(([o.Name for o in self.doc.Objects], self.doc.UndoCount), before)
        refused("select one or more edges", box, mode="piecewise")
        refused("not planar", (helix, "Edge1"), mode="piecewise")
        refused("mode must be", sk, mode="blend")
        refused("continuity", sk, mode="piecewise", continuity="G3")
        refused("model must be", sk, mode="piecewise", model="spline")
        # discrete pieces have no G2 (test_piecewise_discrete_mode fits them): said on the
        # feature, no engine run
        feat = freecad_elastica.make_fit(sk, samples=40)
        spy = Spy()
        with spy.patch():
            feat.Model = "discrete"
            feat.Continuity = "G2"
            feat.Mode = "piecewise"
            self.doc.recompute()
        self.assertEqual(spy.results, [])
        self.assertEqual(feat.Kind, "failed")
        self.assertIn("G2 is not available with the discrete model", feat.Status)
        self.assertTrue(feat.Shape.isNull())


class TestWarmRecompute(DocTestCase, ModeChecks):
    """A pole dragged a little: the recompute refits the stored chain (issue 15, 6)."""

    def test_small_pole_move_refits_the_stored_chain(self):
        from .support import S_BEZIER, bezier_bspline
        sk = bezier_sketch(self.doc, S_BEZIER)
        feat = freecad_elastica.make_fit(sk, mode="piecewise", tolerance=0.1, samples=200)
        first_pieces = feat.Pieces
        self.assertGreaterEqual(first_pieces, 2)
        moved = [list(p) for p in S_BEZIER]
        moved[1][1] += 0.4                 # 0.4 mm of a ~150 mm curve
        spy = Spy()
        with spy.patch():
            sk.Geometry = [bezier_bspline(moved)]
            self.doc.recompute()
        result, = spy.results
        self.assertTrue(result.message.startswith("refitted from the start chain"), result.message)
        self.assertEqual(result.single_fits, 0)
        self.assertEqual(feat.Pieces, first_pieces)
        self.check_feature(feat, result, False)
        self.check_source_covered(piecewise_api.write_piecewise_sketch(self.doc, feat.Proxy.fit),
                                  sk, feat.FitTolerance + feat.Tolerance)
        # a changed option searches afresh (a looser tolerance may need fewer pieces)
        spy = Spy()
        with spy.patch():
            feat.FitTolerance = 0.5
            self.doc.recompute()
        result, = spy.results
        self.assertFalse(result.message.startswith("refitted"), result.message)
        self.assertGreater(result.single_fits, 0)
