"""Output sketches that follow their parametric feature (app/sketch_follow, issue 13 Deliver 7).

A sketch written with its feature ("sketch and parametric feature") is rewritten whenever
the feature fits anew: after an edit of the source it shows the feature's new curve (checked
point by point against the feature's own shape), nothing is left Touched, a cleared link or a
failed fit leaves the sketch as it was, and the link survives save and reopen.
"""

import freecad_elastica
from freecad_elastica.app import sketch_follow

from .support import App, Part, V, DocTestCase, S_BEZIER, bezier_bspline, bezier_sketch, sketch_state
from .test_piecewise import s_arcs_sketch


def gap(a, b, n=40):
    """Largest distance from points along shape ``a``'s edges to shape ``b``."""
    worst = 0.0
    for edge in a.Edges:
        for p in edge.discretize(n):
            worst = max(worst, b.distToShape(Part.Vertex(p))[0])
    return worst


def touched(doc):
    return [o.Name for o in doc.Objects if "Touched" in o.State]


class TestSketchFollows(DocTestCase):
    def follower(self, source, mode="single", **options):
        if mode == "single":
            feature = freecad_elastica.make_fit(source, **options)
            sketch = freecad_elastica.fit_sketch(source, **options)
        else:
            feature = freecad_elastica.make_piecewise_fit(source, **options)
            sketch = freecad_elastica.fit_sketch_piecewise(source, **options)
        sketch_follow.attach(sketch, feature)
        self.doc.recompute()
        self.assertEqual(sketch_follow.followers(feature), [sketch])
        return feature, sketch

    def check_shows(self, feature, sketch, tol=1e-6):
        self.assertLess(gap(feature.Shape, sketch.Shape), tol)
        self.assertLess(gap(sketch.Shape, feature.Shape), tol)

    def test_single_fit_sketch_follows_a_source_edit(self):
        src = bezier_sketch(self.doc)
        feature, sketch = self.follower(src, tolerance=5e-4)
        self.check_shows(feature, sketch)
        before = sketch_state(sketch)
        src.delGeometry(0)
        src.addGeometry(bezier_bspline(S_BEZIER), False)
        self.doc.recompute()
        self.assertTrue(feature.Status.startswith("ok"), feature.Status)
        self.assertNotEqual(sketch_state(sketch), before)      # it did change ...
        self.check_shows(feature, sketch)                      # ... to the feature's new curve
        self.assertEqual(touched(self.doc), [])

    def test_cleared_link_and_failed_fit_leave_the_sketch_alone(self):
        src = bezier_sketch(self.doc)
        feature, sketch = self.follower(src)
        kept = sketch_state(sketch)
        src.addGeometry(Part.LineSegment(V(100, 0, 0), V(0, 0, 0)), False)   # now closed
        self.doc.recompute()
        self.assertEqual(feature.Kind, "failed")
        self.assertEqual(sketch_state(sketch), kept)
        src.delGeometry(1)
        self.doc.recompute()
        self.check_shows(feature, sketch)
        sketch.FollowsFit = None                               # the designer's sketch again
        kept = sketch_state(sketch)
        src.delGeometry(0)
        src.addGeometry(bezier_bspline(S_BEZIER), False)
        self.doc.recompute()
        self.assertTrue(feature.Status.startswith("ok"), feature.Status)
        self.assertEqual(sketch_state(sketch), kept)
        self.assertGreater(gap(feature.Shape, sketch.Shape), 1.0)

    def test_piecewise_sketch_follows_and_survives_reopen(self):
        src = s_arcs_sketch(self.doc)
        feature, sketch = self.follower(src, mode="piecewise", tolerance=0.05, samples=60)
        self.check_shows(feature, sketch)
        names = feature.Name, src.Name
        sketch = self.reopen(sketch)
        feature, src = (self.doc.getObject(n) for n in names)
        self.assertEqual(sketch.FollowsFit.Name, feature.Name)
        src.delGeometry(1)     # the second arc, now radius 35 (still tangent at (40, 40))
        src.addGeometry(Part.ArcOfCircle(Part.Circle(V(75, 40, 0), V(0, 0, 1), 35),
                                         3.141592653589793 / 2, 3.141592653589793), False)
        self.doc.recompute()
        self.assertTrue(feature.Status.startswith("ok"), feature.Status)
        self.assertEqual(sketch.GeometryCount, feature.Pieces)
        self.check_shows(feature, sketch)
        self.assertEqual(touched(self.doc), [])
