"""G2 through curvature jumps on many samplings (issue 15, deliverable 4).

A stadium (two straights, two half circles of radius 30 mm) and a track (arcs of radii
30 and 18 mm round centres 100 mm apart, on their outer tangents), each sampled at
``--points`` jittered perimeter parameters per ``--seeds`` (``examples_piecewise``:
``stadium_points`` / ``track_points``), fitted ``fit_piecewise(pts, tol, continuity="G2")``
at ``--tol`` mm. Per sampling: pieces, converged, the largest deviation measured two-sided
from the curves themselves, the largest gaps at the joins, the seam included (points,
tangent angles, curvature: ``piecewise_bench.measured``), and the CPU in seconds and in
model evaluations (a fresh ``Elastica`` and its ``.points(t)`` at 1,000 samples, timed in
the same run). The issue asks every sampling converged within the tolerance with joins
continuous to 1e-9.

    /usr/bin/python3 bench/g2_jump_bench.py [--seeds 0 1 2 ...] [--curves stadium track]
"""

import argparse
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, ".."))
sys.path.insert(0, HERE)

from fit_bench import model_eval_time  # noqa: E402
from piecewise_bench import measured  # noqa: E402

from freecad_elastica.engine.examples_piecewise import stadium_points, track_points  # noqa: E402
from freecad_elastica.engine.piecewise import fit_piecewise  # noqa: E402

CURVES = {"stadium": stadium_points, "track": track_points}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=list(range(10)))
    ap.add_argument("--curves", nargs="+", default=list(CURVES), choices=list(CURVES))
    ap.add_argument("--points", type=int, default=400)
    ap.add_argument("--tol", type=float, default=0.1)
    args = ap.parse_args(argv)
    unit = model_eval_time(1000)
    print("| curve | seed | pieces | converged | max deviation (mm) | point gap | angle gap "
          "| curvature gap | CPU (s) | model evaluations |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for name in args.curves:
        for seed in args.seeds:
            pts = CURVES[name](args.points, seed=seed)
            t0 = time.process_time()
            res = fit_piecewise(pts, args.tol, continuity="G2")
            cpu = time.process_time() - t0
            dev, g_point, g_angle, g_kappa = measured(res, pts)
            print("| %s | %d | %d | %s | %.4g | %.2g | %.2g | %.2g | %.1f | %.0f |"
                  % (name, seed, len(res.segments), res.converged, dev, g_point, g_angle,
                     g_kappa, cpu, cpu / unit), flush=True)
    print("\nmodel evaluation at 1,000 samples: %.3f ms CPU" % (unit * 1e3))


if __name__ == "__main__":
    main()
