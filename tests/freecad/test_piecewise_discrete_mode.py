"""The piecewise fit with the discrete model: written B-splines, joins, constraints,
the ElasticaFit feature (recompute, table, reopen, undo), and the G2 refusal.

The engine's result is caught by test_piecewise's Spy (the real engine
runs).  Everything else is measured here, on the geometry read back from
the written sketch or the feature's Shape, with this file's own distance
code: each B-spline against its piece's polyline by dense samples and a
bounded scalar maximisation around the worst ones; the vertices on the
B-spline by OpenCascade's projection; the chain of vertices against the
input samples two-sided (samples to the chain, vertices to the sample
polyline).  The input samples are the ones the fit reads
(piecewise_input.planar_curve).

Inputs: engine.examples_piecewise.fig10_points(300) as one interpolating
B-spline in a sketch, fitted within 2 mm with G1 joins (open chain); a
circle of three arcs (test_piecewise.loop_sketch) for closed loops, G0 and
G1, within 0.2 mm.
"""

import json
import math

import numpy as np
from scipy.optimize import minimize_scalar

import freecad_elastica
from freecad_elastica.app import comb, piecewise_api, piecewise_fit, piecewise_input
from freecad_elastica.engine.examples_piecewise import fig10_points

from .support import (Part, V, DocTestCase, float_properties, points_to_polyline,
                      sketch_state)
from .test_fit_piecewise_mode import strict_json
from .test_piecewise import Spy, loop_sketch, tangent_angle

#: shared join vertex / join tangent agreement on the written geometry
JOIN_TOL = 1e-9
#: a vertex on its interpolating B-spline (OpenCascade's projection)
VERTEX_TOL = 1e-9
#: how far above the true distance the reported B-spline deviation may be (its slack is 1e-6)
DEVIATION_SLACK = 1e-5
G2_REFUSAL = "G2 is not available with the discrete model"


def fig10_sketch(doc):
    sk = doc.addObject("Sketcher::SketchObject", "Fig10")
    curve = Part.BSplineCurve()
    curve.interpolate(Points=[V(float(x), float(y), 0.0) for x, y in fig10_points(300)])
    sk.addGeometry(curve, False)
    doc.recompute()
    return sk


def values(curve, u):
    return np.array([tuple(curve.value(float(x)))[:2] for x in np.atleast_1d(u)])


def farthest_from_polyline(curve, vertices, per_link=200):
    """max over ``curve`` of the distance to the polyline ``vertices``: dense samples,
    then a bounded maximisation between the neighbours of each of the eight worst."""
    u = np.linspace(curve.FirstParameter, curve.LastParameter, per_link * (len(vertices) - 1) + 1)
    d = points_to_polyline(values(curve, u), vertices)
    best = float(d.max())

    def minus(x):
        return -float(points_to_polyline(values(curve, x), vertices)[0])
    for j in np.argsort(d)[-8:]:
        lo, hi = u[max(j - 1, 0)], u[min(j + 1, len(u) - 1)]
        r = minimize_scalar(minus, bounds=(lo, hi), method="bounded", options={"xatol": 1e-12})
        best = max(best, -float(r.fun))
    return best


def chain_polyline(result):
    """The vertices of all pieces in order, each shared join vertex once."""
    parts = [np.asarray(seg.points, float) for seg in result.segments]
    return np.vstack([parts[0]] + [p[1:] for p in parts[1:]])


def two_sided(samples, chain, closed):
    """max(samples to the chain polyline, chain vertices to the sample polyline)."""
    poly = np.vstack([samples, samples[:1]]) if closed else samples
    return max(float(points_to_polyline(samples, chain).max()),
               float(points_to_polyline(chain, poly).max()))


def poles_and_knots(geos):
    return [(np.array([tuple(p)[:2] for p in g.getPoles()]), np.array(g.getKnots()))
            for g in geos]


def same_geometry(a, b):
    """Largest difference of poles and knots between two lists of B-splines."""
    worst = 0.0
    for (pa, ka), (pb, kb) in zip(poles_and_knots(a), poles_and_knots(b)):
        if pa.shape != pb.shape or ka.shape != kb.shape:
            return math.inf
        worst = max(worst, float(np.abs(pa - pb).max()), float(np.abs(ka - kb).max()))
    return worst


