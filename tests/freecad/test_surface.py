"""Rationalize Surface: a B-spline wave roof cut by parallel planes, its sections fitted as one family.

Expectations are computed independently of the product: the planes' offsets
from the roof's known extent, the sections by slicing the source face again
with OpenCascade, distances with ``distToShape`` on the written edges and
faces.  The roof is z = A(y)·sin(2πx/λ) over x in [0, 125], y in [0, 60]
(1.25 waves, amplitude growing with y), cut by planes normal to Y.  Runtime:
one 2-piece family (~15 s) shared by the read-only checks, and gentle
one-piece roofs (half a wave, ~1 s each) for the rest.
"""

import csv
import io
import math
import os
import tempfile
import unittest

import numpy as np

from freecad_elastica.app import api, surface_sections
from freecad_elastica.app.errors import FitInputError

from .support import App, Part, V, DocTestCase

NORMAL = (0.0, 1.0, 0.0)
WIDTH = 60.0
COUNT, SAMPLES, TOL = 5, 40, 0.3
#: half a wave over the roof: one piece per section, about a second per family
GENTLE = dict(a0=2.0, a1=1.0, wave=250.0)


def wave_face(a0=5.0, a1=2.0, length=125.0, wave=100.0, nx=13, ny=5):
    """The roof z = (a0 + a1·y/W)·sin(2πx/λ): a B-spline surface through a grid of its points."""
    grid = [[V(length * i / (nx - 1), WIDTH * j / (ny - 1),
               (a0 + a1 * j / (ny - 1)) * math.sin(2 * math.pi * (length * i / (nx - 1)) / wave))
             for j in range(ny)] for i in range(nx)]
    surface = Part.BSplineSurface()
    surface.interpolate(grid)
    return surface.toShape()


def roof(doc, name="Roof", **kw):
    obj = doc.addObject("Part::Feature", name)
    obj.Shape = wave_face(**kw)
    doc.recompute()
    return obj


def expected_offsets(count):
    """The planes y = d: the roof spans y in [0, W]; 2 % of it is left free at each end."""
    return np.linspace(0.02 * WIDTH, 0.98 * WIDTH, count)


def parts(obj):
    """(edges, faces) directly in the feature's compound."""
    children = obj.Shape.childShapes()
    return ([c for c in children if c.ShapeType == "Edge"],
            [c for c in children if c.ShapeType == "Face"])


def by_plane(edges, offsets):
    """Edges grouped by the plane y = d they lie in (index into ``offsets``)."""
    groups = {}
    for e in edges:
        y = np.array([p.y for p in e.discretize(Number=9)])
        groups.setdefault(int(np.argmin(np.abs(offsets - y.mean()))), []).append(e)
    return groups


def two_way_distance(a, b, n=120):
    """Largest distance from points of shape ``a``'s edges to ``b`` and back."""
    far = 0.0
    for x, y in ((a, b), (b, a)):
        for e in x.Edges:
            for p in e.discretize(Number=n):
                far = max(far, y.distToShape(Part.Vertex(p))[0])
    return far


