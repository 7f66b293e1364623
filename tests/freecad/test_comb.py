"""Curvature combs: tooth length = scale × curvature, on the convex side."""

import math
import unittest

import numpy as np

from freecad_elastica.app import comb, edges_in

from .support import App, Part, V, DocTestCase, bezier_sketch


class TestComb(DocTestCase):
    def test_arc_comb_is_uniform_and_outside(self):
        sk = self.doc.addObject("Sketcher::SketchObject", "Arc")
        sk.Placement = App.Placement(V(0, 0, 10), App.Rotation(V(0, 1, 0), 30))
        sk.addGeometry(Part.ArcOfCircle(Part.Circle(V(5, 5, 0), V(0, 0, 1), 25), 0.1, 2.5), False)
        self.doc.recompute()
        curve = edges_in.planar_curve(sk, (), 20)
        c = comb.edges_comb(curve.chain, curve.placement, teeth=30, scale=100.0)
        lengths = np.hypot(*(c.tips - c.bases).T)
        np.testing.assert_allclose(lengths, 100.0 / 25, rtol=1e-9)
        # counter-clockwise arc: positive curvature, teeth point away from the centre
        np.testing.assert_allclose(c.curvature, 1 / 25, rtol=1e-9)
        np.testing.assert_allclose(np.hypot(*(c.tips - [5, 5]).T), 25 + 4, atol=1e-9)

    def test_reversed_edge_flips_the_sign_not_the_side(self):
        arc = Part.ArcOfCircle(Part.Circle(V(0, 0, 0), V(0, 0, 1), 10), 0.0, 2.0).toShape()
        fwd = comb.edges_comb([(arc, False)], App.Placement(), 10, 1.0)
        rev = comb.edges_comb([(arc, True)], App.Placement(), 10, 1.0)
        np.testing.assert_allclose(fwd.curvature, -rev.curvature, atol=1e-12)
        np.testing.assert_allclose(np.hypot(*rev.tips.T), 10.1, atol=1e-9)

    def test_auto_scale_and_shape(self):
        sk = bezier_sketch(self.doc)
        curve = edges_in.planar_curve(sk, (), 50)
        c = comb.edges_comb(curve.chain, curve.placement, teeth=40)
        longest = np.hypot(*(c.tips - c.bases).T).max()
        self.assertAlmostEqual(longest, comb.AUTO_TOOTH * curve.length, places=9)
        shape = c.shape(curve.placement)
        self.assertEqual(len(shape.Edges), len(c.bases) + len(c.tips) - 1 -
                         sum(1 for b, t in zip(c.bases, c.tips) if np.allclose(b, t)))

    def test_comb_of_a_straight_line_is_flat(self):
        line = Part.LineSegment(V(0, 0, 0), V(10, 0, 0)).toShape()
        c = comb.edges_comb([(line, False)], App.Placement(), 8)
        self.assertEqual(c.scale, 0.0)
        np.testing.assert_allclose(c.tips, c.bases)

    def test_elastica_comb_uses_exact_curvature(self):
        class Circle:  # curvature 1/R everywhere: an independent closed form
            length = 0.5 * math.pi * 20

            def points(self, t):
                a = 0.5 * math.pi * np.asarray(t)
                return np.c_[20 * np.cos(a), 20 * np.sin(a)]

            def tangent_angle(self, t):
                return 0.5 * math.pi * np.asarray(t) + 0.5 * math.pi

            def curvature(self, t):
                return np.full(np.shape(t), 1 / 20)
        c = comb.elastica_comb(Circle(), 12, scale=40.0)
        np.testing.assert_allclose(np.hypot(*c.tips.T), 22.0, atol=1e-12)


class TestFitComb(DocTestCase):
    def test_comb_of_a_fitted_wire(self):
        import freecad_elastica
        from .support import bezier_bspline
        line = Part.LineSegment(V(-30, 0, 0), V(0, 0, 0)).toShape()
        wire = Part.Wire([line, bezier_bspline([(0, 0), (30, 0), (70, 40), (100, 40)]).toShape()])
        fit = freecad_elastica.fit_edge(wire, samples=60)
        el = fit.result.elastica
        c = comb.fit_comb(fit, teeth=25, scale=50.0)
        t = np.linspace(0.0, 1.0, 25)
        np.testing.assert_allclose(c.bases, el.points(t), atol=1e-12)
        np.testing.assert_allclose(np.hypot(*(c.tips - c.bases).T), 50.0 * np.abs(el.curvature(t)),
                                   rtol=1e-9, atol=1e-12)
        # the teeth are normal to the curve: compare with the chord direction nearby
        d = el.points(t + 1e-6) - el.points(t)
        cosines = ((c.tips - c.bases) * d).sum(axis=1)
        self.assertLess(np.abs(cosines).max(), 1e-6)


class TestPiecesComb(unittest.TestCase):
    def test_chain_of_two_arcs(self):
        """The comb of a piecewise fit runs along every piece with its own curvature:
        two arcs of radius 40 (left) and 30 (right), teeth 100 mm per 1/mm."""
        from freecad_elastica.engine.continuous.circular_arc import CircularArc
        arcs = [CircularArc.through((0.0, 0.0), 0.0, 1 / 40, 20 * math.pi),
                CircularArc.through((40.0, 40.0), math.pi / 2, -1 / 30, 15 * math.pi)]
        c = comb.pieces_comb(arcs, teeth=35, scale=100.0)
        left = c.curvature > 0
        self.assertEqual((int(left.sum()), int((~left).sum())), (20, 15))  # teeth by length
        np.testing.assert_allclose(c.curvature[left], 1 / 40, rtol=1e-9)
        np.testing.assert_allclose(c.curvature[~left], -1 / 30, rtol=1e-9)
        # teeth stand outside each arc: centre (0, 40), radius 40; centre (70, 40), radius 30
        np.testing.assert_allclose(np.hypot(*(c.tips[left] - [0, 40]).T), 40 + 2.5, atol=1e-9)
        np.testing.assert_allclose(np.hypot(*(c.tips[~left] - [70, 40]).T), 30 + 100 / 30,
                                   atol=1e-9)
