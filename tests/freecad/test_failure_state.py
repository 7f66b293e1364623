"""A feature that cannot recompute carries FreeCAD's error state, and says why."""

import unittest

import freecad_elastica
from tests.freecad import support
from tests.freecad.test_design import two_edge_sketch
from tests.freecad.test_piecewise import s_arcs_sketch


class FailureStateTest(support.DocTestCase):
    def assert_failed(self, feat, words):
        self.assertIn("Invalid", feat.State)
        self.assertFalse(feat.isValid())
        self.assertTrue(feat.Status.startswith("failed: "), feat.Status)
        self.assertIn(words, feat.Status)
        self.assertIn(words, feat.getStatusString())  # what the tree's tooltip shows
        self.assertTrue(feat.Shape.isNull())

    def assert_recovered(self, feat):
        self.assertTrue(feat.isValid(), feat.getStatusString())
        self.assertNotIn("Invalid", feat.State)
        self.assertNotIn("Touched", feat.State)
        self.assertTrue(feat.Status.startswith("ok"), feat.Status)
        self.assertFalse(feat.Shape.isNull())

    def test_single_fit_without_source_edges_then_recovered(self):
        sk = support.bezier_sketch(self.doc)
        feat = freecad_elastica.make_fit(sk)
        self.doc.recompute()
        self.assert_recovered(feat)
        geo = sk.Geometry[0]
        sk.delGeometry(0)
        self.doc.recompute()
        self.assert_failed(feat, "no edges")
        sk.addGeometry(geo, False)
        self.doc.recompute()
        self.assert_recovered(feat)

    def test_piecewise_mode_failure(self):
        sk = s_arcs_sketch(self.doc)
        feat = freecad_elastica.make_piecewise_fit(sk, tolerance=0.05)
        self.doc.recompute()
        self.assert_recovered(feat)
        feat.FitTolerance = 0.0  # the property editor lets a user type this
        self.doc.recompute()
        self.assert_failed(feat, "tolerance")

    def test_design_whose_edge_went_away(self):
        sk = two_edge_sketch(self.doc)
        feat = freecad_elastica.make_design((sk, "Edge1"), (sk, "Edge2"), N=12)
        self.doc.recompute()
        self.assert_recovered(feat)
        sk.delGeometry(1)
        self.doc.recompute()
        self.assertIn("Invalid", feat.State)
        self.assertTrue(feat.Status.startswith("failed: "), feat.Status)
        self.assertTrue(feat.Shape.isNull())


if __name__ == "__main__":
    unittest.main()
