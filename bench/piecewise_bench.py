"""Time and piece count of ``fit_piecewise`` on 1,000- and 10,000-point inputs.

Run:  PYTHONPATH=. /usr/bin/python3 bench/piecewise_bench.py [--repeat 3] [--no-baseline]
      [--only fig10:G1 closed:G1] [--sizes 1000 10000]
      PYTHONPATH=. /usr/bin/python3 bench/piecewise_bench.py --sweep [--sweep-points 1000]

``--sweep`` prints instead, for a sweep of tolerances on the Fig. 10-like
and the closed curve (G1 and G2), the pieces found beside the pieces of
§5's plain bisection, the maximum deviation measured two-sided against the
input (dense sampling, independent of what the fit reports) and the
largest gaps at the joins (points, tangent angles, curvature).

Prints one table row per (curve, points, continuity, tolerance): the median
wall and CPU time over the repeats (CPU time is the fairer number on a
shared machine), the pieces found, the pieces §5's plain bisection needs,
the single-piece fits the search made and the maximum deviation reached.
The baseline is the same call with the earlier span search
(``segmentation.LEGACY``: every span at a breakpoint refitted cold by the
multi-start fitter until one passes, the whole rest probed first, 20
Gauss–Newton iterations on all span samples), run ``--baseline-repeat``
times in this process; ``ratio`` is median wall time / baseline median
wall time, ``cpu_ratio`` the same for CPU time.
No assertions: speed is measured, not tested.
"""

import argparse
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from freecad_elastica.engine.examples_piecewise import closed_points, fig10_points  # noqa: E402
from freecad_elastica.engine.piecewise import fit_piecewise, segmentation  # noqa: E402

CASES = [
    ("fig10", fig10_points, "G1", 1.0),
    ("fig10", fig10_points, "G2", 1.0),
    ("closed", closed_points, "G1", 0.5),
]


def timed(pts, tol, cont, repeat, search):
    """(median wall s, median CPU s, last result) of ``repeat`` runs with ``search`` settings."""
    saved = segmentation.SEARCH
    segmentation.SEARCH = search
    try:
        wall, cpu, res = [], [], None
        for _ in range(repeat):
            t0, c0 = time.perf_counter(), time.process_time()
            res = fit_piecewise(pts, tol, continuity=cont)
            wall.append(time.perf_counter() - t0)
            cpu.append(time.process_time() - c0)
    finally:
        segmentation.SEARCH = saved
    return statistics.median(wall), statistics.median(cpu), res


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--baseline-repeat", type=int, default=1)
    ap.add_argument("--no-baseline", action="store_true", help="skip the LEGACY search run")
    ap.add_argument("--sizes", type=int, nargs="+", default=[1000, 10000])
    ap.add_argument("--only", nargs="+", metavar="CURVE:CONT",
                    help="run only these cases, e.g. fig10:G1 closed:G1")
    args = ap.parse_args(argv)
    print("repeats: %d (baseline %s)" % (args.repeat,
                                          "skipped" if args.no_baseline else args.baseline_repeat))
    head = "%-7s %6s %4s %5s %8s %7s %6s %9s %5s %9s | %8s %8s %6s %6s %9s" % (
        "curve", "points", "cont", "tol", "median_s", "cpu_s", "pieces", "bisection", "fits",
        "max_dev", "base_s", "base_cpu", "pieces", "ratio", "cpu_ratio")
    print(head)
    print("-" * len(head))
    for name, make, cont, tol in CASES:
        if args.only and "%s:%s" % (name, cont) not in args.only:
            continue
        for n in args.sizes:
            pts = make(n)
            wall, cpu, res = timed(pts, tol, cont, args.repeat, segmentation.FAST)
            row = "%-7s %6d %4s %5.2f %8.2f %7.2f %6d %9s %5d %9.3g" % (
                name, n, cont, tol, wall, cpu, len(res.segments), res.bisection_segments,
                res.single_fits, res.max_distance)
            if args.no_baseline:
                row += " | %8s %8s %6s %6s %9s" % ("-", "-", "-", "-", "-")
            else:
                b_wall, b_cpu, b_res = timed(pts, tol, cont, args.baseline_repeat,
                                             segmentation.LEGACY)
                row += " | %8.2f %8.2f %6d %6.3f %9.3f" % (b_wall, b_cpu, len(b_res.segments),
                                                           wall / b_wall, cpu / b_cpu)
            if not res.converged:
                row += "  (not converged: %s)" % res.message
            print(row)
            sys.stdout.flush()


