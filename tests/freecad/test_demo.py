"""The headless demo: run it as the README does and check what it saved."""

import os
import shutil
import subprocess
import tempfile
import unittest

from freecad_elastica.app import edges_in

from .support import App, ROOT, distance_curve_elastica, engine_fit

FREECADCMD = shutil.which("freecadcmd")


@unittest.skipUnless(FREECADCMD, "freecadcmd is not installed")
class TestDemo(unittest.TestCase):
    def test_demo_writes_document_and_plot(self):
        out = tempfile.mkdtemp()
        try:
            r = subprocess.run([FREECADCMD, os.path.join(ROOT, "tools", "freecad_demo.py")],
                               cwd=out, capture_output=True, text=True, timeout=600)
            self.assertEqual(r.returncode, 0, r.stdout[-2000:] + r.stderr[-2000:])
            self.assertIn("B-spline deviation", r.stdout)
            png = os.path.join(out, "demo.png")
            with open(png, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
            self.assertGreater(os.path.getsize(png), 20000)
            doc = App.openDocument(os.path.join(out, "demo.FCStd"))
            try:
                fits = [o for o in doc.Objects if o.TypeId == "Part::FeaturePython"]
                self.assertEqual(len(fits), 1)
                fit = fits[0]
                sketch = fit.Source[0]
                self.assertEqual(fit.Status[:2], "ok")
                curve = edges_in.planar_curve(sketch, (), fit.Samples)
                ref = engine_fit(curve.points)
                # the saved shape, before any recompute, follows the engine's elastica
                self.assertLessEqual(distance_curve_elastica(fit.Shape.Edges[0], ref,
                                                             curve.placement), fit.Tolerance)
                sketches = [o for o in doc.Objects if o.TypeId == "Sketcher::SketchObject"]
                self.assertEqual(len(sketches), 2)
            finally:
                App.closeDocument(doc.Name)
        finally:
            shutil.rmtree(out)
