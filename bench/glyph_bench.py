"""``fit_piecewise`` on glyph outlines: the capitals and digits of DejaVu Sans, every contour.

Run:  /usr/bin/python3 bench/glyph_bench.py [--only S A 8] [--tolerance 0.25]
      [--continuity G1] [--density 1.69] [--corners none|detect]

Each contour of each glyph (matplotlib ``TextPath`` at size 100, so ~100 mm
high) is sampled at equal arc length, ``--density`` samples per mm (600 per
355 mm by default, as in the issue's "S"), closed, and fitted with corner
detection (``--corners none`` fits without).  One row per contour: samples,
length, the corners found against those of the Bézier outline (found / true;
"ok" when each found one is within a sample of a true one), pieces,
converged, the maximum deviation measured here two-sided (dense samples of
the pieces against the input polyline and back, see tests/engine/
test_piecewise_corners.py), CPU seconds, and the CPU in *model evaluations*:
a fresh ``Elastica(...)`` plus ``.points(t)`` at 1,000 samples, timed after
each row (``bench/fit_bench.model_eval_time``), so that load from other
processes changes both alike.  No assertions: figures are printed.
"""

import argparse
import os
import string
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, ".."))
sys.path.insert(0, HERE)

from fit_bench import model_eval_time  # noqa: E402

from freecad_elastica.engine import ElasticaError  # noqa: E402
from freecad_elastica.engine.piecewise import fit_piecewise  # noqa: E402
from tests.engine.glyph_cases import glyph, near, two_sided  # noqa: E402

CHARS = string.ascii_uppercase + string.digits


def row(char, k, pts, truth, args):
    import numpy as np
    length = float(np.hypot(*np.diff(pts, axis=0).T).sum())
    c0 = time.process_time()
    try:
        res = fit_piecewise(pts, args.tolerance, continuity=args.continuity,
                            corners=None if args.corners == "detect" else False)
    except ElasticaError as exc:
        cpu = time.process_time() - c0
        return "%-4s %2d %5d %6.1f  error after %.1f s: %s" % (char, k, len(pts), length, cpu,
                                                                str(exc)[:80]), cpu, False
    cpu = time.process_time() - c0
    unit = model_eval_time(1000, reps=100, fresh=True)
    found = res.corners
    ok = "ok" if near(found, truth, len(pts) - 1, slack=1) else "MISS"
    line = "%-4s %2d %5d %6.1f %3d/%-3d %-4s %4d %-5s %7.3f %8.1f %10.0f" % (
        char, k, len(pts), length, len(found), len(truth), ok, len(res), res.converged,
        two_sided(res, pts), cpu, cpu / unit)
    return line, cpu, res.converged


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", nargs="*", default=None, help="characters to run (default all)")
    ap.add_argument("--tolerance", type=float, default=0.25)
    ap.add_argument("--continuity", default="G1")
    ap.add_argument("--density", type=float, default=600 / 355.0, help="samples per mm")
    ap.add_argument("--corners", choices=("detect", "none"), default="detect")
    args = ap.parse_args(argv)
    chars = "".join(args.only) if args.only else CHARS
    print("DejaVu Sans, size 100, %s at %g mm, %.3g samples/mm, corners %s"
          % (args.continuity, args.tolerance, args.density, args.corners))
    print("%-4s %2s %5s %6s %7s %-4s %4s %-5s %7s %8s %10s" % (
        "char", "c", "n", "mm", "corners", "", "pcs", "conv", "dev", "cpu_s", "evals"))
    total, met, rows = 0.0, 0, 0
    for char in chars:
        for k, (pts, truth) in enumerate(glyph(char, args.density)):
            line, cpu, ok = row(char, k, pts, truth, args)
            print(line, flush=True)
            total += cpu
            met += bool(ok)
            rows += 1
    print("%d contours, %d converged, %.1f s CPU in all" % (rows, met, total))


if __name__ == "__main__":
    main()
