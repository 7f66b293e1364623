"""Rationalize Surface on a saddle B-spline face (issue 14): z = (1 + y/W)(x² − y²)/150.

Each section y = d is a parabola whose curvature grows along the sweep (2(1 + d/W)/150 at
its vertex), so the family is not one shape scaled.  As for the wave roof
(``test_surface.py``), expectations come from the face itself: the sections are cut again
by OpenCascade and distances measured with ``distToShape`` on the written edges and lofts.
About 15 s.
"""

import unittest

import numpy as np

from freecad_elastica.app import api

from .support import App, Part, V
from .test_surface import NORMAL, WIDTH, by_plane, expected_offsets, parts, two_way_distance

#: 12 planes 5 mm apart.  Sparser families fail honestly, reported by the feature: at 4
#: planes a join jumps between two sections (not converged), at 8 the lofts between planes
#: 7.5 mm apart leave the face by 0.66 mm (3.3 tolerances; the sections themselves are within)
COUNT, SAMPLES, TOL = 12, 40, 0.2
HALF = 60.0


def saddle_face(nx=13, ny=5):
    """A B-spline surface through a grid of the saddle's points, x in [−60, 60], y in [0, W]."""
    def z(x, y):
        return (1.0 + y / WIDTH) * (x * x - y * y) / 150.0
    grid = [[V(x, y, z(x, y)) for y in np.linspace(0.0, WIDTH, ny)]
            for x in np.linspace(-HALF, HALF, nx)]
    surface = Part.BSplineSurface()
    surface.interpolate(grid)
    return surface.toShape()


class TestRationalizedSaddle(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.doc = App.newDocument("ElasticaSaddleTest")
        cls.src = cls.doc.addObject("Part::Feature", "Saddle")
        cls.src.Shape = saddle_face()
        cls.doc.recompute()
        cls.obj = api.rationalize_face((cls.src, "Face1"), NORMAL, COUNT, TOL, samples=SAMPLES)
        cls.offsets = expected_offsets(COUNT)

    @classmethod
    def tearDownClass(cls):
        App.closeDocument(cls.doc.Name)

    def test_every_section_within_tolerance_with_the_same_pieces(self):
        o = self.obj
        self.assertTrue(o.Status.startswith("ok"), o.Status)
        self.assertTrue(o.Converged)
        self.assertLessEqual(o.MaxDistance.Value, TOL)
        groups = by_plane(parts(o)[0], self.offsets)
        self.assertEqual(sorted(groups), list(range(COUNT)))
        self.assertEqual({len(g) for g in groups.values()}, {o.Pieces})
        face = self.src.Shape.Faces[0]
        for j, d in enumerate(self.offsets):
            wires = face.slice(V(*NORMAL), float(d))
            self.assertEqual(len(wires), 1)
            far = two_way_distance(wires[0], Part.Compound(groups[j]))
            self.assertLessEqual(far, TOL * (1 + 1e-6), (j, far))

    def test_joins_continuous(self):
        for j, group in by_plane(parts(self.obj)[0], self.offsets).items():
            chain = sorted(group, key=lambda e: min(v.Point.x for v in e.Vertexes))
            for e, f in zip(chain, chain[1:]):
                gap = min((p.Point - q.Point).Length for p in e.Vertexes for q in f.Vertexes)
                self.assertLess(gap, 1e-6, j)

    def test_lofts_within_twice_the_tolerance(self):
        _, faces = parts(self.obj)
        self.assertEqual(len(faces), self.obj.Pieces)
        self.assertLessEqual(self.obj.LoftDeviation.Value, 2 * TOL)
        print("saddle: %d pieces, sections within %.4f mm, loft within %.4f mm (tolerance %g)"
              % (self.obj.Pieces, self.obj.MaxDistance.Value, self.obj.LoftDeviation.Value, TOL))
        skin = Part.Compound(faces)
        face = self.src.Shape.Faces[0]
        y = 0.5 * (self.offsets[1] + self.offsets[2])
        for p in face.slice(V(*NORMAL), float(y))[0].discretize(Number=40):
            self.assertLessEqual(skin.distToShape(Part.Vertex(p))[0], 2 * TOL)
