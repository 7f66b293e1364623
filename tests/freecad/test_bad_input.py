"""Bad selections and failing fits: a clear message, and the document as it was."""

from unittest import mock

import freecad_elastica
from freecad_elastica import engine
from freecad_elastica.app import fitting
from freecad_elastica.app.errors import FitInputError

from .support import App, Part, V, DocTestCase, bezier_sketch, sketch_state


class TestDocumentUntouched(DocTestCase):
    def setUp(self):
        super().setUp()
        self.doc.UndoMode = 1
        self.sketch = bezier_sketch(self.doc)
        self.doc.openTransaction("user work")
        self.box = self.doc.addObject("Part::Box", "Box")
        self.doc.commitTransaction()
        self.doc.recompute()

    def snapshot(self):
        return ([o.Name for o in self.doc.Objects], self.doc.UndoCount, self.doc.RedoCount,
                self.doc.UndoNames, sketch_state(self.sketch))

    def assertRefusedClean(self, text, func, *args, **kw):
        before = self.snapshot()
        with self.assertRaises(ValueError) as ctx:
            func(*args, **kw)
        self.assertIn(text, str(ctx.exception))
        self.assertEqual(self.snapshot(), before)
        return ctx.exception

    def test_bad_selections(self):
        self.assertRefusedClean("needs a Sketcher sketch", freecad_elastica.fit_sketch, self.box)
        self.assertRefusedClean("select one or more edges", freecad_elastica.make_fit, self.box)
        self.assertRefusedClean("not an edge", freecad_elastica.make_fit, (self.box, ["Face2"]))
        self.assertRefusedClean("needs a document object", freecad_elastica.make_fit, None)
        self.assertRefusedClean("unknown option", freecad_elastica.fit_sketch, self.sketch,
                                smoothing=3)
        self.assertRefusedClean("tolerance", freecad_elastica.make_fit, self.sketch,
                                tolerance=float("nan"))
        self.assertRefusedClean("model", freecad_elastica.fit_sketch, self.sketch, model="cubic")

    def test_closed_and_non_planar(self):
        circle = self.doc.addObject("Sketcher::SketchObject", "Circle")
        circle.addGeometry(Part.Circle(V(0, 0, 0), V(0, 0, 1), 10), False)
        helix = self.doc.addObject("Part::Feature", "Helix")
        helix.Shape = Part.makeHelix(10, 25, 8)
        self.doc.recompute()
        self.assertRefusedClean("closed", freecad_elastica.fit_sketch, circle)
        self.assertRefusedClean("closed", freecad_elastica.make_fit, circle)
        self.assertRefusedClean("not planar", freecad_elastica.make_fit, (helix, "Edge1"))
        self.assertRefusedClean("not planar", freecad_elastica.fit_edge, helix.Shape.Edges[0])

    def test_engine_error_is_passed_on_cleanly(self):
        boom = engine.ElasticaError("the fit found no usable elastica")
        with mock.patch.object(fitting, "run_engine", side_effect=boom):
            err = self.assertRefusedClean("no usable elastica", freecad_elastica.fit_sketch,
                                          self.sketch)
            self.assertIsInstance(err, engine.ElasticaError)
            self.assertRefusedClean("no usable elastica", freecad_elastica.make_fit, self.sketch)

    def test_failure_while_writing_rolls_back(self):
        from freecad_elastica.app import geometry_out
        real = geometry_out.write_sketch

        def half_written(*args, **kw):
            real(*args, **kw)
            raise FitInputError("disk full")
        with mock.patch.object(geometry_out, "write_sketch", side_effect=half_written):
            self.assertRefusedClean("disk full", freecad_elastica.fit_sketch, self.sketch)

    def test_a_good_fit_is_one_undo_step(self):
        undo = self.doc.UndoCount
        for make in (freecad_elastica.fit_sketch, freecad_elastica.make_fit):
            name = make(self.sketch).Name
            self.assertEqual(self.doc.UndoCount, undo + 1)
            self.doc.undo()
            self.assertIsNone(self.doc.getObject(name))
            self.assertEqual(self.doc.UndoCount, undo)