class TestRationalizedRoof(unittest.TestCase):
    """One family fitted once; read-only checks on it."""

    @classmethod
    def setUpClass(cls):
        cls.doc = App.newDocument("ElasticaSurfaceTest")
        cls.doc.UndoMode = 1
        cls.src = roof(cls.doc)
        cls.before = set(o.Name for o in cls.doc.Objects)
        cls.undo = cls.doc.UndoCount
        cls.obj = api.rationalize_face((cls.src, "Face1"), NORMAL, COUNT, TOL, samples=SAMPLES)
        cls.offsets = expected_offsets(COUNT)

    @classmethod
    def tearDownClass(cls):
        App.closeDocument(cls.doc.Name)

    def test_result_properties(self):
        o = self.obj
        self.assertTrue(o.Status.startswith("ok"), o.Status)
        self.assertTrue(o.Converged)
        self.assertEqual(o.SectionCount, COUNT)
        self.assertGreaterEqual(o.Pieces, 2)  # 1.25 waves within 0.3 mm need two blades
        self.assertLessEqual(o.MaxDistance.Value, TOL)
        self.assertNotIn("Invalid", o.State)
        self.assertTrue(o.Shape.isValid())

    def test_one_object_added_in_one_undo_step(self):
        self.assertEqual(set(o.Name for o in self.doc.Objects) - self.before, {self.obj.Name})
        self.assertEqual(self.doc.UndoCount, self.undo + 1)

    def test_every_section_has_the_same_pieces_in_its_plane(self):
        edges, _ = parts(self.obj)
        self.assertEqual(len(edges), COUNT * self.obj.Pieces)
        groups = by_plane(edges, self.offsets)
        self.assertEqual(sorted(groups), list(range(COUNT)))
        self.assertEqual({len(g) for g in groups.values()}, {self.obj.Pieces})
        for j, group in groups.items():
            for e in group:
                off = [abs(p.y - self.offsets[j]) for p in e.discretize(Number=50)]
                self.assertLess(max(off), 1e-7, (j, max(off)))

    def test_pieces_within_tolerance_of_the_sections(self):
        face = self.src.Shape.Faces[0]
        groups = by_plane(parts(self.obj)[0], self.offsets)
        for j, d in enumerate(self.offsets):
            wires = face.slice(V(*NORMAL), float(d))  # the section, cut again here
            self.assertEqual(len(wires), 1)
            far = two_way_distance(wires[0], Part.Compound(groups[j]))
            self.assertLessEqual(far, TOL, (j, far))

    def test_pieces_join_and_run_the_same_way(self):
        groups = by_plane(parts(self.obj)[0], self.offsets)
        for j, group in groups.items():
            ends = sorted((e.Vertexes[0].Point.x, e.Vertexes[-1].Point.x) for e in group)
            self.assertLess(ends[0][0], 1.0, j)          # the chain starts at x = 0 ...
            self.assertGreater(ends[-1][1], 124.0, j)    # ... and ends at x = 125
            for (_, b), (a, _) in zip(ends, ends[1:]):
                self.assertAlmostEqual(a, b, delta=1e-6)  # joined (G1: the same point)

    def test_lofts_follow_the_face(self):
        _, faces = parts(self.obj)
        self.assertEqual(len(faces), self.obj.Pieces)
        self.assertGreater(self.obj.LoftDeviation.Value, 0.0)
        self.assertLessEqual(self.obj.LoftDeviation.Value, 2 * TOL)
        # independently: points of the source face halfway between two planes, to the lofts
        skin = Part.Compound(faces)
        face = self.src.Shape.Faces[0]
        y = 0.5 * (self.offsets[1] + self.offsets[2])
        for p in face.slice(V(*NORMAL), float(y))[0].discretize(Number=40):
            self.assertLessEqual(skin.distToShape(Part.Vertex(p))[0], 2 * TOL)

    def test_blade_table(self):
        rows = list(csv.DictReader(io.StringIO(self.obj.Table)))
        self.assertEqual(len(rows), COUNT * self.obj.Pieces)
        self.assertEqual(sorted({int(r["section"]) for r in rows}), list(range(COUNT)))
        self.assertEqual(sorted({int(r["piece"]) for r in rows}), list(range(self.obj.Pieces)))
        path = os.path.join(tempfile.mkdtemp(), "blades.csv")
        api.export_surface_table(self.obj, path)
        with open(path, encoding="utf-8") as f:
            self.assertEqual(f.read(), self.obj.Table)

    def test_unchanged_recompute_does_not_refit(self):
        from unittest import mock
        from freecad_elastica.app import surface_fit
        with mock.patch.object(surface_fit, "run_engine", side_effect=AssertionError("refit")):
            self.obj.touch()
            self.doc.recompute()
        self.assertTrue(self.obj.Status.startswith("ok"), self.obj.Status)