SWEEP = [("fig10", fig10_points, (4.0, 2.0, 1.0, 0.5, 0.25)),
         ("closed", closed_points, (2.0, 1.0, 0.5, 0.25))]


def measured(res, pts):
    """(two-sided max deviation, point gap, angle gap, curvature gap) from the curves themselves."""
    import math
    import numpy as np
    curves = [seg.elastica for seg in res.segments]
    t = np.linspace(0.0, 1.0, 2001)
    dense = np.concatenate([np.asarray(c.points(t)) for c in curves])
    poly = np.vstack([pts, pts[:1]]) if res.closed else pts

    def to_poly(q, line):
        a, e = line[:-1], np.diff(line, axis=0)
        ee = np.maximum(np.einsum("ij,ij->i", e, e), 1e-300)
        out = np.empty(len(q))
        for k, p in enumerate(q):
            u = np.clip(np.einsum("ij,ij->i", p - a, e) / ee, 0.0, 1.0)
            out[k] = np.min(np.hypot(*(a + u[:, None] * e - p).T))
        return out

    dev = max(np.max(to_poly(pts[::max(1, len(pts) // 500)], dense)),
              np.max(to_poly(dense[::max(1, len(dense) // 1500)], poly)))
    gaps = [0.0, 0.0, 0.0]
    m = len(curves)
    for i in range(m if res.closed else m - 1):
        a, b = curves[i], curves[(i + 1) % m]
        pa, pb = np.asarray(a.points(np.array([1.0])))[0], np.asarray(b.points(np.array([0.0])))[0]
        gaps[0] = max(gaps[0], float(np.hypot(*(pa - pb))))
        d = float(a.tangent_angle(1.0)) - float(b.tangent_angle(0.0))
        gaps[1] = max(gaps[1], abs(math.remainder(d, 2 * math.pi)))
        gaps[2] = max(gaps[2], abs(float(a.curvature(1.0)) - float(b.curvature(0.0))))
    return dev, gaps[0], gaps[1], gaps[2]


def sweep(n):
    head = "%-7s %6s %4s %5s %6s %9s %9s %9s %9s %9s %7s" % (
        "curve", "points", "cont", "tol", "pieces", "bisection", "max_dev", "point_gap",
        "angle_gap", "kappa_gap", "cpu_s")
    print(head)
    print("-" * len(head))
    for name, make, tols in SWEEP:
        pts = make(n)
        for cont in ("G1", "G2"):
            for tol in tols:
                c0 = time.process_time()
                res = fit_piecewise(pts, tol, continuity=cont)
                cpu = time.process_time() - c0
                dev, gp, ga, gk = measured(res, pts)
                row = "%-7s %6d %4s %5.2f %6d %9s %9.3g %9.2g %9.2g %9.2g %7.1f" % (
                    name, n, cont, tol, len(res.segments), res.bisection_segments, dev, gp, ga,
                    gk, cpu)
                if not res.converged:
                    row += "  (not converged: %s)" % res.message
                print(row)
                sys.stdout.flush()


if __name__ == "__main__":
    if "--sweep" in sys.argv:
        at = sys.argv.index("--sweep-points") + 1 if "--sweep-points" in sys.argv else None
        sweep(int(sys.argv[at]) if at else 1000)
    else:
        main()
