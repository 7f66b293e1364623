"""ElasticaFit in the property editor: units, groups, what applies; older documents migrate."""

import unittest

import freecad_elastica
from tests.freecad import support
from tests.freecad.test_piecewise import s_arcs_sketch


def hidden(obj, name):
    return "Hidden" in obj.getEditorMode(name)


class PropertyLayoutTest(support.DocTestCase):
    def test_lengths_carry_their_unit(self):
        feat = freecad_elastica.make_fit(support.bezier_sketch(self.doc))
        self.doc.recompute()
        for name in ("Tolerance", "FitTolerance", "MaxLength", "FitDistance", "Deviation",
                     "MaxDistance"):
            self.assertEqual(feat.getTypeIdOfProperty(name), "App::PropertyLength", name)
        self.assertEqual(feat.Tolerance.UserString, "1.00 µm")  # was "0.00" as a float
        self.assertAlmostEqual(feat.FitDistance.Value, feat.Proxy.fit.values()["FitDistance"],
                               places=12)
        # the curve's parameters stay numbers scripts can compute with
        self.assertIsInstance(feat.Length, float)
        self.assertIsInstance(feat.S, float)

    def test_groups_and_what_applies(self):
        feat = freecad_elastica.make_fit(support.bezier_sketch(self.doc))
        self.doc.recompute()
        groups = {n: feat.getGroupOfProperty(n) for n in ("Source", "Samples", "Tolerance",
                                                            "FitTolerance", "Continuity", "k",
                                                            "MaxDistance")}
        self.assertEqual(groups, {"Source": "Fit", "Samples": "Fit", "Tolerance": "Fit",
                                  "FitTolerance": "Piecewise", "Continuity": "Piecewise",
                                  "k": "Result", "MaxDistance": "Result"})
        self.assertTrue(hidden(feat, "FitTolerance") and hidden(feat, "Pieces"))
        self.assertTrue(hidden(feat, "h") and hidden(feat, "Segments"))  # continuous model
        self.assertFalse(hidden(feat, "FixTangents") or hidden(feat, "s0"))
        self.assertIn("ReadOnly", feat.getEditorMode("k"))
        feat.Mode = "piecewise"
        self.assertFalse(hidden(feat, "FitTolerance") or hidden(feat, "Pieces"))
        self.assertTrue(hidden(feat, "FixTangents") and hidden(feat, "s0") and hidden(feat, "R4"))
        self.assertIn("ReadOnly", feat.getEditorMode("Pieces"))

    def test_older_document_gains_units_and_groups(self):
        sk = s_arcs_sketch(self.doc)
        feat = freecad_elastica.make_piecewise_fit(sk, tolerance=0.05)
        self.doc.recompute()
        # as written before: plain floats in one "Elastica" group
        for name, value in (("FitTolerance", 0.07), ("Tolerance", 0.002), ("MaxDistance", 0.01)):
            group = "Result" if name == "MaxDistance" else "Elastica"
            feat.removeProperty(name)
            feat.addProperty("App::PropertyFloat", name, group, "old")
            setattr(feat, name, value)
        feat.setGroupOfProperty("Continuity", "Elastica")
        feat = self.reopen(feat)
        self.assertEqual(feat.getTypeIdOfProperty("FitTolerance"), "App::PropertyLength")
        self.assertEqual(feat.getTypeIdOfProperty("MaxDistance"), "App::PropertyLength")
        self.assertAlmostEqual(feat.FitTolerance.Value, 0.07, places=12)
        self.assertAlmostEqual(feat.Tolerance.Value, 0.002, places=12)
        self.assertEqual(feat.getGroupOfProperty("FitTolerance"), "Piecewise")
        self.assertEqual(feat.getGroupOfProperty("Continuity"), "Piecewise")
        self.assertFalse(hidden(feat, "FitTolerance"))  # piecewise mode
        self.doc.recompute()
        self.assertTrue(feat.Status.startswith("ok"), feat.Status)
        self.assertLessEqual(feat.MaxDistance, feat.FitTolerance)


if __name__ == "__main__":
    unittest.main()