class TestSections(unittest.TestCase):
    """The cut alone (no engine): planes, one basis, orientation, the inverse map, wires."""

    def test_planes_basis_and_inverse_map(self):
        face = wave_face()
        secs = surface_sections.cut(face, (0, 2, 0), count=4, samples=30)
        np.testing.assert_allclose(secs.offsets, expected_offsets(4), atol=1e-6)
        np.testing.assert_allclose(secs.normal, [0, 1, 0])
        np.testing.assert_allclose(secs.u, [1, 0, 0])
        np.testing.assert_allclose(secs.v, np.cross([0, 1, 0], [1, 0, 0]))
        for i in range(len(secs)):
            np.testing.assert_allclose(secs.to_3d(i, secs.points2[i]), secs.points3[i], atol=1e-9)
            pl = secs.placement(i)
            back = np.array([tuple(pl.multVec(V(x, y, 0))) for x, y in secs.points2[i]])
            np.testing.assert_allclose(back, secs.points3[i], atol=1e-9)
            self.assertLess(secs.points2[i][0, 0], secs.points2[i][-1, 0])  # all run +x

    def test_reversed_face_gives_the_same_orientation(self):
        face = wave_face()
        ref = surface_sections.cut(face, NORMAL, count=3, samples=20)
        rev = surface_sections.cut(face.reversed(), NORMAL, count=3, samples=20)
        for a, b in zip(ref.points2, rev.points2):
            np.testing.assert_allclose(a[[0, -1]], b[[0, -1]], atol=1e-6)

    def test_tilted_normal(self):
        n = np.array([0.3, 1.0, 0.2]) / np.linalg.norm([0.3, 1.0, 0.2])
        secs = surface_sections.cut(wave_face(), tuple(n), count=3, samples=20)
        for i, d in enumerate(secs.offsets):
            np.testing.assert_allclose(secs.points3[i] @ n, d, atol=1e-6)
        self.assertAlmostEqual(float(secs.u @ n), 0.0)
        self.assertAlmostEqual(float(np.cross(secs.u, secs.v) @ n), 1.0)
        for i in range(len(secs)):  # the placement maps the plane's 2-D points back
            pl = secs.placement(i)
            back = np.array([tuple(pl.multVec(V(x, y, 0))) for x, y in secs.points2[i]])
            np.testing.assert_allclose(back, secs.points3[i], atol=1e-9)

    def test_several_wires_take_the_longest_and_warn(self):
        face = wave_face()
        hole = Part.makeCylinder(10, 40, V(40, 30, -20))
        holed = face.cut(hole).Faces[0]
        secs = surface_sections.cut(holed, NORMAL, count=3, samples=20)  # the middle plane: y = 30
        self.assertEqual(len(secs.warnings), 1)
        self.assertIn("plane 1 cuts the face in 2 wires", secs.warnings[0])
        self.assertAlmostEqual(secs.wires[1].Length, max(w.Length for w in holed.slice(V(*NORMAL), 30.0)))

    def test_spacing(self):
        # 96 % of the 60 mm width is 57.6 mm: 6 planes 10 mm apart, centred at y = 30
        secs = surface_sections.cut(wave_face(), NORMAL, spacing=10.0, samples=20)
        np.testing.assert_allclose(secs.offsets, [5, 15, 25, 35, 45, 55], atol=1e-6)
        with self.assertRaises(FitInputError):
            surface_sections.cut(wave_face(), NORMAL, spacing=59.0, samples=20)

    def test_default_normal_cuts_along_the_long_side(self):
        self.assertEqual(surface_sections.default_normal(wave_face()), (0.0, 1.0, 0.0))