class DiscreteChecks:
    def check_pieces(self, geos, result, deviations, closed, continuity):
        """The written B-splines against the engine's discrete pieces."""
        segs = result.segments
        m = len(segs)
        self.assertEqual(result.model, "discrete")
        self.assertEqual(len(geos), m)
        self.assertTrue(all(isinstance(g, Part.BSplineCurve) for g in geos))
        for i, (g, seg, dev) in enumerate(zip(geos, segs, deviations)):
            verts = np.asarray(seg.points, float)
            # through every vertex (end vertices exactly: they are the shared joins)
            for p in verts[1:-1]:
                q = g.value(g.parameter(V(p[0], p[1], 0.0)))
                self.assertLessEqual(math.hypot(q.x - p[0], q.y - p[1]), VERTEX_TOL)
            ends = values(g, [g.FirstParameter, g.LastParameter])
            self.assertLessEqual(float(np.hypot(*(ends[0] - verts[0]))), JOIN_TOL, i)
            self.assertLessEqual(float(np.hypot(*(ends[1] - verts[-1]))), JOIN_TOL, i)
            # the reported deviation bounds the B-spline's distance from the polyline, tightly
            far = farthest_from_polyline(g, verts)
            self.assertLessEqual(far, dev, "piece %d above its reported deviation" % i)
            self.assertLessEqual(dev - far, DEVIATION_SLACK, "piece %d: deviation inflated" % i)
        joins = [(i, (i + 1) % m) for i in range(m if closed else m - 1)]
        for i, j in joins:
            a, b = geos[i], geos[j]
            shared = np.asarray(segs[j].points[0], float)  # also the end vertex of piece i
            self.assertLessEqual(float(np.hypot(*(segs[i].points[-1] - shared))), JOIN_TOL)
            for end in (values(a, a.LastParameter)[0], values(b, b.FirstParameter)[0]):
                self.assertLessEqual(float(np.hypot(*(end - shared))), JOIN_TOL, "join %d" % i)
            if continuity == "G1":
                ta, tb = tangent_angle(a, a.LastParameter), tangent_angle(b, b.FirstParameter)
                self.assertLessEqual(abs(math.remainder(ta - tb, 2 * math.pi)), JOIN_TOL,
                                     "tangent jump at join %d" % i)
                # the direction is the engine's vertex tangent θ there (both sides' θ)
                for el, n, k in ((segs[i].elastica, len(segs[i].points), -1),
                                 (segs[j].elastica, len(segs[j].points), 0)):
                    theta = float(el.theta(n)[k])
                    self.assertLessEqual(abs(math.remainder(ta - theta, 2 * math.pi)), 1e-8)
        if continuity == "G1" and not closed:  # the chain's ends: their own vertex tangent
            first, last = geos[0], geos[-1]
            th0 = float(segs[0].elastica.theta(len(segs[0].points))[0])
            th1 = float(segs[-1].elastica.theta(len(segs[-1].points))[-1])
            self.assertLessEqual(abs(math.remainder(
                tangent_angle(first, first.FirstParameter) - th0, 2 * math.pi)), JOIN_TOL)
            self.assertLessEqual(abs(math.remainder(
                tangent_angle(last, last.LastParameter) - th1, 2 * math.pi)), JOIN_TOL)
        return joins

    def check_chain_vs_samples(self, geos, result, samples, tolerance, deviations, closed):
        """The vertex chain within the tolerance of the input samples (two-sided, the
        engine's measure, so it also equals the reported max distance); the B-spline
        chain within tolerance + its deviation."""
        measured = two_sided(samples, chain_polyline(result), closed)
        self.assertLessEqual(measured, tolerance)
        self.assertAlmostEqual(measured, result.max_distance, delta=1e-9)
        dense = np.vstack([values(g, np.linspace(g.FirstParameter, g.LastParameter, 400))
                           for g in geos])
        poly = np.vstack([samples, samples[:1]]) if closed else samples
        chain = Part.Compound([g.toShape() for g in geos])
        to_splines = max(chain.distToShape(Part.Vertex(V(x, y, 0.0)))[0] for x, y in samples)
        bound = tolerance + max(deviations)
        self.assertLessEqual(max(to_splines, float(points_to_polyline(dense, poly).max())),
                             bound)

    def check_sketch(self, out, result, deviations, samples, closed, continuity):
        """The sketch's B-splines (check_pieces), its join constraints, a solve that
        moves nothing, and the chain against the input samples."""
        geos = out.Geometry
        joins = self.check_pieces(geos, result, deviations, closed, continuity)
        kinds = [c.Type for c in out.Constraints]
        self.assertEqual(kinds, ["Coincident" if continuity == "G0" else "Tangent"] * len(joins))
        for c, (i, j) in zip(out.Constraints, joins):
            self.assertEqual((c.First, c.FirstPos, c.Second, c.SecondPos), (i, 2, j, 1))
        before = [g.copy() for g in geos]
        self.assertEqual(out.solve(), 0)  # the solver accepts the constraints, none redundant
        out.recompute()
        self.assertLessEqual(same_geometry(before, out.Geometry), 1e-9)  # and moves nothing
        self.check_chain_vs_samples(out.Geometry, result, samples, result.tolerance,
                                    deviations, closed)


