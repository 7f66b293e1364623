"""The parametric feature's recompute after a pole move, warm against cold (issue 13).

In a headless FreeCAD document (the recompute the GUI runs when a sketch is closed): the
10-pole wavy B-spline of ``tests/freecad/gui/gui_worker.py`` (229 mm; 200 samples), an
``ElasticaFit`` made cold, in piecewise mode (G1, 0.5 mm) and in single mode; then one
pole moved by ``--move`` of the curve's length (normal to the curve's chord) and the
document recomputed, which refits from the stored result.  For comparison the moved curve
is also fitted cold by a second feature.  CPU times of this process; the model evaluation
(a fresh ``Elastica`` and ``.points`` at 200 samples) is timed in the same run.

    /usr/bin/python3 bench/feature_warm_bench.py [--move 0.005]
"""

import argparse
import os
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
for path in (ROOT, os.path.join(ROOT, "bench"), os.environ.get("FREECAD_LIB", "/usr/lib/freecad-python3/lib")):
    if path not in sys.path:
        sys.path.append(path)

import FreeCAD as App  # noqa: E402
import Part  # noqa: E402

import freecad_elastica  # noqa: E402
from fit_bench import model_eval_time  # noqa: E402

CASES = [("piecewise", dict(mode="piecewise", tolerance=0.5, continuity="G1", samples=200)),
         ("single", dict(tolerance=1e-3, samples=200))]


def poles(move=0.0):
    out = [App.Vector(25.0 * i, 15.0 * (-1) ** i, 0) for i in range(10)]
    out[5] = out[5] + App.Vector(0, move, 0)
    return out


def wavy_sketch(doc, name, move=0.0):
    curve = Part.BSplineCurve()
    curve.buildFromPoles(poles(move))
    sk = doc.addObject("Sketcher::SketchObject", name)
    sk.addGeometry(curve, False)
    doc.recompute()
    return sk, curve.length()


def cpu(call):
    t0 = time.process_time()
    out = call()
    return out, time.process_time() - t0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--move", type=float, default=0.005)
    args = ap.parse_args(argv)
    print("| mode | pieces cold / warm / moved cold | warm status | cold CPU (s) | warm recompute "
          "CPU (s) | moved cold CPU (s) | warm / cold | warm (model evaluations) |")
    print("|---|---|---|---|---|---|---|---|")
    for label, opts in CASES:
        doc = App.newDocument("WarmBench")
        sk, length = wavy_sketch(doc, "Wavy")
        feat, cold = cpu(lambda: freecad_elastica.make_fit(sk, **opts))
        pieces_cold = getattr(feat, "Pieces", 1) if label == "piecewise" else 1
        move = args.move * length
        curve = Part.BSplineCurve()
        curve.buildFromPoles(poles(move))
        sk.Geometry = [curve]
        _, warm = cpu(doc.recompute)
        pieces_warm = feat.Pieces if label == "piecewise" else 1
        status = feat.Status[:40]
        sk2, _ = wavy_sketch(doc, "Moved", move)
        feat2, moved_cold = cpu(lambda: freecad_elastica.make_fit(sk2, **opts))
        pieces_moved = feat2.Pieces if label == "piecewise" else 1
        u = model_eval_time(200, fresh=True)
        print("| %s | %d / %d / %d | %s | %.2f | %.3f | %.2f | %.3f | %.0f |"
              % (label, pieces_cold, pieces_warm, pieces_moved, status, cold, warm, moved_cold,
                 warm / moved_cold, warm / u))
        App.closeDocument(doc.Name)
    print("\npole 6 of 10 moved by %.3g of the length; model evaluation %.0f µs" % (args.move, u * 1e6))


if __name__ == "__main__":
    main()