class TestSurfaceFeature(DocTestCase):
    """Gentle roofs (one piece each section): recompute, undo, failures."""

    def make(self, src, **kw):
        args = dict(normal=NORMAL, count=3, tolerance=TOL, samples=30)
        args.update(kw)
        return api.rationalize_face((src, "Face1"), **args)

    def test_recompute_follows_the_face(self):
        src = roof(self.doc, **GENTLE)
        obj = self.make(src)
        peak = max(p.z for e in parts(obj)[0] for p in e.discretize(Number=60))
        src.Shape = wave_face(**dict(GENTLE, a0=4.0, a1=2.0))  # twice the amplitude
        self.doc.recompute()
        self.assertTrue(obj.Status.startswith("ok"), obj.Status)
        self.assertNotIn("Invalid", obj.State)
        new_peak = max(p.z for e in parts(obj)[0] for p in e.discretize(Number=60))
        self.assertAlmostEqual(new_peak / peak, 2.0, delta=0.1)
        groups = by_plane(parts(obj)[0], expected_offsets(3))
        for j, d in enumerate(expected_offsets(3)):
            wire = src.Shape.Faces[0].slice(V(*NORMAL), float(d))[0]
            self.assertLessEqual(two_way_distance(wire, Part.Compound(groups[j])), TOL)
        # a bad property: Invalid with the reason, the shape emptied
        obj.Sections = 1
        self.doc.recompute()
        self.assertIn("Invalid", obj.State)
        self.assertTrue(obj.Status.startswith("failed") and "at least 2" in obj.Status, obj.Status)
        self.assertTrue(obj.Shape.isNull())
        obj.Sections = 3  # and back
        self.doc.recompute()
        self.assertTrue(obj.Status.startswith("ok"), obj.Status)

    def test_a_small_face_edit_refits_from_the_stored_chains(self):
        src = roof(self.doc, **GENTLE)
        obj = self.make(src)
        src.Shape = wave_face(**dict(GENTLE, a0=GENTLE["a0"] * 1.01, a1=GENTLE["a1"] * 1.01))
        self.doc.recompute()
        self.assertTrue(obj.Status.startswith("ok"), obj.Status)
        result = obj.Proxy.fit.result
        self.assertEqual(result.warm, [True] * len(result.sections))   # no cold fit
        self.assertLessEqual(result.max_distance, TOL)

    def test_spacing_and_reopen(self):
        src = roof(self.doc, **GENTLE)
        obj = self.make(src, spacing=20.0)  # 57.6 mm: planes at y = 10, 30, 50
        self.assertEqual((obj.SectionCount, obj.Spacing.Value), (3, 20.0))
        ys = sorted(by_plane(parts(obj)[0], np.array([10.0, 30.0, 50.0])))
        self.assertEqual(ys, [0, 1, 2])
        table, n_edges = obj.Table, len(parts(obj)[0])
        obj = self.reopen(obj, "surface.FCStd")
        self.assertEqual(type(obj.Proxy).__name__, "ElasticaSurface")
        self.assertEqual((obj.Table, len(parts(obj)[0])), (table, n_edges))
        obj.touch()
        self.doc.recompute()  # fits again (nothing kept in memory across a reopen)
        self.assertTrue(obj.Status.startswith("ok"), obj.Status)
        self.assertEqual(len(parts(obj)[0]), n_edges)

    def test_unequal_piece_counts_show_pieces_without_lofts(self):
        import dataclasses
        from unittest import mock
        from freecad_elastica.app import surface_fit
        real = surface_fit.run_engine

        def unequal(*args, **kw):  # the engine's answer as if the counts had stayed unequal
            return dataclasses.replace(real(*args, **kw), pieces=None, converged=False,
                                       message="the sections could not all be given 2 pieces")
        src = roof(self.doc, **GENTLE)
        with mock.patch.object(surface_fit, "run_engine", side_effect=unequal):
            obj = self.make(src)
        self.assertTrue(obj.Status.startswith("not converged: the sections could not"), obj.Status)
        self.assertNotIn("Invalid", obj.State)
        edges, faces = parts(obj)
        self.assertEqual((len(edges), len(faces), obj.Pieces, obj.LoftDeviation.Value),
                         (3, 0, 0, 0.0))
        self.assertIn("no lofts", obj.Status)

    def test_undo_removes_the_feature_and_keeps_the_source(self):
        self.doc.UndoMode = 1
        src = roof(self.doc, **GENTLE)
        probe = [tuple(p) for p in src.Shape.Faces[0].Edges[0].discretize(Number=7)]
        area = src.Shape.Area
        names = set(o.Name for o in self.doc.Objects)
        undo = self.doc.UndoCount
        name = self.make(src).Name
        self.assertEqual(self.doc.UndoCount, undo + 1)
        self.assertEqual([tuple(p) for p in src.Shape.Faces[0].Edges[0].discretize(Number=7)],
                         probe)
        self.assertEqual(src.Shape.Area, area)
        self.doc.undo()
        self.assertIsNone(self.doc.getObject(name))
        self.assertEqual(set(o.Name for o in self.doc.Objects), names)

    def test_placed_source(self):
        """The source's Placement moves its face: the planes and pieces follow it."""
        src = roof(self.doc, **GENTLE)
        src.Placement = App.Placement(V(0, 100, 10), App.Rotation())
        self.doc.recompute()
        obj = self.make(src)
        offsets = 100 + expected_offsets(3)
        groups = by_plane(parts(obj)[0], offsets)
        self.assertEqual(sorted(groups), [0, 1, 2])
        face = src.Shape.Faces[0]
        for j, d in enumerate(offsets):
            wire = face.slice(V(*NORMAL), float(d))[0]
            self.assertLessEqual(two_way_distance(wire, Part.Compound(groups[j])), TOL)

    def test_bare_face(self):
        obj = api.rationalize_face(wave_face(**GENTLE), NORMAL, 3, TOL, samples=30,
                                   doc=self.doc)
        self.assertTrue(obj.Status.startswith("ok"), obj.Status)
        self.assertEqual(obj.Source[0].TypeId, "Part::Feature")
        self.assertEqual(len(parts(obj)[0]), 3 * obj.Pieces)

    def test_bad_input_is_refused_before_the_document_changes(self):
        src = roof(self.doc, **GENTLE)
        box = self.doc.addObject("Part::Box", "Box")
        self.doc.recompute()
        names = set(o.Name for o in self.doc.Objects)
        cases = [
            (lambda: api.rationalize_face(box, NORMAL, 3, TOL), "6 faces"),
            (lambda: api.rationalize_face((src, "Edge1"), NORMAL, 3, TOL), "one face"),
            (lambda: api.rationalize_face("Face1", NORMAL, 3, TOL), "needs a face"),
            (lambda: api.rationalize_face((src, "Face1"), (0, 0, 0), 3, TOL), "zero vector"),
            (lambda: api.rationalize_face((src, "Face1"), NORMAL, 1, TOL), "at least 2"),
            (lambda: api.rationalize_face((src, "Face1"), NORMAL, 3, -1.0), "positive"),
            (lambda: api.rationalize_face((src, "Face1"), NORMAL, 3, TOL, continuity="G3"),
             "continuity"),
            # a flat face normal to the cutting direction: no extent to spread planes over
            (lambda: api.rationalize_face(Part.makePlane(10, 10), (0, 0, 1), 3, TOL,
                                          doc=self.doc), "no extent"),
        ]
        for call, words in cases:
            with self.assertRaises(FitInputError) as ctx:
                call()
            self.assertIn(words, str(ctx.exception))
            self.assertEqual(set(o.Name for o in self.doc.Objects), names, words)


if __name__ == "__main__":
    unittest.main()