def input_samples(sketch, samples):
    return np.asarray(piecewise_input.planar_curve(sketch, (), samples).points, float)


class TestDiscretePieces(DocTestCase, DiscreteChecks):
    def test_open_chain_g1_feature_sketch_reopen_undo_and_g2(self):
        self.doc.UndoMode = 1
        sk = fig10_sketch(self.doc)
        source = sketch_state(sk)
        undo = self.doc.UndoCount
        spy = Spy()
        with spy.patch():
            feat = freecad_elastica.make_fit(sk, mode="piecewise", model="discrete",
                                             tolerance=2.0, samples=300)
        result, = spy.results
        self.assertEqual(self.doc.UndoCount, undo + 1)  # one undo step
        self.assertEqual(self.doc.UndoNames[0], "Fit Piecewise Elastica")
        self.assertGreaterEqual(len(result.segments), 2)
        self.assertFalse(result.closed)
        fit = feat.Proxy.fit
        # the feature: piecewise, discrete, the engine's numbers, nothing NaN
        self.assertEqual((feat.Mode, feat.Model, feat.Kind), ("piecewise", "discrete", "piecewise"))
        self.assertTrue(feat.Status.startswith("ok"), feat.Status)
        self.assertEqual((feat.Pieces, feat.Converged), (len(result.segments), result.converged))
        self.assertAlmostEqual(feat.MaxDistance, result.max_distance, places=12)
        self.assertAlmostEqual(feat.Deviation, max(fit.deviations), places=12)
        length = sum(float(np.hypot(*np.diff(np.asarray(s.points), axis=0).T).sum())
                     for s in result.segments)
        self.assertAlmostEqual(feat.Length, length, places=9)
        self.check_no_nan(feat)
        table = strict_json(feat.SegmentTable)
        self.assertEqual(table, json.loads(result.table.to_json()))  # the engine's table
        for row, seg in zip(table["rows"], result.segments):
            self.assertEqual((row["kind"], row["N"]), ("discrete", len(seg.points)))
            self.assertAlmostEqual(row["start_x"], float(seg.points[0][0]), places=12)
            self.assertAlmostEqual(row["end_y"], float(seg.points[-1][1]), places=12)
        samples = input_samples(sk, 300)
        self.check_pieces([e.Curve for e in feat.Shape.Edges], result, fit.deviations,
                          closed=False, continuity="G1")
        # the written sketch: B-splines, constraints, solver, chain vs samples
        out = piecewise_api.write_piecewise_sketch(self.doc, fit)
        self.check_sketch(out, result, fit.deviations, samples, closed=False, continuity="G1")
        self.assertEqual(sketch_state(sk), source)
        # save, reopen: the stored pieces rebuild the same B-splines without fitting again
        shape = [e.Curve for e in feat.Shape.Edges]
        feat = self.reopen(feat)
        with spy.patch():
            feat.touch()
            self.doc.recompute()
        self.assertEqual(len(spy.results), 1)
        self.assertTrue(feat.Status.startswith("ok"), feat.Status)
        self.assertLessEqual(same_geometry(shape, [e.Curve for e in feat.Shape.Edges]), 1e-12)
        self.assertEqual(strict_json(feat.SegmentTable), table)
        self.check_no_nan(feat)
        # G2 with the discrete model: the reason on the feature, no engine run, no NaN
        with spy.patch():
            feat.Continuity = "G2"
            self.doc.recompute()
        self.assertEqual(len(spy.results), 1)
        self.assertEqual(feat.Kind, "failed")
        self.assertIn(G2_REFUSAL, feat.Status)
        self.assertTrue(feat.Shape.isNull())
        self.check_no_nan(feat)
        feat.Continuity = "G1"
        self.doc.recompute()  # back: the stored pieces again
        self.assertTrue(feat.Status.startswith("ok"), feat.Status)
        self.assertEqual(len(spy.results), 1)

    def test_undo(self):
        """The feature and the written sketch are undone step by step (G0, quick)."""
        self.doc.UndoMode = 1
        sk = loop_sketch(self.doc)
        names = [o.Name for o in self.doc.Objects]
        feat = freecad_elastica.make_fit(sk, mode="piecewise", model="discrete",
                                         continuity="G0", tolerance=0.2, samples=60)
        self.assertTrue(feat.Status.startswith("ok"), feat.Status)
        piecewise_api.write_piecewise_sketch(self.doc, feat.Proxy.fit)
        self.assertEqual(len(self.doc.Objects), len(names) + 2)
        self.doc.undo()
        self.assertEqual(len(self.doc.Objects), len(names) + 1)
        self.doc.undo()
        self.assertEqual([o.Name for o in self.doc.Objects], names)

    def check_no_nan(self, feat):
        for name, value in float_properties(feat).items():
            self.assertTrue(math.isfinite(value), name)
        for name in ("SegmentTable", "PiecesData"):
            if getattr(feat, name):
                strict_json(getattr(feat, name))  # refuses NaN and Infinity


