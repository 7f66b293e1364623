"""Headless FreeCAD demo: a Bézier sketch, fitted by an elastica, saved with a plot.

    freecadcmd tools/freecad_demo.py              # writes ./demo.FCStd and ./demo.png
    ELASTICA_DEMO_OUT=out freecadcmd tools/freecad_demo.py
    /usr/bin/python3 tools/freecad_demo.py --out out --example S-asymmetric

The document holds the source sketch, the parametric ElasticaFit (which
refits when the sketch is edited) and an output sketch with the fitted
B-spline and the polyline of samples.  The plot shows the Bézier, the
elastica, the samples and both curvature combs.
"""

import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
for _path in (ROOT, os.environ.get("FREECAD_LIB", "/usr/lib/freecad-python3/lib")):
    if _path not in sys.path:
        sys.path.append(_path)


def arguments(argv):
    """--out DIR and --example NAME; freecadcmd passes no usable argv, so env vars too."""
    out = os.environ.get("ELASTICA_DEMO_OUT", os.getcwd())
    example = os.environ.get("ELASTICA_DEMO_EXAMPLE", "C-asymmetric")
    args = list(argv)
    while args:
        a = args.pop(0)
        if a == "--out" and args:
            out = args.pop(0)
        elif a == "--example" and args:
            example = args.pop(0)
    return out, example


def build(example):
    import FreeCAD as App
    import Part
    import Sketcher  # noqa: F401
    import freecad_elastica
    from freecad_elastica.engine.examples import BEZIERS

    doc = App.newDocument("ElasticaDemo")
    sketch = doc.addObject("Sketcher::SketchObject", "Bezier")
    sketch.Label = "Bezier %s" % example
    bezier = Part.BezierCurve()
    bezier.setPoles([App.Vector(x, y, 0) for x, y in BEZIERS[example]])
    sketch.addGeometry(bezier.toBSpline(bezier.FirstParameter, bezier.LastParameter), False)
    doc.recompute()
    fit = freecad_elastica.make_fit(sketch, samples=100, tolerance=1e-3)
    out = freecad_elastica.fit_sketch(sketch, samples=100, tolerance=1e-3, output="both",
                                      construction=False)
    doc.recompute()
    return doc, sketch, fit, out


def plot(path, sketch, fit, example):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from freecad_elastica.app import comb

    planar = fit.Proxy.fit
    result = planar.result
    src = np.array([tuple(p)[:2] for p in sketch.Shape.Edges[0].discretize(400)])
    ela = result.elastica.points(np.linspace(0.0, 1.0, 400))
    fig, ax = plt.subplots(figsize=(8, 6), dpi=120)
    fit_comb = comb.fit_comb(planar, 80)
    src_comb = comb.edges_comb(planar.sampled.chain, planar.placement, 80, fit_comb.scale)
    for c, colour, label in ((src_comb, "0.6", "source comb"), (fit_comb, "tab:orange", "elastica comb")):
        for b, t in zip(c.bases, c.tips):
            ax.plot([b[0], t[0]], [b[1], t[1]], color=colour, lw=0.6)
        ax.plot(c.tips[:, 0], c.tips[:, 1], color=colour, lw=1.0, label=label)
    ax.plot(src[:, 0], src[:, 1], color="k", lw=2.5, label="Bézier (source sketch)")
    ax.plot(ela[:, 0], ela[:, 1], color="tab:blue", lw=1.5, label="fitted elastica")
    pts = planar.sampled.points
    ax.plot(pts[:, 0], pts[:, 1], ".", color="tab:red", ms=3, label="samples (by arc length)")
    k = "∞ (arc)" if fit.Kind == "arc" else "%.5f" % fit.k
    ax.set_title("%s: k = %s, R4 = %.2e, max distance %.3g mm, B-spline deviation %.1e mm"
                 % (example, k, fit.R4, fit.FitDistance, fit.Deviation), fontsize=9)
    ax.set_aspect("equal")
    ax.legend(fontsize=8, loc="best")
    ax.set_xlabel("x (mm, sketch)")
    ax.set_ylabel("y (mm, sketch)")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def main(argv=()):
    out_dir, example = arguments(argv)
    os.makedirs(out_dir, exist_ok=True)
    doc, sketch, fit, out = build(example)
    fcstd = os.path.join(out_dir, "demo.FCStd")
    png = os.path.join(out_dir, "demo.png")
    doc.saveAs(fcstd)
    plot(png, sketch, fit, example)
    print("Elastica demo (%s): Kind=%s k=%.6g s0=%.6g ell=%.6g S=%.6g phi=%.6g x0=%.6g y0=%.6g"
          % (example, fit.Kind, fit.k, fit.s0, fit.ell, fit.S, fit.phi, fit.x0, fit.y0))
    print("  R4=%.3e  max distance of samples %.3e mm  B-spline deviation %.3e mm (tolerance %g)"
          % (fit.R4, fit.FitDistance, fit.Deviation, fit.Tolerance))
    print("  wrote %s and %s" % (fcstd, png))
    import FreeCAD as App
    App.closeDocument(doc.Name)
    return 0


def run(argv):
    """main() with an exit status; freecadcmd would report success after a traceback."""
    try:
        return main(argv)
    except ValueError as exc:  # the engine's and the FreeCAD side's input errors
        print("freecad_demo: %s" % exc, file=sys.stderr)
        return 1
    except Exception:  # a bug: show it, and fail the job
        import traceback
        traceback.print_exc()
        return 2
    finally:
        sys.stdout.flush()  # FreeCAD 1.0's freecadcmd drops unflushed output at sys.exit


# plain Python runs this file as __main__, freecadcmd under its file name
if __name__ in ("__main__", "freecad_demo"):
    sys.exit(run(sys.argv[1:]))