class TestDiscreteLoopsAndRefusals(DocTestCase, DiscreteChecks):
    def test_closed_loop_seam_g0_and_g1(self):
        sk = loop_sketch(self.doc)
        before = sketch_state(sk)
        samples = input_samples(sk, 60)[:-1]  # the closing sample repeats the first
        for continuity in ("G0", "G1"):
            spy = Spy()
            with spy.patch():
                out = freecad_elastica.fit_sketch_piecewise(
                    sk, model="discrete", continuity=continuity, tolerance=0.2, samples=60)
            result, = spy.results
            self.assertTrue(result.closed)
            self.assertGreaterEqual(len(result.segments), 2)
            fit = piecewise_fit.PlanarPiecewise(
                piecewise_input.planar_curve(sk, (), 60), result,
                piecewise_fit.options(model="discrete", continuity=continuity))
            self.check_sketch(out, result, fit.deviations, samples, closed=True,
                              continuity=continuity)
            # the seam: one constraint from the last piece to the first
            m = len(result.segments)
            self.assertEqual(out.ConstraintCount, m)
            self.assertEqual((out.Constraints[-1].First, out.Constraints[-1].Second), (m - 1, 0))
            # the curvature comb of discrete pieces stands on the written B-splines
            teeth = comb.fit_comb(fit, 48)
            chain = Part.Compound([g.toShape() for g in fit.bsplines])
            self.assertTrue(np.all(np.isfinite(teeth.tips)))
            self.assertLessEqual(max(chain.distToShape(Part.Vertex(V(x, y, 0.0)))[0]
                                     for x, y in teeth.bases), 1e-7)
        self.assertEqual(sketch_state(sk), before)

    def test_refusals(self):
        self.doc.UndoMode = 1
        sk = loop_sketch(self.doc)

        def refused(text, call, **kw):
            before = ([o.Name for o in self.doc.Objects], self.doc.UndoCount)
            spy = Spy()
            with spy.patch(), self.assertRaises(ValueError) as ctx:
                call(sk, **kw)
            self.assertIn(text, str(ctx.exception))
            self.assertEqual(spy.results, [])  # before any fit
            self.assertEqual(([o.Name for o in self.doc.Objects], self.doc.UndoCount), before)
        for call in (freecad_elastica.fit_sketch_piecewise, freecad_elastica.make_piecewise_fit):
            refused(G2_REFUSAL, call, model="discrete", continuity="G2")
            refused("model must be one of", call, model="polyline")
        with self.assertRaises(ValueError) as ctx:
            piecewise_fit.options(model="discrete", continuity="G2")
        self.assertIn("use G1 or G0", str(ctx.exception))

    def test_option_digest(self):
        """Documents saved before the model option (their options lack it) keep their
        stored pieces: the continuous model adds nothing to the digest; discrete does."""
        from freecad_elastica.app import piecewise_mode
        curve = piecewise_input.planar_curve(loop_sketch(self.doc), (), 40)
        opts = piecewise_fit.options()
        older = {k: v for k, v in opts.items() if k != "model"}
        key = piecewise_mode.inputs_key(curve, opts)
        self.assertEqual(key, piecewise_mode.inputs_key(curve, older))
        discrete = piecewise_mode.inputs_key(curve, piecewise_fit.options(model="discrete"))
        self.assertFalse(piecewise_mode.same_inputs(key, discrete))
